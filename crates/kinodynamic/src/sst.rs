//! SST: Stable Sparse RRT, an asymptotically near-optimal kinodynamic planner that needs
//! no steering function.
//!
//! # Algorithm
//! Like the kinodynamic RRT, SST extends the tree by random controls, but
//! * **best-near selection**: among the active nodes within `selection_radius` (δ_BN) of
//!   the target it extends the one with the lowest cost from the start (the nearest
//!   active node when there is none);
//! * **witness pruning**: the space is covered by witness points at least
//!   `pruning_radius` (δ_s) apart; each witness keeps one representative, the cheapest
//!   node seen near it. A new node is added only if it is the first near its witness or
//!   cheaper than the representative, which then becomes inactive; inactive leaves are
//!   deleted, recursively up the tree.
//!
//! The tree stays sparse (bounded by the witnesses) and its solutions improve over time.
//! SST never stops on its own: it keeps improving until `termination` fires, and records
//! every improvement ([`KinoPlanner::progress`]).
//!
//! # Guarantees
//! Probabilistically δ-robust complete and asymptotically δ-robust near-optimal (Li,
//! Littlefield, Bekris 2016) for δ_BN + 2δ_s below the problem's clearance.
//!
//! # Complexity
//! Per iteration a radius query and a nearest query (planar grids, [`crate::nn`]), one
//! propagation of at most `max_steps` steps, and amortised O(1) pruning.
//!
//! # References
//! Y. Li, Z. Littlefield, K. E. Bekris, "Asymptotically optimal sampling-based
//! kinodynamic planning", IJRR 35(5), 2016. OMPL's `control::SST` uses δ_BN = 0.2 and
//! δ_s = 0.1 by default.

use crate::nn::PlanarGrid;
use crate::planner::{
    ControlTree, KinoOutcome, KinoPlanner, NO_PARENT, check_endpoints, sample_steps,
};
use crate::problem::{KinoProblem, Segment, Trajectory};
use crate::propagate::StateOf;
use crate::rrt::{position_box, xy};
use crate::system::ControlSystem;
use piano_cspace::{Real, Rng, StateSpace};
use piano_sampling::{PlannerStats, PlannerStatus, ProgressPoint, Termination};
use rand::RngExt;

/// The cost SST minimises.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum SstCost {
    /// The trajectory's duration, `Σ steps × Δ` (the "solution length" OMPL's benchmark
    /// reports for control paths).
    Duration,
    /// The sum of state-space distances between consecutive tree nodes (OMPL's default
    /// path-length objective applied to the tree's states).
    Distance,
}

/// Parameters of [`Sst`] (OMPL's names and defaults).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SstParams {
    /// The probability of steering towards the goal.
    pub goal_bias: Real,
    /// δ_BN: nodes within this distance of the target compete on cost.
    pub selection_radius: Real,
    /// δ_s: the radius of a witness's neighbourhood.
    pub pruning_radius: Real,
    /// The objective.
    pub cost: SstCost,
}

impl Default for SstParams {
    fn default() -> Self {
        Self {
            goal_bias: 0.05,
            selection_radius: 0.2,
            pruning_radius: 0.1,
            cost: SstCost::Duration,
        }
    }
}

#[derive(Clone, Debug)]
struct Node<State, C> {
    state: State,
    parent: u32,
    control: C,
    steps: u32,
    cost: Real,
    children: u32,
    active: bool,
    alive: bool,
}

/// The SST planner.
pub struct Sst<Sys: ControlSystem> {
    /// The parameters.
    pub params: SstParams,
    nodes: Vec<Node<StateOf<Sys>, Sys::Control>>,
    free: Vec<u32>,
    progress: Vec<ProgressPoint>,
}

impl<Sys: ControlSystem> Sst<Sys> {
    /// A planner with these parameters.
    pub fn new(params: SstParams) -> Self {
        Self {
            params,
            nodes: Vec::new(),
            free: Vec::new(),
            progress: Vec::new(),
        }
    }

    fn add(&mut self, node: Node<StateOf<Sys>, Sys::Control>) -> u32 {
        match self.free.pop() {
            Some(i) => {
                self.nodes[i as usize] = node;
                i
            }
            None => {
                self.nodes.push(node);
                (self.nodes.len() - 1) as u32
            }
        }
    }

    fn live(&self) -> usize {
        self.nodes.len() - self.free.len()
    }

