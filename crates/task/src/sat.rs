//! SATPlan: planning as satisfiability (Kautz and Selman).
//!
//! For a horizon k the formula has a variable for every fact at every step 0..=k and for
//! every operator at every step 0..k, and these clauses:
//!
//! * **initial state** at step 0: unit clauses (every fact true or false);
//! * **goal** at step k (passed as assumptions, so one solver serves every k);
//! * **operator axioms**: `a@t → p@t` for each precondition p (`¬p@t` for negative ones),
//!   `a@t → e@t+1` for each add effect, `a@t → ¬d@t+1` for each delete effect;
//! * **explanatory frame axioms**: `p@t ∧ ¬p@t+1 → ∨{a@t : a deletes p}` and
//!   `¬p@t ∧ p@t+1 → ∨{a@t : a adds p}`;
//! * **operator exclusion**: *complete exclusion* (at most one operator per step, the
//!   sequential encoding; written as a sequential-counter at-most-one, equivalent to the
//!   pairwise clauses and linear in size), or the parallel **∀-step** encoding that
//!   excludes only pairs that interfere (one deletes a precondition or add effect of the
//!   other), so that every ordering of a step's operators is executable.
//!
//! The horizon grows from the planning-graph bound (the step where all goals first appear
//! in the relaxation) until the formula is satisfiable. Facts and operators not yet
//! reachable in the relaxation at a step get no variable there (they are false), which
//! prunes the formula without changing its models. With complete exclusion the first
//! satisfiable horizon is the length of a shortest plan.
//!
//! The solver is [batsat](https://crates.io/crates/batsat) (a pure-Rust MiniSat), used
//! incrementally: clauses of step k are added to the same solver, and the goal of horizon
//! k enters as assumptions.

use crate::TaskError;
use crate::search::{Limit, Limits, Termination};
use crate::task::Task;
use batsat::{Callbacks, Lit, SolverInterface, SolverOpts, lbool};
use std::collections::HashSet;
use std::fmt::Write as _;

/// The exclusion axioms.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SatEncoding {
    /// Complete exclusion: one operator per step; the horizon is the plan length.
    Sequential,
    /// ∀-step parallel plans: non-interfering operators may share a step.
    ForallStep,
}

/// Parameters of [`satplan`].
#[derive(Clone, Copy, Debug)]
pub struct SatParams {
    /// Exclusion axioms.
    pub encoding: SatEncoding,
    /// The largest horizon tried.
    pub max_steps: usize,
    /// Time budget (checked by the solver while it works) and memory budget (an estimate
    /// of the solver's clause and variable storage, checked after each step is encoded).
    pub limits: Limits,
}

impl Default for SatParams {
    fn default() -> Self {
        SatParams {
            encoding: SatEncoding::Sequential,
            max_steps: 200,
            limits: Limits::default(),
        }
    }
}

/// How [`satplan`] ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SatStatus {
    /// A plan was found at the horizon [`SatResult::steps`].
    Solved,
    /// Every horizon up to [`SatParams::max_steps`] is unsatisfiable: no plan within that many steps.
    NoPlanWithin(usize),
    /// A budget ran out ([`SatResult::limit`] says which).
    LimitReached,
}

/// The result of [`satplan`].
#[derive(Clone, Debug)]
pub struct SatResult {
    /// How it ended.
    pub status: SatStatus,
    /// The plan (operator indices); empty unless solved.
    pub plan: Vec<usize>,
    /// The satisfiable horizon (the plan length for the sequential encoding).
    pub steps: usize,
    /// Variables in the final formula.
    pub variables: usize,
    /// Clauses in the final formula.
    pub clauses: usize,
    /// Horizons handed to the solver.
    pub solve_calls: usize,
    /// The budget that ran out, when the status is [`SatStatus::LimitReached`].
    pub limit: Option<Limit>,
}

/// A destination for clauses: the solver, or a DIMACS text.
trait Sink {
    fn new_var(&mut self) -> u32;
    fn clause(&mut self, lits: &[i32]);
}

/// Literals are DIMACS-style: `v` or `-v`, variables from 1.
struct Encoder<'t> {
    task: &'t Task,
    encoding: SatEncoding,
    fact_level: Vec<usize>,
    op_level: Vec<usize>,
    fact_var: Vec<Vec<u32>>, // [t][f], 0 = none (false)
    op_var: Vec<Vec<u32>>,   // [t][o], 0 = none
    adders: Vec<Vec<u32>>,
    deleters: Vec<Vec<u32>>,
    interfere: Vec<(u32, u32)>,
    mutex: Vec<(u32, u32)>,
    layers: usize,
    clauses: usize,
    vars: usize,
    lits: usize,
}

