//! The Dubins and Reeds–Shepp spaces give, bit for bit, the distances, interpolated states
//! and near samples that they gave before they became one curvature-constrained space over
//! a path family. The fingerprints below were computed with the two separate spaces of
//! commit 8d76f14 on a grid of pose pairs; any change of a single bit changes them.

use piano_cspace::{Se2, StateSpace, seeded_rng};
use piano_kinodynamic::{DubinsSpace, ReedsSheppSpace};
use std::f64::consts::PI;

/// FNV-1a over the bits of every number fed to it: a fingerprint of a sequence of floats.
struct Fingerprint(u64);

impl Fingerprint {
    fn new() -> Self {
        Self(0xcbf2_9ce4_8422_2325)
    }
    fn add(&mut self, x: f64) {
        for byte in x.to_bits().to_le_bytes() {
            self.0 ^= u64::from(byte);
            self.0 = self.0.wrapping_mul(0x0100_0000_01b3);
        }
    }
    fn add_state(&mut self, s: &Se2) {
        self.add(s.x);
        self.add(s.y);
        self.add(s.theta);
    }
}

/// Poses on a 5 × 5 grid of positions with 8 headings each (200 poses, 40 000 pairs),
/// including coincident positions and headings a multiple of π/4 apart, where several
/// words tie.
fn grid_poses() -> Vec<Se2> {
    let mut poses = Vec::new();
    for i in 0..5 {
        for j in 0..5 {
            for k in 0..8 {
                poses.push(Se2::new(
                    -4.0 + 2.0 * i as f64,
                    -3.0 + 1.5 * j as f64,
                    -PI + k as f64 * PI / 4.0,
                ));
            }
        }
    }
    poses
}

/// The distances of every pair, the states at t = 0.3 and 0.5 of every 7th pair, and 500
/// seeded near samples, fingerprinted.
fn fingerprint<S: StateSpace<State = Se2>>(space: &S) -> (u64, f64) {
    let poses = grid_poses();
    let mut fp = Fingerprint::new();
    let mut total = 0.0;
    let mut n = 0usize;
    for a in &poses {
        for b in &poses {
            let d = space.distance(a, b);
            fp.add(d);
            total += d;
            if n.is_multiple_of(7) {
                fp.add_state(&space.interpolate(a, b, 0.3));
                fp.add_state(&space.interpolate(a, b, 0.5));
            }
            n += 1;
        }
    }
    let mut rng = seeded_rng(17);
    for (i, a) in poses.iter().cycle().take(500).enumerate() {
        fp.add_state(&space.sample_uniform_near(a, 0.5 + (i % 5) as f64, &mut rng));
    }
    fp.add(space.maximum_extent());
    fp.add(space.measure());
    (fp.0, total)
}

#[test]
fn dubins_space_is_unchanged_on_a_grid_of_pairs() {
    let space = DubinsSpace::new([-6.0, -5.0], [6.0, 5.0], 1.3).unwrap();
    assert_eq!(space.name(), "Dubins(ρ = 1.3)");
    let (fp, total) = fingerprint(&space);
    assert_eq!(
        (fp, total),
        (DUBINS_FINGERPRINT, DUBINS_TOTAL),
        "{fp:#x} {total:?}"
    );
}

#[test]
fn reeds_shepp_space_is_unchanged_on_a_grid_of_pairs() {
    let space = ReedsSheppSpace::new([-6.0, -5.0], [6.0, 5.0], 0.8).unwrap();
    assert_eq!(space.name(), "Reeds-Shepp(ρ = 0.8)");
    let (fp, total) = fingerprint(&space);
    assert_eq!((fp, total), (RS_FINGERPRINT, RS_TOTAL), "{fp:#x} {total:?}");
}

const DUBINS_FINGERPRINT: u64 = 0x7dbb_d4d6_a673_546f;
const DUBINS_TOTAL: f64 = 344890.2367923102;
const RS_FINGERPRINT: u64 = 0x04ff_e19c_adce_2ab0;
const RS_TOTAL: f64 = 202699.65502035618;
