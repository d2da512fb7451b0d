//! One vocabulary across the subcommands (issue 18): the same flag names and aliases, the
//! same number types, negative values refused with the flag's range, JSON `status`
//! naming the limit that stopped a run, every picture's path said, the choices listed
//! in `--help` from the registries, completions and man pages, and no progress output
//! when stderr is not a terminal.

use serde_json::Value;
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
    let d = std::env::temp_dir().join(format!("piano-vocab-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

const SCENE: &str = "fixtures/scenes/narrow_passage.scene.json";
const DOMAIN: &str = "fixtures/pddl/blocksworld/domain.pddl";
const PROBLEM: &str = "fixtures/pddl/blocksworld/p00-sussman.pddl";
const TIGER: &str = "fixtures/pomdp/tiger.95.POMDP";

#[test]
fn a_negative_time_is_refused_by_its_range_in_every_subcommand() {
    for args in [
        vec!["plan", SCENE, "--time", "-1"],
        vec!["pddl", DOMAIN, PROBLEM, "--time", "-1"],
        vec!["pomdp", TIGER, "--time", "-1"],
    ] {
        let (code, out, err) = piano(&args);
        assert_eq!(code, 2, "{args:?}: {out}{err}");
        // The value reached the flag's own check: not clap's "unexpected argument".
        assert!(!err.contains("unexpected argument"), "{args:?}: {err}");
        assert!(err.contains("--time"), "{args:?}: {err}");
        assert!(err.contains("-1"), "{args:?}: {err}");
    }
}

#[test]
fn time_limit_is_an_alias_of_time_everywhere() {
    let (code, out, err) = piano(&[
        "plan",
        SCENE,
        "--time-limit",
        "5",
        "--iterations",
        "20000",
        "--json",
    ]);
    assert_eq!(code, 0, "{out}{err}");
    let (code, out, err) = piano(&["pddl", DOMAIN, PROBLEM, "--time-limit", "30", "--json"]);
    assert_eq!(code, 0, "{out}{err}");
    let (code, out, err) = piano(&["pddl", DOMAIN, PROBLEM, "--time", "30", "--json"]);
    assert_eq!(code, 0, "{out}{err}");
    let (code, out, err) = piano(&["pomdp", TIGER, "--solver", "qmdp", "--time-limit", "2"]);
    assert_eq!(code, 0, "{out}{err}");
    for sub in ["plan", "pddl", "pomdp"] {
        let (_, help, _) = piano(&[sub, "--help"]);
        assert!(
            help.contains("--time <S>") && help.contains("time-limit"),
            "{sub}: {help}"
        );
    }
}

#[test]
fn status_names_the_limit_that_stopped_the_run() {
    // The iteration budget runs out long before RRT-Connect crosses the passage.
    let (code, out, err) = piano(&["plan", SCENE, "--iterations", "5", "--json"]);
    assert_eq!(code, 1, "{out}{err}");
    let v: Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["status"], "iteration_limit", "{out}");
    assert_eq!(v["stopped_by"], "iteration_limit", "{out}");
    assert_eq!(v["seed"], 1);
    assert!(v["time_s"].as_f64().is_some());
    // A time limit far below one iteration's cost stops it by time instead.
    let (code, out, err) = piano(&["plan", SCENE, "--time", "1e-9", "--json"]);
    assert_eq!(code, 1, "{out}{err}");
    let v: Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["status"], "time_limit", "{out}");
    // The text says which limit, too.
    let (_, out, _) = piano(&["plan", SCENE, "--iterations", "5"]);
    assert!(out.contains("the iteration limit was reached"), "{out}");
    // Solved: the planner finished on its own.
    let (code, out, _) = piano(&["plan", SCENE, "--iterations", "50000", "--json"]);
    assert_eq!(code, 0);
    let v: Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["status"], "exact_solution", "{out}");
    assert_eq!(v["stopped_by"], Value::Null, "{out}");
}

