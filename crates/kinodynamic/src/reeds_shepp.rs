//! Reeds–Shepp paths: the shortest paths of a car that drives forward and backward and
//! turns with a radius of at least `ρ`.
//!
//! Reeds and Shepp (1990) showed that a shortest path is one of 48 words of at most five
//! pieces (turns at the minimum radius and straight pieces, each driven forward `+` or
//! backward `−`, with at most two reversals `|`). The words come in eight families, each
//! with a closed-form solution for a goal `(x, y, φ)` given in the start's frame with unit
//! radius:
//!
//! | family | word (paper's formula) | variants |
//! |---|---|---|
//! | CSC, same turns | `L+S+L+` (8.1) | 4 |
//! | CSC, opposite turns | `L+S+R+` (8.2) | 4 |
//! | C\|C\|C, C\|CC, CC\|C | `L+R−L` (8.3) | 8 |
//! | CC\|CC | `L+R+L−R−` (8.7) | 4 |
//! | C\|CC\|C | `L+R−L−R+` (8.8) | 4 |
//! | C\|C(π/2)SC, CSC(π/2)\|C | `L+R−(π/2)S−L−` (8.9) | 8 |
//! | the same with opposite last turn | `L+R−(π/2)S−R−` (8.10) | 8 |
//! | C\|C(π/2)SC(π/2)\|C | `L+R−(π/2)S−L−(π/2)R+` (8.11) | 4 |
//!
//! Each base formula yields its variants by three symmetries of the problem: *time flip*
//! (solve for `(−x, y, −φ)`, drive every piece the other way), *reflection* (solve for
//! `(x, −y, −φ)`, swap left and right) and, for the asymmetric families, *backwards*
//! (solve for the start seen from the goal, reverse the order of the pieces). That gives
//! the 44 candidates above, which cover the 48 words of the paper (some words arise from
//! two families); [`shortest`] evaluates them all.
//!
//! [`ReedsSheppSpace`] is SE(2) with the Reeds–Shepp length as distance — a true metric
//! (symmetric: any path can be driven in reverse) — and Reeds–Shepp paths as motions (the
//! [`CurvatureSpace`] of the [`ReedsShepp`] family).
//!
//! # References
//! J. A. Reeds and L. A. Shepp, "Optimal paths for a car that goes both forwards and
//! backwards", Pacific Journal of Mathematics 145(2), 1990.

use crate::curvature::{CurvaturePath, CurvatureSpace, ReedsShepp};
use crate::dubins::{Piece, advance};
use piano_cspace::{Real, Se2};
use std::f64::consts::{FRAC_PI_2, PI, TAU};

const ZERO: Real = 1e-10;

/// An angle in `[−π, π]`: Reeds–Shepp pieces are signed, so turns are kept short.
#[inline]
fn m(x: Real) -> Real {
    let v = x % TAU;
    if v < -PI {
        v + TAU
    } else if v > PI {
        v - TAU
    } else {
        v
    }
}

#[inline]
fn polar(x: Real, y: Real) -> (Real, Real) {
    ((x * x + y * y).sqrt(), y.atan2(x))
}

/// A Reeds–Shepp word: up to five pieces with signed normalised lengths (turn angles or
/// straight lengths in units of ρ; negative means backwards).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Word {
    /// The pieces (only the first `len` are used).
    pub pieces: [(Piece, Real); 5],
    /// How many pieces.
    pub len: usize,
}

impl Word {
    fn new(p: &[(Piece, Real)]) -> Self {
        let mut pieces = [(Piece::S, 0.0); 5];
        pieces[..p.len()].copy_from_slice(p);
        Self {
            pieces,
            len: p.len(),
        }
    }

    /// The used pieces.
    pub fn pieces(&self) -> &[(Piece, Real)] {
        &self.pieces[..self.len]
    }

    /// The normalised length `Σ |lᵢ|`.
    pub fn length(&self) -> Real {
        self.pieces().iter().map(|p| p.1.abs()).sum()
    }

    fn time_flipped(mut self) -> Self {
        for p in &mut self.pieces[..self.len] {
            p.1 = -p.1;
        }
        self
    }

