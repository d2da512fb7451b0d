//! A bounded point-based solver in the style of SARSOP: lower bound by α-vectors, upper
//! bound by a sawtooth over belief–value points, trials that explore the beliefs
//! reachable under near-optimal play, and a reported gap.
//!
//! ## How it works
//!
//! * **Bounds.** The lower bound is `V_L(b) = max_{α∈Γ} α·b`, started from the blind
//!   policies; the upper bound is `V_U(b) = min(FIB(b), c·b + min_i φ_i(b) (v_i − c·b_i))`,
//!   the sawtooth interpolation (Hauskrecht 2000; HSVI) between the corner values `c`
//!   (from the fast informed bound) and the points `(b_i, v_i)` the backups add, where
//!   `φ_i(b) = min_{s∈supp b_i} b(s)/b_i(s)`.
//! * **Trials.** From b₀ the solver descends the belief tree choosing the action with the
//!   best upper bound and the observation with the largest weighted excess gap
//!   `P(o)·(V_U − V_L − ε γ^{−(t+1)})` (HSVI2), and stops as SARSOP does: when the gap is
//!   small enough for the depth, or when the upper-bound target propagated from the root
//!   is met — unless the learned value estimate (SARSOP's "selective deep sampling": mean
//!   lower bounds of beliefs binned by initial upper bound and entropy) predicts that going
//!   deeper raises the lower-bound target. ε is half the root gap at the trial's start.
//! * **Backups.** Each belief is backed up when visited and again on the way back:
//!   its successors for every action and observation are computed once and kept as tree
//!   nodes (identical beliefs are merged); the lower bound gains the α-vector of the best
//!   action when it improves the belief, the upper bound a point `(b, max_a Q_U(b, a))`.
//! * **Speed.** Beliefs are sparse. Every node caches its bound values with the newest
//!   α-vector and point it has seen, so a refresh checks only vectors and points added
//!   since; a point is skipped after one lookup when the node's belief misses the point's
//!   first state. Vectors that are not the best at any belief of the tree, and points
//!   dominated by the others at their own belief, are pruned whenever their number has
//!   doubled.
//!
//! Both bounds are valid at every moment, so stopping at any time leaves
//! `V_L(b₀) ≤ V*(b₀) ≤ V_U(b₀)` (up to rounding and observations of probability below
//! [`MIN_OBSERVATION_PROBABILITY`](crate::pomdp::MIN_OBSERVATION_PROBABILITY)).
//!
//! ## What the policy earns
//!
//! Each vector is the value of a conditional plan (its action, then the vectors that were
//! best at the successor beliefs when it was made), so `V_L(b₀)` is what that plan earns.
//! The returned policy instead acts greedily (the best vector's action at the current
//! belief); it earns at least `V_L(b₀)` where every vector it uses keeps its promise one
//! step later, `α·b ≤ R(b,a) + γ Σ_o P(o|b,a) V_L(b_ao)`. Pruning keeps the best vector
//! of *every* belief of the tree, expanded or not, so this holds exactly at every belief
//! where a vector was made; pruning only the vectors of expanded beliefs broke it and let
//! the policy earn 1.3 less than the bound on RockSample(7,8) (issue 21). Beyond the tree
//! it is not guaranteed; `tests/policy_earns_bound.rs` checks the simulated return
//! against both bounds on every model.
//!
//! ## Time limit
//!
//! The limit is checked after every backup of a trial (descending and on the way back),
//! between the sweeps of the initial bounds and every 64 points of the upper-bound
//! pruning and every 256 beliefs of the vector pruning, so a run overshoots it by at
//! most one backup and one such step, plus the final pruning of the vectors, which gives
//! up (returning the unpruned vectors) at 2% of the limit past it (at least 0.1 s), plus
//! the removal of pointwise-dominated vectors (`O(n²)` pairs, most settled by one probe).
//! Before these checks a 60-s RockSample(7,8) run took 74–81 s.

