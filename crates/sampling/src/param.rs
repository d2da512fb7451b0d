//! The registry design every planner crate of piano shares: planners described by name
//! ([`PlannerInfo`]: piano's name, OMPL's spelling, aliases, a line of text, parameters),
//! parameters by OMPL's names with typed ranges ([`ParamDef`], [`ParamRange`]), values
//! read into typed [`ParamValue`]s ([`Params`]), and one error type, [`ParamError`], that
//! names the planner, the parameter, the value given and the allowed range.
//!
//! This crate's [`registry`](crate::registry), piano-optimal's and piano-kinodynamic's
//! are tables of [`PlannerInfo`] plus one `make_planner` each; a user can describe their
//! own planner the same way and get the same checks and messages.
//!
//! ```
//! use piano_sampling::param::{ParamDef, ParamRange, PlannerInfo, find_planner};
//! const MINE: &[PlannerInfo] = &[PlannerInfo {
//!     name: "my-rrt",
//!     ompl: "myrrt",
//!     aliases: &[],
//!     doc: "my own RRT",
//!     params: &[ParamDef::new("range", ParamRange::Positive, "the step")],
//!     uses_valid_sampler: false,
//! }];
//! let info = find_planner(MINE, "My_RRT").unwrap();
//! let params = info.read(&[("range".into(), "0.5".into())]).unwrap();
//! assert_eq!(params.real("range"), Some(0.5));
//! let e = info.read(&[("range".into(), "-1".into())]).unwrap_err();
//! assert_eq!(e.to_string(), "planner my-rrt: parameter range must be a positive number, got \"-1\"");
//! ```

use piano_cspace::Real;
use piano_cspace::text::{Num, quoted};
use std::fmt;

/// What values a parameter takes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ParamRange {
    /// Any finite number.
    Number,
    /// A finite number `> 0` (lengths, radii, factors).
    Positive,
    /// A number from `low` (excluded when `low_open`) to `high` (included; `high` may be
    /// infinite, and then every finite number above `low` is allowed).
    Interval {
        /// The lower end.
        low: Real,
        /// Whether `low` itself is excluded.
        low_open: bool,
        /// The upper end, included (or `Real::INFINITY`).
        high: Real,
    },
    /// A whole number from `min` to `max`, both included.
    Whole {
        /// The smallest allowed value.
        min: u64,
        /// The largest allowed value.
        max: u64,
    },
    /// A flag: `0`/`1`, `false`/`true`, `no`/`yes`, `off`/`on`.
    Flag,
    /// One of these words.
    Choice(&'static [&'static str]),
    /// Accepted for OMPL.app compatibility and ignored (its effect is built in).
    Ignored,
}

/// A probability: a number in `[0, 1]`.
pub const PROBABILITY: ParamRange = ParamRange::Interval {
    low: 0.0,
    low_open: false,
    high: 1.0,
};

/// A count: a whole number from 1 to `u32::MAX`.
pub const COUNT: ParamRange = ParamRange::Whole {
    min: 1,
    max: u32::MAX as u64,
};

impl fmt::Display for ParamRange {
    /// The range in words, as error messages state it ("a number in [0, 1]").
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            ParamRange::Number => f.write_str("a number"),
            ParamRange::Positive => f.write_str("a positive number"),
            ParamRange::Interval {
                low,
                low_open,
                high,
            } => match (low_open, high.is_finite()) {
                (false, true) => write!(f, "a number in [{}, {}]", Num(low), Num(high)),
                (true, true) => write!(f, "a number in ({}, {}]", Num(low), Num(high)),
                (false, false) => write!(f, "a number at least {}", Num(low)),
                (true, false) => write!(f, "a number above {}", Num(low)),
            },
            ParamRange::Whole { min, max } => write!(f, "a whole number from {min} to {max}"),
            ParamRange::Flag => f.write_str("0 or 1 (or true/false)"),
            ParamRange::Choice(words) => write!(f, "one of {}", words.join(", ")),
            ParamRange::Ignored => f.write_str("anything (ignored)"),
        }
    }
}

impl ParamRange {
    /// The range in words (the same as `to_string`).
    pub fn describe(&self) -> String {
        self.to_string()
    }

