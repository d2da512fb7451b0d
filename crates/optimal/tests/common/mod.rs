//! Shared helpers of the integration tests: fixture scenes and their certified optima.

#![allow(dead_code)]

use piano_collision::scene::Scene;
use piano_optimal::certify::{Certificate, PlanarWorld, certify};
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
    scene
        .planar_world()
        .unwrap_or_else(|| panic!("{}: not a point or disc robot in R2", scene.source()))
}

/// The certified optimum of an R2 fixture scene.
pub fn optimum(scene: &Scene) -> Certificate {
    certify(&planar_world(scene), 64).unwrap_or_else(|e| panic!("{}: {e}", scene.source()))
}
