//! Robot models: each turns a configuration into placed geometry and is a
//! [`StateValidityChecker`] for its configuration space.
//!
//! | model | space | geometry |
//! |---|---|---|
//! | [`PointRobot`] | R² | a point |
//! | [`DiscRobot`] | R² | a disc |
//! | [`RigidPolygonRobot`] | SE(2) | a simple polygon (convex or not) |
//! | [`ChainRobot`] | Rⁿ or Tⁿ | a planar chain of rectangular links |
//! | [`SphereRobot`] | R³ | a point or a ball |
//! | [`MeshRobot`] | SE(2) (planar) or SE(3) | a triangle mesh |

use crate::mesh_bvh::MeshBvh;
use crate::world2::polygon_shape;
use crate::{CollisionError, TriangleMesh, World2, World3};
use parry2d_f64::shape::{
    Ball as Ball2, Cuboid as Cuboid2, Segment as Segment2d, Shape as Shape2d,
    SharedShape as Shared2,
};
use parry3d_f64::shape::{Ball as Ball3, SharedShape as Shared3};
use piano_cspace::arm::PlanarArm;
use piano_cspace::validity::StateValidityChecker;
use piano_cspace::{Se2, Se3};
use piano_geom::{Polygon, Pose2, Pose3, Quat, Real, Vec2, Vec3, pose2};
use std::sync::Arc;

/// A point in the plane.
#[derive(Clone)]
pub struct PointRobot {
    /// The obstacles.
    pub world: Arc<World2>,
}

impl PointRobot {
    /// A point robot among these obstacles.
    pub fn new(world: Arc<World2>) -> Self {
        Self { world }
    }
}

impl StateValidityChecker<[Real; 2]> for PointRobot {
    #[inline]
    fn is_valid(&self, s: &[Real; 2]) -> bool {
        !self.world.contains_point(Vec2::new(s[0], s[1]))
    }

    /// Exact: the segment may not touch any obstacle.
    fn segment_is_valid(&self, a: &[Real; 2], b: &[Real; 2]) -> Option<bool> {
        let (a, b) = (Vec2::from(*a), Vec2::from(*b));
        if a == b {
            return Some(self.is_valid(&a.to_array()));
        }
        Some(
            !self
                .world
                .intersects(&Pose2::IDENTITY, &Segment2d::new(a, b)),
        )
    }

    fn clearance(&self, s: &[Real; 2]) -> Option<Real> {
        Some(self.world.distance_to_point(Vec2::new(s[0], s[1])))
    }
}

/// A disc of radius `radius` in the plane, its centre the configuration.
#[derive(Clone)]
pub struct DiscRobot {
    /// The obstacles.
    pub world: Arc<World2>,
    /// The radius.
    pub radius: Real,
    ball: Ball2,
}

impl DiscRobot {
    /// A disc robot among these obstacles.
    pub fn new(world: Arc<World2>, radius: Real) -> Self {
        Self {
            world,
            radius,
            ball: Ball2::new(radius),
        }
    }
}

impl StateValidityChecker<[Real; 2]> for DiscRobot {
    #[inline]
    fn is_valid(&self, s: &[Real; 2]) -> bool {
        !self.world.intersects(&pose2(s[0], s[1], 0.0), &self.ball)
    }

    /// Exact: the disc sweeps a capsule, which may not touch any obstacle.
    fn segment_is_valid(&self, a: &[Real; 2], b: &[Real; 2]) -> Option<bool> {
        let capsule = parry2d_f64::shape::Capsule::new(Vec2::from(*a), Vec2::from(*b), self.radius);
        Some(!self.world.intersects(&Pose2::IDENTITY, &capsule))
    }

    fn clearance(&self, s: &[Real; 2]) -> Option<Real> {
        Some(self.world.distance(&pose2(s[0], s[1], 0.0), &self.ball))
    }
}

/// A rigid polygon moving in the plane: the configuration `(x, y, θ)` places the
/// polygon's own frame (its vertices are given in that frame).
#[derive(Clone)]
pub struct RigidPolygonRobot {
    /// The obstacles.
    pub world: Arc<World2>,
    /// The robot's outline in its own frame.
    pub polygon: Polygon,
    shape: Shared2,
}

impl RigidPolygonRobot {
    /// A polygonal robot among these obstacles; fails if the polygon is not simple.
    pub fn new(world: Arc<World2>, polygon: Polygon) -> Result<Self, CollisionError> {
        let shape = polygon_shape(&polygon)?;
        Ok(Self {
            world,
            polygon,
            shape,
        })
    }

