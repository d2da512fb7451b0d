//! The vectorised f32 path against the scalar f64 reference on random configurations
//! and motions of the Panda among the fixture scenes. Where f32 changes a verdict, the
//! configuration must lie within `MARGIN` of touching (measured in f64); such cases are
//! counted and printed.

mod common;

use common::{fixture, fixture_panda};
use piano_arm::{ArmChecker, ArmModel, Environment, LaneRobot, ProblemSet};
use piano_cspace::{StateSpace, seeded_rng};
use proptest::prelude::*;
use std::sync::Arc;

/// The largest f64 separation (metres) at which an f32 verdict may differ.
const MARGIN: f64 = 1e-5;

fn scene(set: &str) -> Environment {
    let ps = ProblemSet::load(&fixture(&format!("panda/{set}.json"))).unwrap();
    ps.environment(&ps.problems[0])
}

fn checker(model: &Arc<ArmModel>, set: &str) -> ArmChecker<7> {
    ArmChecker::<7>::new(model.clone(), scene(set), 32.0).unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn lane_fk_equals_scalar_fk(seed in any::<u64>()) {
        let m = fixture_panda();
        let c = ArmChecker::<7>::new(m.clone(), Environment::default(), 32.0).unwrap();
        let mut rng = seeded_rng(seed);
        let qs: Vec<[f64; 7]> = (0..8).map(|_| c.space().sample_uniform(&mut rng)).collect();
        let lanes = LaneRobot::new(&m).sphere_centers(&piano_arm::lanes::block_of(&qs));
        for (l, q) in qs.iter().enumerate() {
            for (s, w) in m.sphere_centers(q).iter().enumerate() {
                for i in 0..3 {
                    let e = (lanes[s][i].to_array()[l] as f64 - w[i]).abs();
                    prop_assert!(e < 2e-5, "lane {} sphere {} axis {}: {}", l, s, i, e);
                }
            }
        }
    }

    #[test]
    fn lane_validity_equals_scalar_except_within_margin(seed in any::<u64>()) {
        let m = Arc::new(fixture_panda());
        for set in ["bookshelf_small", "box"] {
            let c = checker(&m, set);
            let mut rng = seeded_rng(seed);
            let qs: Vec<[f64; 7]> = (0..16).map(|_| c.space().sample_uniform(&mut rng)).collect();
            let lanes = c.is_valid_lanes(&qs);
            for (q, lane) in qs.iter().zip(lanes) {
                if lane != c.is_valid_f64(q) {
                    let sep = m.min_separation(q, c.environment());
                    prop_assert!(sep.abs() < MARGIN, "{}: f32 flipped a verdict {} from touching", set, sep);
                }
            }
        }
    }
}

/// Bisects between a valid and an invalid configuration for 12 to 40 halvings, so the
/// configurations end up from about 1e-3 to 1e-12 of a segment away from touching: the
/// hardest cases for f32.
fn near_boundary(c: &ArmChecker<7>, seed: u64, want: usize) -> Vec<[f64; 7]> {
    let mut rng = seeded_rng(seed);
    let mut out = Vec::new();
    while out.len() < want {
        let a = c.space().sample_uniform(&mut rng);
        let b = c.space().sample_uniform(&mut rng);
        let (va, vb) = (c.is_valid_f64(&a), c.is_valid_f64(&b));
        if va == vb {
            continue;
        }
        let (mut good, mut bad) = if va { (a, b) } else { (b, a) };
        for _ in 0..12 + out.len() % 29 {
            let mid: [f64; 7] = std::array::from_fn(|i| 0.5 * (good[i] + bad[i]));
            if c.is_valid_f64(&mid) {
                good = mid;
            } else {
                bad = mid;
            }
        }
        out.push(good);
        out.push(bad);
    }
    out
}

#[test]
fn near_touching_configurations_flip_only_within_margin() {
    let m = Arc::new(fixture_panda());
    let mut flips = 0;
    let mut total = 0;
    let mut worst: f64 = 0.0;
    for set in ["bookshelf_small", "box"] {
        let c = checker(&m, set);
        let qs = near_boundary(&c, 11, 400);
        let lanes = c.is_valid_lanes(&qs);
        for (q, lane) in qs.iter().zip(lanes) {
            total += 1;
            if lane != c.is_valid_f64(q) {
                flips += 1;
                let sep = m.min_separation(q, c.environment());
                worst = worst.max(sep.abs());
                assert!(sep.abs() < MARGIN, "{set}: flip at separation {sep}");
            }
        }
    }
    eprintln!(
        "f32 lanes vs f64 on {total} near-touching configurations: {flips} verdicts differ, all within {worst:.1e} m (margin {MARGIN:.0e} m)"
    );
    assert_eq!(total, 800);
}

