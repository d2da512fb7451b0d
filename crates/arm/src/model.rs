//! The compiled arm: a kinematic tree with its sphere model and self-collision pairs, and
//! the scalar f64 forward kinematics every other path is checked against.

use crate::ArmError;
use crate::urdf::{DisabledPairs, JointKind, Robot, SphereModel};
use glam::{DMat3, DVec3};
use std::collections::HashMap;
use std::ops::Range;

/// A rigid transform: `p ↦ rotation · p + translation`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Transform {
    /// The rotation.
    pub rotation: DMat3,
    /// The translation.
    pub translation: DVec3,
}

impl Transform {
    /// The identity.
    pub const IDENTITY: Transform = Transform {
        rotation: DMat3::IDENTITY,
        translation: DVec3::ZERO,
    };

    /// `self ∘ other` (apply `other`, then `self`).
    #[inline]
    pub fn compose(&self, other: &Transform) -> Transform {
        Transform {
            rotation: self.rotation * other.rotation,
            translation: self.rotation * other.translation + self.translation,
        }
    }

    /// The image of a point.
    #[inline]
    pub fn apply(&self, p: DVec3) -> DVec3 {
        self.rotation * p + self.translation
    }
}

/// URDF's `Rot_rpy(r, p, y) = Rz(y) · Ry(p) · Rx(r)` (fixed axes).
pub fn rpy_matrix(rpy: [f64; 3]) -> DMat3 {
    DMat3::from_rotation_z(rpy[2]) * DMat3::from_rotation_y(rpy[1]) * DMat3::from_rotation_x(rpy[0])
}

/// Which coordinate drives a joint: `q_joint = multiplier · q[index] + offset`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointVariable {
    /// Index into the configuration.
    pub index: usize,
    /// Factor (1 except for mimic joints).
    pub multiplier: f64,
    /// Offset (0 except for mimic joints).
    pub offset: f64,
}

impl JointVariable {
    /// The joint's position in configuration `q`.
    #[inline]
    pub fn value(&self, q: &[f64]) -> f64 {
        self.multiplier * q[self.index] + self.offset
    }
}

/// How a link moves relative to its parent, after its joint origin.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Motion {
    /// Rigidly attached (fixed and locked joints, and the root).
    Fixed,
    /// Rotation about a unit axis by the variable's value.
    Revolute {
        /// Unit axis in the joint frame.
        axis: DVec3,
        /// The driving coordinate.
        variable: JointVariable,
    },
    /// Translation along a unit axis by the variable's value.
    Prismatic {
        /// Unit axis in the joint frame.
        axis: DVec3,
        /// The driving coordinate.
        variable: JointVariable,
    },
}

impl Motion {
    /// The transform of the motion in configuration `q`.
    #[inline]
    pub fn transform(&self, q: &[f64]) -> Transform {
        match self {
            Motion::Fixed => Transform::IDENTITY,
            Motion::Revolute { axis, variable } => Transform {
                rotation: DMat3::from_axis_angle(*axis, variable.value(q)),
                translation: DVec3::ZERO,
            },
            Motion::Prismatic { axis, variable } => Transform {
                rotation: DMat3::IDENTITY,
                translation: *axis * variable.value(q),
            },
        }
    }
}

/// A link of the compiled tree.
#[derive(Clone, Debug, PartialEq)]
pub struct Link {
    /// The link's name.
    pub name: String,
    /// The parent link's index (`None` for the root).
    pub parent: Option<usize>,
    /// The joint origin in the parent's frame (for locked joints: origin and motion at
    /// the locked value).
    pub origin: Transform,
    /// The joint's motion.
    pub motion: Motion,
}

/// The spheres of one link, with the bounding sphere VAMP tests first.
#[derive(Clone, Debug, PartialEq)]
pub struct SphereLink {
    /// The link's index in [`ArmModel::links`].
    pub link: usize,
    /// Its spheres' indices in [`ArmModel::spheres`].
    pub spheres: Range<usize>,
    /// The bounding sphere's centre in the link frame.
    pub bound_center: DVec3,
    /// The bounding sphere's radius (it contains every sphere of the link).
    pub bound_radius: f64,
}

