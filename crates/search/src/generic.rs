//! Search over implicit graphs (a successor closure) and explicit graphs ([`Graph`]).
//!
//! Every function returns a [`SearchResult`]: the solution (path and cost) when one was
//! found, the number of expansions and the order in which nodes were expanded (for
//! pictures and exercises). Costs are plain `f64`; the functions check them (a negative,
//! NaN or infinite cost is an error, not a silent wrong answer).
//!
//! # Tie-breaking (reproducible)
//! The best-first searches ([`dijkstra`], [`astar`], [`weighted_astar`]) pop the open
//! node with the smallest `f`; among equal `f` the one with the **larger `g`** (it is
//! deeper, closer to a goal); among equal `f` and `g` the one **inserted first** (FIFO).
//! Successors are taken in the order the closure yields them. So the same graph and the
//! same closures always give the same path and the same expansion order.

use crate::SearchError;
use piano_geom::heap::{FgKey, MinFirst};
use std::collections::hash_map::Entry;
use std::collections::{BinaryHeap, HashMap, HashSet, VecDeque};
use std::hash::Hash;

/// A path from the start to a goal and its cost.
#[derive(Clone, Debug, PartialEq)]
pub struct Solution<N> {
    /// The nodes from the start to the goal, both included.
    pub path: Vec<N>,
    /// The sum of the edge costs along `path` (the number of edges for [`bfs`] and [`dfs`]).
    pub cost: f64,
}

/// What a search did and found.
#[derive(Clone, Debug, PartialEq)]
pub struct SearchResult<N> {
    /// The path found, `None` when no goal is reachable.
    pub solution: Option<Solution<N>>,
    /// How many nodes were expanded (their successors generated).
    pub expansions: usize,
    /// The expanded nodes in expansion order (a node re-expanded after reopening appears
    /// again).
    pub order: Vec<N>,
}

impl<N> SearchResult<N> {
    /// Whether a goal was reached.
    pub fn found(&self) -> bool {
        self.solution.is_some()
    }

    /// The cost of the solution, `None` when none was found.
    pub fn cost(&self) -> Option<f64> {
        self.solution.as_ref().map(|s| s.cost)
    }
}

/// Breadth-first search: the path with the fewest edges.
///
/// # Guarantees
/// Complete on finite graphs; the path found has the minimum number of edges (its
/// `cost` is that number). Nodes are expanded in order of depth, each once.
///
/// # Complexity
/// O(V + E) time and O(V) memory (hash-set membership).
///
/// # Example
/// ```
/// use piano_search::bfs;
/// // Count up from 1 to 10 by "+1" and "×2": 1, 2, 4, 5, 10 is a shortest sequence.
/// let r = bfs(&1u32, |&n| [n + 1, n * 2].into_iter().filter(|&m| m <= 10), |&n| n == 10);
/// assert_eq!(r.solution.unwrap().cost, 4.0);
/// ```
///
/// # References
/// E. F. Moore, "The shortest path through a maze", 1959.
pub fn bfs<N, FN, IN, FS>(start: &N, mut successors: FN, mut success: FS) -> SearchResult<N>
where
    N: Clone + Eq + Hash,
    FN: FnMut(&N) -> IN,
    IN: IntoIterator<Item = N>,
    FS: FnMut(&N) -> bool,
{
    let mut parent: HashMap<N, Option<N>> = HashMap::new();
    parent.insert(start.clone(), None);
    let mut queue = VecDeque::from([start.clone()]);
    let mut order = Vec::new();
    while let Some(n) = queue.pop_front() {
        order.push(n.clone());
        if success(&n) {
            let path = unwind_map(&parent, n);
            let cost = (path.len() - 1) as f64;
            return SearchResult {
                solution: Some(Solution { path, cost }),
                expansions: order.len(),
                order,
            };
        }
        for m in successors(&n) {
            if let Entry::Vacant(e) = parent.entry(m.clone()) {
                e.insert(Some(n.clone()));
                queue.push_back(m);
            }
        }
    }
    SearchResult {
        solution: None,
        expansions: order.len(),
        order,
    }
}