    /// The robot's outline placed at `s`.
    pub fn placed(&self, s: &Se2) -> Polygon {
        self.polygon.transformed(&s.pose())
    }
}

impl StateValidityChecker<Se2> for RigidPolygonRobot {
    #[inline]
    fn is_valid(&self, s: &Se2) -> bool {
        !self.world.intersects(&s.pose(), self.shape.as_ref())
    }

    fn clearance(&self, s: &Se2) -> Option<Real> {
        Some(self.world.distance(&s.pose(), self.shape.as_ref()))
    }
}

/// A planar serial chain: rectangular links of half-width `half_width` (segments when
/// 0) hinged at revolute joints; optionally links may not touch each other (adjacent
/// links share a joint and are never tested against each other).
#[derive(Clone)]
pub struct ChainRobot {
    /// The obstacles.
    pub world: Arc<World2>,
    /// The kinematics.
    pub arm: PlanarArm,
    /// Half the width of every link.
    pub half_width: Real,
    /// Whether non-adjacent links must not touch.
    pub self_collision: bool,
    links: Vec<Shared2>,
}

impl ChainRobot {
    /// A chain among these obstacles.
    pub fn new(
        world: Arc<World2>,
        arm: PlanarArm,
        half_width: Real,
        self_collision: bool,
    ) -> Result<Self, CollisionError> {
        if arm.link_lengths.is_empty() {
            return Err(CollisionError::Geometry(
                "a chain needs at least one link".into(),
            ));
        }
        if let Some(l) = arm
            .link_lengths
            .iter()
            .find(|&&l| !(l > 0.0 && l.is_finite()))
        {
            return Err(CollisionError::Geometry(format!(
                "link lengths must be positive, got {l}"
            )));
        }
        if !(half_width >= 0.0 && half_width.is_finite()) {
            return Err(CollisionError::Geometry(format!(
                "link width must be non-negative, got {}",
                2.0 * half_width
            )));
        }
        let links = arm
            .link_lengths
            .iter()
            .map(|&len| {
                if half_width > 0.0 {
                    Shared2::new(Cuboid2::new(Vec2::new(0.5 * len, half_width)))
                } else {
                    Shared2::new(Segment2d::new(
                        Vec2::new(-0.5 * len, 0.0),
                        Vec2::new(0.5 * len, 0.0),
                    ))
                }
            })
            .collect();
        Ok(Self {
            world,
            arm,
            half_width,
            self_collision,
            links,
        })
    }

    /// The number of joints.
    pub fn joint_count(&self) -> usize {
        self.arm.joint_count()
    }

    /// The pose of each link's centre (its frame: +x along the link).
    pub fn link_centre_poses(&self, q: &[Real]) -> Vec<Pose2> {
        self.arm
            .link_poses(q)
            .iter()
            .zip(&self.arm.link_lengths)
            .map(|(p, &len)| *p * pose2(0.5 * len, 0.0, 0.0))
            .collect()
    }

    /// The links as polygons (rectangles, or degenerate two-point "polygons" at width 0).
    pub fn link_polygons(&self, q: &[Real]) -> Vec<Polygon> {
        self.link_centre_poses(q)
            .iter()
            .zip(&self.arm.link_lengths)
            .map(|(p, &len)| {
                let (hx, hy) = (0.5 * len, self.half_width);
                Polygon::new(
                    [
                        Vec2::new(-hx, -hy),
                        Vec2::new(hx, -hy),
                        Vec2::new(hx, hy),
                        Vec2::new(-hx, hy),
                    ]
                    .iter()
                    .map(|&v| p.transform_point(v))
                    .collect(),
                )
            })
            .collect()
    }

    /// Whether the joint values `q` (at least `joint_count()` of them) are collision-free.
    pub fn is_valid_joints(&self, q: &[Real]) -> bool {
        let poses = self.link_centre_poses(q);
        for (pose, shape) in poses.iter().zip(&self.links) {
            if self.world.intersects(pose, shape.as_ref()) {
                return false;
            }
        }
        if self.self_collision {
            for i in 0..poses.len() {
                for j in (i + 2)..poses.len() {
                    let hit = parry2d_f64::query::intersection_test(
                        &poses[i],
                        self.links[i].as_ref() as &dyn Shape2d,
                        &poses[j],
                        self.links[j].as_ref(),
                    )
                    .map(|r| r.intersecting)
                    .unwrap_or(true);
                    if hit {
                        return false;
                    }
                }
            }
        }
        true
    }
}

