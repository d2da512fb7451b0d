//! TMKit's loop: the task planner proposes a plan, each action is refined by the motion
//! planner in order, a failure becomes a constraint and the task planner is asked again;
//! refined prefixes are cached.

use crate::TampError;
use crate::scene::{GRASP_GAP, Rect, Scene};
use crate::world::{Conf, MotionFailure, World, plan_motion};
use piano_task::pddl::{self, Domain};
use piano_task::{
    HeuristicKind, PlanConstraint, SatParams, SatSession, SatStatus, SearchAlgorithm, SearchParams,
    SearchStatus, Task, ground, search_pruned, task::true_facts,
};
use piano_termination::Stopwatch;
use std::collections::HashMap;

/// Which task planner proposes the plans.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum TaskPlanner {
    /// SATPlan on one incremental solver; failures become clauses.
    Sat,
    /// Heuristic search (GBFS with h_FF); failures prune the failed action in the states
    /// the constraint names.
    Search,
}

/// What a motion failure forbids (TMKit's three kinds).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ConstraintKind {
    /// This exact plan: the weakest; only SATPlan can say it.
    Plan,
    /// This action in this (whole) scene state: TMKit's default.
    State,
    /// This action while the objects found in collision are where they are: the
    /// strongest, it also rules the action out in states that differ elsewhere.
    Objects,
}

impl ConstraintKind {
    /// The kind called `plan`, `state` or `objects`.
    pub fn parse(s: &str) -> Option<Self> {
        match s {
            "plan" => Some(ConstraintKind::Plan),
            "state" => Some(ConstraintKind::State),
            "objects" => Some(ConstraintKind::Objects),
            _ => None,
        }
    }
}

/// Parameters of [`solve`].
#[derive(Clone, Copy, Debug)]
pub struct Params {
    /// The task planner.
    pub planner: TaskPlanner,
    /// The constraint kind.
    pub constraint: ConstraintKind,
    /// SATPlan's largest horizon.
    pub max_steps: usize,
    /// The most task plans proposed before giving up.
    pub max_plans: usize,
}

impl Default for Params {
    fn default() -> Self {
        Params {
            planner: TaskPlanner::Sat,
            constraint: ConstraintKind::State,
            max_steps: 40,
            max_plans: 500,
        }
    }
}

