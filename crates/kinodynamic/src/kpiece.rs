//! KPIECE1 for control systems: Kinodynamic motion Planning by Interior–Exterior Cell
//! Exploration, on a grid over a projection of the state (the robot's position).
//!
//! # Algorithm
//! The tree's motions are filed in the cells of a grid over the projection. A cell is
//! *interior* when all its `2·dim` neighbours hold motions, *exterior* otherwise; each cell
//! has an importance score. An iteration picks a cell — an exterior one with probability
//! `max(border_fraction, share of exterior cells)`, the highest-scoring of its kind —
//! and in it a motion, favouring recent ones (a half-normal draw over the cell's list).
//! It applies a random control for a random duration; the motion is split where it
//! crosses cell boundaries and the pieces are added when they reach new or sparsely
//! covered cells. Success multiplies the expanded cell's score by `good_score_factor`,
//! failure by `bad_score_factor`, so exploration moves on from cells that lead nowhere.
//! With probability `goal_bias` the motion to expand is instead one of the
//! `max_close_samples` motions closest to the goal.
//!
//! # Guarantees
//! Probabilistically complete in practice (no proof in the paper); not optimal. Returns
//! the trajectory to the step end closest to the goal when it finds no exact solution.
//!
//! # Complexity
//! Cell selection scans the cells (a few hundred at most at the default 20 cells per
//! axis); per iteration at most `max_steps` propagation steps.
//!
//! # References
//! I. A. Şucan and L. E. Kavraki, "Kinodynamic motion planning by interior-exterior cell
//! exploration", WAFR 2008. OMPL's `control::KPIECE1` uses the same defaults.

use crate::planner::{
    Closest, ControlTree, KinoOutcome, KinoPlanner, Motions, NO_PARENT, check_endpoints,
    sample_steps,
};
use crate::problem::{KinoProblem, Segment};
use crate::propagate::StateOf;
use crate::rrt::{position_box, xy};
use crate::system::ControlSystem;
use piano_cspace::{Real, Rng};
use piano_sampling::{PlannerStats, PlannerStatus, Termination};
use rand::RngExt;
use std::collections::HashMap;

/// Parameters of [`Kpiece`] (OMPL's names and defaults).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct KpieceParams {
    /// The probability of expanding one of the motions closest to the goal.
    pub goal_bias: Real,
    /// The least probability of expanding an exterior cell.
    pub border_fraction: Real,
    /// Score factor after a successful expansion.
    pub good_score_factor: Real,
    /// Score factor after a failed expansion.
    pub bad_score_factor: Real,
    /// How many goal-nearest motions are remembered for goal biasing.
    pub max_close_samples: usize,
    /// Grid cells per axis of the projection's bounds (OMPL: 20).
    pub cells_per_axis: u32,
}

impl Default for KpieceParams {
    fn default() -> Self {
        Self {
            goal_bias: 0.05,
            border_fraction: 0.8,
            good_score_factor: 0.9,
            bad_score_factor: 0.45,
            max_close_samples: 30,
            cells_per_axis: 20,
        }
    }
}

#[derive(Clone, Debug)]
struct Cell {
    motions: Vec<u32>,
    score: Real,
    iteration: u64,
    neighbours: u8,
}

/// The KPIECE1 planner.
pub struct Kpiece<Sys: ControlSystem> {
    /// The parameters.
    pub params: KpieceParams,
    motions: Motions<StateOf<Sys>, Sys::Control>,
}

impl<Sys: ControlSystem> Kpiece<Sys> {
    /// A planner with these parameters.
    pub fn new(params: KpieceParams) -> Self {
        Self {
            params,
            motions: Motions::new(),
        }
    }
}

