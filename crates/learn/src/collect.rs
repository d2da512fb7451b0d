//! Training: solve problems, shortcut their paths, keep the critical configurations.

use crate::db::{Critical, DbParams, Experience, ExperienceDb};
use crate::task::Task;
use piano_cspace::{RealVectorSpace, StateSpace, seeded_rng};
use piano_sampling::simplify::shortcut;
use piano_sampling::{Planner, RrtConnect, Termination};

/// How training problems are solved.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CollectParams {
    /// Iteration budget of RRT-Connect per problem.
    pub iterations: u64,
    /// Base seed: problem `i` (0-based position in the list) is solved with
    /// `seed + i`.
    pub seed: u64,
    /// Shortcut attempts per path (and the number of attempts in a row without
    /// improvement after which shortcutting stops is a fifth of it).
    pub shortcut_steps: usize,
}

impl Default for CollectParams {
    fn default() -> Self {
        Self {
            iterations: 100_000,
            seed: 1,
            shortcut_steps: 200,
        }
    }
}

/// What collecting one problem gave.
#[derive(Clone, Debug, PartialEq)]
pub enum Collected {
    /// Solved; the experience was stored.
    Stored {
        /// Critical configurations kept.
        critical: usize,
    },
    /// Not solved within the budget; nothing stored.
    Unsolved,
}

/// Solves each task with RRT-Connect (seeded, see [`CollectParams::seed`]), shortcuts
/// the path and adds it with its critical configurations to `db`. Returns one
/// [`Collected`] per task, in order. The result depends only on the tasks, the
/// parameters and the database's [`DbParams`].
pub fn collect<const N: usize>(
    db: &mut ExperienceDb,
    tasks: &[Task<N>],
    params: &CollectParams,
) -> Vec<Collected> {
    tasks
        .iter()
        .enumerate()
        .map(|(i, task)| {
            let seed = params.seed.wrapping_add(i as u64);
            match solve_and_extract(task, params, &db.params, seed) {
                Some(e) => {
                    let critical = e.critical.len();
                    db.entries.push(e);
                    Collected::Stored { critical }
                }
                None => Collected::Unsolved,
            }
        })
        .collect()
}

/// One task: the experience, or `None` when RRT-Connect found no path.
pub fn solve_and_extract<const N: usize>(
    task: &Task<N>,
    params: &CollectParams,
    db_params: &DbParams,
    seed: u64,
) -> Option<Experience> {
    let problem = task.planning_problem();
    let mut rng = seeded_rng(seed);
    let mut planner = RrtConnect::<RealVectorSpace<N>>::new(Default::default());
    let outcome = planner.solve(
        &problem,
        &mut Termination::iterations(params.iterations),
        &mut rng,
    );
    if !outcome.status.is_exact() {
        return None;
    }
    let mut path = outcome.path?;
    shortcut(
        &task.si,
        &mut path,
        params.shortcut_steps,
        (params.shortcut_steps / 5).max(1),
        &mut rng,
    );
    let critical = critical_configurations(task, &path, db_params);
    let goal = *path.last()?;
    Some(Experience {
        source: task.name.clone(),
        seed,
        start: task.start.to_vec(),
        goal: goal.to_vec(),
        workspace: task.workspace.clone(),
        path: path.iter().map(|q| q.to_vec()).collect(),
        critical,
    })
}

/// The states of `path` (cut every σ/2 of joint-space distance) that are critical:
/// closer than `clearance` to an obstacle, or closer than twice that to two obstacles
/// (a passage), and valid (positive separation from every obstacle: an interpolated state
/// of a path checked at a finite resolution may graze a corner). Kept states are at least σ/2 apart along the path; each records the two
/// obstacles nearest to the robot. When no state qualifies, the interior waypoints of
/// the path are kept instead (the places where a shortcut path bends are where
/// obstacles forced it to).
pub fn critical_configurations<const N: usize>(
    task: &Task<N>,
    path: &[[f64; N]],
    p: &DbParams,
) -> Vec<Critical> {
    let space = task.si.space();
    let step = 0.5 * p.sigma;
    let mut states = Vec::new();
    for w in path.windows(2) {
        let d = space.distance(&w[0], &w[1]);
        let n = ((d / step).ceil() as usize).max(1);
        for j in 0..n {
            states.push(space.interpolate(&w[0], &w[1], j as f64 / n as f64));
        }
    }
    if let Some(last) = path.last() {
        states.push(*last);
    }
    let nearest_two = |q: &[f64; N]| -> Option<([usize; 2], f64, f64)> {
        let seps = (task.separations)(q);
        let mut order: Vec<usize> = (0..seps.len()).collect();
        order.sort_by(|&a, &b| seps[a].total_cmp(&seps[b]).then(a.cmp(&b)));
        let first = *order.first()?;
        let second = order.get(1).copied().unwrap_or(first);
        Some(([first, second], seps[first], seps[second]))
    };
    let mut kept: Vec<Critical> = Vec::new();
    let mut last: Option<[f64; N]> = None;
    for q in &states {
        let Some((pair, s0, s1)) = nearest_two(q) else {
            break;
        };
        let critical = (s0 < p.clearance || s1 < 2.0 * p.clearance) && s0 > 0.0;
        let far_enough = last.is_none_or(|l| space.distance(&l, q) >= step);
        if critical && far_enough {
            kept.push(Critical {
                q: q.to_vec(),
                obstacles: pair,
            });
            last = Some(*q);
        }
    }
    if kept.is_empty() && path.len() > 2 {
        for q in &path[1..path.len() - 1] {
            if let Some((pair, _, _)) = nearest_two(q) {
                kept.push(Critical {
                    q: q.to_vec(),
                    obstacles: pair,
                });
            }
        }
    }
    kept
}
