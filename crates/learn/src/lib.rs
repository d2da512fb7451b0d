//! # piano-learn — learning where to sample from solved problems
//!
//! A sampling-based planner draws its states uniformly; biasing the draws towards where
//! solutions of similar problems passed makes planning need fewer collision checks, and
//! mixing the bias with uniform draws keeps probabilistic completeness. This crate has
//! the two phases:
//!
//! * **training** ([`collect()`]): solve training problems with RRT-Connect (seeded),
//!   shortcut each path, keep its *critical configurations* (states near obstacles or
//!   in passages), and store them with the problem's workspace description in an
//!   [`ExperienceDb`] — a versioned JSON file (docs/learn-format.md);
//! * **inference** ([`sampler`]): a [`MixtureSampler`] behind piano-sampling's
//!   [`Sampler`](piano_sampling::sampler::Sampler) hook, so that every planner can use
//!   it. With probability λ (default 0.5) it draws from a Gaussian mixture around
//!   retrieved configurations, otherwise uniformly. The configurations are retrieved
//!   by local primitives ([`sampler::local_centres`], SPARK/FLAME's pairs of nearby
//!   obstacles) or as the most similar whole path ([`sampler::experience_centres`],
//!   Lightning's experience retrieval in mixture form).
//!
//! [`eval`] runs uniform and learned sampling side by side on the same tasks and seeds.
//! [`plane`] is a small family of planar narrow-passage problems for the tests and the
//! course page; [`arm`] turns piano-arm's MotionBenchMaker problems into [`Task`]s.
//!
//! ## The key decision: one distribution for both retrieval schemes
//! Both schemes retrieve *configurations*, and both sample a Gaussian mixture around
//! them with probability λ. Keeping that one distribution means the completeness
//! argument (its density is at least (1 − λ) × uniform everywhere) is made once, the
//! samplers work with every planner that takes a sampler, and an evaluation compares
//! *what is retrieved*, not two unrelated planner designs. The price: Lightning's
//! separate repair planner racing a from-scratch planner is replaced by one RRT-Connect
//! whose samples follow the old path with probability λ.
//!
//! ## Example
//! ```
//! use piano_learn::{collect, plane, CollectParams, ExperienceDb, MixtureSampler};
//! use piano_learn::sampler::local_centres;
//! use piano_cspace::seeded_rng;
//! use piano_sampling::{Planner, RrtConnect, Termination};
//!
//! // Train on 10 passage problems, then plan a new one with the learned sampler.
//! let train = plane::generate(1, 10);
//! let tasks: Vec<_> = train.problems.iter().map(|p| plane::task(p, "train")).collect();
//! let mut db = ExperienceDb::new("point2d", 2, plane::PARAMS);
//! collect(&mut db, &tasks, &CollectParams { iterations: 20_000, ..Default::default() });
//! assert!(db.critical_count() > 0);
//!
//! let test = plane::generate(2, 1);
//! let task = plane::task(&test.problems[0], "test");
//! let sampler = MixtureSampler {
//!     centres: local_centres::<2>(&db, &task.workspace),
//!     sigma: db.params.sigma,
//!     bias: 0.5,
//!     valid_only: false,
//!     label: "local",
//! };
//! let mut planner = RrtConnect::with_parts(
//!     Default::default(),
//!     Box::new(sampler),
//!     piano_sampling::nn::default_nearest,
//! );
//! let outcome = planner.solve(&task.planning_problem(), &mut Termination::iterations(20_000), &mut seeded_rng(1));
//! assert!(outcome.status.is_exact());
//! ```
//!
//! # References
//! C. Chamzas, Z. Kingston, C. Quintero-Peña, A. Shrivastava, L. E. Kavraki, "Learning
//! sampling distributions using local 3D workspace decompositions for motion planning
//! in high dimensions", ICRA 2021 (SPARK, FLAME). D. Berenson, P. Abbeel, K. Goldberg,
//! "A robot path planning framework that learns from experience", ICRA 2012
//! (Lightning). B. Ichter, J. Harrison, M. Pavone, "Learning sampling distributions for
//! robot motion planning", ICRA 2018.

pub mod arm;
pub mod collect;
pub mod db;
mod error;
pub mod eval;
pub mod lightning;
pub mod plane;
pub mod sampler;
pub mod task;
pub mod workspace;

pub use collect::{CollectParams, Collected, collect};
pub use db::{Critical, DbParams, Experience, ExperienceDb};
pub use error::LearnError;
pub use sampler::{DEFAULT_BIAS, MixtureSampler};
pub use task::Task;
pub use workspace::WorkspaceBox;