/// A draw from the normal distribution (Box–Muller on two uniform draws).
fn gaussian(rng: &mut dyn Rng, mean: Real, sd: Real) -> Real {
    let u1: Real = 1.0 - rng.random::<Real>();
    let u2: Real = rng.random::<Real>();
    mean + sd * (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
}

/// An index in `[0, n)` from a half-normal distribution with its mode at `n − 1`
/// (OMPL's `halfNormalInt` with focus 3): recent entries are preferred.
fn half_normal_index(rng: &mut dyn Rng, n: usize) -> usize {
    let mean = n as Real;
    let mut v = gaussian(rng, mean, mean / 3.0);
    if v > mean {
        v = 2.0 * mean - v;
    }
    let r = v.max(0.0).floor() as usize;
    r.min(n - 1)
}

struct Grid {
    origin: [Real; 2],
    size: [Real; 2],
    cells: Vec<Cell>,
    index: HashMap<(i64, i64), usize>,
    exterior: usize,
}

impl Grid {
    fn coord(&self, p: [Real; 2]) -> (i64, i64) {
        (
            ((p[0] - self.origin[0]) / self.size[0]).floor() as i64,
            ((p[1] - self.origin[1]) / self.size[1]).floor() as i64,
        )
    }

    fn neighbours(c: (i64, i64)) -> [(i64, i64); 4] {
        [
            (c.0 - 1, c.1),
            (c.0 + 1, c.1),
            (c.0, c.1 - 1),
            (c.0, c.1 + 1),
        ]
    }

    /// Adds a motion to the cell at `coord`, creating the cell with `score` if needed;
    /// returns the cell index.
    fn add(&mut self, coord: (i64, i64), motion: u32, iteration: u64, score: Real) -> usize {
        if let Some(&i) = self.index.get(&coord) {
            self.cells[i].motions.push(motion);
            return i;
        }
        let i = self.cells.len();
        let mut neighbours = 0u8;
        for n in Self::neighbours(coord) {
            if let Some(&j) = self.index.get(&n) {
                neighbours += 1;
                self.cells[j].neighbours += 1;
                if self.cells[j].neighbours == 4 {
                    self.exterior -= 1;
                }
            }
        }
        self.cells.push(Cell {
            motions: vec![motion],
            score,
            iteration,
            neighbours,
        });
        if neighbours < 4 {
            self.exterior += 1;
        }
        self.index.insert(coord, i);
        i
    }

    /// The highest-scoring exterior (or interior) cell; the other kind when that kind is
    /// empty. Ties go to the older cell.
    fn top(&self, exterior: bool) -> usize {
        let mut best: Option<usize> = None;
        for pass in [exterior, !exterior] {
            for (i, c) in self.cells.iter().enumerate() {
                if (c.neighbours < 4) == pass && best.is_none_or(|b| c.score > self.cells[b].score)
                {
                    best = Some(i);
                }
            }
            if best.is_some() {
                break;
            }
        }
        best.expect("the grid holds the start's cell")
    }
}

impl<Sys: ControlSystem> KinoPlanner<Sys> for Kpiece<Sys> {
    fn name(&self) -> &'static str {
        "kpiece"
    }

    fn solve(
        &mut self,
        problem: &KinoProblem<Sys>,
        termination: &mut Termination,
        rng: &mut dyn Rng,
    ) -> KinoOutcome<StateOf<Sys>, Sys::Control> {
        self.motions = Motions::new();
        let stats = |n: usize, it: u64| PlannerStats {
            iterations: it,
            graph_states: n,
            graph_motions: n.saturating_sub(1),
        };
        if let Some(status) = check_endpoints(problem) {
            return KinoOutcome::failure(status, stats(0, 0));
        }
        let p = self.params;
        let sys = &*problem.system;
        let bounds = sys.control_bounds();
        let prop = problem.propagator();
        let (min_steps, max_steps) = (problem.propagation.min_steps, problem.propagation.max_steps);
        let (low, high) = position_box(sys, problem);
        let split = p.cells_per_axis.max(1) as Real;
        let mut grid = Grid {
            origin: low,
            size: [
                ((high[0] - low[0]) / split).max(1e-9),
                ((high[1] - low[1]) / split).max(1e-9),
            ],
            cells: Vec::new(),
            index: HashMap::new(),
            exterior: 0,
        };
        let mut iteration: u64 = 1;
        let root = self
            .motions
            .push(problem.start.clone(), NO_PARENT, Sys::Control::default(), 0);
        let d0 = problem.goal_distance(&problem.start);
        grid.add(
            grid.coord(xy(sys, &problem.start)),
            root,
            iteration,
            1.0 / (1e-3 + 1.0),
        );
        let mut closest = Closest {
            distance: d0,
            node: root,
            partial: None,
        };
        let mut close: Vec<(Real, usize, u32)> = Vec::new(); // (distance, cell, motion), sorted
        let finish = |motions: &Motions<_, _>,
                      status: PlannerStatus,
                      closest: Closest<StateOf<Sys>, Sys::Control>,
                      it: u64,
                      first: Option<Real>| {
            let s = stats(motions.nodes.len(), it);
            if status == PlannerStatus::Timeout {
                return KinoOutcome::failure(status, s);
            }
            KinoOutcome {
                status,
                trajectory: Some(motions.trajectory(closest.node, closest.partial)),
                goal_distance: closest.distance,
                stats: s,
                first_solution_time: first,
                cost: None,
            }
        };
        if problem.reaches(d0) {
            return finish(
                &self.motions,
                PlannerStatus::ExactSolution,
                closest,
                0,
                Some(0.0),
            );
        }
        let mut buf = Vec::with_capacity(max_steps.min(1024) as usize);
        let mut coords = Vec::with_capacity(max_steps.min(1024) as usize);
        while !termination.should_stop() {
            iteration += 1;
            // Choose the motion to expand and its cell.
            let (mut existing, ecell) = if !close.is_empty() && rng.random::<Real>() < p.goal_bias {
                let (d_best, cell, motion) = close.remove(0);
                // Put it back further down the list so that it is not chosen again at once.
                let d_worst = close.last().map_or(d_best, |c| c.0);
                insert_close(
                    &mut close,
                    p.max_close_samples,
                    (0.5 * (d_best + d_worst), cell, motion),
                );
                (motion, cell)
            } else {
                let frac_ext = grid.exterior as Real / grid.cells.len() as Real;
                let ext = rng.random::<Real>() < p.border_fraction.max(frac_ext);
                let c = grid.top(ext);
                if grid.cells[c].score < Real::EPSILON {
                    for cell in &mut grid.cells {
                        cell.score += 1.0 + (cell.iteration as Real).ln();
                    }
                }
                let n = grid.cells[c].motions.len();
                (grid.cells[c].motions[half_normal_index(rng, n)], c)
            };
            let u = bounds.sample(rng);
            let k = sample_steps(rng, min_steps, max_steps);
            let from = self.motions.nodes[existing as usize].state.clone();
            let n = prop.propagate_while_valid(&problem.si, &from, &u, k, &mut buf) as usize;
            if (n as u32) < min_steps {
                grid.cells[ecell].score *= p.bad_score_factor;
                continue;
            }
            let tree_size = self.motions.nodes.len();
            let avg_two_thirds = (2 * tree_size) / (3 * grid.cells.len());
            coords.clear();
            let mut interesting = false;
            for s in &buf {
                let c = grid.coord(xy(sys, s));
                coords.push(c);
                match grid.index.get(&c) {
                    None => interesting = true,
                    Some(&i) if grid.cells[i].motions.len() <= avg_two_thirds => interesting = true,
                    _ => {}
                }
            }
            let mut solved = false;
            if interesting || rng.random::<Real>() < 0.05 {
                let mut index = 0usize;
                'pieces: while index < n {
                    // The piece runs to the last step end in the same cell as `index`.
                    let mut next = index;
                    while next + 1 < n && coords[next + 1] == coords[index] {
                        next += 1;
                    }
                    // Goal test at every step end of the piece.
                    let mut end = next;
                    for (i, s) in buf.iter().enumerate().take(next + 1).skip(index) {
                        let d = problem.goal_distance(s);
                        let steps = (i - index + 1) as u32;
                        if d < closest.distance {
                            closest = Closest {
                                distance: d,
                                node: existing,
                                partial: Some((Segment { control: u, steps }, s.clone())),
                            };
                        }
                        if problem.reaches(d) {
                            end = i;
                            solved = true;
                            break;
                        }
                    }
                    let state = buf[end].clone();
                    let d = problem.goal_distance(&state);
                    let steps = (end - index + 1) as u32;
                    let id = self.motions.push(state, existing, u, steps);
                    if let Some((seg, _)) = &closest.partial
                        && closest.node == existing
                        && seg.steps == steps
                        && seg.control == u
                    {
                        closest.node = id;
                        closest.partial = None;
                    }
                    let score = (1.0 + (iteration as Real).ln()) / (1e-3 + d);
                    let cell = grid.add(coords[end], id, iteration, score);
                    if solved {
                        break 'pieces;
                    }
                    insert_close(&mut close, p.max_close_samples, (d, cell, id));
                    existing = id;
                    index = end + 1;
                }
            }
            if solved {
                let t = termination.elapsed();
                return finish(
                    &self.motions,
                    PlannerStatus::ExactSolution,
                    closest,
                    termination.iterations_done(),
                    Some(t),
                );
            }
            grid.cells[ecell].score *= p.good_score_factor;
        }
        let status = if closest.node == root && closest.partial.is_none() {
            PlannerStatus::Timeout
        } else {
            PlannerStatus::ApproximateSolution
        };
        finish(
            &self.motions,
            status,
            closest,
            termination.iterations_done(),
            None,
        )
    }

    fn clear(&mut self) {
        self.motions = Motions::new();
    }

    fn tree(&self) -> ControlTree<StateOf<Sys>, Sys::Control> {
        self.motions.control_tree(|_| true)
    }
}

/// Keeps the `max` entries with the smallest distance, sorted (ties: older first).
fn insert_close(close: &mut Vec<(Real, usize, u32)>, max: usize, entry: (Real, usize, u32)) {
    if max == 0 {
        return;
    }
    if close.len() >= max && close.last().is_some_and(|w| w.0 <= entry.0) {
        return;
    }
    let at = close.partition_point(|c| c.0 <= entry.0);
    close.insert(at, entry);
    close.truncate(max);
}
