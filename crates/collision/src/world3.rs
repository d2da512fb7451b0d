//! Spatial worlds: 3D obstacles (primitives and triangle meshes) with a BVH broad phase,
//! queried through parry3d.

use crate::CollisionError;
use crate::mesh::TriangleMesh;
use crate::mesh_bvh::MeshBvh;
use parry3d_f64::bounding_volume::Aabb;
use parry3d_f64::partitioning::{Bvh, BvhBuildStrategy};
use parry3d_f64::query;
use parry3d_f64::shape::{Ball, Capsule, Cuboid, Cylinder, Shape, SharedShape};
use piano_geom::{Aabb3, Pose3, Quat, Real, Vec3};
use std::sync::Arc;

/// The geometry of a spatial obstacle, as the scene describes it.
#[derive(Clone, Debug, PartialEq)]
pub enum Shape3 {
    /// A box of size `2·half_extents` centred at `center`, rotated by `rotation`.
    Cuboid {
        /// Centre.
        center: Vec3,
        /// Half the side lengths.
        half_extents: Vec3,
        /// Orientation.
        rotation: Quat,
    },
    /// A ball.
    Sphere {
        /// Centre.
        center: Vec3,
        /// Radius.
        radius: Real,
    },
    /// The set of points within `radius` of the segment `a`–`b`.
    Capsule {
        /// One end of the axis.
        a: Vec3,
        /// The other end.
        b: Vec3,
        /// Radius.
        radius: Real,
    },
    /// A solid cylinder along its local z axis, centred at `center`, rotated by `rotation`.
    Cylinder {
        /// Centre.
        center: Vec3,
        /// Half the height (along the local z axis).
        half_height: Real,
        /// Radius.
        radius: Real,
        /// Orientation of the local frame.
        rotation: Quat,
    },
    /// A triangle mesh (a surface: a robot entirely inside a closed mesh does not touch it,
    /// as with FCL and OMPL.app).
    Mesh(Arc<TriangleMesh>),
}

impl Shape3 {
    /// The bounding box.
    pub fn aabb(&self) -> Aabb3 {
        let (shape, pose) = parry_shape3(self).expect("validated shape");
        let a = shape.compute_aabb(&pose);
        Aabb3::new(a.mins, a.maxs)
    }
}

fn positive(x: Real, what: &str) -> Result<(), CollisionError> {
    if x > 0.0 && x.is_finite() {
        Ok(())
    } else {
        Err(CollisionError::Geometry(format!(
            "{what} must be positive, got {x}"
        )))
    }
}

/// Builds the parry shape and its pose for a spatial shape.
pub(crate) fn parry_shape3(shape: &Shape3) -> Result<(SharedShape, Pose3), CollisionError> {
    match shape {
        Shape3::Cuboid {
            center,
            half_extents,
            rotation,
        } => {
            for h in half_extents.to_array() {
                positive(h, "box half extent")?;
            }
            Ok((
                SharedShape::new(Cuboid::new(*half_extents)),
                Pose3::from_parts(*center, rotation.normalize()),
            ))
        }
        Shape3::Sphere { center, radius } => {
            positive(*radius, "sphere radius")?;
            Ok((
                SharedShape::new(Ball::new(*radius)),
                Pose3::from_translation(*center),
            ))
        }
        Shape3::Capsule { a, b, radius } => {
            positive(*radius, "capsule radius")?;
            Ok((
                SharedShape::new(Capsule::new(*a, *b, *radius)),
                Pose3::IDENTITY,
            ))
        }
        Shape3::Cylinder {
            center,
            half_height,
            radius,
            rotation,
        } => {
            positive(*half_height, "cylinder half height")?;
            positive(*radius, "cylinder radius")?;
            // parry's cylinder runs along its local y axis; ours along z.
            let to_z = Quat::from_rotation_x(std::f64::consts::FRAC_PI_2);
            Ok((
                SharedShape::new(Cylinder::new(*half_height, *radius)),
                Pose3::from_parts(*center, rotation.normalize() * to_z),
            ))
        }
        Shape3::Mesh(mesh) => Ok((SharedShape::new(mesh.to_parry()?), Pose3::IDENTITY)),
    }
}

/// One obstacle of a spatial world.
#[derive(Clone)]
pub struct Obstacle3 {
    /// What the scene said it is.
    pub shape: Shape3,
    parry: SharedShape,
    pose: Pose3,
    /// For meshes: the tree used by mesh-against-mesh queries.
    bvh: Option<Arc<MeshBvh>>,
}