/// A problem: PDDL domain and problem, ground task, scene, and the binding resolved.
pub struct Problem {
    /// The PDDL domain.
    pub domain: Domain,
    /// The PDDL problem.
    pub problem: pddl::Problem,
    /// The ground task.
    pub task: Task,
    /// The scene.
    pub scene: Scene,
    /// Block names (the scene's order).
    pub blocks: Vec<String>,
    /// Block sizes.
    pub sizes: Vec<[f64; 2]>,
    /// Per fact: `(block, slot x)` for `at` facts.
    at_fact: Vec<Option<(usize, f64)>>,
    /// Per fact: the block of a `holding` fact.
    holding_fact: Vec<Option<usize>>,
    /// Per operator: what the motion planner does.
    kind: Vec<OpKind>,
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum OpKind {
    Symbolic,
    Pick { block: usize, x: f64 },
    Place { block: usize, x: f64 },
}

/// Splits `(name a b)` into the name and the arguments.
fn atoms(text: &str) -> (String, Vec<String>) {
    let inner = text.trim().trim_start_matches('(').trim_end_matches(')');
    let mut it = inner.split_whitespace().map(str::to_string);
    let name = it.next().unwrap_or_default();
    (name, it.collect())
}

impl Problem {
    /// Parses the three files' contents (names for messages), grounds the task and
    /// resolves the binding.
    ///
    /// # Errors
    /// PDDL errors with file, line and column; scene errors with file, line and field,
    /// also when the scene and the PDDL disagree (a block, slot or action the other does
    /// not know, a block whose initial place the PDDL does not say).
    pub fn parse(
        domain_text: &str,
        domain_file: &str,
        problem_text: &str,
        problem_file: &str,
        scene_text: &str,
        scene_file: &str,
    ) -> Result<Problem, TampError> {
        let domain = pddl::parse_domain(domain_text, domain_file)?;
        let problem = pddl::parse_problem(problem_text, problem_file, &domain)?;
        let task = ground(&domain, &problem)?;
        let scene = Scene::parse(scene_text, scene_file)?;
        let blocks: Vec<String> = scene.blocks.keys().map(|k| k.to_lowercase()).collect();
        let sizes: Vec<[f64; 2]> = scene.blocks.values().map(|b| b.size).collect();
        let slots: HashMap<String, f64> = scene
            .slots
            .iter()
            .map(|(k, &v)| (k.to_lowercase(), v))
            .collect();
        let b = &scene.binding;
        for (key, a) in [("pick", &b.pick), ("place", &b.place)] {
            let Some(schema) = domain
                .actions
                .iter()
                .find(|s| s.name == a.action.to_lowercase())
            else {
                return Err(scene.error(
                    key,
                    &format!("binding.{key}.action"),
                    format!("the domain {} has no action {:?}", domain.file, a.action),
                ));
            };
            if a.block > schema.params.len() || a.slot > schema.params.len() {
                return Err(scene.error(
                    key,
                    &format!("binding.{key}"),
                    format!("{} has {} parameters", schema.name, schema.params.len()),
                ));
            }
        }
        for (key, pred, arity) in [("at", &b.at, 2), ("holding", &b.holding, 1)] {
            match domain
                .predicates
                .iter()
                .find(|p| p.name == pred.to_lowercase())
            {
                Some(p) if p.params.len() == arity => {}
                Some(p) => {
                    return Err(scene.error(
                        key,
                        &format!("binding.{key}"),
                        format!(
                            "{} has {} parameters, {arity} expected",
                            p.name,
                            p.params.len()
                        ),
                    ));
                }
                None => {
                    return Err(scene.error(
                        key,
                        &format!("binding.{key}"),
                        format!("the domain {} has no predicate {pred:?}", domain.file),
                    ));
                }
            }
        }
        let block_index = |name: &str, what: &str| -> Result<usize, TampError> {
            blocks.iter().position(|n| n == name).ok_or_else(|| {
                scene.error(
                    "blocks",
                    "blocks",
                    format!(
                        "{what} names the object {name}, which is not among the scene's blocks"
                    ),
                )
            })
        };
        let slot_x = |name: &str, what: &str| -> Result<f64, TampError> {
            slots.get(name).copied().ok_or_else(|| {
                scene.error(
                    "slots",
                    "slots",
                    format!(
                        "{what} names the location {name}, which is not among the scene's slots"
                    ),
                )
            })
        };
        let mut at_fact = vec![None; task.facts.len()];
        let mut holding_fact = vec![None; task.facts.len()];
        for (f, (pred, args)) in task.fact_atoms.iter().enumerate() {
            if *pred == b.at.to_lowercase() {
                let what = &task.facts[f];
                at_fact[f] = Some((block_index(&args[0], what)?, slot_x(&args[1], what)?));
            } else if *pred == b.holding.to_lowercase() {
                holding_fact[f] = Some(block_index(&args[0], &task.facts[f])?);
            }
        }
        let mut kind = Vec::with_capacity(task.operators.len());
        for op in &task.operators {
            let (name, args) = atoms(&op.name);
            let k = if name == b.pick.action.to_lowercase() {
                OpKind::Pick {
                    block: block_index(&args[b.pick.block - 1], &op.name)?,
                    x: slot_x(&args[b.pick.slot - 1], &op.name)?,
                }
            } else if name == b.place.action.to_lowercase() {
                OpKind::Place {
                    block: block_index(&args[b.place.block - 1], &op.name)?,
                    x: slot_x(&args[b.place.slot - 1], &op.name)?,
                }
            } else {
                OpKind::Symbolic
            };
            kind.push(k);
        }
        let p = Problem {
            domain,
            problem,
            task,
            scene,
            blocks,
            sizes,
            at_fact,
            holding_fact,
            kind,
        };
        let init = p.world(&p.task.initial_state());
        for (i, name) in p.blocks.iter().enumerate() {
            let placed = init.resting[i].is_some() || init.held == Some(i);
            if !placed {
                return Err(p.scene.error(
                    name,
                    &format!("blocks.{name}"),
                    format!(
                        "the initial state of {} places {name} nowhere (no ({} {name} ...) fact)",
                        p.problem.file, p.scene.binding.at
                    ),
                ));
            }
        }
        Ok(p)
    }

