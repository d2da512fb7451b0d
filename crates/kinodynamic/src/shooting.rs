//! The shooting method for the two-point boundary-value problem: find controls that
//! drive the system from one state exactly to another.
//!
//! # Method
//! The horizon `T` is cut into `K` segments with one constant control each; the unknowns
//! are those `K·M` control values `z`. Integrating from the start gives the end state as
//! a function of `z`, and the residual `r(z) = end(z) − goal` (angles the short way
//! round) must vanish. Newton's method on this underdetermined system takes the
//! minimum-norm step `Δz = −Jᵀ(JJᵀ + λI)⁻¹ r` (Gauss–Newton with a tiny Levenberg–Marquardt
//! damping `λ`), with the Jacobian `J` by forward differences and a backtracking line
//! search; the controls are clamped into their bounds after every step.
//!
//! # Failure cases (reported, never hidden)
//! * [`ShootingError::Singular`]: `JJᵀ` has no inverse — some state direction cannot be
//!   influenced by the controls at the current guess. The classic case is the car at zero
//!   speed: steering does nothing, so the lateral and heading errors cannot be corrected.
//! * [`ShootingError::NotConverged`]: the residual stops decreasing above the tolerance.
//!   Typical causes: the goal is farther than the horizon and the control bounds allow
//!   (saturated controls), or the guess lies in the basin of a local minimum (a goal
//!   behind the car, reached by the forward guess only with a loop).
//!
//! # Complexity
//! Per iteration `K·M + 1` integrations of the horizon and an `N × N` solve.
//!
//! # References
//! J. Stoer and R. Bulirsch, "Introduction to Numerical Analysis", §7.3 (shooting
//! methods). S. M. LaValle, "Planning Algorithms", §14.1 (the BVP as the steering problem
//! of kinodynamic planning).

use crate::propagate::StateOf;
use crate::system::{ControlSystem, RealArray, rk4_substep};
use piano_cspace::Real;

/// Parameters of [`shoot`].
#[derive(Clone, Debug, PartialEq)]
pub struct ShootingParams {
    /// `K`, the number of constant-control segments.
    pub segments: usize,
    /// `T`, the horizon (total duration).
    pub duration: Real,
    /// RK4 substeps per segment.
    pub substeps: usize,
    /// Newton iterations before giving up.
    pub max_iterations: usize,
    /// Residual norm (Euclidean, in the vector layout) that counts as solved.
    pub tolerance: Real,
    /// The initial controls (one per segment); `None`: every segment at the centre of the
    /// control box, with the first component (a car's speed) at a quarter of its range
    /// above it.
    pub initial: Option<Vec<Vec<Real>>>,
}

impl Default for ShootingParams {
    fn default() -> Self {
        Self {
            segments: 3,
            duration: 4.0,
            substeps: 40,
            max_iterations: 60,
            tolerance: 1e-8,
            initial: None,
        }
    }
}

/// A solution: the controls of the segments, each held for `segment_duration`.
#[derive(Clone, Debug, PartialEq)]
pub struct ShootingSolution<C> {
    /// One control per segment.
    pub controls: Vec<C>,
    /// The duration of every segment (`T / K`).
    pub segment_duration: Real,
    /// Newton iterations used.
    pub iterations: usize,
    /// The final residual norm.
    pub residual: Real,
}

/// Why the shooting method failed.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ShootingError {
    /// The Jacobian lost rank: the controls cannot move the end state in some direction.
    #[error(
        "the Jacobian is singular at iteration {iteration}: the controls cannot move the end state in some direction (a car at zero speed cannot steer)"
    )]
    Singular {
        /// The iteration.
        iteration: usize,
    },
    /// The residual stopped decreasing.
    #[error(
        "no convergence after {iterations} iterations: the residual stays at {residual:.3e} (the goal may be out of reach for this horizon and these control bounds)"
    )]
    NotConverged {
        /// Iterations done.
        iterations: usize,
        /// The best residual norm reached.
        residual: Real,
    },
    /// Parameters that make no sense.
    #[error("invalid shooting parameters: {0}")]
    InvalidParameters(String),
}

