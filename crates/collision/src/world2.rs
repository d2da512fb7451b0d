//! Planar worlds: 2D obstacles with a BVH broad phase, queried through parry2d.

use crate::CollisionError;
use parry2d_f64::bounding_volume::Aabb;
use parry2d_f64::partitioning::{Bvh, BvhBuildStrategy};
use parry2d_f64::query;
use parry2d_f64::shape::{Ball, ConvexPolygon, Cuboid, Shape, SharedShape};
use piano_geom::{Aabb2, Polygon, Pose2, Real, Vec2, pose2};

/// The geometry of a planar obstacle, as the scene describes it.
#[derive(Clone, Debug, PartialEq)]
pub enum Shape2 {
    /// A rectangle of size `2·half_extents`, centred at `center`, rotated by `angle`.
    Box {
        /// Centre.
        center: Vec2,
        /// Half the side lengths.
        half_extents: Vec2,
        /// Rotation in radians, counter-clockwise.
        angle: Real,
    },
    /// A disc.
    Circle {
        /// Centre.
        center: Vec2,
        /// Radius.
        radius: Real,
    },
    /// A simple polygon, convex or not.
    Polygon(Polygon),
}

impl Shape2 {
    /// The shape as a polygon: exact for boxes and polygons, `None` for circles.
    pub fn to_polygon(&self) -> Option<Polygon> {
        match self {
            Shape2::Box {
                center,
                half_extents,
                angle,
            } => {
                let pose = pose2(center.x, center.y, *angle);
                let h = *half_extents;
                Some(Polygon::new(
                    [
                        Vec2::new(-h.x, -h.y),
                        Vec2::new(h.x, -h.y),
                        Vec2::new(h.x, h.y),
                        Vec2::new(-h.x, h.y),
                    ]
                    .iter()
                    .map(|&v| pose.transform_point(v))
                    .collect(),
                ))
            }
            Shape2::Circle { .. } => None,
            Shape2::Polygon(p) => Some(p.clone()),
        }
    }

    /// The shape as a polygon, circles approximated by an inscribed-then-scaled regular
    /// polygon with `segments` sides that contains the circle (for drawing and for
    /// algorithms that need polygons).
    pub fn to_polygon_approx(&self, segments: usize) -> Polygon {
        match self {
            Shape2::Circle { center, radius } => {
                let n = segments.max(3);
                // Circumscribed: the polygon's edges are tangent to the circle.
                let r = radius / (std::f64::consts::PI / n as Real).cos();
                Polygon::new(
                    (0..n)
                        .map(|i| {
                            let a = i as Real * std::f64::consts::TAU / n as Real;
                            *center + Vec2::new(a.cos(), a.sin()) * r
                        })
                        .collect(),
                )
            }
            other => other.to_polygon().expect("boxes and polygons are polygons"),
        }
    }

    /// The bounding box.
    pub fn aabb(&self) -> Aabb2 {
        match self {
            Shape2::Circle { center, radius } => Aabb2::new(
                *center - Vec2::splat(*radius),
                *center + Vec2::splat(*radius),
            ),
            other => other.to_polygon().expect("a polygon").aabb(),
        }
    }
}

/// Builds the parry shape and its pose for a planar shape.
pub(crate) fn parry_shape2(shape: &Shape2) -> Result<(SharedShape, Pose2), CollisionError> {
    match shape {
        Shape2::Box {
            center,
            half_extents,
            angle,
        } => {
            if !(half_extents.x > 0.0 && half_extents.y > 0.0) {
                return Err(CollisionError::Geometry(format!(
                    "box half extents must be positive, got {half_extents:?}"
                )));
            }
            Ok((
                SharedShape::new(Cuboid::new(*half_extents)),
                pose2(center.x, center.y, *angle),
            ))
        }
        Shape2::Circle { center, radius } => {
            if !(*radius > 0.0 && radius.is_finite()) {
                return Err(CollisionError::Geometry(format!(
                    "circle radius must be positive, got {radius}"
                )));
            }
            Ok((
                SharedShape::new(Ball::new(*radius)),
                pose2(center.x, center.y, 0.0),
            ))
        }
        Shape2::Polygon(p) => Ok((polygon_shape(p)?, Pose2::IDENTITY)),
    }
}

