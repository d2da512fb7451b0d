//! Exercise 1.1 — distance on the circle.
//!
//! Two headings `a` and `b` (radians, any real numbers) are points on the circle SO(2).
//! Their distance is the length of the *shorter* arc between them: it is never more
//! than π, and 179° and −179° are 2° apart, not 358°.
//!
//! Fill in `so2_distance`. Run the tests with
//! `cargo test -p piano-exercises --features unsolved -- m01_so2_distance`.

/// The length of the shorter arc between headings `a` and `b`, in `[0, π]`.
pub fn so2_distance(a: f64, b: f64) -> f64 {
    // Hint: reduce the difference `b - a` into [-π, π) with `rem_euclid`, then take
    // its absolute value.
    todo!("the shorter arc between {a} and {b}")
}

#[cfg(test)]
mod tests {
    use super::so2_distance;
    use piano_cspace::{SO2Space, StateSpace};
    use std::f64::consts::PI;

    #[test]
    fn across_the_seam() {
        let d = so2_distance(179f64.to_radians(), (-179f64).to_radians());
        assert!((d - 2f64.to_radians()).abs() < 1e-9, "got {d}");
    }

    #[test]
    fn opposite_headings_are_pi_apart() {
        assert!((so2_distance(0.0, PI) - PI).abs() < 1e-9);
        assert!((so2_distance(-PI / 2.0, PI / 2.0) - PI).abs() < 1e-9);
    }

    #[test]
    fn angles_beyond_one_turn() {
        assert!(so2_distance(0.0, 4.0 * PI).abs() < 1e-9);
        assert!((so2_distance(10.0, -10.0) - SO2Space.distance(&10.0, &-10.0)).abs() < 1e-9);
    }

    #[test]
    fn agrees_with_piano_on_a_grid() {
        for i in -20..=20 {
            for j in -20..=20 {
                let (a, b) = (i as f64 * 0.37, j as f64 * 0.41);
                let want = SO2Space.distance(&piano_geom::wrap_angle(a), &piano_geom::wrap_angle(b));
                let got = so2_distance(a, b);
                assert!((got - want).abs() < 1e-9, "a = {a}, b = {b}: got {got}, want {want}");
            }
        }
    }
}