fn end_state<Sys: ControlSystem>(
    sys: &Sys,
    from: &StateOf<Sys>,
    z: &[Real],
    p: &ShootingParams,
) -> StateOf<Sys> {
    let m = Sys::Control::LEN;
    let h = p.duration / (p.segments * p.substeps) as Real;
    let mut x = sys.to_vector(from);
    for k in 0..p.segments {
        let mut u = Sys::Control::default();
        u.as_mut().copy_from_slice(&z[k * m..(k + 1) * m]);
        for _ in 0..p.substeps {
            rk4_substep(sys, &mut x, &u, h);
        }
    }
    sys.state_from_vector(&x)
}

fn residual<Sys: ControlSystem>(
    sys: &Sys,
    from: &StateOf<Sys>,
    to: &StateOf<Sys>,
    z: &[Real],
    p: &ShootingParams,
) -> Vec<Real> {
    let end = end_state(sys, from, z, p);
    let e = sys.state_error(to, &end);
    e.as_ref().to_vec()
}

fn norm(v: &[Real]) -> Real {
    v.iter().map(|x| x * x).sum::<Real>().sqrt()
}

/// Solves `A x = b` (A is n × n, row-major) by Gaussian elimination with partial pivoting;
/// `None` when A is singular (a pivot below `1e-9` times the largest entry).
fn solve(mut a: Vec<Real>, mut b: Vec<Real>, n: usize) -> Option<Vec<Real>> {
    let scale = a.iter().fold(0.0_f64, |s, x| s.max(x.abs())).max(1e-300);
    for col in 0..n {
        let piv =
            (col..n).max_by(|&i, &j| a[i * n + col].abs().total_cmp(&a[j * n + col].abs()))?;
        if a[piv * n + col].abs() < 1e-9 * scale {
            return None;
        }
        if piv != col {
            for k in 0..n {
                a.swap(piv * n + k, col * n + k);
            }
            b.swap(piv, col);
        }
        for row in col + 1..n {
            let f = a[row * n + col] / a[col * n + col];
            for k in col..n {
                a[row * n + k] -= f * a[col * n + k];
            }
            b[row] -= f * b[col];
        }
    }
    let mut x = vec![0.0; n];
    for row in (0..n).rev() {
        let mut s = b[row];
        for k in row + 1..n {
            s -= a[row * n + k] * x[k];
        }
        x[row] = s / a[row * n + row];
    }
    Some(x)
}