const UNREACHED: usize = usize::MAX;

impl<'t> Encoder<'t> {
    /// The operators true in the solver's model at steps `0..k`, in step order.
    fn plan_from_model<C: batsat::Callbacks>(
        &self,
        solver: &batsat::Solver<C>,
        k: usize,
    ) -> Vec<usize> {
        let mut plan = Vec::new();
        for step in &self.op_var[..k] {
            for (o, &v) in step.iter().enumerate() {
                if v != 0 && solver.value_var(batsat::Var::unsafe_from_idx(v - 1)) == lbool::TRUE {
                    plan.push(o);
                }
            }
        }
        plan
    }

    /// Prepares the encoding: planning-graph levels, interfering pairs (∀-step) and
    /// invariant mutexes, within `term`'s time and memory budgets (the pairs can be
    /// quadratic in the operators).
    fn new(task: &'t Task, encoding: SatEncoding, term: &Termination) -> Result<Self, Limit> {
        let nf = task.facts.len();
        // Planning-graph levels (unit-cost h_max from the initial state).
        let mut fact_level = vec![UNREACHED; nf];
        let mut op_level = vec![UNREACHED; task.operators.len()];
        for &f in &task.init {
            fact_level[f as usize] = 0;
        }
        let mut level = 0;
        loop {
            let mut changed = false;
            let mut newly = Vec::new();
            for (o, op) in task.operators.iter().enumerate() {
                if op_level[o] == UNREACHED
                    && op.pre.iter().all(|&p| fact_level[p as usize] <= level)
                {
                    op_level[o] = level;
                    for &e in &op.add {
                        if fact_level[e as usize] == UNREACHED {
                            newly.push(e);
                        }
                    }
                    changed = true;
                }
            }
            for e in newly {
                if fact_level[e as usize] == UNREACHED {
                    fact_level[e as usize] = level + 1;
                }
            }
            if !changed {
                break;
            }
            level += 1;
        }
        let mut adders = vec![Vec::new(); nf];
        let mut deleters = vec![Vec::new(); nf];
        for (o, op) in task.operators.iter().enumerate() {
            for &e in &op.add {
                adders[e as usize].push(o as u32);
            }
            for &d in &op.del {
                deleters[d as usize].push(o as u32);
            }
        }
        let mut interfere = Vec::new();
        if encoding == SatEncoding::ForallStep {
            let mut needs = vec![Vec::new(); nf];
            let mut needs_not = vec![Vec::new(); nf];
            for (o, op) in task.operators.iter().enumerate() {
                for &p in op.pre.iter().chain(op.add.iter()) {
                    needs[p as usize].push(o as u32);
                }
                for &p in &op.pre_neg {
                    needs_not[p as usize].push(o as u32);
                }
            }
            let mut set = HashSet::new();
            // A pair takes 8 bytes, its hash slot about as much again.
            let full = |set: &HashSet<(u32, u32)>| term.exceeded(0, set.len() * 16);
            for f in 0..nf {
                if let Some(limit) = full(&set) {
                    return Err(limit);
                }
                for &a in &deleters[f] {
                    if let Some(limit) = full(&set) {
                        return Err(limit);
                    }
                    for &b in &needs[f] {
                        if a != b {
                            set.insert((a.min(b), a.max(b)));
                        }
                    }
                }
                for &a in &adders[f] {
                    for &b in &needs_not[f] {
                        if a != b {
                            set.insert((a.min(b), a.max(b)));
                        }
                    }
                }
            }
            interfere = set.into_iter().collect();
            interfere.sort_unstable();
        }
        let mutex = mutex_pairs(task, term)?;
        // Operators whose preconditions are mutually exclusive can never be applied.
        let mut mutex_set: HashSet<(u32, u32)> = HashSet::new();
        mutex_set.extend(mutex.iter().copied());
        for (o, op) in task.operators.iter().enumerate() {
            let dead = op.pre.iter().enumerate().any(|(i, &p)| {
                op.pre[i + 1..]
                    .iter()
                    .any(|&q| mutex_set.contains(&(p.min(q), p.max(q))))
            });
            if dead {
                op_level[o] = UNREACHED;
            }
        }
        Ok(Encoder {
            task,
            mutex,
            encoding,
            fact_level,
            op_level,
            fact_var: Vec::new(),
            op_var: Vec::new(),
            adders,
            deleters,
            interfere,
            layers: 0,
            clauses: 0,
            vars: 0,
            lits: 0,
        })
    }

