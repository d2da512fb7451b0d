//! The ground STRIPS task every planner of this crate works on: facts are indices,
//! states are bitsets, operators are sorted index lists.

/// A ground operator (an instantiated action schema).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Operator {
    /// The ground action written as in PDDL, e.g. `(unstack c a)`.
    pub name: String,
    /// Facts that must hold (sorted, no duplicates).
    pub pre: Vec<u32>,
    /// Facts that must not hold (sorted; from `:negative-preconditions`).
    pub pre_neg: Vec<u32>,
    /// Facts made true (sorted).
    pub add: Vec<u32>,
    /// Facts made false (sorted, disjoint from `add`: add wins, as in PDDL).
    pub del: Vec<u32>,
    /// Cost (1 for every operator in a unit-cost task).
    pub cost: u64,
}

/// A ground STRIPS task. Only facts reachable in the delete relaxation are present, and
/// only operators whose preconditions are all reachable; static facts are compiled away.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Task {
    /// Domain name.
    pub domain: String,
    /// Problem name.
    pub problem: String,
    /// Fact names, e.g. `(on a b)`, indexed by fact id (sorted by predicate, then arguments).
    pub facts: Vec<String>,
    /// For each fact, its predicate name and argument names.
    pub fact_atoms: Vec<(String, Vec<String>)>,
    /// Operators, sorted by schema order then arguments (the tie-breaking order of every search).
    pub operators: Vec<Operator>,
    /// Facts true in the initial state (sorted).
    pub init: Vec<u32>,
    /// Facts that must hold in a goal state (sorted).
    pub goal: Vec<u32>,
    /// Facts that must not hold in a goal state (sorted).
    pub goal_neg: Vec<u32>,
    /// False when a goal fact is unreachable even in the delete relaxation or a static goal
    /// literal is false: then no plan exists.
    pub goal_reachable: bool,
    /// True when all operators cost 1 (no `:metric minimize (total-cost)`).
    pub unit_cost: bool,
}

/// The number of 64-bit words of a state of `num_facts` facts.
pub fn words_for(num_facts: usize) -> usize {
    num_facts.div_ceil(64).max(1)
}

/// Is fact `f` true in the bitset `s`?
#[inline(always)]
pub fn has(s: &[u64], f: u32) -> bool {
    (s[(f >> 6) as usize] >> (f & 63)) & 1 == 1
}

/// Makes fact `f` true in `s`.
#[inline(always)]
pub fn set(s: &mut [u64], f: u32) {
    s[(f >> 6) as usize] |= 1u64 << (f & 63);
}

/// Makes fact `f` false in `s`.
#[inline(always)]
pub fn clear(s: &mut [u64], f: u32) {
    s[(f >> 6) as usize] &= !(1u64 << (f & 63));
}

/// The true facts of `s`, in increasing order.
pub fn true_facts(s: &[u64]) -> impl Iterator<Item = u32> + '_ {
    s.iter().enumerate().flat_map(|(w, &bits)| {
        let mut b = bits;
        std::iter::from_fn(move || {
            if b == 0 {
                None
            } else {
                let t = b.trailing_zeros();
                b &= b - 1;
                Some(w as u32 * 64 + t)
            }
        })
    })
}

impl Task {
    /// Words per state bitset.
    pub fn words(&self) -> usize {
        words_for(self.facts.len())
    }

    /// The initial state as a bitset.
    pub fn initial_state(&self) -> Vec<u64> {
        let mut s = vec![0u64; self.words()];
        for &f in &self.init {
            set(&mut s, f);
        }
        s
    }

    /// Does operator `op` apply in `s`?
    #[inline]
    pub fn applicable(&self, op: usize, s: &[u64]) -> bool {
        let o = &self.operators[op];
        o.pre.iter().all(|&f| has(s, f)) && o.pre_neg.iter().all(|&f| !has(s, f))
    }

    /// Applies operator `op` to `s` in place (delete, then add).
    #[inline]
    pub fn apply(&self, op: usize, s: &mut [u64]) {
        let o = &self.operators[op];
        for &f in &o.del {
            clear(s, f);
        }
        for &f in &o.add {
            set(s, f);
        }
    }

    /// Is `s` a goal state?
    pub fn is_goal(&self, s: &[u64]) -> bool {
        self.goal_reachable
            && self.goal.iter().all(|&f| has(s, f))
            && self.goal_neg.iter().all(|&f| !has(s, f))
    }

    /// The sum of the costs of `plan` (operator indices), saturating at `u64::MAX`.
    pub fn plan_cost(&self, plan: &[usize]) -> u64 {
        plan.iter()
            .fold(0u64, |c, &o| c.saturating_add(self.operators[o].cost))
    }

    /// An estimate of the bytes the task holds (names, index lists, headers), so that a
    /// caller can give the search what is left of a memory budget.
    pub fn estimated_bytes(&self) -> usize {
        let facts: usize = self
            .facts
            .iter()
            .zip(&self.fact_atoms)
            .map(|(n, (p, args))| {
                72 + n.len() + p.len() + args.iter().map(|a| 24 + a.len()).sum::<usize>()
            })
            .sum();
        let ops: usize = self
            .operators
            .iter()
            .map(|o| {
                std::mem::size_of::<Operator>()
                    + o.name.len()
                    + 4 * (o.pre.len() + o.pre_neg.len() + o.add.len() + o.del.len())
            })
            .sum();
        facts + ops + 4 * (self.init.len() + self.goal.len() + self.goal_neg.len())
    }

    /// Does any operator have a negative precondition?
    pub fn has_negative_preconditions(&self) -> bool {
        self.operators.iter().any(|o| !o.pre_neg.is_empty()) || !self.goal_neg.is_empty()
    }

    /// The state's true facts as names, for display.
    pub fn describe_state(&self, s: &[u64]) -> Vec<&str> {
        true_facts(s)
            .filter(|&f| (f as usize) < self.facts.len())
            .map(|f| self.facts[f as usize].as_str())
            .collect()
    }
}
