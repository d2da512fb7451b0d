//! Exercise 5.2 — the Dubins word LSL (reference solution).
//!
//! See `../exercises/dubins_lsl.rs` for the task.

use std::f64::consts::TAU;

fn mod2pi(x: f64) -> f64 {
    let v = x.rem_euclid(TAU);
    if v > TAU - 1e-9 { 0.0 } else { v }
}

/// The normalised lengths `[t, p, q]` of the LSL word from `(0, 0, α)` to `(d, 0, β)`.
pub fn lsl(alpha: f64, beta: f64, d: f64) -> Option<[f64; 3]> {
    let (c0x, c0y) = (-alpha.sin(), alpha.cos());
    let (c1x, c1y) = (d - beta.sin(), beta.cos());
    let (dx, dy) = (c1x - c0x, c1y - c0y);
    let p = dx.hypot(dy);
    let theta = if p < 1e-9 { alpha } else { dy.atan2(dx) };
    Some([mod2pi(theta - alpha), p, mod2pi(beta - theta)])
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
