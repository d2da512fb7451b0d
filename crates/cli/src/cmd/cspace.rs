//! `piano cspace`: draw a scene's configuration space next to its workspace.
//!
//! * a 2-joint chain: the C-space over (θ₁, θ₂), rasterised with the robot's checker;
//! * a polygon robot (SE2 scene): the C-obstacles `O ⊕ (−A(θ))` of the robot translating
//!   at a fixed heading θ (`--theta`, default the start's), exact Minkowski sums;
//! * a point or disc robot (R2 scene): the obstacles grown by the disc.

use crate::error::write_text;
use crate::{CliError, Outcome};
use piano_cli::draw::{ChainView, DiscView, PlanPicture, SceneView, draw_world2};
use piano_collision::Shape2;
use piano_collision::scene::{Robot, Scene, SpaceKind, Workspace};
use piano_cspace::cobstacle::translating_cobstacle;
use piano_cspace::{Real, RealVectorSpace, TorusSpace};
use piano_geom::svg::{Style, Svg, side_by_side};
use piano_geom::{Aabb2, Polygon, Vec2, pose2};
use piano_sampling::PlannerGraph;
use std::path::PathBuf;

/// Arguments of `piano cspace`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// The scene file.
    pub scene: PathBuf,
    /// Where to write the picture (by default `cspace.svg` in the current folder; the
    /// command says where it wrote it).
    #[arg(long, value_name = "FILE", default_value = "cspace.svg")]
    pub svg: PathBuf,
    /// Heading of a polygon robot, in radians (default: the start's).
    #[arg(long)]
    pub theta: Option<Real>,
}

