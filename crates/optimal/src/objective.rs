//! Optimisation objectives: what "best path" means.
//!
//! Every optimal planner in this crate minimises (or maximises) the cost an
//! [`Objective`] assigns to a path. A path's cost is built from the costs of its motions
//! with the objective's [`combine`](Objective::combine) operation, starting from its
//! [`identity`](Objective::identity):
//!
//! | objective | motion cost | combine | identity | better |
//! |---|---|---|---|---|
//! | [`PathLength`] | the space's distance | `+` | 0 | smaller |
//! | [`MaxMinClearance`] | the smallest clearance along the motion | `min` | +∞ | larger |
//! | [`StateCostIntegral`] | ∫ c(x) ds along the motion (trapezoid rule) | `+` | 0 | smaller |
//!
//! The planners never compare costs with `<`: they ask [`Objective::is_better`], so the
//! same code maximises clearance and minimises length. An objective may carry a cost
//! threshold: a planner stops as soon as its best cost is at least as good as the
//! threshold ([`Objective::is_satisfied`]), as OMPL's `OptimizationObjective` does.
//!
//! Informed techniques need an admissible heuristic: a lower bound on the cost of any
//! motion ([`Objective::motion_cost_heuristic`]) and on the cost to go
//! ([`Objective::cost_to_go`]). When the motion cost is at least a constant times the
//! distance ([`Objective::distance_scale`]), the set of states that can improve a
//! solution is a prolate hyperspheroid, which [`crate::informed`] samples directly.
//!
//! # References
//! K. Hauser, "OMPL optimization objectives" (the `OptimizationObjective` interface of
//! OMPL, whose conventions are followed here); L. Jaillet, J. Cortés, T. Siméon,
//! "Sampling-based path planning on configuration-space costmaps", IEEE T-RO 26(4), 2010
//! (state-cost integrals).

use piano_cspace::problem::Goal;
use piano_cspace::validity::SpaceInformation;
use piano_cspace::{Real, StateSpace};
use std::sync::Arc;

/// A cost value. Whether smaller or larger is better depends on the objective.
pub type Cost = Real;

/// An optimisation objective over the paths of a space.
///
/// # Contract
/// * `combine` is associative with identity `identity()`, and monotone: combining a cost
///   with another never makes it better (`!is_better(combine(a, b), a)`). This is what
///   makes tree costs (cost-to-come) and Dijkstra on roadmaps correct.
/// * `is_better` is a strict order; `infinite()` is worse than every finite cost.
/// * the heuristics are admissible: `motion_cost_heuristic(a, b)` is never better than
///   the cost of any valid path from `a` to `b`, `cost_to_go(x)` never better than the
///   cost of any path from `x` into the goal.
pub trait Objective<S: StateSpace>: Send + Sync {
    /// A short name (`"length"`).
    fn name(&self) -> &'static str;

    /// The cost of the straight motion (the space's interpolation) from `a` to `b`.
    fn motion_cost(&self, si: &SpaceInformation<S>, a: &S::State, b: &S::State) -> Cost;

    /// Two costs in sequence.
    fn combine(&self, a: Cost, b: Cost) -> Cost;

    /// The cost of the empty path.
    fn identity(&self) -> Cost;

    /// A cost worse than every path's (no path).
    fn infinite(&self) -> Cost;

    /// Whether `a` is strictly better than `b`.
    fn is_better(&self, a: Cost, b: Cost) -> bool;

    /// The cost at which planning may stop, if any.
    fn threshold(&self) -> Option<Cost>;

    /// Whether `cost` is at least as good as the threshold (never, without one).
    fn is_satisfied(&self, cost: Cost) -> bool {
        self.threshold().is_some_and(|t| !self.is_better(t, cost))
    }

