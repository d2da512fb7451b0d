//! Bad or huge input gets a clear error, never a panic, a stack overflow or a runaway
//! allocation: one named test per regression of issue 11, then a property test of the
//! readers on random and mutated input.

mod common;

use piano_task::pddl::{self, parse_domain, parse_plan, parse_problem, sexpr};
use piano_task::{
    ECHO_LIMIT, HeuristicKind, Limit, Limits, SatParams, SatStatus, SearchAlgorithm, SearchParams,
    SearchStatus, TaskError, dimacs, dimacs_limited, ground, ground_with, satplan, search,
    validate, validate_pddl,
};
use proptest::prelude::*;
use proptest::test_runner::RngSeed;
use std::time::Duration;

const BLOCKS_DOMAIN: &str = include_str!("../../../fixtures/pddl/blocksworld/domain.pddl");
const SUSSMAN: &str = include_str!("../../../fixtures/pddl/blocksworld/p00-sussman.pddl");

/// A blocks-world problem with `n` blocks in one tower (the 3 000-object case
/// when n = 3000): grounding it has about 2n² operators.
fn blocks_problem(n: usize) -> String {
    let names: Vec<String> = (0..n).map(|i| format!("b{i}")).collect();
    let mut init = String::from("(handempty) (clear b0) (ontable b");
    init.push_str(&(n - 1).to_string());
    init.push(')');
    for i in 0..n - 1 {
        init.push_str(&format!(" (on b{i} b{})", i + 1));
    }
    format!(
        "(define (problem tower{n}) (:domain blocks)\n (:objects {})\n (:init {init})\n (:goal (and (on b{} b0))))",
        names.join(" "),
        n - 1
    )
}

fn domain() -> pddl::Domain {
    parse_domain(BLOCKS_DOMAIN, "domain.pddl").unwrap()
}

/// `(and (and ... (handempty) ...))`, `depth` levels of `and`.
fn nested_and(depth: usize) -> String {
    format!("{}(handempty){}", "(and ".repeat(depth), ")".repeat(depth))
}

#[test]
fn a_goal_nested_20000_levels_deep_is_an_error_at_the_first_list_too_deep() {
    let d = domain();
    let text = format!(
        "(define (problem deep) (:domain blocks)\n (:objects a) (:init (handempty))\n (:goal {}))",
        nested_and(20_000)
    );
    let e = parse_problem(&text, "deep.pddl", &d)
        .unwrap_err()
        .to_string();
    // `(define` is level 1 and `(:goal` level 2, so the 255th `(and ` is level 257.
    let column = " (:goal ".len() + 1 + 5 * 254;
    let want = format!(
        "deep.pddl:3:{column}: lists nested more than {} levels deep",
        sexpr::MAX_DEPTH
    );
    assert!(e.starts_with(&want), "{e}");
}

#[test]
fn a_precondition_nested_20000_levels_deep_is_an_error_and_252_levels_are_fine() {
    let action = |depth: usize| {
        BLOCKS_DOMAIN.replacen(
            ":precondition (and (clear ?x) (ontable ?x) (handempty))",
            &format!(":precondition {}", nested_and(depth)),
            1,
        )
    };
    let deep = action(20_000);
    assert_ne!(
        deep, BLOCKS_DOMAIN,
        "the fixture's pick-up precondition was replaced"
    );
    let e = parse_domain(&deep, "d.pddl").unwrap_err().to_string();
    assert!(
        e.starts_with("d.pddl:") && e.contains("lists nested more than 256 levels deep"),
        "{e}"
    );
    // define, :action and the precondition's own list leave 253 levels of `and`.
    let d = parse_domain(&action(252), "d.pddl").unwrap();
    let pick_up = d.actions.iter().find(|a| a.name == "pick-up").unwrap();
    assert_eq!(
        pick_up.precondition.len(),
        1,
        "the nested ands flatten to one literal"
    );
    // Parsing, cloning, comparing and dropping a tree at the limit need no deep stack.
    std::thread::Builder::new()
        .stack_size(256 << 10)
        .spawn(move || {
            let text = format!(
                "{}{}",
                "(".repeat(sexpr::MAX_DEPTH),
                ")".repeat(sexpr::MAX_DEPTH)
            );
            let t = sexpr::read(&text, "f").unwrap();
            let u = t.clone();
            assert_eq!(t, u);
        })
        .unwrap()
        .join()
        .unwrap();
}

