//! Bounded Euclidean space R^N.

use crate::{
    CspaceError, Real, Rng, StateSpace, check_bounds, check_coordinates, standard_normal,
    uniform_in,
};

/// The box `[low, high] ⊂ R^N` with the Euclidean metric.
///
/// # Example
/// ```
/// use piano_cspace::{RealVectorSpace, StateSpace};
/// let plane = RealVectorSpace::new([0.0, 0.0], [4.0, 3.0]).unwrap();
/// assert_eq!(plane.distance(&[0.0, 0.0], &[4.0, 3.0]), 5.0);
/// assert_eq!(plane.maximum_extent(), 5.0);
/// assert_eq!(plane.measure(), 12.0);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct RealVectorSpace<const N: usize> {
    low: [Real; N],
    high: [Real; N],
}

impl<const N: usize> RealVectorSpace<N> {
    /// The box with these corners; fails on non-finite or inverted bounds.
    pub fn new(low: [Real; N], high: [Real; N]) -> Result<Self, CspaceError> {
        check_bounds(&low, &high)?;
        Ok(Self { low, high })
    }

    /// The lower corner.
    pub fn low(&self) -> &[Real; N] {
        &self.low
    }

    /// The upper corner.
    pub fn high(&self) -> &[Real; N] {
        &self.high
    }
}

impl<const N: usize> StateSpace for RealVectorSpace<N> {
    type State = [Real; N];

    fn name(&self) -> String {
        format!("R^{N}")
    }

    fn dimension(&self) -> usize {
        N
    }

    #[inline]
    fn distance(&self, a: &[Real; N], b: &[Real; N]) -> Real {
        let mut s = 0.0;
        for i in 0..N {
            let d = a[i] - b[i];
            s += d * d;
        }
        s.sqrt()
    }

    #[inline]
    fn interpolate(&self, from: &[Real; N], to: &[Real; N], t: Real) -> [Real; N] {
        std::array::from_fn(|i| from[i] + (to[i] - from[i]) * t)
    }

    fn sample_uniform<R: Rng + ?Sized>(&self, rng: &mut R) -> [Real; N] {
        std::array::from_fn(|i| uniform_in(rng, self.low[i], self.high[i]))
    }

    fn sample_uniform_near<R: Rng + ?Sized>(
        &self,
        near: &[Real; N],
        distance: Real,
        rng: &mut R,
    ) -> [Real; N] {
        // Uniform in the ball of radius `distance` (a Gaussian direction and a radius
        // drawn as u^(1/N)), then clamped into the bounds.
        let mut dir = [0.0; N];
        let mut len2 = 0.0;
        for d in dir.iter_mut() {
            *d = standard_normal(rng);
            len2 += *d * *d;
        }
        let len = len2.sqrt();
        let radius = distance * uniform_in(rng, 0.0, 1.0).powf(1.0 / N.max(1) as Real);
        let mut s: [Real; N] = std::array::from_fn(|i| {
            if len > 0.0 {
                near[i] + dir[i] / len * radius
            } else {
                near[i]
            }
        });
        self.enforce_bounds(&mut s);
        s
    }

    fn sample_gaussian<R: Rng + ?Sized>(
        &self,
        mean: &[Real; N],
        std_dev: Real,
        rng: &mut R,
    ) -> [Real; N] {
        let mut s: [Real; N] = std::array::from_fn(|i| mean[i] + std_dev * standard_normal(rng));
        self.enforce_bounds(&mut s);
        s
    }

    #[inline]
    fn enforce_bounds(&self, s: &mut [Real; N]) {
        for (x, (lo, hi)) in s.iter_mut().zip(self.low.iter().zip(&self.high)) {
            *x = x.clamp(*lo, *hi);
        }
    }

    #[inline]
    fn satisfies_bounds(&self, s: &[Real; N]) -> bool {
        (0..N).all(|i| s[i] >= self.low[i] && s[i] <= self.high[i])
    }

    fn maximum_extent(&self) -> Real {
        self.distance(&self.low, &self.high)
    }

    fn measure(&self) -> Real {
        (0..N).map(|i| self.high[i] - self.low[i]).product()
    }

    fn coordinate_count(&self) -> usize {
        N
    }

    fn write_coordinates(&self, s: &[Real; N], out: &mut Vec<Real>) {
        out.extend_from_slice(s);
    }

    fn state_from_coordinates(&self, c: &[Real]) -> Result<[Real; N], CspaceError> {
        check_coordinates(c, N, "one value per axis")?;
        Ok(std::array::from_fn(|i| c[i]))
    }
}
