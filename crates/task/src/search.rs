//! State-space search over a ground [`Task`]: breadth-first search, A*, weighted A* and
//! greedy best-first search (lazy, with preferred operators).
//!
//! Every search detects duplicates by hashing the packed states ([`StateRegistry`]) and
//! breaks ties by insertion order, and operators are tried in index order, so the same
//! task and parameters always give the same plan.

use crate::heuristic::{Heuristic, HeuristicKind};
use crate::state::{StateRegistry, SuccessorGenerator};
use crate::task::Task;
use std::cmp::Reverse;
use std::collections::{BinaryHeap, VecDeque};
use std::time::Duration;

/// The search algorithms.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SearchAlgorithm {
    /// Breadth-first search (blind; optimal for unit costs).
    Bfs,
    /// A* (optimal with an admissible heuristic; reopens closed states).
    Astar,
    /// Greedy best-first search, lazy evaluation, optionally with a second queue for
    /// states reached by preferred operators (as in Fast Downward and LAMA).
    Gbfs,
    /// Weighted A*: f = g + w·h with the weight of [`SearchParams::weight`].
    WeightedAstar,
}

impl SearchAlgorithm {
    /// Parses `bfs`, `astar`, `gbfs`, `wastar`.
    pub fn parse(s: &str) -> Option<Self> {
        Some(match s {
            "bfs" => SearchAlgorithm::Bfs,
            "astar" => SearchAlgorithm::Astar,
            "gbfs" => SearchAlgorithm::Gbfs,
            "wastar" => SearchAlgorithm::WeightedAstar,
            _ => return None,
        })
    }

    /// The name [`SearchAlgorithm::parse`] reads.
    pub fn name(self) -> &'static str {
        match self {
            SearchAlgorithm::Bfs => "bfs",
            SearchAlgorithm::Astar => "astar",
            SearchAlgorithm::Gbfs => "gbfs",
            SearchAlgorithm::WeightedAstar => "wastar",
        }
    }
}

/// When a search gives up. Planners read the clock only through this.
#[derive(Clone, Copy, Debug, Default)]
pub struct Limits {
    /// Time budget from the start of the search (wall clock, unless `clock` is given).
    pub time: Option<Duration>,
    /// Maximum number of expansions.
    pub max_expansions: Option<u64>,
    /// Approximate memory budget for stored states and search nodes, in bytes.
    pub max_memory_bytes: Option<usize>,
    /// A clock to measure `time` with (time since any fixed origin), for example the
    /// thread's CPU time; `None` is the wall clock.
    pub clock: Option<fn() -> Duration>,
}

/// Which budget of [`Limits`] ran out.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Limit {
    /// [`Limits::time`].
    Time,
    /// [`Limits::max_expansions`].
    Expansions,
    /// [`Limits::max_memory_bytes`].
    Memory,
}

impl Limit {
    /// `time limit`, `expansion limit` or `memory limit`, for messages.
    pub fn describe(self) -> &'static str {
        match self {
            Limit::Time => "time limit",
            Limit::Expansions => "expansion limit",
            Limit::Memory => "memory limit",
        }
    }
}

/// Tracks a [`Limits`] during one run, on piano's one termination condition
/// ([`piano_termination::Termination`]): the time limit and the clock live there, so this
/// crate never reads a clock itself; the expansion and memory budgets are compared with
/// the counts the search reports.
#[derive(Clone, Debug)]
pub struct Termination {
    limits: Limits,
    inner: piano_termination::Termination,
}

impl Termination {
    /// Starts the clock now.
    pub fn start(limits: Limits) -> Self {
        let clock = match limits.clock {
            Some(c) => piano_termination::Clock::Custom(c),
            None => piano_termination::Clock::Wall,
        };
        let mut inner = piano_termination::Termination::unlimited().with_clock(clock);
        if let Some(t) = limits.time {
            inner = inner.with_time_limit(t);
        }
        Termination { limits, inner }
    }

    /// Time used so far, on the chosen clock.
    pub fn elapsed(&self) -> Duration {
        self.inner.elapsed_duration()
    }

    /// Has the time budget run out?
    pub fn out_of_time(&self) -> bool {
        self.inner.is_exhausted()
    }

