//! Exact geometric predicates.

use crate::{Real, Vec2};

/// Which way the path `a → b → c` turns.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Turn {
    /// Counter-clockwise (left) turn.
    Left,
    /// Clockwise (right) turn.
    Right,
    /// The three points are exactly collinear.
    Collinear,
}

/// Twice the signed area of the triangle `a, b, c`: positive when `a, b, c` turn
/// counter-clockwise, negative when clockwise, and **exactly** zero when collinear.
///
/// Uses Shewchuk's adaptive-precision arithmetic (the `robust` crate), so the sign is
/// always right even when the points are nearly collinear; the magnitude is a
/// floating-point approximation.
///
/// # Example
/// ```
/// use piano_geom::{orient2d, Vec2};
/// assert!(orient2d(Vec2::ZERO, Vec2::X, Vec2::Y) > 0.0);
/// // Collinear points that plain f64 arithmetic gets wrong:
/// let a = Vec2::new(0.5, 0.5);
/// let b = Vec2::new(12.0, 12.0);
/// let c = Vec2::new(24.0, 24.0);
/// assert_eq!(orient2d(a, b, c), 0.0);
/// ```
#[inline]
pub fn orient2d(a: Vec2, b: Vec2, c: Vec2) -> Real {
    robust::orient2d(
        robust::Coord { x: a.x, y: a.y },
        robust::Coord { x: b.x, y: b.y },
        robust::Coord { x: c.x, y: c.y },
    )
}

/// The exact turn direction of `a → b → c`.
#[inline]
pub fn turn(a: Vec2, b: Vec2, c: Vec2) -> Turn {
    let o = orient2d(a, b, c);
    if o > 0.0 {
        Turn::Left
    } else if o < 0.0 {
        Turn::Right
    } else {
        Turn::Collinear
    }
}

/// Whether `p`, known to be collinear with `a` and `b`, lies on the closed segment `ab`.
#[inline]
pub(crate) fn collinear_point_on_segment(p: Vec2, a: Vec2, b: Vec2) -> bool {
    p.x >= a.x.min(b.x) && p.x <= a.x.max(b.x) && p.y >= a.y.min(b.y) && p.y <= a.y.max(b.y)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn turn_directions() {
        assert_eq!(turn(Vec2::ZERO, Vec2::X, Vec2::new(1.0, 1.0)), Turn::Left);
        assert_eq!(turn(Vec2::ZERO, Vec2::X, Vec2::new(1.0, -1.0)), Turn::Right);
        assert_eq!(
            turn(Vec2::ZERO, Vec2::X, Vec2::new(5.0, 0.0)),
            Turn::Collinear
        );
    }

    #[test]
    fn nearly_collinear_points_get_the_exact_sign() {
        // A point a hair above the line y = x at large coordinates.
        let a = Vec2::new(1e8, 1e8);
        let b = Vec2::new(2e8, 2e8);
        let above = Vec2::new(3e8, 3e8 + 1.0);
        assert_eq!(turn(a, b, above), Turn::Left);
        let on = Vec2::new(3e8, 3e8);
        assert_eq!(turn(a, b, on), Turn::Collinear);
    }
}
