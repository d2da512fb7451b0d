//! The learned samplers: a Gaussian mixture around retrieved configurations, drawn with
//! probability λ, and uniform sampling otherwise.
//!
//! Both retrieval schemes end in the same distribution, so they share
//! [`MixtureSampler`]; they differ in which configurations they retrieve:
//!
//! * [`local_centres`] — local-primitive retrieval (SPARK / FLAME): every pair of
//!   obstacles of the new scene is a primitive; the critical configurations stored with
//!   a matching primitive (feature distance at most `match_radius`) are retrieved.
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
use crate::workspace::{WorkspaceBox, feature_distance, pair_feature, workspace_distance};
use piano_cspace::validity::SpaceInformation;
use piano_cspace::{RealVectorSpace, Rng, StateSpace};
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

/// Local-primitive retrieval: the critical configurations of `db` stored with a pair
/// primitive that matches one of `workspace`'s pairs (feature distance at most
/// `db.params.match_radius`). Each stored configuration is retrieved at most once, in
/// database order. Configurations of another length than `N` are skipped (the CLI
/// checks the database's `dof` first).
pub fn local_centres<const N: usize>(
    db: &ExperienceDb,
    workspace: &[WorkspaceBox],
) -> Vec<[f64; N]> {
    let mut query = Vec::new();
    for i in 0..workspace.len() {
        for j in i + 1..workspace.len() {
            query.push(pair_feature(&workspace[i], &workspace[j]));
        }
    }
    if workspace.len() == 1 {
        query.push(pair_feature(&workspace[0], &workspace[0]));
    }
    let r = db.params.match_radius;
    let mut out = Vec::new();
    for e in &db.entries {
        for c in &e.critical {
            let [a, b] = c.obstacles;
            let (Some(ba), Some(bb)) = (e.workspace.get(a), e.workspace.get(b)) else {
                continue;
            };
            let f = pair_feature(ba, bb);
            if query.iter().any(|g| feature_distance(&f, g) <= r)
                && let Some(q) = to_state::<N>(&c.q)
            {
                out.push(q);
            }
        }
    }
    out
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
