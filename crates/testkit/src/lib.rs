//! Test support shared by piano's crates: used only as a dev-dependency, never by a
//! library's own code (the tidy test checks both).
//!
//! Two kinds of test recur across the workspace, and each used to be written again in
//! every crate that needed it:
//!
//! * the readers' never-panic property tests, which take a fixture file and damage it at
//!   random — [`mutate`] holds the two damage models (single-byte edits that keep the text
//!   JSON-like, and token edits that insert, replace, delete or duplicate pieces);
//! * the parallel parts' "same answer on any number of threads" tests, which run one
//!   seeded computation on pools of 1, 2, 3 and 8 threads and compare everything it
//!   reports — [`threads`].
//!
//! Keeping them here means a fix to a damage model or to the thread-count rule reaches
//! every test at once, and the proptest strategies stay identical wherever they are used
//! (so recorded regression seeds keep replaying the same inputs).
//!
//! # Example
//! ```
//! use piano_testkit::mutate::mutate_text;
//! use piano_testkit::threads::same_on_any_threads;
//!
//! // Byte edits: (position modulo the length, selector byte).
//! let damaged = mutate_text("{\"a\": [1, 2]}", &[(3, 1), (100, 3)]);
//! assert!(damaged.len() < 13);
//!
//! // A seeded computation that must not depend on the pool's size.
//! same_on_any_threads("sum of squares", &[1, 2], |seed| {
//!     (0..1_000u64).map(|i| (i ^ seed) * (i ^ seed)).sum::<u64>()
//! });
//! ```

pub mod mutate;
pub mod threads;
