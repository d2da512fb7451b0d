//! RRT-Connect: two trees, one from the start and one from the goal, that take turns to
//! EXTEND towards a random sample and to CONNECT greedily towards each other.
//!
//! # Algorithm
//! Each iteration draws a sample, EXTENDs tree A one step (at most `range`) towards it,
//! and, if that added a state `q_new`, CONNECTs tree B towards `q_new`: repeated EXTEND
//! steps until B reaches `q_new` (a solution) or a step is blocked. Then the trees swap
//! roles. Every edge is added only after the motion validator accepts it.
//!
//! # Parallelism
//! None inside one run (each step extends the trees the previous one left); the parallel
//! form is a [`portfolio`](crate::portfolio) of seeded runs, whose answer is the same on
//! any number of threads.
//!
//! # Guarantees
//! Probabilistically complete: if a path with positive clearance exists, the probability
//! of failing to find one decays to zero with the number of iterations. Not optimal.
//!
//! # References
//! J. J. Kuffner and S. M. LaValle, "RRT-Connect: An efficient approach to single-query
//! path planning", ICRA 2000.

use crate::Termination;
use crate::nn::NearestNeighbors;
use crate::planner::{
    Planner, PlannerGraph, PlannerOutcome, PlannerStats, PlannerStatus, check_start_and_goal,
};
use crate::sampler::{Sampler, UniformSampler};
use crate::tree::Tree;
use piano_cspace::problem::PlanningProblem;
use piano_cspace::validity::SpaceInformation;
use piano_cspace::{Real, Rng, StateSpace};

/// Parameters of [`RrtConnect`], named as in OMPL.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RrtConnectParams {
    /// The longest motion added in one step; `None` means OMPL's default,
    /// 0.2 × the space's maximum extent.
    pub range: Option<Real>,
}

/// What one EXTEND step did.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Extend {
    /// The motion was blocked; nothing added.
    Trapped,
    /// A state `range` towards the target was added (its id).
    Advanced(usize),
    /// The target itself was added (its id).
    Reached(usize),
}

/// The RRT-Connect planner.
///
/// # Example
/// ```
/// use piano_cspace::{RealVectorSpace, seeded_rng, problem::PlanningProblem, validity::SpaceInformation};
/// use piano_sampling::{Planner, RrtConnect, Termination};
/// use std::sync::Arc;
///
/// let plane = RealVectorSpace::new([0.0, 0.0], [10.0, 10.0]).unwrap();
/// let wall = |s: &[f64; 2]| !(s[0] > 4.0 && s[0] < 6.0 && s[1] < 8.0);
/// let problem = PlanningProblem::new(Arc::new(SpaceInformation::new(plane, Arc::new(wall))), [1.0, 1.0], [9.0, 1.0]);
/// let mut planner = RrtConnect::new(Default::default());
/// let outcome = planner.solve(&problem, &mut Termination::iterations(10_000), &mut seeded_rng(1));
/// assert!(outcome.status.is_exact());
/// let path = outcome.path.unwrap();
/// assert!(problem.si.check_path(&path));
/// ```
pub struct RrtConnect<S: StateSpace> {
    /// The parameters.
    pub params: RrtConnectParams,
    sampler: Box<dyn Sampler<S>>,
    trees: [Tree<S>; 2],
}

impl<S: StateSpace + 'static> RrtConnect<S> {
    /// A planner with these parameters, uniform sampling and the default nearest-neighbour
    /// structure.
    pub fn new(params: RrtConnectParams) -> Self {
        Self::with_parts(
            params,
            Box::new(UniformSampler),
            crate::nn::default_nearest::<S>,
        )
    }

    /// A planner with its own sampler and nearest-neighbour structure.
    pub fn with_parts(
        params: RrtConnectParams,
        sampler: Box<dyn Sampler<S>>,
        make_nn: fn() -> Box<dyn NearestNeighbors<S>>,
    ) -> Self {
        Self {
            params,
            sampler,
            trees: [Tree::new(make_nn()), Tree::new(make_nn())],
        }
    }

    /// EXTEND `tree` one step towards `target`.
    fn extend(
        si: &SpaceInformation<S>,
        tree: &mut Tree<S>,
        target: &S::State,
        range: Real,
    ) -> Extend {
        let space = si.space();
        let Some((near, d)) = tree.nn.nearest(space, target) else {
            return Extend::Trapped;
        };
        let near_state = tree.states[near].clone();
        let (new_state, reached) = if d > range {
            (space.interpolate(&near_state, target, range / d), false)
        } else {
            (target.clone(), true)
        };
        if !si.check_motion(&near_state, &new_state) {
            return Extend::Trapped;
        }
        let id = tree.add(space, new_state, Some(near));
        if reached {
            Extend::Reached(id)
        } else {
            Extend::Advanced(id)
        }
    }

    fn stats(&self, iterations: u64) -> PlannerStats {
        let states = self.trees[0].states.len() + self.trees[1].states.len();
        PlannerStats {
            iterations,
            graph_states: states,
            graph_motions: states.saturating_sub(2),
        }
    }
}

