//! # piano-cspace — configuration-space topology
//!
//! A planner searches the space of a robot's configurations, not the workspace. This
//! crate describes those spaces: what a state is, how far apart two states are, how to
//! move between them, how to draw them at random, and how big the space is.
//!
//! | space | state | metric |
//! |---|---|---|
//! | [`RealVectorSpace<N>`] (R^N, bounded) | `[f64; N]` | Euclidean |
//! | [`SO2Space`] | angle in [-π, π) | shortest arc |
//! | [`SE2Space`] | [`Se2`] `{x, y, theta}` | ‖Δxy‖ + w·\|Δθ\| |
//! | [`SO3Space`] | unit [`Quat`](piano_geom::Quat) | acos \|q₁·q₂\| |
//! | [`SE3Space`] | [`Se3`] `{position, rotation}` | ‖Δp‖ + w·acos \|q₁·q₂\| |
//! | [`TorusSpace<N>`] (T^N) | `[f64; N]`, each in [-π, π) | Euclidean on the flat torus, short way round |
//! | [`CompoundSpace<A, B>`] | `(A::State, B::State)` | w_a·d_a + w_b·d_b |
//!
//! The weights and extents follow OMPL's conventions (SO(2) weight 0.5 in SE(2), SO(3)
//! weight 1 in SE(3); compound measure Π wᵢ·μᵢ), so that ranges, resolutions and path
//! lengths compare one to one with OMPL's.
//!
//! ## The key decision: states are values
//!
//! [`StateSpace::State`] is an ordinary `Clone` value chosen by each space (`[f64; 2]`,
//! [`Se2`], a tuple for compound spaces). There is no allocate/free protocol and no
//! downcast to reach a state's data: planners are generic over `S: StateSpace`, the
//! compiler monomorphises them per space, and a state of the wrong space does not
//! type-check. Fixed-size states live on the stack, so interpolation in the collision
//! inner loop allocates nothing.
//!
//! Every space passes the same [`conformance`] suite (metric axioms, interpolation end
//! points and geodesic property, wrap-around, bounds).
//!
//! ## Example
//!
//! ```
//! use piano_cspace::{SE2Space, Se2, StateSpace, seeded_rng};
//!
//! let space = SE2Space::new([-1.0, -1.0], [1.0, 1.0]);
//! let a = Se2::new(0.0, 0.0, 3.0);
//! let b = Se2::new(0.0, 0.0, -3.0);
//! // The short way round: 2π − 6 radians, weighted by 0.5.
//! assert!((space.distance(&a, &b) - 0.5 * (std::f64::consts::TAU - 6.0)).abs() < 1e-12);
//!
//! let mut rng = seeded_rng(7);
//! let s = space.sample_uniform(&mut rng);
//! assert!(space.satisfies_bounds(&s));
//! ```

pub mod arm;
pub mod cobstacle;
mod compound;
pub mod conformance;
pub mod problem;
mod real_vector;
mod se2;
mod se3;
mod so2;
mod so3;
pub mod text;
mod torus;
pub mod validity;

pub use compound::CompoundSpace;
pub use real_vector::RealVectorSpace;
pub use se2::{SE2Space, Se2};
pub use se3::{SE3Space, Se3};
pub use so2::SO2Space;
pub use so3::SO3Space;
pub use torus::TorusSpace;

pub use piano_geom::Real;
pub use rand::Rng;

use std::fmt::Debug;

/// The random generator piano seeds for every experiment: PCG 64-bit MCG, whose output
/// is fixed for a given seed across platforms and rand versions.
pub type SeededRng = rand_pcg::Pcg64Mcg;

/// A [`SeededRng`] from a 64-bit seed; the same seed always gives the same stream.
pub fn seeded_rng(seed: u64) -> SeededRng {
    use rand::SeedableRng;
    SeededRng::seed_from_u64(seed)
}

