//! SE(2) for a car with a minimum turning radius: one state space over a family of
//! shortest paths.
//!
//! A car that turns no tighter than radius `ρ` moves between two poses along the shortest
//! path of a *path family*: [`Dubins`] (forward only, six words) or [`ReedsShepp`]
//! (forward and backward, 48 words). Everything else about the space is the same for both
//! families, so it is written once here: positions bounded by a box, the heading free, the
//! distance the family's shortest length, interpolation along the shortest path, near
//! samples by one arc of bounded curvature (driven both ways when the family reverses).
//! [`DubinsSpace`](crate::DubinsSpace) and [`ReedsSheppSpace`](crate::ReedsSheppSpace)
//! are this space over the two families.

use crate::dubins::{Piece, advance};
use piano_cspace::{CspaceError, Real, Rng, SE2Space, Se2, StateSpace};
use std::f64::consts::TAU;
use std::marker::PhantomData;

/// A path of a car with a minimum turning radius, from its start pose.
pub trait CurvaturePath {
    /// The path's length.
    fn length(&self) -> Real;
    /// The pose after driving a path length `s ∈ [0, length]` along it.
    fn sample(&self, s: Real) -> Se2;
}

/// A family of shortest paths for a car with a minimum turning radius: what a
/// [`CurvatureSpace`] needs to know of Dubins or Reeds–Shepp.
pub trait PathFamily {
    /// The family's paths.
    type Path: CurvaturePath;
    /// The family's name, as the space's name shows it (`Dubins(ρ = 1)`).
    const NAME: &'static str;
    /// Whether the car may drive backwards (near samples then reverse half the time).
    const REVERSES: bool;
    /// The shortest path of the family from `from` to `to` with turning radius `rho`.
    fn shortest(from: &Se2, to: &Se2, rho: Real) -> Self::Path;
}

/// The Dubins family: forward only; the distance is a quasi-metric (see
/// [`crate::dubins`]).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Dubins;

impl PathFamily for Dubins {
    type Path = crate::dubins::DubinsPath;
    const NAME: &'static str = "Dubins";
    const REVERSES: bool = false;
    fn shortest(from: &Se2, to: &Se2, rho: Real) -> Self::Path {
        crate::dubins::shortest(from, to, rho)
    }
}

/// The Reeds–Shepp family: forward and backward; the distance is a metric (see
/// [`crate::reeds_shepp`]).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct ReedsShepp;

impl PathFamily for ReedsShepp {
    type Path = crate::reeds_shepp::ReedsSheppPath;
    const NAME: &'static str = "Reeds-Shepp";
    const REVERSES: bool = true;
    fn shortest(from: &Se2, to: &Se2, rho: Real) -> Self::Path {
        crate::reeds_shepp::shortest(from, to, rho)
    }
}

/// SE(2) with the shortest length of the path family `F` as its distance and the
/// family's shortest paths as its motions, for turning radius `ρ`.
///
/// # Example
/// ```
/// use piano_kinodynamic::curvature::{CurvatureSpace, ReedsShepp};
/// use piano_cspace::{Se2, StateSpace};
/// let space = CurvatureSpace::<ReedsShepp>::new([-10.0; 2], [10.0; 2], 2.0).unwrap();
/// assert_eq!(space.name(), "Reeds-Shepp(ρ = 2)");
/// // Halfway along a straight reverse of 3 m.
/// let mid = space.interpolate(&Se2::new(0.0, 0.0, 0.0), &Se2::new(-3.0, 0.0, 0.0), 0.5);
/// assert!((mid.x + 1.5).abs() < 1e-9 && mid.y.abs() < 1e-9);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct CurvatureSpace<F> {
    se2: SE2Space,
    rho: Real,
    family: PhantomData<F>,
}

impl<F: PathFamily> CurvatureSpace<F> {
    /// The space over positions in `[low, high]` with turning radius `rho`.
    ///
    /// # Errors
    /// [`CspaceError::InvalidWeight`] for a radius that is not positive and finite; the
    /// errors of [`SE2Space::try_new`] for the bounds.
    pub fn new(low: [Real; 2], high: [Real; 2], rho: Real) -> Result<Self, CspaceError> {
        if !(rho.is_finite() && rho > 0.0) {
            return Err(CspaceError::InvalidWeight(rho));
        }
        Ok(Self {
            se2: SE2Space::try_new(low, high, 1.0)?,
            rho,
            family: PhantomData,
        })
    }

