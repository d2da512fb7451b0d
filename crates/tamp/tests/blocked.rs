//! The `blocked` family: every result checked against outside truths — the plan replayed
//! on the PDDL itself (piano-task's validator, independent of grounding), every
//! trajectory re-sampled densely with the held block against the scene's boxes (code
//! independent of the planner's exact sweep test), the final scene against the goal.

use piano_tamp::{ConstraintKind, Params, Problem, Status, TampError, TaskPlanner, solve};
use std::path::PathBuf;

fn dir() -> PathBuf {
    PathBuf::from(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../fixtures/tamp/blocked"
    ))
}

/// Loads `problem` and `scene` (paths relative to `fixtures/tamp/blocked`, the folder of
/// the planar domain) with the planar domain.
fn load(problem: &str, scene: &str) -> Problem {
    let read = |f: &str| std::fs::read_to_string(dir().join(f)).unwrap();
    Problem::parse(
        &read("domain.pddl"),
        "domain.pddl",
        &read(problem),
        problem,
        &read(scene),
        scene,
    )
    .unwrap()
}

/// Problem `n` of a family folder beside `blocked` (`blocked`, `tight`):
/// `FAMILY/FAMILY-n.pddl` with its scene `FAMILY/FAMILY-n.tamp.json`.
fn sized(family: &str, n: usize) -> Problem {
    load(
        &format!("../{family}/{family}-{n}.pddl"),
        &format!("../{family}/{family}-{n}.tamp.json"),
    )
}

/// Solves `p` with `planner` and constraint `kind` (the other parameters the defaults)
/// and checks the result with [`check`]; returns it with its plan length.
fn solve_checked(
    p: &Problem,
    planner: TaskPlanner,
    kind: ConstraintKind,
) -> (piano_tamp::TampResult, usize) {
    let params = Params {
        planner,
        constraint: kind,
        ..Default::default()
    };
    let r = solve(p, &params).unwrap();
    let n = check(p, &r);
    (r, n)
}

/// Interior overlap of boxes `[x0, x1] × [y0, y1]` deeper than 1e-9 (rounding of a
/// resting or grasped block is contact, not collision).
fn overlap(a: [f64; 4], b: [f64; 4]) -> bool {
    let e = 1e-9;
    a[0] < b[1] - e && b[0] < a[1] - e && a[2] < b[3] - e && b[2] < a[3] - e
}

