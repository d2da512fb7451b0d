//! The PDDL front end: errors name file, line and column; unsupported features are
//! rejected by name; typing, negative preconditions, equality and constants work.

mod common;

use piano_task::pddl::{parse_domain, parse_plan, parse_problem};
use piano_task::{
    HeuristicKind, SearchAlgorithm, SearchParams, SearchStatus, TaskError, ground, search,
};

const SWITCH: &str = "(define (domain switch)
  (:requirements :strips :negative-preconditions)
  (:predicates (on ?x) (light ?x))
  (:action flip-on :parameters (?x) :precondition (not (on ?x)) :effect (on ?x))
)";

fn domain_err(text: &str) -> String {
    parse_domain(text, "d.pddl").unwrap_err().to_string()
}

#[test]
fn syntax_errors_name_file_line_column_and_what_was_expected() {
    let e = domain_err("(define (domain x)\n  (:predicates (p ?x)\n");
    assert!(e.starts_with("d.pddl:3:1: expected `)`"), "{e}");
    let e = domain_err(
        "(define (domain x)\n  (:predicates (p ?x))\n  (:action a :parameters (?x) :precondition (q ?x) :effect (p ?x)))",
    );
    assert!(e.starts_with("d.pddl:3:46: unknown predicate `q`"), "{e}");
    let e = domain_err(
        "(define (domain x) (:predicates (p ?x))\n (:action a :parameters (?x) :effect (p ?x ?x)))",
    );
    assert!(
        e.starts_with("d.pddl:2:38: predicate `p` takes 1 argument(s), found 2"),
        "{e}"
    );
    let e = domain_err(
        "(define (domain x) (:predicates (p ?x))\n (:action a :parameters (?x) :effect (p ?y)))",
    );
    assert!(e.contains("2:41: unknown variable `?y`"), "{e}");
    let e = domain_err("(define (domain x) (:predikates (p)))");
    assert!(
        e.starts_with("d.pddl:1:21: expected a domain section"),
        "{e}"
    );
    let e = domain_err("(define (domain x) (:types a - ))");
    assert!(e.contains("expected a type after `-`"), "{e}");
}

#[test]
fn unsupported_features_are_rejected_with_their_place() {
    let cases = [
        (
            "(define (domain x) (:predicates (p) (q))\n (:action a :parameters () :effect (when (p) (q))))",
            "2:36",
            "conditional effects",
        ),
        (
            "(define (domain x) (:predicates (p) (q))\n (:derived (p) (q)))",
            "2:2",
            "derived predicates",
        ),
        (
            "(define (domain x) (:predicates (p) (q))\n (:action a :parameters () :precondition (or (p) (q)) :effect (q)))",
            "2:42",
            "disjunctive",
        ),
        (
            "(define (domain x) (:predicates (p ?x))\n (:action a :parameters () :precondition (forall (?x) (p ?x)) :effect ()))",
            "2:42",
            "quantifiers",
        ),
        (
            "(define (domain x) (:predicates (p)) (:functions (fuel))\n (:action a :parameters () :precondition (> (fuel) 0) :effect (p)))",
            "2:42",
            "numeric conditions",
        ),
        (
            "(define (domain x) (:predicates (p)) (:functions (fuel))\n (:action a :parameters () :effect (increase (fuel) 1)))",
            "2:46",
            "numeric effects",
        ),
    ];
    for (text, at, what) in cases {
        let e = parse_domain(text, "d.pddl").unwrap_err();
        assert!(matches!(e, TaskError::Unsupported { .. }), "{e}");
        let e = e.to_string();
        assert!(
            e.starts_with(&format!("d.pddl:{at}: unsupported PDDL feature")),
            "{e}"
        );
        assert!(e.contains(what), "{e}");
    }
}

