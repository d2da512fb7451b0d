//! FMT*: the fast marching tree.
//!
//! # Algorithm (Janson, Schmerling, Clark & Pavone 2015, Algorithm 2)
//! FMT* draws `n` valid samples first, then grows a tree from the start **in cost
//! order**, like Dijkstra's algorithm on the implicit graph of the samples within
//! `r_n` of each other (or the `k_n` nearest, [`crate::connection`]). The open state `z`
//! of least cost-to-come is expanded: each unvisited neighbour `x` of `z` looks among
//! *its* open neighbours for the one `y_min` through which it is reached most cheaply,
//! ignoring obstacles, and only then is the single motion `y_min → x` collision-checked
//! (lazily). If it is valid `x` joins the tree and the open set; if not, `x` waits for a
//! later `z`. `z` is then closed. The search ends when the goal is expanded.
//!
//! One planner iteration draws one sample or expands one state. With `extended` (OMPL's
//! default), a search that runs out of open states before reaching the goal draws as many
//! samples again and searches anew; with `anytime`, a search that reached the goal does
//! the same, so the solution keeps improving with doubling sample sets (each search is a
//! complete FMT* run on all samples so far; the best cost is kept).
//!
//! # Parallelism
//! The expansion of a state runs in parallel on rayon's current pool (run `solve` inside
//! `rayon::ThreadPool::install` to choose the threads): the neighbour queries of its
//! unvisited neighbours, each one's search for its best open parent and its one motion
//! check are independent, and they are applied in neighbour order
//! ([`piano_sampling::parallel`]). Path, tree, costs and check counts are the same on any
//! number of threads. Sampling stays sequential (one generator, its draws in order).
//!
//! # Guarantees
//! Asymptotically optimal in the number of samples (Janson et al., Theorem 4.1);
//! probabilistically complete; every tree edge has passed the motion validator. Each
//! motion is checked at most once (failed checks are cached, OMPL's `cache_cc`).
//!
//! # Complexity
//! O(n log n) neighbour work and at most one motion check per sample per expansion that
//! reaches it.
//!
//! # References
//! L. Janson, E. Schmerling, A. Clark, M. Pavone, "Fast marching tree: a fast marching
//! sampling-based method for optimal motion planning in many dimensions", IJRR 34(7),
//! 2015. OMPL's `FMT` (defaults: 1000 samples, k-nearest, radius multiplier 1.1).

use crate::common::{CostEntry as Open, Progress, cost_order};
use crate::connection::{estimate_free_measure, fmt_star_k, fmt_star_radius};
use crate::objective::{Cost, Objective, default_objective};
use piano_cspace::problem::PlanningProblem;
use piano_cspace::{Real, Rng, StateSpace};
use piano_sampling::nn::{NearestNeighbors, default_nearest};
use piano_sampling::parallel::map_in_order;
use piano_sampling::planner::check_start_and_goal;
use piano_sampling::record::Recorder;
use piano_sampling::sampler::{Sampler, UniformValidSampler};
use piano_sampling::{
    Planner, PlannerGraph, PlannerOutcome, PlannerStats, PlannerStatus, ProgressPoint, Termination,
};
use std::cmp::Ordering;
use std::collections::{BinaryHeap, HashSet};
use std::sync::Arc;

/// Parameters of [`FmtStar`], with OMPL's names and defaults.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct FmtStarParams {
    /// Samples of the first search.
    pub num_samples: usize,
    /// Connect to the `k_n` nearest (true) or to all within `r_n`.
    pub nearest_k: bool,
    /// The factor `1 + η` over the theorem's smallest radius.
    pub radius_multiplier: Real,
    /// Order the open set by cost-to-come plus cost-to-go heuristic.
    pub heuristics: bool,
    /// Search again with twice the samples when the open set runs empty.
    pub extended: bool,
    /// Search again with twice the samples after every solution, until the termination
    /// condition fires (true: piano's default, so FMT* is anytime like the other
    /// planners; false: stop at the first solution, as OMPL's `FMT`).
    pub anytime: bool,
    /// Uniform states checked to estimate the free-space measure (radius rule only; the
    /// valid fraction of the drawn samples is used otherwise).
    pub free_space_samples: usize,
    /// Goal samples per search for goal regions (at least 1).
    pub goal_samples: usize,
}

