//! Visibility graphs: shortest paths among polygonal obstacles in the plane.
//!
//! The shortest path from a start to a goal among polygonal obstacles (a path may touch
//! their boundaries but not enter their interiors) is a polygonal line whose inner
//! vertices are obstacle vertices. So it is a shortest path in the **visibility graph**:
//! the nodes are the start, the goal and every obstacle vertex, and two nodes are joined
//! when the segment between them does not enter any obstacle's interior. Segments along
//! polygon sides are edges; diagonals through a polygon's interior are not.
//!
//! Two builders give the same graph:
//! * [`Method::Naive`]: each pair of points tested against every edge and vertex,
//!   O(n³). The readable reference; works for overlapping obstacles too.
//! * [`Method::Sweep`]: Lee's rotational plane sweep, O(n² log n): around each point the
//!   others are visited in angular order while a balanced search tree (a treap) keeps the
//!   obstacle edges cut by the sweep ray, ordered by distance. Needs obstacles whose
//!   boundaries do not cross (they may touch); [`Method::Auto`] falls back to the naive
//!   builder when they cross.
//!
//! # Exactness
//! Every decision ("do these segments cross", "is this vertex on that segment", "does
//! the segment leave this vertex into the polygon's interior") is made with the exact
//! orientation predicate [`piano_geom::orient2d`] on the input coordinates, never with
//! constructed points or tolerances. That is what makes collinear vertices (a segment
//! through several vertices on one line), segments sliding along polygon sides, points on
//! edges and touching obstacles come out right. Lengths are then summed in `f64`.
//!
//! Since paths may slide along boundaries, two obstacles that merely touch along a side
//! leave a zero-width passage between them; obstacles meant to close a gap must overlap
//! (the naive builder handles overlapping obstacles).
//!
//! # Example
//! ```
//! use piano_geom::{Polygon, Vec2};
//! use piano_search::visgraph::{Method, VisibilityGraph};
//! let square = Polygon::rectangle(Vec2::new(2.0, 2.0), Vec2::new(4.0, 4.0));
//! let vg = VisibilityGraph::build(&[square], Vec2::new(0.0, 3.0), Vec2::new(6.0, 3.0), Method::Sweep).unwrap();
//! let (path, length) = vg.shortest_path().unwrap();
//! assert_eq!(path.len(), 4); // start, two corners, goal
//! assert!((length - (2.0 * 5f64.sqrt() + 2.0)).abs() < 1e-12);
//! ```
//!
//! # References
//! T. Lozano-Pérez, M. A. Wesley, "An algorithm for planning collision-free paths among
//! polyhedral obstacles", CACM 1979; D. T. Lee, PhD thesis, 1978 (the rotational sweep);
//! M. de Berg et al., *Computational Geometry*, 3rd ed., ch. 15.

use crate::{Graph, SearchError};
use piano_geom::{PointLocation, Polygon, Segment2, Turn, Vec2, turn};
use std::cmp::Ordering;
use treap::Treap;

mod file;
mod treap;

pub use file::{MAX_FILE_BYTES, VisgraphFile};

/// The largest coordinate magnitude [`VisibilityGraph::build`] and [`grow_obstacles`]
/// accept: 10⁶. Within it, every length is finite and every product in the orientation
/// predicates is far from overflow, so the predicates stay exact and the sorts see a total
/// order.
pub const MAX_COORD: f64 = 1e6;

/// The smallest non-zero coordinate magnitude accepted: 10⁻¹⁰⁰. Coordinate differences
/// are then either 0 or above 10⁻¹¹⁶, whose products and their rounding errors stay far
/// above the underflow threshold, which the exact predicates need.
pub const MIN_COORD: f64 = 1e-100;

/// The polygon sides [`grow_obstacles`] accepts for the disc (and the CLI for a circle).
pub const SEGMENTS: std::ops::RangeInclusive<usize> = 3..=1024;

/// Checks one coordinate against [`MAX_COORD`] and [`MIN_COORD`].
pub fn check_coordinate(value: f64, what: impl FnOnce() -> String) -> Result<(), SearchError> {
    let a = value.abs();
    if value == 0.0 || (MIN_COORD..=MAX_COORD).contains(&a) {
        Ok(())
    } else {
        Err(SearchError::BadCoordinate {
            what: what(),
            value,
        })
    }
}

/// Which visibility-graph builder to use.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Method {
    /// The O(n³) pairwise reference.
    Naive,
    /// Lee's O(n² log n) rotational sweep (obstacle boundaries must not cross).
    Sweep,
    /// The sweep when the obstacle boundaries do not cross, else the naive builder.
    Auto,
}

