//! Constructors for rigid poses.

use crate::{Pose2, Pose3, Quat, Real, Rot2, Vec2, Vec3};

/// The planar pose at `(x, y)` with heading `theta` (radians, counter-clockwise).
///
/// # Example
/// ```
/// use piano_geom::{pose2, Vec2};
/// let p = pose2(1.0, 2.0, std::f64::consts::FRAC_PI_2);
/// let moved = p.transform_point(Vec2::X);
/// assert!((moved - Vec2::new(1.0, 3.0)).length() < 1e-12);
/// ```
#[inline]
pub fn pose2(x: Real, y: Real, theta: Real) -> Pose2 {
    Pose2::from_parts(Vec2::new(x, y), Rot2::new(theta))
}

/// The spatial pose at `position` with orientation `rotation` (normalised here).
#[inline]
pub fn pose3(position: Vec3, rotation: Quat) -> Pose3 {
    Pose3::from_parts(position, rotation.normalize())
}
