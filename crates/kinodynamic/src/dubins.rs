//! Dubins paths: the shortest paths of a car that only drives forward and turns with a
//! radius of at least `ρ`.
//!
//! Dubins (1957) proved that a shortest path is one of six *words* of at most three
//! pieces, each a left turn (L), right turn (R) at the minimum radius, or straight (S):
//! `LSL, RSR, LSR, RSL, RLR, LRL`. Each word has a closed-form solution (Shkel &
//! Lumelsky 2001) in normalised coordinates: scale the plane by `1/ρ`, put the start at
//! the origin and the goal on the +x axis at distance `d`, and let `α`, `β` be the start
//! and goal headings relative to that axis. [`word`] solves one word, [`shortest`] tries
//! them all.
//!
//! [`DubinsSpace`] is the SE(2) state space whose distance is the Dubins length and whose
//! interpolation follows the Dubins path (the [`CurvatureSpace`] of the [`Dubins`] family), so the geometric planners of piano-sampling
//! (RRT, PRM, …) plan for a forward-only car unchanged. The Dubins length is a
//! *quasi-metric*: `d(a, b) ≠ d(b, a)` in general (driving into a parking space and out of
//! it are different manoeuvres), so bidirectional planners, which traverse the goal
//! tree's motions backwards, return paths that are not drivable forward.
//!
//! # References
//! L. E. Dubins, "On curves of minimal length with a constraint on average curvature",
//! American Journal of Mathematics 79, 1957. A. M. Shkel and V. Lumelsky, "Classification
//! of the Dubins set", Robotics and Autonomous Systems 34, 2001.

use crate::curvature::{CurvaturePath, CurvatureSpace, Dubins};
use piano_cspace::{Real, Se2};
use std::f64::consts::TAU;

/// The kind of one piece of a path.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize)]
pub enum Piece {
    /// A left turn at the minimum radius.
    L,
    /// Straight ahead.
    S,
    /// A right turn at the minimum radius.
    R,
}

/// The six Dubins words.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize)]
pub enum DubinsWord {
    /// Left, straight, left.
    LSL,
    /// Right, straight, right.
    RSR,
    /// Left, straight, right.
    LSR,
    /// Right, straight, left.
    RSL,
    /// Right, left, right.
    RLR,
    /// Left, right, left.
    LRL,
}

impl DubinsWord {
    /// All six words.
    pub const ALL: [DubinsWord; 6] = [
        DubinsWord::LSL,
        DubinsWord::RSR,
        DubinsWord::LSR,
        DubinsWord::RSL,
        DubinsWord::RLR,
        DubinsWord::LRL,
    ];

    /// The pieces of the word.
    pub fn pieces(self) -> [Piece; 3] {
        use Piece::*;
        match self {
            DubinsWord::LSL => [L, S, L],
            DubinsWord::RSR => [R, S, R],
            DubinsWord::LSR => [L, S, R],
            DubinsWord::RSL => [R, S, L],
            DubinsWord::RLR => [R, L, R],
            DubinsWord::LRL => [L, R, L],
        }
    }
}

/// Tolerance of the normalised formulas: tiny negative squares and angles just below a
/// full turn, which rounding produces near degenerate configurations, count as zero.
const EPS: Real = 1e-8;

/// Normalised lengths closer than this are a tie in [`shortest`] (the earlier word wins).
pub const TIE: Real = 1e-9;

/// Below this distance between the circle centres of LSL/RSR the two circles coincide.
const DEGENERATE: Real = 1e-6;

/// An angle in `[0, 2π)`, with values within `EPS` below `2π` (rounding of a zero turn)
/// taken as 0.
#[inline]
pub(crate) fn mod2pi(x: Real) -> Real {
    let v = x.rem_euclid(TAU);
    if v > TAU - EPS { 0.0 } else { v }
}

/// The square root of a quantity that is a square up to rounding (`None` if clearly
/// negative).
#[inline]
fn sqrt_tol(x: Real) -> Option<Real> {
    if x < -EPS {
        None
    } else {
        Some(x.max(0.0).sqrt())
    }
}

