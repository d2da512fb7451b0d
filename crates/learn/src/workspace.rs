//! The workspace description stored with each experience: one axis-aligned box per
//! obstacle (its world bounding box), and the local primitives built from it.
//!
//! A *local primitive* (SPARK, Chamzas et al. 2021) is a small piece of the workspace that
//! recurs across scenes; here, as in SPARK's pair primitives, it is a pair of obstacles,
//! described by the two boxes' centres and half sizes in a frame given by
//! [`PrimitiveFrame`]. The feature lists the two boxes in lexicographic order, so that
//! the pair's feature does not depend on the order of the obstacles in the scene file.
//!
//! # Which frame, and why
//! MotionBenchMaker turns each scene by up to ±1.57 rad about the robot's vertical axis
//! (and moves it by ±0.1 m). A pair described in the world frame then matches a stored
//! pair only when the two scenes happen to be turned alike. The arm's base does not
//! turn with the scene, so the frame that transfers is the pair's own azimuth about the
//! base ([`PrimitiveFrame::BaseYaw`]): turn the world by −φ, where φ is the direction of
//! the pair's midpoint seen from the base, and describe the boxes there. Two pairs that
//! differ by a turn about the base then have the same feature. What the robot did near
//! a pair transfers the same way: turning the scene by θ about the base and the arm's
//! first joint (a revolute joint about the same axis) by θ leaves every distance between
//! the arm and the scene unchanged, so a stored configuration is kept relative to the
//! pair (first joint minus φ) and mapped back through the new pair's φ.

use piano_arm::{Environment, Obstacle};
use serde::{Deserialize, Serialize};

/// An obstacle's world axis-aligned bounding box, and, for arm obstacles, its own
/// orientation (so that its bounds in a turned frame are tight).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct WorkspaceBox {
    /// Centre (metres; z = 0 for planar scenes).
    pub center: [f64; 3],
    /// Half sizes along x, y, z.
    pub half: [f64; 3],
    /// The obstacle's own box: its axes and half sizes along them. Absent for planar
    /// rectangles and in files written before it existed: the box is then its own
    /// world bounds.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub oriented: Option<OrientedBox>,
}

/// A box in its own axes.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct OrientedBox {
    /// The box's axes in the world, as the rows of this array (unit vectors).
    pub axes: [[f64; 3]; 3],
    /// Half sizes along the axes.
    pub half: [f64; 3],
}

/// The frame a pair primitive is described in, and how configurations relate to it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum PrimitiveFrame {
    /// The world frame; configurations as they are. Right for a robot in a workspace
    /// that does not move between problems (the planar family).
    World,
    /// The frame turned by the pair's azimuth φ about the vertical axis through `base`
    /// (the robot's base, world x and y); joint `joint` is a revolute joint about that
    /// axis, and configurations are stored with φ subtracted from it.
    BaseYaw {
        /// The base's world x and y.
        base: [f64; 2],
        /// The index of the joint that turns the arm about the base's vertical axis.
        joint: usize,
    },
}

/// The length of a pair primitive's feature vector: two boxes of 6 numbers each.
pub const FEATURE_LEN: usize = 12;

impl WorkspaceBox {
    /// The box from its lower and upper corners.
    pub fn from_corners(lo: [f64; 3], hi: [f64; 3]) -> Self {
        let c = |k: usize| 0.5 * (lo[k] + hi[k]);
        let h = |k: usize| 0.5 * (hi[k] - lo[k]).abs();
        Self {
            center: [c(0), c(1), c(2)],
            half: [h(0), h(1), h(2)],
            oriented: None,
        }
    }

