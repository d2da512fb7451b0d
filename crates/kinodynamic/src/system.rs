//! The control-system interface: a state space, a control space with bounds, and the
//! dynamics `ẋ = f(x, u)` on a vector of reals.
//!
//! A [`ControlSystem`] says three things. Its [`StateSpace`] (the metric planners use to
//! pick the node to extend, the bounds a valid state must satisfy); its controls, a small
//! fixed-size vector with box bounds ([`ControlBounds`]); and its dynamics on the
//! "reals vector" of a state (`x y θ` for a car, `x y θ v φ` for the second-order car),
//! which the integrators of [`crate::propagate`] step forward. [`ControlSystem::state_from_vector`]
//! turns an integrated vector back into a state and applies the system's normalisation
//! (θ wrapped into `[−π, π)` exactly as OMPL's `SO2StateSpace::enforceBounds` does).

use piano_cspace::{Real, Rng, Se2, StateSpace};
use rand::RngExt;
use std::fmt::Debug;

/// A fixed-size vector of reals: the ODE state or a control (`[Real; N]`).
pub trait RealArray:
    Copy + Default + Debug + PartialEq + Send + Sync + AsRef<[Real]> + AsMut<[Real]> + 'static
{
    /// The number of components.
    const LEN: usize;
}

impl<const N: usize> RealArray for [Real; N]
where
    [Real; N]: Default,
{
    const LEN: usize = N;
}

/// Box bounds on the controls: every component `i` lies in `[low[i], high[i]]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ControlBounds<C> {
    /// Lower bounds.
    pub low: C,
    /// Upper bounds.
    pub high: C,
}

impl<C: RealArray> ControlBounds<C> {
    /// A control drawn uniformly from the box (OMPL's `RealVectorControlUniformSampler`:
    /// one uniform draw per component, in order).
    #[inline]
    pub fn sample(&self, rng: &mut dyn Rng) -> C {
        let mut u = C::default();
        for (i, x) in u.as_mut().iter_mut().enumerate() {
            let (lo, hi) = (self.low.as_ref()[i], self.high.as_ref()[i]);
            *x = lo + (hi - lo) * rng.random::<Real>();
        }
        u
    }

    /// Whether `u` lies in the box (with a slack of `1e-12` per component).
    pub fn contains(&self, u: &C) -> bool {
        u.as_ref()
            .iter()
            .enumerate()
            .all(|(i, &x)| x >= self.low.as_ref()[i] - 1e-12 && x <= self.high.as_ref()[i] + 1e-12)
    }

    /// `u` clamped into the box.
    pub fn clamp(&self, u: &C) -> C {
        let mut out = *u;
        for (i, x) in out.as_mut().iter_mut().enumerate() {
            *x = x.clamp(self.low.as_ref()[i], self.high.as_ref()[i]);
        }
        out
    }
}

/// A dynamical system `ẋ = f(x, u)` with its state space and bounded controls.
///
/// # Contract
/// * `to_vector` and `state_from_vector` are inverse up to the normalisation `state_from_vector`
///   applies (angle wrapping); `derivative` works on the vector layout `to_vector` writes.
/// * `pose(s)` is the planar pose of the robot body (for pictures and footprints); its
///   position part is a lower bound of the metric: `space().distance(a, b) ≥ ‖pose(a).xy −
///   pose(b).xy‖` for every pair of states. The planners' planar nearest-neighbour grid
///   ([`crate::nn::PlanarGrid`]) relies on it to be exact.
/// * `rk4_substeps` and `euler_substeps` may be overridden by faster versions, but they
///   must give the same bits as the generic [`rk4_substep`] / [`euler_substep`] (each
///   built-in system tests its fast path against the generic one).
pub trait ControlSystem: Send + Sync + 'static {
    /// The state space (metric, bounds, sampling).
    type Space: StateSpace;
    /// The vector of reals the dynamics act on (`[Real; N]`).
    type Vector: RealArray;
    /// A control (`[Real; M]`).
    type Control: RealArray;

    /// A short name (`"kinematic_car"`).
    fn name(&self) -> &'static str;

    /// The state space.
    fn space(&self) -> &Self::Space;

    /// The control bounds.
    fn control_bounds(&self) -> &ControlBounds<Self::Control>;

    /// The reals of a state, in the dynamics' layout.
    fn to_vector(&self, state: &<Self::Space as StateSpace>::State) -> Self::Vector;

    /// The state of a vector of reals, normalised (angles wrapped as OMPL wraps them).
    fn state_from_vector(&self, v: &Self::Vector) -> <Self::Space as StateSpace>::State;

    /// The time derivative `f(x, u)`.
    fn derivative(&self, x: &Self::Vector, u: &Self::Control) -> Self::Vector;

    /// The planar pose of the robot body at `state` (heading 0 where the system has none).
    fn pose(&self, state: &<Self::Space as StateSpace>::State) -> Se2;

    /// The bounds of the position part of the state, `(low, high)`.
    fn position_bounds(&self) -> ([Real; 2], [Real; 2]);

    /// `n` classic Runge–Kutta steps of length `h` with `u` held (see [`rk4_substep`]).
    fn rk4_substeps(&self, x: &mut Self::Vector, u: &Self::Control, h: Real, n: usize) {
        for _ in 0..n {
            rk4_substep(self, x, u, h);
        }
    }

    /// `n` explicit Euler steps of length `h` with `u` held.
    fn euler_substeps(&self, x: &mut Self::Vector, u: &Self::Control, h: Real, n: usize) {
        for _ in 0..n {
            euler_substep(self, x, u, h);
        }
    }

    /// The error `to − from` in the vector layout, angles the short way round (used by the
    /// shooting method). The default is the plain difference.
    fn state_error(
        &self,
        from: &<Self::Space as StateSpace>::State,
        to: &<Self::Space as StateSpace>::State,
    ) -> Self::Vector {
        let (a, b) = (self.to_vector(from), self.to_vector(to));
        let mut d = Self::Vector::default();
        for (i, x) in d.as_mut().iter_mut().enumerate() {
            *x = b.as_ref()[i] - a.as_ref()[i];
        }
        d
    }
}

