//! Numbers and tokens as error messages show them.
//!
//! Messages echo what the user wrote, so a mistake can be found; they must stay short
//! and readable however wild the input: a 100 KB token is cut to its start, `1e300` is
//! not spelt out in 301 digits.

use crate::Real;
use std::fmt;

/// The longest token echoed whole, in characters.
pub const MAX_ECHO_CHARS: usize = 48;

/// A number for a message: plain decimal between 10⁻⁴ and 10⁹ in magnitude (as Rust
/// prints it, shortest round-trip digits), scientific notation otherwise; `-0` is `0`.
///
/// ```
/// use piano_cspace::text::Num;
/// assert_eq!(Num(2.5).to_string(), "2.5");
/// assert_eq!(Num(1e300).to_string(), "1e300");
/// assert_eq!(Num(-0.0).to_string(), "0");
/// assert_eq!(Num(f64::NAN).to_string(), "NaN");
/// ```
#[derive(Clone, Copy, Debug)]
pub struct Num(pub Real);

impl fmt::Display for Num {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let x = self.0;
        let a = x.abs();
        if x == 0.0 {
            f.write_str("0")
        } else if !x.is_finite() || (1e-4..1e9).contains(&a) {
            write!(f, "{x}")
        } else {
            write!(f, "{x:e}")
        }
    }
}

/// A token for a message, in double quotes with Rust's escapes; cut after
/// [`MAX_ECHO_CHARS`] characters with the total length noted.
///
/// ```
/// use piano_cspace::text::Quoted;
/// assert_eq!(Quoted("abc").to_string(), "\"abc\"");
/// let long = "x".repeat(100_000);
/// let shown = Quoted(&long).to_string();
/// assert!(shown.len() < 100 && shown.ends_with("(100000 bytes)"));
/// ```
#[derive(Clone, Copy, Debug)]
pub struct Quoted<'a>(pub &'a str);

impl fmt::Display for Quoted<'_> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.0.char_indices().nth(MAX_ECHO_CHARS) {
            None => write!(f, "{:?}", self.0),
            Some((cut, _)) => write!(f, "{:?}… ({} bytes)", &self.0[..cut], self.0.len()),
        }
    }
}

/// [`Quoted`] as an owned string.
pub fn quoted(token: &str) -> String {
    Quoted(token).to_string()
}

/// A list of numbers as `[a, b, c]`, each shown by [`Num`].
pub fn nums(values: &[Real]) -> String {
    let inner: Vec<String> = values.iter().map(|&v| Num(v).to_string()).collect();
    format!("[{}]", inner.join(", "))
}

/// The longest run of non-blank characters a message keeps whole; longer runs (a token
/// echoed by a parser, never a real file path) are cut by [`cap_tokens`].
pub const MAX_RUN_CHARS: usize = 256;

/// `message` with every run of non-blank characters longer than [`MAX_RUN_CHARS`] cut to
/// its first [`MAX_ECHO_CHARS`] characters and the run's length in bytes: the last line
/// of defence for messages that echo input through a third-party parser.
///
/// ```
/// use piano_cspace::text::cap_tokens;
/// let m = format!("unknown variant `{}`, expected `R2`", "y".repeat(100_000));
/// let capped = cap_tokens(&m);
/// assert!(capped.len() < 200 && capped.ends_with("expected `R2`"));
/// assert_eq!(cap_tokens("a b  c"), "a b  c");
/// ```
pub fn cap_tokens(message: &str) -> String {
    let mut out = String::with_capacity(message.len().min(4096));
    let mut rest = message;
    while !rest.is_empty() {
        let blank = rest
            .find(|c: char| !c.is_whitespace())
            .unwrap_or(rest.len());
        out.push_str(&rest[..blank]);
        rest = &rest[blank..];
        let run = rest.find(char::is_whitespace).unwrap_or(rest.len());
        let token = &rest[..run];
        match token.char_indices().nth(MAX_RUN_CHARS) {
            None => out.push_str(token),
            Some(_) => {
                let cut = token
                    .char_indices()
                    .nth(MAX_ECHO_CHARS)
                    .map_or(token.len(), |(i, _)| i);
                out.push_str(&token[..cut]);
                out.push_str(&format!("…({} bytes)", token.len()));
            }
        }
        rest = &rest[run..];
    }
    out
}

/// A number with `digits` decimals for reports (`{:.4}`), in scientific notation from
/// 10⁹ up (a length of 3·10³⁰⁰ is not written out in 301 digits); `-0` is `0`.
///
/// ```
/// use piano_cspace::text::Fixed;
/// assert_eq!(Fixed(2.5, 4).to_string(), "2.5000");
/// assert_eq!(Fixed(3e300, 4).to_string(), "3.0000e300");
/// assert_eq!(Fixed(-0.0, 4).to_string(), "0.0000");
/// ```
#[derive(Clone, Copy, Debug)]
pub struct Fixed(pub Real, pub usize);

impl fmt::Display for Fixed {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let (x, p) = (self.0 + 0.0, self.1);
        if !x.is_finite() || x.abs() < 1e9 {
            write!(f, "{x:.p$}")
        } else {
            write!(f, "{x:.p$e}")
        }
    }
}
