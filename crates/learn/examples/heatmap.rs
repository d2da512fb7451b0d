//! Draws the learned sampling density of one planar test problem as a heat map:
//! docs/modules/06_learning_and_arms/passage_density.svg. The database is collected from
//! fixtures/learn/passages_train.json; the picture shows 40 000 draws of the
//! local-primitive mixture (λ = 0.5) binned on a 50 × 50 grid, the obstacles, the
//! retrieved configurations and the path RRT-Connect finds with the sampler.
//!
//! ```text
//! cargo run -p piano-learn --example heatmap [-- OUT.svg]
//! ```

use piano_cspace::seeded_rng;
use piano_learn::sampler::local_centres;
use piano_learn::{CollectParams, ExperienceDb, MixtureSampler, collect, plane};
use piano_sampling::{Planner, RrtConnect, Termination};
use std::fmt::Write as _;
use std::path::PathBuf;

const ROOT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/../..");

fn main() -> std::io::Result<()> {
    let out = std::env::args().nth(1).map_or_else(
        || PathBuf::from(ROOT).join("docs/modules/06_learning_and_arms/passage_density.svg"),
        PathBuf::from,
    );
    let read = |name: &str| {
        let file = format!("{ROOT}/fixtures/learn/{name}");
        let text = std::fs::read_to_string(&file).expect("the fixture");
        plane::PlaneFamily::parse(&text, &file).expect("a valid family")
    };
    let train = read("passages_train.json");
    let test = read("passages_test.json");
    let tasks: Vec<_> = train
        .problems
        .iter()
        .map(|p| plane::task(p, "train"))
        .collect();
    let mut db = ExperienceDb::new("point2d", 2, plane::PARAMS);
    let params = CollectParams {
        iterations: 50_000,
        ..Default::default()
    };
    collect(&mut db, &tasks, &params);
    let problem = &test.problems[0];
    let task = plane::task(problem, "test");
    let sampler = MixtureSampler {
        centres: local_centres::<2>(&db, &task.workspace),
        sigma: db.params.sigma,
        bias: 0.5,
        valid_only: false,
        label: "local",
    };
    // The density: draws binned on a grid.
    const CELLS: usize = 50;
    let mut bins = vec![0u32; CELLS * CELLS];
    let mut rng = seeded_rng(1);
    for _ in 0..40_000 {
        let q = sampler.draw(task.si.space(), &mut rng);
        let i = ((q[0] * CELLS as f64) as usize).min(CELLS - 1);
        let j = ((q[1] * CELLS as f64) as usize).min(CELLS - 1);
        bins[j * CELLS + i] += 1;
    }
    let max = *bins.iter().max().unwrap_or(&1) as f64;
    let mut planner = RrtConnect::with_parts(
        Default::default(),
        Box::new(sampler.clone()),
        piano_sampling::nn::default_nearest,
    );
    let outcome = planner.solve(
        &task.planning_problem(),
        &mut Termination::iterations(50_000),
        &mut seeded_rng(1),
    );

    let size = 500.0;
    let px = |x: f64| x * size;
    let py = |y: f64| (1.0 - y) * size;
    let mut svg = String::new();
    writeln!(
        svg,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}">"#,
        w = size,
        h = size + 40.0
    )
    .unwrap();
    writeln!(
        svg,
        r#"<rect width="{size}" height="{size}" fill="white" stroke="black"/>"#
    )
    .unwrap();
    let cell = size / CELLS as f64;
    for j in 0..CELLS {
        for i in 0..CELLS {
            let n = bins[j * CELLS + i];
            if n == 0 {
                continue;
            }
            // Square-root scale, so that the uniform share stays visible.
            let t = (n as f64 / max).sqrt();
            let (r, g, b) = (255.0, 255.0 * (1.0 - 0.85 * t), 255.0 * (1.0 - t));
            writeln!(
                svg,
                r#"<rect x="{:.1}" y="{:.1}" width="{cell:.1}" height="{cell:.1}" fill="rgb({:.0},{:.0},{:.0})"/>"#,
                i as f64 * cell,
                size - (j + 1) as f64 * cell,
                r,
                g,
                b
            )
            .unwrap();
        }
    }
    for r in &problem.rects {
        writeln!(
            svg,
            r##"<rect x="{:.1}" y="{:.1}" width="{:.1}" height="{:.1}" fill="#555" fill-opacity="0.85"/>"##,
            px(r.min[0]),
            py(r.max[1]),
            px(r.max[0] - r.min[0]),
            px(r.max[1] - r.min[1])
        )
        .unwrap();
    }
    for c in &sampler.centres {
        writeln!(
            svg,
            r##"<circle cx="{:.1}" cy="{:.1}" r="1.8" fill="#036"/>"##,
            px(c[0]),
            py(c[1])
        )
        .unwrap();
    }
    if let Some(path) = &outcome.path {
        let points: Vec<String> = path
            .iter()
            .map(|q| format!("{:.1},{:.1}", px(q[0]), py(q[1])))
            .collect();
        writeln!(
            svg,
            r##"<polyline points="{}" fill="none" stroke="#06c" stroke-width="2"/>"##,
            points.join(" ")
        )
        .unwrap();
    }
    for (q, colour) in [(problem.start, "#080"), (problem.goal, "#c00")] {
        writeln!(
            svg,
            r#"<circle cx="{:.1}" cy="{:.1}" r="6" fill="{colour}"/>"#,
            px(q[0]),
            py(q[1])
        )
        .unwrap();
    }
    writeln!(
        svg,
        r#"<text x="8" y="{:.0}" font-family="sans-serif" font-size="12">passages_test #1: local-primitive mixture, λ = 0.5, σ = {}, 40 000 draws</text>"#,
        size + 16.0,
        db.params.sigma
    )
    .unwrap();
    writeln!(
        svg,
        r#"<text x="8" y="{:.0}" font-family="sans-serif" font-size="12">{} retrieved configurations (dots); RRT-Connect's path with this sampler (blue)</text>"#,
        size + 33.0,
        sampler.centres.len()
    )
    .unwrap();
    svg.push_str("</svg>\n");
    std::fs::write(&out, svg)?;
    println!("wrote {}", out.display());
    Ok(())
}
