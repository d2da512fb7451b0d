//! The planar blocks world: where the blocks are, what the gripper carries, and the
//! motions between grasp and placement configurations, planned by piano-sampling's
//! RRT-Connect and checked exactly (a translating box sweeps a box).

use crate::scene::{CONTACT_TOLERANCE, GRASP_GAP, Rect, Scene};
use piano_cspace::problem::PlanningProblem;
use piano_cspace::validity::{SpaceInformation, StateValidityChecker};
use piano_cspace::{RealVectorSpace, seeded_rng};
use piano_sampling::{Planner, RrtConnect, Termination};
use std::sync::Arc;

/// A configuration of the gripper: its bottom edge's middle point.
pub type Conf = [f64; 2];

/// The geometric state the symbolic state describes: each block's x on the table (or
/// `None` while held) and the held block.
#[derive(Clone, Debug, PartialEq)]
pub struct World {
    /// The x of each resting block's centre (index: the problem's block order).
    pub resting: Vec<Option<f64>>,
    /// The block in the gripper.
    pub held: Option<usize>,
}

/// The boxes that move with the gripper at configuration `q`: the gripper and, when one
/// is held, the block below it.
pub fn moving_boxes(scene: &Scene, sizes: &[[f64; 2]], held: Option<usize>, q: Conf) -> Vec<Rect> {
    let mut out = vec![Rect::standing(q[0], q[1], scene.gripper.size)];
    if let Some(b) = held {
        let s = sizes[b];
        out.push(Rect::standing(q[0], q[1] - GRASP_GAP - s[1], s));
    }
    out
}

/// Whether a box translating from `r` by `d` (over the parameter t ∈ [0, 1]) ever
/// overlaps `o`'s interior by more than [`CONTACT_TOLERANCE`]: the open intervals of t
/// where the projections overlap on both axes, intersected with [0, 1].
pub fn sweep_overlaps(r: &Rect, d: [f64; 2], o: &Rect) -> bool {
    let o = &o.shrunk(CONTACT_TOLERANCE);
    let (mut lo, mut hi) = (f64::NEG_INFINITY, f64::INFINITY);
    #[allow(clippy::needless_range_loop)] // three arrays indexed by the axis
    for i in 0..2 {
        // r.min + t d < o.max  and  o.min < r.max + t d
        let a = o.max[i] - r.min[i];
        let b = o.min[i] - r.max[i];
        if d[i] == 0.0 {
            if !(a > 0.0 && b < 0.0) {
                return false;
            }
        } else if d[i] > 0.0 {
            hi = hi.min(a / d[i]);
            lo = lo.max(b / d[i]);
        } else {
            lo = lo.max(a / d[i]);
            hi = hi.min(b / d[i]);
        }
    }
    lo < hi && lo < 1.0 && hi > 0.0
}

/// The validity checker of one motion: the moving boxes (at the origin configuration)
/// against fixed boxes.
struct Clear {
    moving: Vec<Rect>,
    obstacles: Vec<Rect>,
}

impl StateValidityChecker<Conf> for Clear {
    fn is_valid(&self, q: &Conf) -> bool {
        self.moving.iter().all(|m| {
            let m = m.shifted(q[0], q[1]);
            self.obstacles.iter().all(|o| !m.overlaps(o))
        })
    }

    fn segment_is_valid(&self, a: &Conf, b: &Conf) -> Option<bool> {
        let d = [b[0] - a[0], b[1] - a[1]];
        Some(self.moving.iter().all(|m| {
            let m = m.shifted(a[0], a[1]);
            self.obstacles.iter().all(|o| !sweep_overlaps(&m, d, o))
        }))
    }
}

/// Why a motion could not be found.
#[derive(Clone, Debug, PartialEq)]
pub struct MotionFailure {
    /// What happened, in words.
    pub reason: String,
    /// The movable blocks found in collision: at the motion's end when the end is in
    /// collision, else those the straight motion from start to end passes through.
    pub colliding: Vec<usize>,
    /// The fixed obstacles found the same way, by name.
    pub colliding_fixed: Vec<String>,
}

