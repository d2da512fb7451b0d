//! Every geometric planner of piano's registries (piano-sampling's and piano-optimal's)
//! keeps the planner contract (`piano_sampling::contract`) on the Panda arm, the fourth
//! kind of space next to R², SE(2) and SE(3): an arm case built from piano-arm's checker,
//! re-checked in f64 at a tenth of the resolution against the true obstacle.

mod common;

use common::fixture_panda;
use piano_arm::{ArmChecker, Environment, Obstacle};
use piano_cspace::RealVectorSpace;
use piano_cspace::problem::PlanningProblem;
use piano_cspace::validity::SpaceInformation;
use piano_optimal::registry::{PlannerSetup, geometric_planners, make_geometric_planner};
use piano_sampling::Planner;
use piano_sampling::contract::{ContractCase, ContractSettings, check_planner};
use std::sync::Arc;

type Panda = RealVectorSpace<7>;

const START: [f64; 7] = [0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785];
const GOAL: [f64; 7] = [2.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785];

/// How much the planner's box is grown over the true one (metres): more than the hand
/// moves between two rake samples (1/32 rad at under 0.9 m: 0.03 m) and the f32 lanes'
/// margin.
const MARGIN: f64 = 0.04;

/// The Panda turning its base by 2 rad past a box where its hand would pass halfway (the
/// box grown by [`MARGIN`] for the planner), and a joint-space shell (distances 0.5 to 1 rad) around the goal for
/// the impossible problem.
fn arm_case() -> ContractCase<Panda> {
    let model = Arc::new(fixture_panda());
    let mid: [f64; 7] = std::array::from_fn(|i| 0.5 * (START[i] + GOAL[i]));
    // Sphere 45 is on the hand.
    let hand = model.world_spheres(&mid)[45].0;
    let wall = |m: f64| {
        Environment::new(vec![Obstacle::Cuboid {
            center: hand,
            rotation: glam::DMat3::from_rotation_z(1.0),
            half_extents: glam::DVec3::new(0.05 + m, 0.05 + m, 0.08 + m),
        }])
    };
    let checker = |m: f64| Arc::new(ArmChecker::<7>::new(model.clone(), wall(m), 32.0).unwrap());
    let planned = checker(MARGIN);
    assert!(
        !planned.check_motion_f64(&START, &GOAL, 32.0),
        "the straight motion is blocked"
    );
    let easy = Arc::new(planned.clone().space_information());
    // The truth: the box as it is, checked in f64 only (no rake).
    let true_checker = checker(0.0);
    let truth = Arc::new(SpaceInformation::with_resolution(
        easy.space().clone(),
        Arc::new(move |q: &[f64; 7]| true_checker.is_valid_f64(q)),
        easy.resolution(),
    ));
    let enclosed = Arc::new(SpaceInformation::with_resolution(
        easy.space().clone(),
        Arc::new(move |q: &[f64; 7]| {
            let d = q
                .iter()
                .zip(&GOAL)
                .map(|(a, b)| (a - b).powi(2))
                .sum::<f64>()
                .sqrt();
            planned.is_valid_f64(q) && !(0.5..=1.0).contains(&d)
        }),
        easy.resolution(),
    ));
    // Halfway along the straight motion the hand is in the box.
    assert!(!easy.is_valid(&mid));
    ContractCase {
        name: "Panda",
        easy: PlanningProblem::new(easy, START, GOAL),
        truth,
        impossible: PlanningProblem::new(enclosed, START, GOAL),
        invalid: mid,
    }
}

/// The budget of each planner (iterations on the easy problem), and its parameters:
/// the anytime planners spend their whole budget, so theirs are small.
fn budget(name: &str) -> (u64, Vec<(String, String)>) {
    match name {
        "prm" | "lazy-prm" | "prm-star" => (3_000, vec![]),
        "rrt-star" | "informed-rrt-star" => (1_500, vec![]),
        "bit-star" => (600, vec![]),
        "fmt-star" => (3_000, vec![("num_samples".into(), "400".into())]),
        _ => (20_000, vec![]),
    }
}

#[test]
fn every_geometric_planner_keeps_the_contract_on_the_panda() {
    let case = arm_case();
    for info in geometric_planners() {
        let (easy_iterations, params) = budget(info.name);
        let setup = PlannerSetup {
            params,
            sampler: None,
        };
        let make = || -> Box<dyn Planner<Panda>> {
            make_geometric_planner::<Panda>(info.name, &setup).unwrap()
        };
        let settings = ContractSettings {
            easy_iterations,
            impossible_iterations: 300,
            seed: 3,
        };
        if let Err(e) = check_planner(&make, &case, &settings) {
            panic!("{e}");
        }
    }
}
