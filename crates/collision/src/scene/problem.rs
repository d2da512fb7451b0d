//! A scene's planning problem with its space in the type: [`Scene::problem`] builds it,
//! [`SceneProblem`] names the space, and a [`ProblemVisitor`] plans (or checks, or
//! benchmarks) it in whichever space the file asked for.

use super::{MAX_JOINTS, Robot, Scene, SceneError, SpaceKind, Workspace};
use crate::Shape2;
use piano_cspace::cobstacle::{PlanarObstacle, PlanarWorld};
use piano_cspace::problem::{PlanningProblem, ProblemVisitor};
use piano_cspace::{Real, RealVectorSpace, SE2Space, SE3Space, TorusSpace};
use piano_geom::{Aabb2, Vec2};

/// A scene's planning problem, typed by its configuration space.
///
/// Match on it where the space matters (a picture of a polygon robot is not one of a
/// sphere), or hand it to a generic [`ProblemVisitor`] with [`SceneProblem::visit`].
#[derive(Clone)]
pub enum SceneProblem {
    /// A point or disc in the plane.
    R2(PlanningProblem<RealVectorSpace<2>>),
    /// A polygon or a planar mesh in SE(2).
    SE2(PlanningProblem<SE2Space>),
    /// A point or sphere in space.
    R3(PlanningProblem<RealVectorSpace<3>>),
    /// A mesh in SE(3).
    SE3(PlanningProblem<SE3Space>),
    /// A planar chain of 1 to [`MAX_JOINTS`] joints.
    Chain(ChainProblem),
}

/// A chain's planning problem: joint limits (Rⁿ) or none (the torus Tⁿ), and the number
/// of joints, in the type.
#[derive(Clone)]
#[allow(missing_docs)] // R3 is the problem of three joints with limits, T3 without, …
pub enum ChainProblem {
    R1(PlanningProblem<RealVectorSpace<1>>),
    R2(PlanningProblem<RealVectorSpace<2>>),
    R3(PlanningProblem<RealVectorSpace<3>>),
    R4(PlanningProblem<RealVectorSpace<4>>),
    R5(PlanningProblem<RealVectorSpace<5>>),
    R6(PlanningProblem<RealVectorSpace<6>>),
    R7(PlanningProblem<RealVectorSpace<7>>),
    R8(PlanningProblem<RealVectorSpace<8>>),
    T1(PlanningProblem<TorusSpace<1>>),
    T2(PlanningProblem<TorusSpace<2>>),
    T3(PlanningProblem<TorusSpace<3>>),
    T4(PlanningProblem<TorusSpace<4>>),
    T5(PlanningProblem<TorusSpace<5>>),
    T6(PlanningProblem<TorusSpace<6>>),
    T7(PlanningProblem<TorusSpace<7>>),
    T8(PlanningProblem<TorusSpace<8>>),
}

/// Work on a chain's problem that needs the joint count as a constant (a picture of the
/// arm for every `N`); a generic [`ProblemVisitor`] does for everything else.
pub trait ChainVisitor {
    /// What a visit gives back.
    type Output;
    /// A chain of `N` joints with limits.
    fn rn<const N: usize>(self, problem: PlanningProblem<RealVectorSpace<N>>) -> Self::Output;
    /// A chain of `N` joints without limits.
    fn tn<const N: usize>(self, problem: PlanningProblem<TorusSpace<N>>) -> Self::Output;
}

/// Every chain problem variant, as `macro!(variant, N, rn | tn)` rows.
macro_rules! each_chain {
    ($m:ident) => {
        $m! {
            R1 1 rn, R2 2 rn, R3 3 rn, R4 4 rn, R5 5 rn, R6 6 rn, R7 7 rn, R8 8 rn,
            T1 1 tn, T2 2 tn, T3 3 tn, T4 4 tn, T5 5 tn, T6 6 tn, T7 7 tn, T8 8 tn
        }
    };
}

impl ChainProblem {
    /// Hands the problem to a generic visitor.
    pub fn visit<V: ProblemVisitor>(self, visitor: V) -> V::Output {
        macro_rules! arms {
            ($($v:ident $n:literal $f:ident),*) => {
                match self { $(ChainProblem::$v(p) => visitor.visit(p),)* }
            };
        }
        each_chain!(arms)
    }