    /// The world bounding box of an arm obstacle.
    pub fn of_obstacle(o: &Obstacle) -> Self {
        use glam::{DMat3, DVec3};
        let (c, r, h) = match *o {
            Obstacle::Sphere { center, radius } => (center, DMat3::IDENTITY, DVec3::splat(radius)),
            Obstacle::Cuboid {
                center,
                rotation,
                half_extents,
            } => (center, rotation, half_extents),
            Obstacle::Capsule { a, b, radius } => {
                // Its own box: the axis as the third direction.
                let d = b - a;
                let len = d.length();
                let z = if len > 0.0 { d / len } else { DVec3::Z };
                let x = z.any_orthonormal_vector();
                let rotation = DMat3::from_cols(x, z.cross(x), z);
                (
                    (a + b) * 0.5,
                    rotation,
                    DVec3::new(radius, radius, 0.5 * len + radius),
                )
            }
            Obstacle::Cylinder {
                center,
                rotation,
                radius,
                half_length,
            } => (center, rotation, DVec3::new(radius, radius, half_length)),
        };
        let oriented = OrientedBox {
            axes: [
                r.x_axis.to_array(),
                r.y_axis.to_array(),
                r.z_axis.to_array(),
            ],
            half: h.to_array(),
        };
        Self {
            center: c.to_array(),
            half: oriented.bounds_in(DMat3::IDENTITY),
            oriented: Some(oriented),
        }
    }

    /// The box seen from a frame turned by `phi` about the vertical axis through
    /// `base`: its centre in that frame and its bounds along the frame's axes (tight
    /// when the box's own orientation is known, else the bounds of its world bounds).
    pub fn turned(&self, base: [f64; 2], phi: f64) -> WorkspaceBox {
        use glam::{DMat3, DVec3};
        let to_frame = DMat3::from_rotation_z(-phi);
        let [x, y, z] = self.center;
        let c = to_frame * DVec3::new(x - base[0], y - base[1], z);
        let own = self.oriented.unwrap_or(OrientedBox {
            axes: [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]],
            half: self.half,
        });
        WorkspaceBox {
            center: c.to_array(),
            half: own.bounds_in(to_frame),
            oriented: None,
        }
    }

    /// The six numbers of the box: centre, then half sizes.
    pub fn feature(&self) -> [f64; 6] {
        let [x, y, z] = self.center;
        let [a, b, c] = self.half;
        [x, y, z, a, b, c]
    }
}

impl OrientedBox {
    /// The half sizes, along the axes of the frame that `to_frame` maps world vectors
    /// into, of the box's bounds in that frame: |M R| h.
    pub fn bounds_in(&self, to_frame: glam::DMat3) -> [f64; 3] {
        use glam::{DMat3, DVec3};
        let r = DMat3::from_cols(
            DVec3::from_array(self.axes[0]),
            DVec3::from_array(self.axes[1]),
            DVec3::from_array(self.axes[2]),
        );
        let m = to_frame * r;
        let a = DMat3::from_cols(m.x_axis.abs(), m.y_axis.abs(), m.z_axis.abs());
        (a * DVec3::from_array(self.half)).to_array()
    }
}

impl PrimitiveFrame {
    /// The frame's angle for the pair `a`, `b`: 0 in the world frame, else the
    /// azimuth of the pair's midpoint about the base (0 when the midpoint is on the
    /// base's axis).
    pub fn angle(&self, a: &WorkspaceBox, b: &WorkspaceBox) -> f64 {
        match *self {
            PrimitiveFrame::World => 0.0,
            PrimitiveFrame::BaseYaw { base, .. } => {
                let x = 0.5 * (a.center[0] + b.center[0]) - base[0];
                let y = 0.5 * (a.center[1] + b.center[1]) - base[1];
                if x == 0.0 && y == 0.0 {
                    0.0
                } else {
                    y.atan2(x)
                }
            }
        }
    }

    /// The feature of the pair `a`, `b` in this frame, and the frame's angle.
    pub fn pair(&self, a: &WorkspaceBox, b: &WorkspaceBox) -> ([f64; FEATURE_LEN], f64) {
        match *self {
            PrimitiveFrame::World => (pair_feature(a, b), 0.0),
            PrimitiveFrame::BaseYaw { base, .. } => {
                let phi = self.angle(a, b);
                (
                    pair_feature(&a.turned(base, phi), &b.turned(base, phi)),
                    phi,
                )
            }
        }
    }