#[test]
fn weights_are_decimals_in_grid_and_pddl() {
    let (code, out, err) = piano(&[
        "pddl", DOMAIN, PROBLEM, "--search", "wastar", "--weight", "2.0", "--json",
    ]);
    assert_eq!(code, 0, "{out}{err}");
    let (code, _, err) = piano(&[
        "pddl", DOMAIN, PROBLEM, "--search", "wastar", "--weight", "2.5",
    ]);
    assert_eq!(code, 2);
    assert!(
        err.contains("--weight") && err.contains("not whole"),
        "{err}"
    );
    let (code, _, err) = piano(&["pddl", DOMAIN, PROBLEM, "--weight", "-3"]);
    assert_eq!(code, 2);
    assert!(err.contains("out of range"), "{err}");
    let (code, out, err) = piano(&[
        "grid",
        "fixtures/movingai/arena.map",
        "--start",
        "2,2",
        "--goal",
        "40,40",
        "--algo",
        "wastar",
        "--weight",
        "1.5",
    ]);
    assert_eq!(code, 0, "{out}{err}");
}

#[test]
fn a_single_grid_query_reports_its_path_not_a_scenario_summary() {
    let (code, out, err) = piano(&[
        "grid",
        "fixtures/movingai/arena.map",
        "--start",
        "2,2",
        "--goal",
        "40,40",
    ]);
    assert_eq!(code, 0, "{out}{err}");
    assert!(!out.contains("scenarios"), "{out}");
    let path = out
        .lines()
        .find_map(|l| l.strip_prefix("path: "))
        .expect("a path line");
    let cells: Vec<&str> = path.split(' ').collect();
    assert_eq!(cells.first(), Some(&"2,2"), "{out}");
    assert_eq!(cells.last(), Some(&"40,40"), "{out}");
    assert!(out.contains(&format!("{} cells", cells.len())), "{out}");
    let (_, out, _) = piano(&[
        "grid",
        "fixtures/movingai/arena.map",
        "--start",
        "2,2",
        "--goal",
        "40,40",
        "--json",
    ]);
    let v: Value = serde_json::from_str(&out).unwrap();
    assert_eq!(v["status"], "solved");
    assert_eq!(
        v["results"][0]["path"].as_array().unwrap().len(),
        cells.len()
    );
    assert!(v["time_s"].as_f64().is_some());
}

