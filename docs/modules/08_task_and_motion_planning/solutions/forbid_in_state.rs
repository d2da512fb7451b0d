//! Exercise 8.1 — the "forbid this action in this state" constraint (TMKit's default).
//!
//! When the motion planner cannot refine an action, TMKit's loop tells the task planner
//! not to propose that action again *in the symbolic state where it failed*. For SATPlan
//! this is one clause per step t: `¬a@t ∨ ¬f₁@t ∨ … ∨ ¬fₙ@t ∨ g₁@t ∨ … ∨ gₘ@t`, where the
//! fᵢ are the facts true in the state and the gⱼ the facts false in it — the action may
//! occur at t only if the state at t differs from the failed one somewhere.
//!
//! piano-task takes such a clause as `PlanConstraint::ActionWhen { op, holds, absent }`
//! (see `piano_task::SatSession::add_constraint`). Build it from the state, a bitset of
//! facts (`piano_task::task::true_facts`, `piano_task::task::has`). Run the tests with
//! `cargo test -p piano-exercises --features unsolved -- m08_forbid_in_state`.

use piano_task::task::{has, true_facts};
use piano_task::{PlanConstraint, Task};

/// The constraint that forbids operator `op` of `task` in exactly the state `state`.
pub fn forbid_in_state(task: &Task, op: usize, state: &[u64]) -> PlanConstraint {
    // The true facts must all hold; every other fact must stay false: a state with one
    // fact more or less is another state, where the action may still succeed.
    let holds: Vec<u32> = true_facts(state).collect();
    let absent: Vec<u32> = (0..task.facts.len() as u32)
        .filter(|&f| !has(state, f))
        .collect();
    PlanConstraint::ActionWhen { op, holds, absent }
}

#[cfg(test)]
mod tests {
    use super::forbid_in_state;
    use piano_task::task::{has, true_facts};
    use piano_task::{PlanConstraint, SatParams, SatSession, SatStatus, Task};

    /// `blocked` with two blocks (fixtures/tamp/blocked): a must go into the red region,
    /// where b stands on r1.
    fn blocked() -> Task {
        let root =
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/tamp/blocked");
        let read = |f: &str| std::fs::read_to_string(root.join(f)).unwrap();
        piano_task::load(
            &read("domain.pddl"),
            "domain.pddl",
            &read("blocked-2.pddl"),
            "blocked-2.pddl",
        )
        .unwrap()
    }

    /// Replays `plan` on the PDDL text itself with piano-task's validator (which works on
    /// the parsed domain and problem, not on the ground task SATPlan used) and panics
    /// unless it is applicable step by step and reaches the goal.
    fn assert_valid_on_the_pddl(task: &Task, plan: &[usize]) {
        let root =
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/tamp/blocked");
        let read = |f: &str| std::fs::read_to_string(root.join(f)).unwrap();
        let domain = piano_task::pddl::parse_domain(&read("domain.pddl"), "domain.pddl").unwrap();
        let problem =
            piano_task::pddl::parse_problem(&read("blocked-2.pddl"), "blocked-2.pddl", &domain)
                .unwrap();
        let text: Vec<&str> = plan
            .iter()
            .map(|&o| task.operators[o].name.as_str())
            .collect();
        let steps = piano_task::pddl::parse_plan(&text.join("\n"), "plan").unwrap();
        let report = piano_task::validate_pddl(&domain, &problem, &steps)
            .unwrap_or_else(|e| panic!("{text:?} is not a plan of blocked-2: {e}"));
        assert_eq!(report.length, plan.len());
    }

    fn op(task: &Task, name: &str) -> usize {
        task.operators.iter().position(|o| o.name == name).unwrap()
    }

    /// The states a plan passes through, the initial one first.
    fn states(task: &Task, plan: &[usize]) -> Vec<Vec<u64>> {
        let mut out = vec![task.initial_state()];
        for &o in plan {
            let mut s = out.last().unwrap().clone();
            assert!(task.applicable(o, &s));
            task.apply(o, &mut s);
            out.push(s);
        }
        out
    }

    #[test]
    fn the_clause_names_the_whole_state() {
        let task = blocked();
        let pick = op(&task, "(pick a g0 grey)");
        let place = op(&task, "(place a r0 red)");
        let s = &states(&task, &[pick])[1];
        let PlanConstraint::ActionWhen {
            op: o,
            holds,
            absent,
        } = forbid_in_state(&task, place, s)
        else {
            panic!("expected an ActionWhen constraint");
        };
        assert_eq!(o, place);
        let mut holds = holds;
        holds.sort_unstable();
        assert_eq!(
            holds,
            true_facts(s).collect::<Vec<_>>(),
            "holds: every true fact"
        );
        // absent: every other fact, so that a state with one more fact is a different state
        let mut absent = absent;
        absent.sort_unstable();
        let others: Vec<u32> = (0..task.facts.len() as u32)
            .filter(|&f| !has(s, f))
            .collect();
        assert_eq!(absent, others, "absent: every false fact");
    }

    #[test]
    fn satplan_never_proposes_the_action_in_that_state_again() {
        let task = blocked();
        let mut session = SatSession::new(
            &task,
            &SatParams {
                max_steps: 8,
                ..Default::default()
            },
        )
        .unwrap();
        // Forbid every placement of a in the red region in the state where a was just
        // picked from g0 with b still on r1, as TMKit's loop does after each failure.
        let pick = op(&task, "(pick a g0 grey)");
        let s = states(&task, &[pick])[1].clone();
        let forbidden: Vec<usize> = ["(place a r0 red)", "(place a r1 red)", "(place a r2 red)"]
            .iter()
            .filter(|n| task.operators.iter().any(|o| o.name == **n))
            .map(|n| op(&task, n))
            .collect();
        for &o in &forbidden {
            session.add_constraint(forbid_in_state(&task, o, &s));
        }
        let r = session.next_plan();
        assert_eq!(r.status, SatStatus::Solved);
        // still a plan of the problem, checked independently of the SAT encoding
        assert_valid_on_the_pddl(&task, &r.plan);
        let along = states(&task, &r.plan);
        for (i, &o) in r.plan.iter().enumerate() {
            assert!(
                !(forbidden.contains(&o) && along[i] == s),
                "{} proposed again in the forbidden state",
                task.operators[o].name
            );
        }
        // the shortest plan now moves something first: longer than the 2 actions of
        // (pick a g0 grey) (place a r0 red)
        assert!(r.plan.len() > 2, "{:?}", r.plan);
        // and the action itself is not banned everywhere: in another state it is fine
        assert!(r.plan.iter().any(|o| forbidden.contains(o)));
    }
}