/// A robot ready for collision checking: kinematic tree in tree order, spheres, bounding
/// spheres, self-collision pairs and joint bounds.
///
/// Build it from URDF and SRDF text with [`ArmModel::new`]; the scalar f64 forward
/// kinematics ([`ArmModel::link_poses`], [`ArmModel::sphere_centers`]) is the reference
/// the vectorised path is tested against.
#[derive(Clone, Debug)]
pub struct ArmModel {
    name: String,
    joint_names: Vec<String>,
    lower: Vec<f64>,
    upper: Vec<f64>,
    links: Vec<Link>,
    spheres: Vec<(DVec3, f64)>,
    sphere_links: Vec<SphereLink>,
    self_pairs: Vec<(usize, usize)>,
    check_order: Vec<usize>,
}

impl ArmModel {
    /// Compiles a robot with its sphere model and, optionally, the SRDF's disabled pairs.
    ///
    /// Self-collision is checked between every two links that carry spheres, except the
    /// pairs the SRDF disables; without an SRDF, except the pairs joined directly by a
    /// joint (which always touch at the joint).
    ///
    /// # Errors
    /// [`ArmError::UnknownLink`] when the sphere model or the SRDF names a link the
    /// robot does not have.
    pub fn new(
        robot: &Robot,
        spheres: &SphereModel,
        disabled: Option<&DisabledPairs>,
    ) -> Result<ArmModel, ArmError> {
        let order = robot.tree_order()?;
        let mut position = vec![0usize; robot.links.len()];
        for (k, &(li, _)) in order.iter().enumerate() {
            position[li] = k;
        }
        let index_of: HashMap<&str, usize> = order
            .iter()
            .enumerate()
            .map(|(k, &(li, _))| (robot.links[li].as_str(), k))
            .collect();
        // Active joints become coordinates in tree order.
        let mut joint_names = Vec::new();
        let mut lower = Vec::new();
        let mut upper = Vec::new();
        let mut coordinate: HashMap<&str, usize> = HashMap::new();
        for &(_, j) in &order {
            if let Some(j) = j.map(|j| &robot.joints[j])
                && j.is_active()
            {
                coordinate.insert(j.name.as_str(), joint_names.len());
                joint_names.push(j.name.clone());
                let (lo, hi) = j.limits.unwrap_or((0.0, 0.0));
                lower.push(lo);
                upper.push(hi);
            }
        }
        let locked_value = |name: &str| {
            robot
                .joints
                .iter()
                .find(|j| j.name == name)
                .and_then(|j| j.locked)
        };
        let mut links = Vec::with_capacity(order.len());
        for &(li, j) in &order {
            let name = robot.links[li].clone();
            let Some(j) = j.map(|j| &robot.joints[j]) else {
                links.push(Link {
                    name,
                    parent: None,
                    origin: Transform::IDENTITY,
                    motion: Motion::Fixed,
                });
                continue;
            };
            let mut origin = Transform {
                rotation: rpy_matrix(j.rpy),
                translation: DVec3::from_array(j.xyz),
            };
            let axis = DVec3::from_array(j.axis);
            // The variable driving the joint, or its constant value when it is locked or
            // mimics a locked joint.
            let drive: Option<Result<JointVariable, f64>> = if j.kind == JointKind::Fixed {
                None
            } else if let Some(v) = j.locked {
                Some(Err(v))
            } else if let Some(m) = &j.mimic {
                match locked_value(&m.joint) {
                    Some(v) => Some(Err(m.multiplier * v + m.offset)),
                    None => Some(Ok(JointVariable {
                        index: coordinate[m.joint.as_str()],
                        multiplier: m.multiplier,
                        offset: m.offset,
                    })),
                }
            } else {
                Some(Ok(JointVariable {
                    index: coordinate[j.name.as_str()],
                    multiplier: 1.0,
                    offset: 0.0,
                }))
            };
            let revolute = matches!(j.kind, JointKind::Revolute | JointKind::Continuous);
            let motion = match drive {
                None => Motion::Fixed,
                Some(Err(value)) => {
                    let m = if revolute {
                        Motion::Revolute {
                            axis,
                            variable: JointVariable {
                                index: 0,
                                multiplier: 0.0,
                                offset: value,
                            },
                        }
                    } else {
                        Motion::Prismatic {
                            axis,
                            variable: JointVariable {
                                index: 0,
                                multiplier: 0.0,
                                offset: value,
                            },
                        }
                    };
                    origin = origin.compose(&m.transform(&[0.0]));
                    Motion::Fixed
                }
                Some(Ok(variable)) if revolute => Motion::Revolute { axis, variable },
                Some(Ok(variable)) => Motion::Prismatic { axis, variable },
            };
            links.push(Link {
                name,
                parent: Some(index_of[j.parent.as_str()]),
                origin,
                motion,
            });
        }
        let mut all_spheres = Vec::new();
        let mut sphere_links = Vec::new();
        for (lname, ss) in &spheres.links {
            let Some(&link) = index_of.get(lname.as_str()) else {
                return Err(ArmError::UnknownLink {
                    file: spheres.file.clone(),
                    link: lname.clone(),
                    robot: robot.name.clone(),
                });
            };
            let start = all_spheres.len();
            for s in ss {
                all_spheres.push((DVec3::from_array(s.center), s.radius));
            }
            let range = start..all_spheres.len();
            let (bound_center, bound_radius) = bounding_sphere(&all_spheres[range.clone()]);
            sphere_links.push(SphereLink {
                link,
                spheres: range,
                bound_center,
                bound_radius,
            });
        }
        if let Some(d) = disabled {
            for (a, b) in &d.pairs {
                for l in [a, b] {
                    if !index_of.contains_key(l.as_str()) {
                        return Err(ArmError::UnknownLink {
                            file: d.file.clone(),
                            link: l.clone(),
                            robot: robot.name.clone(),
                        });
                    }
                }
            }
        }
        let mut self_pairs = Vec::new();
        for i in 0..sphere_links.len() {
            for k in i + 1..sphere_links.len() {
                let (a, b) = (sphere_links[i].link, sphere_links[k].link);
                let skip = match disabled {
                    Some(d) => d.contains(&links[a].name, &links[b].name),
                    None => links[a].parent == Some(b) || links[b].parent == Some(a),
                };
                if !skip {
                    self_pairs.push((i, k));
                }
            }
        }
        let mut check_order: Vec<usize> = (0..sphere_links.len()).collect();
        check_order.sort_by_key(|&i| std::cmp::Reverse(sphere_links[i].link));
        Ok(ArmModel {
            name: robot.name.clone(),
            joint_names,
            lower,
            upper,
            links,
            spheres: all_spheres,
            sphere_links,
            self_pairs,
            check_order,
        })
    }