#[test]
fn a_fluents_requirement_is_rejected_with_its_place() {
    let text = BLOCKS_DOMAIN.replacen(
        "(:requirements :strips)",
        "(:requirements :strips :fluents)",
        1,
    );
    assert_ne!(text, BLOCKS_DOMAIN);
    let e = parse_domain(&text, "d.pddl").unwrap_err();
    assert!(matches!(e, TaskError::Unsupported { .. }), "{e:?}");
    let e = e.to_string();
    let (line, col) = text
        .lines()
        .enumerate()
        .find_map(|(i, l)| l.find(":fluents").map(|c| (i + 1, c + 1)))
        .unwrap();
    assert!(
        e.starts_with(&format!("d.pddl:{line}:{col}: unsupported PDDL feature: the requirement `:fluents` (numeric fluents)")),
        "{e}"
    );
    // In a problem file too, and a word that is no requirement at all.
    let d = domain();
    let p = SUSSMAN.replacen(
        "(:domain blocks)",
        "(:domain blocks) (:requirements :numeric-fluents)",
        1,
    );
    assert_ne!(p, SUSSMAN);
    let e = parse_problem(&p, "p.pddl", &d).unwrap_err().to_string();
    assert!(e.contains("the requirement `:numeric-fluents`"), "{e}");
    let text = BLOCKS_DOMAIN.replacen("(:requirements :strips)", "(:requirements :strip)", 1);
    let e = parse_domain(&text, "d.pddl").unwrap_err().to_string();
    assert!(
        e.contains("unknown requirement `:strip` (supported: :strips"),
        "{e}"
    );
}

#[test]
fn a_100_kb_token_is_echoed_as_60_characters_and_an_ellipsis() {
    let long = "p".repeat(100_000);
    let text = format!(
        "(define (domain x) (:predicates (q))\n (:action a :parameters () :precondition ({long}) :effect (q)))"
    );
    let e = parse_domain(&text, "d.pddl").unwrap_err().to_string();
    let column = " (:action a :parameters () :precondition (".len() + 1;
    assert!(
        e.starts_with(&format!("d.pddl:2:{column}: unknown predicate `ppp")),
        "{e}"
    );
    assert!(e.contains(&format!("{}…`", "p".repeat(ECHO_LIMIT))), "{e}");
    assert!(e.len() < 200, "{} bytes", e.len());
    // The same for a found-token message and for a plan step.
    let e = parse_domain(&format!("({long})"), "d.pddl")
        .unwrap_err()
        .to_string();
    assert!(e.len() < 200, "{e}");
    let d = domain();
    let p = parse_problem(SUSSMAN, "p.pddl", &d).unwrap();
    let steps = parse_plan(&format!("(pick-up {long})"), "plan").unwrap();
    let e = validate_pddl(&d, &p, &steps).unwrap_err().to_string();
    assert!(e.len() < 300, "{e}");
}

#[test]
fn a_typed_list_cannot_multiply_into_billions_of_type_names() {
    let n = 20_000;
    let types: Vec<String> = (0..n).map(|i| format!("t{i}")).collect();
    let objects: Vec<String> = (0..n).map(|i| format!("o{i}")).collect();
    let text = format!(
        "(define (domain x) (:types {} - object)\n (:constants {} - (either {})) (:predicates (p)))",
        types.join(" "),
        objects.join(" "),
        types.join(" ")
    );
    let e = parse_domain(&text, "d.pddl").unwrap_err().to_string();
    assert!(e.starts_with("d.pddl:2:"), "{e}");
    assert!(e.contains("more than 1048576 `either` alternatives"), "{e}");
    // A few alternatives for many names are fine.
    let text = format!(
        "(define (domain x) (:types a b - object)\n (:constants {} - (either a b)) (:predicates (p)))",
        objects.join(" ")
    );
    let d = parse_domain(&text, "d.pddl").unwrap();
    assert_eq!(d.constants.len(), n);
    assert_eq!(d.constants[0].types, ["a", "b"]);
}

