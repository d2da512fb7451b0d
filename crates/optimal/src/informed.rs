//! Informed sampling: once a solution of cost `c` exists, only states `x` whose
//! heuristic cost `ĝ(x) + ĥ(x)` (a lower bound on the cost of any path through `x`) is
//! better than `c` can improve it. Sampling anywhere else wastes the sample.
//!
//! For path length (and every objective whose motion cost is at least `w` times the
//! distance, [`Objective::distance_scale`]), with a single goal state, that set is
//! `{x : d(x_s, x) + d(x, x_g) < c/w}`. In Rⁿ it is a **prolate hyperspheroid** with
//! foci `x_s`, `x_g` and transverse diameter `c/w`, which [`PhsSampler`] samples
//! directly: a uniform point of the unit ball, stretched by the radii
//! `(c/2, √(c² − c_min²)/2, …)` and rotated onto the focal axis (Gammell et al. 2014).
//!
//! For SE(2) and SE(3) the distance is `‖Δp‖ + w_r·d_rot`, so a path through `x` costs
//! at least `‖p_s − p‖ + ‖p − p_g‖ + w_r·d_rot(r_s, r_g)` (the rotation part obeys the
//! triangle inequality). The sampler draws the **position** from the hyperspheroid of
//! transverse diameter `c/w − w_r·d_rot(r_s, r_g)`, the rotation uniformly, and keeps
//! the state when its exact heuristic is better than `c`: a uniform sample of the exact
//! informed set, with a smaller proposal than OMPL's (which uses `c` for the position).
//!
//! Where direct sampling does not apply (other spaces, goal regions, objectives without a
//! distance scale) [`RejectionSampler`] draws uniformly and rejects states outside the
//! informed set (OMPL's `RejectionInfSampler`). When the hyperspheroid is larger than
//! the bounds, uniform sampling with rejection is cheaper and is used instead.
//!
//! # References
//! J. D. Gammell, S. S. Srinivasa, T. D. Barfoot, "Informed RRT*: optimal sampling-based
//! path planning focused via direct sampling of an admissible ellipsoidal heuristic",
//! IROS 2014; J. D. Gammell, T. D. Barfoot, S. S. Srinivasa, "Informed sampling for
//! asymptotically optimal path planning", IEEE T-RO 34(4), 2018.

use crate::connection::unit_ball_volume;
use crate::objective::{Cost, Objective};
use piano_cspace::problem::Goal;
use piano_cspace::validity::SpaceInformation;
use piano_cspace::{Real, RealVectorSpace, Rng, SE2Space, SE3Space, Se2, Se3, StateSpace};
use piano_geom::{Vec3, angle_difference};
use rand::RngExt;
use std::any::Any;

/// The set of states that can improve the current solution, and the heuristic that
/// defines it.
pub struct InformedSet<'a, S: StateSpace> {
    /// The problem's space and checker.
    pub si: &'a SpaceInformation<S>,
    /// The objective.
    pub objective: &'a dyn Objective<S>,
    /// The start state.
    pub start: &'a S::State,
    /// The goal.
    pub goal: &'a Goal<S>,
    /// The cost to improve on (infinite: no solution yet, the whole space).
    pub best: Cost,
}

impl<S: StateSpace> InformedSet<'_, S> {
    /// The admissible estimate `ĝ(x) + ĥ(x)` of the best path through `x`.
    pub fn heuristic(&self, x: &S::State) -> Cost {
        let o = self.objective;
        o.combine(
            o.motion_cost_heuristic(self.si, self.start, x),
            o.cost_to_go(self.si, x, self.goal),
        )
    }

    /// Whether `x` can improve the solution.
    pub fn contains(&self, x: &S::State) -> bool {
        !self.has_solution() || self.objective.is_better(self.heuristic(x), self.best)
    }

    /// Whether a solution exists (else the informed set is the whole space).
    pub fn has_solution(&self) -> bool {
        self.objective
            .is_better(self.best, self.objective.infinite())
    }
}

