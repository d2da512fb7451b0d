//! Grounding: from a PDDL [`Domain`] and [`Problem`] to a ground [`Task`], instantiating
//! only what is reachable in the delete relaxation.
//!
//! The algorithm is a semi-naive fixpoint (the way Datalog engines evaluate rules): a
//! queue holds the facts not yet processed, starting with the initial state. Processing a
//! fact `f` matches it against every positive precondition atom of every schema with the
//! same predicate, then completes the binding by a backtracking join over the facts
//! processed so far (always joining next the atom with the most bound arguments, through
//! an index by predicate, argument position and object). Every binding found instantiates
//! an action whose add effects join the queue. A binding is found exactly when the last of
//! its precondition facts is processed, so the work is proportional to the reachable
//! actions, never to all type-correct instantiations.
//!
//! Static predicates (never in an effect) are evaluated during the join and do not appear
//! in the task. Negative preconditions are ignored for reachability (the relaxation) and
//! kept in the operators, except those on facts that are never reachable (always true).
//!
//! # Parallelism
//! The fixpoint is sequential (each fact's joins read the facts processed before it). The
//! operators are then built from the sorted reachable bindings in parallel on rayon's
//! current pool (run `ground` inside `rayon::ThreadPool::install` to choose the threads;
//! `piano --threads N` does), in chunks between looks at the clock, and kept in binding
//! order: the task, its operators and their order are the same on any number of threads.

use crate::TaskError;
use crate::error::{ECHO_LIMIT, clip, clip_to};
use crate::pddl::{CostExpr, Domain, Literal, Problem, Term};
use crate::search::{Limits, Termination};
use crate::task::{Operator, Task};
use std::collections::{HashMap, HashSet, VecDeque};

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum T {
    P(usize),
    O(u32),
}

#[derive(Clone, Debug)]
struct CAtom {
    pred: u32,
    args: Vec<T>,
}

struct Schema {
    params: Vec<Vec<usize>>, // allowed types per parameter
    pos: Vec<CAtom>,
    neg: Vec<CAtom>,
    eq: Vec<(bool, T, T)>,
    add: Vec<CAtom>,
    del: Vec<CAtom>,
}

const NONE: u32 = u32::MAX;

/// How many units of join work pass between two looks at the clock.
const CLOCK_EVERY: u64 = 1024;

/// Bytes of one hash-table slot beyond its key and value (control byte, spare capacity
/// of a table at most 7/8 full, rounded up).
const HASH_SLACK: usize = 16;

/// The budget of one grounding: the clock and an estimate of the bytes held.
struct Budget {
    term: Termination,
    limits: Limits,
    work: u64,
    bytes: usize,
}

impl Budget {
    /// Counts `bytes` more and fails when the memory budget is exceeded.
    fn grow(&mut self, bytes: usize, operators: usize) -> Result<(), TaskError> {
        self.bytes = self.bytes.saturating_add(bytes);
        match self.limits.max_memory_bytes {
            Some(m) if self.bytes > m => Err(TaskError::GroundingMemoryLimit {
                limit_bytes: m,
                operators,
            }),
            _ => Ok(()),
        }
    }

    /// Counts `n` units of work at once; looks at the clock when they reach or pass a
    /// multiple of [`CLOCK_EVERY`].
    fn tick_many(&mut self, n: u64, operators: usize) -> Result<(), TaskError> {
        let before = self.work / CLOCK_EVERY;
        self.work += n;
        if self.work / CLOCK_EVERY > before && self.term.out_of_time() {
            return Err(TaskError::GroundingTimeLimit {
                limit: self.limits.time.unwrap_or_default(),
                operators,
            });
        }
        Ok(())
    }

    /// Counts one unit of work; looks at the clock every [`CLOCK_EVERY`] units.
    fn tick(&mut self, operators: usize) -> Result<(), TaskError> {
        self.work += 1;
        if self.work.is_multiple_of(CLOCK_EVERY) && self.term.out_of_time() {
            return Err(TaskError::GroundingTimeLimit {
                limit: self.limits.time.unwrap_or_default(),
                operators,
            });
        }
        Ok(())
    }
}

/// One level of the backtracking join: the precondition atom being matched, its
/// candidate facts, the next candidate to try, and the parameters the current one bound.
struct Frame {
    atom: usize,
    cands: Vec<u32>,
    next: usize,
    newly: Vec<usize>,
}

