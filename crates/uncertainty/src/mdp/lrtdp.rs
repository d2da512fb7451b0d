//! Labelled real-time dynamic programming for goal-directed problems too large to
//! enumerate.

use rand::{Rng, RngExt};
use std::collections::HashMap;
use std::hash::Hash;

/// A stochastic shortest-path problem given implicitly: states are generated on demand
/// from the initial state, so only the states a solver visits are ever built.
///
/// Costs are positive; the goal states end the episode at no further cost. The
/// heuristic must be *admissible* (never above the optimal cost-to-go) for LRTDP's
/// optimality guarantee.
pub trait ShortestPathProblem {
    /// A state (hashable, so visited states can be recognised).
    type State: Clone + Eq + Hash;
    /// Where every trial starts.
    fn initial_state(&self) -> Self::State;
    /// Whether `s` is a goal.
    fn is_goal(&self, s: &Self::State) -> bool;
    /// Actions in `s` are `0..num_actions(s)`.
    fn num_actions(&self, s: &Self::State) -> usize;
    /// The outcomes `(next state, probability)` of doing `a` in `s`, written into `out`
    /// (cleared first).
    fn outcomes(&self, s: &Self::State, a: usize, out: &mut Vec<(Self::State, f64)>);
    /// The cost of doing `a` in `s` (positive).
    fn cost(&self, s: &Self::State, a: usize) -> f64;
    /// A lower bound on the optimal cost from `s` to a goal; 0 is always admissible.
    fn heuristic(&self, _s: &Self::State) -> f64 {
        0.0
    }
}

/// Parameters of [`lrtdp`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LrtdpParams {
    /// A state is labelled solved when every state its greedy policy can reach has a
    /// Bellman residual below this.
    pub epsilon: f64,
    /// Upper limit on trials.
    pub max_trials: usize,
    /// A trial that gets this deep without meeting a solved state is cut short (guards
    /// against dead ends, where no goal can be reached).
    pub max_depth: usize,
}

impl Default for LrtdpParams {
    fn default() -> Self {
        LrtdpParams {
            epsilon: 1e-6,
            max_trials: 1_000_000,
            max_depth: 100_000,
        }
    }
}

/// What [`lrtdp`] found: the cost-to-go of every state it touched and whether the initial
/// state is solved.
#[derive(Clone, Debug)]
pub struct LrtdpSolution<S> {
    /// Every state the search generated, in the order it met them (the initial state first).
    pub states: Vec<S>,
    /// Their cost-to-go estimates (lower bounds when the heuristic is admissible).
    pub costs: Vec<f64>,
    /// Their greedy action (`None` for goals and for states never expanded).
    pub actions: Vec<Option<usize>>,
    /// Which states are labelled solved.
    pub solved: Vec<bool>,
    /// Trials run.
    pub trials: usize,
    /// States whose successors were generated.
    pub expanded: usize,
    index: HashMap<S, usize>,
}

impl<S: Clone + Eq + Hash> LrtdpSolution<S> {
    /// The expected cost from the initial state.
    pub fn initial_cost(&self) -> f64 {
        self.costs[0]
    }
    /// Whether the initial state is labelled solved (the search converged).
    pub fn converged(&self) -> bool {
        self.solved[0]
    }
    /// The cost-to-go of `s`, if the search met it.
    pub fn cost_of(&self, s: &S) -> Option<f64> {
        self.index.get(s).map(|&i| self.costs[i])
    }
    /// The greedy action at `s`, if the search expanded it.
    pub fn action_of(&self, s: &S) -> Option<usize> {
        self.index.get(s).and_then(|&i| self.actions[i])
    }
}

/// One action's cost and its outcomes `(state id, probability)`.
type ActionOutcomes = (f64, Vec<(u32, f64)>);

struct Search<'p, P: ShortestPathProblem> {
    problem: &'p P,
    states: Vec<P::State>,
    index: HashMap<P::State, usize>,
    value: Vec<f64>,
    solved: Vec<bool>,
    goal: Vec<bool>,
    /// Per expanded state: per action, its outcomes `(state id, probability)` and cost.
    succ: Vec<Option<Vec<ActionOutcomes>>>,
    scratch: Vec<(P::State, f64)>,
    expanded: usize,
}

