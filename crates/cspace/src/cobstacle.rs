//! C-space obstacles of a translating polygonal robot: Minkowski sums.
//!
//! For a robot `A` that translates without rotating, with its reference point at the
//! origin of its own frame, the configuration `q ∈ R²` collides with obstacle `O` exactly
//! when `(A + q) ∩ O ≠ ∅`, that is when `q ∈ O ⊕ (−A)`. For convex `A` and `O` the
//! Minkowski sum is a convex polygon with at most `|A| + |O|` vertices, built in linear
//! time by merging the edges of both by angle. Non-convex shapes are split into convex
//! pieces first; the C-obstacle is then the union of the pairwise sums.
//!
//! # Example
//! ```
//! use piano_cspace::cobstacle::translating_cobstacle;
//! use piano_geom::{Polygon, Vec2};
//!
//! let robot = Polygon::rectangle(Vec2::new(-0.5, -0.5), Vec2::new(0.5, 0.5));
//! let wall = Polygon::rectangle(Vec2::new(2.0, 0.0), Vec2::new(3.0, 4.0));
//! let c_obstacle = translating_cobstacle(&robot, &wall).unwrap();
//! assert_eq!(c_obstacle.len(), 1);
//! // The wall grows by half the robot on every side: 2 × 5.
//! assert!((c_obstacle[0].area() - 10.0).abs() < 1e-12);
//! ```

use piano_geom::{Aabb2, Polygon, PolygonError, Real, Turn, Vec2, turn};

/// An obstacle of a planar world.
#[derive(Clone, Debug, PartialEq)]
pub enum PlanarObstacle {
    /// A simple polygon.
    Polygon(Polygon),
    /// A disc.
    Circle {
        /// Its centre.
        center: Vec2,
        /// Its radius.
        radius: Real,
    },
}

/// A point or disc robot translating among planar obstacles, inside a box: the input of
/// piano-optimal's certified optimum (`piano_optimal::certify`), built from a scene by
/// piano-collision's `Scene::planar_world`.
#[derive(Clone, Debug, PartialEq)]
pub struct PlanarWorld {
    /// The obstacles.
    pub obstacles: Vec<PlanarObstacle>,
    /// The box the robot's centre must stay in, if any.
    pub bounds: Option<Aabb2>,
    /// The robot's radius (0: a point).
    pub radius: Real,
    /// Start position.
    pub start: Vec2,
    /// Goal position.
    pub goal: Vec2,
}

/// The Minkowski sum `a ⊕ b` of two convex polygons (any orientation), counter-clockwise
/// and without collinear vertices.
///
/// # Complexity
/// O(n + m) after finding each polygon's lowest vertex.
pub fn minkowski_sum_convex(a: &Polygon, b: &Polygon) -> Polygon {
    let pa = start_at_lowest(&a.to_ccw());
    let pb = start_at_lowest(&b.to_ccw());
    let (n, m) = (pa.len(), pb.len());
    let mut out: Vec<Vec2> = Vec::with_capacity(n + m);
    let (mut i, mut j) = (0usize, 0usize);
    while i < n || j < m {
        out.push(pa[i % n] + pb[j % m]);
        let ea = pa[(i + 1) % n] - pa[i % n];
        let eb = pb[(j + 1) % m] - pb[j % m];
        // Advance the edge with the smaller polar angle; both when parallel.
        let cross = ea.perp_dot(eb);
        let (advance_a, advance_b) = if i >= n {
            (false, true)
        } else if j >= m || cross > 0.0 {
            (true, false)
        } else if cross < 0.0 {
            (false, true)
        } else {
            (true, true)
        };
        if advance_a {
            i += 1;
        }
        if advance_b {
            j += 1;
        }
    }
    Polygon::new(remove_collinear(out))
}

fn start_at_lowest(p: &Polygon) -> Vec<Vec2> {
    let v = p.vertices();
    let k = (0..v.len())
        .min_by(|&x, &y| v[x].y.total_cmp(&v[y].y).then(v[x].x.total_cmp(&v[y].x)))
        .unwrap_or(0);
    (0..v.len()).map(|i| v[(k + i) % v.len()]).collect()
}

fn remove_collinear(mut v: Vec<Vec2>) -> Vec<Vec2> {
    v.dedup();
    if v.len() > 1 && v.first() == v.last() {
        v.pop();
    }
    let mut changed = true;
    while changed && v.len() > 3 {
        changed = false;
        let n = v.len();
        for i in 0..n {
            if turn(v[(i + n - 1) % n], v[i], v[(i + 1) % n]) == Turn::Collinear {
                v.remove(i);
                changed = true;
                break;
            }
        }
    }
    v
}

