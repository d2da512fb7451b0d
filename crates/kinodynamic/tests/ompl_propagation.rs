//! piano's propagation reproduces OMPL's bit for bit: control sequences recorded from
//! OMPL 1.5.2 (fixtures/kinodynamic/ompl-propagation, see its SOURCE.md) integrated with
//! piano's models end exactly in OMPL's final state.

use piano_cspace::{SE2Space, Se2, StateSpace};
use piano_kinodynamic::{ControlSystem, DynamicCar, KinematicCar, Propagation, Propagator};
use std::path::PathBuf;

struct Recorded {
    start: Vec<f64>,
    end: Vec<f64>,
    segments: Vec<([f64; 2], f64)>,
}

fn read(name: &str) -> Recorded {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../fixtures/kinodynamic/ompl-propagation")
        .join(name);
    let text = std::fs::read_to_string(&path).unwrap();
    let nums = |s: &str| -> Vec<f64> { s.split_whitespace().map(|x| x.parse().unwrap()).collect() };
    let mut r = Recorded {
        start: vec![],
        end: vec![],
        segments: vec![],
    };
    for line in text.lines() {
        if let Some(rest) = line.strip_prefix("# start ") {
            r.start = nums(rest);
        } else if let Some(rest) = line.strip_prefix("# end ") {
            r.end = nums(rest);
        } else if !line.starts_with('#') && !line.trim().is_empty() {
            let v = nums(line);
            r.segments.push(([v[0], v[1]], v[2]));
        }
    }
    r
}

fn steps(duration: f64, step: f64) -> u32 {
    (0.5 + duration / step).floor() as u32
}

#[test]
fn kinematic_car_matches_ompl_to_the_last_bit() {
    let r = read("Maze_kinematic_car_rrt_run0.controls");
    let car = KinematicCar::ompl(SE2Space::new([-55.0; 2], [55.0; 2]));
    let prop = Propagation::ompl_default(car.space().maximum_extent());
    assert_eq!(prop.step, 1.5713428818783535);
    let p = Propagator::new(&car, prop);
    let mut s = Se2 {
        x: r.start[0],
        y: r.start[1],
        theta: r.start[2],
    };
    for (u, d) in &r.segments {
        assert!(car.control_bounds().contains(u));
        s = p.propagate(&s, u, steps(*d, prop.step));
    }
    assert_eq!([s.x, s.y, s.theta], [r.end[0], r.end[1], r.end[2]]);
}

#[test]
fn dynamic_car_matches_ompl_to_the_last_bit() {
    let r = read("BugTrap_dcar_rrt_run0.controls");
    let car = DynamicCar::ompl([-55.0; 2], [55.0; 2]);
    let prop = Propagation::ompl_default(car.space().maximum_extent());
    assert_eq!(prop.step, 1.5781155921483332);
    let p = Propagator::new(&car, prop);
    let mut s = (
        Se2 {
            x: r.start[0],
            y: r.start[1],
            theta: r.start[2],
        },
        [r.start[3], r.start[4]],
    );
    for (u, d) in &r.segments {
        assert!(car.control_bounds().contains(u));
        s = p.propagate(&s, u, steps(*d, prop.step));
    }
    assert_eq!(
        [s.0.x, s.0.y, s.0.theta, s.1[0], s.1[1]],
        [r.end[0], r.end[1], r.end[2], r.end[3], r.end[4]]
    );
}
