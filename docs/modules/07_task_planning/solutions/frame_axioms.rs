//! Exercise 7.2 — explanatory frame axioms for SATPlan.
//!
//! SATPlan has one Boolean variable `p@t` per fact and step and one `a@t` per operator and
//! step. The operator axioms say what an operator needs and what it changes; nothing yet
//! says that a fact *keeps* its value when no operator touches it. Without that, the
//! solver may switch facts on and off at will and "plans" come out too short.
//!
//! The explanatory frame axioms close that gap: a fact may only change if some operator
//! at that step explains the change,
//!
//! * `p@t ∧ ¬p@t+1 → a₁@t ∨ … ∨ aₙ@t` over the operators aᵢ that **delete** p, and
//! * `¬p@t ∧ p@t+1 → b₁@t ∨ … ∨ bₘ@t` over the operators bⱼ that **add** p.
//!
//! Write them as clauses (disjunctions of literals). Literals are DIMACS style: a variable
//! is a positive `i32`, its negation the negative number. Run the tests with
//! `cargo test -p piano-exercises --features unsolved -- m07_frame_axioms`.

/// The two explanatory frame axioms of one fact between steps t and t+1, as clauses:
/// `p_now` is `p@t`, `p_next` is `p@t+1`, `adders` and `deleters` are the variables of the
/// operators at step t that add and delete p.
pub fn frame_axioms(p_now: i32, p_next: i32, adders: &[i32], deleters: &[i32]) -> Vec<Vec<i32>> {
    // p@t ∧ ¬p@t+1 → some deleter:  ¬p@t ∨ p@t+1 ∨ d₁ ∨ … ∨ dₙ
    let mut lost = vec![-p_now, p_next];
    lost.extend_from_slice(deleters);
    // ¬p@t ∧ p@t+1 → some adder:    p@t ∨ ¬p@t+1 ∨ a₁ ∨ … ∨ aₘ
    let mut gained = vec![p_now, -p_next];
    gained.extend_from_slice(adders);
    vec![lost, gained]
}

#[cfg(test)]
mod tests {
    use super::frame_axioms;
    use batsat::{BasicSolver, Lit, SolverInterface, Var, lbool};
    use piano_task::Task;

    fn normal(mut clauses: Vec<Vec<i32>>) -> Vec<Vec<i32>> {
        for c in &mut clauses {
            c.sort_unstable();
            c.dedup();
        }
        clauses.sort();
        clauses
    }

    #[test]
    fn the_two_clauses_of_one_fact() {
        // p@t = 1, p@t+1 = 2, adders at t: 3 and 4, deleter at t: 5.
        let got = normal(frame_axioms(1, 2, &[3, 4], &[5]));
        assert_eq!(got, normal(vec![vec![-1, 2, 5], vec![1, -2, 3, 4]]));
    }

    #[test]
    fn a_fact_nothing_changes_keeps_its_value() {
        let got = normal(frame_axioms(7, 8, &[], &[]));
        assert_eq!(got, normal(vec![vec![-7, 8], vec![7, -8]]));
    }

    fn load(dir: &str, problem: &str) -> Task {
        let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
            .join("../../fixtures/pddl")
            .join(dir);
        let d = std::fs::read_to_string(root.join("domain.pddl")).unwrap();
        let p = std::fs::read_to_string(root.join(problem)).unwrap();
        piano_task::load(&d, "domain.pddl", &p, problem).unwrap()
    }

    /// The sequential SATPlan encoding of the course with the frame axioms from the
    /// exercise; returns the plan when horizon `k` is satisfiable.
    fn plan_with_horizon(task: &Task, k: usize) -> Option<Vec<usize>> {
        let (nf, no) = (task.facts.len(), task.operators.len());
        let fact = |f: usize, t: usize| (t * nf + f + 1) as i32;
        let op = |o: usize, t: usize| ((k + 1) * nf + t * no + o + 1) as i32;
        let mut clauses: Vec<Vec<i32>> = Vec::new();
        for f in 0..nf {
            let init = task.init.contains(&(f as u32));
            clauses.push(vec![if init { fact(f, 0) } else { -fact(f, 0) }]);
        }
        for &g in &task.goal {
            clauses.push(vec![fact(g as usize, k)]);
        }
        for t in 0..k {
            for (o, operator) in task.operators.iter().enumerate() {
                for &p in &operator.pre {
                    clauses.push(vec![-op(o, t), fact(p as usize, t)]);
                }
                for &e in &operator.add {
                    clauses.push(vec![-op(o, t), fact(e as usize, t + 1)]);
                }
                for &d in &operator.del {
                    clauses.push(vec![-op(o, t), -fact(d as usize, t + 1)]);
                }
                for other in o + 1..no {
                    clauses.push(vec![-op(o, t), -op(other, t)]);
                }
            }
            for f in 0..nf {
                let adders: Vec<i32> = (0..no)
                    .filter(|&o| task.operators[o].add.contains(&(f as u32)))
                    .map(|o| op(o, t))
                    .collect();
                let deleters: Vec<i32> = (0..no)
                    .filter(|&o| task.operators[o].del.contains(&(f as u32)))
                    .map(|o| op(o, t))
                    .collect();
                clauses.extend(frame_axioms(fact(f, t), fact(f, t + 1), &adders, &deleters));
            }
        }
        let mut solver = BasicSolver::default();
        let vars: Vec<Var> = (0..(k + 1) * nf + k * no)
            .map(|_| solver.new_var_default())
            .collect();
        for c in clauses {
            let mut lits: Vec<Lit> = c
                .iter()
                .map(|&l| Lit::new(vars[l.unsigned_abs() as usize - 1], l > 0))
                .collect();
            solver.add_clause_reuse(&mut lits);
        }
        if solver.solve_limited(&[]) != lbool::TRUE {
            return None;
        }
        let mut plan = Vec::new();
        for t in 0..k {
            for o in 0..no {
                if solver.value_var(vars[op(o, t) as usize - 1]) == lbool::TRUE {
                    plan.push(o);
                }
            }
        }
        Some(plan)
    }

    #[test]
    fn with_frame_axioms_the_sussman_anomaly_needs_exactly_six_steps() {
        let task = load("blocksworld", "p00-sussman.pddl");
        assert!(
            plan_with_horizon(&task, 5).is_none(),
            "without frame axioms facts change by magic: horizon 5 must be unsatisfiable"
        );
        let plan = plan_with_horizon(&task, 6).expect("horizon 6 is satisfiable");
        assert_eq!(plan.len(), 6);
        piano_task::validate(&task, &plan).expect("the plan read off the model is valid");
    }

    #[test]
    fn gripper_plans_read_off_the_model_are_valid() {
        let task = load("gripper", "prob01.pddl");
        assert!(plan_with_horizon(&task, 10).is_none());
        let plan = plan_with_horizon(&task, 11).expect("the optimal length is 11");
        piano_task::validate(&task, &plan).expect("valid plan");
    }
}
