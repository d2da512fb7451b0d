//! State validity and motion validity, independent of how collisions are computed.
//!
//! Planners ask two questions: *is this state valid?* and *is the straight motion (the
//! space's interpolation) between two states valid?* [`StateValidityChecker`] answers the
//! first; the collision crate implements it for its scenes and robots, and a closure
//! works too. [`SpaceInformation`] bundles a space with a checker and answers the second
//! by OMPL's discrete motion validation: the motion is cut into
//! `n = ⌈d(a, b) / (resolution · maximum extent)⌉` segments — for SE(2), SE(3) and
//! other products the largest such count of the components, each against its own extent
//! ([`StateSpace::valid_segment_count`], as OMPL's compound spaces compute it) — the end
//! state is checked first, then the interior states in bisection order (coarse to fine),
//! so that an invalid motion is usually rejected after few checks. It counts every check.
//!
//! # Example
//! ```
//! use piano_cspace::{RealVectorSpace, validity::SpaceInformation};
//! use std::sync::Arc;
//!
//! let plane = RealVectorSpace::new([0.0, 0.0], [10.0, 10.0]).unwrap();
//! // A wall at 4 ≤ x ≤ 6 with a gap at y > 8.
//! let wall = |s: &[f64; 2]| !(s[0] >= 4.0 && s[0] <= 6.0 && s[1] <= 8.0);
//! let si = SpaceInformation::new(plane, Arc::new(wall));
//! assert!(si.is_valid(&[1.0, 1.0]));
//! assert!(!si.check_motion(&[1.0, 1.0], &[9.0, 1.0]));
//! assert!(si.check_motion(&[1.0, 9.0], &[9.0, 9.0]));
//! assert!(si.counts().state_checks > 0);
//! ```

use crate::{Real, StateSpace};
use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};

/// Decides whether a state is valid (collision-free, and anything else the problem asks).
///
/// Bounds are checked by [`SpaceInformation`] before the checker is asked, so a checker
/// may assume its input is inside the space's bounds.
pub trait StateValidityChecker<State>: Send + Sync {
    /// Whether `state` is valid.
    fn is_valid(&self, state: &State) -> bool;

    /// The distance from `state` to the nearest obstacle, where the checker can compute
    /// it (the maximum-clearance objective needs it); `None` otherwise.
    fn clearance(&self, _state: &State) -> Option<Real> {
        None
    }

    /// Whether the straight segment from `a` to `b` (linear interpolation of the
    /// coordinates) is valid, decided exactly, where the checker can (a point or a disc
    /// translating in the plane sweeps a segment or a capsule); `None` otherwise.
    ///
    /// [`SpaceInformation`] uses it only when told that its space interpolates linearly
    /// ([`SpaceInformation::with_exact_segments`]).
    fn segment_is_valid(&self, _a: &State, _b: &State) -> Option<bool> {
        None
    }
}

impl<State, F> StateValidityChecker<State> for F
where
    F: Fn(&State) -> bool + Send + Sync,
{
    fn is_valid(&self, state: &State) -> bool {
        self(state)
    }
}

/// How many checks were made.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct ValidityCounts {
    /// State validity checks (each interior state of a motion counts once).
    pub state_checks: u64,
    /// Motion checks.
    pub motion_checks: u64,
}

/// The result of checking a motion from its start onwards.
#[derive(Clone, Debug, PartialEq)]
pub enum MotionCheck<State> {
    /// Every checked state is valid.
    Valid,
    /// The motion became invalid. `last_valid` is the last valid state before the first
    /// invalid one, at fraction `last_valid_fraction` of the motion (0 when even the
    /// first step after the start is invalid); the first invalid state is at
    /// `first_invalid_fraction`.
    Invalid {
        /// The last valid state along the motion.
        last_valid: State,
        /// Where it lies, as a fraction of the motion.
        last_valid_fraction: Real,
        /// Where the first invalid state lies, as a fraction of the motion.
        first_invalid_fraction: Real,
    },
}

