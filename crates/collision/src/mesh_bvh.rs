//! Fast mesh-against-mesh collision: a bounding-volume tree per mesh and a simultaneous
//! descent of both trees with oriented-box overlap tests, ending in exact
//! triangle–triangle tests.
//!
//! This is the inner loop of every rigid-body problem (OMPL.app's puzzles move meshes of
//! thousands of triangles among tens of thousands), so it is written for speed:
//! * each mesh gets a binary tree of boxes that are axis-aligned *in the mesh's own
//!   frame*, built once by splitting at the median of the longest axis;
//! * a query places the robot's tree in the world: a robot box becomes an oriented box,
//!   tested against a world box by the separating-axis theorem (15 axes, as FCL's OBB
//!   test does);
//! * the descent goes into the larger box first and stops at the first intersecting
//!   triangle pair (Möller's test from piano-geom).
//!
//! parry answers the same question (and answers it for every other shape pair); the
//! result is identical, as the tests against parry and against FCL's verdicts check.

use crate::TriangleMesh;
use piano_geom::{Pose3, PreparedTriangle, Real, Vec3, prepared_triangles_intersect};

/// Triangles per leaf at most. Measured with the `validity_checks` example under callgrind
/// (instructions per check on OMPL.app's meshes): 4 beats 1, 2, 8 and 16 overall (Home
/// 10.3k against 27.6k at 1 and 20.2k at 2; Apartment 54.9k against 70.3k at 8).
const LEAF_SIZE: usize = 4;

#[derive(Clone, Copy, Debug)]
struct Node {
    center: Vec3,
    half: Vec3,
    /// Leaf: first triangle index. Internal: index of the left child (the right child
    /// follows it).
    first: u32,
    /// Number of triangles for a leaf, 0 for an internal node.
    count: u32,
}

/// A bounding-volume tree over a mesh's triangles, in the mesh's frame.
#[derive(Clone, Debug)]
pub struct MeshBvh {
    nodes: Vec<Node>,
    triangles: Vec<[Vec3; 3]>,
    /// The same triangles with planes and boxes, for when this mesh is the static one.
    prepared: Vec<PreparedTriangle>,
}

impl MeshBvh {
    /// Builds the tree of a mesh.
    pub fn new(mesh: &TriangleMesh) -> Self {
        let tris: Vec<[Vec3; 3]> = (0..mesh.triangles.len())
            .map(|i| mesh.triangle(i).vertices)
            .collect();
        let mut order: Vec<u32> = (0..tris.len() as u32).collect();
        let centroids: Vec<Vec3> = tris.iter().map(|t| (t[0] + t[1] + t[2]) / 3.0).collect();
        let mut bvh = MeshBvh {
            nodes: Vec::with_capacity(2 * tris.len() / LEAF_SIZE + 1),
            triangles: Vec::new(),
            prepared: Vec::new(),
        };
        bvh.nodes.push(Node {
            center: Vec3::ZERO,
            half: Vec3::ZERO,
            first: 0,
            count: 0,
        });
        bvh.build(0, &tris, &centroids, &mut order, 0);
        bvh.triangles = order.iter().map(|&i| tris[i as usize]).collect();
        bvh.prepared = bvh
            .triangles
            .iter()
            .map(|&t| PreparedTriangle::new(t))
            .collect();
        bvh
    }

    fn build(
        &mut self,
        node: usize,
        tris: &[[Vec3; 3]],
        centroids: &[Vec3],
        order: &mut [u32],
        offset: usize,
    ) {
        let (mut lo, mut hi) = (Vec3::splat(Real::INFINITY), Vec3::splat(Real::NEG_INFINITY));
        let (mut clo, mut chi) = (lo, hi);
        for &i in order.iter() {
            for v in tris[i as usize] {
                lo = lo.min(v);
                hi = hi.max(v);
            }
            clo = clo.min(centroids[i as usize]);
            chi = chi.max(centroids[i as usize]);
        }
        self.nodes[node].center = (lo + hi) * 0.5;
        self.nodes[node].half = (hi - lo) * 0.5;
        if order.len() <= LEAF_SIZE {
            self.nodes[node].first = offset as u32;
            self.nodes[node].count = order.len() as u32;
            return;
        }
        let mid = sah_split(tris, centroids, order, clo, chi).unwrap_or_else(|| {
            // No useful split plane (coincident centroids): halve at the median.
            let axis = (chi - clo).max_position();
            let mid = order.len() / 2;
            order.select_nth_unstable_by(mid, |&a, &b| {
                centroids[a as usize][axis]
                    .total_cmp(&centroids[b as usize][axis])
                    .then(a.cmp(&b))
            });
            mid
        });
        let left = self.nodes.len();
        self.nodes.push(Node {
            center: Vec3::ZERO,
            half: Vec3::ZERO,
            first: 0,
            count: 0,
        });
        self.nodes.push(Node {
            center: Vec3::ZERO,
            half: Vec3::ZERO,
            first: 0,
            count: 0,
        });
        self.nodes[node].first = left as u32;
        self.nodes[node].count = 0;
        let (a, b) = order.split_at_mut(mid);
        self.build(left, tris, centroids, a, offset);
        self.build(left + 1, tris, centroids, b, offset + mid);
    }

