//! Kinodynamic RRT with the two extension strategies of the course.
//!
//! # Algorithm
//! Draw a target state (the goal with probability `goal_bias`), find the tree node
//! nearest to it in the system's metric, and extend that node by a control:
//! * **approach 1** ([`Extension::RandomControl`]): one random control held for a random
//!   number of steps — OMPL's control `RRT`;
//! * **approach 2** ([`Extension::BestOfM`]): `m` random controls with random durations,
//!   keeping the one whose end lies nearest the target (OMPL's
//!   `SimpleDirectedControlSampler` with `k = m`).
//!
//! The motion is propagated with every step end checked; it stops at the first invalid
//! step end and is kept if at least `min_steps` steps survive. Every surviving step end is
//! tested against the goal, so a motion that passes through the goal region is cut there
//! (OMPL tests only the motion's end).
//!
//! # Guarantees
//! Probabilistically complete for systems whose random controls can reach every
//! neighbourhood (Kunz & Stilman 2014 discuss the conditions); not optimal. Without an exact
//! solution the trajectory to the step end closest to the goal is returned as an
//! approximate solution.
//!
//! # Complexity
//! Per iteration one nearest-neighbour query and at most `m × max_steps` propagation
//! steps, each with one validity check.
//!
//! # References
//! S. M. LaValle and J. J. Kuffner, "Randomized kinodynamic planning", IJRR 20(5), 2001.

use crate::nn::PlanarGrid;
use crate::planner::{
    Closest, ControlTree, KinoOutcome, KinoPlanner, Motions, NO_PARENT, check_endpoints,
    sample_steps,
};
use crate::problem::{KinoProblem, Segment};
use crate::propagate::StateOf;
use crate::system::ControlSystem;
use piano_cspace::{Real, Rng, StateSpace};
use piano_sampling::{PlannerStats, PlannerStatus, Termination};
use rand::RngExt;

/// How a node is extended towards a target.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Extension {
    /// Approach 1: one random control.
    RandomControl,
    /// Approach 2: the best of `m` random controls (the one ending nearest the target).
    BestOfM(u32),
}

/// Parameters of [`KinoRrt`] (OMPL's names and defaults).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct KinoRrtParams {
    /// The probability of steering towards the goal.
    pub goal_bias: Real,
    /// The extension strategy.
    pub extension: Extension,
}

impl Default for KinoRrtParams {
    fn default() -> Self {
        Self {
            goal_bias: 0.05,
            extension: Extension::RandomControl,
        }
    }
}

/// The kinodynamic RRT.
pub struct KinoRrt<Sys: ControlSystem> {
    /// The parameters.
    pub params: KinoRrtParams,
    motions: Motions<StateOf<Sys>, Sys::Control>,
}

impl<Sys: ControlSystem> KinoRrt<Sys> {
    /// A planner with these parameters.
    pub fn new(params: KinoRrtParams) -> Self {
        Self {
            params,
            motions: Motions::new(),
        }
    }

    fn stats(&self, iterations: u64) -> PlannerStats {
        PlannerStats {
            iterations,
            graph_states: self.motions.nodes.len(),
            graph_motions: self.motions.nodes.len().saturating_sub(1),
        }
    }
}

