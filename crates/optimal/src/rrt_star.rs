//! RRT* and Informed RRT*.
//!
//! # Algorithm (Karaman & Frazzoli 2011, Algorithm 6)
//! Each iteration draws a sample `x_rand` (the goal with probability `goal_bias` until
//! the goal is in the tree), finds the nearest tree state, steers at most `range` (η)
//! towards the sample to `x_new`, and if that motion is valid:
//! 1. **choose parent**: among the near set `X_near` (the `k_n` nearest, or all within
//!    `r_n`, see [`crate::connection`]) pick the state through which `x_new` is reached
//!    most cheaply by a valid motion. With `delay_collision_checking` (OMPL's default)
//!    the candidates are sorted by cost and checked in that order, so usually only one
//!    motion is checked;
//! 2. **rewire**: every near state that becomes cheaper through `x_new` is re-parented
//!    to it (motions checked once: the choose-parent verdicts are cached, the space and
//!    objective being symmetric), and the new costs are pushed down its subtree.
//!
//! The goal states in the tree are re-examined whenever costs changed; every improvement
//! of the best cost is recorded ([`Planner::progress`]). The run stops when the
//! objective's cost threshold is met or the termination condition fires.
//!
//! # Informed RRT*
//! [`InformedRrtStar`] is RRT* with three switches on (as OMPL's `InformedRRTstar`):
//! once a solution of cost `c` exists, samples come from the informed set
//! ([`crate::informed`]: the prolate hyperspheroid, sampled directly); the tree is
//! pruned of states whose heuristic `ĝ(x) + ĥ(x)` is worse than `c` (after improvements
//! of more than `prune_threshold`); and the connection radius uses the informed set's
//! measure (`pruned_measure`).
//!
//! # Parallelism
//! None: one tree grown one sample at a time, each step on the tree the previous step
//! left. For threads, run several seeds in a [`piano_sampling::portfolio`].
//!
//! # Guarantees
//! Asymptotically optimal for the radius rule with `γ > γ*` and for the k-nearest rule
//! with `k > e(1 + 1/d)` (piano's default, OMPL's `1.1 · 2^{d+1} e (1 + 1/d)`, is far
//! above it; see [`k_rrt_star`](crate::connection::k_rrt_star)): the best cost converges to the optimum
//! almost surely as the iterations grow. The best cost never gets worse during a run.
//! Probabilistically complete. Every tree edge has passed the motion validator.
//!
//! # Complexity
//! O(log n) expected neighbours per iteration (k-nearest: exactly `k_n`), each costing
//! one objective evaluation and at most one motion check (choose-parent and rewiring
//! share the verdicts); nearest-neighbour queries in the GNAT are sub-linear.
//!
//! # References
//! S. Karaman, E. Frazzoli, "Sampling-based algorithms for optimal motion planning",
//! IJRR 30(7), 2011. J. D. Gammell, S. S. Srinivasa, T. D. Barfoot, "Informed RRT*",
//! IROS 2014. OMPL's `RRTstar` and `InformedRRTstar`, whose parameter names and defaults
//! these follow.

use crate::common::{Progress, cost_order, resolve_range, uniform01};
use crate::connection::{
    estimate_free_measure, k_nearest, k_rrt_star, rrt_star_gamma, rrt_star_radius,
};
use crate::informed::{InformedSampler, InformedSet, RejectionSampler, default_informed_sampler};
use crate::objective::{Cost, Objective, default_objective};
use piano_cspace::problem::PlanningProblem;
use piano_cspace::{Real, Rng, StateSpace};
use piano_sampling::nn::{NearestNeighbors, default_nearest};
use piano_sampling::planner::check_start_and_goal;
use piano_sampling::record::Recorder;
use piano_sampling::{
    Planner, PlannerGraph, PlannerOutcome, PlannerStats, PlannerStatus, ProgressPoint, Termination,
};
use std::sync::Arc;

