//! Reading robots from URDF, sphere models from spherised URDF, and disabled collision
//! pairs from SRDF.
//!
//! The XML is parsed by `roxmltree` (a read-only tree with source positions, so every
//! error names its line); this module only interprets the elements URDF and SRDF define:
//! `<link>`, `<joint>` with `<origin>`, `<parent>`, `<child>`, `<axis>`, `<limit>` and
//! `<mimic>`, `<collision>` with `<geometry><sphere>`, and SRDF's `<disable_collisions>`
//! and `<enable_collisions>`. Visual, inertial, transmission and Gazebo elements are
//! ignored because they do not affect kinematics or collision.

use crate::ArmError;
use roxmltree::{Document, Node};
use std::collections::HashMap;

/// The kind of a URDF joint.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum JointKind {
    /// Rigid: the child moves with the parent.
    Fixed,
    /// Rotation about the axis, within limits.
    Revolute,
    /// Rotation about the axis without limits (planned in [-π, π]).
    Continuous,
    /// Translation along the axis, within limits.
    Prismatic,
}

/// A joint that copies another: `q = multiplier · q_master + offset` (URDF `<mimic>`).
#[derive(Clone, Debug, PartialEq)]
pub struct Mimic {
    /// The joint copied.
    pub joint: String,
    /// Its factor (default 1).
    pub multiplier: f64,
    /// Its offset (default 0).
    pub offset: f64,
}

/// One URDF joint: the child link's frame relative to the parent's is
/// `Trans(xyz) · Rot_rpy(rpy) · Motion(axis, q)`.
#[derive(Clone, Debug, PartialEq)]
pub struct Joint {
    /// The joint's name.
    pub name: String,
    /// Its kind.
    pub kind: JointKind,
    /// The parent link.
    pub parent: String,
    /// The child link.
    pub child: String,
    /// `<origin xyz>` (default 0).
    pub xyz: [f64; 3],
    /// `<origin rpy>` (default 0): roll, pitch, yaw about fixed x, y, z.
    pub rpy: [f64; 3],
    /// The unit axis of motion (default +x, as URDF says).
    pub axis: [f64; 3],
    /// Lower and upper position limit (revolute and prismatic; continuous gets [-π, π]).
    pub limits: Option<(f64, f64)>,
    /// Set when the joint mimics another.
    pub mimic: Option<Mimic>,
    /// Set when the user locked the joint at a value ([`Robot::lock_joint`]): it then
    /// behaves as a fixed joint at that position.
    pub locked: Option<f64>,
    /// The line of the `<joint>` element, for messages.
    pub line: u32,
}

impl Joint {
    /// Whether the joint contributes a coordinate to the configuration: movable, not
    /// locked and not a mimic.
    pub fn is_active(&self) -> bool {
        self.kind != JointKind::Fixed && self.locked.is_none() && self.mimic.is_none()
    }
}

/// A robot's kinematic tree as read from URDF: link names and joints, in document order.
#[derive(Clone, Debug, PartialEq)]
pub struct Robot {
    /// `<robot name>`.
    pub name: String,
    /// The file it was read from (for messages).
    pub file: String,
    /// The links, in document order.
    pub links: Vec<String>,
    /// The joints, in document order.
    pub joints: Vec<Joint>,
}

/// A sphere in a link's frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sphere {
    /// Centre, in the link frame.
    pub center: [f64; 3],
    /// Radius.
    pub radius: f64,
}

/// The collision spheres of each link, as read from a spherised URDF (every
/// `<collision>` a `<sphere>`), links in document order, spheres in listed order.
#[derive(Clone, Debug, PartialEq)]
pub struct SphereModel {
    /// The file it was read from.
    pub file: String,
    /// `(link, spheres)` for every link with at least one sphere.
    pub links: Vec<(String, Vec<Sphere>)>,
}

/// Link pairs whose collisions are not checked, as read from an SRDF.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct DisabledPairs {
    /// The file it was read from.
    pub file: String,
    /// The pairs (each as given; order within a pair does not matter).
    pub pairs: Vec<(String, String)>,
}

