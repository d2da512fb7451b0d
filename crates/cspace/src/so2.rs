//! The circle of planar rotations SO(2).

use crate::{CspaceError, Real, Rng, StateSpace, check_coordinates, standard_normal, uniform_in};
use piano_geom::{PI, TAU, angle_difference, wrap_angle};

/// Planar rotations: an angle in `[-π, π)`, distance the shorter arc.
///
/// # Example
/// ```
/// use piano_cspace::{SO2Space, StateSpace};
/// let s = SO2Space;
/// let (a, b) = (3.0, -3.0);
/// // Interpolating goes the short way, through ±π:
/// let mid = s.interpolate(&a, &b, 0.5);
/// assert!((mid.abs() - std::f64::consts::PI).abs() < 1e-12);
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SO2Space;

impl StateSpace for SO2Space {
    type State = Real;

    fn name(&self) -> String {
        "SO(2)".into()
    }

    fn dimension(&self) -> usize {
        1
    }

    #[inline]
    fn distance(&self, a: &Real, b: &Real) -> Real {
        angle_difference(*a, *b).abs()
    }

    #[inline]
    fn interpolate(&self, from: &Real, to: &Real, t: Real) -> Real {
        wrap_angle(from + angle_difference(*from, *to) * t)
    }

    fn sample_uniform<R: Rng + ?Sized>(&self, rng: &mut R) -> Real {
        wrap_angle(uniform_in(rng, -PI, PI))
    }

    fn sample_uniform_near<R: Rng + ?Sized>(
        &self,
        near: &Real,
        distance: Real,
        rng: &mut R,
    ) -> Real {
        let d = distance.min(PI);
        wrap_angle(near + uniform_in(rng, -d, d))
    }

    fn sample_gaussian<R: Rng + ?Sized>(&self, mean: &Real, std_dev: Real, rng: &mut R) -> Real {
        wrap_angle(mean + std_dev * standard_normal(rng))
    }

    #[inline]
    fn enforce_bounds(&self, s: &mut Real) {
        *s = wrap_angle(*s);
    }

    #[inline]
    fn satisfies_bounds(&self, s: &Real) -> bool {
        (-PI..PI).contains(s)
    }

    fn maximum_extent(&self) -> Real {
        PI
    }

    fn measure(&self) -> Real {
        TAU
    }

    fn coordinate_count(&self) -> usize {
        1
    }

    fn write_coordinates(&self, s: &Real, out: &mut Vec<Real>) {
        out.push(*s);
    }

    fn state_from_coordinates(&self, c: &[Real]) -> Result<Real, CspaceError> {
        check_coordinates(c, 1, "angle")?;
        Ok(wrap_angle(c[0]))
    }
}
