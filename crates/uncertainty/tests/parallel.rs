//! Value iteration gives bit-identical values, policies and residuals on 1, 2, 3 and 8
//! threads (more threads than this machine has cores included).

use piano_cspace::seeded_rng;
use piano_uncertainty::mdp::{ValueIterationParams, random_mdp, value_iteration};

#[test]
fn value_iteration_is_bit_identical_on_any_number_of_threads() {
    // 20 000 states, 4 actions, every 97th state terminal: large enough to split.
    let mdp = random_mdp(20_000, 4, Some(97), &mut seeded_rng(7));
    let params = ValueIterationParams {
        epsilon: 1e-4,
        ..ValueIterationParams::default()
    };
    let solve = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| value_iteration(&mdp, &params))
    };
    let one = solve(1);
    assert!(one.converged);
    for threads in [2, 3, 8] {
        let many = solve(threads);
        let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
        assert_eq!(bits(&one.values), bits(&many.values), "{threads} threads");
        assert_eq!(one.policy, many.policy, "{threads} threads");
        assert_eq!(one.iterations, many.iterations, "{threads} threads");
        assert_eq!(one.residual.to_bits(), many.residual.to_bits());
    }
}

/// PBVI's rounds of backups run in parallel: the vectors (actions and values as bits), the
/// bounds and the trace's bounds are the same on 1, 2, 3 and 8 threads.
#[test]
fn pbvi_is_bit_identical_on_any_number_of_threads() {
    use piano_uncertainty::Budget;
    use piano_uncertainty::pomdp::{ModelOptions, PbviParams, pbvi, read_pomdp_file};
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/pomdp/hallway.POMDP");
    let pomdp = read_pomdp_file(path, &ModelOptions::default()).unwrap();
    let params = PbviParams {
        budget: Budget::iterations(4),
        backups_per_expansion: 2,
        max_beliefs: 200,
        ..PbviParams::default()
    };
    let solve = |threads: usize| {
        let s = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| pbvi(&pomdp, &params, &mut seeded_rng(3)).unwrap());
        let vectors: Vec<(usize, Vec<u64>)> = s
            .policy
            .vectors
            .iter()
            .map(|a| (a.action, a.values.iter().map(|x| x.to_bits()).collect()))
            .collect();
        let trace: Vec<(Option<u64>, usize, usize)> = s
            .trace
            .iter()
            .map(|t| (t.lower_bound.map(f64::to_bits), t.iterations, t.vectors))
            .collect();
        (
            vectors,
            s.lower_bound.map(f64::to_bits),
            s.iterations,
            trace,
        )
    };
    let one = solve(1);
    assert!(one.0.len() > 1, "PBVI found more than one vector");
    for threads in [2, 3, 8] {
        assert_eq!(one, solve(threads), "{threads} threads");
    }
}