/// Parameters of [`RrtStar`] and [`InformedRrtStar`], with OMPL's names and defaults.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RrtStarParams {
    /// The longest motion added in one step (η); `None`: 0.2 × the maximum extent.
    pub range: Option<Real>,
    /// The probability of steering towards the goal (until the goal is in the tree).
    pub goal_bias: Real,
    /// The factor over the theorems' smallest connection constants (OMPL: 1.1).
    pub rewire_factor: Real,
    /// Connect to the `k_n` nearest (true, OMPL's default) or to all within `r_n`.
    pub use_k_nearest: bool,
    /// Sort the parent candidates by cost and check motions lazily in that order.
    pub delay_collision_checking: bool,
    /// Remove states that cannot improve the solution after each improvement.
    pub tree_pruning: bool,
    /// Prune only after the best cost improved by more than this fraction.
    pub prune_threshold: Real,
    /// Compute the connection radius from the informed set's measure.
    pub pruned_measure: bool,
    /// Sample the informed set once a solution exists.
    pub informed_sampling: bool,
    /// Reject uniform samples outside the informed set (exclusive with informed sampling).
    pub sample_rejection: bool,
    /// Do not add new states whose cost-to-come plus heuristic cannot improve the solution.
    pub new_state_rejection: bool,
    /// Prune and reject with the admissible cost-to-come `ĝ(x)` (true) or the tree's
    /// cost-to-come (false).
    pub use_admissible_heuristic: bool,
    /// Proposals per informed sample before the iteration is skipped.
    pub number_sampling_attempts: usize,
    /// Uniform states checked to estimate the free-space measure for the radius rule.
    pub free_space_samples: usize,
}

impl Default for RrtStarParams {
    fn default() -> Self {
        Self {
            range: None,
            goal_bias: 0.05,
            rewire_factor: 1.1,
            use_k_nearest: true,
            delay_collision_checking: true,
            tree_pruning: false,
            prune_threshold: 0.05,
            pruned_measure: false,
            informed_sampling: false,
            sample_rejection: false,
            new_state_rejection: false,
            use_admissible_heuristic: true,
            number_sampling_attempts: 100,
            free_space_samples: 1000,
        }
    }
}

impl RrtStarParams {
    /// The settings of Informed RRT* (OMPL's `InformedRRTstar`).
    pub fn informed() -> Self {
        Self {
            tree_pruning: true,
            pruned_measure: true,
            informed_sampling: true,
            ..Self::default()
        }
    }
}

const NONE: u32 = u32::MAX;

/// The RRT* tree: states with parent links, children lists and cached costs.
struct CostTree<S: StateSpace> {
    states: Vec<S::State>,
    parent: Vec<u32>,
    /// Cost-to-come from the root.
    cost: Vec<Cost>,
    /// Cost of the motion from the parent.
    inc: Vec<Cost>,
    children: Vec<Vec<u32>>,
    nn: Box<dyn NearestNeighbors<S>>,
}

impl<S: StateSpace> CostTree<S> {
    fn clear(&mut self) {
        self.states.clear();
        self.parent.clear();
        self.cost.clear();
        self.inc.clear();
        self.children.clear();
        self.nn.clear();
    }

    fn len(&self) -> usize {
        self.states.len()
    }

    fn add(&mut self, space: &S, state: S::State, parent: u32, cost: Cost, inc: Cost) -> u32 {
        let id = self.states.len() as u32;
        self.nn.add(space, state.clone(), id as usize);
        self.states.push(state);
        self.parent.push(parent);
        self.cost.push(cost);
        self.inc.push(inc);
        self.children.push(Vec::new());
        if parent != NONE {
            self.children[parent as usize].push(id);
        }
        id
    }

    fn reparent(&mut self, x: u32, new_parent: u32, inc: Cost, cost: Cost) {
        let old = self.parent[x as usize];
        if old != NONE {
            let c = &mut self.children[old as usize];
            if let Some(pos) = c.iter().position(|&y| y == x) {
                c.swap_remove(pos);
            }
        }
        self.parent[x as usize] = new_parent;
        self.inc[x as usize] = inc;
        self.cost[x as usize] = cost;
        self.children[new_parent as usize].push(x);
    }

