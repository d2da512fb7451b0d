//! Simple polygons: area, orientation, convexity, point location, triangulation and
//! convex decomposition.

use crate::predicates::collinear_point_on_segment;
use crate::{Aabb2, Real, Segment2, Turn, Vec2, turn};
use std::fmt;

/// A polygon given by its vertices in boundary order (either orientation), the last
/// vertex joined back to the first. It is a solid region: its interior and boundary.
#[derive(Clone, Debug, PartialEq)]
pub struct Polygon {
    vertices: Vec<Vec2>,
}

/// The orientation of a polygon's boundary.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Orientation {
    /// Vertices run counter-clockwise (positive signed area).
    CounterClockwise,
    /// Vertices run clockwise (negative signed area).
    Clockwise,
    /// Zero signed area (degenerate).
    Degenerate,
}

/// Where a point lies relative to a polygon.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PointLocation {
    /// Strictly inside.
    Inside,
    /// On an edge or a vertex (decided exactly).
    OnBoundary,
    /// Strictly outside.
    Outside,
}

/// Why a list of vertices is not a usable simple polygon.
#[derive(Clone, Debug, PartialEq)]
pub enum PolygonError {
    /// Fewer than three vertices.
    TooFewVertices(usize),
    /// A coordinate is NaN or infinite.
    NonFinite {
        /// Index of the offending vertex.
        vertex: usize,
    },
    /// Two consecutive vertices are equal.
    RepeatedVertex {
        /// Index of the first of the two.
        vertex: usize,
    },
    /// The area is zero.
    ZeroArea,
    /// Two non-adjacent edges meet (the boundary crosses or touches itself).
    SelfIntersecting {
        /// Index of the first edge (from vertex `i` to `i + 1`).
        edge_a: usize,
        /// Index of the second edge.
        edge_b: usize,
    },
}

impl fmt::Display for PolygonError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            PolygonError::TooFewVertices(n) => {
                write!(f, "a polygon needs at least 3 vertices, got {n}")
            }
            PolygonError::NonFinite { vertex } => {
                write!(f, "vertex {vertex} has a NaN or infinite coordinate")
            }
            PolygonError::RepeatedVertex { vertex } => {
                write!(f, "vertices {vertex} and {} are equal", vertex + 1)
            }
            PolygonError::ZeroArea => write!(f, "the polygon has zero area"),
            PolygonError::SelfIntersecting { edge_a, edge_b } => {
                write!(
                    f,
                    "edges {edge_a} and {edge_b} intersect: the polygon is not simple"
                )
            }
        }
    }
}

impl std::error::Error for PolygonError {}

impl Polygon {
    /// A polygon with these vertices, as given (not checked; see [`Polygon::validated`]).
    pub fn new(vertices: Vec<Vec2>) -> Self {
        Self { vertices }
    }

    /// A polygon with these vertices after checking that it is simple: at least three
    /// finite, non-repeated vertices, positive area and no self-intersection.
    pub fn validated(vertices: Vec<Vec2>) -> Result<Self, PolygonError> {
        let p = Self::new(vertices);
        p.check_simple()?;
        Ok(p)
    }

    /// An axis-aligned rectangle with the given corners, counter-clockwise.
    pub fn rectangle(min: Vec2, max: Vec2) -> Self {
        Self::new(vec![
            min,
            Vec2::new(max.x, min.y),
            max,
            Vec2::new(min.x, max.y),
        ])
    }

    /// The vertices in boundary order.
    #[inline]
    pub fn vertices(&self) -> &[Vec2] {
        &self.vertices
    }

    /// Consumes the polygon and returns its vertices.
    pub fn into_vertices(self) -> Vec<Vec2> {
        self.vertices
    }

    /// Number of vertices.
    #[inline]
    pub fn len(&self) -> usize {
        self.vertices.len()
    }

    /// Whether there are no vertices.
    #[inline]
    pub fn is_empty(&self) -> bool {
        self.vertices.is_empty()
    }

