//! PRM and Lazy PRM: probabilistic roadmaps.
//!
//! # PRM
//! Sample valid states (milestones) and connect each new one to its nearest milestones
//! (the `k` nearest, or all within a radius) by motions the validator accepts; connected
//! components are tracked by union–find. A query adds its start and goal as milestones and
//! succeeds once both lie in one component; the path is the roadmap's shortest by A*.
//! The roadmap persists between queries (multi-query planning), grows only when needed,
//! and can be saved and loaded. As in OMPL, growth alternates with expansion: random
//! bounce walks from milestones in sparsely connected parts of the roadmap.
//!
//! # Lazy PRM
//! Milestones and edges are added *without* checking them. When the lazy roadmap holds a
//! start–goal path, its milestones and then its edges are checked; what fails is deleted
//! and the search is repeated. Checks are spent only on what a candidate path needs.
//!
//! # Parallelism
//! PRM grows its roadmap in rounds of iterations (two growth steps for every expansion
//! step). A round is a sixteenth of the iterations done before it, at least 1 and at most
//! 1 024 ([`PRM_MAX_ROUND`], [`Prm::with_max_round`]): the first 32 iterations are one at
//! a time, as the sequential PRM, and the rounds then grow geometrically. Each iteration
//! draws one seed from the planner's generator, in order, and its sample or bounce walk
//! comes from that seed's own generator, so a round's new states depend on the seed and
//! the roadmap only. Sampling and validity checks, the walks, the neighbour queries
//! (among the roadmap before the round and the round's earlier states) and every motion
//! check of the round run in parallel on rayon's current pool (run `solve` inside
//! `rayon::ThreadPool::install` to choose the threads); the states and edges are then
//! added in iteration order. Roadmap, path and check counts are the same on any number of
//! threads; the serial part left is the nearest-neighbour insertion and the union-find.
//! The round's results are applied in iteration order and the start–goal connection is
//! looked at after each iteration: the first iteration that joins them ends the query and
//! the rest of the round is dropped, so the answer (roadmap, path, iteration count) is
//! that of a run whose budget ended there. Only the dropped iterations' checks are spent
//! in vain: less than a sixteenth of the iterations the query needed (rounds of at least
//! 16 iterations, as before, cost a query solved in some 40 iterations a third more
//! checks than the sequential loop).
//!
//! Lazy PRM checks the unchecked
//! milestones of a candidate path in parallel (all of them are checked anyway, and the
//! verdicts are applied in path order); its edge checks stay sequential, because they
//! stop at the first invalid edge and checking the rest speculatively would change the
//! check counts (and so the answer's statistics) with the thread count.
//!
//! # Guarantees
//! Probabilistically complete. With the k-nearest or fixed-radius rules here, not
//! asymptotically optimal (PRM* in piano-optimal scales them with n).
//!
//! # References
//! L. E. Kavraki, P. Švestka, J.-C. Latombe, M. H. Overmars, "Probabilistic roadmaps for
//! path planning in high-dimensional configuration spaces", IEEE T-RA 12(4), 1996.
//! R. Bohlin and L. E. Kavraki, "Path planning using lazy PRM", ICRA 2000.

use crate::nn::NearestNeighbors;
use crate::pdf::WeightedSampler;
use crate::planner::{
    Planner, PlannerGraph, PlannerOutcome, PlannerStats, PlannerStatus, check_start_and_goal,
};
use crate::sampler::{Sampler, UniformSampler, UniformValidSampler, uniform01};
use crate::{SamplingError, Termination};
use piano_cspace::problem::PlanningProblem;
use piano_cspace::validity::{MotionCheck, SpaceInformation};
use piano_cspace::{Real, Rng, StateSpace};
use std::cmp::Reverse;
use std::collections::BinaryHeap;

/// Parameters of [`Prm`] and [`LazyPrm`], with OMPL's names and defaults.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct PrmParams {
    /// Connect each new milestone to this many nearest milestones (OMPL: 10).
    pub max_nearest_neighbors: usize,
    /// When set, connect to every milestone within this distance instead.
    pub connection_radius: Option<Real>,
    /// Step length of the expansion's random bounce walks; `None`: 0.2 × maximum extent.
    pub range: Option<Real>,
}

impl Default for PrmParams {
    fn default() -> Self {
        Self {
            max_nearest_neighbors: 10,
            connection_radius: None,
            range: None,
        }
    }
}

