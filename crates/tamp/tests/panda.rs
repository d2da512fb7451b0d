//! TMKit's blocks demos with the Panda (the Sussman anomaly, a 4-block tower reversed):
//! every result checked against outside truths — the plan replayed on the PDDL itself,
//! every trajectory re-sampled at four times the planner's resolution with the arm's f64
//! check and the held block's surface points against the boxes (code independent of
//! the planner's box test), grasp and placement poses by forward kinematics, and the
//! final stacks against the goal.

use glam::DVec3;
use piano_arm::Environment;
use piano_cspace::validity::StateValidityChecker;
use piano_tamp::arm::{ArmProblem, Obb, Q, RESOLUTION};
use piano_tamp::{Params, Status, TampResult, TaskPlanner, solve_with};
use std::path::PathBuf;

fn dir() -> PathBuf {
    PathBuf::from(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../fixtures/tamp/panda"
    ))
}

fn load(problem: &str) -> ArmProblem {
    load_on(problem, "table.arm-tamp.json")
}

fn load_on(problem: &str, scene: &str) -> ArmProblem {
    ArmProblem::load(
        &dir().join("domain.pddl"),
        &dir().join(problem),
        &dir().join(scene),
    )
    .unwrap()
}

/// Whether point `x` lies inside box `b` deeper than `e`.
fn inside(b: &Obb, x: DVec3, e: f64) -> bool {
    let d = b.rotation.transpose() * (x - b.center);
    (0..3).all(|i| d[i].abs() < b.half[i] - e)
}

/// Points on the surface of box `b`: a 6 × 6 grid on every face.
fn surface(b: &Obb) -> Vec<DVec3> {
    let mut out = Vec::new();
    for axis in 0..3 {
        for sign in [-1.0, 1.0] {
            for i in 0..6 {
                for j in 0..6 {
                    let (u, v) = (i as f64 / 5.0 * 2.0 - 1.0, j as f64 / 5.0 * 2.0 - 1.0);
                    let mut l = DVec3::ZERO;
                    l[axis] = sign;
                    l[(axis + 1) % 3] = u;
                    l[(axis + 2) % 3] = v;
                    out.push(b.center + b.rotation * (l * b.half));
                }
            }
        }
    }
    out
}

/// The distance from `x` to box `b` (0 inside).
fn box_distance(b: &Obb, x: DVec3) -> f64 {
    let d = b.rotation.transpose() * (x - b.center);
    (d.abs() - b.half).max(DVec3::ZERO).length()
}

/// The arm's spheres that move relative to the grasping link (found numerically: a
/// sphere whose centre, in the grasping link's frame, differs between two
/// configurations). The others — the wrist flange, the hand, the fingers — are rigid
/// with the held block: their distance to it never changes, so they may touch it.
fn spheres_moving_past_the_hand(p: &ArmProblem) -> Vec<usize> {
    let model = p.ik.model();
    let local = |q: &Q| -> Vec<DVec3> {
        let pose = p.ik.pose(q);
        model
            .sphere_centers(q)
            .iter()
            .map(|[x, y, z, _]| {
                pose.rotation.transpose() * (DVec3::new(*x, *y, *z) - pose.translation)
            })
            .collect()
    };
    let a = local(&p.home);
    let mut other = p.home;
    for (j, v) in other.iter_mut().enumerate() {
        *v += 0.3 * if j % 2 == 0 { 1.0 } else { -1.0 };
    }
    let b = local(&other);
    (0..a.len())
        .filter(|&i| (a[i] - b[i]).length() > 1e-9)
        .collect()
}

/// Solves `p` with `planner` (the other parameters the defaults) and checks the result
/// with [`check`].
fn solve_checked(p: &ArmProblem, planner: TaskPlanner) -> TampResult<Q> {
    let params = Params {
        planner,
        ..Params::default()
    };
    let r = solve_with(p, &params).unwrap();
    check(p, &r);
    r
}

