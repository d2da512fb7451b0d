//! POMCP: online Monte-Carlo tree search over histories, with particle beliefs.

use crate::pomdp::bounds::{BoundParams, blind_vectors, qmdp_vectors};
use crate::pomdp::simulate::{Controller, sample_row};
use crate::pomdp::{Belief, BeliefUpdater, Pomdp};
use piano_termination::Stopwatch;
use rand::{Rng, RngExt};

/// Parameters of [`Pomcp`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PomcpParams {
    /// Simulations (tree descents) per decision.
    pub simulations: usize,
    /// Optional wall-clock cap per decision; the simulation count stays the budget that
    /// tests and reproducible runs rely on.
    pub time_per_move_s: Option<f64>,
    /// UCB1 exploration constant c; `None` takes the model's reward range
    /// `max R − min R`, as Silver & Veness do.
    pub exploration: Option<f64>,
    /// A simulation stops once `γ^depth` falls below this.
    pub horizon_epsilon: f64,
    /// A simulation never goes deeper than this.
    pub max_depth: usize,
    /// Particles drawn from the initial belief at the root.
    pub particles: usize,
    /// After a real step the new root keeps the particles its simulations left there;
    /// when they are fewer than this, more are made by rejection sampling (and, failing
    /// that, drawn from the exact belief, which the controller tracks alongside).
    pub min_particles: usize,
    /// How leaves are valued.
    pub rollout: Rollout,
}

/// How POMCP values a new leaf.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Rollout {
    /// A rollout with uniformly random actions to the horizon (Silver & Veness's default).
    Uniform,
    /// The value of the best blind policy: the action `a*` whose "always do `a*`" value is
    /// the highest at the current (root) belief is fixed for the decision, and a leaf
    /// reached in state `s` is valued `α_{a*}(s)`, the exact expected return of repeating
    /// `a*` from `s` (the blind lower-bound vectors). No domain knowledge and no rollout
    /// noise; unlike uniform rollouts it does not drown Tiger's leaves in the cost of
    /// random door openings.
    Blind,
    /// The value of the fully observable MDP's optimal policy from the leaf's state,
    /// `V_MDP(s) = max_a Q_MDP(s, a)` (the QMDP vectors): a rollout with the MDP policy,
    /// as POMDPs.jl's `FORollout`, computed exactly. Optimistic: it assumes the state
    /// becomes known.
    Mdp,
}

impl Default for PomcpParams {
    fn default() -> Self {
        PomcpParams {
            simulations: 1000,
            time_per_move_s: None,
            exploration: None,
            horizon_epsilon: 0.01,
            max_depth: 100,
            particles: 1000,
            min_particles: 100,
            rollout: Rollout::Blind,
        }
    }
}

struct ActionNode {
    visits: u32,
    value: f64,
    children: Vec<(u32, u32)>,
}

struct HistoryNode {
    visits: u32,
    particles: Vec<u32>,
    actions: Vec<ActionNode>,
}

/// The POMCP controller (Silver & Veness 2010).
///
/// Each decision runs [`PomcpParams::simulations`] simulations from the root history: a
/// state is drawn from the root's particles, actions are chosen by UCB1 inside the tree,
/// one new history node is added per simulation and valued by a uniformly random
/// rollout, and the return is backed up as a running mean. The action with the best
/// mean is taken; the subtree of the action and observation that follow becomes the new
/// root, whose particles are the states earlier simulations passed through it.
///
/// # Guarantees
/// Converges to the optimal action as the simulations per decision grow (UCT's
/// consistency, Kocsis & Szepesvári 2006, on the belief MDP). Reproducible: all
/// randomness comes from the `rng` given to [`Controller::act`] (unless a time cap cuts
/// the simulations short).
///
/// # Complexity
/// `O(simulations × depth)` model steps per decision; memory grows by at most one node
/// per simulation.
///
/// # References
/// Silver & Veness, *Monte-Carlo Planning in Large POMDPs*, NIPS 2010; Kocsis &
/// Szepesvári, *Bandit Based Monte-Carlo Planning*, ECML 2006.
pub struct Pomcp<'p> {
    pomdp: &'p Pomdp,
    params: PomcpParams,
    c: f64,
    nodes: Vec<HistoryNode>,
    root: u32,
    belief: Belief,
    updater: BeliefUpdater,
    pending: Option<(u32, usize, usize)>,
    blind: Vec<Vec<f64>>,
    blind_action: usize,
    mdp: Vec<f64>,
    depth_limit: usize,
    /// Simulations run in the last decision.
    pub last_simulations: usize,
}

