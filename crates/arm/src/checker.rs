//! The arm's state validity checker and VAMP's raked motion validation, plugged into
//! piano's [`SpaceInformation`] so that every planner plans for the arm.

use crate::ArmError;
use crate::collision::Environment;
use crate::lanes::{LANES, LaneEnvironment, LaneRobot};
use crate::model::ArmModel;
use piano_cspace::RealVectorSpace;
use piano_cspace::validity::{SpaceInformation, StateValidityChecker};
use piano_sampling::simplify::MotionChecker;
use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};
use wide::f32x8;

/// VAMP's motion resolution for the Panda: at most 1/32 rad (joint-space L2) between
/// checked configurations.
pub const PANDA_RESOLUTION: f64 = 32.0;

/// How many blocks and motions the lane checker has tested.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct RakeCounts {
    /// Motions checked by the rake.
    pub motions: u64,
    /// Blocks of 8 configurations checked.
    pub blocks: u64,
}

/// The validity checker of an arm among obstacles, for configurations `[f64; N]`.
///
/// * [`StateValidityChecker::is_valid`] is the scalar f64 check (joint limits, scene,
///   self-collision, hierarchical early exit): the reference.
/// * [`StateValidityChecker::segment_is_valid`] is VAMP's raked motion check in f32
///   lanes without the end state ([`ArmChecker::check_motion_rake_before_end`]):
///   [`SpaceInformation`] checks the motion's end state in f64 first (when built by
///   [`ArmChecker::space_information`]), so each end state is checked once.
///
/// # Example
/// ```
/// use piano_arm::{ArmChecker, ArmModel, Environment, Obstacle};
/// use glam::DVec3;
///
/// // A one-joint arm: a 1 m link along x with spheres, turning about z.
/// let urdf = r#"<robot name="stick">
///   <link name="base"/>
///   <link name="arm"><collision><geometry><sphere radius="0.1"/></geometry>
///     <origin xyz="1 0 0"/></collision></link>
///   <joint name="j" type="revolute"><parent link="base"/><child link="arm"/>
///     <axis xyz="0 0 1"/><limit lower="-3" upper="3"/></joint>
/// </robot>"#;
/// let model = ArmModel::from_texts((urdf, "stick.urdf"), (urdf, "stick.urdf"), None).unwrap();
/// let ball = Obstacle::Sphere { center: DVec3::new(0.0, 1.0, 0.0), radius: 0.2 };
/// let checker = ArmChecker::<1>::new(model, Environment::new(vec![ball]), 32.0).unwrap();
/// assert!(checker.is_valid_f64(&[0.0]));
/// assert!(!checker.is_valid_f64(&[std::f64::consts::FRAC_PI_2]));
/// // The sweep from 0 to π passes through the ball at π/2.
/// assert!(!checker.check_motion_rake(&[0.0], &[3.0]));
/// assert!(checker.check_motion_rake(&[0.0], &[-3.0]));
/// ```
pub struct ArmChecker<const N: usize> {
    model: Arc<ArmModel>,
    space: RealVectorSpace<N>,
    env: Environment,
    lanes: LaneRobot,
    lane_env: LaneEnvironment,
    resolution: f64,
    motions: AtomicU64,
    blocks: AtomicU64,
}

impl<const N: usize> ArmChecker<N> {
    /// A checker for `model` among `env`'s obstacles, checking motions at
    /// `resolution` configurations per unit of joint-space distance (VAMP's rule,
    /// [`PANDA_RESOLUTION`] for the Panda).
    ///
    /// # Errors
    /// [`ArmError::DofMismatch`] when the robot does not have `N` coordinates;
    /// [`ArmError::BadField`] when the resolution is not positive and finite;
    /// [`ArmError::BadLimits`] when a joint's limits cannot bound a joint space.
    pub fn new(
        model: impl Into<Arc<ArmModel>>,
        env: Environment,
        resolution: f64,
    ) -> Result<Self, ArmError> {
        let model = model.into();
        if model.dof() != N {
            return Err(ArmError::DofMismatch {
                robot: model.name().to_string(),
                expected: N,
                found: model.dof(),
            });
        }
        if !(resolution.is_finite() && resolution > 0.0) {
            return Err(ArmError::BadField {
                file: "<checker>".to_string(),
                line: None,
                field: "resolution".to_string(),
                expected: format!(
                    "a positive finite number of checks per radian, got {resolution}"
                ),
            });
        }
        let lo: [f64; N] = std::array::from_fn(|i| model.lower()[i]);
        let hi: [f64; N] = std::array::from_fn(|i| model.upper()[i]);
        let space = RealVectorSpace::new(lo, hi).map_err(|_| {
            let i = (0..N)
                .find(|&i| RealVectorSpace::new([lo[i]], [hi[i]]).is_err())
                .unwrap_or(0);
            ArmError::BadLimits {
                robot: model.name().to_string(),
                joint: model.joint_names()[i].clone(),
                lower: lo[i],
                upper: hi[i],
            }
        })?;
        let lanes = LaneRobot::new(&model);
        let lane_env = LaneEnvironment::new(&env);
        Ok(Self {
            model,
            space,
            env,
            lanes,
            lane_env,
            resolution,
            motions: AtomicU64::new(0),
            blocks: AtomicU64::new(0),
        })
    }

