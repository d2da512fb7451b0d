//! The collision checker against answers computed independently: by hand for discs,
//! by exact polygon predicates for polygons and chains, by a triangle–triangle brute
//! force for meshes. Cases within a hair of contact (where rounding may decide either
//! way) are skipped, and the skipped fraction is bounded so the tests stay meaningful.

use piano_collision::robot::{ChainRobot, DiscRobot, MeshRobot, PointRobot, RigidPolygonRobot};
use piano_collision::{Shape2, Shape3, StateValidityChecker, TriangleMesh, World2, World3};
use piano_cspace::arm::PlanarArm;
use piano_cspace::{SE3Space, Se2, StateSpace, seeded_rng};
use piano_geom::{Polygon, Quat, Triangle3, Vec2, Vec3, triangles_intersect};
use proptest::prelude::*;
use rand::RngExt;
use std::sync::Arc;

/// Circles (centre, radius) and axis-aligned boxes (centre, half extents).
type DiscWorld = (Arc<World2>, Vec<(Vec2, f64)>, Vec<(Vec2, Vec2)>);

fn disc_world() -> DiscWorld {
    let circles = vec![(Vec2::new(2.0, 2.0), 1.0), (Vec2::new(6.0, 3.0), 0.5)];
    let boxes = vec![
        (Vec2::new(4.0, 7.0), Vec2::new(1.5, 0.5)),
        (Vec2::new(8.0, 8.0), Vec2::new(0.5, 1.0)),
    ];
    let mut shapes: Vec<Shape2> = circles
        .iter()
        .map(|&(c, r)| Shape2::Circle {
            center: c,
            radius: r,
        })
        .collect();
    shapes.extend(boxes.iter().map(|&(c, h)| Shape2::Box {
        center: c,
        half_extents: h,
        angle: 0.0,
    }));
    (Arc::new(World2::new(shapes).unwrap()), circles, boxes)
}

/// Distance from p to an axis-aligned box, by hand.
fn box_distance(p: Vec2, center: Vec2, half: Vec2) -> f64 {
    let d = (p - center).abs() - half;
    d.max(Vec2::ZERO).length() + d.x.max(d.y).min(0.0)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]

    #[test]
    fn disc_against_circles_and_boxes(x in 0f64..10.0, y in 0f64..10.0, r in 0.05f64..1.0) {
        let (world, circles, boxes) = disc_world();
        let p = Vec2::new(x, y);
        // Signed clearance by hand: the disc collides iff some gap is ≤ 0.
        let gap = circles.iter().map(|&(c, cr)| p.distance(c) - cr - r)
            .chain(boxes.iter().map(|&(c, h)| box_distance(p, c, h) - r))
            .fold(f64::INFINITY, f64::min);
        prop_assume!(gap.abs() > 1e-9);
        let robot = DiscRobot::new(world.clone(), r);
        prop_assert_eq!(robot.is_valid(&[x, y]), gap > 0.0, "gap {}", gap);
        let point = PointRobot::new(world);
        let inside = circles.iter().any(|&(c, cr)| p.distance(c) <= cr)
            || boxes.iter().any(|&(c, h)| box_distance(p, c, h) <= 0.0);
        prop_assert_eq!(point.is_valid(&[x, y]), !inside);
    }
}

fn l_shape() -> Polygon {
    Polygon::new(vec![
        Vec2::new(0.0, 0.0),
        Vec2::new(1.2, 0.0),
        Vec2::new(1.2, 0.3),
        Vec2::new(0.3, 0.3),
        Vec2::new(0.3, 1.0),
        Vec2::new(0.0, 1.0),
    ])
}

fn polygon_scene() -> Vec<Polygon> {
    vec![
        // A non-convex U and a rotated box and a triangle.
        Polygon::new(vec![
            Vec2::new(2.0, 2.0),
            Vec2::new(5.0, 2.0),
            Vec2::new(5.0, 5.0),
            Vec2::new(4.0, 5.0),
            Vec2::new(4.0, 3.0),
            Vec2::new(3.0, 3.0),
            Vec2::new(3.0, 5.0),
            Vec2::new(2.0, 5.0),
        ]),
        Shape2::Box {
            center: Vec2::new(7.5, 7.0),
            half_extents: Vec2::new(1.0, 0.4),
            angle: 0.6,
        }
        .to_polygon()
        .unwrap(),
        Polygon::new(vec![
            Vec2::new(1.0, 7.0),
            Vec2::new(3.0, 8.5),
            Vec2::new(0.5, 9.0),
        ]),
    ]
}

/// The smallest distance between the boundaries of two polygons (for skipping near-contact).
fn boundary_gap(a: &Polygon, b: &Polygon) -> f64 {
    a.edges()
        .flat_map(|e| b.edges().map(move |f| e.distance_to_segment(&f)))
        .fold(f64::INFINITY, f64::min)
}

#[test]
fn polygon_robot_matches_the_exact_edge_test() {
    let polys = polygon_scene();
    let world =
        Arc::new(World2::new(polys.iter().cloned().map(Shape2::Polygon).collect()).unwrap());
    let robot = RigidPolygonRobot::new(world, l_shape()).unwrap();
    let mut rng = seeded_rng(11);
    let (mut checked, mut colliding) = (0, 0);
    for _ in 0..5000 {
        let s = Se2::new(
            rng.random_range(0.0..10.0),
            rng.random_range(0.0..10.0),
            rng.random_range(-3.1..3.1),
        );
        let placed = robot.placed(&s);
        if polys.iter().any(|p| boundary_gap(&placed, p) < 1e-7)
            && !polys.iter().any(|p| placed.interiors_overlap(p))
        {
            continue; // grazing contact: either answer is defensible
        }
        let brute = polys.iter().any(|p| placed.intersects(p));
        assert_eq!(robot.is_valid(&s), !brute, "state {s:?}");
        checked += 1;
        colliding += brute as usize;
    }
    assert!(
        checked > 4500,
        "too many near-contact states skipped: {checked}"
    );
    assert!(
        colliding > 500 && colliding < checked - 500,
        "uninformative scene: {colliding}/{checked}"
    );
}