    /// An admissible estimate (lower bound) of the cost of any path from `a` to `b`.
    /// The default, `identity()`, is admissible for every monotone objective.
    fn motion_cost_heuristic(
        &self,
        _si: &SpaceInformation<S>,
        _a: &S::State,
        _b: &S::State,
    ) -> Cost {
        self.identity()
    }

    /// An admissible estimate of the cost from `state` into the goal.
    fn cost_to_go(&self, _si: &SpaceInformation<S>, _state: &S::State, _goal: &Goal<S>) -> Cost {
        self.identity()
    }

    /// `Some(w)` when every motion costs at least `w` times its length (path length:
    /// 1), so that the informed set is a prolate hyperspheroid of transverse diameter
    /// `c / w`; `None` otherwise.
    fn distance_scale(&self) -> Option<Real> {
        None
    }

    /// Whether the cost of a motion equals the cost of the reversed motion.
    fn is_symmetric(&self) -> bool {
        true
    }

    /// Whether a motion's cost is exactly the space's distance between its end states
    /// (path length), so planners may reuse the distances their neighbour queries return.
    fn motion_cost_is_distance(&self) -> bool {
        false
    }

    /// The cost of a whole path.
    fn path_cost(&self, si: &SpaceInformation<S>, path: &[S::State]) -> Cost {
        path.windows(2).fold(self.identity(), |c, w| {
            self.combine(c, self.motion_cost(si, &w[0], &w[1]))
        })
    }

    /// The better of two costs.
    fn better_of(&self, a: Cost, b: Cost) -> Cost {
        if self.is_better(b, a) { b } else { a }
    }
}

/// Shortest path in the space's metric (OMPL's `PathLengthOptimizationObjective`).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PathLength {
    /// Stop once a path at most this long is found.
    pub threshold: Option<Real>,
}

impl PathLength {
    /// Path length, optimised for the whole budget.
    pub fn new() -> Self {
        Self::default()
    }

    /// Path length, stopping at the first path no longer than `threshold`.
    pub fn with_threshold(threshold: Real) -> Self {
        Self {
            threshold: Some(threshold),
        }
    }
}

/// The distance from a state into a goal, less its tolerance (admissible cost-to-go of
/// length-like objectives, as OMPL's `goalRegionCostToGo`).
fn goal_distance<S: StateSpace>(space: &S, state: &S::State, goal: &Goal<S>) -> Real {
    (goal.distance(space, state) - goal.tolerance()).max(0.0)
}

impl<S: StateSpace> Objective<S> for PathLength {
    fn name(&self) -> &'static str {
        "length"
    }

    #[inline]
    fn motion_cost(&self, si: &SpaceInformation<S>, a: &S::State, b: &S::State) -> Cost {
        si.distance(a, b)
    }

    #[inline]
    fn combine(&self, a: Cost, b: Cost) -> Cost {
        a + b
    }

    fn identity(&self) -> Cost {
        0.0
    }

    fn infinite(&self) -> Cost {
        Real::INFINITY
    }

    #[inline]
    fn is_better(&self, a: Cost, b: Cost) -> bool {
        a < b
    }

    fn threshold(&self) -> Option<Cost> {
        self.threshold
    }

    #[inline]
    fn motion_cost_heuristic(&self, si: &SpaceInformation<S>, a: &S::State, b: &S::State) -> Cost {
        si.distance(a, b)
    }

    fn cost_to_go(&self, si: &SpaceInformation<S>, state: &S::State, goal: &Goal<S>) -> Cost {
        goal_distance(si.space(), state, goal)
    }

    fn distance_scale(&self) -> Option<Real> {
        Some(1.0)
    }

    fn motion_cost_is_distance(&self) -> bool {
        true
    }
}

/// Maximise the smallest clearance along the path (OMPL's
/// `MaximizeMinClearanceObjective`): a motion's cost is the least clearance of the
/// states it passes at the motion-check resolution, a path's the least of its motions'.
///
/// Needs a validity checker that reports clearance
/// ([`StateValidityChecker::clearance`](piano_cspace::validity::StateValidityChecker::clearance));
/// a state whose clearance is unknown counts as clearance 0.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct MaxMinClearance {
    /// Stop once a path whose least clearance is at least this is found.
    pub threshold: Option<Real>,
}

