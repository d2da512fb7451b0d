//! The Panda against the full MBM data in ../shared/benchmarks/mbm (VAMP's fixtures):
//! run with `cargo test -p piano-arm --test mbm_data -- --ignored`.

mod common;

use common::{floats, json, mbm_dir, mbm_panda};
use piano_arm::mbm::MBM_PANDA_SETS;
use piano_arm::{ArmChecker, ArmModel, ProblemSet, SphereModel};

#[test]
#[ignore = "needs ../shared/benchmarks/mbm"]
fn model_equals_panda_model_json() {
    let m = mbm_panda();
    let pm = json(&mbm_dir().join("panda/panda_model.json"));
    let arm: Vec<String> = pm["arm_joints"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_str().unwrap().to_string())
        .collect();
    assert_eq!(m.joint_names(), arm.as_slice());
    for j in pm["joints"].as_array().unwrap() {
        if let Some(lo) = j.get("lower") {
            let name = j["name"].as_str().unwrap();
            let i = m.joint_names().iter().position(|n| n == name).unwrap();
            assert_eq!(m.lower()[i], lo.as_f64().unwrap(), "{name}");
            assert_eq!(m.upper()[i], j["upper"].as_f64().unwrap(), "{name}");
        }
    }
    // Spheres per link in the same order, same values.
    let mut want = Vec::new();
    for l in pm["links"].as_array().unwrap() {
        for s in l["spheres"].as_array().unwrap() {
            want.push((l["name"].as_str().unwrap().to_string(), floats(s)));
        }
    }
    let mut got = Vec::new();
    for sl in m.sphere_links() {
        for &(c, r) in &m.spheres()[sl.spheres.clone()] {
            got.push((m.links()[sl.link].name.clone(), vec![c.x, c.y, c.z, r]));
        }
    }
    assert_eq!(got, want);
    let mut pairs: Vec<(String, String)> = m
        .self_pair_names()
        .into_iter()
        .map(|(a, b)| (a.to_string(), b.to_string()))
        .collect();
    let mut want_pairs: Vec<(String, String)> = pm["self_collision_pairs"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| {
            (
                p[0].as_str().unwrap().to_string(),
                p[1].as_str().unwrap().to_string(),
            )
        })
        .collect();
    pairs.sort();
    want_pairs.sort();
    assert_eq!(pairs, want_pairs);
}

/// The spherised URDF alone (kinematics and spheres from one file) gives the same arm
/// as kinematics from the mesh URDF plus spheres from the spherised one.
#[test]
#[ignore = "needs ../shared/benchmarks/mbm"]
fn mesh_urdf_and_spherised_urdf_have_the_same_kinematics() {
    let raw = mbm_dir().join("panda/raw");
    let a = mbm_panda();
    let s = raw.join("panda_spherized.urdf");
    let b = ArmModel::from_files(&s, &s, Some(&raw.join("panda.srdf"))).unwrap();
    // The mesh URDF's collision geometry is not spheres: it is no sphere model.
    assert!(matches!(
        SphereModel::from_urdf_file(&raw.join("panda.urdf")),
        Err(piano_arm::ArmError::NotASphere { .. })
    ));
    for q in [[0.1, 0.2, -0.3, -1.0, 0.5, 1.5, -0.2], [0.0; 7]] {
        let (ca, cb) = (a.sphere_centers(&q), b.sphere_centers(&q));
        for (x, y) in ca.iter().zip(&cb) {
            for i in 0..4 {
                assert!((x[i] - y[i]).abs() < 1e-12);
            }
        }
    }
}

#[test]
#[ignore = "needs ../shared/benchmarks/mbm"]
fn fk_equals_all_fixtures() {
    let m = mbm_panda();
    let lanes = piano_arm::LaneRobot::new(&m);
    let fk = json(&mbm_dir().join("panda/fk_fixtures.json"));
    let cases = fk["fixtures"].as_array().unwrap();
    assert_eq!(cases.len(), 10);
    let qs: Vec<[f64; 7]> = cases
        .iter()
        .map(|c| floats(&c["q"]).try_into().unwrap())
        .collect();
    let mut worst = (0.0f64, 0.0f64);
    for chunk in (0..qs.len()).collect::<Vec<_>>().chunks(8) {
        let group: Vec<[f64; 7]> = chunk.iter().map(|&k| qs[k]).collect();
        let lane = lanes.sphere_centers(&piano_arm::lanes::block_of(&group));
        for (l, &k) in chunk.iter().enumerate() {
            let want = cases[k]["spheres_world"].as_array().unwrap();
            let got = m.sphere_centers(&qs[k]);
            assert_eq!(got.len(), 59);
            for (s, w) in want.iter().enumerate() {
                let w = floats(w);
                for i in 0..3 {
                    let e64 = (got[s][i] - w[i]).abs();
                    let e32 = (lane[s][i].to_array()[l] as f64 - w[i]).abs();
                    worst = (worst.0.max(e64), worst.1.max(e32));
                    assert!(e64 < 1e-5 && e32 < 1e-5, "fixture {k} sphere {s}");
                }
                assert_eq!(got[s][3], w[3]);
            }
        }
    }
    eprintln!(
        "worst |FK − fixture|: f64 {:.2e} m, f32 lanes {:.2e} m",
        worst.0, worst.1
    );
}

