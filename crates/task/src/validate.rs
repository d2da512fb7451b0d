//! Plan validation, twice over: on the ground task, and independently of grounding on the
//! PDDL domain and problem themselves (instantiating each step's schema, checking its
//! argument types and its precondition against the set of true ground atoms).

use crate::TaskError;
use crate::error::{ECHO_LIMIT, clip, clip_to};
use crate::pddl::{CostExpr, Domain, Literal, PlanStep, Problem, Term};
use crate::task::Task;
use std::collections::{HashMap, HashSet};

/// What a valid plan achieves.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PlanReport {
    /// Number of steps.
    pub length: usize,
    /// Total cost (the number of steps in unit-cost tasks).
    pub cost: u64,
}

/// Replays `plan` (operator indices) on `task`: every precondition must hold when its
/// step is applied, and the goal must hold at the end.
///
/// # Errors
/// [`TaskError::Plan`] naming the first failing step and fact, or
/// [`TaskError::GoalNotReached`] with the unmet goal facts.
pub fn validate(task: &Task, plan: &[usize]) -> Result<PlanReport, TaskError> {
    let mut s = task.initial_state();
    for (i, &o) in plan.iter().enumerate() {
        let op = task.operators.get(o).ok_or_else(|| TaskError::Plan {
            step: i + 1,
            message: format!("no operator {o}"),
        })?;
        if let Some(&f) = op.pre.iter().find(|&&f| !crate::task::has(&s, f)) {
            return Err(TaskError::Plan {
                step: i + 1,
                message: format!(
                    "{}: precondition {} does not hold",
                    clip_to(&op.name, 2 * ECHO_LIMIT),
                    clip_to(&task.facts[f as usize], 2 * ECHO_LIMIT)
                ),
            });
        }
        if let Some(&f) = op.pre_neg.iter().find(|&&f| crate::task::has(&s, f)) {
            return Err(TaskError::Plan {
                step: i + 1,
                message: format!(
                    "{}: negative precondition (not {}) does not hold",
                    clip_to(&op.name, 2 * ECHO_LIMIT),
                    clip_to(&task.facts[f as usize], 2 * ECHO_LIMIT)
                ),
            });
        }
        task.apply(o, &mut s);
    }
    if !task.is_goal(&s) {
        let mut missing: Vec<String> = task
            .goal
            .iter()
            .filter(|&&g| !crate::task::has(&s, g))
            .map(|&g| task.facts[g as usize].clone())
            .collect();
        missing.extend(
            task.goal_neg
                .iter()
                .filter(|&&g| crate::task::has(&s, g))
                .map(|&g| format!("(not {})", task.facts[g as usize])),
        );
        return Err(TaskError::GoalNotReached {
            steps: plan.len(),
            missing: format!("; missing: {}", clip_to(&missing.join(" "), 4 * ECHO_LIMIT)),
        });
    }
    Ok(PlanReport {
        length: plan.len(),
        cost: task.plan_cost(plan),
    })
}

/// The operator indices of a plan read from a file, by name.
///
/// # Errors
/// [`TaskError::Plan`] when a step names no ground operator of the task.
pub fn plan_indices(task: &Task, steps: &[PlanStep]) -> Result<Vec<usize>, TaskError> {
    let by_name: HashMap<&str, usize> = task
        .operators
        .iter()
        .enumerate()
        .map(|(i, o)| (o.name.as_str(), i))
        .collect();
    steps
        .iter()
        .enumerate()
        .map(|(i, st)| {
            let name = if st.args.is_empty() {
                format!("({})", st.action)
            } else {
                format!("({} {})", st.action, st.args.join(" "))
            };
            by_name
                .get(name.as_str())
                .copied()
                .ok_or_else(|| TaskError::Plan {
                    step: i + 1,
                    message: format!(
                        "{} (line {}) is not an action reachable in this task",
                        clip_to(&name, 2 * ECHO_LIMIT),
                        st.line
                    ),
                })
        })
        .collect()
}