    /// `value` read and checked against this range; `None` when it is outside.
    pub fn parse(&self, value: &str) -> Option<ParamValue> {
        let v = value.trim();
        let number = || v.parse::<Real>().ok().filter(|x| x.is_finite());
        match *self {
            ParamRange::Number => number().map(ParamValue::Real),
            ParamRange::Positive => number().filter(|&x| x > 0.0).map(ParamValue::Real),
            ParamRange::Interval {
                low,
                low_open,
                high,
            } => number()
                .filter(|&x| (if low_open { x > low } else { x >= low }) && x <= high)
                .map(ParamValue::Real),
            ParamRange::Whole { min, max } => v
                .parse::<u64>()
                .ok()
                .filter(|n| (min..=max).contains(n))
                .map(ParamValue::Whole),
            ParamRange::Flag => match v.to_ascii_lowercase().as_str() {
                "1" | "true" | "yes" | "on" => Some(ParamValue::Flag(true)),
                "0" | "false" | "no" | "off" => Some(ParamValue::Flag(false)),
                _ => None,
            },
            ParamRange::Choice(words) => {
                words.iter().find(|w| **w == v).map(|w| ParamValue::Word(w))
            }
            ParamRange::Ignored => Some(ParamValue::Ignored),
        }
    }
}

/// A parameter's value, checked against its range.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ParamValue {
    /// A number ([`ParamRange::Number`], [`ParamRange::Positive`], [`ParamRange::Interval`]).
    Real(Real),
    /// A whole number ([`ParamRange::Whole`]).
    Whole(u64),
    /// A flag ([`ParamRange::Flag`]).
    Flag(bool),
    /// One of the words of a [`ParamRange::Choice`].
    Word(&'static str),
    /// A value of an [`ParamRange::Ignored`] parameter.
    Ignored,
}

/// One parameter of a planner: OMPL's name, other accepted names, its range, what it does.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ParamDef {
    /// The name (OMPL's).
    pub name: &'static str,
    /// Other names accepted for it (`objective.threshold` for `cost_threshold`).
    pub aliases: &'static [&'static str],
    /// The allowed values.
    pub range: ParamRange,
    /// What it does and its default.
    pub doc: &'static str,
}

impl ParamDef {
    /// A parameter without aliases.
    pub const fn new(name: &'static str, range: ParamRange, doc: &'static str) -> Self {
        Self {
            name,
            aliases: &[],
            range,
            doc,
        }
    }

    /// The same parameter, also accepted under these names.
    pub const fn with_aliases(self, aliases: &'static [&'static str]) -> Self {
        Self { aliases, ..self }
    }

    /// Whether `key` names this parameter.
    pub fn is_named(&self, key: &str) -> bool {
        let key = key.trim();
        self.name == key || self.aliases.contains(&key)
    }
}

/// A planner of a registry: its names, a line of text and its parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PlannerInfo {
    /// piano's name (`rrt-connect`), the canonical one.
    pub name: &'static str,
    /// OMPL's spelling as OMPL.app's cfg files and the OMPL harness write it, lower case
    /// (`rrtconnect`, `fmt`).
    pub ompl: &'static str,
    /// Further accepted spellings (compared after [`normalise`]).
    pub aliases: &'static [&'static str],
    /// What it is, in a line.
    pub doc: &'static str,
    /// Its parameters.
    pub params: &'static [ParamDef],
    /// Whether it draws states through a valid-state sampler, so that a sampler given
    /// to its registry's `make_planner` has an effect.
    pub uses_valid_sampler: bool,
}

/// A planner name as registries compare it: lower case, `-`, `_` and spaces dropped,
/// `*` spelt `star` (`RRT_Connect` → `rrtconnect`, `RRT*` → `rrtstar`).
pub fn normalise(name: &str) -> String {
    name.trim()
        .to_ascii_lowercase()
        .replace(['-', '_', ' '], "")
        .replace('*', "star")
}

