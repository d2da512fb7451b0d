//! `piano check`: parse input files and check their start and goal.

use crate::{CliError, Outcome};
use std::path::PathBuf;

/// Arguments of `piano check`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Files to check.
    pub files: Vec<PathBuf>,
    /// Check every known input file under this folder, recursively.
    #[arg(long)]
    pub all: Option<PathBuf>,
}

/// Runs `piano check`.
pub fn run(args: Args) -> Result<Outcome, CliError> {
    let mut files = args.files.clone();
    if let Some(dir) = &args.all {
        collect(dir, &mut files)?;
    }
    files.sort();
    if files.is_empty() {
        return Err(CliError::Input("piano check: no files given".into()));
    }
    let mut failures = Vec::new();
    let mut checked = 0usize;
    for file in &files {
        match check_file(file) {
            Ok(Some(summary)) => {
                checked += 1;
                println!("ok    {}: {summary}", file.display());
            }
            Ok(None) => {}
            Err(e) => {
                println!("FAIL  {}: {e}", file.display());
                failures.push(file.clone());
            }
        }
    }
    println!("{checked} files checked, {} failed", failures.len());
    if failures.is_empty() {
        Ok(Outcome::Success)
    } else {
        Err(CliError::Input(format!(
            "{} of {} files failed the check",
            failures.len(),
            checked + failures.len()
        )))
    }
}

fn collect(dir: &std::path::Path, out: &mut Vec<PathBuf>) -> Result<(), CliError> {
    let rd = std::fs::read_dir(dir).map_err(|e| CliError::io(dir, e))?;
    for entry in rd {
        let path = entry.map_err(|e| CliError::io(dir, e))?.path();
        if path.is_dir() {
            collect(&path, out)?;
        } else if kind_of(&path).is_some() {
            out.push(path);
        }
    }
    Ok(())
}

/// The kinds of input file `piano check` knows, by file name.
fn kind_of(path: &std::path::Path) -> Option<&'static str> {
    let name = path.file_name()?.to_string_lossy().to_lowercase();
    if name.ends_with(".scene.json") {
        Some("scene")
    } else if name.ends_with(".pddl") {
        Some("pddl")
    } else if name.ends_with(".map.scen") {
        Some("movingai-scen")
    } else if name.ends_with(".map") {
        Some("movingai-map")
    } else if name.ends_with(".pomdp") || name.ends_with(".pomdp.gz") {
        Some("pomdp")
    } else if name.ends_with(".mdp.json") {
        Some("mdp")
    } else if name.ends_with(".policy") {
        Some("policy")
    } else {
        None
    }
}

/// Checks one file; `Ok(None)` for files of no known kind.
fn check_file(path: &std::path::Path) -> Result<Option<String>, CliError> {
    match kind_of(path) {
        Some("scene") => crate::cmd::plan::check_scene_file(path).map(Some),
        Some("pddl") => crate::cmd::pddl::check_pddl_file(path).map(Some),
        Some("movingai-map") => crate::cmd::grid::check_map_file(path).map(Some),
        Some("movingai-scen") => crate::cmd::grid::check_scen_file(path).map(Some),
        Some("pomdp") => crate::cmd::pomdp::check_pomdp_file(path).map(Some),
        Some("mdp") => crate::cmd::mdp::check_mdp_file(path).map(Some),
        Some("policy") => crate::cmd::pomdp::check_policy_file(path).map(Some),
        _ => Ok(None),
    }
}
