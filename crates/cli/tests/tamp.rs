//! `piano tamp` end to end: the JSON report of the blocked problem (plan re-validated on
//! the PDDL, every action with a trajectory, failures and constraints counted, TMKit's
//! times), the story of --verbose, the storyboard, the exit statuses.

use std::path::PathBuf;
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

#[test]
fn blocked_json_report_has_the_plan_trajectories_failures_and_times() {
    let d = fixtures();
    let (dom, prob, scene) = (
        d.join("domain.pddl"),
        d.join("blocked-2.pddl"),
        d.join("blocked-2.tamp.json"),
    );
    let svg = std::env::temp_dir().join(format!("piano-tamp-test-{}.svg", std::process::id()));
    let out = piano(&[
        "tamp",
        dom.to_str().unwrap(),
        prob.to_str().unwrap(),
        scene.to_str().unwrap(),
        "--json",
        "--verbose",
        "--svg",
        svg.to_str().unwrap(),
    ]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let j: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(j["status"], "solved");
    let plan: Vec<String> = j["plan"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_str().unwrap().to_string())
        .collect();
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
    let t = &j["times"];
    let sum = t["task_s"].as_f64().unwrap()
        + t["motion_s"].as_f64().unwrap()
        + t["integration_s"].as_f64().unwrap();
    assert!((sum - t["total_s"].as_f64().unwrap()).abs() < 1e-6);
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
    let out = piano(&[
        "tamp",
        dom.to_str().unwrap(),
        prob.to_str().unwrap(),
        lidded.to_str().unwrap(),
        "--max-steps",
        "6",
    ]);
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stdout).contains("no task plan of at most 6 steps"));
    let bad = std::env::temp_dir().join(format!("piano-tamp-bad-{}.json", std::process::id()));
    std::fs::write(
        &bad,
        "{\n  \"bounds\": {\"min\": [0, 0], \"max\": [1]}\n}\n",
    )
    .unwrap();
    let out = piano(&[
        "tamp",
        dom.to_str().unwrap(),
        prob.to_str().unwrap(),
        bad.to_str().unwrap(),
    ]);
    let _ = std::fs::remove_file(&bad);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("piano-tamp-bad-") && err.contains("line 2") && err.contains("bounds.max"),
        "{err}"
    );
    let out = piano(&[
        "tamp",
        dom.to_str().unwrap(),
        prob.to_str().unwrap(),
        lidded.to_str().unwrap(),
        "--planner",
        "search",
        "--constraint",
        "plan",
    ]);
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

    let bad = std::env::temp_dir().join(format!("piano-check-{}.tamp.json", std::process::id()));
    std::fs::write(&bad, "{\n  \"bounds\": 1\n}\n").unwrap();
    let out = piano(&["check", bad.to_str().unwrap()]);
    std::fs::remove_file(&bad).ok();
    assert_eq!(out.status.code(), Some(2));
    let text =
        String::from_utf8_lossy(&out.stdout).to_string() + &String::from_utf8_lossy(&out.stderr);
    assert!(
        text.contains(bad.to_str().unwrap()) && text.contains("line 2") && text.contains("bounds"),
        "{text}"
    );
}
