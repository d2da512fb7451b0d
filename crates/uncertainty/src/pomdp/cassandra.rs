//! A reader for Tony Cassandra's `.pomdp` text format, complete with every form the
//! format defines.
//!
//! ```text
//! discount: 0.95                       # γ
//! values: reward                       # or cost (stored as negated rewards)
//! states: 3          | states: a b c   # a count (names "0", "1", …) or names
//! actions: 2         | actions: …
//! observations: 2    | observations: …
//! start: 0.5 0.5 0   | start: uniform | start: b | start: 2
//! start include: a b | start exclude: c
//! T: act : from : to  p                # one entry; any of the three may be `*`
//! T: act : from        p p p           # a row   (or `uniform`)
//! T: act               p p p … (n×n)   # a matrix (or `uniform`, `identity`)
//! O: act : to : obs   p  |  O: act : to  row  |  O: act  matrix (n×|Ω|, or `uniform`)
//! R: act : from : to : obs  v  |  R: act : from : to  row(|Ω|)  |  R: act : from  matrix(n×|Ω|)
//! ```
//!
//! Line breaks carry no meaning (a value may sit on the line after its entry, as in
//! `network.POMDP`); `#` starts a comment to the end of the line. A state, action or
//! observation is a name, a number (0-based) or `*` for all. Later entries overwrite
//! earlier ones entry by entry, as in Cassandra's own parser, so `T: * : * : * 0.0`
//! followed by specific entries works. When no `start` is given the initial belief is
//! uniform. Every error names the file, line and column.
//!
//! ## Limits
//!
//! A short file can declare a huge model (`states: 100000` with `T: * uniform` asks for
//! 10¹⁰ entries), so the reader checks every size with checked arithmetic *before* it
//! allocates, and refuses, naming the line, a model beyond these limits:
//!
//! | what | limit |
//! |---|---|
//! | states, observations | [`MAX_STATES`], [`MAX_OBSERVATIONS`] (2²⁰ each) |
//! | actions | [`MAX_ACTIONS`] (2¹⁶) |
//! | table rows `|A|·|S|` | [`MAX_ROWS`] (2²¹; about 100 bytes each) |
//! | stored T and O entries (a `uniform` row stores every entry) | [`MAX_ENTRIES`] (2²⁴; 12 bytes each) |
//! | numbers a row or matrix asks for | at most one per byte left in the file |
//! | decompressed text of a `.gz` file | [`MAX_TEXT_BYTES`] (256 MiB; RockSample(7,8) is 19 MB) |
//!
//! RockSample(7,8), the largest model of the benchmark set, has 163,085 rows and about
//! 0.6 million entries. Tables stay sparse: a row keeps only its non-zero entries, and a
//! `uniform` or `*` row is stored in full only while the entries stay within the limit.
//!
//! Rewards `R(a, s, s', o)` are kept as the file's list of entries and reduced to the
//! expected `R(s, a) = Σ_{s'} T(s, a, s') Σ_o O(a, s', o) R(a, s, s', o)` once the
//! tables are checked; entries are indexed by `(action, start state)` so that this takes
//! one pass even for RockSample(7,8)'s 12,545 states and 19,712 reward entries.

use crate::error::{Position, Result, UncertaintyError};
use crate::pomdp::Pomdp;
use crate::pomdp::model::{ModelOptions, RawPomdp, RewardSource, set_entry};
use crate::sparse::SparseMatrix;
use std::collections::HashMap;

/// Most states (or observations, [`MAX_OBSERVATIONS`]) a `.pomdp` file may declare.
pub const MAX_STATES: usize = 1 << 20;
/// Most observations a `.pomdp` file may declare.
pub const MAX_OBSERVATIONS: usize = 1 << 20;
/// Most actions a `.pomdp` file may declare.
pub const MAX_ACTIONS: usize = 1 << 16;
/// Most `(action, state)` rows of the T and O tables (`|A|·|S|`).
pub const MAX_ROWS: usize = 1 << 21;
/// Most non-zero T and O entries stored at any time while reading.
pub const MAX_ENTRIES: usize = 1 << 24;
/// Most bytes a compressed model may unpack to.
pub const MAX_TEXT_BYTES: usize = 1 << 28;

/// Reads a model in Cassandra's format from raw bytes (gzip-compressed when they start
/// with the gzip magic bytes, unpacked up to [`MAX_TEXT_BYTES`]); `file` names it in
/// error messages. The entry point for fuzzing.
///
/// # Errors
/// Not UTF-8, a corrupt or oversized gzip stream, or anything [`parse_pomdp`] refuses.
pub fn parse_pomdp_bytes(bytes: &[u8], file: &str, options: &ModelOptions) -> Result<Pomdp> {
    let text = decode_text(bytes, file)?;
    parse_pomdp(&text, file, options)
}

/// Reads a model in Cassandra's format from `text`; `file` names it in error messages.
///
/// # Errors
/// A syntax error, an unknown name, an index out of range, a value that is not a
/// probability, or a row that does not sum to one (see [`ModelOptions`]), each with the
/// file, line and column.
pub fn parse_pomdp(text: &str, file: &str, options: &ModelOptions) -> Result<Pomdp> {
    let mut p = Parser::new(text, file);
    p.parse()?;
    let rules = std::mem::take(&mut p.rules);
    let raw = std::mem::take(&mut p.raw);
    Pomdp::from_raw(raw, options, RewardSource::Rules(&rules))
}

/// Reads a `.pomdp` file (gzip-compressed when its first bytes say so, as for
/// `RockSample_7_8.pomdp.gz`).
///
/// # Errors
/// The file cannot be read or decompressed, or [`parse_pomdp`] fails.
pub fn read_pomdp_file(path: impl AsRef<std::path::Path>, options: &ModelOptions) -> Result<Pomdp> {
    let path = path.as_ref();
    let text = read_text(path)?;
    parse_pomdp(&text, &path.display().to_string(), options)
}

