//! Rigid motions of space SE(3) = R³ × SO(3).

use crate::so3::{quat_distance, quat_slerp};
use crate::{
    CspaceError, Real, RealVectorSpace, Rng, SO3Space, StateSpace, check_bounds, check_coordinates,
};
use piano_geom::{PI, Pose3, Quat, Vec3};

/// A spatial pose: position and unit-quaternion orientation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Se3 {
    /// Position.
    pub position: Vec3,
    /// Orientation (unit quaternion).
    pub rotation: Quat,
}

impl Default for Se3 {
    fn default() -> Self {
        Self {
            position: Vec3::ZERO,
            rotation: Quat::IDENTITY,
        }
    }
}

impl Se3 {
    /// The pose at `position` with orientation `rotation` (normalised).
    #[inline]
    pub fn new(position: Vec3, rotation: Quat) -> Self {
        Self {
            position,
            rotation: rotation.normalize(),
        }
    }

    /// The rigid transform this state stands for, in parry's type.
    #[inline]
    pub fn pose(&self) -> Pose3 {
        Pose3::from_parts(self.position, self.rotation)
    }
}

/// SE(3) with position bounds: distance `‖Δp‖ + w·acos|q₁·q₂|` (OMPL: w = 1).
///
/// Maximum extent `‖high − low‖ + w·π/2`; measure `volume · w·π²`, as OMPL computes.
#[derive(Clone, Debug, PartialEq)]
pub struct SE3Space {
    position: RealVectorSpace<3>,
    rotation_weight: Real,
}

impl SE3Space {
    /// SE(3) with these position bounds and OMPL's rotation weight 1.
    ///
    /// # Panics
    /// On non-finite or inverted bounds; use [`SE3Space::try_new`] for input from files.
    pub fn new(low: [Real; 3], high: [Real; 3]) -> Self {
        Self::try_new(low, high, 1.0).expect("invalid SE(3) bounds")
    }

    /// SE(3) with these position bounds and rotation weight.
    pub fn try_new(
        low: [Real; 3],
        high: [Real; 3],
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

    /// The position part, R³.
    pub fn position_space(&self) -> &RealVectorSpace<3> {
        &self.position
    }

    /// The weight of the rotation in the metric.
    pub fn rotation_weight(&self) -> Real {
        self.rotation_weight
    }
}

impl StateSpace for SE3Space {
    type State = Se3;

    fn name(&self) -> String {
        "SE(3)".into()
    }

    fn dimension(&self) -> usize {
        6
    }

    #[inline]
    fn distance(&self, a: &Se3, b: &Se3) -> Real {
        a.position.distance(b.position)
            + self.rotation_weight * quat_distance(&a.rotation, &b.rotation)
    }

    #[inline]
    fn interpolate(&self, from: &Se3, to: &Se3, t: Real) -> Se3 {
        Se3 {
            position: from.position + (to.position - from.position) * t,
            rotation: quat_slerp(&from.rotation, &to.rotation, t),
        }
    }

    fn sample_uniform<R: Rng + ?Sized>(&self, rng: &mut R) -> Se3 {
        let p = self.position.sample_uniform(rng);
        Se3 {
            position: Vec3::from(p),
            rotation: SO3Space.sample_uniform(rng),
        }
    }

    fn sample_uniform_near<R: Rng + ?Sized>(&self, near: &Se3, distance: Real, rng: &mut R) -> Se3 {
        let share = crate::uniform_in(rng, 0.0, 1.0);
        let p = self
            .position
            .sample_uniform_near(&near.position.to_array(), distance * share, rng);
        let q = SO3Space.sample_uniform_near(
            &near.rotation,
            distance * (1.0 - share) / self.rotation_weight,
            rng,
        );
        Se3 {
            position: Vec3::from(p),
            rotation: q,
        }
    }

    fn sample_gaussian<R: Rng + ?Sized>(&self, mean: &Se3, std_dev: Real, rng: &mut R) -> Se3 {
        let p = self
            .position
            .sample_gaussian(&mean.position.to_array(), std_dev, rng);
        let q = SO3Space.sample_gaussian(&mean.rotation, std_dev / self.rotation_weight, rng);
        Se3 {
            position: Vec3::from(p),
            rotation: q,
        }
    }

    #[inline]
    fn enforce_bounds(&self, s: &mut Se3) {
        let mut p = s.position.to_array();
        self.position.enforce_bounds(&mut p);
        s.position = Vec3::from(p);
        SO3Space.enforce_bounds(&mut s.rotation);
    }

    #[inline]
    fn satisfies_bounds(&self, s: &Se3) -> bool {
        self.position.satisfies_bounds(&s.position.to_array())
            && SO3Space.satisfies_bounds(&s.rotation)
    }

    fn maximum_extent(&self) -> Real {
        self.position.maximum_extent() + self.rotation_weight * 0.5 * PI
    }

    fn valid_segment_count(&self, a: &Se3, b: &Se3, fraction: Real) -> usize {
        let position = crate::segment_count(
            a.position.distance(b.position),
            fraction * self.position.maximum_extent(),
        );
        let rotation =
            crate::segment_count(quat_distance(&a.rotation, &b.rotation), fraction * 0.5 * PI);
        position.max(rotation)
    }

    fn measure(&self) -> Real {
        self.position.measure() * self.rotation_weight * SO3Space.measure()
    }

    fn coordinate_count(&self) -> usize {
        7
    }

    fn write_coordinates(&self, s: &Se3, out: &mut Vec<Real>) {
        out.extend_from_slice(&s.position.to_array());
        SO3Space.write_coordinates(&s.rotation, out);
    }

    fn state_from_coordinates(&self, c: &[Real]) -> Result<Se3, CspaceError> {
        check_coordinates(c, 7, "x, y, z, qx, qy, qz, qw")?;
        let q = SO3Space.state_from_coordinates(&c[3..7])?;
        Ok(Se3 {
            position: Vec3::new(c[0], c[1], c[2]),
            rotation: q,
        })
    }
}
