//! `piano check`: parse input files and check their start and goal.

use crate::{CliError, Outcome};
use piano_cspace::text::cap_tokens;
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
        let before = files.len();
        collect(dir, &mut files)?;
        if files.len() == before {
            return Err(CliError::Input(format!(
                "{}: no input files of a kind piano check knows ({KNOWN}) under this folder",
                dir.display()
            )));
        }
    }
    files.sort();
    files.dedup();
    if files.is_empty() {
        return Err(CliError::Input(
            "check: no files given (piano check FILE... or piano check --all DIR)".into(),
        ));
    }
    let mut failed = 0usize;
    for file in &files {
        match check_file(file) {
            Ok(summary) => println!("ok    {}: {summary}", file.display()),
            Err(e) => {
                failed += 1;
                // Most messages start with the file already.
                let message = cap_tokens(&e.to_string());
                let shown = file.display().to_string();
                if message.starts_with(&shown) {
                    println!("FAIL  {message}");
                } else {
                    println!("FAIL  {shown}: {message}");
                }
            }
        }
    }
    // One count for both lines: every file named or found is checked, ok or failed.
    println!("{} files checked, {failed} failed", files.len());
    if failed == 0 {
        Ok(Outcome::Success)
    } else {
        Err(CliError::Input(format!(
            "{failed} of {} files failed the check",
            files.len()
        )))
    }
}

/// The file names `piano check` knows, for messages.
const KNOWN: &str = "*.scene.json, *.tamp.json, *.arm-tamp.json, *.cfg, *.pddl, *.map, *.map.scen, *.pomdp, *.pomdp.gz, *.mdp.json, *.policy, *.policy.gz, *.urdf, *.srdf; named: MBM problem sets (*.json)";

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
    } else if name.ends_with(".tamp.json") {
        Some("tamp-scene")
    } else if name.ends_with(".arm-tamp.json") {
        Some("arm-tamp-scene")
    } else if name.ends_with(".cfg") {
        Some("cfg")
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
    } else if name.ends_with(".policy") || name.ends_with(".policy.gz") {
        Some("policy")
    } else if name.ends_with(".urdf") {
        Some("urdf")
    } else if name.ends_with(".srdf") {
        Some("srdf")
    } else {
        None
    }
}

/// Checks one file; a file of no known kind is a failure (it was named, so it was meant
/// to be checked).
fn check_file(path: &std::path::Path) -> Result<String, CliError> {
    match kind_of(path) {
        Some("scene") => crate::cmd::plan::check_scene_file(path),
        Some("tamp-scene") => crate::cmd::tamp::check_scene_file(path),
        Some("arm-tamp-scene") => crate::cmd::tamp::check_arm_scene_file(path),
        Some("cfg") => crate::cmd::plan::check_cfg_file(path),
        Some("pddl") => crate::cmd::pddl::check_pddl_file(path),
        Some("movingai-map") => crate::cmd::grid::check_map_file(path),
        Some("movingai-scen") => crate::cmd::grid::check_scen_file(path),
        Some("pomdp") => crate::cmd::pomdp::check_pomdp_file(path),
        Some("mdp") => crate::cmd::mdp::check_mdp_file(path),
        Some("policy") => crate::cmd::pomdp::check_policy_file(path),
        Some("urdf") => crate::cmd::arm::check_urdf_file(path),
        Some("srdf") => crate::cmd::arm::check_srdf_file(path),
        // A named JSON file of no other kind may be an MBM problem set (not collected by
        // --all: any JSON file would be).
        _ if path.extension().is_some_and(|e| e == "json")
            && let Some(summary) = crate::cmd::arm::check_problem_set_file(path)? =>
        {
            Ok(summary)
        }
        _ => Err(CliError::Input(format!(
            "{}: not a kind of file piano check knows ({KNOWN})",
            path.display()
        ))),
    }
}
