//! Grounding builds its operators in parallel; the task (facts, operators in order, initial
//! state, goal) is the same on 1, 2, 3 and 8 threads, for a problem of every fixture domain.

mod common;

use common::{fixtures, load};

fn on_threads<R: Send>(threads: usize, f: impl FnOnce() -> R + Send) -> R {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap()
        .install(f)
}

#[test]
fn grounding_gives_the_same_task_on_any_number_of_threads() {
    let mut domains = 0;
    let mut largest = 0;
    for entry in std::fs::read_dir(fixtures()).unwrap() {
        let dir = entry.unwrap().path();
        if !dir.join("domain.pddl").is_file() {
            continue;
        }
        let mut problems: Vec<String> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .filter(|n| n.ends_with(".pddl") && n != "domain.pddl")
            .collect();
        problems.sort();
        // The largest problem file of the domain: the most operators.
        let Some(problem) = problems
            .iter()
            .max_by_key(|p| std::fs::metadata(dir.join(p)).map_or(0, |m| m.len()))
        else {
            continue;
        };
        let name = dir.file_name().unwrap().to_string_lossy().into_owned();
        let (_, _, one) = on_threads(1, || load(&name, problem));
        largest = largest.max(one.operators.len());
        for threads in [2, 3, 8] {
            let (_, _, many) = on_threads(threads, || load(&name, problem));
            assert!(one == many, "{name}/{problem}: {threads} threads");
        }
        domains += 1;
    }
    assert!(
        domains >= 5,
        "the fixture domains were found ({largest} operators at most)"
    );
}

/// Gripper with `n` balls, written out: 8n + 4 reachable operators.
fn gripper(n: usize) -> String {
    let balls: Vec<String> = (1..=n).map(|i| format!("ball{i}")).collect();
    let mut init = String::from(
        "(room rooma) (room roomb) (at-robby rooma) (free left) (free right) (gripper left) (gripper right)",
    );
    let mut goal = String::new();
    for b in &balls {
        init.push_str(&format!(" (ball {b}) (at {b} rooma)"));
        goal.push_str(&format!(" (at {b} roomb)"));
    }
    format!(
        "(define (problem gripper-{n}) (:domain gripper-strips) (:objects rooma roomb left right {}) (:init {init}) (:goal (and{goal})))",
        balls.join(" ")
    )
}

#[test]
fn a_grounding_of_several_chunks_gives_the_same_task_on_any_number_of_threads() {
    use piano_task::{ground, pddl};
    let dir = fixtures().join("gripper");
    let dtext = std::fs::read_to_string(dir.join("domain.pddl")).unwrap();
    let domain = pddl::parse_domain(&dtext, "gripper/domain.pddl").unwrap();
    let ptext = gripper(400);
    let problem = pddl::parse_problem(&ptext, "gripper-400.pddl", &domain).unwrap();
    let one = on_threads(1, || ground(&domain, &problem).unwrap());
    assert!(
        one.operators.len() > 3 * 1024,
        "more than three chunks ({} operators)",
        one.operators.len()
    );
    for threads in [2, 3, 8] {
        let many = on_threads(threads, || ground(&domain, &problem).unwrap());
        assert!(one == many, "gripper-400: {threads} threads");
    }
}
