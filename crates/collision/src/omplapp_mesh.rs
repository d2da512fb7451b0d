//! Meshes as OMPL.app sees them: its triangles and its robot reference point, for a
//! user's own mesh files.
//!
//! OMPL.app reads a mesh through assimp with the flags `GenNormals | Triangulate |
//! JoinIdenticalVertices | SortByPType | OptimizeGraph`, hands the triangles to FCL and
//! moves the robot so that the **mean of assimp's vertex list** sits at the origin of the
//! robot's frame (`RigidBodyGeometry::getRobotCenter` → `scene::sceneCenter`). That list is
//! not the set of distinct positions: the file's faces arrive with one vertex per corner,
//! and assimp's join step merges two corners of one mesh only when their positions are
//! the same *and* their normals and first texture coordinates agree. So a vertex shared
//! by faces with different normals counts once per normal, a vertex shared by two meshes
//! of one file counts once per mesh, and a mesh drawn by several scene nodes counts once
//! per node. The sum is taken in `f32`, in scene order, and multiplied by `1/n`.
//! This module reproduces that pipeline (assimp 5.2.5, the version Debian's OMPL.app
//! stack uses) for Wavefront OBJ, COLLADA, STL and OFF; `docs/omplapp-format.md` lists
//! each rule with its source, and what is not reproduced (then the reference point is
//! [`ReferencePoint::NotReproduced`] with the reason, and the cfg key
//! `problem.robot_centre` gives it instead).
//!
//! ## Example
//!
//! ```
//! use piano_collision::omplapp_mesh::{MeshFormat, OmplAppMesh, ReferencePoint};
//!
//! // A unit cube written with 8 shared positions: assimp gives each corner of each face
//! // its face's normal, so the 8 positions become 24 vertices (3 normals each).
//! let obj = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 0 0 1\nv 1 0 1\nv 1 1 1\nv 0 1 1\n\
//!            f 1 4 3 2\nf 5 6 7 8\nf 1 2 6 5\nf 2 3 7 6\nf 3 4 8 7\nf 4 1 5 8\n";
//! let mesh = OmplAppMesh::parse(obj.as_bytes(), "cube.obj", MeshFormat::Obj).unwrap();
//! assert_eq!(mesh.triangles.triangles.len(), 12);
//! let ReferencePoint::Computed { point, vertices } = mesh.reference_point else { panic!() };
//! assert_eq!(vertices, 24);
//! assert_eq!(point.to_array(), [0.5, 0.5, 0.5]);
//! ```

use crate::{CollisionError, TriangleMesh};
use piano_cspace::text::quoted;
use piano_geom::Vec3;
use std::collections::HashMap;
use std::path::Path;

/// The mesh formats this module reads the way OMPL.app (assimp) does.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MeshFormat {
    /// Wavefront `.obj`.
    Obj,
    /// COLLADA `.dae`.
    Collada,
    /// STL, ASCII or binary.
    Stl,
    /// Object File Format `.off`.
    Off,
}

impl MeshFormat {
    /// The format assimp picks for a file name (by its extension, as assimp does first).
    pub fn from_path(path: &Path) -> Option<Self> {
        let ext = path.extension()?.to_string_lossy().to_ascii_lowercase();
        match ext.as_str() {
            "obj" => Some(Self::Obj),
            "dae" => Some(Self::Collada),
            "stl" => Some(Self::Stl),
            "off" => Some(Self::Off),
            _ => None,
        }
    }
}

/// OMPL.app's robot reference point of a mesh file, or why piano cannot reproduce it.
#[derive(Clone, Debug, PartialEq)]
pub enum ReferencePoint {
    /// The mean of assimp's vertex list, computed as OMPL.app computes it.
    Computed {
        /// The point (an `f32` result, widened).
        point: Vec3,
        /// How many vertices the mean is over (assimp's count after its join step).
        vertices: usize,
    },
    /// The file uses a feature whose effect on assimp's vertex list piano does not
    /// reproduce; the text says which.
    NotReproduced(String),
}

/// A mesh file read the way OMPL.app reads it.
#[derive(Clone, Debug)]
pub struct OmplAppMesh {
    /// The triangles OMPL.app gives FCL (node transforms applied in `f32`, as assimp's
    /// `f32` vertices; lines and points are not triangles and are left out).
    pub triangles: TriangleMesh,
    /// The robot reference point the file gives in OMPL.app.
    pub reference_point: ReferencePoint,
}

impl OmplAppMesh {
    /// Reads a mesh file, its format chosen by its extension ([`MeshFormat::from_path`]).
    ///
    /// # Errors
    /// [`CollisionError::File`] naming the file: an extension piano does not read (the
    /// message lists the ones it does), a read error, or what [`OmplAppMesh::parse`]
    /// reports.
    pub fn load(path: &Path) -> Result<Self, CollisionError> {
        let source = path.display().to_string();
        let Some(format) = MeshFormat::from_path(path) else {
            return Err(CollisionError::File {
                path: source,
                message: "piano reads OMPL.app meshes as .obj, .dae (COLLADA), .stl and .off; \
                          convert this one to one of them (the triangles and the reference point \
                          are then those of the converted file)"
                    .into(),
            });
        };
        let bytes = crate::read_input(path).map_err(|e| CollisionError::File {
            path: source.clone(),
            message: format!("cannot read the mesh: {e}"),
        })?;
        Self::parse(&bytes, &source, format)
    }

    /// Parses a mesh file's bytes (`source` names it in messages).
    ///
    /// # Errors
    /// [`CollisionError::File`] naming `source` and, for text formats, the line: syntax
    /// the format does not allow, an index out of range, a non-finite vertex, no
    /// triangles at all.
    pub fn parse(bytes: &[u8], source: &str, format: MeshFormat) -> Result<Self, CollisionError> {
        let scene = match format {
            MeshFormat::Obj => read_obj(bytes, source)?,
            MeshFormat::Collada => read_collada(bytes, source)?,
            MeshFormat::Stl => read_stl(bytes, source)?,
            MeshFormat::Off => read_off(bytes, source)?,
        };
        scene.finish(source)
    }
}

// ------------------------------------------------------------------ numbers

