//! # piano-collision — scenes, robots and state validity
//!
//! Where piano-cspace says what a configuration *is*, this crate says whether it
//! *collides*. A [`World2`] or [`World3`] holds the obstacles of a scene behind a
//! bounding-volume hierarchy; a robot model ([`robot`]) turns a configuration into
//! placed geometry and asks the world whether it touches anything. Every robot model is a
//! [`StateValidityChecker`] for its configuration space, so planners from
//! piano-sampling use it without knowing about geometry; motions are validated by
//! [`SpaceInformation`] (OMPL's discrete motion validation, re-exported here).
//!
//! ## The key decision: parry underneath, piano's shapes on top
//!
//! The geometric queries (GJK/EPA, SAT, BVH traversal) are parry's; re-implementing them
//! would only add bugs. The scene keeps piano's own description of every obstacle
//! ([`Shape2`], [`Shape3`]) next to the parry shape, so pictures, exact reference checks
//! and C-space constructions see the same geometry the checker uses, and the poses are
//! glam types, exactly what parry takes, so the inner loop converts nothing.
//!
//! Scene files are JSON; [`scene`] reads them (and the meshes they name) and reports
//! mistakes with the file, the field and, where the JSON itself is broken, the line.
//!
//! ## Example
//!
//! ```
//! use piano_collision::{World2, Shape2, robot::DiscRobot};
//! use piano_cspace::validity::StateValidityChecker;
//! use piano_geom::Vec2;
//! use std::sync::Arc;
//!
//! let world = Arc::new(World2::new(vec![
//!     Shape2::Circle { center: Vec2::new(5.0, 5.0), radius: 1.0 },
//! ]).unwrap());
//! let robot = DiscRobot::new(world, 0.5);
//! assert!(!robot.is_valid(&[5.0, 6.4]));  // 1.4 from the centre < 1.5
//! assert!(robot.is_valid(&[5.0, 6.6]));
//! ```

pub mod mesh;
pub mod mesh_bvh;
pub mod omplapp;
pub mod omplapp_gen;
pub mod omplapp_mesh;
pub mod robot;
pub mod scene;
mod world2;
mod world3;

pub use mesh::TriangleMesh;
pub use piano_cspace::validity::{
    MotionCheck, SpaceInformation, StateValidityChecker, ValidityCounts,
};
pub use world2::{Obstacle2, Shape2, World2, polygon_shape};
pub use world3::{Obstacle3, Shape3, World3};

/// The largest input file the loaders read (scenes, cfgs, `problems.json`, meshes): 256
/// MiB. Reading stops there, so a path such as `/dev/zero` or a runaway file is an error
/// instead of unbounded memory; OMPL.app's largest mesh is a few MB.
pub const MAX_INPUT_BYTES: u64 = 256 << 20;

/// Reads at most [`MAX_INPUT_BYTES`] of a file; a longer file is an error
/// (`InvalidData`, naming the limit).
pub fn read_input(path: &std::path::Path) -> std::io::Result<Vec<u8>> {
    use std::io::Read as _;
    let file = std::fs::File::open(path)?;
    // A regular file says its size up front; devices and pipes are read up to the limit.
    let too_long = || {
        std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            format!(
                "longer than {} MiB, the largest input piano reads",
                MAX_INPUT_BYTES >> 20
            ),
        )
    };
    if file.metadata()?.len() > MAX_INPUT_BYTES {
        return Err(too_long());
    }
    let mut bytes = Vec::new();
    file.take(MAX_INPUT_BYTES + 1).read_to_end(&mut bytes)?;
    if bytes.len() as u64 > MAX_INPUT_BYTES {
        return Err(too_long());
    }
    Ok(bytes)
}

/// [`read_input`] as UTF-8 text.
pub fn read_input_text(path: &std::path::Path) -> std::io::Result<String> {
    String::from_utf8(read_input(path)?).map_err(|_| {
        std::io::Error::new(
            std::io::ErrorKind::InvalidData,
            "stream did not contain valid UTF-8",
        )
    })
}

/// What can go wrong building worlds and robots.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CollisionError {
    /// Invalid geometry (a non-simple polygon, a negative radius, a broken mesh).
    #[error("{0}")]
    Geometry(String),
    /// A file could not be read or parsed.
    #[error("{path}: {message}")]
    File {
        /// The file.
        path: String,
        /// What is wrong.
        message: String,
    },
}