#[test]
fn repeated_sections_add_up_and_a_predicate_declared_twice_is_an_error() {
    // Two `:objects` sections (as a mutation may make): both sets of names stay usable.
    let d = domain();
    let p = SUSSMAN.replacen("(:objects a b c)", "(:objects a b) (:objects c)", 1);
    assert_ne!(p, SUSSMAN);
    let p = parse_problem(&p, "p.pddl", &d).unwrap();
    let t = ground(&d, &p).unwrap();
    let r = search(
        &t,
        &SearchParams {
            algorithm: SearchAlgorithm::Bfs,
            ..Default::default()
        },
    );
    assert_eq!(r.plan.len(), 6, "the Sussman anomaly as before");
    let text = "(define (domain x) (:predicates (p ?x))\n (:predicates (p)))";
    let e = parse_domain(text, "d.pddl").unwrap_err().to_string();
    assert!(
        e.starts_with("d.pddl:2:16: predicate `p` declared twice"),
        "{e}"
    );
    // Two actions of one name would make a plan ambiguous (found by the property below).
    let text = "(define (domain x) (:predicates (p))\n (:action a :effect (p))\n (:action a :parameters (?x) :effect (p)))";
    let e = parse_domain(text, "d.pddl").unwrap_err().to_string();
    assert!(
        e.starts_with("d.pddl:3:11: action `a` defined twice"),
        "{e}"
    );
    let text = "(define (domain x) (:predicates (p ?x))\n (:action a :parameters (?x ?y ?x) :effect (p ?x)))";
    let e = parse_domain(text, "d.pddl").unwrap_err().to_string();
    assert!(
        e.starts_with("d.pddl:2:32: parameter `?x` declared twice"),
        "{e}"
    );
}

#[test]
fn grounding_3000_blocks_stops_at_the_memory_limit_and_says_how_far_it_got() {
    let d = domain();
    let p = parse_problem(&blocks_problem(3000), "big.pddl", &d).unwrap();
    let limits = Limits {
        max_memory_bytes: Some(64 << 20),
        ..Default::default()
    };
    match ground_with(&d, &p, &limits) {
        Err(e @ TaskError::GroundingMemoryLimit { operators, .. }) => {
            assert!(operators > 1000, "{e}");
            assert!(
                e.to_string()
                    .starts_with("memory limit of 64 MB exceeded during grounding ("),
                "{e}"
            );
        }
        other => panic!("expected the memory limit, got {other:?}"),
    }
}

/// The fuzzer's timeout on `pddl` (2026-12-22): a Sokoban domain whose push lost its
/// adjacency preconditions grounds every player, stone, three locations and a direction
/// — millions of operators from a few kilobytes. That is a legitimate task, so grounding
/// it must be bounded by the budget (the fuzz target grounds within one, as `piano pddl`
/// does), and the budget must stop it deterministically while it grows.
#[test]
fn a_push_without_adjacency_grows_until_the_memory_limit_stops_it() {
    let text = include_str!("../../../fixtures/pddl/sokoban/domain.pddl");
    let start = text.find("(:action push-to-nongoal").unwrap();
    let end = start + text[start..].find(":effect").unwrap();
    let mut push = text[start..end].to_string();
    for precondition in [
        "(clear ?to)",
        "(MOVE-DIR ?ppos ?from ?dir)",
        "(MOVE-DIR ?from ?to ?dir)",
    ] {
        assert!(push.contains(precondition), "{precondition}");
        push = push.replacen(precondition, "", 1);
    }
    let mutated = format!("{}{push}{}", &text[..start], &text[end..]);
    let d = parse_domain(&mutated, "sokoban-mutated.pddl").unwrap();
    let problem = include_str!("../../../fixtures/pddl/sokoban/task05.pddl");
    let p = parse_problem(problem, "task05.pddl", &d).unwrap();
    let limits = Limits {
        max_memory_bytes: Some(64 << 20),
        ..Default::default()
    };
    let first = ground_with(&d, &p, &limits);
    match &first {
        Err(e @ TaskError::GroundingMemoryLimit { operators, .. }) => {
            assert!(*operators > 100_000, "{e}");
        }
        other => panic!("expected the memory limit, got {other:?}"),
    }
    // Deterministic: the same budget stops at the same operator.
    assert_eq!(
        format!("{first:?}"),
        format!("{:?}", ground_with(&d, &p, &limits))
    );
}

