//! The bounded solver's reported lower bound is what its policy earns (issue 21).
//!
//! Three checks on every fixture model, and (ignored, needs the shared data) on the larger
//! models of `../shared/benchmarks/pomdp`:
//!
//! 1. **Promise kept one step later.** At every belief the greedy controller reaches in
//!    seeded episodes, the best vector α (action a) satisfies
//!    `α·b ≤ R(b,a) + γ Σ_o P(o|b,a) V_Γ(b_ao)`. This is exact (no sampling noise) and is
//!    the induction step of "the greedy policy earns at least `V_Γ(b₀)`". It failed when
//!    pruning dropped the best vectors of the tree's unexpanded beliefs, which the kept
//!    vectors' plans continue with (RockSample(7,8): 251 of 2000 reached beliefs, by up
//!    to 1.4). Since the fix it holds exactly at the tree's beliefs; it is asserted on the
//!    fixtures, and printed for the larger models.
//! 2. **Simulated return against the bounds.** The mean discounted return of seeded
//!    100-step episodes is not significantly below the lower bound nor above the upper
//!    bound: `mean + Z·SE ≥ LB − tail_low` and `mean − Z·SE ≤ UB + tail_high`, with
//!    `Z = 3` (one-sided level 0.13% per check) and the truncation tails
//!    `γ^T max(0, max α)` and `γ^T max(0, −max_α min_s α(s))`: a T-step return misses
//!    `γ^T V(b_T)`, which the vectors bound on both sides.
//! 3. **The saved policy is the policy.** The `.policy` XML, and its gzip-compressed
//!    form, read back equal the in-process policy and choose the same action at every
//!    reached belief.
//!
//! Budgets are iterations (trials), never seconds, so every run is reproducible.

use piano_uncertainty::Budget;
use piano_uncertainty::pomdp::{
    AlphaController, AlphaPolicy, Belief, BeliefUpdater, ModelOptions, PolicyEncoding, Pomdp,
    SarsopParams, SimulationParams, Successor, read_pomdp_file, sarsop, simulate,
};
use rand::RngExt;
use std::path::{Path, PathBuf};

/// Standard errors the simulated mean may fall short of a bound.
const Z: f64 = 3.0;

fn read(path: &Path) -> Pomdp {
    let options = ModelOptions {
        repair_rows: true,
        ..ModelOptions::default()
    };
    read_pomdp_file(path, &options).unwrap_or_else(|e| panic!("{e}"))
}

/// `R(b,a) + γ Σ_o P(o|b,a) V_Γ(b_ao)`.
fn q_value(
    p: &Pomdp,
    policy: &AlphaPolicy,
    up: &mut BeliefUpdater,
    succ: &mut Vec<Successor>,
    b: &Belief,
    a: usize,
) -> f64 {
    up.successors(p, b, a, succ);
    let future: f64 = succ
        .iter()
        .map(|s| s.probability * policy.value(&s.belief))
        .sum();
    b.dot(p.rewards(a)) + p.discount() * future
}

/// Beliefs the greedy controller reaches in `episodes` seeded episodes of `steps` steps.
fn reached_beliefs(p: &Pomdp, policy: &AlphaPolicy, episodes: usize, steps: usize) -> Vec<Belief> {
    let mut rng = piano_cspace::seeded_rng(7);
    let mut up = BeliefUpdater::new(p);
    let mut out = Vec::new();
    let draw = |idx: &[u32], val: &[f64], u: f64| -> Option<usize> {
        let mut u = u;
        for (&j, &q) in idx.iter().zip(val) {
            if u < q {
                return Some(j as usize);
            }
            u -= q;
        }
        idx.last().map(|&j| j as usize)
    };
    for _ in 0..episodes {
        let mut b = p.initial_belief().clone();
        let mut s = b.sample_state(&mut rng);
        for _ in 0..steps {
            out.push(b.clone());
            let a = policy.action(&b);
            let (idx, val) = p.transition_table(a).row(s);
            let Some(next) = draw(idx, val, rng.random()) else {
                break;
            };
            let (oidx, oval) = p.observation_table(a).row(next);
            let Some(o) = draw(oidx, oval, rng.random()) else {
                break;
            };
            match up.update(p, &b, a, o) {
                Some((nb, _)) => b = nb,
                None => break,
            }
            s = next;
        }
    }
    out
}

struct Case {
    name: String,
    trials: usize,
    runs: usize,
    /// Assert check 1 at every reached belief. It is exact only at the beliefs of the
    /// solver's tree (where each vector was made); beyond them a vector's continuation may
    /// have been pruned, so on the large models only checks 2 and 3 are asserted and the
    /// one-step shortfalls are printed.
    strict: bool,
}

