//! Exercise 4.1 — the RRT* connection radius.
//!
//! RRT* rewires within the radius
//!
//! ```text
//! r_n = min{ (γ/ζ_d · log n / n)^{1/d}, η },   γ = 2(1 + 1/d) · μ(X_free)
//! ```
//!
//! where `d` is the dimension, `n` the number of tree states, `ζ_d` the volume of the unit
//! `d`-ball, `μ(X_free)` the measure of the free space and `η` the steering range
//! (Karaman & Frazzoli 2011, Theorem 38). Write the unit-ball volume by its recurrence
//! `ζ_0 = 1, ζ_1 = 2, ζ_d = 2π/d · ζ_{d−2}` and then the radius (use the natural
//! logarithm, and count at least two states so that `log n > 0`).
//!
//! Reference solution.

use std::f64::consts::PI;

/// The volume of the unit ball in `d` dimensions.
pub fn unit_ball_volume(d: usize) -> f64 {
    match d {
        0 => 1.0,
        1 => 2.0,
        _ => 2.0 * PI / d as f64 * unit_ball_volume(d - 2),
    }
}

/// The RRT* radius for `n` states in dimension `d` with free-space measure
/// `free_measure` and steering range `range`.
pub fn rrt_star_radius(free_measure: f64, d: usize, n: usize, range: f64) -> f64 {
    let dim = d as f64;
    let n = n.max(2) as f64;
    let gamma = 2.0 * (1.0 + 1.0 / dim) * free_measure;
    (gamma / unit_ball_volume(d) * n.ln() / n)
        .powf(1.0 / dim)
        .min(range)
}

#[cfg(test)]
mod tests {
    use super::{rrt_star_radius, unit_ball_volume};
    use piano_optimal::connection;
    use std::f64::consts::PI;

    #[test]
    fn unit_balls_have_their_closed_forms() {
        assert_eq!(unit_ball_volume(0), 1.0);
        assert_eq!(unit_ball_volume(1), 2.0);
        assert!((unit_ball_volume(2) - PI).abs() < 1e-12);
        assert!((unit_ball_volume(3) - 4.0 / 3.0 * PI).abs() < 1e-12);
        assert!((unit_ball_volume(4) - PI * PI / 2.0).abs() < 1e-12);
        assert!((unit_ball_volume(6) - PI.powi(3) / 6.0).abs() < 1e-12);
    }

    #[test]
    fn the_plane_by_hand() {
        // d = 2, μ = 100, n = 1000: γ = 3 · 100, r = (300/π · ln 1000 / 1000)^{1/2} ≈ 0.8122.
        let want = (300.0 / PI * 1000f64.ln() / 1000.0).sqrt();
        assert!((rrt_star_radius(100.0, 2, 1000, 1e9) - want).abs() < 1e-12);
        assert!((want - 0.8122).abs() < 1e-4);
    }

    #[test]
    fn the_radius_shrinks_but_never_exceeds_the_range() {
        let r: Vec<f64> = [10, 100, 1000, 10_000]
            .iter()
            .map(|&n| rrt_star_radius(50.0, 3, n, 1e9))
            .collect();
        assert!(r.windows(2).all(|w| w[1] < w[0]), "{r:?}");
        assert_eq!(rrt_star_radius(50.0, 3, 10, 0.25), 0.25);
        // n = 0 and n = 1 count as two states (log 1 = 0 would give radius 0).
        assert!(rrt_star_radius(50.0, 3, 1, 1e9) > 0.0);
        assert_eq!(
            rrt_star_radius(50.0, 3, 1, 1e9),
            rrt_star_radius(50.0, 3, 2, 1e9)
        );
    }

    #[test]
    fn agrees_with_piano_in_every_dimension() {
        for d in 1..=7 {
            assert!((unit_ball_volume(d) - connection::unit_ball_volume(d)).abs() < 1e-12);
            for n in [2, 17, 500, 123_456] {
                let gamma = connection::rrt_star_gamma(d, 42.0);
                let want = connection::rrt_star_radius(gamma, d, n, 1.0, 3.0);
                let got = rrt_star_radius(42.0, d, n, 3.0);
                assert!(
                    (got - want).abs() < 1e-12 * want,
                    "d = {d}, n = {n}: {got} vs {want}"
                );
            }
        }
    }
}