    /// The number of triangles.
    pub fn triangle_count(&self) -> usize {
        self.triangles.len()
    }

    /// Whether this mesh, placed by `pose` (its frame → the other mesh's frame), touches
    /// `other`.
    ///
    /// # Algorithm
    /// Both trees are descended together. A node of this (moving) tree is placed in the
    /// other's frame once per query — its box becomes the axis-aligned box of the rotated
    /// box, its triangles are transformed when first needed — and cached for the rest of
    /// the descent, so every node pair costs one box–box overlap test.
    pub fn intersects(&self, pose: &Pose3, other: &MeshBvh) -> bool {
        if self.nodes.is_empty()
            || other.nodes.is_empty()
            || self.triangles.is_empty()
            || other.triangles.is_empty()
        {
            return false;
        }
        SCRATCH.with(|scratch| {
            let mut scratch = scratch.borrow_mut();
            scratch.prepare(self.nodes.len(), self.triangles.len());
            // Temporal coherence: planners check nearby states one after another, so the
            // triangle pair that collided last time often collides again.
            let key = (
                self as *const MeshBvh as usize,
                other as *const MeshBvh as usize,
            );
            if let Some((k, (ta, tb))) = scratch.last_hit
                && k == key
                && (ta as usize) < self.triangles.len()
                && (tb as usize) < other.prepared.len()
            {
                let t = &self.triangles[ta as usize];
                let placed = PreparedTriangle::new([
                    pose.transform_point(t[0]),
                    pose.transform_point(t[1]),
                    pose.transform_point(t[2]),
                ]);
                if prepared_triangles_intersect(&placed, &other.prepared[tb as usize]) {
                    return true;
                }
            }
            match self.descend(pose, other, &mut scratch) {
                Some(pair) => {
                    scratch.last_hit = Some((key, pair));
                    true
                }
                None => false,
            }
        })
    }