/// What a node of the visibility graph is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum NodeKind {
    /// The start (node 0).
    Start,
    /// The goal (node 1).
    Goal,
    /// Vertex `vertex` of obstacle `obstacle` (in the obstacle's counter-clockwise order).
    Vertex {
        /// The obstacle.
        obstacle: usize,
        /// The vertex.
        vertex: usize,
    },
}

/// A built visibility graph.
#[derive(Clone, Debug)]
pub struct VisibilityGraph {
    /// The obstacles, counter-clockwise.
    pub obstacles: Vec<Polygon>,
    /// Node positions: `points[0]` the start, `points[1]` the goal, then the obstacle
    /// vertices in order.
    pub points: Vec<Vec2>,
    /// What each node is.
    pub kinds: Vec<NodeKind>,
    /// The visibility edges `(i, j)` with `i < j`, sorted.
    pub edges: Vec<(usize, usize)>,
    /// The searchable graph (each edge both ways, cost = Euclidean length).
    pub graph: Graph,
    /// The builder actually used.
    pub method: Method,
}

/// Where a point touches an obstacle boundary.
#[derive(Clone, Copy, Debug)]
enum Incidence {
    /// At vertex `v` of obstacle `o`.
    Vertex(usize, usize),
    /// In the relative interior of edge `e` (from vertex e to e+1) of obstacle `o`.
    Edge(usize, usize),
}

struct Scene<'a> {
    polys: &'a [Polygon],
    points: Vec<Vec2>,
    /// Whether a node may be used (false: an obstacle vertex strictly inside another
    /// obstacle).
    usable: Vec<bool>,
    incidences: Vec<Vec<Incidence>>,
    /// All obstacle edges: (obstacle, edge index, a, b, node of a, node of b).
    edges: Vec<(usize, usize, Vec2, Vec2, usize, usize)>,
    /// For each node, the edges incident to it (indices into `edges`).
    incident: Vec<Vec<usize>>,
}

impl Scene<'_> {
    /// Whether leaving point `i` towards `q` goes strictly into some obstacle's interior.
    fn enters_at(&self, i: usize, q: Vec2) -> bool {
        self.incidences[i].iter().any(|&inc| match inc {
            Incidence::Vertex(o, v) => {
                let vs = self.polys[o].vertices();
                let n = vs.len();
                enters_wedge(vs[(v + n - 1) % n], vs[v], vs[(v + 1) % n], q)
            }
            Incidence::Edge(o, e) => {
                let vs = self.polys[o].vertices();
                let n = vs.len();
                turn(vs[e], vs[(e + 1) % n], q) == Turn::Left
            }
        })
    }

    /// The naive test: does the segment between nodes `i` and `j` avoid every interior?
    fn visible_naive(&self, i: usize, j: usize) -> bool {
        let (p, q) = (self.points[i], self.points[j]);
        if p == q {
            return true;
        }
        if self.enters_at(i, q) || self.enters_at(j, p) {
            return false;
        }
        let s = Segment2::new(p, q);
        for &(_, _, a, b, _, _) in &self.edges {
            if s.crosses_properly(&Segment2::new(a, b)) {
                return false;
            }
        }
        // Obstacle vertices strictly inside the segment: the segment must not enter the
        // interior there, in either direction.
        for k in 2..self.points.len() {
            let v = self.points[k];
            if v == p || v == q || turn(p, q, v) != Turn::Collinear || !strictly_between(p, q, v) {
                continue;
            }
            if self.enters_at(k, p) || self.enters_at(k, q) {
                return false;
            }
        }
        true
    }
}

/// Whether direction `v → q` points strictly into the interior of a counter-clockwise
/// polygon at its vertex `v` (previous vertex `u`, next `w`). Exact.
fn enters_wedge(u: Vec2, v: Vec2, w: Vec2, q: Vec2) -> bool {
    let left_of_in = turn(u, v, q) == Turn::Left;
    let left_of_out = turn(v, w, q) == Turn::Left;
    match turn(u, v, w) {
        Turn::Left => left_of_in && left_of_out,
        Turn::Right => left_of_in || left_of_out,
        Turn::Collinear => left_of_in,
    }
}

/// `v` (collinear with `p`, `q`) lies strictly between them.
fn strictly_between(p: Vec2, q: Vec2, v: Vec2) -> bool {
    let on =
        v.x >= p.x.min(q.x) && v.x <= p.x.max(q.x) && v.y >= p.y.min(q.y) && v.y <= p.y.max(q.y);
    on && v != p && v != q
}

