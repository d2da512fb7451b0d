//! Exercise 2.2 — the A* relaxation step.
//!
//! A* keeps for every node the cost `g` of the best path found so far and the parent it
//! came from. Expanding a node `u` *relaxes* each edge `u → v` of cost `c`: if going
//! through `u` is cheaper than anything known for `v`, then `v` gets `g(u) + c` and parent
//! `u`, and is (re)inserted into the open list with priority `f = g(v) + h(v)`.
//!
//! Fill in `relax`; the small A* below (complete) uses it, and the tests compare that A*
//! with piano's on random graphs. Run them with
//! `cargo test -p piano-exercises --features unsolved -- m02_astar_relax`.

use std::cmp::Ordering;
use std::collections::BinaryHeap;

/// What the search knows about a node.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Node {
    /// Cost of the best path found so far (∞ when none).
    pub g: f64,
    /// The node that path comes from.
    pub parent: Option<usize>,
}

/// Relaxes the edge `u → v` of cost `cost`, `h_v` being the heuristic at `v`: when
/// `g(u) + cost < g(v)`, updates `v` (g and parent) and returns `Some(f)` with
/// `f = g(v) + h_v`, the priority to push `v` with; otherwise changes nothing and
/// returns `None`.
pub fn relax(nodes: &mut [Node], u: usize, v: usize, cost: f64, h_v: f64) -> Option<f64> {
    let candidate = nodes[u].g + cost;
    if candidate < nodes[v].g {
        nodes[v] = Node {
            g: candidate,
            parent: Some(u),
        };
        Some(candidate + h_v)
    } else {
        None
    }
}

#[derive(PartialEq)]
struct Open(f64, usize);
impl Eq for Open {}
impl PartialOrd for Open {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}
impl Ord for Open {
    fn cmp(&self, o: &Self) -> Ordering {
        o.0.total_cmp(&self.0).then(o.1.cmp(&self.1))
    }
}

/// A* from `start` to `goal` over adjacency lists `(target, cost)` with heuristic `h`;
/// returns the cost and the path. Uses [`relax`] for every edge.
pub fn astar(
    adj: &[Vec<(usize, f64)>],
    start: usize,
    goal: usize,
    h: &dyn Fn(usize) -> f64,
) -> Option<(f64, Vec<usize>)> {
    let mut nodes = vec![
        Node {
            g: f64::INFINITY,
            parent: None
        };
        adj.len()
    ];
    let mut closed = vec![false; adj.len()];
    nodes[start].g = 0.0;
    let mut open = BinaryHeap::from([Open(h(start), start)]);
    while let Some(Open(_, u)) = open.pop() {
        if closed[u] {
            continue;
        }
        closed[u] = true;
        if u == goal {
            let mut path = vec![goal];
            while let Some(p) = nodes[*path.last().unwrap()].parent {
                path.push(p);
            }
            path.reverse();
            return Some((nodes[goal].g, path));
        }
        for &(v, c) in &adj[u] {
            if let Some(f) = relax(&mut nodes, u, v, c, h(v)) {
                closed[v] = false;
                open.push(Open(f, v));
            }
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn relax_improves_only_when_cheaper() {
        let mut nodes = vec![
            Node {
                g: 2.0,
                parent: None,
            },
            Node {
                g: 5.0,
                parent: Some(7),
            },
        ];
        assert_eq!(relax(&mut nodes, 0, 1, 2.0, 1.5), Some(5.5));
        assert_eq!(
            nodes[1],
            Node {
                g: 4.0,
                parent: Some(0)
            }
        );
        assert_eq!(
            relax(&mut nodes, 0, 1, 2.0, 1.5),
            None,
            "equal cost is no improvement"
        );
        assert_eq!(relax(&mut nodes, 0, 1, 3.0, 0.0), None);
        assert_eq!(
            nodes[1],
            Node {
                g: 4.0,
                parent: Some(0)
            }
        );
        let mut fresh = vec![
            Node {
                g: 0.0,
                parent: None,
            },
            Node {
                g: f64::INFINITY,
                parent: None,
            },
        ];
        assert_eq!(relax(&mut fresh, 0, 1, 0.5, 0.0), Some(0.5));
    }

    #[test]
    fn agrees_with_piano_on_random_graphs() {
        let mut state = 99u64;
        let mut next = move || {
            state = state
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (state >> 33) as f64 / (1u64 << 31) as f64
        };
        for _ in 0..30 {
            // Random points in the unit square, edges between near ones, Euclidean costs:
            // the straight-line distance is an admissible, consistent heuristic.
            let n = 40;
            let pts: Vec<(f64, f64)> = (0..n).map(|_| (next(), next())).collect();
            let d = |a: usize, b: usize| {
                ((pts[a].0 - pts[b].0).powi(2) + (pts[a].1 - pts[b].1).powi(2)).sqrt()
            };
            let mut adj = vec![Vec::new(); n];
            let mut g = piano_search::Graph::new(n);
            for a in 0..n {
                for b in 0..n {
                    if a != b && d(a, b) < 0.3 {
                        adj[a].push((b, d(a, b)));
                        g.add_edge(a, b, d(a, b)).unwrap();
                    }
                }
            }
            let mine = astar(&adj, 0, n - 1, &|v| d(v, n - 1));
            let theirs = g.astar(0, n - 1, |v| d(v, n - 1)).unwrap();
            match (mine, theirs.solution) {
                (Some((c, path)), Some(s)) => {
                    assert!((c - s.cost).abs() < 1e-9, "{c} vs {}", s.cost);
                    let len: f64 = path.windows(2).map(|w| d(w[0], w[1])).sum();
                    assert!((len - c).abs() < 1e-9);
                }
                (None, None) => {}
                (a, b) => panic!("{a:?} vs {b:?}"),
            }
        }
    }
}
