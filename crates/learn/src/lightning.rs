//! Lightning (Berenson, Abbeel, Goldberg 2012): the retrieved path, repaired by
//! RRT-Connect where the new scene blocks it, racing a planner that starts from
//! scratch; the first to finish wins.
//!
//! # Repair
//! The retrieved path is the stored path of [`experience_centres`]' entry, with the new
//! start before it and the new goal nearest to the stored goal after it. Waypoints that
//! are now in collision are dropped; every consecutive pair of kept waypoints whose
//! straight motion is blocked is re-planned by RRT-Connect (uniform sampling) between
//! the two, one segment after the other, from one iteration budget and one generator.
//!
//! # The race, deterministic
//! Lightning runs its two planners as threads and keeps the first answer, so which one
//! wins depends on the machine. Here they alternate by iterations: in round k the
//! scratch planner does its k-th iteration, then the repair does its k-th (the repair's
//! iterations are those of its segment planners; checking a straight segment costs
//! checks, no iteration). Each side draws only from its own generator, so its k-th
//! iteration is the same whether it runs alone or interleaved; the race therefore equals
//! running each side alone and comparing iteration counts, which is how [`race`]
//! computes it: the repair first (up to the budget), then the scratch planner up to the
//! repair's count, and when the scratch planner wins at round k the repair again up to
//! k − 1 iterations, to charge only the work it did before it lost. The result depends
//! only on the task, the path, the budget and the seed.

use crate::db::ExperienceDb;
use crate::sampler::experience_centres;
use crate::task::Task;
use piano_cspace::problem::PlanningProblem;
use piano_cspace::{RealVectorSpace, StateSpace, seeded_rng};
use piano_sampling::{Planner, RrtConnect, Stopwatch, Termination};

/// Which side of the race found the path.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Winner {
    /// Planning from scratch (uniform RRT-Connect).
    Scratch,
    /// The repaired retrieved path.
    Repair,
}

/// What a race gave.
#[derive(Clone, Debug, PartialEq)]
pub struct RaceOutcome<const N: usize> {
    /// The winning path, start first, ending at one of the task's goals.
    pub path: Option<Vec<[f64; N]>>,
    /// Which side won (`None` when neither finished within the budget).
    pub winner: Option<Winner>,
    /// Iterations both sides did together.
    pub iterations: u64,
    /// Configurations checked by both sides ([`Task::checks`]), counting only the work
    /// done before the race ended.
    pub checks: u64,
    /// Seconds of retrieval plus the runs that make up the race (a repair run that the
    /// replay discards is not counted).
    pub time_s: f64,
    /// The database entry whose path was repaired (`None` for an empty database).
    pub entry: Option<usize>,
    /// Segments of the retrieved path the repair had to re-plan (when it finished or
    /// stopped).
    pub replanned: usize,
}

/// What one repair attempt gave.
struct Repair<const N: usize> {
    path: Option<Vec<[f64; N]>>,
    iterations: u64,
    replanned: usize,
}

/// The retrieved path between `start` and `goal` (dropping its invalid waypoints),
/// repaired with RRT-Connect within `budget` iterations in total.
fn repair<const N: usize>(
    task: &Task<N>,
    retrieved: &[[f64; N]],
    goal: [f64; N],
    budget: u64,
    seed: u64,
) -> Repair<N> {
    let si = &task.si;
    let mut waypoints = vec![task.start];
    waypoints.extend(retrieved.iter().copied().filter(|q| si.is_valid(q)));
    waypoints.push(goal);
    let mut rng = seeded_rng(seed);
    let mut path = vec![task.start];
    let (mut iterations, mut replanned) = (0u64, 0usize);
    for w in waypoints.windows(2) {
        let (a, b) = (w[0], w[1]);
        if si.space().distance(&a, &b) == 0.0 {
            continue;
        }
        if si.check_motion(&a, &b) {
            path.push(b);
            continue;
        }
        replanned += 1;
        let problem = PlanningProblem::new(si.clone(), a, b);
        let mut planner = RrtConnect::<RealVectorSpace<N>>::new(Default::default());
        let outcome = planner.solve(
            &problem,
            &mut Termination::iterations(budget - iterations),
            &mut rng,
        );
        iterations += outcome.stats.iterations;
        match outcome.path {
            Some(p) if outcome.status.is_exact() => path.extend(p.into_iter().skip(1)),
            _ => {
                return Repair {
                    path: None,
                    iterations,
                    replanned,
                };
            }
        }
    }
    Repair {
        path: Some(path),
        iterations,
        replanned,
    }
}

