//! PRM*: the probabilistic roadmap whose connection rule grows with the roadmap.
//!
//! # Algorithm (Karaman & Frazzoli 2011, Algorithm 4)
//! PRM connects each new milestone to a fixed number of neighbours (or to all within a
//! fixed radius). PRM* makes one change: it connects to the `k_n = ⌈k·e(1 + 1/d)·log n⌉`
//! nearest milestones, or to all within `r_n = γ_PRM (log n / n)^{1/d}` ([`crate::connection`]),
//! `n` the number of milestones. That one change makes the roadmap's shortest path
//! converge to the optimum.
//!
//! The start and the goal are milestones from the first iteration. The cost-to-come of
//! every milestone from the start is kept up to date **incrementally**: a new milestone
//! takes the best of its new edges, and every decrease is propagated through the roadmap
//! in cost order (Dijkstra restricted to what changed; edges are only ever added, so
//! costs only decrease). The best cost is therefore exact after every iteration, and
//! every improvement is recorded with its time and iteration ([`Planner::progress`]).
//!
//! # Parallelism
//! A new milestone's motions to its neighbours are checked in parallel on rayon's
//! current pool (run `solve` inside `rayon::ThreadPool::install` to choose the threads)
//! and applied in neighbour order ([`piano_sampling::parallel`]). Samples are drawn 32
//! at a time ahead of the iterations that use them, each from its own seed (drawn in
//! order from the planner's generator), sampled and validated in parallel
//! ([`piano_sampling::parallel::Prefetch`]). Roadmap, costs, path and check counts are
//! the same on any number of threads. The neighbour query and the cost propagation stay
//! sequential (each milestone's depend on the one before).
//!
//! # Guarantees
//! Asymptotically optimal; probabilistically complete. Every roadmap edge has passed the
//! motion validator. The best cost never gets worse.
//!
//! # Complexity
//! `k_n = O(log n)` neighbour motions checked per milestone; the incremental shortest
//! paths cost O(m log m) per iteration for the m milestones whose cost decreased.
//!
//! # References
//! S. Karaman, E. Frazzoli, "Sampling-based algorithms for optimal motion planning",
//! IJRR 30(7), 2011. L. E. Kavraki et al., "Probabilistic roadmaps for path planning in
//! high-dimensional configuration spaces", IEEE T-RA 12(4), 1996.

use crate::common::{CostEntry as Entry, Progress, uniform01};
use crate::connection::{estimate_free_measure, k_nearest, k_rrg, prm_star_radius};
use crate::objective::{Cost, Objective, default_objective};
use piano_cspace::problem::PlanningProblem;
use piano_cspace::{Real, Rng, StateSpace};
use piano_sampling::nn::{NearestNeighbors, default_nearest};
use piano_sampling::parallel::{Prefetch, map_in_order};

/// Samples drawn ahead at a time (in parallel): fixed, so the run is the same on any
/// number of threads.
const SAMPLE_BATCH: usize = 32;
use piano_sampling::planner::check_start_and_goal;
use piano_sampling::record::Recorder;
use piano_sampling::sampler::{Sampler, UniformValidSampler};
use piano_sampling::{
    Planner, PlannerGraph, PlannerOutcome, PlannerStats, PlannerStatus, ProgressPoint, Termination,
};
use std::collections::BinaryHeap;
use std::sync::Arc;

/// The connection rule for `n` milestones: a radius (radius form) or else `k`.
#[derive(Clone, Copy)]
struct Neighbours<'a> {
    radius_of: &'a dyn Fn(usize) -> Option<Real>,
    k_of: &'a dyn Fn(usize) -> usize,
}

/// Parameters of [`PrmStar`].
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PrmStarParams {
    /// Connect to the `k_n` nearest (true, as OMPL's `PRMstar`) or to all within `r_n`.
    pub use_k_nearest: bool,
    /// The factor over the theorem's smallest constants (1.1, as piano's other planners).
    pub rewire_factor: Real,
    /// The probability of adding a goal sample (goal regions only).
    pub goal_bias: Real,
    /// Uniform states checked to estimate the free-space measure for the radius rule.
    pub free_space_samples: usize,
    /// Once a solution of cost `c` exists, skip the motion check of every new edge that
    /// cannot lie on a path better than `c` (`ĝ(u) + ĉ(u, v) + ĥ(v)` no better than `c`
    /// in both directions). Exact: the best cost is the same as without it, since the
    /// best cost only improves and no skipped edge can ever be on a better path; only
    /// the roadmap's other, useless edges are missing.
    pub heuristic_edge_pruning: bool,
}