#[test]
fn grounding_3000_blocks_stops_at_the_time_limit() {
    let d = domain();
    let p = parse_problem(&blocks_problem(3000), "big.pddl", &d).unwrap();
    // The memory limit is a backstop: it is what would stop a grounding that ignored
    // the clock, and then the test fails instead of running away.
    let limits = Limits {
        time: Some(Duration::from_millis(1)),
        max_memory_bytes: Some(2 << 30),
        ..Default::default()
    };
    match ground_with(&d, &p, &limits) {
        Err(e @ TaskError::GroundingTimeLimit { .. }) => {
            assert!(
                e.to_string()
                    .starts_with("time limit of 0.001 s reached during grounding ("),
                "{e}"
            );
        }
        other => panic!("expected the time limit, got {other:?}"),
    }
}

#[test]
fn grounding_within_its_limits_gives_the_same_task_as_without() {
    let d = domain();
    let p = parse_problem(&blocks_problem(20), "t20.pddl", &d).unwrap();
    let free = ground(&d, &p).unwrap();
    let limited = ground_with(
        &d,
        &p,
        &Limits {
            time: Some(Duration::from_secs(600)),
            max_memory_bytes: Some(1 << 30),
            ..Default::default()
        },
    )
    .unwrap();
    assert_eq!(free, limited);
    // 20 blocks: 20 pick-ups and put-downs, and 20² stacks and unstacks (the domain has
    // no inequality, so `(stack b1 b1)` is reachable in the relaxation, and then `(on b1 b1)`).
    assert_eq!(free.operators.len(), 2 * 20 + 2 * 20 * 20);
}

#[test]
fn a_schema_with_10000_preconditions_grounds_on_a_small_stack() {
    // The join goes one precondition atom deeper per level; it must not use the call
    // stack. The initial facts come in reverse order, so that every join but the last
    // fails at its first level and the test stays quick.
    let n = 10_000;
    let preds: Vec<String> = (0..n).map(|i| format!("(p{i} ?x)")).collect();
    let pre: Vec<String> = (0..n).map(|i| format!("(p{i} ?y)")).collect();
    let init: Vec<String> = (0..n).rev().map(|i| format!("(p{i} o)")).collect();
    let d = format!(
        "(define (domain wide) (:predicates {} (q))\n (:action a :parameters (?y) :precondition (and {}) :effect (q)))",
        preds.join(" "),
        pre.join(" ")
    );
    let p = format!(
        "(define (problem w) (:domain wide) (:objects o) (:init {}) (:goal (q)))",
        init.join(" ")
    );
    let task = std::thread::Builder::new()
        .stack_size(512 << 10)
        .spawn(move || {
            let d = parse_domain(&d, "wide.pddl").unwrap();
            let p = parse_problem(&p, "w.pddl", &d).unwrap();
            ground(&d, &p).unwrap()
        })
        .unwrap()
        .join()
        .unwrap();
    assert_eq!(task.operators.len(), 1);
    let r = search(&task, &SearchParams::default());
    assert_eq!(r.status, SearchStatus::Solved);
    validate(&task, &r.plan).unwrap();
}