/// Depth-first search: some path, found by always following the first unexplored
/// successor.
///
/// # Guarantees
/// Complete on finite graphs (each node is expanded at most once); the path is **not**
/// shortest in general. Successors are explored in the order the closure yields them.
///
/// # Complexity
/// O(V + E) time, O(V) memory.
///
/// # References
/// R. Tarjan, "Depth-first search and linear graph algorithms", SIAM J. Comput., 1972.
pub fn dfs<N, FN, IN, FS>(start: &N, mut successors: FN, mut success: FS) -> SearchResult<N>
where
    N: Clone + Eq + Hash,
    FN: FnMut(&N) -> IN,
    IN: IntoIterator<Item = N>,
    FS: FnMut(&N) -> bool,
{
    let mut parent: HashMap<N, Option<N>> = HashMap::new();
    let mut expanded: HashSet<N> = HashSet::new();
    let mut stack: Vec<(N, Option<N>)> = vec![(start.clone(), None)];
    let mut order = Vec::new();
    while let Some((n, from)) = stack.pop() {
        if expanded.contains(&n) {
            continue;
        }
        expanded.insert(n.clone());
        parent.insert(n.clone(), from);
        order.push(n.clone());
        if success(&n) {
            let path = unwind_map(&parent, n);
            let cost = (path.len() - 1) as f64;
            return SearchResult {
                solution: Some(Solution { path, cost }),
                expansions: order.len(),
                order,
            };
        }
        let succ: Vec<N> = successors(&n).into_iter().collect();
        for m in succ.into_iter().rev() {
            if !expanded.contains(&m) {
                stack.push((m, Some(n.clone())));
            }
        }
    }
    SearchResult {
        solution: None,
        expansions: order.len(),
        order,
    }
}

fn unwind_map<N: Clone + Eq + Hash>(parent: &HashMap<N, Option<N>>, goal: N) -> Vec<N> {
    let mut path = vec![goal];
    while let Some(Some(p)) = parent.get(path.last().expect("non-empty")) {
        path.push(p.clone());
    }
    path.reverse();
    path
}

/// Dijkstra's algorithm: the cheapest path with non-negative edge costs.
///
/// # Guarantees
/// With finite non-negative costs the solution is optimal, and each node is expanded at
/// most once. A negative, NaN or infinite cost is reported as [`SearchError::BadCost`].
///
/// # Complexity
/// O((V + E) log V) with the binary heap (lazy deletion).
///
/// # Example
/// ```
/// use piano_search::dijkstra;
/// // A line 0 — 1 — 2 with a costly shortcut 0 — 2.
/// let edges = |&n: &u8| -> Vec<(u8, f64)> {
///     match n { 0 => vec![(1, 1.0), (2, 2.5)], 1 => vec![(2, 1.0)], _ => vec![] }
/// };
/// let r = dijkstra(&0, edges, |&n| n == 2).unwrap();
/// assert_eq!(r.solution.unwrap().path, vec![0, 1, 2]);
/// ```
///
/// # References
/// E. W. Dijkstra, "A note on two problems in connexion with graphs", Numer. Math., 1959.
pub fn dijkstra<N, FN, IN, FS>(
    start: &N,
    successors: FN,
    success: FS,
) -> Result<SearchResult<N>, SearchError>
where
    N: Clone + Eq + Hash,
    FN: FnMut(&N) -> IN,
    IN: IntoIterator<Item = (N, f64)>,
    FS: FnMut(&N) -> bool,
{
    best_first(start, successors, |_| 0.0, success, 1.0)
}

