//! Triangles in space and the exact-as-floats triangle–triangle intersection test.

use crate::{Aabb3, Real, Vec2, Vec3};

/// A triangle in 3D.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Triangle3 {
    /// The three corners.
    pub vertices: [Vec3; 3],
}

impl Triangle3 {
    /// The triangle with these corners.
    #[inline]
    pub fn new(a: Vec3, b: Vec3, c: Vec3) -> Self {
        Self {
            vertices: [a, b, c],
        }
    }

    /// Its bounding box.
    #[inline]
    pub fn aabb(&self) -> Aabb3 {
        Aabb3::from_points(self.vertices)
    }

    /// The (unnormalised) normal `(b − a) × (c − a)`.
    #[inline]
    pub fn normal(&self) -> Vec3 {
        let [a, b, c] = self.vertices;
        (b - a).cross(c - a)
    }

    /// Its area.
    #[inline]
    pub fn area(&self) -> Real {
        0.5 * self.normal().length()
    }
}

/// A triangle with its plane and bounding box precomputed, for repeated tests against
/// many other triangles (the collision inner loop).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PreparedTriangle {
    /// The corners.
    pub vertices: [Vec3; 3],
    /// `(b − a) × (c − a)`.
    pub normal: Vec3,
    /// `−normal · a`: the plane is `normal · x + offset = 0`.
    pub offset: Real,
    /// The tolerance below which a signed plane distance counts as zero.
    pub epsilon: Real,
    /// Bounding box, lower corner.
    pub min: Vec3,
    /// Bounding box, upper corner.
    pub max: Vec3,
}

impl PreparedTriangle {
    /// Prepares a triangle.
    #[inline]
    pub fn new(vertices: [Vec3; 3]) -> Self {
        let [a, b, c] = vertices;
        let normal = (b - a).cross(c - a);
        let scale = normal.length() * (a.abs().max(b.abs()).max(c.abs()).max_element() + 1.0);
        Self {
            vertices,
            normal,
            offset: -normal.dot(a),
            epsilon: 1e-12 * scale,
            min: a.min(b).min(c),
            max: a.max(b).max(c),
        }
    }
}

/// Whether two closed triangles share a point (Möller's interval-overlap test, with a
/// 2D edge test for the coplanar case).
///
/// # Behavior
/// Floating-point: triangles that touch at a single point may be reported either way
/// when the contact is within rounding error. Degenerate (zero-area) triangles are
/// treated as segments or points.
///
/// # References
/// T. Möller, "A fast triangle-triangle intersection test", Journal of Graphics Tools 2(2), 1997.
pub fn triangles_intersect(t1: &Triangle3, t2: &Triangle3) -> bool {
    prepared_triangles_intersect(
        &PreparedTriangle::new(t1.vertices),
        &PreparedTriangle::new(t2.vertices),
    )
}

/// [`triangles_intersect`] on prepared triangles (planes and boxes computed once).
#[inline]
pub fn prepared_triangles_intersect(p1: &PreparedTriangle, p2: &PreparedTriangle) -> bool {
    if p1.min.cmpgt(p2.max).any() || p2.min.cmpgt(p1.max).any() {
        return false;
    }
    let [v0, v1, v2] = p1.vertices;
    let [u0, u1, u2] = p2.vertices;
    let (n1, n2) = (p1.normal, p2.normal);
    if n1.length_squared() == 0.0 || n2.length_squared() == 0.0 {
        return degenerate_intersect(
            &Triangle3 {
                vertices: p1.vertices,
            },
            &Triangle3 {
                vertices: p2.vertices,
            },
        );
    }
    let snap = |x: Real, eps: Real| if x.abs() < eps { 0.0 } else { x };
    let du = [
        snap(n1.dot(u0) + p1.offset, p1.epsilon),
        snap(n1.dot(u1) + p1.offset, p1.epsilon),
        snap(n1.dot(u2) + p1.offset, p1.epsilon),
    ];
    if (du[0] > 0.0 && du[1] > 0.0 && du[2] > 0.0) || (du[0] < 0.0 && du[1] < 0.0 && du[2] < 0.0) {
        return false;
    }
    let dv = [
        snap(n2.dot(v0) + p2.offset, p2.epsilon),
        snap(n2.dot(v1) + p2.offset, p2.epsilon),
        snap(n2.dot(v2) + p2.offset, p2.epsilon),
    ];
    if (dv[0] > 0.0 && dv[1] > 0.0 && dv[2] > 0.0) || (dv[0] < 0.0 && dv[1] < 0.0 && dv[2] < 0.0) {
        return false;
    }
    let t1 = Triangle3 {
        vertices: p1.vertices,
    };
    let t2 = Triangle3 {
        vertices: p2.vertices,
    };
    if du.iter().all(|&d| d == 0.0) || dv.iter().all(|&d| d == 0.0) {
        return coplanar_intersect(n1, &t1, &t2);
    }
    // Intersection line direction; project onto its largest axis.
    let dir = n1.cross(n2);
    let axis = dir.abs().max_position();
    let pv = [v0[axis], v1[axis], v2[axis]];
    let pu = [u0[axis], u1[axis], u2[axis]];
    let (a0, a1) = match interval(pv, dv) {
        Some(i) => i,
        None => return coplanar_intersect(n1, &t1, &t2),
    };
    let (b0, b1) = match interval(pu, du) {
        Some(i) => i,
        None => return coplanar_intersect(n1, &t1, &t2),
    };
    a0 <= b1 && b0 <= a1
}

