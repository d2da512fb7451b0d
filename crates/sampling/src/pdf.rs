//! A discrete distribution over items whose weights change: draw an item with
//! probability proportional to its weight, update a weight, add an item — each in
//! O(log n), with a Fenwick (binary indexed) tree of partial sums.
//!
//! EST draws the tree vertex to expand this way, with weights that fall as a vertex's
//! neighbourhood fills up.

use piano_cspace::Real;

/// Weighted sampling with updates.
///
/// # Example
/// ```
/// use piano_sampling::pdf::WeightedSampler;
/// let mut w = WeightedSampler::new();
/// w.push(1.0);
/// w.push(3.0);
/// assert_eq!(w.select(0.2), 0);   // the first quarter of the mass
/// assert_eq!(w.select(0.3), 1);
/// w.set(1, 0.0);
/// assert_eq!(w.select(0.99), 0);
/// ```
#[derive(Clone, Debug, Default)]
pub struct WeightedSampler {
    weights: Vec<Real>,
    tree: Vec<Real>,
}

impl WeightedSampler {
    /// An empty distribution.
    pub fn new() -> Self {
        Self::default()
    }

    /// Number of items.
    pub fn len(&self) -> usize {
        self.weights.len()
    }

    /// Whether there are no items.
    pub fn is_empty(&self) -> bool {
        self.weights.is_empty()
    }

    /// The weight of item `i`.
    pub fn weight(&self, i: usize) -> Real {
        self.weights[i]
    }

    /// The sum of all weights.
    pub fn total(&self) -> Real {
        let mut i = self.weights.len();
        let mut s = 0.0;
        while i > 0 {
            s += self.tree[i - 1];
            i &= i - 1;
        }
        s
    }

    /// Adds an item with weight `w` (≥ 0); its index is the previous length.
    pub fn push(&mut self, w: Real) {
        let w = w.max(0.0);
        let n = self.weights.len() + 1; // 1-based index of the new item
        // The new node covers (n - lowbit(n), n]; sum the existing children it covers.
        let low = n & n.wrapping_neg();
        let mut sum = w;
        let mut k = 1;
        while k < low {
            sum += self.tree[n - k - 1];
            k <<= 1;
        }
        self.weights.push(w);
        self.tree.push(sum);
    }

    /// Sets item `i`'s weight to `w` (≥ 0).
    pub fn set(&mut self, i: usize, w: Real) {
        let w = w.max(0.0);
        let delta = w - self.weights[i];
        self.weights[i] = w;
        let mut j = i + 1;
        while j <= self.weights.len() {
            self.tree[j - 1] += delta;
            j += j & j.wrapping_neg();
        }
    }

    /// The item at cumulative fraction `u ∈ [0, 1)` of the total weight: item `i` is
    /// chosen for a uniform `u` with probability `weight(i) / total()`.
    pub fn select(&self, u: Real) -> usize {
        let n = self.weights.len();
        assert!(n > 0, "select from an empty distribution");
        let mut target = u.clamp(0.0, 1.0) * self.total();
        let mut pos = 0usize;
        let mut step = 1usize << (usize::BITS - 1 - n.leading_zeros());
        while step > 0 {
            let next = pos + step;
            if next <= n && self.tree[next - 1] <= target {
                target -= self.tree[next - 1];
                pos = next;
            }
            step >>= 1;
        }
        // Skip zero-weight items at the boundary (rounding) and stay in range.
        let mut i = pos.min(n - 1);
        while self.weights[i] == 0.0 && i + 1 < n {
            i += 1;
        }
        while self.weights[i] == 0.0 && i > 0 {
            i -= 1;
        }
        i
    }

    /// Removes every item.
    pub fn clear(&mut self) {
        self.weights.clear();
        self.tree.clear();
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #[test]
        fn selection_follows_the_cumulative_weights(ws in proptest::collection::vec(0.0f64..5.0, 1..60), updates in proptest::collection::vec((0usize..60, 0.0f64..5.0), 0..20), u in 0.0f64..1.0) {
            let mut s = WeightedSampler::new();
            let mut w = Vec::new();
            for &x in &ws { s.push(x); w.push(x); }
            for &(i, x) in &updates { let i = i % w.len(); s.set(i, x); w[i] = x; }
            let total: f64 = w.iter().sum();
            prop_assert!((s.total() - total).abs() < 1e-9);
            prop_assume!(total > 1e-9);
            let i = s.select(u);
            let before: f64 = w[..i].iter().sum();
            prop_assert!(w[i] > 0.0);
            prop_assert!(before <= u * total + 1e-9 && u * total <= before + w[i] + 1e-9, "u {} item {} before {} w {}", u, i, before, w[i]);
        }
    }
}