    /// The geometric state a symbolic state describes.
    pub fn world(&self, s: &[u64]) -> World {
        let mut w = World {
            resting: vec![None; self.blocks.len()],
            held: None,
        };
        for f in true_facts(s) {
            if let Some((b, x)) = self.at_fact[f as usize] {
                w.resting[b] = Some(x);
            }
            if let Some(b) = self.holding_fact[f as usize] {
                w.held = Some(b);
            }
        }
        w
    }

    /// Whether a goal fact `(inside BLOCK REGION)` holds in `world`: the block rests with
    /// its whole width inside the region's interval. `None` when the fact is not such a
    /// fact (or names an unknown region).
    pub fn inside_holds(&self, world: &World, fact: &str) -> Option<bool> {
        let pred = self.scene.binding.inside.as_ref()?.to_lowercase();
        let (name, args) = atoms(fact);
        if name != pred || args.len() != 2 {
            return None;
        }
        let b = self.blocks.iter().position(|n| *n == args[0])?;
        let r = self
            .scene
            .regions
            .iter()
            .find(|(k, _)| k.to_lowercase() == args[1])?
            .1;
        let w = self.sizes[b][0];
        Some(world.resting[b].is_some_and(|x| r[0] <= x - w / 2.0 && x + w / 2.0 <= r[1]))
    }
}

/// One refined action; `C` is the robot's configuration (the planar gripper's by
/// default, a joint vector for the arm).
#[derive(Clone, Debug, PartialEq)]
pub struct RefinedStep<C = Conf> {
    /// The ground action, as in PDDL.
    pub action: String,
    /// Its operator index.
    pub op: usize,
    /// The robot's path (empty for a symbolic action).
    pub trajectory: Vec<C>,
    /// The block carried along the path.
    pub held: Option<String>,
}

/// One event of the story [`solve`] tells.
#[derive(Clone, Debug, PartialEq)]
pub enum Event {
    /// The task planner proposed a plan.
    Plan(Vec<String>),
    /// The first `n` actions came from the cache of refined prefixes.
    Cached(usize),
    /// An action was refined.
    Refined(String),
    /// Motion planning failed for an action.
    MotionFailed {
        /// The action.
        action: String,
        /// Why.
        reason: String,
        /// The blocks and obstacles found in collision.
        colliding: Vec<String>,
    },
    /// A constraint was added.
    Constraint(String),
}

/// How [`solve`] ended.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Status {
    /// Every action refined; the final scene satisfies the goal.
    Solved,
    /// No task plan within the horizon respects the constraints learned.
    NoPlan(String),
    /// The budget of task plans ran out.
    GaveUp(String),
}

/// Times in seconds, as TMKit reports them.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Times {
    /// Everything.
    pub total: f64,
    /// Task planning (the solver or the search).
    pub task: f64,
    /// Motion planning.
    pub motion: f64,
    /// The rest: states, the cache, constraints.
    pub integration: f64,
}

/// The result of [`solve`] (and of [`solve_with`], whose robot configurations are `C`).
#[derive(Clone, Debug)]
pub struct TampResult<C = Conf> {
    /// How it ended.
    pub status: Status,
    /// The refined plan, when solved.
    pub steps: Vec<RefinedStep<C>>,
    /// Task plans proposed.
    pub task_plans: usize,
    /// Motion-planning failures.
    pub motion_failures: usize,
    /// The constraints added, in words.
    pub constraints: Vec<String>,
    /// Actions whose refinement came from the cache.
    pub cache_hits: usize,
    /// The story, in order.
    pub events: Vec<Event>,
    /// Times.
    pub times: Times,
}