impl Default for PrmStarParams {
    fn default() -> Self {
        Self {
            use_k_nearest: true,
            rewire_factor: 1.1,
            goal_bias: 0.05,
            free_space_samples: 1000,
            heuristic_edge_pruning: true,
        }
    }
}

const NONE: u32 = u32::MAX;

/// The PRM* planner.
pub struct PrmStar<S: StateSpace> {
    /// The parameters.
    pub params: PrmStarParams,
    objective: Arc<dyn Objective<S>>,
    sampler: Box<dyn Sampler<S>>,
    /// Valid samples drawn ahead in parallel, 32 at a time.
    prefetch: Prefetch<S::State>,
    nn: Box<dyn NearestNeighbors<S>>,
    states: Vec<S::State>,
    adjacency: Vec<Vec<(u32, Cost)>>,
    /// Cost-to-come from the start, and the predecessor on the best path.
    cost: Vec<Cost>,
    pred: Vec<u32>,
    /// Admissible cost-to-come and cost-to-go estimates.
    g_hat: Vec<Cost>,
    h_hat: Vec<Cost>,
    goals: Vec<u32>,
    edges: usize,
    progress: Progress,
    /// Where milestones, edges and best paths are recorded (off: `None`).
    recorder: Option<Recorder<S::State>>,
}

impl<S: StateSpace + 'static> PrmStar<S> {
    /// PRM* with these parameters, path length, uniform valid sampling and the default
    /// nearest neighbours.
    pub fn new(params: PrmStarParams) -> Self {
        Self::with_parts(
            params,
            default_objective::<S>(),
            Box::new(UniformValidSampler::default()),
            default_nearest::<S>(),
        )
    }

    /// PRM* with its own objective, sampler and nearest-neighbour structure. The sampler
    /// should return valid states (a valid-state sampler); others are checked here.
    pub fn with_parts(
        params: PrmStarParams,
        objective: Arc<dyn Objective<S>>,
        sampler: Box<dyn Sampler<S>>,
        nn: Box<dyn NearestNeighbors<S>>,
    ) -> Self {
        Self {
            params,
            objective,
            sampler,
            prefetch: Prefetch::new(SAMPLE_BATCH),
            nn,
            states: Vec::new(),
            adjacency: Vec::new(),
            cost: Vec::new(),
            pred: Vec::new(),
            g_hat: Vec::new(),
            h_hat: Vec::new(),
            goals: Vec::new(),
            edges: 0,
            progress: Progress::default(),
            recorder: None,
        }
    }
}

impl<S: StateSpace> PrmStar<S> {
    /// The objective.
    pub fn objective(&self) -> &Arc<dyn Objective<S>> {
        &self.objective
    }

    /// Replaces the objective.
    pub fn set_objective(&mut self, objective: Arc<dyn Objective<S>>) {
        self.objective = objective;
    }

    fn stats(&self, iterations: u64) -> PlannerStats {
        PlannerStats {
            iterations,
            graph_states: self.states.len(),
            graph_motions: self.edges,
        }
    }

    fn add_milestone(&mut self, problem: &PlanningProblem<S>, s: S::State, infinite: Cost) -> u32 {
        let si = &*problem.si;
        let space = si.space();
        let id = self.states.len() as u32;
        self.g_hat
            .push(self.objective.motion_cost_heuristic(si, &problem.start, &s));
        self.h_hat
            .push(self.objective.cost_to_go(si, &s, &problem.goal));
        self.nn.add(space, s.clone(), id as usize);
        if let Some(r) = &self.recorder {
            r.add(0, id as usize, None, s.clone());
        }
        self.states.push(s);
        self.adjacency.push(Vec::new());
        self.cost.push(infinite);
        self.pred.push(NONE);
        id
    }

