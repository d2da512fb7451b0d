//! Robots other than the Panda, and bad input: a UR5 against its DH kinematics, a
//! tree-shaped robot against an independent composition of its joints, and every error
//! naming its file and line or field.

mod common;

use common::{fixture, fixture_panda};
use glam::{DAffine3, DQuat, DVec3, EulerRot};
use piano_arm::{
    ArmChecker, ArmError, ArmModel, DisabledPairs, Environment, LaneRobot, ProblemSet, Robot,
    SphereModel,
};
use proptest::prelude::*;

fn ur5() -> ArmModel {
    let f = fixture("robots/ur5_dh.urdf");
    ArmModel::from_files(&f, &f, None).unwrap()
}

/// Universal Robots' DH table for the UR5: (d, a, α).
const UR5_DH: [(f64, f64, f64); 6] = [
    (0.089159, 0.0, std::f64::consts::FRAC_PI_2),
    (0.0, -0.425, 0.0),
    (0.0, -0.39225, 0.0),
    (0.10915, 0.0, std::f64::consts::FRAC_PI_2),
    (0.09465, 0.0, -std::f64::consts::FRAC_PI_2),
    (0.0823, 0.0, 0.0),
];

/// Standard DH: T_i = Rz(θ_i) Tz(d_i) Tx(a_i) Rx(α_i). Returns the frame of each link
/// (after Rz(θ_i), before the rest of T_i) and the tool frame (after T_6).
fn ur5_dh_frames(q: &[f64; 6]) -> (Vec<DAffine3>, DAffine3) {
    let mut t = DAffine3::IDENTITY;
    let mut frames = Vec::new();
    for (i, &(d, a, alpha)) in UR5_DH.iter().enumerate() {
        t *= DAffine3::from_rotation_z(q[i]);
        frames.push(t);
        t = t
            * DAffine3::from_translation(DVec3::new(a, 0.0, d))
            * DAffine3::from_rotation_x(alpha);
    }
    (frames, t)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn ur5_urdf_fk_equals_its_dh_product(q in proptest::array::uniform6(-3.1f64..3.1)) {
        let m = ur5();
        prop_assert_eq!(m.dof(), 6);
        let (frames, tool) = ur5_dh_frames(&q);
        let got = m.sphere_centers(&q);
        let mut k = 0;
        // base_link: one sphere in the world frame.
        let expect_base = DVec3::new(0.0, 0.0, 0.03);
        prop_assert!((DVec3::new(got[0][0], got[0][1], got[0][2]) - expect_base).length() < 1e-12);
        k += 1;
        for (li, sl) in m.sphere_links().iter().enumerate().skip(1) {
            let frame = if li <= 6 { frames[li - 1] } else { tool };
            for &(c, _) in &m.spheres()[sl.spheres.clone()] {
                let w = frame.transform_point3(c);
                let g = DVec3::new(got[k][0], got[k][1], got[k][2]);
                prop_assert!((g - w).length() < 1e-9, "sphere {} of link {}: {:?} vs {:?}", k, li, g, w);
                k += 1;
            }
        }
        // And the vectorised path.
        let lanes = LaneRobot::new(&m);
        let lc = lanes.sphere_centers(&piano_arm::lanes::block_of(&[q]));
        for (s, g) in got.iter().enumerate() {
            for i in 0..3 {
                prop_assert!((lc[s][i].to_array()[0] as f64 - g[i]).abs() < 1e-5);
            }
        }
    }
}

fn tree_robot() -> Robot {
    Robot::from_urdf_file(&fixture("robots/tree.urdf")).unwrap()
}

fn tree_model(robot: &Robot) -> ArmModel {
    let spheres = SphereModel::from_urdf_file(&fixture("robots/tree.urdf")).unwrap();
    ArmModel::new(robot, &spheres, None).unwrap()
}

