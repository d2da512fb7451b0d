//! Beliefs (sparse probability distributions over states) and the Bayes filter.

use crate::error::{Result, UncertaintyError};
use crate::pomdp::Pomdp;
use rand::{Rng, RngExt};

/// Observations whose probability under a belief is at most this are treated as
/// impossible by [`BeliefUpdater::successors`]; the error this causes in any bound is
/// at most this times the largest absolute value.
pub const MIN_OBSERVATION_PROBABILITY: f64 = 1e-12;

/// A probability distribution over states, stored sparsely: the states with non-zero
/// probability in increasing order, and their probabilities.
#[derive(Clone, Debug, PartialEq, Default)]
pub struct Belief {
    states: Vec<u32>,
    probs: Vec<f64>,
}

impl Belief {
    /// A belief from `(state, probability)` pairs in any order; zeros are dropped. The
    /// probabilities are taken as given (callers normalise).
    ///
    /// # Errors
    /// A negative or non-finite probability, or a state listed twice.
    pub fn from_pairs(mut pairs: Vec<(u32, f64)>) -> Result<Self> {
        pairs.sort_by_key(|e| e.0);
        let mut b = Belief::default();
        for (s, p) in pairs {
            if !(p.is_finite() && p >= 0.0) {
                return Err(UncertaintyError::InvalidModel(format!(
                    "belief probability {p} of state {s}"
                )));
            }
            if b.states.last() == Some(&s) {
                return Err(UncertaintyError::InvalidModel(format!(
                    "belief lists state {s} twice"
                )));
            }
            if p > 0.0 {
                b.states.push(s);
                b.probs.push(p);
            }
        }
        Ok(b)
    }

    /// A belief from a dense vector (zeros dropped).
    pub fn from_dense(p: &[f64]) -> Self {
        let mut b = Belief::default();
        for (s, &v) in p.iter().enumerate() {
            if v != 0.0 {
                b.states.push(s as u32);
                b.probs.push(v);
            }
        }
        b
    }

    /// Certainty of state `s`.
    pub fn point(s: usize) -> Self {
        Belief {
            states: vec![s as u32],
            probs: vec![1.0],
        }
    }

    /// The uniform belief over `n` states.
    pub fn uniform(n: usize) -> Self {
        Belief {
            states: (0..n as u32).collect(),
            probs: vec![1.0 / n as f64; n],
        }
    }

    /// Builds from sorted parallel vectors (crate-internal: callers guarantee order).
    pub(crate) fn from_sorted(states: Vec<u32>, probs: Vec<f64>) -> Self {
        Belief { states, probs }
    }

    /// Number of states with non-zero probability.
    pub fn support_len(&self) -> usize {
        self.states.len()
    }

    /// The states with non-zero probability, in increasing order.
    pub fn states(&self) -> &[u32] {
        &self.states
    }

    /// Their probabilities.
    pub fn probs(&self) -> &[f64] {
        &self.probs
    }

