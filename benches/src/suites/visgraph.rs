//! `visgraph`: visibility-graph construction, Lee's rotational sweep (O(n² log n)) against
//! the naive O(n³) definition, on the reference scenes of `--data` (default: the
//! project's `fixtures/visgraph`; lengths checked against the files) and on random
//! scenes of growing size (boxes on a lattice, so that many vertices are collinear).
//!
//! ```text
//! cargo xtask bench --suite visgraph --data ../shared/benchmarks/visgraph [--runs 5] [--seed 1]
//! ```
//!
//! Both builders must produce the same edge set; the suite fails otherwise.

use crate::BenchArgs;
use crate::report::{machine_description, markdown_table, median, write_file};
use piano_geom::{Polygon, Vec2};
use piano_search::visgraph::{Method, VisibilityGraph};
use std::fmt::Write as _;
use std::path::PathBuf;
use std::time::Instant;

struct Problem {
    name: String,
    obstacles: Vec<Polygon>,
    start: Vec2,
    goal: Vec2,
    expected: Option<f64>,
}

fn reference_scenes(dir: &std::path::Path) -> Result<Vec<Problem>, String> {
    let mut files: Vec<PathBuf> = std::fs::read_dir(dir)
        .map_err(|e| format!("{}: {e}", dir.display()))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| {
            p.extension().is_some_and(|x| x == "json")
                && !p.to_string_lossy().ends_with(".scene.json")
        })
        .collect();
    files.sort();
    let mut out = Vec::new();
    for f in files {
        let text = std::fs::read_to_string(&f).map_err(|e| format!("{}: {e}", f.display()))?;
        let v: serde_json::Value =
            serde_json::from_str(&text).map_err(|e| format!("{}: {e}", f.display()))?;
        let pt = |p: &serde_json::Value| -> Option<Vec2> {
            Some(Vec2::new(p.get(0)?.as_f64()?, p.get(1)?.as_f64()?))
        };
        let bad = || {
            format!(
                "{}: not a visibility-graph scene (obstacles, start, goal)",
                f.display()
            )
        };
        let mut obstacles = Vec::new();
        for poly in v["obstacles"].as_array().ok_or_else(bad)? {
            let vs: Option<Vec<Vec2>> = poly.as_array().ok_or_else(bad)?.iter().map(pt).collect();
            obstacles.push(Polygon::new(vs.ok_or_else(bad)?));
        }
        out.push(Problem {
            name: f
                .file_stem()
                .unwrap_or_default()
                .to_string_lossy()
                .to_string(),
            obstacles,
            start: pt(&v["start"]).ok_or_else(bad)?,
            goal: pt(&v["goal"]).ok_or_else(bad)?,
            expected: v["length"].as_f64(),
        });
    }
    Ok(out)
}

/// `k × k` lattice cells, each holding a box of random integer size (or nothing).
fn random_scene(k: usize, seed: u64) -> Problem {
    // SplitMix64 from the seed: reproducible scenes without a generator dependency.
    let mut state = seed.wrapping_mul(0x9E37_79B9_7F4A_7C15);
    let mut below = |n: u64| -> u64 {
        state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        (z ^ (z >> 31)) % n
    };
    let mut obstacles = Vec::new();
    for cy in 0..k {
        for cx in 0..k {
            if below(4) == 0 {
                continue;
            }
            let (w, h) = ((1 + below(3)) as f64, (1 + below(3)) as f64);
            let (x0, y0) = ((4 * cx + 1) as f64, (4 * cy + 1) as f64);
            obstacles.push(Polygon::rectangle(
                Vec2::new(x0, y0),
                Vec2::new(x0 + w, y0 + h),
            ));
        }
    }
    Problem {
        name: format!("lattice {k}x{k}"),
        obstacles,
        start: Vec2::new(0.0, 0.0),
        goal: Vec2::new((4 * k) as f64, (4 * k) as f64),
        expected: None,
    }
}

/// Runs the suite.
pub fn run(args: &BenchArgs) -> Result<(), String> {
    let data = args
        .data
        .clone()
        .unwrap_or_else(|| PathBuf::from("fixtures/visgraph"));
    let mut problems = reference_scenes(&data)?;
    for (i, k) in [3usize, 5, 8, 12, 16, 24].iter().enumerate() {
        problems.push(random_scene(*k, args.seed + i as u64));
    }
    let runs = args.runs.max(1);
    let mut rows = Vec::new();
    let mut csv = String::from("problem,vertices,edges,naive_s,sweep_s,length,expected\n");
    let mut failures = Vec::new();
    for p in &problems {
        let mut times = [Vec::new(), Vec::new()];
        let mut graphs = Vec::new();
        for _ in 0..runs {
            for (k, m) in [Method::Naive, Method::Sweep].into_iter().enumerate() {
                let t0 = Instant::now();
                let g = VisibilityGraph::build(&p.obstacles, p.start, p.goal, m)
                    .map_err(|e| format!("{}: {e}", p.name))?;
                times[k].push(t0.elapsed().as_secs_f64());
                graphs.push(g);
            }
        }
        let (naive, sweep) = (&graphs[0], &graphs[1]);
        if naive.edges != sweep.edges {
            failures.push(format!("{}: naive and sweep edge sets differ", p.name));
        }
        let length = sweep.shortest_path().map(|s| s.1);
        if let (Some(e), Some(l)) = (p.expected, length)
            && (e - l).abs() > 1e-9
        {
            failures.push(format!("{}: length {l} vs reference {e}", p.name));
        }
        let (tn, ts) = (
            median(&times[0]).unwrap_or(f64::NAN),
            median(&times[1]).unwrap_or(f64::NAN),
        );
        let _ = writeln!(
            csv,
            "{},{},{},{tn:.6},{ts:.6},{},{}",
            p.name,
            sweep.points.len(),
            sweep.edges.len(),
            length.map_or(String::new(), |l| format!("{l:.9}")),
            p.expected.map_or(String::new(), |e| format!("{e}"))
        );
        rows.push(vec![
            p.name.clone(),
            sweep.points.len().to_string(),
            sweep.edges.len().to_string(),
            format!("{:.3}", tn * 1e3),
            format!("{:.3}", ts * 1e3),
            format!("{:.1}×", tn / ts),
            length.map_or("unreachable".into(), |l| format!("{l:.6}")),
            p.expected.map_or("-".into(), |e| format!("{e:.6}")),
        ]);
    }
    let mut md = String::new();
    let _ = writeln!(md, "# visgraph: naive O(n³) vs Lee's sweep O(n² log n)\n");
    let _ = writeln!(md, "machine: {}", machine_description());
    let _ = writeln!(md, "runs: {runs} (median build time, wall clock)\n");
    md.push_str(&markdown_table(
        &[
            "problem",
            "vertices",
            "edges",
            "naive ms",
            "sweep ms",
            "naive ÷ sweep",
            "length",
            "reference",
        ],
        &rows,
    ));
    let out = args.out_dir();
    write_file(&out, "raw.csv", &csv)?;
    write_file(&out, "summary.md", &md)?;
    print!("{md}");
    if failures.is_empty() {
        Ok(())
    } else {
        Err(failures.join("\n"))
    }
}
