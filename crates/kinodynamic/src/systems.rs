//! The built-in systems: the kinematic car of the course slides, the unicycle, the
//! second-order (dynamic) car and the planar double integrator.
//!
//! | system | state (vector layout) | controls | dynamics |
//! |---|---|---|---|
//! | [`KinematicCar`] | `(x, y, θ)` | speed `v`, steering angle `φ` | `ẋ = v cos θ, ẏ = v sin θ, θ̇ = (v/L) tan φ` |
//! | [`Unicycle`] | `(x, y, θ)` | speed `v`, turn rate `ω` | `ẋ = v cos θ, ẏ = v sin θ, θ̇ = ω` |
//! | [`DynamicCar`] | `(x, y, θ, v, φ)` | acceleration `a`, steering rate `ω` | `ẋ = v cos θ, ẏ = v sin θ, θ̇ = v·m·tan(φ)/L, v̇ = a, φ̇ = ω` |
//! | [`DoubleIntegrator`] | `(x, y, vx, vy)` | acceleration `(ax, ay)` | `ṗ = v, v̇ = a` |
//!
//! The two cars with [`KinematicCar::ompl`] and [`DynamicCar::ompl`] are OMPL.app's
//! `KinematicCarPlanning` and `DynamicCarPlanning` models with their constants (L = 1,
//! m = 1, bounds below), written so that their RK4 steps reproduce OMPL's bit for bit.
//!
//! The metric of each system is a weighted sum: SE(2) `‖Δxy‖ + 0.5·|Δθ|` for the
//! kinematic car and the unicycle; `1.0·d_SE(2) + 0.3·‖(Δv, Δφ)‖` for the dynamic car
//! (OMPL.app's weights); `‖Δp‖ + w·‖Δv‖` for the double integrator.

use crate::system::{ControlBounds, ControlSystem, wrap_angle_ompl};
use piano_cspace::{CompoundSpace, CspaceError, Real, RealVectorSpace, SE2Space, Se2};
use std::f64::consts::PI;

/// The kinematic (simple) car: `ẋ = v cos θ, ẏ = v sin θ, θ̇ = (v/L) tan φ`, with the
/// speed `v` and the steering angle `φ` as controls. Its minimum turning radius is
/// `L / tan(φ_max)`.
#[derive(Clone, Debug)]
pub struct KinematicCar {
    space: SE2Space,
    bounds: ControlBounds<[Real; 2]>,
    inv_wheelbase: Real,
}

impl KinematicCar {
    /// A car with wheelbase `wheelbase`, speeds in `[−max_speed, max_speed]` and steering
    /// angles in `[−max_steer, max_steer]`.
    pub fn new(
        space: SE2Space,
        wheelbase: Real,
        max_speed: Real,
        max_steer: Real,
    ) -> Result<Self, CspaceError> {
        Self::with_bounds(
            space,
            wheelbase,
            ControlBounds {
                low: [-max_speed, -max_steer],
                high: [max_speed, max_steer],
            },
        )
    }

    /// A car with these control bounds (`[v, φ]`).
    pub fn with_bounds(
        space: SE2Space,
        wheelbase: Real,
        bounds: ControlBounds<[Real; 2]>,
    ) -> Result<Self, CspaceError> {
        if !(wheelbase.is_finite() && wheelbase > 0.0) {
            return Err(CspaceError::InvalidWeight(wheelbase));
        }
        check_control_bounds(&bounds)?;
        if bounds.low[1] <= -PI / 2.0 || bounds.high[1] >= PI / 2.0 {
            return Err(CspaceError::InvalidBounds {
                axis: 1,
                low: bounds.low[1],
                high: bounds.high[1],
            });
        }
        Ok(Self {
            space,
            bounds,
            inv_wheelbase: 1.0 / wheelbase,
        })
    }

