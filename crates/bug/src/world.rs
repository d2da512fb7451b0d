//! The simulated world and the robot's sensors.
//!
//! The bug algorithms never see this module's data directly: they ask the sensors.
//! * **Contact sensing** ([`World::move_until_contact`], [`BoundaryPos`] walking): the
//!   robot moves along a straight line until it touches an obstacle, and while touching
//!   it can feel the boundary's direction (the edge it is on).
//! * **Range sensing** ([`World::visible_within`]): the points of obstacle boundaries
//!   that a range sensor of radius R sees from the robot (silhouette corners and the
//!   places where a boundary leaves the sensor disc), as TangentBug's sensor reports the
//!   discontinuities of its range readings.
//!
//! Geometry is floating point with tolerance [`EPS`] (a simulation of a robot, not an
//! exact combinatorial algorithm); decisions that involve only input points (a vertex,
//! the goal) use the exact predicates of `piano-geom`.

use crate::BugError;
use piano_geom::{PointLocation, Polygon, Segment2, Turn, Vec2, turn};

/// Distance tolerance of the simulation.
pub const EPS: f64 = 1e-9;

/// A point on an obstacle boundary: obstacle `obstacle`, edge `edge` (from vertex `edge`
/// to vertex `edge + 1`, counter-clockwise), parameter `t` in [0, 1] along it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BoundaryPos {
    /// Obstacle index.
    pub obstacle: usize,
    /// Edge index.
    pub edge: usize,
    /// Parameter along the edge.
    pub t: f64,
}

/// Which way the robot walks around an obstacle.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum FollowSide {
    /// The obstacle on the robot's right: clockwise around it ("turn left" at a hit).
    Right,
    /// The obstacle on the robot's left: counter-clockwise around it.
    Left,
}

impl FollowSide {
    /// The other side.
    pub fn flipped(self) -> Self {
        match self {
            FollowSide::Right => FollowSide::Left,
            FollowSide::Left => FollowSide::Right,
        }
    }
}

/// The largest coordinate magnitude a world, a start or a goal may have: 10⁶ (the same
/// range as `piano_search::visgraph::MAX_COORD`). It keeps every length and perimeter
/// finite and [`EPS`] well above the rounding error of the coordinates (about 10⁻¹⁰ at
/// 10⁶).
pub const MAX_COORD: f64 = 1e6;

/// Checks one coordinate against [`MAX_COORD`].
pub(crate) fn check_coordinate(value: f64, what: impl FnOnce() -> String) -> Result<(), BugError> {
    if value.abs() <= MAX_COORD {
        Ok(())
    } else {
        Err(BugError::BadCoordinate {
            what: what(),
            value,
        })
    }
}

/// Planar obstacles: simple polygons, pairwise disjoint (not even touching), stored
/// counter-clockwise.
#[derive(Clone, Debug)]
pub struct World {
    obstacles: Vec<Polygon>,
}

impl World {
    /// A world of these obstacles.
    ///
    /// # Errors
    /// A polygon that is not simple, or two obstacles that touch or overlap (boundary
    /// following needs each obstacle's boundary to be a separate loop); a vertex
    /// coordinate outside ±[`MAX_COORD`] ([`BugError::BadCoordinate`]).
    pub fn new(obstacles: Vec<Polygon>) -> Result<Self, BugError> {
        for (k, p) in obstacles.iter().enumerate() {
            for (v, q) in p.vertices().iter().enumerate() {
                check_coordinate(q.x, || format!("obstacle {k} vertex {v} x"))?;
                check_coordinate(q.y, || format!("obstacle {k} vertex {v} y"))?;
            }
        }
        let mut polys = Vec::with_capacity(obstacles.len());
        for (i, p) in obstacles.iter().enumerate() {
            p.check_simple().map_err(|e| BugError::BadObstacle {
                index: i,
                message: e.to_string(),
            })?;
            polys.push(p.to_ccw());
        }
        for i in 0..polys.len() {
            for j in (i + 1)..polys.len() {
                if polys[i].intersects(&polys[j]) {
                    return Err(BugError::TouchingObstacles { a: i, b: j });
                }
            }
        }
        Ok(Self { obstacles: polys })
    }

    /// The obstacles, counter-clockwise.
    pub fn obstacles(&self) -> &[Polygon] {
        &self.obstacles
    }

    /// The obstacle whose interior holds `p`, if any.
    pub fn inside(&self, p: Vec2) -> Option<usize> {
        self.obstacles
            .iter()
            .position(|o| o.locate(p) == PointLocation::Inside)
    }

