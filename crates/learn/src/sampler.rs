//! The learned samplers: a Gaussian mixture around retrieved configurations, drawn with
//! probability λ, and uniform sampling otherwise.
//!
//! Both retrieval schemes end in the same distribution, so they share
//! [`MixtureSampler`]; they differ in which configurations they retrieve:
//!
//! * [`LocalIndex`] — local-primitive retrieval (SPARK / FLAME): every pair of
//!   obstacles of the new scene is a primitive, described in its own frame
//!   ([`PrimitiveFrame`]); the critical configurations stored with a matching primitive
//!   (feature distance at most `match_radius`, found through a GNAT over the features)
//!   are retrieved and mapped back through the new pair's frame.
//! * [`experience_centres`] — whole-path retrieval (Lightning's idea): the stored
//!   experience most similar to the new problem (start, goal, workspace) is retrieved,
//!   and its path, cut every σ/2, gives the centres. RRT-Connect drawing from this mixture
//!   grows its trees along the old path and repairs it where the new scene blocks it,
//!   while the uniform share keeps planning from scratch.
//!
//! # Why the mixture keeps completeness
//! Each draw is uniform with probability 1 − λ, so the density of the mixture is at least
//! (1 − λ) times the uniform density everywhere: every set of positive volume is hit
//! with positive probability per draw, which is what the completeness proofs of
//! RRT-Connect and PRM need. With λ = 1 and a database that has no mass near the
//! solution, a planner can fail forever; with λ < 1 it cannot.

use crate::db::ExperienceDb;
use crate::workspace::{
    FEATURE_LEN, PrimitiveFrame, WorkspaceBox, feature_distance, workspace_distance,
};
use piano_cspace::validity::SpaceInformation;
use piano_cspace::{RealVectorSpace, Rng, StateSpace};
use piano_sampling::gnat::Gnat;
use piano_sampling::nn::NearestNeighbors;
use piano_sampling::sampler::{DEFAULT_ATTEMPTS, Sampler};
use rand::RngExt;

/// The default bias λ: half the draws come from the learned distribution.
pub const DEFAULT_BIAS: f64 = 0.5;

/// With probability `bias` a draw from an equal-weight Gaussian mixture (one isotropic
/// Gaussian of standard deviation `sigma` per centre, clamped into the bounds); else a
/// uniform draw. With no centres every draw is uniform.
#[derive(Clone, Debug)]
pub struct MixtureSampler<const N: usize> {
    /// The mixture's centres.
    pub centres: Vec<[f64; N]>,
    /// Standard deviation of each Gaussian.
    pub sigma: f64,
    /// λ ∈ [0, 1]: the probability of drawing from the mixture.
    pub bias: f64,
    /// Whether to return only valid states (for PRM and the other planners that want
    /// them): draws are repeated up to [`DEFAULT_ATTEMPTS`] times.
    pub valid_only: bool,
    /// The name planners report (`local`, `experience`).
    pub label: &'static str,
}

impl<const N: usize> MixtureSampler<N> {
    /// One draw from the mixture or the uniform distribution (not checked).
    pub fn draw(&self, space: &RealVectorSpace<N>, rng: &mut dyn Rng) -> [f64; N] {
        if !self.centres.is_empty() && rng.random::<f64>() < self.bias {
            let c = &self.centres[rng.random_range(0..self.centres.len())];
            let mut q = *c;
            for x in &mut q {
                let z: f64 = rng.sample(rand_distr::StandardNormal);
                *x += self.sigma * z;
            }
            space.enforce_bounds(&mut q);
            q
        } else {
            space.sample_uniform(rng)
        }
    }
}

impl<const N: usize> Sampler<RealVectorSpace<N>> for MixtureSampler<N> {
    fn sample(
        &mut self,
        si: &SpaceInformation<RealVectorSpace<N>>,
        rng: &mut dyn Rng,
    ) -> Option<[f64; N]> {
        if self.valid_only {
            (0..DEFAULT_ATTEMPTS)
                .map(|_| self.draw(si.space(), rng))
                .find(|q| si.is_valid(q))
        } else {
            Some(self.draw(si.space(), rng))
        }
    }

