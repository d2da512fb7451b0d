//! From the S-expression tree to [`Domain`] and [`Problem`].

use super::sexpr::{self, Pos, SExpr};
use super::*;
use crate::TaskError;
use crate::error::clip;

/// The object and constant names a problem may use, hashed: problems with 10^5 objects
/// must not cost a scan of the list per argument.
type Names = std::collections::HashSet<String>;

/// The most `(either ...)` alternatives beyond the first that the typed lists of one file
/// may give out in all: `a1 ... an - (either t1 ... tm)` stores n·m type names, so
/// without a cap a 1 MB file could ask for 10^10 of them.
pub const MAX_EITHER_ENTRIES: usize = 1 << 20;

struct Ctx<'a> {
    file: &'a str,
    /// `(either ...)` alternatives handed out so far (see [`MAX_EITHER_ENTRIES`]).
    either_entries: std::cell::Cell<usize>,
}

impl Ctx<'_> {
    fn err(&self, pos: Pos, message: impl Into<String>) -> TaskError {
        TaskError::Parse {
            file: self.file.to_string(),
            line: pos.line,
            column: pos.column,
            message: message.into(),
        }
    }

    fn unsupported(&self, pos: Pos, feature: impl Into<String>) -> TaskError {
        TaskError::Unsupported {
            file: self.file.to_string(),
            line: pos.line,
            column: pos.column,
            feature: feature.into(),
        }
    }

    fn expected(&self, what: &str, found: &SExpr) -> TaskError {
        self.err(
            found.pos(),
            format!("expected {what}, found {}", found.describe()),
        )
    }

    fn list<'e>(&self, e: &'e SExpr, what: &str) -> Result<&'e [SExpr], TaskError> {
        e.list().ok_or_else(|| self.expected(what, e))
    }

    fn name<'e>(&self, e: &'e SExpr, what: &str) -> Result<&'e str, TaskError> {
        match e.atom() {
            Some(s) if !s.starts_with('?') && !s.starts_with(':') => Ok(s),
            _ => Err(self.expected(what, e)),
        }
    }

    /// `(keyword name)` such as `(domain blocks)`.
    fn header(&self, e: &SExpr, keyword: &str) -> Result<String, TaskError> {
        let items = self.list(e, &format!("`({keyword} NAME)`"))?;
        match items {
            [k, n] if k.atom() == Some(keyword) => {
                Ok(self.name(n, &format!("a {keyword} name"))?.to_string())
            }
            _ => Err(self.expected(&format!("`({keyword} NAME)`"), e)),
        }
    }

    /// A typed list `a b - t c - (either u v) d`; `vars` asks for `?x` names.
    fn typed_list(&self, items: &[SExpr], vars: bool) -> Result<Vec<TypedName>, TaskError> {
        let mut out = Vec::new();
        let mut pending: Vec<(String, Pos)> = Vec::new();
        let mut i = 0;
        while i < items.len() {
            let it = &items[i];
            if it.atom() == Some("-") {
                let Some(t) = items.get(i + 1) else {
                    return Err(self.err(
                        it.pos(),
                        "expected a type after `-`, found the end of the list",
                    ));
                };
                if pending.is_empty() {
                    return Err(self.err(it.pos(), "expected a name before `-`"));
                }
                let types = self.type_spec(t)?;
                let extra = (types.len() - 1).saturating_mul(pending.len());
                let total = self.either_entries.get().saturating_add(extra);
                if total > MAX_EITHER_ENTRIES {
                    return Err(self.err(
                        t.pos(),
                        format!(
                            "typed lists giving more than {MAX_EITHER_ENTRIES} `either` alternatives in all (the reader's limit)"
                        ),
                    ));
                }
                self.either_entries.set(total);
                for (name, pos) in pending.drain(..) {
                    out.push(TypedName {
                        name,
                        types: types.clone(),
                        pos,
                    });
                }
                i += 2;
                continue;
            }
            let what = if vars { "a variable `?name`" } else { "a name" };
            let s = it.atom().ok_or_else(|| self.expected(what, it))?;
            let name = if vars {
                s.strip_prefix('?')
                    .filter(|n| !n.is_empty())
                    .ok_or_else(|| self.expected(what, it))?
            } else {
                self.name(it, what)?
            };
            pending.push((name.to_string(), it.pos()));
            i += 1;
        }
        for (name, pos) in pending {
            out.push(TypedName {
                name,
                types: vec!["object".into()],
                pos,
            });
        }
        Ok(out)
    }

    fn type_spec(&self, t: &SExpr) -> Result<Vec<String>, TaskError> {
        match t {
            SExpr::Atom(..) => Ok(vec![self.name(t, "a type name")?.to_string()]),
            SExpr::List(items, _) => {
                if items.first().and_then(|h| h.atom()) != Some("either") || items.len() < 2 {
                    return Err(self.expected("a type name or `(either T ...)`", t));
                }
                items[1..]
                    .iter()
                    .map(|x| self.name(x, "a type name").map(str::to_string))
                    .collect()
            }
        }
    }
}