impl<'p> Pomcp<'p> {
    /// A controller for `pomdp`.
    pub fn new(pomdp: &'p Pomdp, params: PomcpParams) -> Self {
        let (lo, hi) = pomdp.reward_range();
        let c = params.exploration.unwrap_or((hi - lo).max(1e-9));
        let bound = BoundParams {
            tolerance: 1e-6,
            max_iterations: 100_000,
        };
        let (blind, mdp) = match params.rollout {
            Rollout::Blind if pomdp.discount() < 1.0 => {
                (blind_vectors(pomdp, &bound).vectors, Vec::new())
            }
            Rollout::Mdp if pomdp.discount() < 1.0 => {
                let q = qmdp_vectors(pomdp, &bound).vectors;
                let v = (0..pomdp.num_states())
                    .map(|s| q.iter().map(|qa| qa[s]).fold(f64::NEG_INFINITY, f64::max))
                    .collect();
                (Vec::new(), v)
            }
            _ => (Vec::new(), Vec::new()),
        };
        let gamma = pomdp.discount();
        let mut depth_limit = 0;
        while depth_limit < params.max_depth
            && gamma.powi(depth_limit as i32) >= params.horizon_epsilon
        {
            depth_limit += 1;
        }
        let mut p = Pomcp {
            depth_limit,
            mdp,
            blind,
            blind_action: 0,
            pomdp,
            params,
            c,
            nodes: Vec::new(),
            root: 0,
            belief: pomdp.initial_belief().clone(),
            updater: BeliefUpdater::new(pomdp),
            pending: None,
            last_simulations: 0,
        };
        p.reset(pomdp);
        p
    }

    fn new_node(&mut self) -> u32 {
        self.nodes.push(HistoryNode {
            visits: 0,
            particles: Vec::new(),
            actions: Vec::new(),
        });
        (self.nodes.len() - 1) as u32
    }

    /// One generative step: next state (None when terminal) and observation.
    fn step<R: Rng + ?Sized>(&self, s: usize, a: usize, rng: &mut R) -> Option<(usize, usize)> {
        let (idx, val) = self.pomdp.transition_table(a).row(s);
        let s2 = sample_row(idx, val, rng)?;
        let (oidx, oval) = self.pomdp.observation_table(a).row(s2);
        let o = sample_row(oidx, oval, rng)?;
        Some((s2, o))
    }

    fn rollout<R: Rng + ?Sized>(&self, mut s: usize, depth: usize, rng: &mut R) -> f64 {
        if !self.blind.is_empty() {
            return self.blind[self.blind_action][s];
        }
        if !self.mdp.is_empty() {
            return self.mdp[s];
        }
        let gamma = self.pomdp.discount();
        let mut total = 0.0;
        let mut discount = 1.0;
        let mut d = depth;
        while d < self.depth_limit {
            let a = rng.random_range(0..self.pomdp.num_actions());
            total += discount * self.pomdp.reward(s, a);
            discount *= gamma;
            match self.step(s, a, rng) {
                Some((s2, _)) => s = s2,
                None => break,
            }
            d += 1;
        }
        total
    }

    /// Records `s` as a particle of `h` when `h` is a child of the root (the only nodes
    /// that can become the next root), keeping at most [`PomcpParams::particles`] by
    /// reservoir sampling.
    fn add_particle<R: Rng + ?Sized>(&mut self, h: u32, depth: usize, s: usize, rng: &mut R) {
        if depth != 1 {
            return;
        }
        let cap = self.params.particles.max(1);
        let node = &mut self.nodes[h as usize];
        if node.particles.len() < cap {
            node.particles.push(s as u32);
        } else {
            let k = rng.random_range(0..node.visits as usize + 1);
            if k < cap {
                node.particles[k] = s as u32;
            }
        }
    }

