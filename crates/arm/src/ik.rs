//! Inverse kinematics: a joint configuration that puts one link at a given pose.
//!
//! [`Ik`] solves for the configuration by damped least squares (Levenberg–Marquardt on
//! the link's pose error): each step solves `(J Jᵀ + λ² I) y = e` and moves the joints by
//! `Jᵀ y`, where `J` is the geometric Jacobian of the link (computed from the same f64
//! forward kinematics as [`ArmModel::link_poses`]) and `e` the position error and the
//! rotation vector of the orientation error. The damping keeps steps bounded near
//! singularities, where plain pseudo-inverse steps blow up. Each step is clipped to
//! [`IkParams::max_step`] and projected back into the joint limits.
//!
//! A descent from one start can stall against a joint limit or in a local minimum, so
//! the solver restarts from configurations drawn uniformly within the limits by the
//! generator the caller passes in: the same seed gives the same answer. With
//! [`Ik::solve_collision_free`] an answer also has to pass the arm checker in f64
//! (self-collision and the environment); colliding answers count as failed attempts.
//!
//! ```
//! use piano_arm::{ArmModel, ik::{Ik, IkParams, IkTarget}};
//! use piano_cspace::seeded_rng;
//! use glam::DVec3;
//!
//! // A planar two-link arm, both links 1 long, turning about z.
//! let urdf = r#"<robot name="two">
//!   <link name="base"/><link name="upper"/><link name="fore"/><link name="tip"/>
//!   <joint name="shoulder" type="revolute"><parent link="base"/><child link="upper"/>
//!     <axis xyz="0 0 1"/><limit lower="-3" upper="3"/></joint>
//!   <joint name="elbow" type="revolute"><parent link="upper"/><child link="fore"/>
//!     <origin xyz="1 0 0"/><axis xyz="0 0 1"/><limit lower="-3" upper="3"/></joint>
//!   <joint name="end" type="fixed"><parent link="fore"/><child link="tip"/>
//!     <origin xyz="1 0 0"/></joint>
//! </robot>"#;
//! let model = ArmModel::from_texts((urdf, "two.urdf"), (urdf, "two.urdf"), None)?;
//! let ik = Ik::new(model, "tip")?;
//! let target = IkTarget::position(DVec3::new(1.0, 1.0, 0.0));
//! let s = ik.solve(&target, &IkParams::default(), None, &mut seeded_rng(7))?;
//! // The tip reaches (1, 1): the elbow is bent by a right angle one way or the other.
//! assert!((ik.pose(&s.q).translation - DVec3::new(1.0, 1.0, 0.0)).length() < 1e-4);
//! assert!((s.q[1].abs() - std::f64::consts::FRAC_PI_2).abs() < 1e-3);
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

use crate::model::{Motion, Transform};
use crate::{ArmChecker, ArmModel};
use glam::{DMat3, DQuat, DVec3};
use nalgebra::{DMatrix, DVector};
use rand::{Rng, RngExt};
use std::sync::Arc;

/// The pose asked of the link: a position, and optionally an orientation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IkTarget {
    /// Where the link's origin must be, in the world (robot root) frame.
    pub position: DVec3,
    /// The link frame's orientation in the world frame; `None` leaves it free.
    pub orientation: Option<DMat3>,
}

impl IkTarget {
    /// A position and an orientation.
    pub fn pose(position: DVec3, orientation: DMat3) -> Self {
        IkTarget {
            position,
            orientation: Some(orientation),
        }
    }

    /// A position with the orientation left free.
    pub fn position(position: DVec3) -> Self {
        IkTarget {
            position,
            orientation: None,
        }
    }

    /// The target given by a transform (its rotation and translation).
    pub fn from_transform(t: &Transform) -> Self {
        Self::pose(t.translation, t.rotation)
    }
}

/// The solver's settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IkParams {
    /// Descent steps per attempt (at least 1).
    pub max_iterations: usize,
    /// Attempts after the first (each from a random configuration within the limits).
    pub restarts: usize,
    /// The damping λ (positive): larger is steadier near singularities, slower near the goal.
    pub damping: f64,
    /// Accepted position error, in the model's length unit (metres for the Panda).
    pub position_tolerance: f64,
    /// Accepted orientation error, in radians (the angle of the remaining rotation).
    pub orientation_tolerance: f64,
    /// The largest change of any joint in one step (radians or length units).
    pub max_step: f64,
}