/// assimp's `fast_atoreal_move<float>`: integer part as a `u64` rounded to `f32`, up to
/// 15 decimals as an `f64` rounded to `f32` and added in `f32`, an exponent applied as
/// `f32` `powf(10, e)`. It is not always the correctly rounded `f32` of the text, so
/// piano parses as assimp does. Returns the value and the bytes consumed.
fn ai_atof(s: &[u8], check_comma: bool) -> Option<(f32, usize)> {
    const TABLE: [f64; 16] = [
        0.0,
        0.1,
        0.01,
        0.001,
        0.0001,
        0.00001,
        0.000001,
        0.0000001,
        0.00000001,
        0.000000001,
        0.0000000001,
        0.00000000001,
        0.000000000001,
        0.0000000000001,
        0.00000000000001,
        0.000000000000001,
    ];
    let mut i = 0;
    let neg = s.first() == Some(&b'-');
    if neg || s.first() == Some(&b'+') {
        i += 1;
    }
    let rest = &s[i..];
    let starts =
        |word: &[u8]| rest.len() >= word.len() && rest[..word.len()].eq_ignore_ascii_case(word);
    if starts(b"nan") {
        return Some((f32::NAN, i + 3));
    }
    if starts(b"inf") {
        let n = if starts(b"infinity") { 8 } else { 3 };
        return Some((
            if neg {
                f32::NEG_INFINITY
            } else {
                f32::INFINITY
            },
            i + n,
        ));
    }
    let digit = |k: usize| s.get(k).is_some_and(u8::is_ascii_digit);
    let point = |k: usize| s.get(k) == Some(&b'.') || (check_comma && s.get(k) == Some(&b','));
    if !(digit(i) || (point(i) && digit(i + 1))) {
        return None;
    }
    // strtoul10_64: digits into a u64; an overflow gives 0 (and stops there, as assimp).
    let ul = |mut k: usize, max: Option<usize>| -> (u64, usize, usize) {
        let (mut value, mut count) = (0u64, 0usize);
        while digit(k) {
            let Some(v) = value
                .checked_mul(10)
                .and_then(|v| v.checked_add(u64::from(s[k] - b'0')))
            else {
                return (0, k, count);
            };
            value = v;
            k += 1;
            count += 1;
            if max == Some(count) {
                while digit(k) {
                    k += 1;
                }
                break;
            }
        }
        (value, k, count)
    };
    let mut f = 0f32;
    if !point(i) {
        let (v, k, _) = ul(i, None);
        f = v as f32;
        i = k;
    }
    if point(i) && digit(i + 1) {
        let (v, k, count) = ul(i + 1, Some(15));
        f += (v as f64 * TABLE[count.min(15)]) as f32;
        i = k;
    } else if s.get(i) == Some(&b'.') {
        i += 1;
    }
    if matches!(s.get(i), Some(b'e' | b'E')) {
        i += 1;
        let eneg = s.get(i) == Some(&b'-');
        if eneg || s.get(i) == Some(&b'+') {
            i += 1;
        }
        if !digit(i) {
            return None;
        }
        let (v, k, _) = ul(i, None);
        let e = v as f32;
        f *= 10f32.powf(if eneg { -e } else { e });
        i = k;
    }
    Some((if neg { -f } else { f }, i))
}

/// One whitespace-separated token parsed as assimp parses numbers (the whole token must
/// be the number, or piano refuses it).
fn token_f32(tok: &str) -> Option<f32> {
    let (v, n) = ai_atof(tok.as_bytes(), true)?;
    (n == tok.len()).then_some(v)
}

// ------------------------------------------------------------------ assimp's data

type V3 = [f32; 3];
/// A row-major 4×4 matrix, as assimp's `aiMatrix4x4` (`a1..a4` is the first row).
type M4 = [[f32; 4]; 4];

const IDENTITY: M4 = [
    [1.0, 0.0, 0.0, 0.0],
    [0.0, 1.0, 0.0, 0.0],
    [0.0, 0.0, 1.0, 0.0],
    [0.0, 0.0, 0.0, 1.0],
];

/// `a * b` in `f32`, each entry summed over k in order (assimp's `operator*=`).
fn mul(a: &M4, b: &M4) -> M4 {
    let mut out = [[0f32; 4]; 4];
    for (i, row) in out.iter_mut().enumerate() {
        for (j, x) in row.iter_mut().enumerate() {
            *x = b[0][j] * a[i][0] + b[1][j] * a[i][1] + b[2][j] * a[i][2] + b[3][j] * a[i][3];
        }
    }
    out
}

/// `m * v` for a point, in `f32` (assimp's `aiMatrix4x4 * aiVector3D`).
fn apply(m: &M4, v: V3) -> V3 {
    let r = |k: usize| m[k][0] * v[0] + m[k][1] * v[1] + m[k][2] * v[2] + m[k][3];
    [r(0), r(1), r(2)]
}

/// The inverse of an affine matrix (computed in `f64`, rounded to `f32`; assimp inverts
/// in `f32`, so a joined node's vertices may differ in the last bit).
fn inverse(m: &M4) -> Option<M4> {
    let a = |i: usize, j: usize| f64::from(m[i][j]);
    let det = a(0, 0) * (a(1, 1) * a(2, 2) - a(1, 2) * a(2, 1))
        - a(0, 1) * (a(1, 0) * a(2, 2) - a(1, 2) * a(2, 0))
        + a(0, 2) * (a(1, 0) * a(2, 1) - a(1, 1) * a(2, 0));
    if det == 0.0 || !det.is_finite() {
        return None;
    }
    let c = |i: usize, j: usize| {
        // Cofactor of the 3×3 linear part, transposed into the inverse.
        let (r0, r1) = ((j + 1) % 3, (j + 2) % 3);
        let (c0, c1) = ((i + 1) % 3, (i + 2) % 3);
        (a(r0, c0) * a(r1, c1) - a(r0, c1) * a(r1, c0)) / det
    };
    let mut out = IDENTITY;
    let mut lin = [[0f64; 3]; 3];
    for (i, row) in lin.iter_mut().enumerate() {
        for (j, x) in row.iter_mut().enumerate() {
            *x = c(i, j);
        }
    }
    for i in 0..3 {
        let t = -(lin[i][0] * a(0, 3) + lin[i][1] * a(1, 3) + lin[i][2] * a(2, 3));
        for j in 0..3 {
            out[i][j] = lin[i][j] as f32;
        }
        out[i][3] = t as f32;
    }
    Some(out)
}

fn sub(a: V3, b: V3) -> V3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

/// `!(a > b)`: true also when `a` is NaN (assimp's comparison).
fn not_greater(a: f32, b: f32) -> bool {
    a.partial_cmp(&b) != Some(std::cmp::Ordering::Greater)
}

fn square_length(a: V3) -> f32 {
    a[0] * a[0] + a[1] * a[1] + a[2] * a[2]
}

/// One assimp mesh: per-vertex data and faces as index lists.
#[derive(Default, Clone)]
struct AiMesh {
    positions: Vec<V3>,
    /// Normals, when the file (or the face-normal step) gives them.
    normals: Option<Vec<V3>>,
    /// The first texture-coordinate channel, when the file gives one.
    uv0: Option<Vec<V3>>,
    faces: Vec<Vec<u32>>,
}

impl AiMesh {
    /// assimp's `GenFaceNormals` (after `Triangulate`): a mesh without normals that has
    /// polygons gets, at every corner of every triangle, that triangle's normal (the last
    /// triangle wins at a shared vertex); corners of lines and points get NaN.
    fn gen_face_normals(&mut self) {
        if self.normals.is_some() || !self.faces.iter().any(|f| f.len() >= 3) {
            return;
        }
        let mut normals = vec![[0f32; 3]; self.positions.len()];
        for face in &self.faces {
            if face.len() < 3 {
                for &k in face {
                    normals[k as usize] = [f32::NAN; 3];
                }
                continue;
            }
            // Triangulated as a fan from the first corner (assimp's result for a convex
            // polygon; only the rounding of a planar polygon's normal can differ).
            for t in 1..face.len() - 1 {
                let tri = [face[0], face[t], face[t + 1]];
                let p = |k: usize| self.positions[tri[k] as usize];
                let (e1, e2) = (sub(p(1), p(0)), sub(p(2), p(0)));
                let mut n = [
                    e1[1] * e2[2] - e1[2] * e2[1],
                    e1[2] * e2[0] - e1[0] * e2[2],
                    e1[0] * e2[1] - e1[1] * e2[0],
                ];
                let len = square_length(n).sqrt();
                if len > 0.0 {
                    let inv = 1.0 / len;
                    n = [n[0] * inv, n[1] * inv, n[2] * inv];
                }
                for &k in &tri {
                    normals[k as usize] = n;
                }
            }
        }
        self.normals = Some(normals);
    }