use crate::budget::{Budget, Clock};
use crate::error::Result;
use crate::pomdp::bounds::{BoundParams, blind_vectors_until, fib_vectors_until};
use crate::pomdp::solution::require_discount;
use crate::pomdp::{
    AlphaPolicy, AlphaVector, Belief, BeliefUpdater, Pomdp, PomdpSolution, Successor, TracePoint,
};
use std::collections::HashMap;

/// Parameters of [`sarsop`].
#[derive(Clone, Copy, Debug)]
pub struct SarsopParams {
    /// Stops after this time or this many trials.
    pub budget: Budget,
    /// Stops when `V_U(b₀) − V_L(b₀)` is at most this (SARSOP's default precision 1e-3).
    pub target_gap: f64,
    /// A trial's target precision ε is this fraction of the root gap (SARSOP: 0.5).
    pub improvement_factor: f64,
    /// Use the binned value estimate to sample deeper where the lower bound should
    /// improve (SARSOP's selective deep sampling); without it trials stop as in HSVI2.
    pub deep_sampling: bool,
    /// Trials never go deeper than this.
    pub max_depth: usize,
    /// Convergence tolerance of the blind and FIB initial bounds.
    pub init: BoundParams,
    /// Minimum seconds between two points of the progress trace.
    pub trace_interval_s: f64,
}

impl Default for SarsopParams {
    fn default() -> Self {
        SarsopParams {
            budget: Budget::seconds(60.0),
            target_gap: 1e-3,
            improvement_factor: 0.5,
            deep_sampling: true,
            max_depth: 1000,
            init: BoundParams {
                tolerance: 1e-5,
                max_iterations: 100_000,
            },
            trace_interval_s: 0.05,
        }
    }
}

const NONE: u32 = u32::MAX;

struct Outcome {
    prob: f64,
    obs: u32,
    child: u32,
}

struct ActionEdge {
    reward: f64,
    q_lb: f64,
    q_ub: f64,
    outcomes: Box<[Outcome]>,
}

struct Node {
    belief: Belief,
    corner_dot: f64,
    fib: f64,
    lb: f64,
    lb_alpha: u32,
    lb_seen: u32,
    ub: f64,
    ub_term: f64,
    ub_seen: u32,
    own_point: u32,
    actions: Option<Box<[ActionEdge]>>,
    bin: [u32; 2],
    bin_err: [f64; 2],
    bin_lb: f64,
}

/// The lower bound: α-vectors with stable ids; `live` lists the ids in use, ascending.
struct AlphaSet {
    slots: Vec<Option<(u32, Box<[f64]>)>>,
    live: Vec<u32>,
}

impl AlphaSet {
    fn push(&mut self, action: usize, values: Box<[f64]>) -> u32 {
        let id = self.slots.len() as u32;
        self.slots.push(Some((action as u32, values)));
        self.live.push(id);
        id
    }
    fn values(&self, id: u32) -> &[f64] {
        &self.slots[id as usize].as_ref().expect("a live α-vector").1
    }
}

/// The upper bound's belief–value points, flattened; `delta = v − c·b ≤ 0`.
struct PointSet {
    start: Vec<usize>,
    states: Vec<u32>,
    probs: Vec<f64>,
    delta: Vec<f64>,
    alive: Vec<bool>,
    live: Vec<u32>,
}

impl PointSet {
    fn push(&mut self, b: &Belief, delta: f64) -> u32 {
        let id = self.delta.len() as u32;
        self.states.extend_from_slice(b.states());
        self.probs.extend_from_slice(b.probs());
        self.start.push(self.states.len());
        self.delta.push(delta);
        self.alive.push(true);
        self.live.push(id);
        id
    }
    fn kill(&mut self, id: u32) {
        self.alive[id as usize] = false;
    }
    /// `φ·δ` of point `id` at the belief loaded in `dense` (0 when it cannot help), or
    /// early exit once it cannot beat `best`.
    #[inline]
    fn term(&self, id: u32, dense: &[f64], best: f64) -> f64 {
        let (a, b) = (self.start[id as usize], self.start[id as usize + 1]);
        let delta = self.delta[id as usize];
        if delta >= best || dense[self.states[a] as usize] == 0.0 {
            return 0.0;
        }
        let mut phi = f64::INFINITY;
        for k in a..b {
            let r = dense[self.states[k] as usize] / self.probs[k];
            if r < phi {
                phi = r;
                if phi * delta >= best {
                    return 0.0;
                }
            }
        }
        phi * delta
    }
}