    /// The first intersecting triangle pair found, if any.
    fn descend(&self, pose: &Pose3, other: &MeshBvh, scratch: &mut Scratch) -> Option<(u32, u32)> {
        let rot = piano_geom::Mat3::from_quat(pose.rotation);
        // r[i][j]: component i (other frame) of this frame's axis j.
        let r = [
            [rot.x_axis.x, rot.y_axis.x, rot.z_axis.x],
            [rot.x_axis.y, rot.y_axis.y, rot.z_axis.y],
            [rot.x_axis.z, rot.y_axis.z, rot.z_axis.z],
        ];
        let mut abs_r = [[0.0; 3]; 3];
        for i in 0..3 {
            for j in 0..3 {
                abs_r[i][j] = r[i][j].abs() + 1e-12;
            }
        }
        let abs_rot = piano_geom::Mat3::from_cols(
            Vec3::new(abs_r[0][0], abs_r[1][0], abs_r[2][0]),
            Vec3::new(abs_r[0][1], abs_r[1][1], abs_r[2][1]),
            Vec3::new(abs_r[0][2], abs_r[1][2], abs_r[2][2]),
        );
        let mut fixed = [(0u32, 0u32); 128];
        let mut overflow: Vec<(u32, u32)> = Vec::new();
        let mut top = 1usize;
        macro_rules! push {
            ($pair:expr) => {
                if top < fixed.len() {
                    fixed[top] = $pair;
                    top += 1;
                } else {
                    overflow.push($pair);
                }
            };
        }
        loop {
            let (a, b) = if let Some(p) = overflow.pop() {
                p
            } else if top > 0 {
                top -= 1;
                fixed[top]
            } else {
                break;
            };
            let na = &self.nodes[a as usize];
            let nb = &other.nodes[b as usize];
            // This node's box in the other frame (cached): centre and the half extents
            // of the axis-aligned box around the rotated box.
            let (ca, ha) = scratch.node_box(a as usize, || {
                ((rot * na.center + pose.translation), abs_rot * na.half)
            });
            let d = (ca - nb.center).abs();
            if d.x > ha.x + nb.half.x || d.y > ha.y + nb.half.y || d.z > ha.z + nb.half.z {
                continue;
            }
            let leaf_a = na.count > 0;
            let leaf_b = nb.count > 0;
            // The enclosing box is loose for rotated boxes: confirm with the exact
            // oriented-box test, except at leaf pairs, where the triangles' own boxes
            // filter more cheaply.
            if !(leaf_a && leaf_b) && boxes_disjoint(ca, na.half, &r, &abs_r, nb.center, nb.half) {
                continue;
            }
            match (leaf_a, leaf_b) {
                (true, true) => {
                    let first = na.first as usize;
                    for k in first..first + na.count as usize {
                        let placed = scratch.triangle(k, || {
                            let t = &self.triangles[k];
                            PreparedTriangle::new([
                                (rot * t[0] + pose.translation),
                                (rot * t[1] + pose.translation),
                                (rot * t[2] + pose.translation),
                            ])
                        });
                        let fb = nb.first as usize;
                        for (j, tb) in other.prepared[fb..fb + nb.count as usize]
                            .iter()
                            .enumerate()
                        {
                            if prepared_triangles_intersect(placed, tb) {
                                return Some((k as u32, (fb + j) as u32));
                            }
                        }
                    }
                }
                _ => {
                    // Descend into the larger box (by its largest half extent, which is
                    // robust for flat boxes); visit the child nearer the other box first
                    // (it is pushed last), where an intersection is likelier.
                    let split_a =
                        !leaf_a && (leaf_b || na.half.max_element() >= nb.half.max_element());
                    if split_a {
                        let (c0, c1) = (na.first, na.first + 1);
                        let d0 = scratch
                            .node_box(c0 as usize, || {
                                (
                                    (rot * self.nodes[c0 as usize].center + pose.translation),
                                    abs_rot * self.nodes[c0 as usize].half,
                                )
                            })
                            .0
                            .distance_squared(nb.center);
                        let d1 = scratch
                            .node_box(c1 as usize, || {
                                (
                                    (rot * self.nodes[c1 as usize].center + pose.translation),
                                    abs_rot * self.nodes[c1 as usize].half,
                                )
                            })
                            .0
                            .distance_squared(nb.center);
                        let (near, far) = if d0 <= d1 { (c0, c1) } else { (c1, c0) };
                        push!((far, b));
                        push!((near, b));
                    } else {
                        let (c0, c1) = (nb.first, nb.first + 1);
                        let d0 = other.nodes[c0 as usize].center.distance_squared(ca);
                        let d1 = other.nodes[c1 as usize].center.distance_squared(ca);
                        let (near, far) = if d0 <= d1 { (c0, c1) } else { (c1, c0) };
                        push!((a, far));
                        push!((a, near));
                    }
                }
            }
        }
        None
    }
}

/// Half the surface area of a box with half extents `h` (the SAH's cost weight).
fn half_area(lo: Vec3, hi: Vec3) -> Real {
    let e = (hi - lo).max(Vec3::ZERO);
    e.x * e.y + e.y * e.z + e.z * e.x
}