/// Why a list of numbers is not a state of a space, or why a space cannot be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CspaceError {
    /// A state was given with the wrong number of coordinates.
    #[error("expected {expected} coordinates ({layout}), got {got}")]
    WrongCoordinateCount {
        /// How many the space needs.
        expected: usize,
        /// How many were given.
        got: usize,
        /// What they mean, e.g. `"x, y, theta"`.
        layout: &'static str,
    },
    /// A coordinate is NaN or infinite.
    #[error("coordinate {index} is not a finite number ({value})", value = text::Num(*value))]
    NonFinite {
        /// Which coordinate.
        index: usize,
        /// Its value.
        value: Real,
    },
    /// A quaternion of (nearly) zero length was given.
    #[error("the quaternion has length {}, it cannot be normalised", text::Num(*.0))]
    ZeroQuaternion(Real),
    /// Bounds with `low > high`, or beyond ±[`MAX_BOUND`], or not finite.
    #[error("bounds of axis {axis} are invalid: low {}, high {} (low ≤ high, both within ±10^12)", text::Num(*low), text::Num(*high))]
    InvalidBounds {
        /// Which axis.
        axis: usize,
        /// The lower bound.
        low: Real,
        /// The upper bound.
        high: Real,
    },
    /// A weight that is negative or not finite.
    #[error("weight {} is invalid: weights must be finite and positive", text::Num(*.0))]
    InvalidWeight(Real),
}

/// A configuration space: its states, metric, interpolation, sampling and size.
///
/// # Contract
/// Every implementation must pass [`conformance::check_space`]:
/// * `distance` is a metric: non-negative, zero on equal states, symmetric, and obeys the
///   triangle inequality;
/// * `interpolate(a, b, 0) ≈ a`, `interpolate(a, b, 1) ≈ b`, and on geodesic spaces
///   `distance(a, interpolate(a, b, t)) ≈ t · distance(a, b)`;
/// * samplers return states inside the bounds; `sample_uniform_near(s, d)` returns a state
///   within distance `d` of `s` (up to bounds clamping);
/// * `enforce_bounds` is idempotent and its result satisfies the bounds.
///
/// Random draws come only from the generator passed in, so a seed fixes every result.
pub trait StateSpace: Send + Sync {
    /// A configuration. A value type: cloning is cheap for every built-in space.
    type State: Clone + Debug + PartialEq + Send + Sync + 'static;

    /// A short human-readable name, e.g. `"SE(2)"`.
    fn name(&self) -> String;

    /// The manifold dimension (3 for SE(2), 6 for SE(3)).
    fn dimension(&self) -> usize;

    /// The distance between two states.
    fn distance(&self, a: &Self::State, b: &Self::State) -> Real;

    /// The state a fraction `t ∈ [0, 1]` of the way from `from` to `to`, along the
    /// space's geodesic (the short way round on circles and tori).
    fn interpolate(&self, from: &Self::State, to: &Self::State, t: Real) -> Self::State;

    /// A state drawn uniformly from the bounded space.
    fn sample_uniform<R: Rng + ?Sized>(&self, rng: &mut R) -> Self::State;

    /// A state drawn uniformly-ish within `distance` of `near` (OMPL's
    /// `sampleUniformNear`), clamped into the bounds.
    fn sample_uniform_near<R: Rng + ?Sized>(
        &self,
        near: &Self::State,
        distance: Real,
        rng: &mut R,
    ) -> Self::State;

    /// A state drawn from a Gaussian around `mean` whose expected distance scale is
    /// `std_dev`, clamped into the bounds.
    fn sample_gaussian<R: Rng + ?Sized>(
        &self,
        mean: &Self::State,
        std_dev: Real,
        rng: &mut R,
    ) -> Self::State;

    /// Brings a state into the bounds: clamps bounded coordinates, wraps angles,
    /// normalises quaternions.
    fn enforce_bounds(&self, state: &mut Self::State);

    /// Whether the state is inside the bounds (angles in range, quaternions unit).
    fn satisfies_bounds(&self, state: &Self::State) -> bool;

    /// The largest distance between two states of the space (OMPL's
    /// `getMaximumExtent`); motion resolutions and default ranges are fractions of it.
    fn maximum_extent(&self) -> Real;

    /// The measure (volume) of the space, as OMPL defines it; RRT* and PRM* derive
    /// their connection radius from it.
    fn measure(&self) -> Real;