    fn reflected(mut self) -> Self {
        for p in &mut self.pieces[..self.len] {
            p.0 = match p.0 {
                Piece::L => Piece::R,
                Piece::R => Piece::L,
                Piece::S => Piece::S,
            };
        }
        self
    }

    fn reversed(mut self) -> Self {
        self.pieces[..self.len].reverse();
        self
    }
}

use Piece::{L, R, S};

/// The partner angles of the CC|CC and C|CC|C families (the paper's τ and ω).
fn tau_omega(u: Real, v: Real, xi: Real, eta: Real, phi: Real) -> (Real, Real) {
    let delta = m(u - v);
    let a = u.sin() - delta.sin();
    let b = u.cos() - delta.cos() - 1.0;
    let t1 = (eta * a - xi * b).atan2(xi * a + eta * b);
    let t2 = 2.0 * (delta.cos() - v.cos() - u.cos()) + 3.0;
    let tau = if t2 < 0.0 { m(t1 + PI) } else { m(t1) };
    (tau, m(tau - u + v - phi))
}

/// 8.1: `L+ S+ L+`.
fn lp_sp_lp(x: Real, y: Real, phi: Real) -> Option<Word> {
    let (u, t) = polar(x - phi.sin(), y - 1.0 + phi.cos());
    if t < -ZERO {
        return None;
    }
    let v = m(phi - t);
    (v >= -ZERO).then(|| Word::new(&[(L, t), (S, u), (L, v)]))
}

/// 8.2: `L+ S+ R+`.
fn lp_sp_rp(x: Real, y: Real, phi: Real) -> Option<Word> {
    let (u1, t1) = polar(x + phi.sin(), y - 1.0 - phi.cos());
    let u1 = u1 * u1;
    if u1 < 4.0 {
        return None;
    }
    let u = (u1 - 4.0).sqrt();
    let t = m(t1 + 2.0_f64.atan2(u));
    let v = m(t - phi);
    (t >= -ZERO && v >= -ZERO).then(|| Word::new(&[(L, t), (S, u), (R, v)]))
}

/// 8.3: `L+ R− L`.
fn lp_rm_l(x: Real, y: Real, phi: Real) -> Option<Word> {
    let (u1, theta) = polar(x - phi.sin(), y - 1.0 + phi.cos());
    if u1 > 4.0 {
        return None;
    }
    let u = -2.0 * (0.25 * u1).asin();
    let t = m(theta + 0.5 * u + PI);
    let v = m(phi - t + u);
    (t >= -ZERO && u <= ZERO).then(|| Word::new(&[(L, t), (R, u), (L, v)]))
}

/// 8.7: `L+ R+ L− R−` (CC|CC).
fn lp_rup_lum_rm(x: Real, y: Real, phi: Real) -> Option<Word> {
    let (xi, eta) = (x + phi.sin(), y - 1.0 - phi.cos());
    let rho = 0.25 * (2.0 + (xi * xi + eta * eta).sqrt());
    if rho > 1.0 {
        return None;
    }
    let u = rho.acos();
    let (t, v) = tau_omega(u, -u, xi, eta, phi);
    (t >= -ZERO && v <= ZERO).then(|| Word::new(&[(L, t), (R, u), (L, -u), (R, v)]))
}

/// 8.8: `L+ R− L− R+` (C|CC|C).
fn lp_rum_lum_rp(x: Real, y: Real, phi: Real) -> Option<Word> {
    let (xi, eta) = (x + phi.sin(), y - 1.0 - phi.cos());
    let rho = (20.0 - xi * xi - eta * eta) / 16.0;
    if !(0.0..=1.0).contains(&rho) {
        return None;
    }
    let u = -rho.acos();
    if u < -FRAC_PI_2 {
        return None;
    }
    let (t, v) = tau_omega(u, u, xi, eta, phi);
    (t >= -ZERO && v >= -ZERO).then(|| Word::new(&[(L, t), (R, u), (L, u), (R, v)]))
}

/// 8.9: `L+ R−(π/2) S− L−`.
fn lp_rm_sm_lm(x: Real, y: Real, phi: Real) -> Option<Word> {
    let (r, theta) = polar(x - phi.sin(), y - 1.0 + phi.cos());
    if r < 2.0 {
        return None;
    }
    let s = (r * r - 4.0).sqrt();
    let u = 2.0 - s;
    let t = m(theta + s.atan2(-2.0));
    let v = m(phi - FRAC_PI_2 - t);
    (t >= -ZERO && u <= ZERO && v <= ZERO)
        .then(|| Word::new(&[(L, t), (R, -FRAC_PI_2), (S, u), (L, v)]))
}