/// Reads a text file, decompressing it when it starts with the gzip magic bytes.
pub(crate) fn read_text(path: &std::path::Path) -> Result<String> {
    let bytes = std::fs::read(path).map_err(|e| UncertaintyError::Io {
        path: path.display().to_string(),
        source: e,
    })?;
    decode_text(&bytes, &path.display().to_string())
}

/// UTF-8 text from bytes, unpacking gzip (at most [`MAX_TEXT_BYTES`]).
pub(crate) fn decode_text(bytes: &[u8], file: &str) -> Result<String> {
    use std::io::Read;
    let io = |e| UncertaintyError::Io {
        path: file.to_string(),
        source: e,
    };
    let invalid = |m: String| io(std::io::Error::new(std::io::ErrorKind::InvalidData, m));
    if bytes.starts_with(&[0x1f, 0x8b]) {
        let mut out = Vec::new();
        // One byte more than the limit tells an oversized stream from one that fits.
        flate2::read::MultiGzDecoder::new(bytes)
            .take(MAX_TEXT_BYTES as u64 + 1)
            .read_to_end(&mut out)
            .map_err(io)?;
        if out.len() > MAX_TEXT_BYTES {
            return Err(invalid(format!(
                "unpacks to more than {MAX_TEXT_BYTES} bytes, the reader's limit"
            )));
        }
        String::from_utf8(out).map_err(|e| invalid(e.to_string()))
    } else {
        String::from_utf8(bytes.to_vec()).map_err(|e| invalid(e.to_string()))
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Tok<'a> {
    Colon,
    Star,
    Word(&'a str),
    /// A number; the flag says whether it was written as an unsigned integer.
    Num(f64, bool),
    End,
}

#[derive(Clone, Copy, Debug)]
struct Token<'a> {
    tok: Tok<'a>,
    line: usize,
    line_start: usize,
    at: usize,
}

const KEYWORDS: &[&str] = &[
    "discount",
    "values",
    "states",
    "actions",
    "observations",
    "start",
    "T",
    "O",
    "R",
];
const RESERVED: &[&str] = &[
    "uniform", "identity", "include", "exclude", "reward", "cost",
];

fn is_keyword(w: &str) -> bool {
    KEYWORDS.contains(&w)
}

struct Lexer<'a> {
    text: &'a str,
    bytes: &'a [u8],
    pos: usize,
    line: usize,
    line_start: usize,
}

impl<'a> Lexer<'a> {
    fn next(&mut self) -> std::result::Result<Token<'a>, (Token<'a>, String)> {
        let b = self.bytes;
        loop {
            while self.pos < b.len() && b[self.pos].is_ascii_whitespace() {
                if b[self.pos] == b'\n' {
                    self.line += 1;
                    self.line_start = self.pos + 1;
                }
                self.pos += 1;
            }
            if self.pos < b.len() && b[self.pos] == b'#' {
                while self.pos < b.len() && b[self.pos] != b'\n' {
                    self.pos += 1;
                }
                continue;
            }
            break;
        }
        let at = self.pos;
        let mk = |tok| Token {
            tok,
            line: self.line,
            line_start: self.line_start,
            at,
        };
        if at >= b.len() {
            return Ok(mk(Tok::End));
        }
        match b[at] {
            b':' => {
                self.pos += 1;
                return Ok(mk(Tok::Colon));
            }
            b'*' => {
                self.pos += 1;
                return Ok(mk(Tok::Star));
            }
            _ => {}
        }
        let mut end = at;
        while end < b.len() && !b[end].is_ascii_whitespace() && b[end] != b':' && b[end] != b'#' {
            end += 1;
        }
        self.pos = end;
        let word = &self.text[at..end];
        let first = b[at];
        let numeric_start = first.is_ascii_digit()
            || ((first == b'-' || first == b'+' || first == b'.')
                && word.len() > 1
                && (word.as_bytes()[1].is_ascii_digit() || word.as_bytes()[1] == b'.'));
        if numeric_start {
            return match word.parse::<f64>() {
                Ok(v) if v.is_finite() => {
                    Ok(mk(Tok::Num(v, word.bytes().all(|c| c.is_ascii_digit()))))
                }
                _ => Err((mk(Tok::Word(word)), format!("`{word}` is not a number"))),
            };
        }
        if word.contains('*') {
            return Err((mk(Tok::Word(word)), format!("unexpected `{word}`")));
        }
        Ok(mk(Tok::Word(word)))
    }
}

/// One `R:` entry; `None` fields are wildcards. Later entries (higher index) win.
#[derive(Clone, Copy, Debug)]
struct Rule {
    next: Option<u32>,
    obs: Option<u32>,
    value: f64,
}

/// The reward entries of a file, bucketed by `(action, start state)` (wildcards as `None`).
#[derive(Clone, Debug, Default)]
pub(crate) struct RewardRules {
    rules: Vec<Rule>,
    buckets: HashMap<(Option<u32>, Option<u32>), Vec<u32>>,
}

impl RewardRules {
    fn push(
        &mut self,
        a: Option<u32>,
        s: Option<u32>,
        next: Option<u32>,
        obs: Option<u32>,
        value: f64,
    ) {
        let id = self.rules.len() as u32;
        self.rules.push(Rule { next, obs, value });
        self.buckets.entry((a, s)).or_default().push(id);
    }

