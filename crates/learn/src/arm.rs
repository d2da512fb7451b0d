//! Arm problems (piano-arm's checker and MotionBenchMaker problems) as [`Task`]s.

use crate::task::Task;
use crate::workspace::{PrimitiveFrame, arm_workspace};
use piano_arm::{ArmChecker, LANES};
use std::sync::Arc;

/// The primitive frame of piano-arm's arms: the base at the world origin (piano-arm
/// places the model's root link there) and joint 0 turning the arm about the world's
/// vertical axis (the Panda's first joint: axis z, origin on the base's axis).
pub const ARM_FRAME: PrimitiveFrame = PrimitiveFrame::BaseYaw {
    base: [0.0, 0.0],
    joint: 0,
};

/// The task of planning with `checker` (its scene is the problem's) from `start` to any
/// of `goals`. The robot's distance to an obstacle is the smallest separation of any of
/// its collision spheres (f64). [`Task::checks`] counts f64 state checks plus 8 per
/// block of the rake. Local primitives are described in [`ARM_FRAME`].
pub fn arm_task<const N: usize>(
    name: String,
    checker: Arc<ArmChecker<N>>,
    start: [f64; N],
    goals: Vec<[f64; N]>,
) -> Task<N> {
    let si = Arc::new(checker.clone().space_information());
    let workspace = arm_workspace(checker.environment());
    let (counted, counted_si) = (checker.clone(), si.clone());
    let c = checker;
    Task {
        // Each rake motion is one state check in the space information's counts; count
        // the configurations its blocks tested instead.
        checks: Arc::new(move || {
            let rake = counted.rake_counts();
            counted_si.counts().state_checks - rake.motions.min(counted_si.counts().state_checks)
                + rake.blocks * LANES as u64
        }),
        name,
        si,
        start,
        goals,
        workspace,
        frame: ARM_FRAME,
        separations: Arc::new(move |q: &[f64; N]| {
            let spheres = c.model().world_spheres(q);
            c.environment()
                .obstacles
                .iter()
                .map(|o| {
                    spheres
                        .iter()
                        .map(|(centre, r)| o.separation(*centre, *r))
                        .fold(f64::INFINITY, f64::min)
                })
                .collect()
        }),
    }
}