fn check(p: &ArmProblem, r: &TampResult<Q>) {
    assert_eq!(r.status, Status::Solved, "{}", r.story());
    // 1. the plan on the PDDL semantics
    let text: Vec<String> = r.steps.iter().map(|s| s.action.clone()).collect();
    let steps = piano_task::pddl::parse_plan(&text.join("\n"), "plan").unwrap();
    piano_task::validate_pddl(&p.domain, &p.problem, &steps).unwrap();
    // 2. every trajectory, re-sampled at 4x the resolution, in the world it moves in
    let model = p.ik.model().clone();
    let arm_spheres = spheres_moving_past_the_hand(p);
    let mut state = p.task.initial_state();
    let mut last: Option<Q> = Some(p.home);
    for st in &r.steps {
        let before = p.world(&state);
        let mut after = state.clone();
        p.task.apply(st.op, &mut after);
        let world_after = p.world(&after);
        if st.trajectory.is_empty() {
            state = after;
            continue;
        }
        assert_eq!(
            Some(st.trajectory[0]),
            last,
            "{}: starts where the last ended",
            st.action
        );
        let boxes: Vec<Obb> = p.obstacles(&before).into_iter().map(|(_, b)| b).collect();
        let env = Environment::new(boxes.iter().map(Obb::obstacle).collect());
        for w in st.trajectory.windows(2) {
            let n = ((0..7)
                .map(|j| (w[1][j] - w[0][j]).powi(2))
                .sum::<f64>()
                .sqrt()
                * RESOLUTION
                * 4.0)
                .ceil() as usize;
            for m in 0..=n.max(1) {
                let t = m as f64 / n.max(1) as f64;
                let q: Q = std::array::from_fn(|j| w[0][j] + (w[1][j] - w[0][j]) * t);
                assert!(model.within_limits(&q), "{}", st.action);
                assert!(
                    model.is_valid_scalar(&q, &env),
                    "{}: arm collides at t={t}",
                    st.action
                );
                if before.held.is_some() {
                    let h = p.held_box(&q);
                    // the arm's own links, except the hand and fingers that hold it
                    let spheres = model.sphere_centers(&q);
                    for &i in &arm_spheres {
                        let [x, y, z, r] = spheres[i];
                        assert!(
                            box_distance(&h, DVec3::new(x, y, z)) > r - 5e-4,
                            "{}: held block in the arm's sphere {i}",
                            st.action
                        );
                    }
                    for x in surface(&h) {
                        for b in &boxes {
                            assert!(!inside(b, x, 5e-4), "{}: held block in a box", st.action);
                        }
                    }
                    for b in &boxes {
                        for x in surface(b) {
                            assert!(
                                !inside(&h, x, 5e-4),
                                "{}: a box in the held block",
                                st.action
                            );
                        }
                    }
                }
            }
        }
        // 3. the last waypoint grasps (or places) the block at its pose, hand down
        let end = *st.trajectory.last().unwrap();
        let pose = p.ik.pose(&end);
        let name = st
            .action
            .trim_matches(['(', ')'])
            .split_whitespace()
            .nth(1)
            .unwrap();
        let block = p.blocks.iter().position(|b| b == name).unwrap();
        let centre = match before.held {
            Some(_) => world_after.resting[block].unwrap(),
            None => before.resting[block].unwrap(),
        };
        assert!((pose.translation - centre).length() < 1e-3, "{}", st.action);
        assert!(pose.rotation.z_axis.dot(-DVec3::Z) > 0.999, "{}", st.action);
        last = Some(end);
        state = after;
    }
    // 4. the final scene: every (on x y) of the goal is x resting right on top of y,
    // every (ontable x cell) x on the table top at the cell's point (from the scene
    // file), and no two resting blocks overlap
    let fin = p.world(&state);
    let size = p.scene.block_size;
    let at = |n: &String| fin.resting[p.blocks.iter().position(|b| b == n).unwrap()].unwrap();
    for &g in &p.task.goal {
        let (pred, args) = &p.task.fact_atoms[g as usize];
        match pred.as_str() {
            "on" => {
                let d = at(&args[0]) - at(&args[1]);
                assert!(
                    d.x.abs() < 1e-9 && d.y.abs() < 1e-9 && (d.z - size).abs() < 1e-9,
                    "{pred} {args:?}"
                );
            }
            "ontable" => {
                let cell = p.scene.cells[&args[1]];
                let c = at(&args[0]);
                let z = p.scene.table_top() + size / 2.0;
                assert!(
                    (c.x - cell[0]).abs() < 1e-9
                        && (c.y - cell[1]).abs() < 1e-9
                        && (c.z - z).abs() < 1e-9,
                    "{pred} {args:?}"
                );
            }
            other => panic!("a goal fact the test does not check: {other}"),
        }
    }
    let placed: Vec<Obb> = fin
        .resting
        .iter()
        .flatten()
        .map(|&c| p.block_box(c))
        .collect();
    for (i, a) in placed.iter().enumerate() {
        for b in &placed[i + 1..] {
            assert!(
                !a.overlaps(b, 1e-6),
                "two blocks overlap in the final scene"
            );
        }
    }
}