    /// `(state, probability)` pairs in increasing state order.
    pub fn iter(&self) -> impl Iterator<Item = (usize, f64)> + '_ {
        self.states
            .iter()
            .zip(&self.probs)
            .map(|(&s, &p)| (s as usize, p))
    }

    /// The probability of state `s`.
    pub fn prob(&self, s: usize) -> f64 {
        match self.states.binary_search(&(s as u32)) {
            Ok(k) => self.probs[k],
            Err(_) => 0.0,
        }
    }

    /// The sum of the probabilities (1 for a normalised belief).
    pub fn total(&self) -> f64 {
        self.probs.iter().sum()
    }

    /// A dense copy over `n` states.
    pub fn to_dense(&self, n: usize) -> Vec<f64> {
        let mut v = vec![0.0; n];
        for (s, p) in self.iter() {
            v[s] = p;
        }
        v
    }

    /// `Σ_s b(s) v(s)`.
    ///
    /// When the support is a run of consecutive states (as in RockSample, where the
    /// robot's position is known and only the rocks are uncertain) the product runs over
    /// two contiguous slices, which the compiler vectorises.
    #[inline]
    pub fn dot(&self, v: &[f64]) -> f64 {
        let n = self.states.len();
        if n == 0 {
            return 0.0;
        }
        let first = self.states[0] as usize;
        if self.states[n - 1] as usize - first + 1 == n {
            let values = &v[first..first + n];
            let mut acc = [0.0f64; 4];
            let mut chunks_p = self.probs.chunks_exact(4);
            let mut chunks_v = values.chunks_exact(4);
            for (p, x) in (&mut chunks_p).zip(&mut chunks_v) {
                for k in 0..4 {
                    acc[k] += p[k] * x[k];
                }
            }
            let mut sum = (acc[0] + acc[1]) + (acc[2] + acc[3]);
            for (p, x) in chunks_p.remainder().iter().zip(chunks_v.remainder()) {
                sum += p * x;
            }
            return sum;
        }
        let mut sum = 0.0;
        for (&s, &p) in self.states.iter().zip(&self.probs) {
            sum += p * v[s as usize];
        }
        sum
    }

    /// The L1 distance `Σ_s |b(s) − c(s)|`.
    pub fn l1_distance(&self, other: &Belief) -> f64 {
        let (mut i, mut j, mut d) = (0, 0, 0.0);
        while i < self.states.len() || j < other.states.len() {
            let si = self.states.get(i).copied().unwrap_or(u32::MAX);
            let sj = other.states.get(j).copied().unwrap_or(u32::MAX);
            if si == sj {
                d += (self.probs[i] - other.probs[j]).abs();
                i += 1;
                j += 1;
            } else if si < sj {
                d += self.probs[i];
                i += 1;
            } else {
                d += other.probs[j];
                j += 1;
            }
        }
        d
    }

    /// The entropy in bits.
    pub fn entropy(&self) -> f64 {
        -self
            .probs
            .iter()
            .filter(|&&p| p > 0.0)
            .map(|&p| p * p.log2())
            .sum::<f64>()
    }

    /// A state drawn from the belief.
    pub fn sample_state<R: Rng + ?Sized>(&self, rng: &mut R) -> usize {
        let total = self.total();
        let mut u: f64 = rng.random::<f64>() * total;
        for (&s, &p) in self.states.iter().zip(&self.probs) {
            if u < p {
                return s as usize;
            }
            u -= p;
        }
        *self
            .states
            .last()
            .expect("an empty belief has no state to sample") as usize
    }

    /// A hash of the exact contents (used to merge identical beliefs).
    pub(crate) fn fingerprint(&self) -> u64 {
        let mut h: u64 = 0xcbf2_9ce4_8422_2325;
        for (&s, &p) in self.states.iter().zip(&self.probs) {
            h = (h ^ s as u64).wrapping_mul(0x0000_0100_0000_01b3);
            h = (h ^ p.to_bits()).wrapping_mul(0x0000_0100_0000_01b3);
        }
        h
    }
}

/// One outcome of acting on a belief: the observation, its probability
/// `P(o | b, a)` and the posterior belief `τ(b, a, o)`.
#[derive(Clone, Debug, PartialEq)]
pub struct Successor {
    /// The observation.
    pub observation: usize,
    /// `P(o | b, a)`.
    pub probability: f64,
    /// The posterior, normalised.
    pub belief: Belief,
}

/// The Bayes filter, with scratch space so that repeated updates allocate only their
/// results.
///
/// `τ(b, a, o)(s') = O(a, s', o) Σ_s T(s, a, s') b(s) / P(o | b, a)`.
///
/// # Complexity
/// One update or the full set of successors costs `O(nnz(T_a rows of supp b) +
/// nnz(O_a rows of the reached states))` plus a sort of the reached states: for sparse
/// models it never touches the whole state space.
#[derive(Clone, Debug)]
pub struct BeliefUpdater {
    dense: Vec<f64>,
    touched: Vec<u32>,
    per_obs: Vec<Vec<(u32, f64)>>,
    obs_touched: Vec<u32>,
}

impl BeliefUpdater {
    /// Scratch space for `pomdp`.
    pub fn new(pomdp: &Pomdp) -> Self {
        BeliefUpdater {
            dense: vec![0.0; pomdp.num_states()],
            touched: Vec::new(),
            per_obs: vec![Vec::new(); pomdp.num_observations()],
            obs_touched: Vec::new(),
        }
    }

    /// Predicts `Σ_s T(s, a, ·) b(s)` into the scratch; the reached states end up sorted
    /// in `touched`.
    fn predict(&mut self, pomdp: &Pomdp, b: &Belief, a: usize) {
        let t = pomdp.transition_table(a);
        for (&s, &p) in b.states.iter().zip(&b.probs) {
            let (idx, val) = t.row(s as usize);
            for (&s2, &q) in idx.iter().zip(val) {
                let d = &mut self.dense[s2 as usize];
                if *d == 0.0 {
                    self.touched.push(s2);
                }
                *d += p * q;
            }
        }
        self.touched.sort_unstable();
    }

    fn clear(&mut self) {
        for &s in &self.touched {
            self.dense[s as usize] = 0.0;
        }
        self.touched.clear();
    }

