//! How many neighbours an asymptotically optimal planner connects, and why.
//!
//! RRT*, PRM*, BIT* and FMT* connect a new state to the states within a radius `r_n`
//! (or to its `k_n` nearest), where `n` is the number of states so far. The radius must
//! shrink slowly enough that the graph stays connected through every narrow gap the
//! optimal path uses, and fast enough that the work per sample stays logarithmic. The
//! constants below are the smallest the cited theorems allow; each planner multiplies
//! them by its `rewire_factor` (default 1.1, OMPL's), because the theorems ask for
//! strictly larger constants.
//!
//! | planner | radius `r_n` | `k_n` | source |
//! |---|---|---|---|
//! | RRT*, BIT* | `min{(γ/ζ_d · log n / n)^{1/d}, η}`, `γ = 2(1 + 1/d)·μ(X_free)` | `⌈k_RRT*·log n⌉`, `k_RRT* = e(1 + 1/d)` | Karaman & Frazzoli 2011, Theorems 38 and 40 (`γ_RRT*` written inside the power, as in their 2010 paper) |
//! | PRM* | `2(1 + 1/d)^{1/d} (μ(X_free)/ζ_d)^{1/d} (log n / n)^{1/d}` | `⌈e(1 + 1/d)·log n⌉` | Karaman & Frazzoli 2011, Theorems 34 and 35 |
//! | FMT* | `2(1/d)^{1/d} (μ(X_free)/ζ_d)^{1/d} (log n / n)^{1/d}` | `⌈(2·f)^d (e/d)·log n⌉` | Janson et al. 2015, Theorem 4.1; `k` as OMPL's `FMT` computes it |
//!
//! Here `d` is the dimension of the space, `ζ_d` the volume of the unit `d`-ball
//! ([`unit_ball_volume`]), `μ(X_free)` the measure of the free space and `η` the
//! planner's `range`.
//!
//! **The free-space measure** is not known in advance. [`estimate_free_measure`] draws
//! uniform states from the caller's seeded generator and checks them; the measure is the
//! space's measure times the valid fraction. OMPL uses the measure of the whole space
//! instead, which over-estimates the radius by `(μ(X)/μ(X_free))^{1/d}`; both satisfy
//! the theorems, the estimate does less work per sample.
//!
//! **Why not OMPL's `k` for RRT*.** OMPL's `RRTstar` uses `k = 1.1·2^{d+1}·e(1 + 1/d)·log n`
//! (63·log n neighbours in SE(2)); Theorem 40 of Karaman & Frazzoli needs only
//! `k > e(1 + 1/d)` (3.6·log n in SE(2)), which OMPL's own `BITstar` uses. piano uses the
//! theorem's constant for every planner.
//!
//! # References
//! S. Karaman, E. Frazzoli, "Sampling-based algorithms for optimal motion planning",
//! IJRR 30(7), 2011 (and "Incremental sampling-based algorithms for optimal motion
//! planning", RSS 2010). L. Janson, E. Schmerling, A. Clark, M. Pavone, "Fast marching
//! tree", IJRR 34(7), 2015. K. Solovey, L. Janson, E. Schmerling, E. Frazzoli,
//! M. Pavone, "Revisiting the asymptotic optimality of RRT*", ICRA 2020 (a corrected
//! proof for the radius form).

use piano_cspace::validity::SpaceInformation;
use piano_cspace::{Real, Rng, StateSpace};
use std::f64::consts::{E, PI};

/// The volume ζ_d of the unit ball in `d` dimensions: ζ_0 = 1, ζ_1 = 2,
/// ζ_d = 2π/d · ζ_{d−2}.
///
/// ```
/// use piano_optimal::connection::unit_ball_volume;
/// assert!((unit_ball_volume(2) - std::f64::consts::PI).abs() < 1e-12);
/// assert!((unit_ball_volume(3) - 4.0 / 3.0 * std::f64::consts::PI).abs() < 1e-12);
/// ```
pub fn unit_ball_volume(d: usize) -> Real {
    match d {
        0 => 1.0,
        1 => 2.0,
        _ => 2.0 * PI / d as Real * unit_ball_volume(d - 2),
    }
}