fn prepare(
    obstacles: &[Polygon],
    start: Vec2,
    goal: Vec2,
) -> Result<(Vec<Polygon>, Vec<NodeKind>), SearchError> {
    for (what, pt) in [("start", start), ("goal", goal)] {
        check_coordinate(pt.x, || format!("{what} x"))?;
        check_coordinate(pt.y, || format!("{what} y"))?;
    }
    for (k, p) in obstacles.iter().enumerate() {
        for (v, q) in p.vertices().iter().enumerate() {
            check_coordinate(q.x, || format!("obstacle {k} vertex {v} x"))?;
            check_coordinate(q.y, || format!("obstacle {k} vertex {v} y"))?;
        }
    }
    let mut polys = Vec::with_capacity(obstacles.len());
    for (k, p) in obstacles.iter().enumerate() {
        p.check_simple().map_err(|e| SearchError::BadPolygon {
            index: k,
            message: e.to_string(),
        })?;
        polys.push(p.to_ccw());
    }
    for (what, pt) in [("start", start), ("goal", goal)] {
        if let Some(o) = polys
            .iter()
            .position(|p| p.locate(pt) == PointLocation::Inside)
        {
            return Err(SearchError::InsideObstacle {
                what,
                x: pt.x,
                y: pt.y,
                obstacle: o,
            });
        }
    }
    let mut kinds = vec![NodeKind::Start, NodeKind::Goal];
    for (o, p) in polys.iter().enumerate() {
        for v in 0..p.len() {
            kinds.push(NodeKind::Vertex {
                obstacle: o,
                vertex: v,
            });
        }
    }
    Ok((polys, kinds))
}

fn scene<'a>(polys: &'a [Polygon], start: Vec2, goal: Vec2, kinds: &[NodeKind]) -> Scene<'a> {
    let mut points = vec![start, goal];
    let mut edges = Vec::new();
    for (o, p) in polys.iter().enumerate() {
        let base = points.len();
        let n = p.len();
        for (v, &pt) in p.vertices().iter().enumerate() {
            points.push(pt);
            edges.push((
                o,
                v,
                pt,
                p.vertices()[(v + 1) % n],
                base + v,
                base + (v + 1) % n,
            ));
        }
    }
    let mut incident = vec![Vec::new(); points.len()];
    for (k, e) in edges.iter().enumerate() {
        incident[e.4].push(k);
        incident[e.5].push(k);
    }
    // Incidences of each point with every obstacle boundary (O(points × edges)).
    let mut incidences = vec![Vec::new(); points.len()];
    let mut usable = vec![true; points.len()];
    for (i, &pt) in points.iter().enumerate() {
        for (o, p) in polys.iter().enumerate() {
            let vs = p.vertices();
            let n = vs.len();
            let mut on_vertex = false;
            for (v, &w) in vs.iter().enumerate() {
                if w == pt {
                    incidences[i].push(Incidence::Vertex(o, v));
                    on_vertex = true;
                }
            }
            if on_vertex {
                continue;
            }
            for e in 0..n {
                let (a, b) = (vs[e], vs[(e + 1) % n]);
                if turn(a, b, pt) == Turn::Collinear && strictly_between(a, b, pt) {
                    incidences[i].push(Incidence::Edge(o, e));
                }
            }
            if let NodeKind::Vertex { obstacle, .. } = kinds[i]
                && obstacle != o
                && p.locate(pt) == PointLocation::Inside
            {
                usable[i] = false;
            }
        }
    }
    Scene {
        polys,
        points,
        usable,
        incidences,
        edges,
        incident,
    }
}

