//! `--suite scenes`: the project's own scene fixtures (`fixtures/scenes/`, or `--data`).

use super::geometric::{BenchProblem, run_suite};
use crate::BenchArgs;
use piano_collision::scene::Scene;
use piano_cspace::StateSpace;
use piano_cspace::problem::{PlanningProblem, ProblemVisitor};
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
        let b = s
            .problem()
            .map_err(|e| e.to_string())?
            .visit(ToBench(s.name()));
        out.push(b);
    }
    Ok(out)
}

/// Wraps a scene's problem, whatever its space, as a named benchmark problem.
struct ToBench<'a>(&'a str);

impl ProblemVisitor for ToBench<'_> {
    type Output = BenchProblem;
    fn visit<S: StateSpace + Clone + 'static>(self, problem: PlanningProblem<S>) -> BenchProblem {
        BenchProblem::new(self.0, problem)
    }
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