/// The measure of the free space, estimated from `samples` uniform states checked with
/// the validity checker: `μ(X) · valid / samples` (at least one valid state is assumed,
/// so the estimate is never 0). Draws only from `rng`.
pub fn estimate_free_measure<S: StateSpace>(
    si: &SpaceInformation<S>,
    samples: usize,
    rng: &mut dyn Rng,
) -> Real {
    let total = si.space().measure();
    if samples == 0 {
        return total;
    }
    let valid = (0..samples)
        .filter(|_| si.is_valid(&si.space().sample_uniform(rng)))
        .count()
        .max(1);
    total * valid as Real / samples as Real
}

/// The RRT* constant γ = 2(1 + 1/d)·μ(X_free) (Karaman & Frazzoli 2011, Theorem 38,
/// with γ inside the power as in [`rrt_star_radius`]).
pub fn rrt_star_gamma(dimension: usize, free_measure: Real) -> Real {
    let d = dimension.max(1) as Real;
    2.0 * (1.0 + 1.0 / d) * free_measure
}

/// The RRT* connection radius `min{(γ/ζ_d · log n / n)^{1/d}, η}` for `n` states, with
/// the radius scaled by `rewire_factor`.
///
/// ```
/// use piano_optimal::connection::{rrt_star_gamma, rrt_star_radius};
/// let gamma = rrt_star_gamma(2, 100.0);
/// let r1 = rrt_star_radius(gamma, 2, 100, 1.0, 1e9);
/// let r2 = rrt_star_radius(gamma, 2, 10_000, 1.0, 1e9);
/// assert!(r2 < r1, "the radius shrinks as the tree grows");
/// assert_eq!(rrt_star_radius(gamma, 2, 100, 1.0, 0.5), 0.5, "but never exceeds the range");
/// ```
pub fn rrt_star_radius(
    gamma: Real,
    dimension: usize,
    n: usize,
    rewire_factor: Real,
    range: Real,
) -> Real {
    let d = dimension.max(1) as Real;
    let n = (n.max(2)) as Real;
    let r = rewire_factor * (gamma / unit_ball_volume(dimension.max(1)) * n.ln() / n).powf(1.0 / d);
    r.min(range)
}

/// The k-nearest constant `e(1 + 1/d)` of RRG and PRM* (Karaman & Frazzoli 2011,
/// Theorems 35 and 40), also BIT*'s (as OMPL's `BITstar`).
pub fn k_rrg(dimension: usize) -> Real {
    E * (1.0 + 1.0 / dimension.max(1) as Real)
}

/// The k-nearest constant `2^{d+1} e (1 + 1/d)` that piano's RRT* uses, the one OMPL's
/// `RRTstar` uses (`calculateRewiringLowerBounds`, OMPL 1.5.2). Karaman & Frazzoli's
/// Theorem 40 states the bound with [`k_rrg`]'s `e(1 + 1/d)`; the larger constant
/// satisfies it too, and measured side by side with OMPL it gives the better costs per
/// second (docs/benchmarks.md). A `rewire_factor` of `1.1 / 2^{d+1}` gives the
/// theorem's constant back.
pub fn k_rrt_star(dimension: usize) -> Real {
    let d = dimension.max(1) as Real;
    2f64.powf(d + 1.0) * E * (1.0 + 1.0 / d)
}

/// `⌈factor · k_constant · log n⌉` neighbours for `n` states (at least 1).
pub fn k_nearest(k_constant: Real, n: usize, factor: Real) -> usize {
    let n = n.max(2) as Real;
    ((factor * k_constant * n.ln()).ceil() as usize).max(1)
}

