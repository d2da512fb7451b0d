//! `piano plan --animate` for the roadmap planners (PRM, Lazy PRM): recording leaves the answer bit for bit as it is (on 1 and 2 threads), the file
//! is SVG whose `<set>` changes and frames are the ones the command reports, every
//! milestone and edge of the final graph is on screen at the end, and the best path ends
//! on the static picture's.

use serde_json::Value;
use std::collections::BTreeSet;
use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// Runs piano in the repository root: (exit code, stdout, stderr).
fn piano(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_piano"))
        .args(args)
        .current_dir(root())
        .output()
        .expect("run piano");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("piano-animate-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The JSON without its measured times (`time_s`, and the seconds of `cost_history`).
fn without_times(json: &str) -> Value {
    let mut v: Value = serde_json::from_str(json).expect("one JSON object");
    let map = v.as_object_mut().expect("an object");
    map.remove("time_s");
    if let Some(Value::Array(history)) = map.get_mut("cost_history") {
        for entry in history.iter_mut() {
            *entry = entry[1].clone();
        }
    }
    v
}

/// The numbers of "animation written to F (E events, C changes in N frames)".
fn reported(stdout: &str) -> (usize, usize, usize) {
    let line = stdout
        .lines()
        .find(|l| l.starts_with("animation written to"))
        .unwrap_or_else(|| panic!("no animation line in {stdout}"));
    let inner = &line[line.find('(').unwrap() + 1..];
    let words: Vec<&str> = inner.split_whitespace().collect();
    let n = |i: usize| words[i].trim_end_matches([',', ')', ';']).parse().unwrap();
    let frames = words[6].trim_end_matches([';', ')']);
    assert_eq!(
        (words[1], words[3], frames),
        ("events,", "changes", "frames")
    );
    (n(0), n(2), n(5))
}

/// The elements of the animation with `<set>` children: (tag, radius, the changes as
/// (attribute, value, begin)).
type Animated = Vec<(String, Option<String>, Vec<(String, String, String)>)>;

fn animated(svg: &str) -> Animated {
    let doc = roxmltree::Document::parse(svg).expect("the animation is XML");
    assert_eq!(doc.root_element().tag_name().name(), "svg");
    doc.descendants()
        .filter(|n| n.is_element() && n.tag_name().name() != "set")
        .filter_map(|n| {
            let sets: Vec<_> = n
                .children()
                .filter(|c| c.tag_name().name() == "set")
                .map(|c| {
                    (
                        c.attribute("attributeName").unwrap().to_string(),
                        c.attribute("to").unwrap().to_string(),
                        c.attribute("begin").unwrap().to_string(),
                    )
                })
                .collect();
            (!sets.is_empty()).then(|| {
                (
                    n.tag_name().name().to_string(),
                    n.attribute("r").map(str::to_string),
                    sets,
                )
            })
        })
        .collect()
}

/// Whether the element is visible after its last change.
fn ends_visible(sets: &[(String, String, String)]) -> bool {
    sets.iter()
        .rev()
        .find(|(a, _, _)| a == "visibility")
        .is_some_and(|(_, v, _)| v == "visible")
}

/// The points of the static picture's path: its only polyline in the path colour.
fn static_path(svg: &str) -> String {
    let doc = roxmltree::Document::parse(svg).expect("the picture is XML");
    let lines: Vec<_> = doc
        .descendants()
        .filter(|n| n.tag_name().name() == "polyline" && n.attribute("stroke") == Some("#2166ac"))
        .collect();
    assert_eq!(lines.len(), 1, "one path polyline");
    lines[0].attribute("points").unwrap().to_string()
}

#[test]
fn roadmap_and_batch_planners_animate_without_changing_their_answer() {
    let maze = "fixtures/scenes/point_maze.scene.json";
    for (planner, iterations, params) in [
        // PRM* (2.4 MB at 1500 iterations), FMT* and BIT* record too; their cases are
        // to be added with a budget that keeps the file small.
        ("prm", "20000", &[] as &[&str]),
        ("lazy-prm", "20000", &[]),
    ] {
        let dir = scratch(planner);
        let (anim, picture) = (dir.join("a.svg"), dir.join("s.svg"));
        let run = |threads: &str, extra: &[&str], json: bool| {
            let mut args = vec![
                "plan",
                maze,
                "--planner",
                planner,
                "--seed",
                "4",
                "--iterations",
                iterations,
                "--threads",
                threads,
            ];
            for p in params {
                args.extend(["--param", p]);
            }
            if json {
                args.push("--json");
            }
            args.extend(extra);
            let (code, out, err) = piano(&args);
            assert_eq!(code, 0, "{args:?}: {out}{err}");
            out
        };
        let plain = without_times(&run("1", &[], true));
        assert_eq!(plain["solved"], true, "{planner}: {plain}");
        let a = anim.to_str().unwrap();
        for threads in ["1", "2"] {
            let recorded = without_times(&run(threads, &["--animate", a], true));
            assert_eq!(
                plain, recorded,
                "{planner} on {threads} threads: --animate changed the answer"
            );
        }
        let out = run(
            "1",
            &["--animate", a, "--svg", picture.to_str().unwrap()],
            false,
        );
        let (events, changes, frames) = reported(&out);
        let svg = std::fs::read_to_string(&anim).unwrap();
        assert!(svg.len() < 1 << 20, "{planner}: {} bytes", svg.len());
        let elements = animated(&svg);
        let sets: usize = elements.iter().map(|(_, _, s)| s.len()).sum();
        assert_eq!(sets, changes, "{planner}: one <set> per reported change");
        let begins: BTreeSet<&str> = elements
            .iter()
            .flat_map(|(_, _, s)| s.iter().map(|(_, _, b)| b.as_str()))
            .collect();
        assert!(
            begins.len() <= frames && frames <= events.min(400) + 1,
            "{planner}: {} begin times, {frames} frames, {events} events",
            begins.len()
        );
        if events <= 6000 {
            // Uncapped: every event is one change (the final path may add one).
            assert!(changes == events || changes == events + 1, "{planner}");
            // Every milestone or sample still in the graph is a dot on screen at the end.
            let dots = elements
                .iter()
                .filter(|(t, _, s)| t == "circle" && ends_visible(s))
                .count();
            assert_eq!(
                dots as u64,
                plain["graph_states"].as_u64().unwrap(),
                "{planner}: dots at the end"
            );
            assert!(
                elements
                    .iter()
                    .any(|(t, _, s)| t == "path" && ends_visible(s)),
                "{planner}: edges on screen"
            );
        }
        let best: Vec<_> = elements
            .iter()
            .filter(|(t, _, _)| t == "polyline")
            .collect();
        assert_eq!(best.len(), 1, "{planner}: one best path");
        let path_changes: Vec<_> = best[0].2.iter().filter(|(a, _, _)| a == "points").collect();
        let history = plain["cost_history"].as_array().map_or(0, Vec::len);
        // The anytime planners: one path per improvement; PRM and Lazy PRM: the answer.
        assert_eq!(path_changes.len(), history.max(1), "{planner}");
        assert_eq!(
            path_changes.last().unwrap().1,
            static_path(&std::fs::read_to_string(&picture).unwrap()),
            "{planner}: the last frame's path is the picture's"
        );
    }
}