    /// The edges, edge `i` running from vertex `i` to vertex `i + 1` (mod n).
    pub fn edges(&self) -> impl Iterator<Item = Segment2> + '_ {
        let n = self.vertices.len();
        (0..n).map(move |i| Segment2::new(self.vertices[i], self.vertices[(i + 1) % n]))
    }

    /// The signed area: positive for counter-clockwise vertices (shoelace formula).
    pub fn signed_area(&self) -> Real {
        let n = self.vertices.len();
        let mut twice = 0.0;
        for i in 0..n {
            let a = self.vertices[i];
            let b = self.vertices[(i + 1) % n];
            twice += a.perp_dot(b);
        }
        0.5 * twice
    }

    /// The enclosed area (always ≥ 0).
    pub fn area(&self) -> Real {
        self.signed_area().abs()
    }

    /// The perimeter: the sum of the edge lengths.
    pub fn perimeter(&self) -> Real {
        self.edges().map(|e| e.length()).sum()
    }

    /// The centroid of the enclosed region (the vertex mean for a degenerate polygon).
    pub fn centroid(&self) -> Vec2 {
        let n = self.vertices.len();
        let a = self.signed_area();
        if a.abs() < crate::EPSILON || n < 3 {
            return self.vertices.iter().copied().sum::<Vec2>() / n.max(1) as Real;
        }
        let mut c = Vec2::ZERO;
        for i in 0..n {
            let p = self.vertices[i];
            let q = self.vertices[(i + 1) % n];
            c += (p + q) * p.perp_dot(q);
        }
        c / (6.0 * a)
    }

    /// The orientation of the boundary.
    pub fn orientation(&self) -> Orientation {
        let a = self.signed_area();
        if a > 0.0 {
            Orientation::CounterClockwise
        } else if a < 0.0 {
            Orientation::Clockwise
        } else {
            Orientation::Degenerate
        }
    }

    /// The same polygon with counter-clockwise vertices.
    pub fn to_ccw(&self) -> Polygon {
        let mut v = self.vertices.clone();
        if self.signed_area() < 0.0 {
            v.reverse();
        }
        Polygon::new(v)
    }

    /// The bounding box.
    pub fn aabb(&self) -> Aabb2 {
        Aabb2::from_points(self.vertices.iter().copied())
    }

    /// The same polygon moved by `pose`.
    pub fn transformed(&self, pose: &crate::Pose2) -> Polygon {
        Polygon::new(
            self.vertices
                .iter()
                .map(|&v| pose.transform_point(v))
                .collect(),
        )
    }

    /// Checks that the polygon is simple (see [`Polygon::validated`]).
    ///
    /// # Complexity
    /// O(n²) edge pairs; exact predicates.
    pub fn check_simple(&self) -> Result<(), PolygonError> {
        let n = self.vertices.len();
        if n < 3 {
            return Err(PolygonError::TooFewVertices(n));
        }
        for (i, v) in self.vertices.iter().enumerate() {
            if !v.is_finite() {
                return Err(PolygonError::NonFinite { vertex: i });
            }
        }
        for i in 0..n {
            if self.vertices[i] == self.vertices[(i + 1) % n] {
                return Err(PolygonError::RepeatedVertex { vertex: i });
            }
        }
        if self.signed_area() == 0.0 {
            return Err(PolygonError::ZeroArea);
        }
        let edges: Vec<Segment2> = self.edges().collect();
        for i in 0..n {
            for j in (i + 1)..n {
                let adjacent = j == i + 1 || (i == 0 && j == n - 1);
                if adjacent {
                    // Adjacent edges share one vertex; they must not fold back on each
                    // other (collinear overlap beyond the shared vertex).
                    let (shared, p, q) = if j == i + 1 {
                        (edges[i].b, edges[i].a, edges[j].b)
                    } else {
                        (edges[i].a, edges[i].b, edges[j].a)
                    };
                    if turn(p, shared, q) == Turn::Collinear && (p - shared).dot(q - shared) > 0.0 {
                        return Err(PolygonError::SelfIntersecting {
                            edge_a: i,
                            edge_b: j,
                        });
                    }
                    continue;
                }
                if edges[i].intersects(&edges[j]) {
                    return Err(PolygonError::SelfIntersecting {
                        edge_a: i,
                        edge_b: j,
                    });
                }
            }
        }
        Ok(())
    }

    /// Whether the polygon is simple.
    pub fn is_simple(&self) -> bool {
        self.check_simple().is_ok()
    }

    /// Whether the polygon is convex: every turn goes the same way (collinear vertices
    /// allowed), and the boundary winds around once. Exact.
    pub fn is_convex(&self) -> bool {
        let n = self.vertices.len();
        if n < 3 {
            return false;
        }
        let mut sign = Turn::Collinear;
        for i in 0..n {
            let t = turn(
                self.vertices[i],
                self.vertices[(i + 1) % n],
                self.vertices[(i + 2) % n],
            );
            if t == Turn::Collinear {
                continue;
            }
            if sign == Turn::Collinear {
                sign = t;
            } else if t != sign {
                return false;
            }
        }
        if sign == Turn::Collinear {
            return false;
        }
        // Same-sign turns can still wind twice (a pentagram); the turning angle tells.
        let mut total = 0.0;
        for i in 0..n {
            let a = self.vertices[(i + 1) % n] - self.vertices[i];
            let b = self.vertices[(i + 2) % n] - self.vertices[(i + 1) % n];
            total += a.perp_dot(b).atan2(a.dot(b));
        }
        (total.abs() - crate::TAU).abs() < 1e-6
    }

    /// Where `p` lies: inside, on the boundary, or outside.
    ///
    /// # Behavior
    /// The boundary test is exact; the inside/outside decision is the crossing-number
    /// rule with exact orientation tests, so it is exact too.
    pub fn locate(&self, p: Vec2) -> PointLocation {
        let n = self.vertices.len();
        let mut winding = 0i32;
        for i in 0..n {
            let a = self.vertices[i];
            let b = self.vertices[(i + 1) % n];
            let t = turn(a, b, p);
            if t == Turn::Collinear && collinear_point_on_segment(p, a, b) {
                return PointLocation::OnBoundary;
            }
            if a.y <= p.y {
                if b.y > p.y && t == Turn::Left {
                    winding += 1;
                }
            } else if b.y <= p.y && t == Turn::Right {
                winding -= 1;
            }
        }
        if winding != 0 {
            PointLocation::Inside
        } else {
            PointLocation::Outside
        }
    }

    /// Whether `p` lies in the closed polygon (interior or boundary).
    #[inline]
    pub fn contains(&self, p: Vec2) -> bool {
        self.locate(p) != PointLocation::Outside
    }

    /// The Euclidean distance from `p` to the boundary.
    pub fn boundary_distance(&self, p: Vec2) -> Real {
        self.edges()
            .map(|e| e.distance_to_point(p))
            .fold(Real::INFINITY, Real::min)
    }

    /// Whether the two closed polygons share a point (touching counts). Exact.
    ///
    /// # Complexity
    /// O(n·m) edge pairs: a brute-force reference, not a broad-phase query.
    pub fn intersects(&self, other: &Polygon) -> bool {
        for e in self.edges() {
            for f in other.edges() {
                if e.intersects(&f) {
                    return true;
                }
            }
        }
        (!other.vertices.is_empty() && self.contains(other.vertices[0]))
            || (!self.vertices.is_empty() && other.contains(self.vertices[0]))
    }

    /// Whether the interiors of the two polygons overlap (touching along edges or at
    /// vertices does not count). Exact for simple polygons.
    pub fn interiors_overlap(&self, other: &Polygon) -> bool {
        for e in self.edges() {
            for f in other.edges() {
                if e.crosses_properly(&f) {
                    return true;
                }
            }
        }
        // Without proper crossings, the interiors overlap iff some point of one
        // interior lies inside the other: test edge midpoints nudged inwards and vertices.
        let probe = |a: &Polygon, b: &Polygon| {
            a.vertices
                .iter()
                .any(|&v| b.locate(v) == PointLocation::Inside)
                || a.edges()
                    .any(|e| b.locate(e.point_at(0.5)) == PointLocation::Inside)
        };
        if probe(self, other) || probe(other, self) {
            return true;
        }
        // Identical or boundary-sharing polygons: compare interior sample points.
        let inner = |a: &Polygon| -> Option<Vec2> {
            a.triangulate()
                .ok()?
                .first()
                .map(|t| (t[0] + t[1] + t[2]) / 3.0)
        };
        matches!(inner(self), Some(c) if other.locate(c) == PointLocation::Inside)
            || matches!(inner(other), Some(c) if self.locate(c) == PointLocation::Inside)
    }

    /// Splits a simple polygon into triangles by ear clipping.
    ///
    /// Collinear vertices are allowed (they are cut away as zero-area ears and never
    /// produce degenerate triangles). Triangles are counter-clockwise.
    ///
    /// # Complexity
    /// O(n²).
    pub fn triangulate(&self) -> Result<Vec<[Vec2; 3]>, PolygonError> {
        self.check_simple()?;
        let ccw = self.to_ccw();
        let v = ccw.vertices;
        let mut idx: Vec<usize> = (0..v.len()).collect();
        let mut tris = Vec::with_capacity(v.len().saturating_sub(2));
        let mut guard = 0usize;
        while idx.len() > 3 {
            let m = idx.len();
            let mut clipped = false;
            for k in 0..m {
                let (ip, ic, inx) = (idx[(k + m - 1) % m], idx[k], idx[(k + 1) % m]);
                let (a, b, c) = (v[ip], v[ic], v[inx]);
                match turn(a, b, c) {
                    Turn::Collinear => {
                        // A straight vertex: drop it, nothing to triangulate there.
                        idx.remove(k);
                        clipped = true;
                        break;
                    }
                    Turn::Right => continue,
                    Turn::Left => {}
                }
                let blocked = idx.iter().any(|&j| {
                    if j == ip || j == ic || j == inx {
                        return false;
                    }
                    let p = v[j];
                    if p == a || p == c {
                        return false;
                    }
                    turn(a, b, p) != Turn::Right
                        && turn(b, c, p) != Turn::Right
                        && turn(c, a, p) != Turn::Right
                });
                if !blocked {
                    tris.push([a, b, c]);
                    idx.remove(k);
                    clipped = true;
                    break;
                }
            }
            guard += 1;
            if !clipped || guard > 4 * v.len() * v.len() + 16 {
                // Cannot happen for a simple polygon; refuse rather than loop.
                return Err(PolygonError::SelfIntersecting {
                    edge_a: 0,
                    edge_b: 0,
                });
            }
        }
        if idx.len() == 3 && turn(v[idx[0]], v[idx[1]], v[idx[2]]) == Turn::Left {
            tris.push([v[idx[0]], v[idx[1]], v[idx[2]]]);
        }
        Ok(tris)
    }

    /// Splits a simple polygon into convex pieces (Hertel–Mehlhorn: triangulate, then
    /// remove every diagonal whose removal keeps both sides convex). The result has at
    /// most four times the optimal number of pieces; a convex input comes back whole.
    pub fn convex_decomposition(&self) -> Result<Vec<Polygon>, PolygonError> {
        self.check_simple()?;
        if self.is_convex() {
            return Ok(vec![self.to_ccw()]);
        }
        let mut pieces: Vec<Vec<Vec2>> = self
            .triangulate()?
            .into_iter()
            .map(|t| t.to_vec())
            .collect();
        loop {
            let mut merged_any = false;
            'outer: for i in 0..pieces.len() {
                for j in (i + 1)..pieces.len() {
                    if let Some(m) = merge_along_shared_edge(&pieces[i], &pieces[j])
                        && Polygon::new(m.clone()).is_convex()
                    {
                        pieces[i] = m;
                        pieces.swap_remove(j);
                        merged_any = true;
                        break 'outer;
                    }
                }
            }
            if !merged_any {
                break;
            }
        }
        Ok(pieces.into_iter().map(Polygon::new).collect())
    }
}