    /// assimp's `JoinIdenticalVertices` (5.2.5): the used vertices in index order, a
    /// vertex dropped when an earlier kept one has the same position (hashed by value, so
    /// `-0` and `0` agree) and normal and first texture coordinates within 1e-5. Returns
    /// the positions of the kept vertices, in order.
    fn joined_positions(&self) -> Vec<V3> {
        let mut used = vec![false; self.positions.len()];
        for face in &self.faces {
            for &k in face {
                used[k as usize] = true;
            }
        }
        let eps = 1e-5f32 * 1e-5f32;
        let zero = [0f32; 3];
        let attr = |v: &Option<Vec<V3>>, k: usize| v.as_ref().map_or(zero, |a| a[k]);
        let key = |p: V3| p.map(|x| if x == 0.0 { 0u32 } else { x.to_bits() });
        let mut kept: Vec<usize> = Vec::new();
        let mut by_position: HashMap<[u32; 3], Vec<usize>> = HashMap::new();
        for k in (0..self.positions.len()).filter(|&k| used[k]) {
            let entry = by_position.entry(key(self.positions[k])).or_default();
            // A NaN difference is not "greater than" epsilon, so it compares equal, as in assimp.
            let same = |j: usize| {
                not_greater(
                    square_length(sub(attr(&self.normals, j), attr(&self.normals, k))),
                    eps,
                ) && not_greater(
                    square_length(sub(attr(&self.uv0, j), attr(&self.uv0, k))),
                    eps,
                )
            };
            if !entry.iter().any(|&j| same(j)) {
                entry.push(k);
                kept.push(k);
            }
        }
        kept.into_iter().map(|k| self.positions[k]).collect()
    }
}

/// A scene node: transform, meshes (indices into the scene's list), children.
#[derive(Clone)]
struct AiNode {
    transform: M4,
    meshes: Vec<usize>,
    children: Vec<AiNode>,
}

/// An imported scene before post-processing, or the reason its vertex list cannot be
/// reproduced (the triangles are still read).
struct AiScene {
    meshes: Vec<AiMesh>,
    root: AiNode,
    not_reproduced: Option<String>,
}

impl AiScene {
    /// The post-processing steps and OMPL.app's two extractions.
    fn finish(mut self, source: &str) -> Result<OmplAppMesh, CollisionError> {
        // assimp's order: OptimizeGraph, Triangulate, GenFaceNormals, JoinIdenticalVertices.
        let placed = self.optimize_graph();
        for m in &mut self.meshes {
            m.gen_face_normals();
        }
        // OMPL.app's scene walk: a node's transform times its parent's, in f32, from
        // the root; a mesh counted once per node that draws it.
        let mut vertices = Vec::new();
        let mut triangles = Vec::new();
        let mut sum = [0f32; 3];
        let mut count = 0usize;
        for (transform, mesh) in &placed {
            let mesh = &self.meshes[*mesh];
            for p in mesh.joined_positions() {
                let q = apply(transform, p);
                for a in 0..3 {
                    sum[a] += q[a];
                }
                count += 1;
            }
            for face in mesh.faces.iter().filter(|f| f.len() >= 3) {
                for t in 1..face.len() - 1 {
                    let base = vertices.len() as u32;
                    for k in [face[0], face[t], face[t + 1]] {
                        let q = apply(transform, mesh.positions[k as usize]);
                        vertices.push(Vec3::new(q[0].into(), q[1].into(), q[2].into()));
                    }
                    triangles.push([base, base + 1, base + 2]);
                }
            }
        }
        let triangles =
            TriangleMesh::new(vertices, triangles).map_err(|e| CollisionError::File {
                path: source.to_string(),
                message: e.to_string(),
            })?;
        let reference_point = match self.not_reproduced {
            Some(why) => ReferencePoint::NotReproduced(why),
            None if count == 0 => ReferencePoint::NotReproduced("the file has no vertices".into()),
            None => {
                let inv = 1.0f32 / count as f32;
                let mean = sum.map(|x| x * inv);
                // OMPL.app sums in f32 too: vertices near f32's limit overflow the sum,
                // and the point would be infinite there as here. Refuse such a file.
                if !mean.iter().all(|x| x.is_finite()) {
                    return Err(file_err(
                        source,
                        None,
                        format!(
                            "the mean of the {count} vertices (OMPL.app's robot reference point, \
                             summed in f32 as OMPL.app does) is not finite: the coordinates are \
                             too large"
                        ),
                    ));
                }
                let point = Vec3::new(mean[0].into(), mean[1].into(), mean[2].into());
                ReferencePoint::Computed {
                    point,
                    vertices: count,
                }
            }
        };
        Ok(OmplAppMesh {
            triangles,
            reference_point,
        })
    }

    /// assimp's `OptimizeGraph` with nothing locked but its own dummy root, then the walk:
    /// every node is moved up under the dummy root (transform = parent × own), nodes
    /// without meshes vanish, and all nodes whose meshes no other node draws are joined
    /// into the first of them (their vertices moved by `first⁻¹ × own`). Returns (the
    /// transform the walk applies, mesh) in walk order; a joined mesh is stored as a new
    /// mesh with moved vertices.
    fn optimize_graph(&mut self) -> Vec<(M4, usize)> {
        let mut uses = vec![0usize; self.meshes.len()];
        fn count(n: &AiNode, uses: &mut [usize]) {
            for &m in &n.meshes {
                uses[m] += 1;
            }
            for c in &n.children {
                count(c, uses);
            }
        }
        count(&self.root, &mut uses);
        // Post-order flattening: a node's flattened descendants come before it.
        fn flatten(n: &AiNode, out: &mut Vec<(M4, Vec<usize>)>) {
            let mut below = Vec::new();
            for c in &n.children {
                flatten(c, &mut below);
            }
            for (t, meshes) in below {
                out.push((mul(&n.transform, &t), meshes));
            }
            if !n.meshes.is_empty() {
                out.push((n.transform, n.meshes.clone()));
            }
        }
        let mut flat = Vec::new();
        flatten(&self.root, &mut flat);
        let mut master: Option<usize> = None;
        let mut kept: Vec<(M4, Vec<usize>)> = Vec::new();
        let mut inv = IDENTITY;
        for (t, meshes) in flat {
            let instanced = meshes.iter().any(|&m| uses[m] > 1);
            match master {
                Some(mi) if !instanced => {
                    let rel = mul(&inv, &t);
                    for m in meshes {
                        let mut moved = self.meshes[m].clone();
                        for p in &mut moved.positions {
                            *p = apply(&rel, *p);
                        }
                        // Normals move with the inverse transpose; only their agreement
                        // matters here, which a rigid or uniformly scaled move keeps.
                        self.meshes.push(moved);
                        let new = self.meshes.len() - 1;
                        kept[mi].1.push(new);
                    }
                }
                None if !instanced => {
                    match inverse(&t) {
                        Some(i) => inv = i,
                        None => {
                            self.not_reproduced
                                .get_or_insert_with(|| "a node's transform is singular".into());
                        }
                    }
                    master = Some(kept.len());
                    kept.push((t, meshes));
                }
                _ => kept.push((t, meshes)),
            }
        }
        // The root is the dummy (identity) when several nodes remain, else that node;
        // either way each node's walk transform is (identity ×) its own.
        let walk = |t: &M4| {
            if kept.len() > 1 {
                mul(&IDENTITY, t)
            } else {
                *t
            }
        };
        kept.iter()
            .flat_map(|(t, meshes)| meshes.iter().map(move |&m| (walk(t), m)))
            .collect()
    }
}