    /// The robot.
    pub fn model(&self) -> &Arc<ArmModel> {
        &self.model
    }

    /// The scene.
    pub fn environment(&self) -> &Environment {
        &self.env
    }

    /// The compiled lane robot.
    pub fn lanes(&self) -> &LaneRobot {
        &self.lanes
    }

    /// The lane scene.
    pub fn lane_environment(&self) -> &LaneEnvironment {
        &self.lane_env
    }

    /// Configurations per unit of joint-space distance on a motion.
    pub fn resolution(&self) -> f64 {
        self.resolution
    }

    /// The joint space: the box of joint limits.
    pub fn space(&self) -> RealVectorSpace<N> {
        self.space.clone()
    }

    /// The scalar f64 validity of `q` (limits, scene, self-collision).
    pub fn is_valid_f64(&self, q: &[f64; N]) -> bool {
        self.model.is_valid_scalar(q, &self.env)
    }

    /// The lane validity of up to 8 configurations, each checked completely (limits
    /// included, in f64).
    pub fn is_valid_lanes(&self, configs: &[[f64; N]]) -> Vec<bool> {
        let mut out = Vec::with_capacity(configs.len());
        for chunk in configs.chunks(LANES) {
            let block = crate::lanes::block_of(chunk);
            let mask = self.lanes.collision_mask(&self.lane_env, &block);
            for (l, q) in chunk.iter().enumerate() {
                out.push(!mask[l] && self.model.within_limits(q));
            }
        }
        out
    }

    /// The number of rake rounds VAMP uses for a motion of length `d`:
    /// `n = max(⌈d / 8 · resolution⌉, 1)`; `8 n` configurations are checked.
    pub fn rake_rounds(d: f64, resolution: f64) -> usize {
        ((d / LANES as f64 * resolution).ceil() as usize).max(1)
    }

    /// Whether the straight joint-space motion from `a` (assumed valid) to `b` is
    /// valid, VAMP's way: the configurations at `t = m / (8n)`, `m = 1 … 8n`, are checked
    /// 8 at a time; the lanes start evenly spread along the motion (lane `l` at
    /// `(l + 1) / 8`, so `b` is in the first block) and step back together by `1/(8n)`
    /// per round, so a collision anywhere is found early. Joint limits are not checked
    /// (a segment between states within the limits stays within them); a non-finite
    /// state makes the motion invalid.
    pub fn check_motion_rake(&self, a: &[f64; N], b: &[f64; N]) -> bool {
        self.rake(a, b, 0)
    }

    /// The rake without its end state: the same `8n` configurations shifted back by one
    /// step (`m = 0 … 8n − 1`), for a caller that has checked `b` itself. This is what
    /// [`StateValidityChecker::segment_is_valid`] runs: [`SpaceInformation`] checks a
    /// motion's end state in f64 before it asks for the segment, so `b` is checked once,
    /// in f64, and `a` (valid, checked when it was added) takes the freed lane. Same
    /// number of blocks as [`check_motion_rake`](Self::check_motion_rake).
    pub fn check_motion_rake_before_end(&self, a: &[f64; N], b: &[f64; N]) -> bool {
        self.rake(a, b, 1)
    }

    fn rake(&self, a: &[f64; N], b: &[f64; N], back: usize) -> bool {
        self.motions.fetch_add(1, Ordering::Relaxed);
        let d = dist(a, b);
        if !d.is_finite() {
            // NaN compares false in every lane test: it must not pass as free.
            return false;
        }
        let n = Self::rake_rounds(d, self.resolution);
        let step = 1.0 / (LANES * n) as f64;
        let start: [f32x8; N] = std::array::from_fn(|j| f32x8::splat(a[j] as f32));
        let delta: [f32x8; N] = std::array::from_fn(|j| f32x8::splat((b[j] - a[j]) as f32));
        // Lane l checks m = (l + 1) n − i in round i; computed afresh each round so that
        // no rounding accumulates.
        let base = f32x8::new(std::array::from_fn(|l| ((l + 1) * n - back) as f32));
        let step = f32x8::splat(step as f32);
        for i in 0..n {
            let t = (base - f32x8::splat(i as f32)) * step;
            let block: [f32x8; N] = std::array::from_fn(|j| delta[j].mul_add(t, start[j]));
            self.blocks.fetch_add(1, Ordering::Relaxed);
            if self.lanes.collides_any(&self.lane_env, &block) {
                return false;
            }
        }
        true
    }