    /// Reads the robot from `urdf`, its spheres from `spherised_urdf` (which may be the
    /// same text) and the disabled pairs from `srdf`; the strings after each text name
    /// the files in errors.
    pub fn from_texts(
        (urdf, urdf_file): (&str, &str),
        (spherised_urdf, spheres_file): (&str, &str),
        srdf: Option<(&str, &str)>,
    ) -> Result<ArmModel, ArmError> {
        let robot = Robot::from_urdf(urdf, urdf_file)?;
        let spheres = SphereModel::from_urdf(spherised_urdf, spheres_file)?;
        let disabled = srdf
            .map(|(text, file)| DisabledPairs::from_srdf(text, file))
            .transpose()?;
        Self::new(&robot, &spheres, disabled.as_ref())
    }

    /// Reads a robot from files: kinematics from `urdf`, spheres from `spherised_urdf`,
    /// disabled pairs from `srdf`.
    pub fn from_files(
        urdf: &std::path::Path,
        spherised_urdf: &std::path::Path,
        srdf: Option<&std::path::Path>,
    ) -> Result<ArmModel, ArmError> {
        let robot = Robot::from_urdf_file(urdf)?;
        let spheres = SphereModel::from_urdf_file(spherised_urdf)?;
        let disabled = srdf.map(DisabledPairs::from_srdf_file).transpose()?;
        Self::new(&robot, &spheres, disabled.as_ref())
    }

    /// The robot's name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The number of configuration coordinates (active joints).
    pub fn dof(&self) -> usize {
        self.joint_names.len()
    }

    /// The active joints' names, in configuration order.
    pub fn joint_names(&self) -> &[String] {
        &self.joint_names
    }

    /// The lower joint limits.
    pub fn lower(&self) -> &[f64] {
        &self.lower
    }

    /// The upper joint limits.
    pub fn upper(&self) -> &[f64] {
        &self.upper
    }

