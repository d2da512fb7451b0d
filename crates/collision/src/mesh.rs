//! Triangle meshes and the Wavefront `.obj` reader.

use crate::CollisionError;
use piano_geom::{Aabb3, Triangle3, Vec3};
use std::path::Path;

/// A triangle mesh: vertices and triangles as index triples.
#[derive(Clone, Debug, PartialEq)]
pub struct TriangleMesh {
    /// Vertex positions.
    pub vertices: Vec<Vec3>,
    /// Triangles, as indices into `vertices`.
    pub triangles: Vec<[u32; 3]>,
}

impl TriangleMesh {
    /// A mesh from vertices and triangles; fails on an out-of-range index, a non-finite
    /// vertex or an empty triangle list.
    pub fn new(vertices: Vec<Vec3>, triangles: Vec<[u32; 3]>) -> Result<Self, CollisionError> {
        if triangles.is_empty() {
            return Err(CollisionError::Geometry("the mesh has no triangles".into()));
        }
        if let Some((i, v)) = vertices.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(CollisionError::Geometry(format!(
                "vertex {i} is not finite: {v:?}"
            )));
        }
        let n = vertices.len() as u32;
        if let Some((i, t)) = triangles
            .iter()
            .enumerate()
            .find(|(_, t)| t.iter().any(|&k| k >= n))
        {
            return Err(CollisionError::Geometry(format!(
                "triangle {i} refers to vertex {:?}, but there are only {n} vertices",
                t
            )));
        }
        Ok(Self {
            vertices,
            triangles,
        })
    }

    /// Reads a Wavefront `.obj` file (all objects merged; polygons triangulated); see
    /// [`TriangleMesh::parse_obj`] for what is accepted.
    pub fn load_obj(path: &Path) -> Result<Self, CollisionError> {
        let bytes = crate::read_input(path).map_err(|e| CollisionError::File {
            path: path.display().to_string(),
            message: format!("cannot read the OBJ mesh: {e}"),
        })?;
        Self::parse_obj(&bytes, &path.display().to_string())
    }

    /// Parses Wavefront OBJ text (`source` names it in messages): every object merged,
    /// polygons fan-triangulated, materials ignored.
    ///
    /// # Size
    /// The mesh is at most proportional to the input: every triangle needs a face
    /// reference of at least two bytes (`1 `) and every vertex a distinct reference, so a
    /// mesh read from `n` bytes has at most `n / 2` vertices and `n / 2` triangles (checked
    /// by the reader tests in `tests/readers.rs`).
    ///
    /// Texture coordinates and normals (`vt`, `vn` statements and the `/vt/vn` parts of
    /// face references) are not read: a collision mesh has no use for them.
    ///
    /// # Errors
    /// [`CollisionError::File`] naming `source`: not OBJ, an index out of range, a
    /// non-finite vertex, no triangles.
    pub fn parse_obj(bytes: &[u8], source: &str) -> Result<Self, CollisionError> {
        // tobj multiplies texture and normal indices without checking them (`vt * 2 + 1`),
        // which overflows on a relative index before the first one (`f 1/-33`, found by
        // the obj_mesh fuzz target); with no `vt` or `vn` statement it never uses them.
        // The statements become empty lines (tobj tokenises a line as `str`'s
        // whitespace does, so the same test finds them).
        let statement = |line: &[u8]| {
            std::str::from_utf8(line)
                .ok()
                .and_then(|l| l.split_whitespace().next())
                .is_some_and(|w| w == "vt" || w == "vn")
        };
        let positions_only: Vec<u8> = bytes
            .split_inclusive(|&b| b == b'\n')
            .flat_map(|line| {
                if statement(line) {
                    &line[line.len() - usize::from(line.ends_with(b"\n"))..]
                } else {
                    line
                }
            })
            .copied()
            .collect();
        let options = tobj::LoadOptions {
            triangulate: true,
            single_index: true,
            ..Default::default()
        };
        let file_error = |message: String| CollisionError::File {
            path: source.to_string(),
            message,
        };
        // Materials are never used: a loader that finds none keeps the reader off the disk.
        let (models, _materials) = tobj::load_obj_buf(&mut &positions_only[..], &options, |_| {
            Err(tobj::LoadError::OpenFileFailed)
        })
        .map_err(|e| file_error(format!("cannot read the OBJ mesh: {e}")))?;
        let mut vertices = Vec::new();
        let mut triangles = Vec::new();
        for m in &models {
            let base = u32::try_from(vertices.len())
                .map_err(|_| file_error("more than 2^32 vertices".into()))?;
            let mesh = &m.mesh;
            for p in mesh.positions.chunks_exact(3) {
                vertices.push(Vec3::new(p[0] as f64, p[1] as f64, p[2] as f64));
            }
            for t in mesh.indices.chunks_exact(3) {
                let index = |k: u32| {
                    base.checked_add(k)
                        .ok_or_else(|| file_error(format!("vertex index {k} is out of range")))
                };
                triangles.push([index(t[0])?, index(t[1])?, index(t[2])?]);
            }
        }
        Self::new(vertices, triangles).map_err(|e| file_error(e.to_string()))
    }

    /// The mesh with every vertex moved by `offset`.
    pub fn translated(&self, offset: Vec3) -> Self {
        Self {
            vertices: self.vertices.iter().map(|&v| v + offset).collect(),
            triangles: self.triangles.clone(),
        }
    }

    /// The bounding box.
    pub fn aabb(&self) -> Aabb3 {
        Aabb3::from_points(self.vertices.iter().copied())
    }

    /// Triangle `i`.
    pub fn triangle(&self, i: usize) -> Triangle3 {
        let [a, b, c] = self.triangles[i];
        Triangle3::new(
            self.vertices[a as usize],
            self.vertices[b as usize],
            self.vertices[c as usize],
        )
    }

    /// The parry triangle mesh (with its own BVH).
    pub fn to_parry(&self) -> Result<parry3d_f64::shape::TriMesh, CollisionError> {
        parry3d_f64::shape::TriMesh::new(self.vertices.clone(), self.triangles.clone())
            .map_err(|e| CollisionError::Geometry(format!("cannot build the triangle mesh: {e:?}")))
    }
}