#[test]
fn search_and_satplan_stop_at_the_memory_limit_and_say_it_was_memory() {
    let (_, _, t) = common::load("blocksworld", "probBLOCKS-6-0.pddl");
    let r = search(
        &t,
        &SearchParams {
            algorithm: SearchAlgorithm::Bfs,
            heuristic: HeuristicKind::Blind,
            limits: Limits {
                max_memory_bytes: Some(64 << 10),
                ..Default::default()
            },
            ..Default::default()
        },
    );
    assert_eq!(r.status, SearchStatus::LimitReached);
    assert_eq!(r.limit, Some(Limit::Memory));
    assert!(r.stats.states > 100, "it searched before it stopped");
    let s = satplan(
        &t,
        &SatParams {
            limits: Limits {
                max_memory_bytes: Some(256 << 10),
                ..Default::default()
            },
            ..Default::default()
        },
    );
    assert_eq!(s.status, SatStatus::LimitReached);
    assert_eq!(s.limit, Some(Limit::Memory));
    // The ∀-step encoder's interfering pairs count too, before any clause is made.
    let s = satplan(
        &t,
        &SatParams {
            encoding: piano_task::SatEncoding::ForallStep,
            limits: Limits {
                max_memory_bytes: Some(1 << 10),
                ..Default::default()
            },
            ..Default::default()
        },
    );
    assert_eq!(
        (s.status, s.limit, s.solve_calls),
        (SatStatus::LimitReached, Some(Limit::Memory), 0)
    );
    let s = satplan(
        &t,
        &SatParams {
            limits: Limits {
                time: Some(Duration::ZERO),
                ..Default::default()
            },
            ..Default::default()
        },
    );
    assert_eq!(
        (s.status, s.limit, s.solve_calls),
        (SatStatus::LimitReached, Some(Limit::Time), 0)
    );
    // Unlimited, both solve it: the limits were what stopped them.
    let r = search(
        &t,
        &SearchParams {
            algorithm: SearchAlgorithm::Bfs,
            ..Default::default()
        },
    );
    assert_eq!((r.status, r.limit), (SearchStatus::Solved, None));
}

#[test]
fn a_dimacs_file_for_horizon_100000_is_refused_before_it_is_built() {
    let (_, _, t) = common::load("blocksworld", "p00-sussman.pddl");
    let e = dimacs_limited(&t, 100_000, piano_task::SatEncoding::Sequential, 1 << 20).unwrap_err();
    match &e {
        TaskError::DimacsTooLarge {
            horizon,
            written_bytes,
            layers,
            ..
        } => {
            assert_eq!(*horizon, 100_000);
            assert!(*written_bytes > 1 << 20 && *written_bytes < 2 << 20, "{e}");
            assert!(*layers < 1000, "{e}");
        }
        other => panic!("{other:?}"),
    }
    assert!(
        e.to_string()
            .starts_with("the DIMACS CNF for horizon 100000 would exceed 1 MB (at 1.0 MB after "),
        "{e}"
    );
    // Under the limit the text is exactly the unlimited one, and its size was predicted.
    let text = dimacs(&t, 6, piano_task::SatEncoding::Sequential);
    let limited = dimacs_limited(&t, 6, piano_task::SatEncoding::Sequential, text.len()).unwrap();
    assert_eq!(text, limited);
    assert!(dimacs_limited(&t, 6, piano_task::SatEncoding::Sequential, text.len() - 1).is_err());
}

#[test]
fn a_missing_cost_value_is_reported_at_the_action_that_needs_it() {
    let dir = common::fixtures().join("extra/elevators-opt08-costs");
    let dtext = std::fs::read_to_string(dir.join("domain.pddl")).unwrap();
    let ptext = std::fs::read_to_string(dir.join("p01.pddl")).unwrap();
    let d = parse_domain(&dtext, "domain.pddl").unwrap();
    // Drop every travel-slow value: the slow moves then have no cost.
    let stripped: String = ptext
        .lines()
        .filter(|l| !l.contains("(travel-slow"))
        .collect::<Vec<_>>()
        .join("\n");
    assert_ne!(stripped.len(), ptext.len());
    let p = parse_problem(&stripped, "p01.pddl", &d).unwrap();
    let e = ground(&d, &p).unwrap_err().to_string();
    let action = d
        .actions
        .iter()
        .find(|a| e.contains(&format!("action `{}`", a.name)))
        .unwrap();
    let at = format!(
        "domain.pddl:{}:{}: the cost of action",
        action.pos.line, action.pos.column
    );
    assert!(e.starts_with(&at), "{e}");
    assert!(
        e.contains("(travel-slow ") && e.contains("`:init` of p01.pddl"),
        "{e}"
    );
}