    /// OMPL.app's kinematic car: L = 1, `v ∈ [−5, 5]`, `φ ∈ [−π/6, π/6]` (30°).
    pub fn ompl(space: SE2Space) -> Self {
        let phi = PI * 30.0 / 180.0;
        Self::with_bounds(
            space,
            1.0,
            ControlBounds {
                low: [-5.0, -phi],
                high: [5.0, phi],
            },
        )
        .expect("OMPL.app's constants are valid")
    }

    /// The wheelbase `L`.
    pub fn wheelbase(&self) -> Real {
        1.0 / self.inv_wheelbase
    }

    /// The smallest turning radius, `L / tan(φ_max)` (the Dubins / Reeds–Shepp radius).
    pub fn turning_radius(&self) -> Real {
        let phi = self.bounds.high[1].abs().max(self.bounds.low[1].abs());
        self.wheelbase() / phi.tan()
    }
}

fn check_control_bounds<const M: usize>(b: &ControlBounds<[Real; M]>) -> Result<(), CspaceError> {
    for axis in 0..M {
        let (low, high) = (b.low[axis], b.high[axis]);
        if !(low.is_finite() && high.is_finite() && low <= high) {
            return Err(CspaceError::InvalidBounds { axis, low, high });
        }
    }
    Ok(())
}

impl ControlSystem for KinematicCar {
    type Space = SE2Space;
    type Vector = [Real; 3];
    type Control = [Real; 2];

    fn name(&self) -> &'static str {
        "kinematic_car"
    }
    fn space(&self) -> &SE2Space {
        &self.space
    }
    fn control_bounds(&self) -> &ControlBounds<[Real; 2]> {
        &self.bounds
    }
    #[inline]
    fn to_vector(&self, s: &Se2) -> [Real; 3] {
        [s.x, s.y, s.theta]
    }
    #[inline]
    fn state_from_vector(&self, v: &[Real; 3]) -> Se2 {
        Se2 {
            x: v[0],
            y: v[1],
            theta: wrap_angle_ompl(v[2]),
        }
    }
    #[inline]
    fn derivative(&self, q: &[Real; 3], u: &[Real; 2]) -> [Real; 3] {
        [
            u[0] * q[2].cos(),
            u[0] * q[2].sin(),
            u[0] * self.inv_wheelbase * u[1].tan(),
        ]
    }
    fn pose(&self, s: &Se2) -> Se2 {
        *s
    }
    fn position_bounds(&self) -> ([Real; 2], [Real; 2]) {
        let p = self.space.position_space();
        (*p.low(), *p.high())
    }
    fn state_error(&self, from: &Se2, to: &Se2) -> [Real; 3] {
        se2_error(from, to)
    }

    /// The fast path: θ̇ is constant while `u` is held, so the second and third RK4
    /// stages coincide and a substep needs three `sin_cos` instead of four `sin`, `cos`
    /// and `tan` each. Bit-identical to the generic step (tested).
    fn rk4_substeps(&self, x: &mut [Real; 3], u: &[Real; 2], h: Real, n: usize) {
        let w = u[0] * self.inv_wheelbase * u[1].tan();
        planar_rk4(x, u[0], w, h, n);
    }
}

/// RK4 substeps of `ẋ = v cos θ, ẏ = v sin θ, θ̇ = w` with `v`, `w` constant, in odeint's
/// order of operations (the second and third stage are equal: their θ is the same).
#[inline]
fn planar_rk4(x: &mut [Real; 3], v: Real, w: Real, h: Real, n: usize) {
    let hh = h * 0.5;
    let c6 = h * (1.0 / 6.0);
    let c3 = h * (1.0 / 3.0);
    for _ in 0..n {
        let (s1, k1c) = x[2].sin_cos();
        let (s2, k2c) = (x[2] + hh * w).sin_cos();
        let (s4, k4c) = (x[2] + h * w).sin_cos();
        let (ax, ay) = (v * k1c, v * s1);
        let (bx, by) = (v * k2c, v * s2);
        let (dx, dy) = (v * k4c, v * s4);
        x[0] = x[0] + c6 * ax + c3 * bx + c3 * bx + c6 * dx;
        x[1] = x[1] + c6 * ay + c3 * by + c3 * by + c6 * dy;
        x[2] = x[2] + c6 * w + c3 * w + c3 * w + c6 * w;
    }
}