impl VisibilityGraph {
    /// Builds the visibility graph of `obstacles` (simple polygons, any orientation)
    /// with `start` and `goal`.
    ///
    /// # Errors
    /// [`SearchError::BadPolygon`] for a polygon that is not simple,
    /// [`SearchError::InsideObstacle`] for a start or goal strictly inside an obstacle (on
    /// the boundary is fine), and [`SearchError::BadPolygon`] when [`Method::Sweep`] is
    /// asked for obstacles whose boundaries cross.
    /// [`SearchError::BadCoordinate`] for a coordinate outside [`MAX_COORD`] /
    /// [`MIN_COORD`], naming it (`start x`, `obstacle 2 vertex 5 y`).
    ///
    /// # Complexity
    /// O(n² log n) for [`Method::Sweep`], O(n³) for [`Method::Naive`], n the number of
    /// vertices; [`Method::Auto`] adds an O(n²) crossing check.
    pub fn build(
        obstacles: &[Polygon],
        start: Vec2,
        goal: Vec2,
        method: Method,
    ) -> Result<Self, SearchError> {
        let (polys, kinds) = prepare(obstacles, start, goal)?;
        let sc = scene(&polys, start, goal, &kinds);
        let method = match method {
            Method::Naive => Method::Naive,
            Method::Sweep | Method::Auto => match crossing_pair(&sc) {
                None => Method::Sweep,
                Some((a, b)) if method == Method::Sweep => {
                    return Err(SearchError::BadPolygon {
                        index: a,
                        message: format!(
                            "its boundary crosses obstacle {b}'s; the sweep needs non-crossing obstacles (use the naive method)"
                        ),
                    });
                }
                Some(_) => Method::Naive,
            },
        };
        let n = sc.points.len();
        let mut edges = Vec::new();
        match method {
            Method::Naive => {
                for i in 0..n {
                    if !sc.usable[i] {
                        continue;
                    }
                    for j in (i + 1)..n {
                        if sc.usable[j] && sc.visible_naive(i, j) {
                            edges.push((i, j));
                        }
                    }
                }
            }
            _ => {
                for i in 0..n {
                    if !sc.usable[i] {
                        continue;
                    }
                    for j in sweep_from(&sc, i) {
                        if j > i && sc.usable[j] {
                            edges.push((i, j));
                        }
                    }
                }
            }
        }
        edges.sort_unstable();
        edges.dedup();
        let mut graph = Graph::new(n);
        for &(i, j) in &edges {
            // Finite: every coordinate is within MAX_COORD.
            graph.add_undirected_edge(i, j, sc.points[i].distance(sc.points[j]))?;
        }
        let points = sc.points;
        Ok(Self {
            obstacles: polys,
            points,
            kinds,
            edges,
            graph,
            method,
        })
    }

    /// The shortest path from the start to the goal (A* with the Euclidean heuristic,
    /// which is consistent): its points and length, `None` when the goal is unreachable.
    pub fn shortest_path(&self) -> Option<(Vec<Vec2>, f64)> {
        let goal = self.points[1];
        let r = self
            .graph
            .astar(0, 1, |u| self.points[u].distance(goal))
            .expect("valid graph");
        r.solution
            .map(|s| (s.path.iter().map(|&i| self.points[i]).collect(), s.cost))
    }

    /// The nodes of the shortest path (see [`VisibilityGraph::shortest_path`]).
    pub fn shortest_path_nodes(&self) -> Option<(Vec<usize>, f64)> {
        let goal = self.points[1];
        let r = self
            .graph
            .astar(0, 1, |u| self.points[u].distance(goal))
            .expect("valid graph");
        r.solution.map(|s| (s.path, s.cost))
    }
}

/// Two obstacles whose boundaries cross properly (or overlap with one inside the
/// other), if any. O(E²).
fn crossing_pair(sc: &Scene) -> Option<(usize, usize)> {
    for (k, e) in sc.edges.iter().enumerate() {
        for f in &sc.edges[k + 1..] {
            if e.0 != f.0 && Segment2::new(e.2, e.3).crosses_properly(&Segment2::new(f.2, f.3)) {
                return Some((e.0, f.0));
            }
        }
    }
    // A vertex strictly inside another obstacle (nested or overlapping without proper
    // crossings, e.g. through shared vertices).
    for (i, u) in sc.usable.iter().enumerate() {
        if !u {
            let o = sc.edges.iter().find(|e| e.4 == i).map_or(0, |e| e.0);
            return Some((o, o));
        }
    }
    None
}

// ---------------------------------------------------------------------------------------
// Lee's rotational sweep.

/// The side of point `x` relative to the directed line `a → b`: 1 left, -1 right, 0 on.
#[inline]
fn side(a: Vec2, b: Vec2, x: Vec2) -> i8 {
    match turn(a, b, x) {
        Turn::Left => 1,
        Turn::Right => -1,
        Turn::Collinear => 0,
    }
}

