//! EST and bidirectional EST: expansive-space trees.
//!
//! # Algorithm
//! Instead of steering towards uniform samples, EST picks a tree vertex to expand with
//! probability proportional to a weight that is small where the tree is already dense,
//! draws a state within `range` of it, and adds the motion if it is valid. Two weightings
//! are offered, as on the course slides:
//! * [`EstWeight::Neighbours`] (OMPL's EST): w(q) = 1 / (1 + number of tree states within
//!   `range / 3` of q); a new sample is also rejected with probability `1 − 1/n` when it
//!   has n neighbours, which pushes expansion outwards;
//! * [`EstWeight::Degree`]: w(q) = 1 / (1 + deg(q)), deg the number of tree edges at q.
//!
//! The bidirectional variant grows a tree from each end, alternating, and after every
//! expansion tries to connect the new state to the other tree's states within `range`.
//!
//! # Parallelism
//! Sequential: the vertex to expand is drawn from weights that the previous expansion
//! changed, so each step depends on the last. Run seeded copies as a
//! [`portfolio`](crate::portfolio) to use more threads with the same answer on any number
//! of them.
//!
//! # Guarantees
//! Probabilistically complete (Hsu, Latombe, Motwani); expansive spaces get an
//! exponential convergence bound. Not optimal.
//!
//! # References
//! D. Hsu, J.-C. Latombe, R. Motwani, "Path planning in expansive configuration spaces",
//! ICRA 1997; IJCGA 9(4–5), 1999.

use crate::Termination;
use crate::nn::NearestNeighbors;
use crate::pdf::WeightedSampler;
use crate::planner::{
    Planner, PlannerGraph, PlannerOutcome, PlannerStats, PlannerStatus, check_start_and_goal,
};
use crate::rrt::resolve_range;
use crate::sampler::{Sampler, UniformSampler, uniform01};
use crate::tree::Tree;
use piano_cspace::problem::PlanningProblem;
use piano_cspace::validity::SpaceInformation;
use piano_cspace::{Real, Rng, StateSpace};

/// How EST weights the tree's vertices.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum EstWeight {
    /// w = 1 / (1 + number of neighbours within range/3), with density rejection (OMPL).
    Neighbours,
    /// w = 1 / (1 + degree).
    Degree,
}

/// Parameters of [`Est`] and [`BiEst`], with OMPL's names and defaults.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct EstParams {
    /// The largest distance of a new state from the vertex it expands; `None`: 0.2 ×
    /// the maximum extent.
    pub range: Option<Real>,
    /// The probability of trying the goal instead of a nearby sample (EST only).
    pub goal_bias: Real,
    /// The vertex weighting.
    pub weight: EstWeight,
}

impl Default for EstParams {
    fn default() -> Self {
        Self {
            range: None,
            goal_bias: 0.05,
            weight: EstWeight::Neighbours,
        }
    }
}

/// A tree with a weighted distribution over its vertices.
struct WeightedTree<S: StateSpace> {
    tree: Tree<S>,
    pdf: WeightedSampler,
    degree: Vec<u32>,
    neighbours: Vec<u32>,
}

impl<S: StateSpace> WeightedTree<S> {
    fn new(nn: Box<dyn NearestNeighbors<S>>) -> Self {
        Self {
            tree: Tree::new(nn),
            pdf: WeightedSampler::new(),
            degree: Vec::new(),
            neighbours: Vec::new(),
        }
    }

    fn clear(&mut self) {
        self.tree.clear();
        self.pdf.clear();
        self.degree.clear();
        self.neighbours.clear();
    }

    fn weight(&self, mode: EstWeight, i: usize) -> Real {
        match mode {
            EstWeight::Neighbours => 1.0 / (1.0 + self.neighbours[i] as Real),
            EstWeight::Degree => 1.0 / (1.0 + self.degree[i] as Real),
        }
    }

    /// Adds a state whose neighbourhood (within range/3) is `near`, under `parent`.
    fn add(
        &mut self,
        space: &S,
        mode: EstWeight,
        state: S::State,
        parent: Option<usize>,
        near: &[(usize, Real)],
    ) -> usize {
        let id = self.tree.add(space, state, parent);
        self.degree.push(parent.is_some() as u32);
        self.neighbours.push(near.len() as u32);
        self.pdf.push(0.0);
        self.pdf.set(id, self.weight(mode, id));
        for &(n, _) in near {
            self.neighbours[n] += 1;
            self.pdf.set(n, self.weight(mode, n));
        }
        if let Some(p) = parent {
            self.degree[p] += 1;
            self.pdf.set(p, self.weight(mode, p));
        }
        id
    }
}