/// The unicycle (differential drive): `ẋ = v cos θ, ẏ = v sin θ, θ̇ = ω`, with the
/// speed `v` and the turn rate `ω` as controls. It can turn on the spot.
#[derive(Clone, Debug)]
pub struct Unicycle {
    space: SE2Space,
    bounds: ControlBounds<[Real; 2]>,
}

impl Unicycle {
    /// A unicycle with speeds in `[−max_speed, max_speed]`, turn rates in `[−max_turn,
    /// max_turn]`.
    pub fn new(space: SE2Space, max_speed: Real, max_turn: Real) -> Result<Self, CspaceError> {
        Self::with_bounds(
            space,
            ControlBounds {
                low: [-max_speed, -max_turn],
                high: [max_speed, max_turn],
            },
        )
    }

    /// A unicycle with these control bounds (`[v, ω]`).
    pub fn with_bounds(
        space: SE2Space,
        bounds: ControlBounds<[Real; 2]>,
    ) -> Result<Self, CspaceError> {
        check_control_bounds(&bounds)?;
        Ok(Self { space, bounds })
    }
}

impl ControlSystem for Unicycle {
    type Space = SE2Space;
    type Vector = [Real; 3];
    type Control = [Real; 2];

    fn name(&self) -> &'static str {
        "unicycle"
    }
    fn space(&self) -> &SE2Space {
        &self.space
    }
    fn control_bounds(&self) -> &ControlBounds<[Real; 2]> {
        &self.bounds
    }
    #[inline]
    fn to_vector(&self, s: &Se2) -> [Real; 3] {
        [s.x, s.y, s.theta]
    }
    #[inline]
    fn state_from_vector(&self, v: &[Real; 3]) -> Se2 {
        Se2 {
            x: v[0],
            y: v[1],
            theta: wrap_angle_ompl(v[2]),
        }
    }
    #[inline]
    fn derivative(&self, q: &[Real; 3], u: &[Real; 2]) -> [Real; 3] {
        [u[0] * q[2].cos(), u[0] * q[2].sin(), u[1]]
    }
    fn pose(&self, s: &Se2) -> Se2 {
        *s
    }
    fn position_bounds(&self) -> ([Real; 2], [Real; 2]) {
        let p = self.space.position_space();
        (*p.low(), *p.high())
    }
    fn state_error(&self, from: &Se2, to: &Se2) -> [Real; 3] {
        se2_error(from, to)
    }
    fn rk4_substeps(&self, x: &mut [Real; 3], u: &[Real; 2], h: Real, n: usize) {
        planar_rk4(x, u[0], u[1], h, n);
    }
}

/// The state space of the dynamic car: SE(2) × R² (`(x, y, θ)` and `(v, φ)`).
pub type DynamicCarSpace = CompoundSpace<SE2Space, RealVectorSpace<2>>;

/// The second-order (dynamic) car: the speed `v` and the steering angle `φ` are state,
/// the controls are their rates (acceleration `a` and steering rate `ω`):
/// `ẋ = v cos θ, ẏ = v sin θ, θ̇ = v·m·tan(φ)/L, v̇ = a, φ̇ = ω` (OMPL.app's model, whose
/// `m` is called the mass). A state is `(Se2, [v, φ])`.
#[derive(Clone, Debug)]
pub struct DynamicCar {
    space: DynamicCarSpace,
    bounds: ControlBounds<[Real; 2]>,
    inv_wheelbase: Real,
    mass: Real,
}