/// The nodes visible from node `i`, by Lee's rotational sweep around it.
fn sweep_from(sc: &Scene, i: usize) -> Vec<usize> {
    let p = sc.points[i];
    let n = sc.points.len();
    // Angular order, counter-clockwise from the +x direction; ties by distance.
    let half = |q: Vec2| -> u8 {
        if q.y > p.y || (q.y == p.y && q.x > p.x) {
            0
        } else {
            1
        }
    };
    let mut order: Vec<usize> = (0..n).filter(|&j| sc.points[j] != p).collect();
    order.sort_by(|&a, &b| {
        let (qa, qb) = (sc.points[a], sc.points[b]);
        half(qa)
            .cmp(&half(qb))
            .then_with(|| match turn(p, qa, qb) {
                Turn::Left => Ordering::Less,
                Turn::Right => Ordering::Greater,
                Turn::Collinear => closer_on_ray(p, qa, qb),
            })
            .then(a.cmp(&b))
    });
    let edges = &sc.edges;
    // The edge order along rays from p (edges whose line avoids p only).
    let mut cmp = |e: usize, f: usize| -> Ordering {
        if e == f {
            return Ordering::Equal;
        }
        let (e1, e2) = (edges[e].2, edges[e].3);
        let (f1, f2) = (edges[f].2, edges[f].3);
        let sp = side(e1, e2, p);
        let (s1, s2) = (side(e1, e2, f1), side(e1, e2, f2));
        if s1 == 0 && s2 == 0 {
            return e.cmp(&f);
        }
        if s1 != sp && s2 != sp {
            return Ordering::Less; // f lies beyond e's line: e is in front
        }
        if s1 != -sp && s2 != -sp {
            return Ordering::Greater;
        }
        let tp = side(f1, f2, p);
        let (t1, t2) = (side(f1, f2, e1), side(f1, f2, e2));
        if t1 != -tp && t2 != -tp {
            Ordering::Less
        } else if t1 != tp && t2 != tp {
            Ordering::Greater
        } else {
            e.cmp(&f) // crossing edges: excluded by the caller
        }
    };
    let mut tree = Treap::new();
    // Edges properly cut by the initial ray (from p towards +x), not through p.
    for (k, e) in edges.iter().enumerate() {
        let (a, b) = (e.2, e.3);
        if side(a, b, p) == 0 {
            continue;
        }
        let (lo, hi) = if a.y < b.y { (a, b) } else { (b, a) };
        if lo.y < p.y && hi.y > p.y && turn(lo, hi, p) == Turn::Left {
            tree.insert(k, &mut cmp);
        }
    }
    // Coincident points (a vertex shared by touching obstacles, a start on a vertex)
    // see each other at distance 0.
    let mut visible: Vec<usize> = (0..n).filter(|&j| j != i && sc.points[j] == p).collect();
    let mut prev: Option<(usize, bool)> = None; // previous point and whether p sees it
    let mut group_start = 0;
    for (pos, &w) in order.iter().enumerate() {
        let q = sc.points[w];
        // Is the previous point on the segment p–w (same direction, closer)?
        let chain = prev.filter(|&(u, _)| {
            let r = sc.points[u];
            turn(p, r, q) == Turn::Collinear && half(r) == half(q)
        });
        let clear = if let Some((u, clear_u)) = chain {
            let r = sc.points[u];
            if r == q {
                clear_u
            } else {
                clear_u
                    && !sc.enters_at(u, q)
                    && !sc.enters_at(w, p)
                    && !blocked_beyond(&mut tree, edges, p, r, q)
            }
        } else {
            !sc.enters_at(i, q) && !sc.enters_at(w, p) && !blocked_before(&tree, edges, q, p)
        };
        if clear {
            visible.push(w);
        }
        prev = Some((w, clear));
        // Update the status once per position (coincident points of touching obstacles
        // form one event): every edge ending here behind the ray leaves before any edge
        // starting here enters, so two edges that only share this point are never in the
        // tree together.
        if order.get(pos + 1).is_some_and(|&nx| sc.points[nx] == q) {
            continue;
        }
        let group = &order[group_start..=pos];
        group_start = pos + 1;
        for &u in group {
            for &k in &sc.incident[u] {
                let e = &edges[k];
                let other = if e.2 == q { e.3 } else { e.2 };
                if turn(p, q, other) == Turn::Right {
                    tree.remove(k, &mut cmp);
                }
            }
        }
        for &u in group {
            for &k in &sc.incident[u] {
                let e = &edges[k];
                let other = if e.2 == q { e.3 } else { e.2 };
                if turn(p, q, other) == Turn::Left && side(e.2, e.3, p) != 0 {
                    tree.insert(k, &mut cmp);
                }
            }
        }
    }
    visible
}

