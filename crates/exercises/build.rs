//! Finds every exercise under `docs/modules/*/exercises/` and includes either it or its
//! reference solution (`docs/modules/*/solutions/`, same file name) as a module named
//! `m<NN>_<file stem>`, so a new exercise needs no edit here.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

fn main() {
    let manifest = PathBuf::from(std::env::var("CARGO_MANIFEST_DIR").unwrap());
    let modules_dir = manifest.join("../../docs/modules");
    println!("cargo:rerun-if-changed={}", modules_dir.display());
    let unsolved = std::env::var_os("CARGO_FEATURE_UNSOLVED").is_some();
    let mut out = String::new();
    let mut entries: Vec<(String, PathBuf)> = Vec::new();
    let mut dirs: Vec<PathBuf> = std::fs::read_dir(&modules_dir)
        .map(|rd| {
            rd.filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| p.is_dir())
                .collect()
        })
        .unwrap_or_default();
    dirs.sort();
    for dir in dirs {
        let number: String = dir
            .file_name()
            .unwrap()
            .to_string_lossy()
            .chars()
            .take_while(|c| c.is_ascii_digit())
            .collect();
        let exercises = dir.join("exercises");
        println!("cargo:rerun-if-changed={}", exercises.display());
        println!("cargo:rerun-if-changed={}", dir.join("solutions").display());
        let mut files: Vec<PathBuf> = std::fs::read_dir(&exercises)
            .map(|rd| rd.filter_map(|e| e.ok().map(|e| e.path())).collect())
            .unwrap_or_default();
        files.retain(|p| p.extension().is_some_and(|e| e == "rs"));
        files.sort();
        for file in files {
            println!("cargo:rerun-if-changed={}", file.display());
            let stem = file.file_stem().unwrap().to_string_lossy().to_string();
            let chosen = if unsolved {
                file.clone()
            } else {
                let solution = dir.join("solutions").join(file.file_name().unwrap());
                println!("cargo:rerun-if-changed={}", solution.display());
                solution
            };
            entries.push((format!("m{number}_{stem}"), chosen));
        }
    }
    for (name, path) in &entries {
        let path = canonical(path);
        writeln!(
            out,
            "#[allow(unused, missing_docs, clippy::all)]\n#[path = {:?}]\npub mod {name};",
            path.display().to_string()
        )
        .unwrap();
    }
    let dest = PathBuf::from(std::env::var("OUT_DIR").unwrap()).join("exercises.rs");
    std::fs::write(dest, out).unwrap();
}

fn canonical(p: &Path) -> PathBuf {
    p.canonicalize().unwrap_or_else(|_| p.to_path_buf())
}
