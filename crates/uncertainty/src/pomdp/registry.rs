//! The POMDP solvers by name, with one set of settings checked the same way for every
//! caller (the `piano pomdp` command, the benchmark runner, a user's program).
//!
//! ```
//! use piano_uncertainty::Budget;
//! use piano_uncertainty::pomdp::registry::{SolverSettings, solve_by_name};
//! use piano_uncertainty::pomdp::examples::tiger;
//! let p = tiger();
//! let settings = SolverSettings { budget: Budget::iterations(200), ..SolverSettings::default() };
//! let s = solve_by_name("sarsop", &p, &settings).unwrap();
//! assert!(s.lower_bound.unwrap() <= s.upper_bound.unwrap());
//! let e = solve_by_name("sarsp", &p, &settings).unwrap_err().to_string();
//! assert!(e.contains("unknown POMDP solver `sarsp`"), "{e}");
//! ```

use crate::Budget;
use crate::error::{Result, UncertaintyError};
use crate::pomdp::{
    BoundParams, PbviParams, PerseusParams, Pomdp, PomdpSolution, Rollout, SarsopParams, blind,
    fib, pbvi, perseus, qmdp, sarsop,
};

/// Whether a solver computes a policy ahead of time or plans while acting.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SolverKind {
    /// Returns an α-vector policy ([`solve_by_name`]).
    Offline,
    /// Plans at each step while acting ([`crate::pomdp::Pomcp`]); no policy to return.
    Online,
}

/// One solver of [`SOLVERS`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SolverInfo {
    /// piano's name (lower case).
    pub name: &'static str,
    /// Other names accepted for it.
    pub aliases: &'static [&'static str],
    /// Offline or online.
    pub kind: SolverKind,
    /// Which [`SolverSettings`] fields it reads, and what it computes.
    pub doc: &'static str,
}

/// Every POMDP solver of this crate.
pub const SOLVERS: &[SolverInfo] = &[
    SolverInfo {
        name: "qmdp",
        aliases: &[],
        kind: SolverKind::Offline,
        doc: "QMDP upper bound; sweeps capped by budget.max_iterations (default 100 000)",
    },
    SolverInfo {
        name: "fib",
        aliases: &[],
        kind: SolverKind::Offline,
        doc: "fast informed bound (upper); sweeps capped like qmdp",
    },
    SolverInfo {
        name: "blind",
        aliases: &[],
        kind: SolverKind::Offline,
        doc: "blind-policy lower bound; sweeps capped like qmdp",
    },
    SolverInfo {
        name: "pbvi",
        aliases: &[],
        kind: SolverKind::Offline,
        doc: "point-based value iteration (lower); budget in expansions and seconds, seed",
    },
    SolverInfo {
        name: "perseus",
        aliases: &[],
        kind: SolverKind::Offline,
        doc: "Perseus randomised point-based backups (lower); budget in stages and seconds, seed",
    },
    SolverInfo {
        name: "sarsop",
        aliases: &["hsvi"],
        kind: SolverKind::Offline,
        doc: "SARSOP-style bounded solver (both bounds); budget in trials and seconds, target_gap",
    },
    SolverInfo {
        name: "pomcp",
        aliases: &[],
        kind: SolverKind::Online,
        doc: "POMCP online tree search; see Pomcp and rollout_by_name",
    },
];

/// The solver named `name` (piano's name or an alias, any case).
pub fn find_solver(name: &str) -> Option<&'static SolverInfo> {
    let name = name.trim();
    SOLVERS.iter().find(|s| {
        s.name.eq_ignore_ascii_case(name) || s.aliases.iter().any(|a| a.eq_ignore_ascii_case(name))
    })
}

fn known_solvers() -> String {
    SOLVERS
        .iter()
        .map(|s| s.name)
        .collect::<Vec<_>>()
        .join(", ")
}

/// What the offline solvers of [`SOLVERS`] are given; each reads the fields its
/// [`SolverInfo::doc`] names.
#[derive(Clone, Copy, Debug)]
pub struct SolverSettings {
    /// Time limit, iteration cap (in the solver's own unit) and clock. The bound solvers
    /// (qmdp, fib, blind) read only the cap, as a sweep limit (100 000 without one).
    pub budget: Budget,
    /// sarsop: stop when the gap at the initial belief is at most this (finite, ≥ 0).
    pub target_gap: f64,
    /// pbvi, perseus: the seed of their belief sampling.
    pub seed: u64,
}

impl Default for SolverSettings {
    /// A 10-second limit, SARSOP's default target gap 10⁻³, seed 1.
    fn default() -> Self {
        SolverSettings {
            budget: Budget::seconds(10.0),
            target_gap: SarsopParams::default().target_gap,
            seed: 1,
        }
    }
}

fn bad(
    solver: &str,
    parameter: &'static str,
    value: impl ToString,
    expected: &'static str,
) -> UncertaintyError {
    UncertaintyError::BadParameter {
        solver: solver.to_string(),
        parameter,
        value: value.to_string(),
        expected,
    }
}

