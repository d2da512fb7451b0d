//! The LM-cut heuristic (Helmert and Domshlak 2009).

use super::Heuristic;
use super::relaxed::{BucketQueue, Csr, INF};
use crate::task::Task;

/// LM-cut: repeatedly computes h_max, builds the justification graph (each operator's
/// costliest precondition to each of its effects), cuts it between the state and the goal
/// zone, and counts the cheapest operator of the cut as a landmark whose cost is then
/// subtracted from every operator in the cut.
///
/// Two artificial facts make every operator have a precondition (`⊤`, true in every state)
/// and the goal a single fact (`⊥`, added by a zero-cost end operator needing all goals).
///
/// # Guarantees
/// Admissible (the landmarks form a cost partitioning), and at least h_max. `None`
/// exactly when the goal is unreachable in the delete relaxation.
///
/// # Complexity
/// O(L · (|F| + Σ|pre| + Σ|add|) log |F|) per state for L landmarks.
///
/// # References
/// Helmert and Domshlak, "Landmarks, critical paths and abstractions: what's the
/// difference anyway?", ICAPS 2009.
#[derive(Clone, Debug)]
pub struct LmCut<'t> {
    task: &'t Task,
    nf: usize, // facts including ⊤ (nf - 2) and ⊥ (nf - 1)
    pre: Csr,
    add: Csr,
    pre_of: Csr,
    achievers: Csr,
    base_cost: Vec<u64>,
    // scratch
    cost: Vec<u64>,
    hmax: Vec<u64>,
    pc: Vec<u32>,
    unsat: Vec<u32>,
    zone: Vec<u8>, // 1 = goal zone, 2 = reached before the zone
    heap: BucketQueue,
    stack: Vec<u32>,
    cut: Vec<u32>,
}

impl<'t> LmCut<'t> {
    /// LM-cut for `task`.
    pub fn new(task: &'t Task) -> Self {
        let n = task.facts.len();
        let top = n as u32;
        let bot = n as u32 + 1;
        let nf = n + 2;
        let mut pre: Vec<Vec<u32>> = task
            .operators
            .iter()
            .map(|o| {
                if o.pre.is_empty() {
                    vec![top]
                } else {
                    o.pre.clone()
                }
            })
            .collect();
        let mut add: Vec<Vec<u32>> = task.operators.iter().map(|o| o.add.clone()).collect();
        let mut base_cost: Vec<u64> = task.operators.iter().map(|o| o.cost).collect();
        // the end operator
        pre.push(if task.goal.is_empty() {
            vec![top]
        } else {
            task.goal.clone()
        });
        add.push(vec![bot]);
        base_cost.push(0);
        let no = pre.len();
        let mut pre_of = vec![Vec::new(); nf];
        let mut achievers = vec![Vec::new(); nf];
        for o in 0..no {
            for &f in &pre[o] {
                pre_of[f as usize].push(o as u32);
            }
            for &f in &add[o] {
                achievers[f as usize].push(o as u32);
            }
        }
        LmCut {
            task,
            nf,
            pre: Csr::from_rows(&pre),
            add: Csr::from_rows(&add),
            pre_of: Csr::from_rows(&pre_of),
            achievers: Csr::from_rows(&achievers),
            base_cost,
            cost: vec![0; no],
            hmax: vec![INF; nf],
            pc: vec![u32::MAX; no],
            unsat: vec![0; no],
            zone: vec![0; nf],
            heap: BucketQueue::default(),
            stack: Vec::new(),
            cut: Vec::new(),
        }
    }

    /// Brings h_max up to date after the costs of the cut's operators went down: only
    /// values that can decrease are touched, in Dijkstra order from the cut's effects
    /// (costs only decrease, so reachability and the other values stay as they are).
    fn update_hmax(&mut self) {
        self.heap.clear();
        for i in 0..self.cut.len() {
            let o = self.cut[i] as usize;
            let val = self.hmax[self.pc[o] as usize]
                .saturating_add(self.cost[o])
                .min(INF);
            for &e in self.add.row(o) {
                if val < self.hmax[e as usize] {
                    self.hmax[e as usize] = val;
                    self.heap.push(val, e);
                }
            }
        }
        while let Some((c, f)) = self.heap.pop() {
            if c > self.hmax[f as usize] {
                continue;
            }
            for k in self.pre_of.row_start(f as usize)..self.pre_of.row_start(f as usize + 1) {
                let o = self.pre_of.at(k) as usize;
                if self.unsat[o] != 0 {
                    continue;
                }
                // The costliest precondition (first one on ties) is the new choice.
                let mut best = u32::MAX;
                let mut bv = 0u64;
                for &p in self.pre.row(o) {
                    let v = self.hmax[p as usize];
                    if best == u32::MAX || v > bv {
                        best = p;
                        bv = v;
                    }
                }
                // Keep the old choice while it is still a costliest precondition.
                if self.hmax[self.pc[o] as usize] < bv {
                    self.pc[o] = best;
                }
                let val = bv.saturating_add(self.cost[o]).min(INF);
                for &e in self.add.row(o) {
                    if val < self.hmax[e as usize] {
                        self.hmax[e as usize] = val;
                        self.heap.push(val, e);
                    }
                }
            }
        }
    }

