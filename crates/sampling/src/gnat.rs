//! GNAT, the Geometric Near-neighbour Access Tree: a metric tree that works in any
//! state space, because it needs nothing but the distance function and the triangle
//! inequality.
//!
//! # Structure
//! Each node has a pivot (one of the stored states) and either a bucket of states (a
//! leaf) or `degree` children. For every pair of children `(i, j)` the node keeps the
//! range `[min, max]` of distances from child `i`'s pivot to the states stored under
//! child `j`. A query at distance `dᵢ` from pivot `i` and with search radius `r` can skip
//! child `j` when `dᵢ − r > max(i, j)` or `dᵢ + r < min(i, j)`: by the triangle
//! inequality no state under `j` can be within `r` of the query.
//!
//! A leaf splits when its bucket outgrows `max_leaf`: `degree` pivots are chosen by
//! farthest-point sampling (deterministic), the bucket is distributed to the nearest
//! pivot, and the ranges are filled in. The tree is rebuilt from scratch whenever its size
//! doubles, which keeps it balanced while a tree planner grows one state at a time.
//!
//! # Guarantees
//! Exact: results equal the linear scan's (ties broken by the smaller id), for any true
//! metric — the wrap-around of SO(2) and Tⁿ and the weighted sums of SE(2)/SE(3) included.
//! Tested against [`LinearNearest`](crate::nn::LinearNearest) with proptest.
//!
//! # References
//! S. Brin, "Near neighbor search in large metric spaces", VLDB 1995. OMPL's
//! `NearestNeighborsGNAT` uses the same structure with the same default parameters.

use crate::nn::{NearestNeighbors, by_distance_then_id};
use piano_cspace::{Real, StateSpace};
use std::cmp::Ordering;
use std::collections::BinaryHeap;

/// The shape parameters of a [`Gnat`] (OMPL's defaults).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct GnatParams {
    /// Children per internal node.
    pub degree: usize,
    /// States a leaf holds before it splits.
    pub max_leaf: usize,
}

impl Default for GnatParams {
    fn default() -> Self {
        Self {
            degree: 8,
            max_leaf: 50,
        }
    }
}

#[derive(Clone, Debug)]
struct Node {
    /// Index into `items` of the pivot.
    pivot: usize,
    /// Leaf bucket (indices into `items`), empty for internal nodes.
    bucket: Vec<usize>,
    /// Child node indices, empty for leaves.
    children: Vec<usize>,
    /// `ranges[i * degree + j]` = (min, max) distance from child i's pivot to states under child j.
    ranges: Vec<(Real, Real)>,
}

/// A candidate in a k-nearest search: max-heap by (distance, id).
#[derive(Clone, Copy, Debug, PartialEq)]
struct Candidate {
    distance: Real,
    id: usize,
}

impl Eq for Candidate {}

impl PartialOrd for Candidate {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

impl Ord for Candidate {
    fn cmp(&self, other: &Self) -> Ordering {
        self.distance
            .total_cmp(&other.distance)
            .then(self.id.cmp(&other.id))
    }
}

/// The GNAT index.
#[derive(Clone, Debug)]
pub struct Gnat<S: StateSpace> {
    params: GnatParams,
    items: Vec<(S::State, usize)>,
    nodes: Vec<Node>,
    root: Option<usize>,
    rebuild_at: usize,
}

impl<S: StateSpace> Default for Gnat<S> {
    fn default() -> Self {
        Self::new(GnatParams::default())
    }
}

impl<S: StateSpace> Gnat<S> {
    /// An empty tree with these parameters.
    pub fn new(params: GnatParams) -> Self {
        let params = GnatParams {
            degree: params.degree.max(2),
            max_leaf: params.max_leaf.max(params.degree.max(2)),
        };
        Self {
            params,
            items: Vec::new(),
            nodes: Vec::new(),
            root: None,
            rebuild_at: params.degree * params.max_leaf,
        }
    }

    fn new_node(&mut self, pivot: usize) -> usize {
        self.nodes.push(Node {
            pivot,
            bucket: Vec::new(),
            children: Vec::new(),
            ranges: Vec::new(),
        });
        self.nodes.len() - 1
    }

