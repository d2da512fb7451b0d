//! The workspace description stored with each experience: one axis-aligned box per
//! obstacle (its world bounding box), and the local primitives built from it.
//!
//! A *local primitive* (SPARK, Chamzas et al. 2021) is a small piece of the workspace that
//! recurs across scenes; here, as in SPARK's pair primitives, it is a pair of obstacles,
//! described by the two boxes' centres and half sizes in the world frame (the robot's
//! base is fixed, so where a primitive is matters as much as what it is). The feature
//! lists the two boxes in lexicographic order of their centres, so that the pair's
//! feature does not depend on the order of the obstacles in the scene file.

use piano_arm::{Environment, Obstacle};
use serde::{Deserialize, Serialize};

/// An obstacle's world axis-aligned bounding box.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct WorkspaceBox {
    /// Centre (metres; z = 0 for planar scenes).
    pub center: [f64; 3],
    /// Half sizes along x, y, z.
    pub half: [f64; 3],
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
        }
    }

    /// The world bounding box of an arm obstacle.
    pub fn of_obstacle(o: &Obstacle) -> Self {
        use glam::{DMat3, DVec3};
        let rotated = |r: &DMat3, h: DVec3| {
            // |R| h: the half sizes of the box's world bounding box.
            let a = DMat3::from_cols(r.x_axis.abs(), r.y_axis.abs(), r.z_axis.abs());
            a * h
        };
        let (c, h) = match *o {
            Obstacle::Sphere { center, radius } => (center, DVec3::splat(radius)),
            Obstacle::Cuboid {
                center,
                rotation,
                half_extents,
            } => (center, rotated(&rotation, half_extents)),
            Obstacle::Capsule { a, b, radius } => {
                ((a + b) * 0.5, (a - b).abs() * 0.5 + DVec3::splat(radius))
            }
            Obstacle::Cylinder {
                center,
                rotation,
                radius,
                half_length,
            } => (
                center,
                rotated(&rotation, DVec3::new(radius, radius, half_length)),
            ),
        };
        Self {
            center: c.to_array(),
            half: h.to_array(),
        }
    }

    /// The six numbers of the box: centre, then half sizes.
    pub fn feature(&self) -> [f64; 6] {
        let [x, y, z] = self.center;
        let [a, b, c] = self.half;
        [x, y, z, a, b, c]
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