/// The normalised lengths `(t, p, q)` of one word from `(0, 0, α)` to `(d, 0, β)` with unit
/// turning radius: turn angles for turns, the length for the straight piece; `None` when
/// the word cannot connect the two.
///
/// # Example
/// ```
/// use piano_kinodynamic::dubins::{word, DubinsWord};
/// // Straight ahead: LSL with no turns.
/// let [t, p, q] = word(DubinsWord::LSL, 0.0, 0.0, 3.0).unwrap();
/// assert!(t.abs() < 1e-12 && (p - 3.0).abs() < 1e-12 && q.abs() < 1e-12);
/// ```
pub fn word(w: DubinsWord, alpha: Real, beta: Real, d: Real) -> Option<[Real; 3]> {
    let (sa, ca) = alpha.sin_cos();
    let (sb, cb) = beta.sin_cos();
    let cab = (alpha - beta).cos();
    match w {
        DubinsWord::LSL => {
            // p² = 2 + d² − 2cos(α − β) + 2d(sin α − sin β) is the squared length of
            // (d + sin α − sin β, cos β − cos α), the vector between the circle centres.
            let (nx, ny) = (d + sa - sb, cb - ca);
            let p = nx.hypot(ny);
            // Coinciding circles: one turn, and the tangent direction is undefined.
            let th = if p < DEGENERATE { alpha } else { ny.atan2(nx) };
            Some([mod2pi(th - alpha), p, mod2pi(beta - th)])
        }
        DubinsWord::RSR => {
            let (nx, ny) = (d - sa + sb, ca - cb);
            let p = nx.hypot(ny);
            let th = if p < DEGENERATE { alpha } else { ny.atan2(nx) };
            Some([mod2pi(alpha - th), p, mod2pi(th - beta)])
        }
        DubinsWord::LSR => {
            let p = sqrt_tol(-2.0 + d * d + 2.0 * cab + 2.0 * d * (sa + sb))?;
            let th = (-ca - cb).atan2(d + sa + sb) - (-2.0_f64).atan2(p);
            Some([mod2pi(th - alpha), p, mod2pi(th - beta)])
        }
        DubinsWord::RSL => {
            let p = sqrt_tol(-2.0 + d * d + 2.0 * cab - 2.0 * d * (sa + sb))?;
            let th = (ca + cb).atan2(d - sa - sb) - 2.0_f64.atan2(p);
            Some([mod2pi(alpha - th), p, mod2pi(beta - th)])
        }
        DubinsWord::RLR => {
            let c = (6.0 - d * d + 2.0 * cab + 2.0 * d * (sa - sb)) / 8.0;
            if c.abs() > 1.0 + EPS {
                return None;
            }
            let p = mod2pi(TAU - c.clamp(-1.0, 1.0).acos());
            let th = (ca - cb).atan2(d - sa + sb);
            let t = mod2pi(alpha - th + 0.5 * p);
            Some([t, p, mod2pi(alpha - beta - t + p)])
        }
        DubinsWord::LRL => {
            let c = (6.0 - d * d + 2.0 * cab + 2.0 * d * (sb - sa)) / 8.0;
            if c.abs() > 1.0 + EPS {
                return None;
            }
            let p = mod2pi(TAU - c.clamp(-1.0, 1.0).acos());
            let th = (ca - cb).atan2(d + sa - sb);
            let t = mod2pi(-alpha - th + 0.5 * p);
            Some([t, p, mod2pi(beta - alpha - t + p)])
        }
    }
}

/// A Dubins path: a word, its three normalised lengths and the radius.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DubinsPath {
    /// The start pose.
    pub start: Se2,
    /// The word.
    pub word: DubinsWord,
    /// The normalised lengths (turn angles in radians; the straight piece in units of ρ).
    pub lengths: [Real; 3],
    /// The turning radius.
    pub rho: Real,
}

impl DubinsPath {
    /// The path's length, `ρ·(t + p + q)`.
    pub fn length(&self) -> Real {
        self.rho * (self.lengths[0] + self.lengths[1] + self.lengths[2])
    }

    /// The pose after driving `s ∈ [0, length]` along the path.
    pub fn sample(&self, s: Real) -> Se2 {
        let mut rest = (s / self.rho).max(0.0);
        let mut q = self.start;
        for (piece, &len) in self.word.pieces().iter().zip(&self.lengths) {
            let l = rest.min(len);
            q = advance(&q, *piece, l, self.rho);
            rest -= l;
            if rest <= 0.0 {
                break;
            }
        }
        q
    }

    /// The pose at the end of the path.
    pub fn end(&self) -> Se2 {
        let mut q = self.start;
        for (piece, &len) in self.word.pieces().iter().zip(&self.lengths) {
            q = advance(&q, *piece, len, self.rho);
        }
        q
    }
}

/// Drives `l` (normalised, signed: negative is backwards) along one piece from `q`.
#[inline]
pub(crate) fn advance(q: &Se2, piece: Piece, l: Real, rho: Real) -> Se2 {
    let (s, c) = q.theta.sin_cos();
    match piece {
        Piece::S => Se2::new(q.x + rho * l * c, q.y + rho * l * s, q.theta),
        Piece::L => {
            let (s1, c1) = (q.theta + l).sin_cos();
            Se2::new(q.x + rho * (s1 - s), q.y - rho * (c1 - c), q.theta + l)
        }
        Piece::R => {
            let (s1, c1) = (q.theta - l).sin_cos();
            Se2::new(q.x - rho * (s1 - s), q.y + rho * (c1 - c), q.theta - l)
        }
    }
}

