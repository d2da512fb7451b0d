//! The Panda on the small fixture copy of the MBM data (fixtures/arm/panda, see its
//! SOURCE.md): model, forward kinematics, validity and problems against VAMP's values.

mod common;

use common::{fixture, fixture_panda, floats, json};
use piano_arm::{ArmChecker, ArmModel, Environment, LaneEnvironment, LaneRobot, ProblemSet};

#[test]
#[allow(clippy::approx_constant)] // the URDF writes 3.1416, not π
fn panda_loads_from_urdf_and_srdf() {
    let m = fixture_panda();
    assert_eq!(m.dof(), 7);
    assert_eq!(m.spheres().len(), 59);
    let per_link: Vec<(String, usize)> = m
        .sphere_links()
        .iter()
        .map(|sl| (m.links()[sl.link].name.clone(), sl.spheres.len()))
        .collect();
    // The README's count: link0 1, link1..4 4 each, link5 12, link6 3, link7 5, hand 18,
    // fingers 2 each.
    let expected = [
        ("panda_link0", 1),
        ("panda_link1", 4),
        ("panda_link2", 4),
        ("panda_link3", 4),
        ("panda_link4", 4),
        ("panda_link5", 12),
        ("panda_link6", 3),
        ("panda_link7", 5),
        ("panda_hand", 18),
        ("panda_leftfinger", 2),
        ("panda_rightfinger", 2),
    ];
    assert_eq!(
        per_link,
        expected
            .iter()
            .map(|(n, k)| (n.to_string(), *k))
            .collect::<Vec<_>>()
    );
    // 21 checked pairs, as in VAMP's generated panda.hh and the README.
    assert_eq!(m.self_pairs().len(), 21);
    assert!(m.self_pair_names().contains(&("panda_link0", "panda_hand")));
    assert!(
        !m.self_pair_names()
            .contains(&("panda_link5", "panda_link6"))
    );
    // The URDF hard limits.
    let lim = [
        (-2.9671, 2.9671),
        (-1.8326, 1.8326),
        (-2.9671, 2.9671),
        (-3.1416, 0.0873),
        (-2.9671, 2.9671),
        (-0.0873, 3.8223),
        (-2.9671, 2.9671),
    ];
    for (i, (lo, hi)) in lim.iter().enumerate() {
        assert_eq!((m.lower()[i], m.upper()[i]), (*lo, *hi), "joint {i}");
    }
}

#[test]
fn scalar_and_lane_fk_match_vamp_fixtures() {
    let m = fixture_panda();
    let lanes = LaneRobot::new(&m);
    let fk = json(&fixture("panda/fk.json"));
    let cases = fk["fixtures"].as_array().unwrap();
    let qs: Vec<[f64; 7]> = cases
        .iter()
        .map(|c| floats(&c["q"]).try_into().unwrap())
        .collect();
    let block = piano_arm::lanes::block_of(&qs);
    let lane_centers = lanes.sphere_centers(&block);
    for (k, c) in cases.iter().enumerate() {
        let want: Vec<Vec<f64>> = c["spheres_world"]
            .as_array()
            .unwrap()
            .iter()
            .map(floats)
            .collect();
        let got = m.sphere_centers(&qs[k]);
        assert_eq!(got.len(), want.len());
        for (s, (g, w)) in got.iter().zip(&want).enumerate() {
            for i in 0..3 {
                assert!(
                    (g[i] - w[i]).abs() < 1e-5,
                    "case {k} sphere {s} axis {i}: f64 {} vs {}",
                    g[i],
                    w[i]
                );
                let lane = lane_centers[s][i].to_array()[k] as f64;
                assert!(
                    (lane - w[i]).abs() < 1e-5,
                    "case {k} sphere {s} axis {i}: f32 lanes {lane} vs {}",
                    w[i]
                );
            }
            assert_eq!(g[3], w[3]);
        }
    }
}