/// Checks a solved result; returns the plan length.
fn check(p: &Problem, r: &piano_tamp::TampResult) -> usize {
    assert_eq!(r.status, Status::Solved, "{}", r.story());
    // 1. the plan on the PDDL semantics
    let steps: Vec<piano_task::pddl::PlanStep> = {
        let text: Vec<String> = r.steps.iter().map(|s| s.action.clone()).collect();
        piano_task::pddl::parse_plan(&text.join("\n"), "plan").unwrap()
    };
    piano_task::validate_pddl(&p.domain, &p.problem, &steps).unwrap();
    // 2. trajectories, re-sampled every millimetre, with the held block
    let scene: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir().join(&p.scene.file)).unwrap()).unwrap();
    let size = |b: &str| -> [f64; 2] {
        let s = &scene["blocks"][b]["size"];
        [s[0].as_f64().unwrap(), s[1].as_f64().unwrap()]
    };
    let g = [
        scene["gripper"]["size"][0].as_f64().unwrap(),
        scene["gripper"]["size"][1].as_f64().unwrap(),
    ];
    let mut fixed: Vec<[f64; 4]> = vec![[-1e9, 1e9, -1e9, 0.0]]; // the table
    for o in scene["obstacles"].as_array().unwrap() {
        let (a, b) = (&o["min"], &o["max"]);
        fixed.push([
            a[0].as_f64().unwrap(),
            b[0].as_f64().unwrap(),
            a[1].as_f64().unwrap(),
            b[1].as_f64().unwrap(),
        ]);
    }
    let slot_x = |s: &str| scene["slots"][s].as_f64().unwrap();
    // positions from the PDDL init, replayed action by action
    let mut at: std::collections::BTreeMap<String, String> = p
        .problem
        .init
        .iter()
        .filter(|a| a.predicate == "at")
        .map(|a| (a.args[0].clone(), a.args[1].clone()))
        .collect();
    let home = &scene["gripper"]["home"];
    let mut q = [home[0].as_f64().unwrap(), home[1].as_f64().unwrap()];
    for s in &r.steps {
        let words: Vec<&str> = s
            .action
            .trim_matches(['(', ')'])
            .split_whitespace()
            .collect();
        let (kind, block, slot) = (words[0], words[1], words[2]);
        let t = &s.trajectory;
        assert!(t.len() >= 2, "{}: no trajectory", s.action);
        assert_eq!(t[0], q, "{}: starts where the last action ended", s.action);
        let end = *t.last().unwrap();
        assert!(
            (end[0] - slot_x(slot)).abs() < 1e-12,
            "{}: ends above {slot}",
            s.action
        );
        assert!(
            (end[1] - size(block)[1] - 1e-3).abs() < 1e-9,
            "{}: grasp height",
            s.action
        );
        let held = if kind == "place" { Some(block) } else { None };
        assert_eq!(s.held.as_deref(), held, "{}", s.action);
        let resting: Vec<[f64; 4]> = at
            .iter()
            .filter(|(b, _)| Some(b.as_str()) != held)
            .map(|(b, sl)| {
                let (x, w) = (slot_x(sl), size(b));
                [x - w[0] / 2.0, x + w[0] / 2.0, 0.0, w[1]]
            })
            .collect();
        for w in t.windows(2) {
            let len = ((w[1][0] - w[0][0]).powi(2) + (w[1][1] - w[0][1]).powi(2)).sqrt();
            let n = (len / 1e-3).ceil().max(1.0) as usize;
            for k in 0..=n {
                let u = k as f64 / n as f64;
                let c = [
                    w[0][0] + u * (w[1][0] - w[0][0]),
                    w[0][1] + u * (w[1][1] - w[0][1]),
                ];
                let mut boxes = vec![[c[0] - g[0] / 2.0, c[0] + g[0] / 2.0, c[1], c[1] + g[1]]];
                if let Some(b) = held {
                    let sz = size(b);
                    let top = c[1] - 1e-3;
                    boxes.push([c[0] - sz[0] / 2.0, c[0] + sz[0] / 2.0, top - sz[1], top]);
                }
                for m in &boxes {
                    for o in fixed.iter().chain(resting.iter()) {
                        assert!(!overlap(*m, *o), "{}: collision at {c:?}", s.action);
                    }
                }
            }
        }
        q = end;
        match kind {
            "pick" => {
                assert_eq!(at.remove(block).as_deref(), Some(slot), "{}", s.action);
            }
            "place" => {
                at.insert(block.to_string(), slot.to_string());
            }
            other => panic!("unexpected action {other}"),
        }
    }
    // 3. the final scene: blocks do not overlap, the goal's block is inside the red region
    let boxes: Vec<(String, [f64; 4])> = at
        .iter()
        .map(|(b, sl)| {
            let (x, w) = (slot_x(sl), size(b));
            (b.clone(), [x - w[0] / 2.0, x + w[0] / 2.0, 0.0, w[1]])
        })
        .collect();
    for i in 0..boxes.len() {
        for j in i + 1..boxes.len() {
            assert!(
                !overlap(boxes[i].1, boxes[j].1),
                "{} and {} overlap at the end",
                boxes[i].0,
                boxes[j].0
            );
        }
    }
    // every (inside BLOCK REGION) of the goal: the block's whole width in the region
    let mut inside = 0;
    for &g in &p.task.goal {
        let (pred, args) = &p.task.fact_atoms[g as usize];
        assert_eq!(pred, "inside", "a goal fact the test does not check");
        let region = &scene["regions"][&args[1]];
        let (lo, hi) = (region[0].as_f64().unwrap(), region[1].as_f64().unwrap());
        let b = boxes
            .iter()
            .find(|(b, _)| *b == args[0])
            .unwrap_or_else(|| panic!("{} rests at the end", args[0]))
            .1;
        assert!(
            lo <= b[0] && b[1] <= hi,
            "{} is inside {} at the end",
            args[0],
            args[1]
        );
        inside += 1;
    }
    assert!(inside >= 1);
    r.steps.len()
}