/// Reads a file into a string, naming the file on failure.
pub fn read_file(path: &std::path::Path) -> Result<String, ArmError> {
    std::fs::read_to_string(path).map_err(|source| ArmError::Io {
        file: path.display().to_string(),
        source,
    })
}

struct Ctx<'a> {
    file: &'a str,
    doc: &'a Document<'a>,
}

impl Ctx<'_> {
    fn line(&self, node: Node) -> u32 {
        self.doc.text_pos_at(node.range().start).row
    }

    fn missing(&self, node: Node, what: impl Into<String>) -> ArmError {
        ArmError::Missing {
            file: self.file.to_string(),
            line: self.line(node),
            element: node.tag_name().name().to_string(),
            what: what.into(),
        }
    }

    fn bad(
        &self,
        node: Node,
        attribute: &'static str,
        value: &str,
        expected: &'static str,
    ) -> ArmError {
        ArmError::BadValue {
            file: self.file.to_string(),
            line: self.line(node),
            element: node.tag_name().name().to_string(),
            attribute,
            value: value.to_string(),
            expected,
        }
    }

    fn structure(&self, node: Node, problem: String) -> ArmError {
        ArmError::Structure {
            file: self.file.to_string(),
            line: self.line(node),
            problem,
        }
    }

    fn attr<'n>(&self, node: Node<'n, '_>, name: &'static str) -> Result<&'n str, ArmError> {
        node.attribute(name)
            .ok_or_else(|| self.missing(node, format!("attribute \"{name}\"")))
    }

    fn number(&self, node: Node, name: &'static str) -> Result<f64, ArmError> {
        let text = self.attr(node, name)?;
        parse_finite(text).ok_or_else(|| self.bad(node, name, text, "expected a finite number"))
    }

    fn optional_number(
        &self,
        node: Node,
        name: &'static str,
        default: f64,
    ) -> Result<f64, ArmError> {
        match node.attribute(name) {
            None => Ok(default),
            Some(_) => self.number(node, name),
        }
    }

    fn triple(
        &self,
        node: Node,
        name: &'static str,
        default: [f64; 3],
    ) -> Result<[f64; 3], ArmError> {
        let Some(text) = node.attribute(name) else {
            return Ok(default);
        };
        let parts: Option<Vec<f64>> = text.split_whitespace().map(parse_finite).collect();
        match parts.as_deref() {
            Some(&[a, b, c]) => Ok([a, b, c]),
            _ => Err(self.bad(node, name, text, "expected three finite numbers")),
        }
    }
}

fn parse_finite(text: &str) -> Option<f64> {
    text.trim().parse::<f64>().ok().filter(|v| v.is_finite())
}

fn child<'a, 'i>(node: Node<'a, 'i>, name: &str) -> Option<Node<'a, 'i>> {
    node.children()
        .find(|c| c.is_element() && c.tag_name().name() == name)
}

fn children<'a, 'i: 'a>(node: Node<'a, 'i>, name: &'a str) -> impl Iterator<Item = Node<'a, 'i>> {
    node.children()
        .filter(move |c| c.is_element() && c.tag_name().name() == name)
}

fn parse_robot_root<'a>(doc: &'a Document<'a>, file: &str) -> Result<Node<'a, 'a>, ArmError> {
    let root = doc.root_element();
    if root.tag_name().name() != "robot" {
        return Err(ArmError::NotARobot {
            file: file.to_string(),
            line: doc.text_pos_at(root.range().start).row,
            found: root.tag_name().name().to_string(),
        });
    }
    Ok(root)
}

fn parse_xml<'a>(text: &'a str, file: &str) -> Result<Document<'a>, ArmError> {
    Document::parse(text).map_err(|source| ArmError::Xml {
        file: file.to_string(),
        source,
    })
}