#[test]
fn validity_matches_vamp_on_fixture_configurations() {
    let m = fixture_panda();
    let fx = json(&fixture("panda/collision.json"));
    let mut checked = 0;
    for block in fx["fixtures"].as_array().unwrap() {
        let set = block["set"].as_str().unwrap();
        let problems = ProblemSet::load(&fixture(&format!("panda/{set}.json"))).unwrap();
        let p = problems
            .problems
            .iter()
            .find(|p| p.index as u64 == block["problem_index"].as_u64().unwrap())
            .unwrap();
        let env = problems.environment(p);
        let checker = ArmChecker::<7>::new(m.clone(), env.clone(), 32.0).unwrap();
        let cases = block["cases"].as_array().unwrap();
        let qs: Vec<[f64; 7]> = cases
            .iter()
            .map(|c| floats(&c["q"]).try_into().unwrap())
            .collect();
        let lanes = checker.is_valid_lanes(&qs);
        for (k, c) in cases.iter().enumerate() {
            let v = m.verdict(&qs[k], &env);
            assert_eq!(
                v.env_collision,
                c["env_collision"].as_bool().unwrap(),
                "{set} {k}"
            );
            assert_eq!(
                v.self_collision,
                c["self_collision"].as_bool().unwrap(),
                "{set} {k}"
            );
            let want = c["valid_vamp"].as_bool().unwrap();
            assert_eq!(v.is_valid(), want, "{set} case {k}");
            assert_eq!(
                checker.is_valid_f64(&qs[k]),
                want,
                "{set} case {k} (hierarchical)"
            );
            assert_eq!(lanes[k], want, "{set} case {k} (lanes)");
            checked += 1;
        }
    }
    assert_eq!(checked, 40);
}

#[test]
fn fixture_problems_validity_and_table_pick_41() {
    let m = fixture_panda();
    for (set, expect) in [
        ("bookshelf_small", vec![(1, true)]),
        ("box", vec![(1, true)]),
        ("table_pick", vec![(1, true), (41, false)]),
    ] {
        let ps = ProblemSet::load(&fixture(&format!("panda/{set}.json"))).unwrap();
        ps.check_robot(&m).unwrap();
        let got: Vec<(u32, bool)> = ps
            .problems
            .iter()
            .map(|p| {
                let checker = ArmChecker::<7>::new(m.clone(), ps.environment(p), 32.0).unwrap();
                let start = checker.is_valid_f64(&p.start().unwrap());
                let goal = p
                    .goals::<7>()
                    .unwrap()
                    .iter()
                    .any(|g| checker.is_valid_f64(g));
                assert_eq!(
                    p.valid,
                    start && goal,
                    "{set} #{} flag in the file",
                    p.index
                );
                (p.index, start && goal)
            })
            .collect();
        assert_eq!(got, expect, "{set}");
    }
}

/// The box set's cylinder is a box for VAMP; as a capsule its rounded cap would change
/// verdicts near the can's top. The rule follows the set name unless the file says.
#[test]
fn box_set_uses_the_box_rule() {
    let ps = ProblemSet::load(&fixture("panda/box.json")).unwrap();
    assert_eq!(ps.cylinder_rule(), piano_arm::CylinderRule::Box);
    let env = ps.environment(&ps.problems[0]);
    assert!(
        env.obstacles
            .iter()
            .all(|o| matches!(o, piano_arm::Obstacle::Cuboid { .. }))
    );
    let ps = ProblemSet::load(&fixture("panda/bookshelf_small.json")).unwrap();
    assert_eq!(ps.cylinder_rule(), piano_arm::CylinderRule::Capsule);
}

#[test]
fn lane_environment_matches_scalar_on_empty_scene() {
    // Without obstacles only self-collision remains; the fixture's self-colliding cases
    // must still be found.
    let m = fixture_panda();
    let lanes = LaneRobot::new(&m);
    let env = Environment::default();
    let lenv = LaneEnvironment::new(&env);
    let fx = json(&fixture("panda/collision.json"));
    let cases = fx["fixtures"][0]["cases"].as_array().unwrap();
    let qs: Vec<[f64; 7]> = cases
        .iter()
        .map(|c| floats(&c["q"]).try_into().unwrap())
        .collect();
    for chunk in qs.chunks(8) {
        let mask = lanes.collision_mask(&lenv, &piano_arm::lanes::block_of(chunk));
        for (l, q) in chunk.iter().enumerate() {
            assert_eq!(mask[l], m.verdict(q, &env).self_collision);
        }
    }
}

#[test]
fn model_from_texts_equals_model_from_files() {
    let urdf = std::fs::read_to_string(fixture("panda/panda_spherized.urdf")).unwrap();
    let srdf = std::fs::read_to_string(fixture("panda/panda.srdf")).unwrap();
    let a = ArmModel::from_texts((&urdf, "u"), (&urdf, "u"), Some((&srdf, "s"))).unwrap();
    let b = fixture_panda();
    let q = [0.3, -0.2, 0.1, -1.5, 0.4, 1.2, -0.6];
    assert_eq!(a.sphere_centers(&q), b.sphere_centers(&q));
    assert_eq!(a.self_pairs(), b.self_pairs());
}