/// Runs `piano cspace`.
pub fn run(args: Args) -> Result<Outcome, CliError> {
    if let Some(t) = args.theta
        && !t.is_finite()
    {
        return Err(CliError::Input(format!(
            "--theta must be a finite angle in radians, got {}",
            piano_cspace::text::Num(t)
        )));
    }
    let scene = Scene::load(&args.scene).map_err(|e| CliError::Input(e.to_string()))?;
    if args.theta.is_some() && !matches!(scene.robot(), Robot::Polygon(_)) {
        return Err(CliError::Input(format!(
            "{}: --theta fixes the heading of a polygon robot (SE2 scenes); this scene's robot has none",
            scene.source()
        )));
    }
    let svg = match (scene.robot(), scene.workspace()) {
        (Robot::Chain(c), _) if c.joint_count() == 2 => {
            let limits = (scene.kind() == SpaceKind::Rn)
                .then(|| (scene.bounds_min().to_vec(), scene.bounds_max().to_vec()));
            let view = ChainView::new(c, limits);
            let start = [scene.start()[0], scene.start()[1]];
            let goal = [scene.goal()[0], scene.goal()[1]];
            let graph = PlannerGraph::default();
            let mut left =
                Svg::with_header(SceneView::<TorusSpace<2>>::view_box(&view), 560.0, 28.0);
            left.caption(&format!("{}: workspace", scene.name()), 15.0);
            SceneView::<TorusSpace<2>>::draw_background(&view, &mut left);
            SceneView::<TorusSpace<2>>::draw_robot(
                &view,
                &start,
                &mut left,
                &Style::fill("#1a9850").with_opacity(0.8),
            );
            SceneView::<TorusSpace<2>>::draw_robot(
                &view,
                &goal,
                &mut left,
                &Style::fill("#d73027").with_opacity(0.8),
            );
            let right = if scene.kind() == SpaceKind::Tn {
                let picture = PlanPicture {
                    space: &TorusSpace::<2>,
                    graph: &graph,
                    path: None,
                    simplified: None,
                    start: &start,
                    goal: Some(&goal),
                    title: String::new(),
                };
                view.cspace_panel(&picture, |q| *q)
            } else {
                let space = RealVectorSpace::new(start, goal)
                    .unwrap_or_else(|_| RealVectorSpace::new([-3.2; 2], [3.2; 2]).unwrap());
                let picture = PlanPicture {
                    space: &space,
                    graph: &graph,
                    path: None,
                    simplified: None,
                    start: &start,
                    goal: Some(&goal),
                    title: String::new(),
                };
                view.cspace_panel(&picture, |q| *q)
            };
            side_by_side(vec![left, right], 16.0)
        }
        (Robot::Polygon(robot), Workspace::Planar(world)) => {
            let theta = args.theta.unwrap_or(scene.start()[2]);
            let shape = robot.polygon.transformed(&pose2(0.0, 0.0, theta));
            let bounds = Aabb2::new(
                Vec2::new(scene.bounds_min()[0], scene.bounds_min()[1]),
                Vec2::new(scene.bounds_max()[0], scene.bounds_max()[1]),
            );
            let mut left = Svg::with_header(bounds, 560.0, 28.0);
            left.caption(&format!("{}: workspace", scene.name()), 15.0);
            draw_world2(&mut left, world);
            let start = Vec2::new(scene.start()[0], scene.start()[1]);
            left.polygon(
                shape.transformed(&pose2(start.x, start.y, 0.0)).vertices(),
                &Style::fill("#1a9850").with_opacity(0.8),
            );
            let mut right = Svg::with_header(bounds, 560.0, 28.0);
            right.caption(
                &format!("C-obstacles O ⊕ (−A) at θ = {theta:.3} (exact Minkowski sums)"),
                15.0,
            );
            right.rect(bounds, &Style::fill_stroke("#fbfbf8", "#999999", 1.0));
            for o in world.obstacles() {
                let ob = o.shape.to_polygon_approx(48);
                let pieces = translating_cobstacle(&shape, &ob)
                    .map_err(|e| CliError::Input(format!("{}: {e}", scene.source())))?;
                for p in pieces {
                    right.polygon(p.vertices(), &Style::fill("#8c96a3").with_opacity(0.9));
                }
            }
            draw_world2(&mut right, world);
            right.dot(start, 5.0, &Style::fill_stroke("#1a9850", "#222222", 1.0));
            right.dot(
                Vec2::new(scene.goal()[0], scene.goal()[1]),
                5.0,
                &Style::fill_stroke("#d73027", "#222222", 1.0),
            );
            side_by_side(vec![left, right], 16.0)
        }
        (Robot::Disc(d), Workspace::Planar(world)) => {
            let view = DiscView::disc(d, scene.bounds_min(), scene.bounds_max());
            let mut left = Svg::with_header(view.bounds, 560.0, 28.0);
            left.caption(&format!("{}: workspace", scene.name()), 15.0);
            SceneView::<RealVectorSpace<2>>::draw_background(&view, &mut left);
            let start = [scene.start()[0], scene.start()[1]];
            SceneView::<RealVectorSpace<2>>::draw_robot(
                &view,
                &start,
                &mut left,
                &Style::fill("#1a9850").with_opacity(0.8),
            );
            let mut right = Svg::with_header(view.bounds, 560.0, 28.0);
            right.caption(
                &format!(
                    "C-space of a disc of radius {}: obstacles grown by it",
                    d.radius
                ),
                15.0,
            );
            right.rect(view.bounds, &Style::fill_stroke("#fbfbf8", "#999999", 1.0));
            let disc = Polygon::new(
                (0..48)
                    .map(|i| {
                        let a = i as Real * std::f64::consts::TAU / 48.0;
                        Vec2::new(a.cos(), a.sin()) * d.radius / (std::f64::consts::PI / 48.0).cos()
                    })
                    .collect(),
            );
            for o in world.obstacles() {
                match &o.shape {
                    Shape2::Circle { center, radius } => {
                        right.circle(*center, radius + d.radius, &Style::fill("#8c96a3"))
                    }
                    other => {
                        let pieces =
                            translating_cobstacle(&disc, &other.to_polygon().expect("a polygon"))
                                .map_err(|e| CliError::Input(format!("{}: {e}", scene.source())))?;
                        for p in pieces {
                            right.polygon(p.vertices(), &Style::fill("#8c96a3"));
                        }
                    }
                }
            }
            draw_world2(&mut right, world);
            right.dot(
                Vec2::from(start),
                5.0,
                &Style::fill_stroke("#1a9850", "#222222", 1.0),
            );
            right.dot(
                Vec2::new(scene.goal()[0], scene.goal()[1]),
                5.0,
                &Style::fill_stroke("#d73027", "#222222", 1.0),
            );
            side_by_side(vec![left, right], 16.0)
        }
        _ => {
            return Err(CliError::Input(format!(
                "{}: piano cspace draws 2-joint chains, polygon robots (SE2) and point or disc robots (R2); this scene has a {:?} space",
                scene.source(),
                scene.kind()
            )));
        }
    };
    write_text(&args.svg, &svg)?;
    println!("picture written to {}", args.svg.display());
    Ok(Outcome::Success)
}
