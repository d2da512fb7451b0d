//! Evaluation: the same planner with uniform and learned sampling on the same tasks and
//! seeds, side by side.

use crate::db::ExperienceDb;
use crate::lightning::race;
use crate::sampler::{LocalIndex, MixtureSampler, experience_centres};
use crate::task::Task;
use piano_cspace::{RealVectorSpace, seeded_rng};
use piano_sampling::nn::default_nearest;
use piano_sampling::sampler::{Sampler, UniformSampler, UniformValidSampler};
use piano_sampling::{Planner, Prm, RrtConnect, Stopwatch, Termination};
use serde::Serialize;

/// Where the planner's samples come from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum SamplerKind {
    /// Uniform sampling (the baseline).
    Uniform,
    /// Local-primitive retrieval ([`LocalIndex`]).
    Local,
    /// Whole-path experience retrieval ([`experience_centres`]).
    Experience,
    /// Lightning: the retrieved path repaired by RRT-Connect, racing RRT-Connect from
    /// scratch ([`crate::lightning::race`]; RRT-Connect whatever the planner).
    Lightning,
}

impl SamplerKind {
    /// The name on the command line and in reports.
    pub fn name(self) -> &'static str {
        match self {
            SamplerKind::Uniform => "uniform",
            SamplerKind::Local => "local",
            SamplerKind::Experience => "experience",
            SamplerKind::Lightning => "lightning",
        }
    }

    /// The kind by name.
    pub fn from_name(name: &str) -> Option<Self> {
        [
            Self::Uniform,
            Self::Local,
            Self::Experience,
            Self::Lightning,
        ]
        .into_iter()
        .find(|k| k.name() == name)
    }
}

/// The planners an evaluation can run.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum PlannerKind {
    /// RRT-Connect (draws states valid or not).
    RrtConnect,
    /// PRM (draws valid states).
    Prm,
}

/// The sampler of `kind` for `task` with bias `bias`; for planners that want valid
/// states when `valid_only`. `local` is `db`'s index in the task's frame (built once
/// per database with [`LocalIndex::build`]; only [`SamplerKind::Local`] reads it).
/// Returns the sampler with the number of retrieved configurations.
pub fn sampler_for<const N: usize>(
    kind: SamplerKind,
    db: &ExperienceDb,
    local: &LocalIndex<N>,
    task: &Task<N>,
    bias: f64,
    valid_only: bool,
) -> (Box<dyn Sampler<RealVectorSpace<N>>>, usize) {
    let centres = match kind {
        SamplerKind::Uniform => {
            return if valid_only {
                (Box::new(UniformValidSampler::default()), 0)
            } else {
                (Box::new(UniformSampler), 0)
            };
        }
        SamplerKind::Local => local.retrieve(&task.workspace, Some(task.si.space())),
        SamplerKind::Experience | SamplerKind::Lightning => {
            experience_centres::<N>(db, &task.start, &task.goals, &task.workspace).0
        }
    };
    let n = centres.len();
    let sampler = MixtureSampler {
        centres,
        sigma: db.params.sigma,
        bias,
        valid_only,
        label: kind.name(),
    };
    (Box::new(sampler), n)
}

/// One planning run.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Run {
    /// The task's name.
    pub task: String,
    /// The sampler.
    pub sampler: SamplerKind,
    /// The seed.
    pub seed: u64,
    /// Whether an exact solution was found within the budget.
    pub solved: bool,
    /// Configurations checked ([`Task::checks`]) until the first solution or the end
    /// of the budget.
    pub checks: u64,
    /// Planner iterations.
    pub iterations: u64,
    /// Wall time of retrieval and planning, seconds.
    pub time_s: f64,
    /// Of which retrieval (building the sampler), seconds.
    pub inference_s: f64,
    /// Path length when solved.
    pub length: Option<f64>,
    /// Configurations the sampler retrieved.
    pub retrieved: usize,
}

/// How an evaluation runs.
#[derive(Clone, Debug, PartialEq)]
pub struct EvalParams {
    /// The planner.
    pub planner: PlannerKind,
    /// λ of the learned samplers.
    pub bias: f64,
    /// The seeds, each run on every task with every sampler.
    pub seeds: Vec<u64>,
    /// Iteration budget per run.
    pub iterations: u64,
}