/// Constructs that are well-formed PDDL but beyond this planner, with what they are.
fn unsupported_construct(head: &str) -> Option<&'static str> {
    Some(match head {
        "or" => "disjunctive conditions `(or ...)` (:disjunctive-preconditions)",
        "imply" => "implications `(imply ...)` (:disjunctive-preconditions)",
        "exists" => "existential quantifiers `(exists ...)` (:existential-preconditions)",
        "forall" => {
            "universal quantifiers `(forall ...)` (:universal-preconditions / :conditional-effects)"
        }
        "when" => "conditional effects `(when ...)` (:conditional-effects)",
        "<" | ">" | "<=" | ">=" => "numeric conditions (:numeric-fluents)",
        "assign" | "decrease" | "scale-up" | "scale-down" => {
            "numeric effects other than `(increase (total-cost) ...)` (:numeric-fluents)"
        }
        "preference" => "preferences (:preferences)",
        _ => return None,
    })
}

/// The requirement flags this planner implements.
pub const SUPPORTED_REQUIREMENTS: &[&str] = &[
    ":strips",
    ":typing",
    ":negative-preconditions",
    ":equality",
    ":action-costs",
];

/// Checks one flag of `(:requirements ...)`: a supported flag is returned; any other
/// PDDL flag is [`TaskError::Unsupported`] (the domain says it needs what this planner
/// lacks), and a word that is no PDDL flag is a [`TaskError::Parse`] error.
fn requirement(cx: &Ctx, r: &SExpr) -> Result<String, TaskError> {
    let s = match r.atom() {
        Some(s) if s.starts_with(':') => s,
        _ => return Err(cx.expected("a requirement flag such as `:strips`", r)),
    };
    if SUPPORTED_REQUIREMENTS.contains(&s) {
        return Ok(s.to_string());
    }
    let what = match s {
        ":fluents" | ":numeric-fluents" => "numeric fluents",
        ":object-fluents" => "object fluents",
        ":adl" => "ADL: disjunction, quantifiers and conditional effects",
        ":disjunctive-preconditions" => "disjunctive preconditions",
        ":existential-preconditions" | ":universal-preconditions" | ":quantified-preconditions" => {
            "quantified preconditions"
        }
        ":conditional-effects" => "conditional effects",
        ":durative-actions" | ":duration-inequalities" | ":continuous-effects" | ":time" => {
            "temporal planning"
        }
        ":derived-predicates" => "derived predicates",
        ":timed-initial-literals" => "timed initial literals",
        ":preferences" => "preferences",
        ":constraints" => "state trajectory constraints",
        _ => {
            return Err(cx.err(
                r.pos(),
                format!(
                    "unknown requirement `{}` (supported: {})",
                    clip(s),
                    SUPPORTED_REQUIREMENTS.join(" ")
                ),
            ));
        }
    };
    Err(cx.unsupported(
        r.pos(),
        format!(
            "the requirement `{s}` ({what}); supported: {}",
            SUPPORTED_REQUIREMENTS.join(" ")
        ),
    ))
}