impl Default for FmtStarParams {
    fn default() -> Self {
        Self {
            num_samples: 1000,
            nearest_k: true,
            radius_multiplier: 1.1,
            heuristics: false,
            extended: true,
            anytime: true,
            free_space_samples: 1000,
            goal_samples: 1,
        }
    }
}

const NONE: u32 = u32::MAX;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Mark {
    Unvisited,
    Open,
    Closed,
}

/// The FMT* planner.
pub struct FmtStar<S: StateSpace> {
    /// The parameters.
    pub params: FmtStarParams,
    objective: Arc<dyn Objective<S>>,
    sampler: Box<dyn Sampler<S>>,
    nn: Box<dyn NearestNeighbors<S>>,
    states: Vec<S::State>,
    goal: Vec<bool>,
    neighbours: Vec<Option<Vec<(u32, Real)>>>,
    cost: Vec<Cost>,
    parent: Vec<u32>,
    mark: Vec<Mark>,
    /// The best path found by any search so far.
    best_path: Option<(Vec<S::State>, Cost)>,
    progress: Progress,
    /// Where samples, tree edges (dropped at each new search) and best paths are recorded
    /// (off: `None`).
    recorder: Option<Recorder<S::State>>,
}

impl<S: StateSpace + 'static> FmtStar<S> {
    /// FMT* with these parameters, path length, uniform valid samples, default nearest
    /// neighbours.
    pub fn new(params: FmtStarParams) -> Self {
        Self::with_parts(
            params,
            default_objective::<S>(),
            Box::new(UniformValidSampler::default()),
            default_nearest::<S>(),
        )
    }

    /// FMT* with its own objective, valid-state sampler and nearest neighbours.
    pub fn with_parts(
        params: FmtStarParams,
        objective: Arc<dyn Objective<S>>,
        sampler: Box<dyn Sampler<S>>,
        nn: Box<dyn NearestNeighbors<S>>,
    ) -> Self {
        Self {
            params,
            objective,
            sampler,
            nn,
            states: Vec::new(),
            goal: Vec::new(),
            neighbours: Vec::new(),
            cost: Vec::new(),
            parent: Vec::new(),
            mark: Vec::new(),
            best_path: None,
            progress: Progress::default(),
            recorder: None,
        }
    }
}

impl<S: StateSpace> FmtStar<S> {
    /// The objective.
    pub fn objective(&self) -> &Arc<dyn Objective<S>> {
        &self.objective
    }

    /// Replaces the objective.
    pub fn set_objective(&mut self, objective: Arc<dyn Objective<S>>) {
        self.objective = objective;
    }

    fn stats(&self, iterations: u64) -> PlannerStats {
        let motions = self.parent.iter().filter(|&&p| p != NONE).count();
        PlannerStats {
            iterations,
            graph_states: self.states.len(),
            graph_motions: motions,
        }
    }

    fn add(&mut self, space: &S, s: S::State, goal: bool) {
        let id = self.states.len();
        self.nn.add(space, s.clone(), id);
        if let Some(r) = &self.recorder {
            r.add(0, id, None, s.clone());
        }
        self.states.push(s);
        self.goal.push(goal);
    }

    fn near(&mut self, space: &S, x: u32, k: usize, r: Option<Real>) {
        if self.neighbours[x as usize].is_some() {
            return;
        }
        self.neighbours[x as usize] = Some(self.query(space, x, k, r));
    }

    /// The neighbours of `x` (itself excluded): a pure query of the nearest-neighbour
    /// structure, so it may run on any thread.
    fn query(&self, space: &S, x: u32, k: usize, r: Option<Real>) -> Vec<(u32, Real)> {
        let mut out = Vec::new();
        let s = &self.states[x as usize];
        match r {
            Some(r) => self.nn.within_radius(space, s, r, &mut out),
            None => self.nn.k_nearest(space, s, k + 1, &mut out),
        }
        out.into_iter()
            .filter(|&(id, _)| id != x as usize)
            .map(|(id, d)| (id as u32, d))
            .collect()
    }

