//! `piano bug`: simulate a bug algorithm on a planar scene.
//!
//! ```text
//! piano bug SCENE --algo bug0|bug1|bug2|tangent [--side right|left] [--range R] [--step S]
//!                 [--svg FILE] [--animate FILE] [--json]
//! ```
//!
//! SCENE is a scene file (R2, point robot; a disc robot's obstacles are grown by its
//! radius) or a visibility-graph JSON file. With `--json` one object: `reached`,
//! `status`, `path_length`, `trace` (the driven polyline), `events` (hits and leaves), and
//! the bounds `bug1_bound` (D + 1.5·Σ pᵢ) and `bug2_bound` (D + ½·Σ nᵢ pᵢ). Exit status 1
//! when the goal was not reached.

use crate::{CliError, Outcome};
use piano_bug::{Algorithm, BugParams, EventKind, FollowSide, World, simulate};
use piano_cli::draw::BugPicture;
use piano_geom::Segment2;
use serde_json::json;
use std::path::PathBuf;

/// Arguments of `piano bug`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// A scene file or a visibility-graph JSON file.
    pub scene: PathBuf,
    /// The algorithm: bug0, bug1, bug2, tangent.
    #[arg(long, default_value = "bug2")]
    pub algo: String,
    /// Follow boundaries with the obstacle on the robot's `right` (default) or `left`.
    #[arg(long, default_value = "right")]
    pub side: String,
    /// TangentBug's sensor range, in (0, 10⁶].
    #[arg(long, default_value_t = 2.0)]
    pub range: f64,
    /// TangentBug's step length, in (0, 10⁶] and at least 10⁻⁶ of the run's length
    /// budget (the error says how small it may be).
    #[arg(long, default_value_t = 0.05)]
    pub step: f64,
    /// Sides of the polygon that stands for a circle (circular obstacles, disc robots),
    /// 3 to 1024.
    #[arg(long, default_value_t = 32)]
    pub segments: usize,
    /// Write a picture of the trace.
    #[arg(long)]
    pub svg: Option<PathBuf>,
    /// Write an animated SVG of the run: the robot driving along its trace at constant
    /// speed, hit and leave points appearing as it reaches them, the robot orange while
    /// it follows a boundary, and TangentBug's sensor disc with rays to what it sees.
    #[arg(long, value_name = "FILE")]
    pub animate: Option<PathBuf>,
    /// Print one JSON object instead of text.
    #[arg(long)]
    pub json: bool,
}