/// A parry shape for a simple polygon: one convex polygon, or a compound of the convex
/// pieces of its decomposition.
pub fn polygon_shape(p: &Polygon) -> Result<SharedShape, CollisionError> {
    let pieces = p
        .convex_decomposition()
        .map_err(|e| CollisionError::Geometry(format!("polygon is not simple: {e}")))?;
    let convex = |piece: &Polygon| {
        ConvexPolygon::from_convex_polyline(piece.to_ccw().into_vertices())
            .ok_or_else(|| CollisionError::Geometry("degenerate convex piece".into()))
    };
    if pieces.len() == 1 {
        return Ok(SharedShape::new(convex(&pieces[0])?));
    }
    let parts = pieces
        .iter()
        .map(|piece| Ok((Pose2::IDENTITY, SharedShape::new(convex(piece)?))))
        .collect::<Result<Vec<_>, CollisionError>>()?;
    Ok(SharedShape::compound(parts))
}

/// One obstacle of a planar world.
#[derive(Clone)]
pub struct Obstacle2 {
    /// What the scene said it is.
    pub shape: Shape2,
    parry: SharedShape,
    pose: Pose2,
}

impl Obstacle2 {
    /// The parry shape and its pose.
    pub fn parry(&self) -> (&SharedShape, &Pose2) {
        (&self.parry, &self.pose)
    }
}

/// A set of planar obstacles with a bounding-volume hierarchy over them, so that a query
/// touches only the obstacles near the robot.
#[derive(Clone)]
pub struct World2 {
    obstacles: Vec<Obstacle2>,
    bvh: Bvh,
}

impl World2 {
    /// A world of these obstacles (none is allowed: an empty world).
    pub fn new(shapes: Vec<Shape2>) -> Result<Self, CollisionError> {
        let mut obstacles = Vec::with_capacity(shapes.len());
        for shape in shapes {
            let (parry, pose) = parry_shape2(&shape)?;
            obstacles.push(Obstacle2 { shape, parry, pose });
        }
        let aabbs: Vec<Aabb> = obstacles
            .iter()
            .map(|o| o.parry.compute_aabb(&o.pose))
            .collect();
        let bvh = Bvh::from_leaves(BvhBuildStrategy::Binned, &aabbs);
        Ok(Self { obstacles, bvh })
    }

    /// The obstacles.
    pub fn obstacles(&self) -> &[Obstacle2] {
        &self.obstacles
    }

    /// The bounding box of all obstacles (empty for an empty world).
    pub fn aabb(&self) -> Aabb2 {
        self.obstacles
            .iter()
            .fold(Aabb2::EMPTY, |b, o| b.merged(&o.shape.aabb()))
    }

    /// Whether `shape` placed at `pose` touches any obstacle.
    #[inline]
    pub fn intersects(&self, pose: &Pose2, shape: &dyn Shape) -> bool {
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

    /// Whether the point lies in (or on) any obstacle.
    #[inline]
    pub fn contains_point(&self, p: Vec2) -> bool {
        if self.obstacles.is_empty() {
            return false;
        }
        let aabb = Aabb::new(p, p);
        self.bvh.intersect_aabb(&aabb).any(|i| {
            let o = &self.obstacles[i as usize];
            o.parry.contains_point(&o.pose, p)
        })
    }

    /// The distance from `shape` at `pose` to the nearest obstacle (0 when touching,
    /// infinity in an empty world).
    pub fn distance(&self, pose: &Pose2, shape: &dyn Shape) -> Real {
        self.obstacles
            .iter()
            .map(|o| {
                query::distance(pose, shape, &o.pose, o.parry.as_ref())
                    .map(|d| d.distance)
                    .unwrap_or(0.0)
            })
            .fold(Real::INFINITY, Real::min)
    }

    /// The distance from a point to the nearest obstacle (0 inside one).
    pub fn distance_to_point(&self, p: Vec2) -> Real {
        self.obstacles
            .iter()
            .map(|o| o.parry.distance_to_point(&o.pose, p, true))
            .fold(Real::INFINITY, Real::min)
    }
}