impl<P: ShortestPathProblem> Search<'_, P> {
    fn id(&mut self, s: &P::State) -> usize {
        if let Some(&i) = self.index.get(s) {
            return i;
        }
        let i = self.states.len();
        let goal = self.problem.is_goal(s);
        self.states.push(s.clone());
        self.index.insert(s.clone(), i);
        self.value
            .push(if goal { 0.0 } else { self.problem.heuristic(s) });
        self.solved.push(goal);
        self.goal.push(goal);
        self.succ.push(None);
        i
    }

    fn expand(&mut self, i: usize) {
        if self.succ[i].is_some() {
            return;
        }
        self.expanded += 1;
        let s = self.states[i].clone();
        let mut per_action = Vec::new();
        for a in 0..self.problem.num_actions(&s) {
            let mut out = std::mem::take(&mut self.scratch);
            self.problem.outcomes(&s, a, &mut out);
            let cost = self.problem.cost(&s, a);
            let mut list = Vec::with_capacity(out.len());
            for (n, p) in out.drain(..) {
                let j = self.id(&n);
                list.push((j as u32, p));
            }
            self.scratch = out;
            per_action.push((cost, list));
        }
        self.succ[i] = Some(per_action);
    }

    /// `(min_a Q(s, a), argmin)`; a state without actions is a dead end of infinite cost.
    fn greedy(&mut self, i: usize) -> (f64, Option<usize>) {
        self.expand(i);
        let mut best = (f64::INFINITY, None);
        for (a, (cost, list)) in self.succ[i].as_ref().unwrap().iter().enumerate() {
            let q = cost
                + list
                    .iter()
                    .map(|&(j, p)| p * self.value[j as usize])
                    .sum::<f64>();
            if q < best.0 {
                best = (q, Some(a));
            }
        }
        best
    }

    fn residual(&mut self, i: usize) -> f64 {
        let (q, _) = self.greedy(i);
        (q - self.value[i]).abs()
    }

    fn check_solved(&mut self, i: usize, epsilon: f64) -> bool {
        let mut rv = true;
        let mut open = vec![i];
        let mut closed = Vec::new();
        let mut seen: HashMap<usize, ()> = HashMap::new();
        seen.insert(i, ());
        while let Some(s) = open.pop() {
            closed.push(s);
            if self.residual(s) > epsilon {
                rv = false;
                continue;
            }
            let (_, a) = self.greedy(s);
            let Some(a) = a else { continue };
            let list = self.succ[s].as_ref().unwrap()[a].1.clone();
            for (j, _) in list {
                let j = j as usize;
                if !self.solved[j] && seen.insert(j, ()).is_none() {
                    open.push(j);
                }
            }
        }
        if rv {
            for &s in &closed {
                self.solved[s] = true;
            }
        } else {
            while let Some(s) = closed.pop() {
                let (q, _) = self.greedy(s);
                self.value[s] = q;
            }
        }
        rv
    }
}

