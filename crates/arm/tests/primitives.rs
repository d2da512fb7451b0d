//! The sphere–obstacle tests against parry's distance queries (an outside truth), and
//! the lane tests against the f64 ones on scenes of every obstacle kind.

mod common;

use common::fixture_panda;
use glam::{DMat3, DQuat, DVec3};
use parry3d_f64::query;
use parry3d_f64::shape::{Ball, Capsule, Cuboid, Cylinder};
use piano_arm::{ArmChecker, Environment, Obstacle};
use piano_cspace::{StateSpace, seeded_rng};
use piano_geom::Pose3;
use proptest::prelude::*;
use rand::RngExt;

fn unit_quat(v: [f64; 4]) -> DQuat {
    let q = DQuat::from_xyzw(v[0], v[1], v[2], v[3]);
    if q.length() < 1e-3 {
        DQuat::IDENTITY
    } else {
        q.normalize()
    }
}

/// parry's distance from a ball to the obstacle (0 when they overlap).
fn parry_distance(o: &Obstacle, c: DVec3, r: f64, q: DQuat) -> f64 {
    let ball = Ball::new(r);
    let at = Pose3::from_translation(c);
    match *o {
        Obstacle::Sphere { center, radius } => query::distance(
            &at,
            &ball,
            &Pose3::from_translation(center),
            &Ball::new(radius),
        ),
        Obstacle::Cuboid {
            center,
            half_extents,
            ..
        } => query::distance(
            &at,
            &ball,
            &Pose3::from_parts(center, q),
            &Cuboid::new(half_extents),
        ),
        Obstacle::Capsule { a, b, radius } => {
            query::distance(&at, &ball, &Pose3::IDENTITY, &Capsule::new(a, b, radius))
        }
        Obstacle::Cylinder {
            center,
            radius,
            half_length,
            ..
        } => {
            // parry's cylinder runs along its local y axis, ours along z.
            let to_z = DQuat::from_rotation_x(std::f64::consts::FRAC_PI_2);
            query::distance(
                &at,
                &ball,
                &Pose3::from_parts(center, q * to_z),
                &Cylinder::new(half_length, radius),
            )
        }
    }
    .unwrap()
    .distance
}

fn obstacle(kind: usize, p: DVec3, q: DQuat, size: [f64; 3]) -> Obstacle {
    let rotation = DMat3::from_quat(q);
    match kind {
        0 => Obstacle::Sphere {
            center: p,
            radius: size[0],
        },
        1 => Obstacle::Cuboid {
            center: p,
            rotation,
            half_extents: DVec3::from_array(size),
        },
        2 => Obstacle::Capsule {
            a: p + rotation.z_axis * size[1],
            b: p - rotation.z_axis * size[1],
            radius: size[0],
        },
        _ => Obstacle::Cylinder {
            center: p,
            rotation,
            radius: size[0],
            half_length: size[1],
        },
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    #[test]
    fn sphere_tests_agree_with_parry(
        kind in 0usize..4,
        c in proptest::array::uniform3(-1.0f64..1.0),
        r in 0.01f64..0.3,
        p in proptest::array::uniform3(-0.5f64..0.5),
        q in proptest::array::uniform4(-1.0f64..1.0),
        size in proptest::array::uniform3(0.02f64..0.5),
    ) {
        let q = unit_quat(q);
        let o = obstacle(kind, DVec3::from_array(p), q, size);
        let c = DVec3::from_array(c);
        let ours = o.separation(c, r);
        let theirs = parry_distance(&o, c, r, q);
        if ours > 1e-7 {
            prop_assert!((ours - theirs).abs() < 1e-6, "{:?}: ours {} parry {}", o, ours, theirs);
            prop_assert!(!o.collides(c, r));
        } else if ours < -1e-7 {
            prop_assert!(theirs < 1e-7, "{:?}: ours {} parry {}", o, ours, theirs);
            prop_assert!(o.collides(c, r));
        }
    }
}

/// Scenes of random spheres, boxes, capsules and cylinders: the lanes agree with the f64
/// verdicts except within 1e-5 m of touching.
#[test]
fn lanes_agree_with_f64_on_every_obstacle_kind() {
    let m = fixture_panda();
    let mut rng = seeded_rng(21);
    let mut flips = 0;
    let mut collisions = 0;
    for scene in 0..12 {
        let obstacles: Vec<Obstacle> = (0..8)
            .map(|k| {
                let u = |rng: &mut piano_cspace::SeededRng| rng.random_range(-1.0..1.0);
                let p = DVec3::new(
                    0.8 * u(&mut rng),
                    0.8 * u(&mut rng),
                    0.5 + 0.5 * u(&mut rng),
                );
                let q = unit_quat([u(&mut rng), u(&mut rng), u(&mut rng), u(&mut rng)]);
                let s = [
                    0.05 + 0.1 * u(&mut rng).abs(),
                    0.05 + 0.2 * u(&mut rng).abs(),
                    0.1,
                ];
                obstacle((k + scene) % 4, p, q, s)
            })
            .collect();
        let c = ArmChecker::<7>::new(m.clone(), Environment::new(obstacles), 32.0).unwrap();
        let qs: Vec<[f64; 7]> = (0..64)
            .map(|_| c.space().sample_uniform(&mut rng))
            .collect();
        for (q, lane) in qs.iter().zip(c.is_valid_lanes(&qs)) {
            let f64_valid = c.is_valid_f64(q);
            collisions += usize::from(!f64_valid);
            if lane != f64_valid {
                flips += 1;
                let sep = m.min_separation(q, c.environment());
                assert!(sep.abs() < 1e-5, "scene {scene}: flip at separation {sep}");
            }
        }
    }
    eprintln!("{flips} of 768 verdicts differ (all within 1e-5 m); {collisions} invalid");
    assert!(
        collisions > 100,
        "the scenes must collide often enough to test something"
    );
}