/// SARSOP's learned value estimate: lower bounds averaged over beliefs binned by their
/// initial upper bound and entropy, at two resolutions (5×5 and 10×10 bins).
struct Bins {
    lo: f64,
    ub_width: [f64; 2],
    ent_width: [f64; 2],
    size: [usize; 2],
    sum: [Vec<f64>; 2],
    count: [Vec<u32>; 2],
    err: [Vec<f64>; 2],
}

impl Bins {
    fn new(lo: f64, hi: f64, max_entropy: f64) -> Self {
        let size = [5usize, 10usize];
        let ub_width = size.map(|k| ((hi - lo) / k as f64).max(1e-12));
        let ent_width = size.map(|k| (max_entropy / k as f64).max(1e-12));
        Bins {
            lo,
            ub_width,
            ent_width,
            size,
            sum: [vec![0.0; 25], vec![0.0; 100]],
            count: [vec![0; 25], vec![0; 100]],
            err: [vec![0.0; 25], vec![0.0; 100]],
        }
    }

    fn cell(&self, level: usize, init_ub: f64, entropy: f64) -> u32 {
        let k = self.size[level];
        let clamp = |x: f64| (x.max(0.0) as usize).min(k - 1);
        let u = clamp((init_ub - self.lo) / self.ub_width[level]);
        let e = clamp(entropy / self.ent_width[level]);
        (u * k + e) as u32
    }

    fn mean(&self, level: usize, cell: u32) -> f64 {
        let c = cell as usize;
        self.sum[level][c] / self.count[level][c].max(1) as f64
    }
}

struct Solver<'p> {
    pomdp: &'p Pomdp,
    gamma: f64,
    nodes: Vec<Node>,
    index: HashMap<u64, Vec<u32>>,
    alphas: AlphaSet,
    points: PointSet,
    corner: Vec<f64>,
    fib: Vec<Vec<f64>>,
    bins: Bins,
    updater: BeliefUpdater,
    successors: Vec<Successor>,
    dense: Vec<f64>,
    future: Vec<f64>,
    choice: Vec<u32>,
    backups: usize,
    alphas_after_prune: usize,
    points_after_prune: usize,
    params: SarsopParams,
    clock: Clock,
}

impl<'p> Solver<'p> {
    fn new(pomdp: &'p Pomdp, params: &SarsopParams, clock: Clock) -> Self {
        let blind = blind_vectors_until(pomdp, &params.init, &clock);
        let fib = fib_vectors_until(pomdp, &params.init, &clock).vectors;
        let ns = pomdp.num_states();
        let corner: Vec<f64> = (0..ns)
            .map(|s| fib.iter().map(|v| v[s]).fold(f64::NEG_INFINITY, f64::max))
            .collect();
        let lo = corner.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = corner.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let mut alphas = AlphaSet {
            slots: Vec::new(),
            live: Vec::new(),
        };
        for (a, v) in blind.vectors.into_iter().enumerate() {
            alphas.push(a, v.into_boxed_slice());
        }
        let mut s = Solver {
            pomdp,
            gamma: pomdp.discount(),
            nodes: Vec::new(),
            index: HashMap::new(),
            alphas,
            points: PointSet {
                start: vec![0],
                states: Vec::new(),
                probs: Vec::new(),
                delta: Vec::new(),
                alive: Vec::new(),
                live: Vec::new(),
            },
            corner,
            fib,
            bins: Bins::new(lo, hi, (ns as f64).log2()),
            updater: BeliefUpdater::new(pomdp),
            successors: Vec::new(),
            dense: vec![0.0; ns],
            future: vec![0.0; ns],
            choice: vec![0; pomdp.num_observations()],
            backups: 0,
            alphas_after_prune: pomdp.num_actions(),
            points_after_prune: 0,
            params: *params,
            clock,
        };
        s.node(pomdp.initial_belief().clone());
        s
    }

