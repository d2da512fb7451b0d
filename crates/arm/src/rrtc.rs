//! A specialised RRT-Connect for arms, shaped like VAMP's: trees in flat buffers with
//! parent indices, a linear nearest-neighbour scan, every motion through the lane rake,
//! dynamic-domain sampling and tree balancing.
//!
//! The generic planners of piano-sampling and piano-optimal plan for arms through
//! [`ArmChecker::space_information`]; this one exists only for speed. It sees the arm's
//! checker directly, so it skips the f64 check of each new state that
//! [`SpaceInformation`](piano_cspace::validity::SpaceInformation) makes before a motion
//! (the rake's last lane is that state, in f32); re-check its paths with
//! [`ArmChecker::check_path_f64`] when f64 certainty is wanted.
//!
//! # Algorithm
//! Each iteration samples the joint box, finds the nearest node of the tree whose turn it
//! is, and rejects the sample when it lies outside that node's *dynamic domain* (a
//! radius that starts unbounded, drops to `dd_radius` at the node's first failed
//! extension and then shrinks by `1 − dd_alpha` per failure down to `dd_min_radius`, and
//! grows by `1 + dd_alpha` per success). Otherwise it EXTENDs one step of at most
//! `range` and CONNECTs the other tree greedily towards the new node. With `balance`,
//! the smaller tree extends whenever the larger holds more than `tree_ratio` times its
//! nodes. Before any sampling the straight motion to each goal is tried.
//!
//! # Guarantees
//! Probabilistically complete, as RRT-Connect; not optimal. Seeded runs are
//! reproducible: all randomness comes from the generator passed in.
//!
//! # References
//! J. J. Kuffner and S. M. LaValle, "RRT-Connect", ICRA 2000. A. Yershova, L. Jaillet,
//! T. Siméon, S. M. LaValle, "Dynamic-Domain RRTs", ICRA 2005. W. Thomason, Z. Kingston,
//! L. E. Kavraki, "Motions in Microseconds via Vectorized Sampling-Based Planning",
//! ICRA 2024 (the parameter defaults are VAMP's `RRTCSettings`).

use crate::checker::ArmChecker;
use piano_cspace::{Rng, StateSpace};
use piano_sampling::{PlannerOutcome, PlannerStats, PlannerStatus, Termination};

/// The default [`ArmRrtConnectParams::range`]: 1 rad, VAMP's range for the Panda and the
/// Fetch (its Python `ROBOT_RRT_RANGES`; its C++ `RRTCSettings` default is 2), the value
/// VAMP's MotionBenchMaker runs and `cargo xtask bench --suite mbm` use, and what
/// `piano plan SET.json --planner arm-rrt-connect` uses without `--param range=R`.
pub const DEFAULT_RANGE: f64 = 1.0;

/// Parameters of [`ArmRrtConnect`]; the defaults are VAMP's for the Panda.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ArmRrtConnectParams {
    /// The longest motion added in one step (joint-space L2); default [`DEFAULT_RANGE`].
    pub range: f64,
    /// Whether samples outside a node's dynamic domain are rejected.
    pub dynamic_domain: bool,
    /// A node's domain radius after its first failed extension.
    pub dd_radius: f64,
    /// The relative change of a radius per failure (shrink) or success (grow).
    pub dd_alpha: f64,
    /// The smallest domain radius.
    pub dd_min_radius: f64,
    /// Whether the smaller tree extends when the trees are unbalanced.
    pub balance: bool,
    /// The size ratio beyond which the trees count as unbalanced.
    pub tree_ratio: f64,
}

impl Default for ArmRrtConnectParams {
    fn default() -> Self {
        Self {
            range: DEFAULT_RANGE,
            dynamic_domain: true,
            dd_radius: 4.0,
            dd_alpha: 1e-4,
            dd_min_radius: 1.0,
            balance: true,
            tree_ratio: 1.0,
        }
    }
}

const ROOT: u32 = u32::MAX;

