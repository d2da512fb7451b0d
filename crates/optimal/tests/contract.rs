//! Every planner of piano-optimal's registry keeps the planner contract
//! (`piano_sampling::contract`) in R², SE(2) and SE(3). The planners are anytime (they
//! spend their whole budget improving), so the budgets are smaller than the kit's
//! defaults.

use piano_cspace::StateSpace;
use piano_optimal::registry::{PLANNERS, make_planner};
use piano_sampling::Planner;
use piano_sampling::contract::{
    ContractCase, ContractSettings, check_planner, r2_case, se2_case, se3_case,
};

const SETTINGS: ContractSettings = ContractSettings {
    easy_iterations: 3_000,
    impossible_iterations: 500,
    seed: 7,
};

fn every_planner_on<S: StateSpace + Clone + 'static>(case: &ContractCase<S>) {
    for info in PLANNERS {
        let make = || -> Box<dyn Planner<S>> { make_planner::<S>(info.name, &[], None).unwrap() };
        if let Err(e) = check_planner(&make, case, &SETTINGS) {
            panic!("{e}");
        }
    }
}

#[test]
fn every_planner_keeps_the_contract_in_r2() {
    every_planner_on(&r2_case());
}

#[test]
fn every_planner_keeps_the_contract_in_se2() {
    every_planner_on(&se2_case());
}

#[test]
fn every_planner_keeps_the_contract_in_se3() {
    every_planner_on(&se3_case());
}
