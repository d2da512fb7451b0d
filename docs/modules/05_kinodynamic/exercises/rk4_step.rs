//! Exercise 5.1 — one Runge–Kutta step.
//!
//! A kinodynamic planner moves its tree by *integrating* the dynamics `ẋ = f(x, u)` with
//! the control `u` held. Explicit Euler (`x + h·f(x, u)`) is first order: its error per
//! unit time shrinks only like `h`. The classic fourth-order Runge–Kutta method samples
//! the slope four times per step,
//!
//! ```text
//! k1 = f(x)
//! k2 = f(x + (h/2)·k1)
//! k3 = f(x + (h/2)·k2)
//! k4 = f(x + h·k3)
//! x' = x + h·(k1 + 2·k2 + 2·k3 + k4)/6
//! ```
//!
//! and its error shrinks like `h⁴`. Implement it for any piano `ControlSystem`: its
//! `derivative(&x, &u)` is `f`, and states and controls are small arrays
//! (`x.as_ref()[i]` reads component `i`, `y.as_mut()[i]` writes it).
//!
//! Run the tests with `cargo test -p piano-exercises --features unsolved -- m05_rk4_step`.

use piano_kinodynamic::ControlSystem;

/// One RK4 step of length `h` from `x` with `u` held.
pub fn rk4_step<Sys: ControlSystem>(
    sys: &Sys,
    x: &Sys::Vector,
    u: &Sys::Control,
    h: f64,
) -> Sys::Vector {
    // Hint: start from `let mut t = *x;` to build the stage states, and write the result
    // into a copy of `x` component by component.
    let _ = (sys, u, h);
    todo!("integrate one RK4 step from {x:?}")
}

#[cfg(test)]
mod tests {
    use super::rk4_step;
    use piano_cspace::{SE2Space, Se2, StateSpace};
    use piano_kinodynamic::system::rk4_substep;
    use piano_kinodynamic::{ControlSystem, DoubleIntegrator, KinematicCar, Unicycle};

    #[test]
    fn agrees_with_pianos_integrator() {
        let car = KinematicCar::ompl(SE2Space::new([-50.0; 2], [50.0; 2]));
        for i in 0..50 {
            let a = i as f64 * 0.37;
            let x = [a.sin() * 10.0, a.cos() * 5.0, (a * 1.7).sin() * 3.0];
            let u = [5.0 * (a * 0.9).cos(), 0.5 * (a * 1.3).sin()];
            let mut want = x;
            rk4_substep(&car, &mut want, &u, 0.01);
            let got = rk4_step(&car, &x, &u, 0.01);
            for k in 0..3 {
                assert!(
                    (got[k] - want[k]).abs() < 1e-12,
                    "x = {x:?}, u = {u:?}: got {got:?}, want {want:?}"
                );
            }
        }
    }

    #[test]
    fn fourth_order_on_a_circle() {
        // A unicycle with constant speed and turn rate drives a circle of radius v/ω: the
        // exact end after time T is known. Halving h must shrink the error about 16×.
        let uni = Unicycle::new(SE2Space::new([-50.0; 2], [50.0; 2]), 2.0, 2.0).unwrap();
        let (v, w, t): (f64, f64, f64) = (1.5, 1.2, 2.0);
        let exact = [v / w * (w * t).sin(), v / w * (1.0 - (w * t).cos())];
        let error = |n: usize| {
            let h = t / n as f64;
            let mut x = [0.0, 0.0, 0.0];
            for _ in 0..n {
                x = rk4_step(&uni, &x, &[v, w], h);
            }
            ((x[0] - exact[0]).powi(2) + (x[1] - exact[1]).powi(2)).sqrt()
        };
        let (e1, e2) = (error(10), error(20));
        let order = (e1 / e2).log2();
        assert!(e1 < 1e-3, "error {e1} with 10 steps");
        assert!(
            (order - 4.0).abs() < 0.3,
            "observed order {order} (errors {e1}, {e2})"
        );
    }

    #[test]
    fn exact_for_the_double_integrator() {
        // Position is quadratic in time under constant acceleration: RK4 integrates it exactly.
        let di = DoubleIntegrator::new([-50.0; 2], [50.0; 2], 10.0, 2.0, 0.5).unwrap();
        let x = [1.0, -2.0, 0.5, 0.25];
        let u = [0.8, -1.1];
        let h = 0.7;
        let y = rk4_step(&di, &x, &u, h);
        let want = [
            1.0 + 0.5 * h + 0.5 * 0.8 * h * h,
            -2.0 + 0.25 * h - 0.5 * 1.1 * h * h,
            0.5 + 0.8 * h,
            0.25 - 1.1 * h,
        ];
        for k in 0..4 {
            assert!((y[k] - want[k]).abs() < 1e-12, "{y:?} vs {want:?}");
        }
        let _ = di.space().name();
        let _ = Se2::new(0.0, 0.0, 0.0);
    }
}
