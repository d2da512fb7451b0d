//! Exercise 8.2 — the "forbid this action while the colliding objects stay" constraint.
//!
//! The strongest of TMKit's three failure constraints. The motion planner reports which
//! movable objects it found in the way; the constraint forbids the failed action in
//! *every* state where those objects are where they are now, whatever else differs (the
//! hand, the other blocks, the history). One failure then prunes many task plans — as
//! long as the collision check named every object that matters.
//!
//! As a `PlanConstraint::ActionWhen { op, holds, absent }`: `holds` is the facts of the
//! failed state that place a colliding object, `absent` is empty. A fact places object
//! `x` when its predicate is the placement predicate (`at` in the planar blocks domain)
//! and its first argument is `x` (`task.fact_atoms[f]` is the predicate and arguments of
//! fact `f`). Run the tests with
//! `cargo test -p piano-exercises --features unsolved -- m08_forbid_while_objects_stay`.

use piano_task::task::true_facts;
use piano_task::{PlanConstraint, Task};

/// The constraint that forbids operator `op` while the objects `colliding` stay where
/// `state` has them; `at` is the predicate whose first argument is the object placed.
pub fn forbid_while_objects_stay(
    task: &Task,
    op: usize,
    state: &[u64],
    at: &str,
    colliding: &[&str],
) -> PlanConstraint {
    // Only where the colliding objects are: every other fact may differ, so one failure
    // rules the action out in all those states at once.
    let holds: Vec<u32> = true_facts(state)
        .filter(|&f| {
            let (pred, args) = &task.fact_atoms[f as usize];
            pred == at
                && args
                    .first()
                    .is_some_and(|x| colliding.contains(&x.as_str()))
        })
        .collect();
    PlanConstraint::ActionWhen {
        op,
        holds,
        absent: Vec::new(),
    }
}

#[cfg(test)]
mod tests {
    use super::forbid_while_objects_stay;
    use piano_task::{PlanConstraint, SatParams, SatSession, SatStatus, Task};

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

    fn fact(task: &Task, name: &str) -> u32 {
        task.facts.iter().position(|f| f == name).unwrap() as u32
    }

    fn after(task: &Task, plan: &[usize]) -> Vec<u64> {
        let mut s = task.initial_state();
        for &o in plan {
            task.apply(o, &mut s);
        }
        s
    }

    #[test]
    fn the_clause_names_only_where_the_colliding_objects_are() {
        let task = blocked();
        let s = after(&task, &[op(&task, "(pick a g0 grey)")]);
        let place = op(&task, "(place a r0 red)");
        let c = forbid_while_objects_stay(&task, place, &s, "at", &["b"]);
        assert_eq!(
            c,
            PlanConstraint::ActionWhen {
                op: place,
                holds: vec![fact(&task, "(at b r1)")],
                absent: vec![]
            }
        );
        // nothing in the way: nothing to hold (the loop then falls back to the state)
        let c = forbid_while_objects_stay(&task, place, &s, "at", &[]);
        assert_eq!(
            c,
            PlanConstraint::ActionWhen {
                op: place,
                holds: vec![],
                absent: vec![]
            }
        );
        // the placement predicate is the caller's: with `inside`, b's region fact
        let c = forbid_while_objects_stay(&task, place, &s, "inside", &["b"]);
        assert_eq!(
            c,
            PlanConstraint::ActionWhen {
                op: place,
                holds: vec![fact(&task, "(inside b red)")],
                absent: vec![]
            }
        );
    }

    #[test]
    fn one_failure_per_red_slot_makes_satplan_move_b_first() {
        let task = blocked();
        let mut session = SatSession::new(
            &task,
            &SatParams {
                max_steps: 8,
                ..Default::default()
            },
        )
        .unwrap();
        let s = after(&task, &[op(&task, "(pick a g0 grey)")]);
        for name in ["(place a r0 red)", "(place a r2 red)"] {
            session.add_constraint(forbid_while_objects_stay(
                &task,
                op(&task, name),
                &s,
                "at",
                &["b"],
            ));
        }
        let r = session.next_plan();
        assert_eq!(r.status, SatStatus::Solved);
        // still a plan of the problem, checked independently of the SAT encoding
        assert_valid_on_the_pddl(&task, &r.plan);
        // Whatever a does before (a detour through another grey slot is a different
        // state, which the state constraint would let through), it cannot go into the
        // red region while b is on r1: b must be picked first.
        let b_moves = r
            .plan
            .iter()
            .position(|&o| o == op(&task, "(pick b r1 red)"));
        let a_in = r
            .plan
            .iter()
            .rposition(|&o| task.operators[o].name.starts_with("(place a r"));
        assert!(b_moves.is_some() && b_moves < a_in, "{:?}", r.plan);
    }
}