/// One EST expansion of `t`: pick a vertex, sample near it, maybe reject, check, add.
/// Returns the new vertex.
#[allow(clippy::too_many_arguments)]
fn expand<S: StateSpace>(
    si: &SpaceInformation<S>,
    t: &mut WeightedTree<S>,
    sampler: &mut dyn Sampler<S>,
    params: &EstParams,
    range: Real,
    goal_target: Option<S::State>,
    rng: &mut dyn Rng,
    near: &mut Vec<(usize, Real)>,
) -> Option<usize> {
    let space = si.space();
    let existing = t.pdf.select(uniform01(rng));
    let radius = range / 3.0;
    let candidate = match goal_target {
        Some(g) => {
            t.tree.nn.within_radius(space, &g, radius, near);
            g
        }
        None => {
            let s = sampler.sample_near(si, &t.tree.states[existing], range, rng)?;
            t.tree.nn.within_radius(space, &s, radius, near);
            if params.weight == EstWeight::Neighbours && !near.is_empty() {
                let reject = 1.0 - 1.0 / near.len() as Real;
                if uniform01(rng) < reject {
                    return None;
                }
            }
            s
        }
    };
    if !si.check_motion(&t.tree.states[existing], &candidate) {
        return None;
    }
    Some(t.add(space, params.weight, candidate, Some(existing), near))
}

/// The EST planner.
pub struct Est<S: StateSpace> {
    /// The parameters.
    pub params: EstParams,
    sampler: Box<dyn Sampler<S>>,
    tree: WeightedTree<S>,
}

impl<S: StateSpace + 'static> Est<S> {
    /// A planner with these parameters, uniform sampling near vertices and the default
    /// nearest neighbours.
    pub fn new(params: EstParams) -> Self {
        Self::with_parts(
            params,
            Box::new(UniformSampler),
            crate::nn::default_nearest::<S>(),
        )
    }

    /// A planner with its own sampler (its `sample_near` is used) and nearest-neighbour
    /// structure.
    pub fn with_parts(
        params: EstParams,
        sampler: Box<dyn Sampler<S>>,
        nn: Box<dyn NearestNeighbors<S>>,
    ) -> Self {
        Self {
            params,
            sampler,
            tree: WeightedTree::new(nn),
        }
    }

    fn stats(&self, iterations: u64) -> PlannerStats {
        let n = self.tree.tree.len();
        PlannerStats {
            iterations,
            graph_states: n,
            graph_motions: n.saturating_sub(1),
        }
    }
}

impl<S: StateSpace + 'static> Planner<S> for Est<S> {
    fn name(&self) -> &'static str {
        "est"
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
        let root = self
            .tree
            .add(space, self.params.weight, problem.start.clone(), None, &[]);
        let mut best = (root, problem.goal.distance(space, &problem.start));
        if best.1 <= problem.goal.tolerance() {
            return PlannerOutcome::exact(vec![problem.start.clone()], self.stats(0));
        }
        let mut near = Vec::new();
        while !termination.should_stop() {
            let goal_target =
                (uniform01(rng) < self.params.goal_bias).then(|| problem.goal.sample(space, rng));
            let Some(id) = expand(
                si,
                &mut self.tree,
                self.sampler.as_mut(),
                &self.params,
                range,
                goal_target,
                rng,
                &mut near,
            ) else {
                continue;
            };
            let dist = problem.goal.distance(space, &self.tree.tree.states[id]);
            if dist <= problem.goal.tolerance() {
                return PlannerOutcome::exact(
                    self.tree.tree.path_to(id),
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
            path: Some(self.tree.tree.path_to(best.0)),
            goal_distance: best.1,
            stats,
        }
    }

    fn clear(&mut self) {
        self.tree.clear();
    }

    fn graph(&self) -> PlannerGraph<S::State> {
        let mut g = PlannerGraph::default();
        self.tree.tree.append_to(&mut g, 0);
        g
    }
    fn set_recorder(&mut self, recorder: Option<crate::record::Recorder<S::State>>) -> bool {
        self.tree.tree.recorder = recorder.map(|r| (r, 0));
        true
    }
}