    /// Connects milestone `x` to its neighbours and propagates cost decreases.
    fn connect(
        &mut self,
        problem: &PlanningProblem<S>,
        x: u32,
        neighbours: Neighbours<'_>,
        nbh: &mut Vec<(usize, Real)>,
        heap: &mut BinaryHeap<Entry>,
        best: Option<Cost>,
    ) {
        let si = &*problem.si;
        let space = si.space();
        let obj = &*self.objective;
        let n = self.states.len();
        let xs = &self.states[x as usize];
        match (neighbours.radius_of)(n) {
            Some(r) => self.nn.within_radius(space, xs, r, nbh),
            None => self.nn.k_nearest(space, xs, (neighbours.k_of)(n) + 1, nbh),
        }
        let cost_is_distance = obj.motion_cost_is_distance();
        let better_is_smaller = obj.is_better(obj.identity(), obj.infinite());
        // The neighbours worth a motion check (pruning reads only costs that stay fixed
        // during the loop), then their checks in parallel, applied in neighbour order.
        let mut candidates: Vec<(u32, Real)> = Vec::with_capacity(nbh.len());
        for &(id, d) in nbh.iter() {
            let id = id as u32;
            if id == x {
                continue;
            }
            if let Some(best) = best.filter(|_| self.params.heuristic_edge_pruning) {
                let c_hat = if cost_is_distance {
                    d
                } else {
                    obj.motion_cost_heuristic(
                        si,
                        &self.states[x as usize],
                        &self.states[id as usize],
                    )
                };
                let (xi, ii) = (x as usize, id as usize);
                let forward = obj.combine(obj.combine(self.g_hat[xi], c_hat), self.h_hat[ii]);
                let backward = obj.combine(obj.combine(self.g_hat[ii], c_hat), self.h_hat[xi]);
                if !obj.is_better(forward, best) && !obj.is_better(backward, best) {
                    continue;
                }
            }
            candidates.push((id, d));
        }
        let states = &self.states;
        let valid = map_in_order(&candidates, |&(id, _)| {
            si.check_motion(&states[x as usize], &states[id as usize])
        });
        for (&(id, d), valid) in candidates.iter().zip(valid) {
            if !valid {
                continue;
            }
            let c = if cost_is_distance {
                d
            } else {
                obj.motion_cost(si, &self.states[x as usize], &self.states[id as usize])
            };
            self.adjacency[x as usize].push((id, c));
            self.adjacency[id as usize].push((x, c));
            self.edges += 1;
            if let Some(r) = &self.recorder {
                r.link(0, id as usize, x as usize);
            }
            // Through the neighbour into x, and through x into the neighbour.
            let via = obj.combine(self.cost[id as usize], c);
            if obj.is_better(via, self.cost[x as usize]) {
                self.cost[x as usize] = via;
                self.pred[x as usize] = id;
            }
        }
        // Propagate from x and from every neighbour that x can now improve.
        heap.clear();
        if obj.is_better(self.cost[x as usize], obj.infinite()) {
            heap.push(Entry {
                cost: self.cost[x as usize],
                node: x,
                smaller_is_better: better_is_smaller,
            });
        }
        while let Some(Entry { cost, node, .. }) = heap.pop() {
            if cost != self.cost[node as usize] {
                continue; // stale
            }
            for i in 0..self.adjacency[node as usize].len() {
                let (v, c) = self.adjacency[node as usize][i];
                let via = obj.combine(cost, c);
                if obj.is_better(via, self.cost[v as usize]) {
                    self.cost[v as usize] = via;
                    self.pred[v as usize] = node;
                    heap.push(Entry {
                        cost: via,
                        node: v,
                        smaller_is_better: better_is_smaller,
                    });
                }
            }
        }
    }

    fn best_goal(&self) -> Option<(u32, Cost)> {
        let obj = &*self.objective;
        let mut best: Option<(u32, Cost)> = None;
        for &g in &self.goals {
            let c = self.cost[g as usize];
            if obj.is_better(c, obj.infinite()) && best.is_none_or(|(_, b)| obj.is_better(c, b)) {
                best = Some((g, c));
            }
        }
        best
    }

    /// Records the path to goal milestone `g` as the new best, of cost `c`.
    fn record_best(&self, g: u32, c: Cost) {
        if let Some(r) = &self.recorder {
            r.best(self.path_to(g), c);
        }
    }

    fn path_to(&self, mut g: u32) -> Vec<S::State> {
        let mut out = vec![self.states[g as usize].clone()];
        while self.pred[g as usize] != NONE {
            g = self.pred[g as usize];
            out.push(self.states[g as usize].clone());
        }
        out.reverse();
        out
    }
}