/// For collinear `a`, `b` on one ray from `p`: whether `a` is closer. Exact.
fn closer_on_ray(p: Vec2, a: Vec2, b: Vec2) -> Ordering {
    let d = a - p;
    if d.x.abs() >= d.y.abs() {
        if d.x > 0.0 {
            a.x.total_cmp(&b.x)
        } else {
            b.x.total_cmp(&a.x)
        }
    } else if d.y > 0.0 {
        a.y.total_cmp(&b.y)
    } else {
        b.y.total_cmp(&a.y)
    }
}

/// Whether the nearest edge of the status cuts the ray `p → q` strictly before `q`.
fn blocked_before(
    tree: &Treap,
    edges: &[(usize, usize, Vec2, Vec2, usize, usize)],
    q: Vec2,
    p: Vec2,
) -> bool {
    match tree.min() {
        Some(k) => {
            let (a, b) = (edges[k].2, edges[k].3);
            let sq = side(a, b, q);
            sq != 0 && sq == -side(a, b, p)
        }
        None => false,
    }
}

/// Whether an edge of the status cuts the ray strictly between `r` and `q` (both on the
/// ray from `p`, `r` closer).
fn blocked_beyond(
    tree: &mut Treap,
    edges: &[(usize, usize, Vec2, Vec2, usize, usize)],
    p: Vec2,
    r: Vec2,
    q: Vec2,
) -> bool {
    let first = tree.first_where(&mut |k| {
        let (a, b) = (edges[k].2, edges[k].3);
        let sr = side(a, b, r);
        sr != 0 && sr == side(a, b, p)
    });
    match first {
        Some(k) => {
            let (a, b) = (edges[k].2, edges[k].3);
            let sq = side(a, b, q);
            sq != 0 && sq == -side(a, b, p)
        }
        None => false,
    }
}

