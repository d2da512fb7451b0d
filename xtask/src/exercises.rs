//! `cargo xtask exercises`: the rustlings check.
//!
//! For every `docs/modules/NN_topic/exercises/NAME.rs`:
//! * a reference solution `docs/modules/NN_topic/solutions/NAME.rs` exists;
//! * the `#[cfg(test)]` part of both files is identical (the tests cannot drift);
//! * with the solutions compiled in (the default), module `mNN_NAME`'s tests pass;
//! * with `--features unsolved`, module `mNN_NAME`'s tests fail.

use std::path::{Path, PathBuf};

/// How an exercise marks the gap a student fills in: a `todo` macro call. Spelled in two
/// pieces so that this checker is not itself mistaken for code with an unfilled gap.
const GAP_MARKER: &str = concat!("todo", "!(");

struct Exercise {
    module: String,
    exercise: PathBuf,
    solution: PathBuf,
}

fn find(root: &Path) -> Result<Vec<Exercise>, String> {
    let modules = root.join("docs/modules");
    let mut out = Vec::new();
    let mut dirs: Vec<PathBuf> = std::fs::read_dir(&modules)
        .map_err(|e| format!("{}: {e}", modules.display()))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.is_dir())
        .collect();
    dirs.sort();
    for dir in dirs {
        let number: String = dir
            .file_name()
            .unwrap()
            .to_string_lossy()
            .chars()
            .take_while(|c| c.is_ascii_digit())
            .collect();
        let Ok(rd) = std::fs::read_dir(dir.join("exercises")) else {
            continue;
        };
        let mut files: Vec<PathBuf> = rd.filter_map(|e| e.ok().map(|e| e.path())).collect();
        files.retain(|p| p.extension().is_some_and(|e| e == "rs"));
        files.sort();
        for file in files {
            let stem = file.file_stem().unwrap().to_string_lossy().to_string();
            out.push(Exercise {
                module: format!("m{number}_{stem}"),
                solution: dir.join("solutions").join(file.file_name().unwrap()),
                exercise: file,
            });
        }
    }
    Ok(out)
}

fn tests_part(text: &str) -> Option<&str> {
    text.find("#[cfg(test)]").map(|i| &text[i..])
}

pub fn check(root: &Path) -> Result<(), String> {
    let exercises = find(root)?;
    if exercises.is_empty() {
        return Err("no exercises found under docs/modules/*/exercises".into());
    }
    let mut problems = Vec::new();
    for ex in &exercises {
        let e = std::fs::read_to_string(&ex.exercise)
            .map_err(|e| format!("{}: {e}", ex.exercise.display()))?;
        let Ok(s) = std::fs::read_to_string(&ex.solution) else {
            problems.push(format!(
                "{}: no reference solution at {}",
                ex.module,
                ex.solution.display()
            ));
            continue;
        };
        if !e.contains(GAP_MARKER) {
            problems.push(format!(
                "{}: the exercise has no marked gap ({GAP_MARKER}))",
                ex.module
            ));
        }
        if s.contains(GAP_MARKER) {
            problems.push(format!(
                "{}: the reference solution still has a gap ({GAP_MARKER}))",
                ex.module
            ));
        }
        match (tests_part(&e), tests_part(&s)) {
            (Some(a), Some(b)) if a == b => {}
            (Some(_), Some(_)) => problems.push(format!(
                "{}: the tests in {} and {} differ",
                ex.module,
                ex.exercise.display(),
                ex.solution.display()
            )),
            _ => problems.push(format!("{}: no #[cfg(test)] module", ex.module)),
        }
    }
    if !problems.is_empty() {
        return Err(problems.join("\n"));
    }
    // Solutions pass (one run for all).
    let mut c = crate::cargo();
    c.args(["test", "--quiet", "-p", "piano-exercises", "--lib"]);
    crate::run(c, "exercise solutions pass their tests")?;
    // Each unsolved exercise fails.
    let mut build = crate::cargo();
    build.args([
        "test",
        "--quiet",
        "-p",
        "piano-exercises",
        "--lib",
        "--features",
        "unsolved",
        "--no-run",
    ]);
    crate::run(build, "build the unsolved exercises")?;
    for ex in &exercises {
        let output = crate::cargo()
            .args([
                "test",
                "--quiet",
                "-p",
                "piano-exercises",
                "--lib",
                "--features",
                "unsolved",
                "--",
            ])
            .arg(format!("{}::", ex.module))
            .output()
            .map_err(|e| format!("could not run cargo: {e}"))?;
        let stdout = String::from_utf8_lossy(&output.stdout);
        let ran_tests = stdout.contains("test result:") && !stdout.contains(" 0 passed; 0 failed");
        if output.status.success() || !ran_tests {
            problems.push(format!(
                "{}: the unsolved exercise does not fail its tests{}",
                ex.module,
                if ran_tests { "" } else { " (no tests ran)" }
            ));
        } else {
            eprintln!(
                "xtask: {} unsolved fails its tests, as it should",
                ex.module
            );
        }
    }
    if problems.is_empty() {
        eprintln!("xtask: {} exercises checked", exercises.len());
        Ok(())
    } else {
        Err(problems.join("\n"))
    }
}