/// The tree robot's link poses composed independently with glam's affine types and
/// quaternions: `T_child = T_parent · Trans(xyz) · Rot_rpy · motion`.
fn tree_poses(q: &[f64; 4]) -> std::collections::HashMap<&'static str, DAffine3> {
    let origin = |xyz: [f64; 3], rpy: [f64; 3]| {
        DAffine3::from_rotation_translation(
            DQuat::from_euler(EulerRot::ZYX, rpy[2], rpy[1], rpy[0]),
            DVec3::from_array(xyz),
        )
    };
    let rot =
        |axis: DVec3, a: f64| DAffine3::from_quat(DQuat::from_axis_angle(axis.normalize(), a));
    let (lift, torso, left, wrist) = (q[0], q[1], q[2], q[3]);
    let right = -0.5 * left + 0.1;
    let mut p = std::collections::HashMap::new();
    let t_lift = origin([0.1, 0.0, 0.2], [0.0; 3]) * DAffine3::from_translation(DVec3::Z * lift);
    let t_torso = t_lift * origin([0.0, 0.0, 0.2], [0.0, 0.0, 0.3]) * rot(DVec3::Z, torso);
    let t_shelf = t_torso * origin([0.0, 0.0, 0.5], [0.2, -0.1, 0.4]);
    let t_left = t_shelf * origin([0.0, 0.2, 0.0], [0.0; 3]) * rot(DVec3::new(0.0, 1.0, 1.0), left);
    let t_right = t_shelf * origin([0.0, -0.2, 0.0], [0.0, 0.0, 3.0]) * rot(-DVec3::Y, right);
    let t_wrist = t_left
        * origin([0.35, 0.0, 0.0], [0.0, std::f64::consts::FRAC_PI_2, 0.0])
        * rot(DVec3::X, wrist);
    let t_tip = t_wrist * origin([0.1, 0.0, 0.0], [0.0, 0.0, -0.7]);
    p.insert("lift", t_lift);
    p.insert("torso", t_torso);
    p.insert("left", t_left);
    p.insert("right", t_right);
    p.insert("wrist", t_wrist);
    p.insert("tip", t_tip);
    p
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn tree_robot_fk_equals_independent_composition(
        lift in 0.0f64..0.4, torso in -2.0f64..2.0, left in -1.5f64..1.5, wrist in -3.1f64..3.1
    ) {
        let robot = tree_robot();
        let m = tree_model(&robot);
        let q = [lift, torso, left, wrist];
        let want = tree_poses(&q);
        let got = m.sphere_centers(&q);
        let lanes = LaneRobot::new(&m).sphere_centers(&piano_arm::lanes::block_of(&[q]));
        for (k, sl) in m.sphere_links().iter().enumerate() {
            let name = m.links()[sl.link].name.as_str();
            let (c, _) = m.spheres()[sl.spheres.start];
            let w = want[name].transform_point3(c);
            let g = DVec3::new(got[k][0], got[k][1], got[k][2]);
            prop_assert!((g - w).length() < 1e-9, "{}: {:?} vs {:?}", name, g, w);
            for i in 0..3 {
                prop_assert!((lanes[k][i].to_array()[0] as f64 - w[i]).abs() < 1e-5, "{} lanes", name);
            }
        }
    }
}

#[test]
fn tree_robot_structure() {
    let robot = tree_robot();
    let m = tree_model(&robot);
    // lift (prismatic), torso, left, wrist (continuous); right mimics left.
    assert_eq!(
        m.joint_names(),
        ["lift_joint", "torso_joint", "left_joint", "wrist_joint"]
    );
    assert_eq!(m.lower(), [0.0, -2.0, -1.5, -std::f64::consts::PI]);
    assert_eq!(m.upper(), [0.4, 2.0, 1.5, std::f64::consts::PI]);
    assert_eq!(robot.root(), "base");
    // The prismatic axis "0 0 2" is normalised: lifting by 0.25 raises the lift by 0.25.
    let a = m.sphere_centers(&[0.0, 0.0, 0.0, 0.0]);
    let b = m.sphere_centers(&[0.25, 0.0, 0.0, 0.0]);
    assert!((b[0][2] - a[0][2] - 0.25).abs() < 1e-12);
    assert!((a[0][0] - 0.1).abs() < 1e-12 && (a[0][2] - 0.3).abs() < 1e-12);
    // Without an SRDF, links joined by a joint are not checked against each other.
    let pairs = m.self_pair_names();
    assert!(!pairs.contains(&("lift", "torso")));
    assert!(!pairs.contains(&("left", "wrist")));
    assert!(pairs.contains(&("lift", "left")));
}

#[test]
fn locking_a_joint_removes_it_and_keeps_the_kinematics() {
    let full = tree_model(&tree_robot());
    let mut robot = tree_robot();
    robot.lock_joint("wrist_joint", 0.7).unwrap();
    robot.lock_joint("left_joint", -0.4).unwrap();
    let locked = tree_model(&robot);
    assert_eq!(locked.joint_names(), ["lift_joint", "torso_joint"]);
    let a = full.sphere_centers(&[0.1, 0.5, -0.4, 0.7]);
    let b = locked.sphere_centers(&[0.1, 0.5]);
    for (x, y) in a.iter().zip(&b) {
        for i in 0..3 {
            assert!((x[i] - y[i]).abs() < 1e-12);
        }
    }
    assert!(matches!(
        robot.lock_joint("shelf_joint", 0.0),
        Err(ArmError::UnknownJoint { .. })
    ));
}

