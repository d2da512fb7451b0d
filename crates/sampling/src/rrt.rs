//! RRT: the rapidly-exploring random tree.
//!
//! # Algorithm
//! Draw a sample (the goal itself with probability `goal_bias`), find the tree's nearest
//! state, step at most `range` towards the sample, and add the new state if the motion is
//! valid. The Voronoi bias of "nearest to a uniform sample" pulls the tree into the
//! unexplored space.
//!
//! # Parallelism
//! Sequential: each iteration's nearest state is found in the tree the iteration before
//! left, and its one motion check decides what the next iteration sees, so there is no
//! independent work inside a run to share. Run seeded copies as a
//! [`portfolio`](crate::portfolio) to use more threads with the same answer on any number
//! of them.
//!
//! # Guarantees
//! Probabilistically complete; not asymptotically optimal (see RRT* for that). When the
//! budget runs out without reaching the goal, the path to the state closest to the goal
//! is returned as an approximate solution, as OMPL does.
//!
//! # References
//! S. M. LaValle, "Rapidly-exploring random trees: a new tool for path planning",
//! TR 98-11, Iowa State University, 1998.

use crate::Termination;
use crate::nn::NearestNeighbors;
use crate::planner::{
    Planner, PlannerGraph, PlannerOutcome, PlannerStats, PlannerStatus, check_start_and_goal,
};
use crate::sampler::{Sampler, UniformSampler, uniform01};
use crate::tree::Tree;
use piano_cspace::problem::PlanningProblem;
use piano_cspace::{Real, Rng, StateSpace};

/// Parameters of [`Rrt`], with OMPL's names and defaults.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RrtParams {
    /// The longest motion added in one step; `None`: 0.2 × the space's maximum extent.
    pub range: Option<Real>,
    /// The probability of steering towards the goal instead of a random sample.
    pub goal_bias: Real,
}

impl Default for RrtParams {
    fn default() -> Self {
        Self {
            range: None,
            goal_bias: 0.05,
        }
    }
}

/// The RRT planner.
pub struct Rrt<S: StateSpace> {
    /// The parameters.
    pub params: RrtParams,
    sampler: Box<dyn Sampler<S>>,
    tree: Tree<S>,
}

impl<S: StateSpace + 'static> Rrt<S> {
    /// A planner with these parameters, uniform sampling and the default nearest neighbours.
    pub fn new(params: RrtParams) -> Self {
        Self::with_parts(
            params,
            Box::new(UniformSampler),
            crate::nn::default_nearest::<S>(),
        )
    }

    /// A planner with its own sampler and nearest-neighbour structure.
    pub fn with_parts(
        params: RrtParams,
        sampler: Box<dyn Sampler<S>>,
        nn: Box<dyn NearestNeighbors<S>>,
    ) -> Self {
        Self {
            params,
            sampler,
            tree: Tree::new(nn),
        }
    }

    fn stats(&self, iterations: u64) -> PlannerStats {
        PlannerStats {
            iterations,
            graph_states: self.tree.len(),
            graph_motions: self.tree.len().saturating_sub(1),
        }
    }
}

/// The step length a planner uses: `range`, or 0.2 × the maximum extent.
pub(crate) fn resolve_range<S: StateSpace>(space: &S, range: Option<Real>) -> Real {
    match range {
        Some(r) if r > 0.0 && r.is_finite() => r,
        _ => 0.2 * space.maximum_extent(),
    }
}

impl<S: StateSpace + 'static> Planner<S> for Rrt<S> {
    fn name(&self) -> &'static str {
        "rrt"
    }

    fn solve(
        &mut self,
        problem: &PlanningProblem<S>,
        termination: &mut Termination,
        rng: &mut dyn Rng,
    ) -> PlannerOutcome<S::State> {
        let si = &*problem.si;
        let space = si.space();
        self.tree.clear();
        if let Some(status) = check_start_and_goal(problem) {
            return PlannerOutcome::failure(status, self.stats(0));
        }
        let range = resolve_range(space, self.params.range);
        let root = self.tree.add(space, problem.start.clone(), None);
        let mut best = (root, problem.goal.distance(space, &problem.start));
        if best.1 <= problem.goal.tolerance() {
            return PlannerOutcome::exact(vec![problem.start.clone()], self.stats(0));
        }
        while !termination.should_stop() {
            let target = if uniform01(rng) < self.params.goal_bias {
                problem.goal.sample(space, rng)
            } else {
                match self.sampler.sample(si, rng) {
                    Some(s) => s,
                    None => continue,
                }
            };
            let Some((near, d)) = self.tree.nn.nearest(space, &target) else {
                continue;
            };
            let near_state = &self.tree.states[near];
            let new_state = if d > range {
                space.interpolate(near_state, &target, range / d)
            } else {
                target
            };
            if !si.check_motion(near_state, &new_state) {
                continue;
            }
            let dist = problem.goal.distance(space, &new_state);
            let id = self.tree.add(space, new_state, Some(near));
            if dist <= problem.goal.tolerance() {
                return PlannerOutcome::exact(
                    self.tree.path_to(id),
                    self.stats(termination.iterations_done()),
                );
            }
            if dist < best.1 {
                best = (id, dist);
            }
        }
        let stats = self.stats(termination.iterations_done());
        if best.0 == root {
            return PlannerOutcome::failure(PlannerStatus::Timeout, stats);
        }
        PlannerOutcome {
            status: PlannerStatus::ApproximateSolution,
            path: Some(self.tree.path_to(best.0)),
            goal_distance: best.1,
            stats,
        }
    }

    fn clear(&mut self) {
        self.tree.clear();
    }

    fn graph(&self) -> PlannerGraph<S::State> {
        let mut g = PlannerGraph::default();
        self.tree.append_to(&mut g, 0);
        g
    }
    fn set_recorder(&mut self, recorder: Option<crate::record::Recorder<S::State>>) -> bool {
        self.tree.recorder = recorder.map(|r| (r, 0));
        true
    }
}
