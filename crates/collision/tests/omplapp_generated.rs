//! piano on its own generated OMPL.app-style problems (`piano_collision::omplapp_gen`),
//! against OMPL's verdicts on the same files.
//!
//! The default test checks piano against verdicts recorded from the OMPL harness
//! (`../shared/tools/ompl-bench`: OMPL 1.5.2, FCL 0.7, assimp 5.2.5, OMPL.app's import
//! flags) and stored in `fixtures/omplapp/generated/` (see its README): the start and
//! goal validity of every problem and of four variants with the start moved into and
//! next to an obstacle, and the validity of 200 states per problem from the harness's
//! `samples`. The files are regenerated from their seeds and must be the bytes the
//! verdicts were recorded on (a checksum in the fixture says so).
//!
//! The ignored test runs the harness itself (`PIANO_OMPL_BENCH=/path/to/ompl_bench`):
//! the same start/goal verdicts, and every path piano's RRT-Connect finds (seeds 1–3)
//! valid for the harness's `validate` (FCL, 1 % resolution); it writes the verdicts it
//! saw to `target/tmp/omplapp-generated/verdicts.json`, the fixture's source.

use piano_collision::omplapp::{OmplAppProblem, OmplSpace};
use piano_collision::omplapp_gen::{GeneratedProblem, standard_set};
use piano_optimal::solve::Solve;
use piano_sampling::Termination;
use std::path::{Path, PathBuf};

fn fixture_dir() -> PathBuf {
    PathBuf::from(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../fixtures/omplapp/generated"
    ))
}

fn work_dir(sub: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join("omplapp-generated")
        .join(sub)
}

/// FNV-1a over the cfg and both meshes: which bytes the verdicts belong to.
fn checksum(p: &GeneratedProblem) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in [p.cfg.as_bytes(), &p.robot_bytes, &p.world_bytes]
        .into_iter()
        .flatten()
    {
        h = (h ^ u64::from(*b)).wrapping_mul(0x0100_0000_01b3);
    }
    format!("{h:016x}")
}

/// The problem and four variants whose start sits at the centre of an obstacle box
/// (index 0, 1, …), moved back along −x by 0, 1.5, 2.5 and 3.5, in the start's rotation.
fn cases(p: &GeneratedProblem, space: OmplSpace) -> Vec<GeneratedProblem> {
    let key = |k: &str| -> f64 {
        p.cfg
            .lines()
            .find_map(|l| {
                let (a, b) = l.split_once('=')?;
                (a.trim() == k).then(|| b.trim().parse().unwrap())
            })
            .unwrap_or_else(|| panic!("{}: no {k}", p.name))
    };
    let keys: &[&str] = match space {
        OmplSpace::SE2 => &["x", "y", "theta"],
        OmplSpace::SE3 => &["x", "y", "z", "axis.x", "axis.y", "axis.z", "theta"],
    };
    let state =
        |prefix: &str| -> Vec<f64> { keys.iter().map(|k| key(&format!("{prefix}.{k}"))).collect() };
    let (start, goal) = (state("start"), state("goal"));
    let mut out = vec![p.clone()];
    for (i, back) in [0.0, 1.5, 2.5, 3.5].into_iter().enumerate() {
        let (lo, hi) = p.boxes[i % p.boxes.len()];
        let c = (lo + hi) * 0.5;
        let mut s = start.clone();
        s[0] = c.x - back;
        s[1] = c.y;
        if space == OmplSpace::SE3 {
            s[2] = c.z;
        }
        out.push(p.with_start_goal(&format!("{}_v{i}", p.name), &s, &goal));
    }
    out
}

/// piano's start and goal verdicts on a written cfg, read as a user's file.
fn piano_verdicts(cfg: &Path) -> (bool, bool) {
    let problem = OmplAppProblem::load(cfg).unwrap_or_else(|e| panic!("{e}"));
    (
        problem.is_valid_state(&problem.start).unwrap(),
        problem.is_valid_state(&problem.goal).unwrap(),
    )
}

#[test]
fn start_goal_and_sample_verdicts_equal_the_recorded_ompl_ones() {
    let recorded: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(fixture_dir().join("verdicts.json")).unwrap(),
    )
    .unwrap();
    let dir = work_dir("default");
    let mut checked = (0, 0);
    for spec in standard_set() {
        let p = spec.generate();
        let entry = &recorded["problems"][&p.name];
        assert_eq!(
            entry["checksum"].as_str(),
            Some(checksum(&p).as_str()),
            "{}: the generator's output changed since the verdicts were recorded; \
             re-record them (fixtures/omplapp/generated/README.md)",
            p.name
        );
        for case in cases(&p, spec.space) {
            let cfg = case.write(&dir).unwrap();
            let want = &entry["cases"][&case.name];
            let got = piano_verdicts(&cfg);
            assert_eq!(
                (got.0, got.1),
                (
                    want["start_valid"].as_bool().unwrap(),
                    want["goal_valid"].as_bool().unwrap()
                ),
                "{}: (start, goal) validity, piano vs OMPL",
                case.name
            );
            checked.0 += 1;
        }
        let problem = OmplAppProblem::load(&p.write(&dir).unwrap()).unwrap();
        let samples =
            std::fs::read_to_string(fixture_dir().join(format!("{}.samples.txt", p.name))).unwrap();
        for line in samples.lines().filter(|l| !l.trim().is_empty()) {
            let v: Vec<f64> = line
                .split_whitespace()
                .map(|x| x.parse().unwrap())
                .collect();
            let (coords, verdict) = v.split_at(v.len() - 1);
            let ours = problem.is_valid_state(coords).unwrap();
            // The states are printed with 10 significant digits: a state within 1e-6 of
            // contact may change sides; none of the recorded ones does.
            assert_eq!(ours, verdict[0] == 1.0, "{}: {line}", p.name);
            checked.1 += 1;
        }
    }
    assert_eq!(checked, (40, 1600));
}