/// A failure remembered for the search planner: prune `op` where `holds` all hold and
/// `absent` none.
struct Rule {
    op: usize,
    holds: Vec<u32>,
    absent: Vec<u32>,
}

/// What the loop reads of a world's symbols, the same for every [`Refiner`]: the ground
/// task the plans are over, the names of the movable objects ([`MotionFailure::colliding`]
/// indexes them) and the scene's seed (mixed with each plan prefix for its motions).
#[derive(Clone, Copy, Debug)]
pub struct Symbols<'a> {
    /// The ground task.
    pub task: &'a Task,
    /// The movable objects' names.
    pub objects: &'a [String],
    /// The scene's seed.
    pub seed: u64,
}

/// What the loop needs of a world: the robot's starting configuration and the
/// refinement of one ground action. [`Problem`] (the planar blocks) and
/// [`ArmProblem`](crate::arm::ArmProblem) (the Panda on a table grid) are the two.
pub trait Refiner {
    /// What the loop carries from one action to the next (the robot's configuration,
    /// with whatever the next action needs to know of how it got there).
    type Conf: Clone;
    /// A waypoint of a trajectory.
    type Waypoint: Clone;
    /// The task, the movable objects and the seed.
    fn symbols(&self) -> Symbols<'_>;
    /// The configuration before the first action.
    fn home(&self) -> Self::Conf;
    /// Refines operator `op`, applied in symbolic state `before` (giving `after`), from
    /// configuration `from`: `None` for a symbolic action (no motion), else the path
    /// (`from` first), the configuration it ends in and the object carried along.
    /// `seed` is the motion planner's seed for this plan prefix.
    #[allow(clippy::type_complexity)]
    fn refine(
        &self,
        op: usize,
        before: &[u64],
        after: &[u64],
        from: &Self::Conf,
        seed: u64,
    ) -> Option<Result<(Vec<Self::Waypoint>, Self::Conf, Option<String>), MotionFailure>>;
    /// The movable object whose place fact `fact` is (for the `objects` constraint).
    fn fact_object(&self, fact: usize) -> Option<usize>;
}

impl Refiner for Problem {
    type Conf = Conf;
    type Waypoint = Conf;

    fn symbols(&self) -> Symbols<'_> {
        Symbols {
            task: &self.task,
            objects: &self.blocks,
            seed: self.scene.motion.seed,
        }
    }

    fn home(&self) -> Conf {
        self.scene.gripper.home
    }

    fn refine(
        &self,
        op: usize,
        before: &[u64],
        _after: &[u64],
        from: &Conf,
        seed: u64,
    ) -> Option<Result<(Vec<Conf>, Conf, Option<String>), MotionFailure>> {
        let world = self.world(before);
        let (is_place, block, x) = match self.kind[op] {
            OpKind::Symbolic => return None,
            OpKind::Pick { block, x } => (false, block, x),
            OpKind::Place { block, x } => (true, block, x),
        };
        let goal = [x, self.sizes[block][1] + GRASP_GAP];
        let r = if is_place && world.held != Some(block) {
            Err(MotionFailure {
                reason: format!("{} is not in the gripper", self.blocks[block]),
                colliding: Vec::new(),
                colliding_fixed: Vec::new(),
            })
        } else if !is_place && (world.held.is_some() || world.resting[block].is_none()) {
            Err(MotionFailure {
                reason: format!(
                    "{} cannot be grasped: the gripper is not empty or it is not on the table",
                    self.blocks[block]
                ),
                colliding: Vec::new(),
                colliding_fixed: Vec::new(),
            })
        } else {
            plan_motion(&self.scene, &self.sizes, &world, *from, goal, seed)
        };
        Some(r.map(|path| (path, goal, world.held.map(|b| self.blocks[b].clone()))))
    }

    fn fact_object(&self, fact: usize) -> Option<usize> {
        self.at_fact[fact].map(|(b, _)| b)
    }
}

