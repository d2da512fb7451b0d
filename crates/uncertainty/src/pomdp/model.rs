//! The POMDP model: sparse transition and observation tables, expected rewards, discount
//! and initial belief; built by the `.pomdp` reader or by [`PomdpBuilder`].

use crate::error::{Position, Result, UncertaintyError};
use crate::mdp::Mdp;
use crate::pomdp::Belief;
use crate::sparse::SparseMatrix;

/// How probability rows are checked when a model is built.
///
/// Every transition row `T(s, a, ·)`, observation row `O(a, s', ·)` and the start
/// distribution must sum to one. A row within `tolerance` of one is rescaled to sum to
/// exactly one (the standard files print probabilities with six digits, so `0.333333`
/// three times is accepted). A row further off is an error naming the row, unless
/// `repair_rows` is set: then rows with a positive sum are rescaled, and a transition row
/// that sums to zero (no entry gives it any probability, as for the goal state of
/// `mini-hall2`) makes that state *terminal* under that action: the episode ends there and
/// no reward follows. Observation rows and the start distribution that sum to zero are
/// errors even when repairing, because no rescaling gives them a meaning.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ModelOptions {
    /// Largest accepted `|sum − 1|` of a row before it is an error (or repaired).
    pub tolerance: f64,
    /// Rescale rows that are off, and treat empty transition rows as terminal.
    pub repair_rows: bool,
    /// Accept a file that declares no observations (an MDP in Cassandra's format).
    pub allow_no_observations: bool,
}

impl Default for ModelOptions {
    fn default() -> Self {
        ModelOptions {
            tolerance: 1e-4,
            repair_rows: false,
            allow_no_observations: false,
        }
    }
}

/// A discrete POMDP ⟨S, A, Ω, T, O, R, γ, b₀⟩ with sparse tables.
///
/// `T(s, a, s')` is [`transition_table`](Pomdp::transition_table)`(a)` row `s`;
/// `O(a, s', o)` is [`observation_table`](Pomdp::observation_table)`(a)` row `s'`;
/// `R(s, a)` is the expected immediate reward of doing `a` in `s` (the file's
/// `R(a, s, s', o)` averaged over `s'` and `o`, which is all that values and policies
/// depend on). Costs (`values: cost`) are stored as negative rewards, so every solver
/// maximises.
///
/// # Invariants
/// Every transition row sums to one, or to zero for a terminal (state, action) pair when
/// rows were repaired; every observation row of a state reachable under its action sums
/// to one; the initial belief is a distribution.
#[derive(Clone, Debug)]
pub struct Pomdp {
    states: Vec<String>,
    actions: Vec<String>,
    observations: Vec<String>,
    discount: f64,
    initial: Belief,
    transitions: Vec<SparseMatrix>,
    observation_tables: Vec<SparseMatrix>,
    rewards: Vec<Vec<f64>>,
    terminal_rows: usize,
    costs: bool,
}

impl Pomdp {
    /// Number of states.
    pub fn num_states(&self) -> usize {
        self.states.len()
    }
    /// Number of actions.
    pub fn num_actions(&self) -> usize {
        self.actions.len()
    }
    /// Number of observations.
    pub fn num_observations(&self) -> usize {
        self.observations.len()
    }
    /// State names (`"0"`, `"1"`, … when the file gave a count).
    pub fn state_names(&self) -> &[String] {
        &self.states
    }
    /// Action names.
    pub fn action_names(&self) -> &[String] {
        &self.actions
    }
    /// Observation names.
    pub fn observation_names(&self) -> &[String] {
        &self.observations
    }
    /// The discount factor γ.
    pub fn discount(&self) -> f64 {
        self.discount
    }
    /// The initial belief b₀.
    pub fn initial_belief(&self) -> &Belief {
        &self.initial
    }
    /// `T(·, a, ·)`: row `s` holds the distribution over next states.
    #[inline]
    pub fn transition_table(&self, a: usize) -> &SparseMatrix {
        &self.transitions[a]
    }
    /// `O(a, ·, ·)`: row `s'` holds the distribution over observations after reaching `s'`.
    #[inline]
    pub fn observation_table(&self, a: usize) -> &SparseMatrix {
        &self.observation_tables[a]
    }
    /// The expected immediate reward `R(s, a)`.
    #[inline]
    pub fn reward(&self, s: usize, a: usize) -> f64 {
        self.rewards[a][s]
    }
    /// `R(·, a)` as a dense vector over states.
    #[inline]
    pub fn rewards(&self, a: usize) -> &[f64] {
        &self.rewards[a]
    }
    /// The smallest and largest `R(s, a)`.
    pub fn reward_range(&self) -> (f64, f64) {
        let mut lo = f64::INFINITY;
        let mut hi = f64::NEG_INFINITY;
        for row in &self.rewards {
            for &r in row {
                lo = lo.min(r);
                hi = hi.max(r);
            }
        }
        (lo, hi)
    }
    /// The number of (state, action) pairs whose transition row is empty (terminal); zero
    /// unless the model was read with `repair_rows`.
    pub fn terminal_rows(&self) -> usize {
        self.terminal_rows
    }
    /// Whether the file declared `values: cost` (the rewards are then the negated costs).
    pub fn was_cost_model(&self) -> bool {
        self.costs
    }
    /// The same model started from another belief.
    ///
    /// # Errors
    /// When `belief` has a state out of range.
    pub fn with_initial_belief(mut self, belief: Belief) -> Result<Self> {
        if belief.iter().any(|(s, _)| s >= self.num_states()) {
            return Err(UncertaintyError::InvalidModel(
                "initial belief names a state out of range".into(),
            ));
        }
        self.initial = belief;
        Ok(self)
    }