    /// The first horizon at which every goal fact can hold.
    fn lower_bound(&self) -> Option<usize> {
        self.task
            .goal
            .iter()
            .map(|&g| self.fact_level[g as usize])
            .try_fold(0usize, |m, l| (l != UNREACHED).then_some(m.max(l)))
    }

    fn add(&mut self, sink: &mut dyn Sink, lits: &[i32]) {
        self.clauses += 1;
        self.lits += lits.len();
        sink.clause(lits);
    }

    /// An estimate of the bytes the solver and the encoder hold: per clause a header and
    /// two watchers, per literal 4 bytes, per variable the solver's per-variable arrays
    /// (value, level, reason, activity, heap slot, two watch lists), plus the variable rows.
    fn bytes(&self) -> usize {
        let rows = self.layers * (self.task.facts.len() + self.task.operators.len()) * 4;
        self.clauses
            .saturating_mul(48)
            .saturating_add(self.lits.saturating_mul(4))
            .saturating_add(self.vars.saturating_mul(96))
            .saturating_add(rows)
    }

    fn var(&mut self, sink: &mut dyn Sink) -> u32 {
        self.vars += 1;
        sink.new_var()
    }

    /// Adds fact layer 0 and the initial state.
    fn layer0(&mut self, sink: &mut dyn Sink) {
        let nf = self.task.facts.len();
        let mut row = vec![0u32; nf];
        for (f, v) in row.iter_mut().enumerate() {
            if self.fact_level[f] == 0 {
                *v = self.var(sink);
                self.add(sink, &[*v as i32]);
            }
        }
        self.fact_var.push(row);
        self.layers = 1;
    }

    /// Adds operator step t = layers-1 and fact layer t+1.
    fn next_layer(&mut self, sink: &mut dyn Sink) {
        let t = self.layers - 1;
        let nf = self.task.facts.len();
        let no = self.task.operators.len();
        let mut frow = vec![0u32; nf];
        for (f, v) in frow.iter_mut().enumerate() {
            if self.fact_level[f] <= t + 1 {
                *v = self.var(sink);
            }
        }
        let mut orow = vec![0u32; no];
        for (o, v) in orow.iter_mut().enumerate() {
            if self.op_level[o] <= t {
                *v = self.var(sink);
            }
        }
        let cur = self.fact_var[t].clone();
        let task = self.task;
        // operator axioms
        for (o, &av) in orow.iter().enumerate() {
            let a = av as i32;
            if a == 0 {
                continue;
            }
            let op = &task.operators[o];
            for &p in &op.pre {
                let v = cur[p as usize] as i32;
                debug_assert!(v != 0);
                self.add(sink, &[-a, v]);
            }
            for &p in &op.pre_neg {
                let v = cur[p as usize] as i32;
                if v != 0 {
                    self.add(sink, &[-a, -v]);
                }
            }
            for &e in &op.add {
                self.add(sink, &[-a, frow[e as usize] as i32]);
            }
            for &d in &op.del {
                let v = frow[d as usize] as i32;
                if v != 0 {
                    self.add(sink, &[-a, -v]);
                }
            }
        }
        // explanatory frame axioms
        let mut lits = Vec::new();
        for f in 0..nf {
            let (p0, p1) = (cur[f] as i32, frow[f] as i32);
            if p1 == 0 {
                continue;
            }
            if p0 != 0 {
                lits.clear();
                lits.extend([-p0, p1]);
                lits.extend(
                    self.deleters[f]
                        .iter()
                        .map(|&o| orow[o as usize] as i32)
                        .filter(|&v| v != 0),
                );
                let c = lits.clone();
                self.add(sink, &c);
            }
            lits.clear();
            if p0 != 0 {
                lits.push(p0);
            }
            lits.push(-p1);
            lits.extend(
                self.adders[f]
                    .iter()
                    .map(|&o| orow[o as usize] as i32)
                    .filter(|&v| v != 0),
            );
            let c = lits.clone();
            self.add(sink, &c);
        }
        // invariants: mutually exclusive facts (implied by the axioms, but they prune the search)
        let mutex = std::mem::take(&mut self.mutex);
        for &(p, q) in &mutex {
            let (vp, vq) = (frow[p as usize] as i32, frow[q as usize] as i32);
            if vp != 0 && vq != 0 {
                self.add(sink, &[-vp, -vq]);
            }
        }
        self.mutex = mutex;
        // exclusion
        let active: Vec<i32> = orow
            .iter()
            .filter(|&&v| v != 0)
            .map(|&v| v as i32)
            .collect();
        match self.encoding {
            SatEncoding::Sequential => {
                if active.len() <= 8 {
                    for i in 0..active.len() {
                        for j in i + 1..active.len() {
                            self.add(sink, &[-active[i], -active[j]]);
                        }
                    }
                } else {
                    // Sinz's sequential counter: s_i = "some of x_1..x_i is true".
                    let n = active.len();
                    let s: Vec<i32> = (0..n - 1).map(|_| self.var(sink) as i32).collect();
                    self.add(sink, &[-active[0], s[0]]);
                    for i in 1..n - 1 {
                        self.add(sink, &[-active[i], s[i]]);
                        self.add(sink, &[-s[i - 1], s[i]]);
                        self.add(sink, &[-active[i], -s[i - 1]]);
                    }
                    self.add(sink, &[-active[n - 1], -s[n - 2]]);
                }
            }
            SatEncoding::ForallStep => {
                let pairs = std::mem::take(&mut self.interfere);
                for &(a, b) in &pairs {
                    let (va, vb) = (orow[a as usize] as i32, orow[b as usize] as i32);
                    if va != 0 && vb != 0 {
                        self.add(sink, &[-va, -vb]);
                    }
                }
                self.interfere = pairs;
            }
        }
        self.fact_var.push(frow);
        self.op_var.push(orow);
        self.layers += 1;
    }