    /// The node of belief `b`, created (with fresh bounds) if new.
    fn node(&mut self, b: Belief) -> u32 {
        let key = b.fingerprint();
        if let Some(list) = self.index.get(&key) {
            for &id in list {
                if self.nodes[id as usize].belief == b {
                    return id;
                }
            }
        }
        let id = self.nodes.len() as u32;
        let corner_dot = b.dot(&self.corner);
        let fib = self
            .fib
            .iter()
            .map(|v| b.dot(v))
            .fold(f64::NEG_INFINITY, f64::max);
        self.nodes.push(Node {
            belief: b,
            corner_dot,
            fib,
            lb: f64::NEG_INFINITY,
            lb_alpha: NONE,
            lb_seen: NONE,
            ub: fib.min(corner_dot),
            ub_term: 0.0,
            ub_seen: NONE,
            own_point: NONE,
            actions: None,
            bin: [NONE; 2],
            bin_err: [0.0; 2],
            bin_lb: 0.0,
        });
        self.index.entry(key).or_default().push(id);
        self.refresh(id);
        id
    }

    /// Brings a node's cached bounds up to date with the vectors and points added since
    /// it last looked.
    fn refresh(&mut self, id: u32) {
        self.refresh_lower(id);
        self.refresh_upper(id);
        let n = &mut self.nodes[id as usize];
        if n.ub < n.lb {
            // Both are valid bounds; they can cross only by rounding.
            n.ub = n.lb;
        }
    }

    #[inline(never)]
    fn refresh_lower(&mut self, id: u32) {
        let n = &mut self.nodes[id as usize];
        if n.lb_alpha != NONE && self.alphas.slots[n.lb_alpha as usize].is_none() {
            // Its best vector was pruned: look again at all the vectors in use.
            n.lb = f64::NEG_INFINITY;
            n.lb_alpha = NONE;
            n.lb_seen = NONE;
        }
        let live = &self.alphas.live;
        let from = if n.lb_seen == NONE {
            0
        } else {
            live.partition_point(|&a| a <= n.lb_seen)
        };
        if from < live.len() {
            for &a in &live[from..] {
                let v = n.belief.dot(self.alphas.values(a));
                if v > n.lb {
                    n.lb = v;
                    n.lb_alpha = a;
                }
            }
            n.lb_seen = *live.last().unwrap();
        }
    }

    #[inline(never)]
    fn refresh_upper(&mut self, id: u32) {
        let n = &mut self.nodes[id as usize];
        let live = &self.points.live;
        let from = if n.ub_seen == NONE {
            0
        } else {
            live.partition_point(|&p| p <= n.ub_seen)
        };
        if from < live.len() {
            for (&s, &p) in n.belief.states().iter().zip(n.belief.probs()) {
                self.dense[s as usize] = p;
            }
            let mut best = n.ub_term;
            for &p in &live[from..] {
                let t = self.points.term(p, &self.dense, best);
                if t < best {
                    best = t;
                }
            }
            for &s in n.belief.states() {
                self.dense[s as usize] = 0.0;
            }
            n.ub_term = best;
            n.ub_seen = *live.last().unwrap();
            n.ub = n.fib.min(n.corner_dot + best);
        }
    }

    fn expand(&mut self, id: u32) {
        if self.nodes[id as usize].actions.is_some() {
            return;
        }
        let pomdp = self.pomdp;
        let mut edges = Vec::with_capacity(pomdp.num_actions());
        for a in 0..pomdp.num_actions() {
            let b = self.nodes[id as usize].belief.clone();
            let mut succ = std::mem::take(&mut self.successors);
            self.updater.successors(pomdp, &b, a, &mut succ);
            let mut outcomes = Vec::with_capacity(succ.len());
            for s in succ.drain(..) {
                let child = self.node(s.belief);
                outcomes.push(Outcome {
                    prob: s.probability,
                    obs: s.observation as u32,
                    child,
                });
            }
            self.successors = succ;
            edges.push(ActionEdge {
                reward: b.dot(pomdp.rewards(a)),
                q_lb: f64::NEG_INFINITY,
                q_ub: f64::INFINITY,
                outcomes: outcomes.into_boxed_slice(),
            });
        }
        self.nodes[id as usize].actions = Some(edges.into_boxed_slice());
    }