/// Labelled RTDP: repeated greedy trials from the initial state, sampling outcomes, with
/// Bellman updates along the way; states whose greedy envelope has converged are
/// labelled solved and never revisited, and the search stops when the initial state is
/// solved.
///
/// # Guarantees
/// With an admissible heuristic and a goal reachable from every state the greedy policy
/// can reach, terminates with costs within ε-consistency of optimal on the states the
/// optimal policy reaches, having generated only the states relevant to the initial one
/// (often a small part of the state space). Reproducible: outcomes are sampled from `rng`.
///
/// # Complexity
/// Each trial costs `O(depth · |A| · branching)`; the number of trials depends on the
/// heuristic's quality.
///
/// # References
/// Barto, Bradtke & Singh, *Artificial Intelligence* 72 (1995) (RTDP); Bonet & Geffner,
/// ICAPS 2003 (labelling).
pub fn lrtdp<P: ShortestPathProblem, R: Rng + ?Sized>(
    problem: &P,
    params: &LrtdpParams,
    rng: &mut R,
) -> LrtdpSolution<P::State> {
    let mut search = Search {
        problem,
        states: Vec::new(),
        index: HashMap::new(),
        value: Vec::new(),
        solved: Vec::new(),
        goal: Vec::new(),
        succ: Vec::new(),
        scratch: Vec::new(),
        expanded: 0,
    };
    let s0 = problem.initial_state();
    search.id(&s0);
    let mut trials = 0;
    while !search.solved[0] && trials < params.max_trials {
        trials += 1;
        let mut visited = Vec::new();
        let mut s = 0usize;
        while !search.solved[s] && visited.len() < params.max_depth {
            visited.push(s);
            let (q, a) = search.greedy(s);
            search.value[s] = q;
            let Some(a) = a else { break };
            let list = &search.succ[s].as_ref().unwrap()[a].1;
            let mut u: f64 = rng.random();
            let mut next = list.last().map_or(s, |e| e.0 as usize);
            for &(j, p) in list {
                if u < p {
                    next = j as usize;
                    break;
                }
                u -= p;
            }
            s = next;
        }
        while let Some(s) = visited.pop() {
            if !search.check_solved(s, params.epsilon) {
                break;
            }
        }
    }
    let n = search.states.len();
    let mut actions = vec![None; n];
    for (i, action) in actions.iter_mut().enumerate() {
        if !search.goal[i] && search.succ[i].is_some() {
            *action = search.greedy(i).1;
        }
    }
    LrtdpSolution {
        states: search.states,
        costs: search.value,
        actions,
        solved: search.solved,
        trials,
        expanded: search.expanded,
        index: search.index,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mdp::{GridWorld, ValueIterationParams, value_iteration};

    /// A 30×30 maze with slip 0.8 and unit move costs; the goal in the far corner.
    fn maze() -> GridWorld {
        let mut rows: Vec<String> = Vec::new();
        for r in 0..30 {
            let mut row = String::new();
            for c in 0..30 {
                let wall = (r % 6 == 3 && c % 10 != 7) || (c % 8 == 5 && r % 10 == 1);
                row.push(if r == 29 && c == 0 {
                    'S'
                } else if r == 0 && c == 29 {
                    'G'
                } else if wall {
                    '#'
                } else {
                    '.'
                });
            }
            rows.push(row);
        }
        let refs: Vec<&str> = rows.iter().map(|s| s.as_str()).collect();
        GridWorld::from_rows(&refs, &[('G', 0.0)], 0.8, -1.0, 1.0).unwrap()
    }

    #[test]
    fn lrtdp_matches_value_iteration_on_a_maze_and_visits_fewer_states() {
        let grid = maze();
        let g = grid.to_mdp();
        let vi = value_iteration(
            &g.mdp,
            &ValueIterationParams {
                epsilon: 1e-10,
                ..Default::default()
            },
        );
        let start = grid.initial_state();
        let want = -vi.values[g.state_of_cell[start].unwrap()];
        let mut rng = piano_cspace::seeded_rng(1);
        let sol = lrtdp(
            &grid,
            &LrtdpParams {
                epsilon: 1e-8,
                ..Default::default()
            },
            &mut rng,
        );
        assert!(sol.converged());
        assert!(
            (sol.initial_cost() - want).abs() < 1e-5,
            "LRTDP {} vs VI {want}",
            sol.initial_cost()
        );
        assert!(
            sol.expanded < g.mdp.num_states(),
            "expanded {} of {}",
            sol.expanded,
            g.mdp.num_states()
        );
        // Same seed, same search.
        let mut rng = piano_cspace::seeded_rng(1);
        let again = lrtdp(
            &grid,
            &LrtdpParams {
                epsilon: 1e-8,
                ..Default::default()
            },
            &mut rng,
        );
        assert_eq!(again.trials, sol.trials);
        assert_eq!(again.initial_cost(), sol.initial_cost());
        // The greedy action at the start is one of value iteration's optimal ones.
        let a = sol.action_of(&start).unwrap();
        let s = g.state_of_cell[start].unwrap();
        let q = g.mdp.q_value(s, a, &vi.values);
        assert!((q - vi.values[s]).abs() < 1e-5);
    }
}