struct Grounder<'a> {
    schemas: &'a [Schema],
    obj_is: &'a [Vec<bool>], // [type][object]
    type_objects: &'a [Vec<u32>],
    facts: Vec<(u32, Vec<u32>)>,
    fact_id: HashMap<(u32, Vec<u32>), u32>,
    by_pred: Vec<Vec<u32>>,
    by_arg: Vec<Vec<Vec<Vec<u32>>>>, // [pred][position][object] -> processed facts
    queue: VecDeque<u32>,
    actions: Vec<(usize, Vec<u32>)>,
    action_seen: HashSet<(usize, Vec<u32>)>,
    static_pred: &'a [bool],
    init_static: HashSet<(u32, Vec<u32>)>,
    budget: Budget,
    /// Lengths of the names, for the estimate of the task's strings.
    obj_len: &'a [usize],
    pred_len: &'a [usize],
    schema_len: &'a [usize],
}

impl Grounder<'_> {
    fn intern(&mut self, pred: u32, args: Vec<u32>) -> Result<(), TaskError> {
        if !self.fact_id.contains_key(&(pred, args.clone())) {
            let k = args.len();
            let names: usize = args.iter().map(|&o| self.obj_len[o as usize]).sum();
            let key = std::mem::size_of::<(u32, Vec<u32>)>() + 4 * k;
            // The fact list, its hash index (twice: here and the renumbering), the
            // argument indices, the queue, and the task's two renderings of the fact.
            let bytes = 2 * (key + 4 + HASH_SLACK)
                + key
                + 4 * (k + 2)
                + 2 * (24 + self.pred_len[pred as usize] + names + k + 2)
                + 24 * (k + 1);
            self.budget.grow(bytes, self.actions.len())?;
            let id = self.facts.len() as u32;
            self.facts.push((pred, args.clone()));
            self.fact_id.insert((pred, args), id);
            self.queue.push_back(id);
        }
        Ok(())
    }

    fn type_ok(&self, s: usize, p: usize, o: u32) -> bool {
        self.schemas[s].params[p]
            .iter()
            .any(|&t| self.obj_is[t][o as usize])
    }

    fn process(&mut self, f: u32, triggers: &[Vec<(usize, usize)>]) -> Result<(), TaskError> {
        let (pred, args) = self.facts[f as usize].clone();
        self.by_pred[pred as usize].push(f);
        for (pos, &o) in args.iter().enumerate() {
            self.by_arg[pred as usize][pos][o as usize].push(f);
        }
        let schemas = self.schemas;
        for &(s, j) in &triggers[pred as usize] {
            self.budget.tick(self.actions.len())?;
            let schema = &schemas[s];
            let mut binding = vec![NONE; schema.params.len()];
            if self
                .unify(s, &schema.pos[j].args, &args, &mut binding)
                .is_none()
            {
                continue;
            }
            let mut matched = vec![false; schema.pos.len()];
            matched[j] = true;
            self.join(s, &mut binding, &mut matched)?;
        }
        Ok(())
    }

    /// Binds `atom` to `args`; returns the parameters newly bound (to undo), or `None`.
    fn unify(&self, s: usize, atom: &[T], args: &[u32], binding: &mut [u32]) -> Option<Vec<usize>> {
        let mut newly = Vec::new();
        for (t, &o) in atom.iter().zip(args) {
            let ok = match *t {
                T::O(c) => c == o,
                T::P(p) => {
                    if binding[p] == NONE {
                        if self.type_ok(s, p, o) {
                            binding[p] = o;
                            newly.push(p);
                            true
                        } else {
                            false
                        }
                    } else {
                        binding[p] == o
                    }
                }
            };
            if !ok {
                for &p in &newly {
                    binding[p] = NONE;
                }
                return None;
            }
        }
        Some(newly)
    }

    /// The unmatched atom with the most bound arguments, if any.
    fn best_atom(&self, s: usize, binding: &[u32], matched: &[bool]) -> Option<usize> {
        let mut best: Option<(usize, usize)> = None;
        for (i, a) in self.schemas[s].pos.iter().enumerate() {
            if matched[i] {
                continue;
            }
            let bound = a
                .args
                .iter()
                .filter(|t| matches!(t, T::O(_)) || matches!(t, T::P(p) if binding[*p] != NONE))
                .count();
            if best.is_none_or(|(_, b)| bound > b) {
                best = Some((i, bound));
            }
        }
        best.map(|(i, _)| i)
    }

    /// The shortest candidate list among the bound positions of atom `i`.
    fn candidates(&self, s: usize, i: usize, binding: &[u32]) -> Vec<u32> {
        let atom = &self.schemas[s].pos[i];
        let pred = atom.pred as usize;
        let mut cands: &[u32] = &self.by_pred[pred];
        for (pos, t) in atom.args.iter().enumerate() {
            let o = match *t {
                T::O(c) => c,
                T::P(p) if binding[p] != NONE => binding[p],
                _ => continue,
            };
            let l = &self.by_arg[pred][pos][o as usize];
            if l.len() < cands.len() {
                cands = l;
            }
        }
        cands.to_vec()
    }

    /// Completes `binding` over the unmatched positive precondition atoms by a
    /// backtracking join (always the atom with the most bound arguments next), emitting
    /// every full binding. Iterative, with an explicit stack of [`Frame`]s, so that a
    /// schema with thousands of precondition atoms cannot overflow the call stack.
    fn join(
        &mut self,
        s: usize,
        binding: &mut [u32],
        matched: &mut [bool],
    ) -> Result<(), TaskError> {
        let schemas = self.schemas;
        let mut stack: Vec<Frame> = Vec::new();
        let mut descend = true;
        loop {
            if descend {
                match self.best_atom(s, binding, matched) {
                    None => self.complete(s, binding)?,
                    Some(i) => {
                        let cands = self.candidates(s, i, binding);
                        matched[i] = true;
                        stack.push(Frame {
                            atom: i,
                            cands,
                            next: 0,
                            newly: Vec::new(),
                        });
                    }
                }
            }
            // Move the innermost level on to its next consistent candidate.
            let Some(top) = stack.last_mut() else {
                return Ok(());
            };
            for &p in &top.newly {
                binding[p] = NONE;
            }
            top.newly.clear();
            descend = false;
            while top.next < top.cands.len() {
                let c = top.cands[top.next];
                top.next += 1;
                self.budget.tick(self.actions.len())?;
                let args = &self.facts[c as usize].1;
                if let Some(newly) = self.unify(s, &schemas[s].pos[top.atom].args, args, binding) {
                    top.newly = newly;
                    descend = true;
                    break;
                }
            }
            if !descend {
                matched[top.atom] = false;
                stack.pop();
            }
        }
    }

    /// Enumerates the parameters no positive precondition binds (an odometer over their
    /// objects, the first parameter slowest), emitting each full binding.
    fn complete(&mut self, s: usize, binding: &mut [u32]) -> Result<(), TaskError> {
        let free: Vec<usize> = (0..binding.len()).filter(|&p| binding[p] == NONE).collect();
        if free.is_empty() {
            return self.emit(s, binding);
        }
        let schema = &self.schemas[s];
        let domains: Vec<Vec<u32>> = free
            .iter()
            .map(|&p| {
                let mut objs: Vec<u32> = schema.params[p]
                    .iter()
                    .flat_map(|&t| self.type_objects[t].iter().copied())
                    .collect();
                objs.sort_unstable();
                objs.dedup();
                objs
            })
            .collect();
        if domains.iter().any(Vec::is_empty) {
            return Ok(());
        }
        let mut idx = vec![0usize; free.len()];
        let result = loop {
            for (k, &p) in free.iter().enumerate() {
                binding[p] = domains[k][idx[k]];
            }
            if let Err(e) = self
                .budget
                .tick(self.actions.len())
                .and_then(|()| self.emit(s, binding))
            {
                break Err(e);
            }
            let mut k = free.len();
            let more = loop {
                if k == 0 {
                    break false;
                }
                k -= 1;
                idx[k] += 1;
                if idx[k] < domains[k].len() {
                    break true;
                }
                idx[k] = 0;
            };
            if !more {
                break Ok(());
            }
        };
        for &p in &free {
            binding[p] = NONE;
        }
        result
    }

    /// Records the ground action of a full binding (if its equalities and static negative
    /// preconditions hold and it is new) and queues its add effects.
    fn emit(&mut self, s: usize, binding: &[u32]) -> Result<(), TaskError> {
        let schema = &self.schemas[s];
        let val = |t: T| match t {
            T::O(c) => c,
            T::P(p) => binding[p],
        };
        for &(positive, a, b) in &schema.eq {
            if (val(a) == val(b)) != positive {
                return Ok(());
            }
        }
        for n in &schema.neg {
            if self.static_pred[n.pred as usize] {
                let args: Vec<u32> = n.args.iter().map(|&t| val(t)).collect();
                if self.init_static.contains(&(n.pred, args)) {
                    return Ok(());
                }
            }
        }
        let key = (s, binding.to_vec());
        if self.action_seen.contains(&key) {
            return Ok(());
        }
        let p = binding.len();
        let names: usize = binding.iter().map(|&o| self.obj_len[o as usize]).sum();
        let lits = schema.pos.len() + schema.neg.len() + schema.add.len() + schema.del.len();
        // The action list and its hash set, then the operator the task will hold.
        let bytes = 2 * (std::mem::size_of::<(usize, Vec<u32>)>() + 4 * p)
            + HASH_SLACK
            + std::mem::size_of::<Operator>()
            + self.schema_len[s]
            + names
            + p
            + 2
            + 4 * lits;
        self.budget.grow(bytes, self.actions.len())?;
        self.action_seen.insert(key.clone());
        let adds: Vec<(u32, Vec<u32>)> = schema
            .add
            .iter()
            .map(|a| (a.pred, a.args.iter().map(|&t| val(t)).collect()))
            .collect();
        self.actions.push(key);
        for (p, args) in adds {
            self.intern(p, args)?;
        }
        Ok(())
    }
}