/// Runs `piano bug`.
pub fn run(args: Args) -> Result<Outcome, CliError> {
    let algorithm = match args.algo.as_str() {
        "bug0" => Algorithm::Bug0,
        "bug1" => Algorithm::Bug1,
        "bug2" => Algorithm::Bug2,
        "tangent" | "tangentbug" => Algorithm::TangentBug,
        other => {
            return Err(CliError::Input(format!(
                "piano bug: unknown --algo {:?} (bug0, bug1, bug2, tangent)",
                other.chars().take(60).collect::<String>()
            )));
        }
    };
    let side = match args.side.as_str() {
        "right" => FollowSide::Right,
        "left" => FollowSide::Left,
        other => {
            return Err(CliError::Input(format!(
                "piano bug: --side must be right or left, got {:?}",
                other.chars().take(60).collect::<String>()
            )));
        }
    };
    super::visgraph::check_segments("bug", args.segments)?;
    for (flag, v) in [("--step", args.step), ("--range", args.range)] {
        if !(v > 0.0 && v <= piano_bug::MAX_COORD) {
            return Err(CliError::Input(format!(
                "piano bug: {flag} {v:?} is outside (0, 1e6]"
            )));
        }
    }
    let file = args.scene.display().to_string();
    let mut input = super::visgraph::load_planar(&args.scene, args.segments)?;
    if let Some(r) = input.disc {
        input.obstacles =
            piano_search::visgraph::grow_obstacles(&input.obstacles, r, args.segments)
                .map_err(|e| CliError::Input(format!("{file}: {e}")))?;
    }
    let world =
        World::new(input.obstacles.clone()).map_err(|e| CliError::Input(format!("{file}: {e}")))?;
    let params = BugParams {
        side,
        sensor_range: args.range,
        step: args.step,
        max_length: None,
    };
    let run = simulate(&world, input.start, input.goal, algorithm, &params).map_err(|e| {
        CliError::Input(match e {
            // Name the flag the user typed.
            piano_bug::BugError::BadParameter { name, message } => {
                let flag = if name == "sensor_range" {
                    "range"
                } else {
                    name
                };
                format!("piano bug: --{flag}: {message} ({file})")
            }
            e => format!("{file}: {e}"),
        })
    })?;
    let d = input.start.distance(input.goal);
    let m = Segment2::new(input.start, input.goal);
    let perimeters: Vec<f64> = world.obstacles().iter().map(|p| p.perimeter()).collect();
    let crossings: Vec<usize> = world
        .obstacles()
        .iter()
        .map(|p| p.edges().filter(|e| e.intersects(&m)).count())
        .collect();
    let bug1_bound = d + 1.5 * perimeters.iter().sum::<f64>();
    let bug2_bound = d + 0.5
        * crossings
            .iter()
            .zip(&perimeters)
            .map(|(&n, p)| n as f64 * p)
            .sum::<f64>();
    let reached = run.status == piano_bug::Status::Reached;
    let picture = BugPicture {
        obstacles: &input.obstacles,
        trace: &run.trace,
        events: &run.events,
        start: input.start,
        goal: input.goal,
        bounds: input.bounds,
        title: format!(
            "{}: {}, path length {:.3}",
            run.algorithm.name(),
            run.status.name(),
            run.length
        ),
    };
    if let Some(svg_path) = &args.svg {
        let svg = piano_cli::draw::draw_bug(&picture).finish();
        crate::error::write_text(svg_path, &svg)?;
        crate::error::say_written("picture", svg_path, args.json);
    }
    if let Some(path) = &args.animate {
        // TangentBug senses with its range sensor; the others only by contact.
        let sensor =
            (algorithm == Algorithm::TangentBug).then_some(piano_cli::animate::RangeSensor {
                world: &world,
                range: args.range,
            });
        let (svg, stats) = piano_cli::animate::animate_bug(&picture, sensor);
        crate::error::write_text(path, &svg)?;
        if !args.json {
            println!("animation written to {} ({stats})", path.display());
        }
    }
    if args.json {
        let events: Vec<_> = run
            .events
            .iter()
            .map(|e| {
                let (kind, obstacle) = match e.kind {
                    EventKind::Hit { obstacle } => ("hit", Some(obstacle)),
                    EventKind::Leave { obstacle } => ("leave", Some(obstacle)),
                    EventKind::End => ("end", None),
                };
                json!({ "kind": kind, "obstacle": obstacle, "at": [e.at.x, e.at.y], "index": e.index })
            })
            .collect();
        let out = json!({
            "algorithm": algorithm.name(),
            "reached": reached,
            "status": run.status.name(),
            "path_length": run.length,
            "straight_distance": d,
            "bug1_bound": bug1_bound,
            "bug2_bound": bug2_bound,
            "trace": run.trace.iter().map(|p| [p.x, p.y]).collect::<Vec<_>>(),
            "events": events,
        });
        println!("{out}");
    } else {
        println!(
            "{}: {} after {:.6} (straight distance {d:.6}; Bug1 bound {bug1_bound:.6}, Bug2 bound {bug2_bound:.6}), {} hits",
            algorithm.name(),
            run.status.name(),
            run.length,
            run.events
                .iter()
                .filter(|e| matches!(e.kind, EventKind::Hit { .. }))
                .count()
        );
    }
    Ok(Outcome::from_found(reached))
}