#[test]
fn an_empty_plan_that_misses_the_goal_names_the_goal_not_a_step_zero() {
    let d = domain();
    let p = parse_problem(SUSSMAN, "p.pddl", &d).unwrap();
    let e = validate_pddl(&d, &p, &[]).unwrap_err().to_string();
    assert!(
        e.starts_with("the goal does not hold after the plan's 0 step(s); missing: (on "),
        "{e}"
    );
    let t = ground(&d, &p).unwrap();
    let e = validate(&t, &[]).unwrap_err().to_string();
    assert!(
        e.starts_with("the goal does not hold after the plan's 0 step(s); missing: (on "),
        "{e}"
    );
}

#[test]
fn plan_file_columns_count_the_leading_blanks() {
    let e = parse_plan("(pick-up a)\n    (pick-up ?x)\n", "plan.txt")
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with("plan.txt:2:14: expected an action or object name"),
        "{e}"
    );
}

// ---------------------------------------------------------------------------------------
// The readers never panic and stay within their budgets, on any text.

/// A budget for everything after parsing, so that a mutated problem cannot run away.
fn limits() -> Limits {
    Limits {
        time: Some(Duration::from_secs(2)),
        max_expansions: Some(500),
        max_memory_bytes: Some(64 << 20),
        clock: None,
    }
}

/// Parses, grounds and plans within [`limits`]; every plan found must validate against
/// the PDDL itself. Any panic fails the property.
fn exercise(domain_text: &str, problem_text: &str) {
    let Ok(d) = parse_domain(domain_text, "d.pddl") else {
        return;
    };
    let Ok(p) = parse_problem(problem_text, "p.pddl", &d) else {
        return;
    };
    let Ok(t) = ground_with(&d, &p, &limits()) else {
        return;
    };
    let r = search(
        &t,
        &SearchParams {
            limits: limits(),
            ..Default::default()
        },
    );
    if r.status == SearchStatus::Solved {
        validate(&t, &r.plan).unwrap();
        let steps = piano_task::plan_steps(&t, &r.plan);
        validate_pddl(&d, &p, &steps).unwrap();
    }
}

/// Every error message names a place and stays short.
fn check_message(e: &TaskError) {
    let m = e.to_string();
    assert!(m.len() < 1000, "{} bytes: {}", m.len(), &m[..200]);
    if let TaskError::Parse {
        file, line, column, ..
    }
    | TaskError::Unsupported {
        file, line, column, ..
    } = e
    {
        assert!(*line >= 1 && *column >= 1, "{m}");
        assert!(m.starts_with(&format!("{file}:{line}:{column}: ")), "{m}");
    }
}

const FIXTURES: &[(&str, &str)] = &[
    ("blocksworld", "probBLOCKS-4-0.pddl"),
    ("gripper", "prob01.pddl"),
    ("logistics", "probLOGISTICS-4-0.pddl"),
    ("miconic", "s1-0.pddl"),
    ("depot", "p01.pddl"),
    ("extra/elevators-opt08-costs", "p01.pddl"),
];

fn fixture(i: usize) -> (String, String) {
    let (dir, prob) = FIXTURES[i % FIXTURES.len()];
    let root = common::fixtures().join(dir);
    (
        std::fs::read_to_string(root.join("domain.pddl")).unwrap(),
        std::fs::read_to_string(root.join(prob)).unwrap(),
    )
}

/// One edit of a text: delete, duplicate or move a span, or insert a token.
#[derive(Clone, Debug)]
enum Edit {
    Delete(usize, usize),
    Duplicate(usize, usize),
    Insert(usize, String),
    Swap(usize, usize, usize),
}

