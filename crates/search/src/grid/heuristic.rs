//! The heuristics of grid search: distances in cells for a displacement `(dx, dy)`.

use super::{Connectivity, SQRT2};

/// A heuristic on grid cells (distances in cells).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Heuristic {
    /// Always 0 (A* becomes Dijkstra).
    Zero,
    /// `|dx| + |dy|`: exact on an empty 4-connected grid; inadmissible with diagonals.
    Manhattan,
    /// `max + (√2 − 1)·min`: exact on an empty 8-connected grid.
    Octile,
    /// `√(dx² + dy²)`: admissible for both connectivities, weaker than the others.
    Euclidean,
}

/// `|dx| + |dy|`.
#[inline]
pub fn manhattan(dx: f64, dy: f64) -> f64 {
    dx.abs() + dy.abs()
}

/// The octile distance: `max(|dx|, |dy|) + (√2 − 1)·min(|dx|, |dy|)`, the length of the
/// shortest 8-connected path on an empty grid.
#[inline]
pub fn octile(dx: f64, dy: f64) -> f64 {
    let (a, b) = (dx.abs(), dy.abs());
    let (hi, lo) = if a > b { (a, b) } else { (b, a) };
    hi + (SQRT2 - 1.0) * lo
}

/// The Euclidean distance `√(dx² + dy²)`.
#[inline]
pub fn euclidean(dx: f64, dy: f64) -> f64 {
    (dx * dx + dy * dy).sqrt()
}

impl Heuristic {
    /// The estimate for a displacement `(dx, dy)`.
    #[inline]
    pub fn eval(self, dx: f64, dy: f64) -> f64 {
        match self {
            Heuristic::Zero => 0.0,
            Heuristic::Manhattan => manhattan(dx, dy),
            Heuristic::Octile => octile(dx, dy),
            Heuristic::Euclidean => euclidean(dx, dy),
        }
    }

    /// The heuristic that is exact on an empty grid of this connectivity.
    pub fn natural(conn: Connectivity) -> Self {
        match conn {
            Connectivity::Four => Heuristic::Manhattan,
            Connectivity::Eight => Heuristic::Octile,
        }
    }
}
