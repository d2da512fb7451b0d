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
            piano_task::pddl::parse_domain(&std::fs::read_to_string(&d).unwrap(), &d).unwrap();
        let prob = piano_task::pddl::parse_problem(&std::fs::read_to_string(&p).unwrap(), &p, &dom)
            .unwrap();
        let steps = piano_task::pddl::parse_plan(&plan.join("\n"), "stdout").unwrap();
        let r = piano_task::validate_pddl(&dom, &prob, &steps).unwrap();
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

/// A scratch folder of this test process.
fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("piano-pddl-{name}-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

#[test]
fn bad_time_limits_are_flag_errors_naming_the_range() {
    let (d, p) = pair("blocksworld", "p00-sussman.pddl");
    for bad in ["-1", "nan", "inf", "1e30", "0", "abc"] {
        // `--time` and its alias `--time-limit`; the message names the flag's own name.
        let flag = format!("--time-limit={bad}");
        let (code, out, err) = piano(&["pddl", &d, &p, &flag]);
        assert_eq!(code, 2, "{bad}: {out}{err}");
        assert!(err.contains("--time <S>"), "{bad}: {err}");
        let (code, _, spaced) = piano(&["pddl", &d, &p, "--time", bad]);
        assert_eq!(code, 2, "{bad}: {spaced}");
        assert!(spaced.contains("greater than 0"), "{bad}: {spaced}");
        assert!(
            err.contains("greater than 0 and at most 1000000"),
            "{bad}: {err}"
        );
        assert!(!err.contains("panicked"), "{err}");
    }
    let (code, _, err) = piano(&["pddl", &d, &p, "--time-limit", "30"]);
    assert_eq!(code, 0, "{err}");
    for (flag, bad) in [
        ("--memory-limit", "0"),
        ("--horizon", "100001"),
        ("--max-steps", "1000000000"),
        ("--weight", "0"),
        ("--max-drawn", "18446744073709551615"),
    ] {
        let (code, _, err) = piano(&["pddl", &d, &p, flag, bad]);
        assert_eq!(code, 2, "{flag} {bad}: {err}");
        let range = err.contains("expected an integer from")
            || err.contains("is not in 1..=")
            || err.contains("expected a whole number from 1 to 1000000");
        assert!(err.contains(flag) && range, "{flag} {bad}: {err}");
    }
}

#[test]
fn grounding_3000_blocks_stops_at_the_time_and_memory_limits() {
    let dir = scratch("big");
    let names: Vec<String> = (0..3000).map(|i| format!("b{i}")).collect();
    let mut init = String::from("(handempty) (clear b0) (ontable b2999)");
    for i in 0..2999 {
        init.push_str(&format!(" (on b{i} b{})", i + 1));
    }
    let problem = dir.join("p3000.pddl");
    std::fs::write(
        &problem,
        format!(
            "(define (problem tower) (:domain blocks) (:objects {}) (:init {init}) (:goal (on b2999 b0)))",
            names.join(" ")
        ),
    )
    .unwrap();
    let (d, _) = pair("blocksworld", "p00-sussman.pddl");
    let p = problem.to_str().unwrap();
    // The case: 5 s, with the default memory limit of 4096 MB as a backstop.
    let (code, out, err) = piano(&["pddl", &d, p, "--time-limit", "0.5"]);
    assert_eq!(code, 1, "{out}{err}");
    assert!(
        out.starts_with("time limit of 0.5 s reached during grounding (")
            && out.contains(" operators so far)"),
        "{out}{err}"
    );
    let (code, out, err) = piano(&["pddl", &d, p, "--memory-limit", "64", "--json"]);
    assert_eq!(code, 1, "{out}{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["solved"], false);
    assert_eq!(v["phase"], "grounding");
    assert_eq!(v["status"], "memory_limit");
    let status = v["message"].as_str().unwrap();
    assert!(
        status.starts_with("memory limit of 64 MB exceeded during grounding ("),
        "{status}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn deep_nesting_is_an_error_for_pddl_and_check() {
    let dir = scratch("deep");
    let (d, _) = pair("blocksworld", "p00-sussman.pddl");
    let domain = dir.join("domain.pddl");
    std::fs::copy(&d, &domain).unwrap();
    let problem = dir.join("deep.pddl");
    std::fs::write(
        &problem,
        format!(
            "(define (problem deep) (:domain blocks) (:objects a) (:init (handempty))\n(:goal {}(handempty){}))",
            "(and ".repeat(20_000),
            ")".repeat(20_000)
        ),
    )
    .unwrap();
    let p = problem.to_str().unwrap();
    let (code, _, err) = piano(&["pddl", domain.to_str().unwrap(), p]);
    assert_eq!(code, 2, "{err}");
    assert!(err.contains("deep.pddl:2:"), "{err}");
    assert!(
        err.contains("lists nested more than 256 levels deep"),
        "{err}"
    );
    let (code, out, err) = piano(&["check", p]);
    assert_eq!(code, 2, "{out}{err}");
    assert!(
        out.contains("deep.pddl:2:") && out.contains("lists nested more than 256 levels deep"),
        "{out}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_fluents_requirement_is_refused_with_its_place() {
    let dir = scratch("fluents");
    let (d, p) = pair("blocksworld", "p00-sussman.pddl");
    let text = std::fs::read_to_string(&d).unwrap().replacen(
        "(:requirements :strips)",
        "(:requirements :strips :fluents)",
        1,
    );
    let domain = dir.join("domain.pddl");
    std::fs::write(&domain, &text).unwrap();
    let (code, _, err) = piano(&["pddl", domain.to_str().unwrap(), &p]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("domain.pddl:6:26: unsupported PDDL feature: the requirement `:fluents`"),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_huge_dimacs_horizon_is_refused_and_a_written_one_is_announced() {
    let dir = scratch("dimacs");
    let (d, p) = pair("blocksworld", "p00-sussman.pddl");
    let cnf = dir.join("f.cnf");
    let c = cnf.to_str().unwrap();
    let (code, _, err) = piano(&["pddl", &d, &p, "--dimacs", c, "--horizon", "100000"]);
    assert_eq!(code, 2, "{err}");
    assert!(
        err.contains("the DIMACS CNF for horizon 100000 would exceed 256 MB"),
        "{err}"
    );
    assert!(err.contains("--dimacs-max-mb"), "{err}");
    assert!(!cnf.exists(), "nothing is written");
    let (code, out, err) = piano(&["pddl", &d, &p, "--dimacs", c, "--horizon", "6", "--json"]);
    assert_eq!(code, 0, "{err}");
    serde_json::from_str::<serde_json::Value>(&out).expect("stdout stays one JSON object");
    let text = std::fs::read_to_string(&cnf).unwrap();
    let header = text.lines().find(|l| l.starts_with("p cnf ")).unwrap();
    let nums: Vec<&str> = header[6..].split(' ').collect();
    let want = format!(
        "DIMACS CNF of the Sequential SATPlan encoding at horizon 6 ({} variables, {} clauses)",
        nums[0], nums[1]
    );
    assert!(err.contains("wrote ") && err.contains(&want), "{err}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_search_out_of_memory_says_memory_not_time() {
    let (d, p) = pair("logistics", "probLOGISTICS-4-0.pddl");
    let (code, out, err) = piano(&[
        "pddl",
        &d,
        &p,
        "--search",
        "bfs",
        "--memory-limit",
        "1",
        "--json",
    ]);
    assert_eq!(code, 1, "{out}{err}");
    let v: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["status"], "memory_limit", "{out}");
    assert_eq!(v["message"], "memory limit of 1 MB reached", "{out}");
}