/// The reflection `−A` of a polygon through its reference point (the origin).
pub fn reflect(a: &Polygon) -> Polygon {
    Polygon::new(a.vertices().iter().map(|&v| -v).collect())
}

/// The C-space obstacle `O ⊕ (−A)` of a translating robot `robot` (in its own frame,
/// reference point at the origin) and an obstacle, as a union of convex polygons.
///
/// Both polygons must be simple; non-convex ones are split by
/// [`Polygon::convex_decomposition`].
pub fn translating_cobstacle(
    robot: &Polygon,
    obstacle: &Polygon,
) -> Result<Vec<Polygon>, PolygonError> {
    let robot_pieces = reflect(robot).convex_decomposition()?;
    let obstacle_pieces = obstacle.convex_decomposition()?;
    let mut out = Vec::with_capacity(robot_pieces.len() * obstacle_pieces.len());
    for o in &obstacle_pieces {
        for r in &robot_pieces {
            out.push(minkowski_sum_convex(o, r));
        }
    }
    Ok(out)
}

/// The brute-force definition: whether the robot placed at `q` touches the obstacle.
/// The reference against which [`translating_cobstacle`] is tested.
pub fn collides_translated(robot: &Polygon, obstacle: &Polygon, q: Vec2) -> bool {
    let placed = Polygon::new(robot.vertices().iter().map(|&v| v + q).collect());
    placed.intersects(obstacle)
}

#[cfg(test)]
mod tests {
    use super::*;
    use piano_geom::{PointLocation, convex_hull};
    use proptest::prelude::*;

    fn regular(n: usize, r: f64, c: Vec2, phase: f64) -> Polygon {
        Polygon::new(
            (0..n)
                .map(|i| {
                    let a = phase + i as f64 * std::f64::consts::TAU / n as f64;
                    c + Vec2::new(r * a.cos(), r * a.sin())
                })
                .collect(),
        )
    }

    #[test]
    fn square_plus_square() {
        let a = Polygon::rectangle(Vec2::ZERO, Vec2::ONE);
        let b = Polygon::rectangle(Vec2::new(-1.0, -1.0), Vec2::ONE);
        let s = minkowski_sum_convex(&a, &b);
        assert_eq!(s.len(), 4);
        assert!((s.area() - 9.0).abs() < 1e-12);
    }

    proptest! {
        // The linear-time edge merge equals the hull of all pairwise vertex sums.
        #[test]
        fn merge_equals_hull_of_sums(
            n in 3usize..9, m in 3usize..9, ra in 0.2f64..3.0, rb in 0.2f64..3.0,
            pa in 0f64..6.3, pb in 0f64..6.3, cx in -3f64..3.0, cy in -3f64..3.0,
        ) {
            let a = regular(n, ra, Vec2::new(cx, cy), pa);
            let b = regular(m, rb, Vec2::ZERO, pb);
            let merged = minkowski_sum_convex(&a, &b);
            let sums: Vec<Vec2> = a.vertices().iter()
                .flat_map(|&p| b.vertices().iter().map(move |&q| p + q)).collect();
            let hull = convex_hull(&sums);
            prop_assert!((merged.area() - hull.area()).abs() < 1e-9 * hull.area().max(1.0));
            prop_assert!(merged.is_convex());
            for v in hull.vertices() {
                prop_assert!(merged.boundary_distance(*v) < 1e-9);
            }
        }

        // A configuration strictly inside the C-obstacle collides; strictly outside does not.
        #[test]
        fn cobstacle_matches_brute_force(qx in -4f64..4.0, qy in -4f64..4.0) {
            let robot = Polygon::new(vec![
                Vec2::new(-0.5, -0.3), Vec2::new(0.6, -0.2), Vec2::new(0.1, 0.5),
            ]);
            // A non-convex L-shaped obstacle.
            let obstacle = Polygon::new(vec![
                Vec2::new(0.0, 0.0), Vec2::new(2.0, 0.0), Vec2::new(2.0, 0.5),
                Vec2::new(0.5, 0.5), Vec2::new(0.5, 2.0), Vec2::new(0.0, 2.0),
            ]);
            let co = translating_cobstacle(&robot, &obstacle).unwrap();
            let q = Vec2::new(qx, qy);
            let inside = co.iter().any(|p| p.locate(q) == PointLocation::Inside);
            let on_or_in = co.iter().any(|p| p.contains(q));
            let brute = collides_translated(&robot, &obstacle, q);
            if inside { prop_assert!(brute); }
            if !on_or_in { prop_assert!(!brute); }
        }
    }
}
