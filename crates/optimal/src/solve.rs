//! Solving a problem with a planner named by a string: any geometric planner of piano
//! (piano-sampling's and this crate's, in piano's or OMPL's spelling), its parameters by
//! OMPL name, a termination condition and a seed.
//!
//! [`Solve`] is a [`ProblemVisitor`], so it plans a problem in whichever space it comes:
//! a scene file's problem (piano-collision's `Scene::problem()?.visit(solve)`), an
//! OMPL.app cfg's, or a user's own [`PlanningProblem`] (through [`Solve::plan`], which
//! keeps the states typed). The answer, [`Solved`], holds the path as coordinate lists
//! and what a benchmark records about the run.
//!
//! # Example
//! Load a scene and plan with a named planner in three lines:
//! ```
//! use piano_collision::scene::Scene;
//! use piano_optimal::solve::Solve;
//! use piano_sampling::Termination;
//! # let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/scenes");
//! # let path = dir.join("narrow_passage.scene.json");
//!
//! let scene = Scene::load(&path)?;
//! let solve = Solve::new("RRTConnect", Termination::iterations(10_000)).param("range", "2").seed(3);
//! let solved = scene.problem()?.visit(solve)?;
//!
//! assert!(solved.status.is_exact());
//! let states = solved.path.expect("a path through the passage");
//! assert_eq!(states[0], scene.start());
//! assert_eq!(solved.planner, "rrt-connect");
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```

use crate::OptimalError;
use crate::registry::{PlannerSetup, find_geometric, make_geometric_planner};
use piano_cspace::problem::{PlanningProblem, ProblemVisitor};
use piano_cspace::validity::ValidityCounts;
use piano_cspace::{Real, StateSpace, seeded_rng};
use piano_sampling::{
    Planner, PlannerOutcome, PlannerStats, PlannerStatus, ProgressPoint, StopReason, Termination,
};

/// A planning run by planner name: which planner, its parameters, when to stop, and the
/// seed of its generator. Plan with it as a [`ProblemVisitor`] (the answer as
/// coordinates, whatever the space) or with [`Solve::plan`] (typed states).
#[derive(Clone, Debug)]
pub struct Solve {
    planner: String,
    setup: PlannerSetup,
    termination: Termination,
    seed: u64,
}

impl Solve {
    /// The planner `planner` (any geometric planner, piano's or OMPL's spelling: see
    /// [`crate::registry::geometric_planners`]) with its default parameters, stopped by
    /// `termination`, seeded with 1 (the CLI's default).
    pub fn new(planner: impl Into<String>, termination: Termination) -> Self {
        Self {
            planner: planner.into(),
            setup: PlannerSetup::default(),
            termination,
            seed: 1,
        }
    }

    /// Sets a parameter by its OMPL name (`range`, `goal_bias`, `rewire_factor`, …); the
    /// value is checked against the parameter's range when the planner is made. A later
    /// value of the same key wins, as on the command line.
    pub fn param(mut self, key: impl Into<String>, value: impl Into<String>) -> Self {
        self.setup.params.push((key.into(), value.into()));
        self
    }

    /// Sets every parameter of `params` in order (a cfg's `[planner]` section, then the
    /// user's overrides).
    pub fn params(mut self, params: impl IntoIterator<Item = (String, String)>) -> Self {
        self.setup.params.extend(params);
        self
    }

    /// The valid-state sampler by name (`gaussian`, `bridge_test`, …) for the planners
    /// that draw valid states (PRM, Lazy PRM, EST, BiEST, PRM*, FMT*); the others ignore
    /// it, as in OMPL.app.
    pub fn sampler(mut self, name: impl Into<String>) -> Self {
        self.setup.sampler = Some(name.into());
        self
    }

    /// The seed of the planner's generator: the same seed and an iteration budget give
    /// the same path on every machine.
    pub fn seed(mut self, seed: u64) -> Self {
        self.seed = seed;
        self
    }

    /// The planner's name as given.
    pub fn planner(&self) -> &str {
        &self.planner
    }

    /// The parameters and sampler set so far.
    pub fn setup(&self) -> &PlannerSetup {
        &self.setup
    }

    /// Makes the planner and runs it on a typed problem.
    ///
    /// # Errors
    /// The registry's [`OptimalError::Param`] (an unknown planner lists every planner; a
    /// bad parameter names the planner, the parameter, the value and its range) or an
    /// unknown sampler; a planner that finds nothing is a status, not an error.
    pub fn plan<S: StateSpace + Clone + 'static>(
        self,
        problem: &PlanningProblem<S>,
    ) -> Result<Planned<S>, OptimalError> {
        let mut planner = make_geometric_planner::<S>(&self.planner, &self.setup)?;
        let mut termination = self.termination;
        let outcome = planner.solve(problem, &mut termination, &mut seeded_rng(self.seed));
        Ok(Planned {
            outcome,
            planner,
            stop: termination.stop_reason(),
            seed: self.seed,
        })
    }
}

/// A run of [`Solve::plan`] on a typed problem: the planner's outcome, and the planner
/// itself (its graph and its cost history).
pub struct Planned<S: StateSpace> {
    /// What the planner returned.
    pub outcome: PlannerOutcome<S::State>,
    /// The planner after the run ([`Planner::graph`], [`Planner::progress`]).
    pub planner: Box<dyn Planner<S>>,
    /// Why the termination condition fired, if it did.
    pub stop: Option<StopReason>,
    /// The seed the planner's generator was made from.
    pub seed: u64,
}

impl<S: StateSpace> Planned<S> {
    /// The run in coordinates, with the problem's validity counts and path length.
    pub fn solved(&self, problem: &PlanningProblem<S>) -> Solved {
        let space = problem.space();
        let coordinates =
            |p: &[S::State]| p.iter().map(|s| space.coordinates(s)).collect::<Vec<_>>();
        Solved {
            planner: self.planner.name(),
            space: space.name(),
            status: self.outcome.status,
            // `+ 0.0` turns a length of -0 into 0.
            length: self
                .outcome
                .path
                .as_ref()
                .map(|p| problem.si.path_length(p) + 0.0),
            path: self.outcome.path.as_deref().map(coordinates),
            goal_distance: self.outcome.goal_distance,
            stats: self.outcome.stats,
            progress: self.planner.progress(),
            counts: problem.si.counts(),
            stop: self.stop,
            seed: self.seed,
        }
    }
}

/// The answer of a [`Solve`], whatever the problem's space.
#[derive(Clone, Debug, PartialEq)]
pub struct Solved {
    /// The planner's canonical name (`rrt-connect` for `RRTConnect`).
    pub planner: &'static str,
    /// The space's name (`SE(2)`, `R^2`, …).
    pub space: String,
    /// How the run ended.
    pub status: PlannerStatus,
    /// The path, start first, as each state's coordinates (the scene file's layout), when
    /// a solution (exact or approximate) was found.
    pub path: Option<Vec<Vec<Real>>>,
    /// The path's length in the space's metric.
    pub length: Option<Real>,
    /// For approximate solutions, the distance from the path's end to the goal; 0 for
    /// exact ones.
    pub goal_distance: Real,
    /// The planner's counters (iterations, graph states and motions).
    pub stats: PlannerStats,
    /// Every improvement of the best cost (optimising planners; empty for the others).
    pub progress: Vec<ProgressPoint>,
    /// State and motion checks made during the run (and before it, on the same problem).
    pub counts: ValidityCounts,
    /// Why the termination condition fired, if it did.
    pub stop: Option<StopReason>,
    /// The seed of the planner's generator.
    pub seed: u64,
}

impl ProblemVisitor for Solve {
    type Output = Result<Solved, OptimalError>;
    fn visit<S: StateSpace + Clone + 'static>(self, problem: PlanningProblem<S>) -> Self::Output {
        Ok(self.plan(&problem)?.solved(&problem))
    }
}

/// Whether `name` is a geometric planner [`Solve`] can make.
pub fn is_planner(name: &str) -> bool {
    find_geometric(name).is_some()
}

#[cfg(test)]
mod tests {
    use super::*;
    use piano_cspace::RealVectorSpace;
    use piano_cspace::problem::Goal;
    use piano_cspace::validity::SpaceInformation;
    use std::sync::Arc;

    /// The unit square with a wall at x in [0.45, 0.55] for y < 0.8.
    fn wall() -> PlanningProblem<RealVectorSpace<2>> {
        let space = RealVectorSpace::new([0.0, 0.0], [1.0, 1.0]).unwrap();
        let free = |q: &[Real; 2]| !(q[0] > 0.45 && q[0] < 0.55 && q[1] < 0.8);
        let si = SpaceInformation::new(space, Arc::new(free));
        PlanningProblem {
            si: Arc::new(si),
            start: [0.1, 0.1],
            goal: Goal::State {
                state: [0.9, 0.1],
                tolerance: 0.0,
            },
        }
    }

    #[test]
    fn every_geometric_planner_solves_by_name_and_the_path_is_valid() {
        for info in crate::registry::geometric_planners() {
            let problem = wall();
            let solve = Solve::new(info.ompl, Termination::iterations(3_000)).seed(5);
            let solved = solve.visit(problem.clone()).unwrap();
            assert!(
                solved.status.is_exact(),
                "{}: {:?}",
                info.name,
                solved.status
            );
            assert_eq!(solved.planner, info.name);
            let path = solved.path.unwrap();
            assert_eq!(path.first().unwrap(), &vec![0.1, 0.1], "{}", info.name);
            assert_eq!(path.last().unwrap(), &vec![0.9, 0.1], "{}", info.name);
            // Around the wall: at least down-up-over, 2·√(0.35² + 0.7²) + 0.1.
            let shortest = 2.0 * (0.35f64.powi(2) + 0.7f64.powi(2)).sqrt() + 0.1;
            let length = solved.length.unwrap();
            assert!(length >= shortest - 1e-9, "{}: {length}", info.name);
            // Every motion clear of the wall at a thousandth of the extent; a motion
            // checked at the problem's resolution may clip a corner by half a step
            // (0.007), so the re-check's wall is 0.01 thinner and shorter.
            let thinner = |q: &[Real; 2]| !(q[0] > 0.46 && q[0] < 0.54 && q[1] < 0.79);
            let space = problem.space().clone();
            let fine = SpaceInformation::with_resolution(space, Arc::new(thinner), 0.001);
            let states: Vec<[Real; 2]> = path.iter().map(|c| [c[0], c[1]]).collect();
            assert!(fine.check_path(&states), "{}", info.name);
            assert!(solved.counts.state_checks > 0, "{}", info.name);
        }
    }

    #[test]
    fn same_seed_same_answer_and_parameters_are_checked() {
        let run = |seed| {
            Solve::new("rrt", Termination::iterations(5_000))
                .param("range", "0.1")
                .seed(seed)
                .visit(wall())
                .unwrap()
        };
        let (a, b) = (run(9), run(9));
        assert_eq!(a.path, b.path);
        assert_eq!(a.stats, b.stats);
        assert_eq!(a.seed, 9);
        let e = Solve::new("rrt", Termination::iterations(10))
            .param("range", "-1")
            .visit(wall())
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("rrt") && e.contains("range") && e.contains("-1"),
            "{e}"
        );
        let e = Solve::new("no-such-planner", Termination::iterations(10))
            .visit(wall())
            .unwrap_err()
            .to_string();
        assert!(e.contains("rrt-connect") && e.contains("bit-star"), "{e}");
        assert!(is_planner("BITstar") && !is_planner("no-such-planner"));
    }

    #[test]
    fn a_budget_that_runs_out_is_a_status_with_its_reason() {
        let solved = Solve::new("rrt-connect", Termination::iterations(1))
            .visit(wall())
            .unwrap();
        assert_eq!(solved.status, PlannerStatus::Timeout);
        assert_eq!(solved.path, None);
        assert_eq!(solved.stop, Some(StopReason::IterationLimit));
    }
}
