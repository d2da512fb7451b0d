//! `piano tamp` end to end: the JSON report of the blocked problem (plan re-validated on
//! the PDDL, every action with a trajectory, failures and constraints counted, TMKit's
//! times), the story of --verbose, the storyboard, the exit statuses.

use std::path::{Path, PathBuf};
use std::process::Command;

fn fixtures() -> PathBuf {
    PathBuf::from(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../fixtures/tamp/blocked"
    ))
}

fn piano(args: &[&str]) -> std::process::Output {
    Command::new(env!("CARGO_BIN_EXE_piano"))
        .args(args)
        .output()
        .unwrap()
}

/// `piano tamp DOMAIN PROBLEM SCENE EXTRA...`.
fn tamp(dom: &Path, prob: &Path, scene: &Path, extra: &[&str]) -> std::process::Output {
    let mut args = vec![
        "tamp",
        dom.to_str().unwrap(),
        prob.to_str().unwrap(),
        scene.to_str().unwrap(),
    ];
    args.extend_from_slice(extra);
    piano(&args)
}

/// The action names of a JSON report's plan.
fn plan_of(j: &serde_json::Value) -> Vec<String> {
    j["plan"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_str().unwrap().to_string())
        .collect()
}

/// TMKit's breakdown adds up: total = task + motion + integration.
fn assert_times_add_up(j: &serde_json::Value) {
    let t = &j["times"];
    let sum = t["task_s"].as_f64().unwrap()
        + t["motion_s"].as_f64().unwrap()
        + t["integration_s"].as_f64().unwrap();
    assert!((sum - t["total_s"].as_f64().unwrap()).abs() < 1e-6, "{t}");
}

/// `piano check` on a temporary file `name` holding `text`: the exit code, stdout and
/// stderr together, and the file's path (already removed).
fn check_written(name: &str, text: &str) -> (Option<i32>, String, PathBuf) {
    let path = std::env::temp_dir().join(format!("piano-{}-{name}", std::process::id()));
    std::fs::write(&path, text).unwrap();
    let out = piano(&["check", path.to_str().unwrap()]);
    std::fs::remove_file(&path).ok();
    let all =
        String::from_utf8_lossy(&out.stdout).to_string() + &String::from_utf8_lossy(&out.stderr);
    (out.status.code(), all, path)
}

#[test]
fn blocked_json_report_has_the_plan_trajectories_failures_and_times() {
    let d = fixtures();
    let (dom, prob, scene) = (
        d.join("domain.pddl"),
        d.join("blocked-2.pddl"),
        d.join("blocked-2.tamp.json"),
    );
    let svg = std::env::temp_dir().join(format!("piano-tamp-test-{}.svg", std::process::id()));
    let out = tamp(
        &dom,
        &prob,
        &scene,
        &["--json", "--verbose", "--svg", svg.to_str().unwrap()],
    );
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let j: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(j["status"], "solved");
    let plan = plan_of(&j);
    let dt = std::fs::read_to_string(&dom).unwrap();
    let pt = std::fs::read_to_string(&prob).unwrap();
    let dd = piano_task::pddl::parse_domain(&dt, "domain").unwrap();
    let pp = piano_task::pddl::parse_problem(&pt, "problem", &dd).unwrap();
    let steps = piano_task::pddl::parse_plan(&plan.join("\n"), "stdout").unwrap();
    assert_eq!(
        piano_task::validate_pddl(&dd, &pp, &steps).unwrap().length,
        plan.len()
    );
    for s in j["steps"].as_array().unwrap() {
        assert!(s["trajectory"].as_array().unwrap().len() >= 2, "{s}");
    }
    let failures = j["motion_failures"].as_u64().unwrap();
    assert!(failures >= 1);
    assert_eq!(j["constraints_added"].as_u64().unwrap(), failures);
    assert!(j["task_plans"].as_u64().unwrap() > failures);
    assert_times_add_up(&j);
    let story = String::from_utf8_lossy(&out.stderr);
    assert!(
        story.contains("Motion Planning Failed!") && story.contains("constraint added"),
        "{story}"
    );
    let picture = std::fs::read_to_string(&svg).unwrap();
    let _ = std::fs::remove_file(&svg);
    // a panel per scene state: the start and one after each action
    assert!(picture.matches("<text x").count() > plan.len());
    assert!(picture.starts_with("<svg") && picture.trim_end().ends_with("</svg>"));
}