/// Union–find with path halving and union by size.
#[derive(Clone, Debug, Default)]
pub struct UnionFind {
    parent: Vec<u32>,
    size: Vec<u32>,
}

impl UnionFind {
    /// Adds a singleton set; returns its element.
    pub fn push(&mut self) -> usize {
        self.parent.push(self.parent.len() as u32);
        self.size.push(1);
        self.parent.len() - 1
    }

    /// The representative of `x`'s set.
    pub fn find(&mut self, mut x: usize) -> usize {
        while self.parent[x] as usize != x {
            let grand = self.parent[self.parent[x] as usize];
            self.parent[x] = grand;
            x = grand as usize;
        }
        x
    }

    /// Merges the sets of `a` and `b`; whether they were different.
    pub fn union(&mut self, a: usize, b: usize) -> bool {
        let (mut ra, mut rb) = (self.find(a), self.find(b));
        if ra == rb {
            return false;
        }
        if self.size[ra] < self.size[rb] {
            std::mem::swap(&mut ra, &mut rb);
        }
        self.parent[rb] = ra as u32;
        self.size[ra] += self.size[rb];
        true
    }

    /// Removes everything.
    pub fn clear(&mut self) {
        self.parent.clear();
        self.size.clear();
    }
}

/// A roadmap as written to and read from disk: states as coordinates, edges as index pairs.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RoadmapFile {
    /// The space's name, checked on loading.
    pub space: String,
    /// The milestones.
    pub states: Vec<Vec<Real>>,
    /// The edges (each once, `a < b`).
    pub edges: Vec<(usize, usize)>,
}

/// The roadmap data shared by PRM and Lazy PRM.
struct Roadmap<S: StateSpace> {
    states: Vec<S::State>,
    adjacency: Vec<Vec<(u32, Real)>>,
    nn: Box<dyn NearestNeighbors<S>>,
    edges: usize,
    /// Where milestones and edges are recorded, in the order they are applied (off:
    /// `None`).
    recorder: Option<crate::record::Recorder<S::State>>,
}

impl<S: StateSpace> Roadmap<S> {
    fn new(nn: Box<dyn NearestNeighbors<S>>) -> Self {
        Self {
            states: Vec::new(),
            adjacency: Vec::new(),
            nn,
            edges: 0,
            recorder: None,
        }
    }

    fn clear(&mut self) {
        self.states.clear();
        self.adjacency.clear();
        self.nn.clear();
        self.edges = 0;
        if let Some(r) = &self.recorder {
            r.clear_tree(0);
        }
    }

    fn add_state(&mut self, space: &S, s: S::State) -> usize {
        let id = self.states.len();
        self.nn.add(space, s.clone(), id);
        if let Some(r) = &self.recorder {
            r.add(0, id, None, s.clone());
        }
        self.states.push(s);
        self.adjacency.push(Vec::new());
        id
    }

    fn add_edge(&mut self, a: usize, b: usize, cost: Real) {
        self.adjacency[a].push((b as u32, cost));
        self.adjacency[b].push((a as u32, cost));
        self.edges += 1;
        if let Some(r) = &self.recorder {
            r.link(0, a, b);
        }
    }

    fn remove_edge(&mut self, a: usize, b: usize) {
        let before = self.adjacency[a].len();
        self.adjacency[a].retain(|&(x, _)| x as usize != b);
        self.adjacency[b].retain(|&(x, _)| x as usize != a);
        if self.adjacency[a].len() < before {
            self.edges -= 1;
            if let Some(r) = &self.recorder {
                r.unlink(0, a, b);
            }
        }
    }

    /// Records from now on into `recorder`; a roadmap kept from earlier queries (or
    /// loaded) is recorded first, its milestones and then its edges.
    fn set_recorder(&mut self, recorder: Option<crate::record::Recorder<S::State>>) {
        if let Some(r) = &recorder {
            for (i, s) in self.states.iter().enumerate() {
                r.add(0, i, None, s.clone());
            }
            for (a, list) in self.adjacency.iter().enumerate() {
                for &(b, _) in list.iter().filter(|&&(b, _)| b as usize > a) {
                    r.link(0, a, b as usize);
                }
            }
        }
        self.recorder = recorder;
    }

    /// Records `path` as the answer (its length as the cost), when recording.
    fn record_best(&self, space: &S, path: &[S::State]) {
        if let Some(r) = &self.recorder {
            let cost = path.windows(2).map(|w| space.distance(&w[0], &w[1])).sum();
            r.best(path.to_vec(), cost);
        }
    }

