//! Repository checks that run with `cargo test` (rust-analyzer's "tidy" tests): the
//! architecture document's crate layering against the `Cargo.toml`s, clocks read only by
//! the termination crate, no unseeded random generator, and a runnable example at the top
//! of every library crate.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .unwrap()
        .to_path_buf()
}

fn read(path: &Path) -> String {
    std::fs::read_to_string(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// Every workspace member's manifest: `crates/*`, `xtask`, `benches`.
fn manifests() -> Vec<PathBuf> {
    let mut out: Vec<PathBuf> = std::fs::read_dir(root().join("crates"))
        .unwrap()
        .map(|e| e.unwrap().path().join("Cargo.toml"))
        .filter(|p| p.exists())
        .collect();
    out.push(root().join("xtask/Cargo.toml"));
    out.push(root().join("benches/Cargo.toml"));
    out.sort();
    out
}

/// The package name and the piano crates of `[dependencies]` / `[build-dependencies]`
/// (dev-dependencies may reach any layer: tests use the higher crates as fixtures).
fn package(manifest: &Path) -> (String, Vec<String>) {
    let text = read(manifest);
    let mut name = None;
    let mut deps = Vec::new();
    let mut section = String::new();
    for line in text.lines() {
        let line = line.trim();
        if line.starts_with('[') {
            section = line.trim_matches(|c| c == '[' || c == ']').to_string();
            continue;
        }
        if section == "package"
            && let Some(v) = line.strip_prefix("name")
        {
            name = Some(
                v.trim_start_matches([' ', '='])
                    .trim_matches('"')
                    .to_string(),
            );
        }
        if (section == "dependencies" || section == "build-dependencies")
            && line.starts_with("piano-")
        {
            let dep: String = line
                .chars()
                .take_while(|c| c.is_ascii_alphanumeric() || *c == '-')
                .collect();
            deps.push(dep);
        }
    }
    (name.expect("a [package] name"), deps)
}

/// The layers of `docs/ARCHITECTURE.md`'s diagram: crate name → layer number.
fn layers() -> BTreeMap<String, u32> {
    let doc = read(&root().join("docs/ARCHITECTURE.md"));
    let mut out = BTreeMap::new();
    let mut current = None;
    for line in doc.lines() {
        let rest = if let Some(rest) = line.strip_prefix("layer ") {
            let (n, rest) = rest.split_once(' ').unwrap_or((rest, ""));
            current = Some(n.parse::<u32>().expect("a layer number"));
            rest
        } else if current.is_some() && line.starts_with("         ") {
            line
        } else {
            current = None;
            continue;
        };
        // Drop the parenthesised remarks ("(planned: …)", "(runner)").
        let mut plain = String::new();
        let mut depth = 0;
        for c in rest.chars() {
            match c {
                '(' => depth += 1,
                ')' => depth -= 1,
                _ if depth == 0 => plain.push(c),
                _ => {}
            }
        }
        for word in plain.split_whitespace() {
            if word.starts_with("piano-") || word == "xtask" {
                let previous = out.insert(word.to_string(), current.unwrap());
                assert!(previous.is_none(), "{word} is listed twice in the layers");
            }
        }
    }
    assert!(
        !out.is_empty(),
        "no layer diagram found in docs/ARCHITECTURE.md"
    );
    out
}

#[test]
fn crate_dependencies_follow_the_documented_layers() {
    let layers = layers();
    let mut problems = Vec::new();
    for manifest in manifests() {
        let (name, deps) = package(&manifest);
        let Some(&own) = layers.get(&name) else {
            problems.push(format!(
                "{name} is not in docs/ARCHITECTURE.md's layer diagram"
            ));
            continue;
        };
        for dep in deps {
            match layers.get(&dep) {
                Some(&layer) if layer < own => {}
                Some(&layer) => problems.push(format!(
                    "{name} (layer {own}) depends on {dep} (layer {layer}), not below it"
                )),
                None => problems.push(format!("{name} depends on {dep}, which has no layer")),
            }
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

/// Every `.rs` file under `dir`.
fn rust_files(dir: &Path) -> Vec<PathBuf> {
    let mut out = Vec::new();
    let mut stack = vec![dir.to_path_buf()];
    while let Some(d) = stack.pop() {
        let Ok(entries) = std::fs::read_dir(&d) else {
            continue;
        };
        for e in entries {
            let p = e.unwrap().path();
            if p.is_dir() {
                stack.push(p);
            } else if p.extension().is_some_and(|x| x == "rs") {
                out.push(p);
            }
        }
    }
    out.sort();
    out
}

/// The source files of the library crates (not the CLI, the exercises, tests or examples).
fn library_sources() -> Vec<PathBuf> {
    let mut out = Vec::new();
    for manifest in manifests() {
        let dir = manifest.parent().unwrap();
        let (name, _) = package(&manifest);
        if matches!(
            name.as_str(),
            "piano-cli" | "piano-benches" | "piano-exercises" | "xtask"
        ) {
            continue;
        }
        out.extend(rust_files(&dir.join("src")));
    }
    out
}

fn relative(path: &Path) -> String {
    path.strip_prefix(root())
        .unwrap_or(path)
        .display()
        .to_string()
}

/// Code lines of a file, without `//` comments (so documentation may name what it avoids).
fn code_lines(text: &str) -> impl Iterator<Item = (usize, &str)> {
    text.lines().enumerate().filter_map(|(i, line)| {
        let code = line.split("//").next().unwrap_or("");
        (!code.trim().is_empty()).then_some((i + 1, code))
    })
}

#[test]
fn only_the_termination_crate_reads_a_clock() {
    let allowed = "crates/termination/src/clock.rs";
    let needles = [
        "Instant::now",
        "SystemTime::now",
        "clock_gettime",
        ".elapsed()",
    ];
    let mut problems = Vec::new();
    for file in library_sources() {
        let name = relative(&file);
        if name == allowed {
            continue;
        }
        let text = read(&file);
        for (line, code) in code_lines(&text) {
            for needle in needles {
                // `.elapsed()` is a clock read only on std's Instant; the termination
                // types' own `elapsed()` go through the crate's clock.
                if needle == ".elapsed()" && !code.contains("Instant") {
                    continue;
                }
                if code.contains(needle) {
                    problems.push(format!("{name}:{line}: reads a clock ({needle})"));
                }
            }
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

#[test]
fn no_library_creates_an_unseeded_generator() {
    let needles = [
        "thread_rng",
        "rand::rng()",
        "from_entropy",
        "from_os_rng",
        "OsRng",
        "getrandom",
    ];
    let mut problems = Vec::new();
    for file in library_sources() {
        let text = read(&file);
        for (line, code) in code_lines(&text) {
            for needle in needles {
                if code.contains(needle) {
                    problems.push(format!(
                        "{}:{line}: unseeded randomness ({needle})",
                        relative(&file)
                    ));
                }
            }
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

#[test]
fn every_library_crate_opens_with_a_runnable_example() {
    let mut problems = Vec::new();
    for manifest in manifests() {
        let (name, _) = package(&manifest);
        // The binary's crate, the runner, the exercises and xtask are not libraries.
        if matches!(
            name.as_str(),
            "piano-cli" | "piano-benches" | "piano-exercises" | "xtask"
        ) {
            continue;
        }
        let lib = manifest.parent().unwrap().join("src/lib.rs");
        let text = read(&lib);
        let docs: Vec<&str> = text
            .lines()
            .take_while(|l| l.starts_with("//!") || l.trim().is_empty())
            .collect();
        let runnable = docs.iter().any(|l| {
            let fence = l.trim_start_matches("//!").trim();
            fence == "```" || fence == "```rust"
        });
        if docs.is_empty() {
            problems.push(format!("{name}: src/lib.rs has no crate documentation"));
        } else if !runnable {
            problems.push(format!(
                "{name}: the crate documentation has no runnable example (a ``` block that is not text, ignore or no_run)"
            ));
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

#[test]
fn the_test_kit_is_only_a_dev_dependency() {
    let mut problems = Vec::new();
    for manifest in manifests() {
        let mut section = String::new();
        for (i, line) in read(&manifest).lines().enumerate() {
            let line = line.trim();
            if line.starts_with('[') {
                section = line.trim_matches(|c| c == '[' || c == ']').to_string();
            } else if line.starts_with("piano-testkit") && section != "dev-dependencies" {
                problems.push(format!(
                    "{}:{}: piano-testkit in [{section}] (it is test support: dev-dependencies only)",
                    relative(&manifest),
                    i + 1
                ));
            }
        }
    }
    let (_, deps) = package(&root().join("crates/testkit/Cargo.toml"));
    if !deps.is_empty() {
        problems.push(format!(
            "piano-testkit depends on {deps:?}: it takes no piano crate"
        ));
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

#[test]
fn every_library_crate_has_the_metadata_crates_io_needs() {
    let mut problems = Vec::new();
    for manifest in manifests() {
        let (name, _) = package(&manifest);
        if matches!(name.as_str(), "piano-benches" | "piano-exercises" | "xtask") {
            continue;
        }
        let text = read(&manifest);
        for field in [
            "description",
            "readme",
            "documentation",
            "keywords",
            "categories",
        ] {
            if !text.lines().any(|l| l.starts_with(&format!("{field} ="))) {
                problems.push(format!("{name}: no `{field}` in its Cargo.toml"));
            }
        }
        if !manifest.parent().unwrap().join("README.md").exists() {
            problems.push(format!("{name}: no README.md beside its Cargo.toml"));
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}