    /// The neighbour lists of every state in `xs` that has none yet, queried in parallel
    /// ([`map_in_order`]); the same lists as one [`Self::near`] call each.
    fn near_all(&mut self, space: &S, xs: &[u32], k: usize, r: Option<Real>) {
        let missing: Vec<u32> = xs
            .iter()
            .copied()
            .filter(|&x| self.neighbours[x as usize].is_none())
            .collect();
        let this = &*self;
        let lists = map_in_order(&missing, |&x| this.query(space, x, k, r));
        for (x, list) in missing.into_iter().zip(lists) {
            self.neighbours[x as usize] = Some(list);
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

/// What the main loop is doing.
enum Phase {
    /// Drawing samples until there are this many.
    Sampling(usize),
    /// Searching; `z` is the state to expand next.
    Searching { z: u32 },
}

impl<S: StateSpace + 'static> Planner<S> for FmtStar<S> {
    fn name(&self) -> &'static str {
        "fmt-star"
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
        let objective = self.objective.clone();
        let obj = &*objective;
        let si = &*problem.si;
        let space = si.space();
        let p = self.params.clone();
        let dim = space.dimension();
        let smaller_is_better = obj.is_better(obj.identity(), obj.infinite());
        let cost_is_distance = obj.motion_cost_is_distance();
        let free_measure = if p.nearest_k {
            space.measure()
        } else {
            estimate_free_measure(si, p.free_space_samples, rng)
        };

        self.add(
            space,
            problem.start.clone(),
            problem.goal.is_satisfied(space, &problem.start),
        );
        if self.goal[0] {
            self.best_path = Some((vec![problem.start.clone()], obj.identity()));
            self.cost.push(obj.identity());
            self.parent.push(NONE);
            self.mark.push(Mark::Closed);
            self.neighbours.push(None);
            self.progress.improve(obj, termination, obj.identity());
            return PlannerOutcome::exact(vec![problem.start.clone()], self.stats(0));
        }
        if let Some(g) = problem.goal.state() {
            self.add(space, g.clone(), true);
        }
        let mut target = p.num_samples.max(1) + self.states.len();
        let mut phase = Phase::Sampling(target);
        let mut heap: BinaryHeap<Open> = BinaryHeap::new();
        let mut failed: HashSet<(u32, u32)> = HashSet::new();
        let mut fresh: Vec<u32> = Vec::new();
        let mut k = 1usize;
        let mut radius: Option<Real> = None;
        let mut goal_samples_drawn = 0usize;
        let returns_valid = self.sampler.returns_valid_states();

        let key = |cost: Cost, h: Cost| {
            if p.heuristics {
                obj.combine(cost, h)
            } else {
                cost
            }
        };

        while !termination.should_stop() {
            match phase {
                Phase::Sampling(n) => {
                    if self.states.len() < n {
                        let goal_region = problem.goal.state().is_none();
                        let s = if goal_region && goal_samples_drawn < p.goal_samples.max(1) {
                            goal_samples_drawn += 1;
                            let g = problem.goal.sample(space, rng);
                            si.is_valid(&g).then_some(g)
                        } else {
                            self.sampler
                                .sample(si, rng)
                                .filter(|s| returns_valid || si.is_valid(s))
                        };
                        if let Some(s) = s {
                            let goal = problem.goal.is_satisfied(space, &s);
                            self.add(space, s, goal);
                        }
                        continue;
                    }
                    // A new search over every sample so far.
                    let n = self.states.len();
                    k = fmt_star_k(dim, n, p.radius_multiplier);
                    radius = (!p.nearest_k)
                        .then(|| fmt_star_radius(dim, free_measure, n, p.radius_multiplier));
                    if let Some(r) = &self.recorder {
                        // The last search's tree goes; the new one grows over all samples.
                        for (x, &y) in self.parent.iter().enumerate() {
                            if y != NONE {
                                r.unlink(0, y as usize, x);
                            }
                        }
                    }
                    self.neighbours = vec![None; n];
                    self.cost = vec![obj.infinite(); n];
                    self.parent = vec![NONE; n];
                    self.mark = vec![Mark::Unvisited; n];
                    self.cost[0] = obj.identity();
                    self.mark[0] = Mark::Open;
                    failed.clear();
                    heap.clear();
                    goal_samples_drawn = 0;
                    phase = Phase::Searching { z: 0 };
                }
                Phase::Searching { z } => {
                    if self.goal[z as usize] {
                        let c = self.cost[z as usize];
                        if self
                            .best_path
                            .as_ref()
                            .is_none_or(|(_, b)| obj.is_better(c, *b))
                        {
                            self.best_path = Some((self.path_to(z), c));
                            self.progress.improve(obj, termination, c);
                            if let (Some(r), Some((path, _))) = (&self.recorder, &self.best_path) {
                                r.best(path.clone(), c);
                            }
                        }
                        if !p.anytime || obj.is_satisfied(c) {
                            break;
                        }
                        target = 2 * self.states.len();
                        phase = Phase::Sampling(target);
                        continue;
                    }
                    self.near(space, z, k, radius);
                    let near_z = self.neighbours[z as usize].take().expect("computed");
                    fresh.clear();
                    // Every unvisited neighbour x of z is decided on its own: its best open
                    // parent y (open costs do not change while z is expanded) and the one
                    // motion check y -> x. The decisions run in parallel and are applied in
                    // neighbour order, as the sequential loop would apply them.
                    let candidates: Vec<u32> = near_z
                        .iter()
                        .map(|&(x, _)| x)
                        .filter(|&x| self.mark[x as usize] == Mark::Unvisited)
                        .collect();
                    self.near_all(space, &candidates, k, radius);
                    let this = &*self;
                    let failed_ref = &failed;
                    let decisions = map_in_order(&candidates, |&x| {
                        let mut best: Option<(u32, Cost)> = None;
                        for &(y, d) in this.neighbours[x as usize].as_ref().expect("computed") {
                            if this.mark[y as usize] != Mark::Open {
                                continue;
                            }
                            let c = obj.combine(
                                this.cost[y as usize],
                                if cost_is_distance {
                                    d
                                } else {
                                    obj.motion_cost(
                                        si,
                                        &this.states[y as usize],
                                        &this.states[x as usize],
                                    )
                                },
                            );
                            if best.is_none_or(|(_, b)| cost_order(obj, c, b) == Ordering::Less) {
                                best = Some((y, c));
                            }
                        }
                        let (y, c) = best?;
                        if failed_ref.contains(&(y, x)) {
                            return None;
                        }
                        let valid =
                            si.check_motion(&this.states[y as usize], &this.states[x as usize]);
                        Some((x, y, c, valid))
                    });
                    for (x, y, c, valid) in decisions.into_iter().flatten() {
                        if valid {
                            self.cost[x as usize] = c;
                            self.parent[x as usize] = y;
                            if let Some(r) = &self.recorder {
                                r.link(0, y as usize, x as usize);
                            }
                            fresh.push(x);
                        } else {
                            failed.insert((y, x));
                        }
                    }
                    self.neighbours[z as usize] = Some(near_z);
                    self.mark[z as usize] = Mark::Closed;
                    for &x in &fresh {
                        self.mark[x as usize] = Mark::Open;
                        let h = obj.cost_to_go(si, &self.states[x as usize], &problem.goal);
                        heap.push(Open {
                            cost: key(self.cost[x as usize], h),
                            node: x,
                            smaller_is_better,
                        });
                    }
                    match heap.pop() {
                        Some(o) => phase = Phase::Searching { z: o.node },
                        None if p.extended => {
                            target = 2 * self.states.len();
                            phase = Phase::Sampling(target);
                        }
                        None => break,
                    }
                }
            }
        }
        let stats = self.stats(termination.iterations_done());
        match &self.best_path {
            Some((path, _)) => PlannerOutcome::exact(path.clone(), stats),
            None => PlannerOutcome::failure(PlannerStatus::Timeout, stats),
        }
    }

    fn clear(&mut self) {
        self.nn.clear();
        self.states.clear();
        self.goal.clear();
        self.neighbours.clear();
        self.cost.clear();
        self.parent.clear();
        self.mark.clear();
        self.best_path = None;
        self.progress.clear();
        if let Some(r) = &self.recorder {
            r.clear_tree(0);
        }
    }

    fn graph(&self) -> PlannerGraph<S::State> {
        let mut g = PlannerGraph::default();
        for (i, s) in self.states.iter().enumerate() {
            g.states.push(s.clone());
            let in_tree = i == 0 || self.parent.get(i).is_some_and(|&p| p != NONE);
            g.labels.push(u32::from(!in_tree));
            if let Some(&p) = self.parent.get(i)
                && p != NONE
            {
                g.edges.push((p as usize, i));
            }
        }
        g
    }

    fn progress(&self) -> Vec<ProgressPoint> {
        self.progress.points.clone()
    }

    fn set_recorder(&mut self, recorder: Option<Recorder<S::State>>) -> bool {
        // Each solve starts from no samples (`clear`), so recording starts empty.
        self.clear();
        self.recorder = recorder;
        true
    }
}