    /// The coordinates of a boundary position.
    pub fn point(&self, b: BoundaryPos) -> Vec2 {
        let (a, c) = self.edge(b.obstacle, b.edge);
        a + (c - a) * b.t
    }

    /// The end points of an edge.
    pub fn edge(&self, o: usize, e: usize) -> (Vec2, Vec2) {
        let v = self.obstacles[o].vertices();
        (v[e], v[(e + 1) % v.len()])
    }

    /// The perimeter of obstacle `o`.
    pub fn perimeter(&self, o: usize) -> f64 {
        self.obstacles[o].perimeter()
    }

    /// Whether moving from boundary position `b` in direction `d` goes strictly into
    /// the obstacle's interior (half-plane test on an edge, wedge test at a vertex).
    pub fn enters(&self, b: BoundaryPos, target: Vec2) -> bool {
        let v = self.obstacles[b.obstacle].vertices();
        let n = v.len();
        let at_vertex = if b.t <= EPS {
            Some(b.edge)
        } else if b.t >= 1.0 - EPS {
            Some((b.edge + 1) % n)
        } else {
            None
        };
        match at_vertex {
            Some(k) => enters_wedge(v[(k + n - 1) % n], v[k], v[(k + 1) % n], target),
            None => {
                let (a, c) = (v[b.edge], v[(b.edge + 1) % n]);
                turn(a, c, target) == Turn::Left
            }
        }
    }

    /// The boundary position of `p` if it lies on an obstacle boundary (within `EPS`).
    pub fn on_boundary(&self, p: Vec2) -> Option<BoundaryPos> {
        for (o, poly) in self.obstacles.iter().enumerate() {
            let v = poly.vertices();
            let n = v.len();
            for e in 0..n {
                let s = Segment2::new(v[e], v[(e + 1) % n]);
                let (q, t) = s.closest_point(p);
                if q.distance(p) <= EPS {
                    return Some(BoundaryPos {
                        obstacle: o,
                        edge: e,
                        t,
                    });
                }
            }
        }
        None
    }

    /// Contact sensing: moving from `p` straight towards `q`, the first point where the
    /// robot would enter an obstacle, as the fraction `s ∈ [0, 1]` of the way and the
    /// boundary position; `None` when the whole segment is free (touching is allowed).
    pub fn move_until_contact(&self, p: Vec2, q: Vec2) -> Option<(f64, BoundaryPos)> {
        let d = q - p;
        if d.length() <= EPS {
            return None;
        }
        // Starting on a boundary, heading inwards: blocked at once.
        if let Some(b) = self.on_boundary(p) {
            let b = self.canonical(b);
            if self.enters(b, q) {
                return Some((0.0, b));
            }
        }
        let mut best: Option<(f64, BoundaryPos)> = None;
        for (o, poly) in self.obstacles.iter().enumerate() {
            let v = poly.vertices();
            let n = v.len();
            for e in 0..n {
                let (a, b) = (v[e], v[(e + 1) % n]);
                let r = b - a;
                let denom = d.perp_dot(r);
                if denom.abs() <= 1e-15 * d.length() * r.length() {
                    continue; // parallel: sliding along an edge is not entering
                }
                let w = a - p;
                let s = w.perp_dot(r) / denom; // along p→q
                let t = w.perp_dot(d) / denom; // along the edge
                if s <= EPS / d.length() || s > 1.0 || !(-1e-12..=1.0 + 1e-12).contains(&t) {
                    continue;
                }
                let pos = BoundaryPos {
                    obstacle: o,
                    edge: e,
                    t: t.clamp(0.0, 1.0),
                };
                if self.enters(self.canonical(pos), q) && best.is_none_or(|(bs, _)| s < bs) {
                    best = Some((s, self.canonical(pos)));
                }
            }
        }
        best
    }

    /// A vertex position is stored as `t = 0` of the edge leaving it.
    pub fn canonical(&self, b: BoundaryPos) -> BoundaryPos {
        if b.t >= 1.0 - EPS {
            let n = self.obstacles[b.obstacle].len();
            BoundaryPos {
                obstacle: b.obstacle,
                edge: (b.edge + 1) % n,
                t: 0.0,
            }
        } else if b.t <= EPS {
            BoundaryPos { t: 0.0, ..b }
        } else {
            b
        }
    }