const TOKENS: &[&str] = &[
    "(",
    ")",
    "((",
    "))",
    " ",
    "\n",
    ";",
    "?x",
    "-",
    ":requirements",
    ":fluents",
    ":typing",
    "(and",
    "(not",
    "(or",
    "(=",
    "(either",
    "(increase (total-cost) 1)",
    "(:action a",
    "object",
    "1e400",
    "-3",
    "0.5",
    "é",
    "\u{0}",
    "(forall (?x)",
    ":parameters",
    ":effect",
    ":precondition",
    ":objects",
    ":init",
    ":goal",
    "(:metric minimize (total-cost))",
    "(:types t - object)",
];

fn edit() -> impl Strategy<Value = Edit> {
    prop_oneof![
        (any::<usize>(), 0usize..40).prop_map(|(a, n)| Edit::Delete(a, n)),
        (any::<usize>(), 0usize..80).prop_map(|(a, n)| Edit::Duplicate(a, n)),
        (any::<usize>(), proptest::sample::select(TOKENS))
            .prop_map(|(a, t)| Edit::Insert(a, t.to_string())),
        (any::<usize>(), any::<usize>(), 1usize..30).prop_map(|(a, b, n)| Edit::Swap(a, b, n)),
    ]
}

/// Applies `edits` on character boundaries (so the text stays valid UTF-8).
fn mutate(text: &str, edits: &[Edit]) -> String {
    let mut chars: Vec<char> = text.chars().collect();
    for e in edits {
        let n = chars.len().max(1);
        match *e {
            Edit::Delete(a, k) => {
                let a = a % n;
                let b = (a + k).min(chars.len());
                chars.drain(a.min(chars.len())..b);
            }
            Edit::Duplicate(a, k) => {
                let a = (a % n).min(chars.len());
                let b = (a + k).min(chars.len());
                let span: Vec<char> = chars[a..b].to_vec();
                chars.splice(b..b, span);
            }
            Edit::Insert(a, ref t) => {
                let a = (a % n).min(chars.len());
                chars.splice(a..a, t.chars());
            }
            Edit::Swap(a, b, k) => {
                let (a, b) = ((a % n).min(chars.len()), (b % n).min(chars.len()));
                let end = (a + k).min(chars.len());
                let span: Vec<char> = chars.drain(a..end).collect();
                let b = b.min(chars.len());
                chars.splice(b..b, span);
            }
        }
    }
    chars.into_iter().collect()
}

/// The tokens of a PDDL text: parentheses and atoms, comments dropped.
fn tokens(text: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut cur = String::new();
    let mut comment = false;
    for c in text.chars() {
        if comment {
            comment = c != '\n';
            continue;
        }
        if c == ';' || c == '(' || c == ')' || c.is_whitespace() {
            if !cur.is_empty() {
                out.push(std::mem::take(&mut cur));
            }
            comment = c == ';';
            if c == '(' || c == ')' {
                out.push(c.to_string());
            }
        } else {
            cur.push(c);
        }
    }
    if !cur.is_empty() {
        out.push(cur);
    }
    out
}

/// Atoms a token-level edit may put in place of another.
const ATOMS: &[&str] = &[
    "and",
    "not",
    "=",
    "either",
    "-",
    "object",
    "?x",
    "?y",
    "?undeclared",
    ":fluents",
    ":adl",
    ":typing",
    ":parameters",
    ":precondition",
    ":effect",
    "increase",
    "total-cost",
    "0",
    "7",
    "-1",
    "1e30",
    "nan",
    "define",
    "domain",
    "problem",
];