impl MaxMinClearance {
    /// Clearance, optimised for the whole budget.
    pub fn new() -> Self {
        Self::default()
    }

    fn clearance<S: StateSpace>(si: &SpaceInformation<S>, s: &S::State) -> Real {
        si.checker().clearance(s).unwrap_or(0.0)
    }
}

impl<S: StateSpace> Objective<S> for MaxMinClearance {
    fn name(&self) -> &'static str {
        "max_min_clearance"
    }

    fn motion_cost(&self, si: &SpaceInformation<S>, a: &S::State, b: &S::State) -> Cost {
        let n = si.motion_segments(a, b);
        let mut least = Self::clearance(si, a).min(Self::clearance(si, b));
        let inv = 1.0 / n as Real;
        for j in 1..n {
            let s = si.space().interpolate(a, b, j as Real * inv);
            least = least.min(Self::clearance(si, &s));
        }
        least
    }

    fn combine(&self, a: Cost, b: Cost) -> Cost {
        a.min(b)
    }

    fn identity(&self) -> Cost {
        Real::INFINITY
    }

    fn infinite(&self) -> Cost {
        Real::NEG_INFINITY
    }

    fn is_better(&self, a: Cost, b: Cost) -> bool {
        a > b
    }

    fn threshold(&self) -> Option<Cost> {
        self.threshold
    }
}

/// A state-cost function: the cost density of a state (at least 0).
pub type StateCostFn<S> = Arc<dyn Fn(&<S as StateSpace>::State) -> Real + Send + Sync>;

/// The integral of a state cost along the path (OMPL's `StateCostIntegralObjective`):
/// a motion costs `d(a, b) · (c(a) + c(b)) / 2`, or, with `interpolate`, the trapezoid
/// rule over the states at the motion-check resolution.
#[derive(Clone)]
pub struct StateCostIntegral<S: StateSpace> {
    /// The cost density.
    pub cost: StateCostFn<S>,
    /// Integrate over the interpolated states rather than the end points only.
    pub interpolate: bool,
    /// A lower bound on the cost density everywhere (0 if unknown); the heuristics
    /// scale distances by it.
    pub lower_bound: Real,
    /// Stop once a path this cheap is found.
    pub threshold: Option<Real>,
}

impl<S: StateSpace> StateCostIntegral<S> {
    /// The integral of `cost`, which is never below `lower_bound`.
    pub fn new(cost: StateCostFn<S>, lower_bound: Real) -> Self {
        Self {
            cost,
            interpolate: false,
            lower_bound: lower_bound.max(0.0),
            threshold: None,
        }
    }
}

impl<S: StateSpace> Objective<S> for StateCostIntegral<S> {
    fn name(&self) -> &'static str {
        "state_cost_integral"
    }

    fn motion_cost(&self, si: &SpaceInformation<S>, a: &S::State, b: &S::State) -> Cost {
        let space = si.space();
        if !self.interpolate {
            return 0.5 * space.distance(a, b) * ((self.cost)(a) + (self.cost)(b));
        }
        let n = si.motion_segments(a, b);
        let inv = 1.0 / n as Real;
        let mut total = 0.0;
        let mut prev = a.clone();
        let mut prev_cost = (self.cost)(a);
        for j in 1..=n {
            let s = if j == n {
                b.clone()
            } else {
                space.interpolate(a, b, j as Real * inv)
            };
            let c = (self.cost)(&s);
            total += 0.5 * space.distance(&prev, &s) * (prev_cost + c);
            prev = s;
            prev_cost = c;
        }
        total
    }

    fn combine(&self, a: Cost, b: Cost) -> Cost {
        a + b
    }

    fn identity(&self) -> Cost {
        0.0
    }

    fn infinite(&self) -> Cost {
        Real::INFINITY
    }

    fn is_better(&self, a: Cost, b: Cost) -> bool {
        a < b
    }

    fn threshold(&self) -> Option<Cost> {
        self.threshold
    }

    fn motion_cost_heuristic(&self, si: &SpaceInformation<S>, a: &S::State, b: &S::State) -> Cost {
        self.lower_bound * si.distance(a, b)
    }

    fn cost_to_go(&self, si: &SpaceInformation<S>, state: &S::State, goal: &Goal<S>) -> Cost {
        self.lower_bound * goal_distance(si.space(), state, goal)
    }

    fn distance_scale(&self) -> Option<Real> {
        (self.lower_bound > 0.0).then_some(self.lower_bound)
    }
}