#[test]
fn sussman_anomaly_with_the_panda() {
    let p = load("sussman.pddl");
    for planner in [TaskPlanner::Sat, TaskPlanner::Search] {
        let r = solve_checked(&p, planner);
        assert_eq!(r.steps.len(), 6, "{}", r.story());
    }
}

#[test]
fn four_block_tower_reversed_with_the_panda() {
    let p = load("reverse-4.pddl");
    let r = solve_checked(&p, Params::default().planner);
    // Every block moves once at least: 4 picks and 4 places, d first to the table.
    assert!(r.steps.len() >= 8, "{}", r.story());
    let again = solve_with(&p, &Params::default()).unwrap();
    assert_eq!(
        again
            .steps
            .iter()
            .map(|s| &s.trajectory)
            .collect::<Vec<_>>(),
        r.steps.iter().map(|s| &s.trajectory).collect::<Vec<_>>(),
        "same files, same seed: same trajectories"
    );
}

#[test]
fn stacking_3_5_and_10_blocks() {
    for n in [3, 5, 10] {
        let p = load_on(&format!("stack-{n}.pddl"), "stack.arm-tamp.json");
        let r = solve_checked(&p, TaskPlanner::Search);
        // b_n can stay; every other block must be picked and stacked at least once
        // (GBFS does not promise the shortest plan), picks and places alternate.
        assert!(r.steps.len() >= 2 * (n - 1), "{}", r.story());
        assert_eq!(r.steps.len() % 2, 0);
    }
}

#[test]
fn a_scene_that_disagrees_with_the_pddl_names_the_field() {
    let scene = dir().join("table.arm-tamp.json");
    let text = std::fs::read_to_string(&scene)
        .unwrap()
        .replace("\"c1\": [0.45, 0.0], ", "");
    let s = piano_tamp::arm::ArmScene::parse(&text, "t.arm-tamp.json").unwrap();
    let urdf = PathBuf::from(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../fixtures/arm/panda/panda_spherized.urdf"
    ));
    let model = piano_arm::ArmModel::from_files(&urdf, &urdf, None).unwrap();
    let read = |f: &str| std::fs::read_to_string(dir().join(f)).unwrap();
    let e = ArmProblem::parse(
        (&read("domain.pddl"), "domain.pddl"),
        (&read("sussman.pddl"), "sussman.pddl"),
        s,
        model,
    )
    .err()
    .unwrap()
    .to_string();
    assert!(e.starts_with("t.arm-tamp.json: line "), "{e}");
    assert!(e.contains("cells") && e.contains("c1"), "{e}");
    let e = piano_tamp::arm::ArmScene::parse(&text.replace("0.05", "-1"), "t.json")
        .unwrap_err()
        .to_string();
    assert!(e.contains("block_size"), "{e}");
}

