//! Arm problems (piano-arm's checker and MotionBenchMaker problems) as [`Task`]s.

use crate::task::Task;
use crate::workspace::arm_workspace;
use piano_arm::ArmChecker;
use std::sync::Arc;

/// The task of planning with `checker` (its scene is the problem's) from `start` to any
/// of `goals`. The robot's distance to an obstacle is the smallest separation of any of
/// its collision spheres (f64).
pub fn arm_task<const N: usize>(
    name: String,
    checker: Arc<ArmChecker<N>>,
    start: [f64; N],
    goals: Vec<[f64; N]>,
) -> Task<N> {
    let si = Arc::new(checker.clone().space_information());
    let workspace = arm_workspace(checker.environment());
    let c = checker;
    Task {
        name,
        si,
        start,
        goals,
        workspace,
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