/// Decides whether the motion between two states is valid (OMPL's `MotionValidator`):
/// the hook through which every planner checks an edge, [`SpaceInformation::check_motion`].
///
/// Without one, [`SpaceInformation`] validates motions discretely
/// ([`SpaceInformation::check_motion_discrete`]: the end state first, then interior states
/// of the space's interpolation in bisection order, or the checker's exact
/// [`StateValidityChecker::segment_is_valid`] where the space interpolates linearly). A
/// validator replaces that rule for a space or a robot that knows better (continuous
/// collision checking, a swept volume, a motion primitive's own check); it checks states
/// through `si` ([`SpaceInformation::is_valid`]) so that they are counted, and may fall
/// back on the discrete rule.
///
/// ```
/// use piano_cspace::validity::{MotionValidator, SpaceInformation};
/// use piano_cspace::{RealVectorSpace, StateSpace};
/// use std::sync::Arc;
///
/// /// Motions no longer than 1, checked discretely.
/// struct Short;
/// impl MotionValidator<RealVectorSpace<2>> for Short {
///     fn check_motion(&self, si: &SpaceInformation<RealVectorSpace<2>>, a: &[f64; 2], b: &[f64; 2]) -> bool {
///         si.distance(a, b) <= 1.0 && si.check_motion_discrete(a, b)
///     }
/// }
/// let plane = RealVectorSpace::new([0.0, 0.0], [10.0, 10.0]).unwrap();
/// let si = SpaceInformation::new(plane, Arc::new(|_: &[f64; 2]| true))
///     .with_motion_validator(Arc::new(Short));
/// assert!(si.check_motion(&[1.0, 1.0], &[1.5, 1.5]));
/// assert!(!si.check_motion(&[1.0, 1.0], &[5.0, 1.0]));
/// assert_eq!(si.counts().motion_checks, 2);
/// ```
pub trait MotionValidator<S: StateSpace>: Send + Sync {
    /// Whether the motion from `a` (assumed valid, as OMPL assumes) to `b` is valid.
    fn check_motion(&self, si: &SpaceInformation<S>, a: &S::State, b: &S::State) -> bool;
}

/// A state space together with its validity checker and motion resolution: everything a
/// planner needs to know about where it may go (OMPL's `SpaceInformation`).
pub struct SpaceInformation<S: StateSpace> {
    space: S,
    checker: Arc<dyn StateValidityChecker<S::State>>,
    resolution: Real,
    longest_valid_segment: Real,
    exact_segments: bool,
    motion_validator: Option<Arc<dyn MotionValidator<S>>>,
    state_checks: AtomicU64,
    motion_checks: AtomicU64,
}

impl<S: StateSpace> SpaceInformation<S> {
    /// OMPL's default motion resolution: 1% of the space's maximum extent.
    pub const DEFAULT_RESOLUTION: Real = 0.01;

    /// The space with this checker, at the default resolution.
    pub fn new(space: S, checker: Arc<dyn StateValidityChecker<S::State>>) -> Self {
        Self::with_resolution(space, checker, Self::DEFAULT_RESOLUTION)
    }

    /// The finest motion resolution: a motion across the whole space is cut into at most
    /// a million segments. A finer one (1e-300 was accepted) made one motion check run
    /// practically forever and overflowed the segment count.
    pub const MIN_RESOLUTION: Real = 1e-6;

    /// The space with this checker, checking motions every `resolution × maximum extent`.
    /// A resolution below [`Self::MIN_RESOLUTION`] is raised to it; one that is not a
    /// positive number means the default (loaders reject both with an error first).
    pub fn with_resolution(
        space: S,
        checker: Arc<dyn StateValidityChecker<S::State>>,
        resolution: Real,
    ) -> Self {
        let resolution = if resolution.is_finite() && resolution > 0.0 {
            resolution.max(Self::MIN_RESOLUTION)
        } else {
            Self::DEFAULT_RESOLUTION
        };
        let longest_valid_segment = resolution * space.maximum_extent();
        Self {
            space,
            checker,
            resolution,
            longest_valid_segment,
            exact_segments: false,
            motion_validator: None,
            state_checks: AtomicU64::new(0),
            motion_checks: AtomicU64::new(0),
        }
    }

    /// Declares that the space interpolates coordinates linearly (R^n), so motions may be
    /// checked exactly by the checker's [`StateValidityChecker::segment_is_valid`] where
    /// it offers that, instead of at discrete states.
    pub fn with_exact_segments(mut self) -> Self {
        self.exact_segments = true;
        self
    }

    /// Whether motions are checked exactly where the checker can.
    pub fn uses_exact_segments(&self) -> bool {
        self.exact_segments
    }