    /// Backs up both bounds at a node.
    fn backup(&mut self, id: u32) {
        self.backups += 1;
        self.expand(id);
        self.refresh(id);
        let actions = self.nodes[id as usize].actions.take().unwrap();
        let mut actions = actions;
        let mut best_l = (f64::NEG_INFINITY, 0usize);
        let mut best_u = f64::NEG_INFINITY;
        for (a, edge) in actions.iter_mut().enumerate() {
            let (mut fl, mut fu) = (0.0, 0.0);
            for o in edge.outcomes.iter() {
                self.refresh(o.child);
                let c = &self.nodes[o.child as usize];
                fl += o.prob * c.lb;
                fu += o.prob * c.ub;
            }
            edge.q_lb = edge.reward + self.gamma * fl;
            edge.q_ub = edge.reward + self.gamma * fu;
            if edge.q_lb > best_l.0 {
                best_l = (edge.q_lb, a);
            }
            best_u = best_u.max(edge.q_ub);
        }
        // Lower bound: the α-vector of the best lower action, if it improves this belief.
        let n = &self.nodes[id as usize];
        if best_l.0 > n.lb + 1e-12 * (1.0 + n.lb.abs()) {
            let a = best_l.1;
            let default = n.lb_alpha;
            self.choice.iter_mut().for_each(|c| *c = default);
            for o in actions[a].outcomes.iter() {
                self.choice[o.obs as usize] = self.nodes[o.child as usize].lb_alpha;
            }
            let values = self.alpha_vector(a);
            let n = &mut self.nodes[id as usize];
            let v = n.belief.dot(&values);
            if v > n.lb {
                let new = self.alphas.push(a, values);
                n.lb = v;
                n.lb_alpha = new;
                n.lb_seen = new;
            }
        }
        // Upper bound: a new point if the backup tightens it.
        let n = &mut self.nodes[id as usize];
        if best_u < n.ub - 1e-12 * (1.0 + n.ub.abs()) {
            let u = best_u.max(n.lb);
            if n.own_point != NONE {
                self.points.kill(n.own_point);
            }
            let delta = u - n.corner_dot;
            if delta < n.ub_term {
                let p = self.points.push(&n.belief, delta);
                n.own_point = p;
                n.ub_term = delta;
                n.ub_seen = p;
            }
            n.ub = u;
        }
        self.nodes[id as usize].actions = Some(actions);
    }

    /// `α(s) = R(s,a) + γ Σ_{s'} T(s,a,s') Σ_o O(a,s',o) α_{choice[o]}(s')`.
    fn alpha_vector(&mut self, a: usize) -> Box<[f64]> {
        let pomdp = self.pomdp;
        let obs = pomdp.observation_table(a);
        for (s2, f) in self.future.iter_mut().enumerate() {
            let (idx, val) = obs.row(s2);
            let mut sum = 0.0;
            for (&o, &p) in idx.iter().zip(val) {
                sum += p * self.alphas.values(self.choice[o as usize])[s2];
            }
            *f = sum;
        }
        let t = pomdp.transition_table(a);
        let r = pomdp.rewards(a);
        (0..pomdp.num_states())
            .map(|s| {
                let (idx, val) = t.row(s);
                let mut sum = 0.0;
                for (&j, &p) in idx.iter().zip(val) {
                    sum += p * self.future[j as usize];
                }
                r[s] + self.gamma * sum
            })
            .collect()
    }