    /// h_max under the current costs; also the precondition choice function.
    fn compute_hmax(&mut self, s: &[u64]) {
        let n = self.nf - 2;
        self.hmax.fill(INF);
        for (o, u) in self.unsat.iter_mut().enumerate() {
            *u = self.pre.row(o).len() as u32;
        }
        self.heap.clear();
        for f in crate::task::true_facts(s)
            .filter(|&f| (f as usize) < n)
            .chain(std::iter::once(n as u32))
        {
            self.hmax[f as usize] = 0;
            self.heap.push(0, f);
        }
        while let Some((c, f)) = self.heap.pop() {
            if c > self.hmax[f as usize] {
                continue;
            }
            for k in self.pre_of.row_start(f as usize)..self.pre_of.row_start(f as usize + 1) {
                let o = self.pre_of.at(k) as usize;
                self.unsat[o] -= 1;
                if self.unsat[o] == 0 {
                    // f is the last (hence costliest) precondition settled: the choice.
                    self.pc[o] = f;
                    let val = c.saturating_add(self.cost[o]).min(INF);
                    for &e in self.add.row(o) {
                        if val < self.hmax[e as usize] {
                            self.hmax[e as usize] = val;
                            self.heap.push(val, e);
                        }
                    }
                }
            }
        }
    }
}

impl Heuristic for LmCut<'_> {
    fn evaluate(&mut self, s: &[u64]) -> Option<u64> {
        if !self.task.goal_reachable {
            return None;
        }
        let bot = self.nf - 1;
        self.cost.copy_from_slice(&self.base_cost);
        self.compute_hmax(s);
        if self.hmax[bot] >= INF {
            return None;
        }
        let mut h = 0u64;
        while self.hmax[bot] > 0 {
            // Goal zone: facts from which ⊥ is reached through zero-cost justification edges.
            self.zone.fill(0);
            self.zone[bot] = 1;
            self.stack.clear();
            self.stack.push(bot as u32);
            while let Some(f) = self.stack.pop() {
                for k in
                    self.achievers.row_start(f as usize)..self.achievers.row_start(f as usize + 1)
                {
                    let o = self.achievers.at(k) as usize;
                    if self.cost[o] == 0 && self.unsat[o] == 0 {
                        let p = self.pc[o] as usize;
                        if self.zone[p] == 0 {
                            self.zone[p] = 1;
                            self.stack.push(p as u32);
                        }
                    }
                }
            }
            // Forward from the state (and ⊤) without entering the zone; collect the cut.
            self.cut.clear();
            self.stack.clear();
            let n = self.nf - 2;
            for f in crate::task::true_facts(s)
                .filter(|&f| (f as usize) < n)
                .chain(std::iter::once(n as u32))
            {
                if self.zone[f as usize] == 0 {
                    self.zone[f as usize] = 2;
                    self.stack.push(f);
                }
            }
            while let Some(f) = self.stack.pop() {
                for k in self.pre_of.row_start(f as usize)..self.pre_of.row_start(f as usize + 1) {
                    let o = self.pre_of.at(k) as usize;
                    if self.unsat[o] != 0 || self.pc[o] != f {
                        continue;
                    }
                    let mut in_cut = false;
                    for &e in self.add.row(o) {
                        match self.zone[e as usize] {
                            1 => in_cut = true,
                            0 => {
                                self.zone[e as usize] = 2;
                                self.stack.push(e);
                            }
                            _ => {}
                        }
                    }
                    if in_cut {
                        self.cut.push(o as u32);
                    }
                }
            }
            let m = self
                .cut
                .iter()
                .map(|&o| self.cost[o as usize])
                .min()
                .unwrap_or(0);
            debug_assert!(m > 0, "an LM-cut landmark has positive cost");
            if m == 0 {
                break;
            }
            h += m;
            for &o in &self.cut {
                self.cost[o as usize] -= m;
            }
            self.update_hmax();
        }
        Some(h)
    }

    fn name(&self) -> &'static str {
        "lmcut"
    }
}