fn file_err(source: &str, line: Option<usize>, message: String) -> CollisionError {
    CollisionError::File {
        path: match line {
            Some(l) => format!("{source}:{l}"),
            None => source.to_string(),
        },
        message,
    }
}

fn check_finite(p: V3, source: &str, line: Option<usize>) -> Result<V3, CollisionError> {
    if p.iter().all(|x| x.is_finite()) {
        Ok(p)
    } else {
        Err(file_err(
            source,
            line,
            format!("vertex {p:?} is not finite"),
        ))
    }
}

// ------------------------------------------------------------------ OBJ

/// assimp's OBJ importer: one mesh per object (`o`), group (`g` with a new name) and
/// material change (`usemtl` with a new name after faces); one vertex per face corner
/// with the normal and texture coordinates the corner names.
fn read_obj(bytes: &[u8], source: &str) -> Result<AiScene, CollisionError> {
    let text = std::str::from_utf8(bytes)
        .map_err(|_| file_err(source, None, "the OBJ file is not UTF-8 text".into()))?;
    let (mut v, mut vn, mut vt): (Vec<V3>, Vec<V3>, Vec<V3>) = (Vec::new(), Vec::new(), Vec::new());
    // Faces per mesh as (position, texture, normal) index triples, resolved to 0-based.
    type Corner = (usize, Option<usize>, Option<usize>);
    let mut meshes: Vec<Vec<Vec<Corner>>> = vec![Vec::new()];
    let mut group = String::new();
    let mut material = String::new();
    let mut not_reproduced = None;
    for (i, raw) in text.lines().enumerate() {
        let line = i + 1;
        let l = raw.split('#').next().unwrap_or("");
        let mut words = l.split_whitespace();
        let Some(kw) = words.next() else { continue };
        let nums = |words: std::str::SplitWhitespace, n: usize| -> Result<V3, CollisionError> {
            let mut out = [0f32; 3];
            let vals: Vec<&str> = words.collect();
            if vals.len() < n {
                return Err(file_err(
                    source,
                    Some(line),
                    format!("{kw}: expected {n} numbers, got {}", vals.len()),
                ));
            }
            for (k, w) in vals.iter().take(3).enumerate() {
                out[k] = token_f32(w).ok_or_else(|| {
                    file_err(
                        source,
                        Some(line),
                        format!("{kw}: {} is not a number", quoted(w)),
                    )
                })?;
            }
            Ok(out)
        };
        match kw {
            "v" => v.push(check_finite(nums(words, 3)?, source, Some(line))?),
            "vn" => vn.push(nums(words, 3)?),
            "vt" => vt.push(nums(words, 1)?),
            "o" => meshes.push(Vec::new()),
            "g" => {
                let name = words.collect::<Vec<_>>().join(" ");
                if name != group {
                    group = name;
                    meshes.push(Vec::new());
                }
            }
            "usemtl" => {
                let name = words.collect::<Vec<_>>().join(" ");
                let has_faces = meshes.last().is_some_and(|m| !m.is_empty());
                if name != material && has_faces && !material.is_empty() {
                    meshes.push(Vec::new());
                }
                material = name;
            }
            "f" => {
                let mut face = Vec::new();
                for w in words {
                    let mut parts = w.split('/');
                    let resolve = |part: Option<&str>,
                                   n: usize,
                                   what: &str|
                     -> Result<Option<usize>, CollisionError> {
                        match part.filter(|p| !p.is_empty()) {
                            None => Ok(None),
                            Some(p) => {
                                let k: i64 = p.parse().map_err(|_| {
                                    file_err(
                                        source,
                                        Some(line),
                                        format!("f: {} is not an index", quoted(w)),
                                    )
                                })?;
                                let idx = if k > 0 { k - 1 } else { n as i64 + k };
                                if k == 0 || idx < 0 || idx >= n as i64 {
                                    return Err(file_err(
                                        source,
                                        Some(line),
                                        format!(
                                            "f: {what} index {k} is out of range (there are {n})"
                                        ),
                                    ));
                                }
                                Ok(Some(idx as usize))
                            }
                        }
                    };
                    let p = resolve(parts.next(), v.len(), "vertex")?.ok_or_else(|| {
                        file_err(
                            source,
                            Some(line),
                            format!("f: {} names no vertex", quoted(w)),
                        )
                    })?;
                    let t = resolve(parts.next(), vt.len(), "texture")?;
                    let n = resolve(parts.next(), vn.len(), "normal")?;
                    face.push((p, t, n));
                }
                if face.len() < 3 {
                    return Err(file_err(
                        source,
                        Some(line),
                        "f: a face needs at least 3 vertices".into(),
                    ));
                }
                if let Some(m) = meshes.last_mut() {
                    m.push(face);
                }
            }
            "l" | "p" => {
                not_reproduced.get_or_insert_with(|| {
                    format!("{source}:{line}: OBJ lines and points ({kw}) are in assimp's vertex list; piano does not reproduce how")
                });
            }
            _ => {}
        }
    }
    let mut out = Vec::new();
    for faces in meshes.into_iter().filter(|m| !m.is_empty()) {
        let mut mesh = AiMesh::default();
        let has_n = faces.iter().flatten().any(|c| c.2.is_some());
        let has_t = faces.iter().flatten().any(|c| c.1.is_some());
        let (mut normals, mut uvs) = (Vec::new(), Vec::new());
        for face in faces {
            let mut f = Vec::new();
            for (p, t, n) in face {
                f.push(mesh.positions.len() as u32);
                mesh.positions.push(v[p]);
                normals.push(n.map_or([0.0; 3], |n| vn[n]));
                uvs.push(t.map_or([0.0; 3], |t| vt[t]));
            }
            mesh.faces.push(f);
        }
        if mesh.positions.len() > u32::MAX as usize / 2 {
            return Err(file_err(source, None, "too many vertices".into()));
        }
        mesh.normals = has_n.then_some(normals);
        mesh.uv0 = has_t.then_some(uvs);
        out.push(mesh);
    }
    let root = AiNode {
        transform: IDENTITY,
        meshes: Vec::new(),
        children: (0..out.len())
            .map(|k| AiNode {
                transform: IDENTITY,
                meshes: vec![k],
                children: Vec::new(),
            })
            .collect(),
    };
    Ok(AiScene {
        meshes: out,
        root,
        not_reproduced,
    })
}

// ------------------------------------------------------------------ STL