    /// Pushes `x`'s cost down its subtree.
    fn update_subtree(&mut self, objective: &dyn Objective<S>, x: u32, stack: &mut Vec<u32>) {
        stack.clear();
        stack.push(x);
        while let Some(p) = stack.pop() {
            let pc = self.cost[p as usize];
            for i in 0..self.children[p as usize].len() {
                let c = self.children[p as usize][i];
                self.cost[c as usize] = objective.combine(pc, self.inc[c as usize]);
                stack.push(c);
            }
        }
    }

    fn path_to(&self, mut id: u32) -> Vec<S::State> {
        let mut out = vec![self.states[id as usize].clone()];
        while self.parent[id as usize] != NONE {
            id = self.parent[id as usize];
            out.push(self.states[id as usize].clone());
        }
        out.reverse();
        out
    }
}

/// The RRT* planner (and, with [`RrtStarParams::informed`], Informed RRT*).
///
/// # Example
/// ```
/// use piano_collision::scene::Scene;
/// use piano_cspace::seeded_rng;
/// use piano_optimal::RrtStar;
/// use piano_sampling::{Planner, Termination};
///
/// let scene = Scene::parse(r#"{"space": "R2", "bounds": {"min": [0, 0], "max": [10, 10]},
///     "robot": {"type": "point"}, "start": [1, 1], "goal": [9, 9]}"#, "free", None).unwrap();
/// let problem = scene.r2_problem().unwrap();
/// let mut planner = RrtStar::new(Default::default());
/// let out = planner.solve(&problem, &mut Termination::iterations(3000), &mut seeded_rng(1));
/// assert!(out.status.is_exact());
/// let best = planner.progress().last().unwrap().best_cost;
/// assert!(best < 1.01 * 8.0 * 2f64.sqrt()); // the straight line is 11.31
/// ```
pub struct RrtStar<S: StateSpace> {
    /// The parameters.
    pub params: RrtStarParams,
    objective: Arc<dyn Objective<S>>,
    informed: Box<dyn InformedSampler<S>>,
    tree: CostTree<S>,
    goal_nodes: Vec<u32>,
    best_goal: Option<u32>,
    progress: Progress,
    name: &'static str,
    /// Where the growth, rewiring, pruning and best paths are recorded (off: `None`).
    recorder: Option<Recorder<S::State>>,
}

impl<S: StateSpace + 'static> RrtStar<S> {
    /// RRT* with these parameters, the path-length objective, the default nearest
    /// neighbours and the space's informed sampler.
    pub fn new(params: RrtStarParams) -> Self {
        Self::with_parts(params, default_objective::<S>(), default_nearest::<S>())
    }

    /// RRT* with its own objective and nearest-neighbour structure.
    pub fn with_parts(
        params: RrtStarParams,
        objective: Arc<dyn Objective<S>>,
        nn: Box<dyn NearestNeighbors<S>>,
    ) -> Self {
        Self {
            params,
            objective,
            informed: default_informed_sampler::<S>(),
            tree: CostTree {
                states: Vec::new(),
                parent: Vec::new(),
                cost: Vec::new(),
                inc: Vec::new(),
                children: Vec::new(),
                nn,
            },
            goal_nodes: Vec::new(),
            best_goal: None,
            progress: Progress::default(),
            name: "rrt-star",
            recorder: None,
        }
    }
}

impl<S: StateSpace> RrtStar<S> {
    /// Replaces the informed sampler (for spaces with their own direct sampler).
    pub fn with_informed_sampler(mut self, sampler: Box<dyn InformedSampler<S>>) -> Self {
        self.informed = sampler;
        self
    }

    /// Replaces the objective.
    pub fn set_objective(&mut self, objective: Arc<dyn Objective<S>>) {
        self.objective = objective;
    }

    /// The objective.
    pub fn objective(&self) -> &Arc<dyn Objective<S>> {
        &self.objective
    }

    /// The best solution's cost, if a solution exists.
    pub fn best_cost(&self) -> Option<Cost> {
        self.best_goal.map(|g| self.tree.cost[g as usize])
    }

