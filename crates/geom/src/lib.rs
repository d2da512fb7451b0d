//! # piano-geom — the geometry core every piano crate shares
//!
//! Points, vectors, rigid poses, segments, polygons, axis-aligned boxes and the
//! predicates built on them. Nothing here knows about obstacles, planners or files:
//! this crate is the vocabulary, and it depends on no other piano crate.
//!
//! ## Why the math types are glam's
//!
//! piano checks collisions with parry, and parry (from 0.26 on) is built on glam
//! through `glamx`. [`Vec2`], [`Vec3`], [`Quat`], [`Pose2`] and [`Pose3`] are exactly the
//! types parry's `f64` crates take, so the collision inner loop hands poses to parry
//! without a conversion. n-dimensional linear algebra (covariances, Jacobians) uses
//! nalgebra where it is needed, outside this crate.
//!
//! ## Tolerance policy
//!
//! * **Predicates are exact.** [`orient2d`] (and everything that decides a sign from it:
//!   [`Segment2::intersects`], [`Polygon::contains`], [`Polygon::is_convex`], …) uses
//!   Shewchuk's adaptive-precision orientation test, so a decision such as "these three
//!   points are collinear" or "this point is on that edge" is never a rounding accident.
//! * **Constructions are floating point.** Intersection points, distances, areas and
//!   hulls are computed in `f64` and carry the usual rounding error.
//! * **Comparisons of constructed values** (for example "is this distance zero") use
//!   [`EPSILON`] = 1e-9, relative to 1 (scene units are metres or similar, with
//!   coordinates up to about 1e4), documented at each function that uses it.
//!
//! ## Example
//!
//! ```
//! use piano_geom::{Polygon, Segment2, Vec2, PointLocation};
//!
//! let square = Polygon::new(vec![
//!     Vec2::new(0.0, 0.0), Vec2::new(2.0, 0.0), Vec2::new(2.0, 2.0), Vec2::new(0.0, 2.0),
//! ]);
//! assert!((square.area() - 4.0).abs() < 1e-12);
//! assert!(square.is_convex());
//! assert_eq!(square.locate(Vec2::new(1.0, 1.0)), PointLocation::Inside);
//! assert_eq!(square.locate(Vec2::new(2.0, 1.0)), PointLocation::OnBoundary);
//!
//! let diagonal = Segment2::new(Vec2::new(-1.0, -1.0), Vec2::new(3.0, 3.0));
//! assert!(diagonal.intersects(&Segment2::new(Vec2::new(0.0, 2.0), Vec2::new(2.0, 0.0))));
//! ```

mod aabb;
mod angle;
pub mod heap;
mod polygon;
mod pose;
mod predicates;
mod segment;
pub mod svg;
mod triangle;

pub use aabb::{Aabb2, Aabb3};
pub use angle::{angle_difference, wrap_angle};
pub use polygon::{Orientation, PointLocation, Polygon, PolygonError, convex_hull};
pub use pose::{pose2, pose3};
pub use predicates::{Turn, orient2d, turn};
pub use segment::{Segment2, SegmentIntersection, point_segment_distance3};
pub use triangle::{
    PreparedTriangle, Triangle3, prepared_triangles_intersect, triangles_intersect,
};

/// The scalar type of all of piano's geometry.
pub type Real = f64;
/// A 2D point or vector (glam's `DVec2`, as parry2d-f64 uses it).
pub type Vec2 = glam::DVec2;
/// A 3D point or vector (glam's `DVec3`, as parry3d-f64 uses it).
pub type Vec3 = glam::DVec3;
/// A unit quaternion for 3D rotations (glam's `DQuat`; parry's `Rot3`).
pub type Quat = glam::DQuat;
/// A 2D rotation stored as a unit complex number (parry2d-f64's `Rot2`).
pub type Rot2 = glamx::DRot2;
/// A rigid transform in the plane: rotation then translation (parry2d-f64's `Pose`).
pub type Pose2 = glamx::DPose2;
/// A rigid transform in space: rotation then translation (parry3d-f64's `Pose`).
pub type Pose3 = glamx::DPose3;
/// A 3x3 matrix (glam's `DMat3`).
pub type Mat3 = glam::DMat3;

/// Tolerance for comparing constructed values (distances, areas) with zero; see the
/// crate documentation for the policy.
pub const EPSILON: Real = 1e-9;

/// π, re-exported for convenience.
pub const PI: Real = std::f64::consts::PI;
/// 2π.
pub const TAU: Real = std::f64::consts::TAU;