fn check(p: &Pomdp, case: &Case) {
    let name = &case.name;
    let params = SarsopParams {
        budget: Budget::iterations(case.trials),
        ..SarsopParams::default()
    };
    let (s, _) = sarsop(p, &params).unwrap();
    let (lb, ub) = (s.lower_bound.unwrap(), s.upper_bound.unwrap());
    let policy = &s.policy;
    assert!(
        (policy.value(p.initial_belief()) - lb).abs() <= 1e-9 * (1.0 + lb.abs()),
        "{name}: the policy's value at b0 is not the reported lower bound"
    );

    // 1. Every reached belief's best vector keeps its promise one step later.
    let beliefs = reached_beliefs(p, policy, 30, 40);
    let mut up = BeliefUpdater::new(p);
    let mut succ = Vec::new();
    let (mut short, mut worst) = (0, 0.0f64);
    for b in &beliefs {
        let (i, v) = policy.best(b).unwrap();
        let a = policy.vectors[i].action;
        let q = q_value(p, policy, &mut up, &mut succ, b, a);
        if q < v - 1e-9 * (1.0 + v.abs()) {
            short += 1;
            worst = worst.max(v - q);
        }
        assert!(
            !case.strict || q >= v - 1e-9 * (1.0 + v.abs()),
            "{name}: the best vector (action {a}) promises {v} at a reached belief, \
             but acting on it and continuing greedily is worth {q}"
        );
    }

    println!(
        "{name}: LB {lb:.4}, UB {ub:.4}, {} vectors; {short} of {} reached beliefs short by up to {worst:.2e}",
        policy.vectors.len(),
        beliefs.len()
    );

    // 3. The saved policy is the same policy and acts the same.
    let xml = policy.to_xml(name);
    let loaded = AlphaPolicy::from_xml(&xml, "saved.policy").unwrap();
    assert_eq!(
        &loaded, policy,
        "{name}: the XML round trip changed the policy"
    );
    // The gzip-compressed form (a `.policy.gz` file) is the same policy too.
    let mut gz = Vec::new();
    policy
        .write_encoded(name, PolicyEncoding::XmlGzip, &mut gz)
        .unwrap();
    let unpacked = AlphaPolicy::from_bytes(&gz, "saved.policy.gz").unwrap();
    assert_eq!(
        &unpacked, policy,
        "{name}: the gzip round trip changed the policy"
    );
    for b in &beliefs {
        assert_eq!(loaded.action(b), policy.action(b), "{name}");
        assert_eq!(unpacked.action(b), policy.action(b), "{name}");
    }

    // 2. Simulated return against both bounds, in process and after loading.
    let steps = 100;
    let tail = p.discount().powi(steps as i32);
    let max_entry = policy
        .vectors
        .iter()
        .flat_map(|v| v.values.iter().copied())
        .fold(f64::NEG_INFINITY, f64::max);
    let floor = policy
        .vectors
        .iter()
        .map(|v| v.values.iter().copied().fold(f64::INFINITY, f64::min))
        .fold(f64::NEG_INFINITY, f64::max);
    let slack_low = tail * max_entry.max(0.0) + 1e-9;
    let slack_high = tail * (-floor).max(0.0) + 1e-9;
    let sim = SimulationParams {
        runs: case.runs,
        steps,
        seed: 2,
    };
    for (which, pol) in [("in process", policy), ("loaded", &loaded)] {
        let e = simulate(p, &mut AlphaController::new(p, pol), &sim);
        let se = e.std_dev / (e.runs as f64).sqrt();
        assert!(
            e.mean + Z * se >= lb - slack_low,
            "{name} ({which}): simulated {:.4} ± {:.4} (SE) is significantly below the lower bound {lb:.4}",
            e.mean,
            se
        );
        assert!(
            e.mean - Z * se <= ub + slack_high,
            "{name} ({which}): simulated {:.4} ± {:.4} (SE) is significantly above the upper bound {ub:.4}",
            e.mean,
            se
        );
    }
}

fn fixture(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../fixtures/pomdp")
        .join(name)
}

#[test]
fn fixture_policies_earn_their_lower_bound() {
    let cases: &[(&str, usize, usize)] = &[
        ("tiger.95.POMDP", 500, 2000),
        ("tiger.95.POMDP.gz", 50, 500),
        ("4x3.95.POMDP", 500, 1000),
        ("cheese.95.POMDP", 500, 1000),
        ("shuttle.95.POMDP", 500, 1000),
        ("paint.95.POMDP", 500, 1000),
        ("stand-tiger.95.POMDP", 500, 1000),
        ("network.POMDP", 500, 1000),
        ("mini-hall2.pomdp", 100, 1000),
        ("RockSample_4_4.pomdp", 300, 500),
        ("hallway.POMDP", 100, 500),
    ];
    const STRICT: bool = true;
    for &(file, trials, runs) in cases {
        let p = read(&fixture(file));
        check(
            &p,
            &Case {
                name: file.into(),
                trials,
                runs,
                strict: STRICT,
            },
        );
    }
}

/// The shared benchmark set: `../shared/benchmarks/pomdp` next to the workspace, or
/// `PIANO_POMDP_DATA`.
fn shared() -> PathBuf {
    match std::env::var_os("PIANO_POMDP_DATA") {
        Some(p) => PathBuf::from(p),
        None => PathBuf::from(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../../shared/benchmarks/pomdp"
        )),
    }
}