    fn bin_update(&mut self, id: u32) {
        let n = &mut self.nodes[id as usize];
        let (lb, ub) = (n.lb, n.ub);
        if n.bin[0] == NONE {
            let init_ub = n.fib.min(n.corner_dot);
            let entropy = n.belief.entropy();
            for level in 0..2 {
                let cell = self.bins.cell(level, init_ub, entropy);
                let c = cell as usize;
                let e = if self.bins.count[level][c] == 0 {
                    (ub - lb).powi(2)
                } else {
                    (self.bins.mean(level, cell) - lb).powi(2)
                };
                if self.bins.count[level][c] == 0 {
                    self.bins.err[level][c] = e;
                } else {
                    self.bins.err[level][c] += e;
                }
                n.bin_err[level] = e;
                n.bin[level] = cell;
                self.bins.sum[level][c] += lb;
                self.bins.count[level][c] += 1;
            }
        } else {
            for level in 0..2 {
                let cell = n.bin[level];
                let c = cell as usize;
                if self.bins.count[level][c] == 1 {
                    let e = (ub - lb).powi(2);
                    self.bins.err[level][c] = e;
                    n.bin_err[level] = e;
                } else {
                    let e = (self.bins.mean(level, cell) - lb).powi(2);
                    self.bins.err[level][c] += e - n.bin_err[level];
                    n.bin_err[level] = e;
                }
                self.bins.sum[level][c] += lb - n.bin_lb;
            }
        }
        n.bin_lb = lb;
    }

    /// The binned estimate of V*(b), clamped to the node's bounds.
    fn predict(&self, id: u32) -> f64 {
        let n = &self.nodes[id as usize];
        if n.bin[0] == NONE || self.bins.count[0][n.bin[0] as usize] <= 1 {
            return n.ub;
        }
        let e0 = self.bins.err[0][n.bin[0] as usize];
        let e1 = self.bins.err[1][n.bin[1] as usize];
        let level = if e1 + 1e-10 < e0 { 1 } else { 0 };
        self.bins.mean(level, n.bin[level]).clamp(n.lb, n.ub)
    }

    fn gap(&self, id: u32) -> f64 {
        let n = &self.nodes[id as usize];
        n.ub - n.lb
    }

    /// One trial from the root, then backups along its path in reverse.
    fn trial(&mut self) {
        let root = 0u32;
        let eps = self.gap(root) * self.params.improvement_factor;
        let mut path: Vec<u32> = Vec::new();
        let mut id = root;
        let mut depth = 0usize;
        let mut target_ub = self.nodes[0].lb;
        let mut target_lb = f64::NEG_INFINITY;
        loop {
            self.backup(id);
            self.bin_update(id);
            if self.clock.time_up() {
                break;
            }
            let gap = self.gap(id);
            let scale = self.gamma.powi(-(depth as i32));
            if gap <= 0.5 * eps * scale || depth >= self.params.max_depth {
                break;
            }
            let expected = eps * scale;
            let excess = gap - expected;
            let n = &self.nodes[id as usize];
            let cur_target_ub = target_ub.max(n.lb + expected);
            let actions = n.actions.as_ref().unwrap();
            let mut a_star = 0;
            for (a, e) in actions.iter().enumerate() {
                if e.q_ub > actions[a_star].q_ub {
                    a_star = a;
                }
            }
            let edge = &actions[a_star];
            let next_scale = self.gamma.powi(-(depth as i32 + 1));
            let mut o_star = usize::MAX;
            let mut best_w = f64::NEG_INFINITY;
            for (k, o) in edge.outcomes.iter().enumerate() {
                let w = o.prob * (self.gap(o.child) - eps * next_scale);
                if w > best_w {
                    best_w = w;
                    o_star = k;
                }
            }
            if o_star == usize::MAX {
                break;
            }
            let (mut other_ub, mut other_lb) = (0.0, 0.0);
            for (k, o) in edge.outcomes.iter().enumerate() {
                if k != o_star {
                    let c = &self.nodes[o.child as usize];
                    other_ub += o.prob * c.ub;
                    other_lb += o.prob * c.lb;
                }
            }
            let chosen = &edge.outcomes[o_star];
            let max_q_lb = actions
                .iter()
                .map(|e| e.q_lb)
                .fold(f64::NEG_INFINITY, f64::max);
            let cur_target_lb = if depth == 0 {
                max_q_lb
            } else {
                max_q_lb.max(target_lb)
            };
            let mut proceed = false;
            if self.params.deep_sampling {
                let predicted = edge.reward
                    + self.gamma * (other_lb + chosen.prob * self.predict(chosen.child));
                proceed = predicted > cur_target_lb;
            }
            if !proceed && (excess <= 0.0 || edge.q_ub <= cur_target_ub) {
                break;
            }
            let next_target_ub =
                ((cur_target_ub - edge.reward) / self.gamma - other_ub) / chosen.prob;
            let next_target_lb =
                ((cur_target_lb - edge.reward) / self.gamma - other_lb) / chosen.prob;
            let child = chosen.child;
            path.push(id);
            id = child;
            depth += 1;
            target_ub = next_target_ub;
            target_lb = next_target_lb;
        }
        // On the way back too: a skipped backup loses tightness, never validity.
        while let Some(id) = path.pop() {
            if self.clock.time_up() {
                break;
            }
            self.backup(id);
        }
    }

