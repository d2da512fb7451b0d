//! # piano-search — discrete search, grids and visibility graphs
//!
//! The discrete half of motion planning: searching graphs for shortest paths.
//!
//! * [`bfs`], [`dfs`], [`dijkstra`], [`astar`], [`weighted_astar`] over **implicit**
//!   graphs (a successor closure; no graph type needed) and over the explicit
//!   [`Graph`]. Costs are plain `f64` (checked: negative or NaN costs are errors), and
//!   every result reports the path, its cost, the number of expansions and the
//!   expansion order.
//! * [`grid`]: occupancy grids (4- and 8-connected, Moving AI's no-corner-cutting rule),
//!   the Manhattan, octile and Euclidean heuristics, the Moving AI `.map` and
//!   `.map.scen` readers, and [`grid::GridSearcher`], a fast A*/Dijkstra/BFS with
//!   [jump point search](jps).
//! * [`lpa_star`] and [`dstar_lite`]: LPA*, a shortest path repaired after map changes,
//!   and D* Lite, the same repair for a robot that discovers obstacles as it moves (both
//!   with exact `a + b√2` lengths).
//! * [`visgraph`]: visibility graphs of polygonal obstacles (Lee's O(n² log n) sweep and
//!   the O(n³) reference), exact in every geometric decision, and obstacle growing for
//!   a disc robot.
//!
//! ## The key decision: two layers, one set of rules
//!
//! The generic searches take closures, so a student can search any state space (a
//! puzzle, a lattice of poses, a roadmap) without building a graph, and read exactly
//! the algorithm of the textbook. The grid searcher is the same algorithm specialised
//! to flat arrays: cells are indices, the node table is reused across queries with
//! generation stamps (no clearing, no hashing, no allocation per query), and the
//! octile heuristic is inlined; with a consistent heuristic its open list is a ring of
//! buckets (O(1) pushes; jump point search: a radix heap) instead of a binary heap. Ties
//! are broken reproducibly and documented (generic searches and the grid binary heap:
//! smaller `f`, then larger `g`, then first inserted; the bucket ring and the radix heap:
//! among equal `f` the last generated node), and the tests check both layers against each
//! other and against the optimal lengths published with the Moving AI benchmarks.
//!
//! ## Examples
//!
//! Your own state space, with no graph type: the two-jug puzzle (a 3-litre and a 5-litre
//! jug, measure 4 litres). A state is the litres in each jug, and the successor closure
//! lists the six actions (fill, empty, pour either way), each costing 1.
//!
//! ```
//! use piano_search::dijkstra;
//!
//! let actions = |&(a, b): &(u8, u8)| {
//!     let (to_b, to_a) = (a.min(5 - b), b.min(3 - a));
//!     [(3, b), (a, 5), (0, b), (a, 0), (a - to_b, b + to_b), (a + to_a, b - to_a)]
//!         .map(|state| (state, 1.0))
//! };
//! let r = dijkstra(&(0, 0), actions, |&(_, b)| b == 4).unwrap();
//! // Fill the 5, pour into the 3, empty the 3, pour, fill the 5, pour: 4 litres remain.
//! assert_eq!(r.cost(), Some(6.0));
//! assert_eq!(r.solution.unwrap().path.last(), Some(&(3, 4)));
//! ```
//!
//! A grid from a Moving AI map, searched by A* and by jump point search:
//!
//! ```
//! use piano_search::grid::{Connectivity, Grid, GridSearcher, Heuristic};
//!
//! let map = "type octile\nheight 3\nwidth 4\nmap\n....\n.@@.\n....\n";
//! let grid = Grid::parse_movingai(map, "tiny.map".as_ref()).unwrap();
//! let mut searcher = GridSearcher::new(&grid);
//! let r = searcher
//!     .astar(&grid, (0, 1), (3, 1), Connectivity::Eight, Heuristic::Octile, 1.0)
//!     .unwrap();
//! // Around the wall by five straight steps: a diagonal past the wall's end would cut
//! // its corner, which the Moving AI rules forbid.
//! assert_eq!(r.cost(), Some(5.0));
//! let jps = searcher.jps(&grid, (0, 1), (3, 1)).unwrap();
//! assert_eq!(jps.cost(), Some(5.0));
//! ```

mod error;
mod generic;

pub mod dstar_lite;
pub mod grid;
mod incremental;
pub mod jps;
pub mod lpa_star;
#[cfg(test)]
mod testutil;
pub mod visgraph;

pub use error::SearchError;
pub use generic::{Graph, SearchResult, Solution, astar, bfs, dfs, dijkstra, weighted_astar};