#[test]
fn blocked_is_solved_by_every_planner_and_constraint_kind_and_the_results_check_out() {
    let p = load("blocked-2.pddl", "blocked-2.tamp.json");
    let mut lengths = Vec::new();
    for (planner, kind) in [
        (TaskPlanner::Sat, ConstraintKind::Plan),
        (TaskPlanner::Sat, ConstraintKind::State),
        (TaskPlanner::Sat, ConstraintKind::Objects),
        (TaskPlanner::Search, ConstraintKind::State),
        (TaskPlanner::Search, ConstraintKind::Objects),
    ] {
        let (r, n) = solve_checked(&p, planner, kind);
        // The first plan puts a next to b in the red region: the geometry says no.
        assert!(
            r.motion_failures >= 1,
            "{planner:?}/{kind:?}: {}",
            r.story()
        );
        assert_eq!(r.constraints.len(), r.motion_failures);
        assert!(r.story().contains("Motion Planning Failed!"));
        lengths.push((planner, kind, n, r.task_plans));
    }
    // SATPlan's plans are shortest under the constraints: 4 actions (b out of the way, or
    // b moved within the red region, then a in).
    for &(planner, kind, n, _) in &lengths {
        if planner == TaskPlanner::Sat {
            assert_eq!(n, 4, "{kind:?}");
        }
    }
    // The objects constraint is at least as strong as the state one: no more task plans.
    let plans = |k| {
        lengths
            .iter()
            .find(|l| l.0 == TaskPlanner::Sat && l.1 == k)
            .unwrap()
            .3
    };
    assert!(plans(ConstraintKind::Objects) <= plans(ConstraintKind::State));
    assert!(plans(ConstraintKind::State) <= plans(ConstraintKind::Plan));
}

#[test]
fn more_blocks_still_solve_and_check_out() {
    for n in [4, 8] {
        solve_checked(
            &sized("blocked", n),
            TaskPlanner::Sat,
            ConstraintKind::Objects,
        );
    }
}

#[test]
fn the_same_seed_gives_the_same_result() {
    let p = load("blocked-2.pddl", "blocked-2.tamp.json");
    let a = solve(&p, &Params::default()).unwrap();
    let b = solve(&p, &Params::default()).unwrap();
    assert_eq!(a.steps, b.steps);
    assert_eq!(a.events, b.events);
}

#[test]
fn an_unsolvable_problem_ends_after_the_horizon_with_a_clear_message() {
    let p = load("blocked-2.pddl", "lidded-2.tamp.json");
    let params = Params {
        max_steps: 6,
        ..Default::default()
    };
    let r = solve(&p, &params).unwrap();
    match &r.status {
        Status::NoPlan(m) => assert!(m.contains("no task plan of at most 6 steps"), "{m}"),
        s => panic!("expected no plan, got {s:?}"),
    }
    assert!(r.motion_failures > 0);
    let params = Params {
        planner: TaskPlanner::Search,
        ..Default::default()
    };
    assert!(matches!(
        solve(&p, &params).unwrap().status,
        Status::NoPlan(_)
    ));
}

