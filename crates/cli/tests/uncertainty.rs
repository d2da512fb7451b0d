//! `piano pomdp` and `piano mdp` end to end: the JSON keys, reference values, policy
//! files that round-trip, and bad input that exits with status 2 and names the place.

use std::path::{Path, PathBuf};
use std::process::Command;

fn fixture(dir: &str, name: &str) -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../fixtures")
        .join(dir)
        .join(name)
        .display()
        .to_string()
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

fn json(args: &[&str]) -> serde_json::Value {
    let (code, out, err) = piano(args);
    assert_eq!(code, 0, "{args:?}: {err}");
    assert_eq!(out.lines().count(), 1, "exactly one JSON object: {out}");
    serde_json::from_str(&out).unwrap()
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("piano-uncertainty-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

#[test]
fn pomdp_json_has_the_documented_keys_for_every_solver() {
    let tiger = fixture("pomdp", "tiger.95.POMDP");
    for solver in ["qmdp", "fib", "blind", "pbvi", "perseus", "sarsop"] {
        let v = json(&[
            "pomdp",
            &tiger,
            "--solver",
            solver,
            "--time",
            "1",
            "--iterations",
            "40",
            "--simulate",
            "20",
            "--json",
        ]);
        for key in [
            "solver",
            "lower_bound",
            "upper_bound",
            "time_s",
            "simulated",
        ] {
            assert!(v.get(key).is_some(), "{solver}: no key {key} in {v}");
        }
        for key in ["mean", "ci95", "runs", "steps"] {
            assert!(
                v["simulated"].get(key).is_some(),
                "{solver}: simulated has no {key}"
            );
        }
        assert_eq!(v["solver"], solver);
        assert_eq!(v["simulated"]["runs"], 20);
        assert_eq!(v["simulated"]["steps"], 100);
        let has_lower = !v["lower_bound"].is_null();
        let has_upper = !v["upper_bound"].is_null();
        assert_eq!(
            (has_lower, has_upper),
            match solver {
                "qmdp" | "fib" => (false, true),
                "sarsop" => (true, true),
                _ => (true, false),
            },
            "{solver}: {v}"
        );
    }
    let v = json(&["pomdp", &tiger, "--solver", "sarsop", "--json"]);
    let (lb, ub) = (
        v["lower_bound"].as_f64().unwrap(),
        v["upper_bound"].as_f64().unwrap(),
    );
    assert!(
        lb <= 19.3721 && ub >= 19.3711 && ub - lb <= 1e-3,
        "[{lb}, {ub}]"
    );
    assert!(v["simulated"].is_null());
    let v = json(&[
        "pomdp",
        &tiger,
        "--solver",
        "pomcp",
        "--simulations",
        "200",
        "--simulate",
        "3",
        "--steps",
        "10",
        "--json",
    ]);
    assert!(v["lower_bound"].is_null() && v["upper_bound"].is_null());
    assert_eq!(v["simulated"]["runs"], 3);
}

#[test]
fn saved_policies_load_and_simulate_the_same() {
    let model = fixture("pomdp", "cheese.95.POMDP");
    let file = scratch("cheese.policy");
    let f = file.display().to_string();
    let a = json(&[
        "pomdp",
        &model,
        "--solver",
        "sarsop",
        "--simulate",
        "50",
        "--save-policy",
        &f,
        "--json",
    ]);
    let b = json(&[
        "pomdp",
        &model,
        "--policy",
        &f,
        "--simulate",
        "50",
        "--json",
    ]);
    assert_eq!(a["simulated"], b["simulated"]);
    assert_eq!(a["lower_bound"], b["lower_bound"]);
    let (code, out, _) = piano(&["check", &f]);
    assert_eq!(code, 0);
    assert!(out.contains("α-vector policy"), "{out}");
    // A policy for another model is refused.
    let (code, _, err) = piano(&["pomdp", &fixture("pomdp", "tiger.95.POMDP"), "--policy", &f]);
    assert_eq!(code, 2);
    assert!(
        err.contains("11 entries but the model has 2 states"),
        "{err}"
    );
    // A `.gz` name writes gzip; the policy read back from it acts the same and claims
    // the same bound, and `check` reads it too.
    let gz = scratch("cheese.policy.gz");
    let g = gz.display().to_string();
    let c = json(&[
        "pomdp",
        &model,
        "--policy",
        &f,
        "--save-policy",
        &g,
        "--json",
    ]);
    let bytes = std::fs::read(&gz).unwrap();
    assert!(bytes.starts_with(&[0x1f, 0x8b]));
    assert_eq!(c["policy_bytes"].as_u64().unwrap(), bytes.len() as u64);
    assert!(bytes.len() < std::fs::metadata(&file).unwrap().len() as usize);
    let d = json(&[
        "pomdp",
        &model,
        "--policy",
        &g,
        "--simulate",
        "50",
        "--json",
    ]);
    assert_eq!(a["simulated"], d["simulated"]);
    assert_eq!(a["lower_bound"], d["lower_bound"]);
    assert_eq!(a["vectors"], d["vectors"]);
    let (code, out, _) = piano(&["check", &g]);
    assert_eq!(code, 0, "{out}");
    // A truncated gzip file is exit 2 naming the file.
    let cut = scratch("cheese-cut.policy.gz");
    std::fs::write(&cut, &bytes[..bytes.len() / 2]).unwrap();
    let (code, _, err) = piano(&["pomdp", &model, "--policy", &cut.display().to_string()]);
    assert_eq!(code, 2);
    assert!(err.contains("cheese-cut.policy.gz"), "{err}");
}

#[test]
fn bad_models_exit_2_with_file_line_and_column() {
    let bad = scratch("bad.pomdp");
    std::fs::write(
        &bad,
        "discount: 0.95\nstates: 2\nactions: 1\nobservations: 1\nT: 0 : 0 : 5 1.0\n",
    )
    .unwrap();
    let (code, out, err) = piano(&["pomdp", &bad.display().to_string(), "--json"]);
    assert_eq!(code, 2);
    assert!(out.is_empty());
    assert!(
        err.contains("bad.pomdp:5:12: state 5 is out of range"),
        "{err}"
    );
    let (code, _, err) = piano(&["pomdp", &fixture("pomdp", "mini-hall2.pomdp")]);
    assert_eq!(code, 2);
    assert!(err.contains("T: 0 : 12 sums to 0"), "{err}");
    let v = json(&[
        "pomdp",
        &fixture("pomdp", "mini-hall2.pomdp"),
        "--repair-rows",
        "--json",
    ]);
    assert!(v["upper_bound"].as_f64().unwrap() < 1.0);
    let (code, _, err) = piano(&[
        "pomdp",
        &fixture("pomdp", "tiger.95.POMDP"),
        "--solver",
        "nope",
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("unknown POMDP solver `nope`"), "{err}");
}

#[test]
fn mdp_json_reproduces_the_textbook_utilities_and_draws_the_policy() {
    let model = fixture("mdp", "russell_norvig_4x3.mdp.json");
    let svg = scratch("4x3.svg");
    for solver in ["vi", "pi", "mpi"] {
        let v = json(&[
            "mdp",
            &model,
            "--solver",
            solver,
            "--json",
            "--svg",
            &svg.display().to_string(),
        ]);
        for key in [
            "solver",
            "states",
            "values",
            "policy",
            "iterations",
            "converged",
            "time_s",
        ] {
            assert!(v.get(key).is_some(), "{solver}: no key {key}");
        }
        let states: Vec<&str> = v["states"]
            .as_array()
            .unwrap()
            .iter()
            .map(|s| s.as_str().unwrap())
            .collect();
        let value = |name: &str| {
            v["values"][states.iter().position(|s| *s == name).unwrap()]
                .as_f64()
                .unwrap()
        };
        assert!((value("(1,1)") - 0.705).abs() < 5e-4, "{solver}");
        assert!((value("(3,2)") - 0.660).abs() < 5e-4, "{solver}");
        assert_eq!(
            v["policy"][states.iter().position(|s| *s == "(1,1)").unwrap()],
            "north"
        );
    }
    let picture = std::fs::read_to_string(&svg).unwrap();
    assert_eq!(picture.matches("<polygon").count(), 9);
    // LRTDP agrees with value iteration on the slippery maze.
    let maze = fixture("mdp", "maze_slip.mdp.json");
    let a = json(&[
        "mdp",
        &maze,
        "--solver",
        "lrtdp",
        "--epsilon",
        "1e-9",
        "--json",
    ]);
    let b = json(&[
        "mdp",
        &maze,
        "--solver",
        "vi",
        "--epsilon",
        "1e-9",
        "--json",
    ]);
    let start = a["states"]
        .as_array()
        .unwrap()
        .iter()
        .position(|s| s == "(1,1)")
        .unwrap();
    let (x, y) = (
        a["values"][start].as_f64().unwrap(),
        b["values"][start].as_f64().unwrap(),
    );
    assert!((x - y).abs() < 1e-5, "lrtdp {x} vs vi {y}");
    let (code, _, err) = piano(&[
        "mdp",
        &fixture("mdp", "two_states.mdp.json"),
        "--svg",
        "/dev/null",
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("only grid worlds"), "{err}");
}

#[test]
fn check_reads_pomdp_and_mdp_files() {
    let (code, out, err) = piano(&[
        "check",
        &fixture("pomdp", "RockSample_4_4.pomdp"),
        &fixture("pomdp", "tiger.95.POMDP.gz"),
        &fixture("pomdp", "mini-hall2.pomdp"),
        &fixture("mdp", "two_states.mdp.json"),
    ]);
    assert_eq!(code, 0, "{out}{err}");
    assert!(
        out.contains("257 states, 9 actions, 2 observations"),
        "{out}"
    );
    assert!(out.contains("valid with --repair-rows"), "{out}");
    assert!(out.contains("4 files checked, 0 failed"), "{out}");
}

#[test]
fn out_of_range_flags_exit_2_naming_the_flag_and_range() {
    let tiger = fixture("pomdp", "tiger.95.POMDP");
    let mdp = fixture("mdp", "two_states.mdp.json");
    let cases: &[(&[&str], &str, &str)] = &[
        (&["pomdp", &tiger, "--time=-1"], "--time", "above 0"),
        (&["pomdp", &tiger, "--time", "0"], "--time", "above 0"),
        (&["pomdp", &tiger, "--time", "nan"], "--time", "above 0"),
        (
            &["pomdp", &tiger, "--iterations", "0"],
            "--iterations",
            "at least 1",
        ),
        (
            &["pomdp", &tiger, "--target-gap=-1"],
            "--target-gap",
            "at least 0",
        ),
        (
            &["pomdp", &tiger, "--solver", "pomcp", "--exploration", "nan"],
            "--exploration",
            "at least 0",
        ),
        (
            &["pomdp", &tiger, "--solver", "pomcp", "--simulations", "0"],
            "--simulations",
            "at least 1",
        ),
        (&["pomdp", &tiger, "--steps", "0"], "--steps", "at least 1"),
        (&["mdp", &mdp, "--epsilon", "0"], "--epsilon", "above 0"),
        (&["mdp", &mdp, "--epsilon=-1"], "--epsilon", "above 0"),
        (&["mdp", &mdp, "--epsilon", "nan"], "--epsilon", "above 0"),
    ];
    for &(args, flag, range) in cases {
        let (code, out, err) = piano(args);
        assert_eq!(code, 2, "{args:?}: {out}{err}");
        assert!(err.contains(flag) && err.contains(range), "{args:?}: {err}");
    }
}

#[test]
fn rewards_whose_bounds_overflow_are_refused_not_reported_as_inf() {
    let bad = scratch("huge.pomdp");
    std::fs::write(
        &bad,
        "discount: 0.95\nvalues: reward\nstates: 2\nactions: 1\nobservations: 1\nT: 0 identity\nO: 0 : * : 0 1.0\nR: 0 : * : * : * 1e308\n",
    )
    .unwrap();
    let (code, out, err) = piano(&["pomdp", &bad.display().to_string(), "--json"]);
    assert_eq!(code, 2, "{out}{err}");
    assert!(
        out.is_empty() && err.contains("too large to bound"),
        "{err}"
    );
}

#[test]
fn sarsop_json_has_a_bound_history_and_the_policy_size() {
    let file = scratch("tiger-history.policy");
    let f = file.display().to_string();
    let v = json(&[
        "pomdp",
        &fixture("pomdp", "tiger.95.POMDP"),
        "--iterations",
        "50",
        "--save-policy",
        &f,
        "--json",
    ]);
    let history = v["bound_history"].as_array().unwrap();
    assert!(history.len() >= 2);
    let (mut t, mut lo, mut hi) = (0.0, f64::NEG_INFINITY, f64::INFINITY);
    for h in history {
        let (ht, hl, hu) = (
            h[0].as_f64().unwrap(),
            h[1].as_f64().unwrap(),
            h[2].as_f64().unwrap(),
        );
        // Time runs forward, the bounds only tighten and never cross.
        assert!(
            ht >= t && hl >= lo - 1e-12 && hu <= hi + 1e-12 && hl <= hu + 1e-9,
            "{h}"
        );
        (t, lo, hi) = (ht, hl, hu);
    }
    assert_eq!(history.last().unwrap()[1], v["lower_bound"]);
    assert_eq!(
        v["policy_bytes"].as_u64().unwrap(),
        std::fs::metadata(&file).unwrap().len()
    );
}

#[test]
fn mdp_rewards_that_overflow_the_values_exit_2() {
    let bad = scratch("huge.mdp.json");
    std::fs::write(
        &bad,
        r#"{"discount": 0.99, "states": ["a"], "actions": ["x"], "transitions": [{"from": "a", "action": "x", "to": "a", "probability": 1.0, "reward": 1e308}]}"#,
    )
    .unwrap();
    let (code, out, err) = piano(&["mdp", &bad.display().to_string(), "--json"]);
    assert_eq!(code, 2, "{out}{err}");
    assert!(err.contains("overflow"), "{err}");
}
