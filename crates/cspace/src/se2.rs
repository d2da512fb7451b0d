//! Rigid motions of the plane SE(2) = R² × SO(2).

use crate::{
    CspaceError, Real, RealVectorSpace, Rng, SO2Space, StateSpace, check_bounds, check_coordinates,
};
use piano_geom::{PI, Pose2, TAU, Vec2, angle_difference, pose2, wrap_angle};

/// A planar pose: position `(x, y)` and heading `theta` in `[-π, π)`.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Se2 {
    /// x position.
    pub x: Real,
    /// y position.
    pub y: Real,
    /// Heading in radians, counter-clockwise from +x.
    pub theta: Real,
}

impl Se2 {
    /// The pose `(x, y, theta)` (theta is wrapped into `[-π, π)`).
    #[inline]
    pub fn new(x: Real, y: Real, theta: Real) -> Self {
        Self {
            x,
            y,
            theta: wrap_angle(theta),
        }
    }

    /// The position.
    #[inline]
    pub fn position(&self) -> Vec2 {
        Vec2::new(self.x, self.y)
    }

    /// The rigid transform this state stands for, in parry's type.
    #[inline]
    pub fn pose(&self) -> Pose2 {
        pose2(self.x, self.y, self.theta)
    }
}

/// SE(2) with position bounds: distance `‖Δxy‖ + w·|Δθ|` (OMPL: w = 0.5).
///
/// The measure is `area · w·2π` and the maximum extent `‖high − low‖ + w·π`, exactly as
/// OMPL's compound `SE2StateSpace` computes them.
#[derive(Clone, Debug, PartialEq)]
pub struct SE2Space {
    position: RealVectorSpace<2>,
    rotation_weight: Real,
}

impl SE2Space {
    /// SE(2) with these position bounds and OMPL's rotation weight 0.5.
    ///
    /// # Panics
    /// On non-finite or inverted bounds; use [`SE2Space::try_new`] for input from files.
    pub fn new(low: [Real; 2], high: [Real; 2]) -> Self {
        Self::try_new(low, high, 0.5).expect("invalid SE(2) bounds")
    }

    /// SE(2) with these position bounds and rotation weight.
    pub fn try_new(
        low: [Real; 2],
        high: [Real; 2],
        rotation_weight: Real,
    ) -> Result<Self, CspaceError> {
        check_bounds(&low, &high)?;
        if !(rotation_weight.is_finite() && rotation_weight > 0.0) {
            return Err(CspaceError::InvalidWeight(rotation_weight));
        }
        Ok(Self {
            position: RealVectorSpace::new(low, high)?,
            rotation_weight,
        })
    }

    /// The position part, R².
    pub fn position_space(&self) -> &RealVectorSpace<2> {
        &self.position
    }

    /// The weight of the rotation in the metric.
    pub fn rotation_weight(&self) -> Real {
        self.rotation_weight
    }
}

impl StateSpace for SE2Space {
    type State = Se2;

    fn name(&self) -> String {
        "SE(2)".into()
    }

    fn dimension(&self) -> usize {
        3
    }

    #[inline]
    fn distance(&self, a: &Se2, b: &Se2) -> Real {
        let dx = a.x - b.x;
        let dy = a.y - b.y;
        (dx * dx + dy * dy).sqrt() + self.rotation_weight * angle_difference(a.theta, b.theta).abs()
    }

    #[inline]
    fn interpolate(&self, from: &Se2, to: &Se2, t: Real) -> Se2 {
        Se2 {
            x: from.x + (to.x - from.x) * t,
            y: from.y + (to.y - from.y) * t,
            theta: wrap_angle(from.theta + angle_difference(from.theta, to.theta) * t),
        }
    }

    fn sample_uniform<R: Rng + ?Sized>(&self, rng: &mut R) -> Se2 {
        let [x, y] = self.position.sample_uniform(rng);
        Se2 {
            x,
            y,
            theta: SO2Space.sample_uniform(rng),
        }
    }

    fn sample_uniform_near<R: Rng + ?Sized>(&self, near: &Se2, distance: Real, rng: &mut R) -> Se2 {
        // Split the budget between the parts so the weighted sum stays within `distance`.
        let share = crate::uniform_in(rng, 0.0, 1.0);
        let [x, y] = self
            .position
            .sample_uniform_near(&[near.x, near.y], distance * share, rng);
        let theta = SO2Space.sample_uniform_near(
            &near.theta,
            distance * (1.0 - share) / self.rotation_weight,
            rng,
        );
        Se2 { x, y, theta }
    }

    fn sample_gaussian<R: Rng + ?Sized>(&self, mean: &Se2, std_dev: Real, rng: &mut R) -> Se2 {
        let [x, y] = self
            .position
            .sample_gaussian(&[mean.x, mean.y], std_dev, rng);
        let theta = SO2Space.sample_gaussian(&mean.theta, std_dev / self.rotation_weight, rng);
        Se2 { x, y, theta }
    }

    #[inline]
    fn enforce_bounds(&self, s: &mut Se2) {
        let mut p = [s.x, s.y];
        self.position.enforce_bounds(&mut p);
        s.x = p[0];
        s.y = p[1];
        s.theta = wrap_angle(s.theta);
    }

    #[inline]
    fn satisfies_bounds(&self, s: &Se2) -> bool {
        self.position.satisfies_bounds(&[s.x, s.y]) && (-PI..PI).contains(&s.theta)
    }

    fn maximum_extent(&self) -> Real {
        self.position.maximum_extent() + self.rotation_weight * PI
    }

    fn valid_segment_count(&self, a: &Se2, b: &Se2, fraction: Real) -> usize {
        let position = crate::segment_count(
            ((a.x - b.x).powi(2) + (a.y - b.y).powi(2)).sqrt(),
            fraction * self.position.maximum_extent(),
        );
        let rotation =
            crate::segment_count(angle_difference(a.theta, b.theta).abs(), fraction * PI);
        position.max(rotation)
    }

    fn measure(&self) -> Real {
        self.position.measure() * self.rotation_weight * TAU
    }

    fn coordinate_count(&self) -> usize {
        3
    }

    fn write_coordinates(&self, s: &Se2, out: &mut Vec<Real>) {
        out.extend_from_slice(&[s.x, s.y, s.theta]);
    }

    fn state_from_coordinates(&self, c: &[Real]) -> Result<Se2, CspaceError> {
        check_coordinates(c, 3, "x, y, theta")?;
        Ok(Se2::new(c[0], c[1], c[2]))
    }
}