    /// The fully observable MDP with the same states, actions, transitions and rewards.
    pub fn to_mdp(&self) -> Mdp {
        Mdp::from_parts(
            self.states.clone(),
            self.actions.clone(),
            self.transitions.clone(),
            self.rewards.clone(),
            self.discount,
        )
    }

    /// Builds the model from validated raw rows; used by the reader and the builder.
    pub(crate) fn from_raw(
        raw: RawPomdp,
        options: &ModelOptions,
        rewards: RewardSource<'_>,
    ) -> Result<Self> {
        let ns = raw.states.len();
        let na = raw.actions.len();
        let no = raw.observations.len();
        let file = raw.file.clone();
        if ns == 0 {
            return Err(UncertaintyError::InvalidModel(format!(
                "{file}: the model has no states"
            )));
        }
        if na == 0 {
            return Err(UncertaintyError::InvalidModel(format!(
                "{file}: the model has no actions"
            )));
        }
        if no == 0 && !options.allow_no_observations {
            return Err(UncertaintyError::InvalidModel(format!(
                "{file}: the model has no observations"
            )));
        }
        if !(raw.discount > 0.0 && raw.discount <= 1.0) {
            return Err(UncertaintyError::InvalidModel(format!(
                "{file}: discount {} is not in (0, 1]",
                raw.discount
            )));
        }
        let mut t_rows = raw.t;
        let mut terminal_rows = 0;
        for a in 0..na {
            for s in 0..ns {
                let k = a * ns + s;
                let sum: f64 = t_rows[k].iter().fold(0.0, |acc, e| acc + e.1);
                if (sum - 1.0).abs() <= options.tolerance {
                    normalise(&mut t_rows[k], sum);
                } else if options.repair_rows {
                    if sum == 0.0 {
                        terminal_rows += 1;
                    } else {
                        normalise(&mut t_rows[k], sum);
                    }
                } else {
                    return Err(UncertaintyError::RowSum {
                        file,
                        position: raw.t_pos[k],
                        row: format!("T: {} : {}", raw.actions[a], raw.states[s]),
                        sum,
                        tolerance: options.tolerance,
                    });
                }
            }
        }
        let mut o_rows = raw.o;
        if no > 0 {
            for a in 0..na {
                for s in 0..ns {
                    let k = a * ns + s;
                    let sum: f64 = o_rows[k].iter().fold(0.0, |acc, e| acc + e.1);
                    if (sum - 1.0).abs() <= options.tolerance || (options.repair_rows && sum > 0.0)
                    {
                        normalise(&mut o_rows[k], sum);
                    } else {
                        return Err(UncertaintyError::RowSum {
                            file,
                            position: raw.o_pos[k],
                            row: format!("O: {} : {}", raw.actions[a], raw.states[s]),
                            sum,
                            tolerance: options.tolerance,
                        });
                    }
                }
            }
        }
        let mut start = match raw.initial {
            Some(b) => b,
            None => (0..ns as u32).map(|s| (s, 1.0 / ns as f64)).collect(),
        };
        let sum: f64 = start.iter().fold(0.0, |acc, e| acc + e.1);
        if (sum - 1.0).abs() <= options.tolerance || (options.repair_rows && sum > 0.0) {
            normalise(&mut start, sum);
        } else {
            return Err(UncertaintyError::RowSum {
                file,
                position: raw.initial_pos,
                row: "start".into(),
                sum,
                tolerance: options.tolerance,
            });
        }
        let initial = Belief::from_pairs(start)?;
        let mut t_iter = t_rows.into_iter();
        let transitions: Vec<SparseMatrix> = (0..na)
            .map(|_| SparseMatrix::from_rows(ns, t_iter.by_ref().take(ns)))
            .collect();
        let mut o_iter = o_rows.into_iter();
        let observation_tables: Vec<SparseMatrix> = (0..na)
            .map(|_| SparseMatrix::from_rows(no.max(1), o_iter.by_ref().take(ns)))
            .collect();
        let mut rewards = match rewards {
            RewardSource::Dense(r) => r,
            RewardSource::Rules(rules) => rules.expected(ns, na, &transitions, &observation_tables),
        };
        if raw.costs {
            for row in &mut rewards {
                for r in row.iter_mut() {
                    *r = -*r;
                }
            }
        }
        Ok(Pomdp {
            states: raw.states,
            actions: raw.actions,
            observations: raw.observations,
            discount: raw.discount,
            initial,
            transitions,
            observation_tables,
            rewards,
            terminal_rows,
            costs: raw.costs,
        })
    }
}

