//! Exercise 7.1 — h_add and h_max, the delete-relaxation heuristics.
//!
//! In the delete relaxation an operator only ever adds facts, so a fact, once reached,
//! stays. The cost of reaching fact `f` from state `s` is then defined by a fixpoint:
//!
//! * `cost(f) = 0` if `f` is true in `s`;
//! * `cost(f) = min over operators o adding f of  cost(o) + agg(cost(p) for p in pre(o))`,
//!
//! where `agg` is the **sum** for h_add and the **maximum** for h_max (an operator with no
//! preconditions has `agg = 0`). The heuristic value is `agg` over the goal facts, and
//! `None` when some goal fact cannot be reached at all (a dead end).
//!
//! Fill in `relaxed_cost`. The simplest correct method repeats "for every operator whose
//! preconditions all have a finite cost, lower the costs of its add effects" until nothing
//! changes (Bellman–Ford style); piano's own version is a Dijkstra-like sweep
//! (`crates/task/src/heuristic/relaxed.rs`). Run the tests with
//! `cargo test -p piano-exercises --features unsolved -- m07_h_add`.

/// An operator of a relaxed task: preconditions, add effects (fact indices) and cost.
#[derive(Clone, Debug)]
pub struct RelaxedOp {
    /// Facts that must have been reached.
    pub pre: Vec<usize>,
    /// Facts reached by applying it.
    pub add: Vec<usize>,
    /// Its cost.
    pub cost: u64,
}

/// h_add (`sum = true`) or h_max (`sum = false`) of the state whose true facts are
/// `state`, for the goal facts `goal`; `None` when a goal fact is unreachable.
pub fn relaxed_cost(
    num_facts: usize,
    ops: &[RelaxedOp],
    state: &[usize],
    goal: &[usize],
    sum: bool,
) -> Option<u64> {
    // Hint: keep `cost: Vec<Option<u64>>` with one entry per fact, set the state's facts
    // to Some(0), then sweep over `ops` until a sweep changes nothing.
    todo!(
        "relaxed cost of {} goals from {} facts over {} operators (sum = {sum}, {num_facts} facts)",
        goal.len(),
        state.len(),
        ops.len()
    )
}

#[cfg(test)]
mod tests {
    use super::{RelaxedOp, relaxed_cost};
    use piano_task::heuristic::{Heuristic, Relaxed, RelaxedKind};
    use piano_task::{SearchAlgorithm, SearchParams, Task, search};

    fn op(pre: &[usize], add: &[usize], cost: u64) -> RelaxedOp {
        RelaxedOp {
            pre: pre.to_vec(),
            add: add.to_vec(),
            cost,
        }
    }

    /// Facts 0..5: from 0, reach 1 (cost 1) and 2 (cost 2); 3 needs both 1 and 2; 4 is
    /// out of reach.
    fn diamond() -> Vec<RelaxedOp> {
        vec![
            op(&[0], &[1], 1),
            op(&[0], &[2], 2),
            op(&[1, 2], &[3], 1),
            op(&[4], &[0], 1),
        ]
    }

    #[test]
    fn h_add_sums_and_h_max_maximises_over_preconditions() {
        let ops = diamond();
        assert_eq!(relaxed_cost(5, &ops, &[0], &[3], true), Some(1 + 2 + 1));
        assert_eq!(relaxed_cost(5, &ops, &[0], &[3], false), Some(2 + 1));
        assert_eq!(relaxed_cost(5, &ops, &[0], &[1, 2], true), Some(3));
        assert_eq!(relaxed_cost(5, &ops, &[0], &[1, 2], false), Some(2));
    }

    #[test]
    fn goals_true_in_the_state_cost_nothing_and_unreachable_goals_are_none() {
        let ops = diamond();
        assert_eq!(relaxed_cost(5, &ops, &[0, 3], &[3], true), Some(0));
        assert_eq!(relaxed_cost(5, &ops, &[0], &[4], true), None);
        assert_eq!(relaxed_cost(5, &ops, &[0], &[4], false), None);
        assert_eq!(relaxed_cost(5, &ops, &[0], &[], true), Some(0));
    }

    #[test]
    fn operators_without_preconditions_and_cheaper_detours() {
        // 0 -> 1 costs 10 directly, or 1 + 1 via 2; fact 3 comes for free-standing cost 4.
        let ops = vec![
            op(&[0], &[1], 10),
            op(&[0], &[2], 1),
            op(&[2], &[1], 1),
            op(&[], &[3], 4),
        ];
        assert_eq!(relaxed_cost(4, &ops, &[0], &[1], true), Some(2));
        assert_eq!(relaxed_cost(4, &ops, &[0], &[1, 3], true), Some(6));
        assert_eq!(relaxed_cost(4, &ops, &[0], &[1, 3], false), Some(4));
    }

    fn load(dir: &str, problem: &str) -> Task {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../fixtures/pddl")
            .join(dir);
        let d = std::fs::read_to_string(root.join("domain.pddl")).unwrap();
        let p = std::fs::read_to_string(root.join(problem)).unwrap();
        piano_task::load(&d, "domain.pddl", &p, problem).unwrap()
    }

    #[test]
    fn agrees_with_piano_along_plans_of_real_tasks() {
        for (dir, problem) in [
            ("blocksworld", "probBLOCKS-5-0.pddl"),
            ("gripper", "prob01.pddl"),
            ("logistics", "probLOGISTICS-4-0.pddl"),
        ] {
            let task = load(dir, problem);
            let ops: Vec<RelaxedOp> = task
                .operators
                .iter()
                .map(|o| {
                    op(
                        &o.pre.iter().map(|&f| f as usize).collect::<Vec<_>>(),
                        &o.add.iter().map(|&f| f as usize).collect::<Vec<_>>(),
                        o.cost,
                    )
                })
                .collect();
            let goal: Vec<usize> = task.goal.iter().map(|&f| f as usize).collect();
            let plan = search(
                &task,
                &SearchParams {
                    algorithm: SearchAlgorithm::Gbfs,
                    ..Default::default()
                },
            )
            .plan;
            let mut hadd = Relaxed::new(&task, RelaxedKind::Add);
            let mut hmax = Relaxed::new(&task, RelaxedKind::Max);
            for s in piano_task::draw::plan_states(&task, &plan) {
                let facts: Vec<usize> = piano_task::task::true_facts(&s)
                    .map(|f| f as usize)
                    .collect();
                assert_eq!(
                    relaxed_cost(task.facts.len(), &ops, &facts, &goal, true),
                    hadd.evaluate(&s),
                    "{problem}: h_add"
                );
                assert_eq!(
                    relaxed_cost(task.facts.len(), &ops, &facts, &goal, false),
                    hmax.evaluate(&s),
                    "{problem}: h_max"
                );
            }
        }
    }
}
