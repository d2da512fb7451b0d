//! Exercise 6.1 — how far a collision sphere is from a box.
//!
//! Reference solution.

use glam::{DMat3, DVec3};

/// The distance between the surface of the sphere (`center`, `radius`) and the solid box
/// (`box_center`, `rotation` whose columns are the box's axes, `half_extents`): positive
/// when they are apart, negative when they overlap, and `-radius` when the centre is
/// inside the box.
pub fn sphere_box_separation(
    center: DVec3,
    radius: f64,
    box_center: DVec3,
    rotation: DMat3,
    half_extents: DVec3,
) -> f64 {
    let d = center - box_center;
    let local = DVec3::new(
        rotation.x_axis.dot(d),
        rotation.y_axis.dot(d),
        rotation.z_axis.dot(d),
    );
    let outside = (local.abs() - half_extents).max(DVec3::ZERO);
    outside.length() - radius
}

#[cfg(test)]
mod tests {
    use super::sphere_box_separation;
    use glam::{DMat3, DQuat, DVec3};
    use piano_arm::Obstacle;
    use piano_cspace::seeded_rng;
    use rand::{Rng, RngExt};

    const H: DVec3 = DVec3::new(1.0, 2.0, 3.0);

    fn v<R: Rng + ?Sized>(rng: &mut R, s: f64) -> DVec3 {
        DVec3::new(
            rng.random_range(-s..s),
            rng.random_range(-s..s),
            rng.random_range(-s..s),
        )
    }

    fn aligned(c: DVec3, r: f64) -> f64 {
        sphere_box_separation(c, r, DVec3::ZERO, DMat3::IDENTITY, H)
    }

    #[test]
    fn facing_a_face_an_edge_and_a_corner() {
        // In front of the +x face: 4 − 1 from the face, minus the radius.
        assert!((aligned(DVec3::new(4.0, 0.5, -1.0), 0.5) - 2.5).abs() < 1e-12);
        // Beyond the edge x = 1, y = 2: the distance to that edge, a 3-4-5 triangle.
        assert!((aligned(DVec3::new(4.0, 6.0, 0.0), 1.0) - 4.0).abs() < 1e-12);
        // Beyond the corner (1, 2, 3) by (2, 3, 6): 7 away.
        assert!((aligned(DVec3::new(3.0, 5.0, 9.0), 0.0) - 7.0).abs() < 1e-12);
        // Overlapping the −z face by 0.25.
        assert!((aligned(DVec3::new(0.0, 0.0, -3.5), 0.75) + 0.25).abs() < 1e-12);
    }

    #[test]
    fn a_centre_inside_gives_minus_the_radius() {
        assert_eq!(aligned(DVec3::new(0.9, -1.9, 2.9), 0.2), -0.2);
        assert_eq!(aligned(DVec3::ZERO, 0.0), 0.0);
    }

    #[test]
    fn a_rotated_box_is_the_aligned_box_seen_from_its_frame() {
        // Turn the box 90° about z: its x half extent now lies along world y.
        let quarter = DMat3::from_rotation_z(std::f64::consts::FRAC_PI_2);
        let c = DVec3::new(0.0, 4.0, 0.0) + DVec3::new(5.0, 5.0, 5.0);
        let d = sphere_box_separation(c, 0.5, DVec3::splat(5.0), quarter, H);
        assert!((d - 2.5).abs() < 1e-12, "got {d}");
    }

    #[test]
    fn agrees_with_piano_arm_on_random_boxes() {
        let mut rng = seeded_rng(61);
        for _ in 0..2000 {
            let box_center = v(&mut rng, 1.0);
            let q = DQuat::from_xyzw(
                rng.random_range(-1.0..1.0),
                rng.random_range(-1.0..1.0),
                rng.random_range(-1.0..1.0),
                rng.random_range(-1.0..1.0),
            )
            .normalize();
            let rotation = DMat3::from_quat(q);
            let half_extents = v(&mut rng, 0.5).abs() + DVec3::splat(0.01);
            let c = v(&mut rng, 1.5);
            let r = rng.random_range(0.0..0.3);
            let want = Obstacle::Cuboid {
                center: box_center,
                rotation,
                half_extents,
            }
            .separation(c, r);
            let got = sphere_box_separation(c, r, box_center, rotation, half_extents);
            assert!((got - want).abs() < 1e-9, "{got} vs piano-arm's {want}");
        }
    }
}