    /// The same configurations as the rake at `resolution` (`t = m / (8n)`), checked
    /// one by one in f64 — the reference against which planned paths are re-checked.
    pub fn check_motion_f64(&self, a: &[f64; N], b: &[f64; N], resolution: f64) -> bool {
        let n = Self::rake_rounds(dist(a, b), resolution);
        let total = LANES * n;
        // The last configuration is `b` itself: `a + (b − a)·1` can round past a joint
        // limit that `b` sits exactly on.
        (1..total).all(|m| {
            let t = m as f64 / total as f64;
            let q: [f64; N] = std::array::from_fn(|j| a[j] + (b[j] - a[j]) * t);
            self.is_valid_f64(&q)
        }) && self.is_valid_f64(b)
    }

    /// Whether a path's first state and every motion are valid in f64 at `resolution`.
    pub fn check_path_f64(&self, path: &[[f64; N]], resolution: f64) -> bool {
        !path.is_empty()
            && self.is_valid_f64(&path[0])
            && path
                .windows(2)
                .all(|w| self.check_motion_f64(&w[0], &w[1], resolution))
    }

    /// The rake's counters.
    pub fn rake_counts(&self) -> RakeCounts {
        RakeCounts {
            motions: self.motions.load(Ordering::Relaxed),
            blocks: self.blocks.load(Ordering::Relaxed),
        }
    }

    /// The space information every piano planner plans through: the joint-limit box,
    /// this checker, the rake for motions ([`SpaceInformation::with_exact_segments`]),
    /// and a discrete resolution of `1 / resolution` rad for the planners' other motion
    /// queries (`check_motion_until`).
    pub fn space_information(self: Arc<Self>) -> SpaceInformation<RealVectorSpace<N>> {
        let space = self.space();
        let extent = piano_cspace::StateSpace::maximum_extent(&space);
        let fraction = 1.0 / (self.resolution * extent);
        SpaceInformation::with_resolution(space, self, fraction).with_exact_segments()
    }
}

fn dist<const N: usize>(a: &[f64; N], b: &[f64; N]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y) * (x - y))
        .sum::<f64>()
        .sqrt()
}

/// Simplification through the rake: every motion checked in lanes, its end state
/// included (no f64 check per state), as [`ArmRrtConnect`](crate::ArmRrtConnect) checks
/// the motions it adds. With [`Pipeline::vamp`](piano_sampling::simplify::Pipeline::vamp)
/// this is VAMP's post-processing; re-check the result with
/// [`ArmChecker::check_path_f64`] when f64 certainty is wanted.
///
/// # Example
/// ```
/// use piano_arm::{ArmChecker, ArmModel, Environment};
/// use piano_cspace::seeded_rng;
/// use piano_sampling::Termination;
/// use piano_sampling::simplify::Pipeline;
///
/// let urdf = r#"<robot name="stick"><link name="base"/>
///   <link name="arm"><collision><geometry><sphere radius="0.1"/></geometry>
///     <origin xyz="1 0 0"/></collision></link>
///   <joint name="j" type="revolute"><parent link="base"/><child link="arm"/>
///     <axis xyz="0 0 1"/><limit lower="-3" upper="3"/></joint></robot>"#;
/// let model = ArmModel::from_texts((urdf, "s"), (urdf, "s"), None).unwrap();
/// let checker = ArmChecker::<1>::new(model, Environment::new(vec![]), 32.0).unwrap();
/// let mut path = vec![[0.0], [1.0], [0.5], [2.0]];
/// Pipeline::vamp().run(&checker, &mut path, &mut Termination::time(1.0), &mut seeded_rng(1));
/// assert_eq!(path, vec![[0.0], [2.0]]); // nothing in the way: the straight motion
/// ```
impl<const N: usize> MotionChecker<RealVectorSpace<N>> for ArmChecker<N> {
    fn space(&self) -> &RealVectorSpace<N> {
        &self.space
    }

    /// [`ArmChecker::check_motion_rake`].
    fn check_motion(&self, a: &[f64; N], b: &[f64; N]) -> bool {
        self.check_motion_rake(a, b)
    }
}

impl<const N: usize> StateValidityChecker<[f64; N]> for ArmChecker<N> {
    fn is_valid(&self, state: &[f64; N]) -> bool {
        self.is_valid_f64(state)
    }

    /// The rake without `b`: [`SpaceInformation::check_motion`] has checked `b` in f64
    /// before calling this.
    fn segment_is_valid(&self, a: &[f64; N], b: &[f64; N]) -> Option<bool> {
        Some(self.check_motion_rake_before_end(a, b))
    }
}
