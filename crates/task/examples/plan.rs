//! Plans one PDDL problem from the command line without the full CLI:
//! `cargo run --release -p piano-task --example plan -- DOMAIN PROBLEM [astar|gbfs|bfs|wastar|sat|sat-forall] [hff|hadd|hmax|lmcut|blind]`.

use piano_task::{
    HeuristicKind, SatEncoding, SatParams, SearchAlgorithm, SearchParams, ground, pddl, satplan,
    search, validate,
};
use std::time::Instant;

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    if args.len() < 2 {
        return Err("usage: plan DOMAIN PROBLEM [algorithm] [heuristic]".into());
    }
    let t0 = Instant::now();
    let d = pddl::parse_domain(&std::fs::read_to_string(&args[0])?, &args[0])?;
    let p = pddl::parse_problem(&std::fs::read_to_string(&args[1])?, &args[1], &d)?;
    let task = ground(&d, &p)?;
    let tg = t0.elapsed().as_secs_f64();
    println!(
        "facts {} operators {} grounding {:.3}s",
        task.facts.len(),
        task.operators.len(),
        tg
    );
    let alg = args.get(2).map(String::as_str).unwrap_or("gbfs");
    let plan = if alg.starts_with("sat") {
        let enc = if alg == "sat-forall" {
            SatEncoding::ForallStep
        } else {
            SatEncoding::Sequential
        };
        let r = satplan(
            &task,
            &SatParams {
                encoding: enc,
                ..Default::default()
            },
        );
        println!(
            "status {:?} steps {} vars {} clauses {}",
            r.status, r.steps, r.variables, r.clauses
        );
        r.plan
    } else {
        let h = HeuristicKind::parse(args.get(3).map(String::as_str).unwrap_or("hff"))
            .ok_or("unknown heuristic")?;
        let a = SearchAlgorithm::parse(alg).ok_or("unknown algorithm")?;
        let r = search(
            &task,
            &SearchParams {
                algorithm: a,
                heuristic: h,
                ..Default::default()
            },
        );
        println!(
            "status {:?} expanded {} evaluated {} states {}",
            r.status, r.stats.expanded, r.stats.evaluated, r.stats.states
        );
        r.plan
    };
    let rep = validate(&task, &plan)?;
    println!(
        "length {} cost {} time {:.3}s",
        rep.length,
        rep.cost,
        t0.elapsed().as_secs_f64()
    );
    Ok(())
}