impl DynamicCar {
    /// A dynamic car on `space` (whose second component bounds `v` and `φ`), with wheelbase
    /// `L`, "mass" `m` and bounds on `(a, ω)`.
    pub fn new(
        space: DynamicCarSpace,
        wheelbase: Real,
        mass: Real,
        bounds: ControlBounds<[Real; 2]>,
    ) -> Result<Self, CspaceError> {
        for w in [wheelbase, mass] {
            if !(w.is_finite() && w > 0.0) {
                return Err(CspaceError::InvalidWeight(w));
            }
        }
        check_control_bounds(&bounds)?;
        Ok(Self {
            space,
            bounds,
            inv_wheelbase: 1.0 / wheelbase,
            mass,
        })
    }

    /// The space SE(2) × R² with these position bounds, `v ∈ [−max_speed, max_speed]`,
    /// `φ ∈ [−max_steer, max_steer]`, weights 1 and `velocity_weight`.
    pub fn space_with(
        low: [Real; 2],
        high: [Real; 2],
        rotation_weight: Real,
        max_speed: Real,
        max_steer: Real,
        velocity_weight: Real,
    ) -> Result<DynamicCarSpace, CspaceError> {
        CompoundSpace::new(
            SE2Space::try_new(low, high, rotation_weight)?,
            RealVectorSpace::new([-max_speed, -max_steer], [max_speed, max_steer])?,
            1.0,
            velocity_weight,
        )
    }

    /// OMPL.app's dynamic car: L = 1, m = 1, `v ∈ [−1, 1]`, `φ ∈ [−π/6, π/6]` (30°),
    /// `a ∈ [−0.5, 0.5]`, `ω ∈ [−π/90, π/90]` (2°/s), weights 1.0 (SE(2)) and 0.3.
    pub fn ompl(low: [Real; 2], high: [Real; 2]) -> Self {
        let phi = PI * 30.0 / 180.0;
        let rate = PI * 2.0 / 180.0;
        let space = Self::space_with(low, high, 0.5, 1.0, phi, 0.3).expect("valid bounds");
        Self::new(
            space,
            1.0,
            1.0,
            ControlBounds {
                low: [-0.5, -rate],
                high: [0.5, rate],
            },
        )
        .expect("OMPL.app's constants are valid")
    }
}

impl ControlSystem for DynamicCar {
    type Space = DynamicCarSpace;
    type Vector = [Real; 5];
    type Control = [Real; 2];

    fn name(&self) -> &'static str {
        "dynamic_car"
    }
    fn space(&self) -> &DynamicCarSpace {
        &self.space
    }
    fn control_bounds(&self) -> &ControlBounds<[Real; 2]> {
        &self.bounds
    }
    #[inline]
    fn to_vector(&self, s: &(Se2, [Real; 2])) -> [Real; 5] {
        [s.0.x, s.0.y, s.0.theta, s.1[0], s.1[1]]
    }
    #[inline]
    fn state_from_vector(&self, v: &[Real; 5]) -> (Se2, [Real; 2]) {
        (
            Se2 {
                x: v[0],
                y: v[1],
                theta: wrap_angle_ompl(v[2]),
            },
            [v[3], v[4]],
        )
    }
    #[inline]
    fn derivative(&self, q: &[Real; 5], u: &[Real; 2]) -> [Real; 5] {
        [
            q[3] * q[2].cos(),
            q[3] * q[2].sin(),
            q[3] * self.mass * self.inv_wheelbase * q[4].tan(),
            u[0],
            u[1],
        ]
    }
    fn pose(&self, s: &(Se2, [Real; 2])) -> Se2 {
        s.0
    }
    fn position_bounds(&self) -> ([Real; 2], [Real; 2]) {
        let p = self.space.first.position_space();
        (*p.low(), *p.high())
    }
    fn state_error(&self, from: &(Se2, [Real; 2]), to: &(Se2, [Real; 2])) -> [Real; 5] {
        let e = se2_error(&from.0, &to.0);
        [e[0], e[1], e[2], to.1[0] - from.1[0], to.1[1] - from.1[1]]
    }

    /// The fast path: `v` and `φ` are equal in the second and third RK4 stage, so their
    /// `tan` is shared (three `tan` and four `sin_cos` per substep instead of four of each
    /// of `sin`, `cos`, `tan`). Bit-identical to the generic step (tested).
    fn rk4_substeps(&self, x: &mut [Real; 5], u: &[Real; 2], h: Real, n: usize) {
        let hh = h * 0.5;
        let c6 = h * (1.0 / 6.0);
        let c3 = h * (1.0 / 3.0);
        let (m, il) = (self.mass, self.inv_wheelbase);
        for _ in 0..n {
            let [px, py, th, v, phi] = *x;
            let (s1, co1) = th.sin_cos();
            let w1 = v * m * il * phi.tan();
            let v2 = v + hh * u[0];
            let phi2 = phi + hh * u[1];
            let th2 = th + hh * w1;
            let (s2, co2) = th2.sin_cos();
            let w2 = v2 * m * il * phi2.tan();
            let th3 = th + hh * w2;
            let (s3, co3) = th3.sin_cos();
            // Stage 3: v and φ equal stage 2's, so θ̇ is w2 again.
            let v4 = v + h * u[0];
            let phi4 = phi + h * u[1];
            let th4 = th + h * w2;
            let (s4, co4) = th4.sin_cos();
            let w4 = v4 * m * il * phi4.tan();
            x[0] = px + c6 * (v * co1) + c3 * (v2 * co2) + c3 * (v2 * co3) + c6 * (v4 * co4);
            x[1] = py + c6 * (v * s1) + c3 * (v2 * s2) + c3 * (v2 * s3) + c6 * (v4 * s4);
            x[2] = th + c6 * w1 + c3 * w2 + c3 * w2 + c6 * w4;
            x[3] = v + c6 * u[0] + c3 * u[0] + c3 * u[0] + c6 * u[0];
            x[4] = phi + c6 * u[1] + c3 * u[1] + c3 * u[1] + c6 * u[1];
        }
    }
}