    /// The links in tree order.
    pub fn links(&self) -> &[Link] {
        &self.links
    }

    /// All spheres as (centre in its link frame, radius), grouped by link in the sphere
    /// model's order.
    pub fn spheres(&self) -> &[(DVec3, f64)] {
        &self.spheres
    }

    /// The links that carry spheres, in the sphere model's order.
    pub fn sphere_links(&self) -> &[SphereLink] {
        &self.sphere_links
    }

    /// The self-collision pairs, as indices into [`ArmModel::sphere_links`].
    pub fn self_pairs(&self) -> &[(usize, usize)] {
        &self.self_pairs
    }

    /// The self-collision pairs by link name.
    pub fn self_pair_names(&self) -> Vec<(&str, &str)> {
        self.self_pairs
            .iter()
            .map(|&(a, b)| {
                (
                    self.links[self.sphere_links[a].link].name.as_str(),
                    self.links[self.sphere_links[b].link].name.as_str(),
                )
            })
            .collect()
    }

    /// Whether `q` lies within the joint limits (and has one value per joint).
    pub fn within_limits(&self, q: &[f64]) -> bool {
        q.len() == self.dof()
            && q.iter()
                .zip(self.lower.iter().zip(&self.upper))
                .all(|(v, (lo, hi))| *v >= *lo && *v <= *hi)
    }

    /// Every link's world pose in configuration `q` (tree order; the root at the
    /// identity), in f64. `q` must have [`ArmModel::dof`] values.
    pub fn link_poses(&self, q: &[f64]) -> Vec<Transform> {
        let mut poses: Vec<Transform> = Vec::with_capacity(self.links.len());
        for link in &self.links {
            let pose = match link.parent {
                None => link.origin,
                Some(p) => poses[p]
                    .compose(&link.origin)
                    .compose(&link.motion.transform(q)),
            };
            poses.push(pose);
        }
        poses
    }

    /// Every sphere's world centre and radius `[x, y, z, r]` in configuration `q`, in the
    /// sphere model's order (for the Panda: VAMP's `fk` order).
    pub fn sphere_centers(&self, q: &[f64]) -> Vec<[f64; 4]> {
        let poses = self.link_poses(q);
        let mut out = Vec::with_capacity(self.spheres.len());
        for sl in &self.sphere_links {
            for &(c, r) in &self.spheres[sl.spheres.clone()] {
                let w = poses[sl.link].apply(c);
                out.push([w.x, w.y, w.z, r]);
            }
        }
        out
    }

    /// The order in which links are checked, as indices into
    /// [`ArmModel::sphere_links`]: the far end of the tree first (VAMP's
    /// order: the hand moves most and collides most often).
    pub fn check_order(&self) -> &[usize] {
        &self.check_order
    }

    /// For every link, the nearest ancestor (or itself) whose frame moves with a joint
    /// coordinate — or the root — and the constant transform from that frame to the link.
    /// The vectorised kinematics computes only those frames.
    pub fn rigid_offsets(&self) -> Vec<(usize, Transform)> {
        let mut out: Vec<(usize, Transform)> = Vec::with_capacity(self.links.len());
        for (i, link) in self.links.iter().enumerate() {
            let entry = match (link.parent, link.motion) {
                (None, _) => (i, Transform::IDENTITY),
                (Some(_), Motion::Revolute { .. } | Motion::Prismatic { .. }) => {
                    (i, Transform::IDENTITY)
                }
                (Some(p), Motion::Fixed) => {
                    let (f, t) = out[p];
                    (f, t.compose(&link.origin))
                }
            };
            out.push(entry);
        }
        out
    }
}

/// A sphere containing all of `spheres`: centred at the middle of their bounding box.
fn bounding_sphere(spheres: &[(DVec3, f64)]) -> (DVec3, f64) {
    let mut lo = DVec3::splat(f64::INFINITY);
    let mut hi = DVec3::splat(f64::NEG_INFINITY);
    for &(c, r) in spheres {
        lo = lo.min(c - DVec3::splat(r));
        hi = hi.max(c + DVec3::splat(r));
    }
    let center = (lo + hi) * 0.5;
    let radius = spheres
        .iter()
        .map(|&(c, r)| (c - center).length() + r)
        .fold(0.0, f64::max);
    (center, radius)
}
