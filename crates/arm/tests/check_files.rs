//! piano_arm::check_problem_files: the fixtures pass with the right counts; each kind of
//! bad file is refused naming the file and the line.

mod common;

use common::fixture;
use piano_arm::{ArmError, check_problem_files};
use std::path::PathBuf;

fn panda() -> (PathBuf, PathBuf) {
    (
        fixture("panda/panda_spherized.urdf"),
        fixture("panda/panda.srdf"),
    )
}

/// A file in a fresh directory of its own under the system's temporary directory.
fn temp_file(name: &str, text: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("piano-arm-check-{}-{name}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    std::fs::write(&p, text).unwrap();
    p
}

#[test]
fn fixture_problems_pass_with_their_counts() {
    let (urdf, srdf) = panda();
    let r =
        check_problem_files(&fixture("panda/table_pick.json"), &urdf, &urdf, Some(&srdf)).unwrap();
    assert_eq!((r.robot.as_str(), r.dof, r.spheres), ("panda", 7, 59));
    assert_eq!(r.self_pairs, 21);
    assert_eq!(r.set, "table_pick");
    // SOURCE.md: problems #1 and #41, the latter the set's one invalid problem.
    assert_eq!((r.problems, r.marked_valid), (2, 1));
    assert!(r.colliding_starts.is_empty() && r.colliding_goals.is_empty());
    let r =
        check_problem_files(&fixture("panda/bookshelf_small.json"), &urdf, &urdf, None).unwrap();
    assert_eq!(r.problems, 1);
    // Without the SRDF every pair of non-adjacent links is checked.
    assert!(r.self_pairs > 21);
}

#[test]
fn out_of_limit_starts_and_goals_name_field_line_and_range() {
    let (urdf, srdf) = panda();
    let text = std::fs::read_to_string(fixture("panda/bookshelf_small.json")).unwrap();
    // The start's fourth joint (limits [-3.1416, 0.0873]) set to 1.5, on its own line.
    let start = text.find("\"start\"").unwrap();
    let value = "-2.356";
    let at = start + text[start..].find(value).unwrap();
    let bad = format!("{}1.5{}", &text[..at], &text[at + value.len()..]);
    let line = bad[..at].matches('\n').count() + 1;
    let p = temp_file("limits.json", &bad);
    let e = check_problem_files(&p, &urdf, &urdf, Some(&srdf)).unwrap_err();
    match &e {
        ArmError::BadField { field, line: l, .. } => {
            assert_eq!(field, "problems[0].start[3]");
            assert_eq!(*l, Some(line));
        }
        other => panic!("{other}"),
    }
    let msg = e.to_string();
    assert!(msg.contains(&format!("limits.json:{line}:")), "{msg}");
    assert!(
        msg.contains("panda_joint4") && msg.contains("0.0873"),
        "{msg}"
    );
}

#[test]
fn bad_json_and_bad_ranges_name_the_line() {
    let (urdf, srdf) = panda();
    // A syntax error on line 3.
    let p = temp_file(
        "syntax.json",
        "{\n \"set\": \"x\",\n \"joint_names\": [\"a\" \"b\"]\n}\n",
    );
    let e = check_problem_files(&p, &urdf, &urdf, Some(&srdf)).unwrap_err();
    assert!(matches!(e, ArmError::Json { line: 3, .. }), "{e}");
    // A negative radius on line 6 (found by parse's range check, located afterwards).
    let text = "{\"set\": \"x\", \"joint_names\": [\"a\"], \"problems\": [\n{\"index\": 1,\n \"start\": [0],\n \"goals\": [[1]],\n \"obstacles\": [{\"type\": \"sphere\", \"position\": [0, 0, 0],\n   \"radius\": -1}]}]}";
    let p = temp_file("radius.json", text);
    let e = check_problem_files(&p, &urdf, &urdf, Some(&srdf)).unwrap_err();
    assert!(
        matches!(&e, ArmError::BadField { field, line: Some(6), .. } if field == "problems[0].obstacles[0].radius"),
        "{e}"
    );
    // Joint names that are not the robot's: the line of `joint_names`.
    let p = temp_file("joints.json", text.replace("-1", "1").as_str());
    let e = check_problem_files(&p, &urdf, &urdf, Some(&srdf)).unwrap_err();
    assert!(
        matches!(&e, ArmError::BadField { field, line: Some(1), .. } if field == "joint_names"),
        "{e}"
    );
}

#[test]
fn bad_robot_files_name_file_and_line() {
    let (urdf, srdf) = panda();
    let problems = fixture("panda/box.json");
    let bad_urdf = temp_file(
        "bad.urdf",
        "<robot name=\"r\">\n<link name=\"a\"/>\n<joint name=\"j\" type=\"screw\"/>\n</robot>\n",
    );
    let e = check_problem_files(&problems, &bad_urdf, &urdf, Some(&srdf)).unwrap_err();
    assert!(e.to_string().contains("bad.urdf:3:"), "{e}");
    let bad_srdf = temp_file(
        "bad.srdf",
        "<robot name=\"panda\">\n<disable_collisions link1=\"panda_link0\"/>\n</robot>\n",
    );
    let e = check_problem_files(&problems, &urdf, &urdf, Some(&bad_srdf)).unwrap_err();
    assert!(e.to_string().contains("bad.srdf:2:"), "{e}");
}

#[test]
#[ignore = "needs ../shared/benchmarks/mbm"]
fn every_mbm_panda_set_passes_with_the_raw_robot_files() {
    let raw = common::mbm_dir().join("panda/raw");
    let (urdf, spheres, srdf) = (
        raw.join("panda.urdf"),
        raw.join("panda_spherized.urdf"),
        raw.join("panda.srdf"),
    );
    for set in piano_arm::mbm::MBM_PANDA_SETS {
        let file = common::mbm_dir().join(format!("panda/problems/{set}.json"));
        let r = check_problem_files(&file, &urdf, &spheres, Some(&srdf))
            .unwrap_or_else(|e| panic!("{e}"));
        assert_eq!((r.dof, r.spheres, r.self_pairs), (7, 59, 21), "{set}");
        assert_eq!(r.problems, 100, "{set}");
        // VAMP marks a problem valid when its start and a goal are valid; piano's f64
        // check agrees on every one.
        assert!(
            r.colliding_starts.is_empty() && r.colliding_goals.is_empty(),
            "{set}: {:?} {:?}",
            r.colliding_starts,
            r.colliding_goals
        );
    }
}
