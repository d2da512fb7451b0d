//! Checks the 1000 validity states of OMPL.app problems `REPEAT` times each and prints
//! how many were valid: a fixed workload for instruction counting
//! (`valgrind --tool=callgrind`), which stays exact on a loaded machine.
//!
//! `PIANO_OMPLAPP=../shared/benchmarks/omplapp cargo run --release -p piano-collision --example validity_checks -- 3D/Home [REPEAT]`

use piano_collision::omplapp::{OmplAppProblem, OmplSpace};
use piano_collision::robot::MeshRobot;
use piano_cspace::{Se2, Se3};
use piano_geom::{Quat, Vec3};
use std::path::PathBuf;

fn main() {
    let dir = PathBuf::from(
        std::env::var_os("PIANO_OMPLAPP")
            .expect("set PIANO_OMPLAPP to the OMPL.app problem folder"),
    );
    let mut args = std::env::args().skip(1);
    let case = args.next().expect("a problem such as 3D/Home");
    let repeat: usize = args
        .next()
        .map(|r| r.parse().expect("a number"))
        .unwrap_or(1);
    let p =
        OmplAppProblem::load(&dir.join(format!("{case}.cfg"))).unwrap_or_else(|e| panic!("{e}"));
    let stem = case.rsplit('/').next().unwrap();
    let text = std::fs::read_to_string(dir.join("validity").join(format!("{stem}.txt"))).unwrap();
    let poses: Vec<_> = text
        .lines()
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            let v: Vec<f64> = l.split_whitespace().map(|x| x.parse().unwrap()).collect();
            match p.space {
                OmplSpace::SE2 => MeshRobot::planar_pose(&Se2::new(v[0], v[1], v[2])),
                OmplSpace::SE3 => Se3::new(
                    Vec3::new(v[0], v[1], v[2]),
                    Quat::from_xyzw(v[3], v[4], v[5], v[6]),
                )
                .pose(),
            }
        })
        .collect();
    let mut valid = 0;
    for _ in 0..repeat {
        valid += poses.iter().filter(|q| p.robot.is_valid_at(q)).count();
    }
    println!("{case}: {valid} valid of {}", poses.len() * repeat);
}