#[test]
fn problem_errors_name_the_problem_file() {
    let d = parse_domain(SWITCH, "switch.pddl").unwrap();
    let e = parse_problem(
        "(define (problem p) (:domain other) (:objects a) (:init) (:goal (on a)))",
        "p.pddl",
        &d,
    )
    .unwrap_err();
    assert!(
        e.to_string()
            .starts_with("p.pddl:1:30: the problem is for domain `other`"),
        "{e}"
    );
    let e = parse_problem(
        "(define (problem p) (:domain switch) (:objects a)\n(:init (on b)) (:goal (on a)))",
        "p.pddl",
        &d,
    )
    .unwrap_err();
    assert!(
        e.to_string().starts_with("p.pddl:2:12: unknown object `b`"),
        "{e}"
    );
    let e = parse_problem(
        "(define (problem p) (:domain switch) (:objects a) (:init))",
        "p.pddl",
        &d,
    )
    .unwrap_err();
    assert!(
        e.to_string().contains("expected a `(:goal ...)` section"),
        "{e}"
    );
    let e = parse_plan("(flip-on a)\n(flip-on\n", "plan.txt").unwrap_err();
    assert!(e.to_string().starts_with("plan.txt:2:"), "{e}");
}

#[test]
fn names_are_case_insensitive() {
    let d = parse_domain(&SWITCH.to_uppercase(), "switch.pddl").unwrap();
    let p = parse_problem(
        "(define (problem P) (:domain SWITCH) (:objects A) (:init) (:goal (ON a)))",
        "p.pddl",
        &d,
    )
    .unwrap();
    let t = ground(&d, &p).unwrap();
    assert_eq!(t.operators.len(), 1);
    assert_eq!(t.operators[0].name, "(flip-on a)");
}

#[test]
fn typing_either_constants_equality_and_negative_preconditions() {
    let domain = "(define (domain move)
      (:requirements :strips :typing :equality :negative-preconditions)
      (:types room - place hall - place robot ball)
      (:constants r - robot)
      (:predicates (at ?x - (either robot ball) ?p - place) (holding ?b - ball) (free) (locked ?p - place))
      (:action go :parameters (?from ?to - place)
        :precondition (and (at r ?from) (not (= ?from ?to)) (not (locked ?to)))
        :effect (and (at r ?to) (not (at r ?from))))
      (:action pick :parameters (?b - ball ?p - place)
        :precondition (and (at ?b ?p) (at r ?p) (free))
        :effect (and (holding ?b) (not (at ?b ?p)) (not (free))))
      (:action drop :parameters (?b - ball ?p - place)
        :precondition (and (holding ?b) (at r ?p))
        :effect (and (at ?b ?p) (free) (not (holding ?b)))))";
    let problem = "(define (problem two) (:domain move)
      (:objects k1 k2 - room h - hall b1 - ball)
      (:init (at r k1) (at b1 k1) (free) (locked k2))
      (:goal (and (at b1 h) (not (holding b1)))))";
    let d = parse_domain(domain, "move.pddl").unwrap();
    let p = parse_problem(problem, "two.pddl", &d).unwrap();
    let t = ground(&d, &p).unwrap();
    // `locked` is static: going to k2 is never instantiated; go ?x ?x is excluded by equality.
    assert!(
        t.operators
            .iter()
            .all(|o| !o.name.starts_with("(go") || !o.name.ends_with("k2)"))
    );
    assert!(!t.operators.iter().any(|o| o.name == "(go k1 k1)"));
    assert!(
        !t.facts.iter().any(|f| f.contains("locked")),
        "static facts are compiled away"
    );
    // The robot and the ball never reach k2, so those facts are not instantiated either.
    assert!(!t.facts.iter().any(|f| f.contains("k2")));
    for h in [
        HeuristicKind::LmCut,
        HeuristicKind::Hmax,
        HeuristicKind::Blind,
    ] {
        let r = search(
            &t,
            &SearchParams {
                algorithm: SearchAlgorithm::Astar,
                heuristic: h,
                ..Default::default()
            },
        );
        assert_eq!(r.status, SearchStatus::Solved);
        let names: Vec<&str> = r
            .plan
            .iter()
            .map(|&o| t.operators[o].name.as_str())
            .collect();
        assert_eq!(names, ["(pick b1 k1)", "(go k1 h)", "(drop b1 h)"]);
        common::check_plan(&d, &p, &t, &r.plan);
    }
}