#[test]
fn rake_equals_f64_at_the_same_configurations_except_within_margin() {
    let m = Arc::new(fixture_panda());
    let (mut differ, mut total, mut invalid) = (0, 0, 0);
    for set in ["bookshelf_small", "box"] {
        let c = checker(&m, set);
        let mut rng = seeded_rng(5);
        let mut found = 0;
        while found < 150 {
            let a = c.space().sample_uniform(&mut rng);
            if !c.is_valid_f64(&a) {
                continue;
            }
            // Short and long motions.
            let b0 = c.space().sample_uniform(&mut rng);
            let t = if found % 2 == 0 { 0.15 } else { 1.0 };
            let b: [f64; 7] = std::array::from_fn(|i| a[i] + (b0[i] - a[i]) * t);
            found += 1;
            total += 1;
            let rake = c.check_motion_rake(&a, &b);
            let exact = c.check_motion_f64(&a, &b, 32.0);
            invalid += usize::from(!exact);
            if rake != exact {
                differ += 1;
                // Some checked configuration must be within the margin of touching.
                let n = ArmChecker::<7>::rake_rounds(
                    a.iter()
                        .zip(&b)
                        .map(|(x, y)| (x - y) * (x - y))
                        .sum::<f64>()
                        .sqrt(),
                    32.0,
                );
                let closest = (1..=8 * n)
                    .map(|k| {
                        let t = k as f64 / (8 * n) as f64;
                        let q: [f64; 7] = std::array::from_fn(|i| a[i] + (b[i] - a[i]) * t);
                        m.min_separation(&q, c.environment()).abs()
                    })
                    .fold(f64::INFINITY, f64::min);
                assert!(
                    closest < MARGIN,
                    "{set}: rake and f64 differ {closest} from touching"
                );
            }
        }
    }
    eprintln!("rake vs f64 on {total} motions ({invalid} invalid): {differ} differ");
    assert!(
        invalid > 20 && invalid < total - 20,
        "a mix of valid and invalid motions"
    );
}

#[test]
fn rake_checks_n_blocks_on_a_valid_motion_and_stops_early_on_a_collision() {
    let m = Arc::new(fixture_panda());
    let c = ArmChecker::<7>::new(m.clone(), Environment::default(), 32.0).unwrap();
    let a = [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785];
    let b = [0.5, -0.5, 0.2, -2.0, 0.1, 1.8, 0.5];
    let d = a
        .iter()
        .zip(&b)
        .map(|(x, y)| (x - y) * (x - y))
        .sum::<f64>()
        .sqrt();
    // VAMP's rule: n = max(ceil(d / 8 · 32), 1) rounds of 8.
    let n = ((d / 8.0 * 32.0).ceil() as usize).max(1);
    assert_eq!(ArmChecker::<7>::rake_rounds(d, 32.0), n);
    assert!(c.check_motion_rake(&a, &b));
    assert_eq!(c.rake_counts().blocks, n as u64);
    assert!(c.check_motion_f64(&a, &b, 32.0));
    // A ball at the end state: the first block (lane 7 at t = 1) finds it.
    let end = m.world_spheres(&b)[40].0;
    let blocked = ArmChecker::<7>::new(
        m.clone(),
        Environment::new(vec![piano_arm::Obstacle::Sphere {
            center: end,
            radius: 0.01,
        }]),
        32.0,
    )
    .unwrap();
    assert!(!blocked.check_motion_rake(&a, &b));
    assert_eq!(blocked.rake_counts().blocks, 1);
}

#[test]
fn non_finite_motions_are_invalid() {
    let c = ArmChecker::<7>::new(fixture_panda(), Environment::default(), 32.0).unwrap();
    let a = [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785];
    let mut b = a;
    b[3] = f64::NAN;
    assert!(!c.check_motion_rake(&a, &b));
    assert!(!c.is_valid_f64(&b));
    assert!(!c.check_motion_f64(&a, &b, 32.0));
}

/// The rake behind `segment_is_valid` leaves the end state to SpaceInformation's f64
/// check: it checks the start and the interior in the same number of blocks, agrees with
/// the full rake wherever the end state is free in lanes, and a motion into a colliding
/// end state is still refused by `SpaceInformation::check_motion` (in f64, once).
#[test]
fn segment_rake_leaves_the_end_state_to_the_f64_check() {
    let m = Arc::new(fixture_panda());
    let c = checker(&m, "bookshelf_small");
    let mut rng = seeded_rng(7);
    let (mut agree, mut b_colliding) = (0, 0);
    let mut into_f64_colliding = Vec::new();
    for _ in 0..300 {
        let a: [f64; 7] = c.space().sample_uniform(&mut rng);
        if !c.is_valid_f64(&a) || !c.is_valid_lanes(&[a])[0] {
            continue;
        }
        let far: [f64; 7] = c.space().sample_uniform(&mut rng);
        let b = c.space().interpolate(&a, &far, 0.3);
        let full = c.check_motion_rake(&a, &b);
        let blocks = c.rake_counts().blocks;
        let open = c.check_motion_rake_before_end(&a, &b);
        let open_blocks = c.rake_counts().blocks - blocks;
        let b_lanes = c.is_valid_lanes(&[b])[0];
        assert_eq!(full, open && b_lanes, "{a:?} -> {b:?}");
        if full {
            let n = ArmChecker::<7>::rake_rounds(c.space().distance(&a, &b), 32.0) as u64;
            assert_eq!(open_blocks, n);
        }
        if !b_lanes {
            b_colliding += 1;
        }
        if !c.is_valid_f64(&b) {
            into_f64_colliding.push((a, b));
        }
        agree += 1;
    }
    assert!(
        agree > 50 && b_colliding > 5,
        "{agree} motions, {b_colliding} into collision"
    );
    // Through SpaceInformation: every motion into an end state the f64 check refuses
    // is refused.
    let si = Arc::new(c).space_information();
    assert!(!into_f64_colliding.is_empty());
    for (a, b) in &into_f64_colliding {
        assert!(!si.check_motion(a, b));
    }
}
