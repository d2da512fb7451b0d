//! A seeded portfolio: independent runs of one planner, each from its own sub-seed,
//! racing on rayon's threads, with a winner that does not depend on which finishes first.
//!
//! # The rule
//! Before any run starts, the caller's generator draws one sub-seed per member, in member
//! order. Member `i` is a fresh planner (from the portfolio's factory) solving the problem
//! with `seeded_rng(seed_i)` and an iteration budget of its own
//! ([`PortfolioParams::member_iterations`]). Then, by [`Winner`]:
//! * [`Winner::FirstSolved`] (the default): the answer is the member of **lowest index**
//!   that finds an exact solution within its budget — the answer of trying the members
//!   one after another and stopping at the first success. In parallel, a member whose
//!   index is above a member already solved cannot win: it is cancelled (through its own
//!   cancel flag) or never started. The members below the winner all ran their whole
//!   budget (they failed), so the counts of the answer — iterations, the validator's
//!   checks — are those of members `0..=winner`, the same work as the sequential
//!   portfolio; the work of cancelled members is discarded.
//! * [`Winner::Shortest`]: every member runs its budget; the answer is the exact solution
//!   of least length, ties to the lower index; the counts are all members'.
//!
//! Each member plans on its own copy of the problem's [`SpaceInformation`] (same space,
//! checker and resolution, its own counters), and the portfolio adds the counted members'
//! checks to the problem's counters. So with iteration budgets the path, the statistics
//! and the counts are the same on any number of threads. A time limit or a cancel flag on
//! the portfolio's termination condition applies to every member (it makes the answer
//! depend on timing, as for any planner).
//!
//! With no exact solution, the answer is the approximate solution of the member nearest to
//! the goal (ties to the lower index), else a timeout.
//!
//! # Parallelism
//! The members run as parallel tasks on rayon's current pool, one per member (run `solve`
//! inside `rayon::ThreadPool::install`, or `piano --threads N`, to choose the threads);
//! each member's own parallel parts (PRM's rounds, FMT*'s expansions, …) share the same
//! pool. By name: `piano plan SCENE --planner portfolio --param planner=NAME --param
//! members=K` (piano-optimal's registry).
//!
//! ```
//! use piano_collision::scene::Scene;
//! use piano_cspace::seeded_rng;
//! use piano_sampling::portfolio::{Portfolio, PortfolioParams};
//! use piano_sampling::{Planner, RrtConnect, Termination};
//!
//! let scene = Scene::parse(r#"{"space": "R2", "bounds": {"min": [0, 0], "max": [10, 10]},
//!     "robot": {"type": "disc", "radius": 0.3},
//!     "obstacles": [{"type": "box", "center": [5, 4], "size": [1, 8]}],
//!     "start": [1, 1], "goal": [9, 1]}"#, "doc", None).unwrap();
//! let problem = scene.r2_problem().unwrap();
//! let mut portfolio = Portfolio::new(PortfolioParams::default(), || {
//!     Box::new(RrtConnect::new(Default::default()))
//! });
//! let pool = rayon::ThreadPoolBuilder::new().num_threads(2).build().unwrap();
//! let out = pool.install(|| {
//!     portfolio.solve(&problem, &mut Termination::unlimited(), &mut seeded_rng(7))
//! });
//! assert!(out.status.is_exact());
//! assert_eq!(portfolio.winner(), Some(0));
//! ```

use crate::planner::{
    Planner, PlannerGraph, PlannerOutcome, PlannerStats, PlannerStatus, check_start_and_goal,
};
use crate::{ProgressPoint, Termination};
use piano_cspace::problem::PlanningProblem;
use piano_cspace::validity::{SpaceInformation, ValidityCounts};
use piano_cspace::{Real, Rng, StateSpace, seeded_rng};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

/// How the portfolio picks its answer (module docs).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum Winner {
    /// The exact solution of the lowest member index.
    #[default]
    FirstSolved,
    /// The shortest exact solution, ties to the lower index (every member runs).
    Shortest,
}

/// Parameters of [`Portfolio`].
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PortfolioParams {
    /// The number of members (at least 1).
    pub members: usize,
    /// Each member's iteration budget (capped by the caller's iteration limit, if any).
    pub member_iterations: u64,
    /// The winner rule.
    pub winner: Winner,
}

impl Default for PortfolioParams {
    fn default() -> Self {
        Self {
            members: 4,
            member_iterations: 10_000,
            winner: Winner::FirstSolved,
        }
    }
}

/// What one member did.
struct Run<State> {
    outcome: PlannerOutcome<State>,
    counts: ValidityCounts,
    length: Real,
}

/// The factory of member planners.
pub type PlannerFactory<S> = dyn Fn() -> Box<dyn Planner<S>> + Send + Sync;

/// A portfolio of seeded runs of one planner (module docs).
pub struct Portfolio<S: StateSpace> {
    /// The parameters.
    pub params: PortfolioParams,
    make: Box<PlannerFactory<S>>,
    members: Vec<Box<dyn Planner<S>>>,
    winner: Option<usize>,
    seeds: Vec<u64>,
}

impl<S: StateSpace> Portfolio<S> {
    /// A portfolio whose members `make` builds.
    pub fn new(
        params: PortfolioParams,
        make: impl Fn() -> Box<dyn Planner<S>> + Send + Sync + 'static,
    ) -> Self {
        Self {
            params,
            make: Box::new(make),
            members: Vec::new(),
            winner: None,
            seeds: Vec::new(),
        }
    }