    /// A configuration seen near a pair whose frame angle is `phi`, relative to the
    /// pair (the base joint minus `phi`).
    pub fn to_pair(&self, q: &mut [f64], phi: f64) {
        if let PrimitiveFrame::BaseYaw { joint, .. } = *self
            && let Some(x) = q.get_mut(joint)
        {
            *x -= phi;
        }
    }

    /// The inverse of [`PrimitiveFrame::to_pair`] for a pair of angle `phi`: of the
    /// base joint values equal modulo 2π, the one within `[low, high]` if any.
    pub fn from_pair(&self, q: &mut [f64], phi: f64, low: f64, high: f64) {
        use std::f64::consts::TAU;
        if let PrimitiveFrame::BaseYaw { joint, .. } = *self
            && let Some(x) = q.get_mut(joint)
        {
            let v = *x + phi;
            *x = [v, v - TAU, v + TAU]
                .into_iter()
                .find(|t| (low..=high).contains(t))
                .unwrap_or(v);
        }
    }
}

/// The boxes of an arm scene, in the environment's obstacle order.
pub fn arm_workspace(env: &Environment) -> Vec<WorkspaceBox> {
    env.obstacles
        .iter()
        .map(WorkspaceBox::of_obstacle)
        .collect()
}

/// The feature of the pair primitive made of boxes `a` and `b` (order-independent).
pub fn pair_feature(a: &WorkspaceBox, b: &WorkspaceBox) -> [f64; FEATURE_LEN] {
    let (fa, fb) = (a.feature(), b.feature());
    let (first, second) = if fa.partial_cmp(&fb) == Some(std::cmp::Ordering::Greater) {
        (fb, fa)
    } else {
        (fa, fb)
    };
    let mut out = [0.0; FEATURE_LEN];
    out[..6].copy_from_slice(&first);
    out[6..].copy_from_slice(&second);
    out
}

/// Euclidean distance between two feature vectors.
pub fn feature_distance(a: &[f64], b: &[f64]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y) * (x - y))
        .sum::<f64>()
        .sqrt()
}

/// How different two workspaces are: the mean, over the boxes of `a`, of the distance to
/// the most similar box of `b` (feature distance; infinite when `b` is empty and `a`
/// is not). Used to rank whole experiences.
pub fn workspace_distance(a: &[WorkspaceBox], b: &[WorkspaceBox]) -> f64 {
    if a.is_empty() {
        return 0.0;
    }
    let total: f64 = a
        .iter()
        .map(|x| {
            b.iter()
                .map(|y| feature_distance(&x.feature(), &y.feature()))
                .fold(f64::INFINITY, f64::min)
        })
        .sum();
    total / a.len() as f64
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::{DMat3, DVec3};

    #[test]
    fn pair_feature_ignores_obstacle_order() {
        let a = WorkspaceBox::from_corners([0.0, 0.0, 0.0], [1.0, 1.0, 0.0]);
        let b = WorkspaceBox::from_corners([2.0, 0.0, 0.0], [3.0, 0.5, 0.0]);
        assert_eq!(pair_feature(&a, &b), pair_feature(&b, &a));
        assert_eq!(pair_feature(&a, &b)[0], 0.5);
    }

    #[test]
    fn rotated_box_bounds_contain_its_corners() {
        let rotation = DMat3::from_rotation_z(0.7) * DMat3::from_rotation_x(0.3);
        let half = DVec3::new(0.3, 0.1, 0.05);
        let o = Obstacle::Cuboid {
            center: DVec3::new(1.0, 2.0, 3.0),
            rotation,
            half_extents: half,
        };
        let b = WorkspaceBox::of_obstacle(&o);
        let mut reached = [0.0f64; 3];
        for sx in [-1.0, 1.0] {
            for sy in [-1.0, 1.0] {
                for sz in [-1.0, 1.0] {
                    let p = rotation * (half * DVec3::new(sx, sy, sz));
                    for k in 0..3 {
                        assert!(p[k].abs() <= b.half[k] + 1e-12);
                        reached[k] = reached[k].max(p[k].abs());
                    }
                }
            }
        }
        // The bounds are tight: some corner reaches each face.
        for (r, h) in reached.iter().zip(&b.half) {
            assert!((r - h).abs() < 1e-12);
        }
    }
}
