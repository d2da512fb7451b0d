//! Samplers: where planners draw their random states from.
//!
//! A [`Sampler`] proposes the next state a planner should try, anywhere
//! ([`Sampler::sample`]) or near a given state ([`Sampler::sample_near`]). Tree planners
//! (RRT, RRT-Connect) draw with [`UniformSampler`], valid or not, as OMPL does; roadmap
//! and expansive-tree planners (PRM, EST) want valid states and use a valid-state sampler:
//!
//! | sampler | OMPL name | idea |
//! |---|---|---|
//! | [`UniformValidSampler`] | `uniform` | uniform draws until one is valid |
//! | [`GaussianSampler`] | `gaussian` | a pair at Gaussian distance; keep the valid one when exactly one is valid — states near obstacle boundaries |
//! | [`BridgeTestSampler`] | `bridge_test` | two invalid ends with a valid midpoint — states in narrow passages |
//! | [`ObstacleBasedSampler`] | `obstacle_based` | walk from a valid state towards an invalid one, stop at the boundary |
//! | [`MaxClearanceSampler`] | `max_clearance` | the valid candidate with the largest clearance |
//!
//! Every planner accepts any sampler through its `with_parts` constructor; learned
//! sampling distributions plug in by implementing the trait.
//!
//! # References
//! V. Boor, M. Overmars, A. F. van der Stappen, "The Gaussian sampling strategy for
//! probabilistic roadmap planners", ICRA 1999. D. Hsu et al., "The bridge test for sampling
//! narrow passages with probabilistic roadmap planners", ICRA 2003. N. Amato et al.,
//! "OBPRM: an obstacle-based PRM for 3D workspaces", WAFR 1998.

use piano_cspace::validity::SpaceInformation;
use piano_cspace::{Real, Rng, StateSpace};
use rand::RngExt;

/// A source of states for a planner.
pub trait Sampler<S: StateSpace>: Send + Sync {
    /// The next state to try, or `None` when this attempt produced nothing (the planner
    /// then moves on to its next iteration).
    fn sample(&mut self, si: &SpaceInformation<S>, rng: &mut dyn Rng) -> Option<S::State>;

    /// A state within `distance` of `near`, or `None`.
    fn sample_near(
        &mut self,
        si: &SpaceInformation<S>,
        near: &S::State,
        distance: Real,
        rng: &mut dyn Rng,
    ) -> Option<S::State> {
        Some(si.space().sample_uniform_near(near, distance, rng))
    }

    /// One [`Self::sample`] per seed, each from its own generator `seeded_rng(seed)`, in
    /// the seeds' order: a batch whose states depend on the seeds only, so a planner can
    /// draw it on any number of threads and get the same states. The default draws them
    /// one after another; the built-in samplers (plain configuration, no state) draw them
    /// in parallel on rayon's current pool ([`crate::parallel::map_in_order`]).
    fn sample_seeded(&mut self, si: &SpaceInformation<S>, seeds: &[u64]) -> Vec<Option<S::State>> {
        seeds
            .iter()
            .map(|&seed| self.sample(si, &mut piano_cspace::seeded_rng(seed)))
            .collect()
    }

    /// Whether every returned state has been checked valid already.
    fn returns_valid_states(&self) -> bool {
        false
    }

    /// A short name (`"uniform"`).
    fn name(&self) -> &'static str;
}

/// [`Sampler::sample_seeded`] for a sampler that is plain configuration: a copy of it per
/// seed, in parallel, results in the seeds' order.
fn sample_seeded_copies<S: StateSpace, T: Sampler<S> + Copy>(
    sampler: T,
    si: &SpaceInformation<S>,
    seeds: &[u64],
) -> Vec<Option<S::State>> {
    crate::parallel::map_in_order(seeds, |&seed| {
        let mut copy = sampler;
        copy.sample(si, &mut piano_cspace::seeded_rng(seed))
    })
}

