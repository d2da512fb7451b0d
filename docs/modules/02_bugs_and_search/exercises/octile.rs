//! Exercise 2.1 — the octile heuristic.
//!
//! On an 8-connected grid a straight step costs 1 and a diagonal step √2. With no
//! obstacles, the cheapest way from one cell to another takes as many diagonal steps as
//! the smaller of |dx| and |dy|, then straight steps for the rest. That length, the
//! *octile distance*, is the heuristic that makes A* fast on Moving AI maps: it is exact
//! on empty grids and never overestimates when walls are added (admissible), and it
//! changes by at most the step cost between neighbours (consistent).
//!
//! Fill in `octile_distance`. Run the tests with
//! `cargo test -p piano-exercises --features unsolved -- m02_octile`.

/// The length of the shortest 8-connected path over a displacement of `(dx, dy)` cells
/// on an empty grid: `max(|dx|, |dy|) + (√2 − 1)·min(|dx|, |dy|)`.
pub fn octile_distance(dx: i64, dy: i64) -> f64 {
    // Hint: take absolute values, then combine the larger and the smaller with
    // std::f64::consts::SQRT_2.
    todo!("the octile distance of ({dx}, {dy})")
}

#[cfg(test)]
mod tests {
    use super::octile_distance;
    use piano_search::grid::{Connectivity, Grid, GridSearcher, Heuristic};

    #[test]
    fn straight_and_diagonal_moves() {
        assert_eq!(octile_distance(5, 0), 5.0);
        assert_eq!(octile_distance(0, -3), 3.0);
        assert!((octile_distance(4, 4) - 4.0 * std::f64::consts::SQRT_2).abs() < 1e-12);
        assert!((octile_distance(-7, 2) - (5.0 + 2.0 * std::f64::consts::SQRT_2)).abs() < 1e-12);
        assert_eq!(octile_distance(0, 0), 0.0);
    }

    #[test]
    fn exact_on_an_empty_grid() {
        // On an empty 8-connected grid the octile distance is the shortest path length.
        let grid = Grid::new(12, 9);
        let mut s = GridSearcher::new(&grid);
        for (x, y) in [(11, 8), (0, 8), (5, 2), (11, 0), (3, 7)] {
            let r = s
                .astar(
                    &grid,
                    (2, 3),
                    (x, y),
                    Connectivity::Eight,
                    Heuristic::Zero,
                    1.0,
                )
                .unwrap();
            let d = octile_distance(x as i64 - 2, y as i64 - 3);
            assert!(
                (r.cost().unwrap() - d).abs() < 1e-9,
                "to ({x}, {y}): {d} vs {}",
                r.cost().unwrap()
            );
        }
    }

    #[test]
    fn admissible_with_walls() {
        // Walls only make paths longer: the estimate never exceeds the true length.
        let grid = Grid::from_fn(20, 20, |x, y| {
            !(x == 10 && y < 17) && !(y == 5 && x > 3 && x < 10)
        });
        let mut s = GridSearcher::new(&grid);
        for goal in [(19, 0), (15, 3), (0, 19), (12, 12)] {
            let r = s
                .astar(
                    &grid,
                    (1, 1),
                    goal,
                    Connectivity::Eight,
                    Heuristic::Zero,
                    1.0,
                )
                .unwrap();
            let d = octile_distance(goal.0 as i64 - 1, goal.1 as i64 - 1);
            assert!(d <= r.cost().unwrap() + 1e-9);
        }
    }
}