/// Parses a domain file's text; `file` is used in messages.
///
/// # Errors
/// [`TaskError::Parse`] for malformed PDDL, [`TaskError::Unsupported`] for constructs
/// beyond STRIPS with typing, negative preconditions, equality and action costs.
pub fn parse_domain(text: &str, file: &str) -> Result<Domain, TaskError> {
    let cx = Ctx {
        file,
        either_entries: std::cell::Cell::new(0),
    };
    let root = sexpr::read(text, file)?;
    let items = cx.list(&root, "`(define (domain NAME) ...)`")?;
    if items.first().and_then(|h| h.atom()) != Some("define") {
        return Err(cx.expected(
            "`(define (domain NAME) ...)`",
            items.first().unwrap_or(&root),
        ));
    }
    let Some(h) = items.get(1) else {
        return Err(cx.err(root.pos(), "expected `(domain NAME)` after `define`"));
    };
    let mut d = Domain {
        file: file.to_string(),
        name: cx.header(h, "domain")?,
        requirements: Vec::new(),
        types: Vec::new(),
        constants: Vec::new(),
        predicates: Vec::new(),
        functions: Vec::new(),
        actions: Vec::new(),
    };
    for section in &items[2..] {
        let parts = cx.list(section, "a domain section such as `(:predicates ...)`")?;
        let key = parts.first().and_then(|k| k.atom()).unwrap_or("");
        let rest = &parts[1.min(parts.len())..];
        match key {
            ":requirements" => {
                for r in rest {
                    d.requirements.push(requirement(&cx, r)?);
                }
            }
            ":types" => {
                // A repeated section adds to the first: nothing parsed so far may lose
                // the names it refers to.
                d.types.extend(cx.typed_list(rest, false)?);
            }
            ":constants" => d.constants.extend(cx.typed_list(rest, false)?),
            ":predicates" => {
                for p in rest {
                    let pl = cx.list(p, "a predicate declaration `(name ?x ...)`")?;
                    let Some(n) = pl.first() else {
                        return Err(cx.expected("a predicate declaration", p));
                    };
                    let name = cx.name(n, "a predicate name")?.to_string();
                    let params = cx.typed_list(&pl[1..], true)?;
                    if d.predicates.iter().any(|q| q.name == name) {
                        return Err(cx.err(
                            n.pos(),
                            format!("predicate `{}` declared twice", clip(&name)),
                        ));
                    }
                    d.predicates.push(Predicate { name, params });
                }
            }
            ":functions" => {
                let mut i = 0;
                while i < rest.len() {
                    let f = &rest[i];
                    if f.atom() == Some("-") {
                        match rest.get(i + 1).and_then(|t| t.atom()) {
                            Some("number") => {}
                            _ => {
                                let at = rest.get(i + 1).unwrap_or(f);
                                return Err(cx.unsupported(
                                    at.pos(),
                                    "functions of a type other than `number` (:object-fluents)",
                                ));
                            }
                        }
                        i += 2;
                        continue;
                    }
                    let fl = cx.list(f, "a function declaration `(name ?x ...)`")?;
                    let Some(n) = fl.first() else {
                        return Err(cx.expected("a function declaration", f));
                    };
                    let name = cx.name(n, "a function name")?.to_string();
                    let params = cx.typed_list(&fl[1..], true)?;
                    d.functions.push((name, params.len()));
                    i += 1;
                }
            }
            ":action" => {
                let a = parse_action(&cx, section.pos(), rest, &d)?;
                // Plans name actions: two schemas of one name would make them ambiguous.
                if d.actions.iter().any(|b| b.name == a.name) {
                    return Err(cx.err(
                        rest[0].pos(),
                        format!("action `{}` defined twice", clip(&a.name)),
                    ));
                }
                d.actions.push(a);
            }
            ":derived" => {
                return Err(cx.unsupported(
                    section.pos(),
                    "derived predicates `(:derived ...)` (:derived-predicates)",
                ));
            }
            ":durative-action" => {
                return Err(cx.unsupported(section.pos(), "durative actions (:durative-actions)"));
            }
            ":constraints" => {
                return Err(
                    cx.unsupported(section.pos(), "state trajectory constraints (:constraints)")
                );
            }
            _ => {
                return Err(cx.expected(
                    "a domain section (:requirements, :types, :constants, :predicates, :functions, :action)",
                    parts.first().unwrap_or(section),
                ));
            }
        }
    }
    // Every type named as a parent or parameter type must be declared (or be `object`).
    // PDDL allows a parent type to be declared only by being named: add it under `object`.
    let mut extra = Vec::new();
    for t in &d.types {
        for p in &t.types {
            let known = p == "object" || d.types.iter().any(|x| &x.name == p);
            if !known && !extra.iter().any(|x: &TypedName| &x.name == p) {
                extra.push(TypedName {
                    name: p.clone(),
                    types: vec!["object".into()],
                    pos: t.pos,
                });
            }
        }
    }
    d.types.extend(extra);
    let declared = |t: &str| t == "object" || d.types.iter().any(|x| x.name == t);
    let check_types = |tn: &TypedName| -> Result<(), TaskError> {
        for t in &tn.types {
            if !declared(t) {
                return Err(cx.err(
                    tn.pos,
                    format!("undeclared type `{}` of `{}`", clip(t), clip(&tn.name)),
                ));
            }
        }
        Ok(())
    };
    for c in &d.constants {
        check_types(c)?;
    }
    for p in &d.predicates {
        for x in &p.params {
            check_types(x)?;
        }
    }
    for a in &d.actions {
        for x in &a.params {
            check_types(x)?;
        }
    }
    Ok(d)
}

