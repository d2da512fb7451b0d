//! Value iteration gives bit-identical values, policies and residuals on 1, 2, 3 and 8
//! threads (more threads than this machine has cores included).

use piano_cspace::seeded_rng;
use piano_uncertainty::mdp::{Mdp, Transition, ValueIterationParams, value_iteration};
use rand::RngExt;

/// A random MDP large enough to be split across threads: `n` states, 4 actions, up to 5
/// successors per action with random probabilities and rewards, some terminal states.
fn random_mdp(n: usize, seed: u64) -> Mdp {
    let mut rng = seeded_rng(seed);
    let mut transitions = Vec::new();
    for from in 0..n {
        if from % 97 == 0 {
            continue; // terminal
        }
        for action in 0..4 {
            let k = rng.random_range(1..=5);
            let weights: Vec<f64> = (0..k).map(|_| rng.random_range(0.1..1.0)).collect();
            let total: f64 = weights.iter().sum();
            for w in weights {
                transitions.push(Transition {
                    from,
                    action,
                    to: rng.random_range(0..n),
                    probability: w / total,
                    reward: rng.random_range(-1.0..1.0),
                });
            }
        }
    }
    let states = (0..n).map(|s| format!("s{s}")).collect();
    let actions = (0..4).map(|a| format!("a{a}")).collect();
    Mdp::new(states, actions, &transitions, 0.95).unwrap()
}

#[test]
fn value_iteration_is_bit_identical_on_any_number_of_threads() {
    let mdp = random_mdp(20_000, 7);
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