#[test]
fn the_held_block_is_checked_against_every_link_but_the_hand() {
    let p = load("sussman.pddl");
    // The default touch links are the end effector, the links rigid with the grasping
    // link: every sphere that moves past the hand is checked against the held block,
    // and the hand's and fingers' spheres (which hold it) are not.
    assert_eq!(
        &*p.held_spheres,
        spheres_moving_past_the_hand(&p).as_slice()
    );
    let model = p.ik.model();
    for sl in model.sphere_links() {
        let name = &model.links()[sl.link].name;
        if ["panda_hand", "panda_leftfinger", "panda_rightfinger"].contains(&name.as_str()) {
            assert!(
                sl.spheres.clone().all(|i| !p.held_spheres.contains(&i)),
                "{name}"
            );
        }
    }
    assert!(p.held_spheres.len() + 10 < model.spheres().len());
    // A block held with the wrist folded back into the forearm: the arm itself is in
    // the way even though nothing else is near. Joint 6 near its lower limit swings the
    // hand back along the forearm.
    let world = piano_tamp::arm::ArmWorld {
        resting: vec![None; p.blocks.len()],
        held: Some(0),
    };
    let empty = piano_tamp::arm::ArmWorld {
        resting: vec![None; p.blocks.len()],
        held: None,
    };
    let (holding, free) = (p.checker(&world), p.checker(&empty));
    let arm_spheres = spheres_moving_past_the_hand(&p);
    // Sweep joint 6 (the wrist) and 4 over their ranges; wherever the held block
    // overlaps an arm sphere by a clear margin (outside truth: the distance test
    // above), the checker must refuse the configuration, and where the block is clear
    // of everything it must accept what the empty-handed checker accepts.
    let (mut refused, mut overlapping) = (0, 0);
    for i in 0..=40 {
        for k in 0..=40 {
            let mut q = p.home;
            q[3] = model.lower()[3] + (model.upper()[3] - model.lower()[3]) * i as f64 / 40.0;
            q[5] = model.lower()[5] + (model.upper()[5] - model.lower()[5]) * k as f64 / 40.0;
            if !free.is_valid(&q) {
                continue;
            }
            let h = p.held_box(&q);
            let spheres = model.sphere_centers(&q);
            let hits = arm_spheres.iter().any(|&s| {
                let [x, y, z, r] = spheres[s];
                box_distance(&h, DVec3::new(x, y, z)) < r - 1e-3
            });
            let clear = arm_spheres.iter().all(|&s| {
                let [x, y, z, r] = spheres[s];
                box_distance(&h, DVec3::new(x, y, z)) > r + 1e-3
            });
            let near_table = h.overlaps(&p.table_box(), -1e-3);
            if hits {
                overlapping += 1;
                assert!(!holding.is_valid(&q), "{q:?}: block in the arm accepted");
                refused += 1;
            } else if clear && !near_table {
                assert!(holding.is_valid(&q), "{q:?}: a clear block refused");
            }
        }
    }
    assert!(
        overlapping > 0,
        "the sweep never folds the block into the arm"
    );
    assert_eq!(refused, overlapping);
}

#[test]
fn a_cluttered_spot_is_cleared_after_the_first_plan_fails() {
    // a must go to the spot; b and c stand 3.5 cm to either side of it. The first task
    // plan (pick a, put it down on the spot) cannot be refined: the placement puts a
    // into b and c. TMKit's default constraint forbids that placement in that state,
    // and the loop ends by moving b and c away first.
    let p = load_on("clutter.pddl", "clutter.arm-tamp.json");
    for planner in [TaskPlanner::Sat, TaskPlanner::Search] {
        let r = solve_checked(&p, planner);
        let story = r.story();
        assert!(r.motion_failures >= 1, "{story}");
        assert_eq!(r.constraints.len(), r.motion_failures, "{story}");
        assert!(r.task_plans > r.motion_failures, "{story}");
        let first_failure = story
            .lines()
            .find(|l| l.contains("Motion Planning Failed!"));
        assert!(
            first_failure.is_some_and(|l| l.contains("(put-down a spot)")),
            "{story}"
        );
        assert!(story.contains("constraint added: forbid (put-down a spot) in the state"));
        // b and c were both moved (a pick of each), a placed last
        for b in ["b", "c"] {
            assert!(
                r.steps
                    .iter()
                    .any(|s| s.action.starts_with(&format!("(pick-up {b} "))),
                "{story}"
            );
        }
        assert_eq!(r.steps.last().unwrap().action, "(put-down a spot)");
    }
}