    fn neighbours(
        &self,
        space: &S,
        s: &S::State,
        params: &PrmParams,
        out: &mut Vec<(usize, Real)>,
    ) {
        match params.connection_radius {
            Some(r) => self.nn.within_radius(space, s, r, out),
            None => self
                .nn
                .k_nearest(space, s, params.max_nearest_neighbors, out),
        }
    }

    /// A* from `from` to `to` over edges `usable`, heuristic the metric distance to `to`.
    fn shortest_path(
        &self,
        space: &S,
        from: usize,
        to: usize,
        usable_vertex: &dyn Fn(usize) -> bool,
    ) -> Option<Vec<usize>> {
        let n = self.states.len();
        let mut g = vec![Real::INFINITY; n];
        let mut parent = vec![u32::MAX; n];
        let mut closed = vec![false; n];
        let h = |i: usize| space.distance(&self.states[i], &self.states[to]);
        let key = |x: Real| Reverse(x.to_bits());
        let mut open = BinaryHeap::new();
        g[from] = 0.0;
        open.push((key(h(from)), Reverse(from)));
        while let Some((_, Reverse(u))) = open.pop() {
            if closed[u] {
                continue;
            }
            if u == to {
                let mut path = vec![to];
                let mut x = to;
                while x != from {
                    x = parent[x] as usize;
                    path.push(x);
                }
                path.reverse();
                return Some(path);
            }
            closed[u] = true;
            for &(v, c) in &self.adjacency[u] {
                let v = v as usize;
                if closed[v] || !usable_vertex(v) {
                    continue;
                }
                let ng = g[u] + c;
                if ng < g[v] {
                    g[v] = ng;
                    parent[v] = u as u32;
                    // Costs are non-negative, so their bit patterns order like the values.
                    open.push((key(ng + h(v)), Reverse(v)));
                }
            }
        }
        None
    }

    fn graph(&self, labels: impl FnMut(usize) -> u32) -> PlannerGraph<S::State> {
        let mut g = PlannerGraph {
            states: self.states.clone(),
            labels: (0..self.states.len()).map(labels).collect(),
            ..PlannerGraph::default()
        };
        for (a, adj) in self.adjacency.iter().enumerate() {
            for &(b, _) in adj {
                if a < b as usize {
                    g.edges.push((a, b as usize));
                }
            }
        }
        g
    }

    fn to_file(&self, space: &S) -> RoadmapFile {
        let g = self.graph(|_| 0);
        RoadmapFile {
            space: space.name(),
            states: self.states.iter().map(|s| space.coordinates(s)).collect(),
            edges: g.edges,
        }
    }
}

/// Checks the motion from each neighbour `near[i]` (an index into `states`) to `to`, and
/// returns the verdicts in `near`'s order.
///
/// The checks are independent, so they run in parallel on rayon's current pool when it
/// has more than one thread; the verdicts, the roadmap built from them and the check
/// counts are the same on any number of threads.
pub(crate) fn check_motions_from<S: StateSpace>(
    si: &SpaceInformation<S>,
    states: &[S::State],
    near: &[(usize, Real)],
    to: &S::State,
) -> Vec<bool> {
    use rayon::prelude::*;
    if rayon::current_num_threads() > 1 && near.len() > 1 {
        near.par_iter()
            .with_max_len(1)
            .map(|&(n, _)| si.check_motion(&states[n], to))
            .collect()
    } else {
        near.iter()
            .map(|&(n, _)| si.check_motion(&states[n], to))
            .collect()
    }
}

/// A bounce walk's result: the milestone it starts from and the states it reaches, each
/// with its distance from the one before.
struct Walk<T> {
    from: usize,
    chain: Vec<(T, Real)>,
}

/// What one iteration of a PRM round adds, by the ids its states take.
enum RoundItem {
    /// A sampled milestone.
    Milestone(usize),
    /// A walk from milestone `from` whose states take ids `first..first + steps.len()`.
    Walk {
        from: usize,
        first: usize,
        steps: Vec<Real>,
    },
}

impl RoundItem {
    /// The id of its last state: the one that connects to its neighbours.
    fn last(&self) -> usize {
        match self {
            RoundItem::Milestone(id) => *id,
            RoundItem::Walk { first, steps, .. } => first + steps.len() - 1,
        }
    }
}

/// The multi-query PRM planner.
pub struct Prm<S: StateSpace> {
    /// The parameters.
    pub params: PrmParams,
    sampler: Box<dyn Sampler<S>>,
    roadmap: Roadmap<S>,
    components: UnionFind,
    expansion: WeightedSampler,
    iterations: u64,
    max_round: usize,
}

