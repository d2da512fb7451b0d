//! Shared helpers of the integration tests: load fixtures, check plans twice.

#![allow(dead_code)]

use piano_task::pddl::{self, Domain, Problem};
use piano_task::{Task, ground, plan_steps, validate, validate_pddl};
use std::path::{Path, PathBuf};

pub fn fixtures() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/pddl")
}

pub fn load_from(dir: &Path, problem: &str) -> (Domain, Problem, Task) {
    let dfile = dir.join("domain.pddl");
    let pfile = dir.join(problem);
    let dtext = std::fs::read_to_string(&dfile).unwrap();
    let ptext = std::fs::read_to_string(&pfile).unwrap();
    let d = pddl::parse_domain(&dtext, &dfile.display().to_string()).unwrap();
    let p = pddl::parse_problem(&ptext, &pfile.display().to_string(), &d).unwrap();
    let t = ground(&d, &p).unwrap();
    (d, p, t)
}

pub fn load(domain_dir: &str, problem: &str) -> (Domain, Problem, Task) {
    load_from(&fixtures().join(domain_dir), problem)
}

/// Validates `plan` on the ground task and, independently of grounding, on the PDDL;
/// returns its cost.
pub fn check_plan(d: &Domain, p: &Problem, t: &Task, plan: &[usize]) -> u64 {
    let r = validate(t, plan).unwrap_or_else(|e| panic!("{}: invalid plan: {e}", p.name));
    let steps = plan_steps(t, plan);
    let r2 = validate_pddl(d, p, &steps)
        .unwrap_or_else(|e| panic!("{}: PDDL validation failed: {e}", p.name));
    assert_eq!(r.cost, r2.cost, "{}: ground and PDDL costs differ", p.name);
    assert_eq!(r.length, plan.len());
    r.cost
}

/// Rows of an optimal-lengths.csv: (domain, problem, length).
pub fn optimal_rows(csv: &Path) -> Vec<(String, String, usize)> {
    std::fs::read_to_string(csv)
        .unwrap()
        .lines()
        .skip(1)
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            (
                f[0].to_string(),
                f[1].to_string(),
                f[2].trim().parse().unwrap(),
            )
        })
        .collect()
}
