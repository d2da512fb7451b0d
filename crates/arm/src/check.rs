//! One call that validates a robot (URDF, spherised URDF, SRDF) and a problem file
//! together, for `piano check` and for users who bring their own arm problems.

use crate::ArmError;
use crate::mbm::ProblemSet;
use crate::model::ArmModel;
use crate::urdf::{DisabledPairs, Robot, SphereModel, read_file};
use piano_cspace::RealVectorSpace;
use std::path::Path;

/// What [`check_problem_files`] found in files that passed.
#[derive(Clone, Debug, PartialEq)]
pub struct ProblemFilesReport {
    /// The robot's name.
    pub robot: String,
    /// Its movable joints.
    pub dof: usize,
    /// Its collision spheres.
    pub spheres: usize,
    /// The link pairs checked for self-collision (after the SRDF's disabled pairs).
    pub self_pairs: usize,
    /// The problem set's name.
    pub set: String,
    /// Problems in the file.
    pub problems: usize,
    /// Problems the file marks valid.
    pub marked_valid: usize,
    /// Obstacles over all problems.
    pub obstacles: usize,
    /// Indices of problems marked valid whose start is in collision (checked in f64):
    /// not an error of the file's form, but such a problem cannot be solved.
    pub colliding_starts: Vec<u32>,
    /// Indices of problems marked valid all of whose goals are in collision.
    pub colliding_goals: Vec<u32>,
}

/// Reads and validates a robot and a MotionBenchMaker-format problem file together.
///
/// `urdf` gives the kinematics, `spherised_urdf` the collision spheres (it may be the same
/// file), `srdf` the disabled self-collision pairs (optional).
///
/// # Behavior
/// Checks, in this order, stopping at the first error: each robot file (well-formed XML,
/// supported joints, one tree, spheres only, known links; every error names the file and
/// line); the problem file (JSON syntax and schema, naming the file, line and field;
/// values in range, naming the field and its line); that the file's `joint_names` are the
/// robot's movable joints in order; that every start and goal lies within the robot's
/// joint limits; and that the limits can bound a joint space. Then every problem marked
/// valid is checked in f64 for a colliding start or all goals colliding, and those are
/// listed in the report.
///
/// # Errors
/// The first [`ArmError`] met; a value outside the joint limits is
/// [`ArmError::BadField`] on `problems[i].start[j]` or `problems[i].goals[k][j]` with the
/// allowed range.
pub fn check_problem_files(
    problems: &Path,
    urdf: &Path,
    spherised_urdf: &Path,
    srdf: Option<&Path>,
) -> Result<ProblemFilesReport, ArmError> {
    let robot = Robot::from_urdf_file(urdf)?;
    let spheres = SphereModel::from_urdf_file(spherised_urdf)?;
    let disabled = srdf.map(DisabledPairs::from_srdf_file).transpose()?;
    let model = ArmModel::new(&robot, &spheres, disabled.as_ref())?;
    let text = read_file(problems)?;
    let file = problems.display().to_string();
    let set = ProblemSet::parse(&text, &file)?;
    set.check_robot(&model).map_err(|e| e.located_in(&text))?;
    let (lo, hi) = (model.lower(), model.upper());
    let outside = |field: String, j: usize| {
        ArmError::BadField {
            file: file.clone(),
            line: None,
            field,
            expected: format!(
                "joint \"{}\" within its limits [{}, {}]",
                model.joint_names()[j],
                lo[j],
                hi[j]
            ),
        }
        .located_in(&text)
    };
    for (pi, p) in set.problems.iter().enumerate() {
        if let Some(j) = (0..p.start.len()).find(|&j| !(lo[j]..=hi[j]).contains(&p.start[j])) {
            return Err(outside(format!("problems[{pi}].start[{j}]"), j));
        }
        for (gi, g) in p.goals.iter().enumerate() {
            if let Some(j) = (0..g.len()).find(|&j| !(lo[j]..=hi[j]).contains(&g[j])) {
                return Err(outside(format!("problems[{pi}].goals[{gi}][{j}]"), j));
            }
        }
    }
    // The test ArmChecker::new makes of each joint: its limits must bound a joint space.
    for j in 0..model.dof() {
        if RealVectorSpace::new([lo[j]], [hi[j]]).is_err() {
            return Err(ArmError::BadLimits {
                robot: model.name().to_string(),
                joint: model.joint_names()[j].clone(),
                lower: lo[j],
                upper: hi[j],
            });
        }
    }
    let mut report = ProblemFilesReport {
        robot: model.name().to_string(),
        dof: model.dof(),
        spheres: model.spheres().len(),
        self_pairs: model.self_pairs().len(),
        set: set.set.clone(),
        problems: set.problems.len(),
        marked_valid: set.problems.iter().filter(|p| p.valid).count(),
        obstacles: set.problems.iter().map(|p| p.obstacles.len()).sum(),
        colliding_starts: Vec::new(),
        colliding_goals: Vec::new(),
    };
    for p in set.problems.iter().filter(|p| p.valid) {
        let env = set.environment(p);
        if !model.is_valid_scalar(&p.start, &env) {
            report.colliding_starts.push(p.index);
        }
        if !p.goals.iter().any(|g| model.is_valid_scalar(g, &env)) {
            report.colliding_goals.push(p.index);
        }
    }
    Ok(report)
}