    fn stats(&self, iterations: u64) -> PlannerStats {
        PlannerStats {
            iterations,
            graph_states: self.tree.len(),
            graph_motions: self.tree.len().saturating_sub(1),
        }
    }

    /// Removes the states whose heuristic cannot beat `best`, keeping every ancestor of a
    /// kept state; renumbers the rest and rebuilds the nearest-neighbour index.
    fn prune(&mut self, problem: &PlanningProblem<S>, best: Cost) -> usize {
        let si = &*problem.si;
        let obj = &*self.objective;
        let n = self.tree.len();
        let mut keep = vec![false; n];
        // Post-order over the tree from the root (index 0).
        let mut order = Vec::with_capacity(n);
        let mut stack = vec![0u32];
        while let Some(x) = stack.pop() {
            order.push(x);
            stack.extend(self.tree.children[x as usize].iter().copied());
        }
        for &x in order.iter().rev() {
            let xi = x as usize;
            let g = if self.params.use_admissible_heuristic {
                obj.motion_cost_heuristic(si, &problem.start, &self.tree.states[xi])
            } else {
                self.tree.cost[xi]
            };
            let f = obj.combine(g, obj.cost_to_go(si, &self.tree.states[xi], &problem.goal));
            keep[xi] = xi == 0
                || Some(x) == self.best_goal
                || !obj.is_better(best, f)
                || self.tree.children[xi].iter().any(|&c| keep[c as usize]);
        }
        let removed = keep.iter().filter(|k| !**k).count();
        if removed == 0 {
            return 0;
        }
        if let Some(r) = &self.recorder {
            r.retain(0, &keep);
        }
        let mut new_id = vec![NONE; n];
        let mut next = 0u32;
        for (i, &k) in keep.iter().enumerate() {
            if k {
                new_id[i] = next;
                next += 1;
            }
        }
        let states = std::mem::take(&mut self.tree.states);
        let parent = std::mem::take(&mut self.tree.parent);
        let cost = std::mem::take(&mut self.tree.cost);
        let inc = std::mem::take(&mut self.tree.inc);
        let children = std::mem::take(&mut self.tree.children);
        self.tree.nn.clear();
        for (i, s) in states.into_iter().enumerate() {
            if !keep[i] {
                continue;
            }
            let t = &mut self.tree;
            t.nn.add(si.space(), s.clone(), new_id[i] as usize);
            t.states.push(s);
            t.parent.push(if parent[i] == NONE {
                NONE
            } else {
                new_id[parent[i] as usize]
            });
            t.cost.push(cost[i]);
            t.inc.push(inc[i]);
            t.children.push(
                children[i]
                    .iter()
                    .filter(|&&c| keep[c as usize])
                    .map(|&c| new_id[c as usize])
                    .collect(),
            );
        }
        self.goal_nodes = self
            .goal_nodes
            .iter()
            .filter(|&&g| keep[g as usize])
            .map(|&g| new_id[g as usize])
            .collect();
        self.best_goal = self.best_goal.map(|g| new_id[g as usize]);
        removed
    }
}

