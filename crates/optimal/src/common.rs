//! Small pieces every planner of the crate uses.

use crate::objective::{Cost, Objective};
use piano_cspace::{Real, Rng, StateSpace};
use piano_sampling::{ProgressPoint, Termination};
use rand::RngExt;
use std::cmp::Ordering;

/// The step length a planner uses: `range`, or 0.2 × the maximum extent (OMPL's
/// `SelfConfig::configurePlannerRange`).
pub(crate) fn resolve_range<S: StateSpace>(space: &S, range: Option<Real>) -> Real {
    match range {
        Some(r) if r > 0.0 && r.is_finite() => r,
        _ => 0.2 * space.maximum_extent(),
    }
}

/// A uniform draw in `[0, 1)`.
#[inline]
pub(crate) fn uniform01(rng: &mut dyn Rng) -> Real {
    rng.random::<Real>()
}

/// Orders costs best first under `objective`.
#[inline]
pub(crate) fn cost_order<S: StateSpace>(
    objective: &dyn Objective<S>,
    a: Cost,
    b: Cost,
) -> Ordering {
    if objective.is_better(a, b) {
        Ordering::Less
    } else if objective.is_better(b, a) {
        Ordering::Greater
    } else {
        Ordering::Equal
    }
}

/// The best-cost history of a run.
#[derive(Clone, Debug, Default)]
pub(crate) struct Progress {
    pub points: Vec<ProgressPoint>,
}

impl Progress {
    /// Records a new best cost (ignored unless it improves on the last one).
    pub fn improve<S: StateSpace>(
        &mut self,
        objective: &dyn Objective<S>,
        termination: &Termination,
        cost: Cost,
    ) -> bool {
        if let Some(last) = self.points.last()
            && !objective.is_better(cost, last.best_cost)
        {
            return false;
        }
        self.points.push(ProgressPoint {
            time: termination.elapsed(),
            iterations: termination.iterations_done(),
            best_cost: cost,
        });
        true
    }

    pub fn clear(&mut self) {
        self.points.clear();
    }
}

/// The heap entry of the crate's best-first searches over one cost (PRM*'s shortest
/// paths, FMT*'s open set): `BinaryHeap` pops the best `cost` first in the objective's
/// direction (`smaller_is_better`: the smallest first, else the largest), among equal
/// costs the smaller `node`. Entries with equal cost and node are equal.
#[derive(Clone, Copy, Debug)]
pub(crate) struct CostEntry {
    pub(crate) cost: Cost,
    pub(crate) node: u32,
    pub(crate) smaller_is_better: bool,
}

impl PartialEq for CostEntry {
    fn eq(&self, other: &Self) -> bool {
        self.cmp(other) == Ordering::Equal
    }
}
impl Eq for CostEntry {}
impl PartialOrd for CostEntry {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for CostEntry {
    fn cmp(&self, other: &Self) -> Ordering {
        let by_cost = if self.smaller_is_better {
            other.cost.total_cmp(&self.cost)
        } else {
            self.cost.total_cmp(&other.cost)
        };
        by_cost.then(other.node.cmp(&self.node))
    }
}