/// The longest round of [`Prm`] by default, in iterations.
pub const PRM_MAX_ROUND: usize = 1024;

/// A round is this fraction (one in `ROUND_DIVISOR`) of the iterations done before it.
const ROUND_DIVISOR: u64 = 16;

/// The length of the round that follows `done` iterations: a sixteenth of them, at least
/// 1 and at most `max`. Rounds therefore grow geometrically (by a sixteenth each) from
/// single iterations, so a query that is solved during a round overshoots its first
/// solution by less than a sixteenth of the iterations it needed (about a thirty-second
/// on average), while a long run still gets rounds of up to `max` independent iterations
/// for the threads.
fn round_length(done: u64, max: usize) -> usize {
    usize::try_from(done / ROUND_DIVISOR)
        .unwrap_or(usize::MAX)
        .clamp(1, max.max(1))
}

impl<S: StateSpace + 'static> Prm<S> {
    /// A planner with these parameters, uniform valid sampling and the default nearest neighbours.
    pub fn new(params: PrmParams) -> Self {
        Self::with_parts(
            params,
            Box::new(UniformValidSampler::default()),
            crate::nn::default_nearest::<S>(),
        )
    }

    /// A planner with its own milestone sampler and nearest-neighbour structure.
    pub fn with_parts(
        params: PrmParams,
        sampler: Box<dyn Sampler<S>>,
        nn: Box<dyn NearestNeighbors<S>>,
    ) -> Self {
        Self {
            params,
            sampler,
            roadmap: Roadmap::new(nn),
            components: UnionFind::default(),
            expansion: WeightedSampler::new(),
            iterations: 0,
            max_round: PRM_MAX_ROUND,
        }
    }

    /// The same planner with rounds of at most `iterations` (at least 1; default
    /// [`PRM_MAX_ROUND`]). With 1 every iteration is applied before the next is drawn and
    /// the start–goal connection is looked at after each: the sequential PRM, which costs
    /// one fork–join per iteration and which the rounds are measured against.
    pub fn with_max_round(mut self, iterations: usize) -> Self {
        self.max_round = iterations.max(1);
        self
    }

    /// The number of milestones.
    pub fn milestone_count(&self) -> usize {
        self.roadmap.states.len()
    }

    /// The number of edges.
    pub fn edge_count(&self) -> usize {
        self.roadmap.edges
    }

    /// The roadmap, for saving.
    pub fn roadmap(&self, space: &S) -> RoadmapFile {
        self.roadmap.to_file(space)
    }

    /// Replaces the roadmap by a saved one (its edges are trusted to be valid for the
    /// space information they were built with).
    pub fn load_roadmap(&mut self, space: &S, file: &RoadmapFile) -> Result<(), SamplingError> {
        if file.space != space.name() {
            return Err(SamplingError::WrongSpace {
                expected: space.name(),
                found: file.space.clone(),
            });
        }
        let states = file
            .states
            .iter()
            .enumerate()
            .map(|(index, c)| {
                space
                    .state_from_coordinates(c)
                    .map_err(|source| SamplingError::BadState { index, source })
            })
            .collect::<Result<Vec<_>, _>>()?;
        for (index, &(a, b)) in file.edges.iter().enumerate() {
            for state in [a, b] {
                if state >= states.len() {
                    return Err(SamplingError::BadEdge {
                        index,
                        state,
                        count: states.len(),
                    });
                }
            }
        }
        self.clear();
        for s in states {
            self.add_vertex(space, s);
        }
        for &(a, b) in &file.edges {
            let cost = space.distance(&self.roadmap.states[a], &self.roadmap.states[b]);
            self.connect(a, b, cost);
        }
        Ok(())
    }

    fn add_vertex(&mut self, space: &S, s: S::State) -> usize {
        let id = self.roadmap.add_state(space, s);
        self.components.push();
        self.expansion.push(1.0);
        id
    }

    fn connect(&mut self, a: usize, b: usize, cost: Real) {
        self.roadmap.add_edge(a, b, cost);
        self.components.union(a, b);
        for v in [a, b] {
            self.expansion
                .set(v, 1.0 / (1.0 + self.roadmap.adjacency[v].len() as Real));
        }
    }

    /// Adds a valid milestone and connects it to its neighbours.
    fn add_milestone(
        &mut self,
        si: &SpaceInformation<S>,
        s: S::State,
        near: &mut Vec<(usize, Real)>,
    ) -> usize {
        let space = si.space();
        self.roadmap.neighbours(space, &s, &self.params, near);
        let valid = check_motions_from(si, &self.roadmap.states, near, &s);
        let id = self.add_vertex(space, s);
        for (&(n, d), ok) in near.iter().zip(valid) {
            if ok {
                self.connect(n, id, d);
            }
        }
        id
    }

    /// One bounce walk of up to five steps from a sparsely connected milestone (chosen by
    /// the expansion weights), drawn from `seed`'s own generator: the states it reaches,
    /// each with its distance from the one before (the first from the milestone). It reads
    /// the roadmap only, so the walks of a round run in parallel.
    fn walk(&self, si: &SpaceInformation<S>, range: Real, seed: u64) -> Walk<S::State> {
        let space = si.space();
        let mut rng = piano_cspace::seeded_rng(seed);
        let from = self.expansion.select(uniform01(&mut rng));
        let mut chain: Vec<(S::State, Real)> = Vec::new();
        for _ in 0..5 {
            let current = chain.last().map_or(&self.roadmap.states[from], |(s, _)| s);
            let target = space.sample_uniform_near(current, range, &mut rng);
            let reached = match si.check_motion_until(current, &target) {
                MotionCheck::Valid => target,
                MotionCheck::Invalid {
                    last_valid,
                    last_valid_fraction,
                    ..
                } if last_valid_fraction > 0.0 => last_valid,
                MotionCheck::Invalid { .. } => continue,
            };
            let d = space.distance(current, &reached);
            chain.push((reached, d));
        }
        Walk { from, chain }
    }

    /// One round of growth: the iterations `grow` (`true`: sample a milestone; `false`:
    /// an expansion walk). Each iteration draws one seed from `rng`, in order; then
    ///
    /// 1. the milestones (sampled and validated) and the walks run in parallel, each from
    ///    its own seed's generator;
    /// 2. the new states take the next ids in iteration order, and each new milestone
    ///    (and each walk's last state) queries its neighbours in parallel among the
    ///    roadmap before the round and the round's states before it — the neighbours a
    ///    one-at-a-time loop would find;
    /// 3. every motion to a neighbour is checked in parallel (for a walk's end, those to
    ///    milestones outside the walk's component at the round's start);
    /// 4. the states and edges are added in iteration order (a walk's end connects only
    ///    to what is still another component then, as in OMPL's expansion).
    ///
    /// Nothing depends on the order the threads finish in, so the roadmap is the same on
    /// any number of threads.
    fn grow_round(
        &mut self,
        si: &SpaceInformation<S>,
        range: Real,
        grow: &[bool],
        query: (usize, usize),
        rng: &mut dyn Rng,
    ) {
        use crate::parallel::map_in_order;
        let space = si.space();
        let seeds: Vec<u64> = grow.iter().map(|_| rng.next_u64()).collect();
        let sample_seeds: Vec<u64> = seeds
            .iter()
            .zip(grow)
            .filter(|(_, g)| **g)
            .map(|(s, _)| *s)
            .collect();
        let walk_seeds: Vec<u64> = seeds
            .iter()
            .zip(grow)
            .filter(|(_, g)| !**g)
            .map(|(s, _)| *s)
            .collect();
        let samples = crate::parallel::draw_valid(&mut *self.sampler, si, &sample_seeds);
        let mut samples = samples.into_iter();
        let mut walks = if self.roadmap.states.is_empty() {
            Vec::new()
        } else {
            map_in_order(&walk_seeds, |&seed| self.walk(si, range, seed))
        }
        .into_iter();
        // The round's new states in iteration order, and what each iteration adds.
        let base = self.roadmap.states.len();
        let mut fresh: Vec<S::State> = Vec::new();
        let mut items: Vec<RoundItem> = Vec::new();
        // The round's iteration (index into `grow`) that made each item.
        let mut item_iteration: Vec<usize> = Vec::new();
        for (iteration, &g) in grow.iter().enumerate() {
            if g {
                if let Some(s) = samples.next().flatten() {
                    items.push(RoundItem::Milestone(base + fresh.len()));
                    item_iteration.push(iteration);
                    fresh.push(s);
                }
            } else if let Some(w) = walks.next().filter(|w| !w.chain.is_empty()) {
                item_iteration.push(iteration);
                items.push(RoundItem::Walk {
                    from: w.from,
                    first: base + fresh.len(),
                    steps: w.chain.iter().map(|&(_, d)| d).collect(),
                });
                fresh.extend(w.chain.into_iter().map(|(s, _)| s));
            }
        }
        let state = |i: usize| {
            if i < base {
                &self.roadmap.states[i]
            } else {
                &fresh[i - base]
            }
        };
        // Neighbour queries, one per milestone and per walk end.
        let queries: Vec<usize> = items.iter().map(RoundItem::last).collect();
        let params = &self.params;
        let roadmap = &self.roadmap;
        let lists = map_in_order(&queries, |&q| {
            let mut out = Vec::new();
            roadmap.neighbours(space, &fresh[q - base], params, &mut out);
            let mut earlier: Vec<(usize, Real)> = (base..q)
                .map(|j| (j, space.distance(&fresh[j - base], &fresh[q - base])))
                .collect();
            let by = crate::nn::by_distance_then_id;
            match params.connection_radius {
                Some(r) => earlier.retain(|&(_, d)| d <= r),
                None => {
                    // Only the round's k nearest can be among the k nearest of all: select
                    // them (the order is total, so they are the same k) rather than sort
                    // the whole round's list for every query of a long round.
                    let k = params.max_nearest_neighbors;
                    if earlier.len() > k {
                        if k > 0 {
                            earlier.select_nth_unstable_by(k - 1, by);
                        }
                        earlier.truncate(k);
                    }
                }
            }
            out.extend(earlier);
            out.sort_by(by);
            if params.connection_radius.is_none() {
                out.truncate(params.max_nearest_neighbors);
            }
            out
        });
        // The motions worth checking, all of the round's at once.
        let mut motions: Vec<(usize, usize, Real)> = Vec::new();
        let mut spans = Vec::with_capacity(items.len());
        for (item, list) in items.iter().zip(&lists) {
            let begin = motions.len();
            match *item {
                RoundItem::Milestone(q) => motions.extend(list.iter().map(|&(n, d)| (n, q, d))),
                RoundItem::Walk { from, first, .. } => {
                    let q = item.last();
                    let own = self.components.find(from);
                    for &(n, d) in list {
                        let outside = if n < base {
                            self.components.find(n) != own
                        } else {
                            n < first
                        };
                        if outside {
                            motions.push((n, q, d));
                        }
                    }
                }
            }
            spans.push(begin..motions.len());
        }
        let valid = map_in_order(&motions, |&(n, q, _)| si.check_motion(state(n), state(q)));
        // Apply in iteration order.
        let mut fresh = fresh.into_iter();
        for ((item, span), &iteration) in items.iter().zip(spans).zip(&item_iteration) {
            match item {
                RoundItem::Milestone(_) => {
                    let id = self.add_vertex(space, fresh.next().expect("one state per milestone"));
                    for (&(n, _, d), &ok) in motions[span.clone()].iter().zip(&valid[span]) {
                        if ok {
                            self.connect(n, id, d);
                        }
                    }
                }
                RoundItem::Walk { from, steps, .. } => {
                    let mut current = *from;
                    for &d in steps {
                        let id = self.add_vertex(space, fresh.next().expect("one state per step"));
                        self.connect(current, id, d);
                        current = id;
                    }
                    for (&(n, _, d), &ok) in motions[span.clone()].iter().zip(&valid[span]) {
                        if ok && self.components.find(n) != self.components.find(current) {
                            self.connect(n, current, d);
                        }
                    }
                }
            }
            // The query is answered by the first iteration that joins start and goal: the
            // rest of the round is dropped, so the roadmap, the path and the iteration
            // count are those of a run whose budget ended at that iteration (a seed's run
            // is the same up to any budget), and a round never overshoots the answer.
            if self.components.find(query.0) == self.components.find(query.1) {
                let dropped = grow.len() - (iteration + 1);
                self.iterations -= dropped as u64;
                break;
            }
        }
    }

    fn stats(&self) -> PlannerStats {
        PlannerStats {
            iterations: self.iterations,
            graph_states: self.roadmap.states.len(),
            graph_motions: self.roadmap.edges,
        }
    }
}

