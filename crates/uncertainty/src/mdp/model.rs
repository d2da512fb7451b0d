//! The explicit MDP model.

use crate::error::{Result, UncertaintyError};
use crate::sparse::SparseMatrix;

/// One transition of an explicit MDP: doing `action` in `from` leads to `to` with
/// `probability` and earns `reward`.
#[derive(Clone, Debug, PartialEq)]
pub struct Transition {
    /// The state the action is taken in.
    pub from: usize,
    /// The action.
    pub action: usize,
    /// The next state.
    pub to: usize,
    /// `T(from, action, to)`.
    pub probability: f64,
    /// `R(from, action, to)`.
    pub reward: f64,
}

/// An explicit, finite MDP ⟨S, A, T, R, γ⟩ with sparse transitions.
///
/// An action is *available* in a state when its transition row there is not empty; a
/// state with no available action is *terminal*: its value is zero and the episode ends.
/// Rewards `R(s, a, s')` are kept as their expectation `R(s, a) = Σ_{s'} T(s, a, s')
/// R(s, a, s')`, which is all that values and policies depend on.
///
/// # Invariants
/// Every non-empty transition row sums to one; the discount is in (0, 1].
#[derive(Clone, Debug)]
pub struct Mdp {
    states: Vec<String>,
    actions: Vec<String>,
    transitions: Vec<SparseMatrix>,
    rewards: Vec<Vec<f64>>,
    terminal: Vec<bool>,
    discount: f64,
}

/// The tolerance on a transition row's sum.
pub const ROW_TOLERANCE: f64 = 1e-6;

impl Mdp {
    /// An MDP from named states and actions and a list of transitions. Entries for the
    /// same `(from, action, to)` add up.
    ///
    /// # Errors
    /// An index out of range, a probability outside [0, 1], a row that does not sum to
    /// one, or a discount outside (0, 1].
    pub fn new(
        states: Vec<String>,
        actions: Vec<String>,
        transitions: &[Transition],
        discount: f64,
    ) -> Result<Self> {
        let (ns, na) = (states.len(), actions.len());
        if ns == 0 || na == 0 {
            return Err(UncertaintyError::InvalidModel(
                "an MDP needs at least one state and one action".into(),
            ));
        }
        if !(discount > 0.0 && discount <= 1.0) {
            return Err(UncertaintyError::InvalidModel(format!(
                "discount {discount} is not in (0, 1]"
            )));
        }
        let mut rows: Vec<Vec<(u32, f64)>> = vec![Vec::new(); ns * na];
        let mut rewards = vec![vec![0.0; ns]; na];
        for (i, t) in transitions.iter().enumerate() {
            if t.from >= ns || t.to >= ns || t.action >= na {
                return Err(UncertaintyError::InvalidModel(format!(
                    "transition {i}: index out of range"
                )));
            }
            if !(0.0..=1.0).contains(&t.probability) {
                return Err(UncertaintyError::InvalidModel(format!(
                    "transition {i}: probability {} is not in [0, 1]",
                    t.probability
                )));
            }
            if !t.reward.is_finite() {
                return Err(UncertaintyError::InvalidModel(format!(
                    "transition {i}: reward {} is not finite",
                    t.reward
                )));
            }
            rows[t.action * ns + t.from].push((t.to as u32, t.probability));
            rewards[t.action][t.from] += t.probability * t.reward;
        }
        for a in 0..na {
            for s in 0..ns {
                let sum: f64 = rows[a * ns + s].iter().fold(0.0, |acc, e| acc + e.1);
                if sum != 0.0 && (sum - 1.0).abs() > ROW_TOLERANCE {
                    return Err(UncertaintyError::InvalidModel(format!(
                        "the transitions of action `{}` in state `{}` sum to {sum} instead of 1",
                        actions[a], states[s]
                    )));
                }
            }
        }
        let mut it = rows.into_iter();
        let transitions: Vec<SparseMatrix> = (0..na)
            .map(|_| SparseMatrix::from_rows(ns, it.by_ref().take(ns)))
            .collect();
        let terminal = (0..ns)
            .map(|s| (0..na).all(|a| transitions[a].row(s).0.is_empty()))
            .collect();
        Ok(Mdp {
            states,
            actions,
            transitions,
            rewards,
            terminal,
            discount,
        })
    }

    /// Builds from checked parts (the POMDP's underlying MDP).
    pub(crate) fn from_parts(
        states: Vec<String>,
        actions: Vec<String>,
        transitions: Vec<SparseMatrix>,
        rewards: Vec<Vec<f64>>,
        discount: f64,
    ) -> Self {
        let ns = states.len();
        let terminal = (0..ns)
            .map(|s| transitions.iter().all(|t| t.row(s).0.is_empty()))
            .collect();
        Mdp {
            states,
            actions,
            transitions,
            rewards,
            terminal,
            discount,
        }
    }

    /// Number of states.
    pub fn num_states(&self) -> usize {
        self.states.len()
    }
    /// Number of actions.
    pub fn num_actions(&self) -> usize {
        self.actions.len()
    }
    /// State names.
    pub fn state_names(&self) -> &[String] {
        &self.states
    }
    /// Action names.
    pub fn action_names(&self) -> &[String] {
        &self.actions
    }
    /// The discount γ.
    pub fn discount(&self) -> f64 {
        self.discount
    }
    /// `T(·, a, ·)`.
    #[inline]
    pub fn transition_table(&self, a: usize) -> &SparseMatrix {
        &self.transitions[a]
    }
    /// The expected reward `R(s, a)`.
    #[inline]
    pub fn reward(&self, s: usize, a: usize) -> f64 {
        self.rewards[a][s]
    }
    /// Whether `a` can be done in `s`.
    #[inline]
    pub fn is_available(&self, s: usize, a: usize) -> bool {
        !self.transitions[a].row(s).0.is_empty()
    }
    /// Whether `s` is terminal (no action available).
    #[inline]
    pub fn is_terminal(&self, s: usize) -> bool {
        self.terminal[s]
    }

    /// `Q(s, a) = R(s, a) + γ Σ_{s'} T(s, a, s') V(s')`.
    #[inline]
    pub fn q_value(&self, s: usize, a: usize, values: &[f64]) -> f64 {
        let (idx, val) = self.transitions[a].row(s);
        let mut future = 0.0;
        for (&s2, &p) in idx.iter().zip(val) {
            future += p * values[s2 as usize];
        }
        self.rewards[a][s] + self.discount * future
    }

    /// The Bellman backup at `s`: `(max_a Q(s, a), argmax)` over the available actions,
    /// ties to the lowest action index; `(0, None)` at a terminal state.
    pub fn backup(&self, s: usize, values: &[f64]) -> (f64, Option<usize>) {
        let mut best = (f64::NEG_INFINITY, None);
        for a in 0..self.num_actions() {
            if self.is_available(s, a) {
                let q = self.q_value(s, a, values);
                if q > best.0 {
                    best = (q, Some(a));
                }
            }
        }
        if best.1.is_none() { (0.0, None) } else { best }
    }

    /// The greedy policy with respect to `values` (`None` at terminal states).
    /// States are independent, so they run in parallel on rayon's current pool (the
    /// result does not depend on the number of threads).
    pub fn greedy_policy(&self, values: &[f64]) -> Vec<Option<usize>> {
        use rayon::prelude::*;
        (0..self.num_states())
            .into_par_iter()
            .with_min_len(crate::mdp::value_iteration::STATES_PER_TASK)
            .map(|s| self.backup(s, values).1)
            .collect()
    }
}
