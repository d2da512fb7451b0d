//! D* Lite: incremental replanning for a robot that discovers obstacles as it moves.
//!
//! The robot knows the grid only partly (here: it assumes unknown cells are free). It
//! plans a shortest path to the goal, takes a step, senses, and when cells turn out to
//! be blocked (or free) it *repairs* the previous search instead of starting over.
//! D* Lite searches backwards from the goal, so the g-values it keeps are distances to
//! the goal and stay valid as the robot moves; the key modifier `k_m` keeps the heap
//! order consistent as the heuristic's reference point (the robot) moves.
//!
//! Movement follows [`crate::grid`]'s 8-connected rules (√2 diagonals, no corner
//! cutting) on the **known** map. The search core is [LPA*](crate::lpa_star)'s, run from
//! the goal towards the robot, with lengths kept exactly as `a + b√2`: with `f64` keys an
//! ulp decided ties between the robot's key and a queued cell's, the search stopped too
//! early and the robot drove in circles (den312d, (10, 12) → (41, 10), sensor range 2).
//!
//! # Guarantees
//! After [`DStarLite::compute`], `g(robot)` is the optimal cost to the goal on the known
//! map (the same as a fresh A* from the robot's cell, tested), and following the
//! greedy successor ([`DStarLite::next_step`]) traces an optimal path on it.
//!
//! # Complexity
//! The first search is an A* (O(C log C)); each repair touches only the cells whose
//! distance changed, usually a small fraction.
//!
//! # References
//! S. Koenig, M. Likhachev, "D* Lite", AAAI 2002 (the basic version with `k_m`, Fig. 3).

use crate::SearchError;
use crate::grid::{Grid, SQRT2};
use crate::incremental::{Core, check_cell};

/// A D* Lite planner on a known (partial) map.
///
/// The incremental core searches from the goal (its source) towards the robot (its
/// target); moving the robot grows the key modifier `k_m` instead of re-keying the queue.
#[derive(Clone, Debug)]
pub struct DStarLite {
    core: Core,
    /// The robot's cell at the last map change (`s_last` of the paper).
    last: usize,
}

impl DStarLite {
    /// A planner from `start` to `goal` on the robot's current knowledge `known`.
    ///
    /// # Errors
    /// [`SearchError::OutOfBounds`] when `start` or `goal` is not on the grid.
    pub fn new(
        known: Grid,
        start: (usize, usize),
        goal: (usize, usize),
    ) -> Result<Self, SearchError> {
        check_cell(&known, "start", start)?;
        check_cell(&known, "goal", goal)?;
        let core = Core::new(known, goal, start);
        Ok(Self {
            last: core.target,
            core,
        })
    }

    /// The robot's map.
    pub fn known(&self) -> &Grid {
        &self.core.known
    }

    /// The robot's cell.
    pub fn position(&self) -> (usize, usize) {
        self.core.known.cell(self.core.target)
    }

    /// Cells expanded (popped and processed) so far, over all searches.
    pub fn expansions(&self) -> usize {
        self.core.expansions
    }

    /// (Re)computes the shortest path from the robot to the goal; returns the number of
    /// expansions of this call.
    pub fn compute(&mut self) -> usize {
        self.core.compute()
    }

    /// The optimal cost from the robot to the goal on the known map after
    /// [`DStarLite::compute`] (∞ when unreachable).
    pub fn cost_to_goal(&self) -> f64 {
        self.core.distance().to_f64()
    }

    /// The best next cell from the robot (`None` at the goal or when unreachable).
    pub fn next_step(&self) -> Option<(usize, usize)> {
        if self.core.distance().is_inf() {
            return None;
        }
        self.core
            .step_towards_source(self.core.target)
            .map(|i| self.core.known.cell(i))
    }

    /// The path the robot would follow now (greedy on g), from its cell to the goal.
    pub fn planned_path(&self) -> Vec<(usize, usize)> {
        self.core.trace()
    }

    /// Moves the robot to `cell` (normally [`DStarLite::next_step`]).
    ///
    /// # Errors
    /// [`SearchError::OutOfBounds`] when `cell` is not on the grid.
    pub fn move_to(&mut self, cell: (usize, usize)) -> Result<(), SearchError> {
        check_cell(&self.core.known, "robot", cell)?;
        self.core.target = self.core.known.index(cell.0, cell.1);
        Ok(())
    }