    /// Adds item `x` under node `n`, descending to the nearest child pivot.
    fn insert(&mut self, space: &S, mut n: usize, x: usize) {
        loop {
            if self.nodes[n].children.is_empty() {
                self.nodes[n].bucket.push(x);
                if self.nodes[n].bucket.len() > self.params.max_leaf {
                    self.split(space, n);
                }
                return;
            }
            let deg = self.nodes[n].children.len();
            let mut best = 0usize;
            let mut best_d = Real::INFINITY;
            let mut dists = [0.0; 64];
            for (i, dist) in dists.iter_mut().enumerate().take(deg) {
                let pivot = self.nodes[self.nodes[n].children[i]].pivot;
                let d = space.distance(&self.items[pivot].0, &self.items[x].0);
                *dist = d;
                if d < best_d {
                    best_d = d;
                    best = i;
                }
            }
            let node = &mut self.nodes[n];
            for (i, &d) in dists.iter().enumerate().take(deg) {
                let r = &mut node.ranges[i * deg + best];
                r.0 = r.0.min(d);
                r.1 = r.1.max(d);
            }
            n = node.children[best];
        }
    }

    /// Turns leaf `n` into an internal node with up to `degree` children.
    fn split(&mut self, space: &S, n: usize) {
        let bucket = std::mem::take(&mut self.nodes[n].bucket);
        let deg = self.params.degree.min(bucket.len()).min(64);
        // Farthest-point sampling of the pivots, starting from the state farthest from
        // this node's pivot: deterministic and spread out.
        let node_pivot = self.nodes[n].pivot;
        let mut to_nearest: Vec<Real> = bucket
            .iter()
            .map(|&x| space.distance(&self.items[node_pivot].0, &self.items[x].0))
            .collect();
        let mut pivots: Vec<usize> = Vec::with_capacity(deg);
        let mut assigned = vec![usize::MAX; bucket.len()];
        let mut nearest_d = vec![Real::INFINITY; bucket.len()];
        for k in 0..deg {
            let (far, _) = to_nearest
                .iter()
                .enumerate()
                .filter(|&(i, _)| assigned[i] != usize::MAX - 1)
                .max_by(|a, b| a.1.total_cmp(b.1).then(b.0.cmp(&a.0)))
                .expect("bucket larger than degree");
            pivots.push(far);
            assigned[far] = usize::MAX - 1; // a pivot
            for (i, &x) in bucket.iter().enumerate() {
                if assigned[i] == usize::MAX - 1 {
                    to_nearest[i] = Real::NEG_INFINITY;
                    continue;
                }
                let d = space.distance(&self.items[bucket[far]].0, &self.items[x].0);
                if d < nearest_d[i] {
                    nearest_d[i] = d;
                    assigned[i] = k;
                }
                to_nearest[i] = nearest_d[i].min(to_nearest[i]);
            }
        }
        let children: Vec<usize> = pivots.iter().map(|&p| self.new_node(bucket[p])).collect();
        let mut ranges = vec![(Real::INFINITY, Real::NEG_INFINITY); deg * deg];
        // Each child's own pivot lies in its own subtree.
        let mut members: Vec<Vec<usize>> = vec![Vec::new(); deg];
        for (i, &a) in assigned.iter().enumerate() {
            if a < deg {
                members[a].push(bucket[i]);
            }
        }
        for j in 0..deg {
            let pivot_j = bucket[pivots[j]];
            for i in 0..deg {
                let pivot_i = bucket[pivots[i]];
                let mut r = (Real::INFINITY, Real::NEG_INFINITY);
                let d = space.distance(&self.items[pivot_i].0, &self.items[pivot_j].0);
                r = (r.0.min(d), r.1.max(d));
                for &x in &members[j] {
                    let d = space.distance(&self.items[pivot_i].0, &self.items[x].0);
                    r = (r.0.min(d), r.1.max(d));
                }
                ranges[i * deg + j] = r;
            }
        }
        for (j, m) in members.into_iter().enumerate() {
            self.nodes[children[j]].bucket = m;
        }
        self.nodes[n].children = children.clone();
        self.nodes[n].ranges = ranges;
        for c in children {
            if self.nodes[c].bucket.len() > self.params.max_leaf {
                self.split(space, c);
            }
        }
    }

    fn rebuild(&mut self, space: &S) {
        self.nodes.clear();
        let root = self.new_node(0);
        self.nodes[root].bucket = (1..self.items.len()).collect();
        self.root = Some(root);
        if self.nodes[root].bucket.len() > self.params.max_leaf {
            self.split(space, root);
        }
    }