impl Default for IkParams {
    /// 300 steps, 50 restarts, λ = 0.05, 0.1 mm and 1 mrad, steps of at most 0.3.
    fn default() -> Self {
        IkParams {
            max_iterations: 300,
            restarts: 50,
            damping: 0.05,
            position_tolerance: 1e-4,
            orientation_tolerance: 1e-3,
            max_step: 0.3,
        }
    }
}

/// An answer.
#[derive(Clone, Debug, PartialEq)]
pub struct IkSolution {
    /// The configuration (within the joint limits).
    pub q: Vec<f64>,
    /// Its remaining position error.
    pub position_error: f64,
    /// Its remaining orientation error in radians (0 when the orientation was free).
    pub orientation_error: f64,
    /// Which attempt found it (0: the first, from the seed when one was given).
    pub attempt: usize,
    /// Descent steps over all attempts.
    pub iterations: usize,
}

/// Why inverse kinematics gave no answer.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum IkError {
    /// The link is not in the robot.
    #[error("robot \"{robot}\" has no link \"{link}\"")]
    UnknownLink {
        /// The robot.
        robot: String,
        /// The link asked for.
        link: String,
    },
    /// The link does not move with any joint, so no configuration changes its pose.
    #[error("link \"{link}\" of robot \"{robot}\" is not moved by any joint")]
    FixedLink {
        /// The robot.
        robot: String,
        /// The link.
        link: String,
    },
    /// A target or parameter value that cannot be used.
    #[error("inverse kinematics: {field} = {value}: {expected}")]
    BadInput {
        /// The target's or parameter's field.
        field: &'static str,
        /// The value given.
        value: String,
        /// What it must be.
        expected: &'static str,
    },
    /// The seed configuration has the wrong number of values.
    #[error(
        "inverse kinematics: the seed has {found} values, robot \"{robot}\" has {expected} joints"
    )]
    SeedLength {
        /// The robot.
        robot: String,
        /// Its number of joints.
        expected: usize,
        /// The seed's length.
        found: usize,
    },
    /// No attempt reached the target within the tolerances (it may be out of reach).
    #[error(
        "inverse kinematics: no configuration of \"{robot}\" puts \"{link}\" at the target after {attempts} attempts (closest: {best_position_error:.3e} in position, {best_orientation_error:.3e} rad in orientation)"
    )]
    Unreachable {
        /// The robot.
        robot: String,
        /// The link.
        link: String,
        /// Attempts made.
        attempts: usize,
        /// The smallest position error reached (of the attempt with the smallest sum).
        best_position_error: f64,
        /// That attempt's orientation error.
        best_orientation_error: f64,
    },
    /// Attempts reached the target, but every configuration found collides.
    #[error(
        "inverse kinematics: the {reached} configurations of \"{robot}\" that put \"{link}\" at the target all collide ({attempts} attempts)"
    )]
    InCollision {
        /// The robot.
        robot: String,
        /// The link.
        link: String,
        /// Attempts made.
        attempts: usize,
        /// How many of them reached the target (all colliding).
        reached: usize,
    },
}

/// Inverse kinematics for one link of a robot; see the [module](self) page.
#[derive(Clone, Debug)]
pub struct Ik {
    model: Arc<ArmModel>,
    link: usize,
    /// The link and its ancestors whose motion is driven by a coordinate.
    chain: Vec<usize>,
    /// Which coordinates the chain uses.
    used: Vec<bool>,
}

/// The end of one descent.
struct Descent {
    q: Vec<f64>,
    position_error: f64,
    orientation_error: f64,
    iterations: usize,
    reached: bool,
}

