//! Exercise 1.2 — the C-obstacle of a translating robot.
//!
//! A convex robot `A` (vertices in its own frame, reference point at the origin)
//! translates among a convex obstacle `O`. The configurations where it collides form the
//! C-obstacle `O ⊕ (−A) = { o − a : o ∈ O, a ∈ A }`. For convex polygons this set is the
//! convex hull of the pairwise differences of their vertices.
//!
//! Reference solution.

use piano_geom::{Polygon, Vec2, convex_hull};

/// The C-obstacle `O ⊕ (−A)` of the convex robot `robot` and convex obstacle `obstacle`.
pub fn c_obstacle(robot: &Polygon, obstacle: &Polygon) -> Polygon {
    let differences: Vec<Vec2> = obstacle
        .vertices()
        .iter()
        .flat_map(|&o| robot.vertices().iter().map(move |&a| o - a))
        .collect();
    convex_hull(&differences)
}

#[cfg(test)]
mod tests {
    use super::c_obstacle;
    use piano_cspace::cobstacle::{collides_translated, minkowski_sum_convex, reflect};
    use piano_geom::{PointLocation, Polygon, Vec2};

    fn triangle() -> Polygon {
        Polygon::new(vec![Vec2::new(-0.5, -0.4), Vec2::new(0.7, -0.1), Vec2::new(0.0, 0.6)])
    }

    fn box_obstacle() -> Polygon {
        Polygon::rectangle(Vec2::new(1.0, 1.0), Vec2::new(3.0, 2.0))
    }

    #[test]
    fn square_robot_grows_the_box() {
        let robot = Polygon::rectangle(Vec2::new(-0.5, -0.5), Vec2::new(0.5, 0.5));
        let co = c_obstacle(&robot, &box_obstacle());
        assert!((co.area() - 3.0 * 2.0).abs() < 1e-9, "area {}", co.area());
    }

    #[test]
    fn matches_the_edge_merge() {
        let co = c_obstacle(&triangle(), &box_obstacle());
        let reference = minkowski_sum_convex(&box_obstacle(), &reflect(&triangle()));
        assert!((co.area() - reference.area()).abs() < 1e-9);
    }

    #[test]
    fn inside_means_collision() {
        let co = c_obstacle(&triangle(), &box_obstacle());
        for i in 0..40 {
            for j in 0..40 {
                let q = Vec2::new(-1.0 + i as f64 * 0.125, -1.0 + j as f64 * 0.1);
                let collides = collides_translated(&triangle(), &box_obstacle(), q);
                match co.locate(q) {
                    PointLocation::Inside => assert!(collides, "{q:?} is inside but free"),
                    PointLocation::Outside => assert!(!collides, "{q:?} is outside but collides"),
                    PointLocation::OnBoundary => {}
                }
            }
        }
    }
}