#[test]
fn unreachable_goals_are_reported_unsolvable_by_every_planner() {
    let d = parse_domain(SWITCH, "switch.pddl").unwrap();
    let p = parse_problem(
        "(define (problem p) (:domain switch) (:objects a) (:init) (:goal (light a)))",
        "p.pddl",
        &d,
    )
    .unwrap();
    let t = ground(&d, &p).unwrap();
    assert!(!t.goal_reachable);
    for alg in [
        SearchAlgorithm::Astar,
        SearchAlgorithm::Gbfs,
        SearchAlgorithm::Bfs,
        SearchAlgorithm::WeightedAstar,
    ] {
        let r = search(
            &t,
            &SearchParams {
                algorithm: alg,
                ..Default::default()
            },
        );
        assert_eq!(r.status, SearchStatus::Unsolvable, "{alg:?}");
    }
    let r = piano_task::satplan(&t, &Default::default());
    assert!(matches!(r.status, piano_task::SatStatus::NoPlanWithin(_)));
}

#[test]
fn an_exhausted_state_space_is_reported_unsolvable() {
    // Reachable in the relaxation, unreachable for real: a one-way switch must be on and off.
    let d = parse_domain(
        "(define (domain oneway) (:requirements :negative-preconditions) (:predicates (on) (done))
          (:action flip :parameters () :precondition (not (on)) :effect (on))
          (:action finish :parameters () :precondition (not (on)) :effect (done)))",
        "d.pddl",
    )
    .unwrap();
    let p = parse_problem(
        "(define (problem p) (:domain oneway) (:init) (:goal (and (on) (done) (not (on)))))",
        "p.pddl",
        &d,
    )
    .unwrap();
    let t = ground(&d, &p).unwrap();
    assert!(
        !t.goal_reachable,
        "a goal asking p and not p is contradictory"
    );
    let p = parse_problem(
        "(define (problem p) (:domain oneway) (:init (on)) (:goal (done)))",
        "p.pddl",
        &d,
    )
    .unwrap();
    let t = ground(&d, &p).unwrap();
    let r = search(
        &t,
        &SearchParams {
            algorithm: SearchAlgorithm::Bfs,
            ..Default::default()
        },
    );
    assert_eq!(r.status, SearchStatus::Unsolvable);
    let r = search(&t, &SearchParams::default());
    assert_eq!(r.status, SearchStatus::Unsolvable);
}

#[test]
fn blocks_world_problems_in_upper_case_parse_and_ground() {
    let (_, p, t) = common::load("blocksworld", "probBLOCKS-4-0.pddl");
    assert_eq!(p.name, "blocks-4-0");
    assert_eq!(t.facts.len(), 4 * 4 + 4 + 4 + 4 + 1 - 4 + 4); // on(x,y) x≠y, ontable, clear, holding, handempty
    assert!(
        t.operators.iter().any(|o| o.name == "(unstack c a)")
            || t.operators.iter().any(|o| o.name.starts_with("(pick-up"))
    );
}

#[test]
fn plans_from_files_are_validated_against_the_pddl() {
    let (d, p, t) = common::load("blocksworld", "p00-sussman.pddl");
    let good = "(unstack c a)\n(put-down c)\n(pick-up b)\n(stack b c)\n(pick-up a)\n(stack a b)\n";
    let steps = parse_plan(good, "plan").unwrap();
    assert_eq!(piano_task::validate_pddl(&d, &p, &steps).unwrap().length, 6);
    let plan = piano_task::plan_indices(&t, &steps).unwrap();
    assert_eq!(piano_task::validate(&t, &plan).unwrap().cost, 6);
    let bad = "(unstack c a)\n(pick-up b)\n";
    let steps = parse_plan(bad, "plan").unwrap();
    let e = piano_task::validate_pddl(&d, &p, &steps)
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with("plan step 2: (pick-up b): precondition (handempty) does not hold"),
        "{e}"
    );
    let plan = piano_task::plan_indices(&t, &steps).unwrap();
    assert!(piano_task::validate(&t, &plan).is_err());
}