fn parse_action(cx: &Ctx, pos: Pos, rest: &[SExpr], d: &Domain) -> Result<ActionSchema, TaskError> {
    let Some(n) = rest.first() else {
        return Err(cx.err(pos, "expected an action name after `:action`"));
    };
    let name = cx.name(n, "an action name")?.to_string();
    let mut a = ActionSchema {
        name,
        params: Vec::new(),
        precondition: Vec::new(),
        add: Vec::new(),
        del: Vec::new(),
        cost: None,
        pos,
    };
    let mut i = 1;
    while i < rest.len() {
        let key = &rest[i];
        let Some(value) = rest.get(i + 1) else {
            return Err(cx.err(
                key.pos(),
                format!("expected a value after {}", key.describe()),
            ));
        };
        match key.atom() {
            Some(":parameters") => {
                a.params =
                    cx.typed_list(cx.list(value, "a parameter list `(?x - type ...)`")?, true)?;
                for (i, x) in a.params.iter().enumerate() {
                    if a.params[..i].iter().any(|y| y.name == x.name) {
                        return Err(cx.err(
                            x.pos,
                            format!("parameter `?{}` declared twice", clip(&x.name)),
                        ));
                    }
                }
            }
            Some(":precondition") => {
                let mut out = Vec::new();
                condition_in(cx, value, &a.params, d, None, &mut out)?;
                a.precondition = out;
            }
            Some(":effect") => effect(cx, value, &mut a, d)?,
            _ => return Err(cx.expected("`:parameters`, `:precondition` or `:effect`", key)),
        }
        i += 2;
    }
    Ok(a)
}

fn term(
    cx: &Ctx,
    e: &SExpr,
    params: &[TypedName],
    d: &Domain,
    objects: Option<&Names>,
) -> Result<Term, TaskError> {
    let s = e
        .atom()
        .ok_or_else(|| cx.expected("a variable or object name", e))?;
    if let Some(v) = s.strip_prefix('?') {
        return match params.iter().position(|p| p.name == v) {
            Some(i) => Ok(Term::Param(i)),
            None => Err(cx.err(
                e.pos(),
                format!(
                    "unknown variable `?{}` (not a parameter of this action)",
                    clip(v)
                ),
            )),
        };
    }
    let known = d.constants.iter().any(|c| c.name == s) || objects.is_some_and(|os| os.contains(s));
    if !known {
        let what = if objects.is_some() {
            "object or constant"
        } else {
            "constant"
        };
        return Err(cx.err(e.pos(), format!("unknown {what} `{}`", clip(s))));
    }
    Ok(Term::Object(s.to_string()))
}

