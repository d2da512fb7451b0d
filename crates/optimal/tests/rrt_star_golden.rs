//! RRT* and Informed RRT* keep, bit for bit, the runs of their unsplit `solve` (commit
//! 8d76f14 with the working tree of 2026-12-22 09:30): the guard for splitting `solve`
//! into named steps. For each setting below (k-nearest and radius rule, lazy and eager
//! parent choice, pruning, informed and rejection sampling, new-state rejection) and three
//! seeds, a fingerprint of everything the run reports (path and cost history as bits,
//! counters, checks) and of its recorded graph events.

mod common;

use common::scene;
use piano_cspace::StateSpace;
use piano_cspace::problem::PlanningProblem;
use piano_optimal::{InformedRrtStar, RrtStar, RrtStarParams};
use piano_sampling::Planner;
use piano_sampling::contract::record_run;
use piano_sampling::record::Recorder;

/// FNV-1a over bytes.
fn fnv(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    h
}

/// The fingerprint of runs of `make`'s planners on `problem` from seeds 1, 2 and 3: the
/// run records and the graph events (states as coordinate bits).
fn fingerprint<S: StateSpace + 'static>(
    problem: &PlanningProblem<S>,
    make: &dyn Fn() -> Box<dyn Planner<S>>,
    iterations: u64,
) -> u64 {
    let space = problem.si.space();
    let mut text = String::new();
    for seed in 1..=3 {
        let mut planner = make();
        let recorder = Recorder::new();
        assert!(planner.set_recorder(Some(recorder.clone())));
        let record = record_run(problem, planner.as_mut(), iterations, seed);
        text.push_str(&format!("{record:?}\n"));
        for event in recorder.take() {
            use piano_sampling::record::GraphEvent::*;
            let bits = |s: &S::State| {
                space
                    .coordinates(s)
                    .iter()
                    .map(|x| x.to_bits())
                    .collect::<Vec<_>>()
            };
            let line = match event {
                Add {
                    id,
                    parent,
                    tree,
                    state,
                } => format!("add {id} {parent:?} {tree} {:?}", bits(&state)),
                Rewire { id, parent } => format!("rewire {id} {parent}"),
                Remove { id } => format!("remove {id}"),
                Link { a, b } => format!("link {a} {b}"),
                Unlink { a, b } => format!("unlink {a} {b}"),
                Best { path, cost } => format!(
                    "best {} {:?}",
                    cost.to_bits(),
                    path.iter().map(bits).collect::<Vec<_>>()
                ),
            };
            text.push_str(&line);
            text.push('\n');
        }
    }
    fnv(text.as_bytes())
}

/// The settings compared, by name.
fn settings() -> Vec<(&'static str, RrtStarParams, bool)> {
    let d = RrtStarParams::default();
    vec![
        ("rrt-star", d.clone(), false),
        (
            "radius, eager, pruning",
            RrtStarParams {
                use_k_nearest: false,
                delay_collision_checking: false,
                tree_pruning: true,
                ..d.clone()
            },
            false,
        ),
        (
            "rejection sampling, new-state rejection, tree costs",
            RrtStarParams {
                sample_rejection: true,
                new_state_rejection: true,
                use_admissible_heuristic: false,
                tree_pruning: true,
                ..d.clone()
            },
            false,
        ),
        ("informed-rrt-star", RrtStarParams::informed(), true),
        (
            "informed, radius rule",
            RrtStarParams {
                use_k_nearest: false,
                ..RrtStarParams::informed()
            },
            true,
        ),
    ]
}

fn check<S: StateSpace + 'static>(problem: &PlanningProblem<S>, iterations: u64, expected: &[u64]) {
    let got: Vec<u64> = settings()
        .into_iter()
        .map(|(_, params, informed)| {
            let make = move || -> Box<dyn Planner<S>> {
                if informed {
                    Box::new(InformedRrtStar::new(params.clone()))
                } else {
                    Box::new(RrtStar::new(params.clone()))
                }
            };
            fingerprint(problem, &make, iterations)
        })
        .collect();
    let names: Vec<_> = settings().iter().map(|s| s.0).collect();
    assert_eq!(got, expected, "{names:?}: {got:#x?}");
}

#[test]
fn rrt_star_runs_are_unchanged_on_the_point_maze() {
    let problem = scene("scenes/point_maze.scene.json").r2_problem().unwrap();
    check(&problem, 1500, &POINT_MAZE);
}

#[test]
fn rrt_star_runs_are_unchanged_on_the_piano_movers_problem() {
    let problem = scene("scenes/piano_movers.scene.json")
        .se2_problem()
        .unwrap();
    check(&problem, 600, &PIANO_MOVERS);
}

const POINT_MAZE: [u64; 5] = [
    0x67884b56c6fbf6b3,
    0x1863d33b15f5d90c,
    0xb6d41609a1dbd38e,
    0x8ae1e6ff49b592d6,
    0x4ae11c5188de9da5,
];
const PIANO_MOVERS: [u64; 5] = [
    0x87d38b0ae447f797,
    0x7acd817269b11033,
    0x87d38b0ae447f797,
    0x87d38b0ae447f797,
    0x7acd817269b11033,
];