impl Robot {
    /// Reads the kinematic tree from URDF text; `file` names it in errors.
    ///
    /// # Errors
    /// Malformed XML, a missing or non-numeric attribute, an unsupported joint type
    /// (`floating`, `planar`), a revolute or prismatic joint without `<limit lower upper>`
    /// or with `lower > upper`, a zero axis, duplicate names, joints naming links that do
    /// not exist, a mimic of a joint that is not movable, or links that do not form one
    /// tree. Each error names the file and the line.
    pub fn from_urdf(text: &str, file: &str) -> Result<Robot, ArmError> {
        let doc = parse_xml(text, file)?;
        let cx = Ctx { file, doc: &doc };
        let root = parse_robot_root(&doc, file)?;
        let name = cx.attr(root, "name")?.to_string();
        let mut links = Vec::new();
        let mut link_line = HashMap::new();
        for l in children(root, "link") {
            let n = cx.attr(l, "name")?.to_string();
            if link_line.insert(n.clone(), cx.line(l)).is_some() {
                return Err(cx.structure(l, format!("link \"{n}\" is defined twice")));
            }
            links.push(n);
        }
        let mut joints: Vec<Joint> = Vec::new();
        let mut joint_nodes = Vec::new();
        for j in children(root, "joint") {
            let jname = cx.attr(j, "name")?.to_string();
            if joints.iter().any(|o| o.name == jname) {
                return Err(cx.structure(j, format!("joint \"{jname}\" is defined twice")));
            }
            let kind_text = cx.attr(j, "type")?;
            let kind = match kind_text {
                "fixed" => JointKind::Fixed,
                "revolute" => JointKind::Revolute,
                "continuous" => JointKind::Continuous,
                "prismatic" => JointKind::Prismatic,
                other => {
                    return Err(ArmError::UnsupportedJoint {
                        file: file.to_string(),
                        line: cx.line(j),
                        joint: jname,
                        kind: other.to_string(),
                    });
                }
            };
            let link_of = |tag: &str| -> Result<String, ArmError> {
                let node = child(j, tag).ok_or_else(|| cx.missing(j, format!("<{tag}>")))?;
                let l = cx.attr(node, "link")?;
                if !link_line.contains_key(l) {
                    return Err(cx.structure(
                        node,
                        format!("joint \"{jname}\" names {tag} link \"{l}\", which is not defined"),
                    ));
                }
                Ok(l.to_string())
            };
            let parent = link_of("parent")?;
            let child_link = link_of("child")?;
            let (xyz, rpy) = match child(j, "origin") {
                Some(o) => (
                    cx.triple(o, "xyz", [0.0; 3])?,
                    cx.triple(o, "rpy", [0.0; 3])?,
                ),
                None => ([0.0; 3], [0.0; 3]),
            };
            let mut axis = [1.0, 0.0, 0.0];
            if let Some(a) = child(j, "axis") {
                let raw = cx.triple(a, "xyz", [1.0, 0.0, 0.0])?;
                let len = (raw[0] * raw[0] + raw[1] * raw[1] + raw[2] * raw[2]).sqrt();
                if kind != JointKind::Fixed {
                    if len < 1e-12 {
                        let text = a.attribute("xyz").unwrap_or_default();
                        return Err(cx.bad(
                            a,
                            "xyz",
                            text,
                            "a movable joint needs a non-zero axis",
                        ));
                    }
                    axis = [raw[0] / len, raw[1] / len, raw[2] / len];
                }
            }
            let limits = match kind {
                JointKind::Revolute | JointKind::Prismatic => {
                    let l = child(j, "limit")
                        .ok_or_else(|| cx.missing(j, "<limit> (required for this type)"))?;
                    let lower = cx.optional_number(l, "lower", 0.0)?;
                    let upper = cx.optional_number(l, "upper", 0.0)?;
                    if lower > upper {
                        let text = l.attribute("upper").unwrap_or_default();
                        return Err(cx.bad(l, "upper", text, "upper must be at least lower"));
                    }
                    Some((lower, upper))
                }
                JointKind::Continuous => Some((-std::f64::consts::PI, std::f64::consts::PI)),
                JointKind::Fixed => None,
            };
            let mimic = match child(j, "mimic") {
                Some(m) if kind != JointKind::Fixed => Some(Mimic {
                    joint: cx.attr(m, "joint")?.to_string(),
                    multiplier: cx.optional_number(m, "multiplier", 1.0)?,
                    offset: cx.optional_number(m, "offset", 0.0)?,
                }),
                // A mimic tag on a fixed joint (the Panda's fingers) has no effect.
                _ => None,
            };
            joints.push(Joint {
                name: jname,
                kind,
                parent,
                child: child_link,
                xyz,
                rpy,
                axis,
                limits,
                mimic,
                locked: None,
                line: cx.line(j),
            });
            joint_nodes.push(j);
        }
        for (j, node) in joints.iter().zip(&joint_nodes) {
            if let Some(m) = &j.mimic {
                let ok = joints
                    .iter()
                    .any(|o| o.name == m.joint && o.kind != JointKind::Fixed && o.mimic.is_none());
                if !ok {
                    return Err(cx.structure(
                        *node,
                        format!(
                            "joint \"{}\" mimics \"{}\", which is not a movable, non-mimic joint",
                            j.name, m.joint
                        ),
                    ));
                }
            }
        }
        let robot = Robot {
            name,
            file: file.to_string(),
            links,
            joints,
        };
        robot.tree_order()?;
        Ok(robot)
    }