/// A*: the cheapest path, guided by a heuristic estimate of the cost to a goal.
///
/// # Guarantees
/// * **Admissible** heuristic (never above the true cost to the nearest goal): the
///   solution is optimal. Closed nodes are reopened when a cheaper path to them appears,
///   so admissibility alone suffices.
/// * **Consistent** heuristic (`h(n) ≤ c(n, m) + h(m)` for every edge, `h(goal) = 0`):
///   additionally no node is expanded twice, and A* expands no node with `f` above the
///   optimal cost.
/// * An inadmissible heuristic gives a path, but not necessarily the cheapest.
///
/// A negative or NaN heuristic value is reported as [`SearchError::BadHeuristic`]; a bad
/// edge cost as [`SearchError::BadCost`]. Ties are broken as the module documentation
/// says.
///
/// # Complexity
/// O((V + E) log V) with a consistent heuristic; with an admissible but inconsistent one
/// nodes may be re-expanded (exponentially often in contrived graphs).
///
/// # Example
/// ```
/// use piano_search::astar;
/// // 4-connected moves on an empty 10 × 10 grid, Manhattan heuristic.
/// let goal = (9i32, 9i32);
/// let succ = |&(x, y): &(i32, i32)| {
///     [(1, 0), (-1, 0), (0, 1), (0, -1)].into_iter()
///         .map(move |(dx, dy)| (x + dx, y + dy))
///         .filter(|&(a, b)| (0..10).contains(&a) && (0..10).contains(&b))
///         .map(|n| (n, 1.0))
/// };
/// let h = |&(x, y): &(i32, i32)| ((goal.0 - x).abs() + (goal.1 - y).abs()) as f64;
/// let r = astar(&(0, 0), succ, h, |&n| n == goal).unwrap();
/// assert_eq!(r.cost(), Some(18.0));
/// assert_eq!(r.expansions, 19); // straight to the goal: larger g wins ties
/// ```
///
/// # References
/// P. E. Hart, N. J. Nilsson, B. Raphael, "A formal basis for the heuristic determination
/// of minimum cost paths", IEEE Trans. SSC, 1968.
pub fn astar<N, FN, IN, FH, FS>(
    start: &N,
    successors: FN,
    heuristic: FH,
    success: FS,
) -> Result<SearchResult<N>, SearchError>
where
    N: Clone + Eq + Hash,
    FN: FnMut(&N) -> IN,
    IN: IntoIterator<Item = (N, f64)>,
    FH: FnMut(&N) -> f64,
    FS: FnMut(&N) -> bool,
{
    best_first(start, successors, heuristic, success, 1.0)
}

/// Weighted A*: best-first on `f = g + w·h` with `w ≥ 1`, trading optimality for speed.
///
/// # Guarantees
/// With an admissible heuristic the solution costs at most `w` times the optimum
/// (bounded suboptimality; closed nodes are reopened). `w = 1` is [`astar`]. A weight
/// below 1 or not finite is [`SearchError::BadWeight`].
///
/// # Complexity
/// As [`astar`]; usually far fewer expansions for `w > 1`.
///
/// # References
/// I. Pohl, "Heuristic search viewed as path finding in a graph", Artificial
/// Intelligence 1(3), 1970.
pub fn weighted_astar<N, FN, IN, FH, FS>(
    start: &N,
    successors: FN,
    heuristic: FH,
    success: FS,
    weight: f64,
) -> Result<SearchResult<N>, SearchError>
where
    N: Clone + Eq + Hash,
    FN: FnMut(&N) -> IN,
    IN: IntoIterator<Item = (N, f64)>,
    FH: FnMut(&N) -> f64,
    FS: FnMut(&N) -> bool,
{
    if !(weight.is_finite() && weight >= 1.0) {
        return Err(SearchError::BadWeight(weight));
    }
    best_first(start, successors, heuristic, success, weight)
}

/// An open-list entry: smallest `f`, then largest `g`, then the earliest insertion (the
/// sequence number); the value is the node's record index.
type OpenEntry = MinFirst<FgKey<u64>, usize>;

struct Record<N> {
    node: N,
    parent: usize,
    g: f64,
    closed: bool,
}

