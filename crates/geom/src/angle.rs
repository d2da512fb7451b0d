//! Angles on the circle.

use crate::{PI, Real, TAU};

/// Wraps an angle into `[-π, π)`.
///
/// # Example
/// ```
/// use piano_geom::wrap_angle;
/// assert!((wrap_angle(3.0 * std::f64::consts::PI) + std::f64::consts::PI).abs() < 1e-12);
/// assert_eq!(wrap_angle(0.5), 0.5);
/// ```
#[inline]
pub fn wrap_angle(angle: Real) -> Real {
    if (-PI..PI).contains(&angle) {
        return angle;
    }
    let wrapped = (angle + PI).rem_euclid(TAU) - PI;
    // rem_euclid can return TAU itself for tiny negative inputs through rounding.
    if wrapped >= PI {
        wrapped - TAU
    } else {
        wrapped
    }
}

/// The signed shortest rotation from `from` to `to`, in `[-π, π)`.
///
/// # Example
/// ```
/// use piano_geom::angle_difference;
/// // The short way from 170° to -170° is +20°, not -340°.
/// let d = angle_difference(170f64.to_radians(), (-170f64).to_radians());
/// assert!((d - 20f64.to_radians()).abs() < 1e-12);
/// ```
#[inline]
pub fn angle_difference(from: Real, to: Real) -> Real {
    wrap_angle(to - from)
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    proptest! {
        #[test]
        fn wrapped_angle_is_in_range_and_equivalent(a in -1e4f64..1e4) {
            let w = wrap_angle(a);
            prop_assert!((-PI..PI).contains(&w));
            // Same point on the circle.
            prop_assert!((w.sin() - a.sin()).abs() < 1e-9);
            prop_assert!((w.cos() - a.cos()).abs() < 1e-9);
        }

        #[test]
        fn difference_is_the_short_way(a in -10f64..10.0, b in -10f64..10.0) {
            let d = angle_difference(a, b);
            prop_assert!(d.abs() <= PI);
            prop_assert!((wrap_angle(a + d) - wrap_angle(b)).abs() < 1e-9
                || (wrap_angle(a + d) - wrap_angle(b)).abs() > TAU - 1e-9);
        }
    }
}
