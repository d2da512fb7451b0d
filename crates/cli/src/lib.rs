//! # piano-cli (library part) — the glue between files, planners and pictures
//!
//! The `piano` binary's subcommands and the benchmark runner share this code: the
//! registry of planners by name ([`planners`]), the pictures of scenes, trees and paths
//! ([`draw`]). Only this crate and `xtask` write files; the library crates it glues do
//! no output IO.

pub mod animate;
pub mod choices;
pub mod draw;
pub mod planners;
pub mod progress;
pub mod serve;