/// Uniform samples from the whole space, valid or not.
#[derive(Clone, Copy, Debug, Default)]
pub struct UniformSampler;

impl<S: StateSpace> Sampler<S> for UniformSampler {
    fn sample_seeded(&mut self, si: &SpaceInformation<S>, seeds: &[u64]) -> Vec<Option<S::State>> {
        sample_seeded_copies(*self, si, seeds)
    }

    #[inline]
    fn sample(&mut self, si: &SpaceInformation<S>, rng: &mut dyn Rng) -> Option<S::State> {
        Some(si.space().sample_uniform(rng))
    }

    fn name(&self) -> &'static str {
        "uniform"
    }
}

/// How many draws a valid-state sampler makes before it gives up on one call (OMPL: 100).
pub const DEFAULT_ATTEMPTS: usize = 100;

/// Uniform draws until one is valid.
#[derive(Clone, Copy, Debug)]
pub struct UniformValidSampler {
    /// Draws per call.
    pub attempts: usize,
}

impl Default for UniformValidSampler {
    fn default() -> Self {
        Self {
            attempts: DEFAULT_ATTEMPTS,
        }
    }
}

impl<S: StateSpace> Sampler<S> for UniformValidSampler {
    fn sample_seeded(&mut self, si: &SpaceInformation<S>, seeds: &[u64]) -> Vec<Option<S::State>> {
        sample_seeded_copies(*self, si, seeds)
    }

    fn sample(&mut self, si: &SpaceInformation<S>, rng: &mut dyn Rng) -> Option<S::State> {
        (0..self.attempts)
            .map(|_| si.space().sample_uniform(rng))
            .find(|s| si.is_valid(s))
    }

    fn sample_near(
        &mut self,
        si: &SpaceInformation<S>,
        near: &S::State,
        distance: Real,
        rng: &mut dyn Rng,
    ) -> Option<S::State> {
        (0..self.attempts)
            .map(|_| si.space().sample_uniform_near(near, distance, rng))
            .find(|s| si.is_valid(s))
    }

    fn returns_valid_states(&self) -> bool {
        true
    }

    fn name(&self) -> &'static str {
        "uniform"
    }
}

/// The Gaussian standard deviation a sampler uses by default: a tenth of the space's
/// maximum extent (OMPL's `STD_DEV_AS_SPACE_EXTENT_FRACTION`).
fn default_std_dev<S: StateSpace>(si: &SpaceInformation<S>, std_dev: Option<Real>) -> Real {
    std_dev.unwrap_or(0.1 * si.space().maximum_extent())
}

/// Gaussian sampling: a uniform state and a second one at a Gaussian distance from it;
/// when exactly one of the pair is valid it is returned, so samples gather along obstacle
/// boundaries.
#[derive(Clone, Copy, Debug)]
pub struct GaussianSampler {
    /// Standard deviation of the pair's distance (default: 0.1 × maximum extent).
    pub std_dev: Option<Real>,
    /// Pairs per call.
    pub attempts: usize,
}

impl Default for GaussianSampler {
    fn default() -> Self {
        Self {
            std_dev: None,
            attempts: DEFAULT_ATTEMPTS,
        }
    }
}

impl<S: StateSpace> Sampler<S> for GaussianSampler {
    fn sample_seeded(&mut self, si: &SpaceInformation<S>, seeds: &[u64]) -> Vec<Option<S::State>> {
        sample_seeded_copies(*self, si, seeds)
    }

    fn sample(&mut self, si: &SpaceInformation<S>, rng: &mut dyn Rng) -> Option<S::State> {
        let sd = default_std_dev(si, self.std_dev);
        for _ in 0..self.attempts {
            let a = si.space().sample_uniform(rng);
            let b = si.space().sample_gaussian(&a, sd, rng);
            match (si.is_valid(&a), si.is_valid(&b)) {
                (true, false) => return Some(a),
                (false, true) => return Some(b),
                _ => {}
            }
        }
        None
    }