/// 8.10: `L+ R−(π/2) S− R−`.
fn lp_rm_sm_rm(x: Real, y: Real, phi: Real) -> Option<Word> {
    let (xi, eta) = (x + phi.sin(), y - 1.0 - phi.cos());
    let (r, theta) = polar(-eta, xi);
    if r < 2.0 {
        return None;
    }
    let t = theta;
    let u = 2.0 - r;
    let v = m(t + FRAC_PI_2 - phi);
    (t >= -ZERO && u <= ZERO && v <= ZERO)
        .then(|| Word::new(&[(L, t), (R, -FRAC_PI_2), (S, u), (R, v)]))
}

/// 8.11: `L+ R−(π/2) S− L−(π/2) R+`.
fn lp_rm_s_lm_rp(x: Real, y: Real, phi: Real) -> Option<Word> {
    let (xi, eta) = (x + phi.sin(), y - 1.0 - phi.cos());
    let (r, _) = polar(xi, eta);
    if r < 2.0 {
        return None;
    }
    let u = 4.0 - (r * r - 4.0).sqrt();
    if u > ZERO {
        return None;
    }
    let t = m(((4.0 - u) * xi - 2.0 * eta).atan2(-2.0 * xi + (u - 4.0) * eta));
    let v = m(t - phi);
    (t >= -ZERO && v >= -ZERO)
        .then(|| Word::new(&[(L, t), (R, -FRAC_PI_2), (S, u), (L, -FRAC_PI_2), (R, v)]))
}

type Family = fn(Real, Real, Real) -> Option<Word>;

/// The eight families, and whether each also needs its backwards variants.
const FAMILIES: [(Family, bool); 8] = [
    (lp_sp_lp, false),
    (lp_sp_rp, false),
    (lp_rm_l, true),
    (lp_rup_lum_rm, false),
    (lp_rum_lum_rp, false),
    (lp_rm_sm_lm, true),
    (lp_rm_sm_rm, true),
    (lp_rm_s_lm_rp, false),
];

/// Calls `f` with every candidate word from the origin to `(x, y, φ)` (unit radius).
pub fn candidates(x: Real, y: Real, phi: Real, mut f: impl FnMut(Word)) {
    let (s, c) = phi.sin_cos();
    let (xb, yb) = (x * c + y * s, x * s - y * c);
    for (family, backwards) in FAMILIES {
        let mut variants = |x: Real, y: Real, reverse: bool| {
            let fix = |w: Word| if reverse { w.reversed() } else { w };
            if let Some(w) = family(x, y, phi) {
                f(fix(w));
            }
            if let Some(w) = family(-x, y, -phi) {
                f(fix(w.time_flipped()));
            }
            if let Some(w) = family(x, -y, -phi) {
                f(fix(w.reflected()));
            }
            if let Some(w) = family(-x, -y, phi) {
                f(fix(w.time_flipped().reflected()));
            }
        };
        variants(x, y, false);
        if backwards {
            variants(xb, yb, true);
        }
    }
}

/// A Reeds–Shepp path from a start pose with a radius.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ReedsSheppPath {
    /// The start.
    pub start: Se2,
    /// The word with its signed normalised lengths.
    pub word: Word,
    /// The turning radius.
    pub rho: Real,
}

impl ReedsSheppPath {
    /// The length `ρ·Σ|lᵢ|`.
    pub fn length(&self) -> Real {
        self.rho * self.word.length()
    }

    /// The pose after driving a path length `s ∈ [0, length]` (forward or backward, as
    /// each piece says).
    pub fn sample(&self, s: Real) -> Se2 {
        let mut rest = (s / self.rho).max(0.0);
        let mut q = self.start;
        for &(piece, l) in self.word.pieces() {
            let step = rest.min(l.abs());
            q = advance(&q, piece, step.copysign(l), self.rho);
            rest -= step;
            if rest <= 0.0 {
                break;
            }
        }
        q
    }