    /// The time budget left (`None` when unlimited).
    pub fn remaining(&self) -> Option<Duration> {
        self.inner.remaining()
    }

    /// The first budget that has run out, if any, given the work done so far.
    pub fn exceeded(&self, expansions: u64, bytes: usize) -> Option<Limit> {
        if self.limits.max_expansions.is_some_and(|m| expansions >= m) {
            Some(Limit::Expansions)
        } else if self.limits.max_memory_bytes.is_some_and(|m| bytes >= m) {
            Some(Limit::Memory)
        } else if self.out_of_time() {
            Some(Limit::Time)
        } else {
            None
        }
    }
}

/// Parameters of [`search`].
#[derive(Clone, Copy, Debug)]
pub struct SearchParams {
    /// The algorithm.
    pub algorithm: SearchAlgorithm,
    /// The heuristic (ignored by BFS).
    pub heuristic: HeuristicKind,
    /// The weight of weighted A* (default 5; 1 gives A*).
    pub weight: u64,
    /// GBFS: use a second open list for states reached by preferred operators (default true).
    pub preferred_operators: bool,
    /// When to give up.
    pub limits: Limits,
    /// Record up to this many generated edges for drawing the search space (0: none).
    pub record_edges: usize,
}

impl Default for SearchParams {
    fn default() -> Self {
        SearchParams {
            algorithm: SearchAlgorithm::Gbfs,
            heuristic: HeuristicKind::Hff,
            weight: 5,
            preferred_operators: true,
            limits: Limits::default(),
            record_edges: 0,
        }
    }
}

/// How a search ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SearchStatus {
    /// A plan was found.
    Solved,
    /// The reachable state space (minus proven dead ends) was exhausted: no plan exists.
    Unsolvable,
    /// A limit of [`Limits`] was reached first ([`SearchResult::limit`] says which).
    LimitReached,
}

/// Counters of one search.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct SearchStats {
    /// States expanded (successors generated), reopenings included.
    pub expanded: u64,
    /// Successor states generated.
    pub generated: u64,
    /// Heuristic evaluations.
    pub evaluated: u64,
    /// Distinct states stored.
    pub states: usize,
}

/// The part of the search space recorded for drawing.
#[derive(Clone, Debug, Default)]
pub struct SearchTrace {
    /// The states (bitsets), by id.
    pub states: Vec<Vec<u64>>,
    /// Generated edges `(from, to, operator)`.
    pub edges: Vec<(u32, u32, u32)>,
    /// States in the order they were expanded.
    pub expanded: Vec<u32>,
    /// The heuristic value of each state, when evaluated.
    pub h: Vec<Option<u64>>,
    /// The ids of the states along the plan, initial state first.
    pub plan_states: Vec<u32>,
}

/// The result of [`search`].
#[derive(Clone, Debug)]
pub struct SearchResult {
    /// How the search ended.
    pub status: SearchStatus,
    /// The plan (operator indices) when solved, else empty.
    pub plan: Vec<usize>,
    /// The plan's cost.
    pub cost: u64,
    /// Counters.
    pub stats: SearchStats,
    /// The budget that ran out, when the status is [`SearchStatus::LimitReached`].
    pub limit: Option<Limit>,
    /// The recorded search space, when [`SearchParams::record_edges`] > 0.
    pub trace: Option<SearchTrace>,
}

#[derive(Clone, Copy)]
struct Node {
    parent: u32,
    op: u32,
    g: u64,
    h: u64,
    closed: bool,
}

const UNKNOWN: u64 = u64::MAX;
const DEAD: u64 = u64::MAX - 1;
const NO_PARENT: u32 = u32::MAX;

/// A pruning rule: `true` removes the operator from the state's successors.
type PruneFn<'a> = dyn Fn(&[u64], usize) -> bool + 'a;

struct Space<'t> {
    task: &'t Task,
    prune: Option<&'t PruneFn<'t>>,
    reg: StateRegistry,
    nodes: Vec<Node>,
    succ: SuccessorGenerator,
    stats: SearchStats,
    trace: Option<SearchTrace>,
    record: usize,
    term: Termination,
    limit: Option<Limit>,
}

