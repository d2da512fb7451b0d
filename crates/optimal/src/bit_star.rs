//! BIT*: batch informed trees.
//!
//! # Algorithm (Gammell, Barfoot & Srinivasa 2020, Algorithm 1)
//! BIT* searches an implicit random geometric graph in order of solution cost, like A*
//! on a graph that grows in batches. Each batch adds `samples_per_batch` valid samples
//! drawn from the informed set of the current solution ([`crate::informed`]). The
//! search keeps two queues:
//! * the **vertex queue** of tree vertices, by `g_T(v) + ĥ(v)`;
//! * the **edge queue** of candidate edges `(v, x)`, by `g_T(v) + ĉ(v, x) + ĥ(x)`, where
//!   `ĉ` is the admissible edge-cost heuristic and `ĥ` the cost-to-go heuristic.
//!
//! A vertex is expanded (its edges to the nearby samples, and for new vertices the
//! rewiring edges to nearby vertices, are queued) while its key is no worse than the best
//! edge's. The best edge is then processed **lazily**: only if it could improve both the
//! solution and its target's cost is the motion collision-checked and its true cost
//! computed; if it still improves, the target joins the tree (or is rewired). The batch
//! ends when the best edge cannot improve the solution. Before the next batch the graph
//! is pruned of every state whose `ĝ + ĥ` cannot beat the solution (vertices that lose
//! their path to the start return to the samples).
//!
//! Costs in the tree only ever decrease. When a vertex's cost decreases (it or an
//! ancestor is rewired) its queue entries become stale: each entry carries the vertex's
//! cost version, stale entries are discarded when popped, and the vertex is queued
//! again, so every live entry has its exact key.
//!
//! One planner iteration is one unit of work: drawing one sample, expanding one vertex or
//! processing one edge; the termination condition is polled before each.
//!
//! # Parallelism
//! A batch's samples are drawn in parallel on rayon's current pool (run `solve` inside
//! `rayon::ThreadPool::install` to choose the threads): the batch's remaining draws get
//! one seed each, drawn in order from the planner's generator, and each draw (informed
//! sample and validity check) comes from its own seed's generator, so the batch is the same
//! on any number of threads; one iteration still takes one draw. Goal-region samples are
//! drawn one at a time. The search is sequential: one ordered edge queue whose every step
//! depends on the previous one (each processed edge can change the tree costs that order
//! the queue). For more threads on the search, run several seeds in a
//! [`piano_sampling::portfolio`].
//!
//! # Guarantees
//! Asymptotically optimal and probabilistically complete (for the rewire factor > 1);
//! the best cost never gets worse; every tree edge has passed the motion validator.
//!
//! # Complexity
//! Each edge is collision-checked at most once per batch, and only when its heuristic
//! says it can improve the solution; `O(log n)` neighbours per vertex expansion.
//!
//! # References
//! J. D. Gammell, T. D. Barfoot, S. S. Srinivasa, "Batch Informed Trees (BIT*):
//! informed asymptotically optimal anytime search", IJRR 39(5), 2020 (and ICRA 2015).
//! OMPL's `BITstar`, whose defaults (100 samples per batch, pruning at 5% improvement,
//! k-nearest, rewire factor 1.1) these follow.

use crate::common::Progress;
use crate::connection::{estimate_free_measure, k_nearest, k_rrg, rrt_star_gamma, rrt_star_radius};
use crate::informed::{InformedSampler, InformedSet, default_informed_sampler};
use crate::objective::{Cost, Objective, default_objective};
use piano_cspace::problem::PlanningProblem;
use piano_cspace::{Real, Rng, StateSpace};
use piano_sampling::nn::{NearestNeighbors, default_nearest};
use piano_sampling::planner::check_start_and_goal;
use piano_sampling::record::Recorder;
use piano_sampling::{
    Planner, PlannerGraph, PlannerOutcome, PlannerStats, PlannerStatus, ProgressPoint, Termination,
};
use std::cmp::Ordering;
use std::collections::{BinaryHeap, HashSet};
use std::sync::Arc;