impl SolverSettings {
    /// Checks the settings for `solver`.
    ///
    /// # Errors
    /// [`UncertaintyError::BadParameter`] naming the field and its allowed range: a time
    /// limit that is not a finite number above 0, an iteration cap of 0, or a target gap
    /// that is negative or not finite.
    pub fn check(&self, solver: &str) -> Result<()> {
        if let Some(t) = self.budget.time_limit_s
            && !(t.is_finite() && t > 0.0)
        {
            return Err(bad(
                solver,
                "time_limit_s",
                t,
                "a finite number of seconds above 0",
            ));
        }
        if self.budget.max_iterations == Some(0) {
            return Err(bad(
                solver,
                "max_iterations",
                0,
                "a whole number at least 1",
            ));
        }
        if !(self.target_gap.is_finite() && self.target_gap >= 0.0) {
            return Err(bad(
                solver,
                "target_gap",
                self.target_gap,
                "a finite number at least 0",
            ));
        }
        Ok(())
    }
}

/// Solves `pomdp` with the offline solver `name` (see [`SOLVERS`]).
///
/// # Errors
/// [`UncertaintyError::UnknownSolver`] (listing the known ones),
/// [`UncertaintyError::OnlineSolver`] for `pomcp`, [`UncertaintyError::BadParameter`]
/// from [`SolverSettings::check`], or the solver's own error.
pub fn solve_by_name(
    name: &str,
    pomdp: &Pomdp,
    settings: &SolverSettings,
) -> Result<PomdpSolution> {
    let info = find_solver(name).ok_or_else(|| UncertaintyError::UnknownSolver {
        name: name.to_string(),
        known: known_solvers(),
    })?;
    if info.kind == SolverKind::Online {
        return Err(UncertaintyError::OnlineSolver(info.name.to_string()));
    }
    settings.check(info.name)?;
    let budget = settings.budget;
    let bound = BoundParams {
        max_iterations: budget.max_iterations.unwrap_or(100_000),
        ..BoundParams::default()
    };
    let mut rng = piano_cspace::seeded_rng(settings.seed);
    match info.name {
        "qmdp" => qmdp(pomdp, &bound),
        "fib" => fib(pomdp, &bound),
        "blind" => blind(pomdp, &bound),
        "pbvi" => pbvi(
            pomdp,
            &PbviParams {
                budget,
                ..PbviParams::default()
            },
            &mut rng,
        ),
        "perseus" => perseus(
            pomdp,
            &PerseusParams {
                budget,
                ..PerseusParams::default()
            },
            &mut rng,
        ),
        "sarsop" => sarsop(
            pomdp,
            &SarsopParams {
                budget,
                target_gap: settings.target_gap,
                ..SarsopParams::default()
            },
        )
        .map(|(s, _)| s),
        other => unreachable!("solver {other} is in SOLVERS but has no arm here"),
    }
}

/// The names [`rollout_by_name`] accepts.
pub const ROLLOUTS: &[&str] = &["mdp", "blind", "uniform"];

/// POMCP's leaf evaluation by name: `mdp`, `blind` or `uniform` (any case).
///
/// # Errors
/// [`UncertaintyError::BadParameter`] for another name, listing the known ones.
pub fn rollout_by_name(name: &str) -> Result<Rollout> {
    match name.trim().to_ascii_lowercase().as_str() {
        "mdp" => Ok(Rollout::Mdp),
        "blind" => Ok(Rollout::Blind),
        "uniform" => Ok(Rollout::Uniform),
        _ => Err(bad("pomcp", "rollout", name, "one of mdp, blind, uniform")),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pomdp::examples::tiger;

    #[test]
    fn every_offline_solver_runs_by_name_and_bad_settings_are_named() {
        let p = tiger();
        let settings = SolverSettings {
            budget: Budget::iterations(20),
            ..SolverSettings::default()
        };
        for info in SOLVERS {
            let r = solve_by_name(info.name, &p, &settings);
            match info.kind {
                SolverKind::Offline => {
                    let s = r.unwrap_or_else(|e| panic!("{}: {e}", info.name));
                    assert!(
                        s.lower_bound.is_some() || s.upper_bound.is_some(),
                        "{}",
                        info.name
                    );
                }
                SolverKind::Online => assert!(matches!(r, Err(UncertaintyError::OnlineSolver(_)))),
            }
        }
        assert_eq!(find_solver("HSVI").unwrap().name, "sarsop");
        let e = solve_by_name("nope", &p, &settings)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("known: qmdp, fib, blind, pbvi, perseus, sarsop, pomcp"),
            "{e}"
        );
        let e = solve_by_name(
            "sarsop",
            &p,
            &SolverSettings {
                target_gap: -1.0,
                ..settings
            },
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("target_gap") && e.contains("at least 0"), "{e}");
        let e = solve_by_name(
            "pbvi",
            &p,
            &SolverSettings {
                budget: Budget::seconds(f64::NAN),
                ..settings
            },
        )
        .unwrap_err()
        .to_string();
        assert!(e.contains("time_limit_s"), "{e}");
        assert_eq!(rollout_by_name("Blind").unwrap(), Rollout::Blind);
        assert!(rollout_by_name("greedy").is_err());
    }
}
