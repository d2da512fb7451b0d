//! Every built-in space passes the conformance suite on proptest-chosen seeds, plus the
//! wrap-around and uniformity checks specific to angles and rotations.

use piano_cspace::conformance::{check_space, check_states};
use piano_cspace::{
    CompoundSpace, RealVectorSpace, SE2Space, SE3Space, SO2Space, SO3Space, Se2, StateSpace,
    TorusSpace, seeded_rng,
};
use piano_geom::{PI, Quat, TAU, Vec3};
use proptest::prelude::*;

fn spaces_r3() -> RealVectorSpace<3> {
    RealVectorSpace::new([-1.0, 0.0, 2.0], [4.0, 0.5, 3.0]).unwrap()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn r3_conforms(seed in any::<u64>()) {
        check_space(&spaces_r3(), seed, 20).map_err(|e| TestCaseError::fail(e.to_string()))?;
    }

    #[test]
    fn so2_conforms(seed in any::<u64>()) {
        check_space(&SO2Space, seed, 20).map_err(|e| TestCaseError::fail(e.to_string()))?;
    }

    #[test]
    fn se2_conforms(seed in any::<u64>()) {
        check_space(&SE2Space::new([-55.0, -55.0], [55.0, 55.0]), seed, 20)
            .map_err(|e| TestCaseError::fail(e.to_string()))?;
    }

    #[test]
    fn so3_conforms(seed in any::<u64>()) {
        check_space(&SO3Space, seed, 20).map_err(|e| TestCaseError::fail(e.to_string()))?;
    }

    #[test]
    fn se3_conforms(seed in any::<u64>()) {
        check_space(&SE3Space::new([-1.0; 3], [2.0, 3.0, 4.0]), seed, 20)
            .map_err(|e| TestCaseError::fail(e.to_string()))?;
    }

    #[test]
    fn torus_conforms(seed in any::<u64>()) {
        check_space(&TorusSpace::<4>, seed, 20).map_err(|e| TestCaseError::fail(e.to_string()))?;
    }

    #[test]
    fn weighted_compound_conforms(seed in any::<u64>(), w in 0.1f64..3.0) {
        let s = CompoundSpace::new(SE2Space::new([0.0; 2], [10.0; 2]), RealVectorSpace::new([-1.0; 2], [1.0; 2]).unwrap(), 1.0, w).unwrap();
        check_space(&s, seed, 20).map_err(|e| TestCaseError::fail(e.to_string()))?;
    }

    // Hand-picked states on both sides of the ±π seam.
    #[test]
    fn so2_seam_states(a in 3.0f64..PI, b in -PI..-3.0, t in 0f64..1.0) {
        let mut rng = seeded_rng(1);
        check_states(&SO2Space, &a, &b, &0.0, t, &mut rng).map_err(|e| TestCaseError::fail(e.to_string()))?;
        // The short way: through ±π, never through 0.
        let d = SO2Space.distance(&a, &b);
        prop_assert!((d - (TAU - (a - b))).abs() < 1e-12);
        let mid = SO2Space.interpolate(&a, &b, t);
        prop_assert!(mid.abs() >= 3.0 - 1e-12);
    }

    #[test]
    fn torus_seam_states(a in 3.0f64..PI, b in -PI..-3.0, c in -1f64..1.0) {
        let t = TorusSpace::<2>;
        let d = t.distance(&[a, c], &[b, c]);
        prop_assert!((d - (TAU - (a - b))).abs() < 1e-12);
        let m = t.interpolate(&[a, c], &[b, c], 0.5);
        prop_assert!(m[0].abs() >= 3.0 - 1e-12);
        prop_assert!((m[1] - c).abs() < 1e-12);
    }
}

#[test]
fn se2_distance_and_extent_match_ompl() {
    // OMPL.app Maze: bounds [-55, 55]², extent ‖(110, 110)‖ + 0.5π = 157.134...
    let s = SE2Space::new([-55.0, -55.0], [55.0, 55.0]);
    assert!((s.maximum_extent() - 157.13428818783535).abs() < 1e-9);
    let d = s.distance(&Se2::new(0.0, 0.0, 3.0), &Se2::new(3.0, 4.0, -3.0));
    assert!((d - (5.0 + 0.5 * (TAU - 6.0))).abs() < 1e-12);
}

#[test]
fn se3_extent_matches_ompl() {
    let s = SE3Space::new([0.0; 3], [1.0, 2.0, 2.0]);
    assert!((s.maximum_extent() - (3.0 + PI / 2.0)).abs() < 1e-12);
}

/// The rotation angle ω of a uniformly random rotation has density (1 − cos ω)/π on
/// [0, π], so its CDF is (ω − sin ω)/π. A Kolmogorov–Smirnov test at the 0.1% level on
/// a fixed seed: a biased sampler (for example normalising a box-uniform 4-vector)
/// fails it by a wide margin.
#[test]
fn so3_samples_are_uniform() {
    let n = 20_000;
    let mut rng = seeded_rng(2024);
    let mut angles: Vec<f64> = (0..n)
        .map(|_| {
            let q: Quat = SO3Space.sample_uniform(&mut rng);
            2.0 * q.w.abs().min(1.0).acos()
        })
        .collect();
    angles.sort_by(f64::total_cmp);
    let cdf = |w: f64| (w - w.sin()) / PI;
    let mut d = 0.0f64;
    for (i, &w) in angles.iter().enumerate() {
        let f = cdf(w);
        d = d
            .max((f - i as f64 / n as f64).abs())
            .max(((i + 1) as f64 / n as f64 - f).abs());
    }
    let critical = 1.95 / (n as f64).sqrt();
    assert!(d < critical, "KS statistic {d} ≥ {critical}");

    // And the rotation axes are isotropic: the mean of the axis is near zero.
    let mut rng = seeded_rng(7);
    let mut mean = Vec3::ZERO;
    for _ in 0..n {
        let q: Quat = SO3Space.sample_uniform(&mut rng);
        let (axis, _) = q.to_axis_angle();
        mean += axis;
    }
    mean /= n as f64;
    assert!(mean.length() < 0.03, "mean axis {mean:?}");
}

/// The test must be able to fail: a sampler that normalises a uniform 4-box is biased
/// towards the box's corners, and the same statistic rejects it.
#[test]
fn so3_uniformity_test_rejects_a_biased_sampler() {
    use rand::RngExt;
    let n = 20_000;
    let mut rng = seeded_rng(2024);
    let mut angles: Vec<f64> = (0..n)
        .map(|_| {
            let q = Quat::from_xyzw(
                rng.random_range(-1.0..1.0),
                rng.random_range(-1.0..1.0),
                rng.random_range(-1.0..1.0),
                rng.random_range(-1.0..1.0),
            )
            .normalize();
            2.0 * q.w.abs().min(1.0).acos()
        })
        .collect();
    angles.sort_by(f64::total_cmp);
    let cdf = |w: f64| (w - w.sin()) / PI;
    let d = angles
        .iter()
        .enumerate()
        .map(|(i, &w)| (cdf(w) - i as f64 / n as f64).abs())
        .fold(0.0, f64::max);
    assert!(
        d > 1.95 / (n as f64).sqrt(),
        "the biased sampler passed: {d}"
    );
}