fn best_first<N, FN, IN, FH, FS>(
    start: &N,
    mut successors: FN,
    mut heuristic: FH,
    mut success: FS,
    weight: f64,
) -> Result<SearchResult<N>, SearchError>
where
    N: Clone + Eq + Hash,
    FN: FnMut(&N) -> IN,
    IN: IntoIterator<Item = (N, f64)>,
    FH: FnMut(&N) -> f64,
    FS: FnMut(&N) -> bool,
{
    let mut h = |n: &N| -> Result<f64, SearchError> {
        let v = heuristic(n);
        if v >= 0.0 {
            Ok(v)
        } else {
            Err(SearchError::BadHeuristic { value: v })
        }
    };
    let mut records: Vec<Record<N>> = Vec::new();
    let mut index: HashMap<N, usize> = HashMap::new();
    let mut open = BinaryHeap::new();
    let mut seq = 0u64;
    records.push(Record {
        node: start.clone(),
        parent: usize::MAX,
        g: 0.0,
        closed: false,
    });
    index.insert(start.clone(), 0);
    open.push(OpenEntry::fg(weight * h(start)?, 0.0, seq, 0));
    let mut order = Vec::new();
    while let Some(entry) = open.pop() {
        let i = entry.value;
        if records[i].closed || entry.g() > records[i].g {
            continue; // stale duplicate
        }
        records[i].closed = true;
        let node = records[i].node.clone();
        order.push(node.clone());
        if success(&node) {
            let mut path = vec![node];
            let mut k = records[i].parent;
            while k != usize::MAX {
                path.push(records[k].node.clone());
                k = records[k].parent;
            }
            path.reverse();
            return Ok(SearchResult {
                solution: Some(Solution {
                    path,
                    cost: records[i].g,
                }),
                expansions: order.len(),
                order,
            });
        }
        let g = records[i].g;
        for (m, c) in successors(&node) {
            if !(c.is_finite() && c >= 0.0) {
                return Err(SearchError::BadCost { cost: c });
            }
            let ng = g + c;
            let j = match index.entry(m) {
                Entry::Occupied(e) => {
                    let j = *e.get();
                    if ng >= records[j].g {
                        continue;
                    }
                    records[j].g = ng;
                    records[j].parent = i;
                    records[j].closed = false; // reopen (only with inconsistent heuristics)
                    j
                }
                Entry::Vacant(e) => {
                    let j = records.len();
                    records.push(Record {
                        node: e.key().clone(),
                        parent: i,
                        g: ng,
                        closed: false,
                    });
                    e.insert(j);
                    j
                }
            };
            seq += 1;
            let hv = h(&records[j].node)?;
            open.push(OpenEntry::fg(ng + weight * hv, ng, seq, j));
        }
    }
    Ok(SearchResult {
        solution: None,
        expansions: order.len(),
        order,
    })
}

/// An explicit directed graph with `f64` edge costs, nodes numbered `0..n`.
///
/// # Example
/// ```
/// use piano_search::Graph;
/// let mut g = Graph::new(3);
/// g.add_undirected_edge(0, 1, 1.0).unwrap();
/// g.add_undirected_edge(1, 2, 1.0).unwrap();
/// g.add_edge(0, 2, 5.0).unwrap();
/// let r = g.dijkstra(0, 2).unwrap();
/// assert_eq!(r.solution.unwrap().path, vec![0, 1, 2]);
/// ```
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Graph {
    adjacency: Vec<Vec<(usize, f64)>>,
}

impl Graph {
    /// A graph with `n` nodes and no edges.
    pub fn new(n: usize) -> Self {
        Self {
            adjacency: vec![Vec::new(); n],
        }
    }

    /// Adds a node and returns its index.
    pub fn add_node(&mut self) -> usize {
        self.adjacency.push(Vec::new());
        self.adjacency.len() - 1
    }

    /// Number of nodes.
    pub fn node_count(&self) -> usize {
        self.adjacency.len()
    }

    /// Number of directed edges (an undirected edge counts twice).
    pub fn edge_count(&self) -> usize {
        self.adjacency.iter().map(Vec::len).sum()
    }

    /// Adds the directed edge `u → v` with cost `c` (finite, ≥ 0).
    pub fn add_edge(&mut self, u: usize, v: usize, c: f64) -> Result<(), SearchError> {
        let n = self.adjacency.len();
        for x in [u, v] {
            if x >= n {
                return Err(SearchError::NoSuchNode(x));
            }
        }
        if !(c.is_finite() && c >= 0.0) {
            return Err(SearchError::BadCost { cost: c });
        }
        self.adjacency[u].push((v, c));
        Ok(())
    }

