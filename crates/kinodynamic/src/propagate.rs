//! Propagation: applying a control for a number of steps, and checking validity on the way.
//!
//! The time axis is cut into **propagation steps** of length `Δ` ([`Propagation::step`]).
//! A control is held for a whole number of steps `k ∈ [min_steps, max_steps]` (OMPL's
//! control duration, default `[1, 10]`); a path segment lasts `k·Δ`. Within a step the
//! ODE is integrated by a fixed-step integrator ([`Integrator`]) with substep `h`.
//!
//! # What is checked, and what is not
//! Validity (bounds and collision) is checked at the **end of every propagation step**,
//! as OMPL's `propagateWhileValid` does; nothing is checked between two step ends. The
//! robot may therefore cut through an obstacle thinner than the distance it travels in
//! one step (for OMPL.app's kinematic car at full speed, 7.85 units). Choose `Δ` small
//! against the obstacles' size; the scene fixtures use `Δ` such that the robot moves at
//! most a tenth of its own length between two checks.
//!
//! # OMPL's step semantics, reproduced
//! One propagation step runs boost odeint's `integrate_const(0, Δ, h)`, which takes only
//! whole substeps: it steps while `i·h + h − Δ ≤ ε` (machine epsilon), so a step of
//! `Δ = 1.5713…` integrates 157 substeps (1.57 time units), not `Δ`.
//! [`Propagation::substeps`] counts them the same way. After the step the state is
//! normalised by [`ControlSystem::state_from_vector`] (θ wrapped); no wrapping happens inside.

use crate::KinoError;
use crate::system::ControlSystem;
use piano_cspace::text::Num;
use piano_cspace::validity::SpaceInformation;
use piano_cspace::{Real, StateSpace};

/// The fixed-step integrator of the dynamics.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Integrator {
    /// Explicit (forward) Euler, first order.
    Euler,
    /// Classic fourth-order Runge–Kutta, in odeint's order of operations.
    Rk4,
}

/// How controls are applied: step length, durations, integrator.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Propagation {
    /// The propagation step `Δ` (time between two validity checks).
    pub step: Real,
    /// The shortest control duration, in steps (OMPL default 1).
    pub min_steps: u32,
    /// The longest control duration, in steps (OMPL default 10).
    pub max_steps: u32,
    /// The integrator.
    pub integrator: Integrator,
    /// The integrator's substep `h` (OMPL's `ODEBasicSolver` default 0.01).
    pub integration_step: Real,
}

impl Propagation {
    /// OMPL's defaults for a space of maximum extent `extent`: `Δ = 0.01 × extent`,
    /// durations `[1, 10]`, RK4 with `h = 0.01`.
    pub fn ompl_default(extent: Real) -> Self {
        Self {
            step: 0.01 * extent,
            min_steps: 1,
            max_steps: 10,
            integrator: Integrator::Rk4,
            integration_step: 0.01,
        }
    }

    /// The number of integrator substeps in one propagation step, counted as odeint's
    /// `integrate_const` counts them (whole substeps while `i·h + h − Δ ≤ ε`), at least 1.
    pub fn substeps(&self) -> usize {
        let h = self.integration_step;
        let mut n = 0usize;
        while (n as Real * h + h) - self.step <= Real::EPSILON {
            n += 1;
            if n > 100_000_000 {
                break;
            }
        }
        n.max(1)
    }

    /// The longest control duration allowed, in propagation steps. OMPL's default is 10
    /// and its OMPL.app problems use at most a few hundred; the planners keep a buffer of
    /// one state per step, so this bounds their memory per extension (a few tens of MB).
    pub const MAX_STEPS: u32 = 1_000_000;

    /// The most integrator substeps one control may take (`max_steps × substeps`):
    /// bounds the work of a single extension, which no termination condition interrupts.
    pub const MAX_SUBSTEPS_PER_CONTROL: Real = 1e9;

    /// Checks the numbers: positive finite step and substep, substep no longer than the
    /// step, `1 ≤ min_steps ≤ max_steps ≤` [`Propagation::MAX_STEPS`], at most 10⁷
    /// substeps per step and [`Propagation::MAX_SUBSTEPS_PER_CONTROL`] per control.
    ///
    /// # Errors
    /// [`KinoError::Propagation`] naming the field (`step`, `integration_step`,
    /// `duration`) and the allowed range.
    pub fn validate(&self) -> Result<(), KinoError> {
        let bad =
            |field: &'static str, message: String| Err(KinoError::Propagation { field, message });
        if !(self.step.is_finite() && self.step > 0.0) {
            return bad(
                "step",
                format!("must be a positive number, got {}", Num(self.step)),
            );
        }
        if !(self.integration_step.is_finite() && self.integration_step > 0.0) {
            return bad(
                "integration_step",
                format!(
                    "must be a positive number, got {}",
                    Num(self.integration_step)
                ),
            );
        }
        if self.integration_step > self.step * (1.0 + 1e-12) {
            return bad(
                "integration_step",
                format!(
                    "{} is longer than the propagation step {}",
                    Num(self.integration_step),
                    Num(self.step)
                ),
            );
        }
        let per_step = self.step / self.integration_step;
        if per_step > 1e7 {
            return bad(
                "integration_step",
                format!(
                    "{} gives {} substeps per propagation step; at most 10^7 are allowed",
                    Num(self.integration_step),
                    Num(per_step.floor())
                ),
            );
        }
        if self.min_steps == 0
            || self.min_steps > self.max_steps
            || self.max_steps > Self::MAX_STEPS
        {
            return bad(
                "duration",
                format!(
                    "control durations must satisfy 1 ≤ min ≤ max ≤ {} steps, got [{}, {}]",
                    Self::MAX_STEPS,
                    self.min_steps,
                    self.max_steps
                ),
            );
        }
        let per_control = per_step.floor().max(1.0) * self.max_steps as Real;
        if per_control > Self::MAX_SUBSTEPS_PER_CONTROL {
            return bad(
                "duration",
                format!(
                    "{} steps of {} substeps each make {} substeps per control; at most 10^9 are allowed",
                    self.max_steps,
                    Num(per_step.floor()),
                    Num(per_control)
                ),
            );
        }
        Ok(())
    }
}

