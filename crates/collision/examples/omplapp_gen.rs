//! Writes piano's generated OMPL.app-style problems (`piano_collision::omplapp_gen`) into
//! a folder: a `.cfg`, a robot mesh and an environment mesh each, which OMPL.app (or the
//! OMPL harness) and `piano plan` both read.
//!
//! `cargo run -p piano-collision --example omplapp_gen -- DIR` writes the standard set
//! (walls and clutter, SE(2) and SE(3), seeds 1 and 2); `-- DIR walls se3 7` writes one.

use piano_collision::omplapp::OmplSpace;
use piano_collision::omplapp_gen::{GeneratorSpec, Layout, standard_set};
use std::process::ExitCode;

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let specs = match args.as_slice() {
        [_] => standard_set(),
        [_, layout, space, seed] => {
            let layout = match layout.as_str() {
                "walls" => Layout::Walls,
                "clutter" => Layout::Clutter,
                other => return fail(&format!("layout {other:?}: expected walls or clutter")),
            };
            let space = match space.as_str() {
                "se2" => OmplSpace::SE2,
                "se3" => OmplSpace::SE3,
                other => return fail(&format!("space {other:?}: expected se2 or se3")),
            };
            let Ok(seed) = seed.parse() else {
                return fail(&format!("seed {seed:?}: expected a whole number"));
            };
            vec![GeneratorSpec {
                layout,
                space,
                seed,
            }]
        }
        _ => return fail("usage: omplapp_gen DIR [walls|clutter se2|se3 SEED]"),
    };
    let dir = std::path::Path::new(&args[0]);
    for spec in specs {
        match spec.generate().write(dir) {
            Ok(cfg) => println!("{}", cfg.display()),
            Err(e) => return fail(&e.to_string()),
        }
    }
    ExitCode::SUCCESS
}

fn fail(message: &str) -> ExitCode {
    eprintln!("omplapp_gen: {message}");
    ExitCode::from(2)
}