/// Parameters of [`BitStar`], with OMPL's names and defaults.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct BitStarParams {
    /// Valid samples added per batch.
    pub samples_per_batch: usize,
    /// The factor over the smallest connection constants.
    pub rewire_factor: Real,
    /// Connect to the `k_n` nearest (true) or to all within `r_n`.
    pub use_k_nearest: bool,
    /// Prune the graph between batches.
    pub use_graph_pruning: bool,
    /// Prune only after the solution improved by more than this fraction.
    pub prune_threshold_as_fractional_cost_change: Real,
    /// Proposals per informed sample before the draw counts as failed.
    pub number_sampling_attempts: usize,
    /// Uniform states checked to estimate the free-space measure for the radius rule.
    pub free_space_samples: usize,
    /// Goal samples added per batch (goal regions only).
    pub goal_samples_per_batch: usize,
}

impl Default for BitStarParams {
    fn default() -> Self {
        Self {
            samples_per_batch: 100,
            rewire_factor: 1.1,
            use_k_nearest: true,
            use_graph_pruning: true,
            prune_threshold_as_fractional_cost_change: 0.05,
            number_sampling_attempts: 100,
            free_space_samples: 1000,
            goal_samples_per_batch: 1,
        }
    }
}

const NONE: u32 = u32::MAX;

/// A state of the implicit graph: a sample, or a vertex of the tree.
#[derive(Clone, Debug)]
struct Node<State> {
    state: State,
    /// Admissible cost-to-come ĝ and cost-to-go ĥ.
    g_hat: Cost,
    h_hat: Cost,
    /// Cost-to-come in the tree (infinite for samples).
    g: Cost,
    parent: u32,
    inc: Cost,
    children: Vec<u32>,
    vertex: bool,
    /// Bumped whenever `g` changes, to detect stale queue entries.
    version: u32,
    /// `g` at the last expansion that queued rewiring edges (infinite: never).
    rewired_at: Cost,
    goal: bool,
}

/// A queue entry: the key (primary, secondary) in the objective's order, best first.
#[derive(Clone, Copy, Debug)]
struct Entry {
    key: Cost,
    tie: Cost,
    from: u32,
    to: u32,
    version: u32,
    smaller_is_better: bool,
}

impl PartialEq for Entry {
    fn eq(&self, other: &Self) -> bool {
        self.cmp(other) == Ordering::Equal
    }
}
impl Eq for Entry {}
impl PartialOrd for Entry {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}
impl Ord for Entry {
    fn cmp(&self, other: &Self) -> Ordering {
        let (a, b) = if self.smaller_is_better {
            (other, self)
        } else {
            (self, other)
        };
        a.key
            .total_cmp(&b.key)
            .then(a.tie.total_cmp(&b.tie))
            .then(other.from.cmp(&self.from))
            .then(other.to.cmp(&self.to))
    }
}

/// The BIT* planner.
pub struct BitStar<S: StateSpace> {
    /// The parameters.
    pub params: BitStarParams,
    objective: Arc<dyn Objective<S>>,
    informed: Box<dyn InformedSampler<S>>,
    nodes: Vec<Node<S::State>>,
    samples_nn: Box<dyn NearestNeighbors<S>>,
    vertices_nn: Box<dyn NearestNeighbors<S>>,
    best_goal: Option<u32>,
    vertex_count: usize,
    sample_count: usize,
    progress: Progress,
    /// Where samples, tree edges (added, rewired, pruned) and best paths are recorded
    /// (off: `None`).
    recorder: Option<Recorder<S::State>>,
}

impl<S: StateSpace + 'static> BitStar<S> {
    /// BIT* with these parameters, path length, and the space's informed sampler.
    pub fn new(params: BitStarParams) -> Self {
        Self::with_parts(params, default_objective::<S>(), default_nearest::<S>)
    }

    /// BIT* with its own objective and nearest-neighbour structures (two are made: one
    /// for the samples, one for the tree).
    pub fn with_parts(
        params: BitStarParams,
        objective: Arc<dyn Objective<S>>,
        nn: fn() -> Box<dyn NearestNeighbors<S>>,
    ) -> Self {
        Self {
            params,
            objective,
            informed: default_informed_sampler::<S>(),
            nodes: Vec::new(),
            samples_nn: nn(),
            vertices_nn: nn(),
            best_goal: None,
            vertex_count: 0,
            sample_count: 0,
            progress: Progress::default(),
            recorder: None,
        }
    }
}