    /// Tells the planner that `cell` is free or blocked; call [`DStarLite::compute`]
    /// after a batch of changes. Returns whether the map changed.
    ///
    /// # Errors
    /// [`SearchError::OutOfBounds`] when `cell` is not on the grid.
    pub fn set_cell(&mut self, cell: (usize, usize), free: bool) -> Result<bool, SearchError> {
        check_cell(&self.core.known, "changed", cell)?;
        if self.core.known.is_free(cell.0, cell.1) == free {
            return Ok(false);
        }
        // Keys already queued were computed from the robot's cell at the last change;
        // raising k_m by the distance moved since keeps them lower bounds.
        let here = self.core.target;
        if self.last != here {
            self.core.km = self.core.km.add(self.core.h(self.last, here));
            self.last = here;
        }
        Ok(self.core.set_cell(cell, free))
    }
}

/// One replanning episode of [`navigate`].
#[derive(Clone, Debug, PartialEq)]
pub struct Replan {
    /// Where the robot was.
    pub position: (usize, usize),
    /// The optimal cost to the goal on the map known then.
    pub cost: f64,
    /// Expansions of that repair.
    pub expansions: usize,
}

/// The trace of a robot navigating with D* Lite.
#[derive(Clone, Debug, PartialEq)]
pub struct Navigation {
    /// The cells the robot visited, from the start.
    pub path: Vec<(usize, usize)>,
    /// Its length.
    pub length: f64,
    /// Whether it reached the goal (false: the goal is unreachable on the true map).
    pub reached: bool,
    /// Each (re)planning: the first one and one per sensing step that changed the map.
    pub replans: Vec<Replan>,
    /// The known map at the end.
    pub known: Grid,
}

