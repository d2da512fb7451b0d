//! h_max, h_add and h_FF: one generalised Dijkstra over the delete relaxation.

use super::Heuristic;
use crate::task::{Task, has};
use std::cmp::Reverse;
use std::collections::BinaryHeap;

/// Which relaxation heuristic [`Relaxed`] computes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum RelaxedKind {
    /// h_max: an operator's precondition costs the most expensive of its facts.
    Max,
    /// h_add: an operator's precondition costs the sum of its facts' costs.
    Add,
    /// h_FF: the cost of the relaxed plan read off h_add's best supporters.
    Ff,
}

pub(crate) const INF: u64 = u64::MAX / 4;

/// Compressed sparse rows: `rows[i]` is `data[start[i]..start[i + 1]]`.
#[derive(Clone, Debug, Default)]
pub(crate) struct Csr {
    start: Vec<u32>,
    data: Vec<u32>,
}

impl Csr {
    pub(crate) fn from_rows(rows: &[Vec<u32>]) -> Self {
        let mut start = Vec::with_capacity(rows.len() + 1);
        let mut data = Vec::new();
        start.push(0);
        for r in rows {
            data.extend_from_slice(r);
            start.push(data.len() as u32);
        }
        Csr { start, data }
    }

    #[inline(always)]
    pub(crate) fn row_start(&self, i: usize) -> usize {
        self.start[i] as usize
    }

    #[inline(always)]
    pub(crate) fn at(&self, k: usize) -> u32 {
        self.data[k]
    }

    #[inline(always)]
    pub(crate) fn row(&self, i: usize) -> &[u32] {
        &self.data[self.start[i] as usize..self.start[i + 1] as usize]
    }
}

/// A monotone priority queue for Dijkstra-like sweeps with integer keys: one bucket per
/// key below 2^16 (O(1) push and pop), a binary heap above.
#[derive(Clone, Debug, Default)]
pub(crate) struct BucketQueue {
    buckets: Vec<Vec<u32>>,
    cur: usize,
    used: usize,
    overflow: BinaryHeap<Reverse<(u64, u32)>>,
}

const BUCKETS: u64 = 1 << 16;

impl BucketQueue {
    #[inline]
    pub(crate) fn push(&mut self, c: u64, f: u32) {
        if c < BUCKETS {
            let c = c as usize;
            if c >= self.buckets.len() {
                self.buckets.resize_with(c + 1, Vec::new);
            }
            self.buckets[c].push(f);
            self.used = self.used.max(c + 1);
        } else {
            self.overflow.push(Reverse((c, f)));
        }
    }

    #[inline]
    pub(crate) fn pop(&mut self) -> Option<(u64, u32)> {
        while self.cur < self.used {
            if let Some(f) = self.buckets[self.cur].pop() {
                return Some((self.cur as u64, f));
            }
            self.cur += 1;
        }
        self.overflow.pop().map(|Reverse(x)| x)
    }

    pub(crate) fn clear(&mut self) {
        for b in &mut self.buckets[..self.used] {
            b.clear();
        }
        self.cur = 0;
        self.used = 0;
        self.overflow.clear();
    }
}

/// h_max, h_add or h_FF for a task.
///
/// # Guarantees
/// h_max is admissible and consistent; h_add and h_FF are neither but inform greedy search
/// well. `None` (dead end) is returned exactly when a goal fact is unreachable in the
/// delete relaxation from the state, which proves that no plan exists from it. h_FF's
/// preferred operators are the relaxed plan's operators applicable in the state
/// (Hoffmann and Nebel's helpful actions, as Fast Downward defines them).
///
/// # Complexity
/// O((|F| + Σ|pre| + Σ|add|) log |F|) per evaluation.
///
/// # References
/// Bonet and Geffner, "Planning as heuristic search", AIJ 2001 (h_max, h_add);
/// Hoffmann and Nebel, "The FF planning system", JAIR 2001 (h_FF, helpful actions).
#[derive(Clone, Debug)]
pub struct Relaxed<'t> {
    task: &'t Task,
    kind: RelaxedKind,
    pre_of: Csr,
    pre: Csr,
    add: Csr,
    npre: Vec<u32>,
    cost: Vec<u64>,
    no_pre: Vec<u32>,
    goal: Vec<u32>,
    goal_mask: Vec<bool>,
    // scratch
    fact_cost: Vec<u64>,
    supporter: Vec<u32>,
    unsat: Vec<u32>,
    acc: Vec<u64>,
    heap: BucketQueue,
    marked_op: Vec<bool>,
    marked_fact: Vec<bool>,
    stack: Vec<u32>,
    preferred: Vec<u32>,
}