impl Ik {
    /// The solver for link `link` of `model`.
    ///
    /// # Errors
    /// [`IkError::UnknownLink`] when the robot has no such link, [`IkError::FixedLink`]
    /// when no joint moves it.
    pub fn new(model: impl Into<Arc<ArmModel>>, link: &str) -> Result<Ik, IkError> {
        let model = model.into();
        let links = model.links();
        let Some(index) = links.iter().position(|l| l.name == link) else {
            return Err(IkError::UnknownLink {
                robot: model.name().to_string(),
                link: link.to_string(),
            });
        };
        let mut chain = Vec::new();
        let mut used = vec![false; model.dof()];
        let mut at = Some(index);
        while let Some(i) = at {
            if let Motion::Revolute { variable, .. } | Motion::Prismatic { variable, .. } =
                links[i].motion
                && variable.multiplier != 0.0
            {
                chain.push(i);
                used[variable.index] = true;
            }
            at = links[i].parent;
        }
        if chain.is_empty() {
            return Err(IkError::FixedLink {
                robot: model.name().to_string(),
                link: link.to_string(),
            });
        }
        Ok(Ik {
            model,
            link: index,
            chain,
            used,
        })
    }

    /// The robot.
    pub fn model(&self) -> &Arc<ArmModel> {
        &self.model
    }

    /// The link's name.
    pub fn link_name(&self) -> &str {
        &self.model.links()[self.link].name
    }

    /// The link's world pose in configuration `q` (forward kinematics, f64).
    pub fn pose(&self, q: &[f64]) -> Transform {
        self.model.link_poses(q)[self.link]
    }

    /// The link's geometric Jacobian in configuration `q`: 6 rows (linear velocity of
    /// the link's origin, then angular velocity, both in the world frame) by one column
    /// per coordinate.
    pub fn jacobian(&self, q: &[f64]) -> DMatrix<f64> {
        let poses = self.model.link_poses(q);
        self.jacobian_at(&poses, 6)
    }

    fn jacobian_at(&self, poses: &[Transform], rows: usize) -> DMatrix<f64> {
        let links = self.model.links();
        let end = poses[self.link].translation;
        let mut j = DMatrix::zeros(rows, self.model.dof());
        for &i in &self.chain {
            let pose = &poses[i];
            match links[i].motion {
                Motion::Revolute { axis, variable } => {
                    let a = pose.rotation * axis;
                    let v = a.cross(end - pose.translation) * variable.multiplier;
                    let w = a * variable.multiplier;
                    for r in 0..3 {
                        j[(r, variable.index)] += v[r];
                        if rows == 6 {
                            j[(r + 3, variable.index)] += w[r];
                        }
                    }
                }
                Motion::Prismatic { axis, variable } => {
                    let v = pose.rotation * axis * variable.multiplier;
                    for r in 0..3 {
                        j[(r, variable.index)] += v[r];
                    }
                }
                Motion::Fixed => {}
            }
        }
        j
    }

    /// A configuration that puts the link at `target`, within the joint limits.
    ///
    /// The first attempt starts from `seed` when given (the nearest answer to a known
    /// configuration, say the arm's current one), otherwise from a random configuration;
    /// every further attempt from a random one drawn from `rng`. Coordinates that do not
    /// move the link keep the seed's values (or the first random draw's).
    ///
    /// # Errors
    /// [`IkError::BadInput`] for a non-finite target or unusable parameters,
    /// [`IkError::SeedLength`] for a seed of the wrong length, [`IkError::Unreachable`]
    /// when no attempt gets within the tolerances.
    pub fn solve<R: Rng + ?Sized>(
        &self,
        target: &IkTarget,
        params: &IkParams,
        seed: Option<&[f64]>,
        rng: &mut R,
    ) -> Result<IkSolution, IkError> {
        self.solve_valid(target, params, seed, rng, |_| true)
    }

    /// Like [`Ik::solve`], but an answer must also pass `checker` in f64
    /// ([`ArmChecker::is_valid_f64`]: joint limits, self-collision, the environment).
    ///
    /// # Errors
    /// As [`Ik::solve`]; [`IkError::InCollision`] when attempts reached the target but
    /// every configuration they found collides; [`IkError::SeedLength`] also when the
    /// checker's robot has a different number of joints.
    pub fn solve_collision_free<const N: usize, R: Rng + ?Sized>(
        &self,
        checker: &ArmChecker<N>,
        target: &IkTarget,
        params: &IkParams,
        seed: Option<&[f64]>,
        rng: &mut R,
    ) -> Result<IkSolution, IkError> {
        if self.model.dof() != N {
            return Err(IkError::SeedLength {
                robot: self.model.name().to_string(),
                expected: self.model.dof(),
                found: N,
            });
        }
        self.solve_valid(target, params, seed, rng, |q| {
            let q: [f64; N] = std::array::from_fn(|i| q[i]);
            checker.is_valid_f64(&q)
        })
    }