fn normalise(row: &mut Vec<(u32, f64)>, sum: f64) {
    if sum > 0.0 && sum != 1.0 {
        for e in row.iter_mut() {
            e.1 /= sum;
        }
    }
    row.retain(|e| e.1 != 0.0);
}

/// Sets entry `j` of a sorted sparse row (a zero removes it).
pub(crate) fn set_entry(row: &mut Vec<(u32, f64)>, j: u32, v: f64) {
    match row.binary_search_by_key(&j, |e| e.0) {
        Ok(k) => {
            if v == 0.0 {
                row.remove(k);
            } else {
                row[k].1 = v;
            }
        }
        Err(k) => {
            if v != 0.0 {
                row.insert(k, (j, v));
            }
        }
    }
}

/// The rows of a model before checking, as the reader and the builder collect them.
#[derive(Clone, Debug, Default)]
pub(crate) struct RawPomdp {
    pub file: String,
    pub states: Vec<String>,
    pub actions: Vec<String>,
    pub observations: Vec<String>,
    pub discount: f64,
    pub costs: bool,
    pub initial: Option<Vec<(u32, f64)>>,
    pub initial_pos: Option<Position>,
    /// `T(s, a, ·)` at `a * ns + s`, sorted by next state.
    pub t: Vec<Vec<(u32, f64)>>,
    pub t_pos: Vec<Option<Position>>,
    /// `O(a, s', ·)` at `a * ns + s'`, sorted by observation.
    pub o: Vec<Vec<(u32, f64)>>,
    pub o_pos: Vec<Option<Position>>,
}

impl RawPomdp {
    pub(crate) fn allocate(&mut self) {
        let n = self.states.len() * self.actions.len();
        self.t = vec![Vec::new(); n];
        self.t_pos = vec![None; n];
        self.o = vec![Vec::new(); n];
        self.o_pos = vec![None; n];
    }
}

/// Where the expected rewards come from.
pub(crate) enum RewardSource<'a> {
    /// `R[a][s]` given directly.
    Dense(Vec<Vec<f64>>),
    /// The reader's `R:` entries, evaluated against the checked tables.
    Rules(&'a crate::pomdp::cassandra::RewardRules),
}