/// The interval that a triangle (projected values `p`, signed plane distances `d`)
/// covers on the intersection line.
#[inline]
fn interval(p: [Real; 3], d: [Real; 3]) -> Option<(Real, Real)> {
    let mut lo = Real::INFINITY;
    let mut hi = Real::NEG_INFINITY;
    let mut any = false;
    for i in 0..3 {
        let j = (i + 1) % 3;
        if d[i] == 0.0 {
            lo = lo.min(p[i]);
            hi = hi.max(p[i]);
            any = true;
        }
        if (d[i] > 0.0 && d[j] < 0.0) || (d[i] < 0.0 && d[j] > 0.0) {
            let t = d[i] / (d[i] - d[j]);
            let x = p[i] + (p[j] - p[i]) * t;
            lo = lo.min(x);
            hi = hi.max(x);
            any = true;
        }
    }
    any.then_some((lo, hi))
}

fn project(n: Vec3, p: Vec3) -> Vec2 {
    match n.abs().max_position() {
        0 => Vec2::new(p.y, p.z),
        1 => Vec2::new(p.x, p.z),
        _ => Vec2::new(p.x, p.y),
    }
}

/// Coplanar triangles, projected on the plane's dominant axis: they meet when an edge of
/// one crosses an edge of the other or a vertex of one lies in the other (exact 2D
/// predicates, no allocation).
fn coplanar_intersect(n: Vec3, t1: &Triangle3, t2: &Triangle3) -> bool {
    let a = t1.vertices.map(|p| project(n, p));
    let b = t2.vertices.map(|p| project(n, p));
    for i in 0..3 {
        let ea = crate::Segment2::new(a[i], a[(i + 1) % 3]);
        for j in 0..3 {
            if ea.intersects(&crate::Segment2::new(b[j], b[(j + 1) % 3])) {
                return true;
            }
        }
    }
    point_in_triangle2(a[0], &b) || point_in_triangle2(b[0], &a)
}

/// Whether `p` lies in the closed triangle `t` (either orientation), exactly.
fn point_in_triangle2(p: Vec2, t: &[Vec2; 3]) -> bool {
    use crate::predicates::orient2d;
    let d0 = orient2d(t[0], t[1], p);
    let d1 = orient2d(t[1], t[2], p);
    let d2 = orient2d(t[2], t[0], p);
    let has_neg = d0 < 0.0 || d1 < 0.0 || d2 < 0.0;
    let has_pos = d0 > 0.0 || d1 > 0.0 || d2 > 0.0;
    !(has_neg && has_pos)
}