/// A sampler of the informed set.
///
/// [`Self::sample`] takes `&self`: a sampler draws from the generator it is given, not
/// from state of its own (one that needs state keeps it behind a lock), so that
/// [`Self::sample_valid_seeded`] can share one sampler between the threads.
pub trait InformedSampler<S: StateSpace>: Send + Sync {
    /// A state of the informed set (within the bounds; not checked for validity), or
    /// `None` when `attempts` proposals all fell outside.
    fn sample(
        &self,
        set: &InformedSet<'_, S>,
        attempts: usize,
        rng: &mut dyn Rng,
    ) -> Option<S::State>;

    /// One valid state of the informed set per seed, each from its own generator
    /// `seeded_rng(seed)` ([`Self::sample`], then the validity check; `None` when either
    /// fails), in the seeds' order: a batch that depends on the seeds only, drawn in
    /// parallel on rayon's current pool.
    fn sample_valid_seeded(
        &self,
        set: &InformedSet<'_, S>,
        attempts: usize,
        seeds: &[u64],
    ) -> Vec<Option<S::State>> {
        piano_sampling::parallel::map_in_order(seeds, |&seed| {
            self.sample(set, attempts, &mut piano_cspace::seeded_rng(seed))
                .filter(|s| set.si.is_valid(s))
        })
    }

    /// An upper bound on the measure of the informed set (at most the space's measure).
    fn measure(&self, set: &InformedSet<'_, S>) -> Real;

    /// A short name.
    fn name(&self) -> &'static str;
}

/// Uniform proposals, rejected outside the informed set (any space, any objective).
#[derive(Clone, Copy, Debug, Default)]
pub struct RejectionSampler;

impl<S: StateSpace> InformedSampler<S> for RejectionSampler {
    fn sample(
        &self,
        set: &InformedSet<'_, S>,
        attempts: usize,
        rng: &mut dyn Rng,
    ) -> Option<S::State> {
        (0..attempts.max(1))
            .map(|_| set.si.space().sample_uniform(rng))
            .find(|x| set.contains(x))
    }

    fn measure(&self, set: &InformedSet<'_, S>) -> Real {
        set.si.space().measure()
    }

    fn name(&self) -> &'static str {
        "rejection"
    }
}

/// A space whose states have a Euclidean position part of `K` coordinates, with the
/// distance `‖Δp‖ + d_rest` (`d_rest` a metric on the rest of the state).
pub trait PositionPart<const K: usize>: StateSpace {
    /// The position coordinates.
    fn position(&self, s: &Self::State) -> [Real; K];
    /// `rest` with its position replaced by `p`.
    fn with_position(&self, p: [Real; K], rest: &Self::State) -> Self::State;
    /// The bounds of the position.
    fn position_bounds(&self) -> ([Real; K], [Real; K]);
    /// The distance between the non-position parts.
    fn rest_distance(&self, a: &Self::State, b: &Self::State) -> Real;
    /// The measure of the non-position part (1 when there is none), so that the space's
    /// measure is the position volume times it.
    fn rest_measure(&self) -> Real;
}

impl<const N: usize> PositionPart<N> for RealVectorSpace<N> {
    fn position(&self, s: &[Real; N]) -> [Real; N] {
        *s
    }
    fn with_position(&self, p: [Real; N], _rest: &[Real; N]) -> [Real; N] {
        p
    }
    fn position_bounds(&self) -> ([Real; N], [Real; N]) {
        (*self.low(), *self.high())
    }
    fn rest_distance(&self, _a: &[Real; N], _b: &[Real; N]) -> Real {
        0.0
    }
    fn rest_measure(&self) -> Real {
        1.0
    }
}

impl PositionPart<2> for SE2Space {
    fn position(&self, s: &Se2) -> [Real; 2] {
        [s.x, s.y]
    }
    fn with_position(&self, p: [Real; 2], rest: &Se2) -> Se2 {
        Se2::new(p[0], p[1], rest.theta)
    }
    fn position_bounds(&self) -> ([Real; 2], [Real; 2]) {
        (*self.position_space().low(), *self.position_space().high())
    }
    fn rest_distance(&self, a: &Se2, b: &Se2) -> Real {
        self.rotation_weight() * angle_difference(a.theta, b.theta).abs()
    }
    fn rest_measure(&self) -> Real {
        self.rotation_weight() * std::f64::consts::TAU
    }
}