impl<S: StateSpace + 'static> Planner<S> for Prm<S> {
    fn name(&self) -> &'static str {
        "prm"
    }

    fn solve(
        &mut self,
        problem: &PlanningProblem<S>,
        termination: &mut Termination,
        rng: &mut dyn Rng,
    ) -> PlannerOutcome<S::State> {
        let si = &*problem.si;
        let space = si.space();
        self.iterations = 0;
        if let Some(status) = check_start_and_goal(problem) {
            return PlannerOutcome::failure(status, self.stats());
        }
        if problem.goal.is_satisfied(space, &problem.start) {
            return PlannerOutcome::exact(vec![problem.start.clone()], self.stats());
        }
        let goal_state = problem.goal.sample(space, rng);
        if !si.is_valid(&goal_state) {
            return PlannerOutcome::failure(PlannerStatus::InvalidGoal, self.stats());
        }
        let range = crate::rrt::resolve_range(space, self.params.range);
        let mut near = Vec::new();
        let start = self.add_milestone(si, problem.start.clone(), &mut near);
        let goal = self.add_milestone(si, goal_state, &mut near);
        loop {
            if self.components.find(start) == self.components.find(goal) {
                let ids = self
                    .roadmap
                    .shortest_path(space, start, goal, &|_| true)
                    .expect("start and goal share a component");
                let path: Vec<S::State> = ids
                    .into_iter()
                    .map(|i| self.roadmap.states[i].clone())
                    .collect();
                self.roadmap.record_best(space, &path);
                return PlannerOutcome::exact(path, self.stats());
            }
            // A round of iterations, two growth steps for every expansion step (OMPL's
            // time split); its length grows with the iterations done (`round_length`), so
            // that a round has work for many threads once the query is long, but a short
            // query is looked at almost after every iteration.
            let round = round_length(self.iterations, self.max_round);
            let mut grow = Vec::with_capacity(round);
            while grow.len() < round && !termination.should_stop() {
                self.iterations += 1;
                grow.push(!self.iterations.is_multiple_of(3));
            }
            if grow.is_empty() {
                break;
            }
            self.grow_round(si, range, &grow, (start, goal), rng);
        }
        PlannerOutcome::failure(PlannerStatus::Timeout, self.stats())
    }

    fn clear(&mut self) {
        self.roadmap.clear();
        self.components.clear();
        self.expansion.clear();
        self.iterations = 0;
    }

    fn graph(&self) -> PlannerGraph<S::State> {
        let mut uf = self.components.clone();
        self.roadmap.graph(|i| (uf.find(i) % 4) as u32)
    }

    fn set_recorder(&mut self, recorder: Option<crate::record::Recorder<S::State>>) -> bool {
        self.roadmap.set_recorder(recorder);
        true
    }
}