impl<'t> Space<'t> {
    fn new(task: &'t Task, params: &SearchParams) -> Self {
        Space {
            task,
            prune: None,
            reg: StateRegistry::new(task.words()),
            nodes: Vec::new(),
            succ: SuccessorGenerator::new(task),
            stats: SearchStats::default(),
            trace: (params.record_edges > 0).then(SearchTrace::default),
            record: params.record_edges,
            term: Termination::start(params.limits),
            limit: None,
        }
    }

    /// The operators applicable in `s` that the pruning rule (if any) keeps.
    fn applicable(&self, s: &[u64], out: &mut Vec<u32>) {
        self.succ.applicable(self.task, s, out);
        if let Some(prune) = self.prune {
            out.retain(|&o| !prune(s, o as usize));
        }
    }

    fn insert(&mut self, s: &[u64], parent: u32, op: u32, g: u64) -> (u32, bool) {
        let (id, new) = self.reg.insert(s);
        if new {
            self.nodes.push(Node {
                parent,
                op,
                g,
                h: UNKNOWN,
                closed: false,
            });
        }
        if let Some(t) = &mut self.trace
            && parent != NO_PARENT
            && t.edges.len() < self.record
        {
            t.edges.push((parent, id, op));
        }
        (id, new)
    }

    /// Every 64 expansions: has a budget run out? `open_bytes` is the open list's size.
    /// The memory counted is the state table, the node table and the open list (the
    /// heuristic's tables are proportional to the task, which grounding bounded).
    fn check(&mut self, open_bytes: usize) -> bool {
        if !self.stats.expanded.is_multiple_of(64) {
            return false;
        }
        let bytes = self.reg.bytes() + self.nodes.capacity() * std::mem::size_of::<Node>();
        self.limit = self
            .term
            .exceeded(self.stats.expanded, bytes.saturating_add(open_bytes));
        self.limit.is_some()
    }

    fn expanded(&mut self, id: u32) {
        self.stats.expanded += 1;
        if let Some(t) = &mut self.trace
            && t.expanded.len() < self.record
        {
            t.expanded.push(id);
        }
    }

    fn finish(mut self, status: SearchStatus, goal: Option<u32>) -> SearchResult {
        let mut plan = Vec::new();
        let mut ids = Vec::new();
        if let Some(mut id) = goal {
            ids.push(id);
            while self.nodes[id as usize].parent != NO_PARENT {
                plan.push(self.nodes[id as usize].op as usize);
                id = self.nodes[id as usize].parent;
                ids.push(id);
            }
            plan.reverse();
            ids.reverse();
        }
        self.stats.states = self.reg.len();
        if let Some(t) = &mut self.trace {
            let max_ref = t
                .edges
                .iter()
                .flat_map(|e| [e.0, e.1])
                .chain(t.expanded.iter().copied())
                .chain(ids.iter().copied())
                .max();
            let n = max_ref.map_or(0, |m| m as usize + 1);
            t.states = (0..n as u32).map(|i| self.reg.get(i).to_vec()).collect();
            t.h = (0..n)
                .map(|i| self.nodes.get(i).and_then(|n| (n.h < DEAD).then_some(n.h)))
                .collect();
            t.plan_states = ids;
        }
        let cost = self.task.plan_cost(&plan);
        SearchResult {
            status,
            plan,
            cost,
            stats: self.stats,
            limit: self.limit.filter(|_| status == SearchStatus::LimitReached),
            trace: self.trace,
        }
    }
}

/// Searches `task` for a plan.
///
/// # Guarantees
/// Every plan returned is applicable from the initial state and reaches the goal.
/// BFS returns a shortest plan; A* with an admissible heuristic (blind, h_max, LM-cut)
/// returns a cheapest plan; weighted A* with weight w and an admissible heuristic one at
/// most w times the cheapest. [`SearchStatus::Unsolvable`] is returned only when every
/// reachable state was expanded or proven a dead end. Deterministic.
///
/// # Complexity
/// Exponential in the worst case (PSPACE-complete problem); per expansion, successor
/// generation is linear in the operators triggered by the state's facts, plus one
/// heuristic evaluation per new state (per expanded state for GBFS).
///
/// # References
/// Hart, Nilsson and Raphael, "A formal basis for the heuristic determination of minimum
/// cost paths", 1968 (A*); Pohl 1970 (weighted A*); Richter and Helmert, "Preferred
/// operators and deferred evaluation in satisficing planning", ICAPS 2009 (lazy GBFS with
/// preferred operators, boosted dual queue).
pub fn search(task: &Task, params: &SearchParams) -> SearchResult {
    run(Space::new(task, params), params)
}

