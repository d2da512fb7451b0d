//! piano's collision checker against FCL's verdicts on OMPL.app's problems.
//!
//! OMPL.app's files may not be copied into this repository, so the test is ignored by
//! default and reads them from `../shared/benchmarks/omplapp` beside the workspace (or from
//! `PIANO_OMPLAPP`); `.ci/run` runs it when that folder exists. Run it with
//! `cargo test -p piano-collision --test omplapp_validity -- --ignored`; it fails when the
//! data are missing.

use piano_collision::StateValidityChecker;
use piano_collision::omplapp::{OmplAppProblem, OmplSpace};
use piano_cspace::{Se2, Se3};
use piano_geom::{Quat, Vec3};
use std::path::PathBuf;

/// The OMPL.app problem folder: `PIANO_OMPLAPP`, else `../shared/benchmarks/omplapp`
/// beside the workspace. Panics (the test fails) when it has no `problems.json`.
fn data_dir() -> PathBuf {
    let dir = std::env::var_os("PIANO_OMPLAPP")
        .map(PathBuf::from)
        .unwrap_or_else(|| {
            PathBuf::from(concat!(
                env!("CARGO_MANIFEST_DIR"),
                "/../../../shared/benchmarks/omplapp"
            ))
        });
    assert!(
        dir.join("problems.json").exists(),
        "no OMPL.app problems at {} (set PIANO_OMPLAPP or provide ../shared/benchmarks/omplapp)",
        dir.display()
    );
    dir
}

#[test]
#[ignore = "needs ../shared/benchmarks/omplapp"]
fn verdicts_agree_with_fcl() {
    let dir = data_dir();
    let cases = [
        "2D/BugTrap_planar",
        "2D/Maze_planar",
        "2D/RandomPolygons_planar",
        "3D/cubicles",
        "3D/Twistycool",
        "3D/Home",
        "3D/Apartment",
        "3D/alpha-1.0",
        "3D/alpha-1.5",
    ];
    let mut report = Vec::new();
    let mut unexplained = 0;
    for case in cases {
        let problem = OmplAppProblem::load(&dir.join(format!("{case}.cfg")))
            .unwrap_or_else(|e| panic!("{e}"));
        let stem = case.split('/').nth(1).unwrap();
        let text =
            std::fs::read_to_string(dir.join("validity").join(format!("{stem}.txt"))).unwrap();
        let (mut agree, mut total) = (0, 0);
        for line in text.lines().filter(|l| !l.trim().is_empty()) {
            let v: Vec<f64> = line
                .split_whitespace()
                .map(|x| x.parse().unwrap())
                .collect();
            let expected = *v.last().unwrap() == 1.0;
            let inside = |p: &[f64]| {
                p.iter()
                    .enumerate()
                    .all(|(i, &x)| x >= problem.bounds_min[i] && x <= problem.bounds_max[i])
            };
            let (ours, pose) = match problem.space {
                OmplSpace::SE2 => {
                    let s = Se2::new(v[0], v[1], v[2]);
                    (
                        inside(&v[..2]) && problem.robot.is_valid(&s),
                        piano_collision::robot::MeshRobot::planar_pose(&s),
                    )
                }
                OmplSpace::SE3 => {
                    let s = Se3::new(
                        Vec3::new(v[0], v[1], v[2]),
                        Quat::from_xyzw(v[3], v[4], v[5], v[6]),
                    );
                    (inside(&v[..3]) && problem.robot.is_valid(&s), s.pose())
                }
            };
            total += 1;
            if ours == expected {
                agree += 1;
            } else {
                let clearance = problem
                    .robot
                    .world
                    .distance(&pose, &problem.robot.mesh.to_parry().unwrap());
                let explained = clearance < 1e-9 || clearance.abs() < 1e-6 && !ours;
                if !explained {
                    unexplained += 1;
                }
                report.push(format!(
                    "{stem}: {line} -> piano says {}, separation {clearance:.3e}{}",
                    if ours { "valid" } else { "invalid" },
                    if explained {
                        " (contact within rounding)"
                    } else {
                        ""
                    }
                ));
            }
        }
        eprintln!("{stem}: {agree}/{total} agree");
    }
    for r in &report {
        eprintln!("{r}");
    }
    assert_eq!(unexplained, 0, "{unexplained} unexplained disagreements");
}