/// The state space of the double integrator: positions × velocities.
pub type DoubleIntegratorSpace = CompoundSpace<RealVectorSpace<2>, RealVectorSpace<2>>;

/// A point mass in the plane pushed by a bounded acceleration: `ṗ = v, v̇ = a`. A state is
/// `([x, y], [vx, vy])`; the vector layout is `(x, y, vx, vy)`.
#[derive(Clone, Debug)]
pub struct DoubleIntegrator {
    space: DoubleIntegratorSpace,
    bounds: ControlBounds<[Real; 2]>,
}

impl DoubleIntegrator {
    /// The double integrator with positions in `[low, high]`, speeds per axis in
    /// `[−max_speed, max_speed]`, accelerations per axis in `[−max_accel, max_accel]`, and
    /// metric `‖Δp‖ + velocity_weight·‖Δv‖`.
    pub fn new(
        low: [Real; 2],
        high: [Real; 2],
        max_speed: Real,
        max_accel: Real,
        velocity_weight: Real,
    ) -> Result<Self, CspaceError> {
        let space = CompoundSpace::new(
            RealVectorSpace::new(low, high)?,
            RealVectorSpace::new([-max_speed; 2], [max_speed; 2])?,
            1.0,
            velocity_weight,
        )?;
        let bounds = ControlBounds {
            low: [-max_accel; 2],
            high: [max_accel; 2],
        };
        check_control_bounds(&bounds)?;
        Ok(Self { space, bounds })
    }

    /// Replaces the acceleration bounds (for asymmetric boxes).
    pub fn set_control_bounds(&mut self, bounds: ControlBounds<[Real; 2]>) {
        self.bounds = bounds;
    }
}

impl ControlSystem for DoubleIntegrator {
    type Space = DoubleIntegratorSpace;
    type Vector = [Real; 4];
    type Control = [Real; 2];