    /// The goal literals at horizon k, or `None` when a goal fact cannot hold there.
    fn goal_lits(&self, k: usize) -> Option<Vec<i32>> {
        let row = &self.fact_var[k];
        let mut out = Vec::new();
        for &g in &self.task.goal {
            match row[g as usize] {
                0 => return None,
                v => out.push(v as i32),
            }
        }
        for &g in &self.task.goal_neg {
            if row[g as usize] != 0 {
                out.push(-(row[g as usize] as i32));
            }
        }
        Some(out)
    }
}

/// Pairs of facts never true together in a reachable state (p < q), found as the greatest
/// fixpoint of 2-literal invariants: start from every pair not true together initially and
/// drop each pair some applicable operator can make true together (Rintanen 1998; the
/// same pairs as h² mutexes restricted to invariants). Skipped for very large tasks.
fn mutex_pairs(task: &Task, term: &Termination) -> Result<Vec<(u32, u32)>, Limit> {
    let nf = task.facts.len();
    if nf == 0 || nf > 3000 {
        return Ok(Vec::new());
    }
    let words = nf.div_ceil(64);
    // m[p] = bitset of q mutex with p (symmetric)
    let mut m = vec![vec![!0u64; words]; nf];
    let clear = |m: &mut Vec<Vec<u64>>, p: usize, q: usize| {
        m[p][q / 64] &= !(1u64 << (q % 64));
        m[q][p / 64] &= !(1u64 << (p % 64));
    };
    let get = |m: &Vec<Vec<u64>>, p: usize, q: usize| (m[p][q / 64] >> (q % 64)) & 1 == 1;
    for p in 0..nf {
        clear(&mut m, p, p);
    }
    for &p in &task.init {
        for &q in &task.init {
            clear(&mut m, p as usize, q as usize);
        }
    }
    let ops = &task.operators;
    loop {
        let mut changed = false;
        for op in ops {
            if term.out_of_time() {
                return Err(Limit::Time);
            }
            if op.pre.iter().enumerate().any(|(i, &p)| {
                op.pre[i + 1..]
                    .iter()
                    .any(|&q| get(&m, p as usize, q as usize))
            }) {
                continue; // not applicable while these invariants hold
            }
            for &p in &op.add {
                let p = p as usize;
                // facts q that can be true with p after op
                for w in 0..words {
                    let mut bits = m[p][w];
                    while bits != 0 {
                        let q = w * 64 + bits.trailing_zeros() as usize;
                        bits &= bits - 1;
                        if q >= nf {
                            continue;
                        }
                        let q32 = q as u32;
                        let together = op.add.binary_search(&q32).is_ok()
                            || (op.del.binary_search(&q32).is_err()
                                && op.pre_neg.binary_search(&q32).is_err()
                                && op.pre.iter().all(|&r| !get(&m, q, r as usize)));
                        if together {
                            clear(&mut m, p, q);
                            changed = true;
                        }
                    }
                }
            }
        }
        if !changed {
            break;
        }
    }
    let mut out = Vec::new();
    for p in 0..nf {
        for q in p + 1..nf {
            if get(&m, p, q) {
                out.push((p as u32, q as u32));
            }
        }
    }
    Ok(out)
}

