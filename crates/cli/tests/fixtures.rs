//! Every scene fixture is solved by `piano plan`'s planners, the same way for the same
//! seed, and every returned path is re-checked at ten times the motion resolution by a
//! checker written independently of parry: exact polygon predicates in the plane, hand
//! formulas for spheres, and a triangle–triangle brute force for meshes.

use piano_cli::planners::make_planner;
use piano_collision::scene::{Robot, Scene, SpaceKind, Workspace};
use piano_collision::{Shape2, Shape3};
use piano_cspace::problem::{PlanningProblem, ProblemVisitor};
use piano_cspace::validity::SpaceInformation;
use piano_cspace::{Real, StateSpace, seeded_rng};
use piano_geom::{
    PointLocation, Polygon, Triangle3, Vec2, Vec3, point_segment_distance3, triangles_intersect,
};
use piano_sampling::Termination;
use std::path::{Path, PathBuf};
use std::sync::Arc;

fn fixtures() -> Vec<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/scenes");
    let mut v: Vec<PathBuf> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.to_string_lossy().ends_with(".scene.json"))
        .collect();
    v.sort();
    assert!(
        v.len() >= 8,
        "expected the scene fixtures in {}",
        dir.display()
    );
    v
}

// ---------- the independent checker ----------

fn circle_hits_polygon(c: Vec2, r: Real, p: &Polygon) -> bool {
    p.locate(c) != PointLocation::Outside || p.boundary_distance(c) <= r
}

/// The robot's placed outline(s) and disc(s) at coordinates `q`.
fn planar_robot(scene: &Scene, q: &[Real]) -> (Vec<Polygon>, Vec<(Vec2, Real)>) {
    match scene.robot() {
        Robot::Point(_) => (vec![], vec![(Vec2::new(q[0], q[1]), 0.0)]),
        Robot::Disc(d) => (vec![], vec![(Vec2::new(q[0], q[1]), d.radius)]),
        Robot::Polygon(p) => (
            vec![p.placed(&piano_cspace::Se2::new(q[0], q[1], q[2]))],
            vec![],
        ),
        Robot::Chain(c) => (c.link_polygons(q), vec![]),
        _ => unreachable!(),
    }
}

fn planar_valid(scene: &Scene, q: &[Real]) -> bool {
    let Workspace::Planar(world) = scene.workspace() else {
        unreachable!()
    };
    let (polys, discs) = planar_robot(scene, q);
    for o in world.obstacles() {
        match &o.shape {
            Shape2::Circle { center, radius } => {
                if discs
                    .iter()
                    .any(|&(c, r)| c.distance(*center) <= r + radius)
                {
                    return false;
                }
                if polys
                    .iter()
                    .any(|p| circle_hits_polygon(*center, *radius, p))
                {
                    return false;
                }
            }
            other => {
                let ob = other.to_polygon().unwrap();
                if discs.iter().any(|&(c, r)| circle_hits_polygon(c, r, &ob)) {
                    return false;
                }
                if polys.iter().any(|p| p.intersects(&ob)) {
                    return false;
                }
            }
        }
    }
    if let Robot::Chain(c) = scene.robot()
        && c.self_collision
    {
        for i in 0..polys.len() {
            for j in (i + 2)..polys.len() {
                if polys[i].intersects(&polys[j]) {
                    return false;
                }
            }
        }
    }
    true
}

fn point_triangle_distance(p: Vec3, t: &Triangle3) -> Real {
    let [a, b, c] = t.vertices;
    let n = (b - a).cross(c - a);
    let inside = n.dot((b - a).cross(p - a)) >= 0.0
        && n.dot((c - b).cross(p - b)) >= 0.0
        && n.dot((a - c).cross(p - c)) >= 0.0;
    if inside && n.length_squared() > 0.0 {
        return (p - a).dot(n).abs() / n.length();
    }
    point_segment_distance3(p, a, b)
        .min(point_segment_distance3(p, b, c))
        .min(point_segment_distance3(p, c, a))
}

fn sphere_valid(scene: &Scene, q: &[Real], radius: Real) -> bool {
    let Workspace::Spatial(world) = scene.workspace() else {
        unreachable!()
    };
    let p = Vec3::new(q[0], q[1], q[2]);
    world.obstacles().iter().all(|o| match &o.shape {
        Shape3::Cuboid {
            center,
            half_extents,
            rotation,
        } => {
            let local = rotation.inverse() * (p - *center);
            let d = (local.abs() - *half_extents).max(Vec3::ZERO).length();
            d > radius
        }
        Shape3::Sphere { center, radius: r } => p.distance(*center) > radius + r,
        Shape3::Capsule { a, b, radius: r } => point_segment_distance3(p, *a, *b) > radius + r,
        Shape3::Cylinder {
            center,
            half_height,
            radius: r,
            rotation,
        } => {
            let local = rotation.inverse() * (p - *center);
            let radial = (Vec2::new(local.x, local.y).length() - r).max(0.0);
            let axial = (local.z.abs() - half_height).max(0.0);
            Vec2::new(radial, axial).length() > radius
        }
        Shape3::Mesh(m) => {
            (0..m.triangles.len()).all(|i| point_triangle_distance(p, &m.triangle(i)) > radius)
        }
    })
}