    /// Like [`Ik::solve`], with any acceptance test: an answer must also satisfy
    /// `valid` (for example a collision check with a held object attached).
    ///
    /// # Errors
    /// As [`Ik::solve_collision_free`].
    pub fn solve_valid<R: Rng + ?Sized>(
        &self,
        target: &IkTarget,
        params: &IkParams,
        seed: Option<&[f64]>,
        rng: &mut R,
        mut valid: impl FnMut(&[f64]) -> bool,
    ) -> Result<IkSolution, IkError> {
        check_input(target, params)?;
        let dof = self.model.dof();
        if let Some(s) = seed
            && s.len() != dof
        {
            return Err(IkError::SeedLength {
                robot: self.model.name().to_string(),
                expected: dof,
                found: s.len(),
            });
        }
        let (lower, upper) = (self.model.lower(), self.model.upper());
        let mut iterations = 0;
        let mut reached = 0;
        let mut best: Option<(f64, f64)> = None;
        let mut base: Option<Vec<f64>> = seed.map(|s| {
            s.iter()
                .zip(lower.iter().zip(upper))
                .map(|(v, (lo, hi))| v.clamp(*lo, *hi))
                .collect()
        });
        for attempt in 0..=params.restarts {
            let start: Vec<f64> = match (&base, attempt) {
                (Some(b), 0) => b.clone(),
                _ => {
                    let draw: Vec<f64> = (0..dof)
                        .map(|i| {
                            if lower[i] < upper[i] {
                                rng.random_range(lower[i]..=upper[i])
                            } else {
                                lower[i]
                            }
                        })
                        .collect();
                    let b = base.get_or_insert_with(|| draw.clone());
                    (0..dof)
                        .map(|i| if self.used[i] { draw[i] } else { b[i] })
                        .collect()
                }
            };
            let d = self.descend(start, target, params);
            iterations += d.iterations;
            let sum = d.position_error + d.orientation_error;
            if best.is_none_or(|(p, o)| sum < p + o) {
                best = Some((d.position_error, d.orientation_error));
            }
            if d.reached {
                reached += 1;
                if valid(&d.q) {
                    return Ok(IkSolution {
                        q: d.q,
                        position_error: d.position_error,
                        orientation_error: d.orientation_error,
                        attempt,
                        iterations,
                    });
                }
            }
        }
        let attempts = params.restarts + 1;
        let (robot, link) = (self.model.name().to_string(), self.link_name().to_string());
        if reached > 0 {
            return Err(IkError::InCollision {
                robot,
                link,
                attempts,
                reached,
            });
        }
        let (p, o) = best.unwrap_or((f64::INFINITY, f64::INFINITY));
        Err(IkError::Unreachable {
            robot,
            link,
            attempts,
            best_position_error: p,
            best_orientation_error: o,
        })
    }