struct BatSink<'s, C: Callbacks> {
    solver: &'s mut batsat::Solver<C>,
}

impl<C: Callbacks> Sink for BatSink<'_, C> {
    fn new_var(&mut self) -> u32 {
        self.solver.new_var_default().idx() + 1
    }

    fn clause(&mut self, lits: &[i32]) {
        let mut c: Vec<Lit> = lits.iter().map(|&l| lit(l)).collect();
        self.solver.add_clause_reuse(&mut c);
    }
}

fn lit(l: i32) -> Lit {
    Lit::new(batsat::Var::unsafe_from_idx(l.unsigned_abs() - 1), l > 0)
}

struct Deadline {
    term: Termination,
}

impl Callbacks for Deadline {
    fn stop(&self) -> bool {
        self.term.out_of_time()
    }
}

/// Plans by SAT: grows the horizon from the relaxation's bound until the encoding is
/// satisfiable, then reads the plan off the model.
///
/// # Guarantees
/// The plan is executable and reaches the goal (∀-step plans in any order within a
/// step; the operators of a step are listed in index order). With
/// [`SatEncoding::Sequential`] its length is the minimum over all plans. Deterministic
/// (batsat's default seed). [`SatStatus::NoPlanWithin`] is a proof that no plan of at
/// most that many steps exists.
///
/// # Complexity
/// The formula at horizon k has O(k·(|F| + |O|)) variables and O(k·Σ(|pre| + |eff|))
/// clauses (plus the interfering pairs for ∀-step); each horizon is an NP-complete
/// satisfiability problem.
///
/// # References
/// Kautz and Selman, "Planning as satisfiability", ECAI 1992, and "Pushing the envelope",
/// AAAI 1996 (explanatory frame axioms); Rintanen, Heljanko and Niemelä, "Planning as
/// satisfiability: parallel plans and algorithms for plan search", AIJ 2006 (∀-step);
/// Sinz, "Towards an optimal CNF encoding of Boolean cardinality constraints", CP 2005.
pub fn satplan(task: &Task, params: &SatParams) -> SatResult {
    let term = Termination::start(params.limits);
    let mut solver = batsat::Solver::new(SolverOpts::default(), Deadline { term: term.clone() });
    let mut result = SatResult {
        status: SatStatus::NoPlanWithin(params.max_steps),
        plan: Vec::new(),
        steps: 0,
        variables: 0,
        clauses: 0,
        solve_calls: 0,
        limit: None,
    };
    let mut enc = match Encoder::new(task, params.encoding, &term) {
        Ok(enc) => enc,
        Err(limit) => {
            result.status = SatStatus::LimitReached;
            result.limit = Some(limit);
            return result;
        }
    };
    let bound = if task.goal_reachable {
        enc.lower_bound()
    } else {
        None
    };
    let Some(bound) = bound else {
        return result;
    };
    enc.layer0(&mut BatSink {
        solver: &mut solver,
    });
    for k in 0..=params.max_steps {
        while enc.layers <= k {
            enc.next_layer(&mut BatSink {
                solver: &mut solver,
            });
        }
        result.variables = enc.vars;
        result.clauses = enc.clauses;
        if let Some(limit) = term.exceeded(0, enc.bytes()) {
            result.status = SatStatus::LimitReached;
            result.limit = Some(limit);
            return result;
        }
        if k < bound {
            continue;
        }
        let Some(goal) = enc.goal_lits(k) else {
            continue;
        };
        let assumptions: Vec<Lit> = goal.iter().map(|&l| lit(l)).collect();
        result.solve_calls += 1;
        let r = solver.solve_limited(&assumptions);
        if r == lbool::TRUE {
            result.status = SatStatus::Solved;
            result.plan = enc.plan_from_model(&solver, k);
            result.steps = k;
            return result;
        }
        if r == lbool::UNDEF {
            // The solver stops only when the deadline callback says so.
            result.status = SatStatus::LimitReached;
            result.limit = Some(Limit::Time);
            return result;
        }
        if !solver.is_ok() {
            // Unsatisfiable without assumptions: no horizon can work.
            result.status = SatStatus::NoPlanWithin(params.max_steps);
            return result;
        }
    }
    result
}

struct DimacsSink {
    vars: u32,
    body: String,
}

impl Sink for DimacsSink {
    fn new_var(&mut self) -> u32 {
        self.vars += 1;
        self.vars
    }

    fn clause(&mut self, lits: &[i32]) {
        for l in lits {
            let _ = write!(self.body, "{l} ");
        }
        self.body.push_str("0\n");
    }
}

