//! Rotations of space SO(3), as unit quaternions.

use crate::{CspaceError, Real, Rng, StateSpace, check_coordinates, standard_normal, uniform_in};
use piano_geom::{PI, Quat, TAU, Vec3};

/// 3D rotations as unit quaternions. The distance is `acos |q₁·q₂|`, which is half the
/// angle of the rotation taking one to the other (so the maximum extent is π/2, and
/// `q` and `−q`, the same rotation, are at distance 0), as in OMPL.
///
/// # Example
/// ```
/// use piano_cspace::{SO3Space, StateSpace};
/// use piano_geom::Quat;
/// let s = SO3Space;
/// let a = Quat::IDENTITY;
/// let b = Quat::from_rotation_z(1.0);
/// assert!((s.distance(&a, &b) - 0.5).abs() < 1e-12);
/// assert!(s.distance(&b, &(-b)) < 1e-12);
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct SO3Space;

/// The unit quaternion of the rotation by `|v|` about `v`.
#[inline]
pub(crate) fn quat_from_rotation_vector(v: Vec3) -> Quat {
    let angle = v.length();
    if angle < 1e-12 {
        return Quat::IDENTITY;
    }
    Quat::from_axis_angle(v / angle, angle)
}

/// `acos |a·b|`, robust for nearly equal rotations.
#[inline]
pub(crate) fn quat_distance(a: &Quat, b: &Quat) -> Real {
    let dot = a.dot(*b).abs();
    if dot >= 1.0 - 1e-12 {
        // acos loses precision near 1; the chord length is exact there.
        let diff = if a.dot(*b) >= 0.0 { *a - *b } else { *a + *b };
        // |a − b| = 2 sin(φ/4)·... for unit quaternions |a − b| = 2 sin(θ/2), θ = acos(dot).
        return 2.0 * (0.5 * diff.length()).min(1.0).asin();
    }
    dot.min(1.0).acos()
}

/// Spherical linear interpolation along the shorter arc.
#[inline]
pub(crate) fn quat_slerp(from: &Quat, to: &Quat, t: Real) -> Quat {
    let mut dot = from.dot(*to);
    let mut target = *to;
    if dot < 0.0 {
        dot = -dot;
        target = -target;
    }
    if dot > 1.0 - 1e-9 {
        // Nearly equal: linear interpolation is exact to rounding, then renormalise.
        return (*from + (target - *from) * t).normalize();
    }
    let theta = dot.acos();
    let sin_theta = theta.sin();
    let wa = ((1.0 - t) * theta).sin() / sin_theta;
    let wb = (t * theta).sin() / sin_theta;
    (*from * wa + target * wb).normalize()
}

impl StateSpace for SO3Space {
    type State = Quat;

    fn name(&self) -> String {
        "SO(3)".into()
    }

    fn dimension(&self) -> usize {
        3
    }

    #[inline]
    fn distance(&self, a: &Quat, b: &Quat) -> Real {
        quat_distance(a, b)
    }

    #[inline]
    fn interpolate(&self, from: &Quat, to: &Quat, t: Real) -> Quat {
        quat_slerp(from, to, t)
    }

    /// Uniform over rotations (Shoemake's subgroup algorithm).
    fn sample_uniform<R: Rng + ?Sized>(&self, rng: &mut R) -> Quat {
        let u1 = uniform_in(rng, 0.0, 1.0);
        let u2 = uniform_in(rng, 0.0, TAU);
        let u3 = uniform_in(rng, 0.0, TAU);
        let a = (1.0 - u1).sqrt();
        let b = u1.sqrt();
        Quat::from_xyzw(a * u2.sin(), a * u2.cos(), b * u3.sin(), b * u3.cos()).normalize()
    }

    fn sample_uniform_near<R: Rng + ?Sized>(
        &self,
        near: &Quat,
        distance: Real,
        rng: &mut R,
    ) -> Quat {
        if distance >= 0.5 * PI {
            // Every rotation is within π/2.
            return self.sample_uniform(rng);
        }
        // A rotation by φ is at distance φ/2: draw φ ≤ 2·distance, uniform in the
        // tangent ball, about a uniform axis.
        let axis = Vec3::new(
            standard_normal(rng),
            standard_normal(rng),
            standard_normal(rng),
        );
        let axis = if axis.length_squared() > 0.0 {
            axis.normalize()
        } else {
            Vec3::X
        };
        let angle = 2.0 * distance * uniform_in(rng, 0.0, 1.0).cbrt();
        (*near * Quat::from_axis_angle(axis, angle)).normalize()
    }

    fn sample_gaussian<R: Rng + ?Sized>(&self, mean: &Quat, std_dev: Real, rng: &mut R) -> Quat {
        // Tangent-space Gaussian scaled so the expected distance is about `std_dev`
        // (the factor 2 from the half-angle metric, 1/√3 from three components).
        let dev = 2.0 * std_dev / 3f64.sqrt();
        let v = Vec3::new(
            standard_normal(rng),
            standard_normal(rng),
            standard_normal(rng),
        ) * dev;
        (*mean * quat_from_rotation_vector(v)).normalize()
    }

    #[inline]
    fn enforce_bounds(&self, s: &mut Quat) {
        let len = s.length();
        *s = if len > 1e-12 && len.is_finite() {
            *s / len
        } else {
            Quat::IDENTITY
        };
    }

    #[inline]
    fn satisfies_bounds(&self, s: &Quat) -> bool {
        (s.length_squared() - 1.0).abs() < 1e-9
    }

    fn maximum_extent(&self) -> Real {
        0.5 * PI
    }

    /// π², OMPL's value (half the surface area of the unit 3-sphere).
    fn measure(&self) -> Real {
        PI * PI
    }

    fn coordinate_count(&self) -> usize {
        4
    }

    fn write_coordinates(&self, s: &Quat, out: &mut Vec<Real>) {
        out.extend_from_slice(&[s.x, s.y, s.z, s.w]);
    }

    fn state_from_coordinates(&self, c: &[Real]) -> Result<Quat, CspaceError> {
        check_coordinates(c, 4, "qx, qy, qz, qw")?;
        let q = Quat::from_xyzw(c[0], c[1], c[2], c[3]);
        let len = q.length();
        if len < 1e-9 {
            return Err(CspaceError::ZeroQuaternion(len));
        }
        Ok(q / len)
    }
}
