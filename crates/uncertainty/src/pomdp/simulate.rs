//! Belief-space simulation and Monte Carlo policy evaluation.

use crate::pomdp::{AlphaPolicy, Belief, BeliefUpdater, Pomdp};
use piano_cspace::seeded_rng;
use rand::{Rng, RngExt};

/// Anything that can act in a POMDP episode: it is told when an episode starts, asked
/// for an action, and told what it did and observed.
pub trait Controller {
    /// A new episode starts from the model's initial belief.
    fn reset(&mut self, pomdp: &Pomdp);
    /// The next action. `rng` is the controller's own stream (online planners draw from it).
    fn act<R: Rng + ?Sized>(&mut self, pomdp: &Pomdp, rng: &mut R) -> usize;
    /// The action taken and the observation received.
    fn observe(&mut self, pomdp: &Pomdp, action: usize, observation: usize);
}

/// Follows an [`AlphaPolicy`], tracking the exact belief with the Bayes filter.
#[derive(Clone, Debug)]
pub struct AlphaController<'p> {
    policy: &'p AlphaPolicy,
    belief: Belief,
    updater: BeliefUpdater,
}

impl<'p> AlphaController<'p> {
    /// A controller for `pomdp` following `policy`.
    pub fn new(pomdp: &Pomdp, policy: &'p AlphaPolicy) -> Self {
        AlphaController {
            policy,
            belief: pomdp.initial_belief().clone(),
            updater: BeliefUpdater::new(pomdp),
        }
    }
    /// The current belief.
    pub fn belief(&self) -> &Belief {
        &self.belief
    }
}

impl Controller for AlphaController<'_> {
    fn reset(&mut self, pomdp: &Pomdp) {
        self.belief = pomdp.initial_belief().clone();
    }
    fn act<R: Rng + ?Sized>(&mut self, _pomdp: &Pomdp, _rng: &mut R) -> usize {
        self.policy.action(&self.belief)
    }
    fn observe(&mut self, pomdp: &Pomdp, action: usize, observation: usize) {
        // An observation the model calls impossible cannot come from the simulator; keep
        // the belief if it ever does (a model read with repaired rows).
        if let Some((b, _)) = self
            .updater
            .update(pomdp, &self.belief, action, observation)
        {
            self.belief = b;
        }
    }
}

/// Parameters of [`simulate`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SimulationParams {
    /// Episodes.
    pub runs: usize,
    /// Steps per episode (an episode also ends at a terminal state).
    pub steps: usize,
    /// Episode `i` draws the world from a stream seeded by `(seed, i)` and the controller
    /// from another, so results do not depend on the order of the runs.
    pub seed: u64,
}

impl Default for SimulationParams {
    fn default() -> Self {
        SimulationParams {
            runs: 1000,
            steps: 100,
            seed: 1,
        }
    }
}

/// The mean discounted return of a set of episodes and its 95% confidence interval.
#[derive(Clone, Debug, PartialEq)]
pub struct MonteCarloEstimate {
    /// Mean of the discounted returns `Σ_t γ^t r_t`.
    pub mean: f64,
    /// Half-width of the 95% confidence interval of the mean, `1.96 s / √n` (normal
    /// approximation; `s` is the sample standard deviation).
    pub ci95: f64,
    /// The sample standard deviation.
    pub std_dev: f64,
    /// Episodes.
    pub runs: usize,
    /// Steps per episode.
    pub steps: usize,
    /// Every episode's return, in run order.
    pub returns: Vec<f64>,
}

impl MonteCarloEstimate {
    /// Summary statistics of `returns`.
    pub fn from_returns(returns: Vec<f64>, steps: usize) -> Self {
        let n = returns.len();
        let mean = if n == 0 {
            0.0
        } else {
            returns.iter().sum::<f64>() / n as f64
        };
        let var = if n < 2 {
            0.0
        } else {
            returns.iter().map(|r| (r - mean).powi(2)).sum::<f64>() / (n - 1) as f64
        };
        let std_dev = var.sqrt();
        let ci95 = if n == 0 {
            0.0
        } else {
            1.96 * std_dev / (n as f64).sqrt()
        };
        MonteCarloEstimate {
            mean,
            ci95,
            std_dev,
            runs: n,
            steps,
            returns,
        }
    }

    /// Whether `x` lies in `[mean − ci95, mean + ci95]`.
    pub fn contains(&self, x: f64) -> bool {
        (x - self.mean).abs() <= self.ci95
    }
}