    /// `R[a][s]`, the expectation of the entries under the checked tables.
    pub(crate) fn expected(
        &self,
        ns: usize,
        na: usize,
        t: &[SparseMatrix],
        o: &[SparseMatrix],
    ) -> Vec<Vec<f64>> {
        let empty: Vec<u32> = Vec::new();
        let mut out = vec![vec![0.0; ns]; na];
        let mut candidates: Vec<u32> = Vec::new();
        for (a, out_a) in out.iter_mut().enumerate() {
            let ba = self.buckets.get(&(Some(a as u32), None)).unwrap_or(&empty);
            let bn = self.buckets.get(&(None, None)).unwrap_or(&empty);
            for (s, out_as) in out_a.iter_mut().enumerate() {
                let bas = self
                    .buckets
                    .get(&(Some(a as u32), Some(s as u32)))
                    .unwrap_or(&empty);
                let bs = self.buckets.get(&(None, Some(s as u32))).unwrap_or(&empty);
                candidates.clear();
                candidates.extend_from_slice(bas);
                candidates.extend_from_slice(ba);
                candidates.extend_from_slice(bs);
                candidates.extend_from_slice(bn);
                if candidates.is_empty() {
                    continue;
                }
                candidates.sort_unstable_by(|x, y| y.cmp(x));
                // Entries older than the newest full wildcard over (s', o) can never win.
                if let Some(k) = candidates.iter().position(|&c| {
                    let r = &self.rules[c as usize];
                    r.next.is_none() && r.obs.is_none()
                }) {
                    candidates.truncate(k + 1);
                }
                let (tidx, tval) = t[a].row(s);
                let first = &self.rules[candidates[0] as usize];
                if candidates.len() == 1 && first.next.is_none() && first.obs.is_none() {
                    *out_as = first.value * tval.iter().sum::<f64>();
                    continue;
                }
                let by_obs = candidates
                    .iter()
                    .any(|&c| self.rules[c as usize].obs.is_some());
                let mut total = 0.0;
                for (&s2, &p) in tidx.iter().zip(tval) {
                    if by_obs {
                        let (oidx, oval) = o[a].row(s2 as usize);
                        for (&ob, &q) in oidx.iter().zip(oval) {
                            total += p * q * self.lookup(&candidates, s2, ob);
                        }
                    } else {
                        total += p * self.lookup(&candidates, s2, u32::MAX);
                    }
                }
                *out_as = total;
            }
        }
        out
    }

    fn lookup(&self, candidates: &[u32], next: u32, obs: u32) -> f64 {
        for &c in candidates {
            let r = &self.rules[c as usize];
            if r.next.is_none_or(|n| n == next) && r.obs.is_none_or(|o| o == obs) {
                return r.value;
            }
        }
        0.0
    }
}

#[derive(Clone, Copy, Debug, PartialEq)]
enum Kind {
    State,
    Action,
    Observation,
}

impl Kind {
    fn name(self) -> &'static str {
        match self {
            Kind::State => "state",
            Kind::Action => "action",
            Kind::Observation => "observation",
        }
    }
    fn max(self) -> usize {
        match self {
            Kind::State => MAX_STATES,
            Kind::Action => MAX_ACTIONS,
            Kind::Observation => MAX_OBSERVATIONS,
        }
    }
}

/// A state, action or observation in an entry: one index or all.
#[derive(Clone, Copy, Debug)]
enum Spec {
    All,
    One(u32),
}

impl Spec {
    fn range(self, n: usize) -> std::ops::Range<usize> {
        match self {
            Spec::All => 0..n,
            Spec::One(i) => i as usize..i as usize + 1,
        }
    }
    fn option(self) -> Option<u32> {
        match self {
            Spec::All => None,
            Spec::One(i) => Some(i),
        }
    }
}

struct Parser<'a> {
    lex: Lexer<'a>,
    peeked: Option<Token<'a>>,
    file: &'a str,
    raw: RawPomdp,
    rules: RewardRules,
    names: [HashMap<&'a str, u32>; 3],
    declared: [bool; 3],
    discount_seen: bool,
    allocated: bool,
    /// Non-zero T and O entries stored now (checked against [`MAX_ENTRIES`]).
    entries: usize,
}

impl<'a> Parser<'a> {
    fn new(text: &'a str, file: &'a str) -> Self {
        Parser {
            lex: Lexer {
                text,
                bytes: text.as_bytes(),
                pos: 0,
                line: 1,
                line_start: 0,
            },
            peeked: None,
            file,
            raw: RawPomdp {
                file: file.to_string(),
                discount: f64::NAN,
                ..RawPomdp::default()
            },
            rules: RewardRules::default(),
            names: [HashMap::new(), HashMap::new(), HashMap::new()],
            declared: [false; 3],
            discount_seen: false,
            allocated: false,
            entries: 0,
        }
    }

    fn position(&self, t: &Token<'_>) -> Position {
        let line_text = &self.lex.text[t.line_start..t.at];
        Position {
            line: t.line,
            column: line_text.chars().count() + 1,
        }
    }

    fn error(&self, t: &Token<'_>, message: impl Into<String>) -> UncertaintyError {
        UncertaintyError::Parse {
            file: self.file.to_string(),
            position: self.position(t),
            message: message.into(),
        }
    }