fn atom(
    cx: &Ctx,
    e: &SExpr,
    params: &[TypedName],
    d: &Domain,
    objects: Option<&Names>,
) -> Result<Atom, TaskError> {
    let items = cx.list(e, "an atom `(predicate ...)`")?;
    let Some(h) = items.first() else {
        return Err(cx.expected("an atom `(predicate ...)`", e));
    };
    let pred = cx.name(h, "a predicate name")?;
    let Some(decl) = d.predicates.iter().find(|p| p.name == pred) else {
        if d.functions.iter().any(|f| f.0 == pred) {
            return Err(cx.unsupported(
                e.pos(),
                format!(
                    "the function `{}` used as a condition (:numeric-fluents)",
                    clip(pred)
                ),
            ));
        }
        return Err(cx.err(h.pos(), format!("unknown predicate `{}`", clip(pred))));
    };
    if decl.params.len() != items.len() - 1 {
        return Err(cx.err(
            e.pos(),
            format!(
                "predicate `{}` takes {} argument(s), found {}",
                clip(pred),
                decl.params.len(),
                items.len() - 1
            ),
        ));
    }
    let args = items[1..]
        .iter()
        .map(|x| term(cx, x, params, d, objects))
        .collect::<Result<_, _>>()?;
    Ok(Atom {
        predicate: pred.to_string(),
        args,
        pos: e.pos(),
    })
}

/// A conjunction of literals; `objects` is `Some` in a problem's goal.
fn condition_in(
    cx: &Ctx,
    e: &SExpr,
    params: &[TypedName],
    d: &Domain,
    objects: Option<&Names>,
    out: &mut Vec<Literal>,
) -> Result<(), TaskError> {
    let items = cx.list(e, "a condition")?;
    let Some(h) = items.first() else {
        return Ok(());
    }; // `()`: the empty conjunction
    let head = h
        .atom()
        .ok_or_else(|| cx.expected("a predicate name or `and`/`not`", h))?;
    if let Some(what) = unsupported_construct(head) {
        return Err(cx.unsupported(e.pos(), what));
    }
    match head {
        "and" => {
            for x in &items[1..] {
                condition_in(cx, x, params, d, objects, out)?;
            }
        }
        "not" => {
            let [inner] = &items[1..] else {
                return Err(cx.err(e.pos(), "expected exactly one condition inside `(not ...)`"));
            };
            let il = cx.list(inner, "an atom inside `(not ...)`")?;
            let ih = il.first().and_then(|x| x.atom());
            if let Some(what) = ih.and_then(unsupported_construct) {
                return Err(cx.unsupported(inner.pos(), what));
            }
            match ih {
                Some("=") => out.push(equality(cx, inner, params, d, objects, false)?),
                Some("and") | Some("not") => {
                    return Err(cx.unsupported(
                        inner.pos(),
                        "negation of a compound condition (only `(not ATOM)` is supported)",
                    ));
                }
                _ => out.push(Literal::Atom {
                    positive: false,
                    atom: atom(cx, inner, params, d, objects)?,
                }),
            }
        }
        "=" => out.push(equality(cx, e, params, d, objects, true)?),
        _ => out.push(Literal::Atom {
            positive: true,
            atom: atom(cx, e, params, d, objects)?,
        }),
    }
    Ok(())
}

fn equality(
    cx: &Ctx,
    e: &SExpr,
    params: &[TypedName],
    d: &Domain,
    objects: Option<&Names>,
    positive: bool,
) -> Result<Literal, TaskError> {
    let items = e.list().unwrap_or(&[]);
    let [_, a, b] = items else {
        return Err(cx.err(e.pos(), "expected two terms in `(= A B)`"));
    };
    if a.list().is_some() || b.list().is_some() {
        return Err(cx.unsupported(
            e.pos(),
            "comparisons of numeric expressions (:numeric-fluents)",
        ));
    }
    Ok(Literal::Equal {
        positive,
        a: term(cx, a, params, d, objects)?,
        b: term(cx, b, params, d, objects)?,
    })
}

