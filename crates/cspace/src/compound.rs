//! Weighted products of two spaces.

use crate::{CspaceError, Real, Rng, StateSpace};

/// The product `A × B` with the weighted sum metric `w_a·d_a + w_b·d_b`.
///
/// Nest it for more components: `CompoundSpace<A, CompoundSpace<B, C>>`. Maximum
/// extent `w_a·e_a + w_b·e_b` and measure `w_a·μ_a · w_b·μ_b`, as OMPL computes them.
///
/// # Example
/// ```
/// use piano_cspace::{CompoundSpace, RealVectorSpace, SO2Space, StateSpace};
/// // A point robot with a turret: R² × SO(2), the turret angle weighted by 0.5.
/// let s = CompoundSpace::new(RealVectorSpace::new([0.0; 2], [1.0; 2]).unwrap(), SO2Space, 1.0, 0.5).unwrap();
/// let d = s.distance(&([0.0, 0.0], 0.0), &([0.0, 1.0], 1.0));
/// assert!((d - 1.5).abs() < 1e-12);
/// ```
#[derive(Clone, Debug, PartialEq)]
pub struct CompoundSpace<A, B> {
    /// The first component.
    pub first: A,
    /// The second component.
    pub second: B,
    weights: [Real; 2],
}

impl<A: StateSpace, B: StateSpace> CompoundSpace<A, B> {
    /// The product of `first` and `second` with these metric weights.
    pub fn new(
        first: A,
        second: B,
        first_weight: Real,
        second_weight: Real,
    ) -> Result<Self, CspaceError> {
        for w in [first_weight, second_weight] {
            if !(w.is_finite() && w > 0.0) {
                return Err(CspaceError::InvalidWeight(w));
            }
        }
        Ok(Self {
            first,
            second,
            weights: [first_weight, second_weight],
        })
    }

    /// The two weights.
    pub fn weights(&self) -> [Real; 2] {
        self.weights
    }
}

impl<A: StateSpace, B: StateSpace> StateSpace for CompoundSpace<A, B> {
    type State = (A::State, B::State);

    fn name(&self) -> String {
        format!("{} × {}", self.first.name(), self.second.name())
    }

    fn dimension(&self) -> usize {
        self.first.dimension() + self.second.dimension()
    }

    #[inline]
    fn distance(&self, a: &Self::State, b: &Self::State) -> Real {
        self.weights[0] * self.first.distance(&a.0, &b.0)
            + self.weights[1] * self.second.distance(&a.1, &b.1)
    }

    #[inline]
    fn interpolate(&self, from: &Self::State, to: &Self::State, t: Real) -> Self::State {
        (
            self.first.interpolate(&from.0, &to.0, t),
            self.second.interpolate(&from.1, &to.1, t),
        )
    }

    fn sample_uniform<R: Rng + ?Sized>(&self, rng: &mut R) -> Self::State {
        (
            self.first.sample_uniform(rng),
            self.second.sample_uniform(rng),
        )
    }

    fn sample_uniform_near<R: Rng + ?Sized>(
        &self,
        near: &Self::State,
        distance: Real,
        rng: &mut R,
    ) -> Self::State {
        let share = crate::uniform_in(rng, 0.0, 1.0);
        (
            self.first
                .sample_uniform_near(&near.0, distance * share / self.weights[0], rng),
            self.second.sample_uniform_near(
                &near.1,
                distance * (1.0 - share) / self.weights[1],
                rng,
            ),
        )
    }

    fn sample_gaussian<R: Rng + ?Sized>(
        &self,
        mean: &Self::State,
        std_dev: Real,
        rng: &mut R,
    ) -> Self::State {
        (
            self.first
                .sample_gaussian(&mean.0, std_dev / self.weights[0], rng),
            self.second
                .sample_gaussian(&mean.1, std_dev / self.weights[1], rng),
        )
    }

    fn enforce_bounds(&self, s: &mut Self::State) {
        self.first.enforce_bounds(&mut s.0);
        self.second.enforce_bounds(&mut s.1);
    }

    fn satisfies_bounds(&self, s: &Self::State) -> bool {
        self.first.satisfies_bounds(&s.0) && self.second.satisfies_bounds(&s.1)
    }

    fn maximum_extent(&self) -> Real {
        self.weights[0] * self.first.maximum_extent()
            + self.weights[1] * self.second.maximum_extent()
    }

    fn valid_segment_count(&self, a: &Self::State, b: &Self::State, fraction: Real) -> usize {
        self.first
            .valid_segment_count(&a.0, &b.0, fraction)
            .max(self.second.valid_segment_count(&a.1, &b.1, fraction))
    }

    fn measure(&self) -> Real {
        self.weights[0] * self.first.measure() * self.weights[1] * self.second.measure()
    }

    fn coordinate_count(&self) -> usize {
        self.first.coordinate_count() + self.second.coordinate_count()
    }

    fn write_coordinates(&self, s: &Self::State, out: &mut Vec<Real>) {
        self.first.write_coordinates(&s.0, out);
        self.second.write_coordinates(&s.1, out);
    }

    fn state_from_coordinates(&self, c: &[Real]) -> Result<Self::State, CspaceError> {
        let n = self.first.coordinate_count();
        if c.len() != self.coordinate_count() {
            return Err(CspaceError::WrongCoordinateCount {
                expected: self.coordinate_count(),
                got: c.len(),
                layout: "the first component's coordinates, then the second's",
            });
        }
        Ok((
            self.first.state_from_coordinates(&c[..n])?,
            self.second.state_from_coordinates(&c[n..])?,
        ))
    }

    fn interpolation_is_geodesic(&self) -> bool {
        self.first.interpolation_is_geodesic() && self.second.interpolation_is_geodesic()
    }
}