/// assimp's STL importer: binary when the size is `84 + 50·n` for the count `n` in the
/// header, else ASCII (one mesh per `solid`); one vertex per corner, each with its
/// facet's normal.
fn read_stl(bytes: &[u8], source: &str) -> Result<AiScene, CollisionError> {
    let mut meshes = Vec::new();
    if bytes.len() >= 84 {
        let n = u32::from_le_bytes([bytes[80], bytes[81], bytes[82], bytes[83]]) as u64;
        if 84 + 50 * n == bytes.len() as u64 {
            if n == 0 {
                return Err(file_err(
                    source,
                    None,
                    "the binary STL file has no facets".into(),
                ));
            }
            let mut mesh = AiMesh::default();
            let mut normals = Vec::new();
            let f =
                |o: usize| f32::from_le_bytes([bytes[o], bytes[o + 1], bytes[o + 2], bytes[o + 3]]);
            for k in 0..n as usize {
                let o = 84 + 50 * k;
                let normal = [f(o), f(o + 4), f(o + 8)];
                let mut face = Vec::new();
                for c in 0..3 {
                    let q = o + 12 + 12 * c;
                    face.push(mesh.positions.len() as u32);
                    mesh.positions
                        .push(check_finite([f(q), f(q + 4), f(q + 8)], source, None)?);
                    normals.push(normal);
                }
                mesh.faces.push(face);
            }
            mesh.normals = Some(normals);
            return Ok(single(mesh));
        }
    }
    let text = std::str::from_utf8(bytes).map_err(|_| {
        file_err(
            source,
            None,
            "neither a binary STL (84 + 50·n bytes) nor ASCII text".into(),
        )
    })?;
    let mut current: Option<(AiMesh, Vec<V3>)> = None;
    let mut normal = [0f32; 3];
    for (i, raw) in text.lines().enumerate() {
        let line = i + 1;
        let words: Vec<&str> = raw.split_whitespace().collect();
        let num = |k: usize| -> Result<f32, CollisionError> {
            words.get(k).and_then(|w| token_f32(w)).ok_or_else(|| {
                file_err(
                    source,
                    Some(line),
                    format!("expected a number, got {}", quoted(raw.trim())),
                )
            })
        };
        match words.first().copied() {
            Some("solid") => current = Some((AiMesh::default(), Vec::new())),
            Some("facet") => normal = [num(2)?, num(3)?, num(4)?],
            Some("vertex") => {
                let Some((mesh, normals)) = current.as_mut() else {
                    return Err(file_err(
                        source,
                        Some(line),
                        "vertex outside a solid".into(),
                    ));
                };
                let p = check_finite([num(1)?, num(2)?, num(3)?], source, Some(line))?;
                if mesh.positions.len() % 3 == 0 {
                    mesh.faces.push(Vec::new());
                }
                let k = mesh.positions.len() as u32;
                if let Some(f) = mesh.faces.last_mut() {
                    f.push(k);
                }
                mesh.positions.push(p);
                normals.push(normal);
            }
            Some("endsolid") => {
                if let Some((mut mesh, normals)) = current.take() {
                    if mesh.positions.len() % 3 != 0 {
                        return Err(file_err(
                            source,
                            Some(line),
                            "a facet with fewer than 3 vertices".into(),
                        ));
                    }
                    mesh.normals = Some(normals);
                    meshes.push(mesh);
                }
            }
            _ => {}
        }
    }
    if current.is_some() {
        return Err(file_err(
            source,
            None,
            "the ASCII STL file ends without `endsolid`".into(),
        ));
    }
    let root = AiNode {
        transform: IDENTITY,
        meshes: Vec::new(),
        children: (0..meshes.len())
            .map(|k| AiNode {
                transform: IDENTITY,
                meshes: vec![k],
                children: Vec::new(),
            })
            .collect(),
    };
    Ok(AiScene {
        meshes,
        root,
        not_reproduced: None,
    })
}

fn single(mesh: AiMesh) -> AiScene {
    AiScene {
        meshes: vec![mesh],
        root: AiNode {
            transform: IDENTITY,
            meshes: vec![0],
            children: Vec::new(),
        },
        not_reproduced: None,
    }
}

// ------------------------------------------------------------------ OFF

/// assimp's OFF importer: the vertex list as the file gives it (shared by the faces,
/// not one per corner), no normals (so the face-normal step sets each vertex to its last
/// face's normal).
fn read_off(bytes: &[u8], source: &str) -> Result<AiScene, CollisionError> {
    let text = std::str::from_utf8(bytes)
        .map_err(|_| file_err(source, None, "the OFF file is not UTF-8 text".into()))?;
    let mut lines = text
        .lines()
        .enumerate()
        .map(|(i, l)| (i + 1, l.split('#').next().unwrap_or("").trim()))
        .filter(|(_, l)| !l.is_empty());
    let Some((hline, header)) = lines.next() else {
        return Err(file_err(source, None, "the OFF file is empty".into()));
    };
    let mut counts: Vec<&str> = header.split_whitespace().collect();
    let mut not_reproduced = None;
    match counts.first().copied() {
        Some("OFF") => {
            counts.remove(0);
        }
        Some(w) if w.ends_with("OFF") => {
            not_reproduced = Some(format!(
                "{source}:{hline}: the OFF variant {} is not reproduced",
                quoted(w)
            ));
            counts.remove(0);
        }
        _ => {}
    }
    let mut cline = hline;
    if counts.is_empty() {
        let Some((l, c)) = lines.next() else {
            return Err(file_err(
                source,
                None,
                "the OFF file has no counts line".into(),
            ));
        };
        cline = l;
        counts = c.split_whitespace().collect();
    }
    let count = |k: usize| -> Result<usize, CollisionError> {
        counts.get(k).and_then(|w| w.parse().ok()).ok_or_else(|| {
            file_err(
                source,
                Some(cline),
                "expected the counts `vertices faces edges`".into(),
            )
        })
    };
    let (nv, nf) = (count(0)?, count(1)?);
    if nv == 0 || nf == 0 {
        return Err(file_err(
            source,
            Some(cline),
            "the OFF file has no vertices or no faces".into(),
        ));
    }
    if nv.saturating_add(nf) > bytes.len() {
        return Err(file_err(
            source,
            Some(cline),
            "the counts are larger than the file".into(),
        ));
    }
    let mut mesh = AiMesh::default();
    for _ in 0..nv {
        let Some((line, l)) = lines.next() else {
            return Err(file_err(source, None, format!("expected {nv} vertices")));
        };
        let w: Vec<&str> = l.split_whitespace().collect();
        let mut p = [0f32; 3];
        for (k, x) in p.iter_mut().enumerate() {
            *x = w.get(k).and_then(|t| token_f32(t)).ok_or_else(|| {
                file_err(
                    source,
                    Some(line),
                    format!("expected a vertex `x y z`, got {}", quoted(l)),
                )
            })?;
        }
        mesh.positions.push(check_finite(p, source, Some(line))?);
    }
    for _ in 0..nf {
        let Some((line, l)) = lines.next() else {
            return Err(file_err(source, None, format!("expected {nf} faces")));
        };
        let w: Vec<usize> = l
            .split_whitespace()
            .map(|t| t.parse().ok())
            .collect::<Option<_>>()
            .ok_or_else(|| {
                file_err(
                    source,
                    Some(line),
                    format!("expected a face `n i1 … in`, got {}", quoted(l)),
                )
            })?;
        let Some((&n, rest)) = w.split_first() else {
            continue;
        };
        if rest.len() < n {
            return Err(file_err(
                source,
                Some(line),
                format!("a face of {n} vertices needs {n} indices"),
            ));
        }
        // assimp drops faces of 0 or more than 9 corners (OFFLoader.cpp).
        if n == 0 || n > 9 {
            continue;
        }
        if n < 3 {
            not_reproduced.get_or_insert_with(|| {
                format!("{source}:{line}: OFF lines and points are in assimp's vertex list; piano does not reproduce how")
            });
            continue;
        }
        if let Some(&bad) = rest[..n].iter().find(|&&k| k >= nv) {
            return Err(file_err(
                source,
                Some(line),
                format!("index {bad} is out of range (there are {nv} vertices)"),
            ));
        }
        mesh.faces
            .push(rest[..n].iter().map(|&k| k as u32).collect());
    }
    let mut scene = single(mesh);
    scene.not_reproduced = not_reproduced;
    Ok(scene)
}

// ------------------------------------------------------------------ COLLADA

/// The part of a COLLADA `<source>` a vertex input reads: its floats and accessor.
struct Source {
    values: Vec<f32>,
    offset: usize,
    stride: usize,
    count: usize,
}

