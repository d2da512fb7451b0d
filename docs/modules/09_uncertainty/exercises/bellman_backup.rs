//! Exercise 9.1 — the Bellman backup.
//!
//! Value iteration repeats one operation over every state: the *Bellman backup*
//!
//! ```text
//! V(s) ← max_a  Q(s, a),   Q(s, a) = R(s, a) + γ Σ_{s'} T(s, a, s') V(s')
//! ```
//!
//! over the actions available in `s` (those whose transition row is not empty). A
//! terminal state (no available action) is worth 0 and has no action.
//!
//! Fill in `bellman_backup`. Useful pieces of `piano_uncertainty::mdp::Mdp`:
//! `num_actions()`, `is_available(s, a)`, `reward(s, a)`, `discount()`, and
//! `transition_table(a).row(s)`, which returns the next states and their probabilities
//! as two slices. Run the tests with
//! `cargo test -p piano-exercises --features unsolved -- m09_bellman_backup`.

use piano_uncertainty::mdp::Mdp;

/// The backed-up value of state `s` and the action that achieves it (ties to the lowest
/// action index); `(0.0, None)` when `s` is terminal.
pub fn bellman_backup(mdp: &Mdp, values: &[f64], s: usize) -> (f64, Option<usize>) {
    // Hint: loop over the actions, skip unavailable ones, compute Q(s, a) from the
    // transition row, and keep the best (use `>` so that ties keep the lowest action).
    todo!("the Bellman backup of state {s}")
}

#[cfg(test)]
mod tests {
    use super::bellman_backup;
    use piano_uncertainty::mdp::{GridWorld, Mdp, Transition};

    fn sweep_to_convergence(mdp: &Mdp) -> Vec<f64> {
        let mut v = vec![0.0; mdp.num_states()];
        for _ in 0..10_000 {
            let next: Vec<f64> = (0..mdp.num_states())
                .map(|s| bellman_backup(mdp, &v, s).0)
                .collect();
            let change = next
                .iter()
                .zip(&v)
                .map(|(a, b)| (a - b).abs())
                .fold(0.0, f64::max);
            v = next;
            if change < 1e-12 {
                break;
            }
        }
        v
    }

    #[test]
    fn a_hand_made_mdp() {
        // From `a`, `go` reaches `b` (reward 1) or stays (reward 0) with probability ½ each;
        // `stay` earns 0.5. `b` is terminal.
        let t = |from, action, to, probability, reward| Transition {
            from,
            action,
            to,
            probability,
            reward,
        };
        let mdp = Mdp::new(
            vec!["a".into(), "b".into()],
            vec!["go".into(), "stay".into()],
            &[
                t(0, 0, 1, 0.5, 1.0),
                t(0, 0, 0, 0.5, 0.0),
                t(0, 1, 0, 1.0, 0.5),
            ],
            0.9,
        )
        .unwrap();
        // With V = (2, 0): Q(a, go) = ½ (1 + 0.9·0) + ½ (0 + 0.9·2) = 1.4, Q(a, stay) = 0.5 + 0.9·2 = 2.3.
        let (v, a) = bellman_backup(&mdp, &[2.0, 0.0], 0);
        assert!((v - 2.3).abs() < 1e-12, "got {v}");
        assert_eq!(a, Some(1));
        let (v, a) = bellman_backup(&mdp, &[0.0, 0.0], 0);
        assert!((v - 0.5).abs() < 1e-12, "got {v}");
        assert_eq!(a, Some(0), "ties go to the lowest action");
        // A terminal state is worth nothing and has no action.
        assert_eq!(bellman_backup(&mdp, &[7.0, 3.0], 1), (0.0, None));
    }

    #[test]
    fn agrees_with_piano_on_random_values() {
        let g = GridWorld::russell_norvig().to_mdp();
        let mut x = 0.3f64;
        for _ in 0..50 {
            let values: Vec<f64> = (0..g.mdp.num_states())
                .map(|_| {
                    x = (x * 9301.0 + 49297.0) % 233280.0;
                    x / 233280.0 * 4.0 - 2.0
                })
                .collect();
            for s in 0..g.mdp.num_states() {
                let (want, wa) = g.mdp.backup(s, &values);
                let (got, ga) = bellman_backup(&g.mdp, &values, s);
                assert!(
                    (got - want).abs() < 1e-12,
                    "state {s}: got {got}, want {want}"
                );
                if let (Some(ga), Some(wa)) = (ga, wa) {
                    let q = g.mdp.q_value(s, ga, &values);
                    assert!(
                        (q - g.mdp.q_value(s, wa, &values)).abs() < 1e-12,
                        "state {s}: action {ga} is not greedy"
                    );
                } else {
                    assert_eq!(ga, wa);
                }
            }
        }
    }

    #[test]
    fn value_iteration_with_your_backup_reproduces_the_textbook() {
        // Russell & Norvig, AIMA Figure 17.3: the 4×3 world with R = −0.04, γ = 1.
        let g = GridWorld::russell_norvig().to_mdp();
        let v = sweep_to_convergence(&g.mdp);
        let want = [
            ("(1,3)", 0.812),
            ("(2,3)", 0.868),
            ("(3,3)", 0.918),
            ("(1,2)", 0.762),
            ("(3,2)", 0.660),
            ("(1,1)", 0.705),
            ("(2,1)", 0.655),
            ("(3,1)", 0.611),
            ("(4,1)", 0.388),
        ];
        for (name, u) in want {
            let s = g.mdp.state_names().iter().position(|n| n == name).unwrap();
            assert!((v[s] - u).abs() < 5e-4, "{name}: {} vs {u}", v[s]);
        }
    }
}