impl PositionPart<3> for SE3Space {
    fn position(&self, s: &Se3) -> [Real; 3] {
        s.position.to_array()
    }
    fn with_position(&self, p: [Real; 3], rest: &Se3) -> Se3 {
        Se3::new(Vec3::from(p), rest.rotation)
    }
    fn position_bounds(&self) -> ([Real; 3], [Real; 3]) {
        (*self.position_space().low(), *self.position_space().high())
    }
    fn rest_distance(&self, a: &Se3, b: &Se3) -> Real {
        // Everything but the position: the weighted rotation distance.
        let only_rotation = |s: &Se3| Se3::new(Vec3::ZERO, s.rotation);
        self.distance(&only_rotation(a), &only_rotation(b))
    }
    fn rest_measure(&self) -> Real {
        self.measure() / self.position_space().measure().max(Real::MIN_POSITIVE)
    }
}

/// Direct sampling of the prolate hyperspheroid over a space's position part.
#[derive(Clone, Copy, Debug, Default)]
pub struct PhsSampler<const K: usize>;

/// The hyperspheroid of one query: centre, focal axis, radii.
struct Phs<const K: usize> {
    centre: [Real; K],
    /// Householder vector mapping e₁ onto the focal axis (None: identity).
    householder: Option<[Real; K]>,
    radii: [Real; K],
}

impl<const K: usize> Phs<K> {
    /// The hyperspheroid with foci `a`, `b` and transverse diameter `c`; `None` when
    /// `c` does not exceed the focal distance (the set is empty or a segment).
    fn new(a: [Real; K], b: [Real; K], c: Real) -> Option<Self> {
        let mut axis = [0.0; K];
        let mut centre = [0.0; K];
        for i in 0..K {
            axis[i] = b[i] - a[i];
            centre[i] = 0.5 * (a[i] + b[i]);
        }
        let c_min = axis.iter().map(|x| x * x).sum::<Real>().sqrt();
        if c.is_nan() || c <= c_min {
            return None;
        }
        let mut radii = [0.5 * (c * c - c_min * c_min).max(0.0).sqrt(); K];
        if K > 0 {
            radii[0] = 0.5 * c;
        }
        let householder = if c_min > 0.0 && K > 1 {
            for x in axis.iter_mut() {
                *x /= c_min;
            }
            // v = e₁ − a; H = I − 2vvᵀ/(vᵀv) maps e₁ to a (skip when a = e₁ already).
            let mut v = axis.map(|x| -x);
            v[0] += 1.0;
            let vv: Real = v.iter().map(|x| x * x).sum();
            (vv > 1e-24).then_some(v)
        } else {
            None
        };
        Some(Self {
            centre,
            householder,
            radii,
        })
    }

    fn volume(&self) -> Real {
        unit_ball_volume(K) * self.radii.iter().product::<Real>()
    }

    fn sample(&self, rng: &mut dyn Rng) -> [Real; K] {
        // A uniform point of the unit ball: rejection from the cube for K ≤ 3 (it accepts
        // more than half the proposals), else a Gaussian direction at radius U^{1/K}.
        let mut x = [0.0; K];
        if K <= 3 {
            loop {
                let mut norm = 0.0;
                for xi in x.iter_mut() {
                    *xi = 2.0 * rng.random::<Real>() - 1.0;
                    norm += *xi * *xi;
                }
                if norm <= 1.0 {
                    break;
                }
            }
        } else {
            let mut norm = 0.0;
            while norm == 0.0 {
                norm = 0.0;
                for xi in x.iter_mut() {
                    *xi = rng.sample::<Real, _>(rand_distr::StandardNormal);
                    norm += *xi * *xi;
                }
            }
            let r = rng.random::<Real>().powf(1.0 / K as Real) / norm.sqrt();
            for xi in x.iter_mut() {
                *xi *= r;
            }
        }
        for (xi, r) in x.iter_mut().zip(&self.radii) {
            *xi *= r;
        }
        if let Some(v) = &self.householder {
            let vv: Real = v.iter().map(|a| a * a).sum();
            let vx: Real = v.iter().zip(&x).map(|(a, b)| a * b).sum();
            let f = 2.0 * vx / vv;
            for (xi, vi) in x.iter_mut().zip(v) {
                *xi -= f * vi;
            }
        }
        for (xi, c) in x.iter_mut().zip(&self.centre) {
            *xi += c;
        }
        x
    }
}

