//! # piano-exercises — the course exercises, compiled and tested
//!
//! Each page in `docs/modules/` comes with exercises: a Rust file with a marked gap
//! (`todo!()`) and tests in the same file, plus a reference solution of the same name
//! under `solutions/`. This crate includes every one of them as a module
//! `m<NN>_<name>`: the reference solutions by default (so `cargo test` proves they pass),
//! the unsolved exercises with `--features unsolved`.
//!
//! To work on an exercise, edit the file under `docs/modules/NN_topic/exercises/` and run
//! its tests, for example
//!
//! ```text
//! cargo test -p piano-exercises --features unsolved -- m01_wrap_angle
//! ```
//!
//! `cargo xtask exercises` checks the whole set the rustlings way: every reference
//! solution passes its tests, every unsolved exercise fails them, and each exercise's
//! tests are identical to its solution's.

include!(concat!(env!("OUT_DIR"), "/exercises.rs"));