    /// Whether the segment `p`–`q` is free (touching boundaries allowed).
    pub fn segment_free(&self, p: Vec2, q: Vec2) -> bool {
        match self.move_until_contact(p, q) {
            None => true,
            Some((s, _)) => s >= 1.0 - 1e-12,
        }
    }

    /// The next piece of boundary when walking from `b` on `side`: the segment to the
    /// next vertex and the position at that vertex.
    pub fn walk(&self, b: BoundaryPos, side: FollowSide) -> (Vec2, Vec2, BoundaryPos) {
        let n = self.obstacles[b.obstacle].len();
        let b = self.canonical(b);
        match side {
            FollowSide::Right => {
                // Clockwise: towards vertex `edge` (t = 0); from a vertex, along the
                // previous edge.
                let (e, t) = if b.t <= 0.0 {
                    ((b.edge + n - 1) % n, 1.0)
                } else {
                    (b.edge, b.t)
                };
                let from = self.point(BoundaryPos { t, edge: e, ..b });
                let to = self.point(BoundaryPos {
                    t: 0.0,
                    edge: e,
                    ..b
                });
                (
                    from,
                    to,
                    BoundaryPos {
                        t: 0.0,
                        edge: e,
                        ..b
                    },
                )
            }
            FollowSide::Left => {
                let from = self.point(b);
                let end = BoundaryPos {
                    edge: (b.edge + 1) % n,
                    t: 0.0,
                    ..b
                };
                (from, self.point(end), end)
            }
        }
    }

    /// The edge a walk step from `b` on `side` runs along (for positions inside it).
    pub fn walk_edge(&self, b: BoundaryPos, side: FollowSide) -> usize {
        let n = self.obstacles[b.obstacle].len();
        let b = self.canonical(b);
        match side {
            FollowSide::Right if b.t <= 0.0 => (b.edge + n - 1) % n,
            _ => b.edge,
        }
    }

    /// Range sensing: what a sensor of radius `range` at `p` reports — the obstacle
    /// corners it sees as silhouette points (both neighbouring edges on one side of the
    /// line of sight) and the visible points where a boundary leaves the sensor disc.
    pub fn visible_within(&self, p: Vec2, range: f64) -> Vec<Vec2> {
        let mut out = Vec::new();
        for poly in &self.obstacles {
            let v = poly.vertices();
            let n = v.len();
            for k in 0..n {
                let (u, w, x) = (v[(k + n - 1) % n], v[k], v[(k + 1) % n]);
                let dist = w.distance(p);
                if dist > range || dist <= EPS {
                    continue;
                }
                let (a, b) = (turn(p, w, u), turn(p, w, x));
                let silhouette = !matches!(
                    (a, b),
                    (Turn::Left, Turn::Right) | (Turn::Right, Turn::Left)
                );
                if silhouette && self.segment_free(p, w) {
                    out.push(w);
                }
            }
            for k in 0..n {
                let (a, b) = (v[k], v[(k + 1) % n]);
                for c in circle_crossings(p, range, a, b) {
                    if self.segment_free(p, c) {
                        out.push(c);
                    }
                }
            }
        }
        out
    }
}

/// Whether direction `v → q` points strictly into a counter-clockwise polygon at its
/// vertex `v` (previous vertex `u`, next `w`).
pub fn enters_wedge(u: Vec2, v: Vec2, w: Vec2, q: Vec2) -> bool {
    let left_in = turn(u, v, q) == Turn::Left;
    let left_out = turn(v, w, q) == Turn::Left;
    match turn(u, v, w) {
        Turn::Left => left_in && left_out,
        Turn::Right => left_in || left_out,
        Turn::Collinear => left_in,
    }
}

/// The points where segment `a`–`b` crosses the circle of radius `r` about `c`.
fn circle_crossings(c: Vec2, r: f64, a: Vec2, b: Vec2) -> Vec<Vec2> {
    let d = b - a;
    let f = a - c;
    let (qa, qb, qc) = (d.dot(d), 2.0 * f.dot(d), f.dot(f) - r * r);
    let disc = qb * qb - 4.0 * qa * qc;
    if qa <= 0.0 || disc < 0.0 {
        return Vec::new();
    }
    let sq = disc.sqrt();
    [(-qb - sq) / (2.0 * qa), (-qb + sq) / (2.0 * qa)]
        .into_iter()
        .filter(|t| (0.0..=1.0).contains(t))
        .map(|t| a + d * t)
        .collect()
}
