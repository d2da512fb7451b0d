//! The bug algorithms on the fixture worlds (fixtures/bug/*.scene.json, read here with a
//! minimal reader so that this crate stays independent of the scene loader): goals
//! reached on legal traces, the path-length bounds of Bug1 and Bug2, Bug0's trap, and
//! unreachable goals reported.

use piano_bug::{Algorithm, BugParams, EventKind, FollowSide, Run, Status, World, simulate};
use piano_geom::{Polygon, Segment2, Vec2, pose2};
use std::path::Path;

fn load(name: &str) -> (World, Vec2, Vec2) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../fixtures/bug")
        .join(name);
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    let pt = |p: &serde_json::Value| Vec2::new(p[0].as_f64().unwrap(), p[1].as_f64().unwrap());
    let mut polys = Vec::new();
    for o in v["obstacles"].as_array().unwrap() {
        match o["type"].as_str().unwrap() {
            "polygon" => polys.push(Polygon::new(
                o["vertices"].as_array().unwrap().iter().map(pt).collect(),
            )),
            "box" => {
                let c = pt(&o["center"]);
                let s = pt(&o["size"]) * 0.5;
                let pose = pose2(c.x, c.y, o["angle"].as_f64().unwrap_or(0.0));
                polys.push(Polygon::new(
                    [(-s.x, -s.y), (s.x, -s.y), (s.x, s.y), (-s.x, s.y)]
                        .iter()
                        .map(|&(x, y)| pose.transform_point(Vec2::new(x, y)))
                        .collect(),
                ));
            }
            other => panic!("unexpected obstacle type {other}"),
        }
    }
    (World::new(polys).unwrap(), pt(&v["start"]), pt(&v["goal"]))
}

/// Every piece of the trace stays out of every obstacle's interior: no point of it (21
/// samples per piece) lies deeper than 1e-7 inside an obstacle (points on a boundary may
/// round to either side).
fn assert_legal(world: &World, run: &Run) {
    for w in run.trace.windows(2) {
        for k in 0..=20 {
            let q = w[0] + (w[1] - w[0]) * (k as f64 / 20.0);
            if let Some(o) = world.inside(q) {
                let depth = world.obstacles()[o].boundary_distance(q);
                assert!(
                    depth < 1e-7,
                    "{:?}: {q:?} lies {depth} deep inside obstacle {o} ({:?} -> {:?})",
                    run.algorithm,
                    w[0],
                    w[1]
                );
            }
        }
    }
    let len: f64 = run.trace.windows(2).map(|w| w[0].distance(w[1])).sum();
    assert!((len - run.length).abs() < 1e-9);
}

/// Crossings of the m-line with each obstacle boundary.
fn crossings(world: &World, s: Vec2, g: Vec2) -> Vec<usize> {
    let m = Segment2::new(s, g);
    world
        .obstacles()
        .iter()
        .map(|p| p.edges().filter(|e| e.intersects(&m)).count())
        .collect()
}

const ALL: [Algorithm; 4] = [
    Algorithm::Bug0,
    Algorithm::Bug1,
    Algorithm::Bug2,
    Algorithm::TangentBug,
];

#[test]
fn bug0_is_trapped_where_bug1_and_bug2_are_not() {
    let (world, s, g) = load("bug0_trap.scene.json");
    let p = BugParams::default();
    let b0 = simulate(&world, s, g, Algorithm::Bug0, &p).unwrap();
    assert_eq!(b0.status, Status::LoopDetected);
    assert_legal(&world, &b0);
    for a in [Algorithm::Bug1, Algorithm::Bug2, Algorithm::TangentBug] {
        let r = simulate(&world, s, g, a, &p).unwrap();
        assert_eq!(r.status, Status::Reached, "{a:?}");
        assert_legal(&world, &r);
        assert!(r.trace.last().unwrap().distance(g) < 1e-9);
    }
}

#[test]
fn bounds_hold_on_every_fixture_and_both_sides() {
    for name in [
        "bug0_trap.scene.json",
        "bug_field.scene.json",
        "bug_spiral.scene.json",
    ] {
        let (world, s, g) = load(name);
        let d = s.distance(g);
        let perims: Vec<f64> = world.obstacles().iter().map(|p| p.perimeter()).collect();
        let n = crossings(&world, s, g);
        let bug1_bound = d + 1.5 * perims.iter().sum::<f64>();
        let bug2_bound = d + 0.5
            * n.iter()
                .zip(&perims)
                .map(|(&k, p)| k as f64 * p)
                .sum::<f64>();
        for side in [FollowSide::Right, FollowSide::Left] {
            let p = BugParams {
                side,
                ..BugParams::default()
            };
            let b1 = simulate(&world, s, g, Algorithm::Bug1, &p).unwrap();
            let b2 = simulate(&world, s, g, Algorithm::Bug2, &p).unwrap();
            let tb = simulate(&world, s, g, Algorithm::TangentBug, &p).unwrap();
            for r in [&b1, &b2, &tb] {
                assert_eq!(
                    r.status,
                    Status::Reached,
                    "{name} {side:?} {:?}",
                    r.algorithm
                );
                assert_legal(&world, r);
                assert!(r.length >= d - 1e-9);
            }
            assert!(
                b1.length <= bug1_bound + 1e-9,
                "{name}: Bug1 {} > {bug1_bound}",
                b1.length
            );
            assert!(
                b2.length <= bug2_bound + 1e-9,
                "{name}: Bug2 {} > {bug2_bound}",
                b2.length
            );
            // Bug1 tours each obstacle it meets: at least one full perimeter per hit.
            let hits = b1
                .events
                .iter()
                .filter(|e| matches!(e.kind, EventKind::Hit { .. }))
                .count();
            assert!(hits >= 1);
        }
    }
}