    /// Checks motions with `validator` instead of the discrete rule (see
    /// [`MotionValidator`]); copies made by [`SpaceInformation::at_resolution`] keep it.
    pub fn with_motion_validator(mut self, validator: Arc<dyn MotionValidator<S>>) -> Self {
        self.motion_validator = Some(validator);
        self
    }

    /// The motion validator, when one replaces the discrete rule.
    pub fn motion_validator(&self) -> Option<&Arc<dyn MotionValidator<S>>> {
        self.motion_validator.as_ref()
    }

    /// The state space.
    #[inline]
    pub fn space(&self) -> &S {
        &self.space
    }

    /// The validity checker.
    pub fn checker(&self) -> &Arc<dyn StateValidityChecker<S::State>> {
        &self.checker
    }

    /// The motion resolution as a fraction of the maximum extent.
    pub fn resolution(&self) -> Real {
        self.resolution
    }

    /// The longest segment a motion check leaves unchecked (resolution × extent).
    pub fn longest_valid_segment(&self) -> Real {
        self.longest_valid_segment
    }

    /// The same space and checker at another resolution (counters start at zero).
    pub fn at_resolution(&self, resolution: Real) -> Self
    where
        S: Clone,
    {
        let mut si = Self::with_resolution(self.space.clone(), self.checker.clone(), resolution);
        si.exact_segments = self.exact_segments;
        si.motion_validator = self.motion_validator.clone();
        si
    }

    /// Whether the state is inside the bounds and valid. Counts one state check.
    #[inline]
    pub fn is_valid(&self, state: &S::State) -> bool {
        self.state_checks.fetch_add(1, Ordering::Relaxed);
        self.space.satisfies_bounds(state) && self.checker.is_valid(state)
    }

    /// The distance between two states, in the space's metric.
    #[inline]
    pub fn distance(&self, a: &S::State, b: &S::State) -> Real {
        self.space.distance(a, b)
    }

    /// The number of segments a motion from `a` to `b` is cut into (at least 1): the
    /// space's [`StateSpace::valid_segment_count`] at this resolution, as OMPL computes it.
    #[inline]
    pub fn motion_segments(&self, a: &S::State, b: &S::State) -> usize {
        self.space.valid_segment_count(a, b, self.resolution).max(1)
    }

    /// Whether the motion from `a` (assumed valid, as OMPL assumes) to `b` is valid, by the
    /// [`MotionValidator`] if one was given, else by [`SpaceInformation::check_motion_discrete`].
    /// Counts one motion check.
    pub fn check_motion(&self, a: &S::State, b: &S::State) -> bool {
        self.motion_checks.fetch_add(1, Ordering::Relaxed);
        match &self.motion_validator {
            Some(v) => v.check_motion(self, a, b),
            None => self.check_motion_discrete(a, b),
        }
    }

    /// OMPL's discrete motion validation (the default [`MotionValidator`]): `b` first, then
    /// the interior states of the space's interpolation in bisection order; where the space
    /// interpolates linearly ([`SpaceInformation::with_exact_segments`]) and the checker
    /// decides segments, its exact verdict. Counts the states it checks, not a motion.
    pub fn check_motion_discrete(&self, a: &S::State, b: &S::State) -> bool {
        if !self.is_valid(b) {
            return false;
        }
        if self.exact_segments
            && let Some(valid) = self.checker.segment_is_valid(a, b)
        {
            self.state_checks.fetch_add(1, Ordering::Relaxed);
            return valid;
        }
        let n = self.motion_segments(a, b);
        if n < 2 {
            return true;
        }
        // Every interior index j ∈ [1, n) is an odd multiple of exactly one power of two;
        // visiting the powers from large to small checks the midpoint first, then the
        // quarter points, and so on, without a queue.
        let mut stride = 1usize << (usize::BITS - 1 - (n - 1).leading_zeros());
        let inv = 1.0 / n as Real;
        while stride >= 1 {
            let mut j = stride;
            while j < n {
                let s = self.space.interpolate(a, b, j as Real * inv);
                if !self.is_valid(&s) {
                    return false;
                }
                j += 2 * stride;
            }
            stride /= 2;
        }
        true
    }