    /// One damped-least-squares descent from `q`.
    fn descend(&self, mut q: Vec<f64>, target: &IkTarget, params: &IkParams) -> Descent {
        let (lower, upper) = (self.model.lower(), self.model.upper());
        let rows = if target.orientation.is_some() { 6 } else { 3 };
        let lambda2 = params.damping * params.damping;
        // Progress is judged every `WINDOW` steps: a descent that did not cut its error
        // by a hundredth over a window is stuck, and the next attempt is started.
        const WINDOW: usize = 30;
        let mut window_start = f64::INFINITY;
        let mut steps = 0;
        loop {
            let poses = self.model.link_poses(&q);
            let (e, ep, eo) = pose_error(&poses[self.link], target);
            let reached = ep <= params.position_tolerance && eo <= params.orientation_tolerance;
            if reached || steps >= params.max_iterations {
                return Descent {
                    q,
                    position_error: ep,
                    orientation_error: eo,
                    iterations: steps,
                    reached,
                };
            }
            let total = ep + eo;
            if steps % WINDOW == 0 {
                if steps > 0 && total > 0.99 * window_start {
                    return Descent {
                        q,
                        position_error: ep,
                        orientation_error: eo,
                        iterations: steps,
                        reached: false,
                    };
                }
                window_start = total;
            }
            let j = self.jacobian_at(&poses, rows);
            let e = DVector::from_iterator(rows, e.into_iter().take(rows));
            let mut a = &j * j.transpose();
            for r in 0..rows {
                a[(r, r)] += lambda2;
            }
            // J Jᵀ + λ² I is symmetric positive definite for λ > 0.
            let Some(chol) = a.cholesky() else {
                return Descent {
                    q,
                    position_error: ep,
                    orientation_error: eo,
                    iterations: steps,
                    reached: false,
                };
            };
            let dq = j.transpose() * chol.solve(&e);
            let largest = dq.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            let scale = if largest > params.max_step {
                params.max_step / largest
            } else {
                1.0
            };
            for (i, v) in q.iter_mut().enumerate() {
                *v = (*v + scale * dq[i]).clamp(lower[i], upper[i]);
            }
            steps += 1;
        }
    }
}

/// The error of `pose` against `target`: `[position error; rotation vector]` and the two
/// magnitudes (the orientation part is zero when the orientation is free).
fn pose_error(pose: &Transform, target: &IkTarget) -> ([f64; 6], f64, f64) {
    let dp = target.position - pose.translation;
    let w = match target.orientation {
        Some(r) => rotation_vector(r * pose.rotation.transpose()),
        None => DVec3::ZERO,
    };
    ([dp.x, dp.y, dp.z, w.x, w.y, w.z], dp.length(), w.length())
}

/// The axis times the angle (in [0, π]) of a rotation matrix.
fn rotation_vector(r: DMat3) -> DVec3 {
    let q = DQuat::from_mat3(&r).normalize();
    let (v, w) = (DVec3::new(q.x, q.y, q.z), q.w);
    let (v, w) = if w < 0.0 { (-v, -w) } else { (v, w) };
    let s = v.length();
    if s < 1e-12 {
        return 2.0 * v;
    }
    v * (2.0 * s.atan2(w) / s)
}

fn check_input(target: &IkTarget, params: &IkParams) -> Result<(), IkError> {
    let bad = |field, value: String, expected| {
        Err(IkError::BadInput {
            field,
            value,
            expected,
        })
    };
    if !target.position.is_finite() {
        return bad(
            "target.position",
            format!("{:?}", target.position),
            "three finite numbers",
        );
    }
    if let Some(r) = target.orientation {
        let orthonormal = (r.transpose() * r - DMat3::IDENTITY)
            .to_cols_array()
            .iter()
            .all(|v| v.abs() < 1e-6)
            && (r.determinant() - 1.0).abs() < 1e-6;
        if !r.is_finite() || !orthonormal {
            return bad(
                "target.orientation",
                format!("{:?}", r.to_cols_array()),
                "a rotation matrix (orthonormal, determinant 1)",
            );
        }
    }
    if params.max_iterations == 0 {
        return bad("max_iterations", "0".into(), "at least 1");
    }
    let positive: [(&'static str, f64); 4] = [
        ("damping", params.damping),
        ("position_tolerance", params.position_tolerance),
        ("orientation_tolerance", params.orientation_tolerance),
        ("max_step", params.max_step),
    ];
    for (field, v) in positive {
        if !(v.is_finite() && v > 0.0) {
            return bad(field, v.to_string(), "a positive finite number");
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rotation_vector_is_the_axis_angle() {
        let axis = DVec3::new(1.0, 2.0, -2.0).normalize();
        for angle in [0.0, 1e-7, 0.3, 2.0, 3.1] {
            let w = rotation_vector(DMat3::from_axis_angle(axis, angle));
            assert!((w - axis * angle).length() < 1e-9, "{angle}: {w}");
        }
    }
}
