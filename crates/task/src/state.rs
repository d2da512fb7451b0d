//! State storage and successor generation for search over a ground [`Task`].

use crate::task::{Task, has};

const EMPTY: u64 = u64::MAX;

/// Every state a search has seen, packed in one arena of `u64` words, with an
/// open-addressing hash table for duplicate detection. A state is named by its id
/// (the order of first insertion).
#[derive(Clone, Debug)]
pub struct StateRegistry {
    words: usize,
    data: Vec<u64>,
    table: Vec<u64>, // (hash >> 32) << 32 | id, or EMPTY
    len: usize,
}

#[inline]
fn hash_words(s: &[u64]) -> u64 {
    let mut h: u64 = 0x9E37_79B9_7F4A_7C15;
    for &w in s {
        h = (h ^ w).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        h ^= h >> 31;
    }
    h ^ (h >> 29)
}

impl StateRegistry {
    /// An empty registry for states of `words` words.
    pub fn new(words: usize) -> Self {
        StateRegistry {
            words,
            data: Vec::new(),
            table: vec![EMPTY; 1024],
            len: 0,
        }
    }

    /// The number of states stored.
    pub fn len(&self) -> usize {
        self.len
    }

    /// True when no state is stored.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }

    /// The state with id `id`.
    #[inline]
    pub fn get(&self, id: u32) -> &[u64] {
        let i = id as usize * self.words;
        &self.data[i..i + self.words]
    }

    /// Bytes used by the states and the table (for memory limits).
    pub fn bytes(&self) -> usize {
        self.data.capacity() * 8 + self.table.len() * 8
    }

    /// Inserts `s` if new; returns its id and whether it was new.
    pub fn insert(&mut self, s: &[u64]) -> (u32, bool) {
        debug_assert_eq!(s.len(), self.words);
        if (self.len + 1) * 2 > self.table.len() {
            self.grow();
        }
        let mask = self.table.len() - 1;
        let h = hash_words(s);
        let tag = h & 0xFFFF_FFFF_0000_0000;
        let mut i = h as usize & mask;
        loop {
            let e = self.table[i];
            if e == EMPTY {
                let new = self.len as u32;
                self.table[i] = tag | new as u64;
                self.data.extend_from_slice(s);
                self.len += 1;
                return (new, true);
            }
            if e & 0xFFFF_FFFF_0000_0000 == tag {
                let id = e as u32;
                if self.get(id) == s {
                    return (id, false);
                }
            }
            i = (i + 1) & mask;
        }
    }

    /// The id of `s`, if stored.
    pub fn find(&self, s: &[u64]) -> Option<u32> {
        let mask = self.table.len() - 1;
        let h = hash_words(s);
        let tag = h & 0xFFFF_FFFF_0000_0000;
        let mut i = h as usize & mask;
        loop {
            let e = self.table[i];
            if e == EMPTY {
                return None;
            }
            if e & 0xFFFF_FFFF_0000_0000 == tag && self.get(e as u32) == s {
                return Some(e as u32);
            }
            i = (i + 1) & mask;
        }
    }

    fn grow(&mut self) {
        let size = self.table.len() * 2;
        let mut table = vec![EMPTY; size];
        let mask = size - 1;
        for &e in &self.table {
            if e == EMPTY {
                continue;
            }
            let mut i = hash_words(self.get(e as u32)) as usize & mask;
            while table[i] != EMPTY {
                i = (i + 1) & mask;
            }
            table[i] = e;
        }
        self.table = table;
    }
}

/// Finds the operators applicable in a state without testing all of them.
///
/// Each operator is filed under one *trigger*: the precondition fact that occurs in the
/// fewest operators' preconditions (a specific fact such as `(on a b)` rather than
/// `(handempty)`). A state's applicable operators are found by walking its true facts and
/// testing only the operators triggered by them, plus those without preconditions.
#[derive(Clone, Debug)]
pub struct SuccessorGenerator {
    by_trigger: Vec<Vec<u32>>,
    always: Vec<u32>,
}

impl SuccessorGenerator {
    /// Builds the index for `task`.
    pub fn new(task: &Task) -> Self {
        let mut uses = vec![0u32; task.facts.len()];
        for o in &task.operators {
            for &f in &o.pre {
                uses[f as usize] += 1;
            }
        }
        let mut by_trigger = vec![Vec::new(); task.facts.len()];
        let mut always = Vec::new();
        for (i, o) in task.operators.iter().enumerate() {
            match o.pre.iter().min_by_key(|&&f| (uses[f as usize], f)) {
                Some(&f) => by_trigger[f as usize].push(i as u32),
                None => always.push(i as u32),
            }
        }
        SuccessorGenerator { by_trigger, always }
    }

    /// Writes the operators applicable in `s` into `out`, in increasing index order.
    pub fn applicable(&self, task: &Task, s: &[u64], out: &mut Vec<u32>) {
        out.clear();
        for (w, &bits) in s.iter().enumerate() {
            let mut b = bits;
            while b != 0 {
                let f = w * 64 + b.trailing_zeros() as usize;
                b &= b - 1;
                if let Some(ops) = self.by_trigger.get(f) {
                    for &o in ops {
                        let op = &task.operators[o as usize];
                        if op.pre.iter().all(|&p| has(s, p))
                            && op.pre_neg.iter().all(|&p| !has(s, p))
                        {
                            out.push(o);
                        }
                    }
                }
            }
        }
        for &o in &self.always {
            if task.applicable(o as usize, s) {
                out.push(o);
            }
        }
        out.sort_unstable();
    }
}