    fn trajectory(
        &self,
        id: u32,
        extra: Option<(Segment<Sys::Control>, StateOf<Sys>)>,
    ) -> Trajectory<StateOf<Sys>, Sys::Control> {
        let mut chain = Vec::new();
        let mut k = id;
        while self.nodes[k as usize].parent != NO_PARENT {
            chain.push(k);
            k = self.nodes[k as usize].parent;
        }
        chain.reverse();
        let mut t = Trajectory {
            start: self.nodes[k as usize].state.clone(),
            segments: chain
                .iter()
                .map(|&i| Segment {
                    control: self.nodes[i as usize].control,
                    steps: self.nodes[i as usize].steps,
                })
                .collect(),
            states: chain
                .iter()
                .map(|&i| self.nodes[i as usize].state.clone())
                .collect(),
        };
        if let Some((seg, end)) = extra {
            t.segments.push(seg);
            t.states.push(end);
        }
        t
    }
}

struct Best<State, C> {
    trajectory: Trajectory<State, C>,
    cost: Real,
    goal_distance: Real,
}

impl<Sys: ControlSystem> KinoPlanner<Sys> for Sst<Sys> {
    fn name(&self) -> &'static str {
        "sst"
    }

    fn solve(
        &mut self,
        problem: &KinoProblem<Sys>,
        termination: &mut Termination,
        rng: &mut dyn Rng,
    ) -> KinoOutcome<StateOf<Sys>, Sys::Control> {
        self.nodes.clear();
        self.free.clear();
        self.progress.clear();
        let stats = |me: &Self, it: u64| PlannerStats {
            iterations: it,
            graph_states: me.live(),
            graph_motions: me.live().saturating_sub(1),
        };
        if let Some(status) = check_endpoints(problem) {
            return KinoOutcome::failure(status, stats(self, 0));
        }
        let p = self.params;
        let sys = &*problem.system;
        let space = problem.si.space();
        let bounds = sys.control_bounds();
        let prop = problem.propagator();
        let step = problem.propagation.step;
        let (min_steps, max_steps) = (problem.propagation.min_steps, problem.propagation.max_steps);
        let (low, high) = position_box(sys, problem);
        let mut active = PlanarGrid::new(low, high);
        let mut witness_grid = PlanarGrid::new(low, high);
        let mut witnesses: Vec<(StateOf<Sys>, u32)> = Vec::new();
        let root = self.add(Node {
            state: problem.start.clone(),
            parent: NO_PARENT,
            control: Sys::Control::default(),
            steps: 0,
            cost: 0.0,
            children: 0,
            active: true,
            alive: true,
        });
        active.insert(root, xy(sys, &problem.start));
        witnesses.push((problem.start.clone(), root));
        witness_grid.insert(0, xy(sys, &problem.start));

        let d0 = problem.goal_distance(&problem.start);
        let mut best: Option<Best<StateOf<Sys>, Sys::Control>> = None;
        let mut approx: Option<Best<StateOf<Sys>, Sys::Control>> = None;
        let mut first_time = None;
        if problem.reaches(d0) {
            best = Some(Best {
                trajectory: self.trajectory(root, None),
                cost: 0.0,
                goal_distance: d0,
            });
            first_time = Some(0.0);
        }
        let mut approx_distance = d0;
        let mut buf = Vec::with_capacity(max_steps.min(1024) as usize);
        let mut near = Vec::new();
        while best.as_ref().is_none_or(|b| b.cost > 0.0) && !termination.should_stop() {
            let target = if rng.random::<Real>() < p.goal_bias {
                problem.goal.clone()
            } else {
                space.sample_uniform(rng)
            };
            let tp = xy(sys, &target);
            // Best-near selection among the active nodes.
            let nodes = &self.nodes;
            active.within_radius(
                tp,
                p.selection_radius,
                |id| space.distance(&nodes[id as usize].state, &target),
                &mut near,
            );
            let selected = near
                .iter()
                .map(|&(id, _)| id)
                .min_by(|&a, &b| {
                    nodes[a as usize]
                        .cost
                        .total_cmp(&nodes[b as usize].cost)
                        .then(a.cmp(&b))
                })
                .or_else(|| {
                    active
                        .nearest(tp, |id| space.distance(&nodes[id as usize].state, &target))
                        .map(|(id, _)| id)
                });
            let Some(sel) = selected else { continue };
            let u = bounds.sample(rng);
            let k = sample_steps(rng, min_steps, max_steps);
            let from = &nodes[sel as usize];
            let n = prop.propagate_while_valid(&problem.si, &from.state, &u, k, &mut buf);
            if n != k {
                // SST keeps only motions that were not cut short.
                continue;
            }
            let base = from.cost;
            let new_state = buf[k as usize - 1].clone();
            let increment = match p.cost {
                SstCost::Duration => k as Real * step,
                SstCost::Distance => space.distance(&from.state, &new_state),
            };
            let cost = base + increment;
            // Goal test at every step end of the new motion.
            for (i, s) in buf.iter().enumerate() {
                let d = problem.goal_distance(s);
                let steps = i as u32 + 1;
                if steps < min_steps {
                    continue;
                }
                let c_i = match p.cost {
                    SstCost::Duration => base + steps as Real * step,
                    SstCost::Distance => base + space.distance(&self.nodes[sel as usize].state, s),
                };
                if problem.reaches(d) {
                    if best.as_ref().is_none_or(|b| c_i < b.cost) {
                        let extra = (Segment { control: u, steps }, s.clone());
                        best = Some(Best {
                            trajectory: self.trajectory(sel, Some(extra)),
                            cost: c_i,
                            goal_distance: d,
                        });
                        let t = termination.elapsed();
                        first_time.get_or_insert(t);
                        self.progress.push(ProgressPoint {
                            time: t,
                            iterations: termination.iterations_done(),
                            best_cost: c_i,
                        });
                    }
                    break;
                }
                if best.is_none() && d < approx_distance {
                    approx_distance = d;
                    approx = Some(Best {
                        trajectory: self
                            .trajectory(sel, Some((Segment { control: u, steps }, s.clone()))),
                        cost: c_i,
                        goal_distance: d,
                    });
                }
            }
            // The new state's witness.
            let np = xy(sys, &new_state);
            let w = match witness_grid
                .nearest(np, |w| space.distance(&witnesses[w as usize].0, &new_state))
            {
                Some((w, d)) if d <= p.pruning_radius => w as usize,
                _ => {
                    witnesses.push((new_state.clone(), NO_PARENT));
                    witness_grid.insert((witnesses.len() - 1) as u32, np);
                    witnesses.len() - 1
                }
            };
            let old = witnesses[w].1;
            if old != NO_PARENT && cost >= self.nodes[old as usize].cost {
                continue;
            }
            let id = self.add(Node {
                state: new_state,
                parent: sel,
                control: u,
                steps: k,
                cost,
                children: 0,
                active: true,
                alive: true,
            });
            self.nodes[sel as usize].children += 1;
            active.insert(id, np);
            witnesses[w].1 = id;
            if old != NO_PARENT {
                // The old representative leaves the active set; inactive leaves go.
                self.nodes[old as usize].active = false;
                active.remove(old);
                let mut o = old;
                while !self.nodes[o as usize].active
                    && self.nodes[o as usize].children == 0
                    && self.nodes[o as usize].alive
                {
                    let parent = self.nodes[o as usize].parent;
                    self.nodes[o as usize].alive = false;
                    self.free.push(o);
                    if parent == NO_PARENT {
                        break;
                    }
                    self.nodes[parent as usize].children -= 1;
                    o = parent;
                }
            }
        }
        let it = termination.iterations_done();
        let st = stats(self, it);
        match (best, approx) {
            (Some(b), _) => KinoOutcome {
                status: PlannerStatus::ExactSolution,
                trajectory: Some(b.trajectory),
                goal_distance: b.goal_distance,
                stats: st,
                first_solution_time: first_time,
                cost: Some(b.cost),
            },
            (None, Some(a)) => KinoOutcome {
                status: PlannerStatus::ApproximateSolution,
                trajectory: Some(a.trajectory),
                goal_distance: a.goal_distance,
                stats: st,
                first_solution_time: None,
                cost: Some(a.cost),
            },
            (None, None) => KinoOutcome::failure(PlannerStatus::Timeout, st),
        }
    }

    fn clear(&mut self) {
        self.nodes.clear();
        self.free.clear();
        self.progress.clear();
    }

    fn tree(&self) -> ControlTree<StateOf<Sys>, Sys::Control> {
        let mut index = vec![usize::MAX; self.nodes.len()];
        let mut tree = ControlTree::default();
        // Slots are reused, so a child may sit before its parent: order by depth.
        let mut order: Vec<usize> = (0..self.nodes.len())
            .filter(|&i| self.nodes[i].alive)
            .collect();
        let depth = |mut i: usize| {
            let mut d = 0;
            while self.nodes[i].parent != NO_PARENT {
                i = self.nodes[i].parent as usize;
                d += 1;
            }
            d
        };
        order.sort_by_key(|&i| (depth(i), i));
        for i in order {
            let n = &self.nodes[i];
            index[i] = tree.states.len();
            tree.states.push(n.state.clone());
            tree.parents
                .push((n.parent != NO_PARENT).then(|| index[n.parent as usize]));
            tree.controls.push(n.control);
            tree.steps.push(n.steps);
        }
        tree
    }

    fn progress(&self) -> Vec<ProgressPoint> {
        self.progress.clone()
    }
}