fn urdf_err(text: &str) -> ArmError {
    Robot::from_urdf(text, "bad.urdf").unwrap_err()
}

#[test]
fn bad_urdfs_are_reported_with_file_and_line() {
    let no_limit = "<robot name=\"r\">\n<link name=\"a\"/>\n<link name=\"b\"/>\n\
        <joint name=\"j\" type=\"revolute\">\n<parent link=\"a\"/><child link=\"b\"/>\n</joint>\n</robot>";
    let e = urdf_err(no_limit);
    assert!(matches!(e, ArmError::Missing { line: 4, .. }), "{e}");
    assert!(e.to_string().starts_with("bad.urdf:4:"), "{e}");

    let bad_number = "<robot name=\"r\"><link name=\"a\"/><link name=\"b\"/>\n\
        <joint name=\"j\" type=\"fixed\"><parent link=\"a\"/><child link=\"b\"/>\n\
        <origin xyz=\"0 0 abc\"/></joint></robot>";
    let e = urdf_err(bad_number);
    assert!(
        matches!(
            &e,
            ArmError::BadValue {
                line: 3,
                attribute: "xyz",
                ..
            }
        ),
        "{e}"
    );

    let unknown = "<robot name=\"r\"><link name=\"a\"/>\n\
        <joint name=\"j\" type=\"fixed\"><parent link=\"a\"/><child link=\"zz\"/></joint></robot>";
    let e = urdf_err(unknown);
    assert!(matches!(&e, ArmError::Structure { line: 2, .. }), "{e}");
    assert!(e.to_string().contains("\"zz\""), "{e}");

    let floating = "<robot name=\"r\"><link name=\"a\"/><link name=\"b\"/>\n\
        <joint name=\"j\" type=\"floating\"><parent link=\"a\"/><child link=\"b\"/></joint></robot>";
    assert!(matches!(
        urdf_err(floating),
        ArmError::UnsupportedJoint { line: 2, .. }
    ));

    let two_roots = "<robot name=\"r\"><link name=\"a\"/><link name=\"b\"/></robot>";
    assert!(matches!(urdf_err(two_roots), ArmError::NotATree { .. }));

    let cycle = "<robot name=\"r\"><link name=\"a\"/><link name=\"b\"/>\
        <joint name=\"j\" type=\"fixed\"><parent link=\"a\"/><child link=\"b\"/></joint>\
        <joint name=\"k\" type=\"fixed\"><parent link=\"b\"/><child link=\"a\"/></joint></robot>";
    assert!(matches!(urdf_err(cycle), ArmError::NotATree { .. }));

    let inverted = "<robot name=\"r\"><link name=\"a\"/><link name=\"b\"/>\
        <joint name=\"j\" type=\"prismatic\"><parent link=\"a\"/><child link=\"b\"/>\
        <limit lower=\"1\" upper=\"0\"/></joint></robot>";
    assert!(matches!(
        urdf_err(inverted),
        ArmError::BadValue {
            attribute: "upper",
            ..
        }
    ));

    assert!(matches!(urdf_err("<robot"), ArmError::Xml { .. }));
    assert!(matches!(
        urdf_err("<sdf name=\"x\"/>"),
        ArmError::NotARobot { .. }
    ));
}

#[test]
fn sphere_models_and_srdfs_are_checked() {
    let boxy = "<robot name=\"r\"><link name=\"a\">\n<collision><geometry>\n<box size=\"1 1 1\"/>\
        </geometry></collision></link></robot>";
    let e = SphereModel::from_urdf(boxy, "s.urdf").unwrap_err();
    assert!(
        matches!(&e, ArmError::NotASphere { line: 3, geometry, .. } if geometry == "box"),
        "{e}"
    );
    let negative = "<robot name=\"r\"><link name=\"a\"><collision><geometry>\
        <sphere radius=\"-1\"/></geometry></collision></link></robot>";
    assert!(matches!(
        SphereModel::from_urdf(negative, "s.urdf"),
        Err(ArmError::BadValue { .. })
    ));
    // An SRDF naming a link the robot lacks.
    let robot = tree_robot();
    let spheres = SphereModel::from_urdf_file(&fixture("robots/tree.urdf")).unwrap();
    let srdf = DisabledPairs::from_srdf(
        "<robot name=\"tree\"><disable_collisions link1=\"lift\" link2=\"nose\"/></robot>",
        "t.srdf",
    )
    .unwrap();
    let e = ArmModel::new(&robot, &spheres, Some(&srdf)).unwrap_err();
    assert!(
        matches!(&e, ArmError::UnknownLink { link, .. } if link == "nose"),
        "{e}"
    );
    // enable_collisions re-enables a pair disabled before it.
    let srdf = DisabledPairs::from_srdf(
        "<robot name=\"tree\"><disable_collisions link1=\"lift\" link2=\"left\"/>\
         <disable_collisions link1=\"lift\" link2=\"right\"/>\
         <enable_collisions link1=\"left\" link2=\"lift\"/></robot>",
        "t.srdf",
    )
    .unwrap();
    assert!(!srdf.contains("lift", "left"));
    assert!(srdf.contains("right", "lift"));
}