/// The loop's bookkeeping of one motion failure, the same for every [`Refiner`]: the
/// names of what was in the way (movable objects, then fixed ones), and the constraint
/// of `kind` learned from the failure of `plan[i]` in state `state`, with its text for
/// the story. The `objects` kind falls back to `state` when no movable object was hit.
fn learn<R: Refiner>(
    p: &R,
    kind: ConstraintKind,
    plan: &[usize],
    i: usize,
    state: &[u64],
    f: &MotionFailure,
) -> (Vec<String>, PlanConstraint, String) {
    let Symbols { task, objects, .. } = p.symbols();
    let o = plan[i];
    let mut colliding: Vec<String> = f.colliding.iter().map(|&b| objects[b].clone()).collect();
    colliding.extend(f.colliding_fixed.iter().cloned());
    let name = |o: usize| task.operators[o].name.as_str();
    let shown = |facts: &[u32], sep: &str| {
        let names: Vec<&str> = facts
            .iter()
            .map(|&f| task.facts[f as usize].as_str())
            .collect();
        names.join(sep)
    };
    let state_facts: Vec<u32> = true_facts(state).collect();
    let kind = match kind {
        ConstraintKind::Objects if f.colliding.is_empty() => ConstraintKind::State,
        k => k,
    };
    let (c, text) = match kind {
        ConstraintKind::Plan => (
            PlanConstraint::Plan(plan.to_vec()),
            format!(
                "forbid the plan {}",
                plan.iter().map(|&o| name(o)).collect::<Vec<_>>().join(" ")
            ),
        ),
        ConstraintKind::State => {
            let absent: Vec<u32> = (0..task.facts.len() as u32)
                .filter(|f| state_facts.binary_search(f).is_err())
                .collect();
            let text = format!(
                "forbid {} in the state {{{}}}",
                name(o),
                shown(&state_facts, " ")
            );
            (
                PlanConstraint::ActionWhen {
                    op: o,
                    holds: state_facts,
                    absent,
                },
                text,
            )
        }
        ConstraintKind::Objects => {
            let holds: Vec<u32> = state_facts
                .iter()
                .copied()
                .filter(|&fct| {
                    p.fact_object(fct as usize)
                        .is_some_and(|b| f.colliding.contains(&b))
                })
                .collect();
            let text = format!("forbid {} while {}", name(o), shown(&holds, " and "));
            (
                PlanConstraint::ActionWhen {
                    op: o,
                    holds,
                    absent: Vec::new(),
                },
                text,
            )
        }
    };
    (colliding, c, text)
}

