//! Exercise 5.2 — the Dubins word LSL.
//!
//! A forward-only car with turning radius 1 goes from `(0, 0)` heading `α` to `(d, 0)`
//! heading `β` (the plane scaled by `1/ρ` and rotated so that the goal lies on the +x
//! axis). The word LSL turns left by `t` on the circle to the start's left, drives
//! straight for `p` along the common outer tangent, and turns left by `q` on the circle to
//! the goal's left.
//!
//! The left circles' centres are `c₀ = (−sin α, cos α)` and `c₁ = (d − sin β, cos β)`. The
//! straight piece is parallel to `c₁ − c₀`, so its length `p` is `|c₁ − c₀|` and its
//! heading `θ` is the angle of `c₁ − c₀`. Then `t = θ − α` and `q = β − θ`, both taken in
//! `[0, 2π)` (a car turning left can only add heading).
//!
//! Return `[t, p, q]`. LSL always exists (return `Some`); when the two circles coincide
//! (`p` tiny) any split of the turn works — take `θ = α`.
//!
//! Run the tests with `cargo test -p piano-exercises --features unsolved -- m05_dubins_lsl`.

/// The normalised lengths `[t, p, q]` of the LSL word from `(0, 0, α)` to `(d, 0, β)`.
pub fn lsl(alpha: f64, beta: f64, d: f64) -> Option<[f64; 3]> {
    // Hint: `f64::rem_euclid(x, std::f64::consts::TAU)` brings an angle into [0, 2π);
    // values a hair below 2π come from rounding a zero turn — treat them as 0.
    todo!("LSL from heading {alpha} to heading {beta} at distance {d}")
}

#[cfg(test)]
mod tests {
    use super::lsl;
    use piano_cspace::Se2;
    use piano_kinodynamic::dubins::{DubinsPath, DubinsWord, word};
    use std::f64::consts::{PI, TAU};

    fn total(l: [f64; 3]) -> f64 {
        l[0] + l[1] + l[2]
    }

    #[test]
    fn straight_ahead_and_a_u_turn() {
        let l = lsl(0.0, 0.0, 4.0).expect("straight ahead is an LSL path");
        assert!((total(l) - 4.0).abs() < 1e-9, "{l:?}");
        // Goal 2 to the left, facing back: half a circle. In normalised coordinates the
        // goal lies on the +x axis at d = 2, the start heading is −π/2 (3π/2), the goal's π/2.
        let l = lsl(1.5 * PI, 0.5 * PI, 2.0).expect("a U-turn to the left is LSL");
        assert!((total(l) - PI).abs() < 1e-9, "{l:?}");
    }

    #[test]
    fn lengths_are_normalised_and_drive_to_the_goal() {
        for i in 0..400 {
            let a = (i as f64 * 0.731).rem_euclid(TAU);
            let b = (i as f64 * 1.377 + 0.2).rem_euclid(TAU);
            let d = 0.1 + (i % 37) as f64 * 0.2;
            let l = lsl(a, b, d).expect("LSL exists for every configuration");
            // The turns are angles in [0, 2π); the straight piece is a length (the distance
            // between the circle centres, up to d + 2), only bounded below.
            assert!(
                (0.0..TAU).contains(&l[0]) && (0.0..TAU).contains(&l[2]),
                "{l:?}"
            );
            assert!(l[1] >= 0.0, "{l:?}");
            // Drive the word from (0, 0, α) with radius 1: it must end at (d, 0, β).
            let p = DubinsPath {
                start: Se2 {
                    x: 0.0,
                    y: 0.0,
                    theta: a,
                },
                word: DubinsWord::LSL,
                lengths: l,
                rho: 1.0,
            };
            let end = p.end();
            let dth = piano_geom::angle_difference(end.theta, b).abs();
            assert!(
                (end.x - d).abs() < 1e-7 && end.y.abs() < 1e-7 && dth < 1e-7,
                "α = {a}, β = {b}, d = {d}: ends at {end:?}"
            );
        }
    }

    #[test]
    fn agrees_with_piano() {
        for i in 0..400 {
            let a = (i as f64 * 2.113).rem_euclid(TAU);
            let b = (i as f64 * 0.517 + 1.0).rem_euclid(TAU);
            let d = (i % 23) as f64 * 0.4 + 0.05;
            let ours = lsl(a, b, d).unwrap();
            let piano = word(DubinsWord::LSL, a, b, d).unwrap();
            assert!(
                (total(ours) - total(piano)).abs() < 1e-7,
                "α = {a}, β = {b}, d = {d}: {ours:?} vs {piano:?}"
            );
        }
    }
}