/// Grows polygonal obstacles by a disc of radius `radius`, approximated by the regular
/// `segments`-gon **circumscribed** about it: the result is the union (returned as a list
/// of convex polygons, which may overlap) of the Minkowski sums of each obstacle's convex
/// pieces with that polygon.
///
/// # What is exact
/// The grown region contains the true C-obstacle of the disc (every point within
/// `radius` of an obstacle) and lies within `radius / cos(π / segments)` of it, so a path
/// that avoids it is collision-free for the disc (conservative), and its length exceeds
/// the true shortest length by a factor that tends to 1 as `segments` grows. The point
/// robot's visibility graph on the grown obstacles is then exact for that polygonal
/// approximation.
///
/// # Errors
/// [`SearchError::OutOfRange`] for `segments` outside [`SEGMENTS`] or a radius outside
/// (0, [`MAX_COORD`]]; [`SearchError::BadCoordinate`] for a vertex outside the coordinate
/// range; [`SearchError::BadPolygon`] for a polygon that is not simple.
pub fn grow_obstacles(
    obstacles: &[Polygon],
    radius: f64,
    segments: usize,
) -> Result<Vec<Polygon>, SearchError> {
    if !SEGMENTS.contains(&segments) {
        return Err(SearchError::OutOfRange {
            name: "segments",
            value: segments.to_string(),
            range: "3..=1024",
        });
    }
    if !(radius > 0.0 && radius <= MAX_COORD) {
        return Err(SearchError::OutOfRange {
            name: "radius",
            value: format!("{radius:?}"),
            range: "(0, 1e6]",
        });
    }
    for (k, p) in obstacles.iter().enumerate() {
        for (v, q) in p.vertices().iter().enumerate() {
            check_coordinate(q.x, || format!("obstacle {k} vertex {v} x"))?;
            check_coordinate(q.y, || format!("obstacle {k} vertex {v} y"))?;
        }
    }
    let n = segments;
    let r = radius / (std::f64::consts::PI / n as f64).cos();
    let disc = Polygon::new(
        (0..n)
            .map(|i| {
                let a = (i as f64 + 0.5) * std::f64::consts::TAU / n as f64;
                Vec2::new(r * a.cos(), r * a.sin())
            })
            .collect(),
    );
    let mut out = Vec::new();
    for (k, o) in obstacles.iter().enumerate() {
        let pieces = o
            .convex_decomposition()
            .map_err(|e| SearchError::BadPolygon {
                index: k,
                message: e.to_string(),
            })?;
        for piece in &pieces {
            out.push(piano_cspace::cobstacle::minkowski_sum_convex(piece, &disc));
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn v(x: f64, y: f64) -> Vec2 {
        Vec2::new(x, y)
    }

    fn both(obs: &[Polygon], s: Vec2, g: Vec2) -> (VisibilityGraph, VisibilityGraph) {
        let a = VisibilityGraph::build(obs, s, g, Method::Naive).unwrap();
        let b = VisibilityGraph::build(obs, s, g, Method::Sweep).unwrap();
        assert_eq!(a.edges, b.edges, "naive and sweep differ");
        (a, b)
    }

    #[test]
    fn square_sides_are_edges_and_diagonals_are_not() {
        let sq = Polygon::rectangle(v(0.0, 0.0), v(2.0, 2.0));
        let (g, _) = both(&[sq], v(-1.0, 1.0), v(3.0, 1.0));
        // Nodes 2..6 are the corners (0,0),(2,0),(2,2),(0,2).
        for side in [(2, 3), (3, 4), (4, 5), (2, 5)] {
            assert!(g.edges.contains(&side), "side {side:?} missing");
        }
        assert!(!g.edges.contains(&(2, 4)) && !g.edges.contains(&(3, 5)));
        assert!(!g.edges.contains(&(0, 1)));
        let (_, len) = g.shortest_path().unwrap();
        assert!((len - (2.0 * 2f64.sqrt() + 2.0)).abs() < 1e-12);
    }

    #[test]
    fn collinear_vertices_and_grazing_segments() {
        // Three boxes in a row touching the line y = 1 from below with their top sides:
        // the segment along y = 1 slides along them and is visible end to end.
        let boxes: Vec<Polygon> = (0..3)
            .map(|k| Polygon::rectangle(v(2.0 * k as f64, 0.0), v(2.0 * k as f64 + 1.0, 1.0)))
            .collect();
        let (g, _) = both(&boxes, v(-1.0, 1.0), v(7.0, 1.0));
        assert!(g.edges.contains(&(0, 1)));
        // A polygon with a straight (collinear) vertex, and a start on an edge.
        let p = Polygon::new(vec![
            v(0.0, 0.0),
            v(2.0, 0.0),
            v(4.0, 0.0),
            v(4.0, 2.0),
            v(0.0, 2.0),
        ]);
        let (g, _) = both(std::slice::from_ref(&p), v(3.0, 0.0), v(2.0, -3.0));
        assert!(g.edges.contains(&(0, 1)));
        // From a start on the bottom edge, the top corners are not visible (the segment
        // would cross the interior), the bottom ones are (along the edge).
        let (g, _) = both(&[p], v(3.0, 0.0), v(3.0, 5.0));
        assert!(!g.edges.contains(&(0, 1)));
        assert!(
            g.edges.contains(&(0, 2)) && g.edges.contains(&(0, 4)) && !g.edges.contains(&(0, 5))
        );
        let (_, len) = g.shortest_path().unwrap();
        assert!((len - (1.0 + 2.0 + 10f64.sqrt())).abs() < 1e-12);
    }

    #[test]
    fn through_a_reflex_vertex_into_the_interior() {
        // An L-shape; the segment from outside through the reflex corner enters it.
        let l = Polygon::new(vec![
            v(0.0, 0.0),
            v(2.0, 0.0),
            v(2.0, 1.0),
            v(1.0, 1.0),
            v(1.0, 2.0),
            v(0.0, 2.0),
        ]);
        let (g, _) = both(&[l], v(3.0, 3.0), v(-1.0, -1.0));
        assert!(!g.edges.contains(&(0, 1)));
        let (g2, _) = both(
            &[Polygon::rectangle(v(0.0, 0.0), v(1.0, 1.0))],
            v(2.0, 2.0),
            v(-1.0, -1.0),
        );
        assert!(
            !g2.edges.contains(&(0, 1)),
            "through a convex corner, across the interior"
        );
    }

    #[test]
    fn errors() {
        let sq = Polygon::rectangle(v(0.0, 0.0), v(2.0, 2.0));
        assert!(matches!(
            VisibilityGraph::build(
                std::slice::from_ref(&sq),
                v(1.0, 1.0),
                v(5.0, 5.0),
                Method::Auto
            ),
            Err(SearchError::InsideObstacle { what: "start", .. })
        ));
        let bow = Polygon::new(vec![v(0.0, 0.0), v(2.0, 2.0), v(2.0, 0.0), v(0.0, 2.0)]);
        assert!(matches!(
            VisibilityGraph::build(&[bow], v(-1.0, 1.0), v(5.0, 5.0), Method::Auto),
            Err(SearchError::BadPolygon { index: 0, .. })
        ));
        let other = Polygon::rectangle(v(1.0, 1.0), v(3.0, 3.0));
        assert!(
            VisibilityGraph::build(
                &[sq.clone(), other.clone()],
                v(-1.0, 1.0),
                v(5.0, 5.0),
                Method::Sweep
            )
            .is_err()
        );
        let auto = VisibilityGraph::build(
            &[sq.clone(), other],
            v(-1.0, 1.0),
            v(5.0, 5.0),
            Method::Auto,
        )
        .unwrap();
        assert_eq!(auto.method, Method::Naive);
        // Issue 11: a start at 1e308 panicked ("finite lengths"), a goal there made the
        // angular sort panic (no total order).
        for (s, g) in [
            (v(1e308, 1e308), v(5.0, 5.0)),
            (v(-1.0, 1.0), v(1e308, 1e308)),
        ] {
            let e = VisibilityGraph::build(std::slice::from_ref(&sq), s, g, Method::Auto);
            assert!(matches!(e, Err(SearchError::BadCoordinate { .. })), "{e:?}");
        }
        let e = VisibilityGraph::build(
            std::slice::from_ref(&sq),
            v(1e-200, 0.5),
            v(5.0, 5.0),
            Method::Auto,
        )
        .unwrap_err()
        .to_string();
        assert!(e.starts_with("start x = 1e-200 is outside"), "{e}");
        let far = Polygon::rectangle(v(0.0, 0.0), v(2e6, 1.0));
        let e = VisibilityGraph::build(
            std::slice::from_ref(&far),
            v(-1.0, 1.0),
            v(5.0, 5.0),
            Method::Auto,
        )
        .unwrap_err()
        .to_string();
        assert!(
            e.contains("obstacle 0 vertex") && e.contains("2000000.0"),
            "{e}"
        );
        assert!(grow_obstacles(&[far], 1.0, 8).is_err());
        for segments in [0, 2, 1025, 10_000_000] {
            let e = grow_obstacles(std::slice::from_ref(&sq), 0.5, segments).unwrap_err();
            assert!(e.to_string().contains("segments"), "{e}");
        }
        for r in [0.0, -1.0, f64::NAN, 1e7] {
            assert!(grow_obstacles(std::slice::from_ref(&sq), r, 8).is_err());
        }
        // Four walls that only touch at their ends leave zero-width slits, and a path may
        // slide along boundaries: the "enclosure" is open (the path squeezes between two
        // touching walls along their shared side).
        let touching = vec![
            Polygon::rectangle(v(0.0, 0.0), v(5.0, 1.0)),
            Polygon::rectangle(v(4.0, 1.0), v(5.0, 5.0)),
            Polygon::rectangle(v(0.0, 4.0), v(4.0, 5.0)),
            Polygon::rectangle(v(0.0, 1.0), v(1.0, 4.0)),
        ];
        let (g, _) = both(&touching, v(2.5, 2.5), v(8.0, 8.0));
        let (path, _) = g.shortest_path().unwrap();
        assert!(path.contains(&v(4.0, 4.0)) && path.contains(&v(4.0, 5.0)));
        // Overlapping walls close it: the goal is unreachable.
        let walls = vec![
            Polygon::rectangle(v(0.0, 0.0), v(5.0, 1.5)),
            Polygon::rectangle(v(3.5, 0.5), v(5.0, 5.0)),
            Polygon::rectangle(v(0.0, 3.5), v(4.5, 5.0)),
            Polygon::rectangle(v(0.0, 0.5), v(1.5, 4.5)),
        ];
        let g = VisibilityGraph::build(&walls, v(2.5, 2.5), v(8.0, 8.0), Method::Auto).unwrap();
        assert_eq!(g.method, Method::Naive);
        assert!(g.shortest_path().is_none());
    }

    #[test]
    fn grown_obstacles_contain_the_disc_cobstacle() {
        let sq = Polygon::rectangle(v(0.0, 0.0), v(2.0, 2.0));
        let grown = grow_obstacles(&[sq], 0.5, 16).unwrap();
        assert_eq!(grown.len(), 1);
        for k in 0..64 {
            let a = k as f64 * std::f64::consts::TAU / 64.0;
            // Points at distance 0.5 from the square's corners are inside or on it.
            let q = v(2.0 + 0.5 * a.cos(), 2.0 + 0.5 * a.sin());
            assert!(grown[0].contains(q));
        }
        assert!(!grown[0].contains(v(2.0 + 0.53, 1.0)));
    }
}