fn mesh_valid(scene: &Scene, pose: piano_geom::Pose3) -> bool {
    let (Workspace::Spatial(world), Robot::Mesh(robot)) = (scene.workspace(), scene.robot()) else {
        unreachable!()
    };
    let placed: Vec<Triangle3> = (0..robot.mesh.triangles.len())
        .map(|i| Triangle3 {
            vertices: robot
                .mesh
                .triangle(i)
                .vertices
                .map(|v| pose.transform_point(v)),
        })
        .collect();
    world.obstacles().iter().all(|o| match &o.shape {
        Shape3::Mesh(m) => {
            let world_tris: Vec<Triangle3> =
                (0..m.triangles.len()).map(|i| m.triangle(i)).collect();
            !placed
                .iter()
                .any(|a| world_tris.iter().any(|b| triangles_intersect(a, b)))
        }
        other => panic!("the independent mesh checker covers mesh worlds only, got {other:?}"),
    })
}

fn independent_valid(scene: &Scene, q: &[Real]) -> bool {
    match (scene.kind(), scene.robot()) {
        (SpaceKind::R2 | SpaceKind::Rn | SpaceKind::Tn, _)
        | (SpaceKind::SE2, Robot::Polygon(_)) => planar_valid(scene, q),
        (SpaceKind::R3, Robot::Sphere(s)) => sphere_valid(scene, q, s.radius),
        (SpaceKind::SE2, Robot::Mesh(_)) => mesh_valid(
            scene,
            piano_collision::robot::MeshRobot::planar_pose(&piano_cspace::Se2::new(
                q[0], q[1], q[2],
            )),
        ),
        (SpaceKind::SE3, Robot::Mesh(_)) => {
            let s = piano_cspace::Se3::new(
                Vec3::new(q[0], q[1], q[2]),
                piano_geom::Quat::from_xyzw(q[3], q[4], q[5], q[6]),
            );
            mesh_valid(scene, s.pose())
        }
        _ => unreachable!(),
    }
}

// ---------- planning and re-checking ----------

/// Plans twice with the same seed (same path expected) and re-checks the path at 10×
/// finer resolution with the independent checker.
fn plan_and_recheck<S: StateSpace + Clone + 'static>(scene: &Scene, problem: PlanningProblem<S>) {
    let run = || {
        let mut planner = make_planner::<S>("rrt-connect", &[]).unwrap();
        let outcome = planner.solve(
            &problem,
            &mut Termination::iterations(200_000),
            &mut seeded_rng(7),
        );
        assert!(
            outcome.status.is_exact(),
            "{}: {:?}",
            scene.name(),
            outcome.status
        );
        outcome.path.unwrap()
    };
    let path = run();
    let again = run();
    assert_eq!(
        path,
        again,
        "{}: the same seed gave a different path",
        scene.name()
    );
    assert_eq!(path.first(), Some(&problem.start));
    assert!(
        problem
            .goal
            .is_satisfied(problem.space(), path.last().unwrap()),
        "{}: the path misses the goal",
        scene.name()
    );
    let space = problem.space().clone();
    let scene_for_check = scene.clone();
    let space_for_check = space.clone();
    let checker =
        move |s: &S::State| independent_valid(&scene_for_check, &space_for_check.coordinates(s));
    let fine =
        SpaceInformation::with_resolution(space, Arc::new(checker), problem.si.resolution() / 10.0);
    assert!(
        fine.check_path(&path),
        "{}: the path fails the independent check at 10x resolution",
        scene.name()
    );
    assert!(
        fine.counts().state_checks as usize > path.len(),
        "the re-check checked nothing"
    );
}

#[test]
fn every_fixture_is_solved_reproducibly_and_rechecked_independently() {
    for file in fixtures() {
        let scene = Scene::load(&file).unwrap_or_else(|e| panic!("{e}"));
        let problem = scene.problem().unwrap_or_else(|e| panic!("{e}"));
        problem.visit(Recheck(&scene));
    }
}

/// [`plan_and_recheck`] on a scene's problem, whatever its space.
struct Recheck<'a>(&'a Scene);

impl ProblemVisitor for Recheck<'_> {
    type Output = ();
    fn visit<S: StateSpace + Clone + 'static>(self, problem: PlanningProblem<S>) {
        plan_and_recheck(self.0, problem);
    }
}

/// The independent checker itself must reject colliding states (it must be able to fail).
#[test]
fn independent_checker_rejects_collisions() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/scenes");
    let narrow = Scene::load(&dir.join("narrow_passage.scene.json")).unwrap();
    assert!(independent_valid(&narrow, &[1.0, 5.0]));
    assert!(!independent_valid(&narrow, &[5.0, 2.0]));
    let window = Scene::load(&dir.join("window_se3.scene.json")).unwrap();
    assert!(!independent_valid(
        &window,
        &[0.0, 2.0, 0.0, 0.0, 0.0, 0.0, 1.0]
    ));
    assert!(independent_valid(&window, window.start()));
    let cage = Scene::load(&dir.join("sphere_cage.scene.json")).unwrap();
    assert!(!independent_valid(&cage, &[0.55, 1.5, 1.0]));
    assert!(!independent_valid(&cage, &[4.5, 1.5, 2.0]));
}