    fn next(&mut self) -> Result<Token<'a>> {
        if let Some(t) = self.peeked.take() {
            return Ok(t);
        }
        self.lex.next().map_err(|(t, m)| self.error(&t, m))
    }

    fn peek(&mut self) -> Result<Token<'a>> {
        if self.peeked.is_none() {
            let t = self.next()?;
            self.peeked = Some(t);
        }
        Ok(self.peeked.unwrap())
    }

    fn describe(t: &Tok<'_>) -> String {
        match t {
            Tok::Colon => "`:`".into(),
            Tok::Star => "`*`".into(),
            Tok::Word(w) => format!("`{w}`"),
            Tok::Num(v, _) => format!("the number {v}"),
            Tok::End => "the end of the file".into(),
        }
    }

    fn expect_colon(&mut self, after: &str) -> Result<()> {
        let t = self.next()?;
        if t.tok == Tok::Colon {
            Ok(())
        } else {
            Err(self.error(
                &t,
                format!(
                    "expected `:` after `{after}`, found {}",
                    Self::describe(&t.tok)
                ),
            ))
        }
    }

    fn parse(&mut self) -> Result<()> {
        loop {
            let t = self.next()?;
            match t.tok {
                Tok::End => break,
                Tok::Word("discount") => {
                    self.expect_colon("discount")?;
                    let v = self.number("the discount")?;
                    if !(v.0 > 0.0 && v.0 <= 1.0) {
                        return Err(self.error(&v.1, format!("discount {} is not in (0, 1]", v.0)));
                    }
                    self.raw.discount = v.0;
                    self.discount_seen = true;
                }
                Tok::Word("values") => {
                    self.expect_colon("values")?;
                    let v = self.next()?;
                    match v.tok {
                        Tok::Word("reward") => self.raw.costs = false,
                        Tok::Word("cost") => self.raw.costs = true,
                        other => {
                            return Err(self.error(
                                &v,
                                format!(
                                    "expected `reward` or `cost` after `values:`, found {}",
                                    Self::describe(&other)
                                ),
                            ));
                        }
                    }
                }
                Tok::Word("states") => self.declaration(&t, Kind::State)?,
                Tok::Word("actions") => self.declaration(&t, Kind::Action)?,
                Tok::Word("observations") => self.declaration(&t, Kind::Observation)?,
                Tok::Word("start") => self.start(&t)?,
                Tok::Word("T") => self.transition(&t)?,
                Tok::Word("O") => self.observation(&t)?,
                Tok::Word("R") => self.reward(&t)?,
                other => {
                    return Err(self.error(
                        &t,
                        format!(
                            "expected a declaration (discount, values, states, actions, observations, start) or an entry (T, O, R), found {}",
                            Self::describe(&other)
                        ),
                    ));
                }
            }
        }
        if !self.discount_seen {
            let end = self.peek()?;
            return Err(self.error(&end, "the file has no `discount:` line"));
        }
        for (k, kind) in [Kind::State, Kind::Action].into_iter().enumerate() {
            if !self.declared[k] {
                let end = self.peek()?;
                return Err(self.error(&end, format!("the file declares no {}s", kind.name())));
            }
        }
        if !self.allocated {
            self.raw.allocate();
        }
        Ok(())
    }

    fn number(&mut self, what: &str) -> Result<(f64, Token<'a>)> {
        let t = self.next()?;
        match t.tok {
            Tok::Num(v, _) => Ok((v, t)),
            other => Err(self.error(
                &t,
                format!(
                    "expected {what} (a number), found {}",
                    Self::describe(&other)
                ),
            )),
        }
    }

    fn declaration(&mut self, at: &Token<'a>, kind: Kind) -> Result<()> {
        let k = kind as usize;
        if self.declared[k] {
            return Err(self.error(at, format!("{}s are declared twice", kind.name())));
        }
        if self.allocated {
            return Err(self.error(
                at,
                format!(
                    "{}s must be declared before the first T, O or R entry",
                    kind.name()
                ),
            ));
        }
        self.expect_colon(&format!("{}s", kind.name()))?;
        let t = self.peek()?;
        let mut names: Vec<String> = Vec::new();
        match t.tok {
            Tok::Num(v, true) => {
                self.next()?;
                let max = kind.max();
                if v < 1.0 || v > max as f64 {
                    return Err(self.error(
                        &t,
                        format!(
                            "the number of {}s must be between 1 and {max} (the reader's limit)",
                            kind.name()
                        ),
                    ));
                }
                names = (0..v as u64).map(|i| i.to_string()).collect();
            }
            Tok::Num(..) => {
                return Err(self.error(
                    &t,
                    format!("the number of {}s must be a whole number", kind.name()),
                ));
            }
            _ => loop {
                let w = self.peek()?;
                match w.tok {
                    Tok::Word(name) if !is_keyword(name) => {
                        self.next()?;
                        if RESERVED.contains(&name) {
                            return Err(self.error(
                                &w,
                                format!(
                                    "`{name}` is a reserved word and cannot name a {}",
                                    kind.name()
                                ),
                            ));
                        }
                        if self.names[k].insert(name, names.len() as u32).is_some() {
                            return Err(self
                                .error(&w, format!("{} `{name}` is declared twice", kind.name())));
                        }
                        names.push(name.to_string());
                    }
                    _ => break,
                }
            },
        }
        if names.is_empty() {
            let w = self.peek()?;
            return Err(self.error(
                &w,
                format!("expected a count or a list of {} names", kind.name()),
            ));
        }
        if names.len() > kind.max() {
            return Err(self.error(
                at,
                format!(
                    "{} {}s are more than the reader's limit of {}",
                    names.len(),
                    kind.name(),
                    kind.max()
                ),
            ));
        }
        match kind {
            Kind::State => self.raw.states = names,
            Kind::Action => self.raw.actions = names,
            Kind::Observation => self.raw.observations = names,
        }
        self.declared[k] = true;
        Ok(())
    }

    fn count(&self, kind: Kind) -> usize {
        match kind {
            Kind::State => self.raw.states.len(),
            Kind::Action => self.raw.actions.len(),
            Kind::Observation => self.raw.observations.len(),
        }
    }

    fn require(&self, at: &Token<'a>, kind: Kind) -> Result<()> {
        if self.declared[kind as usize] {
            Ok(())
        } else {
            Err(self.error(
                at,
                format!("{}s must be declared before this line", kind.name()),
            ))
        }
    }

    /// A name, an index or `*`.
    fn spec(&mut self, kind: Kind) -> Result<Spec> {
        let t = self.next()?;
        self.resolve(&t, kind, true)
    }

    fn resolve(&self, t: &Token<'a>, kind: Kind, star: bool) -> Result<Spec> {
        let n = self.count(kind);
        match t.tok {
            Tok::Star if star => Ok(Spec::All),
            Tok::Num(v, true) => {
                if (v as usize) < n {
                    Ok(Spec::One(v as u32))
                } else {
                    Err(self.error(
                        t,
                        format!(
                            "{} {v} is out of range (there are {n}, numbered from 0)",
                            kind.name()
                        ),
                    ))
                }
            }
            Tok::Word(w) if !is_keyword(w) => {
                if let Some(&i) = self.names[kind as usize].get(w) {
                    Ok(Spec::One(i))
                } else if self.names[kind as usize].is_empty() {
                    Err(self.error(
                        t,
                        format!(
                            "{}s were declared by count, so `{w}` is not one of them",
                            kind.name()
                        ),
                    ))
                } else {
                    Err(self.error(t, format!("unknown {} `{w}`", kind.name())))
                }
            }
            other => Err(self.error(
                t,
                format!(
                    "expected {} (a name, a number or `*`), found {}",
                    kind.name(),
                    Self::describe(&other)
                ),
            )),
        }
    }

    fn ensure_tables(&mut self, at: &Token<'a>, with_observations: bool) -> Result<()> {
        self.require(at, Kind::State)?;
        self.require(at, Kind::Action)?;
        if with_observations {
            self.require(at, Kind::Observation)?;
        }
        if !self.allocated {
            let rows = self.raw.states.len().checked_mul(self.raw.actions.len());
            if rows.is_none_or(|r| r > MAX_ROWS) {
                return Err(self.error(
                    at,
                    format!(
                        "{} actions × {} states are more table rows than the reader's limit of {MAX_ROWS}",
                        self.raw.actions.len(),
                        self.raw.states.len()
                    ),
                ));
            }
            self.raw.allocate();
            self.allocated = true;
        }
        Ok(())
    }

    /// Refuses before the work a table entry that would write `rows` rows of `len`
    /// entries each beyond [`MAX_ENTRIES`].
    fn room(&self, at: &Token<'a>, rows: usize, len: usize) -> Result<()> {
        match rows.checked_mul(len) {
            Some(n) if n <= MAX_ENTRIES => Ok(()),
            _ => Err(self.error(
                at,
                format!(
                    "this entry would store {rows} rows of {len} entries, more than the reader's limit of {MAX_ENTRIES} entries"
                ),
            )),
        }
    }

    /// Stores `row` as row `k` of T (`obs` false) or O, keeping the count of entries.
    fn store(
        &mut self,
        at: &Token<'a>,
        obs: bool,
        k: usize,
        row: Vec<(u32, f64)>,
        pos: Option<Position>,
    ) -> Result<()> {
        let (table, positions) = if obs {
            (&mut self.raw.o, &mut self.raw.o_pos)
        } else {
            (&mut self.raw.t, &mut self.raw.t_pos)
        };
        self.entries = self.entries - table[k].len() + row.len();
        table[k] = row;
        positions[k] = pos;
        if self.entries > MAX_ENTRIES {
            return Err(self.error(
                at,
                format!("the T and O tables now hold more than the reader's limit of {MAX_ENTRIES} entries"),
            ));
        }
        Ok(())
    }

    /// Sets entry `j` of row `k` of T or O (0 removes it), keeping the count.
    fn store_entry(
        &mut self,
        at: &Token<'a>,
        obs: bool,
        k: usize,
        j: u32,
        v: f64,
        pos: Option<Position>,
    ) -> Result<()> {
        let (table, positions) = if obs {
            (&mut self.raw.o, &mut self.raw.o_pos)
        } else {
            (&mut self.raw.t, &mut self.raw.t_pos)
        };
        let before = table[k].len();
        set_entry(&mut table[k], j, v);
        self.entries = self.entries - before + table[k].len();
        positions[k] = pos;
        if self.entries > MAX_ENTRIES {
            return Err(self.error(
                at,
                format!("the T and O tables now hold more than the reader's limit of {MAX_ENTRIES} entries"),
            ));
        }
        Ok(())
    }

    /// Exactly `count` numbers (a row or a matrix); `what` names them in errors.
    fn numbers(&mut self, count: usize, what: &str, probabilities: bool) -> Result<Vec<f64>> {
        // Every number takes at least one byte: more than the bytes left cannot follow.
        let left = self.lex.bytes.len() - self.lex.pos + 1;
        if count > left {
            let t = self.peek()?;
            return Err(self.error(
                &t,
                format!("{what} needs {count} numbers, but the file has only {left} bytes left"),
            ));
        }
        let mut out = Vec::with_capacity(count);
        while out.len() < count {
            let t = self.next()?;
            match t.tok {
                Tok::Num(v, _) => {
                    if probabilities && !(0.0..=1.0).contains(&v) {
                        return Err(self.error(&t, format!("{v} is not a probability")));
                    }
                    out.push(v);
                }
                other => {
                    return Err(self.error(
                        &t,
                        format!(
                            "{what} needs {count} numbers, found {} and then {}",
                            out.len(),
                            Self::describe(&other)
                        ),
                    ));
                }
            }
        }
        let t = self.peek()?;
        if let Tok::Num(..) = t.tok {
            return Err(self.error(
                &t,
                format!("{what} has more than the {count} numbers it needs"),
            ));
        }
        Ok(out)
    }

    fn probability(&mut self) -> Result<f64> {
        let (v, t) = self.number("a probability")?;
        if !(0.0..=1.0).contains(&v) {
            return Err(self.error(&t, format!("{v} is not a probability")));
        }
        Ok(v)
    }

    /// A row given as `uniform` or as numbers.
    fn peek_word(&mut self, word: &str) -> Result<bool> {
        let t = self.peek()?;
        if t.tok == Tok::Word(word) {
            self.next()?;
            Ok(true)
        } else {
            Ok(false)
        }
    }

    fn start(&mut self, at: &Token<'a>) -> Result<()> {
        self.require(at, Kind::State)?;
        if self.raw.initial.is_some() {
            return Err(self.error(at, "the start belief is given twice"));
        }
        let ns = self.raw.states.len();
        let pos = Some(self.position(at));
        let t = self.next()?;
        let mode = match t.tok {
            Tok::Colon => None,
            Tok::Word("include") => Some(true),
            Tok::Word("exclude") => Some(false),
            other => {
                return Err(self.error(
                    &t,
                    format!(
                        "expected `:`, `include` or `exclude` after `start`, found {}",
                        Self::describe(&other)
                    ),
                ));
            }
        };
        let mut row: Vec<(u32, f64)> = Vec::new();
        if let Some(include) = mode {
            self.expect_colon(if include {
                "start include"
            } else {
                "start exclude"
            })?;
            let mut listed = vec![false; ns];
            let mut any = false;
            loop {
                let t = self.peek()?;
                match t.tok {
                    Tok::Num(_, true) => {}
                    Tok::Word(w) if !is_keyword(w) => {}
                    _ => break,
                }
                self.next()?;
                if let Spec::One(s) = self.resolve(&t, Kind::State, false)? {
                    listed[s as usize] = true;
                    any = true;
                }
            }
            if !any {
                let t = self.peek()?;
                return Err(self.error(&t, "expected a list of states"));
            }
            let chosen: Vec<u32> = (0..ns as u32)
                .filter(|&s| listed[s as usize] == include)
                .collect();
            if chosen.is_empty() {
                return Err(self.error(at, "`start exclude` leaves no state"));
            }
            let p = 1.0 / chosen.len() as f64;
            row = chosen.into_iter().map(|s| (s, p)).collect();
        } else {
            let t = self.peek()?;
            match t.tok {
                Tok::Word("uniform") => {
                    self.next()?;
                    row = (0..ns as u32).map(|s| (s, 1.0 / ns as f64)).collect();
                }
                Tok::Word(w) if !is_keyword(w) => {
                    self.next()?;
                    if let Spec::One(s) = self.resolve(&t, Kind::State, false)? {
                        row.push((s, 1.0));
                    }
                }
                Tok::Num(..) => {
                    let mut values: Vec<(f64, Token<'a>)> = Vec::new();
                    while let Tok::Num(v, _) = self.peek()?.tok {
                        let t = self.next()?;
                        values.push((v, t));
                    }
                    if values.len() == ns {
                        for (s, (v, t)) in values.iter().enumerate() {
                            if !(0.0..=1.0).contains(v) {
                                return Err(self.error(t, format!("{v} is not a probability")));
                            }
                            set_entry(&mut row, s as u32, *v);
                        }
                    } else if values.len() == 1 && matches!(values[0].1.tok, Tok::Num(_, true)) {
                        if let Spec::One(s) = self.resolve(&values[0].1, Kind::State, false)? {
                            row.push((s, 1.0));
                        }
                    } else {
                        return Err(self.error(
                            &values[0].1,
                            format!(
                                "the start distribution needs {ns} probabilities, found {}",
                                values.len()
                            ),
                        ));
                    }
                }
                other => {
                    return Err(self.error(
                        &t,
                        format!(
                            "expected a start distribution, `uniform` or a state, found {}",
                            Self::describe(&other)
                        ),
                    ));
                }
            }
        }
        self.raw.initial = Some(row);
        self.raw.initial_pos = pos;
        Ok(())
    }

    fn transition(&mut self, at: &Token<'a>) -> Result<()> {
        self.ensure_tables(at, false)?;
        self.expect_colon("T")?;
        self.table(at, false)
    }

    fn observation(&mut self, at: &Token<'a>) -> Result<()> {
        self.ensure_tables(at, true)?;
        self.expect_colon("O")?;
        self.table(at, true)
    }

    /// The body of a `T:` entry (`obs` false: rows over next states) or an `O:` entry
    /// (rows over observations), in its matrix, row or single-entry form.
    fn table(&mut self, at: &Token<'a>, obs: bool) -> Result<()> {
        let pos = Some(self.position(at));
        let ns = self.raw.states.len();
        let na = self.raw.actions.len();
        let width = if obs { self.raw.observations.len() } else { ns };
        let (matrix, row_name) = if obs {
            ("this observation matrix", "this observation row")
        } else {
            ("this transition matrix", "this transition row")
        };
        let a = self.spec(Kind::Action)?;
        let actions = a.range(na);
        if self.peek()?.tok != Tok::Colon {
            // A whole matrix: numbers, `uniform`, or (T only) `identity`.
            let t = self.peek()?;
            if self.peek_word("uniform")? {
                self.room(&t, actions.len() * ns, width)?;
                let p = 1.0 / width as f64;
                let row: Vec<(u32, f64)> = (0..width as u32).map(|j| (j, p)).collect();
                for ai in actions {
                    for s in 0..ns {
                        self.store(&t, obs, ai * ns + s, row.clone(), pos)?;
                    }
                }
            } else if !obs && self.peek_word("identity")? {
                for ai in actions {
                    for s in 0..ns {
                        self.store(&t, obs, ai * ns + s, vec![(s as u32, 1.0)], pos)?;
                    }
                }
            } else {
                let count = ns.saturating_mul(width);
                let m = self.numbers(count, matrix, true)?;
                let rows: Vec<Vec<(u32, f64)>> = m.chunks(width).map(dense_row).collect();
                for ai in actions {
                    for (s, r) in rows.iter().enumerate() {
                        self.store(&t, obs, ai * ns + s, r.clone(), pos)?;
                    }
                }
            }
            return Ok(());
        }
        self.next()?;
        // T: a : s (the start state) or O: a : s' (the state reached).
        let s = self.spec(Kind::State)?;
        let states = s.range(ns);
        if self.peek()?.tok != Tok::Colon {
            let t = self.peek()?;
            let row = if self.peek_word("uniform")? {
                self.room(&t, actions.len() * states.len(), width)?;
                let p = 1.0 / width as f64;
                (0..width as u32).map(|j| (j, p)).collect()
            } else {
                dense_row(&self.numbers(width, row_name, true)?)
            };
            for ai in actions {
                for si in states.clone() {
                    self.store(&t, obs, ai * ns + si, row.clone(), pos)?;
                }
            }
            return Ok(());
        }
        self.next()?;
        let target = if obs {
            self.spec(Kind::Observation)?
        } else {
            self.spec(Kind::State)?
        };
        let t = self.peek()?;
        let p = self.probability()?;
        match target {
            Spec::One(j) => {
                for ai in actions {
                    for si in states.clone() {
                        self.store_entry(&t, obs, ai * ns + si, j, p, pos)?;
                    }
                }
            }
            Spec::All => {
                let row: Vec<(u32, f64)> = if p == 0.0 {
                    Vec::new()
                } else {
                    self.room(&t, actions.len() * states.len(), width)?;
                    (0..width as u32).map(|j| (j, p)).collect()
                };
                for ai in actions {
                    for si in states.clone() {
                        self.store(&t, obs, ai * ns + si, row.clone(), pos)?;
                    }
                }
            }
        }
        Ok(())
    }

    fn reward(&mut self, at: &Token<'a>) -> Result<()> {
        self.ensure_tables(at, false)?;
        let ns = self.raw.states.len();
        self.expect_colon("R")?;
        let a = self.spec(Kind::Action)?.option();
        self.expect_colon("the action of an R entry")?;
        let s = self.spec(Kind::State)?.option();
        if self.peek()?.tok != Tok::Colon {
            // R: a : s  then a |S| × |Ω| matrix.
            let no = self.observation_count_for_rewards(at)?;
            let m = self.numbers(ns * no, "this reward matrix", false)?;
            for (s2, row) in m.chunks(no).enumerate() {
                for (o, &v) in row.iter().enumerate() {
                    self.rules.push(a, s, Some(s2 as u32), Some(o as u32), v);
                }
            }
            return Ok(());
        }
        self.next()?;
        let s2 = self.spec(Kind::State)?.option();
        if self.peek()?.tok != Tok::Colon {
            // R: a : s : s'  then a row over observations.
            let no = self.observation_count_for_rewards(at)?;
            let row = self.numbers(no, "this reward row", false)?;
            for (o, &v) in row.iter().enumerate() {
                self.rules.push(a, s, s2, Some(o as u32), v);
            }
            return Ok(());
        }
        self.next()?;
        let o = if self.declared[Kind::Observation as usize] {
            self.spec(Kind::Observation)?.option()
        } else {
            // An MDP in this format: only `*` may stand for the observation.
            let t = self.next()?;
            if t.tok != Tok::Star {
                return Err(self.error(
                    &t,
                    "the model has no observations, so this entry must end in `* value`",
                ));
            }
            None
        };
        let (v, _) = self.number("a reward value")?;
        self.rules.push(a, s, s2, o, v);
        Ok(())
    }

    fn observation_count_for_rewards(&self, at: &Token<'a>) -> Result<usize> {
        self.require(at, Kind::Observation)?;
        Ok(self.raw.observations.len())
    }
}

