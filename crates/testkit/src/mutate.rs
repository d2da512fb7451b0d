//! Damage models for fixture files, as proptest strategies and the functions that apply
//! them. Positions are taken modulo the text's length, so every generated edit applies.

use proptest::prelude::*;

/// Up to seven byte edits, each a position and a selector byte for [`mutate_text`].
pub fn byte_edits() -> impl Strategy<Value = Vec<(usize, u8)>> {
    prop::collection::vec((any::<usize>(), any::<u8>()), 1..8)
}

/// Applies byte edits to `text` and returns it as (lossy) UTF-8.
///
/// Each edit `(at, b)` works at `at` modulo the current length; `b % 4` selects what it
/// does: 0 overwrites the byte with a JSON-ish character (a digit, `-`, `.`, `e`, a
/// bracket, a quote, a separator), 1 removes it, 2 inserts a number fragment or a closing
/// bracket, 3 truncates the text there. An empty text stays empty.
pub fn mutate_text(text: &str, edits: &[(usize, u8)]) -> String {
    const OVERWRITE: &[u8; 21] = b"0123456789-.e,[]{}\" :";
    const INSERT: &[u8; 8] = b"9e9-0.,]";
    let mut bytes = text.as_bytes().to_vec();
    for &(at, b) in edits {
        if bytes.is_empty() {
            break;
        }
        let i = at % bytes.len();
        let pick = usize::from(b / 4);
        match b % 4 {
            0 => bytes[i] = OVERWRITE[pick % OVERWRITE.len()],
            1 => {
                bytes.remove(i);
            }
            2 => bytes.insert(i, INSERT[pick % INSERT.len()]),
            _ => bytes.truncate(i),
        }
    }
    String::from_utf8_lossy(&bytes).into_owned()
}

/// One edit of a byte text, with tokens named by their index in a [`TokenMutator`]'s list.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Edit {
    /// Insert token `.1` at position `.0`.
    Insert(usize, usize),
    /// Replace the `.1` bytes from position `.0` by token `.2`.
    Replace(usize, usize, usize),
    /// Delete `.1` bytes from position `.0`.
    Delete(usize, usize),
    /// Repeat the `.1` bytes from position `.0` right after themselves.
    Duplicate(usize, usize),
    /// Overwrite the byte at position `.0` with `.1`.
    Byte(usize, u8),
}

/// Token edits over a file format's own vocabulary (keywords, numbers that break ranges,
/// stray bytes): the strategy of one [`Edit`] and the function that applies a list of them.
#[derive(Clone, Copy, Debug)]
pub struct TokenMutator {
    tokens: &'static [&'static str],
}

impl TokenMutator {
    /// A mutator over `tokens`.
    ///
    /// # Panics
    /// If `tokens` is empty (a test's constant; there is nothing to insert).
    pub const fn new(tokens: &'static [&'static str]) -> Self {
        assert!(!tokens.is_empty(), "a token mutator needs tokens");
        Self { tokens }
    }

    /// One edit: an insertion, a replacement of up to 11 bytes, a deletion of up to 39, a
    /// duplication of up to 199, or a single byte, each equally likely.
    pub fn edit(&self) -> impl Strategy<Value = Edit> + use<> {
        let n = self.tokens.len();
        prop_oneof![
            (any::<usize>(), 0..n).prop_map(|(a, t)| Edit::Insert(a, t)),
            (any::<usize>(), 1usize..12, 0..n).prop_map(|(a, n, t)| Edit::Replace(a, n, t)),
            (any::<usize>(), 1usize..40).prop_map(|(a, n)| Edit::Delete(a, n)),
            (any::<usize>(), 1usize..200).prop_map(|(a, n)| Edit::Duplicate(a, n)),
            (any::<usize>(), any::<u8>()).prop_map(|(a, b)| Edit::Byte(a, b)),
        ]
    }

    /// Applies `edits` to `text` in order (positions modulo the length plus one, so an
    /// insertion may land at the end; token indices modulo the number of tokens).
    pub fn mutate(&self, text: &[u8], edits: &[Edit]) -> Vec<u8> {
        let mut v = text.to_vec();
        let token = |t: usize| self.tokens[t % self.tokens.len()].bytes();
        for e in edits {
            let at = |a: usize, v: &Vec<u8>| if v.is_empty() { 0 } else { a % (v.len() + 1) };
            match *e {
                Edit::Insert(a, t) => {
                    let i = at(a, &v);
                    v.splice(i..i, token(t));
                }
                Edit::Replace(a, n, t) => {
                    let i = at(a, &v);
                    let j = (i + n).min(v.len());
                    v.splice(i..j, token(t));
                }
                Edit::Delete(a, n) => {
                    let i = at(a, &v);
                    let j = (i + n).min(v.len());
                    v.drain(i..j);
                }
                Edit::Duplicate(a, n) => {
                    let i = at(a, &v);
                    let j = (i + n).min(v.len());
                    let piece = v[i..j].to_vec();
                    v.splice(j..j, piece);
                }
                Edit::Byte(a, b) => {
                    if !v.is_empty() {
                        let i = a % v.len();
                        v[i] = b;
                    }
                }
            }
        }
        v
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn byte_edits_do_what_their_selector_says() {
        assert_eq!(mutate_text("abc", &[(1, 0)]), "a0c");
        assert_eq!(mutate_text("abc", &[(4, 1)]), "ac");
        assert_eq!(mutate_text("abc", &[(0, 2)]), "9abc");
        assert_eq!(mutate_text("abc", &[(2, 3)]), "ab");
        assert_eq!(mutate_text("", &[(2, 0)]), "");
    }

    #[test]
    fn token_edits_do_what_they_say() {
        let m = TokenMutator::new(&["XY"]);
        assert_eq!(m.mutate(b"abc", &[Edit::Insert(3, 0)]), b"abcXY");
        assert_eq!(m.mutate(b"abcd", &[Edit::Replace(1, 2, 0)]), b"aXYd");
        assert_eq!(m.mutate(b"abcd", &[Edit::Delete(1, 9)]), b"a");
        assert_eq!(m.mutate(b"abcd", &[Edit::Duplicate(1, 2)]), b"abcbcd");
        assert_eq!(m.mutate(b"abcd", &[Edit::Byte(5, b'!')]), b"a!cd");
        assert_eq!(m.mutate(b"", &[Edit::Insert(7, 0)]), b"XY");
    }
}