    fn name(&self) -> &'static str {
        "double_integrator"
    }
    fn space(&self) -> &DoubleIntegratorSpace {
        &self.space
    }
    fn control_bounds(&self) -> &ControlBounds<[Real; 2]> {
        &self.bounds
    }
    #[inline]
    fn to_vector(&self, s: &([Real; 2], [Real; 2])) -> [Real; 4] {
        [s.0[0], s.0[1], s.1[0], s.1[1]]
    }
    #[inline]
    fn state_from_vector(&self, v: &[Real; 4]) -> ([Real; 2], [Real; 2]) {
        ([v[0], v[1]], [v[2], v[3]])
    }
    #[inline]
    fn derivative(&self, q: &[Real; 4], u: &[Real; 2]) -> [Real; 4] {
        [q[2], q[3], u[0], u[1]]
    }
    fn position_bounds(&self) -> ([Real; 2], [Real; 2]) {
        (*self.space.first.low(), *self.space.first.high())
    }
    fn pose(&self, s: &([Real; 2], [Real; 2])) -> Se2 {
        let [vx, vy] = s.1;
        let theta = if vx == 0.0 && vy == 0.0 {
            0.0
        } else {
            vy.atan2(vx)
        };
        Se2 {
            x: s.0[0],
            y: s.0[1],
            theta: wrap_angle_ompl(theta),
        }
    }
    fn state_error(&self, from: &([Real; 2], [Real; 2]), to: &([Real; 2], [Real; 2])) -> [Real; 4] {
        let (a, b) = (self.to_vector(from), self.to_vector(to));
        std::array::from_fn(|i| b[i] - a[i])
    }
}

/// The SE(2) error `to − from` with the heading the short way round.
#[inline]
fn se2_error(from: &Se2, to: &Se2) -> [Real; 3] {
    [
        to.x - from.x,
        to.y - from.y,
        piano_geom::angle_difference(from.theta, to.theta),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::system::rk4_substep;

    fn generic<Sys: ControlSystem>(
        sys: &Sys,
        x: Sys::Vector,
        u: Sys::Control,
        n: usize,
    ) -> Sys::Vector {
        let mut y = x;
        for _ in 0..n {
            rk4_substep(sys, &mut y, &u, 0.01);
        }
        y
    }

    #[test]
    fn fast_rk4_paths_are_bit_identical_to_the_generic_step() {
        let space = SE2Space::new([-55.0; 2], [55.0; 2]);
        let car = KinematicCar::ompl(space.clone());
        let uni = Unicycle::new(space, 2.0, 1.0).unwrap();
        let dyn_car = DynamicCar::ompl([-55.0; 2], [55.0; 2]);
        let mut seed = 0.123_f64;
        let mut next = || {
            seed = (seed * 9301.0 + 0.4927).fract();
            seed * 2.0 - 1.0
        };
        for _ in 0..200 {
            let x = [10.0 * next(), 10.0 * next(), 3.0 * next()];
            let u = [5.0 * next(), 0.5 * next()];
            let mut fast = x;
            car.rk4_substeps(&mut fast, &u, 0.01, 157);
            assert_eq!(fast, generic(&car, x, u, 157));
            let mut fast = x;
            uni.rk4_substeps(&mut fast, &u, 0.01, 57);
            assert_eq!(fast, generic(&uni, x, u, 57));
            let x5 = [x[0], x[1], x[2], next(), 0.5 * next()];
            let u5 = [0.5 * next(), 0.03 * next()];
            let mut fast = x5;
            dyn_car.rk4_substeps(&mut fast, &u5, 0.01, 157);
            assert_eq!(fast, generic(&dyn_car, x5, u5, 157));
        }
    }

    #[test]
    fn constants_of_the_ompl_models() {
        let car = KinematicCar::ompl(SE2Space::new([-55.0; 2], [55.0; 2]));
        assert!((car.turning_radius() - 3f64.sqrt()).abs() < 1e-12);
        let d = DynamicCar::ompl([-55.0; 2], [55.0; 2]);
        use piano_cspace::StateSpace;
        assert!((d.space().maximum_extent() - 157.811_559_214_833_32).abs() < 1e-9);
        assert!((car.space().maximum_extent() - 157.134_288_187_835_35).abs() < 1e-9);
    }
}