impl Source {
    fn get(&self, k: usize) -> Option<V3> {
        if k >= self.count {
            return None;
        }
        let base = self.offset + k * self.stride;
        let at = |c: usize| {
            if c < self.stride {
                self.values.get(base + c).copied()
            } else {
                Some(0.0)
            }
        };
        Some([at(0)?, at(1)?, at(2)?])
    }
}

fn child<'a, 'i>(n: roxmltree::Node<'a, 'i>, name: &str) -> Option<roxmltree::Node<'a, 'i>> {
    n.children().find(|c| c.has_tag_name(name))
}

fn local_id(url: &str) -> &str {
    url.strip_prefix('#').unwrap_or(url)
}

/// assimp's COLLADA importer: one mesh per primitive element of a `<mesh>` (triangles,
/// polylist, polygons, lines), one vertex per corner; node transforms in `f32`; the
/// root turned to Y-up and scaled by `<unit meter>`.
fn read_collada(bytes: &[u8], source: &str) -> Result<AiScene, CollisionError> {
    let text = std::str::from_utf8(bytes)
        .map_err(|_| file_err(source, None, "the COLLADA file is not UTF-8 text".into()))?;
    let doc = roxmltree::Document::parse(text)
        .map_err(|e| file_err(source, None, format!("not XML: {e}")))?;
    let line = |n: roxmltree::Node| Some(doc.text_pos_at(n.range().start).row as usize);
    let root = doc.root_element();
    let mut not_reproduced: Option<String> = None;
    let mut refuse = |n: roxmltree::Node, what: &str| {
        not_reproduced.get_or_insert_with(|| {
            format!(
                "{source}:{}: {what} is not reproduced",
                line(n).unwrap_or(0)
            )
        });
    };
    let floats = |n: roxmltree::Node| -> Result<Vec<f32>, CollisionError> {
        n.text()
            .unwrap_or("")
            .split_whitespace()
            .map(|t| {
                token_f32(t).ok_or_else(|| {
                    file_err(source, line(n), format!("{} is not a number", quoted(t)))
                })
            })
            .collect()
    };
    // Asset: unit and up axis.
    let mut unit = 1f32;
    let mut up = 'Y';
    if let Some(asset) = child(root, "asset") {
        if let Some(u) = child(asset, "unit").and_then(|u| u.attribute("meter")) {
            unit = token_f32(u).ok_or_else(|| {
                file_err(
                    source,
                    None,
                    format!("unit meter {} is not a number", quoted(u)),
                )
            })?;
        }
        if let Some(a) = child(asset, "up_axis").and_then(|a| a.text()) {
            up = match a.trim() {
                "X_UP" => 'X',
                "Z_UP" => 'Z',
                _ => 'Y',
            };
        }
    }
    if root
        .descendants()
        .any(|n| n.has_tag_name("library_animations") && n.children().any(|c| c.is_element()))
    {
        refuse(
            root,
            "an animated scene (its nodes are kept apart by assimp)",
        );
    }
    // Geometries: per <mesh>, assimp's per-mesh vertex arrays and its submeshes.
    struct Sub {
        material: String,
        faces: Vec<usize>,
    }
    struct Geometry {
        positions: Vec<V3>,
        normals: Vec<V3>,
        uvs: Vec<V3>,
        subs: Vec<Sub>,
    }
    let mut geometries: HashMap<String, Geometry> = HashMap::new();
    for g in root.descendants().filter(|n| n.has_tag_name("geometry")) {
        let Some(mesh) = child(g, "mesh") else {
            if g.children()
                .any(|c| c.is_element() && !c.has_tag_name("asset") && !c.has_tag_name("extra"))
            {
                refuse(g, "a geometry that is not a <mesh>");
            }
            continue;
        };
        let mut sources: HashMap<&str, Source> = HashMap::new();
        for s in mesh.children().filter(|c| c.has_tag_name("source")) {
            let Some(id) = s.attribute("id") else {
                continue;
            };
            let Some(fa) = child(s, "float_array") else {
                continue;
            };
            let values = floats(fa)?;
            let acc = child(s, "technique_common").and_then(|t| child(t, "accessor"));
            let attr = |name: &str, default: usize| -> Result<usize, CollisionError> {
                match acc.and_then(|a| a.attribute(name)) {
                    None => Ok(default),
                    Some(v) => v.parse().map_err(|_| {
                        file_err(
                            source,
                            acc.and_then(line),
                            format!("accessor {name} {} is not a count", quoted(v)),
                        )
                    }),
                }
            };
            let stride = attr("stride", 1)?.max(1);
            let count = attr("count", values.len() / stride)?;
            let offset = attr("offset", 0)?;
            sources.insert(
                id,
                Source {
                    values,
                    offset,
                    stride,
                    count,
                },
            );
        }
        // <vertices>: its inputs are read at the VERTEX index.
        let vertices = child(mesh, "vertices");
        let vertex_inputs: Vec<(String, String, usize)> = vertices
            .map(|v| {
                v.children()
                    .filter(|c| c.has_tag_name("input"))
                    .map(|c| {
                        (
                            c.attribute("semantic").unwrap_or("").to_string(),
                            local_id(c.attribute("source").unwrap_or("")).to_string(),
                            c.attribute("set").and_then(|s| s.parse().ok()).unwrap_or(0),
                        )
                    })
                    .collect()
            })
            .unwrap_or_default();
        let mut geo = Geometry {
            positions: Vec::new(),
            normals: Vec::new(),
            uvs: Vec::new(),
            subs: Vec::new(),
        };
        for prim in mesh.children().filter(|c| c.is_element()) {
            let kind = prim.tag_name().name();
            if !matches!(kind, "triangles" | "polylist" | "polygons" | "lines") {
                if matches!(kind, "linestrips" | "tristrips" | "trifans") {
                    refuse(prim, &format!("<{kind}>"));
                }
                continue;
            }
            // Inputs of the primitive: (semantic, source, offset, set).
            let inputs: Vec<(String, String, usize, usize)> = prim
                .children()
                .filter(|c| c.has_tag_name("input"))
                .map(|c| {
                    (
                        c.attribute("semantic").unwrap_or("").to_string(),
                        local_id(c.attribute("source").unwrap_or("")).to_string(),
                        c.attribute("offset")
                            .and_then(|s| s.parse().ok())
                            .unwrap_or(0),
                        c.attribute("set").and_then(|s| s.parse().ok()).unwrap_or(0),
                    )
                })
                .collect();
            let stride = inputs.iter().map(|i| i.2 + 1).max().unwrap_or(1);
            let Some(vertex_offset) = inputs.iter().find(|i| i.0 == "VERTEX").map(|i| i.2) else {
                return Err(file_err(
                    source,
                    line(prim),
                    format!("<{kind}> has no VERTEX input"),
                ));
            };
            let ints = |n: roxmltree::Node| -> Result<Vec<usize>, CollisionError> {
                n.text()
                    .unwrap_or("")
                    .split_whitespace()
                    .map(|t| {
                        t.parse::<i64>().map(|v| v.max(0) as usize).map_err(|_| {
                            file_err(source, line(n), format!("{} is not an index", quoted(t)))
                        })
                    })
                    .collect()
            };
            // Faces as lists of index tuples.
            let mut faces: Vec<Vec<usize>> = Vec::new();
            let ps: Vec<roxmltree::Node> =
                prim.children().filter(|c| c.has_tag_name("p")).collect();
            if prim.children().any(|c| c.has_tag_name("ph")) {
                refuse(prim, "a polygon with holes (<ph>)");
            }
            match kind {
                "polygons" => {
                    for p in &ps {
                        let idx = ints(*p)?;
                        faces.push((0..idx.len() / stride).map(|k| k * stride).collect());
                    }
                }
                _ => {
                    let idx = match ps.first() {
                        Some(p) => ints(*p)?,
                        None => Vec::new(),
                    };
                    let sizes: Vec<usize> = match kind {
                        "triangles" => vec![3; idx.len() / (3 * stride)],
                        "lines" => vec![2; idx.len() / (2 * stride)],
                        _ => child(prim, "vcount")
                            .map(ints)
                            .transpose()?
                            .unwrap_or_default(),
                    };
                    let mut at = 0;
                    for n in sizes {
                        if n < 3 && kind == "polylist" {
                            refuse(
                                prim,
                                "a polylist with lines or points (split by assimp's SortByPType)",
                            );
                        }
                        faces.push((0..n).map(|k| (at + k) * stride).collect());
                        at += n;
                    }
                    if at * stride > idx.len() {
                        return Err(file_err(
                            source,
                            line(prim),
                            format!("<{kind}>: the <p> list is shorter than its faces need"),
                        ));
                    }
                }
            }
            // Per corner: positions (and normals, texcoords) appended to the geometry's
            // arrays, as assimp's parser does, with its padding rules.
            let all_idx: Vec<Vec<usize>> = match kind {
                "polygons" => ps.iter().map(|p| ints(*p)).collect::<Result<_, _>>()?,
                _ => vec![match ps.first() {
                    Some(p) => ints(*p)?,
                    None => Vec::new(),
                }],
            };
            let start = geo.positions.len();
            let mut sizes = Vec::new();
            for (fi, face) in faces.iter().enumerate() {
                let idx = if kind == "polygons" {
                    &all_idx[fi]
                } else {
                    &all_idx[0]
                };
                for &base in face {
                    let vidx = idx[base + vertex_offset];
                    let put = |semantic: &str,
                               src: &str,
                               set: usize,
                               k: usize,
                               geo: &mut Geometry|
                     -> Result<(), CollisionError> {
                        let get = |what: &str| {
                            sources.get(src).and_then(|s| s.get(k)).ok_or_else(|| {
                                file_err(
                                    source,
                                    line(prim),
                                    format!(
                                        "{what} index {k} is out of range of source {}",
                                        quoted(src)
                                    ),
                                )
                            })
                        };
                        match semantic {
                            "POSITION" => {
                                let p = get("position")?;
                                if !p.iter().all(|x| x.is_finite()) {
                                    return Err(file_err(
                                        source,
                                        line(prim),
                                        format!("vertex {p:?} is not finite"),
                                    ));
                                }
                                geo.positions.push(p);
                            }
                            "NORMAL" if set == 0 => {
                                let n = get("normal")?;
                                let want = geo.positions.len().saturating_sub(1);
                                if geo.normals.len() < want {
                                    geo.normals.resize(want, [0.0, 1.0, 0.0]);
                                }
                                geo.normals.push(n);
                            }
                            "TEXCOORD" if set == 0 => {
                                let t = get("texture")?;
                                let want = geo.positions.len().saturating_sub(1);
                                if geo.uvs.len() < want {
                                    geo.uvs.resize(want, [0.0; 3]);
                                }
                                geo.uvs.push(t);
                            }
                            _ => {}
                        }
                        Ok(())
                    };
                    for (semantic, src, set) in &vertex_inputs {
                        put(semantic, src, *set, vidx, &mut geo)?;
                    }
                    for (semantic, src, offset, set) in &inputs {
                        if semantic != "VERTEX" {
                            put(semantic, src, *set, idx[base + offset], &mut geo)?;
                        }
                    }
                }
                sizes.push(face.len());
            }
            if geo.positions.len() - start != sizes.iter().sum::<usize>() {
                return Err(file_err(
                    source,
                    line(prim),
                    format!("<{kind}>: every corner needs a POSITION through its <vertices>"),
                ));
            }
            geo.subs.push(Sub {
                material: prim.attribute("material").unwrap_or("").to_string(),
                faces: sizes,
            });
        }
        if let Some(id) = g.attribute("id") {
            geometries.insert(id.to_string(), geo);
        }
    }
    // The visual scene: the one <scene> names, else the first.
    let scenes: Vec<roxmltree::Node> = root
        .descendants()
        .filter(|n| n.has_tag_name("visual_scene"))
        .collect();
    let wanted = root
        .children()
        .find(|c| c.has_tag_name("scene"))
        .and_then(|s| child(s, "instance_visual_scene"))
        .and_then(|i| i.attribute("url"))
        .map(local_id);
    let scene = wanted
        .and_then(|w| scenes.iter().find(|s| s.attribute("id") == Some(w)))
        .or(scenes.first())
        .copied()
        .ok_or_else(|| {
            file_err(
                source,
                None,
                "the COLLADA file has no <visual_scene>".into(),
            )
        })?;
    let mut meshes: Vec<AiMesh> = Vec::new();
    let mut index: HashMap<(String, usize, String), usize> = HashMap::new();
    #[allow(clippy::too_many_arguments)]
    fn build(
        n: roxmltree::Node,
        geometries: &HashMap<String, Geometry>,
        meshes: &mut Vec<AiMesh>,
        index: &mut HashMap<(String, usize, String), usize>,
        refuse: &mut dyn FnMut(roxmltree::Node, &str),
        source: &str,
        line: &dyn Fn(roxmltree::Node) -> Option<usize>,
    ) -> Result<AiNode, CollisionError> {
        let mut t = IDENTITY;
        let mut out_meshes = Vec::new();
        let mut children = Vec::new();
        for c in n.children().filter(|c| c.is_element()) {
            let vals = || -> Result<Vec<f32>, CollisionError> {
                c.text()
                    .unwrap_or("")
                    .split_whitespace()
                    .map(|w| {
                        token_f32(w).ok_or_else(|| {
                            file_err(source, line(c), format!("{} is not a number", quoted(w)))
                        })
                    })
                    .collect()
            };
            let need = |v: &[f32], k: usize| -> Result<(), CollisionError> {
                if v.len() < k {
                    Err(file_err(
                        source,
                        line(c),
                        format!("<{}> needs {k} numbers", c.tag_name().name()),
                    ))
                } else {
                    Ok(())
                }
            };
            match c.tag_name().name() {
                "matrix" => {
                    let v = vals()?;
                    need(&v, 16)?;
                    let mut m = IDENTITY;
                    for (k, x) in v.iter().take(16).enumerate() {
                        m[k / 4][k % 4] = *x;
                    }
                    t = mul(&t, &m);
                }
                "translate" => {
                    let v = vals()?;
                    need(&v, 3)?;
                    let mut m = IDENTITY;
                    (m[0][3], m[1][3], m[2][3]) = (v[0], v[1], v[2]);
                    t = mul(&t, &m);
                }
                "scale" => {
                    let v = vals()?;
                    need(&v, 3)?;
                    let mut m = IDENTITY;
                    (m[0][0], m[1][1], m[2][2]) = (v[0], v[1], v[2]);
                    t = mul(&t, &m);
                }
                "rotate" => {
                    let v = vals()?;
                    need(&v, 4)?;
                    let angle = v[3] * std::f32::consts::PI / 180.0;
                    let (s, co) = (angle.sin(), angle.cos());
                    let tt = 1.0 - co;
                    let (x, y, z) = (v[0], v[1], v[2]);
                    let m: M4 = [
                        [tt * x * x + co, tt * x * y - s * z, tt * x * z + s * y, 0.0],
                        [tt * x * y + s * z, tt * y * y + co, tt * y * z - s * x, 0.0],
                        [tt * x * z - s * y, tt * y * z + s * x, tt * z * z + co, 0.0],
                        [0.0, 0.0, 0.0, 1.0],
                    ];
                    t = mul(&t, &m);
                }
                "lookat" | "skew" => refuse(c, &format!("a <{}> transform", c.tag_name().name())),
                "instance_node" | "instance_controller" | "instance_camera" | "instance_light" => {
                    refuse(c, &format!("<{}>", c.tag_name().name()))
                }
                "node" => children.push(build(c, geometries, meshes, index, refuse, source, line)?),
                "instance_geometry" => {
                    let url = local_id(c.attribute("url").unwrap_or("")).to_string();
                    let Some(geo) = geometries.get(&url) else {
                        continue;
                    };
                    // Material symbol → bound material, as assimp keys its mesh cache.
                    let bound: HashMap<&str, &str> = c
                        .descendants()
                        .filter(|d| d.has_tag_name("instance_material"))
                        .filter_map(|d| {
                            Some((d.attribute("symbol")?, d.attribute("target").unwrap_or("")))
                        })
                        .collect();
                    let first = c
                        .descendants()
                        .find(|d| d.has_tag_name("instance_material"))
                        .and_then(|d| d.attribute("target"))
                        .unwrap_or("");
                    let mut vertex_start = 0usize;
                    for (sm, sub) in geo.subs.iter().enumerate() {
                        if sub.faces.is_empty() {
                            continue;
                        }
                        let material = bound
                            .get(sub.material.as_str())
                            .copied()
                            .unwrap_or(first)
                            .to_string();
                        let key = (url.clone(), sm, material);
                        if let Some(&k) = index.get(&key) {
                            out_meshes.push(k);
                            continue;
                        }
                        // assimp's CreateMesh takes the next vertices after the meshes it
                        // created for this instance (its running start), not the submesh's own.
                        let n: usize = sub.faces.iter().sum();
                        let start = vertex_start;
                        if start + n > geo.positions.len() {
                            refuse(c, "a geometry instanced with different materials");
                            continue;
                        }
                        let range = start..start + n;
                        let mut mesh = AiMesh {
                            positions: geo.positions[range.clone()].to_vec(),
                            normals: (geo.normals.len() >= start + n)
                                .then(|| geo.normals[range.clone()].to_vec()),
                            uv0: (geo.uvs.len() >= start + n)
                                .then(|| geo.uvs[range.clone()].to_vec()),
                            faces: Vec::new(),
                        };
                        let mut at = 0u32;
                        for &f in &sub.faces {
                            mesh.faces.push((at..at + f as u32).collect());
                            at += f as u32;
                        }
                        vertex_start += n;
                        meshes.push(mesh);
                        index.insert(key, meshes.len() - 1);
                        out_meshes.push(meshes.len() - 1);
                    }
                }
                _ => {}
            }
        }
        Ok(AiNode {
            transform: t,
            meshes: out_meshes,
            children,
        })
    }
    let mut refuse_dyn = |n: roxmltree::Node, what: &str| refuse(n, what);
    let mut top = build(
        scene,
        &geometries,
        &mut meshes,
        &mut index,
        &mut refuse_dyn,
        source,
        &line,
    )?;
    let scale: M4 = [
        [unit, 0.0, 0.0, 0.0],
        [0.0, unit, 0.0, 0.0],
        [0.0, 0.0, unit, 0.0],
        [0.0, 0.0, 0.0, 1.0],
    ];
    top.transform = mul(&top.transform, &scale);
    match up {
        'X' => {
            top.transform = mul(
                &top.transform,
                &[
                    [0.0, -1.0, 0.0, 0.0],
                    [1.0, 0.0, 0.0, 0.0],
                    [0.0, 0.0, 1.0, 0.0],
                    [0.0, 0.0, 0.0, 1.0],
                ],
            )
        }
        'Z' => {
            top.transform = mul(
                &top.transform,
                &[
                    [1.0, 0.0, 0.0, 0.0],
                    [0.0, 0.0, 1.0, 0.0],
                    [0.0, -1.0, 0.0, 0.0],
                    [0.0, 0.0, 0.0, 1.0],
                ],
            )
        }
        _ => {}
    }
    Ok(AiScene {
        meshes,
        root: top,
        not_reproduced,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_parse_as_assimp_parses_them() {
        assert_eq!(token_f32("1.5"), Some(1.5));
        assert_eq!(token_f32("-0.0787402"), Some(-(0.0787402f64 as f32)));
        assert_eq!(token_f32("2e3"), Some(2000.0));
        assert_eq!(token_f32(".5"), Some(0.5));
        assert_eq!(token_f32("abc"), None);
        assert_eq!(token_f32("1x"), None);
        // 12.345: 12 + (f32)0.345, which is not the correctly rounded f32 of 12.345.
        assert_eq!(token_f32("12.345"), Some(12.0f32 + 0.345f64 as f32));
    }

    #[test]
    fn a_shared_vertex_counts_once_per_normal_and_once_per_mesh() {
        // Two triangles sharing an edge, coplanar: 4 positions, 4 vertices.
        let flat = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3\nf 1 3 4\n";
        let m = OmplAppMesh::parse(flat.as_bytes(), "flat.obj", MeshFormat::Obj).unwrap();
        assert!(matches!(
            m.reference_point,
            ReferencePoint::Computed { vertices: 4, .. }
        ));
        // Folded along the edge: the two shared corners get two normals each.
        let folded = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 1\nf 1 2 3\nf 1 3 4\n";
        let m = OmplAppMesh::parse(folded.as_bytes(), "fold.obj", MeshFormat::Obj).unwrap();
        assert!(matches!(
            m.reference_point,
            ReferencePoint::Computed { vertices: 6, .. }
        ));
        // The flat pair as two objects: the shared corners count in each.
        let two = "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\no a\nf 1 2 3\no b\nf 1 3 4\n";
        let m = OmplAppMesh::parse(two.as_bytes(), "two.obj", MeshFormat::Obj).unwrap();
        assert!(matches!(
            m.reference_point,
            ReferencePoint::Computed { vertices: 6, .. }
        ));
    }

    #[test]
    fn bad_files_are_errors_naming_the_line() {
        let e = OmplAppMesh::parse(b"v 0 0 0\nf 1 2 3\n", "x.obj", MeshFormat::Obj).unwrap_err();
        assert!(
            e.to_string()
                .starts_with("x.obj:2: f: vertex index 2 is out of range"),
            "{e}"
        );
        let e = OmplAppMesh::parse(
            b"OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 7\n",
            "x.off",
            MeshFormat::Off,
        )
        .unwrap_err();
        assert!(
            e.to_string()
                .starts_with("x.off:6: index 7 is out of range"),
            "{e}"
        );
        let e = OmplAppMesh::parse(b"<COLLADA><oops", "x.dae", MeshFormat::Collada).unwrap_err();
        assert!(e.to_string().starts_with("x.dae: not XML"), "{e}");
        let m = OmplAppMesh::parse(
            b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\nl 1 2\n",
            "l.obj",
            MeshFormat::Obj,
        )
        .unwrap();
        let ReferencePoint::NotReproduced(why) = m.reference_point else {
            panic!()
        };
        assert!(why.contains("l.obj:5"), "{why}");
    }
}