fn effect(cx: &Ctx, e: &SExpr, a: &mut ActionSchema, d: &Domain) -> Result<(), TaskError> {
    let items = cx.list(e, "an effect")?;
    let Some(h) = items.first() else {
        return Ok(());
    };
    let head = h
        .atom()
        .ok_or_else(|| cx.expected("a predicate name or `and`/`not`/`increase`", h))?;
    if let Some(what) = unsupported_construct(head) {
        return Err(cx.unsupported(e.pos(), what));
    }
    match head {
        "and" => {
            for x in &items[1..] {
                effect(cx, x, a, d)?;
            }
        }
        "not" => {
            let [inner] = &items[1..] else {
                return Err(cx.err(e.pos(), "expected exactly one atom inside `(not ...)`"));
            };
            let at = atom(cx, inner, &a.params, d, None)?;
            a.del.push(at);
        }
        "increase" => {
            let [_, target, amount] = items else {
                return Err(cx.err(e.pos(), "expected `(increase (total-cost) AMOUNT)`"));
            };
            let is_total_cost = target
                .list()
                .is_some_and(|t| t.len() == 1 && t[0].atom() == Some("total-cost"));
            if !is_total_cost {
                return Err(cx.unsupported(
                    target.pos(),
                    "numeric effects on fluents other than `total-cost` (:numeric-fluents)",
                ));
            }
            if a.cost.is_some() {
                return Err(cx.err(
                    e.pos(),
                    "a second `(increase (total-cost) ...)` in one action",
                ));
            }
            a.cost = Some(cost_expr(cx, amount, &a.params, d)?);
        }
        _ => {
            let at = atom(cx, e, &a.params, d, None)?;
            a.add.push(at);
        }
    }
    Ok(())
}

fn cost_expr(cx: &Ctx, e: &SExpr, params: &[TypedName], d: &Domain) -> Result<CostExpr, TaskError> {
    match e {
        SExpr::Atom(s, p) => match s.parse::<f64>() {
            Ok(v) if v >= 0.0 && v.fract() == 0.0 && v <= u32::MAX as f64 => {
                Ok(CostExpr::Constant(v as u64))
            }
            Ok(_) => Err(cx.unsupported(
                *p,
                format!(
                    "the cost `{}`: only non-negative integer costs are supported",
                    clip(s)
                ),
            )),
            Err(_) => Err(cx.expected("a number or a function term `(f ?x ...)`", e)),
        },
        SExpr::List(items, p) => {
            let Some(h) = items.first() else {
                return Err(cx.expected("a function term", e));
            };
            let name = cx.name(h, "a function name")?;
            let Some(f) = d.functions.iter().find(|f| f.0 == name) else {
                if unsupported_construct(name).is_some() || ["+", "-", "*", "/"].contains(&name) {
                    return Err(
                        cx.unsupported(*p, "arithmetic in cost expressions (:numeric-fluents)")
                    );
                }
                return Err(cx.err(h.pos(), format!("unknown function `{}`", clip(name))));
            };
            if f.1 != items.len() - 1 {
                return Err(cx.err(
                    *p,
                    format!(
                        "function `{}` takes {} argument(s), found {}",
                        clip(name),
                        f.1,
                        items.len() - 1
                    ),
                ));
            }
            if name == "total-cost" {
                return Err(cx.unsupported(*p, "`total-cost` inside a cost expression"));
            }
            let args = items[1..]
                .iter()
                .map(|x| term(cx, x, params, d, None))
                .collect::<Result<_, _>>()?;
            Ok(CostExpr::Function {
                name: name.to_string(),
                args,
            })
        }
    }
}