    /// The index of the member whose answer the last `solve` returned.
    pub fn winner(&self) -> Option<usize> {
        self.winner
    }

    /// The sub-seeds of the last `solve`, in member order.
    pub fn seeds(&self) -> &[u64] {
        &self.seeds
    }
}

impl<S: StateSpace + Clone + 'static> Planner<S> for Portfolio<S> {
    fn name(&self) -> &'static str {
        "portfolio"
    }

    fn solve(
        &mut self,
        problem: &PlanningProblem<S>,
        termination: &mut Termination,
        rng: &mut dyn Rng,
    ) -> PlannerOutcome<S::State> {
        self.clear();
        if let Some(status) = check_start_and_goal(problem) {
            return PlannerOutcome::failure(status, PlannerStats::default());
        }
        let count = self.params.members.max(1);
        self.seeds = (0..count).map(|_| rng.next_u64()).collect();
        while self.members.len() < count {
            self.members.push((self.make)());
        }
        let budget = termination
            .iteration_limit()
            .map_or(self.params.member_iterations, |m| {
                m.min(self.params.member_iterations)
            });
        let first_solved = self.params.winner == Winner::FirstSolved;
        let flags: Vec<Arc<AtomicBool>> = (0..count)
            .map(|_| Arc::new(AtomicBool::new(false)))
            .collect();
        let solved_below = AtomicUsize::new(usize::MAX);
        let parent = termination.clone();
        let seeds = &self.seeds;
        let mut slots: Vec<(usize, &mut Box<dyn Planner<S>>)> =
            self.members.iter_mut().enumerate().collect();
        let run_member = |(i, planner): &mut (usize, &mut Box<dyn Planner<S>>)| {
            let i = *i;
            if first_solved && solved_below.load(Ordering::SeqCst) < i {
                return None;
            }
            let si: &SpaceInformation<S> = &problem.si;
            let own = Arc::new(si.at_resolution(si.resolution()));
            let member_problem = PlanningProblem {
                si: own.clone(),
                start: problem.start.clone(),
                goal: problem.goal.clone(),
            };
            let mut t = parent
                .clone()
                .with_iterations(budget)
                .with_cancel(flags[i].clone());
            let outcome = planner.solve(&member_problem, &mut t, &mut seeded_rng(seeds[i]));
            let length = outcome
                .path
                .as_ref()
                .map_or(Real::INFINITY, |p| own.path_length(p));
            if first_solved && outcome.status.is_exact() {
                solved_below.fetch_min(i, Ordering::SeqCst);
                for f in &flags[i + 1..] {
                    f.store(true, Ordering::SeqCst);
                }
            }
            Some(Run {
                outcome,
                counts: own.counts(),
                length,
            })
        };
        let runs: Vec<Option<Run<S::State>>> = if crate::parallel::is_parallel() && count > 1 {
            use rayon::prelude::*;
            slots
                .par_iter_mut()
                .with_max_len(1)
                .map(run_member)
                .collect()
        } else {
            slots.iter_mut().map(run_member).collect()
        };

        let exact = |i: usize| {
            runs[i]
                .as_ref()
                .is_some_and(|r| r.outcome.status.is_exact())
        };
        let winner = if first_solved {
            (0..count).find(|&i| exact(i))
        } else {
            (0..count).filter(|&i| exact(i)).min_by(|&a, &b| {
                let (la, lb) = (
                    runs[a].as_ref().map(|r| r.length),
                    runs[b].as_ref().map(|r| r.length),
                );
                la.partial_cmp(&lb)
                    .unwrap_or(std::cmp::Ordering::Equal)
                    .then(a.cmp(&b))
            })
        };
        // The members the answer rests on: up to the winner (first solved), else all.
        let counted = match (first_solved, winner) {
            (true, Some(w)) => w + 1,
            _ => count,
        };
        let mut stats = PlannerStats::default();
        for run in runs[..counted].iter().flatten() {
            problem.si.add_counts(run.counts);
            stats.iterations += run.outcome.stats.iterations;
        }
        let chosen = winner.or_else(|| {
            (0..count)
                .filter(|&i| {
                    runs[i]
                        .as_ref()
                        .is_some_and(|r| r.outcome.status == PlannerStatus::ApproximateSolution)
                })
                .min_by(|&a, &b| {
                    let d = |i: usize| {
                        runs[i]
                            .as_ref()
                            .map_or(Real::INFINITY, |r| r.outcome.goal_distance)
                    };
                    d(a).partial_cmp(&d(b))
                        .unwrap_or(std::cmp::Ordering::Equal)
                        .then(a.cmp(&b))
                })
        });
        self.winner = chosen;
        let Some(w) = chosen else {
            return PlannerOutcome::failure(PlannerStatus::Timeout, stats);
        };
        let mut runs = runs;
        let mut outcome = runs[w].take().expect("the chosen member ran").outcome;
        stats.graph_states = outcome.stats.graph_states;
        stats.graph_motions = outcome.stats.graph_motions;
        outcome.stats = stats;
        outcome
    }

    fn clear(&mut self) {
        for m in &mut self.members {
            m.clear();
        }
        self.winner = None;
        self.seeds.clear();
    }

    /// The winner's graph (empty before a solution).
    fn graph(&self) -> PlannerGraph<S::State> {
        self.winner
            .and_then(|w| self.members.get(w))
            .map(|m| m.graph())
            .unwrap_or_default()
    }

    fn progress(&self) -> Vec<ProgressPoint> {
        self.winner
            .and_then(|w| self.members.get(w))
            .map(|m| m.progress())
            .unwrap_or_default()
    }
}