/// Applies controls of one system with one propagation setting.
pub struct Propagator<'a, Sys: ControlSystem> {
    system: &'a Sys,
    propagation: Propagation,
    substeps: usize,
}

/// A state of `Sys`.
pub type StateOf<Sys> = <<Sys as ControlSystem>::Space as StateSpace>::State;

impl<'a, Sys: ControlSystem> Propagator<'a, Sys> {
    /// A propagator for `system`.
    pub fn new(system: &'a Sys, propagation: Propagation) -> Self {
        Self {
            system,
            propagation,
            substeps: propagation.substeps(),
        }
    }

    /// The propagation setting.
    pub fn propagation(&self) -> &Propagation {
        &self.propagation
    }

    /// The system.
    pub fn system(&self) -> &'a Sys {
        self.system
    }

    /// Integrator substeps per propagation step.
    pub fn substeps(&self) -> usize {
        self.substeps
    }

    #[inline]
    fn integrate(&self, x: &mut Sys::Vector, u: &Sys::Control, n: usize) {
        let h = self.propagation.integration_step;
        match self.propagation.integrator {
            crate::propagate::Integrator::Rk4 => self.system.rk4_substeps(x, u, h, n),
            crate::propagate::Integrator::Euler => self.system.euler_substeps(x, u, h, n),
        }
    }

    /// One propagation step from `state` with `u` held.
    #[inline]
    pub fn step(&self, state: &StateOf<Sys>, u: &Sys::Control) -> StateOf<Sys> {
        let mut x = self.system.to_vector(state);
        self.integrate(&mut x, u, self.substeps);
        self.system.state_from_vector(&x)
    }

    /// `steps` propagation steps from `state` (no validity checks).
    pub fn propagate(&self, state: &StateOf<Sys>, u: &Sys::Control, steps: u32) -> StateOf<Sys> {
        let mut s = state.clone();
        for _ in 0..steps {
            s = self.step(&s, u);
        }
        s
    }

    /// Propagates up to `steps` steps, checking every step end with `si`, and pushes each
    /// valid step end onto `out` (cleared first). Stops at the first invalid step end;
    /// returns the number of valid steps (OMPL's `propagateWhileValid`). The start state
    /// is assumed valid.
    pub fn propagate_while_valid(
        &self,
        si: &SpaceInformation<Sys::Space>,
        state: &StateOf<Sys>,
        u: &Sys::Control,
        steps: u32,
        out: &mut Vec<StateOf<Sys>>,
    ) -> u32 {
        out.clear();
        let mut s = state.clone();
        for k in 0..steps {
            s = self.step(&s, u);
            if !si.is_valid(&s) {
                return k;
            }
            out.push(s.clone());
        }
        steps
    }

    /// The states along `steps` steps from `state`, `per_step` of them per step (evenly
    /// spaced in substeps, the step end last), for drawing smooth curves. The start is not
    /// included.
    pub fn trace(
        &self,
        state: &StateOf<Sys>,
        u: &Sys::Control,
        steps: u32,
        per_step: usize,
    ) -> Vec<StateOf<Sys>> {
        let per_step = per_step.clamp(1, self.substeps);
        // Reserve for a bounded number of points only: `steps` comes from the caller.
        let mut out = Vec::with_capacity((steps as usize).saturating_mul(per_step).min(1 << 16));
        let mut s = state.clone();
        for _ in 0..steps {
            let mut x = self.system.to_vector(&s);
            let mut done = 0;
            for j in 1..=per_step {
                let target = j * self.substeps / per_step;
                self.integrate(&mut x, u, target - done);
                done = target;
                if j < per_step {
                    out.push(self.system.state_from_vector(&x));
                }
            }
            s = self.system.state_from_vector(&x);
            out.push(s.clone());
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn whole_substeps_as_odeint_counts_them() {
        let p = Propagation::ompl_default(157.134_288_187_835_35);
        assert_eq!(p.substeps(), 157);
        let p = Propagation::ompl_default(157.811_559_214_833_32);
        assert_eq!(p.substeps(), 157);
        let p = Propagation {
            step: 0.1,
            integration_step: 0.01,
            ..p
        };
        // 10 · 0.01 = 0.1 up to rounding: the tenth substep is taken.
        assert_eq!(p.substeps(), 10);
        assert!(p.validate().is_ok());
        let bad = Propagation {
            min_steps: 3,
            max_steps: 2,
            ..p
        };
        let e = bad.validate().unwrap_err().to_string();
        assert!(
            e.starts_with("duration: ") && e.contains("1 ≤ min ≤ max"),
            "{e}"
        );
        // The regression of issue 11: [1, 4e9] steps asked the planners for 96 GB.
        let huge = Propagation {
            max_steps: 4_000_000_000,
            ..p
        };
        assert!(
            huge.validate()
                .unwrap_err()
                .to_string()
                .contains("≤ 1000000 steps")
        );
    }
}