impl<const N: usize> StateValidityChecker<[Real; N]> for ChainRobot {
    #[inline]
    fn is_valid(&self, q: &[Real; N]) -> bool {
        self.is_valid_joints(q)
    }

    fn clearance(&self, q: &[Real; N]) -> Option<Real> {
        let poses = self.link_centre_poses(q);
        Some(
            poses
                .iter()
                .zip(&self.links)
                .map(|(p, s)| self.world.distance(p, s.as_ref()))
                .fold(Real::INFINITY, Real::min),
        )
    }
}

/// A point (`radius == 0`) or a ball in space, its centre the configuration.
#[derive(Clone)]
pub struct SphereRobot {
    /// The obstacles.
    pub world: Arc<World3>,
    /// The radius (0: a point).
    pub radius: Real,
    ball: Option<Ball3>,
}

impl SphereRobot {
    /// A sphere robot among these obstacles.
    pub fn new(world: Arc<World3>, radius: Real) -> Self {
        let ball = (radius > 0.0).then(|| Ball3::new(radius));
        Self {
            world,
            radius,
            ball,
        }
    }
}

impl StateValidityChecker<[Real; 3]> for SphereRobot {
    #[inline]
    fn is_valid(&self, s: &[Real; 3]) -> bool {
        let p = Vec3::from(*s);
        match &self.ball {
            Some(ball) => !self.world.intersects(&Pose3::from_translation(p), ball),
            None => !self.world.contains_point(p),
        }
    }

    fn clearance(&self, s: &[Real; 3]) -> Option<Real> {
        let ball = self.ball.unwrap_or(Ball3::new(1e-12));
        Some(
            self.world
                .distance(&Pose3::from_translation(Vec3::from(*s)), &ball),
        )
    }
}

/// A rigid triangle mesh. As an [`Se3`] checker it moves freely in space; as an [`Se2`]
/// checker it moves in the plane z = 0, rotating about +z (OMPL.app's planar problems:
/// a 3D mesh robot among 3D mesh obstacles).
#[derive(Clone)]
pub struct MeshRobot {
    /// The obstacles.
    pub world: Arc<World3>,
    /// The robot's mesh in its own frame.
    pub mesh: Arc<TriangleMesh>,
    shape: Shared3,
    tree: Arc<MeshBvh>,
}

impl MeshRobot {
    /// A mesh robot among these obstacles.
    pub fn new(world: Arc<World3>, mesh: Arc<TriangleMesh>) -> Result<Self, CollisionError> {
        let shape = Shared3::new(mesh.to_parry()?);
        let tree = Arc::new(MeshBvh::new(&mesh));
        Ok(Self {
            world,
            mesh,
            shape,
            tree,
        })
    }

    /// The placement of the mesh at a planar configuration.
    #[inline]
    pub fn planar_pose(s: &Se2) -> Pose3 {
        Pose3::from_parts(Vec3::new(s.x, s.y, 0.0), Quat::from_rotation_z(s.theta))
    }

    /// Whether the mesh placed at `pose` is collision-free.
    #[inline]
    pub fn is_valid_at(&self, pose: &Pose3) -> bool {
        !self
            .world
            .intersects_mesh(pose, &self.tree, self.shape.as_ref())
    }

    /// The same check through parry's generic composite-shape query (slower; kept as a
    /// cross-check of the fast path).
    pub fn is_valid_at_parry(&self, pose: &Pose3) -> bool {
        !self.world.intersects(pose, self.shape.as_ref())
    }
}

impl StateValidityChecker<Se3> for MeshRobot {
    #[inline]
    fn is_valid(&self, s: &Se3) -> bool {
        self.is_valid_at(&s.pose())
    }

    fn clearance(&self, s: &Se3) -> Option<Real> {
        Some(self.world.distance(&s.pose(), self.shape.as_ref()))
    }
}

impl StateValidityChecker<Se2> for MeshRobot {
    #[inline]
    fn is_valid(&self, s: &Se2) -> bool {
        self.is_valid_at(&Self::planar_pose(s))
    }

    fn clearance(&self, s: &Se2) -> Option<Real> {
        Some(
            self.world
                .distance(&Self::planar_pose(s), self.shape.as_ref()),
        )
    }
}