    fn maybe_prune(&mut self) {
        if self.alphas.live.len() >= 2 * self.alphas_after_prune.max(25) {
            self.prune_alphas(0.0);
        }
        if self.points.live.len() >= 2 * self.points_after_prune.max(25) {
            self.prune_points();
        }
    }

    /// Keeps the α-vectors that are the best at some belief of the tree — every node,
    /// also the successors not expanded yet (the other nodes look again when next
    /// refreshed if their vector goes).
    ///
    /// The leaves count because the vectors of their parents were built from the leaves'
    /// best vectors: dropping those made the greedy policy, on reaching such a belief,
    /// act on a worse vector than its parent's value assumed, and earn less than the
    /// reported lower bound (issue 21: RockSample(7,8) 1.3 below it). Keeping every
    /// node's best makes each node's lower bound non-decreasing, so at every belief
    /// where a vector was made, `α·b ≤ R(b,a) + γ Σ_o P(o|b,a) V_Γ(b_ao)` holds exactly.
    /// `grace_s`: seconds past the time limit after which it gives up, pruning nothing
    /// (refreshing every belief can take seconds on large models; an unpruned set is
    /// only larger, never wrong).
    fn prune_alphas(&mut self, grace_s: f64) {
        let mut used = vec![false; self.alphas.slots.len()];
        let deadline = self.params.budget.time_limit_s.map(|t| t + grace_s);
        for id in 0..self.nodes.len() as u32 {
            if id % 256 == 0 && deadline.is_some_and(|d| self.clock.elapsed_s() >= d) {
                return;
            }
            self.refresh(id);
            let a = self.nodes[id as usize].lb_alpha;
            if a != NONE {
                used[a as usize] = true;
            }
        }
        let slots = &mut self.alphas.slots;
        self.alphas.live.retain(|&a| {
            if used[a as usize] {
                true
            } else {
                slots[a as usize] = None;
                false
            }
        });
        self.alphas_after_prune = self.alphas.live.len();
    }

    /// Drops points that the other points dominate at their own belief.
    fn prune_points(&mut self) {
        let live = self.points.live.clone();
        for (k, &p) in live.iter().enumerate() {
            // The check is quadratic in the points: it stops with the time limit (the
            // kills made so far are each valid on their own).
            if k % 64 == 0 && self.clock.time_up() {
                break;
            }
            let (a, b) = (
                self.points.start[p as usize],
                self.points.start[p as usize + 1],
            );
            for k in a..b {
                self.dense[self.points.states[k] as usize] = self.points.probs[k];
            }
            let own = self.points.delta[p as usize];
            let mut best = 0.0;
            for &q in &self.points.live {
                if q != p && self.points.alive[q as usize] {
                    let t = self.points.term(q, &self.dense, best);
                    if t < best {
                        best = t;
                    }
                }
            }
            for k in a..b {
                self.dense[self.points.states[k] as usize] = 0.0;
            }
            if best <= own + 1e-12 * (1.0 + own.abs()) {
                self.points.kill(p);
            }
        }
        let alive = &self.points.alive;
        self.points.live.retain(|&p| alive[p as usize]);
        self.points_after_prune = self.points.live.len();
    }

