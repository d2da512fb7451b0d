//! The run-time SIMD dispatch: the AVX2 path and the portable path must give
//! bit-identical sphere centres and identical collision verdicts (the dispatch promises
//! that a seeded plan does not depend on the CPU), and the level picked must be the one
//! the CPU supports.

mod common;

use common::{fixture, fixture_panda};
use piano_arm::lanes::block_of;
use piano_arm::{LaneEnvironment, LaneRobot, ProblemSet, SimdLevel};
use piano_cspace::seeded_rng;
use rand::RngExt;

#[test]
fn the_detected_level_is_the_best_the_cpu_supports() {
    let level = SimdLevel::detect();
    #[cfg(target_arch = "x86_64")]
    {
        let has = std::arch::is_x86_feature_detected!("avx2")
            && std::arch::is_x86_feature_detected!("fma");
        assert_eq!(level == SimdLevel::Avx2, has);
    }
    #[cfg(not(target_arch = "x86_64"))]
    assert_eq!(level, SimdLevel::Portable);
    let m = fixture_panda();
    let mut robot = LaneRobot::new(&m);
    assert_eq!(robot.simd(), level);
    assert!(robot.set_simd(SimdLevel::Portable).is_ok());
    assert_eq!(robot.simd(), SimdLevel::Portable);
    let avx = robot.set_simd(SimdLevel::Avx2);
    assert_eq!(avx.is_ok(), level == SimdLevel::Avx2);
    if let Err(e) = avx {
        assert!(e.to_string().contains("avx2"), "{e}");
    }
}

/// Random Panda configurations (within the limits, and far outside them, which exercises
/// the sine's range reduction) among the fixture scenes: every sphere centre has the same
/// bits and every lane the same verdict on both paths.
#[test]
fn avx2_and_portable_paths_agree_bit_for_bit() {
    if SimdLevel::detect() != SimdLevel::Avx2 {
        eprintln!("this CPU has no AVX2+FMA: only the portable path exists here");
        return;
    }
    let m = fixture_panda();
    let avx = LaneRobot::new(&m);
    let mut portable = LaneRobot::new(&m);
    portable.set_simd(SimdLevel::Portable).unwrap();
    let mut rng = seeded_rng(13);
    let (mut lanes, mut colliding) = (0, 0);
    for set in ["bookshelf_small", "box", "table_pick"] {
        let ps = ProblemSet::load(&fixture(&format!("panda/{set}.json"))).unwrap();
        for problem in ps.problems.iter().take(4) {
            let env = LaneEnvironment::new(&ps.environment(problem));
            for b in 0..100 {
                let wide = if b % 10 == 9 { 40.0 } else { 1.0 };
                let qs: Vec<[f64; 7]> = (0..8)
                    .map(|_| {
                        std::array::from_fn(|j| {
                            let (lo, hi) = (m.lower()[j], m.upper()[j]);
                            let mid = 0.5 * (lo + hi);
                            mid + wide * (hi - lo) * (rng.random::<f64>() - 0.5)
                        })
                    })
                    .collect();
                let block = block_of(&qs);
                let (a, p) = (avx.sphere_centers(&block), portable.sphere_centers(&block));
                for (s, (ca, cp)) in a.iter().zip(&p).enumerate() {
                    for i in 0..3 {
                        let (ba, bp) = (ca[i].to_array(), cp[i].to_array());
                        assert_eq!(
                            ba.map(f32::to_bits),
                            bp.map(f32::to_bits),
                            "{set} block {b} sphere {s} axis {i}: {ba:?} vs {bp:?}"
                        );
                    }
                }
                let (ma, mp) = (
                    avx.collision_mask(&env, &block),
                    portable.collision_mask(&env, &block),
                );
                assert_eq!(ma, mp, "{set} block {b}");
                assert_eq!(
                    avx.collides_any(&env, &block),
                    portable.collides_any(&env, &block)
                );
                lanes += 8;
                colliding += ma.iter().filter(|&&c| c).count();
            }
        }
    }
    // Both outcomes must have been exercised for the comparison to mean anything.
    assert!(
        colliding > lanes / 10 && colliding < lanes * 9 / 10,
        "{colliding} of {lanes}"
    );
    eprintln!("{lanes} lanes, {colliding} colliding, identical on both paths");
}