/// What Lazy PRM knows about a milestone.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Known {
    Unchecked,
    Valid,
    Invalid,
}

/// The Lazy PRM planner.
pub struct LazyPrm<S: StateSpace> {
    /// The parameters.
    pub params: PrmParams,
    sampler: Box<dyn Sampler<S>>,
    roadmap: Roadmap<S>,
    known: Vec<Known>,
    checked_edges: std::collections::HashSet<(u32, u32)>,
    iterations: u64,
}

impl<S: StateSpace + 'static> LazyPrm<S> {
    /// A planner with these parameters, uniform (unchecked) sampling and the default
    /// nearest neighbours.
    pub fn new(params: PrmParams) -> Self {
        Self::with_parts(
            params,
            Box::new(UniformSampler),
            crate::nn::default_nearest::<S>(),
        )
    }

    /// A planner with its own sampler and nearest-neighbour structure.
    pub fn with_parts(
        params: PrmParams,
        sampler: Box<dyn Sampler<S>>,
        nn: Box<dyn NearestNeighbors<S>>,
    ) -> Self {
        Self {
            params,
            sampler,
            roadmap: Roadmap::new(nn),
            known: Vec::new(),
            checked_edges: Default::default(),
            iterations: 0,
        }
    }

    fn add_lazy(
        &mut self,
        space: &S,
        s: S::State,
        known: Known,
        near: &mut Vec<(usize, Real)>,
    ) -> usize {
        self.roadmap.neighbours(space, &s, &self.params, near);
        let id = self.roadmap.add_state(space, s);
        self.known.push(known);
        for &(n, d) in near.iter() {
            if self.known[n] != Known::Invalid {
                self.roadmap.add_edge(n, id, d);
            }
        }
        id
    }

    fn stats(&self) -> PlannerStats {
        PlannerStats {
            iterations: self.iterations,
            graph_states: self.roadmap.states.len(),
            graph_motions: self.roadmap.edges,
        }
    }

    /// Searches the lazy roadmap and checks the best path; `Some(path)` once a checked
    /// path exists, `None` when the lazy roadmap holds no path (yet).
    fn try_path(
        &mut self,
        si: &SpaceInformation<S>,
        start: usize,
        goal: usize,
    ) -> Option<Vec<usize>> {
        let space = si.space();
        loop {
            let known = &self.known;
            let ids = self
                .roadmap
                .shortest_path(space, start, goal, &|v| known[v] != Known::Invalid)?;
            // Milestones first: a bad one removes all its edges at once.
            // They are independent: checked in parallel, applied in path order.
            let mut bad_vertex = false;
            let unchecked: Vec<usize> = ids
                .iter()
                .copied()
                .filter(|&v| self.known[v] == Known::Unchecked)
                .collect();
            let states = &self.roadmap.states;
            let verdicts = crate::parallel::map_in_order(&unchecked, |&v| si.is_valid(&states[v]));
            for (v, ok) in unchecked.into_iter().zip(verdicts) {
                self.known[v] = if ok { Known::Valid } else { Known::Invalid };
                if !ok {
                    bad_vertex = true;
                    let nbrs: Vec<u32> =
                        self.roadmap.adjacency[v].iter().map(|&(n, _)| n).collect();
                    for n in nbrs {
                        self.roadmap.remove_edge(v, n as usize);
                    }
                }
            }
            if bad_vertex {
                continue;
            }
            let mut bad_edge = false;
            for w in ids.windows(2) {
                let key = (w[0].min(w[1]) as u32, w[0].max(w[1]) as u32);
                if self.checked_edges.contains(&key) {
                    continue;
                }
                if si.check_motion(&self.roadmap.states[w[0]], &self.roadmap.states[w[1]]) {
                    self.checked_edges.insert(key);
                } else {
                    self.roadmap.remove_edge(w[0], w[1]);
                    bad_edge = true;
                    break;
                }
            }
            if !bad_edge {
                return Some(ids);
            }
        }
    }
}