    /// Reads a URDF file.
    pub fn from_urdf_file(path: &std::path::Path) -> Result<Robot, ArmError> {
        Self::from_urdf(&read_file(path)?, &path.display().to_string())
    }

    /// The root link's name (the one that is no joint's child).
    pub fn root(&self) -> &str {
        let order = self.tree_order().expect("checked when the robot was read");
        &self.links[order[0].0]
    }

    /// The links in tree order (every parent before its children, siblings in document
    /// order), each with the index of the joint that leads to it (`None` for the root).
    pub fn tree_order(&self) -> Result<Vec<(usize, Option<usize>)>, ArmError> {
        let index: HashMap<&str, usize> = self
            .links
            .iter()
            .enumerate()
            .map(|(i, l)| (l.as_str(), i))
            .collect();
        let mut parent_joint: Vec<Option<usize>> = vec![None; self.links.len()];
        for (ji, j) in self.joints.iter().enumerate() {
            let c = index[j.child.as_str()];
            if let Some(other) = parent_joint[c] {
                return Err(ArmError::NotATree {
                    file: self.file.clone(),
                    problem: format!(
                        "link \"{}\" is the child of both joint \"{}\" and joint \"{}\"",
                        j.child, self.joints[other].name, j.name
                    ),
                });
            }
            parent_joint[c] = Some(ji);
        }
        let roots: Vec<usize> = (0..self.links.len())
            .filter(|&i| parent_joint[i].is_none())
            .collect();
        if roots.len() != 1 {
            let names: Vec<&str> = roots.iter().map(|&i| self.links[i].as_str()).collect();
            return Err(ArmError::NotATree {
                file: self.file.clone(),
                problem: format!(
                    "expected exactly one root link (a link that is no joint's child), found {}: {:?}",
                    roots.len(),
                    names
                ),
            });
        }
        let mut order = vec![(roots[0], None)];
        let mut head = 0;
        while head < order.len() {
            let link = &self.links[order[head].0];
            for (ji, j) in self.joints.iter().enumerate() {
                if &j.parent == link {
                    order.push((index[j.child.as_str()], Some(ji)));
                }
            }
            head += 1;
        }
        if order.len() != self.links.len() {
            return Err(ArmError::NotATree {
                file: self.file.clone(),
                problem: "some links are not reachable from the root (a cycle of joints)"
                    .to_string(),
            });
        }
        Ok(order)
    }

    /// The active joints (the configuration's coordinates), in tree order.
    pub fn active_joints(&self) -> Vec<&Joint> {
        self.tree_order()
            .expect("checked when the robot was read")
            .iter()
            .filter_map(|&(_, j)| j.map(|j| &self.joints[j]))
            .filter(|j| j.is_active())
            .collect()
    }

    /// Locks a movable joint at `value`, so it behaves as a fixed joint at that position
    /// and drops out of the configuration (a Fetch's wheels and head, say). Joints that
    /// mimic it follow it at that value.
    ///
    /// # Errors
    /// [`ArmError::UnknownJoint`] when no active joint has this name.
    pub fn lock_joint(&mut self, name: &str, value: f64) -> Result<(), ArmError> {
        match self
            .joints
            .iter_mut()
            .find(|j| j.name == name && j.is_active())
        {
            Some(j) => {
                j.locked = Some(value);
                Ok(())
            }
            None => Err(ArmError::UnknownJoint {
                joint: name.to_string(),
                robot: self.name.clone(),
            }),
        }
    }
}