#[test]
fn every_picture_writer_says_where() {
    let dir = scratch("pictures");
    let svg = |name: &str| dir.join(name).to_str().unwrap().to_string();
    let runs: Vec<Vec<String>> = vec![
        vec![
            "grid",
            "fixtures/movingai/arena.map",
            "--start",
            "2,2",
            "--goal",
            "40,40",
        ],
        vec!["bug", "fixtures/bug/bug_field.scene.json"],
        vec!["pddl", DOMAIN, PROBLEM],
        vec!["mdp", "fixtures/mdp/russell_norvig_4x3.mdp.json"],
        vec!["pomdp", TIGER, "--solver", "qmdp"],
        vec!["visgraph", "fixtures/visgraph/u_trap.json"],
    ]
    .into_iter()
    .map(|v| v.into_iter().map(String::from).collect())
    .collect();
    for (k, mut args) in runs.into_iter().enumerate() {
        let file = svg(&format!("p{k}.svg"));
        args.extend(["--svg".to_string(), file.clone()]);
        let a: Vec<&str> = args.iter().map(String::as_str).collect();
        if a[0] == "visgraph" && !root().join(a[1]).exists() {
            continue;
        }
        let (code, out, err) = piano(&a);
        assert!(code == 0 || code == 1, "{a:?}: {out}{err}");
        assert!(
            out.contains(&format!("written to {file}")),
            "{a:?} does not say where: {out}"
        );
        assert!(std::fs::read_to_string(&file).unwrap().contains("<svg"));
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn help_lists_the_choices_from_the_registries() {
    let (_, help, _) = piano(&["plan", "--help"]);
    for p in [
        "rrt-connect",
        "rrt-star",
        "bit-star",
        "fmt-star",
        "kpiece",
        "sst",
        "arm-rrt-connect",
    ] {
        assert!(help.contains(&format!("  {p} ")), "{p}: {help}");
    }
    for s in [
        "gaussian",
        "bridge_test",
        "max_clearance",
        "max_min_clearance",
    ] {
        assert!(help.contains(s), "{s}");
    }
    let (_, help, _) = piano(&["pomdp", "--help"]);
    for s in ["qmdp", "fib", "blind", "pbvi", "perseus", "sarsop", "pomcp"] {
        assert!(help.contains(&format!("  {s} ")), "{s}: {help}");
    }
    let (_, help, _) = piano(&["pddl", "--help"]);
    for s in ["astar", "gbfs", "wastar", "sat", "hff", "lmcut", "hmax"] {
        assert!(help.contains(&format!("  {s} ")), "{s}: {help}");
    }
    let (_, help, _) = piano(&["grid", "--help"]);
    for s in ["jps-plus", "dstar-lite", "dijkstra"] {
        assert!(help.contains(&format!("  {s} ")), "{s}: {help}");
    }
    let (_, help, _) = piano(&["mdp", "--help"]);
    assert!(help.contains("  lrtdp "), "{help}");
    let (_, help, _) = piano(&["cspace", "--help"]);
    assert!(
        help.contains("cspace.svg") && help.contains("current folder"),
        "{help}"
    );
    let (_, help, _) = piano(&["demo", "--help"]);
    assert!(
        help.contains("piano-demo.svg") && help.contains("current folder"),
        "{help}"
    );
}

#[test]
fn list_params_prints_type_range_and_default_without_a_scene() {
    let (code, out, err) = piano(&["plan", "--planner", "rrt-star", "--list-params"]);
    assert_eq!(code, 0, "{out}{err}");
    let range = out
        .lines()
        .find(|l| l.starts_with("range"))
        .expect("rrt-star has a range parameter");
    assert!(
        range.contains("real") && range.contains("positive"),
        "{range}"
    );
    let goal_bias = out.lines().find(|l| l.starts_with("goal_bias")).unwrap();
    assert!(
        goal_bias.contains("[0, 1]") && goal_bias.contains("0.05"),
        "{goal_bias}"
    );
    let objective = out.lines().find(|l| l.starts_with("objective")).unwrap();
    assert!(
        objective.contains("choice") && objective.contains("length"),
        "{objective}"
    );
    // OMPL's spelling finds the same planner.
    let (code, ompl, _) = piano(&["plan", "--planner", "rrtstar", "--list-params"]);
    assert_eq!(code, 0);
    assert_eq!(ompl, out);
    let (code, _, err) = piano(&["plan", "--planner", "nope", "--list-params"]);
    assert_eq!(code, 2);
    assert!(err.contains("nope") && err.contains("--help"), "{err}");
    // Without --list-params the scene is still required.
    let (code, _, err) = piano(&["plan"]);
    assert_eq!(code, 2);
    assert!(err.contains("SCENE"), "{err}");
}

#[test]
fn completions_and_man_pages_come_from_the_same_definitions() {
    let (code, bash, _) = piano(&["completions", "bash"]);
    assert_eq!(code, 0);
    assert!(
        bash.contains("piano") && bash.contains("--list-params") && bash.contains("--time-limit")
    );
    let (code, zsh, _) = piano(&["completions", "zsh"]);
    assert_eq!(code, 0);
    assert!(
        zsh.starts_with("#compdef piano"),
        "{}",
        &zsh[..40.min(zsh.len())]
    );
    let (code, man, _) = piano(&["man"]);
    assert_eq!(code, 0);
    assert!(man.contains(".TH piano"), "{}", &man[..200.min(man.len())]);
    for sub in ["plan", "grid", "pddl", "pomdp"] {
        assert!(man.contains(sub), "{sub}");
    }
    let (code, man, _) = piano(&["man", "plan"]);
    assert_eq!(code, 0);
    assert!(
        man.contains(".TH piano-plan") && man.contains("list\\-params"),
        "{man}"
    );
    let (code, _, err) = piano(&["man", "nope"]);
    assert_eq!(code, 2);
    assert!(err.contains("nope"), "{err}");
}

#[test]
fn no_progress_output_when_stderr_is_piped() {
    // A run long enough for several progress ticks; stderr is a pipe here.
    let (code, out, err) = piano(&["plan", SCENE, "--planner", "rrt-star", "--time", "0.4"]);
    assert!(code == 0 || code == 1, "{out}{err}");
    assert_eq!(err, "", "progress leaked onto a pipe");
    let (_, _, err) = piano(&[
        "pomdp",
        TIGER,
        "--solver",
        "sarsop",
        "--time",
        "0.3",
        "--simulate",
        "200",
    ]);
    assert_eq!(err, "");
    let (_, _, err) = piano(&["pddl", DOMAIN, PROBLEM, "--search", "sat"]);
    assert_eq!(err, "");
}

/// The `<set>` changes of each element of an animation that has any: (the element, its
/// changes as (attribute, value)).
fn animated<'a>(
    doc: &'a roxmltree::Document<'a>,
) -> Vec<(roxmltree::Node<'a, 'a>, Vec<(String, String)>)> {
    doc.descendants()
        .filter(|n| n.is_element() && n.tag_name().name() != "set")
        .filter_map(|n| {
            let sets: Vec<(String, String)> = n
                .children()
                .filter(|c| c.tag_name().name() == "set")
                .map(|c| {
                    (
                        c.attribute("attributeName").unwrap().to_string(),
                        c.attribute("to").unwrap().to_string(),
                    )
                })
                .collect();
            (!sets.is_empty()).then_some((n, sets))
        })
        .collect()
}

/// Runs `piano ARGS --json --svg S --animate A` twice: (JSON, static SVG, animation).
fn animate_twice(name: &str, args: &[&str]) -> (Value, String, String) {
    let dir = scratch(name);
    let (s, a, b) = (dir.join("s.svg"), dir.join("a.svg"), dir.join("b.svg"));
    let mut json = Value::Null;
    for file in [&a, &b] {
        let mut full: Vec<&str> = args.to_vec();
        full.extend([
            "--json",
            "--svg",
            s.to_str().unwrap(),
            "--animate",
            file.to_str().unwrap(),
        ]);
        let (code, out, err) = piano(&full);
        assert_eq!(code, 0, "{full:?}: {out}{err}");
        json = serde_json::from_str(&out).expect("one JSON object");
    }
    let (anim, again) = (
        std::fs::read_to_string(&a).unwrap(),
        std::fs::read_to_string(&b).unwrap(),
    );
    assert_eq!(anim, again, "the same seed gives the same animation");
    (json, std::fs::read_to_string(&s).unwrap(), anim)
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
fn plan_animate_shows_each_added_state_and_ends_on_the_path() {
    let (json, picture, anim) = animate_twice(
        "anim-rrtc",
        &[
            "plan",
            SCENE,
            "--planner",
            "rrt-connect",
            "--seed",
            "3",
            "--iterations",
            "20000",
        ],
    );
    let doc = roxmltree::Document::parse(&anim).expect("the animation is XML");
    let elements = animated(&doc);
    // One element per state of the two trees (an edge, or a root's dot), shown once.
    let vertices = elements
        .iter()
        .filter(|(n, _)| n.tag_name().name() != "polyline")
        .filter(|(_, sets)| sets == &[("visibility".to_string(), "visible".to_string())])
        .count();
    assert_eq!(vertices as u64, json["graph_states"].as_u64().unwrap());
    let best: Vec<_> = elements
        .iter()
        .filter(|(n, _)| n.tag_name().name() == "polyline")
        .collect();
    assert_eq!(best.len(), 1);
    let last = &best[0].1.last().unwrap().1;
    assert_eq!(
        last,
        &static_path(&picture),
        "the last frame's path is the picture's"
    );
}

#[test]
fn rrt_star_animation_rewires_and_improves_once_per_recorded_improvement() {
    let (json, picture, anim) = animate_twice(
        "anim-rrts",
        &[
            "plan",
            "fixtures/scenes/point_maze.scene.json",
            "--planner",
            "rrt-star",
            "--seed",
            "1",
            "--iterations",
            "1500",
        ],
    );
    let doc = roxmltree::Document::parse(&anim).expect("the animation is XML");
    let elements = animated(&doc);
    let best = elements
        .iter()
        .find(|(n, _)| n.tag_name().name() == "polyline")
        .expect("a best path");
    // One path change per improvement of the best cost the planner reports.
    let improvements = json["cost_history"].as_array().unwrap().len();
    assert!(improvements > 1, "{json}");
    assert_eq!(best.1.len(), improvements);
    assert_eq!(best.1.last().unwrap().1, static_path(&picture));
    let rewires: usize = elements
        .iter()
        .map(|(_, sets)| sets.iter().filter(|(a, _)| a == "d").count())
        .sum();
    assert!(rewires > 0, "RRT* rewires some edges");
    // The states still in the tree at the end: shown and not hidden by pruning.
    let alive = elements
        .iter()
        .filter(|(n, _)| n.tag_name().name() != "polyline")
        .filter(|(_, sets)| {
            sets.iter()
                .rev()
                .find(|(a, _)| a == "visibility")
                .map(|(_, v)| v.as_str())
                == Some("visible")
        })
        .count();
    assert_eq!(alive as u64, json["graph_states"].as_u64().unwrap());
}

#[test]
fn grid_animate_closes_one_cell_per_expansion_and_ends_on_the_path() {
    let (json, picture, anim) = animate_twice(
        "anim-grid",
        &[
            "grid",
            "fixtures/movingai/arena.map",
            "--start",
            "3,3",
            "--goal",
            "40,40",
        ],
    );
    let doc = roxmltree::Document::parse(&anim).expect("the animation is XML");
    let elements = animated(&doc);
    let closed = elements
        .iter()
        .filter(|(n, _)| n.attribute("class") == Some("closed"))
        .count();
    assert_eq!(
        closed as u64,
        json["results"][0]["expansions"].as_u64().unwrap(),
        "{json}"
    );
    let open = elements
        .iter()
        .filter(|(n, _)| n.attribute("class") == Some("open"))
        .count();
    assert!(
        open >= closed,
        "every closed cell was open first (except the start)"
    );
    let path = elements
        .iter()
        .find(|(n, _)| n.attribute("class") == Some("path"))
        .expect("the path");
    assert_eq!(path.0.attribute("points").unwrap(), static_path(&picture));
}

/// The (time, value) of each `<set>` of `attribute` on `node`, in document order.
fn sets_of(node: &roxmltree::Node<'_, '_>, attribute: &str) -> Vec<(f64, String)> {
    node.children()
        .filter(|c| c.tag_name().name() == "set" && c.attribute("attributeName") == Some(attribute))
        .map(|c| {
            let begin = c.attribute("begin").unwrap().trim_end_matches('s');
            (
                begin.parse().unwrap(),
                c.attribute("to").unwrap().to_string(),
            )
        })
        .collect()
}

/// `x,y x,y …` as numbers.
fn points_of(text: &str) -> Vec<(f64, f64)> {
    text.split_whitespace()
        .map(|p| {
            let (x, y) = p.split_once(',').unwrap();
            (x.parse().unwrap(), y.parse().unwrap())
        })
        .collect()
}

fn by_class<'a>(doc: &'a roxmltree::Document<'a>, class: &str) -> Vec<roxmltree::Node<'a, 'a>> {
    doc.descendants()
        .filter(|n| n.attribute("class") == Some(class))
        .collect()
}

#[test]
fn bug_animate_drives_the_trace_and_meets_each_hit_where_it_happened() {
    for algo in ["bug2", "tangent"] {
        let (json, picture, anim) = animate_twice(
            &format!("anim-bug-{algo}"),
            &["bug", "fixtures/bug/bug_field.scene.json", "--algo", algo],
        );
        let doc = roxmltree::Document::parse(&anim).expect("the animation is XML");
        let robot = by_class(&doc, "robot");
        assert_eq!(robot.len(), 1, "{algo}: one robot");
        let (xs, ys) = (sets_of(&robot[0], "cx"), sets_of(&robot[0], "cy"));
        let driven = by_class(&doc, "driven");
        // One position per step, the start included; one driven piece per step after it.
        assert_eq!(xs.len(), driven.len() + 1, "{algo}");
        assert_eq!(ys.len(), xs.len());
        assert!(driven.len() > 10, "{algo}: {} steps", driven.len());
        let robot_at: Vec<(f64, f64, f64)> = xs
            .iter()
            .zip(&ys)
            .map(|((t, x), (_, y))| (*t, x.parse().unwrap(), y.parse().unwrap()))
            .collect();
        // Frames in time order, one per step.
        assert!(robot_at.windows(2).all(|w| w[0].0 < w[1].0), "{algo}");
        // The last frame: the robot at the end of the trace the picture draws, and the
        // driven pieces pass through every point of it in order.
        let trace = points_of(&static_path(&picture));
        let last = robot_at.last().unwrap();
        let end = trace.last().unwrap();
        assert!(
            (last.1 - end.0).abs() < 0.02 && (last.2 - end.1).abs() < 0.02,
            "{algo}"
        );
        let mut drawn: Vec<(f64, f64)> = Vec::new();
        for piece in &driven {
            drawn.extend(points_of(piece.attribute("points").unwrap()));
        }
        let mut next = 0;
        for p in &drawn {
            if next < trace.len() && *p == trace[next] {
                next += 1;
            }
        }
        assert_eq!(
            next,
            trace.len(),
            "{algo}: the driven pieces cover the trace"
        );
        // Hits appear when the robot gets there: within one step of the robot.
        let step = robot_at
            .windows(2)
            .map(|w| (w[1].1 - w[0].1).hypot(w[1].2 - w[0].2))
            .fold(0.0, f64::max);
        let hits = by_class(&doc, "hit");
        let json_hits = json["events"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|e| e["kind"] == "hit")
            .count();
        assert_eq!(hits.len(), json_hits, "{algo}");
        assert!(json_hits > 0, "{algo}: the field's obstacles are hit");
        for h in &hits {
            let shown = sets_of(h, "visibility")[0].0;
            let (hx, hy): (f64, f64) = (
                h.attribute("cx").unwrap().parse().unwrap(),
                h.attribute("cy").unwrap().parse().unwrap(),
            );
            let r = robot_at.iter().find(|r| r.0 == shown).expect("a frame");
            assert!(
                (r.1 - hx).hypot(r.2 - hy) <= step + 0.02,
                "{algo}: the hit at {hx},{hy} appears with the robot at {},{}",
                r.1,
                r.2
            );
        }
        // The robot turns orange at each hit.
        let orange = sets_of(&robot[0], "fill")
            .iter()
            .filter(|(_, c)| c == "#e66101")
            .count();
        assert_eq!(orange, json_hits, "{algo}");
        let sensor = by_class(&doc, "sensor");
        if algo == "tangent" {
            // The sensor moves with the robot and its rays stay inside its disc.
            assert_eq!(sets_of(&sensor[0], "cx"), xs);
            let radius: f64 = sensor[0].attribute("r").unwrap().parse().unwrap();
            let seen = by_class(&doc, "seen");
            let rays = sets_of(&seen[0], "d");
            assert_eq!(rays.len(), xs.len());
            let mut some = 0;
            for (_, d) in &rays {
                for ray in d.split('M').filter(|r| !r.is_empty()) {
                    let (a, b) = ray.split_once('L').unwrap();
                    let p: Vec<f64> = a.split(' ').map(|v| v.parse().unwrap()).collect();
                    let q: Vec<f64> = b.split(' ').map(|v| v.parse().unwrap()).collect();
                    assert!((q[0] - p[0]).hypot(q[1] - p[1]) <= radius + 0.02, "{ray}");
                    some += 1;
                }
            }
            assert!(some > 0, "the sensor sees something on the field");
        } else {
            assert!(sensor.is_empty(), "bug2 senses by contact only");
        }
    }
}

#[test]
fn mdp_animate_has_one_frame_per_sweep_and_ends_on_the_final_values() {
    let (json, picture, anim) = animate_twice(
        "anim-mdp",
        &["mdp", "fixtures/mdp/russell_norvig_4x3.mdp.json"],
    );
    let doc = roxmltree::Document::parse(&anim).expect("the animation is XML");
    let sweeps = json["iterations"].as_u64().unwrap() as usize;
    let labels = by_class(&doc, "sweep");
    assert_eq!(labels.len(), sweeps, "one frame per sweep");
    assert_eq!(
        labels.last().unwrap().text(),
        Some(format!("sweep {sweeps} of {sweeps}").as_str())
    );
    // Each free cell ends on the static picture's shade for the final values.
    let still = roxmltree::Document::parse(&picture).unwrap();
    let cells = by_class(&doc, "value");
    assert_eq!(cells.len(), 9, "4x3 minus a wall and two terminals");
    let mut changed = 0;
    for c in &cells {
        let fills = sets_of(c, "fill");
        changed += usize::from(!fills.is_empty());
        let last = fills
            .last()
            .map(|f| f.1.clone())
            .unwrap_or_else(|| c.attribute("fill").unwrap().to_string());
        let same = still
            .descendants()
            .find(|n| {
                n.tag_name().name() == "rect"
                    && n.attribute("x") == c.attribute("x")
                    && n.attribute("y") == c.attribute("y")
            })
            .expect("the cell in the picture");
        assert_eq!(Some(last.as_str()), same.attribute("fill"));
        // Shades change only at sweep frames.
        for (t, _) in &fills {
            assert!(labels.iter().any(|l| sets_of(l, "visibility")[0].0 == *t));
        }
    }
    assert_eq!(changed, 8, "the values spread to every free cell");
    // The last frame: the picture with the policy's arrows.
    let overlay = by_class(&doc, "final");
    assert_eq!(overlay.len(), 1);
    let arrows = overlay[0]
        .descendants()
        .filter(|n| n.tag_name().name() == "line")
        .count();
    // One arrow on each free cell: the terminals' actions (in the JSON's policy too) end
    // the episode and are not moves on the grid.
    assert!(json["policy"].as_array().unwrap().len() >= cells.len());
    assert_eq!(arrows, cells.len(), "an arrow on every free cell");
    // Only value iteration has sweeps to show.
    let (code, _, err) = piano(&[
        "mdp",
        "fixtures/mdp/russell_norvig_4x3.mdp.json",
        "--solver",
        "pi",
        "--animate",
        "x.svg",
    ]);
    assert_eq!(code, 2);
    assert!(err.contains("--solver vi"), "{err}");
}

#[test]
fn pddl_status_names_the_limit_in_plans_words() {
    let status = |args: &[&str]| -> Value {
        let mut full = args.to_vec();
        full.push("--json");
        let (code, out, err) = piano(&full);
        assert!(code == 0 || code == 1, "{full:?}: {out}{err}");
        serde_json::from_str(&out).expect("one JSON object")
    };
    let v = status(&["pddl", DOMAIN, PROBLEM]);
    assert_eq!(v["status"], "solved", "{v}");
    assert_eq!(v["stopped_by"], Value::Null, "{v}");
    // The Sussman anomaly needs 6 steps: SATPlan up to 3 is stopped by --max-steps.
    let v = status(&[
        "pddl",
        DOMAIN,
        PROBLEM,
        "--search",
        "sat",
        "--max-steps",
        "3",
    ]);
    assert_eq!(v["status"], "horizon_limit", "{v}");
    assert_eq!(v["stopped_by"], "horizon_limit", "{v}");
    assert_eq!(v["message"], "no plan within 3 steps", "{v}");
    let v = status(&[
        "pddl",
        "fixtures/pddl/logistics/domain.pddl",
        "fixtures/pddl/logistics/probLOGISTICS-4-0.pddl",
        "--search",
        "bfs",
        "--memory-limit",
        "1",
    ]);
    assert_eq!(v["status"], "memory_limit", "{v}");
    assert_eq!(v["stopped_by"], "memory_limit", "{v}");
    assert_eq!(v["message"], "memory limit of 1 MB reached", "{v}");
    // The same word as `piano plan` for the same limit.
    let (_, out, _) = piano(&["plan", SCENE, "--time", "1e-9", "--json"]);
    let plan: Value = serde_json::from_str(&out).unwrap();
    assert_eq!(plan["status"], "time_limit");
    // A goal each of whose facts is reachable but not both: the search exhausts the
    // state space without any limit stopping it.
    let dir = scratch("pddl-unsolvable");
    let problem = dir.join("cycle.pddl");
    std::fs::write(
        &problem,
        "(define (problem cycle) (:domain blocks) (:objects a b)\n (:init (clear a) (clear b) (ontable a) (ontable b) (handempty))\n (:goal (and (on a b) (on b a))))\n",
    )
    .unwrap();
    let v = status(&["pddl", DOMAIN, problem.to_str().unwrap(), "--search", "bfs"]);
    assert_eq!(v["status"], "unsolvable", "{v}");
    assert_eq!(v["stopped_by"], Value::Null, "{v}");
    std::fs::remove_dir_all(&dir).ok();
}
