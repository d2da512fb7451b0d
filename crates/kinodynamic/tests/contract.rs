//! Every planner of piano-kinodynamic's registry keeps the kinodynamic planner contract
//! (`piano_kinodynamic::contract`) for a unicycle, a kinematic car and a double
//! integrator.

use piano_kinodynamic::contract::{
    KinoContractCase, KinoContractSettings, check_kino_planner, double_integrator_case,
    kinematic_car_case, unicycle_case,
};
use piano_kinodynamic::registry::{PLANNERS, make_planner};
use piano_kinodynamic::{ControlSystem, KinoPlanner};

const SETTINGS: KinoContractSettings = KinoContractSettings {
    easy_iterations: 30_000,
    impossible_iterations: 1_000,
    seed: 7,
};

fn every_planner_on<Sys: ControlSystem>(case: &KinoContractCase<Sys>) {
    for info in PLANNERS {
        let make = || -> Box<dyn KinoPlanner<Sys>> { make_planner::<Sys>(info.name, &[]).unwrap() };
        if let Err(e) = check_kino_planner(&make, case, &SETTINGS) {
            panic!("{e}");
        }
    }
}

#[test]
fn every_planner_keeps_the_contract_for_a_unicycle() {
    every_planner_on(&unicycle_case());
}

#[test]
fn every_planner_keeps_the_contract_for_a_kinematic_car() {
    every_planner_on(&kinematic_car_case());
}

#[test]
fn every_planner_keeps_the_contract_for_a_double_integrator() {
    every_planner_on(&double_integrator_case());
}