/// Plans the gripper's motion from `start` to `goal` with `held` attached, among the
/// fixed boxes and the resting blocks of `world` (those in `world.resting`).
///
/// Returns the path (start first, goal last, every segment collision-free exactly).
///
/// # Errors
/// A [`MotionFailure`] naming the blocks in the way.
pub fn plan_motion(
    scene: &Scene,
    sizes: &[[f64; 2]],
    world: &World,
    start: Conf,
    goal: Conf,
    seed: u64,
) -> Result<Vec<Conf>, MotionFailure> {
    let fixed = scene.fixed_boxes();
    let blocks: Vec<(usize, Rect)> = world
        .resting
        .iter()
        .enumerate()
        .filter_map(|(i, x)| x.map(|x| (i, Rect::standing(x, 0.0, sizes[i]))))
        .collect();
    let at_origin = moving_boxes(scene, sizes, world.held, [0.0, 0.0]);
    let hit = |q: Conf, d: [f64; 2]| -> (Vec<usize>, Vec<String>) {
        let moving: Vec<Rect> = at_origin.iter().map(|m| m.shifted(q[0], q[1])).collect();
        let touches = |o: &Rect| {
            moving
                .iter()
                .any(|m| sweep_overlaps(m, d, o) || (d == [0.0, 0.0] && m.overlaps(o)))
        };
        (
            blocks
                .iter()
                .filter(|(_, r)| touches(r))
                .map(|(i, _)| *i)
                .collect(),
            fixed
                .iter()
                .filter(|(_, r)| touches(r))
                .map(|(n, _)| n.clone())
                .collect(),
        )
    };
    let checker = Clear {
        moving: at_origin.clone(),
        obstacles: fixed
            .iter()
            .map(|(_, r)| *r)
            .chain(blocks.iter().map(|(_, r)| *r))
            .collect(),
    };
    let in_bounds =
        |q: Conf| (0..2).all(|i| scene.bounds.min[i] <= q[i] && q[i] <= scene.bounds.max[i]);
    for (what, q) in [("start", start), ("goal", goal)] {
        if !in_bounds(q) {
            return Err(MotionFailure {
                reason: format!(
                    "the {what} configuration ({:.3}, {:.3}) is outside the bounds",
                    q[0], q[1]
                ),
                colliding: Vec::new(),
                colliding_fixed: Vec::new(),
            });
        }
        if !checker.is_valid(&q) {
            let (colliding, colliding_fixed) = hit(q, [0.0, 0.0]);
            return Err(MotionFailure {
                reason: format!(
                    "the {what} configuration ({:.3}, {:.3}) is in collision",
                    q[0], q[1]
                ),
                colliding,
                colliding_fixed,
            });
        }
    }
    let space = match RealVectorSpace::new(scene.bounds.min, scene.bounds.max) {
        Ok(s) => s,
        Err(e) => {
            return Err(MotionFailure {
                reason: format!("bad bounds: {e}"),
                colliding: Vec::new(),
                colliding_fixed: Vec::new(),
            });
        }
    };
    let si = Arc::new(SpaceInformation::new(space, Arc::new(checker)).with_exact_segments());
    if si.check_motion(&start, &goal) {
        return Ok(vec![start, goal]);
    }
    let problem = PlanningProblem::new(si.clone(), start, goal);
    let mut planner = RrtConnect::new(Default::default());
    let mut rng = seeded_rng(seed);
    let mut term = Termination::iterations(scene.motion.iterations);
    let outcome = planner.solve(&problem, &mut term, &mut rng);
    match outcome.path {
        Some(mut path) if outcome.status.is_exact() => {
            let n = path.len();
            piano_sampling::simplify::reduce_vertices(&si, &mut path, 4 * n, n, &mut rng);
            Ok(path)
        }
        _ => {
            let (colliding, colliding_fixed) = hit(start, [goal[0] - start[0], goal[1] - start[1]]);
            Err(MotionFailure {
                reason: format!(
                    "RRT-Connect found no path in {} iterations",
                    scene.motion.iterations
                ),
                colliding,
                colliding_fixed,
            })
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sweeps_agree_with_dense_sampling() {
        // A unit box moving against a unit box in many directions: the exact sweep agrees
        // with 20 001 samples along the motion wherever the sampled answer is clear.
        let r = Rect {
            min: [0.0, 0.0],
            max: [1.0, 1.0],
        };
        let o = Rect {
            min: [2.0, 0.5],
            max: [3.0, 1.5],
        };
        let mut disagreements = 0;
        for i in 0..72 {
            let a = i as f64 * std::f64::consts::TAU / 72.0;
            for len in [0.5, 1.0, 1.5, 3.0] {
                let d = [len * a.cos(), len * a.sin()];
                let sampled = (0..=20_000).any(|k| {
                    let t = k as f64 / 20_000.0;
                    r.shifted(t * d[0], t * d[1]).overlaps(&o)
                });
                if sampled != sweep_overlaps(&r, d, &o) {
                    disagreements += 1;
                }
            }
        }
        assert_eq!(disagreements, 0);
        assert!(
            !sweep_overlaps(&r, [1.0, 0.0], &o),
            "touching at the end is not overlapping"
        );
        assert!(sweep_overlaps(&r, [1.5, 0.0], &o));
    }
}