    fn sample_near(
        &mut self,
        si: &SpaceInformation<RealVectorSpace<N>>,
        near: &[f64; N],
        distance: f64,
        rng: &mut dyn Rng,
    ) -> Option<[f64; N]> {
        let draw = |rng: &mut dyn Rng| si.space().sample_uniform_near(near, distance, rng);
        if self.valid_only {
            (0..DEFAULT_ATTEMPTS)
                .map(|_| draw(rng))
                .find(|q| si.is_valid(q))
        } else {
            Some(draw(rng))
        }
    }

    fn returns_valid_states(&self) -> bool {
        self.valid_only
    }

    fn name(&self) -> &'static str {
        self.label
    }
}

fn to_state<const N: usize>(q: &[f64]) -> Option<[f64; N]> {
    q.try_into().ok()
}

/// Local-primitive retrieval in the world frame, without joint limits: the critical
/// configurations of `db` stored with a pair primitive that matches one of
/// `workspace`'s pairs. A one-off [`LocalIndex`] (build it once to retrieve for many
/// scenes, and in the task's own [`PrimitiveFrame`]).
pub fn local_centres<const N: usize>(
    db: &ExperienceDb,
    workspace: &[WorkspaceBox],
) -> Vec<[f64; N]> {
    LocalIndex::<N>::build(db, PrimitiveFrame::World).retrieve(workspace, None)
}

/// The pair primitives of a database, indexed by their features (a GNAT, exact in the
/// Euclidean metric of the 12 numbers) for radius queries.
///
/// Each stored pair (one entry's pair of obstacles) keeps the critical configurations
/// seen near it, relative to the pair ([`PrimitiveFrame::to_pair`]). Retrieval for a new
/// scene: every pair of its obstacles is a query; a stored pair within
/// `db.params.match_radius` of a query gives its configurations, mapped back through
/// that query pair's frame ([`PrimitiveFrame::from_pair`]). Building costs one feature
/// per stored pair; a query visits only the tree's nearby nodes instead of every
/// stored configuration.
pub struct LocalIndex<const N: usize> {
    frame: PrimitiveFrame,
    radius: f64,
    /// Per stored pair, in database order: the configurations relative to it.
    groups: Vec<Vec<[f64; N]>>,
    space: RealVectorSpace<FEATURE_LEN>,
    tree: Gnat<RealVectorSpace<FEATURE_LEN>>,
}

/// The pairs of a scene that are primitives: every two obstacles (i < j), or the one
/// obstacle with itself when there is only one.
fn scene_pairs(n: usize) -> Vec<(usize, usize)> {
    if n == 1 {
        return vec![(0, 0)];
    }
    (0..n)
        .flat_map(|i| (i + 1..n).map(move |j| (i, j)))
        .collect()
}

impl<const N: usize> LocalIndex<N> {
    /// Indexes every critical configuration of `db` (of length `N`; others are
    /// skipped — the CLI checks the database's `dof` first) by the feature of its pair
    /// in `frame`.
    pub fn build(db: &ExperienceDb, frame: PrimitiveFrame) -> Self {
        let space =
            RealVectorSpace::new([-1e9; FEATURE_LEN], [1e9; FEATURE_LEN]).expect("finite bounds");
        let mut tree = Gnat::default();
        let mut groups: Vec<Vec<[f64; N]>> = Vec::new();
        for e in &db.entries {
            // The entry's pairs in first-seen order, each one group.
            let mut seen: Vec<([usize; 2], usize)> = Vec::new();
            for c in &e.critical {
                let [a, b] = c.obstacles;
                let (Some(ba), Some(bb)) = (e.workspace.get(a), e.workspace.get(b)) else {
                    continue;
                };
                let Some(mut q) = to_state::<N>(&c.q) else {
                    continue;
                };
                let key = [a.min(b), a.max(b)];
                let (feature, phi) = frame.pair(ba, bb);
                frame.to_pair(&mut q, phi);
                let g = match seen.iter().find(|(k, _)| *k == key) {
                    Some(&(_, g)) => g,
                    None => {
                        let g = groups.len();
                        groups.push(Vec::new());
                        tree.add(&space, feature, g);
                        seen.push((key, g));
                        g
                    }
                };
                groups[g].push(q);
            }
        }
        Self {
            frame,
            radius: db.params.match_radius,
            groups,
            space,
            tree,
        }
    }