/// The harness binary: `PIANO_OMPL_BENCH`, failing with a clear message when unset or
/// missing.
fn harness() -> PathBuf {
    let bin = std::env::var_os("PIANO_OMPL_BENCH").map(PathBuf::from).expect(
        "set PIANO_OMPL_BENCH to the OMPL harness (../shared/tools/ompl-bench, build.sh builds /tmp/ompl-bench/ompl_bench)",
    );
    assert!(
        bin.is_file(),
        "PIANO_OMPL_BENCH={}: no such file",
        bin.display()
    );
    bin
}

/// Runs `ompl_bench validate CFG PATH` on states given as coordinate lists.
fn validate(bin: &Path, cfg: &Path, states: &[Vec<f64>], file: &Path) -> serde_json::Value {
    let text: String = states
        .iter()
        .map(|s| {
            let v: Vec<String> = s.iter().map(|x| format!("{x:.17}")).collect();
            v.join(" ") + "\n"
        })
        .collect();
    std::fs::write(file, text).unwrap();
    let out = std::process::Command::new(bin)
        .arg("validate")
        .arg(cfg)
        .arg(file)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}: {}",
        cfg.display(),
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

#[test]
#[ignore = "needs the OMPL harness (PIANO_OMPL_BENCH=/path/to/ompl_bench)"]
fn verdicts_and_paths_agree_with_the_ompl_harness() {
    let bin = harness();
    let dir = work_dir("harness");
    let mut problems = serde_json::Map::new();
    let mut failures = Vec::new();
    for spec in standard_set() {
        let p = spec.generate();
        let mut cases_json = serde_json::Map::new();
        for case in cases(&p, spec.space) {
            let cfg = case.write(&dir).unwrap();
            let problem = OmplAppProblem::load(&cfg).unwrap();
            let j = validate(
                &bin,
                &cfg,
                std::slice::from_ref(&problem.start),
                &dir.join("start.path"),
            );
            let ompl = (j["start_valid"] == true, j["goal_valid"] == true);
            let ours = piano_verdicts(&cfg);
            if ours != ompl {
                failures.push(format!("{}: piano {ours:?}, OMPL {ompl:?}", case.name));
            }
            cases_json.insert(
                case.name.clone(),
                serde_json::json!({"start_valid": ompl.0, "goal_valid": ompl.1}),
            );
        }
        let cfg = p.write(&dir).unwrap();
        let problem = OmplAppProblem::load(&cfg).unwrap();
        for seed in 1..=3 {
            let solve = Solve::new("rrt-connect", Termination::iterations(200_000)).seed(seed);
            let solved = match problem.space {
                OmplSpace::SE2 => solve
                    .plan(&problem.se2_problem().unwrap())
                    .map(|r| r.solved(&problem.se2_problem().unwrap())),
                OmplSpace::SE3 => solve
                    .plan(&problem.se3_problem().unwrap())
                    .map(|r| r.solved(&problem.se3_problem().unwrap())),
            }
            .unwrap();
            let Some(path) = solved.path else {
                failures.push(format!("{}: seed {seed}: piano found no path", p.name));
                continue;
            };
            let j = validate(
                &bin,
                &cfg,
                &path,
                &dir.join(format!("{}_{seed}.path", p.name)),
            );
            if j["invalid_states"] != 0 || j["invalid_motions"] != 0 {
                failures.push(format!(
                    "{}: seed {seed}: OMPL rejects piano's path: {j}",
                    p.name
                ));
            }
        }
        problems.insert(
            p.name.clone(),
            serde_json::json!({"checksum": checksum(&p), "cases": cases_json}),
        );
    }
    let out = serde_json::json!({
        "source": "ompl_bench validate (OMPL 1.5.2, FCL 0.7, assimp 5.2.5), written by crates/collision/tests/omplapp_generated.rs",
        "problems": problems,
    });
    std::fs::write(
        work_dir("").join("verdicts.json"),
        serde_json::to_string_pretty(&out).unwrap(),
    )
    .unwrap();
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