/// Grounds `problem` over `domain`.
///
/// # Guarantees
/// The task contains exactly the facts and operators reachable in the delete relaxation
/// (negative preconditions ignored); its plans are exactly the plans of the PDDL task.
/// Facts and operators are sorted (predicate/schema order, then argument objects in
/// declaration order), so the result does not depend on hashing.
///
/// # Complexity
/// Proportional to the number of reachable ground actions times the join work per
/// action (bounded by the candidate list lengths), plus the facts.
///
/// # Errors
/// [`TaskError::Parse`] (in the domain's file) when a cost function has no value in the
/// problem's `:init`.
pub fn ground(domain: &Domain, problem: &Problem) -> Result<Task, TaskError> {
    ground_with(domain, problem, &Limits::default())
}

/// [`ground()`] within a budget: [`Limits::time`] (on [`Limits::clock`]) and
/// [`Limits::max_memory_bytes`]; [`Limits::max_expansions`] is ignored.
///
/// The memory budget bounds an estimate of the bytes the grounder and the finished task
/// hold: facts, ground actions, their hash indices, the operators' index lists and the
/// names of facts and operators. It counts element sizes, not the allocator's spare
/// capacity, but also the task's names before they are built, so it runs ahead of the
/// process: grounding a 3 000-block tower (`piano pddl`, dev build) stopped at a 1024 MB
/// budget with a peak RSS of 584 MB, and at 4096 MB with 2.3 GB. The budget is checked
/// each time a fact or an operator is added, and the clock every 1024 steps of the join,
/// so both limits hold while the task grows.
///
/// # Errors
/// As [`ground()`], and [`TaskError::GroundingTimeLimit`] or
/// [`TaskError::GroundingMemoryLimit`] (with the operators found so far) when a budget
/// runs out.
pub fn ground_with(domain: &Domain, problem: &Problem, limits: &Limits) -> Result<Task, TaskError> {
    let mut budget = Budget {
        term: Termination::start(*limits),
        limits: *limits,
        work: 0,
        bytes: 0,
    };
    // Objects: domain constants, then the problem's objects.
    let mut obj_names: Vec<String> = Vec::new();
    let mut obj_index: HashMap<String, u32> = HashMap::new();
    let mut obj_decl: Vec<Vec<String>> = Vec::new();
    for o in domain.constants.iter().chain(problem.objects.iter()) {
        match obj_index.get(&o.name) {
            Some(&i) => obj_decl[i as usize].extend(o.types.iter().cloned()),
            None => {
                obj_index.insert(o.name.clone(), obj_names.len() as u32);
                obj_names.push(o.name.clone());
                obj_decl.push(o.types.clone());
            }
        }
    }
    // Types and their closure.
    let mut type_names: Vec<String> = vec!["object".into()];
    for t in &domain.types {
        if !type_names.contains(&t.name) {
            type_names.push(t.name.clone());
        }
    }
    let type_index: HashMap<String, usize> = type_names
        .iter()
        .enumerate()
        .map(|(i, n)| (n.clone(), i))
        .collect();
    let parents: Vec<Vec<usize>> = type_names
        .iter()
        .map(|n| {
            domain
                .types
                .iter()
                .filter(|t| &t.name == n)
                .flat_map(|t| t.types.iter().filter_map(|p| type_index.get(p).copied()))
                .collect()
        })
        .collect();
    let ancestors = |t: usize| -> Vec<usize> {
        let mut seen = vec![false; type_names.len()];
        let mut stack = vec![t];
        while let Some(x) = stack.pop() {
            if !seen[x] {
                seen[x] = true;
                stack.extend(parents[x].iter().copied());
            }
        }
        seen[0] = true; // everything is an object
        (0..type_names.len()).filter(|&i| seen[i]).collect()
    };
    // The type table and the argument indices are allocated up front: count them first.
    let arity: Vec<usize> = domain.predicates.iter().map(|p| p.params.len()).collect();
    budget.grow(
        type_names.len().saturating_mul(obj_names.len() + 24)
            + arity
                .iter()
                .sum::<usize>()
                .saturating_mul(obj_names.len())
                .saturating_mul(std::mem::size_of::<Vec<u32>>()),
        0,
    )?;
    let mut obj_is = vec![vec![false; obj_names.len()]; type_names.len()];
    for (o, decl) in obj_decl.iter().enumerate() {
        for t in decl {
            if let Some(&ti) = type_index.get(t) {
                for a in ancestors(ti) {
                    obj_is[a][o] = true;
                }
            }
        }
        obj_is[0][o] = true;
    }
    let type_objects: Vec<Vec<u32>> = obj_is
        .iter()
        .map(|row| {
            row.iter()
                .enumerate()
                .filter(|(_, b)| **b)
                .map(|(o, _)| o as u32)
                .collect()
        })
        .collect();

    // Predicates.
    let pred_names: Vec<String> = domain.predicates.iter().map(|p| p.name.clone()).collect();
    let pred_index: HashMap<&str, u32> = pred_names
        .iter()
        .enumerate()
        .map(|(i, n)| (n.as_str(), i as u32))
        .collect();
    let mut static_pred = vec![true; pred_names.len()];
    for a in &domain.actions {
        for e in a.add.iter().chain(a.del.iter()) {
            static_pred[pred_index[e.predicate.as_str()] as usize] = false;
        }
    }
    let cterm = |t: &Term| match t {
        Term::Param(i) => T::P(*i),
        Term::Object(n) => T::O(obj_index[n]),
    };
    let catom = |a: &crate::pddl::Atom| CAtom {
        pred: pred_index[a.predicate.as_str()],
        args: a.args.iter().map(cterm).collect(),
    };
    let schemas: Vec<Schema> = domain
        .actions
        .iter()
        .map(|a| {
            let mut s = Schema {
                params: a
                    .params
                    .iter()
                    .map(|p| {
                        p.types
                            .iter()
                            .filter_map(|t| type_index.get(t).copied())
                            .collect()
                    })
                    .collect(),
                pos: Vec::new(),
                neg: Vec::new(),
                eq: Vec::new(),
                add: a.add.iter().map(catom).collect(),
                del: a.del.iter().map(catom).collect(),
            };
            for l in &a.precondition {
                match l {
                    Literal::Atom {
                        positive: true,
                        atom,
                    } => s.pos.push(catom(atom)),
                    Literal::Atom {
                        positive: false,
                        atom,
                    } => s.neg.push(catom(atom)),
                    Literal::Equal { positive, a, b } => s.eq.push((*positive, cterm(a), cterm(b))),
                }
            }
            s
        })
        .collect();
    let mut triggers: Vec<Vec<(usize, usize)>> = vec![Vec::new(); pred_names.len()];
    for (si, s) in schemas.iter().enumerate() {
        for (j, a) in s.pos.iter().enumerate() {
            triggers[a.pred as usize].push((si, j));
        }
    }
    let obj_len: Vec<usize> = obj_names.iter().map(String::len).collect();
    let pred_len: Vec<usize> = pred_names.iter().map(String::len).collect();
    let schema_len: Vec<usize> = domain.actions.iter().map(|a| a.name.len()).collect();
    let mut g = Grounder {
        schemas: &schemas,
        obj_is: &obj_is,
        type_objects: &type_objects,
        facts: Vec::new(),
        fact_id: HashMap::new(),
        by_pred: vec![Vec::new(); pred_names.len()],
        by_arg: arity
            .iter()
            .map(|&k| vec![vec![Vec::new(); obj_names.len()]; k])
            .collect(),
        queue: VecDeque::new(),
        actions: Vec::new(),
        action_seen: HashSet::new(),
        static_pred: &static_pred,
        init_static: HashSet::new(),
        budget,
        obj_len: &obj_len,
        pred_len: &pred_len,
        schema_len: &schema_len,
    };
    for a in &problem.init {
        let p = pred_index[a.predicate.as_str()];
        let args: Vec<u32> = a.args.iter().map(|n| obj_index[n]).collect();
        if static_pred[p as usize] {
            g.init_static.insert((p, args.clone()));
        }
        g.intern(p, args)?;
    }
    // Schemas without positive preconditions fire once, unconditionally.
    for (si, s) in schemas.iter().enumerate() {
        if s.pos.is_empty() {
            let mut binding = vec![NONE; s.params.len()];
            g.complete(si, &mut binding)?;
        }
    }
    while let Some(f) = g.queue.pop_front() {
        g.process(f, &triggers)?;
    }

    // Keep the fluent facts, sorted.
    let mut fluent: Vec<u32> = (0..g.facts.len() as u32)
        .filter(|&f| !static_pred[g.facts[f as usize].0 as usize])
        .collect();
    fluent.sort_by(|&a, &b| g.facts[a as usize].cmp(&g.facts[b as usize]));
    let mut new_id: HashMap<(u32, Vec<u32>), u32> = HashMap::new();
    let mut facts = Vec::with_capacity(fluent.len());
    let mut fact_atoms = Vec::with_capacity(fluent.len());
    for (i, &f) in fluent.iter().enumerate() {
        let (p, args) = &g.facts[f as usize];
        new_id.insert((*p, args.clone()), i as u32);
        let names: Vec<String> = args
            .iter()
            .map(|&o| obj_names[o as usize].clone())
            .collect();
        facts.push(if names.is_empty() {
            format!("({})", pred_names[*p as usize])
        } else {
            format!("({} {})", pred_names[*p as usize], names.join(" "))
        });
        fact_atoms.push((pred_names[*p as usize].clone(), names));
    }

    let unit_cost = !problem.minimize_total_cost;
    let fvalues: HashMap<(&str, Vec<u32>), u64> = problem
        .function_values
        .iter()
        .map(|(n, args, v)| {
            (
                (n.as_str(), args.iter().map(|a| obj_index[a]).collect()),
                *v,
            )
        })
        .collect();

    // The hash indices are not needed any more: free them before the operators are built.
    g.action_seen = HashSet::new();
    g.fact_id = HashMap::new();
    g.by_arg = Vec::new();
    let mut actions = std::mem::take(&mut g.actions);
    actions.sort();
    // Each operator is built from its (schema, binding) alone, so the operators are built
    // in parallel on rayon's current pool, a chunk of CLOCK_EVERY at a time (the clock is
    // read between chunks), and kept in the sorted order of `actions`; an error is the
    // first one in that order. The task is the same on any number of threads.
    let build = |&(si, ref binding): &(usize, Vec<u32>)| -> Result<Option<Operator>, TaskError> {
        let s = &schemas[si];
        let a = &domain.actions[si];
        let inst = |atom: &CAtom| -> (u32, Vec<u32>) {
            (
                atom.pred,
                atom.args
                    .iter()
                    .map(|t| match *t {
                        T::O(c) => c,
                        T::P(p) => binding[p],
                    })
                    .collect(),
            )
        };
        let mut pre: Vec<u32> = s
            .pos
            .iter()
            .filter(|x| !static_pred[x.pred as usize])
            .map(|x| new_id[&inst(x)])
            .collect();
        let mut pre_neg: Vec<u32> = s
            .neg
            .iter()
            .filter(|x| !static_pred[x.pred as usize])
            .filter_map(|x| new_id.get(&inst(x)).copied())
            .collect();
        let mut add: Vec<u32> = s.add.iter().map(|x| new_id[&inst(x)]).collect();
        let mut del: Vec<u32> = s
            .del
            .iter()
            .filter_map(|x| new_id.get(&inst(x)).copied())
            .collect();
        for v in [&mut pre, &mut pre_neg, &mut add, &mut del] {
            v.sort_unstable();
            v.dedup();
        }
        del.retain(|f| add.binary_search(f).is_err());
        if pre_neg.iter().any(|f| pre.binary_search(f).is_ok()) {
            return Ok(None); // contradictory precondition: never applicable
        }
        let cost = if unit_cost {
            1
        } else {
            match &a.cost {
                None => 0,
                Some(CostExpr::Constant(c)) => *c,
                Some(CostExpr::Function { name, args }) => {
                    let key: Vec<u32> = args
                        .iter()
                        .map(|t| match cterm(t) {
                            T::O(c) => c,
                            T::P(p) => binding[p],
                        })
                        .collect();
                    match fvalues.get(&(name.as_str(), key.clone())) {
                        Some(&v) => v,
                        None => {
                            let names: Vec<&str> = key
                                .iter()
                                .map(|&o| obj_names[o as usize].as_str())
                                .collect();
                            // The place is the action whose cost needs the value: the
                            // problem has no position for a value it lacks.
                            return Err(TaskError::Parse {
                                file: domain.file.clone(),
                                line: a.pos.line,
                                column: a.pos.column,
                                message: format!(
                                    "the cost of action `{}` needs `({} {})`, which the `:init` of {} does not give",
                                    clip(&a.name),
                                    clip(name),
                                    clip_to(&names.join(" "), 2 * ECHO_LIMIT),
                                    problem.file
                                ),
                            });
                        }
                    }
                }
            }
        };
        let names: Vec<&str> = binding
            .iter()
            .map(|&o| obj_names[o as usize].as_str())
            .collect();
        let name = if names.is_empty() {
            format!("({})", a.name)
        } else {
            format!("({} {})", a.name, names.join(" "))
        };
        Ok(Some(Operator {
            name,
            pre,
            pre_neg,
            add,
            del,
            cost,
        }))
    };
    let mut operators = Vec::with_capacity(actions.len());
    for chunk in actions.chunks(CLOCK_EVERY as usize) {
        g.budget.tick_many(chunk.len() as u64, operators.len())?;
        let built: Vec<Result<Option<Operator>, TaskError>> =
            if chunk.len() > 1 && rayon::current_num_threads() > 1 {
                use rayon::prelude::*;
                chunk.par_iter().map(build).collect()
            } else {
                chunk.iter().map(build).collect()
            };
        for op in built {
            if let Some(op) = op? {
                operators.push(op);
            }
        }
    }

    let mut init: Vec<u32> = problem
        .init
        .iter()
        .filter_map(|a| {
            new_id
                .get(&(
                    pred_index[a.predicate.as_str()],
                    a.args.iter().map(|n| obj_index[n]).collect(),
                ))
                .copied()
        })
        .collect();
    init.sort_unstable();
    init.dedup();
    let mut goal = Vec::new();
    let mut goal_neg = Vec::new();
    let mut goal_reachable = true;
    for l in &problem.goal {
        match l {
            Literal::Atom { positive, atom } => {
                let p = pred_index[atom.predicate.as_str()];
                let args: Vec<u32> = atom
                    .args
                    .iter()
                    .map(|t| match t {
                        Term::Object(n) => obj_index[n],
                        Term::Param(_) => unreachable!("goals have no parameters"),
                    })
                    .collect();
                if static_pred[p as usize] {
                    if g.init_static.contains(&(p, args)) != *positive {
                        goal_reachable = false;
                    }
                } else {
                    match (new_id.get(&(p, args)), positive) {
                        (Some(&f), true) => goal.push(f),
                        (None, true) => goal_reachable = false,
                        (Some(&f), false) => goal_neg.push(f),
                        (None, false) => {}
                    }
                }
            }
            Literal::Equal { positive, a, b } => {
                if (a == b) != *positive {
                    goal_reachable = false;
                }
            }
        }
    }
    goal.sort_unstable();
    goal.dedup();
    goal_neg.sort_unstable();
    goal_neg.dedup();
    if goal.iter().any(|f| goal_neg.binary_search(f).is_ok()) {
        goal_reachable = false;
    }
    Ok(Task {
        domain: domain.name.clone(),
        problem: problem.name.clone(),
        facts,
        fact_atoms,
        operators,
        init,
        goal,
        goal_neg,
        goal_reachable,
        unit_cost,
    })
}