    /// The frame the index describes pairs in.
    pub fn frame(&self) -> PrimitiveFrame {
        self.frame
    }

    /// The stored pairs indexed.
    pub fn pairs(&self) -> usize {
        self.groups.len()
    }

    /// The configurations retrieved for a scene: each stored pair that matches a pair
    /// of `workspace` gives all its configurations, mapped through the first matching
    /// scene pair (scene pairs in order (0, 1), (0, 2), …); output in database order.
    /// With `space`, the base joint is put within its limits where a turn of 2π
    /// allows it.
    pub fn retrieve(
        &self,
        workspace: &[WorkspaceBox],
        space: Option<&RealVectorSpace<N>>,
    ) -> Vec<[f64; N]> {
        let mut claimed: Vec<Option<f64>> = vec![None; self.groups.len()];
        let mut found = Vec::new();
        for (i, j) in scene_pairs(workspace.len()) {
            let (feature, phi) = self.frame.pair(&workspace[i], &workspace[j]);
            self.tree
                .within_radius(&self.space, &feature, self.radius, &mut found);
            for &(g, _) in &found {
                claimed[g].get_or_insert(phi);
            }
        }
        let (low, high) = match (space, self.frame) {
            (Some(s), PrimitiveFrame::BaseYaw { joint, .. }) if joint < N => {
                (s.low()[joint], s.high()[joint])
            }
            _ => (f64::NEG_INFINITY, f64::INFINITY),
        };
        let mut out = Vec::new();
        for (group, phi) in self.groups.iter().zip(&claimed) {
            let Some(phi) = *phi else { continue };
            for q in group {
                let mut q = *q;
                self.frame.from_pair(&mut q, phi, low, high);
                out.push(q);
            }
        }
        out
    }
}