fn fnv(prefix: &[usize], seed: u64) -> u64 {
    let mut h = 0xcbf2_9ce4_8422_2325u64 ^ seed;
    for &o in prefix {
        h ^= o as u64 + 1;
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

/// Runs the loop until a plan is refined, no task plan is left, or `params.max_plans`
/// plans were proposed.
///
/// # Guarantees
/// A solved result's actions form a plan of the task (applicable in order, reaching the
/// goal); each trajectory is collision-free (checked exactly, the held block included)
/// and goes from the previous action's end to a grasp or placement configuration of the
/// action; the goal's `inside` facts hold in the final scene. Deterministic for a scene's
/// seed.
///
/// # Errors
/// [`TampError::Options`] when the constraint kind is `Plan` with the search planner.
pub fn solve(p: &Problem, params: &Params) -> Result<TampResult, TampError> {
    solve_with(p, params)
}

/// The loop of [`solve`] over any [`Refiner`]: the same task planners, constraints,
/// cache and report, with the world's own refinement of each action.
///
/// # Errors
/// [`TampError::Options`] when the constraint kind is `Plan` with the search planner.
pub fn solve_with<R: Refiner>(
    p: &R,
    params: &Params,
) -> Result<TampResult<R::Waypoint>, TampError> {
    if params.planner == TaskPlanner::Search && params.constraint == ConstraintKind::Plan {
        return Err(TampError::Options(
            "the plan constraint (forbid this plan) needs the SAT planner; heuristic search prunes actions in states (--constraint state or objects)".into(),
        ));
    }
    let total = Stopwatch::start();
    let Symbols { task, seed, .. } = p.symbols();
    let mut out = TampResult {
        status: Status::GaveUp(String::new()),
        steps: Vec::new(),
        task_plans: 0,
        motion_failures: 0,
        constraints: Vec::new(),
        cache_hits: 0,
        events: Vec::new(),
        times: Times::default(),
    };
    let sat_params = SatParams {
        max_steps: params.max_steps,
        ..Default::default()
    };
    let mut session = match params.planner {
        TaskPlanner::Sat => Some(SatSession::new(task, &sat_params).map_err(|l| {
            TampError::Options(format!("SATPlan could not start: {}", l.describe()))
        })?),
        TaskPlanner::Search => None,
    };
    let mut rules: Vec<Rule> = Vec::new();
    // prefix of operators → the steps refining it and the gripper's configuration after
    #[allow(clippy::type_complexity)]
    let mut cache: HashMap<Vec<usize>, (Vec<RefinedStep<R::Waypoint>>, R::Conf)> = HashMap::new();
    let names = |plan: &[usize]| -> Vec<String> {
        plan.iter()
            .map(|&o| task.operators[o].name.clone())
            .collect()
    };
    loop {
        if out.task_plans >= params.max_plans {
            out.status = Status::GaveUp(format!(
                "{} task plans proposed, none refined (the budget of --max-plans)",
                out.task_plans
            ));
            break;
        }
        let clock = Stopwatch::start();
        let plan = match &mut session {
            Some(s) => {
                let r = s.next_plan();
                match r.status {
                    SatStatus::Solved => Some(r.plan),
                    SatStatus::NoPlanWithin(k) => {
                        out.status = Status::NoPlan(format!(
                            "no task plan of at most {k} steps respects the {} constraints learned from motion failures",
                            out.constraints.len()
                        ));
                        None
                    }
                    SatStatus::LimitReached => {
                        out.status = Status::GaveUp("SATPlan ran out of its budget".into());
                        None
                    }
                }
            }
            None => {
                let prune = |s: &[u64], o: usize| {
                    rules.iter().any(|r| {
                        r.op == o
                            && r.holds.iter().all(|&f| piano_task::task::has(s, f))
                            && r.absent.iter().all(|&f| !piano_task::task::has(s, f))
                    })
                };
                let sp = SearchParams {
                    algorithm: SearchAlgorithm::Gbfs,
                    heuristic: HeuristicKind::Hff,
                    ..Default::default()
                };
                let r = search_pruned(task, &sp, &prune);
                match r.status {
                    SearchStatus::Solved => Some(r.plan),
                    _ => {
                        out.status = Status::NoPlan(format!(
                            "the search finds no task plan once the {} actions that failed to refine are pruned",
                            out.constraints.len()
                        ));
                        None
                    }
                }
            }
        };
        out.times.task += clock.elapsed_s();
        let Some(plan) = plan else { break };
        out.task_plans += 1;
        out.events.push(Event::Plan(names(&plan)));
        // the symbolic states along the plan
        let mut states = vec![task.initial_state()];
        for &o in &plan {
            let mut s = states.last().cloned().unwrap_or_default();
            task.apply(o, &mut s);
            states.push(s);
        }
        // the longest refined prefix
        let (mut steps, mut conf, from) = (0..=plan.len())
            .rev()
            .find_map(|k| {
                cache
                    .get(&plan[..k])
                    .map(|(s, c)| (s.clone(), c.clone(), k))
            })
            .unwrap_or((Vec::new(), p.home(), 0));
        if from > 0 {
            out.cache_hits += from;
            out.events.push(Event::Cached(from));
        }
        let mut failed = None;
        for i in from..plan.len() {
            let o = plan[i];
            let action = task.operators[o].name.clone();
            let clock = Stopwatch::start();
            let r = p.refine(o, &states[i], &states[i + 1], &conf, fnv(&plan[..=i], seed));
            match r {
                None => {
                    steps.push(RefinedStep {
                        action,
                        op: o,
                        trajectory: Vec::new(),
                        held: None,
                    });
                    cache.insert(plan[..=i].to_vec(), (steps.clone(), conf.clone()));
                }
                Some(Ok((path, end, held))) => {
                    out.times.motion += clock.elapsed_s();
                    steps.push(RefinedStep {
                        action: action.clone(),
                        op: o,
                        trajectory: path,
                        held,
                    });
                    conf = end;
                    cache.insert(plan[..=i].to_vec(), (steps.clone(), conf.clone()));
                    out.events.push(Event::Refined(action));
                }
                Some(Err(f)) => {
                    out.times.motion += clock.elapsed_s();
                    failed = Some((i, f));
                    break;
                }
            }
        }
        let Some((i, f)) = failed else {
            out.steps = steps;
            out.status = Status::Solved;
            break;
        };
        out.motion_failures += 1;
        let (colliding, c, text) = learn(p, params.constraint, &plan, i, &states[i], &f);
        out.events.push(Event::MotionFailed {
            action: task.operators[plan[i]].name.clone(),
            reason: f.reason.clone(),
            colliding,
        });
        match &mut session {
            Some(s) => s.add_constraint(c),
            None => {
                if let PlanConstraint::ActionWhen { op, holds, absent } = c {
                    rules.push(Rule { op, holds, absent });
                }
            }
        }
        out.events.push(Event::Constraint(text.clone()));
        out.constraints.push(text);
    }
    out.times.total = total.elapsed_s();
    out.times.integration = (out.times.total - out.times.task - out.times.motion).max(0.0);
    Ok(out)
}

impl<C> TampResult<C> {
    /// The story as the course tells it, one line per event.
    pub fn story(&self) -> String {
        let mut s = String::new();
        let mut n = 0;
        for e in &self.events {
            match e {
                Event::Plan(p) => {
                    n += 1;
                    s.push_str(&format!(
                        "Task plan {n} ({} actions): {}\n",
                        p.len(),
                        p.join(" ")
                    ));
                }
                Event::Cached(k) => {
                    s.push_str(&format!("  first {k} actions refined before (cache)\n"))
                }
                Event::Refined(a) => s.push_str(&format!("  refined {a}\n")),
                Event::MotionFailed {
                    action,
                    reason,
                    colliding,
                } => {
                    s.push_str(&format!("  Motion Planning Failed! {action}: {reason}"));
                    if !colliding.is_empty() {
                        s.push_str(&format!(" (in collision: {})", colliding.join(", ")));
                    }
                    s.push('\n');
                }
                Event::Constraint(c) => s.push_str(&format!("  constraint added: {c}\n")),
            }
        }
        match &self.status {
            Status::Solved => s.push_str(&format!(
                "Solved: {} actions after {} task plans, {} motion failures\n",
                self.steps.len(),
                self.task_plans,
                self.motion_failures
            )),
            Status::NoPlan(m) | Status::GaveUp(m) => s.push_str(&format!("No solution: {m}\n")),
        }
        s
    }
}

/// The final scene after a solved result: the world of the plan's last state.
pub fn final_world(p: &Problem, steps: &[RefinedStep]) -> World {
    let mut s = p.task.initial_state();
    for st in steps {
        p.task.apply(st.op, &mut s);
    }
    p.world(&s)
}

/// The boxes of the resting blocks of `world`, by block.
pub fn resting_boxes(p: &Problem, world: &World) -> Vec<Option<Rect>> {
    world
        .resting
        .iter()
        .enumerate()
        .map(|(i, x)| x.map(|x| Rect::standing(x, 0.0, p.sizes[i])))
        .collect()
}