/// The SATPlan formula for horizon `k` (goal as unit clauses) in DIMACS CNF, with comment
/// lines naming each variable (`c fact@t ...`, `c op@t ...`), for an external solver.
/// Unbounded: the text grows linearly with `k`; [`dimacs_limited`] refuses to exceed a size.
pub fn dimacs(task: &Task, k: usize, encoding: SatEncoding) -> String {
    match dimacs_limited(task, k, encoding, usize::MAX) {
        Ok(text) => text,
        Err(_) => unreachable!("no text exceeds usize::MAX bytes"),
    }
}

/// [`dimacs`], refusing to produce more than `max_bytes` of text: the size is checked
/// after each step is encoded, so memory stays within about `max_bytes` too.
///
/// # Errors
/// [`TaskError::DimacsTooLarge`] with the size reached and the steps encoded by then.
pub fn dimacs_limited(
    task: &Task,
    k: usize,
    encoding: SatEncoding,
    max_bytes: usize,
) -> Result<String, TaskError> {
    // The interfering pairs and mutexes count against the size limit too: each becomes
    // at least one clause per step.
    let budget = Termination::start(Limits {
        max_memory_bytes: Some(max_bytes),
        ..Default::default()
    });
    let mut enc = Encoder::new(task, encoding, &budget).map_err(|_| TaskError::DimacsTooLarge {
        horizon: k,
        limit_bytes: max_bytes,
        written_bytes: max_bytes,
        layers: 0,
    })?;
    let mut sink = DimacsSink {
        vars: 0,
        body: String::new(),
    };
    // Bytes of the `c VAR NAME@T` lines, counted as the variables appear.
    let digits = |x: usize| x.checked_ilog10().map_or(1, |d| d as usize + 1);
    let row_bytes = |row: &[u32], names: &dyn Fn(usize) -> usize, t: usize| -> usize {
        row.iter()
            .enumerate()
            .filter(|(_, v)| **v != 0)
            .map(|(i, &v)| 5 + digits(v as usize) + names(i) + digits(t))
            .sum()
    };
    let fact_name = |f: usize| task.facts[f].len();
    let op_name = |o: usize| task.operators[o].name.len();
    enc.layer0(&mut sink);
    let mut comments = row_bytes(&enc.fact_var[0], &fact_name, 0);
    while enc.layers <= k {
        let size = sink.body.len().saturating_add(comments);
        if size > max_bytes {
            return Err(TaskError::DimacsTooLarge {
                horizon: k,
                limit_bytes: max_bytes,
                written_bytes: size,
                layers: enc.layers - 1,
            });
        }
        enc.next_layer(&mut sink);
        // That added operator step `layers - 2` and fact layer `layers - 1`.
        let t = enc.layers - 1;
        comments += row_bytes(&enc.op_var[t - 1], &op_name, t - 1)
            + row_bytes(&enc.fact_var[t], &fact_name, t);
    }
    let mut units = 0;
    match enc.goal_lits(k) {
        Some(g) => {
            for l in g {
                sink.clause(&[l]);
                units += 1;
            }
        }
        None => {
            // A goal fact cannot hold at step k: the empty clause makes that explicit.
            sink.body.push_str("0\n");
            units += 1;
        }
    }
    let mut out = String::with_capacity(sink.body.len() + comments + 256);
    let _ = writeln!(
        out,
        "c SATPlan encoding of {} / {}, horizon {k}, {:?}",
        task.domain, task.problem, encoding
    );
    for (t, row) in enc.fact_var.iter().enumerate() {
        for (f, &v) in row.iter().enumerate() {
            if v != 0 {
                let _ = writeln!(out, "c {v} {}@{t}", task.facts[f]);
            }
        }
    }
    for (t, row) in enc.op_var.iter().enumerate() {
        for (o, &v) in row.iter().enumerate() {
            if v != 0 {
                let _ = writeln!(out, "c {v} {}@{t}", task.operators[o].name);
            }
        }
    }
    let _ = writeln!(out, "p cnf {} {}", sink.vars, enc.clauses + units);
    out.push_str(&sink.body);
    if out.len() > max_bytes {
        return Err(TaskError::DimacsTooLarge {
            horizon: k,
            limit_bytes: max_bytes,
            written_bytes: out.len(),
            layers: k,
        });
    }
    Ok(out)
}