    /// The number of coordinates a state is written with (SE(3): 7).
    fn coordinate_count(&self) -> usize;

    /// Appends the state's coordinates to `out` (R^n as is; SE(2) `x, y, theta`;
    /// SE(3) `x, y, z, qx, qy, qz, qw`; compound spaces component after component).
    fn write_coordinates(&self, state: &Self::State, out: &mut Vec<Real>);

    /// The state with these coordinates (the inverse of [`Self::write_coordinates`]);
    /// angles are wrapped and quaternions normalised, positions are not clamped.
    fn state_from_coordinates(&self, coordinates: &[Real]) -> Result<Self::State, CspaceError>;

    /// The number of segments a motion from `a` to `b` is cut into when it is checked
    /// every `fraction` of the space's extent (OMPL's `validSegmentCount`): by default
    /// ⌈d(a, b) / (fraction · maximum extent)⌉. Product spaces take the largest count of
    /// their components, each against its own extent, as OMPL's compound spaces do, so a
    /// rotation is checked as finely as a translation however large the position bounds.
    fn valid_segment_count(&self, a: &Self::State, b: &Self::State, fraction: Real) -> usize {
        segment_count(self.distance(a, b), fraction * self.maximum_extent())
    }

    /// Whether [`Self::interpolate`] follows a geodesic of [`Self::distance`], so that
    /// `d(a, interpolate(a, b, t)) = t·d(a, b)`. True for every built-in space.
    fn interpolation_is_geodesic(&self) -> bool {
        true
    }

    /// The coordinates of a state as a new vector.
    fn coordinates(&self, state: &Self::State) -> Vec<Real> {
        let mut v = Vec::with_capacity(self.coordinate_count());
        self.write_coordinates(state, &mut v);
        v
    }
}

/// ⌈distance / step⌉ (0 for a zero distance), guarding degenerate steps.
#[inline]
pub(crate) fn segment_count(distance: Real, step: Real) -> usize {
    if step.is_nan() || step <= 0.0 || !distance.is_finite() {
        return 1;
    }
    // Capped so that a state far outside the space cannot overflow the bisection order.
    (distance / step).ceil().min(1e12) as usize
}

/// Checks a coordinate slice: right length, all finite.
pub(crate) fn check_coordinates(
    coordinates: &[Real],
    expected: usize,
    layout: &'static str,
) -> Result<(), CspaceError> {
    if coordinates.len() != expected {
        return Err(CspaceError::WrongCoordinateCount {
            expected,
            got: coordinates.len(),
            layout,
        });
    }
    for (index, &value) in coordinates.iter().enumerate() {
        if !value.is_finite() {
            return Err(CspaceError::NonFinite { index, value });
        }
    }
    Ok(())
}

/// The largest magnitude a bound may have. Widths, extents and squared distances of
/// spaces within it stay finite (a width of 2·10³⁰⁸ overflowed to infinity and the
/// uniform sampler panicked); no workspace needs more.
pub const MAX_BOUND: Real = 1e12;

/// Checks bounds: finite and within ±[`MAX_BOUND`], `low ≤ high` on every axis.
pub(crate) fn check_bounds(low: &[Real], high: &[Real]) -> Result<(), CspaceError> {
    for (axis, (&l, &h)) in low.iter().zip(high).enumerate() {
        if !(l.abs() <= MAX_BOUND && h.abs() <= MAX_BOUND && l <= h) {
            return Err(CspaceError::InvalidBounds {
                axis,
                low: l,
                high: h,
            });
        }
    }
    Ok(())
}

/// A uniform draw in `[low, high]` that tolerates `low == high`.
#[inline]
pub(crate) fn uniform_in<R: Rng + ?Sized>(rng: &mut R, low: Real, high: Real) -> Real {
    use rand::RngExt;
    if high > low {
        rng.random_range(low..=high)
    } else {
        low
    }
}

/// A standard normal draw.
#[inline]
pub(crate) fn standard_normal<R: Rng + ?Sized>(rng: &mut R) -> Real {
    use rand::RngExt;
    rng.sample(rand_distr::StandardNormal)
}