    /// Adds `u → v` and `v → u`, both with cost `c`.
    pub fn add_undirected_edge(&mut self, u: usize, v: usize, c: f64) -> Result<(), SearchError> {
        self.add_edge(u, v, c)?;
        self.add_edge(v, u, c)
    }

    /// The out-edges of `u` as `(target, cost)`, in insertion order.
    pub fn neighbors(&self, u: usize) -> &[(usize, f64)] {
        &self.adjacency[u]
    }

    fn check(&self, u: usize) -> Result<(), SearchError> {
        if u < self.adjacency.len() {
            Ok(())
        } else {
            Err(SearchError::NoSuchNode(u))
        }
    }

    /// [`bfs`] from `start` to `goal`.
    pub fn bfs(&self, start: usize, goal: usize) -> Result<SearchResult<usize>, SearchError> {
        self.check(start)?;
        self.check(goal)?;
        Ok(bfs(
            &start,
            |&u| self.adjacency[u].iter().map(|e| e.0),
            |&u| u == goal,
        ))
    }

    /// [`dfs`] from `start` to `goal`.
    pub fn dfs(&self, start: usize, goal: usize) -> Result<SearchResult<usize>, SearchError> {
        self.check(start)?;
        self.check(goal)?;
        Ok(dfs(
            &start,
            |&u| self.adjacency[u].iter().map(|e| e.0),
            |&u| u == goal,
        ))
    }

    /// [`dijkstra`] from `start` to `goal`.
    pub fn dijkstra(&self, start: usize, goal: usize) -> Result<SearchResult<usize>, SearchError> {
        self.astar(start, goal, |_| 0.0)
    }

    /// [`astar`] from `start` to `goal` with heuristic `h` (see its guarantees).
    pub fn astar(
        &self,
        start: usize,
        goal: usize,
        h: impl FnMut(usize) -> f64,
    ) -> Result<SearchResult<usize>, SearchError> {
        self.weighted_astar(start, goal, h, 1.0)
    }

