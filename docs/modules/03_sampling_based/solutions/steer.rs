//! Exercise 3.1 — the steering step of RRT.
//!
//! Every tree planner grows by one bounded step: from the tree's nearest state `from`
//! towards a sample `towards`, at most `range` far. When the sample is within `range` the
//! step reaches it; otherwise it stops `range` along the way — and "along the way" means
//! along the space's own interpolation, so that headings turn the short way round.
//!
//! Reference solution.

use piano_cspace::StateSpace;

/// The state at most `range` from `from` on the way to `towards`.
pub fn steer<S: StateSpace>(space: &S, from: &S::State, towards: &S::State, range: f64) -> S::State {
    let d = space.distance(from, towards);
    if d <= range { towards.clone() } else { space.interpolate(from, towards, range / d) }
}

#[cfg(test)]
mod tests {
    use super::steer;
    use piano_cspace::{RealVectorSpace, SE2Space, Se2, StateSpace, seeded_rng};

    #[test]
    fn a_near_target_is_reached() {
        let plane = RealVectorSpace::new([0.0; 2], [10.0; 2]).unwrap();
        assert_eq!(steer(&plane, &[1.0, 1.0], &[2.0, 1.0], 3.0), [2.0, 1.0]);
    }

    #[test]
    fn a_far_target_is_approached_by_range() {
        let plane = RealVectorSpace::new([0.0; 2], [10.0; 2]).unwrap();
        let s = steer(&plane, &[0.0, 0.0], &[6.0, 8.0], 5.0);
        assert!((s[0] - 3.0).abs() < 1e-12 && (s[1] - 4.0).abs() < 1e-12, "{s:?}");
    }

    #[test]
    fn headings_turn_the_short_way() {
        let se2 = SE2Space::new([-5.0; 2], [5.0; 2]);
        let from = Se2::new(0.0, 0.0, 3.0);
        let to = Se2::new(0.0, 0.0, -3.0);
        // 2π − 6 ≈ 0.283 rad, weighted 0.5: the whole motion is 0.1416 long.
        let s = steer(&se2, &from, &to, 0.07);
        assert!((se2.distance(&from, &s) - 0.07).abs() < 1e-9);
        assert!(s.theta.abs() > 3.0, "turned the long way: {s:?}");
    }

    #[test]
    fn property_on_random_states() {
        let se2 = SE2Space::new([-5.0; 2], [5.0; 2]);
        let mut rng = seeded_rng(5);
        for _ in 0..500 {
            let a = se2.sample_uniform(&mut rng);
            let b = se2.sample_uniform(&mut rng);
            let range = 2.0;
            let s = steer(&se2, &a, &b, range);
            let d = se2.distance(&a, &b);
            assert!(se2.distance(&a, &s) <= range.min(d) + 1e-9);
            // On the way: from a via s to b is no longer than a to b.
            assert!((se2.distance(&a, &s) + se2.distance(&s, &b) - d).abs() < 1e-9);
        }
    }
}
