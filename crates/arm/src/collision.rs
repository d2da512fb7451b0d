//! Obstacles, and the scalar f64 collision checks of a sphere model against them and
//! against itself — the reference the vectorised checks are tested against.
//!
//! Every test is strict (`<`): spheres that exactly touch do not collide, as in VAMP.

use crate::model::{ArmModel, Transform};
use glam::{DMat3, DVec3};

/// `Rᵀ v`: `v` in the frame whose axes are the columns of `r`.
#[inline]
fn local(r: &DMat3, v: DVec3) -> DVec3 {
    DVec3::new(r.x_axis.dot(v), r.y_axis.dot(v), r.z_axis.dot(v))
}

/// A world obstacle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Obstacle {
    /// A ball.
    Sphere {
        /// Centre.
        center: DVec3,
        /// Radius.
        radius: f64,
    },
    /// An oriented box.
    Cuboid {
        /// Centre.
        center: DVec3,
        /// Rotation; its columns are the box's local axes in the world.
        rotation: DMat3,
        /// Half sizes along the local axes.
        half_extents: DVec3,
    },
    /// The set of points within `radius` of the segment `a`–`b`.
    Capsule {
        /// One end of the axis.
        a: DVec3,
        /// The other end.
        b: DVec3,
        /// Radius.
        radius: f64,
    },
    /// A solid cylinder along its local z axis, centred on `center`.
    Cylinder {
        /// Centre.
        center: DVec3,
        /// Rotation; its third column is the axis.
        rotation: DMat3,
        /// Radius.
        radius: f64,
        /// Half the length along the axis.
        half_length: f64,
    },
}

impl Obstacle {
    /// The squared distance from `c` to the obstacle's surface-bounded solid (0 inside)
    /// and the radius a sphere at `c` must exceed that distance by to collide, in the
    /// form `(d², reach)`: a sphere of radius `r` collides iff `d² < (r + reach)²`.
    #[inline]
    fn distance2(&self, c: DVec3) -> (f64, f64) {
        match *self {
            Obstacle::Sphere { center, radius } => (c.distance_squared(center), radius),
            Obstacle::Cuboid {
                center,
                rotation,
                half_extents,
            } => {
                let u = local(&rotation, c - center);
                let d = (u.abs() - half_extents).max(DVec3::ZERO);
                (d.length_squared(), 0.0)
            }
            Obstacle::Capsule { a, b, radius } => {
                let ab = b - a;
                let len2 = ab.length_squared();
                let t = if len2 > 0.0 {
                    ((c - a).dot(ab) / len2).clamp(0.0, 1.0)
                } else {
                    0.0
                };
                (c.distance_squared(a + ab * t), radius)
            }
            Obstacle::Cylinder {
                center,
                rotation,
                radius,
                half_length,
            } => {
                let u = local(&rotation, c - center);
                let radial = (u.x * u.x + u.y * u.y).sqrt();
                let dr = (radial - radius).max(0.0);
                let dz = (u.z.abs() - half_length).max(0.0);
                (dr * dr + dz * dz, 0.0)
            }
        }
    }

    /// Whether a sphere at `c` with radius `r` overlaps the obstacle (strictly).
    #[inline]
    pub fn collides(&self, c: DVec3, r: f64) -> bool {
        let (d2, reach) = self.distance2(c);
        let s = r + reach;
        d2 < s * s
    }

    /// The distance between the sphere's surface and the obstacle's (negative when they
    /// overlap; for centres inside a box or cylinder, minus the radius): the quantity
    /// whose sign is the verdict, used to bound float32 disagreements.
    pub fn separation(&self, c: DVec3, r: f64) -> f64 {
        let (d2, reach) = self.distance2(c);
        d2.sqrt() - (r + reach)
    }

    /// The obstacle moved by a rigid transform (for scenes given in another frame).
    pub fn transformed(&self, t: &Transform) -> Obstacle {
        match *self {
            Obstacle::Sphere { center, radius } => Obstacle::Sphere {
                center: t.apply(center),
                radius,
            },
            Obstacle::Cuboid {
                center,
                rotation,
                half_extents,
            } => Obstacle::Cuboid {
                center: t.apply(center),
                rotation: t.rotation * rotation,
                half_extents,
            },
            Obstacle::Capsule { a, b, radius } => Obstacle::Capsule {
                a: t.apply(a),
                b: t.apply(b),
                radius,
            },
            Obstacle::Cylinder {
                center,
                rotation,
                radius,
                half_length,
            } => Obstacle::Cylinder {
                center: t.apply(center),
                rotation: t.rotation * rotation,
                radius,
                half_length,
            },
        }
    }
}

