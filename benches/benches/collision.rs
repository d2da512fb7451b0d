//! Collision-check throughput on OMPL.app's problems: the 1000 states of each
//! `validity/<problem>.txt`, checked by piano's fast mesh path and by parry's generic
//! composite query. Needs `PIANO_OMPLAPP` (the problem folder); prints a note and
//! measures nothing without it.
//!
//! `PIANO_OMPLAPP=../shared/benchmarks/omplapp cargo bench -p piano-benches --bench collision`

use criterion::{Criterion, criterion_group, criterion_main};
use piano_collision::omplapp::{OmplAppProblem, OmplSpace};
use piano_collision::robot::MeshRobot;
use piano_cspace::{Se2, Se3};
use piano_geom::{Pose3, Quat, Vec3};
use std::hint::black_box;
use std::path::PathBuf;

fn poses(dir: &std::path::Path, case: &str, space: OmplSpace) -> Vec<Pose3> {
    let stem = case.split('/').nth(1).unwrap();
    let text = std::fs::read_to_string(dir.join("validity").join(format!("{stem}.txt"))).unwrap();
    text.lines()
        .filter(|l| !l.trim().is_empty())
        .map(|l| {
            let v: Vec<f64> = l.split_whitespace().map(|x| x.parse().unwrap()).collect();
            match space {
                OmplSpace::SE2 => MeshRobot::planar_pose(&Se2::new(v[0], v[1], v[2])),
                OmplSpace::SE3 => Se3::new(
                    Vec3::new(v[0], v[1], v[2]),
                    Quat::from_xyzw(v[3], v[4], v[5], v[6]),
                )
                .pose(),
            }
        })
        .collect()
}

fn bench(c: &mut Criterion) {
    let Some(dir) = std::env::var_os("PIANO_OMPLAPP").map(PathBuf::from) else {
        eprintln!("PIANO_OMPLAPP is not set: no collision benchmark");
        return;
    };
    let mut group = c.benchmark_group("validity_1000_states");
    group.sample_size(10);
    for case in [
        "2D/Maze_planar",
        "2D/BugTrap_planar",
        "3D/cubicles",
        "3D/Twistycool",
        "3D/Home",
        "3D/Apartment",
        "3D/alpha-1.5",
    ] {
        let p = OmplAppProblem::load(&dir.join(format!("{case}.cfg"))).unwrap();
        let ps = poses(&dir, case, p.space);
        let robot = p.robot.clone();
        group.bench_function(format!("{case}/piano"), |b| {
            b.iter(|| {
                ps.iter()
                    .filter(|q| robot.is_valid_at(black_box(q)))
                    .count()
            })
        });
        if std::env::var_os("PIANO_BENCH_PARRY").is_some() {
            group.bench_function(format!("{case}/parry"), |b| {
                b.iter(|| {
                    ps.iter()
                        .filter(|q| robot.is_valid_at_parry(black_box(q)))
                        .count()
                })
            });
        }
    }
    group.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
