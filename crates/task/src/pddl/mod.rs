//! The PDDL front end: a hand-written S-expression reader ([`sexpr`]) and a parser from
//! its tree to [`Domain`] and [`Problem`].
//!
//! Supported: `:strips`, `:typing` (type hierarchies, `either`), `:negative-preconditions`,
//! `:equality`, `:constants`, and `:action-costs` (`(increase (total-cost) N)` with a
//! number or a static function such as `(travel-slow ?f1 ?f2)`, and
//! `(:metric minimize (total-cost))`). Read but rejected, with the file, line and column
//! of the construct: disjunction, implication, quantifiers, conditional effects, derived
//! predicates, numeric conditions and effects other than on `total-cost`, durative actions.
//! All names are lower-cased: PDDL is case-insensitive.
//!
//! A `(:requirements ...)` flag outside [`SUPPORTED_REQUIREMENTS`] (`:fluents`, `:adl`,
//! `:durative-actions`, ...) is rejected with its place, in the domain and in the problem,
//! because the file says it needs what this planner lacks. Lists nest at most
//! [`sexpr::MAX_DEPTH`] (256) levels deep, which bounds every recursion over the tree.
//! Messages repeat at most [`crate::ECHO_LIMIT`] characters of any token, and the typed
//! lists of a file give out at most [`MAX_EITHER_ENTRIES`] `either` alternatives, so the
//! parsed structures stay linear in the size of the text.
//!
//! The readers take the text itself, so they serve files, tests and fuzz targets alike:
//! [`parse_domain`], [`parse_problem`], [`parse_plan`] and the tree reader [`sexpr::read`].

mod parser;
pub mod sexpr;

pub use parser::{
    MAX_EITHER_ENTRIES, SUPPORTED_REQUIREMENTS, parse_domain, parse_plan, parse_problem,
};
pub use sexpr::Pos;

/// A name with its declared type(s): `a b - t` or `x - (either t u)`. Untyped names
/// have the single type `object`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct TypedName {
    /// The name (lower case).
    pub name: String,
    /// Its type, or the alternatives of an `either`.
    pub types: Vec<String>,
    /// Where the name stands.
    pub pos: Pos,
}

/// A term in an action schema or a goal: a parameter (by index) or an object.
#[derive(Clone, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Term {
    /// The action's parameter number `i` (0-based).
    Param(usize),
    /// A constant or object name.
    Object(String),
}

/// A predicate applied to terms.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Atom {
    /// Predicate name.
    pub predicate: String,
    /// Arguments.
    pub args: Vec<Term>,
    /// Where the atom stands.
    pub pos: Pos,
}

/// A literal of a precondition or goal (a conjunction of these).
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Literal {
    /// `(p ...)` when `positive`, `(not (p ...))` otherwise.
    Atom {
        /// Sign.
        positive: bool,
        /// The atom.
        atom: Atom,
    },
    /// `(= a b)` when `positive`, `(not (= a b))` otherwise.
    Equal {
        /// Sign.
        positive: bool,
        /// Left term.
        a: Term,
        /// Right term.
        b: Term,
    },
}

/// The cost an action adds to `total-cost`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum CostExpr {
    /// A number.
    Constant(u64),
    /// The value of a static function, e.g. `(travel-slow ?f1 ?f2)`, given in the problem's init.
    Function {
        /// Function name.
        name: String,
        /// Arguments.
        args: Vec<Term>,
    },
}

/// A declared predicate.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Predicate {
    /// Name.
    pub name: String,
    /// Parameters and their types.
    pub params: Vec<TypedName>,
}

/// An action schema of the domain.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ActionSchema {
    /// Name.
    pub name: String,
    /// Parameters (variables without the `?`, with types).
    pub params: Vec<TypedName>,
    /// The precondition, a conjunction of literals.
    pub precondition: Vec<Literal>,
    /// Add effects.
    pub add: Vec<Atom>,
    /// Delete effects.
    pub del: Vec<Atom>,
    /// `(increase (total-cost) ...)`, if any.
    pub cost: Option<CostExpr>,
    /// Where `(:action` stands.
    pub pos: Pos,
}

/// A parsed domain.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Domain {
    /// The file it came from (for messages).
    pub file: String,
    /// Domain name.
    pub name: String,
    /// Requirement flags, e.g. `:strips`.
    pub requirements: Vec<String>,
    /// Declared types with their parent types (`object` when none is given).
    pub types: Vec<TypedName>,
    /// Domain constants.
    pub constants: Vec<TypedName>,
    /// Declared predicates.
    pub predicates: Vec<Predicate>,
    /// Declared functions with their arity (only `total-cost` and static cost functions are usable).
    pub functions: Vec<(String, usize)>,
    /// Action schemas.
    pub actions: Vec<ActionSchema>,
}

/// A ground atom of the initial state.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct GroundAtom {
    /// Predicate.
    pub predicate: String,
    /// Object names.
    pub args: Vec<String>,
}

/// A parsed problem.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Problem {
    /// The file it came from.
    pub file: String,
    /// Problem name.
    pub name: String,
    /// The domain it names.
    pub domain: String,
    /// Objects (the domain's constants are not repeated here).
    pub objects: Vec<TypedName>,
    /// Atoms true initially (all others are false).
    pub init: Vec<GroundAtom>,
    /// Values of cost functions: `(= (f a b) 5)`.
    pub function_values: Vec<(String, Vec<String>, u64)>,
    /// The goal, a conjunction of literals over objects.
    pub goal: Vec<Literal>,
    /// `(:metric minimize (total-cost))` given: action costs count.
    pub minimize_total_cost: bool,
}

/// One step of a plan file: `(unstack c a)`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct PlanStep {
    /// Action name.
    pub action: String,
    /// Object names.
    pub args: Vec<String>,
    /// Line in the plan file.
    pub line: u32,
}