impl SphereModel {
    /// Reads the spheres of every link from a spherised URDF: each `<collision>` must
    /// hold a `<sphere radius>`; its `<origin xyz>` is the centre in the link frame.
    ///
    /// # Errors
    /// Malformed XML, a collision geometry other than a sphere, a negative or missing
    /// radius, a bad origin; each names the file and the line.
    pub fn from_urdf(text: &str, file: &str) -> Result<SphereModel, ArmError> {
        let doc = parse_xml(text, file)?;
        let cx = Ctx { file, doc: &doc };
        let root = parse_robot_root(&doc, file)?;
        let mut links = Vec::new();
        for l in children(root, "link") {
            let name = cx.attr(l, "name")?.to_string();
            let mut spheres = Vec::new();
            for c in children(l, "collision") {
                let g = child(c, "geometry").ok_or_else(|| cx.missing(c, "<geometry>"))?;
                let shape = g
                    .children()
                    .find(|n| n.is_element())
                    .ok_or_else(|| cx.missing(g, "shape element"))?;
                if shape.tag_name().name() != "sphere" {
                    return Err(ArmError::NotASphere {
                        file: file.to_string(),
                        line: cx.line(shape),
                        link: name,
                        geometry: shape.tag_name().name().to_string(),
                    });
                }
                let radius = cx.number(shape, "radius")?;
                if radius < 0.0 {
                    let text = shape.attribute("radius").unwrap_or_default();
                    return Err(cx.bad(shape, "radius", text, "a radius must be at least 0"));
                }
                let center = match child(c, "origin") {
                    Some(o) => cx.triple(o, "xyz", [0.0; 3])?,
                    None => [0.0; 3],
                };
                spheres.push(Sphere { center, radius });
            }
            if !spheres.is_empty() {
                links.push((name, spheres));
            }
        }
        Ok(SphereModel {
            file: file.to_string(),
            links,
        })
    }

    /// Reads a spherised URDF file.
    pub fn from_urdf_file(path: &std::path::Path) -> Result<SphereModel, ArmError> {
        Self::from_urdf(&read_file(path)?, &path.display().to_string())
    }

    /// The number of spheres.
    pub fn sphere_count(&self) -> usize {
        self.links.iter().map(|(_, s)| s.len()).sum()
    }
}

impl DisabledPairs {
    /// Reads `<disable_collisions link1 link2>` from SRDF text; a later
    /// `<enable_collisions link1 link2>` re-enables a pair.
    ///
    /// # Errors
    /// Malformed XML, a root that is not `<robot>`, or an element without `link1` or
    /// `link2`; each names the file and the line.
    pub fn from_srdf(text: &str, file: &str) -> Result<DisabledPairs, ArmError> {
        let doc = parse_xml(text, file)?;
        let cx = Ctx { file, doc: &doc };
        let root = parse_robot_root(&doc, file)?;
        let mut pairs: Vec<(String, String)> = Vec::new();
        for e in root.children().filter(|n| n.is_element()) {
            let tag = e.tag_name().name();
            if tag != "disable_collisions" && tag != "enable_collisions" {
                continue;
            }
            let a = cx.attr(e, "link1")?.to_string();
            let b = cx.attr(e, "link2")?.to_string();
            let same = |p: &(String, String)| (p.0 == a && p.1 == b) || (p.0 == b && p.1 == a);
            if tag == "disable_collisions" {
                if !pairs.iter().any(same) {
                    pairs.push((a, b));
                }
            } else {
                pairs.retain(|p| !same(p));
            }
        }
        Ok(DisabledPairs {
            file: file.to_string(),
            pairs,
        })
    }

    /// Reads an SRDF file.
    pub fn from_srdf_file(path: &std::path::Path) -> Result<DisabledPairs, ArmError> {
        Self::from_srdf(&read_file(path)?, &path.display().to_string())
    }

    /// Whether the pair is disabled (in either order).
    pub fn contains(&self, a: &str, b: &str) -> bool {
        self.pairs
            .iter()
            .any(|p| (p.0 == a && p.1 == b) || (p.0 == b && p.1 == a))
    }
}