impl<S: StateSpace + 'static> Planner<S> for LazyPrm<S> {
    fn name(&self) -> &'static str {
        "lazy-prm"
    }

    fn solve(
        &mut self,
        problem: &PlanningProblem<S>,
        termination: &mut Termination,
        rng: &mut dyn Rng,
    ) -> PlannerOutcome<S::State> {
        let si = &*problem.si;
        let space = si.space();
        self.iterations = 0;
        if let Some(status) = check_start_and_goal(problem) {
            return PlannerOutcome::failure(status, self.stats());
        }
        if problem.goal.is_satisfied(space, &problem.start) {
            return PlannerOutcome::exact(vec![problem.start.clone()], self.stats());
        }
        let goal_state = problem.goal.sample(space, rng);
        if !si.is_valid(&goal_state) {
            return PlannerOutcome::failure(PlannerStatus::InvalidGoal, self.stats());
        }
        let mut near = Vec::new();
        let start = self.add_lazy(space, problem.start.clone(), Known::Valid, &mut near);
        let goal = self.add_lazy(space, goal_state, Known::Valid, &mut near);
        let mut next_attempt = self.roadmap.states.len();
        loop {
            if self.roadmap.states.len() >= next_attempt {
                if let Some(ids) = self.try_path(si, start, goal) {
                    let path: Vec<S::State> = ids
                        .into_iter()
                        .map(|i| self.roadmap.states[i].clone())
                        .collect();
                    self.roadmap.record_best(space, &path);
                    return PlannerOutcome::exact(path, self.stats());
                }
                let n = self.roadmap.states.len();
                next_attempt = n + (n / 10).max(10);
            }
            if termination.should_stop() {
                break;
            }
            self.iterations += 1;
            if let Some(s) = self.sampler.sample(si, rng) {
                let known = if self.sampler.returns_valid_states() {
                    Known::Valid
                } else {
                    Known::Unchecked
                };
                self.add_lazy(space, s, known, &mut near);
            }
        }
        PlannerOutcome::failure(PlannerStatus::Timeout, self.stats())
    }

    fn clear(&mut self) {
        self.roadmap.clear();
        self.known.clear();
        self.checked_edges.clear();
        self.iterations = 0;
    }

    fn graph(&self) -> PlannerGraph<S::State> {
        self.roadmap.graph(|i| match self.known[i] {
            Known::Valid => 0,
            Known::Unchecked => 1,
            Known::Invalid => 2,
        })
    }

    fn set_recorder(&mut self, recorder: Option<crate::record::Recorder<S::State>>) -> bool {
        self.roadmap.set_recorder(recorder);
        true
    }
}
