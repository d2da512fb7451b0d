//! Exercise 2.3 — Bug2's leave condition.
//!
//! Bug2 drives along the *m-line*, the segment from the start to the goal. When it hits
//! an obstacle at `hit`, it follows the boundary and leaves it at the first point `p`
//! that (1) lies on the m-line, (2) is strictly closer to the goal than `hit`, and (3)
//! from which the goal direction is free (moving towards the goal does not enter the
//! obstacle). Condition (2) is what makes Bug2 complete: every leave point is closer to
//! the goal than the previous hit, so the robot cannot cycle.
//!
//! Fill in `bug2_should_leave`. Run the tests with
//! `cargo test -p piano-exercises --features unsolved -- m02_bug2_leave`.

use piano_geom::{Turn, Vec2, turn};

/// Whether Bug2, following a boundary after hitting it at `hit`, leaves at `p`.
/// `goal_direction_free` says whether moving from `p` towards `goal` enters the
/// obstacle. Use the exact `turn` predicate for "on the m-line", with `p` between
/// `start` and `goal`.
pub fn bug2_should_leave(
    start: Vec2,
    goal: Vec2,
    hit: Vec2,
    p: Vec2,
    goal_direction_free: bool,
) -> bool {
    let on_mline = turn(start, goal, p) == Turn::Collinear
        && p.x >= start.x.min(goal.x)
        && p.x <= start.x.max(goal.x)
        && p.y >= start.y.min(goal.y)
        && p.y <= start.y.max(goal.y);
    let closer = p.distance(goal) < hit.distance(goal);
    on_mline && closer && goal_direction_free
}

#[cfg(test)]
mod tests {
    use super::bug2_should_leave;
    use piano_bug::{Algorithm, BugParams, EventKind, Status, World, simulate};
    use piano_geom::{Polygon, Vec2};

    fn v(x: f64, y: f64) -> Vec2 {
        Vec2::new(x, y)
    }

    #[test]
    fn the_three_conditions() {
        let (s, g) = (v(0.0, 0.0), v(10.0, 0.0));
        let hit = v(4.0, 0.0);
        assert!(bug2_should_leave(s, g, hit, v(6.0, 0.0), true));
        assert!(
            !bug2_should_leave(s, g, hit, v(6.0, 0.0), false),
            "goal direction blocked"
        );
        assert!(
            !bug2_should_leave(s, g, hit, v(6.0, 0.5), true),
            "off the m-line"
        );
        assert!(
            !bug2_should_leave(s, g, hit, v(3.0, 0.0), true),
            "farther than the hit point"
        );
        assert!(
            !bug2_should_leave(s, g, hit, hit, true),
            "the hit point itself"
        );
        assert!(
            !bug2_should_leave(s, g, hit, v(11.0, 0.0), true),
            "beyond the goal: not on the segment"
        );
        assert!(
            !bug2_should_leave(s, g, hit, v(-1.0, 0.0), true),
            "behind the start"
        );
        // A slanted m-line with exactly representable points on it.
        let (s2, g2) = (v(0.0, 0.0), v(8.0, 4.0));
        assert!(bug2_should_leave(s2, g2, v(2.0, 1.0), v(6.0, 3.0), true));
        assert!(!bug2_should_leave(
            s2,
            g2,
            v(2.0, 1.0),
            v(6.0, 3.0000001),
            true
        ));
    }

    #[test]
    fn piano_bug2_leaves_where_the_condition_holds() {
        // Every leave event of piano's Bug2 on a small world satisfies the condition.
        let world = World::new(vec![
            Polygon::rectangle(v(2.0, -1.0), v(3.0, 2.0)),
            Polygon::new(vec![v(5.0, -2.0), v(7.0, -1.0), v(6.0, 1.5)]),
        ])
        .unwrap();
        let (s, g) = (v(0.0, 0.0), v(9.0, 0.0));
        let run = simulate(&world, s, g, Algorithm::Bug2, &BugParams::default()).unwrap();
        assert_eq!(run.status, Status::Reached);
        let mut hit = None;
        let mut leaves = 0;
        for e in &run.events {
            match e.kind {
                EventKind::Hit { .. } => hit = Some(e.at),
                EventKind::Leave { .. } => {
                    // Leave points are computed (rounded) on the m-line; snap y to it.
                    let p = v(e.at.x, 0.0);
                    assert!(e.at.y.abs() < 1e-9);
                    assert!(
                        bug2_should_leave(s, g, hit.unwrap(), p, true),
                        "leave at {:?}",
                        e.at
                    );
                    leaves += 1;
                }
                EventKind::End => {}
            }
        }
        assert_eq!(leaves, 2);
    }
}
