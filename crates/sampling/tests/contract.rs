//! Every planner of piano-sampling's registry keeps the planner contract
//! (`piano_sampling::contract`) in R², SE(2) and SE(3).

use piano_cspace::StateSpace;
use piano_sampling::Planner;
use piano_sampling::contract::{
    ContractCase, ContractSettings, check_planner, r2_case, se2_case, se3_case,
};
use piano_sampling::registry::{PLANNERS, make_planner};

fn every_planner_on<S: StateSpace + Clone + 'static>(case: &ContractCase<S>) {
    for info in PLANNERS {
        let make = || -> Box<dyn Planner<S>> { make_planner::<S>(info.name, &[], None).unwrap() };
        if let Err(e) = check_planner(&make, case, &ContractSettings::default()) {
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

/// The kit finds a broken promise: a planner that returns the path of another seed on
/// its second run (here: a planner whose generator is not the one passed in).
#[test]
fn the_kit_reports_a_planner_that_ignores_the_seed() {
    use piano_cspace::problem::PlanningProblem;
    use piano_sampling::{PlannerOutcome, RrtConnect, Termination};
    use std::sync::atomic::{AtomicU64, Ordering};
    static RUNS: AtomicU64 = AtomicU64::new(0);
    struct OwnSeed(RrtConnect<piano_cspace::RealVectorSpace<2>>);
    impl Planner<piano_cspace::RealVectorSpace<2>> for OwnSeed {
        fn name(&self) -> &'static str {
            "own-seed"
        }
        fn solve(
            &mut self,
            problem: &PlanningProblem<piano_cspace::RealVectorSpace<2>>,
            termination: &mut Termination,
            _rng: &mut dyn rand::Rng,
        ) -> PlannerOutcome<[f64; 2]> {
            let seed = RUNS.fetch_add(1, Ordering::Relaxed);
            self.0
                .solve(problem, termination, &mut piano_cspace::seeded_rng(seed))
        }
        fn clear(&mut self) {
            self.0.clear();
        }
        fn graph(&self) -> piano_sampling::PlannerGraph<[f64; 2]> {
            self.0.graph()
        }
    }
    let make = || -> Box<dyn Planner<_>> { Box::new(OwnSeed(RrtConnect::new(Default::default()))) };
    let e = check_planner(&make, &r2_case(), &ContractSettings::default()).unwrap_err();
    assert_eq!(e.rule, "the same seed gives the same result", "{e}");
}