impl<S: StateSpace + 'static> Planner<S> for RrtStar<S> {
    fn name(&self) -> &'static str {
        self.name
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
        let range = resolve_range(space, p.range);
        let dim = space.dimension();
        let k_const = k_rrt_star(dim);
        let space_measure = space.measure();
        let free_fraction = if p.use_k_nearest {
            1.0
        } else {
            (estimate_free_measure(si, p.free_space_samples, rng)
                / space_measure.max(Real::MIN_POSITIVE))
            .min(1.0)
        };
        let mut gamma = rrt_star_gamma(dim, space_measure * free_fraction);
        let cost_is_distance = obj.motion_cost_is_distance();
        let symmetric = obj.is_symmetric();
        let goal_is_state = problem.goal.state().is_some();

        self.tree.add(
            space,
            problem.start.clone(),
            NONE,
            obj.identity(),
            obj.identity(),
        );
        if let Some(r) = &self.recorder {
            r.add(0, 0, None, problem.start.clone());
        }
        if problem.goal.is_satisfied(space, &problem.start) {
            self.goal_nodes.push(0);
            self.best_goal = Some(0);
            self.progress.improve(obj, termination, obj.identity());
            return PlannerOutcome::exact(vec![problem.start.clone()], self.stats(0));
        }

        let mut best_cost = obj.infinite();
        let mut pruned_cost = obj.infinite();
        let mut approx: (u32, Real) = (0, problem.goal.distance(space, &problem.start));
        let mut nbh: Vec<(usize, Real)> = Vec::new();
        let mut costs: Vec<Cost> = Vec::new();
        let mut incs: Vec<Cost> = Vec::new();
        let mut order: Vec<usize> = Vec::new();
        let mut valid: Vec<i8> = Vec::new();
        let mut stack: Vec<u32> = Vec::new();
        let rejection = RejectionSampler;

        while !termination.should_stop() {
            // 1. Sample.
            let sample_goal =
                (!goal_is_state || self.goal_nodes.is_empty()) && uniform01(rng) < p.goal_bias;
            let x_rand = if sample_goal {
                problem.goal.sample(space, rng)
            } else if p.informed_sampling || p.sample_rejection {
                let set = InformedSet {
                    si,
                    objective: obj,
                    start: &problem.start,
                    goal: &problem.goal,
                    best: best_cost,
                };
                let s = if p.informed_sampling {
                    self.informed.sample(&set, p.number_sampling_attempts, rng)
                } else {
                    rejection.sample(&set, p.number_sampling_attempts, rng)
                };
                match s {
                    Some(s) => s,
                    None => continue,
                }
            } else {
                space.sample_uniform(rng)
            };

            // 2. Nearest, steer, near set (one k-nearest query serves both unless steered).
            let n = self.tree.len() + 1;
            let k = k_nearest(k_const, n, p.rewire_factor);
            let (nearest, d) = if p.use_k_nearest {
                self.tree.nn.k_nearest(space, &x_rand, k, &mut nbh);
                match nbh.first() {
                    Some(&(id, d)) => (id, d),
                    None => continue,
                }
            } else {
                match self.tree.nn.nearest(space, &x_rand) {
                    Some(x) => x,
                    None => continue,
                }
            };
            if d == 0.0 {
                continue; // the sample is already in the tree
            }
            let steered = d > range;
            let x_new = if steered {
                space.interpolate(&self.tree.states[nearest], &x_rand, range / d)
            } else {
                x_rand
            };
            if !si.check_motion(&self.tree.states[nearest], &x_new) {
                continue;
            }
            if p.use_k_nearest {
                if steered {
                    self.tree.nn.k_nearest(space, &x_new, k, &mut nbh);
                }
            } else {
                let r = rrt_star_radius(gamma, dim, n, p.rewire_factor, range);
                self.tree.nn.within_radius(space, &x_new, r, &mut nbh);
                if !nbh.iter().any(|&(id, _)| id == nearest) {
                    nbh.push((nearest, space.distance(&self.tree.states[nearest], &x_new)));
                }
            }

            // 3. Choose the parent.
            let m = nbh.len();
            costs.clear();
            incs.clear();
            valid.clear();
            valid.resize(m, 0);
            for &(id, dist) in &nbh {
                let inc = if cost_is_distance {
                    dist
                } else {
                    obj.motion_cost(si, &self.tree.states[id], &x_new)
                };
                incs.push(inc);
                costs.push(obj.combine(self.tree.cost[id], inc));
            }
            let near_idx = nbh
                .iter()
                .position(|&(id, _)| id == nearest)
                .expect("nearest is in the near set");
            let mut parent = near_idx;
            valid[near_idx] = 1;
            let connectable = |dist: Real| !p.use_k_nearest || dist < range;
            if p.delay_collision_checking {
                order.clear();
                order.extend(0..m);
                order.sort_by(|&a, &b| cost_order(obj, costs[a], costs[b]));
                for &i in &order {
                    if i == near_idx {
                        break;
                    }
                    if connectable(nbh[i].1) && si.check_motion(&self.tree.states[nbh[i].0], &x_new)
                    {
                        valid[i] = 1;
                        parent = i;
                        break;
                    }
                    valid[i] = -1;
                }
            } else {
                for i in 0..m {
                    if i != near_idx && obj.is_better(costs[i], costs[parent]) {
                        if connectable(nbh[i].1)
                            && si.check_motion(&self.tree.states[nbh[i].0], &x_new)
                        {
                            valid[i] = 1;
                            parent = i;
                        } else {
                            valid[i] = -1;
                        }
                    }
                }
            }
            let new_cost = costs[parent];

            if p.new_state_rejection && obj.is_better(best_cost, obj.infinite()) {
                let h = obj.combine(new_cost, obj.cost_to_go(si, &x_new, &problem.goal));
                if !obj.is_better(h, best_cost) {
                    continue;
                }
            }
            let goal_reached = problem.goal.is_satisfied(space, &x_new);
            let goal_dist = if goal_reached {
                0.0
            } else {
                problem.goal.distance(space, &x_new)
            };
            let new_id = self
                .tree
                .add(space, x_new, nbh[parent].0 as u32, new_cost, incs[parent]);
            if let Some(r) = &self.recorder {
                let state = self.tree.states[new_id as usize].clone();
                r.add(0, new_id as usize, Some(nbh[parent].0), state);
            }

            // 4. Rewire the near states through the new one.
            let mut changed = false;
            for i in 0..m {
                if i == parent {
                    continue;
                }
                let id = nbh[i].0;
                let inc = if symmetric {
                    incs[i]
                } else {
                    obj.motion_cost(
                        si,
                        &self.tree.states[new_id as usize],
                        &self.tree.states[id],
                    )
                };
                let c = obj.combine(new_cost, inc);
                if !obj.is_better(c, self.tree.cost[id]) {
                    continue;
                }
                let ok = match valid[i] {
                    0 => {
                        connectable(nbh[i].1)
                            && si.check_motion(
                                &self.tree.states[new_id as usize],
                                &self.tree.states[id],
                            )
                    }
                    v => v == 1,
                };
                if ok {
                    self.tree.reparent(id as u32, new_id, inc, c);
                    if let Some(r) = &self.recorder {
                        r.rewire(0, id, new_id as usize);
                    }
                    self.tree.update_subtree(obj, id as u32, &mut stack);
                    changed = true;
                }
            }

            // 5. Goal bookkeeping and the best solution.
            if goal_reached {
                self.goal_nodes.push(new_id);
                changed = true;
            } else if self.goal_nodes.is_empty() && goal_dist < approx.1 {
                approx = (new_id, goal_dist);
            }
            if changed && !self.goal_nodes.is_empty() {
                let mut improved = false;
                for &g in &self.goal_nodes {
                    let c = self.tree.cost[g as usize];
                    if self.best_goal.is_none() || obj.is_better(c, best_cost) {
                        best_cost = c;
                        self.best_goal = Some(g);
                        improved = true;
                    }
                }
                if improved {
                    self.progress.improve(obj, termination, best_cost);
                    if let (Some(r), Some(g)) = (&self.recorder, self.best_goal) {
                        r.best(self.tree.path_to(g), best_cost);
                    }
                    if p.tree_pruning {
                        let frac = if pruned_cost.is_finite() && pruned_cost != 0.0 {
                            ((best_cost - pruned_cost) / pruned_cost).abs()
                        } else {
                            1.0
                        };
                        if frac > p.prune_threshold {
                            self.prune(problem, best_cost);
                            pruned_cost = best_cost;
                            if p.pruned_measure && p.informed_sampling && !p.use_k_nearest {
                                let set = InformedSet {
                                    si,
                                    objective: obj,
                                    start: &problem.start,
                                    goal: &problem.goal,
                                    best: pruned_cost,
                                };
                                let measure = self.informed.measure(&set);
                                gamma = rrt_star_gamma(dim, measure * free_fraction);
                            }
                        }
                    }
                    if obj.is_satisfied(best_cost) {
                        break;
                    }
                }
            }
        }

        let stats = self.stats(termination.iterations_done());
        match self.best_goal {
            Some(g) => PlannerOutcome::exact(self.tree.path_to(g), stats),
            None if approx.0 != 0 => PlannerOutcome {
                status: PlannerStatus::ApproximateSolution,
                path: Some(self.tree.path_to(approx.0)),
                goal_distance: approx.1,
                stats,
            },
            None => PlannerOutcome::failure(PlannerStatus::Timeout, stats),
        }
    }

    fn clear(&mut self) {
        if let Some(r) = &self.recorder {
            r.clear_tree(0);
        }
        self.tree.clear();
        self.goal_nodes.clear();
        self.best_goal = None;
        self.progress.clear();
    }

    fn graph(&self) -> PlannerGraph<S::State> {
        let mut g = PlannerGraph::default();
        for (i, s) in self.tree.states.iter().enumerate() {
            g.states.push(s.clone());
            g.labels.push(0);
            let p = self.tree.parent[i];
            if p != NONE {
                g.edges.push((p as usize, i));
            }
        }
        g
    }

    fn progress(&self) -> Vec<ProgressPoint> {
        self.progress.points.clone()
    }

    fn set_recorder(&mut self, recorder: Option<Recorder<S::State>>) -> bool {
        self.recorder = recorder;
        true
    }
}