/// Finds `K` constant controls that drive `system` from `from` to `to` in time `T`.
///
/// # Example
/// ```
/// use piano_kinodynamic::{shoot, ShootingParams, KinematicCar};
/// use piano_cspace::{SE2Space, Se2};
/// let car = KinematicCar::new(SE2Space::new([-10.0; 2], [10.0; 2]), 1.0, 2.0, 0.7).unwrap();
/// let goal = Se2::new(3.0, 1.0, 0.5);
/// let s = shoot(&car, &Se2::new(0.0, 0.0, 0.0), &goal, &ShootingParams::default()).unwrap();
/// assert!(s.residual < 1e-8);
/// ```
pub fn shoot<Sys: ControlSystem>(
    system: &Sys,
    from: &StateOf<Sys>,
    to: &StateOf<Sys>,
    params: &ShootingParams,
) -> Result<ShootingSolution<Sys::Control>, ShootingError> {
    let p = params;
    if p.segments == 0 || p.substeps == 0 || !(p.duration.is_finite() && p.duration > 0.0) {
        return Err(ShootingError::InvalidParameters(format!(
            "need segments ≥ 1, substeps ≥ 1 and a positive duration, got {}, {}, {}",
            p.segments, p.substeps, p.duration
        )));
    }
    let m = Sys::Control::LEN;
    let n = Sys::Vector::LEN;
    let bounds = system.control_bounds();
    let (lo, hi) = (bounds.low.as_ref(), bounds.high.as_ref());
    let mut z: Vec<Real> = match &p.initial {
        Some(init) => {
            if init.len() != p.segments || init.iter().any(|u| u.len() != m) {
                return Err(ShootingError::InvalidParameters(format!(
                    "the initial guess needs {} controls of {m} values",
                    p.segments
                )));
            }
            init.iter().flatten().copied().collect()
        }
        None => (0..p.segments)
            .flat_map(|_| {
                (0..m).map(|i| {
                    let c = 0.5 * (lo[i] + hi[i]);
                    if i == 0 {
                        c + 0.25 * (hi[i] - lo[i])
                    } else {
                        c
                    }
                })
            })
            .collect(),
    };
    let clamp = |z: &mut Vec<Real>| {
        for (k, v) in z.iter_mut().enumerate() {
            *v = v.clamp(lo[k % m], hi[k % m]);
        }
    };
    clamp(&mut z);
    let mut r = residual(system, from, to, &z, p);
    let mut rn = norm(&r);
    let cols = z.len();
    for it in 0..p.max_iterations {
        if rn <= p.tolerance {
            return Ok(solution::<Sys>(&z, p, it, rn));
        }
        // Jacobian by forward differences, column by column.
        let mut jac = vec![0.0; n * cols];
        for c in 0..cols {
            let eps = 1e-7 * (1.0 + z[c].abs());
            let mut zc = z.clone();
            zc[c] += eps;
            let rc = residual(system, from, to, &zc, p);
            for i in 0..n {
                jac[i * cols + c] = (rc[i] - r[i]) / eps;
            }
        }
        // (J Jᵀ + λI) y = −r, Δz = Jᵀ y.
        let mut jjt = vec![0.0; n * n];
        for i in 0..n {
            for j in 0..n {
                jjt[i * n + j] = (0..cols)
                    .map(|c| jac[i * cols + c] * jac[j * cols + c])
                    .sum();
            }
        }
        let trace: Real = (0..n).map(|i| jjt[i * n + i]).sum();
        for i in 0..n {
            jjt[i * n + i] += 1e-12 * trace.max(1e-300);
        }
        let y = solve(jjt, r.iter().map(|x| -x).collect(), n)
            .ok_or(ShootingError::Singular { iteration: it })?;
        let dz: Vec<Real> = (0..cols)
            .map(|c| (0..n).map(|i| jac[i * cols + c] * y[i]).sum())
            .collect();
        // Backtracking line search on the residual norm.
        let mut step = 1.0;
        let mut improved = false;
        for _ in 0..30 {
            let mut trial: Vec<Real> = z.iter().zip(&dz).map(|(a, d)| a + step * d).collect();
            clamp(&mut trial);
            let rt = residual(system, from, to, &trial, p);
            let rtn = norm(&rt);
            if rtn < rn {
                z = trial;
                r = rt;
                rn = rtn;
                improved = true;
                break;
            }
            step *= 0.5;
        }
        if !improved {
            return Err(ShootingError::NotConverged {
                iterations: it + 1,
                residual: rn,
            });
        }
    }
    if rn <= p.tolerance {
        return Ok(solution::<Sys>(&z, p, p.max_iterations, rn));
    }
    Err(ShootingError::NotConverged {
        iterations: p.max_iterations,
        residual: rn,
    })
}

fn solution<Sys: ControlSystem>(
    z: &[Real],
    p: &ShootingParams,
    iterations: usize,
    residual: Real,
) -> ShootingSolution<Sys::Control> {
    let m = Sys::Control::LEN;
    ShootingSolution {
        controls: (0..p.segments)
            .map(|k| {
                let mut u = Sys::Control::default();
                u.as_mut().copy_from_slice(&z[k * m..(k + 1) * m]);
                u
            })
            .collect(),
        segment_duration: p.duration / p.segments as Real,
        iterations,
        residual,
    }
}