    /// The live vectors, without those another one dominates everywhere.
    fn policy(&self) -> AlphaPolicy {
        let mut p = AlphaPolicy::new(
            self.alphas
                .live
                .iter()
                .map(|&id| {
                    let (a, v) = self.alphas.slots[id as usize].as_ref().unwrap();
                    AlphaVector {
                        action: *a as usize,
                        values: v.to_vec(),
                    }
                })
                .collect(),
        );
        p.prune_dominated();
        p
    }
}

/// Statistics of a [`sarsop`] run beyond the common [`PomdpSolution`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SarsopStats {
    /// Backups done (each updates both bounds at one belief).
    pub backups: usize,
    /// Beliefs in the tree (visited beliefs and their successors).
    pub beliefs: usize,
    /// Upper-bound points.
    pub points: usize,
}

/// Solves a POMDP with the SARSOP-style bounded point-based solver (see the module
/// documentation), until the gap at b₀ is at most `target_gap` or the budget (trials or
/// seconds) runs out.
///
/// # Guarantees
/// `lower_bound ≤ V*(b₀) ≤ upper_bound` whenever it stops; `lower_bound` is the policy's
/// value `max_α α·b₀`, and every vector keeps its one-step promise at the beliefs of the
/// tree (see the module documentation for what the greedy policy earns). Deterministic
/// under an iteration budget (no randomness is used).
///
/// # Complexity
/// A backup at belief b costs the successor computation once, then per action and
/// observation a refresh of the child's bounds against the vectors and points added
/// since its last refresh, plus `O(nnz(T_a) + nnz(O_a))` for a new vector.
///
/// # References
/// Kurniawati, Hsu & Lee, *SARSOP*, RSS 2008; Smith & Simmons, *HSVI* (UAI 2004) and
/// *HSVI2* (UAI 2005); Hauskrecht, *JAIR* 13 (2000) for the sawtooth and FIB bounds.
///
/// # Errors
/// A model with discount 1.
pub fn sarsop(pomdp: &Pomdp, params: &SarsopParams) -> Result<(PomdpSolution, SarsopStats)> {
    require_discount(pomdp)?;
    let clock = Clock::start(params.budget);
    let mut s = Solver::new(pomdp, params, clock.clone());
    let mut trace = vec![TracePoint {
        time_s: clock.elapsed_s(),
        lower_bound: Some(s.nodes[0].lb),
        upper_bound: Some(s.nodes[0].ub),
        iterations: 0,
        vectors: s.alphas.live.len(),
    }];
    let mut trials = 0;
    let mut converged = false;
    let mut last_trace = 0.0;
    loop {
        s.refresh(0);
        if s.gap(0) <= params.target_gap {
            converged = true;
            break;
        }
        if clock.expired(trials) {
            break;
        }
        s.trial();
        trials += 1;
        if !clock.time_up() {
            s.maybe_prune();
        }
        let t = clock.elapsed_s();
        if t - last_trace >= params.trace_interval_s {
            last_trace = t;
            trace.push(TracePoint {
                time_s: t,
                lower_bound: Some(s.nodes[0].lb),
                upper_bound: Some(s.nodes[0].ub),
                iterations: trials,
                vectors: s.alphas.live.len(),
            });
        }
    }
    // The returned policy keeps only vectors that are the best somewhere in the tree.
    // The final pruning may run a little past the limit: 2% of it, at least 0.1 s.
    let grace = params
        .budget
        .time_limit_s
        .map_or(0.0, |t| (0.02 * t).max(0.1));
    s.prune_alphas(grace);
    let time_s = clock.elapsed_s();
    let (lb, ub) = (s.nodes[0].lb, s.nodes[0].ub);
    trace.push(TracePoint {
        time_s,
        lower_bound: Some(lb),
        upper_bound: Some(ub),
        iterations: trials,
        vectors: s.alphas.live.len(),
    });
    let stats = SarsopStats {
        backups: s.backups,
        beliefs: s.nodes.len(),
        points: s.points.live.len(),
    };
    Ok((
        PomdpSolution {
            solver: "sarsop",
            policy: s.policy(),
            lower_bound: Some(lb),
            upper_bound: Some(ub),
            iterations: trials,
            converged,
            trace,
            time_s,
        },
        stats,
    ))
}