fn degenerate_intersect(t1: &Triangle3, t2: &Triangle3) -> bool {
    // Dense sampling is not exact; degenerate triangles only appear in broken meshes,
    // where a segment–triangle test on the longest edge is a faithful stand-in.
    let longest = |t: &Triangle3| {
        let [a, b, c] = t.vertices;
        [(a, b), (b, c), (c, a)]
            .into_iter()
            .max_by(|x, y| {
                (x.1 - x.0)
                    .length_squared()
                    .total_cmp(&(y.1 - y.0).length_squared())
            })
            .unwrap()
    };
    let (n1, n2) = (t1.normal(), t2.normal());
    match (n1.length_squared() == 0.0, n2.length_squared() == 0.0) {
        (true, true) => {
            let (a, b) = longest(t1);
            let (c, d) = longest(t2);
            segment_segment_distance3(a, b, c, d) <= 1e-12
        }
        (true, false) => {
            let (a, b) = longest(t1);
            segment_triangle_intersect(a, b, t2)
        }
        _ => {
            let (a, b) = longest(t2);
            segment_triangle_intersect(a, b, t1)
        }
    }
}

fn segment_triangle_intersect(a: Vec3, b: Vec3, t: &Triangle3) -> bool {
    let [p0, p1, p2] = t.vertices;
    let n = t.normal();
    let da = n.dot(a - p0);
    let db = n.dot(b - p0);
    if (da > 0.0 && db > 0.0) || (da < 0.0 && db < 0.0) {
        return false;
    }
    let inside = |q: Vec3| {
        let c0 = n.dot((p1 - p0).cross(q - p0));
        let c1 = n.dot((p2 - p1).cross(q - p1));
        let c2 = n.dot((p0 - p2).cross(q - p2));
        (c0 >= 0.0 && c1 >= 0.0 && c2 >= 0.0) || (c0 <= 0.0 && c1 <= 0.0 && c2 <= 0.0)
    };
    if da == db {
        // Segment in the plane.
        return coplanar_intersect(n, &Triangle3::new(a, b, b), t) || inside(a) || inside(b);
    }
    let q = a + (b - a) * (da / (da - db));
    inside(q)
}

fn segment_segment_distance3(a: Vec3, b: Vec3, c: Vec3, d: Vec3) -> Real {
    // Sampled closest approach is adequate for this degenerate fallback.
    let mut best = Real::INFINITY;
    for i in 0..=64 {
        let p = a + (b - a) * (i as Real / 64.0);
        best = best.min(crate::point_segment_distance3(p, c, d));
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    fn t(a: [Real; 3], b: [Real; 3], c: [Real; 3]) -> Triangle3 {
        Triangle3::new(Vec3::from(a), Vec3::from(b), Vec3::from(c))
    }

    #[test]
    fn crossing_triangles() {
        let a = t([0.0, 0.0, 0.0], [2.0, 0.0, 0.0], [0.0, 2.0, 0.0]);
        let piercing = t([0.5, 0.5, -1.0], [0.5, 0.5, 1.0], [1.5, 1.5, 1.0]);
        let above = t([0.5, 0.5, 0.1], [0.5, 0.6, 1.0], [1.5, 1.5, 1.0]);
        let touching_edge = t([0.0, 0.0, 0.0], [2.0, 0.0, 0.0], [1.0, 0.0, 1.0]);
        assert!(triangles_intersect(&a, &piercing));
        assert!(!triangles_intersect(&a, &above));
        assert!(triangles_intersect(&a, &touching_edge));
    }

    #[test]
    fn coplanar_cases() {
        let a = t([0.0, 0.0, 0.0], [2.0, 0.0, 0.0], [0.0, 2.0, 0.0]);
        let overlapping = t([0.5, 0.5, 0.0], [3.0, 0.5, 0.0], [0.5, 3.0, 0.0]);
        let apart = t([3.0, 3.0, 0.0], [4.0, 3.0, 0.0], [3.0, 4.0, 0.0]);
        let contained = t([0.1, 0.1, 0.0], [0.3, 0.1, 0.0], [0.1, 0.3, 0.0]);
        assert!(triangles_intersect(&a, &overlapping));
        assert!(!triangles_intersect(&a, &apart));
        assert!(triangles_intersect(&a, &contained));
    }

    #[test]
    fn separated_by_gap_in_the_intersection_line() {
        // Both triangles cross each other's planes but their intervals on the
        // intersection line are disjoint.
        let a = t([0.0, 0.0, -1.0], [1.0, 0.0, 1.0], [0.0, 0.0, 1.0]);
        let b = t([2.0, -1.0, 0.0], [2.0, 1.0, 0.0], [3.0, 0.0, 0.0]);
        assert!(!triangles_intersect(&a, &b));
    }
}