/// Integrates a shooting solution from `from` (RK4 with the solution's substeps), for
/// checking it.
pub fn integrate_solution<Sys: ControlSystem>(
    system: &Sys,
    from: &StateOf<Sys>,
    solution: &ShootingSolution<Sys::Control>,
    substeps: usize,
) -> StateOf<Sys> {
    let h = solution.segment_duration / substeps.max(1) as Real;
    let mut x = system.to_vector(from);
    for u in &solution.controls {
        for _ in 0..substeps.max(1) {
            rk4_substep(system, &mut x, u, h);
        }
    }
    system.state_from_vector(&x)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::systems::{DoubleIntegrator, KinematicCar};
    use piano_cspace::{SE2Space, Se2, StateSpace};

    fn car() -> KinematicCar {
        KinematicCar::new(SE2Space::new([-20.0; 2], [20.0; 2]), 1.0, 2.0, 0.7).unwrap()
    }

    #[test]
    fn reaches_reachable_poses_exactly() {
        let car = car();
        let p = ShootingParams::default();
        for goal in [
            Se2::new(3.0, 1.0, 0.5),
            Se2::new(4.0, -2.0, -0.8),
            Se2::new(2.0, 0.0, 0.0),
            Se2::new(3.0, 2.5, 1.6),
        ] {
            let s = shoot(&car, &Se2::new(0.0, 0.0, 0.0), &goal, &p)
                .unwrap_or_else(|e| panic!("{goal:?}: {e}"));
            let end = integrate_solution(&car, &Se2::new(0.0, 0.0, 0.0), &s, p.substeps);
            assert!(
                car.space().distance(&end, &goal) < 1e-6,
                "{goal:?}: ends at {end:?}"
            );
            assert!(s.controls.iter().all(|u| car.control_bounds().contains(u)));
        }
        // The double integrator: from rest to a moving state.
        let di = DoubleIntegrator::new([-10.0; 2], [10.0; 2], 3.0, 2.0, 0.5).unwrap();
        let goal = ([2.0, 1.0], [0.5, -0.5]);
        let s = shoot(
            &di,
            &([0.0, 0.0], [0.0, 0.0]),
            &goal,
            &ShootingParams { duration: 3.0, ..p },
        )
        .unwrap();
        let end = integrate_solution(&di, &([0.0, 0.0], [0.0, 0.0]), &s, 40);
        assert!(di.space().distance(&end, &goal) < 1e-6);
    }

    #[test]
    fn failure_cases_are_reported() {
        let car = car();
        // Out of reach: 30 units in 4 s at 2 units/s.
        let far = shoot(
            &car,
            &Se2::new(0.0, 0.0, 0.0),
            &Se2::new(19.0, 19.0, 0.0),
            &ShootingParams::default(),
        );
        assert!(
            matches!(far, Err(ShootingError::NotConverged { .. })),
            "{far:?}"
        );
        // Zero speed: steering has no effect, the Jacobian is singular.
        let zero = ShootingParams {
            initial: Some(vec![vec![0.0, 0.0]; 3]),
            ..ShootingParams::default()
        };
        let stuck = shoot(
            &car,
            &Se2::new(0.0, 0.0, 0.0),
            &Se2::new(2.0, 1.0, 0.3),
            &zero,
        );
        assert!(
            matches!(stuck, Err(ShootingError::Singular { iteration: 0 })),
            "{stuck:?}"
        );
        let bad = shoot(
            &car,
            &Se2::new(0.0, 0.0, 0.0),
            &Se2::new(2.0, 1.0, 0.3),
            &ShootingParams {
                segments: 0,
                ..ShootingParams::default()
            },
        );
        assert!(matches!(bad, Err(ShootingError::InvalidParameters(_))));
    }
}