    /// Hands the problem to a visitor that needs the joint count as a constant.
    pub fn visit_chain<V: ChainVisitor>(self, visitor: V) -> V::Output {
        macro_rules! arms {
            ($($v:ident $n:literal $f:ident),*) => {
                match self { $(ChainProblem::$v(p) => visitor.$f::<$n>(p),)* }
            };
        }
        each_chain!(arms)
    }

    /// The number of joints.
    pub fn joint_count(&self) -> usize {
        macro_rules! arms {
            ($($v:ident $n:literal $f:ident),*) => {
                match self { $(ChainProblem::$v(_) => $n,)* }
            };
        }
        each_chain!(arms)
    }
}

impl SceneProblem {
    /// Hands the problem to a visitor, whatever its space.
    pub fn visit<V: ProblemVisitor>(self, visitor: V) -> V::Output {
        match self {
            SceneProblem::R2(p) => visitor.visit(p),
            SceneProblem::SE2(p) => visitor.visit(p),
            SceneProblem::R3(p) => visitor.visit(p),
            SceneProblem::SE3(p) => visitor.visit(p),
            SceneProblem::Chain(c) => c.visit(visitor),
        }
    }
}

/// Whether a problem's start and goal lie in its space's bounds and are collision-free.
struct EndpointsValid;

impl ProblemVisitor for EndpointsValid {
    type Output = (bool, bool);
    fn visit<S: piano_cspace::StateSpace + Clone + 'static>(
        self,
        p: PlanningProblem<S>,
    ) -> (bool, bool) {
        let goal_ok = p.goal.state().is_none_or(|g| p.si.is_valid(g));
        (p.si.is_valid(&p.start), goal_ok)
    }
}

impl Scene {
    /// The scene's planning problem, in the space the file names: the space with the
    /// scene's bounds, the robot as its validity checker, the motion resolution, the start
    /// and the goal with the goal tolerance.
    ///
    /// Loading a scene and planning on it with a planner named by a string, in any space,
    /// is three lines: piano-optimal's `Solve` is a visitor that makes the planner (any of
    /// piano-sampling's or piano-optimal's, with OMPL's parameter names) and runs it.
    ///
    /// ```
    /// use piano_collision::scene::Scene;
    /// use piano_optimal::solve::Solve;
    /// use piano_sampling::Termination;
    /// # let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/scenes");
    ///
    /// let scene = Scene::load(&dir.join("piano_movers.scene.json"))?;
    /// let solve = Solve::new("rrt-connect", Termination::iterations(20_000)).param("range", "2");
    /// let solved = scene.problem()?.visit(solve)?;
    ///
    /// assert!(solved.status.is_exact());
    /// assert_eq!(solved.space, "SE(2)");
    /// assert_eq!(solved.path.unwrap()[0], scene.start());
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    ///
    /// Other work on the problem, whatever its space, is a [`ProblemVisitor`] of one
    /// generic method (here the problem's dimension):
    ///
    /// ```
    /// use piano_collision::scene::Scene;
    /// use piano_cspace::StateSpace;
    /// use piano_cspace::problem::{PlanningProblem, ProblemVisitor};
    ///
    /// struct Dimension;
    /// impl ProblemVisitor for Dimension {
    ///     type Output = usize;
    ///     fn visit<S: StateSpace + Clone + 'static>(self, p: PlanningProblem<S>) -> usize {
    ///         p.space().coordinates(&p.start).len()
    ///     }
    /// }
    /// let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/scenes");
    /// let scene = Scene::load(&dir.join("window_se3.scene.json"))?;
    /// assert_eq!(scene.problem()?.visit(Dimension), 7); // x, y, z and a unit quaternion
    /// # Ok::<(), piano_collision::scene::SceneError>(())
    /// ```
    pub fn problem(&self) -> Result<SceneProblem, SceneError> {
        Ok(match self.kind {
            SpaceKind::R2 => SceneProblem::R2(self.r2_problem()?),
            SpaceKind::SE2 => SceneProblem::SE2(self.se2_problem()?),
            SpaceKind::R3 => SceneProblem::R3(self.r3_problem()?),
            SpaceKind::SE3 => SceneProblem::SE3(self.se3_problem()?),
            SpaceKind::Rn | SpaceKind::Tn => SceneProblem::Chain(self.chain_problem()?),
        })
    }

