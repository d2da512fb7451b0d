//! SatSession: plans under constraints learned outside the task model, checked against
//! brute-force enumeration of every operator sequence.

use piano_task::{
    PlanConstraint, SatParams, SatSession, SatStatus, SearchAlgorithm, SearchParams, SearchStatus,
    Task, load, search_pruned, validate,
};
use std::collections::BTreeSet;

/// Three switches, each can be turned on and off; the goal is all three on.
fn switches() -> Task {
    let d = "(define (domain switches) (:requirements :strips :typing) (:types s)
      (:predicates (on ?x - s) (off ?x - s))
      (:action up :parameters (?x - s) :precondition (off ?x)
         :effect (and (on ?x) (not (off ?x))))
      (:action down :parameters (?x - s) :precondition (on ?x)
         :effect (and (off ?x) (not (on ?x)))))";
    let p = "(define (problem three) (:domain switches) (:objects a b c - s)
      (:init (off a) (off b) (off c)) (:goal (and (on a) (on b) (on c))))";
    load(d, "switches.pddl", p, "three.pddl").unwrap()
}

/// Every goal-reaching operator sequence of exactly `n` steps (depth-first, no pruning).
fn all_plans(task: &Task, n: usize) -> BTreeSet<Vec<usize>> {
    fn go(
        task: &Task,
        s: &[u64],
        n: usize,
        prefix: &mut Vec<usize>,
        out: &mut BTreeSet<Vec<usize>>,
    ) {
        if prefix.len() == n {
            if task.is_goal(s) {
                out.insert(prefix.clone());
            }
            return;
        }
        for o in 0..task.operators.len() {
            if task.applicable(o, s) {
                let mut c = s.to_vec();
                task.apply(o, &mut c);
                prefix.push(o);
                go(task, &c, n, prefix, out);
                prefix.pop();
            }
        }
    }
    let mut out = BTreeSet::new();
    go(task, &task.initial_state(), n, &mut Vec::new(), &mut out);
    out
}

#[test]
fn forbidding_each_plan_in_turn_enumerates_exactly_the_plans_of_each_length() {
    let t = switches();
    let mut session = SatSession::new(
        &t,
        &SatParams {
            max_steps: 5,
            ..Default::default()
        },
    )
    .unwrap();
    let mut found: Vec<Vec<usize>> = Vec::new();
    loop {
        let r = session.next_plan();
        if r.status != SatStatus::Solved {
            assert_eq!(r.status, SatStatus::NoPlanWithin(5));
            break;
        }
        validate(&t, &r.plan).unwrap();
        assert!(!found.contains(&r.plan), "plan {:?} returned twice", r.plan);
        found.push(r.plan.clone());
        session.add_constraint(PlanConstraint::Plan(r.plan));
    }
    // Plans come shortest first; 3! orderings of length 3, none of length 4 (parity),
    // and every length-5 plan (one switch turned on, off and on again, or a detour).
    let mut expected: Vec<Vec<usize>> = Vec::new();
    for n in 0..=5 {
        expected.extend(all_plans(&t, n));
    }
    assert_eq!(all_plans(&t, 3).len(), 6);
    assert!(all_plans(&t, 4).is_empty());
    let lengths: Vec<usize> = found.iter().map(Vec::len).collect();
    assert!(
        lengths.windows(2).all(|w| w[0] <= w[1]),
        "lengths {lengths:?}"
    );
    let found_set: BTreeSet<Vec<usize>> = found.into_iter().collect();
    let expected_set: BTreeSet<Vec<usize>> = expected.into_iter().collect();
    assert_eq!(found_set, expected_set);
}

#[test]
fn an_action_forbidden_in_a_state_is_never_taken_there_and_other_plans_are_found() {
    let t = switches();
    let up = |x: &str| {
        t.operators
            .iter()
            .position(|o| o.name == format!("(up {x})"))
            .unwrap()
    };
    let init = t.initial_state();
    let init_facts: Vec<u32> = piano_task::task::true_facts(&init).collect();
    let others: Vec<u32> = (0..t.facts.len() as u32)
        .filter(|f| !init_facts.contains(f))
        .collect();
    let mut session = SatSession::new(&t, &SatParams::default()).unwrap();
    // "up a" is forbidden in the initial state only, "up b" whenever a is off.
    session.add_constraint(PlanConstraint::ActionWhen {
        op: up("a"),
        holds: init_facts,
        absent: others,
    });
    let off_a = t.facts.iter().position(|f| f == "(off a)").unwrap() as u32;
    session.add_constraint(PlanConstraint::ActionWhen {
        op: up("b"),
        holds: vec![off_a],
        absent: vec![],
    });
    let r = session.next_plan();
    assert_eq!(r.status, SatStatus::Solved);
    validate(&t, &r.plan).unwrap();
    let names: Vec<&str> = r
        .plan
        .iter()
        .map(|&o| t.operators[o].name.as_str())
        .collect();
    // The only shortest plan: c, then a, then b.
    assert_eq!(names, ["(up c)", "(up a)", "(up b)"]);
    // The same pruning in heuristic search finds a plan with the same property.
    let prune = |s: &[u64], o: usize| {
        (o == up("a") && s == init.as_slice()) || (o == up("b") && piano_task::task::has(s, off_a))
    };
    let params = SearchParams {
        algorithm: SearchAlgorithm::Bfs,
        ..Default::default()
    };
    let r = search_pruned(&t, &params, &prune);
    assert_eq!(r.status, SearchStatus::Solved);
    let names: Vec<&str> = r
        .plan
        .iter()
        .map(|&o| t.operators[o].name.as_str())
        .collect();
    assert_eq!(names, ["(up c)", "(up a)", "(up b)"]);
}

#[test]
fn a_constraint_that_removes_every_plan_ends_at_the_horizon() {
    let t = switches();
    let mut session = SatSession::new(
        &t,
        &SatParams {
            max_steps: 8,
            ..Default::default()
        },
    )
    .unwrap();
    let up_a = t.operators.iter().position(|o| o.name == "(up a)").unwrap();
    session.add_constraint(PlanConstraint::ActionWhen {
        op: up_a,
        holds: vec![],
        absent: vec![],
    });
    assert_eq!(session.next_plan().status, SatStatus::NoPlanWithin(8));
}