    /// The end pose.
    pub fn end(&self) -> Se2 {
        let mut q = self.start;
        for &(piece, l) in self.word.pieces() {
            q = advance(&q, piece, l, self.rho);
        }
        q
    }
}

/// The shortest Reeds–Shepp path from `from` to `to` with radius `rho`.
///
/// # Complexity
/// 44 closed-form candidates.
pub fn shortest(from: &Se2, to: &Se2, rho: Real) -> ReedsSheppPath {
    let (dx, dy) = ((to.x - from.x) / rho, (to.y - from.y) / rho);
    let (s, c) = from.theta.sin_cos();
    let (x, y) = (dx * c + dy * s, -dx * s + dy * c);
    let phi = to.theta - from.theta;
    let mut best: Option<(Word, Real)> = None;
    candidates(x, y, phi, |w| {
        let l = w.length();
        if best.is_none_or(|b| l < b.1) {
            best = Some((w, l));
        }
    });
    let (word, _) = best.expect("the CSC families always connect two poses");
    ReedsSheppPath {
        start: *from,
        word,
        rho,
    }
}

/// SE(2) with the Reeds–Shepp length as its distance and Reeds–Shepp paths as motions:
/// the curvature-constrained space over the [`ReedsShepp`] family.
///
/// # Example
/// ```
/// use piano_kinodynamic::ReedsSheppSpace;
/// use piano_cspace::{Se2, StateSpace};
/// let space = ReedsSheppSpace::new([-10.0; 2], [10.0; 2], 1.0).unwrap();
/// // Straight back: reversing costs the same as driving forward.
/// let d = space.distance(&Se2::new(0.0, 0.0, 0.0), &Se2::new(-3.0, 0.0, 0.0));
/// assert!((d - 3.0).abs() < 1e-9);
/// ```
pub type ReedsSheppSpace = CurvatureSpace<ReedsShepp>;

impl CurvaturePath for ReedsSheppPath {
    fn length(&self) -> Real {
        ReedsSheppPath::length(self)
    }
    fn sample(&self, s: Real) -> Se2 {
        ReedsSheppPath::sample(self, s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use piano_cspace::seeded_rng;
    use rand::RngExt;

    fn close(a: &Se2, b: &Se2) -> bool {
        (a.x - b.x).abs() < 1e-7
            && (a.y - b.y).abs() < 1e-7
            && piano_geom::angle_difference(a.theta, b.theta).abs() < 1e-7
    }

    #[test]
    fn every_candidate_ends_at_the_goal_and_every_family_occurs() {
        let mut rng = seeded_rng(5);
        let mut seen = std::collections::HashSet::new();
        for _ in 0..3000 {
            let (x, y, phi) = (
                rng.random_range(-6.0..6.0),
                rng.random_range(-6.0..6.0),
                rng.random_range(-PI..PI),
            );
            let goal = Se2::new(x, y, phi);
            candidates(x, y, phi, |w| {
                let p = ReedsSheppPath {
                    start: Se2::new(0.0, 0.0, 0.0),
                    word: w,
                    rho: 1.0,
                };
                assert!(
                    close(&p.end(), &goal),
                    "{w:?} to {goal:?} ends at {:?}",
                    p.end()
                );
                seen.insert(
                    w.pieces()
                        .iter()
                        .map(|p| (p.0, p.1 >= 0.0))
                        .collect::<Vec<_>>(),
                );
            });
        }
        assert!(seen.len() >= 40, "{} distinct signed words", seen.len());
    }

    #[test]
    fn closed_form_cases() {
        let o = Se2::new(0.0, 0.0, 0.0);
        let rho = 1.5;
        assert!((shortest(&o, &Se2::new(-4.0, 0.0, 0.0), rho).length() - 4.0).abs() < 1e-9);
        assert!(
            (shortest(&o, &Se2::new(rho, rho, PI / 2.0), rho).length() - rho * PI / 2.0).abs()
                < 1e-9
        );
        // Backing into the same quarter circle: (ρ, −ρ) reversed... the mirror case.
        assert!(
            (shortest(&o, &Se2::new(-rho, rho, -PI / 2.0), rho).length() - rho * PI / 2.0).abs()
                < 1e-9
        );
        assert!(shortest(&o, &o, rho).length() < 1e-9);
    }
}