/// [`search`] in which `prune(state, op)` true removes operator `op` from the successors
/// of `state`: knowledge from outside the task model, such as task-and-motion planning's
/// "this action failed to refine in this state".
///
/// # Guarantees
/// As [`search`], over the task with the pruned transitions removed (the heuristics still
/// see the whole task, so their admissibility claims hold for it).
pub fn search_pruned<'t>(
    task: &'t Task,
    params: &SearchParams,
    prune: &'t dyn Fn(&[u64], usize) -> bool,
) -> SearchResult {
    let mut space = Space::new(task, params);
    space.prune = Some(prune);
    run(space, params)
}

fn run(mut space: Space, params: &SearchParams) -> SearchResult {
    let task = space.task;
    let init = task.initial_state();
    let (root, _) = space.insert(&init, NO_PARENT, 0, 0);
    if !task.goal_reachable {
        return space.finish(SearchStatus::Unsolvable, None);
    }
    match params.algorithm {
        SearchAlgorithm::Bfs => bfs(space, root),
        SearchAlgorithm::Astar => best_first(space, root, params.heuristic.build(task).as_mut(), 1),
        SearchAlgorithm::WeightedAstar => best_first(
            space,
            root,
            params.heuristic.build(task).as_mut(),
            params.weight.max(1),
        ),
        SearchAlgorithm::Gbfs => gbfs(
            space,
            root,
            params.heuristic.build(task).as_mut(),
            params.preferred_operators,
        ),
    }
}

fn bfs(mut sp: Space, root: u32) -> SearchResult {
    if sp.task.is_goal(sp.reg.get(root)) {
        return sp.finish(SearchStatus::Solved, Some(root));
    }
    let mut queue = VecDeque::from([root]);
    let mut ops = Vec::new();
    let mut child = vec![0u64; sp.task.words()];
    while let Some(id) = queue.pop_front() {
        if sp.check(queue.capacity() * 4) {
            return sp.finish(SearchStatus::LimitReached, None);
        }
        sp.expanded(id);
        let g = sp.nodes[id as usize].g;
        child.copy_from_slice(sp.reg.get(id));
        sp.applicable(&child, &mut ops);
        for &o in &ops {
            child.copy_from_slice(sp.reg.get(id));
            sp.task.apply(o as usize, &mut child);
            sp.stats.generated += 1;
            let (cid, new) = sp.insert(&child, id, o, g + 1);
            if new {
                if sp.task.is_goal(&child) {
                    return sp.finish(SearchStatus::Solved, Some(cid));
                }
                queue.push_back(cid);
            }
        }
    }
    sp.finish(SearchStatus::Unsolvable, None)
}

fn evaluate(sp: &mut Space, h: &mut dyn Heuristic, id: u32) -> u64 {
    sp.stats.evaluated += 1;
    let v = h.evaluate(sp.reg.get(id)).unwrap_or(DEAD).min(DEAD);
    sp.nodes[id as usize].h = v;
    v
}

