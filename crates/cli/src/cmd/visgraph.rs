//! `piano visgraph`: the visibility graph of a planar scene and its shortest path.
//!
//! ```text
//! piano visgraph SCENE [--method auto|sweep|naive] [--segments N] [--json] [--svg FILE]
//! ```
//!
//! SCENE is a scene file (`*.scene.json`, space R2, point or disc robot, box/polygon/
//! circle obstacles) or a visibility-graph benchmark file (`obstacles`, `start`, `goal`,
//! optional `length`). A disc robot's obstacles are grown by its radius first (Minkowski
//! sum with the circumscribed `--segments`-gon: conservative, see
//! `piano_search::visgraph::grow_obstacles`); circles become circumscribed polygons.
//! With `--json` one object: `length` (null when unreachable), `path`, `vertices`,
//! `edges`, `method`, `expected` (the file's `length`, when given), `notes`.

use crate::{CliError, Outcome};
use piano_collision::scene::{Robot, Scene, SpaceKind, Workspace};
use piano_geom::svg::{Style, Svg};
use piano_geom::{Aabb2, Polygon, Vec2};
use piano_search::visgraph::{Method, VisgraphFile, VisibilityGraph, grow_obstacles};
use serde_json::json;
use std::path::{Path, PathBuf};

/// Arguments of `piano visgraph`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// A scene file or a visibility-graph benchmark JSON file.
    pub scene: PathBuf,
    /// Builder: auto (the sweep unless obstacles overlap), sweep, naive.
    #[arg(long, default_value = "auto")]
    pub method: String,
    /// Sides of the polygon that stands for a circle (disc robots, circular obstacles),
    /// 3 to 1024.
    #[arg(long, default_value_t = 32)]
    pub segments: usize,
    /// Print one JSON object instead of text.
    #[arg(long)]
    pub json: bool,
    /// Write a picture of the graph and the shortest path.
    #[arg(long)]
    pub svg: Option<PathBuf>,
}

/// A planar problem read from a file: polygons (as given), start, goal.
pub struct PlanarInput {
    /// The obstacles as polygons (circles circumscribed).
    pub obstacles: Vec<Polygon>,
    /// Start.
    pub start: Vec2,
    /// Goal.
    pub goal: Vec2,
    /// The disc robot's radius, if it is one.
    pub disc: Option<f64>,
    /// The known shortest length, when the file gives one.
    pub expected: Option<f64>,
    /// The scene bounds, when known.
    pub bounds: Option<Aabb2>,
    /// Remarks about approximations made.
    pub notes: Vec<String>,
}

/// Checks `--segments` against `piano_search::visgraph::SEGMENTS`; `cmd` names the
/// command in the error.
pub fn check_segments(cmd: &str, segments: usize) -> Result<(), CliError> {
    let r = piano_search::visgraph::SEGMENTS;
    if r.contains(&segments) {
        Ok(())
    } else {
        Err(CliError::Input(format!(
            "piano {cmd}: --segments {segments} is outside {}..={} (sides of the polygon standing for a circle)",
            r.start(),
            r.end()
        )))
    }
}

/// Reads a scene file (R2, point or disc robot) or a visibility-graph JSON file.
///
/// Coordinates must lie within ±`piano_search::visgraph::MAX_COORD` (10⁶; checked by
/// the planners, which name the field); the scene loader checks that a scene's start and
/// goal lie inside its bounds.
pub fn load_planar(path: &Path, segments: usize) -> Result<PlanarInput, CliError> {
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().to_lowercase())
        .unwrap_or_default();
    if name.ends_with(".scene.json") {
        let scene = Scene::load(path).map_err(|e| CliError::Input(e.to_string()))?;
        if scene.kind() != SpaceKind::R2 {
            return Err(CliError::Input(format!(
                "{}: space: needs an R2 scene (point or disc robot), got {:?}",
                path.display(),
                scene.kind()
            )));
        }
        let disc = match scene.robot() {
            Robot::Point(_) => None,
            Robot::Disc(d) => Some(d.radius),
            _ => {
                return Err(CliError::Input(format!(
                    "{}: robot: needs a point or disc robot",
                    path.display()
                )));
            }
        };
        let Workspace::Planar(world) = scene.workspace() else {
            return Err(CliError::Input(format!(
                "{}: needs a planar workspace",
                path.display()
            )));
        };
        let mut notes = Vec::new();
        let mut obstacles = Vec::new();
        for (i, o) in world.obstacles().iter().enumerate() {
            match o.shape.to_polygon() {
                Some(p) => obstacles.push(p),
                None => {
                    notes.push(format!(
                        "obstacle {i} is a circle: replaced by its circumscribed {segments}-gon"
                    ));
                    obstacles.push(o.shape.to_polygon_approx(segments));
                }
            }
        }
        let v = |c: &[f64]| Vec2::new(c[0], c[1]);
        let bounds = Aabb2::new(v(scene.bounds_min()), v(scene.bounds_max()));
        Ok(PlanarInput {
            obstacles,
            start: v(scene.start()),
            goal: v(scene.goal()),
            disc,
            expected: None,
            bounds: Some(bounds),
            notes,
        })
    } else {
        let file = VisgraphFile::load(path).map_err(|e| CliError::Input(e.to_string()))?;
        Ok(PlanarInput {
            obstacles: file.obstacles,
            start: file.start,
            goal: file.goal,
            disc: None,
            expected: file.length,
            bounds: None,
            notes: Vec::new(),
        })
    }
}