/// The PRM* radius `f · 2(1 + 1/d)^{1/d} (μ(X_free)/ζ_d)^{1/d} (log n / n)^{1/d}`
/// (Karaman & Frazzoli 2011, Theorem 34), `f` the rewire factor.
pub fn prm_star_radius(dimension: usize, free_measure: Real, n: usize, factor: Real) -> Real {
    let d = dimension.max(1) as Real;
    let n = n.max(2) as Real;
    factor
        * 2.0
        * ((1.0 + 1.0 / d) * free_measure / unit_ball_volume(dimension.max(1))).powf(1.0 / d)
        * (n.ln() / n).powf(1.0 / d)
}

/// The FMT* radius `f · 2(1/d)^{1/d} (μ(X_free)/ζ_d)^{1/d} (log n / n)^{1/d}` (Janson et
/// al. 2015, Theorem 4.1, with `f = 1 + η`).
pub fn fmt_star_radius(dimension: usize, free_measure: Real, n: usize, factor: Real) -> Real {
    let d = dimension.max(1) as Real;
    let n = n.max(2) as Real;
    factor
        * 2.0
        * (free_measure / (d * unit_ball_volume(dimension.max(1)))).powf(1.0 / d)
        * (n.ln() / n).powf(1.0 / d)
}

/// The FMT* neighbour count `⌈(2f)^d (e/d) log n⌉` (OMPL's `FMT`).
pub fn fmt_star_k(dimension: usize, n: usize, factor: Real) -> usize {
    let d = dimension.max(1) as Real;
    let n = n.max(2) as Real;
    (((2.0 * factor).powf(d) * E / d * n.ln()).ceil() as usize).max(1)
}

#[cfg(test)]
mod tests {
    use super::*;
    use piano_cspace::{RealVectorSpace, seeded_rng};
    use std::sync::Arc;

    #[test]
    fn unit_balls_match_the_closed_forms() {
        // ζ_4 = π²/2, ζ_5 = 8π²/15, ζ_6 = π³/6.
        assert!((unit_ball_volume(4) - PI * PI / 2.0).abs() < 1e-12);
        assert!((unit_ball_volume(5) - 8.0 * PI * PI / 15.0).abs() < 1e-12);
        assert!((unit_ball_volume(6) - PI.powi(3) / 6.0).abs() < 1e-12);
    }

    #[test]
    fn the_free_measure_of_a_half_blocked_square_is_about_half() {
        let space = RealVectorSpace::new([0.0, 0.0], [2.0, 2.0]).unwrap();
        let si = SpaceInformation::new(space, Arc::new(|s: &[Real; 2]| s[0] < 1.0));
        let m = estimate_free_measure(&si, 20_000, &mut seeded_rng(3));
        assert!((m - 2.0).abs() < 0.05, "{m}");
    }

    #[test]
    fn the_radius_forms_agree_with_hand_computed_values() {
        // d = 2, μ = 100, n = 1000: (γ/ζ · ln n / n)^{1/2} with γ = 3·100.
        let want = (300.0 / PI * (1000f64).ln() / 1000.0).sqrt();
        assert!(
            (rrt_star_radius(rrt_star_gamma(2, 100.0), 2, 1000, 1.0, 1e9) - want).abs() < 1e-12
        );
        let prm = 2.0 * (1.5f64 * 100.0 / PI).sqrt() * ((1000f64).ln() / 1000.0).sqrt();
        assert!((prm_star_radius(2, 100.0, 1000, 1.0) - prm).abs() < 1e-12);
        assert_eq!(
            k_nearest(k_rrg(2), 1000, 1.0),
            (1.5 * E * (1000f64).ln()).ceil() as usize
        );
        assert_eq!(
            k_nearest(k_rrt_star(2), 1000, 1.0),
            (8.0 * 1.5 * E * (1000f64).ln()).ceil() as usize
        );
    }
}