    fn simulate<R: Rng + ?Sized>(&mut self, s: usize, h: u32, depth: usize, rng: &mut R) -> f64 {
        if depth >= self.depth_limit {
            return 0.0;
        }
        let na = self.pomdp.num_actions();
        if self.nodes[h as usize].actions.is_empty() {
            self.nodes[h as usize].actions = (0..na)
                .map(|_| ActionNode {
                    visits: 0,
                    value: 0.0,
                    children: Vec::new(),
                })
                .collect();
            self.add_particle(h, depth, s, rng);
            self.nodes[h as usize].visits += 1;
            return self.rollout(s, depth, rng);
        }
        let node = &self.nodes[h as usize];
        let log_n = (node.visits.max(1) as f64).ln();
        let mut a = 0;
        let mut best = f64::NEG_INFINITY;
        for (i, an) in node.actions.iter().enumerate() {
            let u = if an.visits == 0 {
                f64::INFINITY
            } else {
                an.value + self.c * (log_n / an.visits as f64).sqrt()
            };
            if u > best {
                best = u;
                a = i;
            }
        }
        let r = self.pomdp.reward(s, a);
        let ret = match self.step(s, a, rng) {
            None => r,
            Some((s2, o)) => {
                let child = match self.nodes[h as usize].actions[a]
                    .children
                    .iter()
                    .find(|c| c.0 as usize == o)
                {
                    Some(&(_, c)) => c,
                    None => {
                        let c = self.new_node();
                        self.nodes[h as usize].actions[a]
                            .children
                            .push((o as u32, c));
                        c
                    }
                };
                r + self.pomdp.discount() * self.simulate(s2, child, depth + 1, rng)
            }
        };
        self.add_particle(h, depth, s, rng);
        let node = &mut self.nodes[h as usize];
        node.visits += 1;
        let an = &mut node.actions[a];
        an.visits += 1;
        an.value += (ret - an.value) / an.visits as f64;
        ret
    }

    /// Makes sure the root has particles: the initial draw, or reinvigoration after a step.
    fn prepare_root<R: Rng + ?Sized>(&mut self, rng: &mut R) {
        let pending = self.pending.take();
        let root = self.root as usize;
        if self.nodes[root].particles.len() >= self.params.min_particles.max(1) {
            return;
        }
        if let Some((old_root, a, o)) = pending {
            let source = std::mem::take(&mut self.nodes[old_root as usize].particles);
            if !source.is_empty() {
                let need = self.params.min_particles.max(1);
                let mut tries = 0;
                while self.nodes[root].particles.len() < need && tries < 20 * need {
                    tries += 1;
                    let s = source[rng.random_range(0..source.len())] as usize;
                    if let Some((s2, o2)) = self.step(s, a, rng)
                        && o2 == o
                    {
                        self.nodes[root].particles.push(s2 as u32);
                    }
                }
            }
        }
        let need = if self.nodes[root].particles.is_empty() {
            self.params.particles
        } else {
            self.params.min_particles
        };
        while self.nodes[root].particles.len() < need.max(1) && self.belief.support_len() > 0 {
            let s = self.belief.sample_state(rng);
            self.nodes[root].particles.push(s as u32);
        }
    }

    /// The mean return of each action at the root after the last decision (`None` for
    /// actions never tried).
    pub fn root_values(&self) -> Vec<Option<f64>> {
        self.nodes[self.root as usize]
            .actions
            .iter()
            .map(|a| (a.visits > 0).then_some(a.value))
            .collect()
    }
}

impl Controller for Pomcp<'_> {
    fn reset(&mut self, pomdp: &Pomdp) {
        self.nodes.clear();
        self.root = self.new_node();
        self.belief = pomdp.initial_belief().clone();
        self.pending = None;
    }

    fn act<R: Rng + ?Sized>(&mut self, _pomdp: &Pomdp, rng: &mut R) -> usize {
        self.prepare_root(rng);
        if !self.blind.is_empty() {
            let b = &self.belief;
            self.blind_action = (0..self.blind.len())
                .max_by(|&x, &y| b.dot(&self.blind[x]).total_cmp(&b.dot(&self.blind[y])))
                .unwrap_or(0);
        }
        let watch = Stopwatch::start();
        let root = self.root;
        let mut n = 0;
        while n < self.params.simulations {
            if let Some(t) = self.params.time_per_move_s
                && watch.elapsed_s() >= t
            {
                break;
            }
            let parts = &self.nodes[root as usize].particles;
            if parts.is_empty() {
                break;
            }
            let s = parts[rng.random_range(0..parts.len())] as usize;
            self.simulate(s, root, 0, rng);
            n += 1;
        }
        self.last_simulations = n;
        let node = &self.nodes[root as usize];
        let mut best = (f64::NEG_INFINITY, 0);
        for (a, an) in node.actions.iter().enumerate() {
            if an.visits > 0 && an.value > best.0 {
                best = (an.value, a);
            }
        }
        best.1
    }

    fn observe(&mut self, pomdp: &Pomdp, action: usize, observation: usize) {
        if let Some((b, _)) = self
            .updater
            .update(pomdp, &self.belief, action, observation)
        {
            self.belief = b;
        }
        let old = self.root;
        let child = self.nodes[old as usize].actions.get(action).and_then(|an| {
            an.children
                .iter()
                .find(|c| c.0 as usize == observation)
                .map(|c| c.1)
        });
        self.root = match child {
            Some(c) => c,
            None => self.new_node(),
        };
        self.pending = Some((old, action, observation));
    }
}
