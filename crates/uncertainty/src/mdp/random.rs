//! Random MDPs: large, seeded test and benchmark models.

use crate::mdp::{Mdp, Transition};
use piano_cspace::Rng;
use rand::RngExt;

/// A random MDP with `states` states and `actions` actions, discount 0.95: each action
/// leads from each state to 1–5 uniformly drawn successors with random probabilities and
/// rewards in [−1, 1); every `terminal_every`-th state (when given) has no action, so it
/// is terminal. All draws come from `rng`, so a seed fixes the model.
///
/// # Panics
/// When `states` or `actions` is 0.
pub fn random_mdp(
    states: usize,
    actions: usize,
    terminal_every: Option<usize>,
    rng: &mut dyn Rng,
) -> Mdp {
    assert!(
        states > 0 && actions > 0,
        "a random MDP needs states and actions"
    );
    let mut transitions = Vec::new();
    for from in 0..states {
        if terminal_every.is_some_and(|k| k > 0 && from % k == 0) {
            continue;
        }
        for action in 0..actions {
            let k = rng.random_range(1..=5);
            let weights: Vec<f64> = (0..k).map(|_| rng.random_range(0.1..1.0)).collect();
            let total: f64 = weights.iter().sum();
            for w in weights {
                transitions.push(Transition {
                    from,
                    action,
                    to: rng.random_range(0..states),
                    probability: w / total,
                    reward: rng.random_range(-1.0..1.0),
                });
            }
        }
    }
    let state_names = (0..states).map(|s| format!("s{s}")).collect();
    let action_names = (0..actions).map(|a| format!("a{a}")).collect();
    Mdp::new(state_names, action_names, &transitions, 0.95)
        .expect("rows of normalised weights sum to one")
}