    /// The predicted distribution over next states `Σ_s T(s, a, ·) b(s)` (its total is
    /// below one when some of `b`'s states are terminal under `a`).
    pub fn predict_states(&mut self, pomdp: &Pomdp, b: &Belief, a: usize) -> Belief {
        self.predict(pomdp, b, a);
        let probs = self
            .touched
            .iter()
            .map(|&s| self.dense[s as usize])
            .collect();
        let out = Belief::from_sorted(self.touched.clone(), probs);
        self.clear();
        out
    }

    /// `τ(b, a, o)` and `P(o | b, a)`, or `None` when the observation is impossible.
    pub fn update(
        &mut self,
        pomdp: &Pomdp,
        b: &Belief,
        a: usize,
        o: usize,
    ) -> Option<(Belief, f64)> {
        self.predict(pomdp, b, a);
        let obs = pomdp.observation_table(a);
        let mut states = Vec::new();
        let mut probs = Vec::new();
        let mut total = 0.0;
        for &s2 in &self.touched {
            let q = obs.get(s2 as usize, o);
            if q > 0.0 {
                let v = q * self.dense[s2 as usize];
                states.push(s2);
                probs.push(v);
                total += v;
            }
        }
        self.clear();
        if total <= 0.0 {
            return None;
        }
        for p in &mut probs {
            *p /= total;
        }
        Some((Belief::from_sorted(states, probs), total))
    }

    /// Every possible outcome of doing `a` in `b`, in increasing observation order,
    /// appended to `out` (which is cleared first). Their probabilities sum to the
    /// probability that the episode goes on (one without terminal states).
    pub fn successors(&mut self, pomdp: &Pomdp, b: &Belief, a: usize, out: &mut Vec<Successor>) {
        out.clear();
        self.predict(pomdp, b, a);
        let obs = pomdp.observation_table(a);
        for &s2 in &self.touched {
            let w = self.dense[s2 as usize];
            let (idx, val) = obs.row(s2 as usize);
            for (&o, &q) in idx.iter().zip(val) {
                let list = &mut self.per_obs[o as usize];
                if list.is_empty() {
                    self.obs_touched.push(o);
                }
                list.push((s2, w * q));
            }
        }
        self.clear();
        self.obs_touched.sort_unstable();
        for &o in &self.obs_touched {
            let list = &mut self.per_obs[o as usize];
            let total: f64 = list.iter().map(|e| e.1).sum();
            if total > MIN_OBSERVATION_PROBABILITY {
                let states = list.iter().map(|e| e.0).collect();
                let probs = list.iter().map(|e| e.1 / total).collect();
                out.push(Successor {
                    observation: o as usize,
                    probability: total,
                    belief: Belief::from_sorted(states, probs),
                });
            }
            list.clear();
        }
        self.obs_touched.clear();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pomdp::examples::tiger;

    #[test]
    fn listening_to_the_tiger() {
        let p = tiger();
        let mut u = BeliefUpdater::new(&p);
        let b = p.initial_belief().clone();
        let (post, prob) = u.update(&p, &b, 0, 0).unwrap();
        assert!((prob - 0.5).abs() < 1e-12);
        assert!((post.prob(0) - 0.85).abs() < 1e-12);
        // Twice the same growl: 0.85² / (0.85² + 0.15²).
        let (post2, _) = u.update(&p, &post, 0, 0).unwrap();
        assert!((post2.prob(0) - 0.7225 / (0.7225 + 0.0225)).abs() < 1e-12);
        let mut out = Vec::new();
        u.successors(&p, &post, 0, &mut out);
        assert_eq!(out.len(), 2);
        assert!((out.iter().map(|s| s.probability).sum::<f64>() - 1.0).abs() < 1e-12);
        assert_eq!(out[0].belief, post2);
        // Opening a door resets the belief.
        let (reset, _) = u.update(&p, &post2, 1, 1).unwrap();
        assert!((reset.prob(1) - 0.5).abs() < 1e-12);
    }

    #[test]
    fn belief_arithmetic() {
        let a = Belief::from_pairs(vec![(3, 0.5), (1, 0.5)]).unwrap();
        let b = Belief::point(3);
        assert_eq!(a.states(), &[1, 3]);
        assert!((a.l1_distance(&b) - 1.0).abs() < 1e-15);
        assert_eq!(a.dot(&[0.0, 2.0, 0.0, 4.0]), 3.0);
        assert!((a.entropy() - 1.0).abs() < 1e-15);
        assert!(Belief::from_pairs(vec![(1, 0.5), (1, 0.5)]).is_err());
        assert!(Belief::from_pairs(vec![(1, -0.5)]).is_err());
        let mut rng = piano_cspace::seeded_rng(3);
        let n = (0..1000).filter(|_| a.sample_state(&mut rng) == 1).count();
        assert!((400..600).contains(&n));
    }
}