/// Parses a problem file's text against its domain; `file` is used in messages.
///
/// # Errors
/// As [`parse_domain`]; also when the problem names another domain, uses an undeclared
/// object or predicate, or gives a metric other than `minimize (total-cost)`.
pub fn parse_problem(text: &str, file: &str, domain: &Domain) -> Result<Problem, TaskError> {
    let cx = Ctx {
        file,
        either_entries: std::cell::Cell::new(0),
    };
    let root = sexpr::read(text, file)?;
    let items = cx.list(&root, "`(define (problem NAME) ...)`")?;
    if items.first().and_then(|h| h.atom()) != Some("define") {
        return Err(cx.expected(
            "`(define (problem NAME) ...)`",
            items.first().unwrap_or(&root),
        ));
    }
    let Some(h) = items.get(1) else {
        return Err(cx.err(root.pos(), "expected `(problem NAME)` after `define`"));
    };
    let mut p = Problem {
        file: file.to_string(),
        name: cx.header(h, "problem")?,
        domain: String::new(),
        objects: Vec::new(),
        init: Vec::new(),
        function_values: Vec::new(),
        goal: Vec::new(),
        minimize_total_cost: false,
    };
    let mut goal_seen = false;
    let mut names: Names = domain.constants.iter().map(|c| c.name.clone()).collect();
    for section in &items[2..] {
        let parts = cx.list(section, "a problem section such as `(:init ...)`")?;
        let key = parts.first().and_then(|k| k.atom()).unwrap_or("");
        let rest = &parts[1.min(parts.len())..];
        match key {
            ":domain" => {
                let [n] = rest else {
                    return Err(cx.err(section.pos(), "expected `(:domain NAME)`"));
                };
                p.domain = cx.name(n, "a domain name")?.to_string();
                if p.domain != domain.name {
                    return Err(cx.err(
                        n.pos(),
                        format!(
                            "the problem is for domain `{}`, but the domain file defines `{}`",
                            clip(&p.domain),
                            clip(&domain.name)
                        ),
                    ));
                }
            }
            ":requirements" => {
                for r in rest {
                    requirement(&cx, r)?;
                }
            }
            ":objects" => {
                let objects = cx.typed_list(rest, false)?;
                names.extend(objects.iter().map(|o| o.name.clone()));
                p.objects.extend(objects);
                for o in &p.objects {
                    for t in &o.types {
                        if t != "object" && !domain.types.iter().any(|x| &x.name == t) {
                            return Err(cx.err(
                                o.pos,
                                format!(
                                    "undeclared type `{}` of object `{}`",
                                    clip(t),
                                    clip(&o.name)
                                ),
                            ));
                        }
                    }
                }
            }
            ":init" => {
                for f in rest {
                    init_entry(&cx, f, domain, &names, &mut p)?;
                }
            }
            ":goal" => {
                let [g] = rest else {
                    return Err(cx.err(section.pos(), "expected one condition in `(:goal ...)`"));
                };
                condition_in(&cx, g, &[], domain, Some(&names), &mut p.goal)?;
                goal_seen = true;
            }
            ":metric" => {
                let ok = rest.len() == 2
                    && rest[0].atom() == Some("minimize")
                    && rest[1]
                        .list()
                        .is_some_and(|t| t.len() == 1 && t[0].atom() == Some("total-cost"));
                if !ok {
                    return Err(cx.unsupported(
                        section.pos(),
                        "metrics other than `(:metric minimize (total-cost))`",
                    ));
                }
                p.minimize_total_cost = true;
            }
            ":constraints" => {
                return Err(
                    cx.unsupported(section.pos(), "state trajectory constraints (:constraints)")
                );
            }
            _ => {
                return Err(cx.expected(
                    "a problem section (:domain, :objects, :init, :goal, :metric)",
                    parts.first().unwrap_or(section),
                ));
            }
        }
    }
    if !goal_seen {
        return Err(cx.err(root.pos(), "expected a `(:goal ...)` section"));
    }
    Ok(p)
}