/// What the main loop does next.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Phase {
    /// Drawing the batch's samples: this many valid ones still to add.
    Sampling(usize),
    /// Searching the batch's graph.
    Searching,
}

impl<S: StateSpace> BitStar<S> {
    /// The tree path from the root to node `id`, root first.
    fn path_to(&self, mut id: u32) -> Vec<S::State> {
        let mut out = vec![self.nodes[id as usize].state.clone()];
        while self.nodes[id as usize].parent != NONE {
            id = self.nodes[id as usize].parent;
            out.push(self.nodes[id as usize].state.clone());
        }
        out.reverse();
        out
    }

    /// Replaces the informed sampler.
    pub fn with_informed_sampler(mut self, sampler: Box<dyn InformedSampler<S>>) -> Self {
        self.informed = sampler;
        self
    }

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
            graph_states: self.vertex_count,
            graph_motions: self.vertex_count.saturating_sub(1),
        }
    }

    fn best_cost(&self) -> Cost {
        match self.best_goal {
            Some(g) => self.nodes[g as usize].g,
            None => self.objective.infinite(),
        }
    }

    fn new_node(&mut self, problem: &PlanningProblem<S>, state: S::State) -> u32 {
        let si = &*problem.si;
        let obj = &*self.objective;
        let g_hat = obj.motion_cost_heuristic(si, &problem.start, &state);
        let h_hat = obj.cost_to_go(si, &state, &problem.goal);
        let goal = problem.goal.is_satisfied(si.space(), &state);
        let id = self.nodes.len() as u32;
        if let Some(r) = &self.recorder {
            r.add(0, id as usize, None, state.clone());
        }
        self.nodes.push(Node {
            state,
            g_hat,
            h_hat,
            g: obj.infinite(),
            parent: NONE,
            inc: obj.identity(),
            children: Vec::new(),
            vertex: false,
            version: 0,
            rewired_at: obj.infinite(),
            goal,
        });
        id
    }

    fn add_sample(&mut self, space: &S, id: u32) {
        self.samples_nn
            .add(space, self.nodes[id as usize].state.clone(), id as usize);
        self.sample_count += 1;
    }

    fn f_hat(&self, id: u32) -> Cost {
        let n = &self.nodes[id as usize];
        self.objective.combine(n.g_hat, n.h_hat)
    }

    /// Removes samples and vertices that cannot improve `best`; vertices cut off from the
    /// start become samples again. Renumbers the nodes and rebuilds the indexes.
    fn prune(&mut self, space: &S, best: Cost, failed: &mut HashSet<(u32, u32)>) {
        let obj = self.objective.clone();
        let obj = &*obj;
        let n = self.nodes.len();
        let keep: Vec<bool> = (0..n)
            .map(|i| {
                let f = self.f_hat(i as u32);
                let node = &self.nodes[i];
                i == 0
                    || Some(i as u32) == self.best_goal
                    || (node.goal && !node.vertex)
                    || if node.vertex {
                        !obj.is_better(best, f)
                    } else {
                        obj.is_better(f, best)
                    }
            })
            .collect();
        // Vertices still connected to the start through kept vertices.
        let mut connected = vec![false; n];
        let mut stack = vec![0u32];
        while let Some(x) = stack.pop() {
            connected[x as usize] = true;
            for &c in &self.nodes[x as usize].children {
                if keep[c as usize] {
                    stack.push(c);
                }
            }
        }
        if let Some(r) = &self.recorder {
            // Edges into vertices cut off from the start go; removed states take their
            // edges with them.
            for (i, node) in self.nodes.iter().enumerate() {
                if keep[i] && node.vertex && !connected[i] && node.parent != NONE {
                    r.unlink(0, node.parent as usize, i);
                }
            }
            r.retain(0, &keep);
        }
        let mut new_id = vec![NONE; n];
        let mut next = 0u32;
        for i in 0..n {
            if keep[i] {
                new_id[i] = next;
                next += 1;
            }
        }
        let old = std::mem::take(&mut self.nodes);
        self.samples_nn.clear();
        self.vertices_nn.clear();
        self.vertex_count = 0;
        self.sample_count = 0;
        for (i, mut node) in old.into_iter().enumerate() {
            if !keep[i] {
                continue;
            }
            if node.vertex && !connected[i] {
                // Cut off: back to the samples.
                node.vertex = false;
                node.g = obj.infinite();
                node.parent = NONE;
                node.inc = obj.identity();
                node.children.clear();
                node.rewired_at = obj.infinite();
            } else if node.vertex {
                node.parent = if node.parent == NONE {
                    NONE
                } else {
                    new_id[node.parent as usize]
                };
                node.children = node
                    .children
                    .iter()
                    .filter(|&&c| keep[c as usize] && connected[c as usize])
                    .map(|&c| new_id[c as usize])
                    .collect();
            }
            node.version += 1;
            let id = self.nodes.len();
            if node.vertex {
                self.vertices_nn.add(space, node.state.clone(), id);
                self.vertex_count += 1;
            } else {
                self.samples_nn.add(space, node.state.clone(), id);
                self.sample_count += 1;
            }
            self.nodes.push(node);
        }
        self.best_goal = self.best_goal.map(|g| new_id[g as usize]);
        failed.clear();
    }
}