    fn chain_problem(&self) -> Result<ChainProblem, SceneError> {
        let n = self.joint_count().unwrap_or(0);
        macro_rules! arms {
            ($($n:literal $r:ident $t:ident),*) => {
                match (self.kind, n) {
                    $((SpaceKind::Rn, $n) => ChainProblem::$r(self.rn_problem::<$n>()?),
                      (SpaceKind::Tn, $n) => ChainProblem::$t(self.tn_problem::<$n>()?),)*
                    // The loader keeps chains within 1 ..= MAX_JOINTS links.
                    _ => {
                        return Err(self.err(
                            "robot.links",
                            format!("a chain needs 1 to {MAX_JOINTS} links, got {n}"),
                        ));
                    }
                }
            };
        }
        Ok(arms!(1 R1 T1, 2 R2 T2, 3 R3 T3, 4 R4 T4, 5 R5 T5, 6 R6 T6, 7 R7 T7, 8 R8 T8))
    }

    /// A point or disc robot's R2 scene as a [`PlanarWorld`] (boxes and polygons as
    /// polygons, circles as discs, the bounds as the box), the input of
    /// `piano_optimal::certify`'s certified optimum; `None` for other robots and spaces.
    pub fn planar_world(&self) -> Option<PlanarWorld> {
        let radius = match (&self.robot, self.kind) {
            (Robot::Point(_), SpaceKind::R2) => 0.0,
            (Robot::Disc(d), SpaceKind::R2) => d.radius,
            _ => return None,
        };
        let Workspace::Planar(world) = &self.workspace else {
            return None;
        };
        let obstacles = world
            .obstacles()
            .iter()
            .map(|o| match &o.shape {
                Shape2::Circle { center, radius } => Some(PlanarObstacle::Circle {
                    center: *center,
                    radius: *radius,
                }),
                shape => shape.to_polygon().map(PlanarObstacle::Polygon),
            })
            .collect::<Option<Vec<_>>>()?;
        let v = |c: &[Real]| Vec2::new(c[0], c[1]);
        Some(PlanarWorld {
            obstacles,
            bounds: Some(Aabb2::new(v(&self.bounds_min), v(&self.bounds_max))),
            radius,
            start: v(&self.start),
            goal: v(&self.goal),
        })
    }