#[test]
fn scene_errors_name_the_file_the_line_and_the_field() {
    let read = |f: &str| std::fs::read_to_string(dir().join(f)).unwrap();
    let (d, pr) = (read("domain.pddl"), read("blocked-2.pddl"));
    let good = read("blocked-2.tamp.json");
    let parse = |s: &str| {
        Problem::parse(&d, "domain.pddl", &pr, "blocked-2.pddl", s, "s.json")
            .err()
            .unwrap()
    };
    // a negative size, on the line of block b
    let at_b = good.find("\"b\": {").unwrap();
    let one = at_b + good[at_b..].find("1.0").unwrap();
    let bad = format!("{}-{}", &good[..one], &good[one..]);
    let e = parse(&bad);
    let TampError::Scene {
        file, line, field, ..
    } = &e
    else {
        panic!("{e}")
    };
    assert_eq!(file, "s.json");
    assert_eq!(field, "blocks.b.size");
    let expected = good.lines().position(|l| l.contains("\"b\"")).unwrap() + 1;
    assert_eq!(*line, expected, "{e}");
    // a field of the wrong type
    let e = parse(&good.replace("\"iterations\": 20000", "\"iterations\": \"many\""));
    assert!(e.to_string().contains("motion.iterations"), "{e}");
    let expected = good.lines().position(|l| l.contains("iterations")).unwrap() + 1;
    assert!(e.to_string().contains(&format!("line {expected}")), "{e}");
    // a block the PDDL has but the scene lacks
    let e = parse(&good.replace("\"b\": {", "\"z\": {"));
    assert!(
        e.to_string().contains("not among the scene's blocks"),
        "{e}"
    );
    // an action the domain does not have
    let e = parse(&good.replace("\"action\": \"pick\"", "\"action\": \"grab\""));
    assert!(
        e.to_string().contains("binding.pick.action") && e.to_string().contains("grab"),
        "{e}"
    );
}

#[test]
fn the_table_setting_recovers_when_the_cup_set_down_first_leaves_no_room_for_the_plate() {
    // The robot starts holding the cup; the shortest plan (3 actions) sets it on the
    // saucer, then the plate: the gripper, wider than the plate, strikes the cup. The
    // loop forbids that placement and sets the plate first (5 actions: the cup goes to
    // the counter and back).
    let p = load("../table/setting-1.pddl", "../table/table.tamp.json");
    for (planner, kind) in [
        (TaskPlanner::Sat, ConstraintKind::State),
        (TaskPlanner::Sat, ConstraintKind::Objects),
        (TaskPlanner::Search, ConstraintKind::State),
    ] {
        let (r, n) = solve_checked(&p, planner, kind);
        let story = r.story();
        assert!(
            story.starts_with("Task plan 1 (3 actions): (place cup saucer saucer-1)"),
            "{story}"
        );
        let failed = story
            .lines()
            .find(|l| l.contains("Motion Planning Failed!"))
            .unwrap_or_else(|| panic!("{story}"));
        assert!(
            failed.contains("(place plate mat mat-1)") && failed.contains("cup"),
            "{story}"
        );
        if planner == TaskPlanner::Sat {
            assert_eq!(n, 5, "{kind:?}: {story}");
        }
        // the plate is set down before the cup's last placement
        let last = |a: &str| {
            r.steps
                .iter()
                .rposition(|s| s.action.starts_with(a))
                .unwrap()
        };
        assert!(
            last("(place plate mat") < last("(place cup saucer"),
            "{story}"
        );
    }
}

#[test]
fn tight_packs_two_blocks_into_a_region_two_and_a_half_wide() {
    // With the red slots a quarter block apart, most pairs of red slots overlap: the
    // loop must find a pair at least a block apart.
    for n in [2, 4, 8] {
        let (r, len) = solve_checked(
            &sized("tight", n),
            TaskPlanner::Sat,
            ConstraintKind::Objects,
        );
        assert_eq!(len, 4, "{}", r.story());
    }
}