/// A constraint learned outside the task model, for a [`SatSession`]: task-and-motion
/// planning turns each motion-planning failure into one of these.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum PlanConstraint {
    /// This exact operator sequence is not a plan (it may still be a prefix of one).
    Plan(Vec<usize>),
    /// Operator `op` is never applied in a state where every fact of `holds` is true and
    /// every fact of `absent` is false. With `holds` the whole state and `absent` every
    /// other fact this forbids the action in one state; with fewer facts, in every state
    /// that agrees on them.
    ActionWhen {
        /// The operator (index into [`Task::operators`]).
        op: usize,
        /// Facts that, all true, forbid the operator.
        holds: Vec<u32>,
        /// Facts that, all false (together with `holds` true), forbid the operator.
        absent: Vec<u32>,
    },
}

/// SATPlan as a conversation: [`SatSession::next_plan`] returns a plan, the caller adds
/// [`PlanConstraint`]s that plan violated somewhere outside the task model, and the next
/// call returns a plan respecting all of them, from the same incremental solver.
///
/// The encoding is sequential (one operator per step) with empty steps only at the end
/// (step t used ⇒ step t−1 used), so that a plan is one assignment and
/// [`PlanConstraint::Plan`] forbids exactly it: at its own horizon through an activation
/// literal assumed only there, at longer horizons by requiring the step after it to be
/// used. Horizons only grow: a horizon that was unsatisfiable stays so as constraints are
/// added, so each call starts at the horizon of the last plan.
pub struct SatSession<'t> {
    enc: Encoder<'t>,
    solver: batsat::Solver<Deadline>,
    term: Termination,
    max_steps: usize,
    bound: Option<usize>,
    horizon: usize,
    /// `used[t]`: "step t has an operator" (0 until step t exists).
    used: Vec<u32>,
    /// `active[k]`: assumed true exactly when solving at horizon k.
    active: Vec<u32>,
    constraints: Vec<PlanConstraint>,
    solve_calls: usize,
}

impl<'t> SatSession<'t> {
    /// Prepares the encoding (planning-graph levels and mutexes) within `params.limits`;
    /// `params.encoding` is ignored (a session is always sequential).
    ///
    /// # Errors
    /// The budget that ran out while preparing.
    pub fn new(task: &'t Task, params: &SatParams) -> Result<Self, Limit> {
        let term = Termination::start(params.limits);
        let solver = batsat::Solver::new(SolverOpts::default(), Deadline { term: term.clone() });
        let enc = Encoder::new(task, SatEncoding::Sequential, &term)?;
        let bound = if task.goal_reachable {
            enc.lower_bound()
        } else {
            None
        };
        let mut s = SatSession {
            enc,
            solver,
            term,
            max_steps: params.max_steps,
            bound,
            horizon: bound.unwrap_or(0),
            used: Vec::new(),
            active: Vec::new(),
            constraints: Vec::new(),
            solve_calls: 0,
        };
        s.enc.layer0(&mut BatSink {
            solver: &mut s.solver,
        });
        Ok(s)
    }

    /// The constraints added so far, in order.
    pub fn constraints(&self) -> &[PlanConstraint] {
        &self.constraints
    }

    /// The horizon the next call starts at.
    pub fn horizon(&self) -> usize {
        self.horizon
    }

    /// Adds a constraint to every horizon, present and future.
    pub fn add_constraint(&mut self, c: PlanConstraint) {
        let steps = self.enc.op_var.len();
        match &c {
            PlanConstraint::ActionWhen { op, holds, absent } => {
                for t in 0..steps {
                    self.forbid_action_at(t, *op, holds, absent);
                }
            }
            PlanConstraint::Plan(p) => {
                let p = p.clone();
                if steps >= p.len() {
                    self.forbid_plan(&p, false);
                }
                if steps > p.len() {
                    self.forbid_plan(&p, true);
                }
            }
        }
        self.constraints.push(c);
    }

    /// `¬op@t ∨ ∨{¬f@t : f ∈ holds} ∨ ∨{f@t : f ∈ absent}`, skipped when it is already
    /// true (the operator or a `holds` fact cannot occur at step t).
    fn forbid_action_at(&mut self, t: usize, op: usize, holds: &[u32], absent: &[u32]) {
        let a = self.enc.op_var[t][op];
        if a == 0 {
            return;
        }
        let mut lits = vec![-(a as i32)];
        for &f in holds {
            match self.enc.fact_var[t][f as usize] {
                0 => return,
                v => lits.push(-(v as i32)),
            }
        }
        for &f in absent {
            let v = self.enc.fact_var[t][f as usize];
            if v != 0 {
                lits.push(v as i32);
            }
        }
        self.enc.add(
            &mut BatSink {
                solver: &mut self.solver,
            },
            &lits,
        );
    }

