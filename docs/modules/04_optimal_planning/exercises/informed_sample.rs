//! Exercise 4.3 — sampling the informed set directly.
//!
//! Once Informed RRT* has a solution of length `c_best`, only states `x` with
//! `‖x − x_start‖ + ‖x − x_goal‖ ≤ c_best` can improve it: in the plane, an ellipse with
//! foci at the start and the goal (in `d` dimensions a prolate hyperspheroid). Rejection
//! sampling from the whole space wastes almost every draw once the ellipse is thin;
//! Gammell et al. (2014) sample it directly:
//!
//! 1. draw `u` uniformly from the unit disc (not by `(cos θ, sin θ)·ρ` with `ρ` uniform,
//!    which crowds the centre: take `ρ = √v` for `v` uniform in `[0, 1)`);
//! 2. stretch it: `x = (r₁ u₁, r₂ u₂)` with the transverse radius `r₁ = c_best / 2` and
//!    the conjugate radius `r₂ = √(c_best² − c_min²) / 2`, `c_min = ‖x_goal − x_start‖`;
//! 3. rotate the first axis onto the direction from start to goal and move the centre
//!    to the midpoint of start and goal.
//!
//! Run the tests with `cargo test -p piano-exercises --features unsolved -- m04_informed_sample`.

use rand::{Rng, RngExt};

/// A uniform sample of the ellipse `{x : ‖x − start‖ + ‖x − goal‖ ≤ c_best}`
/// (`c_best` at least the distance from start to goal).
pub fn sample_informed<R: Rng + ?Sized>(
    start: [f64; 2],
    goal: [f64; 2],
    c_best: f64,
    rng: &mut R,
) -> [f64; 2] {
    // Hint: `rng.random::<f64>()` is uniform in [0, 1); the rotation's first column is
    // the unit vector from start to goal.
    let _ = (start, goal, c_best, rng.random::<f64>());
    todo!("unit disc, stretch, rotate, translate")
}

#[cfg(test)]
mod tests {
    use super::sample_informed;
    use piano_cspace::seeded_rng;

    fn dist(a: [f64; 2], b: [f64; 2]) -> f64 {
        ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt()
    }

    const START: [f64; 2] = [1.0, 2.0];
    const GOAL: [f64; 2] = [7.0, 10.0]; // 10 away from the start

    #[test]
    fn every_sample_can_improve_the_solution() {
        let mut rng = seeded_rng(1);
        for c_best in [10.0, 10.5, 12.0, 30.0] {
            for _ in 0..5000 {
                let x = sample_informed(START, GOAL, c_best, &mut rng);
                assert!(
                    dist(x, START) + dist(x, GOAL) <= c_best + 1e-9,
                    "{x:?} at {c_best}"
                );
            }
        }
    }

    #[test]
    fn the_ellipse_is_filled_uniformly() {
        // For a uniform sample, the "size" s(x) = (‖x − start‖ + ‖x − goal‖ − c_min) /
        // (c_best − c_min) is not uniform, but the share inside the ellipse of the same
        // foci and a smaller c equals the ratio of the areas r₁r₂ (= πab / πAB).
        let (c_min, c_best) = (10.0f64, 14.0f64);
        let area = |c: f64| c / 2.0 * (c * c - c_min * c_min).sqrt() / 2.0;
        let mut rng = seeded_rng(2);
        let n = 40_000;
        let xs: Vec<[f64; 2]> = (0..n)
            .map(|_| sample_informed(START, GOAL, c_best, &mut rng))
            .collect();
        for c in [11.0, 12.0, 13.0] {
            let share = xs
                .iter()
                .filter(|&&x| dist(x, START) + dist(x, GOAL) <= c)
                .count() as f64
                / n as f64;
            let want = area(c) / area(c_best);
            assert!((share - want).abs() < 0.01, "c = {c}: {share} vs {want}");
        }
        // Both sides of the start-goal line, equally.
        let left = xs
            .iter()
            .filter(|x| {
                (GOAL[0] - START[0]) * (x[1] - START[1]) - (GOAL[1] - START[1]) * (x[0] - START[0])
                    > 0.0
            })
            .count() as f64
            / n as f64;
        assert!((left - 0.5).abs() < 0.01, "{left}");
        // The mean is the midpoint of start and goal.
        let mean = [
            xs.iter().map(|x| x[0]).sum::<f64>() / n as f64,
            xs.iter().map(|x| x[1]).sum::<f64>() / n as f64,
        ];
        assert!(dist(mean, [4.0, 6.0]) < 0.05, "{mean:?}");
    }

    #[test]
    fn the_ellipse_is_long_along_the_start_goal_line() {
        // The farthest samples from the centre reach almost c_best / 2 = 6 along the axis
        // but only √(144 − 100)/2 ≈ 3.32 across it.
        let mut rng = seeded_rng(3);
        let (mut along, mut across) = (0.0f64, 0.0f64);
        for _ in 0..20_000 {
            let x = sample_informed(START, GOAL, 12.0, &mut rng);
            let (u, v) = (x[0] - 4.0, x[1] - 6.0);
            along = along.max((u * 0.6 + v * 0.8).abs());
            across = across.max((-u * 0.8 + v * 0.6).abs());
        }
        assert!(along > 5.9 && along <= 6.0 + 1e-9, "{along}");
        assert!(
            across > 3.25 && across <= 44f64.sqrt() / 2.0 + 1e-9,
            "{across}"
        );
    }
}