/// Runs `piano visgraph`.
pub fn run(args: Args) -> Result<Outcome, CliError> {
    let method = match args.method.as_str() {
        "auto" => Method::Auto,
        "sweep" => Method::Sweep,
        "naive" => Method::Naive,
        other => {
            return Err(CliError::Input(format!(
                "piano visgraph: unknown --method {:?} (auto, sweep, naive)",
                other.chars().take(60).collect::<String>()
            )));
        }
    };
    check_segments("visgraph", args.segments)?;
    let mut input = load_planar(&args.scene, args.segments)?;
    let file = args.scene.display().to_string();
    let original = input.obstacles.clone();
    if let Some(r) = input.disc {
        input.obstacles = grow_obstacles(&input.obstacles, r, args.segments)
            .map_err(|e| CliError::Input(format!("{file}: {e}")))?;
        input.notes.push(format!(
            "disc robot of radius {r}: obstacles grown by the circumscribed {}-gon (conservative; lengths are upper bounds of the exact disc's)",
            args.segments
        ));
    }
    let vg = VisibilityGraph::build(&input.obstacles, input.start, input.goal, method)
        .map_err(|e| CliError::Input(format!("{file}: {e}")))?;
    let best = vg.shortest_path();
    let method_name = match vg.method {
        Method::Naive => "naive",
        _ => "sweep",
    };
    if let Some(svg_path) = &args.svg {
        crate::error::write_text(svg_path, &picture(&vg, &original, &input, best.as_ref()))?;
        crate::error::say_written("picture", svg_path, args.json);
    }
    if args.json {
        let out = json!({
            "length": best.as_ref().map(|b| b.1),
            "path": best.as_ref().map(|b| b.0.iter().map(|p| [p.x, p.y]).collect::<Vec<_>>()).unwrap_or_default(),
            "vertices": vg.points.iter().map(|p| [p.x, p.y]).collect::<Vec<_>>(),
            "edges": vg.edges.iter().map(|&(i, j)| [i, j]).collect::<Vec<_>>(),
            "method": method_name,
            "expected": input.expected,
            "notes": input.notes,
        });
        println!("{out}");
    } else {
        for n in &input.notes {
            println!("note: {n}");
        }
        println!(
            "{file}: {} vertices, {} edges ({method_name} builder)",
            vg.points.len(),
            vg.edges.len()
        );
        match &best {
            Some((path, len)) => {
                println!(
                    "shortest path length {len:.9}{}",
                    input
                        .expected
                        .map_or(String::new(), |e| format!(" (expected {e:?})"))
                );
                let pts: Vec<String> = path
                    .iter()
                    .map(|p| format!("({:?}, {:?})", p.x, p.y))
                    .collect();
                println!("path: {}", pts.join(" -> "));
            }
            None => println!("the goal is unreachable"),
        }
    }
    Ok(Outcome::from_found(best.is_some()))
}

fn picture(
    vg: &VisibilityGraph,
    original: &[Polygon],
    input: &PlanarInput,
    best: Option<&(Vec<Vec2>, f64)>,
) -> String {
    let mut bounds = Aabb2::from_points(vg.points.iter().copied());
    if let Some(b) = input.bounds {
        bounds = bounds.merged(&b);
    }
    let view = bounds.loosened(0.05 * bounds.extents().max_element().max(1.0));
    let mut svg = Svg::with_header(view, 720.0, 26.0);
    svg.caption(
        &match best {
            Some((_, l)) => format!(
                "visibility graph: {} vertices, {} edges, shortest path {l:.4}",
                vg.points.len(),
                vg.edges.len()
            ),
            None => format!(
                "visibility graph: {} vertices, {} edges, goal unreachable",
                vg.points.len(),
                vg.edges.len()
            ),
        },
        14.0,
    );
    if input.disc.is_some() {
        for p in &vg.obstacles {
            svg.polygon(p.vertices(), &Style::fill("#c9ced6"));
        }
    }
    for p in original {
        svg.polygon(p.vertices(), &Style::fill(piano_cli::draw::OBSTACLE));
    }
    let segs: Vec<(Vec2, Vec2)> = vg
        .edges
        .iter()
        .map(|&(i, j)| (vg.points[i], vg.points[j]))
        .collect();
    svg.segments(&segs, &Style::stroke("#9ecae1", 0.8));
    if let Some((path, _)) = best {
        svg.polyline(path, &Style::stroke(piano_cli::draw::PATH, 3.0));
    }
    for p in &vg.points[2..] {
        svg.dot(*p, 2.0, &Style::fill("#08519c"));
    }
    svg.dot(input.start, 5.0, &Style::fill(piano_cli::draw::START));
    svg.dot(input.goal, 5.0, &Style::fill(piano_cli::draw::GOAL));
    svg.finish()
}