impl Obstacle3 {
    /// The parry shape and its pose.
    pub fn parry(&self) -> (&SharedShape, &Pose3) {
        (&self.parry, &self.pose)
    }
}

/// A set of spatial obstacles with a bounding-volume hierarchy over them; each mesh
/// carries its own hierarchy over its triangles.
#[derive(Clone)]
pub struct World3 {
    obstacles: Vec<Obstacle3>,
    bvh: Bvh,
}

impl World3 {
    /// A world of these obstacles.
    pub fn new(shapes: Vec<Shape3>) -> Result<Self, CollisionError> {
        let mut obstacles = Vec::with_capacity(shapes.len());
        for shape in shapes {
            let (parry, pose) = parry_shape3(&shape)?;
            let bvh = match &shape {
                Shape3::Mesh(m) => Some(Arc::new(MeshBvh::new(m))),
                _ => None,
            };
            obstacles.push(Obstacle3 {
                shape,
                parry,
                pose,
                bvh,
            });
        }
        let aabbs: Vec<Aabb> = obstacles
            .iter()
            .map(|o| o.parry.compute_aabb(&o.pose))
            .collect();
        let bvh = Bvh::from_leaves(BvhBuildStrategy::Binned, &aabbs);
        Ok(Self { obstacles, bvh })
    }

    /// The obstacles.
    pub fn obstacles(&self) -> &[Obstacle3] {
        &self.obstacles
    }

    /// The bounding box of all obstacles.
    pub fn aabb(&self) -> Aabb3 {
        self.obstacles.iter().fold(Aabb3::EMPTY, |b, o| {
            let a = o.parry.compute_aabb(&o.pose);
            b.merged(&Aabb3::new(a.mins, a.maxs))
        })
    }

    /// Whether `shape` placed at `pose` touches any obstacle.
    #[inline]
    pub fn intersects(&self, pose: &Pose3, shape: &dyn Shape) -> bool {
        if self.obstacles.is_empty() {
            return false;
        }
        let aabb = shape.compute_aabb(pose);
        self.bvh.intersect_aabb(&aabb).any(|i| {
            let o = &self.obstacles[i as usize];
            query::intersection_test(pose, shape, &o.pose, o.parry.as_ref())
                .map(|r| r.intersecting)
                .unwrap_or(true)
        })
    }

    /// Whether a triangle mesh (its tree `mesh`, its parry shape `shape`) placed at `pose`
    /// touches any obstacle: mesh obstacles by the fast tree-against-tree descent, the
    /// others through parry.
    #[inline]
    pub fn intersects_mesh(&self, pose: &Pose3, mesh: &MeshBvh, shape: &dyn Shape) -> bool {
        if self.obstacles.is_empty() {
            return false;
        }
        let aabb = shape.compute_aabb(pose);
        self.bvh.intersect_aabb(&aabb).any(|i| {
            let o = &self.obstacles[i as usize];
            match &o.bvh {
                // World meshes are stored in world coordinates (identity pose).
                Some(tree) => mesh.intersects(pose, tree),
                None => query::intersection_test(pose, shape, &o.pose, o.parry.as_ref())
                    .map(|r| r.intersecting)
                    .unwrap_or(true),
            }
        })
    }

    /// Whether the point lies in (or on) any solid obstacle (meshes are surfaces: a
    /// point touches one only when it lies on a triangle).
    pub fn contains_point(&self, p: Vec3) -> bool {
        if self.obstacles.is_empty() {
            return false;
        }
        let aabb = Aabb::new(p, p);
        self.bvh.intersect_aabb(&aabb).any(|i| {
            let o = &self.obstacles[i as usize];
            match &o.shape {
                Shape3::Mesh(_) => o.parry.distance_to_point(&o.pose, p, false) == 0.0,
                _ => o.parry.contains_point(&o.pose, p),
            }
        })
    }

    /// The distance from `shape` at `pose` to the nearest obstacle.
    pub fn distance(&self, pose: &Pose3, shape: &dyn Shape) -> Real {
        self.obstacles
            .iter()
            .map(|o| {
                query::distance(pose, shape, &o.pose, o.parry.as_ref())
                    .map(|d| d.distance)
                    .unwrap_or(0.0)
            })
            .fold(Real::INFINITY, Real::min)
    }
}