impl<const K: usize> PhsSampler<K> {
    /// The hyperspheroid of the position part for this informed set, when direct
    /// sampling applies.
    fn phs<S: PositionPart<K>>(set: &InformedSet<'_, S>) -> Option<Phs<K>> {
        let w = set.objective.distance_scale()?;
        let goal = set.goal.state()?;
        if !set.has_solution() {
            return None;
        }
        let space = set.si.space();
        let c = set.best / w - space.rest_distance(set.start, goal);
        Phs::new(space.position(set.start), space.position(goal), c)
    }

    fn position_volume<S: PositionPart<K>>(space: &S) -> Real {
        let (lo, hi) = space.position_bounds();
        (0..K).map(|i| hi[i] - lo[i]).product()
    }
}

impl<S: PositionPart<K>, const K: usize> InformedSampler<S> for PhsSampler<K> {
    fn sample(
        &self,
        set: &InformedSet<'_, S>,
        attempts: usize,
        rng: &mut dyn Rng,
    ) -> Option<S::State> {
        let space = set.si.space();
        let phs = match Self::phs(set) {
            Some(p) if p.volume() < Self::position_volume(space) => p,
            // No solution, no direct form, or a hyperspheroid larger than the bounds:
            // uniform proposals are cheaper.
            _ => return RejectionSampler.sample(set, attempts, rng),
        };
        let (lo, hi) = space.position_bounds();
        for _ in 0..attempts.max(1) {
            let p = phs.sample(rng);
            if (0..K).any(|i| p[i] < lo[i] || p[i] > hi[i]) {
                continue;
            }
            let x = space.with_position(p, &space.sample_uniform(rng));
            if set.contains(&x) {
                return Some(x);
            }
        }
        None
    }

    fn measure(&self, set: &InformedSet<'_, S>) -> Real {
        let space = set.si.space();
        match Self::phs(set) {
            Some(p) => (p.volume() * space.rest_measure()).min(space.measure()),
            None if set.has_solution()
                && set.objective.distance_scale().is_some()
                && set.goal.state().is_some() =>
            {
                0.0
            }
            None => space.measure(),
        }
    }

    fn name(&self) -> &'static str {
        "prolate_hyperspheroid"
    }
}