    /// Searches under node `n` (whose pivot is at distance `d_pivot` from the query,
    /// already offered as a candidate). `radius` gives the current search radius.
    // The search state is threaded through the recursion as arguments; a struct for
    // it would only rename them.
    #[allow(clippy::too_many_arguments)]
    fn search(
        &self,
        space: &S,
        query: &S::State,
        n: usize,
        k: usize,
        fixed_radius: Option<Real>,
        heap: &mut BinaryHeap<Candidate>,
        found: &mut Vec<(usize, Real)>,
    ) {
        let radius = |heap: &BinaryHeap<Candidate>| -> Real {
            match fixed_radius {
                Some(r) => r,
                None if heap.len() < k => Real::INFINITY,
                None => heap.peek().map(|c| c.distance).unwrap_or(Real::INFINITY),
            }
        };
        let node = &self.nodes[n];
        if node.children.is_empty() {
            for &x in &node.bucket {
                let d = space.distance(query, &self.items[x].0);
                offer(d, self.items[x].1, k, fixed_radius, heap, found);
            }
            return;
        }
        let deg = node.children.len();
        let mut dists = [0.0; 64];
        let mut active = [false; 64];
        for i in 0..deg {
            let child = &self.nodes[node.children[i]];
            let d = space.distance(query, &self.items[child.pivot].0);
            dists[i] = d;
            active[i] = true;
            offer(d, self.items[child.pivot].1, k, fixed_radius, heap, found);
        }
        for i in 0..deg {
            if !active[i] {
                continue;
            }
            let r = radius(heap);
            for (j, on) in active.iter_mut().enumerate().take(deg) {
                if *on {
                    let (lo, hi) = node.ranges[i * deg + j];
                    if dists[i] - r > hi || dists[i] + r < lo {
                        *on = false;
                    }
                }
            }
        }
        let mut order: [usize; 64] = [0; 64];
        let mut m = 0;
        for (i, _) in active.iter().enumerate().take(deg).filter(|(_, on)| **on) {
            order[m] = i;
            m += 1;
        }
        order[..m].sort_unstable_by(|&a, &b| dists[a].total_cmp(&dists[b]).then(a.cmp(&b)));
        for &i in &order[..m] {
            // Re-test with the radius shrunk by the children searched so far.
            let r = radius(heap);
            let (lo, hi) = node.ranges[i * deg + i];
            if dists[i] - r > hi || dists[i] + r < lo {
                continue;
            }
            self.search(space, query, node.children[i], k, fixed_radius, heap, found);
        }
    }
}

#[inline]
fn offer(
    d: Real,
    id: usize,
    k: usize,
    fixed_radius: Option<Real>,
    heap: &mut BinaryHeap<Candidate>,
    found: &mut Vec<(usize, Real)>,
) {
    match fixed_radius {
        Some(r) => {
            if d <= r {
                found.push((id, d));
            }
        }
        None => {
            let c = Candidate { distance: d, id };
            if heap.len() < k {
                heap.push(c);
            } else if let Some(top) = heap.peek()
                && c < *top
            {
                heap.pop();
                heap.push(c);
            }
        }
    }
}

impl<S: StateSpace> NearestNeighbors<S> for Gnat<S> {
    fn add(&mut self, space: &S, state: S::State, id: usize) {
        self.items.push((state, id));
        let x = self.items.len() - 1;
        match self.root {
            None => {
                let root = self.new_node(x);
                self.root = Some(root);
            }
            Some(root) => {
                if self.items.len() >= self.rebuild_at {
                    self.rebuild_at *= 2;
                    self.rebuild(space);
                } else {
                    self.insert(space, root, x);
                }
            }
        }
    }

    fn nearest(&self, space: &S, query: &S::State) -> Option<(usize, Real)> {
        let mut out = Vec::with_capacity(1);
        self.k_nearest(space, query, 1, &mut out);
        out.first().copied()
    }

    fn k_nearest(&self, space: &S, query: &S::State, k: usize, out: &mut Vec<(usize, Real)>) {
        out.clear();
        let Some(root) = self.root else { return };
        if k == 0 {
            return;
        }
        // k comes from the caller (a planner parameter): reserve for what can be found.
        let mut heap = BinaryHeap::with_capacity(k.min(self.items.len()) + 1);
        let pivot = self.nodes[root].pivot;
        let d = space.distance(query, &self.items[pivot].0);
        offer(d, self.items[pivot].1, k, None, &mut heap, out);
        self.search(space, query, root, k, None, &mut heap, out);
        out.extend(heap.into_iter().map(|c| (c.id, c.distance)));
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
        let Some(root) = self.root else { return };
        let mut heap = BinaryHeap::new();
        let pivot = self.nodes[root].pivot;
        let d = space.distance(query, &self.items[pivot].0);
        offer(d, self.items[pivot].1, 0, Some(radius), &mut heap, out);
        self.search(space, query, root, 0, Some(radius), &mut heap, out);
        out.sort_by(by_distance_then_id);
    }

    fn len(&self) -> usize {
        self.items.len()
    }

    fn clear(&mut self) {
        self.items.clear();
        self.nodes.clear();
        self.root = None;
        self.rebuild_at = self.params.degree * self.params.max_leaf;
    }
}