/// Informed RRT*: RRT* with informed sampling, tree pruning and the pruned measure
/// ([`RrtStar`] with [`RrtStarParams::informed`] set; described there).
pub struct InformedRrtStar<S: StateSpace>(RrtStar<S>);

impl<S: StateSpace + 'static> InformedRrtStar<S> {
    /// Informed RRT* with these parameters (the informed switches are forced on).
    pub fn new(params: RrtStarParams) -> Self {
        Self::with_parts(params, default_objective::<S>(), default_nearest::<S>())
    }

    /// Informed RRT* with its own objective and nearest-neighbour structure.
    pub fn with_parts(
        params: RrtStarParams,
        objective: Arc<dyn Objective<S>>,
        nn: Box<dyn NearestNeighbors<S>>,
    ) -> Self {
        let params = RrtStarParams {
            informed_sampling: true,
            tree_pruning: true,
            pruned_measure: true,
            sample_rejection: false,
            new_state_rejection: false,
            use_admissible_heuristic: true,
            ..params
        };
        let mut inner = RrtStar::with_parts(params, objective, nn);
        inner.name = "informed-rrt-star";
        Self(inner)
    }
}

impl<S: StateSpace> InformedRrtStar<S> {
    /// Replaces the informed sampler.
    pub fn with_informed_sampler(self, sampler: Box<dyn InformedSampler<S>>) -> Self {
        Self(self.0.with_informed_sampler(sampler))
    }

    /// The RRT* underneath (its parameters, objective, best cost).
    pub fn inner(&self) -> &RrtStar<S> {
        &self.0
    }

    /// The RRT* underneath, mutably.
    pub fn inner_mut(&mut self) -> &mut RrtStar<S> {
        &mut self.0
    }
}

impl<S: StateSpace + 'static> Planner<S> for InformedRrtStar<S> {
    fn name(&self) -> &'static str {
        self.0.name()
    }

    fn solve(
        &mut self,
        problem: &PlanningProblem<S>,
        termination: &mut Termination,
        rng: &mut dyn Rng,
    ) -> PlannerOutcome<S::State> {
        self.0.solve(problem, termination, rng)
    }

    fn clear(&mut self) {
        self.0.clear();
    }

    fn graph(&self) -> PlannerGraph<S::State> {
        self.0.graph()
    }

    fn progress(&self) -> Vec<ProgressPoint> {
        self.0.progress()
    }

    fn set_recorder(&mut self, recorder: Option<Recorder<S::State>>) -> bool {
        self.0.set_recorder(recorder)
    }
}