#[test]
fn unsolvable_and_bad_input_exit_with_1_and_2() {
    let d = fixtures();
    let (dom, prob) = (d.join("domain.pddl"), d.join("blocked-2.pddl"));
    let lidded = d.join("lidded-2.tamp.json");
    let out = tamp(&dom, &prob, &lidded, &["--max-steps", "6"]);
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stdout).contains("no task plan of at most 6 steps"));
    let bad = std::env::temp_dir().join(format!("piano-tamp-bad-{}.json", std::process::id()));
    std::fs::write(
        &bad,
        "{\n  \"bounds\": {\"min\": [0, 0], \"max\": [1]}\n}\n",
    )
    .unwrap();
    let out = tamp(&dom, &prob, &bad, &[]);
    let _ = std::fs::remove_file(&bad);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("piano-tamp-bad-") && err.contains("line 2") && err.contains("bounds.max"),
        "{err}"
    );
    let out = tamp(
        &dom,
        &prob,
        &lidded,
        &["--planner", "search", "--constraint", "plan"],
    );
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("needs the SAT planner"));
}

#[test]
fn check_reads_tamp_scenes_and_names_the_file_and_field_of_a_bad_one() {
    let good = fixtures().join("blocked-4.tamp.json");
    let out = piano(&["check", good.to_str().unwrap()]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(String::from_utf8_lossy(&out.stdout).contains("4 blocks"));

    let (code, text, bad) = check_written("check.tamp.json", "{\n  \"bounds\": 1\n}\n");
    assert_eq!(code, Some(2));
    assert!(
        text.contains(bad.to_str().unwrap()) && text.contains("line 2") && text.contains("bounds"),
        "{text}"
    );
}

fn panda() -> PathBuf {
    fixtures().join("../panda")
}

/// Runs `piano tamp` on a Panda problem with `--json --verbose`; checks the report
/// against outside truths and returns it with the story: the plan replayed by piano's
/// PDDL validator, every trajectory (7-joint waypoints, each action starting where the
/// last ended, the first at the scene's home) re-checked at four times the planner's
/// resolution with the held block, each action ending with the hand on its block, and
/// the final stacks against the goal's `on` facts.
fn arm_report(problem: &str, scene: &str) -> (serde_json::Value, String) {
    use piano_tamp::arm::{ArmProblem, RESOLUTION};
    let d = panda();
    let (dom, prob, scene) = (d.join("domain.pddl"), d.join(problem), d.join(scene));
    let out = tamp(&dom, &prob, &scene, &["--json", "--verbose"]);
    let story = String::from_utf8_lossy(&out.stderr).to_string();
    assert_eq!(out.status.code(), Some(0), "{story}");
    let j: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(j["status"], "solved");
    let p = ArmProblem::load(&dom, &prob, &scene).unwrap();
    let plan = plan_of(&j);
    let steps = piano_task::pddl::parse_plan(&plan.join("\n"), "stdout").unwrap();
    piano_task::validate_pddl(&p.domain, &p.problem, &steps).unwrap();
    let mut state = p.task.initial_state();
    let mut last = p.home;
    for (k, step) in j["steps"].as_array().unwrap().iter().enumerate() {
        let action = step["action"].as_str().unwrap();
        assert_eq!(action, plan[k]);
        let op = p
            .task
            .operators
            .iter()
            .position(|o| o.name == action)
            .unwrap();
        let before = p.world(&state);
        let mut after = state.clone();
        p.task.apply(op, &mut after);
        let traj: Vec<[f64; 7]> = step["trajectory"]
            .as_array()
            .unwrap()
            .iter()
            .map(|w| {
                let v: Vec<f64> = w
                    .as_array()
                    .unwrap()
                    .iter()
                    .map(|x| x.as_f64().unwrap())
                    .collect();
                v.try_into().expect("7 joint values per waypoint")
            })
            .collect();
        assert!(traj.len() >= 2, "{action}: no trajectory");
        assert_eq!(
            traj[0], last,
            "{action}: starts where the last action ended"
        );
        let holding = before.held.map(|b| p.blocks[b].clone());
        assert_eq!(step["held"].as_str(), holding.as_deref(), "{action}");
        let checker = p.checker(&before);
        for w in traj.windows(2) {
            assert!(
                checker.check_motion_f64(&w[0], &w[1], 4.0 * RESOLUTION),
                "{action}: a segment collides at 4x resolution (held: {holding:?})"
            );
        }
        let end = *traj.last().unwrap();
        let block = action
            .trim_matches(['(', ')'])
            .split_whitespace()
            .nth(1)
            .unwrap();
        let b = p.blocks.iter().position(|n| n == block).unwrap();
        let centre = match before.held {
            Some(_) => p.world(&after).resting[b].unwrap(),
            None => before.resting[b].unwrap(),
        };
        let hand = p.ik.pose(&end).translation;
        assert!(
            (hand - centre).length() < 1e-3,
            "{action}: the hand ends at the block"
        );
        last = end;
        state = after;
    }
    let fin = p.world(&state);
    for &g in &p.task.goal {
        let (pred, args) = &p.task.fact_atoms[g as usize];
        if pred == "on" {
            let at =
                |n: &String| fin.resting[p.blocks.iter().position(|b| b == n).unwrap()].unwrap();
            let d = at(&args[0]) - at(&args[1]);
            assert!(
                d.x.abs() < 1e-9 && d.y.abs() < 1e-9 && (d.z - p.scene.block_size).abs() < 1e-9,
                "goal ({pred} {args:?}) does not hold in the final scene"
            );
        }
    }
    assert_times_add_up(&j);
    assert_eq!(
        j["constraints_added"].as_u64(),
        Some(j["constraints"].as_array().unwrap().len() as u64)
    );
    (j, story)
}

#[test]
fn arm_scene_json_report_is_validated_end_to_end() {
    let (j, story) = arm_report("sussman.pddl", "table.arm-tamp.json");
    // The Sussman anomaly takes six actions; nothing in the table's way.
    assert_eq!(j["plan"].as_array().unwrap().len(), 6);
    assert_eq!(j["motion_failures"], 0);
    assert!(story.contains("Task plan 1 (6 actions)"), "{story}");
    assert!(story.contains("Solved: 6 actions"), "{story}");
}

#[test]
fn check_reads_arm_scenes_and_names_the_file_and_field_of_a_bad_one() {
    let good = panda().join("table.arm-tamp.json");
    let out = piano(&["check", good.to_str().unwrap()]);
    let text = String::from_utf8_lossy(&out.stdout).to_string();
    assert!(out.status.success(), "{text}");
    assert!(
        text.contains("arm TAMP scene") && text.contains("4 cells") && text.contains("4 blocks"),
        "{text}"
    );
    // The robot's paths made absolute, so that the broken copies can live elsewhere.
    let arm = panda().join("../../arm/panda/");
    let original = std::fs::read_to_string(&good)
        .unwrap()
        .replace("../../arm/panda/", arm.to_str().unwrap());
    // Each edit breaks one field; the message must name the file, the line and the field.
    let cases = [
        ("\"c3\": [0.62, 0.0]", "\"c3\": [1.62, 0.0]", "cells.c3"),
        (
            "\"link\": \"panda_grasptarget\"",
            "\"link\": \"panda_grasptarget\", \"touch_links\": [\"panda_thumb\"]",
            "robot.touch_links",
        ),
        ("panda_spherized.urdf", "no_such_robot.urdf", "robot.urdf"),
        (
            "\"block_size\": 0.05",
            "\"block_size\": \"big\"",
            "block_size",
        ),
        (
            "\"link\": \"panda_grasptarget\"",
            "\"link\": \"panda_nose\"",
            "robot.link",
        ),
    ];
    for (k, (from, to, field)) in cases.iter().enumerate() {
        assert!(original.contains(from), "{from}");
        let (code, text, bad) =
            check_written(&format!("{k}.arm-tamp.json"), &original.replace(from, to));
        assert_eq!(code, Some(2), "{field}");
        assert!(
            text.contains(bad.to_str().unwrap()) && text.contains("line ") && text.contains(field),
            "{field}: {text}"
        );
    }
}