/// Validates a plan directly against the PDDL semantics of `domain` and `problem`,
/// without the grounder: a check independent of [`crate::ground`].
///
/// # Errors
/// [`TaskError::Plan`] naming the step and the reason: unknown action, wrong arity, an
/// argument of the wrong type, a false precondition; [`TaskError::GoalNotReached`] when
/// the goal does not hold at the end.
pub fn validate_pddl(
    domain: &Domain,
    problem: &Problem,
    steps: &[PlanStep],
) -> Result<PlanReport, TaskError> {
    // object -> all its types, with ancestors
    let mut parents: HashMap<&str, Vec<&str>> = HashMap::new();
    for t in &domain.types {
        parents
            .entry(t.name.as_str())
            .or_default()
            .extend(t.types.iter().map(String::as_str));
    }
    let mut obj_types: HashMap<&str, HashSet<&str>> = HashMap::new();
    for o in domain.constants.iter().chain(problem.objects.iter()) {
        let set = obj_types.entry(o.name.as_str()).or_default();
        let mut stack: Vec<&str> = o.types.iter().map(String::as_str).collect();
        while let Some(t) = stack.pop() {
            if set.insert(t)
                && let Some(ps) = parents.get(t)
            {
                stack.extend(ps.iter().copied());
            }
        }
        set.insert("object");
    }
    let mut state: HashSet<(String, Vec<String>)> = problem
        .init
        .iter()
        .map(|a| (a.predicate.clone(), a.args.clone()))
        .collect();
    let fvalues: HashMap<(&str, Vec<&str>), u64> = problem
        .function_values
        .iter()
        .map(|(n, a, v)| ((n.as_str(), a.iter().map(String::as_str).collect()), *v))
        .collect();
    let mut cost = 0u64;
    let show = |p: &str, args: &[String]| {
        if args.is_empty() {
            format!("({p})")
        } else {
            format!("({p} {})", args.join(" "))
        }
    };
    for (i, st) in steps.iter().enumerate() {
        let err = |message: String| TaskError::Plan {
            step: i + 1,
            message,
        };
        let here = show(&st.action, &st.args);
        let here = clip_to(&here, 2 * ECHO_LIMIT);
        let a = domain
            .actions
            .iter()
            .find(|a| a.name == st.action)
            .ok_or_else(|| err(format!("{here}: unknown action")))?;
        if a.params.len() != st.args.len() {
            return Err(err(format!(
                "{here}: {} takes {} argument(s)",
                a.name,
                a.params.len()
            )));
        }
        for (p, arg) in a.params.iter().zip(&st.args) {
            let ts = obj_types
                .get(arg.as_str())
                .ok_or_else(|| err(format!("{here}: unknown object {}", clip(arg))))?;
            if !p.types.iter().any(|t| ts.contains(t.as_str())) {
                return Err(err(format!(
                    "{here}: {} is not of type {}",
                    clip(arg),
                    clip(&p.types.join("|"))
                )));
            }
        }
        let val = |t: &Term| -> String {
            match t {
                Term::Param(k) => st.args[*k].clone(),
                Term::Object(o) => o.clone(),
            }
        };
        for l in &a.precondition {
            match l {
                Literal::Atom { positive, atom } => {
                    let args: Vec<String> = atom.args.iter().map(val).collect();
                    if state.contains(&(atom.predicate.clone(), args.clone())) != *positive {
                        let f = show(&atom.predicate, &args);
                        let f = clip_to(&f, 2 * ECHO_LIMIT);
                        let what = if *positive {
                            f.into_owned()
                        } else {
                            format!("(not {f})")
                        };
                        return Err(err(format!("{here}: precondition {what} does not hold")));
                    }
                }
                Literal::Equal {
                    positive,
                    a: x,
                    b: y,
                } => {
                    if (val(x) == val(y)) != *positive {
                        return Err(err(format!("{here}: equality precondition does not hold")));
                    }
                }
            }
        }
        for d in &a.del {
            state.remove(&(d.predicate.clone(), d.args.iter().map(val).collect()));
        }
        for ad in &a.add {
            state.insert((ad.predicate.clone(), ad.args.iter().map(val).collect()));
        }
        let step_cost = if !problem.minimize_total_cost {
            1
        } else {
            match &a.cost {
                None => 0,
                Some(CostExpr::Constant(c)) => *c,
                Some(CostExpr::Function { name, args }) => {
                    let key: Vec<String> = args.iter().map(val).collect();
                    let key: Vec<&str> = key.iter().map(String::as_str).collect();
                    *fvalues.get(&(name.as_str(), key)).ok_or_else(|| {
                        err(format!(
                            "{here}: no value for the cost function {}",
                            clip(name)
                        ))
                    })?
                }
            }
        };
        cost = cost.saturating_add(step_cost);
    }
    for l in &problem.goal {
        let ok = match l {
            Literal::Atom { positive, atom } => {
                let args: Vec<String> = atom
                    .args
                    .iter()
                    .map(|t| {
                        if let Term::Object(o) = t {
                            o.clone()
                        } else {
                            String::new()
                        }
                    })
                    .collect();
                state.contains(&(atom.predicate.clone(), args)) == *positive
            }
            Literal::Equal { positive, a, b } => (a == b) == *positive,
        };
        if !ok {
            let what = match l {
                Literal::Atom { positive, atom } => {
                    let args: Vec<String> = atom
                        .args
                        .iter()
                        .map(|t| match t {
                            Term::Object(o) => o.clone(),
                            Term::Param(i) => format!("?{i}"),
                        })
                        .collect();
                    let f = show(&atom.predicate, &args);
                    if *positive { f } else { format!("(not {f})") }
                }
                Literal::Equal { positive, a, b } => {
                    let name = |t: &Term| match t {
                        Term::Object(o) => o.clone(),
                        Term::Param(i) => format!("?{i}"),
                    };
                    let f = format!("(= {} {})", name(a), name(b));
                    if *positive { f } else { format!("(not {f})") }
                }
            };
            return Err(TaskError::GoalNotReached {
                steps: steps.len(),
                missing: format!("; missing: {}", clip_to(&what, 2 * ECHO_LIMIT)),
            });
        }
    }
    Ok(PlanReport {
        length: steps.len(),
        cost,
    })
}

/// The plan as [`PlanStep`]s (for [`validate_pddl`] and for writing plan files).
pub fn plan_steps(task: &Task, plan: &[usize]) -> Vec<PlanStep> {
    plan.iter()
        .enumerate()
        .map(|(i, &o)| {
            let name = &task.operators[o].name;
            let inner = name.trim_start_matches('(').trim_end_matches(')');
            let mut parts = inner.split_whitespace().map(str::to_string);
            let action = parts.next().unwrap_or_default();
            PlanStep {
                action,
                args: parts.collect(),
                line: i as u32 + 1,
            }
        })
        .collect()
}
