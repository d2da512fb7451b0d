//! `--suite scenes`: the project's own scene fixtures (`fixtures/scenes/`, or `--data`).

use super::geometric::{BenchProblem, run_suite};
use crate::BenchArgs;
use piano_collision::scene::{Scene, SpaceKind};
use std::path::PathBuf;

/// Loads every scene file of a folder as a benchmark problem.
pub fn load(dir: &std::path::Path, filter: &[String]) -> Result<Vec<BenchProblem>, String> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .map_err(|e| format!("{}: {e}", dir.display()))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.to_string_lossy().ends_with(".scene.json"))
        .collect();
    files.sort();
    let mut out = Vec::new();
    for f in files {
        if !filter.is_empty()
            && !filter
                .iter()
                .any(|x| f.to_string_lossy().contains(x.as_str()))
        {
            continue;
        }
        let s = Scene::load(&f).map_err(|e| e.to_string())?;
        let e = |e: piano_collision::scene::SceneError| e.to_string();
        macro_rules! joints {
            ($($n:literal),*) => {
                match (s.kind, s.joint_count().unwrap_or(0)) {
                    $(
                        (SpaceKind::Rn, $n) => BenchProblem::new(&s.name, s.rn_problem::<$n>().map_err(e)?),
                        (SpaceKind::Tn, $n) => BenchProblem::new(&s.name, s.tn_problem::<$n>().map_err(e)?),
                    )*
                    _ => return Err(format!("{}: unsupported joint count", s.source)),
                }
            };
        }
        let b = match s.kind {
            SpaceKind::R2 => BenchProblem::new(&s.name, s.r2_problem().map_err(e)?),
            SpaceKind::SE2 => BenchProblem::new(&s.name, s.se2_problem().map_err(e)?),
            SpaceKind::R3 => BenchProblem::new(&s.name, s.r3_problem().map_err(e)?),
            SpaceKind::SE3 => BenchProblem::new(&s.name, s.se3_problem().map_err(e)?),
            SpaceKind::Rn | SpaceKind::Tn => joints!(1, 2, 3, 4, 5, 6, 7, 8),
        };
        out.push(b);
    }
    Ok(out)
}

/// Runs the suite.
pub fn run(args: &BenchArgs) -> Result<(), String> {
    let dir = args
        .data
        .clone()
        .unwrap_or_else(|| PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../fixtures/scenes"));
    let problems = load(&dir, &args.problems)?;
    run_suite("scenes", &problems, args, &|_, _| None, &|_, _| None)
}