/// Replaces atoms (never parentheses, so the text stays balanced) by atoms of the same
/// text or of [`ATOMS`]: the mutation reaches the parser's checks and the grounder.
fn replace_atoms(text: &str, picks: &[(usize, usize)]) -> String {
    let mut toks = tokens(text);
    let atoms: Vec<usize> = (0..toks.len())
        .filter(|&i| toks[i] != "(" && toks[i] != ")")
        .collect();
    if atoms.is_empty() {
        return toks.join(" ");
    }
    for &(at, with) in picks {
        let i = atoms[at % atoms.len()];
        let pool = atoms.len() + ATOMS.len();
        toks[i] = match with % pool {
            k if k < atoms.len() => toks[atoms[k]].clone(),
            k => ATOMS[k - atoms.len()].to_string(),
        };
    }
    toks.join(" ")
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 192,
        rng_seed: RngSeed::Fixed(11),
        ..ProptestConfig::default()
    })]

    /// Arbitrary text (biased towards PDDL's characters) is parsed or rejected with a
    /// placed, short message.
    #[test]
    fn random_text_never_panics(text in "[()a-z?:\\- \n;0-9=]{0,400}", any_text in "\\PC{0,200}") {
        for t in [&text, &any_text] {
            if let Err(e) = parse_domain(t, "d.pddl") {
                check_message(&e);
            }
            if let Err(e) = parse_plan(t, "plan") {
                check_message(&e);
            }
            let d = domain();
            if let Err(e) = parse_problem(t, "p.pddl", &d) {
                check_message(&e);
            }
        }
    }

    /// Fixture domains and problems with random edits: parse, ground and plan within the
    /// budgets; no panic, and every plan found is valid.
    #[test]
    fn mutated_fixtures_never_panic(
        i in 0usize..FIXTURES.len(),
        domain_edits in proptest::collection::vec(edit(), 0..4),
        problem_edits in proptest::collection::vec(edit(), 0..4),
    ) {
        let (d, p) = fixture(i);
        let d = mutate(&d, &domain_edits);
        let p = mutate(&p, &problem_edits);
        if let Err(e) = parse_domain(&d, "d.pddl") {
            check_message(&e);
        }
        exercise(&d, &p);
    }

    /// Fixture domains and problems with atoms replaced: parentheses stay balanced, so
    /// most cases reach the semantic checks, and many the grounder and the search.
    #[test]
    fn fixtures_with_replaced_atoms_never_panic(
        i in 0usize..FIXTURES.len(),
        domain_picks in proptest::collection::vec((any::<usize>(), any::<usize>()), 0..2),
        problem_picks in proptest::collection::vec((any::<usize>(), any::<usize>()), 0..4),
    ) {
        let (d, p) = fixture(i);
        let d = replace_atoms(&d, &domain_picks);
        let p = replace_atoms(&p, &problem_picks);
        if let Err(e) = parse_domain(&d, "d.pddl") {
            check_message(&e);
        }
        exercise(&d, &p);
    }

    /// Nesting of any depth in a goal: accepted up to the limit, then a placed error.
    #[test]
    fn nesting_depth_is_accepted_or_rejected_at_the_limit(depth in 0usize..2000) {
        let d = domain();
        let text = format!(
            "(define (problem n) (:domain blocks) (:objects a) (:init (handempty)) (:goal {}))",
            nested_and(depth)
        );
        // define and :goal are two levels; the atom (handempty) one more.
        match parse_problem(&text, "n.pddl", &d) {
            Ok(p) => prop_assert!(depth + 3 <= sexpr::MAX_DEPTH, "depth {depth} accepted: {:?}", p.goal),
            Err(e) => {
                check_message(&e);
                prop_assert!(depth + 3 > sexpr::MAX_DEPTH, "depth {depth}: {e}");
                prop_assert!(e.to_string().contains("nested more than 256 levels"), "{e}");
            }
        }
    }

    /// Long tokens anywhere are echoed at most [`ECHO_LIMIT`] characters long.
    #[test]
    fn long_tokens_are_clipped_in_messages(
        i in 0usize..FIXTURES.len(),
        at in any::<usize>(),
        len in 100usize..5000,
    ) {
        let (d, p) = fixture(i);
        let token = format!(" {} ", "z".repeat(len));
        for (which, text) in [("d", &d), ("p", &p)] {
            let mutated = mutate(text, &[Edit::Insert(at, token.clone())]);
            let result = if which == "d" {
                parse_domain(&mutated, "d.pddl").map(|_| ())
            } else {
                parse_domain(&d, "d.pddl").and_then(|dd| parse_problem(&mutated, "p.pddl", &dd).map(|_| ()))
            };
            if let Err(e) = result {
                check_message(&e);
                prop_assert!(!e.to_string().contains(&"z".repeat(ECHO_LIMIT + 1)), "{e}");
            }
        }
    }
}
