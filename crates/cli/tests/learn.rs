//! `piano learn collect|eval` and `piano plan … --sampler local:DB|experience:DB`: exit
//! statuses, the database written, learned sampling's advantage on the planar family as
//! the CLI reports it, reproducibility, and errors that name the file and the field.

use serde_json::Value;
use std::path::PathBuf;
use std::process::Command;

fn fixture(rel: &str) -> String {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures"))
        .join(rel)
        .display()
        .to_string()
}

fn piano(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_piano"))
        .args(args)
        .output()
        .expect("the piano binary runs");
    (
        out.status.code().expect("piano exits with a status"),
        String::from_utf8(out.stdout).unwrap(),
        String::from_utf8(out.stderr).unwrap(),
    )
}

fn temp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("piano-learn-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

fn collect_plane(name: &str) -> PathBuf {
    let db = temp(name);
    let (code, out, err) = piano(&[
        "learn",
        "collect",
        &fixture("learn/passages_train.json"),
        "--out",
        db.to_str().unwrap(),
        "--iterations",
        "50000",
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(out.contains("30 experiences"), "{out}");
    db
}

#[test]
fn collect_then_eval_on_the_planar_family() {
    let db = collect_plane("plane.json");
    let text = std::fs::read_to_string(&db).unwrap();
    let v: Value = serde_json::from_str(&text).unwrap();
    assert_eq!(v["format"], "piano-experience");
    assert_eq!(v["version"], 1);
    assert_eq!(v["entries"].as_array().unwrap().len(), 30);
    // Collecting again gives the same file.
    let again = collect_plane("plane2.json");
    assert_eq!(text, std::fs::read_to_string(&again).unwrap());

    let (code, out, err) = piano(&[
        "learn",
        "eval",
        &fixture("learn/passages_test.json"),
        "--db",
        db.to_str().unwrap(),
        "--seeds",
        "5",
        "--json",
    ]);
    assert_eq!(code, 0, "{err}");
    let report: Value = serde_json::from_str(&out).unwrap();
    let summary = |name: &str| {
        report["summaries"]
            .as_array()
            .unwrap()
            .iter()
            .find(|s| s["sampler"] == name)
            .unwrap()
            .clone()
    };
    let (u, l) = (summary("uniform"), summary("local"));
    assert_eq!(u["solved"], 50);
    assert_eq!(l["solved"], 50);
    let (um, lm) = (
        u["median_checks"].as_u64().unwrap(),
        l["median_checks"].as_u64().unwrap(),
    );
    assert!(2 * lm < um, "local {lm} vs uniform {um}");
    assert_eq!(report["runs"].as_array().unwrap().len(), 10 * 5 * 3);
}

#[test]
fn learned_sampler_plans_an_arm_problem() {
    // A database from the bundled bookshelf problem, used on the same problem: RRT-Connect
    // with the learned sampler solves it, reproducibly, and the path passes the f64 re-check.
    let set = fixture("arm/panda/bookshelf_small.json");
    let db = temp("arm.json");
    let (code, _, err) = piano(&["learn", "collect", &set, "--out", db.to_str().unwrap()]);
    assert_eq!(code, 0, "{err}");
    for kind in ["local", "experience"] {
        let sampler = format!("{kind}:{}", db.display());
        let args = [
            "plan",
            &set,
            "--problem",
            "1",
            "--sampler",
            &sampler,
            "--bias",
            "0.5",
            "--seed",
            "4",
            "--iterations",
            "100000",
            "--json",
        ];
        let (code, out, err) = piano(&args);
        assert_eq!(code, 0, "{kind}: {err}");
        let r: Value = serde_json::from_str(&out).unwrap();
        assert_eq!(r["solved"], true);
        assert_eq!(r["invalid_motions"], 0);
        let (_, out2, _) = piano(&args);
        let r2: Value = serde_json::from_str(&out2).unwrap();
        assert_eq!(r["path"], r2["path"], "{kind}: same seed, same path");
    }
}

#[test]
fn bad_databases_and_flags_are_named() {
    let set = fixture("arm/panda/bookshelf_small.json");
    // A planar database on a 7-joint problem.
    let db = collect_plane("plane3.json");
    let sampler = format!("local:{}", db.display());
    let (code, _, err) = piano(&["plan", &set, "--problem", "1", "--sampler", &sampler]);
    assert_eq!(code, 2);
    assert!(err.contains(&format!("{}: dof:", db.display())), "{err}");
    // A field of the wrong type.
    let text = std::fs::read_to_string(&db).unwrap();
    let bad = temp("bad.json");
    std::fs::write(
        &bad,
        text.replacen("\"sigma\": 0.02", "\"sigma\": \"wide\"", 1),
    )
    .unwrap();
    let (code, _, err) = piano(&[
        "learn",
        "eval",
        &fixture("learn/passages_test.json"),
        "--db",
        bad.to_str().unwrap(),
    ]);
    assert_eq!(code, 2);
    assert!(
        err.contains(&format!("{}: params.sigma:", bad.display())),
        "{err}"
    );
    // --bias out of range, --bias without a learned sampler, a learned sampler with the
    // specialised planner, and on a scene file.
    let arm_db = format!("local:{}", db.display());
    for (args, needle) in [
        (
            vec![
                "plan",
                &set,
                "--problem",
                "1",
                "--sampler",
                &arm_db,
                "--bias",
                "1.5",
            ],
            "--bias must be in [0, 1]",
        ),
        (
            vec!["plan", &set, "--problem", "1", "--bias", "0.5"],
            "--bias: applies only with --sampler",
        ),
        (
            vec![
                "plan",
                &set,
                "--problem",
                "1",
                "--planner",
                "arm-rrt-connect",
                "--sampler",
                &arm_db,
            ],
            "arm-rrt-connect draws its own samples",
        ),
        (
            vec![
                "learn",
                "eval",
                &set,
                "--db",
                db.to_str().unwrap(),
                "--problems",
                "1-x",
            ],
            "--problems",
        ),
    ] {
        let (code, _, err) = piano(&args);
        assert_eq!(code, 2, "{args:?}");
        assert!(err.contains(needle), "{args:?}: {err}");
    }
    let scene = fixture("scenes/narrow_passage.scene.json");
    let (code, _, err) = piano(&["plan", &scene, "--sampler", &arm_db]);
    assert_eq!(code, 2);
    assert!(err.contains("applies only to MBM problem files"), "{err}");
}