fn best_first(mut sp: Space, root: u32, h: &mut dyn Heuristic, weight: u64) -> SearchResult {
    let h0 = evaluate(&mut sp, h, root);
    if h0 == DEAD {
        return sp.finish(SearchStatus::Unsolvable, None);
    }
    // (f, h, insertion counter, state, g)
    type Entry = Reverse<(u64, u64, u64, u32, u64)>;
    let mut open: BinaryHeap<Entry> = BinaryHeap::new();
    let mut counter = 0u64;
    open.push(Reverse((weight.saturating_mul(h0), h0, counter, root, 0)));
    let mut ops = Vec::new();
    let mut child = vec![0u64; sp.task.words()];
    while let Some(Reverse((_, _, _, id, g))) = open.pop() {
        let node = sp.nodes[id as usize];
        if g != node.g || node.closed {
            continue;
        }
        if sp.check(open.capacity() * std::mem::size_of::<Entry>()) {
            return sp.finish(SearchStatus::LimitReached, None);
        }
        sp.nodes[id as usize].closed = true;
        if sp.task.is_goal(sp.reg.get(id)) {
            return sp.finish(SearchStatus::Solved, Some(id));
        }
        sp.expanded(id);
        child.copy_from_slice(sp.reg.get(id));
        sp.applicable(&child, &mut ops);
        for &o in &ops {
            child.copy_from_slice(sp.reg.get(id));
            sp.task.apply(o as usize, &mut child);
            sp.stats.generated += 1;
            let g2 = g.saturating_add(sp.task.operators[o as usize].cost);
            let (cid, new) = sp.insert(&child, id, o, g2);
            let hv = if new {
                evaluate(&mut sp, h, cid)
            } else {
                let n = &mut sp.nodes[cid as usize];
                if n.h == DEAD || g2 >= n.g {
                    continue;
                }
                n.g = g2;
                n.parent = id;
                n.op = o;
                n.closed = false;
                n.h
            };
            if hv == DEAD {
                continue;
            }
            counter += 1;
            open.push(Reverse((
                g2.saturating_add(weight.saturating_mul(hv)),
                hv,
                counter,
                cid,
                g2,
            )));
        }
    }
    sp.finish(SearchStatus::Unsolvable, None)
}

fn gbfs(mut sp: Space, root: u32, h: &mut dyn Heuristic, use_preferred: bool) -> SearchResult {
    if sp.task.is_goal(sp.reg.get(root)) {
        return sp.finish(SearchStatus::Solved, Some(root));
    }
    // [regular, preferred]; each entry (key h, insertion counter, state)
    let mut queues: [BinaryHeap<Reverse<(u64, u64, u32)>>; 2] =
        [BinaryHeap::new(), BinaryHeap::new()];
    let mut priority = [0i64; 2];
    let mut counter = 0u64;
    let mut best_h = u64::MAX;
    queues[0].push(Reverse((0, 0, root)));
    let mut ops = Vec::new();
    let mut preferred: Vec<u32> = Vec::new();
    let mut child = vec![0u64; sp.task.words()];
    loop {
        let q = match (queues[0].is_empty(), queues[1].is_empty()) {
            (true, true) => break,
            (false, true) => 0,
            (true, false) => 1,
            (false, false) => usize::from(priority[1] <= priority[0]),
        };
        priority[q] += 1;
        let Some(Reverse((_, _, id))) = queues[q].pop() else {
            break;
        };
        if sp.nodes[id as usize].closed {
            continue;
        }
        let entry = std::mem::size_of::<Reverse<(u64, u64, u32)>>();
        if sp.check((queues[0].capacity() + queues[1].capacity()) * entry) {
            return sp.finish(SearchStatus::LimitReached, None);
        }
        sp.nodes[id as usize].closed = true;
        let hv = evaluate(&mut sp, h, id);
        if hv == DEAD {
            continue;
        }
        if hv < best_h {
            best_h = hv;
            if use_preferred {
                priority[1] -= 1000;
            }
        }
        preferred.clear();
        if use_preferred {
            preferred.extend_from_slice(h.preferred());
        }
        sp.expanded(id);
        let g = sp.nodes[id as usize].g;
        child.copy_from_slice(sp.reg.get(id));
        sp.applicable(&child, &mut ops);
        for &o in &ops {
            child.copy_from_slice(sp.reg.get(id));
            sp.task.apply(o as usize, &mut child);
            sp.stats.generated += 1;
            let g2 = g.saturating_add(sp.task.operators[o as usize].cost);
            let (cid, new) = sp.insert(&child, id, o, g2);
            if new && sp.task.is_goal(&child) {
                return sp.finish(SearchStatus::Solved, Some(cid));
            }
            let is_pref = use_preferred && preferred.binary_search(&o).is_ok();
            if sp.nodes[cid as usize].closed || !(new || is_pref) {
                continue;
            }
            counter += 1;
            if new {
                queues[0].push(Reverse((hv, counter, cid)));
            }
            if is_pref {
                queues[1].push(Reverse((hv, counter, cid)));
            }
        }
    }
    sp.finish(SearchStatus::Unsolvable, None)
}
