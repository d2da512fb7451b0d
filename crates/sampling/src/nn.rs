//! Nearest-neighbour structures behind one interface.
//!
//! Trees grow one state at a time and ask "which state is nearest to this sample?"
//! thousands of times per second; a roadmap asks for the k nearest, or all within a
//! radius. [`NearestNeighbors`] is that interface, in the space's own metric (so SO(2)
//! wrap-around and SE(2)/SE(3) weights are respected). [`LinearNearest`] scans every
//! state: it is exact by construction and the reference every faster structure is
//! tested against.

use piano_cspace::{Real, StateSpace};

/// An incremental nearest-neighbour index over `(state, id)` pairs, in `S`'s metric.
///
/// Ties (equal distances) are broken by the smaller id, so results are reproducible.
pub trait NearestNeighbors<S: StateSpace>: Send + Sync {
    /// Adds a state with the caller's identifier (typically its index in the planner's
    /// vertex list).
    fn add(&mut self, space: &S, state: S::State, id: usize);

    /// The id and distance of the state nearest to `query`, `None` when empty.
    fn nearest(&self, space: &S, query: &S::State) -> Option<(usize, Real)>;

    /// The `k` nearest, closest first, into `out` (cleared first).
    fn k_nearest(&self, space: &S, query: &S::State, k: usize, out: &mut Vec<(usize, Real)>);

    /// Every state within `radius` (inclusive), closest first, into `out` (cleared first).
    fn within_radius(
        &self,
        space: &S,
        query: &S::State,
        radius: Real,
        out: &mut Vec<(usize, Real)>,
    );

    /// The number of states stored.
    fn len(&self) -> usize;

    /// Whether nothing is stored.
    fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Removes everything.
    fn clear(&mut self);
}

/// Compares `(id, distance)` pairs: closer first, then smaller id.
#[inline]
pub(crate) fn by_distance_then_id(a: &(usize, Real), b: &(usize, Real)) -> std::cmp::Ordering {
    a.1.total_cmp(&b.1).then(a.0.cmp(&b.0))
}

/// The linear scan: every query looks at every state.
///
/// # Complexity
/// O(n) per query, O(1) per insertion. Exact.
#[derive(Clone, Debug)]
pub struct LinearNearest<S: StateSpace> {
    items: Vec<(S::State, usize)>,
}

impl<S: StateSpace> Default for LinearNearest<S> {
    fn default() -> Self {
        Self { items: Vec::new() }
    }
}

impl<S: StateSpace> LinearNearest<S> {
    /// An empty index.
    pub fn new() -> Self {
        Self::default()
    }
}

impl<S: StateSpace> NearestNeighbors<S> for LinearNearest<S> {
    fn add(&mut self, _space: &S, state: S::State, id: usize) {
        self.items.push((state, id));
    }

    fn nearest(&self, space: &S, query: &S::State) -> Option<(usize, Real)> {
        let mut best: Option<(usize, Real)> = None;
        for (s, id) in &self.items {
            let d = space.distance(query, s);
            match best {
                Some((bid, bd)) if d > bd || (d == bd && *id > bid) => {}
                _ => best = Some((*id, d)),
            }
        }
        best
    }

    fn k_nearest(&self, space: &S, query: &S::State, k: usize, out: &mut Vec<(usize, Real)>) {
        out.clear();
        if k == 0 {
            return;
        }
        out.extend(
            self.items
                .iter()
                .map(|(s, id)| (*id, space.distance(query, s))),
        );
        if out.len() > k {
            out.select_nth_unstable_by(k - 1, by_distance_then_id);
            out.truncate(k);
        }
        out.sort_by(by_distance_then_id);
    }

    fn within_radius(
        &self,
        space: &S,
        query: &S::State,
        radius: Real,
        out: &mut Vec<(usize, Real)>,
    ) {
        out.clear();
        out.extend(
            self.items
                .iter()
                .map(|(s, id)| (*id, space.distance(query, s)))
                .filter(|&(_, d)| d <= radius),
        );
        out.sort_by(by_distance_then_id);
    }

    fn len(&self) -> usize {
        self.items.len()
    }

    fn clear(&mut self) {
        self.items.clear();
    }
}

/// The nearest-neighbour structure planners use unless told otherwise: a GNAT, exact
/// in every space's metric.
pub fn default_nearest<S: StateSpace + 'static>() -> Box<dyn NearestNeighbors<S>> {
    Box::new(crate::gnat::Gnat::<S>::default())
}
