//! The flat torus T^N: N angles, each wrapping around.

use crate::{CspaceError, Real, Rng, StateSpace, check_coordinates, standard_normal, uniform_in};
use piano_geom::{PI, TAU, angle_difference, wrap_angle};

/// N independent angles in `[-π, π)` with the Euclidean metric of the flat torus: the
/// per-axis differences are taken the short way round, then combined as a 2-norm.
///
/// This is the configuration space of a chain of N revolute joints without limits.
///
/// # Example
/// ```
/// use piano_cspace::{TorusSpace, StateSpace};
/// let t2 = TorusSpace::<2>;
/// let d = t2.distance(&[3.0, 0.0], &[-3.0, 0.0]);
/// assert!((d - (std::f64::consts::TAU - 6.0)).abs() < 1e-12);
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TorusSpace<const N: usize>;

impl<const N: usize> StateSpace for TorusSpace<N> {
    type State = [Real; N];

    fn name(&self) -> String {
        format!("T^{N}")
    }

    fn dimension(&self) -> usize {
        N
    }

    #[inline]
    fn distance(&self, a: &[Real; N], b: &[Real; N]) -> Real {
        let mut s = 0.0;
        for i in 0..N {
            let d = angle_difference(a[i], b[i]);
            s += d * d;
        }
        s.sqrt()
    }

    #[inline]
    fn interpolate(&self, from: &[Real; N], to: &[Real; N], t: Real) -> [Real; N] {
        std::array::from_fn(|i| wrap_angle(from[i] + angle_difference(from[i], to[i]) * t))
    }

    fn sample_uniform<R: Rng + ?Sized>(&self, rng: &mut R) -> [Real; N] {
        std::array::from_fn(|_| wrap_angle(uniform_in(rng, -PI, PI)))
    }

    fn sample_uniform_near<R: Rng + ?Sized>(
        &self,
        near: &[Real; N],
        distance: Real,
        rng: &mut R,
    ) -> [Real; N] {
        // Uniform in the ball of radius `distance` around `near`: a Gaussian direction
        // and a radius u^(1/N), so the cost does not grow with N as rejection would.
        let d = distance.min(PI);
        let dir: [Real; N] = std::array::from_fn(|_| standard_normal(rng));
        let len = dir.iter().map(|x| x * x).sum::<Real>().sqrt();
        let radius = d * uniform_in(rng, 0.0, 1.0).powf(1.0 / N.max(1) as Real);
        std::array::from_fn(|i| {
            let step = if len > 0.0 {
                dir[i] / len * radius
            } else {
                0.0
            };
            wrap_angle(near[i] + step)
        })
    }

    fn sample_gaussian<R: Rng + ?Sized>(
        &self,
        mean: &[Real; N],
        std_dev: Real,
        rng: &mut R,
    ) -> [Real; N] {
        std::array::from_fn(|i| wrap_angle(mean[i] + std_dev * standard_normal(rng)))
    }

    fn enforce_bounds(&self, s: &mut [Real; N]) {
        for x in s.iter_mut() {
            *x = wrap_angle(*x);
        }
    }

    fn satisfies_bounds(&self, s: &[Real; N]) -> bool {
        s.iter().all(|x| (-PI..PI).contains(x))
    }

    fn maximum_extent(&self) -> Real {
        PI * (N as Real).sqrt()
    }

    fn measure(&self) -> Real {
        TAU.powi(N as i32)
    }

    fn coordinate_count(&self) -> usize {
        N
    }

    fn write_coordinates(&self, s: &[Real; N], out: &mut Vec<Real>) {
        out.extend_from_slice(s);
    }

    fn state_from_coordinates(&self, c: &[Real]) -> Result<[Real; N], CspaceError> {
        check_coordinates(c, N, "one angle per axis")?;
        Ok(std::array::from_fn(|i| wrap_angle(c[i])))
    }
}