/// Runs every (task, seed, sampler) combination, tasks outermost, then seeds, then
/// samplers in the order given; runs are independent (a fresh planner and generator
/// `seeded_rng(seed)` each), so the counts do not depend on the order. The database's
/// [`LocalIndex`] is built once per primitive frame, outside the timed runs (like
/// loading the file).
pub fn evaluate<const N: usize>(
    tasks: &[Task<N>],
    db: &ExperienceDb,
    kinds: &[SamplerKind],
    params: &EvalParams,
) -> Vec<Run> {
    let mut runs = Vec::new();
    let mut index: Option<LocalIndex<N>> = None;
    for task in tasks {
        if index.as_ref().is_none_or(|i| i.frame() != task.frame) {
            index = Some(LocalIndex::build(db, task.frame));
        }
        let local = index.as_ref().expect("just built");
        let problem = task.planning_problem();
        for &seed in &params.seeds {
            for &kind in kinds {
                if kind == SamplerKind::Lightning {
                    let r = race(task, db, params.iterations, seed);
                    runs.push(Run {
                        task: task.name.clone(),
                        sampler: kind,
                        seed,
                        solved: r.path.is_some(),
                        checks: r.checks,
                        iterations: r.iterations,
                        time_s: r.time_s,
                        inference_s: 0.0,
                        length: r.path.as_deref().map(|p| task.si.path_length(p)),
                        retrieved: r.entry.map_or(0, |i| db.entries[i].path.len()),
                    });
                    continue;
                }
                let before = (task.checks)();
                let clock = Stopwatch::start();
                let valid_only = params.planner == PlannerKind::Prm;
                let (sampler, retrieved) =
                    sampler_for(kind, db, local, task, params.bias, valid_only);
                let inference_s = clock.elapsed_s();
                let mut planner: Box<dyn Planner<RealVectorSpace<N>>> = match params.planner {
                    PlannerKind::RrtConnect => Box::new(RrtConnect::with_parts(
                        Default::default(),
                        sampler,
                        default_nearest,
                    )),
                    PlannerKind::Prm => Box::new(Prm::with_parts(
                        Default::default(),
                        sampler,
                        default_nearest(),
                    )),
                };
                let outcome = planner.solve(
                    &problem,
                    &mut Termination::iterations(params.iterations),
                    &mut seeded_rng(seed),
                );
                let time_s = clock.elapsed_s();
                let solved = outcome.status.is_exact();
                runs.push(Run {
                    task: task.name.clone(),
                    sampler: kind,
                    seed,
                    solved,
                    checks: (task.checks)() - before,
                    iterations: outcome.stats.iterations,
                    time_s,
                    inference_s,
                    length: outcome
                        .path
                        .as_deref()
                        .filter(|_| solved)
                        .map(|p| task.si.path_length(p)),
                    retrieved,
                });
            }
        }
    }
    runs
}

/// The runs of one sampler, summarised.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Summary {
    /// The sampler.
    pub sampler: SamplerKind,
    /// Runs.
    pub runs: usize,
    /// Runs solved.
    pub solved: usize,
    /// Median of the configurations checked over all runs (an unsolved run counts
    /// what it checked within the budget: a lower bound of its true cost).
    pub median_checks: u64,
    /// 95th percentile of the same.
    pub p95_checks: u64,
    /// Median wall time per run, seconds (retrieval included).
    pub median_time_s: f64,
    /// 95th percentile of the wall time.
    pub p95_time_s: f64,
    /// Median retrieval time, seconds.
    pub median_inference_s: f64,
    /// Median path length of the solved runs.
    pub median_length: Option<f64>,
}

/// The value at quantile `q` of sorted `v` (nearest rank).
fn quantile<T: Copy>(v: &[T], q: f64) -> T {
    let rank = ((q * v.len() as f64).ceil() as usize).clamp(1, v.len());
    v[rank - 1]
}

/// One [`Summary`] per sampler that has runs, in the order of `kinds`.
pub fn summarize(runs: &[Run], kinds: &[SamplerKind]) -> Vec<Summary> {
    kinds
        .iter()
        .filter_map(|&kind| {
            let mine: Vec<&Run> = runs.iter().filter(|r| r.sampler == kind).collect();
            if mine.is_empty() {
                return None;
            }
            let mut checks: Vec<u64> = mine.iter().map(|r| r.checks).collect();
            checks.sort_unstable();
            let mut times: Vec<f64> = mine.iter().map(|r| r.time_s).collect();
            times.sort_by(f64::total_cmp);
            let mut inference: Vec<f64> = mine.iter().map(|r| r.inference_s).collect();
            inference.sort_by(f64::total_cmp);
            let mut lengths: Vec<f64> = mine.iter().filter_map(|r| r.length).collect();
            lengths.sort_by(f64::total_cmp);
            Some(Summary {
                sampler: kind,
                runs: mine.len(),
                solved: mine.iter().filter(|r| r.solved).count(),
                median_checks: quantile(&checks, 0.5),
                p95_checks: quantile(&checks, 0.95),
                median_time_s: quantile(&times, 0.5),
                p95_time_s: quantile(&times, 0.95),
                median_inference_s: quantile(&inference, 0.5),
                median_length: (!lengths.is_empty()).then(|| quantile(&lengths, 0.5)),
            })
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::quantile;

    #[test]
    fn nearest_rank_quantiles() {
        let v: Vec<u64> = (1..=20).collect();
        assert_eq!(quantile(&v, 0.5), 10);
        assert_eq!(quantile(&v, 0.95), 19);
        assert_eq!(quantile(&[7u64], 0.95), 7);
    }
}