    /// The turning radius.
    pub fn turning_radius(&self) -> Real {
        self.rho
    }

    /// The shortest path from `a` to `b`.
    pub fn path(&self, a: &Se2, b: &Se2) -> F::Path {
        F::shortest(a, b, self.rho)
    }
}

/// A state reachable from `near` by one arc of curvature in `[−1/ρ, 1/ρ]` and length at
/// most `r` (forward only, or in both directions), inside the bounds; `near` itself when
/// the draws keep leaving the bounds.
fn sample_by_arc<R: Rng + ?Sized>(
    se2: &SE2Space,
    near: &Se2,
    r: Real,
    rho: Real,
    reverse: bool,
    rng: &mut R,
) -> Se2 {
    use rand::RngExt;
    for _ in 0..16 {
        let mut s: Real = rng.random_range(0.0..=1.0) * r / rho;
        if reverse && rng.random::<bool>() {
            s = -s;
        }
        let k: Real = rng.random_range(-1.0..=1.0);
        // Arc of normalised curvature k (|k| ≤ 1) and normalised length s.
        let q = if k.abs() < 1e-9 {
            advance(near, Piece::S, s, rho)
        } else {
            let radius = rho / k.abs();
            let piece = if k > 0.0 { Piece::L } else { Piece::R };
            advance(near, piece, s * rho / radius, radius)
        };
        if se2.satisfies_bounds(&q) {
            return q;
        }
    }
    *near
}

impl<F: PathFamily + Send + Sync> StateSpace for CurvatureSpace<F> {
    type State = Se2;

    fn name(&self) -> String {
        format!("{}(ρ = {})", F::NAME, self.rho)
    }
    fn dimension(&self) -> usize {
        3
    }
    fn distance(&self, a: &Se2, b: &Se2) -> Real {
        F::shortest(a, b, self.rho).length()
    }
    fn interpolate(&self, from: &Se2, to: &Se2, t: Real) -> Se2 {
        if t <= 0.0 {
            return *from;
        }
        if t >= 1.0 {
            return *to;
        }
        let p = F::shortest(from, to, self.rho);
        let mut q = p.sample(t * p.length());
        self.se2.enforce_bounds(&mut q);
        q
    }
    fn sample_uniform<R: Rng + ?Sized>(&self, rng: &mut R) -> Se2 {
        self.se2.sample_uniform(rng)
    }
    fn sample_uniform_near<R: Rng + ?Sized>(&self, near: &Se2, distance: Real, rng: &mut R) -> Se2 {
        sample_by_arc(&self.se2, near, distance, self.rho, F::REVERSES, rng)
    }
    fn sample_gaussian<R: Rng + ?Sized>(&self, mean: &Se2, std_dev: Real, rng: &mut R) -> Se2 {
        self.se2.sample_gaussian(mean, std_dev, rng)
    }
    fn enforce_bounds(&self, state: &mut Se2) {
        self.se2.enforce_bounds(state);
    }
    fn satisfies_bounds(&self, state: &Se2) -> bool {
        self.se2.satisfies_bounds(state)
    }
    /// An upper bound of every shortest length between two states: a Dubins LSL path
    /// (which is a Reeds–Shepp path too) is never longer than the distance of its circle
    /// centres (at most `‖high − low‖ + 2ρ`) plus two full turns.
    fn maximum_extent(&self) -> Real {
        self.se2.position_space().maximum_extent() + (2.0 + 2.0 * TAU) * self.rho
    }
    fn measure(&self) -> Real {
        self.se2.position_space().measure() * TAU
    }
    fn coordinate_count(&self) -> usize {
        3
    }
    fn write_coordinates(&self, s: &Se2, out: &mut Vec<Real>) {
        self.se2.write_coordinates(s, out);
    }
    fn state_from_coordinates(&self, c: &[Real]) -> Result<Se2, CspaceError> {
        self.se2.state_from_coordinates(c)
    }
}