fn dense_row(values: &[f64]) -> Vec<(u32, f64)> {
    values
        .iter()
        .enumerate()
        .filter(|e| *e.1 != 0.0)
        .map(|(j, &v)| (j as u32, v))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    const TIGER: &str = "# tiger
discount: 0.95
values: reward
states: tiger-left tiger-right
actions: listen open-left open-right
observations: tiger-left tiger-right
start:
0.5 0.5
T:listen
identity
T:open-left
uniform
T:open-right
uniform
O:listen
0.85 0.15
0.15 0.85
O:open-left
uniform
O:open-right
uniform
R:listen : * : * : * -1
R:open-left : tiger-left : * : * -100
R:open-left : tiger-right : * : * 10
R:open-right : tiger-left : * : * 10
R:open-right : tiger-right : * : * -100
";

    fn parse(text: &str) -> Result<Pomdp> {
        parse_pomdp(text, "test.pomdp", &ModelOptions::default())
    }

    fn parse_err(text: &str) -> String {
        parse(text)
            .expect_err("the text must be rejected")
            .to_string()
    }

    #[test]
    fn tiger_reads_with_every_table() {
        let p = parse(TIGER).unwrap();
        assert_eq!(
            (p.num_states(), p.num_actions(), p.num_observations()),
            (2, 3, 2)
        );
        assert_eq!(p.discount(), 0.95);
        assert_eq!(p.transition_table(0).get(0, 0), 1.0);
        assert_eq!(p.transition_table(1).get(1, 0), 0.5);
        assert_eq!(p.observation_table(0).get(0, 1), 0.15);
        assert_eq!(p.observation_table(2).get(1, 1), 0.5);
        assert_eq!(p.reward(0, 1), -100.0);
        assert_eq!(p.reward(1, 1), 10.0);
        assert_eq!(p.reward(1, 0), -1.0);
        assert_eq!(p.initial_belief().prob(1), 0.5);
    }

    #[test]
    fn counts_indices_wildcards_and_overwrites() {
        let text = "discount: 0.9 values: cost states: 3 actions: 2 observations: 2
start: 2
T: * : * : * 0.0
T: * : 0 : 1 1.0
T: 0 : 1 : 1 1
T: 1 : 1
0.5 0.5 0
T: * : 2 uniform
O: * uniform
O: 1 : 2 : 0 1.0
O: 1 : 2 : 1 0.0
R: * : * : * : * 1
R: 1 : 0 : 1 : * 4
R: 0 : 2 : 2 : 1 10
";
        let p = parse(text).unwrap();
        assert!(p.was_cost_model());
        assert_eq!(p.initial_belief().prob(2), 1.0);
        assert_eq!(p.transition_table(0).get(0, 1), 1.0);
        assert_eq!(p.transition_table(1).get(1, 0), 0.5);
        assert!((p.transition_table(0).get(2, 2) - 1.0 / 3.0).abs() < 1e-15);
        assert_eq!(p.observation_table(1).get(2, 0), 1.0);
        assert_eq!(p.observation_table(1).get(2, 1), 0.0);
        // Costs become negative rewards.
        assert_eq!(p.reward(0, 1), -4.0);
        assert_eq!(p.reward(1, 1), -1.0);
        // R(2, 0): s' uniform over 3 states, the (s' = 2, o = 1) entry (prob 1/3 · 1/2) costs 10.
        let want = -(1.0 / 3.0 * 1.0 + 1.0 / 3.0 * 1.0 + 1.0 / 3.0 * (0.5 * 1.0 + 0.5 * 10.0));
        assert!((p.reward(2, 0) - want).abs() < 1e-12, "{}", p.reward(2, 0));
    }

    #[test]
    fn values_on_the_next_line_and_reward_rows_and_matrices() {
        let text = "discount: 1 states: a b actions: go observations: x y
start include: b
T: go : a : b
1.0
T: go : b : b 1.0
O: go
1 0
0.25 0.75
R: go : a : b
2 6
R: go : b
0 0
8 4
";
        let p = parse(text).unwrap();
        assert_eq!(p.initial_belief().prob(1), 1.0);
        assert_eq!(p.reward(0, 0), 0.25 * 2.0 + 0.75 * 6.0);
        assert_eq!(p.reward(1, 0), 0.25 * 8.0 + 0.75 * 4.0);
        let ex = parse("discount: 0.5 states: a b c actions: 1 observations: 1 start exclude: a T: 0 identity O: 0 uniform").unwrap();
        assert_eq!(ex.initial_belief().prob(0), 0.0);
        assert_eq!(ex.initial_belief().prob(2), 0.5);
    }

    #[test]
    fn errors_name_line_and_column() {
        let e =
            parse_err("discount: 0.95\nstates: 2\nactions: 1\nobservations: 1\nT: 0 : 2 : 0 1.0\n");
        assert!(
            e.starts_with("test.pomdp:5:8: state 2 is out of range"),
            "{e}"
        );
        let e = parse_err(
            "discount: 0.95\nstates: a b\nactions: go\nobservations: 1\nT: go : c : a 1.0\n",
        );
        assert!(e.contains("test.pomdp:5:9: unknown state `c`"), "{e}");
        let e = parse_err(
            "discount: 0.95\nstates: 2\nactions: 1\nobservations: 1\nT: 0\n1 0\n0\nO: 0 uniform",
        );
        assert!(
            e.contains("test.pomdp:8:1: this transition matrix needs 4 numbers, found 3"),
            "{e}"
        );
        let e =
            parse_err("discount: 0.95\nstates: 2\nactions: 1\nobservations: 1\nT: 0 : 0 : 0 1.5\n");
        assert!(e.contains("5:14: 1.5 is not a probability"), "{e}");
        let e =
            parse_err("discount: 0.95 states: 2 actions: 1 observations: 1 T: 0 : 0 0.5 0.5 0.1");
        assert!(
            e.contains("1:70: this transition row has more than the 2 numbers"),
            "{e}"
        );
        let e = parse_err("discount 0.95");
        assert!(e.contains("1:10: expected `:` after `discount`"), "{e}");
        let e = parse_err("states: 2 actions: 1 observations: 1 T: 0 identity O: 0 uniform");
        assert!(e.contains("no `discount:` line"), "{e}");
        let e = parse_err(
            "discount: 0.9 states: 2 actions: 1 observations: 1 T: 0 identity O: 0 uniform\nfoo",
        );
        assert!(e.contains("2:1: expected a declaration"), "{e}");
        let e = parse_err("discount: 0.9 states: a a");
        assert!(e.contains("state `a` is declared twice"), "{e}");
        let e = parse_err("discount: 0.9 states: 2 actions: 1 observations: 1 start: 0.5 0.5 0.5");
        assert!(e.contains("needs 2 probabilities, found 3"), "{e}");
    }

    #[test]
    fn rows_that_do_not_sum_to_one_are_named() {
        let text = "discount: 0.9\nstates: a b\nactions: go\nobservations: x\nT: go : a : b 0.5\nT: go : b : b 1\nO: go uniform\n";
        let e = parse_err(text);
        assert!(
            e.starts_with("test.pomdp:5:1: T: go : a sums to 0.5 instead of 1"),
            "{e}"
        );
        let repaired = parse_pomdp(
            text,
            "t",
            &ModelOptions {
                repair_rows: true,
                ..ModelOptions::default()
            },
        )
        .unwrap();
        assert_eq!(repaired.transition_table(0).get(0, 1), 1.0);
        // An empty row: an error naming the row, or a terminal state when repairing.
        let text = "discount: 0.9\nstates: a b\nactions: go\nobservations: x\nT: go : a : b 1\nO: go uniform\n";
        let e = parse_err(text);
        assert!(
            e.contains("T: go : b sums to 0 instead of 1") && e.contains("terminal"),
            "{e}"
        );
        let repaired = parse_pomdp(
            text,
            "t",
            &ModelOptions {
                repair_rows: true,
                ..ModelOptions::default()
            },
        )
        .unwrap();
        assert_eq!(repaired.terminal_rows(), 1);
        // Six-digit rounding is accepted and made exact.
        let p = parse("discount: 0.9 states: 3 actions: 1 observations: 1 T: 0 : 0 0.333333 0.333333 0.333333 T: 0 : 1 : 1 1 T: 0 : 2 : 2 1 O: 0 uniform").unwrap();
        assert!((p.transition_table(0).row_sum(0) - 1.0).abs() < 1e-15);
    }

    #[test]
    fn a_file_without_observations_reads_as_an_mdp_only_when_allowed() {
        let text = "discount: 0.9 states: 2 actions: 1 T: 0 identity R: 0 : 1 : * : * 1";
        let e = parse_err(text);
        assert!(e.contains("no observations"), "{e}");
        let opts = ModelOptions {
            allow_no_observations: true,
            ..ModelOptions::default()
        };
        let p = parse_pomdp(text, "m", &opts).unwrap();
        assert_eq!(p.reward(1, 0), 1.0);
        assert_eq!(p.num_observations(), 0);
    }
}
