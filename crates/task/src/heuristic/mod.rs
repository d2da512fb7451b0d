//! Heuristics: estimates of the cost from a state to the goal.
//!
//! | heuristic | admissible | idea |
//! |---|---|---|
//! | [`Blind`] | yes | 0 in goal states, else the cheapest operator cost |
//! | [`Relaxed`] with [`RelaxedKind::Max`] (h_max) | yes | delete relaxation, cost of the costliest goal |
//! | [`Relaxed`] with [`RelaxedKind::Add`] (h_add) | no | delete relaxation, sum of the goals' costs |
//! | [`Relaxed`] with [`RelaxedKind::Ff`] (h_FF) | no | cost of a relaxed plan from h_add's best supporters; helpful actions |
//! | [`LmCut`] | yes | sum of disjoint action landmarks found by cuts in the justification graph |
//!
//! All of them ignore negative preconditions and negative goals (a further relaxation, so
//! the admissible ones stay admissible).

mod lmcut;
mod relaxed;

pub use lmcut::LmCut;
pub use relaxed::{Relaxed, RelaxedKind};

use crate::task::Task;

/// A state evaluator for search.
pub trait Heuristic {
    /// The estimate for state `s`, or `None` when `s` is a recognised dead end (the goal is
    /// unreachable even in the relaxation).
    fn evaluate(&mut self, s: &[u64]) -> Option<u64>;

    /// The preferred operators (helpful actions) of the state last evaluated, if this
    /// heuristic computes them; sorted.
    fn preferred(&self) -> &[u32] {
        &[]
    }

    /// A short name, e.g. `hff`.
    fn name(&self) -> &'static str;
}

/// The blind heuristic: 0 in goal states, the cheapest operator cost elsewhere.
#[derive(Clone, Debug)]
pub struct Blind<'t> {
    task: &'t Task,
    min_cost: u64,
}

impl<'t> Blind<'t> {
    /// The blind heuristic of `task`.
    pub fn new(task: &'t Task) -> Self {
        Blind {
            task,
            min_cost: task.operators.iter().map(|o| o.cost).min().unwrap_or(0),
        }
    }
}

impl Heuristic for Blind<'_> {
    fn evaluate(&mut self, s: &[u64]) -> Option<u64> {
        Some(if self.task.is_goal(s) {
            0
        } else {
            self.min_cost
        })
    }

    fn name(&self) -> &'static str {
        "blind"
    }
}

/// The heuristics by name, as the CLI and the benchmarks spell them.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum HeuristicKind {
    /// [`Blind`].
    Blind,
    /// h_max.
    Hmax,
    /// h_add.
    Hadd,
    /// h_FF.
    Hff,
    /// LM-cut.
    LmCut,
}

impl HeuristicKind {
    /// Parses `blind`, `hmax`, `hadd`, `hff`, `lmcut`.
    pub fn parse(s: &str) -> Option<Self> {
        Some(match s {
            "blind" => HeuristicKind::Blind,
            "hmax" => HeuristicKind::Hmax,
            "hadd" => HeuristicKind::Hadd,
            "hff" => HeuristicKind::Hff,
            "lmcut" => HeuristicKind::LmCut,
            _ => return None,
        })
    }

    /// The name [`HeuristicKind::parse`] reads.
    pub fn name(self) -> &'static str {
        match self {
            HeuristicKind::Blind => "blind",
            HeuristicKind::Hmax => "hmax",
            HeuristicKind::Hadd => "hadd",
            HeuristicKind::Hff => "hff",
            HeuristicKind::LmCut => "lmcut",
        }
    }

    /// Is the heuristic admissible (so A* with it returns optimal plans)?
    pub fn admissible(self) -> bool {
        matches!(
            self,
            HeuristicKind::Blind | HeuristicKind::Hmax | HeuristicKind::LmCut
        )
    }

    /// Builds the heuristic for `task`.
    pub fn build<'t>(self, task: &'t Task) -> Box<dyn Heuristic + 't> {
        match self {
            HeuristicKind::Blind => Box::new(Blind::new(task)),
            HeuristicKind::Hmax => Box::new(Relaxed::new(task, RelaxedKind::Max)),
            HeuristicKind::Hadd => Box::new(Relaxed::new(task, RelaxedKind::Add)),
            HeuristicKind::Hff => Box::new(Relaxed::new(task, RelaxedKind::Ff)),
            HeuristicKind::LmCut => Box::new(LmCut::new(task)),
        }
    }
}