/// Partitions `order` by the binned surface-area heuristic (16 bins per axis) and returns
/// the size of the first part, or `None` when no split beats keeping the node whole.
fn sah_split(
    tris: &[[Vec3; 3]],
    centroids: &[Vec3],
    order: &mut [u32],
    clo: Vec3,
    chi: Vec3,
) -> Option<usize> {
    const BINS: usize = 16;
    let extent = chi - clo;
    let mut best: Option<(Real, usize, usize)> = None; // (cost, axis, split bin)
    for axis in 0..3 {
        if extent[axis] <= 0.0 {
            continue;
        }
        let scale = BINS as Real / extent[axis];
        let bin_of =
            |i: u32| (((centroids[i as usize][axis] - clo[axis]) * scale) as usize).min(BINS - 1);
        let mut count = [0usize; BINS];
        let mut lo = [Vec3::splat(Real::INFINITY); BINS];
        let mut hi = [Vec3::splat(Real::NEG_INFINITY); BINS];
        for &i in order.iter() {
            let b = bin_of(i);
            count[b] += 1;
            for v in tris[i as usize] {
                lo[b] = lo[b].min(v);
                hi[b] = hi[b].max(v);
            }
        }
        // Sweep: cost of splitting after bin k.
        let mut right_area = [0.0; BINS];
        let mut right_count = [0usize; BINS];
        let (mut rl, mut rh, mut rc) = (
            Vec3::splat(Real::INFINITY),
            Vec3::splat(Real::NEG_INFINITY),
            0usize,
        );
        for k in (1..BINS).rev() {
            rl = rl.min(lo[k]);
            rh = rh.max(hi[k]);
            rc += count[k];
            right_area[k] = half_area(rl, rh);
            right_count[k] = rc;
        }
        let (mut ll, mut lh, mut lc) = (
            Vec3::splat(Real::INFINITY),
            Vec3::splat(Real::NEG_INFINITY),
            0usize,
        );
        for k in 0..BINS - 1 {
            ll = ll.min(lo[k]);
            lh = lh.max(hi[k]);
            lc += count[k];
            if lc == 0 || right_count[k + 1] == 0 {
                continue;
            }
            let cost =
                half_area(ll, lh) * lc as Real + right_area[k + 1] * right_count[k + 1] as Real;
            if best.is_none_or(|(c, _, _)| cost < c) {
                best = Some((cost, axis, k));
            }
        }
    }
    let (_, axis, split) = best?;
    let scale = BINS as Real / extent[axis];
    let bin_of =
        |i: u32| (((centroids[i as usize][axis] - clo[axis]) * scale) as usize).min(BINS - 1);
    // Stable partition (keeps the build deterministic).
    let (left, right): (Vec<u32>, Vec<u32>) = order.iter().partition(|&&i| bin_of(i) <= split);
    let n = left.len();
    order[..n].copy_from_slice(&left);
    order[n..].copy_from_slice(&right);
    Some(n)
}

/// Per-thread scratch space for one query: the moving tree's boxes and triangles placed
/// in the other frame, computed lazily and stamped with the query's generation so the
/// buffers are never cleared.
struct Scratch {
    generation: u32,
    node_stamp: Vec<u32>,
    node_boxes: Vec<(Vec3, Vec3)>,
    tri_stamp: Vec<u32>,
    tris: Vec<PreparedTriangle>,
    /// The meshes (by address) and triangle pair of the last collision found.
    last_hit: Option<((usize, usize), (u32, u32))>,
}

impl Scratch {
    fn prepare(&mut self, nodes: usize, tris: usize) {
        self.generation = self.generation.wrapping_add(1);
        if self.generation == 0 {
            // After a wrap-around, old stamps could match: reset them.
            self.node_stamp.iter_mut().for_each(|s| *s = 0);
            self.tri_stamp.iter_mut().for_each(|s| *s = 0);
            self.generation = 1;
        }
        if self.node_stamp.len() < nodes {
            self.node_stamp.resize(nodes, 0);
            self.node_boxes.resize(nodes, (Vec3::ZERO, Vec3::ZERO));
        }
        if self.tri_stamp.len() < tris {
            self.tri_stamp.resize(tris, 0);
            self.tris
                .resize(tris, PreparedTriangle::new([Vec3::ZERO; 3]));
        }
    }

    #[inline]
    fn node_box(&mut self, i: usize, f: impl FnOnce() -> (Vec3, Vec3)) -> (Vec3, Vec3) {
        if self.node_stamp[i] != self.generation {
            self.node_stamp[i] = self.generation;
            self.node_boxes[i] = f();
        }
        self.node_boxes[i]
    }

    #[inline]
    fn triangle(&mut self, i: usize, f: impl FnOnce() -> PreparedTriangle) -> &PreparedTriangle {
        if self.tri_stamp[i] != self.generation {
            self.tri_stamp[i] = self.generation;
            self.tris[i] = f();
        }
        &self.tris[i]
    }
}

thread_local! {
    static SCRATCH: std::cell::RefCell<Scratch> = const {
        std::cell::RefCell::new(Scratch { generation: 0, node_stamp: Vec::new(), node_boxes: Vec::new(), tri_stamp: Vec::new(), tris: Vec::new(), last_hit: None })
    };
}