impl<S: StateSpace + 'static> Planner<S> for RrtConnect<S> {
    fn name(&self) -> &'static str {
        "rrt-connect"
    }

    fn solve(
        &mut self,
        problem: &PlanningProblem<S>,
        termination: &mut Termination,
        rng: &mut dyn Rng,
    ) -> PlannerOutcome<S::State> {
        let si = &*problem.si;
        let space = si.space();
        if let Some(status) = check_start_and_goal(problem) {
            return PlannerOutcome::failure(status, self.stats(0));
        }
        if problem.goal.is_satisfied(space, &problem.start) {
            return PlannerOutcome::exact(vec![problem.start.clone()], self.stats(0));
        }
        let range = self.params.range.unwrap_or(0.2 * space.maximum_extent());
        let range = if range > 0.0 {
            range
        } else {
            0.2 * space.maximum_extent()
        };
        self.clear();
        self.trees[0].add(space, problem.start.clone(), None);
        let goal = problem.goal.sample(space, rng);
        if !si.is_valid(&goal) {
            return PlannerOutcome::failure(PlannerStatus::InvalidGoal, self.stats(0));
        }
        self.trees[1].add(space, goal, None);
        // `a` is the tree that EXTENDs this iteration; 0 is the start tree.
        let mut a = 0usize;
        while !termination.should_stop() {
            let Some(sample) = self.sampler.sample(si, rng) else {
                continue;
            };
            let (first, second) = self.trees.split_at_mut(1);
            let (ta, tb) = if a == 0 {
                (&mut first[0], &mut second[0])
            } else {
                (&mut second[0], &mut first[0])
            };
            let added = match Self::extend(si, ta, &sample, range) {
                Extend::Trapped => None,
                Extend::Advanced(id) | Extend::Reached(id) => Some(id),
            };
            if let Some(new_id) = added {
                let target = ta.states[new_id].clone();
                // CONNECT: keep extending B towards the new state.
                loop {
                    match Self::extend(si, tb, &target, range) {
                        Extend::Advanced(_) => continue,
                        Extend::Trapped => break,
                        Extend::Reached(b_id) => {
                            let path_a = ta.path_to(new_id);
                            let path_b = tb.path_to(b_id);
                            let (start_half, goal_half) = if a == 0 {
                                (path_a, path_b)
                            } else {
                                (path_b, path_a)
                            };
                            let mut path = start_half;
                            // Both halves end at the meeting state; keep it once.
                            path.extend(goal_half.into_iter().rev().skip(1));
                            return PlannerOutcome::exact(
                                path,
                                self.stats(termination.iterations_done()),
                            );
                        }
                    }
                }
            }
            a = 1 - a;
        }
        PlannerOutcome::failure(
            PlannerStatus::Timeout,
            self.stats(termination.iterations_done()),
        )
    }

    fn clear(&mut self) {
        for tree in &mut self.trees {
            tree.clear();
        }
    }

    fn graph(&self) -> PlannerGraph<S::State> {
        let mut g = PlannerGraph::default();
        for (label, tree) in self.trees.iter().enumerate() {
            tree.append_to(&mut g, label as u32);
        }
        g
    }
    fn set_recorder(&mut self, recorder: Option<crate::record::Recorder<S::State>>) -> bool {
        for (label, t) in self.trees.iter_mut().enumerate() {
            t.recorder = recorder.clone().map(|r| (r, label as u32));
        }
        true
    }
}