/// The obstacles of a scene, in the robot's base frame.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Environment {
    /// The obstacles.
    pub obstacles: Vec<Obstacle>,
}

impl Environment {
    /// A scene with these obstacles.
    pub fn new(obstacles: Vec<Obstacle>) -> Self {
        Self { obstacles }
    }
}

/// Why a configuration is invalid, as the scalar checker found it.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Verdict {
    /// Outside the joint limits (or the wrong number of values).
    pub out_of_limits: bool,
    /// Some sphere overlaps an obstacle.
    pub env_collision: bool,
    /// Two spheres of a checked link pair overlap.
    pub self_collision: bool,
}

impl Verdict {
    /// Whether the configuration is valid.
    pub fn is_valid(&self) -> bool {
        !(self.out_of_limits || self.env_collision || self.self_collision)
    }
}

impl ArmModel {
    /// The full scalar f64 verdict for `q`: limits, environment and self-collision,
    /// each tested completely (no early exit), so it says every reason.
    pub fn verdict(&self, q: &[f64], env: &Environment) -> Verdict {
        if !self.within_limits(q) {
            return Verdict {
                out_of_limits: true,
                ..Verdict::default()
            };
        }
        let world = self.world_spheres(q);
        let env_collision = world
            .iter()
            .any(|&(c, r)| env.obstacles.iter().any(|o| o.collides(c, r)));
        let self_collision = self.self_pairs().iter().any(|&(a, b)| {
            let (ra, rb) = (
                self.sphere_links()[a].spheres.clone(),
                self.sphere_links()[b].spheres.clone(),
            );
            world[ra].iter().any(|&(ca, sa)| {
                world[rb.clone()].iter().any(|&(cb, sb)| {
                    let s = sa + sb;
                    ca.distance_squared(cb) < s * s
                })
            })
        });
        Verdict {
            out_of_limits: false,
            env_collision,
            self_collision,
        }
    }

    /// Whether `q` is valid, in f64, with VAMP's hierarchy: links from the far end
    /// inwards, each link's bounding sphere before its spheres, stopping at the first
    /// collision. Gives the same answer as [`ArmModel::verdict`].
    pub fn is_valid_scalar(&self, q: &[f64], env: &Environment) -> bool {
        if !self.within_limits(q) {
            return false;
        }
        let poses = self.link_poses(q);
        let links = self.sphere_links();
        let spheres = self.spheres();
        for &i in self.check_order() {
            let sl = &links[i];
            let pose = &poses[sl.link];
            let bc = pose.apply(sl.bound_center);
            for o in &env.obstacles {
                if o.collides(bc, sl.bound_radius)
                    && spheres[sl.spheres.clone()]
                        .iter()
                        .any(|&(c, r)| o.collides(pose.apply(c), r))
                {
                    return false;
                }
            }
        }
        for &(a, b) in self.self_pairs() {
            let (la, lb) = (&links[a], &links[b]);
            let (pa, pb) = (&poses[la.link], &poses[lb.link]);
            let s = la.bound_radius + lb.bound_radius;
            if pa
                .apply(la.bound_center)
                .distance_squared(pb.apply(lb.bound_center))
                >= s * s
            {
                continue;
            }
            for &(ca, ra) in &spheres[la.spheres.clone()] {
                let wa = pa.apply(ca);
                for &(cb, rb) in &spheres[lb.spheres.clone()] {
                    let s = ra + rb;
                    if wa.distance_squared(pb.apply(cb)) < s * s {
                        return false;
                    }
                }
            }
        }
        true
    }

    /// The smallest separation (see [`Obstacle::separation`]) over every sphere–obstacle
    /// and checked sphere–sphere pair: negative iff `q` collides. The margin by which a
    /// float32 verdict may differ is measured in it.
    pub fn min_separation(&self, q: &[f64], env: &Environment) -> f64 {
        let world = self.world_spheres(q);
        let mut best = f64::INFINITY;
        for &(c, r) in &world {
            for o in &env.obstacles {
                best = best.min(o.separation(c, r));
            }
        }
        for &(a, b) in self.self_pairs() {
            for &(ca, sa) in &world[self.sphere_links()[a].spheres.clone()] {
                for &(cb, sb) in &world[self.sphere_links()[b].spheres.clone()] {
                    best = best.min(ca.distance(cb) - (sa + sb));
                }
            }
        }
        best
    }

    /// Every sphere's world centre and radius, in the sphere model's order.
    pub fn world_spheres(&self, q: &[f64]) -> Vec<(DVec3, f64)> {
        self.sphere_centers(q)
            .into_iter()
            .map(|s| (DVec3::new(s[0], s[1], s[2]), s[3]))
            .collect()
    }
}