    /// [`weighted_astar`] from `start` to `goal`.
    pub fn weighted_astar(
        &self,
        start: usize,
        goal: usize,
        mut h: impl FnMut(usize) -> f64,
        weight: f64,
    ) -> Result<SearchResult<usize>, SearchError> {
        self.check(start)?;
        self.check(goal)?;
        weighted_astar(
            &start,
            |&u| self.adjacency[u].iter().copied(),
            |&u| h(u),
            |&u| u == goal,
            weight,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A small weighted graph with a known optimum (checked by hand).
    fn diamond() -> Graph {
        let mut g = Graph::new(5);
        for (u, v, c) in [
            (0, 1, 1.0),
            (0, 2, 4.0),
            (1, 2, 2.0),
            (1, 3, 6.0),
            (2, 3, 3.0),
            (3, 4, 1.0),
        ] {
            g.add_undirected_edge(u, v, c).unwrap();
        }
        g
    }

    #[test]
    fn dijkstra_and_astar_find_the_optimum() {
        let g = diamond();
        let d = g.dijkstra(0, 4).unwrap();
        let s = d.solution.clone().unwrap();
        assert_eq!(s.path, vec![0, 1, 2, 3, 4]);
        assert_eq!(s.cost, 7.0);
        // A perfect heuristic (the true distances to 4) expands only the path.
        let exact = [7.0, 6.0, 4.0, 1.0, 0.0];
        let a = g.astar(0, 4, |u| exact[u]).unwrap();
        assert_eq!(a.cost(), Some(7.0));
        assert_eq!(a.order, vec![0, 1, 2, 3, 4]);
        assert!(a.expansions <= d.expansions);
    }

    #[test]
    fn admissible_but_inconsistent_heuristic_still_optimal() {
        // h(1) is far too low relative to h(2): inconsistent but admissible, so node 2
        // is first closed with a bad g and must be reopened.
        let mut g = Graph::new(4);
        g.add_edge(0, 1, 1.0).unwrap();
        g.add_edge(0, 2, 3.0).unwrap();
        g.add_edge(1, 2, 1.0).unwrap();
        g.add_edge(2, 3, 3.0).unwrap();
        let h = [0.0, 0.0, 3.0, 0.0];
        let h2 = [4.0, 4.0, 0.0, 0.0]; // h2(1) = 4 > c(1,2)+h2(2): inconsistent, admissible
        assert_eq!(g.astar(0, 3, |u| h[u]).unwrap().cost(), Some(5.0));
        let r = g.astar(0, 3, |u| h2[u]).unwrap();
        assert_eq!(r.cost(), Some(5.0));
        assert!(r.order.iter().filter(|&&u| u == 2).count() >= 1);
    }

    #[test]
    fn unreachable_goal_is_reported() {
        let mut g = diamond();
        let lonely = g.add_node();
        let r = g.dijkstra(0, lonely).unwrap();
        assert!(!r.found());
        assert_eq!(r.expansions, 5);
        assert!(!g.bfs(0, lonely).unwrap().found());
        assert!(!g.dfs(0, lonely).unwrap().found());
        assert_eq!(g.dijkstra(0, 99), Err(SearchError::NoSuchNode(99)));
    }

    #[test]
    fn bad_costs_and_weights_are_errors() {
        let mut g = Graph::new(2);
        assert!(matches!(
            g.add_edge(0, 1, -1.0),
            Err(SearchError::BadCost { .. })
        ));
        assert!(g.add_edge(0, 1, f64::NAN).is_err());
        let r = dijkstra(&0u8, |_| [(1u8, -2.0)], |&n| n == 1);
        assert!(matches!(r, Err(SearchError::BadCost { .. })));
        g.add_edge(0, 1, 1.0).unwrap();
        assert_eq!(
            g.weighted_astar(0, 1, |_| 0.0, 0.5),
            Err(SearchError::BadWeight(0.5))
        );
        assert!(matches!(
            g.astar(0, 1, |_| -1.0),
            Err(SearchError::BadHeuristic { .. })
        ));
    }

    #[test]
    fn bfs_fewest_edges_and_dfs_order() {
        let g = diamond();
        let b = g.bfs(0, 4).unwrap();
        assert_eq!(b.cost(), Some(3.0));
        assert_eq!(b.solution.unwrap().path, vec![0, 1, 3, 4]);
        let d = g.dfs(0, 4).unwrap();
        // DFS follows the first neighbour: 0 → 1 → 0? no (expanded) → 2 → 0,1 done → 3 → 4.
        assert_eq!(d.order, vec![0, 1, 2, 3, 4]);
        assert_eq!(d.cost(), Some(4.0));
    }

    #[test]
    fn weighted_astar_respects_its_bound() {
        // Grid 30 × 30 with a wall; Euclidean h is admissible for 8-connected moves.
        let free =
            |x: i32, y: i32| (0..30).contains(&x) && (0..30).contains(&y) && !(x == 15 && y < 25);
        let succ = |&(x, y): &(i32, i32)| {
            let mut v = Vec::new();
            for dx in -1..=1 {
                for dy in -1..=1 {
                    if (dx, dy) != (0, 0) && free(x + dx, y + dy) {
                        v.push(((x + dx, y + dy), ((dx * dx + dy * dy) as f64).sqrt()));
                    }
                }
            }
            v
        };
        let goal = (29, 0);
        let h = |&(x, y): &(i32, i32)| (((goal.0 - x).pow(2) + (goal.1 - y).pow(2)) as f64).sqrt();
        let opt = astar(&(0, 0), succ, h, |&n| n == goal).unwrap();
        for w in [1.5, 2.0, 5.0] {
            let r = weighted_astar(&(0, 0), succ, h, |&n| n == goal, w).unwrap();
            assert!(r.cost().unwrap() <= w * opt.cost().unwrap() + 1e-9);
        }
        let d = dijkstra(&(0, 0), succ, |&n| n == goal).unwrap();
        assert!((d.cost().unwrap() - opt.cost().unwrap()).abs() < 1e-9);
    }
}
