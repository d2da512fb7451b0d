//! The planar serial arm: forward kinematics and its configuration space.
//!
//! A chain of `n` links hinged at revolute joints. Joint `i`'s angle is measured
//! relative to link `i − 1` (link 0 relative to the world's +x axis), so the
//! configuration space of an arm with unlimited joints is the torus Tⁿ. This module
//! gives the kinematics, shared with `piano-collision`'s chain robot, and the picture the
//! course draws of it: the C-space of a 2-link arm among polygons, rasterised over
//! `(θ₁, θ₂)`.
//!
//! # Example
//! ```
//! use piano_cspace::arm::PlanarArm;
//! use piano_geom::Vec2;
//!
//! let arm = PlanarArm::new(Vec2::ZERO, vec![1.0, 1.0]);
//! let joints = arm.joint_positions(&[std::f64::consts::FRAC_PI_2, -std::f64::consts::FRAC_PI_2]);
//! // Up one unit, then right one unit.
//! assert!((joints[2] - Vec2::new(1.0, 1.0)).length() < 1e-12);
//! ```

use piano_geom::{PI, Polygon, Pose2, Real, Segment2, TAU, Vec2, pose2};

/// A planar chain of rigid links hinged at revolute joints.
#[derive(Clone, Debug, PartialEq)]
pub struct PlanarArm {
    /// Where the first joint sits in the world.
    pub base: Vec2,
    /// The length of each link.
    pub link_lengths: Vec<Real>,
}

impl PlanarArm {
    /// An arm with its first joint at `base` and these link lengths.
    pub fn new(base: Vec2, link_lengths: Vec<Real>) -> Self {
        Self { base, link_lengths }
    }

    /// Number of joints (= links).
    pub fn joint_count(&self) -> usize {
        self.link_lengths.len()
    }

    /// The world pose of each link's frame: origin at the link's joint, +x along the link.
    ///
    /// Uses the first `joint_count()` entries of `angles`.
    pub fn link_poses(&self, angles: &[Real]) -> Vec<Pose2> {
        let mut out = Vec::with_capacity(self.link_lengths.len());
        let mut heading = 0.0;
        let mut at = self.base;
        for (i, &len) in self.link_lengths.iter().enumerate() {
            heading += angles[i];
            out.push(pose2(at.x, at.y, heading));
            at += Vec2::new(heading.cos(), heading.sin()) * len;
        }
        out
    }

    /// The joint positions, base first, tip last (`joint_count() + 1` points).
    pub fn joint_positions(&self, angles: &[Real]) -> Vec<Vec2> {
        let mut out = Vec::with_capacity(self.link_lengths.len() + 1);
        let mut heading = 0.0;
        let mut at = self.base;
        out.push(at);
        for (i, &len) in self.link_lengths.iter().enumerate() {
            heading += angles[i];
            at += Vec2::new(heading.cos(), heading.sin()) * len;
            out.push(at);
        }
        out
    }

    /// The links as segments (the arm's skeleton).
    pub fn link_segments(&self, angles: &[Real]) -> Vec<Segment2> {
        let p = self.joint_positions(angles);
        p.windows(2).map(|w| Segment2::new(w[0], w[1])).collect()
    }

    /// Whether the skeleton (links as segments) touches any of the polygons. Exact.
    pub fn skeleton_collides(&self, angles: &[Real], obstacles: &[Polygon]) -> bool {
        self.link_segments(angles).iter().any(|s| {
            obstacles
                .iter()
                .any(|o| o.contains(s.a) || o.edges().any(|e| e.intersects(s)))
        })
    }
}

/// A boolean raster of a 2D configuration space over `[-π, π)²` (torus coordinates).
#[derive(Clone, Debug, PartialEq)]
pub struct CSpaceRaster {
    /// Cells per axis.
    pub resolution: usize,
    /// `blocked[j * resolution + i]`: whether the cell centred at `(θ₁ᵢ, θ₂ⱼ)` collides.
    pub blocked: Vec<bool>,
}

impl CSpaceRaster {
    /// The angle at the centre of cell `i` along an axis.
    pub fn cell_angle(&self, i: usize) -> Real {
        -PI + (i as Real + 0.5) * TAU / self.resolution as Real
    }

    /// Whether cell `(i, j)` is blocked.
    pub fn is_blocked(&self, i: usize, j: usize) -> bool {
        self.blocked[j * self.resolution + i]
    }

    /// The fraction of blocked cells.
    pub fn blocked_fraction(&self) -> Real {
        self.blocked.iter().filter(|&&b| b).count() as Real / self.blocked.len().max(1) as Real
    }
}

/// Rasterises the C-space of a 2-joint configuration space: cell `(i, j)` is blocked when
/// `collides([θ₁ᵢ, θ₂ⱼ])` holds at its centre.
pub fn rasterize_2d(
    resolution: usize,
    mut collides: impl FnMut([Real; 2]) -> bool,
) -> CSpaceRaster {
    let mut r = CSpaceRaster {
        resolution,
        blocked: vec![false; resolution * resolution],
    };
    for j in 0..resolution {
        for i in 0..resolution {
            let q = [r.cell_angle(i), r.cell_angle(j)];
            r.blocked[j * resolution + i] = collides(q);
        }
    }
    r
}

/// The C-space of a 2-link arm's skeleton among polygons.
pub fn arm_cspace_raster(
    arm: &PlanarArm,
    obstacles: &[Polygon],
    resolution: usize,
) -> CSpaceRaster {
    rasterize_2d(resolution, |q| arm.skeleton_collides(&q, obstacles))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fk_of_straight_arm() {
        let arm = PlanarArm::new(Vec2::new(1.0, 1.0), vec![2.0, 1.0, 0.5]);
        let p = arm.joint_positions(&[0.0, 0.0, 0.0]);
        assert_eq!(p.last().copied(), Some(Vec2::new(4.5, 1.0)));
        let poses = arm.link_poses(&[PI / 2.0, 0.0, 0.0]);
        assert!((poses[2].translation - Vec2::new(1.0, 4.0)).length() < 1e-12);
    }

    #[test]
    fn raster_of_wall_blocks_a_band() {
        // A wall to the right at distance 1.5 from the base blocks the configurations
        // whose first link points at it (for a reach of 2).
        let arm = PlanarArm::new(Vec2::ZERO, vec![1.0, 1.0]);
        let wall = Polygon::rectangle(Vec2::new(1.5, -0.25), Vec2::new(3.0, 0.25));
        let r = arm_cspace_raster(&arm, std::slice::from_ref(&wall), 64);
        let frac = r.blocked_fraction();
        assert!(frac > 0.0 && frac < 0.5, "{frac}");
        // Straight out at θ = 0 reaches x = 2: blocked. Folded back (θ₂ = π): free.
        let cell = |a: Real| ((a + PI) / TAU * 64.0) as usize;
        assert!(r.is_blocked(cell(0.0), cell(0.0)));
        assert!(!r.is_blocked(cell(PI / 2.0), cell(0.0)));
        assert!(arm.skeleton_collides(&[0.0, 0.0], std::slice::from_ref(&wall)));
        assert!(!arm.skeleton_collides(&[0.0, PI * 0.99], &[wall]));
    }
}
