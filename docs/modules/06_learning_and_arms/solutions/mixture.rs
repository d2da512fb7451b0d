//! Exercise 6.2 — a learned sampling distribution mixed with uniform sampling.
//!
//! A learned sampler retrieves configurations where solutions of similar problems
//! passed, and draws around them: pick one of the `centres` at random (all equally
//! likely) and add independent Gaussian noise of standard deviation `sigma` to each
//! coordinate. It does so with probability `bias` (λ); otherwise, and always when there
//! are no centres, it draws uniformly from the unit square. Either way the result is
//! clamped into the square. Because the uniform share 1 − λ never vanishes, a planner
//! drawing from this mixture stays probabilistically complete.
//!
//! Fill in `draw_mixture`. Run the tests with
//! `cargo test -p piano-exercises --features unsolved -- m06_mixture`.

use rand::{Rng, RngExt};

/// A standard normal number by the Box–Muller transform (two uniform draws).
pub fn standard_normal(rng: &mut dyn Rng) -> f64 {
    let u1: f64 = 1.0 - rng.random::<f64>(); // in (0, 1]: its logarithm is finite
    let u2: f64 = rng.random::<f64>();
    (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

/// One draw in the unit square: with probability `bias` from the equal-weight mixture
/// of isotropic Gaussians (standard deviation `sigma`) at `centres`, else uniform.
pub fn draw_mixture(centres: &[[f64; 2]], sigma: f64, bias: f64, rng: &mut dyn Rng) -> [f64; 2] {
    if !centres.is_empty() && rng.random::<f64>() < bias {
        let c = centres[rng.random_range(0..centres.len())];
        let x = c[0] + sigma * standard_normal(rng);
        let y = c[1] + sigma * standard_normal(rng);
        [x.clamp(0.0, 1.0), y.clamp(0.0, 1.0)]
    } else {
        [rng.random::<f64>(), rng.random::<f64>()]
    }
}

#[cfg(test)]
mod tests {
    use super::draw_mixture;
    use piano_cspace::seeded_rng;

    const CENTRE: [f64; 2] = [0.2, 0.3];
    const SIGMA: f64 = 0.02;
    const N: usize = 20_000;

    fn near(q: &[f64; 2], radius: f64) -> bool {
        (q[0] - CENTRE[0]).hypot(q[1] - CENTRE[1]) < radius
    }

    fn draws(bias: f64, seed: u64) -> Vec<[f64; 2]> {
        let mut rng = seeded_rng(seed);
        (0..N)
            .map(|_| draw_mixture(&[CENTRE], SIGMA, bias, &mut rng))
            .collect()
    }

    #[test]
    fn every_draw_is_in_the_unit_square() {
        for bias in [0.0, 0.5, 1.0] {
            let mut rng = seeded_rng(4);
            // A centre on the border: half its Gaussian falls outside and is clamped.
            for _ in 0..N {
                let q = draw_mixture(&[[0.0, 1.0]], 0.1, bias, &mut rng);
                assert!(q.iter().all(|x| (0.0..=1.0).contains(x)), "{q:?}");
            }
        }
    }

    #[test]
    fn bias_zero_is_uniform() {
        let q = draws(0.0, 1);
        // A disc of radius 0.05 holds π·0.05² ≈ 0.79 % of uniform draws (157 of 20 000).
        let inside = q.iter().filter(|q| near(q, 0.05)).count();
        assert!((100..220).contains(&inside), "{inside}");
        let mean_x = q.iter().map(|q| q[0]).sum::<f64>() / N as f64;
        assert!((mean_x - 0.5).abs() < 0.01, "{mean_x}");
    }

    #[test]
    fn bias_one_is_the_gaussian() {
        let q = draws(1.0, 2);
        let mean = [0, 1].map(|k| q.iter().map(|q| q[k]).sum::<f64>() / N as f64);
        assert!(
            (mean[0] - CENTRE[0]).abs() < 0.001 && (mean[1] - CENTRE[1]).abs() < 0.001,
            "{mean:?}"
        );
        let var = q.iter().map(|q| (q[0] - mean[0]).powi(2)).sum::<f64>() / N as f64;
        assert!(
            (var.sqrt() / SIGMA - 1.0).abs() < 0.05,
            "std {}",
            var.sqrt()
        );
        // In 2D, P(r < 2σ) = 1 − e^{−2} ≈ 86.5 %.
        let inside = q.iter().filter(|q| near(q, 2.0 * SIGMA)).count() as f64 / N as f64;
        assert!((inside - 0.8647).abs() < 0.015, "{inside}");
    }

    #[test]
    fn bias_half_mixes_the_two() {
        let q = draws(0.5, 3);
        // Half the draws are Gaussian (98.9 % of them within 3σ), half uniform
        // (π·0.06² ≈ 1.1 % of them within 3σ): about 50.0 % in all.
        let inside = q.iter().filter(|q| near(q, 3.0 * SIGMA)).count() as f64 / N as f64;
        let expected = 0.5 * (1.0 - (-4.5f64).exp()) + 0.5 * std::f64::consts::PI * 0.06 * 0.06;
        assert!((inside - expected).abs() < 0.02, "{inside} vs {expected}");
    }

    #[test]
    fn no_centres_means_uniform() {
        let mut rng = seeded_rng(5);
        let q: Vec<[f64; 2]> = (0..N)
            .map(|_| draw_mixture(&[], SIGMA, 1.0, &mut rng))
            .collect();
        let mean_y = q.iter().map(|q| q[1]).sum::<f64>() / N as f64;
        assert!((mean_y - 0.5).abs() < 0.01, "{mean_y}");
    }
}
