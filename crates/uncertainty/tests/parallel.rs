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
