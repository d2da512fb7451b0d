//! Lifelong Planning A* (LPA*): a shortest path between two fixed cells that is
//! *repaired*, not recomputed, when cells of the map change.
//!
//! LPA* keeps A*'s `g`-values from one search to the next together with a one-step
//! lookahead `rhs(u) = min over neighbours s of c(s, u) + g(s)`. A cell whose `g` and
//! `rhs` disagree is *inconsistent* and queued; the search expands inconsistent cells in
//! key order `[min(g, rhs) + h(u, goal); min(g, rhs)]` until the goal is consistent and
//! no queued key is smaller than its own. The first search is an A*; after a change only
//! the cells whose distance from the start changed are expanded again.
//!
//! Movement follows [`crate::grid`]'s 8-connected rules (√2 diagonals, no corner
//! cutting) with the octile heuristic. Lengths are kept exactly as `a + b√2` (see the
//! core, `incremental.rs`), so ties are decided exactly.
//!
//! # Guarantees
//! After [`LpaStar::compute`], [`LpaStar::cost`] is the optimal cost from the start to
//! the goal on the current map (tested against a fresh A* after every change and
//! against the Moving AI optima), and [`LpaStar::path`] is a shortest path.
//!
//! # Complexity
//! The first search expands what A* expands (O(C log C) for C cells); a repair expands
//! each cell at most twice, and usually only the cells whose distance changed.
//!
//! # References
//! S. Koenig, M. Likhachev, D. Furcy, "Lifelong Planning A*", Artificial Intelligence
//! 155 (2004), Fig. 3 (the basic version).

use crate::SearchError;
use crate::grid::Grid;
use crate::incremental::{Core, check_cell};

/// An LPA* search from a fixed start to a fixed goal on a grid that may change.
#[derive(Clone, Debug)]
pub struct LpaStar {
    core: Core,
}

impl LpaStar {
    /// A search from `start` to `goal` on `map`; call [`LpaStar::compute`] to search.
    ///
    /// # Errors
    /// [`SearchError::OutOfBounds`] when `start` or `goal` is not on the grid.
    pub fn new(
        map: Grid,
        start: (usize, usize),
        goal: (usize, usize),
    ) -> Result<Self, SearchError> {
        check_cell(&map, "start", start)?;
        check_cell(&map, "goal", goal)?;
        Ok(Self {
            core: Core::new(map, start, goal),
        })
    }

    /// The current map.
    pub fn map(&self) -> &Grid {
        &self.core.known
    }

    /// Cells expanded so far, over all searches.
    pub fn expansions(&self) -> usize {
        self.core.expansions
    }

    /// Marks `cell` free or blocked; call [`LpaStar::compute`] after a batch of changes.
    /// Returns whether the map changed.
    ///
    /// # Errors
    /// [`SearchError::OutOfBounds`] when `cell` is not on the grid.
    pub fn set_cell(&mut self, cell: (usize, usize), free: bool) -> Result<bool, SearchError> {
        check_cell(&self.core.known, "changed", cell)?;
        Ok(self.core.set_cell(cell, free))
    }

    /// (Re)computes the shortest path; returns the number of expansions of this call.
    pub fn compute(&mut self) -> usize {
        self.core.compute()
    }

    /// The optimal cost from the start to the goal after [`LpaStar::compute`] (`None`
    /// when the goal is unreachable or the start or goal is blocked).
    pub fn cost(&self) -> Option<f64> {
        let d = self.core.distance();
        (!d.is_inf()).then(|| d.to_f64())
    }

    /// A shortest path from the start to the goal after [`LpaStar::compute`] (`None`
    /// when there is none).
    pub fn path(&self) -> Option<Vec<(usize, usize)>> {
        self.cost()?;
        // The core traces from its target (the goal) back to its source (the start).
        let mut p = self.core.trace();
        p.reverse();
        Some(p)
    }
}