/// If the two counter-clockwise polygons share an edge (a→b in one, b→a in the other),
/// the polygon formed by joining them along it.
fn merge_along_shared_edge(p: &[Vec2], q: &[Vec2]) -> Option<Vec<Vec2>> {
    let (n, m) = (p.len(), q.len());
    for i in 0..n {
        let (a, b) = (p[i], p[(i + 1) % n]);
        for j in 0..m {
            if q[j] == b && q[(j + 1) % m] == a {
                // Walk p from b round to a, then q from a round to b (exclusive ends).
                let mut out = Vec::with_capacity(n + m - 2);
                for k in 0..n {
                    out.push(p[(i + 1 + k) % n]);
                }
                for k in 2..m {
                    out.push(q[(j + k) % m]);
                }
                return Some(out);
            }
        }
    }
    None
}

/// The convex hull of a point set, counter-clockwise, without collinear points
/// (Andrew's monotone chain with exact turns).
///
/// # Complexity
/// O(n log n).
///
/// # Example
/// ```
/// use piano_geom::{convex_hull, Vec2};
/// let pts = [Vec2::ZERO, Vec2::new(1.0, 0.0), Vec2::new(2.0, 0.0), Vec2::new(1.0, 1.0), Vec2::new(1.0, 0.2)];
/// let hull = convex_hull(&pts);
/// assert_eq!(hull.vertices(), &[Vec2::ZERO, Vec2::new(2.0, 0.0), Vec2::new(1.0, 1.0)]);
/// ```
pub fn convex_hull(points: &[Vec2]) -> Polygon {
    let mut pts: Vec<Vec2> = points.to_vec();
    pts.sort_by(|a, b| a.x.total_cmp(&b.x).then(a.y.total_cmp(&b.y)));
    pts.dedup();
    if pts.len() < 3 {
        return Polygon::new(pts);
    }
    let mut hull: Vec<Vec2> = Vec::with_capacity(2 * pts.len());
    for pass in 0..2 {
        let start = hull.len();
        let iter: Box<dyn Iterator<Item = &Vec2>> = if pass == 0 {
            Box::new(pts.iter())
        } else {
            Box::new(pts.iter().rev())
        };
        for &p in iter {
            while hull.len() >= start + 2
                && turn(hull[hull.len() - 2], hull[hull.len() - 1], p) != Turn::Left
            {
                hull.pop();
            }
            hull.push(p);
        }
        hull.pop();
    }
    Polygon::new(hull)
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn v(x: Real, y: Real) -> Vec2 {
        Vec2::new(x, y)
    }

    fn u_shape() -> Polygon {
        Polygon::new(vec![
            v(0.0, 0.0),
            v(3.0, 0.0),
            v(3.0, 3.0),
            v(2.0, 3.0),
            v(2.0, 1.0),
            v(1.0, 1.0),
            v(1.0, 3.0),
            v(0.0, 3.0),
        ])
    }

    #[test]
    fn area_orientation_convexity() {
        let sq = Polygon::rectangle(v(0.0, 0.0), v(2.0, 1.0));
        assert_eq!(sq.signed_area(), 2.0);
        assert_eq!(sq.orientation(), Orientation::CounterClockwise);
        assert!(sq.is_convex());
        let u = u_shape();
        assert_eq!(u.area(), 7.0);
        assert!(!u.is_convex());
        assert!(u.is_simple());
        let mut cw = u.vertices().to_vec();
        cw.reverse();
        assert_eq!(Polygon::new(cw).orientation(), Orientation::Clockwise);
        assert!((sq.centroid() - v(1.0, 0.5)).length() < 1e-12);
    }

    #[test]
    fn pentagram_is_not_convex() {
        let star: Vec<Vec2> = (0..5)
            .map(|i| {
                let a = (i * 2) as Real * crate::TAU / 5.0;
                v(a.cos(), a.sin())
            })
            .collect();
        assert!(!Polygon::new(star.clone()).is_convex());
        assert!(!Polygon::new(star).is_simple());
    }

    #[test]
    fn bowtie_is_reported_self_intersecting() {
        let bow = Polygon::new(vec![v(0.0, 0.0), v(2.0, 2.0), v(2.0, 0.0), v(0.0, 1.0)]);
        assert!(matches!(
            bow.check_simple(),
            Err(PolygonError::SelfIntersecting { .. })
        ));
        assert_eq!(
            Polygon::new(vec![v(0.0, 0.0), v(1.0, 0.0)]).check_simple(),
            Err(PolygonError::TooFewVertices(2))
        );
    }

    #[test]
    fn locate_points() {
        let u = u_shape();
        assert_eq!(u.locate(v(0.5, 2.0)), PointLocation::Inside);
        assert_eq!(u.locate(v(1.5, 2.0)), PointLocation::Outside); // in the notch
        assert_eq!(u.locate(v(1.5, 1.0)), PointLocation::OnBoundary);
        assert_eq!(u.locate(v(2.0, 3.0)), PointLocation::OnBoundary); // a vertex
        assert_eq!(u.locate(v(-0.1, 0.0)), PointLocation::Outside); // on an edge's line
    }

    #[test]
    fn triangulation_covers_the_area() {
        let u = u_shape();
        let tris = u.triangulate().unwrap();
        assert_eq!(tris.len(), 6);
        let total: Real = tris.iter().map(|t| Polygon::new(t.to_vec()).area()).sum();
        assert!((total - 7.0).abs() < 1e-12);
        // A polygon with collinear vertices along one edge.
        let p = Polygon::new(vec![
            v(0.0, 0.0),
            v(1.0, 0.0),
            v(2.0, 0.0),
            v(2.0, 2.0),
            v(0.0, 2.0),
        ]);
        let tris = p.triangulate().unwrap();
        let total: Real = tris.iter().map(|t| Polygon::new(t.to_vec()).area()).sum();
        assert!((total - 4.0).abs() < 1e-12);
        assert!(tris.iter().all(|t| turn(t[0], t[1], t[2]) == Turn::Left));
    }

    #[test]
    fn convex_decomposition_of_u() {
        let pieces = u_shape().convex_decomposition().unwrap();
        assert!(pieces.iter().all(|p| p.is_convex()));
        let total: Real = pieces.iter().map(|p| p.area()).sum();
        assert!((total - 7.0).abs() < 1e-12);
        assert!(pieces.len() <= 4, "{} pieces", pieces.len());
    }

    #[test]
    fn polygon_intersection() {
        let a = Polygon::rectangle(v(0.0, 0.0), v(1.0, 1.0));
        let touching = Polygon::rectangle(v(1.0, 0.0), v(2.0, 1.0));
        let inside = Polygon::rectangle(v(0.25, 0.25), v(0.5, 0.5));
        let apart = Polygon::rectangle(v(1.5, 0.0), v(2.0, 1.0));
        assert!(a.intersects(&touching));
        assert!(!a.interiors_overlap(&touching));
        assert!(a.intersects(&inside) && a.interiors_overlap(&inside));
        assert!(!a.intersects(&apart));
        assert!(a.interiors_overlap(&a.clone()));
    }

    proptest! {
        #[test]
        fn hull_contains_every_point_and_is_convex(
            pts in proptest::collection::vec((-10f64..10.0, -10f64..10.0), 3..40)
        ) {
            let pts: Vec<Vec2> = pts.into_iter().map(|(x, y)| v(x, y)).collect();
            let hull = convex_hull(&pts);
            if hull.len() >= 3 {
                prop_assert!(hull.is_convex());
                for &p in &pts {
                    prop_assert!(hull.contains(p));
                }
            }
        }

        // Star-shaped random polygons are simple: triangulation and decomposition must
        // preserve the area and the pieces must be convex.
        #[test]
        fn star_polygon_decomposition(
            radii in proptest::collection::vec(0.3f64..2.0, 3..25)
        ) {
            let n = radii.len();
            let pts: Vec<Vec2> = radii.iter().enumerate().map(|(i, r)| {
                let a = i as Real * crate::TAU / n as Real;
                v(r * a.cos(), r * a.sin())
            }).collect();
            let poly = Polygon::new(pts);
            prop_assume!(poly.is_simple());
            let area = poly.area();
            let tris = poly.triangulate().unwrap();
            let t_area: Real = tris.iter().map(|t| Polygon::new(t.to_vec()).area()).sum();
            prop_assert!((t_area - area).abs() < 1e-9 * area.max(1.0));
            let pieces = poly.convex_decomposition().unwrap();
            let p_area: Real = pieces.iter().map(|p| p.area()).sum();
            prop_assert!((p_area - area).abs() < 1e-9 * area.max(1.0));
            for p in &pieces {
                prop_assert!(p.is_convex());
            }
        }
    }
}