    fn sample_near(
        &mut self,
        si: &SpaceInformation<S>,
        near: &S::State,
        distance: Real,
        rng: &mut dyn Rng,
    ) -> Option<S::State> {
        let sd = default_std_dev(si, self.std_dev).min(distance);
        for _ in 0..self.attempts {
            let a = si.space().sample_uniform_near(near, distance, rng);
            let b = si.space().sample_gaussian(&a, sd, rng);
            match (si.is_valid(&a), si.is_valid(&b)) {
                (true, false) => return Some(a),
                (false, true) if si.space().distance(near, &b) <= distance => return Some(b),
                _ => {}
            }
        }
        None
    }

    fn returns_valid_states(&self) -> bool {
        true
    }

    fn name(&self) -> &'static str {
        "gaussian"
    }
}

/// The bridge test: two invalid states a Gaussian distance apart whose midpoint is valid
/// — the midpoint lies in a narrow passage.
#[derive(Clone, Copy, Debug)]
pub struct BridgeTestSampler {
    /// Standard deviation of the bridge length (default: 0.1 × maximum extent).
    pub std_dev: Option<Real>,
    /// Bridges per call.
    pub attempts: usize,
}

impl Default for BridgeTestSampler {
    fn default() -> Self {
        Self {
            std_dev: None,
            attempts: DEFAULT_ATTEMPTS,
        }
    }
}

impl<S: StateSpace> Sampler<S> for BridgeTestSampler {
    fn sample_seeded(&mut self, si: &SpaceInformation<S>, seeds: &[u64]) -> Vec<Option<S::State>> {
        sample_seeded_copies(*self, si, seeds)
    }

    fn sample(&mut self, si: &SpaceInformation<S>, rng: &mut dyn Rng) -> Option<S::State> {
        let sd = default_std_dev(si, self.std_dev);
        for _ in 0..self.attempts {
            let a = si.space().sample_uniform(rng);
            if si.is_valid(&a) {
                continue;
            }
            let b = si.space().sample_gaussian(&a, sd, rng);
            if si.is_valid(&b) {
                continue;
            }
            let mid = si.space().interpolate(&a, &b, 0.5);
            if si.is_valid(&mid) {
                return Some(mid);
            }
        }
        None
    }

    fn returns_valid_states(&self) -> bool {
        true
    }

    fn name(&self) -> &'static str {
        "bridge_test"
    }
}

/// Obstacle-based sampling: from a valid state, walk towards an invalid one and return
/// the last valid state before the obstacle (at the motion resolution).
#[derive(Clone, Copy, Debug)]
pub struct ObstacleBasedSampler {
    /// Tries per call.
    pub attempts: usize,
}

impl Default for ObstacleBasedSampler {
    fn default() -> Self {
        Self {
            attempts: DEFAULT_ATTEMPTS,
        }
    }
}

impl ObstacleBasedSampler {
    fn towards_obstacle<S: StateSpace>(
        &self,
        si: &SpaceInformation<S>,
        valid: S::State,
        invalid: S::State,
    ) -> S::State {
        match si.check_motion_until(&valid, &invalid) {
            piano_cspace::validity::MotionCheck::Invalid { last_valid, .. } => last_valid,
            piano_cspace::validity::MotionCheck::Valid => valid,
        }
    }
}

impl<S: StateSpace> Sampler<S> for ObstacleBasedSampler {
    fn sample_seeded(&mut self, si: &SpaceInformation<S>, seeds: &[u64]) -> Vec<Option<S::State>> {
        sample_seeded_copies(*self, si, seeds)
    }

    fn sample(&mut self, si: &SpaceInformation<S>, rng: &mut dyn Rng) -> Option<S::State> {
        let space = si.space();
        let mut valid = None;
        let mut invalid = None;
        for _ in 0..self.attempts {
            let s = space.sample_uniform(rng);
            if si.is_valid(&s) {
                valid.get_or_insert(s);
            } else {
                invalid.get_or_insert(s);
            }
            if let (Some(v), Some(i)) = (&valid, &invalid) {
                return Some(self.towards_obstacle(si, v.clone(), i.clone()));
            }
        }
        valid
    }