/// The bidirectional EST planner.
pub struct BiEst<S: StateSpace> {
    /// The parameters (`goal_bias` is not used: the goal tree grows from the goal).
    pub params: EstParams,
    sampler: Box<dyn Sampler<S>>,
    trees: [WeightedTree<S>; 2],
}

impl<S: StateSpace + 'static> BiEst<S> {
    /// A planner with these parameters, uniform sampling and the default nearest neighbours.
    pub fn new(params: EstParams) -> Self {
        Self::with_parts(
            params,
            Box::new(UniformSampler),
            crate::nn::default_nearest::<S>,
        )
    }

    /// A planner with its own sampler and nearest-neighbour structure (one per tree).
    pub fn with_parts(
        params: EstParams,
        sampler: Box<dyn Sampler<S>>,
        make_nn: fn() -> Box<dyn NearestNeighbors<S>>,
    ) -> Self {
        Self {
            params,
            sampler,
            trees: [WeightedTree::new(make_nn()), WeightedTree::new(make_nn())],
        }
    }

    fn stats(&self, iterations: u64) -> PlannerStats {
        let n = self.trees[0].tree.len() + self.trees[1].tree.len();
        PlannerStats {
            iterations,
            graph_states: n,
            graph_motions: n.saturating_sub(2),
        }
    }
}

impl<S: StateSpace + 'static> Planner<S> for BiEst<S> {
    fn name(&self) -> &'static str {
        "biest"
    }

    fn solve(
        &mut self,
        problem: &PlanningProblem<S>,
        termination: &mut Termination,
        rng: &mut dyn Rng,
    ) -> PlannerOutcome<S::State> {
        let si = &*problem.si;
        let space = si.space();
        for t in &mut self.trees {
            t.clear();
        }
        if let Some(status) = check_start_and_goal(problem) {
            return PlannerOutcome::failure(status, self.stats(0));
        }
        if problem.goal.is_satisfied(space, &problem.start) {
            return PlannerOutcome::exact(vec![problem.start.clone()], self.stats(0));
        }
        let goal = problem.goal.sample(space, rng);
        if !si.is_valid(&goal) {
            return PlannerOutcome::failure(PlannerStatus::InvalidGoal, self.stats(0));
        }
        let range = resolve_range(space, self.params.range);
        self.trees[0].add(space, self.params.weight, problem.start.clone(), None, &[]);
        self.trees[1].add(space, self.params.weight, goal, None, &[]);
        let mut near = Vec::new();
        let mut others = Vec::new();
        let mut a = 0usize;
        while !termination.should_stop() {
            let (first, second) = self.trees.split_at_mut(1);
            let (ta, tb) = if a == 0 {
                (&mut first[0], &mut second[0])
            } else {
                (&mut second[0], &mut first[0])
            };
            if let Some(id) = expand(
                si,
                ta,
                self.sampler.as_mut(),
                &self.params,
                range,
                None,
                rng,
                &mut near,
            ) {
                let state = ta.tree.states[id].clone();
                tb.tree.nn.within_radius(space, &state, range, &mut others);
                for &(j, _) in &others {
                    if si.check_motion(&state, &tb.tree.states[j]) {
                        let pa = ta.tree.path_to(id);
                        let pb = tb.tree.path_to(j);
                        let (mut path, back) = if a == 0 { (pa, pb) } else { (pb, pa) };
                        path.extend(back.into_iter().rev());
                        return PlannerOutcome::exact(
                            path,
                            self.stats(termination.iterations_done()),
                        );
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
        for t in &mut self.trees {
            t.clear();
        }
    }

    fn graph(&self) -> PlannerGraph<S::State> {
        let mut g = PlannerGraph::default();
        for (label, t) in self.trees.iter().enumerate() {
            t.tree.append_to(&mut g, label as u32);
        }
        g
    }
    fn set_recorder(&mut self, recorder: Option<crate::record::Recorder<S::State>>) -> bool {
        for (label, t) in self.trees.iter_mut().enumerate() {
            t.tree.recorder = recorder.clone().map(|r| (r, label as u32));
        }
        true
    }
}