/// The seed of the repair side for race seed `seed` (the scratch side uses `seed`).
pub fn repair_seed(seed: u64) -> u64 {
    seed ^ 0x9e37_79b9_7f4a_7c15
}

/// Races the repair of the most similar stored path ([`experience_centres`]'
/// entry) against uniform RRT-Connect from scratch, by alternating iterations (module
/// docs), each side with at most `budget` iterations. The scratch side draws from
/// `seeded_rng(seed)` (so it is exactly the uniform baseline of the same seed), the
/// repair from `seeded_rng(repair_seed(seed))`.
pub fn race<const N: usize>(
    task: &Task<N>,
    db: &ExperienceDb,
    budget: u64,
    seed: u64,
) -> RaceOutcome<N> {
    let clock = Stopwatch::start();
    let (_, entry) = experience_centres::<N>(db, &task.start, &task.goals, &task.workspace);
    let stored: Vec<[f64; N]> = entry
        .map(|i| {
            db.entries[i]
                .path
                .iter()
                .filter_map(|q| q.as_slice().try_into().ok())
                .collect()
        })
        .unwrap_or_default();
    let space = task.si.space();
    let goal = match stored.last() {
        Some(end) => *task
            .goals
            .iter()
            .min_by(|a, b| space.distance(a, end).total_cmp(&space.distance(b, end)))
            .expect("a task has a goal"),
        None => task.goals[0],
    };
    let retrieval_s = clock.elapsed_s();
    // The checks and seconds of one run of a side.
    let counted = |f: &mut dyn FnMut()| {
        let (before, clock) = ((task.checks)(), Stopwatch::start());
        f();
        ((task.checks)() - before, clock.elapsed_s())
    };
    // The repair alone, within the budget (none without a stored path).
    let mut fixed = Repair {
        path: None,
        iterations: 0,
        replanned: 0,
    };
    let mut repair_cost = (0, 0.0);
    if entry.is_some() {
        repair_cost = counted(&mut || {
            fixed = repair(task, &stored, goal, budget, repair_seed(seed));
        });
    }
    // The scratch side up to the round the repair finished in (ties go to the scratch
    // side, which moves first in a round).
    let scratch_budget = if fixed.path.is_some() {
        fixed.iterations
    } else {
        budget
    };
    let problem = task.planning_problem();
    let mut scratch = None;
    let scratch_cost = counted(&mut || {
        let mut planner = RrtConnect::<RealVectorSpace<N>>::new(Default::default());
        scratch = Some(planner.solve(
            &problem,
            &mut Termination::iterations(scratch_budget),
            &mut seeded_rng(seed),
        ));
    });
    let scratch = scratch.expect("ran");
    if scratch.status.is_exact() {
        let won_at = scratch.stats.iterations;
        // Charge the repair only for its first won_at - 1 iterations.
        let mut lost = None;
        repair_cost = if entry.is_some() {
            counted(&mut || {
                lost = Some(repair(
                    task,
                    &stored,
                    goal,
                    won_at.saturating_sub(1),
                    repair_seed(seed),
                ));
            })
        } else {
            (0, 0.0)
        };
        let lost = lost.map_or((0, 0), |r| (r.iterations, r.replanned));
        return RaceOutcome {
            path: scratch.path,
            winner: Some(Winner::Scratch),
            iterations: won_at + lost.0,
            checks: scratch_cost.0 + repair_cost.0,
            time_s: retrieval_s + scratch_cost.1 + repair_cost.1,
            entry,
            replanned: lost.1,
        };
    }
    let winner = fixed.path.is_some().then_some(Winner::Repair);
    RaceOutcome {
        iterations: scratch.stats.iterations + fixed.iterations,
        path: fixed.path,
        winner,
        checks: scratch_cost.0 + repair_cost.0,
        time_s: retrieval_s + scratch_cost.1 + repair_cost.1,
        entry,
        replanned: fixed.replanned,
    }
}