#[test]
fn chain_matches_the_exact_edge_test() {
    let polys = polygon_scene();
    let world =
        Arc::new(World2::new(polys.iter().cloned().map(Shape2::Polygon).collect()).unwrap());
    let arm = PlanarArm::new(Vec2::new(5.0, 0.5), vec![2.0, 1.5, 1.0]);
    let chain = ChainRobot::new(world, arm, 0.1, true).unwrap();
    let mut rng = seeded_rng(5);
    let mut checked = 0;
    for _ in 0..3000 {
        let q: [f64; 3] = std::array::from_fn(|_| rng.random_range(-3.1..3.1));
        let links = chain.link_polygons(&q);
        let grazing =
            |a: &Polygon, b: &Polygon| boundary_gap(a, b) < 1e-7 && !a.interiors_overlap(b);
        let near = links.iter().any(|l| polys.iter().any(|p| grazing(l, p)))
            || grazing(&links[0], &links[2]);
        if near {
            continue;
        }
        let hits_world = links.iter().any(|l| polys.iter().any(|p| l.intersects(p)));
        let self_hit = links[0].intersects(&links[2]);
        assert_eq!(chain.is_valid(&q), !(hits_world || self_hit), "q = {q:?}");
        checked += 1;
    }
    assert!(checked > 2500, "checked only {checked}");
}

fn cube(center: Vec3, half: f64) -> (Vec<Vec3>, Vec<[u32; 3]>) {
    let v: Vec<Vec3> = (0..8)
        .map(|i| {
            center
                + Vec3::new(
                    if i & 1 == 0 { -half } else { half },
                    if i & 2 == 0 { -half } else { half },
                    if i & 4 == 0 { -half } else { half },
                )
        })
        .collect();
    let t = vec![
        [0, 2, 1],
        [1, 2, 3],
        [4, 5, 6],
        [5, 7, 6],
        [0, 1, 4],
        [1, 5, 4],
        [2, 6, 3],
        [3, 6, 7],
        [0, 4, 2],
        [2, 4, 6],
        [1, 3, 5],
        [3, 7, 5],
    ];
    (v, t)
}

fn merge(parts: &[(Vec<Vec3>, Vec<[u32; 3]>)]) -> TriangleMesh {
    let mut vertices = Vec::new();
    let mut triangles = Vec::new();
    for (v, t) in parts {
        let base = vertices.len() as u32;
        vertices.extend_from_slice(v);
        triangles.extend(
            t.iter()
                .map(|tri| [tri[0] + base, tri[1] + base, tri[2] + base]),
        );
    }
    TriangleMesh::new(vertices, triangles).unwrap()
}

#[test]
fn mesh_robot_matches_triangle_brute_force() {
    let world_mesh = merge(&[
        cube(Vec3::new(0.0, 0.0, 0.0), 1.0),
        cube(Vec3::new(3.0, 1.0, 0.5), 0.7),
        {
            // A tetrahedron.
            (
                vec![
                    Vec3::new(-3.0, 2.0, 0.0),
                    Vec3::new(-1.5, 2.0, 0.0),
                    Vec3::new(-2.2, 3.5, 0.0),
                    Vec3::new(-2.2, 2.5, 1.5),
                ],
                vec![[0, 2, 1], [0, 1, 3], [1, 2, 3], [2, 0, 3]],
            )
        },
    ]);
    let robot_mesh = merge(&[
        cube(Vec3::ZERO, 0.4),
        (
            vec![
                Vec3::new(0.4, -0.1, -0.1),
                Vec3::new(1.2, 0.0, 0.0),
                Vec3::new(0.4, 0.1, 0.1),
            ],
            vec![[0, 1, 2]],
        ),
    ]);
    let world = Arc::new(World3::new(vec![Shape3::Mesh(Arc::new(world_mesh.clone()))]).unwrap());
    let robot = MeshRobot::new(world, Arc::new(robot_mesh.clone())).unwrap();
    let space = SE3Space::new([-4.0, -2.0, -2.0], [4.0, 4.0, 2.5]);
    let mut rng = seeded_rng(3);
    let (mut colliding, mut total) = (0, 0);
    for _ in 0..3000 {
        let s = space.sample_uniform(&mut rng);
        let pose = s.pose();
        let placed: Vec<Triangle3> = (0..robot_mesh.triangles.len())
            .map(|i| {
                let t = robot_mesh.triangle(i);
                Triangle3 {
                    vertices: t.vertices.map(|v| pose.transform_point(v)),
                }
            })
            .collect();
        let brute = placed.iter().any(|a| {
            (0..world_mesh.triangles.len()).any(|j| triangles_intersect(a, &world_mesh.triangle(j)))
        });
        assert_eq!(robot.is_valid(&s), !brute, "state {s:?}");
        colliding += brute as usize;
        total += 1;
    }
    assert!(
        colliding > 100 && colliding < total - 100,
        "uninformative: {colliding}/{total}"
    );
    // Planar placement uses the z = 0 plane and rotation about +z.
    let planar = MeshRobot::planar_pose(&Se2::new(1.0, 2.0, 0.5));
    assert!((planar.rotation.dot(Quat::from_rotation_z(0.5)).abs() - 1.0).abs() < 1e-12);
    assert_eq!(planar.translation, Vec3::new(1.0, 2.0, 0.0));
}
