//! Shared helpers of the integration tests: fixture scenes and their certified optima.

#![allow(dead_code)]

use piano_collision::Shape2;
use piano_collision::scene::{Robot, Scene, Workspace};
use piano_geom::{Aabb2, Vec2};
use piano_optimal::certify::{Certificate, PlanarObstacle, PlanarWorld, certify};
use std::path::PathBuf;

/// The repository's fixtures folder.
pub fn fixtures() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../fixtures")
}

/// A scene of `fixtures/<rel>`.
pub fn scene(rel: &str) -> Scene {
    Scene::load(&fixtures().join(rel)).unwrap_or_else(|e| panic!("{rel}: {e}"))
}

/// The planar world of an R2 scene (point or disc robot), as the certifier wants it.
pub fn planar_world(scene: &Scene) -> PlanarWorld {
    let radius = match &scene.robot {
        Robot::Point(_) => 0.0,
        Robot::Disc(d) => d.radius,
        _ => panic!("{}: not a point or disc robot", scene.source),
    };
    let Workspace::Planar(w) = &scene.workspace else {
        panic!("{}: not planar", scene.source)
    };
    let obstacles = w
        .obstacles()
        .iter()
        .map(|o| match &o.shape {
            Shape2::Circle { center, radius } => PlanarObstacle::Circle {
                center: *center,
                radius: *radius,
            },
            s => PlanarObstacle::Polygon(s.to_polygon().expect("a polygonal shape")),
        })
        .collect();
    let v = |c: &[f64]| Vec2::new(c[0], c[1]);
    PlanarWorld {
        obstacles,
        bounds: Some(Aabb2::new(v(&scene.bounds_min), v(&scene.bounds_max))),
        radius,
        start: v(&scene.start),
        goal: v(&scene.goal),
    }
}

/// The certified optimum of an R2 fixture scene.
pub fn optimum(scene: &Scene) -> Certificate {
    certify(&planar_world(scene), 64).unwrap_or_else(|e| panic!("{}: {e}", scene.source))
}