#[derive(Clone, Debug, Default)]
struct Tree<const N: usize> {
    states: Vec<[f64; N]>,
    parents: Vec<u32>,
    radii: Vec<f64>,
}

impl<const N: usize> Tree<N> {
    fn clear(&mut self) {
        self.states.clear();
        self.parents.clear();
        self.radii.clear();
    }

    fn add(&mut self, q: [f64; N], parent: u32) -> usize {
        self.states.push(q);
        self.parents.push(parent);
        self.radii.push(f64::INFINITY);
        self.states.len() - 1
    }

    /// The nearest node and its distance (linear scan: arm trees stay small).
    fn nearest(&self, q: &[f64; N]) -> (usize, f64) {
        let mut best = (0, f64::INFINITY);
        for (i, s) in self.states.iter().enumerate() {
            let mut d2 = 0.0;
            for k in 0..N {
                let d = s[k] - q[k];
                d2 += d * d;
            }
            if d2 < best.1 {
                best = (i, d2);
            }
        }
        (best.0, best.1.sqrt())
    }

    /// The states from the root to node `i`.
    fn path_to(&self, mut i: usize) -> Vec<[f64; N]> {
        let mut out = vec![self.states[i]];
        while self.parents[i] != ROOT {
            i = self.parents[i] as usize;
            out.push(self.states[i]);
        }
        out.reverse();
        out
    }
}

/// The specialised arm RRT-Connect.
///
/// # Example
/// ```
/// use piano_arm::{ArmChecker, ArmModel, ArmRrtConnect, Environment, Obstacle};
/// use piano_cspace::seeded_rng;
/// use piano_sampling::Termination;
///
/// let urdf = r#"<robot name="stick"><link name="base"/>
///   <link name="arm"><collision><geometry><sphere radius="0.1"/></geometry>
///     <origin xyz="1 0 0"/></collision></link>
///   <joint name="j" type="revolute"><parent link="base"/><child link="arm"/>
///     <axis xyz="0 0 1"/><limit lower="-3" upper="3"/></joint></robot>"#;
/// let model = ArmModel::from_texts((urdf, "s"), (urdf, "s"), None).unwrap();
/// let ball = Obstacle::Sphere { center: glam::DVec3::new(0.0, 1.0, 0.0), radius: 0.2 };
/// let checker = ArmChecker::<1>::new(model, Environment::new(vec![ball]), 32.0).unwrap();
/// let out = ArmRrtConnect::new(Default::default()).solve(
///     &checker, &[0.0], &[[3.0]], &mut Termination::iterations(10_000), &mut seeded_rng(1));
/// // No path: turning from 0 to 3 passes π/2, where the ball is, and the limits forbid
/// // going the other way round.
/// assert!(!out.status.is_exact());
/// let out = ArmRrtConnect::new(Default::default()).solve(
///     &checker, &[0.0], &[[-3.0]], &mut Termination::iterations(10_000), &mut seeded_rng(1));
/// assert!(checker.check_path_f64(&out.path.unwrap(), 32.0));
/// ```
#[derive(Clone, Debug, Default)]
pub struct ArmRrtConnect<const N: usize> {
    /// The parameters.
    pub params: ArmRrtConnectParams,
    trees: [Tree<N>; 2],
}

impl<const N: usize> ArmRrtConnect<N> {
    /// A planner with these parameters.
    pub fn new(params: ArmRrtConnectParams) -> Self {
        Self {
            params,
            trees: [Tree::default(), Tree::default()],
        }
    }

    /// The number of nodes in the start and goal trees after the last solve.
    pub fn tree_sizes(&self) -> (usize, usize) {
        (self.trees[0].states.len(), self.trees[1].states.len())
    }

