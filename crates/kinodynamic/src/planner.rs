//! The kinodynamic planner interface, its outcome, and the tree of propagated controls
//! the tree planners share.

use crate::problem::{KinoProblem, Segment, Trajectory};
use crate::propagate::StateOf;
use crate::system::ControlSystem;
use piano_cspace::{Real, Rng};
use piano_sampling::{PlannerStats, PlannerStatus, ProgressPoint, Termination};

/// The result of [`KinoPlanner::solve`].
#[derive(Clone, Debug)]
pub struct KinoOutcome<State, C> {
    /// How it ended: exact, approximate (the trajectory ends as near the goal as the
    /// planner got), timeout without any trajectory, invalid start or goal.
    pub status: PlannerStatus,
    /// The trajectory, for exact and approximate solutions.
    pub trajectory: Option<Trajectory<State, C>>,
    /// The distance from the trajectory's end to the goal.
    pub goal_distance: Real,
    /// Counters.
    pub stats: PlannerStats,
    /// Seconds from the start of `solve` to the first exact solution.
    pub first_solution_time: Option<Real>,
    /// The cost of the returned trajectory in the planner's objective (SST), if any.
    pub cost: Option<Real>,
}

impl<State, C> KinoOutcome<State, C> {
    /// An outcome without a trajectory.
    pub fn failure(status: PlannerStatus, stats: PlannerStats) -> Self {
        Self {
            status,
            trajectory: None,
            goal_distance: Real::INFINITY,
            stats,
            first_solution_time: None,
            cost: None,
        }
    }
}

/// The tree of propagated controls, for pictures: node `i` was reached from
/// `parents[i]` by holding `controls[i]` for `steps[i]` propagation steps.
#[derive(Clone, Debug)]
pub struct ControlTree<State, C> {
    /// The node states.
    pub states: Vec<State>,
    /// Each node's parent (`None` for the root).
    pub parents: Vec<Option<usize>>,
    /// The control that led to each node (the root's is meaningless).
    pub controls: Vec<C>,
    /// Its duration in steps (0 for the root).
    pub steps: Vec<u32>,
}

impl<State, C> Default for ControlTree<State, C> {
    fn default() -> Self {
        Self {
            states: Vec::new(),
            parents: Vec::new(),
            controls: Vec::new(),
            steps: Vec::new(),
        }
    }
}

/// A kinodynamic planner for system `Sys`.
///
/// # Contract
/// * every node a planner adds was reached by propagating a control from its parent with
///   every step end checked valid, so returned trajectories replay valid
///   ([`crate::replay`]), and exact ones end within the goal tolerance;
/// * `solve` polls `termination` once per iteration and reads the clock only through it;
/// * the same problem, parameters and seed give the same trajectory;
/// * `clear` forgets everything; a second `solve` after it behaves like the first.
pub trait KinoPlanner<Sys: ControlSystem>: Send {
    /// The name the CLI and the benchmarks print (`"kino-rrt"`).
    fn name(&self) -> &'static str;

    /// Plans until an exact solution is found (SST: until `termination` fires).
    fn solve(
        &mut self,
        problem: &KinoProblem<Sys>,
        termination: &mut Termination,
        rng: &mut dyn Rng,
    ) -> KinoOutcome<StateOf<Sys>, Sys::Control>;

    /// Forgets the last problem.
    fn clear(&mut self);

    /// The current tree.
    fn tree(&self) -> ControlTree<StateOf<Sys>, Sys::Control>;

    /// Anytime planners: every improvement of the solution cost during the last `solve`.
    fn progress(&self) -> Vec<ProgressPoint> {
        Vec::new()
    }
}

pub(crate) const NO_PARENT: u32 = u32::MAX;

/// A node of a tree of motions.
#[derive(Clone, Debug)]
pub(crate) struct Motion<State, C> {
    pub state: State,
    pub parent: u32,
    pub control: C,
    pub steps: u32,
}

/// The motions of a tree planner, by index.
#[derive(Clone, Debug)]
pub(crate) struct Motions<State, C> {
    pub nodes: Vec<Motion<State, C>>,
}

impl<State: Clone, C: Copy + Default> Motions<State, C> {
    pub fn new() -> Self {
        Self { nodes: Vec::new() }
    }

    pub fn push(&mut self, state: State, parent: u32, control: C, steps: u32) -> u32 {
        self.nodes.push(Motion {
            state,
            parent,
            control,
            steps,
        });
        (self.nodes.len() - 1) as u32
    }

    /// The trajectory from the root to `id`, followed by an optional extra segment that
    /// ends in `extra_end`.
    pub fn trajectory(&self, id: u32, extra: Option<(Segment<C>, State)>) -> Trajectory<State, C> {
        let mut chain = Vec::new();
        let mut k = id;
        while self.nodes[k as usize].parent != NO_PARENT {
            chain.push(k);
            k = self.nodes[k as usize].parent;
        }
        chain.reverse();
        let mut t = Trajectory {
            start: self.nodes[k as usize].state.clone(),
            segments: chain
                .iter()
                .map(|&i| Segment {
                    control: self.nodes[i as usize].control,
                    steps: self.nodes[i as usize].steps,
                })
                .collect(),
            states: chain
                .iter()
                .map(|&i| self.nodes[i as usize].state.clone())
                .collect(),
        };
        if let Some((seg, end)) = extra {
            t.segments.push(seg);
            t.states.push(end);
        }
        t
    }

    pub fn control_tree(&self, alive: impl Fn(usize) -> bool) -> ControlTree<State, C> {
        let mut index = vec![usize::MAX; self.nodes.len()];
        let mut tree = ControlTree {
            states: Vec::new(),
            parents: Vec::new(),
            controls: Vec::new(),
            steps: Vec::new(),
        };
        // Parents always precede their children.
        for (i, m) in self.nodes.iter().enumerate() {
            if !alive(i) {
                continue;
            }
            index[i] = tree.states.len();
            tree.states.push(m.state.clone());
            tree.parents.push(
                (m.parent != NO_PARENT)
                    .then(|| index[m.parent as usize])
                    .filter(|&p| p != usize::MAX),
            );
            tree.controls.push(m.control);
            tree.steps.push(m.steps);
        }
        tree
    }
}

/// Checks the start and goal; `Some(status)` when one is invalid.
pub(crate) fn check_endpoints<Sys: ControlSystem>(
    problem: &KinoProblem<Sys>,
) -> Option<PlannerStatus> {
    if !problem.si.is_valid(&problem.start) {
        return Some(PlannerStatus::InvalidStart);
    }
    if !problem.si.is_valid(&problem.goal) {
        return Some(PlannerStatus::InvalidGoal);
    }
    None
}

/// The best step end seen so far: the node it extends, and the partial segment to it.
#[derive(Clone, Debug)]
pub(crate) struct Closest<State, C> {
    pub distance: Real,
    pub node: u32,
    pub partial: Option<(Segment<C>, State)>,
}

/// Draws a control duration uniformly in `[min, max]` steps.
#[inline]
pub(crate) fn sample_steps(rng: &mut dyn Rng, min: u32, max: u32) -> u32 {
    use rand::RngExt;
    rng.random_range(min..=max)
}