/// One classic Runge–Kutta (RK4) step of length `h`, in exactly the order of operations
/// boost odeint's `runge_kutta4` uses (OMPL's `ODEBasicSolver`), so that piano's
/// trajectories agree with OMPL's to the last bit:
///
/// `k1 = f(x)`, `k2 = f(x + (h·½)·k1)`, `k3 = f(x + (h·½)·k2)`, `k4 = f(x + h·k3)`,
/// `x ← x + (h·⅙)·k1 + (h·⅓)·k2 + (h·⅓)·k3 + (h·⅙)·k4`, summed left to right.
///
/// # Complexity
/// Four evaluations of `f`.
#[inline]
pub fn rk4_substep<Sys: ControlSystem + ?Sized>(
    sys: &Sys,
    x: &mut Sys::Vector,
    u: &Sys::Control,
    h: Real,
) {
    let hh = h * 0.5;
    let c6 = h * (1.0 / 6.0);
    let c3 = h * (1.0 / 3.0);
    let n = Sys::Vector::LEN;
    let k1 = sys.derivative(x, u);
    let mut t = *x;
    for i in 0..n {
        t.as_mut()[i] = x.as_ref()[i] + hh * k1.as_ref()[i];
    }
    let k2 = sys.derivative(&t, u);
    for i in 0..n {
        t.as_mut()[i] = x.as_ref()[i] + hh * k2.as_ref()[i];
    }
    let k3 = sys.derivative(&t, u);
    for i in 0..n {
        t.as_mut()[i] = x.as_ref()[i] + h * k3.as_ref()[i];
    }
    let k4 = sys.derivative(&t, u);
    for i in 0..n {
        let xi = x.as_ref()[i];
        x.as_mut()[i] = xi
            + c6 * k1.as_ref()[i]
            + c3 * k2.as_ref()[i]
            + c3 * k3.as_ref()[i]
            + c6 * k4.as_ref()[i];
    }
}

/// One explicit Euler step of length `h`: `x ← x + h·f(x, u)`.
///
/// First order: the error per unit time shrinks only linearly with `h` (RK4's with `h⁴`);
/// kept for teaching and comparison.
#[inline]
pub fn euler_substep<Sys: ControlSystem + ?Sized>(
    sys: &Sys,
    x: &mut Sys::Vector,
    u: &Sys::Control,
    h: Real,
) {
    let k = sys.derivative(x, u);
    for i in 0..Sys::Vector::LEN {
        let xi = x.as_ref()[i];
        x.as_mut()[i] = xi + h * k.as_ref()[i];
    }
}

/// θ wrapped into `[−π, π)` exactly as OMPL's `SO2StateSpace::enforceBounds` does it:
/// `fmod(θ, 2π)`, then one correction by ±2π.
#[inline]
pub fn wrap_angle_ompl(theta: Real) -> Real {
    use std::f64::consts::{PI, TAU};
    let v = theta % TAU;
    if v < -PI {
        v + TAU
    } else if v >= PI {
        v - TAU
    } else {
        v
    }
}