/// Checks one shared model (`file` under the shared set) with `trials` solver trials and
/// `runs` simulated episodes.
fn check_shared(file: &str, trials: usize, runs: usize) {
    let dir = shared();
    assert!(
        dir.is_dir(),
        "{}: the shared POMDP benchmark set is missing",
        dir.display()
    );
    let path = dir.join(file);
    assert!(path.is_file(), "{}: missing", path.display());
    let p = read(&path);
    check(
        &p,
        &Case {
            name: file.into(),
            trials,
            runs,
            strict: false,
        },
    );
}

/// One ignored test per shared model, so that the test runner spreads them over the
/// cores and a failure names its model. Tests named `extended_…` hold the part of the set
/// that takes longest; `.ci/run` skips them (`--skip extended_`) to stay within CI's time, and
/// `cargo test -p piano-uncertainty --test policy_earns_bound -- --ignored` runs them all.
macro_rules! shared_models {
    ($($name:ident: $file:literal, $trials:literal, $runs:literal;)*) => {$(
        #[test]
        #[ignore = "needs ../shared/benchmarks/pomdp"]
        fn $name() {
            check_shared($file, $trials, $runs);
        }
    )*};
}

shared_models! {
    shared_4x4: "pomdp-org/4x4.95.POMDP", 300, 1000;
    // Discount 0.999: the truncation tail γ^100 ≈ 0.9 makes the check loose here.
    shared_aloha_10: "pomdp-org/aloha.10.POMDP", 200, 300;
    shared_milos_aaai97: "pomdp-org/milos-aaai97.POMDP", 300, 500;
    shared_tiger_grid: "pomdp-org/tiger-grid.POMDP", 300, 500;
    extended_shared_4x5x2: "pomdp-org/4x5x2.95.POMDP", 300, 500;
    extended_shared_hallway2: "pomdp-org/hallway2.POMDP", 300, 500;
    extended_shared_tag_avoid: "sarsop/TagAvoid.pomdp", 1500, 1000;
    extended_shared_rocksample_5_5: "zmdp-rocksample/RockSample_5_5.pomdp", 500, 1000;
    extended_shared_rocksample_5_7: "zmdp-rocksample/RockSample_5_7.pomdp", 200, 500;
    // The case. Before the fix: LB 21.13, simulated 20.19 ± 0.25 (SE) at 300 trials.
    shared_rocksample_7_8: "zmdp-rocksample/RockSample_7_8.pomdp.gz", 300, 1000;
}

/// PBVI and Perseus report a lower bound only (the value of their vectors at b₀); their
/// policies must earn it too: the simulated mean (in process and after the gzip round
/// trip) is not significantly below it, with the same `Z` and truncation tail as above.
#[test]
fn pbvi_and_perseus_policies_earn_their_lower_bound() {
    use piano_uncertainty::pomdp::registry::{SolverSettings, solve_by_name};
    let cases: &[(&str, usize, usize)] = &[
        ("tiger.95.POMDP", 8, 2000),
        ("4x3.95.POMDP", 8, 1000),
        ("cheese.95.POMDP", 8, 1000),
        ("network.POMDP", 8, 1000),
        ("RockSample_4_4.pomdp", 4, 500),
    ];
    for &(file, iterations, runs) in cases {
        let p = read(&fixture(file));
        for solver in ["pbvi", "perseus"] {
            let name = format!("{file} ({solver})");
            let settings = SolverSettings {
                budget: Budget::iterations(iterations),
                seed: 3,
                ..SolverSettings::default()
            };
            let s = solve_by_name(solver, &p, &settings).unwrap_or_else(|e| panic!("{name}: {e}"));
            let lb = s
                .lower_bound
                .unwrap_or_else(|| panic!("{name}: no lower bound"));
            let policy = &s.policy;
            assert!(
                (policy.value(p.initial_belief()) - lb).abs() <= 1e-9 * (1.0 + lb.abs()),
                "{name}: the policy's value at b0 is not the reported lower bound"
            );
            let mut gz = Vec::new();
            policy
                .write_encoded(&name, PolicyEncoding::XmlGzip, &mut gz)
                .unwrap();
            let loaded = AlphaPolicy::from_bytes(&gz, "saved.policy.gz").unwrap();
            assert_eq!(&loaded, policy, "{name}: the round trip changed the policy");
            let steps = 100;
            let max_entry = policy
                .vectors
                .iter()
                .flat_map(|v| v.values.iter().copied())
                .fold(f64::NEG_INFINITY, f64::max);
            let slack = p.discount().powi(steps as i32) * max_entry.max(0.0) + 1e-9;
            let sim = SimulationParams {
                runs,
                steps,
                seed: 2,
            };
            for (which, pol) in [("in process", policy), ("loaded", &loaded)] {
                let e = simulate(&p, &mut AlphaController::new(&p, pol), &sim);
                let se = e.std_dev / (e.runs as f64).sqrt();
                println!(
                    "{name} ({which}): LB {lb:.4}, simulated {:.4} ± {:.4} (SE)",
                    e.mean, se
                );
                assert!(
                    e.mean + Z * se >= lb - slack,
                    "{name} ({which}): simulated {:.4} ± {:.4} (SE) is significantly below the lower bound {lb:.4}",
                    e.mean,
                    se
                );
            }
        }
    }
}
