//! Exercise 4.2 — RRT*'s choose-parent step.
//!
//! A new state `x_new` has a near set: tree states with their cost-to-come `cost` and the
//! cost `edge` of the motion from each to `x_new`. Plain RRT would keep the nearest state
//! as the parent; RRT* takes the candidate through which `x_new` is reached most cheaply
//! (`cost + edge`) **by a valid motion**. Motion checks are the expensive part, so check
//! lazily, as OMPL's and piano's RRT* do: visit the candidates in order of `cost + edge`
//! (ties: the earlier candidate first) and stop at the first whose motion is valid — it
//! is the best valid one, and usually only one motion is checked.
//!
//! Run the tests with `cargo test -p piano-exercises --features unsolved -- m04_choose_parent`.

/// A member of the near set.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Candidate {
    /// Cost-to-come of the tree state.
    pub cost: f64,
    /// Cost of the motion from it to the new state.
    pub edge: f64,
}

/// The index of the best parent and its cost-to-come for the new state, or `None` when
/// no candidate's motion is valid. `motion_valid(i)` checks candidate `i`'s motion; call
/// it as few times as possible, in the order described above.
pub fn choose_parent(
    near: &[Candidate],
    motion_valid: &mut dyn FnMut(usize) -> bool,
) -> Option<(usize, f64)> {
    // Hint: sort the indices by cost + edge with a stable sort, then check in that order.
    let _ = (near, motion_valid);
    todo!("the cheapest candidate with a valid motion, checked lazily")
}

#[cfg(test)]
mod tests {
    use super::{Candidate, choose_parent};
    use piano_cspace::seeded_rng;
    use rand::RngExt;

    fn c(cost: f64, edge: f64) -> Candidate {
        Candidate { cost, edge }
    }

    #[test]
    fn the_cheapest_total_wins_not_the_nearest() {
        // Candidate 0 is nearest (edge 1) but far from the root; candidate 1 is the way.
        let near = [c(10.0, 1.0), c(2.0, 3.0), c(6.0, 2.0)];
        let mut checked = Vec::new();
        let got = choose_parent(&near, &mut |i| {
            checked.push(i);
            true
        });
        assert_eq!(got, Some((1, 5.0)));
        assert_eq!(
            checked,
            vec![1],
            "only the best candidate's motion needs a check"
        );
    }

    #[test]
    fn blocked_motions_are_skipped_in_cost_order() {
        let near = [c(10.0, 1.0), c(2.0, 3.0), c(6.0, 2.0), c(0.0, 9.5)];
        let mut checked = Vec::new();
        let got = choose_parent(&near, &mut |i| {
            checked.push(i);
            i == 0 || i == 3
        });
        assert_eq!(got, Some((3, 9.5)));
        assert_eq!(checked, vec![1, 2, 3]);
    }

    #[test]
    fn ties_go_to_the_earlier_candidate_and_nothing_valid_is_none() {
        let near = [c(1.0, 2.0), c(2.0, 1.0), c(0.5, 2.5)];
        assert_eq!(choose_parent(&near, &mut |_| true), Some((0, 3.0)));
        assert_eq!(choose_parent(&near, &mut |_| false), None);
        assert_eq!(choose_parent(&[], &mut |_| true), None);
    }

    #[test]
    fn matches_the_exhaustive_rule_and_checks_no_more_than_needed() {
        let mut rng = seeded_rng(4);
        for _ in 0..500 {
            let m = rng.random_range(0..12usize);
            let near: Vec<Candidate> = (0..m)
                .map(|_| c(rng.random_range(0..8) as f64, rng.random_range(1..5) as f64))
                .collect();
            let valid: Vec<bool> = (0..m).map(|_| rng.random::<f64>() < 0.4).collect();
            // Exhaustive: the valid candidate of least total, the first among equals.
            let mut want: Option<(usize, f64)> = None;
            for (i, n) in near.iter().enumerate() {
                if valid[i] && want.is_none_or(|(_, t)| n.cost + n.edge < t) {
                    want = Some((i, n.cost + n.edge));
                }
            }
            let mut checks = 0;
            let got = choose_parent(&near, &mut |i| {
                checks += 1;
                valid[i]
            });
            assert_eq!(got, want, "{near:?} {valid:?}");
            // Exactly the candidates cheaper than the answer (and the answer) are checked.
            let needed = match want {
                Some((w, t)) => near
                    .iter()
                    .enumerate()
                    .filter(|&(i, n)| n.cost + n.edge < t || (n.cost + n.edge == t && i <= w))
                    .count(),
                None => m,
            };
            assert_eq!(checks, needed, "{near:?} {valid:?}");
        }
    }
}