    /// Checks the motion from `a` towards `b` in order from the start, and reports where
    /// it first became invalid (OMPL's `checkMotion` with `lastValid`).
    ///
    /// The motion the answer stands for (the whole motion when `Valid`, the motion to
    /// `last_valid` otherwise) is one [`SpaceInformation::check_motion`] accepts, so a
    /// planner may keep it as an edge without checking it again. The states are checked
    /// in order at the discrete states of the whole motion; the motion kept is then
    /// checked once more by the motion validator if one was given, else exactly where the
    /// checker decides segments (a discrete pass can step over an obstacle's corner that
    /// the exact check sees), else at its own states when the space's interpolation is not
    /// geodesic (elsewhere they are the states already checked). When that check refuses
    /// it, the answer is `Invalid` with `last_valid = a` (fraction 0): no step of the
    /// motion is known to be valid.
    pub fn check_motion_until(&self, a: &S::State, b: &S::State) -> MotionCheck<S::State> {
        self.motion_checks.fetch_add(1, Ordering::Relaxed);
        let found = self.check_motion_until_discrete(a, b);
        let (end, whole, first_invalid_fraction) = match &found {
            MotionCheck::Valid => (b, true, 1.0 / self.motion_segments(a, b) as Real),
            MotionCheck::Invalid {
                last_valid,
                last_valid_fraction,
                first_invalid_fraction,
            } => {
                if *last_valid_fraction == 0.0 {
                    return found;
                }
                (last_valid, false, *first_invalid_fraction)
            }
        };
        let confirmed = if let Some(validator) = &self.motion_validator {
            validator.check_motion(self, a, end)
        } else if self.exact_segments
            && let Some(valid) = self.checker.segment_is_valid(a, end)
        {
            self.state_checks.fetch_add(1, Ordering::Relaxed);
            valid
        } else {
            // The whole motion's states are the ones `check_motion_discrete` visits. So are
            // the shorter motion's where interpolation is geodesic: it is cut into the
            // j - 1 segments found valid, as ⌈(j - 1)·d/n / ℓ⌉ = j - 1 for n = ⌈d/ℓ⌉.
            whole || self.space.interpolation_is_geodesic() || self.check_motion_discrete(a, end)
        };
        if confirmed {
            return found;
        }
        MotionCheck::Invalid {
            last_valid: a.clone(),
            last_valid_fraction: 0.0,
            first_invalid_fraction,
        }
    }

    fn check_motion_until_discrete(&self, a: &S::State, b: &S::State) -> MotionCheck<S::State> {
        let n = self.motion_segments(a, b);
        let inv = 1.0 / n as Real;
        let mut last_valid = a.clone();
        for j in 1..=n {
            let t = j as Real * inv;
            let s = if j == n {
                b.clone()
            } else {
                self.space.interpolate(a, b, t)
            };
            if !self.is_valid(&s) {
                return MotionCheck::Invalid {
                    last_valid,
                    last_valid_fraction: (j - 1) as Real * inv,
                    first_invalid_fraction: t,
                };
            }
            last_valid = s;
        }
        MotionCheck::Valid
    }

    /// Whether every motion of the path is valid, and its first state too.
    pub fn check_path(&self, path: &[S::State]) -> bool {
        match path.first() {
            None => false,
            Some(first) => {
                self.is_valid(first) && path.windows(2).all(|w| self.check_motion(&w[0], &w[1]))
            }
        }
    }

    /// The checks made so far.
    pub fn counts(&self) -> ValidityCounts {
        ValidityCounts {
            state_checks: self.state_checks.load(Ordering::Relaxed),
            motion_checks: self.motion_checks.load(Ordering::Relaxed),
        }
    }

    /// Adds checks made elsewhere to the counters (a portfolio runs its members on copies
    /// of this space information and counts here the checks of the members its answer
    /// rests on).
    pub fn add_counts(&self, counts: ValidityCounts) {
        self.state_checks
            .fetch_add(counts.state_checks, Ordering::Relaxed);
        self.motion_checks
            .fetch_add(counts.motion_checks, Ordering::Relaxed);
    }

    /// Sets the counters back to zero.
    pub fn reset_counts(&self) {
        self.state_checks.store(0, Ordering::Relaxed);
        self.motion_checks.store(0, Ordering::Relaxed);
    }