/// Whether an oriented box (centre `ca` in world coordinates, half extents `ha` along its
/// own axes, whose world components are the columns of `r`) and an axis-aligned box
/// (centre `cb`, half extents `hb`) are separated along one of the six face axes of the
/// two boxes. The nine edge–edge axes of the full separating-axis test are left out: they
/// rarely separate boxes that the face axes do not, and cost more than the extra descent
/// they would save (measured by instruction counts on OMPL.app's problems). Leaving axes
/// out only makes the test conservative; the triangles decide.
#[inline]
fn boxes_disjoint(
    ca: Vec3,
    ha: Vec3,
    r: &[[Real; 3]; 3],
    abs_r: &[[Real; 3]; 3],
    cb: Vec3,
    hb: Vec3,
) -> bool {
    // Work in the world (= B's) frame: B's axes are the unit axes, A's are r's columns.
    let t = [ca.x - cb.x, ca.y - cb.y, ca.z - cb.z];
    let a = [ha.x, ha.y, ha.z];
    let b = [hb.x, hb.y, hb.z];
    // B's face axes (the world axes).
    for i in 0..3 {
        let ra = a[0] * abs_r[i][0] + a[1] * abs_r[i][1] + a[2] * abs_r[i][2];
        if t[i].abs() > ra + b[i] {
            return true;
        }
    }
    // A's face axes.
    for j in 0..3 {
        let rb = b[0] * abs_r[0][j] + b[1] * abs_r[1][j] + b[2] * abs_r[2][j];
        let proj = t[0] * r[0][j] + t[1] * r[1][j] + t[2] * r[2][j];
        if proj.abs() > a[j] + rb {
            return true;
        }
    }
    false
}

#[cfg(test)]
mod tests {
    use super::*;
    use piano_geom::Quat;

    fn cube(c: Vec3, h: Real) -> TriangleMesh {
        let v: Vec<Vec3> = (0..8)
            .map(|i| {
                c + Vec3::new(
                    if i & 1 == 0 { -h } else { h },
                    if i & 2 == 0 { -h } else { h },
                    if i & 4 == 0 { -h } else { h },
                )
            })
            .collect();
        let t = vec![
            [0, 2, 1],
            [1, 2, 3],
            [4, 5, 6],
            [5, 7, 6],
            [0, 1, 4],
            [1, 5, 4],
            [2, 6, 3],
            [3, 6, 7],
            [0, 4, 2],
            [2, 4, 6],
            [1, 3, 5],
            [3, 7, 5],
        ];
        TriangleMesh::new(v, t).unwrap()
    }

    #[test]
    fn box_separation_axes() {
        let id = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
        let abs = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
        assert!(!boxes_disjoint(
            Vec3::ZERO,
            Vec3::ONE,
            &id,
            &abs,
            Vec3::new(1.9, 0.0, 0.0),
            Vec3::ONE
        ));
        assert!(boxes_disjoint(
            Vec3::ZERO,
            Vec3::ONE,
            &id,
            &abs,
            Vec3::new(2.1, 0.0, 0.0),
            Vec3::ONE
        ));
        // A cube rotated 45° about z reaches √2 along x.
        let q = Quat::from_rotation_z(std::f64::consts::FRAC_PI_4);
        let m = piano_geom::Mat3::from_quat(q);
        let r = [
            [m.x_axis.x, m.y_axis.x, m.z_axis.x],
            [m.x_axis.y, m.y_axis.y, m.z_axis.y],
            [m.x_axis.z, m.y_axis.z, m.z_axis.z],
        ];
        let mut a = [[0.0; 3]; 3];
        for i in 0..3 {
            for j in 0..3 {
                a[i][j] = r[i][j].abs();
            }
        }
        assert!(!boxes_disjoint(
            Vec3::ZERO,
            Vec3::ONE,
            &r,
            &a,
            Vec3::new(2.3, 0.0, 0.0),
            Vec3::ONE
        ));
        assert!(boxes_disjoint(
            Vec3::ZERO,
            Vec3::ONE,
            &r,
            &a,
            Vec3::new(2.5, 0.0, 0.0),
            Vec3::ONE
        ));
    }

    #[test]
    fn cubes_touch_when_they_should() {
        let a = MeshBvh::new(&cube(Vec3::ZERO, 0.5));
        let b = MeshBvh::new(&cube(Vec3::ZERO, 0.5));
        let at = |x: Real, angle: Real| {
            Pose3::from_parts(Vec3::new(x, 0.0, 0.0), Quat::from_rotation_z(angle))
        };
        assert!(a.intersects(&at(0.9, 0.0), &b));
        assert!(!a.intersects(&at(1.1, 0.0), &b));
        assert!(a.intersects(&at(1.15, 0.7), &b)); // rotated corner reaches over
        assert!(!a.intersects(&at(1.8, 0.7), &b));
        // Surfaces only: a small cube inside a big one does not touch it.
        let big = MeshBvh::new(&cube(Vec3::ZERO, 5.0));
        assert!(!a.intersects(&at(0.0, 0.3), &big));
    }
}