impl<S: StateSpace + 'static> Planner<S> for PrmStar<S> {
    fn name(&self) -> &'static str {
        "prm-star"
    }

    fn solve(
        &mut self,
        problem: &PlanningProblem<S>,
        termination: &mut Termination,
        rng: &mut dyn Rng,
    ) -> PlannerOutcome<S::State> {
        self.clear();
        if let Some(status) = check_start_and_goal(problem) {
            return PlannerOutcome::failure(status, self.stats(0));
        }
        let objective = self.objective.clone();
        let obj = &*objective;
        let si = &*problem.si;
        let space = si.space();
        let p = self.params.clone();
        let dim = space.dimension();
        let k_const = k_rrg(dim);
        let free = if p.use_k_nearest {
            space.measure()
        } else {
            estimate_free_measure(si, p.free_space_samples, rng)
        };
        let radius_of =
            |n: usize| (!p.use_k_nearest).then(|| prm_star_radius(dim, free, n, p.rewire_factor));
        let k_of = |n: usize| k_nearest(k_const, n, p.rewire_factor);
        let rule = Neighbours {
            radius_of: &radius_of,
            k_of: &k_of,
        };
        let mut nbh = Vec::new();
        let mut heap = BinaryHeap::new();

        let start = self.add_milestone(problem, problem.start.clone(), obj.infinite());
        self.cost[start as usize] = obj.identity();
        if problem.goal.is_satisfied(space, &problem.start) {
            self.goals.push(start);
            self.progress.improve(obj, termination, obj.identity());
            return PlannerOutcome::exact(vec![problem.start.clone()], self.stats(0));
        }
        // A goal state is the second milestone, connected in the first iteration.
        let mut goal_pending = problem
            .goal
            .state()
            .map(|g| self.add_milestone(problem, g.clone(), obj.infinite()));
        if let Some(g) = goal_pending {
            self.goals.push(g);
        }
        let mut best: Option<(u32, Cost)> = None;
        while !termination.should_stop() {
            if let Some((_, c)) = best
                && obj.is_satisfied(c)
            {
                break;
            }
            if let Some(g) = goal_pending.take() {
                self.connect(problem, g, rule, &mut nbh, &mut heap, None);
                best = self.best_goal();
                if let Some((g, c)) = best {
                    self.progress.improve(obj, termination, c);
                    self.record_best(g, c);
                }
                continue;
            }
            let is_goal = problem.goal.state().is_none() && uniform01(rng) < p.goal_bias;
            let s = if is_goal {
                let g = problem.goal.sample(space, rng);
                if !si.is_valid(&g) {
                    continue;
                }
                g
            } else {
                match self.prefetch.next(&mut *self.sampler, si, rng) {
                    Some(s) => s,
                    None => continue,
                }
            };
            let reached = is_goal || problem.goal.is_satisfied(space, &s);
            let x = self.add_milestone(problem, s, obj.infinite());
            if reached {
                self.goals.push(x);
            }
            self.connect(problem, x, rule, &mut nbh, &mut heap, best.map(|b| b.1));
            let now = self.best_goal();
            if let Some((g, c)) = now
                && best.is_none_or(|(_, b)| obj.is_better(c, b))
            {
                self.progress.improve(obj, termination, c);
                self.record_best(g, c);
                best = now;
            }
        }
        let stats = self.stats(termination.iterations_done());
        match self.best_goal() {
            Some((g, _)) => PlannerOutcome::exact(self.path_to(g), stats),
            None => PlannerOutcome::failure(PlannerStatus::Timeout, stats),
        }
    }

    fn clear(&mut self) {
        self.prefetch.clear();
        self.nn.clear();
        self.states.clear();
        self.adjacency.clear();
        self.cost.clear();
        self.pred.clear();
        self.g_hat.clear();
        self.h_hat.clear();
        self.goals.clear();
        self.edges = 0;
        self.progress.clear();
        if let Some(r) = &self.recorder {
            r.clear_tree(0);
        }
    }

    fn graph(&self) -> PlannerGraph<S::State> {
        let obj = &*self.objective;
        let mut g = PlannerGraph::default();
        for (i, s) in self.states.iter().enumerate() {
            g.states.push(s.clone());
            g.labels
                .push(u32::from(!obj.is_better(self.cost[i], obj.infinite())));
            for &(j, _) in &self.adjacency[i] {
                if (j as usize) > i {
                    g.edges.push((i, j as usize));
                }
            }
        }
        g
    }

    fn progress(&self) -> Vec<ProgressPoint> {
        self.progress.points.clone()
    }

    fn set_recorder(&mut self, recorder: Option<Recorder<S::State>>) -> bool {
        // Each solve starts from an empty roadmap (`clear`), so recording starts empty.
        self.clear();
        self.recorder = recorder;
        true
    }
}