    /// The length of a path in the space's metric.
    pub fn path_length(&self, path: &[S::State]) -> Real {
        path.windows(2)
            .map(|w| self.space.distance(&w[0], &w[1]))
            .sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::{RealVectorSpace, StateSpace};
    use std::collections::HashSet;
    use std::sync::Mutex;

    /// Refuses every motion that leaves x < 5 (a fence the state checker does not know).
    struct Fence;
    impl MotionValidator<RealVectorSpace<2>> for Fence {
        fn check_motion(
            &self,
            si: &SpaceInformation<RealVectorSpace<2>>,
            a: &[Real; 2],
            b: &[Real; 2],
        ) -> bool {
            a[0] < 5.0 && b[0] < 5.0 && si.check_motion_discrete(a, b)
        }
    }

    fn fenced() -> SpaceInformation<RealVectorSpace<2>> {
        let plane = RealVectorSpace::new([0.0, 0.0], [10.0, 10.0]).unwrap();
        SpaceInformation::new(plane, Arc::new(|_: &[Real; 2]| true))
            .with_motion_validator(Arc::new(Fence))
    }

    #[test]
    fn a_motion_validator_replaces_the_discrete_rule_and_survives_copies() {
        let si = fenced();
        assert!(si.check_motion(&[1.0, 1.0], &[4.0, 1.0]));
        assert!(!si.check_motion(&[1.0, 1.0], &[6.0, 1.0]));
        assert!(!si.check_path(&[[1.0, 1.0], [4.0, 1.0], [6.0, 1.0]]));
        assert_eq!(si.counts().motion_checks, 4);
        // Every state is valid, so only the validator refuses.
        assert!(si.is_valid(&[6.0, 1.0]));
        let fine = si.at_resolution(0.001);
        assert!(fine.motion_validator().is_some());
        assert!(!fine.check_motion(&[1.0, 1.0], &[6.0, 1.0]));
    }

    #[test]
    fn check_motion_until_never_keeps_a_motion_the_validator_refused() {
        let si = fenced();
        assert_eq!(
            si.check_motion_until(&[1.0, 1.0], &[4.0, 1.0]),
            MotionCheck::Valid
        );
        match si.check_motion_until(&[1.0, 1.0], &[6.0, 1.0]) {
            MotionCheck::Invalid {
                last_valid,
                last_valid_fraction,
                ..
            } => {
                assert_eq!(last_valid, [1.0, 1.0]);
                assert_eq!(last_valid_fraction, 0.0);
            }
            MotionCheck::Valid => panic!("the fence was crossed"),
        }
        // Without a validator the same motion is valid.
        let plane = RealVectorSpace::new([0.0, 0.0], [10.0, 10.0]).unwrap();
        let open = SpaceInformation::new(plane, Arc::new(|_: &[Real; 2]| true));
        assert!(open.check_motion(&[1.0, 1.0], &[6.0, 1.0]));
        assert_eq!(
            open.check_motion_until(&[1.0, 1.0], &[6.0, 1.0]),
            MotionCheck::Valid
        );
    }

    /// A wall 0.1 thick at 5.1 < x < 5.2, which the exact segment check sees and the
    /// discrete states of a motion along y = 1 step over.
    struct ThinWall;
    impl StateValidityChecker<[Real; 2]> for ThinWall {
        fn is_valid(&self, s: &[Real; 2]) -> bool {
            !(s[0] > 5.1 && s[0] < 5.2)
        }
        fn segment_is_valid(&self, a: &[Real; 2], b: &[Real; 2]) -> Option<bool> {
            let (lo, hi) = (a[0].min(b[0]), a[0].max(b[0]));
            Some(hi <= 5.1 || lo >= 5.2)
        }
    }

    #[test]
    fn check_motion_until_keeps_only_motions_the_exact_check_accepts() {
        let plane = RealVectorSpace::new([0.0, 0.0], [10.0, 10.0]).unwrap();
        // Segments of 0.05 × √200 ≈ 0.707: the motion from x = 1 to x = 9 has 12 states
        // 0.667 apart (…, 5.0, 5.667, …), none of them in the wall.
        let si = SpaceInformation::with_resolution(plane, Arc::new(ThinWall), 0.05)
            .with_exact_segments();
        assert!(!si.check_motion(&[1.0, 1.0], &[9.0, 1.0]));
        for end in [[9.0, 1.0], [5.15, 1.0]] {
            match si.check_motion_until(&[1.0, 1.0], &end) {
                MotionCheck::Invalid {
                    last_valid,
                    last_valid_fraction,
                    ..
                } => {
                    assert!(si.check_motion(&[1.0, 1.0], &last_valid), "to {end:?}");
                    if end == [9.0, 1.0] {
                        // Every discrete state passed, yet the wall is crossed.
                        assert_eq!((last_valid, last_valid_fraction), ([1.0, 1.0], 0.0));
                    } else {
                        // Stopped at the state before the wall: 5.0 is kept.
                        assert!(last_valid[0] <= 5.1 && last_valid_fraction > 0.0);
                    }
                }
                MotionCheck::Valid => panic!("the wall was crossed on the way to {end:?}"),
            }
        }
        assert_eq!(
            si.check_motion_until(&[1.0, 1.0], &[5.0, 1.0]),
            MotionCheck::Valid
        );
    }

    #[test]
    fn bisection_visits_every_interior_state_once_end_first() {
        let plane = RealVectorSpace::new([0.0, 0.0], [100.0, 0.0]).unwrap();
        let seen = Arc::new(Mutex::new(Vec::new()));
        let log = seen.clone();
        let si = SpaceInformation::with_resolution(
            plane,
            Arc::new(move |s: &[f64; 2]| {
                log.lock().unwrap().push(s[0]);
                true
            }),
            0.01, // segments of length 1
        );
        assert!(si.check_motion(&[0.0, 0.0], &[13.0, 0.0]));
        let seen = seen.lock().unwrap().clone();
        assert_eq!(seen[0], 13.0, "the end state is checked first");
        assert_eq!(seen[1], 8.0, "then the largest power-of-two midpoint");
        let set: HashSet<i64> = seen.iter().map(|x| x.round() as i64).collect();
        assert_eq!(set.len(), 13);
        assert_eq!(seen.len(), 13);
        assert!((1..=13).all(|j| set.contains(&j)));
        assert_eq!(
            si.counts(),
            ValidityCounts {
                state_checks: 13,
                motion_checks: 1
            }
        );
    }

    #[test]
    fn check_until_reports_the_first_invalid_state() {
        let line = RealVectorSpace::new([0.0], [100.0]).unwrap();
        let si = SpaceInformation::with_resolution(line, Arc::new(|s: &[f64; 1]| s[0] < 4.5), 0.01);
        match si.check_motion_until(&[0.0], &[10.0]) {
            MotionCheck::Invalid {
                last_valid,
                last_valid_fraction,
                first_invalid_fraction,
            } => {
                assert_eq!(last_valid, [4.0]);
                assert!((last_valid_fraction - 0.4).abs() < 1e-12);
                assert!((first_invalid_fraction - 0.5).abs() < 1e-12);
            }
            MotionCheck::Valid => panic!("the motion crosses x = 4.5"),
        }
        assert_eq!(si.check_motion_until(&[0.0], &[4.0]), MotionCheck::Valid);
    }

    /// Regression: a pure rotation in a large workspace must be checked as finely as the
    /// rotation's own extent asks (OMPL's compound rule), not a hundredth of the whole
    /// space's extent, which would let a robot rotate through a wall unchecked.
    #[test]
    fn rotations_in_large_spaces_are_checked_finely() {
        use crate::{SE3Space, Se3};
        use piano_geom::{Quat, Vec3};
        let space = SE3Space::new([-1000.0; 3], [1000.0; 3]);
        let a = Se3::new(Vec3::ZERO, Quat::IDENTITY);
        let b = Se3::new(Vec3::ZERO, Quat::from_rotation_z(1.0));
        // Half the rotation angle (0.5) over a hundredth of π/2.
        assert_eq!(space.valid_segment_count(&a, &b, 0.01), 32);
        let si = SpaceInformation::new(space, Arc::new(|_: &Se3| true));
        assert_eq!(si.motion_segments(&a, &b), 32);
    }

    #[test]
    fn out_of_bounds_states_are_invalid() {
        let plane = RealVectorSpace::new([0.0, 0.0], [1.0, 1.0]).unwrap();
        let si = SpaceInformation::new(plane, Arc::new(|_: &[f64; 2]| true));
        assert!(!si.is_valid(&[2.0, 0.5]));
    }
}