impl<S: StateSpace + 'static> Planner<S> for BitStar<S> {
    fn name(&self) -> &'static str {
        "bit-star"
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
        let gamma = if p.use_k_nearest {
            0.0
        } else {
            rrt_star_gamma(dim, estimate_free_measure(si, p.free_space_samples, rng))
        };
        let unbounded = Real::INFINITY;
        let smaller_is_better = obj.is_better(obj.identity(), obj.infinite());
        let cost_is_distance = obj.motion_cost_is_distance();

        // The start is the root; a goal state is the first sample.
        let root = self.new_node(problem, problem.start.clone());
        {
            let r = &mut self.nodes[root as usize];
            r.vertex = true;
            r.g = obj.identity();
        }
        self.vertices_nn
            .add(space, problem.start.clone(), root as usize);
        self.vertex_count = 1;
        if self.nodes[root as usize].goal {
            self.best_goal = Some(root);
            self.progress.improve(obj, termination, obj.identity());
            return PlannerOutcome::exact(vec![problem.start.clone()], self.stats(0));
        }
        if let Some(g) = problem.goal.state() {
            let id = self.new_node(problem, g.clone());
            self.add_sample(space, id);
        }

        let mut vertex_queue: BinaryHeap<Entry> = BinaryHeap::new();
        let mut edge_queue: BinaryHeap<Entry> = BinaryHeap::new();
        let mut failed: HashSet<(u32, u32)> = HashSet::new();
        let mut nbh: Vec<(usize, Real)> = Vec::new();
        let mut stack: Vec<u32> = Vec::new();
        let mut phase = Phase::Sampling(p.samples_per_batch);
        let mut drawn: std::collections::VecDeque<Option<S::State>> = Default::default();
        let mut pruned_cost = obj.infinite();
        let mut near_k = 1usize;
        let mut near_r = unbounded;
        let mut approx: (u32, Real) = (root, problem.goal.distance(space, &problem.start));

        let vertex_entry = |n: &Node<S::State>, id: u32| Entry {
            key: obj.combine(n.g, n.h_hat),
            tie: n.g,
            from: id,
            to: id,
            version: n.version,
            smaller_is_better,
        };

        while !termination.should_stop() {
            let best = self.best_cost();
            if self.best_goal.is_some() && obj.is_satisfied(best) {
                break;
            }
            match phase {
                Phase::Sampling(left) => {
                    if left == 0 {
                        // Drop the samples that became vertices from the index when they
                        // are the majority.
                        if self.samples_nn.len() > 2 * self.sample_count.max(1) {
                            self.samples_nn.clear();
                            for (i, node) in self.nodes.iter().enumerate() {
                                if !node.vertex {
                                    self.samples_nn.add(space, node.state.clone(), i);
                                }
                            }
                        }
                        // Start searching the batch: every vertex is queued again.
                        let n = self.vertex_count + self.sample_count;
                        near_k = k_nearest(k_const, n, p.rewire_factor);
                        near_r = rrt_star_radius(gamma, dim, n, p.rewire_factor, unbounded);
                        vertex_queue.clear();
                        edge_queue.clear();
                        for (i, node) in self.nodes.iter().enumerate() {
                            if node.vertex {
                                vertex_queue.push(vertex_entry(node, i as u32));
                            }
                        }
                        phase = Phase::Searching;
                        continue;
                    }
                    let set = InformedSet {
                        si,
                        objective: obj,
                        start: &problem.start,
                        goal: &problem.goal,
                        best,
                    };
                    let goal_draw =
                        problem.goal.state().is_none() && left <= p.goal_samples_per_batch;
                    let s = if goal_draw {
                        Some(problem.goal.sample(space, rng)).filter(|s| si.is_valid(s))
                    } else {
                        if drawn.is_empty() {
                            // The batch's remaining non-goal draws at once, one seed each
                            // (drawn in order), sampled and checked in parallel; the best
                            // cost, and so the informed set, is fixed while sampling.
                            let goals = if problem.goal.state().is_none() {
                                p.goal_samples_per_batch
                            } else {
                                0
                            };
                            let seeds: Vec<u64> = (0..left.saturating_sub(goals).max(1))
                                .map(|_| rng.next_u64())
                                .collect();
                            drawn.extend(self.informed.sample_valid_seeded(
                                &set,
                                p.number_sampling_attempts,
                                &seeds,
                            ));
                        }
                        drawn.pop_front().flatten()
                    };
                    if let Some(s) = s {
                        let id = self.new_node(problem, s);
                        self.add_sample(space, id);
                        phase = Phase::Sampling(left - 1);
                    }
                }
                Phase::Searching => {
                    // Drop stale entries at the heads of both queues.
                    while let Some(e) = vertex_queue.peek() {
                        let n = &self.nodes[e.from as usize];
                        if n.vertex && n.version == e.version {
                            break;
                        }
                        vertex_queue.pop();
                    }
                    while let Some(e) = edge_queue.peek() {
                        if self.nodes[e.from as usize].version == e.version
                            && self.nodes[e.from as usize].vertex
                        {
                            break;
                        }
                        edge_queue.pop();
                    }
                    let expand = match (vertex_queue.peek(), edge_queue.peek()) {
                        (Some(v), Some(e)) => !obj.is_better(e.key, v.key),
                        (Some(_), None) => true,
                        (None, _) => false,
                    };
                    if expand {
                        let e = vertex_queue.pop().expect("peeked");
                        let v = e.from;
                        // A vertex whose key cannot beat the solution has nothing to offer.
                        if self.best_goal.is_some() && !obj.is_better(e.key, best) {
                            vertex_queue.clear();
                            edge_queue.clear();
                            continue;
                        }
                        let (gv, ghv, ver) = {
                            let n = &self.nodes[v as usize];
                            (n.g, n.g_hat, n.version)
                        };
                        let vs = self.nodes[v as usize].state.clone();
                        // Edges to nearby samples (the index still holds the samples that
                        // became vertices; ask for enough to find k live ones).
                        if p.use_k_nearest {
                            let stored = self.samples_nn.len();
                            let live = self.sample_count.max(1);
                            let k = (near_k * stored).div_ceil(live).min(stored);
                            self.samples_nn.k_nearest(space, &vs, k, &mut nbh);
                            let mut seen = 0;
                            nbh.retain(|&(x, _)| {
                                let ok = seen < near_k && !self.nodes[x].vertex;
                                seen += usize::from(ok);
                                ok
                            });
                        } else {
                            self.samples_nn.within_radius(space, &vs, near_r, &mut nbh);
                        }
                        for &(x, d) in &nbh {
                            let x = x as u32;
                            let xn = &self.nodes[x as usize];
                            if xn.vertex || failed.contains(&(v, x)) {
                                continue;
                            }
                            let c_hat = if cost_is_distance {
                                d
                            } else {
                                obj.motion_cost_heuristic(si, &vs, &xn.state)
                            };
                            if !obj.is_better(obj.combine(obj.combine(ghv, c_hat), xn.h_hat), best)
                            {
                                continue;
                            }
                            let through = obj.combine(gv, c_hat);
                            edge_queue.push(Entry {
                                key: obj.combine(through, xn.h_hat),
                                tie: through,
                                from: v,
                                to: x,
                                version: ver,
                                smaller_is_better,
                            });
                        }
                        // Rewiring edges to nearby vertices, when v is new or cheaper than
                        // when it last offered them.
                        if obj.is_better(gv, self.nodes[v as usize].rewired_at) {
                            self.nodes[v as usize].rewired_at = gv;
                            if p.use_k_nearest {
                                self.vertices_nn.k_nearest(space, &vs, near_k, &mut nbh);
                            } else {
                                self.vertices_nn.within_radius(space, &vs, near_r, &mut nbh);
                            }
                            for &(w, d) in &nbh {
                                let w = w as u32;
                                let wn = &self.nodes[w as usize];
                                if w == v
                                    || w == root
                                    || !wn.vertex
                                    || wn.parent == v
                                    || self.nodes[v as usize].parent == w
                                    || failed.contains(&(v, w))
                                {
                                    continue;
                                }
                                let c_hat = if cost_is_distance {
                                    d
                                } else {
                                    obj.motion_cost_heuristic(si, &vs, &wn.state)
                                };
                                let through = obj.combine(gv, c_hat);
                                if !obj
                                    .is_better(obj.combine(obj.combine(ghv, c_hat), wn.h_hat), best)
                                    || !obj.is_better(through, wn.g)
                                {
                                    continue;
                                }
                                edge_queue.push(Entry {
                                    key: obj.combine(through, wn.h_hat),
                                    tie: through,
                                    from: v,
                                    to: w,
                                    version: ver,
                                    smaller_is_better,
                                });
                            }
                        }
                        continue;
                    }
                    let Some(e) = edge_queue.pop() else {
                        // Both queues are empty: the batch is exhausted.
                        phase = Phase::Sampling(p.samples_per_batch);
                        self.start_batch(space, &mut pruned_cost, &mut failed, &p);
                        continue;
                    };
                    if self.best_goal.is_some() && !obj.is_better(e.key, best) {
                        // Nothing left in this batch can improve the solution.
                        vertex_queue.clear();
                        edge_queue.clear();
                        phase = Phase::Sampling(p.samples_per_batch);
                        self.start_batch(space, &mut pruned_cost, &mut failed, &p);
                        continue;
                    }
                    let (v, x) = (e.from, e.to);
                    let (gv, ghv) = (self.nodes[v as usize].g, self.nodes[v as usize].g_hat);
                    let (gx, hx) = (self.nodes[x as usize].g, self.nodes[x as usize].h_hat);
                    // The heuristic cost into x must beat x's cost in the tree.
                    if !obj.is_better(e.tie, gx) {
                        continue;
                    }
                    // The real edge: collision check, then its true cost.
                    if !si
                        .check_motion(&self.nodes[v as usize].state, &self.nodes[x as usize].state)
                    {
                        failed.insert((v, x));
                        continue;
                    }
                    let c = obj.motion_cost(
                        si,
                        &self.nodes[v as usize].state,
                        &self.nodes[x as usize].state,
                    );
                    if !obj.is_better(obj.combine(obj.combine(ghv, c), hx), best) {
                        continue;
                    }
                    let new_g = obj.combine(gv, c);
                    if !obj.is_better(new_g, gx) {
                        continue;
                    }
                    let was_vertex = self.nodes[x as usize].vertex;
                    if was_vertex {
                        let old = self.nodes[x as usize].parent;
                        if old != NONE {
                            let ch = &mut self.nodes[old as usize].children;
                            if let Some(pos) = ch.iter().position(|&y| y == x) {
                                ch.swap_remove(pos);
                            }
                        }
                    } else {
                        self.nodes[x as usize].vertex = true;
                        self.vertices_nn.add(
                            space,
                            self.nodes[x as usize].state.clone(),
                            x as usize,
                        );
                        self.vertex_count += 1;
                        self.sample_count -= 1;
                    }
                    if let Some(r) = &self.recorder {
                        let old = self.nodes[x as usize].parent;
                        if was_vertex && old != NONE {
                            r.unlink(0, old as usize, x as usize);
                        }
                        r.link(0, v as usize, x as usize);
                    }
                    {
                        let xn = &mut self.nodes[x as usize];
                        xn.parent = v;
                        xn.inc = c;
                        xn.g = new_g;
                        xn.version += 1;
                    }
                    self.nodes[v as usize].children.push(x);
                    vertex_queue.push(vertex_entry(&self.nodes[x as usize], x));
                    // Descendants got cheaper too: new versions, queued again.
                    if was_vertex {
                        stack.clear();
                        stack.push(x);
                        while let Some(y) = stack.pop() {
                            let gy = self.nodes[y as usize].g;
                            for i in 0..self.nodes[y as usize].children.len() {
                                let ch = self.nodes[y as usize].children[i];
                                let cn = &mut self.nodes[ch as usize];
                                cn.g = obj.combine(gy, cn.inc);
                                cn.version += 1;
                                vertex_queue.push(vertex_entry(cn, ch));
                                stack.push(ch);
                            }
                        }
                    }
                    // The best solution.
                    let mut best_now = self.best_cost();
                    let mut best_node = self.best_goal;
                    let mut consider = |id: u32, nodes: &Vec<Node<S::State>>| {
                        let n = &nodes[id as usize];
                        if n.goal && n.vertex && obj.is_better(n.g, best_now) {
                            best_now = n.g;
                            best_node = Some(id);
                        }
                    };
                    consider(x, &self.nodes);
                    if was_vertex {
                        // Goal vertices below x may have improved.
                        stack.clear();
                        stack.push(x);
                        while let Some(y) = stack.pop() {
                            consider(y, &self.nodes);
                            stack.extend(self.nodes[y as usize].children.iter().copied());
                        }
                    }
                    if best_node != self.best_goal || obj.is_better(best_now, best) {
                        self.best_goal = best_node;
                        self.progress.improve(obj, termination, best_now);
                        if let (Some(r), Some(g)) = (&self.recorder, best_node) {
                            r.best(self.path_to(g), best_now);
                        }
                    }
                    if self.best_goal.is_none() {
                        let d = problem.goal.distance(space, &self.nodes[x as usize].state);
                        if d < approx.1 {
                            approx = (x, d);
                        }
                    }
                }
            }
        }

        let stats = self.stats(termination.iterations_done());
        let path_to = |id: u32| self.path_to(id);
        match self.best_goal {
            Some(g) => PlannerOutcome::exact(path_to(g), stats),
            None if approx.0 != root => PlannerOutcome {
                status: PlannerStatus::ApproximateSolution,
                path: Some(path_to(approx.0)),
                goal_distance: approx.1,
                stats,
            },
            None => PlannerOutcome::failure(PlannerStatus::Timeout, stats),
        }
    }

    fn clear(&mut self) {
        self.nodes.clear();
        self.samples_nn.clear();
        self.vertices_nn.clear();
        self.best_goal = None;
        self.vertex_count = 0;
        self.sample_count = 0;
        self.progress.clear();
        if let Some(r) = &self.recorder {
            r.clear_tree(0);
        }
    }

    fn graph(&self) -> PlannerGraph<S::State> {
        let mut g = PlannerGraph::default();
        let mut index = vec![usize::MAX; self.nodes.len()];
        for (i, n) in self.nodes.iter().enumerate() {
            if n.vertex {
                index[i] = g.states.len();
                g.states.push(n.state.clone());
                g.labels.push(0);
            }
        }
        for (i, n) in self.nodes.iter().enumerate() {
            if n.vertex && n.parent != NONE {
                g.edges.push((index[n.parent as usize], index[i]));
            }
        }
        g
    }

    fn progress(&self) -> Vec<ProgressPoint> {
        self.progress.points.clone()
    }

    fn set_recorder(&mut self, recorder: Option<Recorder<S::State>>) -> bool {
        // Each solve starts from no nodes (`clear`), so recording starts empty.
        self.clear();
        self.recorder = recorder;
        true
    }
}

impl<S: StateSpace> BitStar<S> {
    /// Between batches: prune when the solution improved enough since the last pruning.
    fn start_batch(
        &mut self,
        space: &S,
        pruned_cost: &mut Cost,
        failed: &mut HashSet<(u32, u32)>,
        p: &BitStarParams,
    ) {
        let obj = self.objective.clone();
        let best = self.best_cost();
        if !p.use_graph_pruning || self.best_goal.is_none() {
            return;
        }
        let improved = if obj.is_better(*pruned_cost, obj.infinite()) && *pruned_cost != 0.0 {
            ((best - *pruned_cost) / *pruned_cost).abs()
                > p.prune_threshold_as_fractional_cost_change
        } else {
            true
        };
        if improved {
            self.prune(space, best, failed);
            *pruned_cost = best;
        }
    }
}