#[test]
#[ignore = "needs ../shared/benchmarks/mbm"]
fn validity_equals_all_1400_collision_fixtures() {
    let m = mbm_panda();
    let fx = json(&mbm_dir().join("panda/collision_fixtures.json"));
    let mut n = 0;
    for block in fx["fixtures"].as_array().unwrap() {
        let set = block["set"].as_str().unwrap();
        let ps = ProblemSet::load(&mbm_dir().join(format!("panda/problems/{set}.json"))).unwrap();
        let p = ps
            .problems
            .iter()
            .find(|p| p.index as u64 == block["problem_index"].as_u64().unwrap())
            .unwrap();
        let env = ps.environment(p);
        let checker = ArmChecker::<7>::new(m.clone(), env.clone(), 32.0).unwrap();
        let cases = block["cases"].as_array().unwrap();
        let qs: Vec<[f64; 7]> = cases
            .iter()
            .map(|c| floats(&c["q"]).try_into().unwrap())
            .collect();
        let lanes = checker.is_valid_lanes(&qs);
        for (k, c) in cases.iter().enumerate() {
            let want = c["valid_vamp"].as_bool().unwrap();
            let v = m.verdict(&qs[k], &env);
            assert_eq!(v.is_valid(), want, "{set} case {k}");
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
            assert_eq!(checker.is_valid_f64(&qs[k]), want, "{set} case {k}");
            assert_eq!(lanes[k], want, "{set} case {k} (lanes)");
            n += 1;
        }
    }
    assert_eq!(n, 1400);
}

#[test]
#[ignore = "needs ../shared/benchmarks/mbm"]
fn the_699_valid_problems_are_valid_and_table_pick_41_is_not() {
    let m = mbm_panda();
    let mut valid = 0;
    let mut invalid = Vec::new();
    for set in MBM_PANDA_SETS {
        let ps = ProblemSet::load(&mbm_dir().join(format!("panda/problems/{set}.json"))).unwrap();
        ps.check_robot(&m).unwrap();
        assert_eq!(ps.problems.len(), 100);
        for p in &ps.problems {
            let c = ArmChecker::<7>::new(m.clone(), ps.environment(p), 32.0).unwrap();
            let ok = c.is_valid_f64(&p.start().unwrap())
                && p.goals::<7>().unwrap().iter().any(|g| c.is_valid_f64(g));
            assert_eq!(ok, p.valid, "{set} #{}", p.index);
            if ok {
                valid += 1;
            } else {
                invalid.push((set, p.index));
            }
        }
    }
    assert_eq!(valid, 699);
    assert_eq!(invalid, vec![("table_pick", 41)]);
}

/// RRT-Connect through the checker on the first 3 valid problems of every set: solved,
/// and every path valid when re-checked in f64 at the planner's resolution.
#[test]
#[ignore = "needs ../shared/benchmarks/mbm"]
fn rrt_connect_paths_recheck_valid_in_f64() {
    use piano_sampling::{Planner, RrtConnect, Termination};
    let m = std::sync::Arc::new(mbm_panda());
    for set in MBM_PANDA_SETS {
        let ps = ProblemSet::load(&mbm_dir().join(format!("panda/problems/{set}.json"))).unwrap();
        for p in ps.problems.iter().filter(|p| p.valid).take(3) {
            let c = std::sync::Arc::new(
                ArmChecker::<7>::new(m.clone(), ps.environment(p), 32.0).unwrap(),
            );
            let problem = p
                .planning_problem(std::sync::Arc::new(c.clone().space_information()))
                .unwrap();
            let out = RrtConnect::new(Default::default()).solve(
                &problem,
                &mut Termination::iterations(200_000),
                &mut piano_cspace::seeded_rng(p.index as u64),
            );
            let path = out
                .path
                .unwrap_or_else(|| panic!("{set} #{} unsolved", p.index));
            assert!(c.check_path_f64(&path, 32.0), "{set} #{}", p.index);
        }
    }
}
