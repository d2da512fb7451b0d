//! The point-based Bellman backup shared by PBVI and Perseus.

use crate::pomdp::{AlphaVector, Belief, BeliefUpdater, Pomdp, Successor};

/// Scratch space for [`PointBackup::backup`].
#[derive(Clone, Debug)]
pub(crate) struct PointBackup {
    updater: BeliefUpdater,
    successors: Vec<Successor>,
    chosen: Vec<usize>,
    future: Vec<f64>,
}

/// The best vector of `gamma` at `b`: `(index, α·b)`.
pub(crate) fn best_at(gamma: &[AlphaVector], b: &Belief) -> (usize, f64) {
    let mut best = (0, f64::NEG_INFINITY);
    for (i, a) in gamma.iter().enumerate() {
        let v = a.dot(b);
        if v > best.1 {
            best = (i, v);
        }
    }
    best
}

impl PointBackup {
    pub(crate) fn new(pomdp: &Pomdp) -> Self {
        PointBackup {
            updater: BeliefUpdater::new(pomdp),
            successors: Vec::new(),
            chosen: vec![0; pomdp.num_observations()],
            future: vec![0.0; pomdp.num_states()],
        }
    }

    /// The backed-up vector at `b`:
    /// `argmax_a [R(b,a) + γ Σ_o P(o|b,a) max_{α∈Γ} α·τ(b,a,o)]`, built as
    /// `α(s) = R(s,a) + γ Σ_{s'} T(s,a,s') Σ_o O(a,s',o) α_{a,o}(s')`.
    ///
    /// Observations impossible at `b` take the vector that is best at `b` itself; any
    /// vector of Γ keeps the result a valid lower bound, and none changes its value at `b`.
    pub(crate) fn backup(
        &mut self,
        pomdp: &Pomdp,
        b: &Belief,
        gamma: &[AlphaVector],
    ) -> AlphaVector {
        let default = best_at(gamma, b).0;
        let mut best_action = 0;
        let mut best_q = f64::NEG_INFINITY;
        let mut best_choice: Vec<usize> = vec![default; pomdp.num_observations()];
        for a in 0..pomdp.num_actions() {
            self.updater.successors(pomdp, b, a, &mut self.successors);
            let mut q = b.dot(pomdp.rewards(a));
            self.chosen.iter_mut().for_each(|c| *c = default);
            let mut future = 0.0;
            for succ in &self.successors {
                let (i, v) = best_at(gamma, &succ.belief);
                self.chosen[succ.observation] = i;
                future += succ.probability * v;
            }
            q += pomdp.discount() * future;
            if q > best_q {
                best_q = q;
                best_action = a;
                best_choice.copy_from_slice(&self.chosen);
            }
        }
        self.vector(pomdp, best_action, &best_choice, gamma)
    }

    /// `α(s) = R(s,a) + γ Σ_{s'} T(s,a,s') Σ_o O(a,s',o) Γ[choice[o]](s')`.
    pub(crate) fn vector(
        &mut self,
        pomdp: &Pomdp,
        a: usize,
        choice: &[usize],
        gamma: &[AlphaVector],
    ) -> AlphaVector {
        let obs = pomdp.observation_table(a);
        for (s2, f) in self.future.iter_mut().enumerate() {
            let (idx, val) = obs.row(s2);
            let mut sum = 0.0;
            for (&o, &p) in idx.iter().zip(val) {
                sum += p * gamma[choice[o as usize]].values[s2];
            }
            *f = sum;
        }
        let t = pomdp.transition_table(a);
        let r = pomdp.rewards(a);
        let g = pomdp.discount();
        let values = (0..pomdp.num_states())
            .map(|s| {
                let (idx, val) = t.row(s);
                let mut sum = 0.0;
                for (&j, &p) in idx.iter().zip(val) {
                    sum += p * self.future[j as usize];
                }
                r[s] + g * sum
            })
            .collect();
        AlphaVector { action: a, values }
    }
}