/// The planner of `planners` that `name` names (piano's name or an alias, in any
/// spelling [`normalise`] equates).
pub fn find_planner(planners: &'static [PlannerInfo], name: &str) -> Option<&'static PlannerInfo> {
    let n = normalise(name);
    planners
        .iter()
        .find(|p| normalise(p.name) == n || p.aliases.iter().any(|a| normalise(a) == n))
}

impl PlannerInfo {
    /// The parameter named `key` (its name or an alias).
    pub fn param(&self, key: &str) -> Option<&'static ParamDef> {
        self.params.iter().find(|d| d.is_named(key))
    }

    /// The parameter names, as error messages list them.
    pub fn param_names(&self) -> Vec<&'static str> {
        self.params.iter().map(|d| d.name).collect()
    }

    /// Reads `(key, value)` pairs: every key must name a parameter and every value lie in
    /// its range; a later pair for the same parameter overrides an earlier one.
    ///
    /// # Errors
    /// [`ParamError::UnknownParameter`] or [`ParamError::BadValue`] for the first pair
    /// that is wrong.
    pub fn read(&self, pairs: &[(String, String)]) -> Result<Params, ParamError> {
        let mut values = Vec::with_capacity(pairs.len());
        for (key, value) in pairs {
            let Some(def) = self.param(key) else {
                return Err(ParamError::UnknownParameter {
                    planner: self.name,
                    key: quoted(key.trim()),
                    known: self.param_names(),
                });
            };
            let Some(v) = def.range.parse(value) else {
                return Err(ParamError::BadValue {
                    planner: self.name,
                    key: def.name,
                    value: quoted(value.trim()),
                    range: def.range,
                });
            };
            values.push((def.name, v));
        }
        Ok(Params {
            planner: self.name,
            values,
        })
    }

    /// The error for a sampler given to this planner when it draws its own samples
    /// (`None` when it uses one). `applies_to` names the planners that use samplers.
    pub fn refuse_sampler(&self, applies_to: &[&'static str]) -> Option<ParamError> {
        (!self.uses_valid_sampler).then(|| ParamError::SamplerIgnored {
            planner: self.name,
            applies_to: applies_to.to_vec(),
        })
    }
}

/// The names of the planners of `planners` that use a valid-state sampler.
pub fn sampler_planners(planners: &[PlannerInfo]) -> Vec<&'static str> {
    planners
        .iter()
        .filter(|p| p.uses_valid_sampler)
        .map(|p| p.name)
        .collect()
}

/// The error for a name that no planner of `planners` has.
pub fn unknown_planner(family: &'static str, planners: &[PlannerInfo], name: &str) -> ParamError {
    ParamError::UnknownPlanner {
        family,
        name: quoted(name),
        known: planners.iter().map(|p| p.name).collect(),
    }
}

/// The parameter values of one planner, read and checked by [`PlannerInfo::read`].
#[derive(Clone, Debug, PartialEq)]
pub struct Params {
    planner: &'static str,
    values: Vec<(&'static str, ParamValue)>,
}

impl Params {
    /// The planner these values are for.
    pub fn planner(&self) -> &'static str {
        self.planner
    }

    /// The values in the order given, by OMPL name.
    pub fn values(&self) -> &[(&'static str, ParamValue)] {
        &self.values
    }

    /// The value last given for `name`.
    pub fn get(&self, name: &str) -> Option<ParamValue> {
        self.values
            .iter()
            .rev()
            .find(|(n, _)| *n == name)
            .map(|(_, v)| *v)
    }

    /// The number last given for `name` (`None` if none was, or it is not a number).
    pub fn real(&self, name: &str) -> Option<Real> {
        match self.get(name)? {
            ParamValue::Real(x) => Some(x),
            _ => None,
        }
    }

    /// The whole number last given for `name`.
    pub fn whole(&self, name: &str) -> Option<u64> {
        match self.get(name)? {
            ParamValue::Whole(n) => Some(n),
            _ => None,
        }
    }

    /// The whole number last given for `name`, as a `usize` (saturating on 32-bit
    /// targets).
    pub fn count(&self, name: &str) -> Option<usize> {
        self.whole(name)
            .map(|n| usize::try_from(n).unwrap_or(usize::MAX))
    }

    /// The flag last given for `name`.
    pub fn flag(&self, name: &str) -> Option<bool> {
        match self.get(name)? {
            ParamValue::Flag(b) => Some(b),
            _ => None,
        }
    }

    /// The word last given for `name`.
    pub fn word(&self, name: &str) -> Option<&'static str> {
        match self.get(name)? {
            ParamValue::Word(w) => Some(w),
            _ => None,
        }
    }
}