#[test]
fn goal_inside_an_obstacle_is_unreachable() {
    let (world, s, _) = load("bug_field.scene.json");
    let g = Vec2::new(4.0, 5.5); // the centre of the first box
    for a in ALL {
        let r = simulate(&world, s, g, a, &BugParams::default()).unwrap();
        let want = if a == Algorithm::Bug0 {
            Status::LoopDetected
        } else {
            Status::Unreachable
        };
        assert_eq!(r.status, want, "{a:?}");
        assert_legal(&world, &r);
    }
    let (world, s, _) = load("bug_spiral.scene.json");
    let g = Vec2::new(2.5, 5.0); // inside the G's left wall
    for a in [Algorithm::Bug1, Algorithm::Bug2, Algorithm::TangentBug] {
        assert_eq!(
            simulate(&world, s, g, a, &BugParams::default())
                .unwrap()
                .status,
            Status::Unreachable,
            "{a:?}"
        );
    }
}

#[test]
fn bad_input_is_an_error() {
    let (world, _, g) = load("bug_field.scene.json");
    assert!(
        simulate(
            &world,
            Vec2::new(4.0, 5.0),
            g,
            Algorithm::Bug2,
            &BugParams::default()
        )
        .is_err()
    );
    let p = BugParams {
        step: 0.0,
        ..BugParams::default()
    };
    assert!(simulate(&world, Vec2::ZERO, g, Algorithm::TangentBug, &p).is_err());
    let a = Polygon::rectangle(Vec2::ZERO, Vec2::ONE);
    let b = Polygon::rectangle(Vec2::new(1.0, 0.0), Vec2::new(2.0, 1.0));
    assert!(World::new(vec![a, b]).is_err());
}

#[test]
fn tangent_bug_is_shorter_than_bug1_here() {
    let (world, s, g) = load("bug_field.scene.json");
    let p = BugParams::default();
    let b1 = simulate(&world, s, g, Algorithm::Bug1, &p).unwrap();
    let tb = simulate(&world, s, g, Algorithm::TangentBug, &p).unwrap();
    assert!(
        tb.length < b1.length,
        "TangentBug {} vs Bug1 {}",
        tb.length,
        b1.length
    );
}

#[test]
fn coordinates_beyond_the_range_are_errors() {
    // Issue 11: a start at [1e308, 1e308] was "reached after inf" with exit 0.
    let (world, s, g) = load("bug_field.scene.json");
    for algo in [
        Algorithm::Bug0,
        Algorithm::Bug1,
        Algorithm::Bug2,
        Algorithm::TangentBug,
    ] {
        let far = Vec2::new(1e308, 1e308);
        let e = simulate(&world, far, g, algo, &BugParams::default()).unwrap_err();
        assert_eq!(
            e.to_string(),
            "start x = 1e308 is outside the coordinate range |c| <= 1e6"
        );
        let e = simulate(
            &world,
            s,
            Vec2::new(0.0, f64::NAN),
            algo,
            &BugParams::default(),
        );
        assert!(e.unwrap_err().to_string().starts_with("goal y = NaN"));
    }
    let huge = Polygon::rectangle(Vec2::new(0.0, 0.0), Vec2::new(1.0, 2e6));
    let e = World::new(vec![huge]).unwrap_err().to_string();
    assert!(
        e.starts_with("obstacle 0 vertex") && e.contains("2000000.0"),
        "{e}"
    );
}

#[test]
fn tangent_bug_step_is_bounded() {
    // Issue 11: --step 1e-9 was accepted and ran for ever.
    let (world, s, g) = load("bug_field.scene.json");
    let p = BugParams {
        step: 1e-9,
        ..BugParams::default()
    };
    let e = simulate(&world, s, g, Algorithm::TangentBug, &p)
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("too small for this world") && e.contains("at least"),
        "{e}"
    );
    // The step the message asks for works; the contact algorithms ignore the step.
    let ok = BugParams {
        step: 1e-3,
        ..BugParams::default()
    };
    assert_eq!(
        simulate(&world, s, g, Algorithm::TangentBug, &ok)
            .unwrap()
            .status,
        Status::Reached
    );
    assert!(simulate(&world, s, g, Algorithm::Bug2, &p).is_ok());
    for step in [f64::INFINITY, 2e6, -1.0, f64::NAN] {
        let p = BugParams {
            step,
            ..BugParams::default()
        };
        assert!(
            simulate(&world, s, g, Algorithm::Bug1, &p).is_err(),
            "{step}"
        );
    }
    let p = BugParams {
        max_length: Some(f64::INFINITY),
        ..BugParams::default()
    };
    assert!(simulate(&world, s, g, Algorithm::Bug1, &p).is_err());
}