    fn sample_near(
        &mut self,
        si: &SpaceInformation<S>,
        near: &S::State,
        distance: Real,
        rng: &mut dyn Rng,
    ) -> Option<S::State> {
        let space = si.space();
        let mut valid = None;
        let mut invalid = None;
        for _ in 0..self.attempts {
            let s = space.sample_uniform_near(near, distance, rng);
            if si.is_valid(&s) {
                valid.get_or_insert(s);
            } else {
                invalid.get_or_insert(s);
            }
            if let (Some(v), Some(i)) = (&valid, &invalid) {
                return Some(self.towards_obstacle(si, v.clone(), i.clone()));
            }
        }
        valid
    }

    fn returns_valid_states(&self) -> bool {
        true
    }

    fn name(&self) -> &'static str {
        "obstacle_based"
    }
}

/// Among `candidates` valid states, the one farthest from obstacles (needs a checker that
/// reports clearance; otherwise it behaves like [`UniformValidSampler`]).
#[derive(Clone, Copy, Debug)]
pub struct MaxClearanceSampler {
    /// Valid candidates compared per call.
    pub candidates: usize,
    /// Draws per call.
    pub attempts: usize,
}

impl Default for MaxClearanceSampler {
    fn default() -> Self {
        Self {
            candidates: 5,
            attempts: DEFAULT_ATTEMPTS,
        }
    }
}

impl<S: StateSpace> Sampler<S> for MaxClearanceSampler {
    fn sample_seeded(&mut self, si: &SpaceInformation<S>, seeds: &[u64]) -> Vec<Option<S::State>> {
        sample_seeded_copies(*self, si, seeds)
    }

    fn sample(&mut self, si: &SpaceInformation<S>, rng: &mut dyn Rng) -> Option<S::State> {
        let mut best: Option<(Real, S::State)> = None;
        let mut found = 0;
        for _ in 0..self.attempts {
            let s = si.space().sample_uniform(rng);
            if !si.is_valid(&s) {
                continue;
            }
            let Some(c) = si.checker().clearance(&s) else {
                return Some(s);
            };
            if best.as_ref().is_none_or(|(b, _)| c > *b) {
                best = Some((c, s));
            }
            found += 1;
            if found >= self.candidates {
                break;
            }
        }
        best.map(|(_, s)| s)
    }

    fn returns_valid_states(&self) -> bool {
        true
    }

    fn name(&self) -> &'static str {
        "max_clearance"
    }
}

/// A sampler by OMPL.app's name (`uniform`, `gaussian`, `obstacle_based`,
/// `max_clearance`, `bridge_test`), for planners that draw valid states.
pub fn valid_sampler_by_name<S: StateSpace + 'static>(name: &str) -> Option<Box<dyn Sampler<S>>> {
    Some(match name {
        "uniform" => Box::new(UniformValidSampler::default()),
        "gaussian" => Box::new(GaussianSampler::default()),
        "bridge_test" | "bridge" => Box::new(BridgeTestSampler::default()),
        "obstacle_based" | "obstacle" => Box::new(ObstacleBasedSampler::default()),
        "max_clearance" => Box::new(MaxClearanceSampler::default()),
        _ => return None,
    })
}

/// The names [`valid_sampler_by_name`] knows.
pub const SAMPLER_NAMES: &[&str] = &[
    "uniform",
    "gaussian",
    "bridge_test",
    "obstacle_based",
    "max_clearance",
];

/// A uniform draw in `[0, 1)` from a `dyn Rng`.
#[inline]
pub(crate) fn uniform01(rng: &mut dyn Rng) -> Real {
    rng.random::<Real>()
}