/// Configuring a planner by name went wrong: the planner, the parameter, the value and
/// the allowed range are named.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ParamError {
    /// No planner of this name.
    #[error("unknown {family} planner {name}; known: {}", known.join(", "))]
    UnknownPlanner {
        /// Which registry (`sampling-based`, `optimal`, `kinodynamic`).
        family: &'static str,
        /// The name asked for (quoted, capped).
        name: String,
        /// The planners known.
        known: Vec<&'static str>,
    },
    /// A planner has no parameter of this name.
    #[error("planner {planner} has no parameter {key}; its parameters are: {}", known.join(", "))]
    UnknownParameter {
        /// The planner.
        planner: &'static str,
        /// The parameter asked for (quoted, capped).
        key: String,
        /// Its parameters.
        known: Vec<&'static str>,
    },
    /// A parameter value that cannot be read or lies outside its range.
    #[error("planner {planner}: parameter {key} must be {range}, got {value}")]
    BadValue {
        /// The planner.
        planner: &'static str,
        /// The parameter (OMPL's name).
        key: &'static str,
        /// The value given (quoted, capped).
        value: String,
        /// The allowed range.
        range: ParamRange,
    },
    /// A sampler was given to a planner that draws its own samples.
    #[error(
        "planner {planner} draws its own samples and would ignore a valid-state sampler; samplers apply to {}",
        applies_to.join(", ")
    )]
    SamplerIgnored {
        /// The planner.
        planner: &'static str,
        /// The planners that use a sampler.
        applies_to: Vec<&'static str>,
    },
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_accept_exactly_their_values() {
        let half_open = ParamRange::Interval {
            low: 0.0,
            low_open: true,
            high: 1.0,
        };
        for (range, ok, bad) in [
            (
                ParamRange::Number,
                &["-3", " 2.5 ", "0"][..],
                &["inf", "NaN", "x"][..],
            ),
            (ParamRange::Positive, &["1e-9", "3"], &["0", "-1", "inf"]),
            (PROBABILITY, &["0", "1", "0.5"], &["-0.1", "1.01", "nan"]),
            (half_open, &["1", "0.1"], &["0", "2"]),
            (
                COUNT,
                &["1", "4294967295"],
                &["0", "4294967296", "2.5", "-3"],
            ),
            (ParamRange::Flag, &["1", "TRUE", "off"], &["2", "maybe"]),
            (ParamRange::Choice(&["a", "b"]), &["a", " b"], &["c", "A"]),
        ] {
            for v in ok {
                assert!(range.parse(v).is_some(), "{range}: {v}");
            }
            for v in bad {
                assert!(range.parse(v).is_none(), "{range}: {v}");
            }
        }
        let at_least = ParamRange::Interval {
            low: 0.0,
            low_open: false,
            high: Real::INFINITY,
        };
        assert_eq!(at_least.parse("0"), Some(ParamValue::Real(0.0)));
        assert_eq!(at_least.parse("inf"), None);
        assert_eq!(at_least.to_string(), "a number at least 0");
        assert_eq!(half_open.to_string(), "a number in (0, 1]");
        assert_eq!(COUNT.to_string(), "a whole number from 1 to 4294967295");
    }

    const PLANNERS: &[PlannerInfo] = &[PlannerInfo {
        name: "rrt-connect",
        ompl: "rrtconnect",
        aliases: &["bi-rrt"],
        doc: "",
        params: &[
            ParamDef::new("range", ParamRange::Positive, ""),
            ParamDef::new("m", COUNT, "").with_aliases(&["tries"]),
        ],
        uses_valid_sampler: false,
    }];

    #[test]
    fn names_aliases_and_the_last_value_win() {
        assert!(find_planner(PLANNERS, "RRT_Connect").is_some());
        assert!(find_planner(PLANNERS, "birrt").is_some());
        assert!(find_planner(PLANNERS, "rrt").is_none());
        let p = find_planner(PLANNERS, "rrtconnect").unwrap();
        let v = p
            .read(&[
                ("range".into(), "1".into()),
                ("tries".into(), "3".into()),
                ("range".into(), "2".into()),
            ])
            .unwrap();
        assert_eq!(v.real("range"), Some(2.0));
        assert_eq!(v.whole("m"), Some(3));
        assert_eq!(v.flag("range"), None);
        let e = p.read(&[("rang".into(), "1".into())]).unwrap_err();
        assert_eq!(
            e.to_string(),
            "planner rrt-connect has no parameter \"rang\"; its parameters are: range, m"
        );
        let e = p.read(&[("tries".into(), "0".into())]).unwrap_err();
        assert_eq!(
            e,
            ParamError::BadValue {
                planner: "rrt-connect",
                key: "m",
                value: "\"0\"".into(),
                range: COUNT
            }
        );
    }
}