    /// Plans from `start` to any of `goals` until a path is found or `termination`
    /// fires (polled once per iteration). Start and goals are checked in f64.
    pub fn solve(
        &mut self,
        checker: &ArmChecker<N>,
        start: &[f64; N],
        goals: &[[f64; N]],
        termination: &mut Termination,
        rng: &mut dyn Rng,
    ) -> PlannerOutcome<[f64; N]> {
        let stats = |s: &Self, iterations: u64| {
            let n = s.trees[0].states.len() + s.trees[1].states.len();
            PlannerStats {
                iterations,
                graph_states: n,
                graph_motions: n.saturating_sub(1 + goals.len()),
            }
        };
        for t in &mut self.trees {
            t.clear();
        }
        if !checker.is_valid_f64(start) {
            return PlannerOutcome::failure(PlannerStatus::InvalidStart, stats(self, 0));
        }
        let valid_goals: Vec<[f64; N]> = goals
            .iter()
            .filter(|g| checker.is_valid_f64(g))
            .copied()
            .collect();
        if valid_goals.is_empty() {
            return PlannerOutcome::failure(PlannerStatus::InvalidGoal, stats(self, 0));
        }
        for g in &valid_goals {
            if g == start {
                return PlannerOutcome::exact(vec![*start], stats(self, 0));
            }
            if checker.check_motion_rake(start, g) {
                return PlannerOutcome::exact(vec![*start, *g], stats(self, 0));
            }
        }
        self.trees[0].add(*start, ROOT);
        for g in &valid_goals {
            self.trees[1].add(*g, ROOT);
        }
        let p = self.params.clone();
        let range = if p.range > 0.0 {
            p.range
        } else {
            DEFAULT_RANGE
        };
        let space = checker.space();
        let mut a = 0usize;
        while !termination.should_stop() {
            if p.balance {
                let (na, nb) = (
                    self.trees[a].states.len() as f64,
                    self.trees[1 - a].states.len() as f64,
                );
                if na > p.tree_ratio * nb {
                    a = 1 - a;
                }
            }
            let sample = space.sample_uniform(rng);
            let (near, d) = self.trees[a].nearest(&sample);
            if p.dynamic_domain && d > self.trees[a].radii[near] {
                continue;
            }
            let from = self.trees[a].states[near];
            let new = if d > range {
                space.interpolate(&from, &sample, range / d)
            } else {
                sample
            };
            if !checker.check_motion_rake(&from, &new) {
                if p.dynamic_domain {
                    let r = &mut self.trees[a].radii[near];
                    *r = if r.is_infinite() {
                        p.dd_radius
                    } else {
                        (*r * (1.0 - p.dd_alpha)).max(p.dd_min_radius)
                    };
                }
                a = 1 - a;
                continue;
            }
            if p.dynamic_domain && self.trees[a].radii[near].is_finite() {
                self.trees[a].radii[near] *= 1.0 + p.dd_alpha;
            }
            let new_id = self.trees[a].add(new, near as u32);
            // CONNECT the other tree towards the new node.
            let b = 1 - a;
            loop {
                let (nb, db) = self.trees[b].nearest(&new);
                let from = self.trees[b].states[nb];
                let (step, reached) = if db > range {
                    (space.interpolate(&from, &new, range / db), false)
                } else {
                    (new, true)
                };
                if !checker.check_motion_rake(&from, &step) {
                    break;
                }
                if !reached {
                    self.trees[b].add(step, nb as u32);
                    continue;
                }
                // Join: the node reached in b is `new` itself; keep it once.
                let half_a = self.trees[a].path_to(new_id);
                let mut half_b = self.trees[b].path_to(nb);
                half_b.reverse();
                let path: Vec<[f64; N]> = if a == 0 {
                    half_a.into_iter().chain(half_b).collect()
                } else {
                    half_b
                        .into_iter()
                        .rev()
                        .chain(half_a.into_iter().rev())
                        .collect()
                };
                return PlannerOutcome::exact(path, stats(self, termination.iterations_done()));
            }
            a = 1 - a;
        }
        PlannerOutcome::failure(
            PlannerStatus::Timeout,
            stats(self, termination.iterations_done()),
        )
    }
}