/// The informed sampler for a space: direct hyperspheroid sampling for Rⁿ (n ≤ 16) and
/// for the position part of SE(2) and SE(3), rejection sampling for every other space.
///
/// The planners are generic over any [`StateSpace`]; this function is the one place
/// where piano looks at which space it has been given (by `TypeId`), so that the CLI's
/// and the benchmarks' generic registries get direct sampling where it exists. A planner
/// for another space takes its own sampler through its `with_informed_sampler`.
pub fn default_informed_sampler<S: StateSpace + 'static>() -> Box<dyn InformedSampler<S>> {
    fn cast<S: StateSpace + 'static, T: StateSpace + 'static>(
        b: Box<dyn InformedSampler<T>>,
    ) -> Option<Box<dyn InformedSampler<S>>> {
        let any: Box<dyn Any> = Box::new(b);
        any.downcast::<Box<dyn InformedSampler<S>>>()
            .ok()
            .map(|b| *b)
    }
    macro_rules! try_spaces {
        ($($t:ty => $k:literal),* $(,)?) => {
            $(
                if let Some(b) = cast::<S, $t>(Box::new(PhsSampler::<$k>)) {
                    return b;
                }
            )*
        };
    }
    try_spaces!(
        SE2Space => 2, SE3Space => 3,
        RealVectorSpace<1> => 1, RealVectorSpace<2> => 2, RealVectorSpace<3> => 3,
        RealVectorSpace<4> => 4, RealVectorSpace<5> => 5, RealVectorSpace<6> => 6,
        RealVectorSpace<7> => 7, RealVectorSpace<8> => 8, RealVectorSpace<9> => 9,
        RealVectorSpace<10> => 10, RealVectorSpace<11> => 11, RealVectorSpace<12> => 12,
        RealVectorSpace<13> => 13, RealVectorSpace<14> => 14, RealVectorSpace<15> => 15,
        RealVectorSpace<16> => 16,
    );
    Box::new(RejectionSampler)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::objective::{MaxMinClearance, PathLength};
    use piano_cspace::{TorusSpace, seeded_rng};
    use std::sync::Arc;

    fn si<S: StateSpace>(space: S) -> SpaceInformation<S> {
        SpaceInformation::new(space, Arc::new(|_: &S::State| true))
    }

    #[test]
    fn phs_samples_lie_in_the_ellipse_and_fill_it() {
        let si = si(RealVectorSpace::new([-10.0, -10.0], [10.0, 10.0]).unwrap());
        let start = [-3.0, 1.0];
        let goal = Goal::State {
            state: [3.0, -1.0],
            tolerance: 0.0,
        };
        let obj = PathLength::new();
        let best = 8.0;
        let set = InformedSet {
            si: &si,
            objective: &obj,
            start: &start,
            goal: &goal,
            best,
        };
        let s = default_informed_sampler::<RealVectorSpace<2>>();
        assert_eq!(s.name(), "prolate_hyperspheroid");
        let mut rng = seeded_rng(1);
        let n = 20_000;
        let mut far = 0;
        let mut centre = [0.0; 2];
        for _ in 0..n {
            let x = s.sample(&set, 100, &mut rng).unwrap();
            let f = si.distance(&start, &x) + si.distance(&x, &[3.0, -1.0]);
            assert!(f < best);
            if f > 0.9 * best + 0.1 * 40f64.sqrt() {
                far += 1;
            }
            centre[0] += x[0] / n as Real;
            centre[1] += x[1] / n as Real;
        }
        // The outer shell holds a fair share of the samples, and the mean is the centre.
        assert!(far > n / 20, "{far}");
        assert!(
            centre[0].abs() < 0.05 && centre[1].abs() < 0.05,
            "{centre:?}"
        );
        // Measure: π · a · b with a = 4, b = √(64 − 40)/2.
        let want = std::f64::consts::PI * 4.0 * (24f64).sqrt() / 2.0;
        assert!((s.measure(&set) - want).abs() < 1e-9);
    }

    #[test]
    fn se2_samples_respect_the_full_heuristic() {
        let space = SE2Space::new([-10.0, -10.0], [10.0, 10.0]);
        let si = si(space);
        let start = Se2::new(-2.0, 0.0, 0.0);
        let goal_state = Se2::new(2.0, 0.0, 1.0);
        let goal = Goal::State {
            state: goal_state,
            tolerance: 0.0,
        };
        let obj = PathLength::new();
        let set = InformedSet {
            si: &si,
            objective: &obj,
            start: &start,
            goal: &goal,
            best: 6.0,
        };
        let s = default_informed_sampler::<SE2Space>();
        assert_eq!(s.name(), "prolate_hyperspheroid");
        let mut rng = seeded_rng(2);
        for _ in 0..2000 {
            let x = s.sample(&set, 1000, &mut rng).unwrap();
            assert!(si.distance(&start, &x) + si.distance(&x, &goal_state) < 6.0);
        }
    }

    #[test]
    fn other_spaces_and_objectives_fall_back_to_rejection() {
        assert_eq!(
            default_informed_sampler::<TorusSpace<2>>().name(),
            "rejection"
        );
        let si = si(RealVectorSpace::new([0.0, 0.0], [1.0, 1.0]).unwrap());
        let obj = MaxMinClearance::new();
        let start = [0.1, 0.1];
        let goal = Goal::State {
            state: [0.9, 0.9],
            tolerance: 0.0,
        };
        let set = InformedSet {
            si: &si,
            objective: &obj,
            start: &start,
            goal: &goal,
            best: 0.2,
        };
        // No heuristic for clearance: every state may improve.
        let s = default_informed_sampler::<RealVectorSpace<2>>();
        assert!(s.sample(&set, 1, &mut seeded_rng(3)).is_some());
    }
}