/// Mixes a seed with a run index and a stream number (SplitMix64 finaliser).
pub(crate) fn stream_seed(seed: u64, run: u64, stream: u64) -> u64 {
    let mut z =
        seed ^ run.wrapping_mul(0x9e37_79b9_7f4a_7c15) ^ stream.wrapping_mul(0xd1b5_4a32_d192_ed03);
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// Draws an index from a sparse row.
#[inline]
pub(crate) fn sample_row<R: Rng + ?Sized>(idx: &[u32], val: &[f64], rng: &mut R) -> Option<usize> {
    if idx.is_empty() {
        return None;
    }
    let mut u: f64 = rng.random();
    for (&j, &p) in idx.iter().zip(val) {
        if u < p {
            return Some(j as usize);
        }
        u -= p;
    }
    Some(*idx.last().unwrap() as usize)
}

/// One episode: the state starts from the initial belief; each step the controller acts,
/// earns `R(s, a)`, the state moves by `T` and an observation is drawn from `O`. Returns
/// the discounted return.
pub fn run_episode<C: Controller, R1: Rng + ?Sized, R2: Rng + ?Sized>(
    pomdp: &Pomdp,
    controller: &mut C,
    steps: usize,
    world: &mut R1,
    own: &mut R2,
) -> f64 {
    controller.reset(pomdp);
    let mut s = pomdp.initial_belief().sample_state(world);
    let gamma = pomdp.discount();
    let mut discount = 1.0;
    let mut total = 0.0;
    for _ in 0..steps {
        let a = controller.act(pomdp, own);
        total += discount * pomdp.reward(s, a);
        discount *= gamma;
        let (idx, val) = pomdp.transition_table(a).row(s);
        let Some(next) = sample_row(idx, val, world) else {
            break;
        };
        let (oidx, oval) = pomdp.observation_table(a).row(next);
        let Some(o) = sample_row(oidx, oval, world) else {
            break;
        };
        controller.observe(pomdp, a, o);
        s = next;
    }
    total
}

/// Monte Carlo evaluation of a controller: `runs` episodes of `steps` steps.
///
/// # Guarantees
/// Reproducible: the same seed gives the same returns. The mean is an unbiased estimate
/// of the `steps`-step discounted value at the initial belief; the interval is the
/// normal-approximation 95% interval.
///
/// # Complexity
/// `runs × steps` steps of the world plus the controller's own cost.
pub fn simulate<C: Controller>(
    pomdp: &Pomdp,
    controller: &mut C,
    params: &SimulationParams,
) -> MonteCarloEstimate {
    let mut returns = Vec::with_capacity(params.runs);
    for run in 0..params.runs as u64 {
        let mut world = seeded_rng(stream_seed(params.seed, run, 0));
        let mut own = seeded_rng(stream_seed(params.seed, run, 1));
        returns.push(run_episode(
            pomdp,
            controller,
            params.steps,
            &mut world,
            &mut own,
        ));
    }
    MonteCarloEstimate::from_returns(returns, params.steps)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pomdp::AlphaVector;
    use crate::pomdp::examples::tiger;

    #[test]
    fn always_listening_earns_its_exact_value() {
        let p = tiger();
        let listen = AlphaPolicy::new(vec![AlphaVector {
            action: 0,
            values: vec![-20.0, -20.0],
        }]);
        let mut c = AlphaController::new(&p, &listen);
        let est = simulate(
            &p,
            &mut c,
            &SimulationParams {
                runs: 20,
                steps: 50,
                seed: 4,
            },
        );
        let want = -(1.0 - 0.95f64.powi(50)) / 0.05;
        assert!((est.mean - want).abs() < 1e-9);
        assert!(est.ci95 < 1e-9);
        let again = simulate(
            &p,
            &mut c,
            &SimulationParams {
                runs: 20,
                steps: 50,
                seed: 4,
            },
        );
        assert_eq!(est, again);
    }

    #[test]
    fn confidence_interval_of_a_known_sample() {
        let e = MonteCarloEstimate::from_returns(vec![1.0, 2.0, 3.0, 4.0], 10);
        assert_eq!(e.mean, 2.5);
        let sd = (5.0f64 / 3.0).sqrt();
        assert!((e.ci95 - 1.96 * sd / 2.0).abs() < 1e-12);
        assert!(e.contains(3.5) && !e.contains(4.5));
    }
}