impl<'t> Relaxed<'t> {
    /// The heuristic `kind` for `task`.
    pub fn new(task: &'t Task, kind: RelaxedKind) -> Self {
        let nf = task.facts.len();
        let mut pre_of = vec![Vec::new(); nf];
        for (i, o) in task.operators.iter().enumerate() {
            for &f in &o.pre {
                pre_of[f as usize].push(i as u32);
            }
        }
        let pre: Vec<Vec<u32>> = task.operators.iter().map(|o| o.pre.clone()).collect();
        let add: Vec<Vec<u32>> = task.operators.iter().map(|o| o.add.clone()).collect();
        let no = task.operators.len();
        Relaxed {
            task,
            kind,
            pre_of: Csr::from_rows(&pre_of),
            pre: Csr::from_rows(&pre),
            add: Csr::from_rows(&add),
            npre: task.operators.iter().map(|o| o.pre.len() as u32).collect(),
            cost: task.operators.iter().map(|o| o.cost).collect(),
            no_pre: (0..no as u32)
                .filter(|&o| task.operators[o as usize].pre.is_empty())
                .collect(),
            goal: task.goal.clone(),
            goal_mask: (0..nf as u32)
                .map(|f| task.goal.binary_search(&f).is_ok())
                .collect(),
            fact_cost: vec![INF; nf],
            supporter: vec![u32::MAX; nf],
            unsat: vec![0; no],
            acc: vec![0; no],
            heap: BucketQueue::default(),
            marked_op: vec![false; no],
            marked_fact: vec![false; nf],
            stack: Vec::new(),
            preferred: Vec::new(),
        }
    }

    /// The cost of fact `f` in the last evaluation (h_max or h_add value; `None` if unreachable).
    pub fn fact_cost(&self, f: u32) -> Option<u64> {
        let c = self.fact_cost[f as usize];
        (c < INF).then_some(c)
    }

    #[inline]
    fn enable(&mut self, o: usize, base: u64) {
        let val = base.saturating_add(self.cost[o]).min(INF);
        for &e in self.add.row(o) {
            if val < self.fact_cost[e as usize] {
                self.fact_cost[e as usize] = val;
                self.supporter[e as usize] = o as u32;
                self.heap.push(val, e);
            }
        }
    }

    fn explore(&mut self, s: &[u64]) -> bool {
        let max = self.kind == RelaxedKind::Max;
        self.fact_cost.fill(INF);
        self.unsat.copy_from_slice(&self.npre);
        self.acc.fill(0);
        self.heap.clear();
        for f in crate::task::true_facts(s) {
            if (f as usize) < self.fact_cost.len() {
                self.fact_cost[f as usize] = 0;
                self.supporter[f as usize] = u32::MAX;
                self.heap.push(0, f);
            }
        }
        for i in 0..self.no_pre.len() {
            let o = self.no_pre[i] as usize;
            self.enable(o, 0);
        }
        let mut goals_left = self.goal.iter().filter(|&&g| !has(s, g)).count();
        if goals_left == 0 {
            return true;
        }
        while let Some((c, f)) = self.heap.pop() {
            if c > self.fact_cost[f as usize] {
                continue;
            }
            if self.goal_mask[f as usize] && !has(s, f) {
                goals_left -= 1;
                if goals_left == 0 {
                    return true;
                }
            }
            let (start, end) = (
                self.pre_of.start[f as usize] as usize,
                self.pre_of.start[f as usize + 1] as usize,
            );
            for k in start..end {
                let o = self.pre_of.data[k] as usize;
                self.acc[o] = if max {
                    self.acc[o].max(c)
                } else {
                    self.acc[o].saturating_add(c)
                };
                self.unsat[o] -= 1;
                if self.unsat[o] == 0 {
                    let base = self.acc[o];
                    self.enable(o, base);
                }
            }
        }
        false
    }
}

impl Heuristic for Relaxed<'_> {
    fn evaluate(&mut self, s: &[u64]) -> Option<u64> {
        self.preferred.clear();
        if !self.task.goal_reachable {
            return None;
        }
        if !self.explore(s) {
            return None;
        }
        match self.kind {
            RelaxedKind::Max => Some(
                self.goal
                    .iter()
                    .map(|&g| self.fact_cost[g as usize])
                    .max()
                    .unwrap_or(0),
            ),
            RelaxedKind::Add => Some(
                self.goal
                    .iter()
                    .map(|&g| self.fact_cost[g as usize])
                    .fold(0u64, |a, b| a.saturating_add(b)),
            ),
            RelaxedKind::Ff => {
                let mut h = 0u64;
                self.stack.clear();
                for &g in &self.goal {
                    if !self.marked_fact[g as usize] {
                        self.marked_fact[g as usize] = true;
                        self.stack.push(g);
                    }
                }
                let mut touched_facts = self.stack.clone();
                let mut touched_ops = Vec::new();
                while let Some(f) = self.stack.pop() {
                    if has(s, f) {
                        continue;
                    }
                    let o = self.supporter[f as usize] as usize;
                    if self.marked_op[o] {
                        continue;
                    }
                    self.marked_op[o] = true;
                    touched_ops.push(o as u32);
                    h += self.cost[o];
                    for &p in self.pre.row(o) {
                        if !self.marked_fact[p as usize] {
                            self.marked_fact[p as usize] = true;
                            touched_facts.push(p);
                            self.stack.push(p);
                        }
                    }
                }
                for &o in &touched_ops {
                    self.marked_op[o as usize] = false;
                    if self.task.applicable(o as usize, s) {
                        self.preferred.push(o);
                    }
                }
                for f in touched_facts {
                    self.marked_fact[f as usize] = false;
                }
                self.preferred.sort_unstable();
                Some(h)
            }
        }
    }

    fn preferred(&self) -> &[u32] {
        &self.preferred
    }

    fn name(&self) -> &'static str {
        match self.kind {
            RelaxedKind::Max => "hmax",
            RelaxedKind::Add => "hadd",
            RelaxedKind::Ff => "hff",
        }
    }
}