/// The objective a planner uses unless told otherwise: path length without threshold.
pub fn default_objective<S: StateSpace>() -> Arc<dyn Objective<S>> {
    Arc::new(PathLength::new())
}

#[cfg(test)]
mod tests {
    use super::*;
    use piano_cspace::RealVectorSpace;

    fn plane() -> SpaceInformation<RealVectorSpace<2>> {
        let space = RealVectorSpace::new([0.0, 0.0], [10.0, 10.0]).unwrap();
        SpaceInformation::new(space, Arc::new(|_: &[Real; 2]| true))
    }

    #[test]
    fn length_adds_and_prefers_shorter() {
        let si = plane();
        let o = PathLength::with_threshold(5.0);
        let path = [[0.0, 0.0], [3.0, 4.0], [3.0, 5.0]];
        assert_eq!(
            Objective::<RealVectorSpace<2>>::path_cost(&o, &si, &path),
            6.0
        );
        assert!(Objective::<RealVectorSpace<2>>::is_better(&o, 1.0, 2.0));
        assert!(Objective::<RealVectorSpace<2>>::is_satisfied(&o, 5.0));
        assert!(!Objective::<RealVectorSpace<2>>::is_satisfied(&o, 5.1));
    }

    #[test]
    fn state_cost_integral_of_a_constant_is_length_times_the_constant() {
        let si = plane();
        let mut o = StateCostIntegral::<RealVectorSpace<2>>::new(Arc::new(|_| 2.0), 2.0);
        let a = [1.0, 1.0];
        let b = [4.0, 5.0];
        assert!((o.motion_cost(&si, &a, &b) - 10.0).abs() < 1e-12);
        o.interpolate = true;
        assert!((o.motion_cost(&si, &a, &b) - 10.0).abs() < 1e-12);
        assert_eq!(o.motion_cost_heuristic(&si, &a, &b), 10.0);
    }

    #[test]
    fn state_cost_integral_of_a_linear_density_is_exact_by_trapezoids() {
        let si = plane();
        let o = StateCostIntegral::<RealVectorSpace<2>>::new(Arc::new(|s| s[0]), 0.0);
        // ∫_0^4 x dx = 8 along the x axis; the trapezoid rule is exact for linear c.
        assert!((o.motion_cost(&si, &[0.0, 1.0], &[4.0, 1.0]) - 8.0).abs() < 1e-12);
    }

    #[test]
    fn clearance_takes_the_least_and_prefers_more() {
        let o = MaxMinClearance::new();
        let c = |a, b| Objective::<RealVectorSpace<2>>::combine(&o, a, b);
        assert_eq!(c(Objective::<RealVectorSpace<2>>::identity(&o), 3.0), 3.0);
        assert_eq!(c(2.0, 3.0), 2.0);
        assert!(Objective::<RealVectorSpace<2>>::is_better(&o, 3.0, 2.0));
        assert!(Objective::<RealVectorSpace<2>>::is_better(
            &o,
            0.0,
            Objective::<RealVectorSpace<2>>::infinite(&o)
        ));
    }
}
