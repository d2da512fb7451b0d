//! TMKit's blocks demos with the Panda (the Sussman anomaly, a 4-block tower reversed):
//! every result checked against outside truths — the plan replayed on the PDDL itself,
//! every trajectory re-sampled at four times the planner's resolution with the arm's f64
//! check and the held block's surface points against the boxes (code independent of
//! the planner's box test), grasp and placement poses by forward kinematics, and the
//! final stacks against the goal.

use glam::DVec3;
use piano_arm::Environment;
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

fn check(p: &ArmProblem, r: &TampResult<Q>) {
    assert_eq!(r.status, Status::Solved, "{}", r.story());
    // 1. the plan on the PDDL semantics
    let text: Vec<String> = r.steps.iter().map(|s| s.action.clone()).collect();
    let steps = piano_task::pddl::parse_plan(&text.join("\n"), "plan").unwrap();
    piano_task::validate_pddl(&p.domain, &p.problem, &steps).unwrap();
    // 2. every trajectory, re-sampled at 4x the resolution, in the world it moves in
    let model = p.ik.model().clone();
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
    // 4. the final stacks: every (on x y) of the goal is x resting right on top of y
    let fin = p.world(&state);
    let size = p.scene.block_size;
    let mut stacked = 0;
    for &g in &p.task.goal {
        let (pred, args) = &p.task.fact_atoms[g as usize];
        if pred == "on" {
            let at =
                |n: &String| fin.resting[p.blocks.iter().position(|b| b == n).unwrap()].unwrap();
            let d = at(&args[0]) - at(&args[1]);
            assert!(
                d.x.abs() < 1e-9 && d.y.abs() < 1e-9 && (d.z - size).abs() < 1e-9,
                "{pred} {args:?}"
            );
            stacked += 1;
        }
    }
    assert!(stacked >= 2);
}

#[test]
fn sussman_anomaly_with_the_panda() {
    let p = load("sussman.pddl");
    for planner in [TaskPlanner::Sat, TaskPlanner::Search] {
        let params = Params {
            planner,
            ..Params::default()
        };
        let r = solve_with(&p, &params).unwrap();
        check(&p, &r);
        assert_eq!(r.steps.len(), 6, "{}", r.story());
    }
}

#[test]
fn four_block_tower_reversed_with_the_panda() {
    let p = load("reverse-4.pddl");
    let r = solve_with(&p, &Params::default()).unwrap();
    check(&p, &r);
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
        let params = Params {
            planner: TaskPlanner::Search,
            ..Params::default()
        };
        let r = solve_with(&p, &params).unwrap();
        check(&p, &r);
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