/// Whole-path retrieval: the path of the entry most similar to the problem —
/// smallest joint-space distance of the starts plus that of the goals (the nearest of
/// `goals`) plus [`workspace_distance`] — cut every σ/2. Ties go to the earlier entry.
/// Returns the centres and the index of the entry (`None` for an empty database).
pub fn experience_centres<const N: usize>(
    db: &ExperienceDb,
    start: &[f64; N],
    goals: &[[f64; N]],
    workspace: &[WorkspaceBox],
) -> (Vec<[f64; N]>, Option<usize>) {
    let dist = |a: &[f64], b: &[f64]| feature_distance(a, b);
    let mut best: Option<(f64, usize)> = None;
    for (i, e) in db.entries.iter().enumerate() {
        if e.start.len() != N || e.path.is_empty() {
            continue;
        }
        let dg = goals
            .iter()
            .map(|g| dist(g, &e.goal))
            .fold(f64::INFINITY, f64::min);
        let score = dist(start, &e.start) + dg + workspace_distance(workspace, &e.workspace);
        if best.is_none_or(|(s, _)| score < s) {
            best = Some((score, i));
        }
    }
    let Some((_, i)) = best else {
        return (Vec::new(), None);
    };
    let path: Vec<[f64; N]> = db.entries[i]
        .path
        .iter()
        .filter_map(|q| to_state(q))
        .collect();
    let step = 0.5 * db.params.sigma;
    let mut out = Vec::new();
    for w in path.windows(2) {
        let d = dist(&w[0], &w[1]);
        let n = ((d / step).ceil() as usize).max(1);
        for j in 0..n {
            let t = j as f64 / n as f64;
            let mut q = w[0];
            for k in 0..N {
                q[k] += t * (w[1][k] - w[0][k]);
            }
            out.push(q);
        }
    }
    out.extend(path.last().copied());
    (out, Some(i))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::db::{Critical, DbParams, Experience};
    use crate::workspace::WorkspaceBox;
    use glam::{DMat3, DVec3};
    use piano_arm::Obstacle;

    const FRAME: PrimitiveFrame = PrimitiveFrame::BaseYaw {
        base: [0.0, 0.0],
        joint: 0,
    };

    /// Two shelf boards in front of the robot, the whole scene turned by `yaw` about
    /// the vertical axis through the origin.
    fn shelf(yaw: f64) -> Vec<WorkspaceBox> {
        let turn = DMat3::from_rotation_z(yaw);
        [0.2, 0.6]
            .iter()
            .map(|&z| {
                WorkspaceBox::of_obstacle(&Obstacle::Cuboid {
                    center: turn * DVec3::new(0.8, 0.1, z),
                    rotation: turn * DMat3::from_rotation_z(0.3),
                    half_extents: DVec3::new(0.15, 0.4, 0.01),
                })
            })
            .collect()
    }

    fn db(yaw: f64, q: [f64; 3]) -> ExperienceDb {
        let mut db = ExperienceDb::new("test", 3, DbParams::ARM);
        db.entries.push(Experience {
            source: "t#1".into(),
            seed: 1,
            start: vec![0.0; 3],
            goal: vec![0.0; 3],
            workspace: shelf(yaw),
            path: vec![vec![0.0; 3]],
            critical: vec![Critical {
                q: q.to_vec(),
                obstacles: [1, 0],
            }],
        });
        db
    }

    #[test]
    fn a_turned_scene_retrieves_the_turned_configuration() {
        let q = [0.4, -0.3, 1.0];
        let index = LocalIndex::<3>::build(&db(0.2, q), FRAME);
        assert_eq!(index.pairs(), 1);
        for turn in [-1.5, -0.7, 0.0, 0.9, 1.4] {
            let got = index.retrieve(&shelf(0.2 + turn), None);
            assert_eq!(got.len(), 1, "turn {turn}");
            assert!((got[0][0] - (q[0] + turn)).abs() < 1e-9, "turn {turn}");
            assert_eq!(got[0][1..], q[1..]);
        }
        // In the world frame only the scene's own orientation matches.
        let world = LocalIndex::<3>::build(&db(0.2, q), PrimitiveFrame::World);
        assert_eq!(world.retrieve(&shelf(0.2), None).len(), 1);
        assert!(world.retrieve(&shelf(1.2), None).is_empty());
    }

    #[test]
    fn a_different_pair_is_not_retrieved() {
        let index = LocalIndex::<3>::build(&db(0.0, [0.0; 3]), FRAME);
        // The same boards twice as far apart in height.
        let mut far = shelf(0.0);
        far[1].center[2] += 0.4;
        assert!(index.retrieve(&far, None).is_empty());
    }

    #[test]
    fn the_base_joint_comes_back_within_its_limits() {
        let index = LocalIndex::<3>::build(&db(1.4, [2.8, 0.0, 0.0]), FRAME);
        let space = RealVectorSpace::new([-2.9; 3], [2.9; 3]).unwrap();
        // Turning the scene by -2.9 rad: 2.8 - 2.9 = -0.1 is inside.
        let got = index.retrieve(&shelf(1.4 - 2.9), Some(&space));
        assert!((got[0][0] + 0.1).abs() < 1e-9, "{got:?}");
        // Turning it by +0.5: 3.3 is outside, 3.3 - 2π = -2.98 too; kept as 3.3 (the
        // sampler clamps it).
        let got = index.retrieve(&shelf(1.9), Some(&space));
        assert!((got[0][0] - 3.3).abs() < 1e-9, "{got:?}");
        // Turning it by 3.4: 6.2 is outside, 6.2 - 2π = -0.08 inside.
        let got = index.retrieve(&shelf(1.4 + 3.4), Some(&space));
        assert!(
            (got[0][0] - (6.2 - std::f64::consts::TAU)).abs() < 1e-9,
            "{got:?}"
        );
    }
}