/// Simulates a robot on the true map `truth` that starts knowing nothing (every cell
/// assumed free), senses the cells within Chebyshev distance `sensor_range` of itself
/// after each step, and replans with D* Lite.
///
/// # Errors
/// [`SearchError::OutOfBounds`] / [`SearchError::Blocked`] for a start or goal off the
/// grid or blocked, [`SearchError::OutOfRange`] for a sensor range of 0 (a range beyond
/// the map's sides senses the whole map).
pub fn navigate(
    truth: &Grid,
    start: (usize, usize),
    goal: (usize, usize),
    sensor_range: usize,
) -> Result<Navigation, SearchError> {
    for (what, cell) in [("start", start), ("goal", goal)] {
        check_cell(truth, what, cell)?;
        if !truth.is_free(cell.0, cell.1) {
            return Err(SearchError::Blocked {
                what,
                x: cell.0,
                y: cell.1,
            });
        }
    }
    if sensor_range == 0 {
        // The robot would step onto cells it never sensed, walls included.
        return Err(SearchError::OutOfRange {
            name: "sensor range",
            value: "0".into(),
            range: "1.. (cells, Chebyshev distance)",
        });
    }
    // A range past the map's sides senses the whole map; clamping keeps the loops short.
    let r = sensor_range.min(truth.width().max(truth.height()));
    let mut d = DStarLite::new(Grid::new(truth.width(), truth.height()), start, goal)?;
    let sense = |d: &mut DStarLite| -> Result<bool, SearchError> {
        let (x, y) = d.position();
        let mut changed = false;
        for yy in y.saturating_sub(r)..=(y + r).min(truth.height() - 1) {
            for xx in x.saturating_sub(r)..=(x + r).min(truth.width() - 1) {
                changed |= d.set_cell((xx, yy), truth.is_free(xx, yy))?;
            }
        }
        Ok(changed)
    };
    sense(&mut d)?;
    let e = d.compute();
    let mut replans = vec![Replan {
        position: start,
        cost: d.cost_to_goal(),
        expansions: e,
    }];
    let mut path = vec![start];
    let mut length = 0.0;
    // A guard that cannot trip: between two map changes the robot walks a shortest known
    // path (at most 2 per cell), and the map changes at most once per blocked cell.
    let cells = truth.width() * truth.height();
    let blocked = cells - truth.free_count();
    let limit = (blocked + 1).saturating_mul(2 * cells + 2);
    while d.position() != goal && path.len() < limit {
        let Some(next) = d.next_step() else { break };
        let here = d.position();
        length += if next.0 != here.0 && next.1 != here.1 {
            SQRT2
        } else {
            1.0
        };
        d.move_to(next)?;
        path.push(next);
        if sense(&mut d)? {
            let e = d.compute();
            replans.push(Replan {
                position: next,
                cost: d.cost_to_goal(),
                expansions: e,
            });
        }
    }
    Ok(Navigation {
        reached: d.position() == goal,
        path,
        length,
        replans,
        known: d.known().clone(),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::grid::{Connectivity, GridSearcher, Heuristic};

    fn fresh_cost(known: &Grid, from: (usize, usize), goal: (usize, usize)) -> Option<f64> {
        let mut s = GridSearcher::new(known);
        s.astar(
            known,
            from,
            goal,
            Connectivity::Eight,
            Heuristic::Octile,
            1.0,
        )
        .ok()?
        .cost()
    }

    fn maze() -> Grid {
        // Walls with gaps the robot only discovers on the way.
        Grid::from_fn(30, 20, |x, y| {
            !((x == 8 && y < 16)
                || (x == 16 && y > 3)
                || (x == 23 && y < 17 && y != 9)
                || (y == 10 && (9..14).contains(&x)))
        })
    }

    #[test]
    fn replanned_costs_equal_fresh_astar() {
        let truth = maze();
        for range in [1, 2, 4] {
            let mut d = DStarLite::new(Grid::new(30, 20), (1, 1), (28, 18)).unwrap();
            let mut checks = 0;
            let mut steps = 0;
            loop {
                let (x, y) = d.position();
                let mut changed = false;
                for yy in y.saturating_sub(range)..=(y + range).min(19) {
                    for xx in x.saturating_sub(range)..=(x + range).min(29) {
                        changed |= d.set_cell((xx, yy), truth.is_free(xx, yy)).unwrap();
                    }
                }
                if changed || steps == 0 {
                    d.compute();
                    let want = fresh_cost(d.known(), d.position(), (28, 18)).unwrap();
                    assert!(
                        (d.cost_to_goal() - want).abs() < 1e-9,
                        "at {:?}: D* Lite {} vs A* {want}",
                        d.position(),
                        d.cost_to_goal()
                    );
                    let plan = d.planned_path();
                    let len = d.known().path_length(&plan, Connectivity::Eight).unwrap();
                    assert!((len - want).abs() < 1e-9);
                    checks += 1;
                }
                match d.next_step() {
                    Some(n) => d.move_to(n).unwrap(),
                    None => break,
                }
                steps += 1;
            }
            assert_eq!(d.position(), (28, 18));
            assert!(
                checks > 3,
                "the robot should have replanned (range {range})"
            );
        }
    }

    #[test]
    fn navigation_reaches_the_goal_on_a_legal_path() {
        let truth = maze();
        let nav = navigate(&truth, (1, 1), (28, 18), 2).unwrap();
        assert!(nav.reached);
        let len = truth
            .path_length(&nav.path, Connectivity::Eight)
            .expect("legal on the true map");
        assert!((len - nav.length).abs() < 1e-9);
        let opt = fresh_cost(&truth, (1, 1), (28, 18)).unwrap();
        assert!(nav.length >= opt - 1e-9);
        // Repairs are cheaper than the first search.
        let first = nav.replans[0].expansions;
        let later: usize = nav.replans[1..]
            .iter()
            .map(|r| r.expansions)
            .max()
            .unwrap_or(0);
        assert!(nav.replans.len() > 1 && later < 4 * first);
    }

    #[test]
    fn unreachable_goal_is_reported() {
        let truth = Grid::from_fn(10, 10, |x, _| x != 5);
        let nav = navigate(&truth, (0, 0), (9, 9), 1).unwrap();
        assert!(!nav.reached);
        assert!(nav.replans.last().unwrap().cost.is_infinite());
    }
}