fn init_entry(
    cx: &Ctx,
    f: &SExpr,
    d: &Domain,
    names: &Names,
    p: &mut Problem,
) -> Result<(), TaskError> {
    let items = cx.list(f, "an initial atom `(predicate object ...)`")?;
    let Some(h) = items.first() else {
        return Err(cx.expected("an initial atom", f));
    };
    let head = cx.name(h, "a predicate name or `=`").or_else(|e| {
        if h.atom() == Some("=") {
            Ok("=")
        } else {
            Err(e)
        }
    })?;
    if head == "=" {
        let [_, fterm, value] = items else {
            return Err(cx.err(f.pos(), "expected `(= (FUNCTION ...) NUMBER)`"));
        };
        let fl = cx.list(fterm, "a function term `(f a ...)`")?;
        let Some(fh) = fl.first() else {
            return Err(cx.expected("a function term", fterm));
        };
        let name = cx.name(fh, "a function name")?;
        let Some(decl) = d.functions.iter().find(|x| x.0 == name) else {
            return Err(cx.err(fh.pos(), format!("unknown function `{}`", clip(name))));
        };
        if decl.1 != fl.len() - 1 {
            return Err(cx.err(
                fterm.pos(),
                format!(
                    "function `{}` takes {} argument(s), found {}",
                    clip(name),
                    decl.1,
                    fl.len() - 1
                ),
            ));
        }
        let v = value
            .atom()
            .and_then(|s| s.parse::<f64>().ok())
            .ok_or_else(|| cx.expected("a number", value))?;
        if v < 0.0 || v.fract() != 0.0 || v > u32::MAX as f64 {
            return Err(cx.unsupported(
                value.pos(),
                "only non-negative integer function values are supported",
            ));
        }
        let args = fl[1..]
            .iter()
            .map(|x| object_name(cx, x, names))
            .collect::<Result<_, _>>()?;
        p.function_values.push((name.to_string(), args, v as u64));
        return Ok(());
    }
    if head == "not" {
        return Ok(()); // `(not p)` in init states the closed-world default
    }
    let Some(decl) = d.predicates.iter().find(|x| x.name == head) else {
        return Err(cx.err(h.pos(), format!("unknown predicate `{}`", clip(head))));
    };
    if decl.params.len() != items.len() - 1 {
        return Err(cx.err(
            f.pos(),
            format!(
                "predicate `{}` takes {} argument(s), found {}",
                clip(head),
                decl.params.len(),
                items.len() - 1
            ),
        ));
    }
    let args = items[1..]
        .iter()
        .map(|x| object_name(cx, x, names))
        .collect::<Result<_, _>>()?;
    p.init.push(GroundAtom {
        predicate: head.to_string(),
        args,
    });
    Ok(())
}

fn object_name(cx: &Ctx, e: &SExpr, names: &Names) -> Result<String, TaskError> {
    let s = cx.name(e, "an object name")?;
    if names.contains(s) {
        Ok(s.to_string())
    } else {
        Err(cx.err(e.pos(), format!("unknown object `{}`", clip(s))))
    }
}

/// Parses a plan file: one ground action per line, `(unstack c a)`; `;` starts a comment.
///
/// # Errors
/// [`TaskError::Parse`] naming the line of anything that is not `(name object ...)`.
pub fn parse_plan(text: &str, file: &str) -> Result<Vec<PlanStep>, TaskError> {
    let cx = Ctx {
        file,
        either_entries: std::cell::Cell::new(0),
    };
    let mut steps = Vec::new();
    for (i, raw) in text.lines().enumerate() {
        let code = raw.split(';').next().unwrap_or("");
        let line = code.trim();
        if line.is_empty() {
            continue;
        }
        let lineno = u32::try_from(i + 1).unwrap_or(u32::MAX);
        // Columns count from the start of the raw line, leading blanks included.
        let lead = u32::try_from(code[..code.len() - code.trim_start().len()].chars().count())
            .unwrap_or(u32::MAX);
        let e = sexpr::read(line, file).map_err(|err| match err {
            TaskError::Parse {
                file,
                column,
                message,
                ..
            } => TaskError::Parse {
                file,
                line: lineno,
                column: column.saturating_add(lead),
                message,
            },
            other => other,
        })?;
        let at = |pos: Pos| Pos {
            line: lineno,
            column: pos.column.saturating_add(lead),
        };
        let items = e
            .list()
            .ok_or_else(|| cx.err(at(e.pos()), "expected a ground action `(name object ...)`"))?;
        let mut names = Vec::new();
        for x in items {
            match x.atom() {
                Some(s) if !s.starts_with('?') => names.push(s.to_string()),
                _ => {
                    return Err(cx.err(
                        at(x.pos()),
                        format!("expected an action or object name, found {}", x.describe()),
                    ));
                }
            }
        }
        if names.is_empty() {
            return Err(cx.err(
                at(e.pos()),
                "expected a ground action `(name object ...)`, found `()`",
            ));
        }
        let action = names.remove(0);
        steps.push(PlanStep {
            action,
            args: names,
            line: lineno,
        });
    }
    Ok(steps)
}