/// The shortest Dubins path from `from` to `to` with turning radius `rho`.
///
/// Ties go to the word listed first in [`DubinsWord::ALL`]; lengths within [`TIE`] of each
/// other count as tied. Without that margin the word would be decided by rounding where
/// several words describe one path (a right U-turn is RSR with empty S and last R pieces,
/// but also LSR with empty L and S pieces).
///
/// # Complexity
/// Six closed-form evaluations.
pub fn shortest(from: &Se2, to: &Se2, rho: Real) -> DubinsPath {
    let (dx, dy) = (to.x - from.x, to.y - from.y);
    let d = (dx * dx + dy * dy).sqrt() / rho;
    let phi = if d > 0.0 { dy.atan2(dx) } else { 0.0 };
    let alpha = mod2pi(from.theta - phi);
    let beta = mod2pi(to.theta - phi);
    let mut best: Option<(DubinsWord, [Real; 3], Real)> = None;
    for w in DubinsWord::ALL {
        if let Some(l) = word(w, alpha, beta, d) {
            let total = l[0] + l[1] + l[2];
            if best.is_none_or(|b| total < b.2 - TIE) {
                best = Some((w, l, total));
            }
        }
    }
    let (word, lengths, _) = best.expect("LSL or RSR always exists");
    DubinsPath {
        start: *from,
        word,
        lengths,
        rho,
    }
}

/// SE(2) with the Dubins length as its distance and Dubins paths as its motions: the
/// curvature-constrained space over the [`Dubins`] family.
///
/// # Example
/// ```
/// use piano_kinodynamic::DubinsSpace;
/// use piano_cspace::{Se2, StateSpace};
/// let space = DubinsSpace::new([-10.0; 2], [10.0; 2], 1.0).unwrap();
/// // A U-turn to the left: half a circle of radius 1.
/// let d = space.distance(&Se2::new(0.0, 0.0, 0.0), &Se2::new(0.0, 2.0, std::f64::consts::PI));
/// assert!((d - std::f64::consts::PI).abs() < 1e-9);
/// ```
pub type DubinsSpace = CurvatureSpace<Dubins>;

impl CurvaturePath for DubinsPath {
    fn length(&self) -> Real {
        DubinsPath::length(self)
    }
    fn sample(&self, s: Real) -> Se2 {
        DubinsPath::sample(self, s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use piano_cspace::seeded_rng;
    use rand::RngExt;
    use std::f64::consts::PI;

    fn close(a: &Se2, b: &Se2) -> bool {
        (a.x - b.x).abs() < 1e-7
            && (a.y - b.y).abs() < 1e-7
            && piano_geom::angle_difference(a.theta, b.theta).abs() < 1e-7
    }

    #[test]
    fn every_word_that_exists_ends_at_the_goal() {
        let mut rng = seeded_rng(11);
        let mut counts = [0usize; 6];
        for _ in 0..4000 {
            let a = Se2::new(
                rng.random_range(-5.0..5.0),
                rng.random_range(-5.0..5.0),
                rng.random_range(-PI..PI),
            );
            let b = Se2::new(
                rng.random_range(-5.0..5.0),
                rng.random_range(-5.0..5.0),
                rng.random_range(-PI..PI),
            );
            let rho = rng.random_range(0.3..2.0);
            let (dx, dy) = (b.x - a.x, b.y - a.y);
            let d = (dx * dx + dy * dy).sqrt() / rho;
            let phi = dy.atan2(dx);
            for (k, w) in DubinsWord::ALL.iter().enumerate() {
                if let Some(lengths) = word(*w, mod2pi(a.theta - phi), mod2pi(b.theta - phi), d) {
                    counts[k] += 1;
                    let p = DubinsPath {
                        start: a,
                        word: *w,
                        lengths,
                        rho,
                    };
                    assert!(
                        close(&p.end(), &b),
                        "{w:?} from {a:?} to {b:?}: ends at {:?}",
                        p.end()
                    );
                }
            }
        }
        assert!(
            counts.iter().all(|&c| c > 100),
            "every word occurs: {counts:?}"
        );
    }

    #[test]
    fn closed_form_cases() {
        let rho = 2.0;
        let o = Se2::new(0.0, 0.0, 0.0);
        // Straight ahead.
        assert!((shortest(&o, &Se2::new(7.0, 0.0, 0.0), rho).length() - 7.0).abs() < 1e-9);
        // A quarter turn to the left: ρπ/2.
        let p = shortest(&o, &Se2::new(rho, rho, PI / 2.0), rho);
        assert!((p.length() - rho * PI / 2.0).abs() < 1e-9, "{p:?}");
        // A U-turn to the right: ρπ.
        let p = shortest(&o, &Se2::new(0.0, -2.0 * rho, PI), rho);
        assert!((p.length() - rho * PI).abs() < 1e-9, "{p:?}");
        assert_eq!(p.word, DubinsWord::RSR, "{p:?}");
        // Halfway it is ρ to the right of the start (x = ρ, y = −ρ), heading down: the
        // turn goes right, whatever the word is called.
        let mid = p.sample(0.5 * p.length());
        assert!(close(&mid, &Se2::new(rho, -rho, -PI / 2.0)), "{mid:?}");
        // Back to the start pose: nothing to do.
        assert!(shortest(&o, &o, rho).length() < 1e-9);
        // A state just behind the start: a full loop is needed (2πρ plus the gap).
        let p = shortest(&o, &Se2::new(-1e-3, 0.0, 0.0), rho);
        assert!(p.length() > TAU * rho - 1e-2, "{p:?}");
    }
}
