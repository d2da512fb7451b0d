//! `piano pddl` end to end: the JSON keys, exit statuses, and plans that validate.

use std::path::{Path, PathBuf};
use std::process::Command;

fn fixtures() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/pddl")
}

fn piano(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_piano"))
        .args(args)
        .output()
        .unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn pair(dir: &str, problem: &str) -> (String, String) {
    let d = fixtures().join(dir);
    (
        d.join("domain.pddl").display().to_string(),
        d.join(problem).display().to_string(),
    )
}

#[test]
fn json_output_has_the_documented_keys_and_a_valid_optimal_plan() {
    let (d, p) = pair("blocksworld", "p00-sussman.pddl");
    for search in ["astar", "sat", "bfs", "gbfs", "wastar"] {
        let (code, out, err) = piano(&["pddl", &d, &p, "--search", search, "--json"]);
        assert_eq!(code, 0, "{search}: {err}");
        assert_eq!(out.lines().count(), 1, "exactly one JSON object");
        let v: serde_json::Value = serde_json::from_str(&out).unwrap();
        for key in ["solved", "plan", "length", "cost", "expansions", "time_s"] {
            assert!(v.get(key).is_some(), "{search}: no key {key} in {out}");
        }
        assert_eq!(v["solved"], true);
        let plan: Vec<String> = v["plan"]
            .as_array()
            .unwrap()
            .iter()
            .map(|s| s.as_str().unwrap().to_string())
            .collect();
        assert!(
            plan[0].starts_with('(') && plan[0].ends_with(')'),
            "{plan:?}"
        );
        if search != "gbfs" && search != "wastar" {
            assert_eq!(v["length"], 6, "{search} is optimal here");
        }
        // Independent check of the printed plan against the PDDL.
        let dom =
            piano_tamp::pddl::parse_domain(&std::fs::read_to_string(&d).unwrap(), &d).unwrap();
        let prob = piano_tamp::pddl::parse_problem(&std::fs::read_to_string(&p).unwrap(), &p, &dom)
            .unwrap();
        let steps = piano_tamp::pddl::parse_plan(&plan.join("\n"), "stdout").unwrap();
        let r = piano_tamp::validate_pddl(&dom, &prob, &steps).unwrap();
        assert_eq!(serde_json::json!(r.length), v["length"]);
    }
}

#[test]
fn exit_statuses_tell_solved_not_found_and_bad_input_apart() {
    let (d, p) = pair("gripper", "prob01.pddl");
    let (code, out, _) = piano(&["pddl", &d, &p, "--search", "sat", "--max-steps", "5"]);
    assert_eq!(code, 1, "{out}");
    assert!(out.contains("no plan within 5 steps"), "{out}");
    let bad = std::env::temp_dir().join(format!("piano-bad-{}.pddl", std::process::id()));
    std::fs::write(&bad, "(define (domain gripper-strips)\n (:predicates (p))\n (:action a :parameters () :effect (when (p) (p))))").unwrap();
    let (code, _, err) = piano(&["pddl", bad.to_str().unwrap(), &p]);
    std::fs::remove_file(&bad).ok();
    assert_eq!(code, 2);
    assert!(
        err.contains(":3:36: unsupported PDDL feature: conditional effects"),
        "{err}"
    );
}

#[test]
fn plan_files_round_trip_through_validate_and_dimacs_is_written() {
    let (d, p) = pair("logistics", "probLOGISTICS-4-0.pddl");
    let dir = std::env::temp_dir().join(format!("piano-pddl-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let plan = dir.join("plan.txt");
    let cnf = dir.join("f.cnf");
    let svg = dir.join("space.svg");
    let (code, _, err) = piano(&[
        "pddl",
        &d,
        &p,
        "--plan-out",
        plan.to_str().unwrap(),
        "--dimacs",
        cnf.to_str().unwrap(),
        "--svg",
        svg.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{err}");
    let (code, out, _) = piano(&["pddl", &d, &p, "--validate", plan.to_str().unwrap()]);
    assert_eq!(code, 0, "{out}");
    assert!(out.starts_with("valid plan"), "{out}");
    assert!(
        std::fs::read_to_string(&cnf)
            .unwrap()
            .lines()
            .any(|l| l.starts_with("p cnf "))
    );
    assert!(std::fs::read_to_string(&svg).unwrap().starts_with("<svg"));
    std::fs::write(&plan, "(drive-truck tru1 pos1 apt1 cit1)\n").unwrap();
    let (code, out, _) = piano(&["pddl", &d, &p, "--validate", plan.to_str().unwrap()]);
    assert_eq!(code, 1, "{out}");
    assert!(out.contains("INVALID"), "{out}");
    std::fs::remove_dir_all(&dir).ok();
}