impl<Sys: ControlSystem> KinoPlanner<Sys> for KinoRrt<Sys> {
    fn name(&self) -> &'static str {
        match self.params.extension {
            Extension::RandomControl => "kino-rrt",
            Extension::BestOfM(_) => "kino-rrt-best",
        }
    }

    fn solve(
        &mut self,
        problem: &KinoProblem<Sys>,
        termination: &mut Termination,
        rng: &mut dyn Rng,
    ) -> KinoOutcome<StateOf<Sys>, Sys::Control> {
        self.motions = Motions::new();
        if let Some(status) = check_endpoints(problem) {
            return KinoOutcome::failure(status, self.stats(0));
        }
        let sys = &*problem.system;
        let space = problem.si.space();
        let bounds = sys.control_bounds();
        let prop = problem.propagator();
        let (min_steps, max_steps) = (problem.propagation.min_steps, problem.propagation.max_steps);
        let m = match self.params.extension {
            Extension::RandomControl => 1,
            Extension::BestOfM(m) => m.max(1),
        };
        let (low, high) = position_box(sys, problem);
        let mut grid = PlanarGrid::new(low, high);
        let root = self
            .motions
            .push(problem.start.clone(), NO_PARENT, Sys::Control::default(), 0);
        grid.insert(root, xy(sys, &problem.start));
        let d0 = problem.goal_distance(&problem.start);
        let mut closest = Closest {
            distance: d0,
            node: root,
            partial: None,
        };
        if problem.reaches(d0) {
            return self.finish(
                PlannerStatus::ExactSolution,
                closest,
                termination,
                Some(0.0),
            );
        }
        let mut buf = Vec::with_capacity(max_steps.min(1024) as usize);
        let mut best_buf = Vec::with_capacity(max_steps.min(1024) as usize);
        while !termination.should_stop() {
            let target = if rng.random::<Real>() < self.params.goal_bias {
                problem.goal.clone()
            } else {
                space.sample_uniform(rng)
            };
            let nodes = &self.motions.nodes;
            let Some((near, _)) = grid.nearest(xy(sys, &target), |id| {
                space.distance(&nodes[id as usize].state, &target)
            }) else {
                continue;
            };
            let from = &nodes[near as usize].state;
            let mut best: Option<(Sys::Control, Real)> = None;
            for _ in 0..m {
                let u = bounds.sample(rng);
                let k = sample_steps(rng, min_steps, max_steps);
                let n = prop.propagate_while_valid(&problem.si, from, &u, k, &mut buf);
                if n < min_steps {
                    continue;
                }
                let d = if m == 1 {
                    0.0
                } else {
                    space.distance(&buf[n as usize - 1], &target)
                };
                if best.is_none_or(|(_, bd)| d < bd) {
                    best = Some((u, d));
                    std::mem::swap(&mut buf, &mut best_buf);
                }
            }
            let Some((u, _)) = best else {
                continue;
            };
            // Goal test at every step end; cut the motion where it first reaches the goal.
            let mut end = best_buf.len();
            let mut solved = false;
            for (i, s) in best_buf.iter().enumerate() {
                let d = problem.goal_distance(s);
                if d < closest.distance && i as u32 + 1 >= min_steps {
                    closest = Closest {
                        distance: d,
                        node: near,
                        partial: Some((
                            Segment {
                                control: u,
                                steps: i as u32 + 1,
                            },
                            s.clone(),
                        )),
                    };
                }
                if problem.reaches(d) && i as u32 + 1 >= min_steps {
                    end = i + 1;
                    solved = true;
                    break;
                }
            }
            let state = best_buf[end - 1].clone();
            let p = xy(sys, &state);
            let id = self.motions.push(state, near, u, end as u32);
            grid.insert(id, p);
            if let Some((seg, _)) = &closest.partial
                && closest.node == near
                && seg.steps == end as u32
                && seg.control == u
            {
                closest.node = id;
                closest.partial = None;
            }
            if solved {
                let t = termination.elapsed();
                return self.finish(PlannerStatus::ExactSolution, closest, termination, Some(t));
            }
        }
        let status = if closest.node == root && closest.partial.is_none() {
            PlannerStatus::Timeout
        } else {
            PlannerStatus::ApproximateSolution
        };
        self.finish(status, closest, termination, None)
    }

    fn clear(&mut self) {
        self.motions = Motions::new();
    }

    fn tree(&self) -> ControlTree<StateOf<Sys>, Sys::Control> {
        self.motions.control_tree(|_| true)
    }
}

impl<Sys: ControlSystem> KinoRrt<Sys> {
    fn finish(
        &self,
        status: PlannerStatus,
        closest: Closest<StateOf<Sys>, Sys::Control>,
        termination: &Termination,
        first: Option<Real>,
    ) -> KinoOutcome<StateOf<Sys>, Sys::Control> {
        let stats = self.stats(termination.iterations_done());
        if status == PlannerStatus::Timeout {
            return KinoOutcome::failure(status, stats);
        }
        KinoOutcome {
            status,
            trajectory: Some(self.motions.trajectory(closest.node, closest.partial)),
            goal_distance: closest.distance,
            stats,
            first_solution_time: first,
            cost: None,
        }
    }
}

/// The planar position of a state (the grid's key).
#[inline]
pub(crate) fn xy<Sys: ControlSystem>(sys: &Sys, s: &StateOf<Sys>) -> [Real; 2] {
    let p = sys.pose(s);
    [p.x, p.y]
}

/// The box the planar grid covers: the system's position bounds, grown to hold the
/// start and the goal.
pub(crate) fn position_box<Sys: ControlSystem>(
    sys: &Sys,
    problem: &KinoProblem<Sys>,
) -> ([Real; 2], [Real; 2]) {
    let (mut low, mut high) = sys.position_bounds();
    for p in [xy(sys, &problem.start), xy(sys, &problem.goal)] {
        for k in 0..2 {
            low[k] = low[k].min(p[k]);
            high[k] = high[k].max(p[k]);
        }
    }
    (low, high)
}