    /// `piano check` of a scene: the problem builds (bounds, states, robot and space
    /// agree) and its start and goal lie inside the bounds and are collision-free.
    /// The error names the file and the offending field (`start` or `goal`).
    pub fn check_endpoints(&self) -> Result<(), SceneError> {
        let (start_ok, goal_ok) = match self.kind {
            SpaceKind::Rn | SpaceKind::Tn => {
                // Checked on the joints directly, for any joint count.
                let Robot::Chain(chain) = &self.robot else {
                    return Err(self.wrong_kind("a chain's joint space"));
                };
                let inside = |q: &[Real]| {
                    self.kind == SpaceKind::Tn
                        || q.iter()
                            .enumerate()
                            .all(|(i, &v)| v >= self.bounds_min[i] && v <= self.bounds_max[i])
                };
                (
                    inside(&self.start) && chain.is_valid_joints(&self.start),
                    inside(&self.goal) && chain.is_valid_joints(&self.goal),
                )
            }
            _ => self.problem()?.visit(EndpointsValid),
        };
        match (start_ok, goal_ok) {
            (true, true) => Ok(()),
            (false, _) => Err(self.err(
                "start",
                "the start state is invalid (out of bounds or in collision)",
            )),
            (_, false) => Err(self.err(
                "goal",
                "the goal state is invalid (out of bounds or in collision)",
            )),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use piano_cspace::StateSpace;

    /// The space's name and dimension, whatever the space.
    struct SpaceName;
    impl ProblemVisitor for SpaceName {
        type Output = (String, usize);
        fn visit<S: StateSpace + Clone + 'static>(self, p: PlanningProblem<S>) -> (String, usize) {
            (p.space().name(), p.space().coordinates(&p.start).len())
        }
    }

    fn fixture(name: &str) -> Scene {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/scenes");
        Scene::load(&dir.join(name)).unwrap()
    }

    #[test]
    fn every_fixture_gets_the_problem_of_the_space_its_file_names() {
        let cases = [
            ("narrow_passage.scene.json", SpaceKind::R2, 2),
            ("piano_movers.scene.json", SpaceKind::SE2, 3),
            ("sphere_cage.scene.json", SpaceKind::R3, 3),
            ("window_se3.scene.json", SpaceKind::SE3, 7),
            ("two_link_arm.scene.json", SpaceKind::Tn, 2),
            ("four_link_arm.scene.json", SpaceKind::Rn, 4),
        ];
        for (file, kind, dimension) in cases {
            let scene = fixture(file);
            assert_eq!(scene.kind, kind, "{file}");
            let problem = scene.problem().unwrap();
            let variant_fits = match (&problem, kind) {
                (SceneProblem::R2(_), SpaceKind::R2)
                | (SceneProblem::SE2(_), SpaceKind::SE2)
                | (SceneProblem::R3(_), SpaceKind::R3)
                | (SceneProblem::SE3(_), SpaceKind::SE3) => true,
                (SceneProblem::Chain(c), SpaceKind::Rn | SpaceKind::Tn) => {
                    c.joint_count() == dimension
                }
                _ => false,
            };
            assert!(variant_fits, "{file}: wrong variant for {kind:?}");
            let (_, coordinates) = problem.visit(SpaceName);
            assert_eq!(coordinates, dimension, "{file}");
        }
    }

    /// A chain visitor sees the joint count and topology of the file.
    struct Joints;
    impl ChainVisitor for Joints {
        type Output = (bool, usize);
        fn rn<const N: usize>(self, _: PlanningProblem<RealVectorSpace<N>>) -> (bool, usize) {
            (true, N)
        }
        fn tn<const N: usize>(self, _: PlanningProblem<TorusSpace<N>>) -> (bool, usize) {
            (false, N)
        }
    }

    #[test]
    fn chain_visitors_get_the_joint_count_as_a_constant() {
        let Ok(SceneProblem::Chain(c)) = fixture("four_link_arm.scene.json").problem() else {
            panic!("four_link_arm is a chain in Rn");
        };
        assert_eq!(c.visit_chain(Joints), (true, 4));
        let Ok(SceneProblem::Chain(c)) = fixture("two_link_arm.scene.json").problem() else {
            panic!("two_link_arm is a chain in Tn");
        };
        assert_eq!(c.visit_chain(Joints), (false, 2));
    }

    #[test]
    fn planar_world_of_a_disc_scene_and_none_for_others() {
        let forest = fixture("disc_forest.scene.json");
        let world = forest.planar_world().unwrap();
        let Robot::Disc(d) = &forest.robot else {
            panic!("disc_forest has a disc robot")
        };
        assert_eq!(world.radius, d.radius);
        let Workspace::Planar(w) = &forest.workspace else {
            panic!("disc_forest is planar")
        };
        assert_eq!(world.obstacles.len(), w.obstacles().len());
        assert_eq!(world.start, Vec2::new(forest.start[0], forest.start[1]));
        assert_eq!(world.goal, Vec2::new(forest.goal[0], forest.goal[1]));
        assert!(
            fixture("narrow_passage.scene.json")
                .planar_world()
                .is_some()
        );
        assert!(fixture("piano_movers.scene.json").planar_world().is_none());
        assert!(fixture("two_link_arm.scene.json").planar_world().is_none());
    }

    #[test]
    fn check_endpoints_names_the_colliding_end() {
        let scene = |start: &str, goal: &str| {
            let text = format!(
                r#"{{"space": "R2", "bounds": {{"min": [0, 0], "max": [10, 10]}},
                "robot": {{"type": "disc", "radius": 0.5}},
                "obstacles": [{{"type": "circle", "center": [5, 5], "radius": 1}}],
                "start": {start}, "goal": {goal}}}"#
            );
            Scene::parse(&text, "c.scene.json", None).unwrap()
        };
        assert!(scene("[1, 1]", "[9, 9]").check_endpoints().is_ok());
        let e = scene("[5, 6.2]", "[9, 9]").check_endpoints().unwrap_err();
        assert!(e.to_string().starts_with("c.scene.json: start: "), "{e}");
        let e = scene("[1, 1]", "[4.2, 5]").check_endpoints().unwrap_err();
        assert!(e.to_string().starts_with("c.scene.json: goal: "), "{e}");
        // The chain branch: the arm stretched straight through the box at (1.1, 0.9).
        let mut arm = fixture("two_link_arm.scene.json");
        assert!(arm.check_endpoints().is_ok());
        arm.goal = vec![(0.9 as Real).atan2(1.1), 0.0];
        let e = arm.check_endpoints().unwrap_err();
        assert_eq!(e.location, "goal: ", "{e}");
    }
}