#[test]
fn checker_needs_the_robots_dof() {
    let e = ArmChecker::<6>::new(fixture_panda(), Environment::default(), 32.0)
        .err()
        .unwrap();
    assert!(matches!(
        e,
        ArmError::DofMismatch {
            expected: 6,
            found: 7,
            ..
        }
    ));
    assert!(ArmChecker::<7>::new(fixture_panda(), Environment::default(), 0.0).is_err());
}

#[test]
fn bad_problem_files_name_the_field() {
    let base = std::fs::read_to_string(fixture("panda/box.json")).unwrap();
    let mut v: serde_json::Value = serde_json::from_str(&base).unwrap();
    v["problems"][0]["start"] = serde_json::json!([0.0, 1.0]);
    let e = ProblemSet::parse(&v.to_string(), "p.json").unwrap_err();
    assert!(
        matches!(&e, ArmError::BadField { field, .. } if field == "problems[0].start"),
        "{e}"
    );

    let mut v: serde_json::Value = serde_json::from_str(&base).unwrap();
    v["problems"][0]["obstacles"][2]["half_extents"] = serde_json::json!("wide");
    let e = ProblemSet::parse(&v.to_string(), "p.json").unwrap_err();
    assert!(
        matches!(&e, ArmError::Json { path, .. } if path.contains("obstacles[2]")),
        "{e}"
    );

    let mut v: serde_json::Value = serde_json::from_str(&base).unwrap();
    v["problems"][0]["obstacles"][1]["rotation"] =
        serde_json::json!([[2.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]]);
    let e = ProblemSet::parse(&v.to_string(), "p.json").unwrap_err();
    assert!(
        matches!(&e, ArmError::BadField { field, .. } if field == "problems[0].obstacles[1].rotation"),
        "{e}"
    );

    let mut v: serde_json::Value = serde_json::from_str(&base).unwrap();
    v["joint_names"][0] = serde_json::json!("elbow");
    let ps = ProblemSet::parse(&v.to_string(), "p.json").unwrap();
    assert!(matches!(
        ps.check_robot(&fixture_panda()),
        Err(ArmError::BadField { .. })
    ));
}

/// A user's own problem in the MBM format: a sphere and a capsule, orientation by
/// quaternion, several goals.
#[test]
fn users_own_problem_in_mbm_format() {
    let text = r#"{"set": "mine", "joint_names": ["panda_joint1","panda_joint2","panda_joint3",
        "panda_joint4","panda_joint5","panda_joint6","panda_joint7"],
      "cylinders": "cylinder",
      "problems": [{"index": 7, "start": [0,-0.785,0,-2.356,0,1.571,0.785],
        "goals": [[0.5,-0.785,0,-2.356,0,1.571,0.785],[-0.5,-0.785,0,-2.356,0,1.571,0.785]],
        "obstacles": [
          {"type": "sphere", "position": [0.6, 0, 0.5], "radius": 0.1},
          {"type": "capsule", "position": [0, 0.6, 0.5], "orientation_xyzw": [0.7071067811865476, 0, 0, 0.7071067811865476], "radius": 0.05, "length": 0.4},
          {"type": "cylinder", "position": [0, -0.6, 0.3], "radius": 0.05, "length": 0.4}
        ]}]}"#;
    let ps = ProblemSet::parse(text, "mine.json").unwrap();
    ps.check_robot(&fixture_panda()).unwrap();
    let env = ps.environment(&ps.problems[0]);
    match env.obstacles[1] {
        piano_arm::Obstacle::Capsule { a, b, .. } => {
            // Rotated 90° about x, local z points along -y.
            assert!((a - DVec3::new(0.0, 0.4, 0.5)).length() < 1e-9, "{a:?}");
            assert!((b - DVec3::new(0.0, 0.8, 0.5)).length() < 1e-9, "{b:?}");
        }
        o => panic!("{o:?}"),
    }
    assert!(matches!(
        env.obstacles[2],
        piano_arm::Obstacle::Cylinder { .. }
    ));
    assert_eq!(ps.problems[0].goals::<7>().unwrap().len(), 2);
}