    /// Forbids `plan` (n operators) as a whole plan: at horizon n (`longer` false) by
    /// `¬p₀@0 ∨ … ∨ ¬pₙ₋₁@n−1 ∨ ¬active_n`, at every longer horizon (`longer` true) by
    /// the same operator literals `∨ used_n`. Needs steps 0..n (and n) to exist.
    fn forbid_plan(&mut self, plan: &[usize], longer: bool) {
        let mut lits = Vec::with_capacity(plan.len() + 1);
        for (t, &o) in plan.iter().enumerate() {
            match self.enc.op_var[t][o] {
                0 => return, // the operator cannot occur at step t: nothing to forbid
                v => lits.push(-(v as i32)),
            }
        }
        let n = plan.len();
        if longer {
            lits.push(self.used[n] as i32);
        } else {
            lits.push(-(self.active_var(n) as i32));
        }
        self.enc.add(
            &mut BatSink {
                solver: &mut self.solver,
            },
            &lits,
        );
    }

    /// The activation literal of horizon k, created on first use.
    fn active_var(&mut self, k: usize) -> u32 {
        while self.active.len() <= k {
            self.active.push(0);
        }
        if self.active[k] == 0 {
            self.active[k] = self.enc.var(&mut BatSink {
                solver: &mut self.solver,
            });
        }
        self.active[k]
    }

    /// Adds operator step `t = layers - 1` with its "used" variable, the padding clause,
    /// and every stored constraint's clauses that step makes possible.
    fn grow(&mut self) {
        let t = self.enc.layers - 1;
        self.enc.next_layer(&mut BatSink {
            solver: &mut self.solver,
        });
        let mut sink = BatSink {
            solver: &mut self.solver,
        };
        let u = self.enc.var(&mut sink) as i32;
        let row: Vec<i32> = self.enc.op_var[t]
            .iter()
            .filter(|&&v| v != 0)
            .map(|&v| v as i32)
            .collect();
        let mut c = vec![-u];
        c.extend(&row);
        self.enc.add(&mut sink, &c);
        for &a in &row {
            self.enc.add(&mut sink, &[-a, u]);
        }
        if t > 0 {
            let prev = self.used[t - 1] as i32;
            self.enc.add(&mut sink, &[-u, prev]);
        }
        self.used.push(u as u32);
        let constraints = std::mem::take(&mut self.constraints);
        for c in &constraints {
            match c {
                PlanConstraint::ActionWhen { op, holds, absent } => {
                    self.forbid_action_at(t, *op, holds, absent);
                }
                PlanConstraint::Plan(p) if p.len() == t + 1 => self.forbid_plan(p, false),
                PlanConstraint::Plan(p) if p.len() == t => self.forbid_plan(p, true),
                PlanConstraint::Plan(_) => {}
            }
        }
        self.constraints = constraints;
    }

    /// The next plan respecting every constraint added so far: the shortest such plan at
    /// or above the current horizon.
    pub fn next_plan(&mut self) -> SatResult {
        let mut result = SatResult {
            status: SatStatus::NoPlanWithin(self.max_steps),
            plan: Vec::new(),
            steps: 0,
            variables: 0,
            clauses: 0,
            solve_calls: 0,
            limit: None,
        };
        let Some(bound) = self.bound else {
            return result;
        };
        let start = self.horizon.max(bound);
        for k in start..=self.max_steps {
            while self.enc.layers <= k {
                self.grow();
            }
            result.variables = self.enc.vars;
            result.clauses = self.enc.clauses;
            if let Some(limit) = self.term.exceeded(0, self.enc.bytes()) {
                result.status = SatStatus::LimitReached;
                result.limit = Some(limit);
                return result;
            }
            self.horizon = k;
            let Some(goal) = self.enc.goal_lits(k) else {
                continue;
            };
            let h = self.active_var(k);
            let mut assumptions: Vec<Lit> = goal.iter().map(|&l| lit(l)).collect();
            assumptions.push(lit(h as i32));
            self.solve_calls += 1;
            result.solve_calls = self.solve_calls;
            let r = self.solver.solve_limited(&assumptions);
            if r == lbool::TRUE {
                result.status = SatStatus::Solved;
                result.plan = self.enc.plan_from_model(&self.solver, k);
                result.steps = k;
                return result;
            }
            if r == lbool::UNDEF {
                result.status = SatStatus::LimitReached;
                result.limit = Some(Limit::Time);
                return result;
            }
            if !self.solver.is_ok() {
                return result;
            }
        }
        result
    }
}
