//! `piano demo`: the Piano Mover's Problem itself — move a grand piano's outline around
//! a corner of a corridor — solved with RRT-Connect, and a picture of it.

use crate::{CliError, Outcome};
use piano_collision::scene::Scene;
use std::path::PathBuf;

/// The bundled default problem (also in fixtures/scenes/piano_movers.scene.json).
pub const DEMO_SCENE: &str = include_str!("../../../../fixtures/scenes/piano_movers.scene.json");

/// Arguments of `piano demo`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Where to write the picture (by default `piano-demo.svg` in the current folder;
    /// the command says where it wrote it).
    #[arg(long, value_name = "FILE", default_value = "piano-demo.svg")]
    pub svg: PathBuf,
    /// Seed of the random generator.
    #[arg(long, default_value_t = 1)]
    pub seed: u64,
    /// Print one JSON object instead of text.
    #[arg(long)]
    pub json: bool,
}

/// Runs `piano demo`.
pub fn run(args: Args) -> Result<Outcome, CliError> {
    let scene = Scene::parse(DEMO_SCENE, "piano_movers.scene.json (bundled)", None)
        .map_err(|e| CliError::Input(e.to_string()))?;
    let plan = super::plan::Args {
        scene: PathBuf::from("piano_movers.scene.json"),
        planner: "rrt-connect".into(),
        list_params: false,
        time: Some(30.0),
        iterations: Some(200_000),
        seed: args.seed,
        json: args.json,
        svg: Some(args.svg.clone()),
        html: None,
        animate: None,
        goal_tolerance: None,
        params: vec![],
        sampler: None,
        bias: None,
        simplify: false,
        problem: None,
        robot_urdf: None,
        robot_srdf: None,
        robot_centre: None,
    };
    super::plan::plan_scene(&scene, &plan)
}