/// Builds a [`Pomdp`] in code: name the states, actions and observations, set entries,
/// then [`build`](PomdpBuilder::build), which checks every row.
///
/// ```
/// use piano_uncertainty::pomdp::PomdpBuilder;
///
/// // A two-state "is the light on?" model: looking is noisy, switching is certain.
/// let mut b = PomdpBuilder::new(&["off", "on"], &["look", "switch"], &["dark", "bright"], 0.9);
/// for s in 0..2 {
///     b.transition(s, 0, s, 1.0);
///     b.transition(s, 1, 1 - s, 1.0);
///     for a in 0..2 {
///         b.observation(a, s, s, 0.8);
///         b.observation(a, s, 1 - s, 0.2);
///     }
///     b.reward(s, 0, -1.0);
/// }
/// b.reward(1, 1, 5.0);
/// let pomdp = b.build().unwrap();
/// assert_eq!(pomdp.num_states(), 2);
/// assert_eq!(pomdp.reward(1, 1), 5.0);
/// ```
#[derive(Clone, Debug)]
pub struct PomdpBuilder {
    raw: RawPomdp,
    rewards: Vec<Vec<f64>>,
    error: Option<String>,
    /// Row checks applied by [`build`](PomdpBuilder::build).
    pub options: ModelOptions,
}

impl PomdpBuilder {
    /// A builder with the given names and discount; all tables start empty, the initial
    /// belief uniform.
    pub fn new(states: &[&str], actions: &[&str], observations: &[&str], discount: f64) -> Self {
        let mut raw = RawPomdp {
            file: "<builder>".into(),
            states: states.iter().map(|s| s.to_string()).collect(),
            actions: actions.iter().map(|s| s.to_string()).collect(),
            observations: observations.iter().map(|s| s.to_string()).collect(),
            discount,
            ..RawPomdp::default()
        };
        raw.allocate();
        PomdpBuilder {
            rewards: vec![vec![0.0; states.len()]; actions.len()],
            raw,
            error: None,
            options: ModelOptions::default(),
        }
    }

    fn check(&mut self, what: &str, index: usize, len: usize) -> bool {
        if index >= len {
            if self.error.is_none() {
                self.error = Some(format!(
                    "{what} index {index} out of range (there are {len})"
                ));
            }
            false
        } else {
            true
        }
    }

    /// Sets `T(s, a, s') = p`.
    pub fn transition(&mut self, s: usize, a: usize, next: usize, p: f64) -> &mut Self {
        let (ns, na) = (self.raw.states.len(), self.raw.actions.len());
        if self.check("state", s, ns)
            && self.check("action", a, na)
            && self.check("state", next, ns)
        {
            if !(0.0..=1.0).contains(&p) {
                self.error
                    .get_or_insert(format!("T({s}, {a}, {next}) = {p} is not a probability"));
            }
            set_entry(&mut self.raw.t[a * ns + s], next as u32, p);
        }
        self
    }

    /// Sets `O(a, s', o) = p`.
    pub fn observation(&mut self, a: usize, next: usize, o: usize, p: f64) -> &mut Self {
        let (ns, na, no) = (
            self.raw.states.len(),
            self.raw.actions.len(),
            self.raw.observations.len(),
        );
        if self.check("action", a, na)
            && self.check("state", next, ns)
            && self.check("observation", o, no)
        {
            if !(0.0..=1.0).contains(&p) {
                self.error
                    .get_or_insert(format!("O({a}, {next}, {o}) = {p} is not a probability"));
            }
            set_entry(&mut self.raw.o[a * ns + next], o as u32, p);
        }
        self
    }

    /// Sets the expected immediate reward `R(s, a) = r`.
    pub fn reward(&mut self, s: usize, a: usize, r: f64) -> &mut Self {
        let (ns, na) = (self.raw.states.len(), self.raw.actions.len());
        if self.check("state", s, ns) && self.check("action", a, na) {
            self.rewards[a][s] = r;
        }
        self
    }

    /// Sets the initial belief from `(state, probability)` pairs.
    pub fn initial(&mut self, belief: &[(usize, f64)]) -> &mut Self {
        let ns = self.raw.states.len();
        let mut row = Vec::new();
        for &(s, p) in belief {
            if self.check("state", s, ns) {
                set_entry(&mut row, s as u32, p);
            }
        }
        self.raw.initial = Some(row);
        self
    }

    /// Checks every row (see [`ModelOptions`]) and builds the model.
    ///
    /// # Errors
    /// An index out of range, a value that is not a probability, or a row that does not
    /// sum to one.
    pub fn build(&self) -> Result<Pomdp> {
        if let Some(e) = &self.error {
            return Err(UncertaintyError::InvalidModel(e.clone()));
        }
        Pomdp::from_raw(
            self.raw.clone(),
            &self.options,
            RewardSource::Dense(self.rewards.clone()),
        )
    }
}
