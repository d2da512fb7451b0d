//! Occupancy grids, their heuristics, the Moving AI file formats, and fast grid search.
//!
//! A [`Grid`] stores one `bool` per cell (free or blocked) in a flat array with a blocked
//! border of one cell, so neighbour tests need no bounds checks, and one byte per cell
//! with its legal steps (a bit per direction, corner cutting already excluded), so an
//! expansion reads one byte instead of testing eight neighbours. Cells are addressed by
//! `(x, y)` with `(0, 0)` the upper-left cell, x the column and y the row, as in the
//! Moving AI files.
//!
//! # Movement rules
//! * [`Connectivity::Four`]: the four cardinal steps, cost 1.
//! * [`Connectivity::Eight`]: also the diagonal steps, cost √2, **without corner
//!   cutting**: a diagonal step from `(x, y)` to `(x+dx, y+dy)` is legal only when the
//!   target and both side cells `(x+dx, y)` and `(x, y+dy)` are free. These are the
//!   rules that reproduce the optimal lengths of the Moving AI scenarios.
//!
//! # The fast searcher
//! [`GridSearcher`] keeps its node table in flat arrays indexed by cell and **reuses it
//! across queries**: each query bumps a generation counter instead of clearing the
//! arrays, so a query costs only what it touches. The table is split by how often each
//! part is read: a 2-byte mark per cell (stamp and parent direction, read for every
//! neighbour) apart from the 8-byte g-values (read only when a cell is reached again),
//! so the hot part of a 512 × 512 map (0.5 MB) stays in the L2 cache. With a consistent
//! heuristic (A*, Dijkstra) the open list is a ring of buckets of width 1/16 covering
//! the 2√2 spread of `f` values that grid search can have open at once, the bucket
//! being popped kept sorted (exact order; among equal `f` the last generated, deeper node
//! first); weighted A* and the inconsistent Manhattan-with-diagonals use a binary heap of
//! `(f, g, cell)` with the generic searches' tie-breaking (smaller f, then larger g).
//!
//! Measured on the Moving AI set (`docs/benchmarks.md`): these three changes (compact
//! marks, step masks, the bucket ring) made grid A* about twice as fast as with a
//! 16-byte node record and a radix heap.
//!
//! # Files
//! One per part, all re-exported here: `occupancy.rs` ([`Grid`], [`Connectivity`]),
//! `heuristic.rs` ([`Heuristic`] and its distances), `movingai.rs` (the `.map` and
//! `.map.scen` readers with their limits), `searcher.rs` ([`GridSearcher`]'s A*,
//! Dijkstra and BFS, [`GridResult`]) and `open.rs` (its open lists). Jump point search,
//! which extends the searcher, is [`crate::jps`].

mod heuristic;
mod movingai;
mod occupancy;
mod open;
mod searcher;

pub use heuristic::{Heuristic, euclidean, manhattan, octile};
pub use movingai::{
    MAX_CELLS, MAX_INPUT_BYTES, Scenario, check_scenarios, load_scenarios, parse_scenarios,
    parse_scenarios_bytes, scenario_map_path,
};
pub use occupancy::{Connectivity, Grid, SQRT2};
pub(crate) use occupancy::{DIRS, offset};
pub(crate) use open::OpenList;
pub(crate) use searcher::DIR_BITS;
pub use searcher::{GridPath, GridResult, GridSearcher};
