//! Exercise 9.2 — the belief update (Bayes filter).
//!
//! A POMDP agent does not know its state; it keeps a *belief* b, a probability for each
//! state. After doing action `a` and observing `o` the new belief is
//!
//! ```text
//! b'(s') = O(a, s', o) Σ_s T(s, a, s') b(s)  /  P(o | b, a)
//! ```
//!
//! where `P(o | b, a)` is the sum of the numerator over s' (it makes b' sum to one). When
//! that sum is zero the observation cannot happen and there is no new belief.
//!
//! Fill in `belief_update` with dense vectors. Useful pieces of
//! `piano_uncertainty::pomdp::Pomdp`: `num_states()`, `transition_table(a).row(s)` (next
//! states and probabilities, two slices) and `observation_table(a).get(s', o)`. Run the
//! tests with `cargo test -p piano-exercises --features unsolved -- m09_belief_update`.

use piano_uncertainty::pomdp::Pomdp;

/// The belief after doing `a` in belief `b` and observing `o`, or `None` when `o` is
/// impossible.
pub fn belief_update(pomdp: &Pomdp, b: &[f64], a: usize, o: usize) -> Option<Vec<f64>> {
    // Hint: first predict, pred[s'] = Σ_s T(s, a, s') b(s) (walk the rows of the states
    // with b(s) > 0), then weigh by O(a, s', o), then normalise.
    todo!("the belief after action {a} and observation {o}")
}

#[cfg(test)]
mod tests {
    use super::belief_update;
    use piano_uncertainty::pomdp::{Belief, BeliefUpdater, ModelOptions, examples, parse_pomdp};

    #[test]
    fn the_tiger_growls() {
        let p = examples::tiger();
        // Listening (action 0) and hearing the tiger on the left (observation 0).
        let b = belief_update(&p, &[0.5, 0.5], 0, 0).expect("a possible observation");
        assert!(
            (b[0] - 0.85).abs() < 1e-12 && (b[1] - 0.15).abs() < 1e-12,
            "{b:?}"
        );
        // Twice: 0.85² / (0.85² + 0.15²).
        let b2 = belief_update(&p, &b, 0, 0).unwrap();
        assert!((b2[0] - 0.7225 / 0.745).abs() < 1e-12, "{b2:?}");
        // Opening a door resets the problem: back to ½, ½ whatever was heard.
        let b3 = belief_update(&p, &b2, 1, 1).unwrap();
        assert!((b3[0] - 0.5).abs() < 1e-12, "{b3:?}");
    }

    #[test]
    fn impossible_observations_give_none() {
        // In 4x3.95, state 3 (the +1 corner) is observed as `good` (observation 4) only.
        let p = parse_pomdp(
            include_str!("../../../../fixtures/pomdp/4x3.95.POMDP"),
            "4x3.95.POMDP",
            &ModelOptions::default(),
        )
        .unwrap();
        let mut certain = vec![0.0; 11];
        certain[0] = 1.0;
        // From the top-left corner, going north (action 0) cannot reach the +1 state.
        assert_eq!(belief_update(&p, &certain, 0, 4), None);
    }

    #[test]
    fn agrees_with_the_bayes_filter_of_piano() {
        let p = parse_pomdp(
            include_str!("../../../../fixtures/pomdp/4x3.95.POMDP"),
            "4x3.95.POMDP",
            &ModelOptions::default(),
        )
        .unwrap();
        let mut u = BeliefUpdater::new(&p);
        let mut x = 0.7f64;
        let mut rand = || {
            x = (x * 9301.0 + 49297.0) % 233280.0;
            x / 233280.0
        };
        for _ in 0..40 {
            let raw: Vec<f64> = (0..p.num_states()).map(|_| rand()).collect();
            let total: f64 = raw.iter().sum();
            let b: Vec<f64> = raw.iter().map(|v| v / total).collect();
            for a in 0..p.num_actions() {
                for o in 0..p.num_observations() {
                    let want = u
                        .update(&p, &Belief::from_dense(&b), a, o)
                        .map(|(post, _)| post.to_dense(p.num_states()));
                    let got = belief_update(&p, &b, a, o);
                    match (got, want) {
                        (None, None) => {}
                        (Some(g), Some(w)) => {
                            for s in 0..p.num_states() {
                                assert!(
                                    (g[s] - w[s]).abs() < 1e-12,
                                    "a {a} o {o} state {s}: {} vs {}",
                                    g[s],
                                    w[s]
                                );
                            }
                        }
                        (g, w) => panic!("a {a} o {o}: got {g:?}, want {w:?}"),
                    }
                }
            }
        }
    }
}
