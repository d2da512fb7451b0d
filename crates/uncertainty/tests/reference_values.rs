//! The solvers against values from outside: SARSOP's bounds on the classic models
//! (measured with SARSOP on this machine kind, `fixtures/pomdp/SOURCE.md`), and a
//! simulated comparison of POMCP with the optimal policy on Tiger.

use piano_uncertainty::Budget;
use piano_uncertainty::pomdp::{
    AlphaController, AlphaPolicy, BoundParams, ModelOptions, PbviParams, PerseusParams, Pomcp,
    PomcpParams, Pomdp, Rollout, SarsopParams, SimulationParams, blind, fib, pbvi, perseus, qmdp,
    read_pomdp_file, sarsop, simulate,
};
use std::path::PathBuf;

fn fixture(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../fixtures/pomdp")
        .join(name)
}

fn model(name: &str) -> Pomdp {
    read_pomdp_file(fixture(name), &ModelOptions::default()).unwrap_or_else(|e| panic!("{e}"))
}

/// (file, SARSOP's lower bound, SARSOP's upper bound) at the initial belief.
const REFERENCE: &[(&str, f64, f64)] = &[
    ("tiger.95.POMDP", 19.3711, 19.3721),
    ("4x3.95.POMDP", 1.8899, 1.8909),
    ("cheese.95.POMDP", 3.4853, 3.4862),
    ("shuttle.95.POMDP", 32.889, 32.890),
    ("paint.95.POMDP", 3.2936, 3.2946),
    ("stand-tiger.95.POMDP", 50.377, 50.378),
];

/// Half a unit of the last printed digit of the reference values.
const PRINTED: f64 = 5e-4;

fn solve(p: &Pomdp, gap: f64) -> (f64, f64, AlphaPolicy, bool) {
    let params = SarsopParams {
        budget: Budget::iterations(20_000),
        target_gap: gap,
        ..SarsopParams::default()
    };
    let (s, _) = sarsop(p, &params).unwrap();
    (
        s.lower_bound.unwrap(),
        s.upper_bound.unwrap(),
        s.policy,
        s.converged,
    )
}

#[test]
fn bounded_solver_brackets_sarsop_on_the_classic_models() {
    for &(file, ref_lb, ref_ub) in REFERENCE {
        let p = model(file);
        let (lb, ub, policy, converged) = solve(&p, 1e-3);
        assert!(converged, "{file}: gap {} not closed", ub - lb);
        assert!(ub - lb <= 1e-2, "{file}: gap {}", ub - lb);
        // V* lies in both intervals, so they must overlap.
        assert!(
            lb <= ref_ub + PRINTED && ub >= ref_lb - PRINTED,
            "{file}: [{lb}, {ub}] vs SARSOP [{ref_lb}, {ref_ub}]"
        );
        // The policy's vectors guarantee the lower bound.
        assert!(
            (policy.value(p.initial_belief()) - lb).abs() < 1e-9,
            "{file}"
        );
    }
}

#[test]
fn rocksample_4_4_reaches_its_known_value() {
    // SARSOP closes RockSample(4,4) at 17.9245.
    let p = model("RockSample_4_4.pomdp");
    let (lb, ub, _, converged) = solve(&p, 1e-2);
    assert!(converged, "gap {}", ub - lb);
    assert!(lb <= 17.9245 + 1e-4 && ub >= 17.9245 - 1e-4, "[{lb}, {ub}]");
}

#[test]
fn cheap_bounds_are_ordered_around_the_reference() {
    let params = BoundParams::default();
    for &(file, ref_lb, ref_ub) in REFERENCE {
        let p = model(file);
        let q = qmdp(&p, &params).unwrap().upper_bound.unwrap();
        let f = fib(&p, &params).unwrap().upper_bound.unwrap();
        let b = blind(&p, &params).unwrap().lower_bound.unwrap();
        assert!(b <= ref_ub + PRINTED, "{file}: blind {b}");
        assert!(
            f >= ref_lb - PRINTED && f <= q + 1e-9,
            "{file}: fib {f} qmdp {q}"
        );
    }
}

#[test]
fn point_based_lower_bounds_stay_below_the_reference() {
    for &(file, _, ref_ub) in &REFERENCE[..3] {
        let p = model(file);
        let params = PbviParams {
            budget: Budget::iterations(10),
            backups_per_expansion: 5,
            max_beliefs: 200,
            ..Default::default()
        };
        let lb = pbvi(&p, &params, &mut piano_cspace::seeded_rng(1))
            .unwrap()
            .lower_bound
            .unwrap();
        assert!(lb <= ref_ub + PRINTED, "{file}: pbvi {lb}");
        let params = PerseusParams {
            budget: Budget::iterations(60),
            beliefs: 300,
            ..Default::default()
        };
        let lb = perseus(&p, &params, &mut piano_cspace::seeded_rng(1))
            .unwrap()
            .lower_bound
            .unwrap();
        assert!(lb <= ref_ub + PRINTED, "{file}: perseus {lb}");
    }
}

#[test]
fn pomcp_on_tiger_earns_what_the_optimal_policy_earns() {
    let p = model("tiger.95.POMDP");
    let (_, _, optimal, _) = solve(&p, 1e-3);
    // The same 200 episodes of 20 steps (the world's random streams are shared).
    let sim = SimulationParams {
        runs: 200,
        steps: 20,
        seed: 11,
    };
    let best = simulate(&p, &mut AlphaController::new(&p, &optimal), &sim);
    // 1000 simulations per step, leaves valued by the MDP (a fully observable rollout),
    // UCB constant 30 (about a quarter of Tiger's reward range of 110).
    let params = PomcpParams {
        simulations: 1000,
        horizon_epsilon: 0.1,
        exploration: Some(30.0),
        rollout: Rollout::Mdp,
        ..PomcpParams::default()
    };
    let mut pomcp = Pomcp::new(&p, params);
    let online = simulate(&p, &mut pomcp, &sim);
    assert!(
        best.contains(online.mean),
        "POMCP {:.3} ± {:.3} vs optimal {:.3} ± {:.3}",
        online.mean,
        online.ci95,
        best.mean,
        best.ci95
    );
}

#[test]
fn compressed_models_read_like_plain_ones() {
    let a = model("tiger.95.POMDP");
    let b = model("tiger.95.POMDP.gz");
    assert_eq!(a.num_states(), b.num_states());
    for act in 0..a.num_actions() {
        assert_eq!(a.transition_table(act), b.transition_table(act));
        assert_eq!(a.rewards(act), b.rewards(act));
    }
}

#[test]
fn mini_hall2_is_rejected_by_default_and_terminal_when_repaired() {
    let path = fixture("mini-hall2.pomdp");
    let e = read_pomdp_file(&path, &ModelOptions::default())
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("mini-hall2.pomdp") && e.contains("T: 0 : 12 sums to 0"),
        "{e}"
    );
    let p = read_pomdp_file(
        &path,
        &ModelOptions {
            repair_rows: true,
            ..ModelOptions::default()
        },
    )
    .unwrap();
    assert_eq!(p.terminal_rows(), 3);
    // Reaching the goal (state 12) pays 1 once and ends the episode: the value is below 1.
    let (lb, ub, _, _) = solve(&p, 1e-3);
    assert!(lb > 0.0 && ub < 1.0 && ub - lb <= 1e-3, "[{lb}, {ub}]");
}
