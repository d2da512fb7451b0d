//! The S-expression reader under the PDDL parser: text to a tree of atoms and lists,
//! each node carrying its line and column. Comments (`;` to the end of the line) are
//! skipped; atoms are lower-cased, since PDDL is case-insensitive.
//!
//! Lists may nest at most [`MAX_DEPTH`] levels. The reader itself is iterative, but the
//! parser over the tree, its `Drop`, `Clone` and `Debug` recurse, so the limit is what
//! keeps every walk over a tree (and the stack it needs) bounded.

use crate::TaskError;
use crate::error::clip;

/// The deepest nesting of lists accepted: 256 levels. Real domains need fewer than 10
/// (an `and` of `not`s of atoms is 3); a file nesting deeper is rejected with the place
/// of the first `(` beyond the limit.
pub const MAX_DEPTH: usize = 256;

/// A 1-based position in a file.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct Pos {
    /// 1-based line.
    pub line: u32,
    /// 1-based column (in characters).
    pub column: u32,
}

/// A node of the tree: an atom (a name, variable, keyword or number) or a list.
#[derive(Clone, Debug, PartialEq)]
pub enum SExpr {
    /// A token other than a parenthesis, lower-cased.
    Atom(String, Pos),
    /// A parenthesised list; the position is that of its `(`.
    List(Vec<SExpr>, Pos),
}

impl SExpr {
    /// Where the node starts.
    pub fn pos(&self) -> Pos {
        match self {
            SExpr::Atom(_, p) | SExpr::List(_, p) => *p,
        }
    }

    /// The atom's text, if this is an atom.
    pub fn atom(&self) -> Option<&str> {
        match self {
            SExpr::Atom(s, _) => Some(s),
            SExpr::List(..) => None,
        }
    }

    /// The list's items, if this is a list.
    pub fn list(&self) -> Option<&[SExpr]> {
        match self {
            SExpr::List(items, _) => Some(items),
            SExpr::Atom(..) => None,
        }
    }

    /// A short description for "found ..." messages.
    pub fn describe(&self) -> String {
        match self {
            SExpr::Atom(s, _) => format!("`{}`", clip(s)),
            SExpr::List(items, _) => match items.first().and_then(|h| h.atom()) {
                Some(head) => format!("a list `({} ...)`", clip(head)),
                None => "a list".to_string(),
            },
        }
    }
}

/// Reads exactly one S-expression from `text` (anything but comments after it is an error).
///
/// # Errors
/// [`TaskError::Parse`] naming `file`, line and column: unbalanced parentheses, text after
/// the expression, or lists nested deeper than [`MAX_DEPTH`].
pub fn read(text: &str, file: &str) -> Result<SExpr, TaskError> {
    let mut reader = Reader {
        chars: text.chars().collect(),
        at: 0,
        pos: Pos { line: 1, column: 1 },
        file,
    };
    reader.skip_blank();
    if reader.peek().is_none() {
        return Err(reader.error(reader.pos, "expected `(`, found the end of the file".into()));
    }
    let expr = reader.expr()?;
    reader.skip_blank();
    if reader.peek().is_some() {
        return Err(reader.error(
            reader.pos,
            "expected the end of the file after the closing `)`".into(),
        ));
    }
    Ok(expr)
}

struct Reader<'a> {
    chars: Vec<char>,
    at: usize,
    pos: Pos,
    file: &'a str,
}

impl Reader<'_> {
    fn peek(&self) -> Option<char> {
        self.chars.get(self.at).copied()
    }

    fn bump(&mut self) -> Option<char> {
        let c = self.peek()?;
        self.at += 1;
        // Saturating: a position past 4 G lines or columns is only a worse message.
        if c == '\n' {
            self.pos.line = self.pos.line.saturating_add(1);
            self.pos.column = 1;
        } else {
            self.pos.column = self.pos.column.saturating_add(1);
        }
        Some(c)
    }

    fn skip_blank(&mut self) {
        while let Some(c) = self.peek() {
            if c == ';' {
                while let Some(c) = self.peek() {
                    if c == '\n' {
                        break;
                    }
                    self.bump();
                }
            } else if c.is_whitespace() {
                self.bump();
            } else {
                break;
            }
        }
    }

    fn error(&self, pos: Pos, message: String) -> TaskError {
        TaskError::Parse {
            file: self.file.to_string(),
            line: pos.line,
            column: pos.column,
            message,
        }
    }

    fn expr(&mut self) -> Result<SExpr, TaskError> {
        // Iterative, so deeply nested input cannot overflow the stack.
        let mut stack: Vec<(Vec<SExpr>, Pos)> = Vec::new();
        loop {
            self.skip_blank();
            let start = self.pos;
            let node = match self.peek() {
                None => {
                    let open = stack.last().map(|(_, p)| *p).unwrap_or(start);
                    return Err(self.error(
                        start,
                        format!("expected `)` to close the list opened at line {} column {}, found the end of the file", open.line, open.column),
                    ));
                }
                Some('(') => {
                    if stack.len() >= MAX_DEPTH {
                        return Err(self.error(
                            start,
                            format!("lists nested more than {MAX_DEPTH} levels deep (the reader's limit)"),
                        ));
                    }
                    self.bump();
                    stack.push((Vec::new(), start));
                    continue;
                }
                Some(')') => {
                    self.bump();
                    match stack.pop() {
                        Some((items, p)) => SExpr::List(items, p),
                        None => return Err(self.error(start, "expected `(`, found `)`".into())),
                    }
                }
                Some(_) => {
                    let mut s = String::new();
                    while let Some(c) = self.peek() {
                        if c.is_whitespace() || c == '(' || c == ')' || c == ';' {
                            break;
                        }
                        s.extend(c.to_lowercase());
                        self.bump();
                    }
                    SExpr::Atom(s, start)
                }
            };
            match stack.last_mut() {
                Some((items, _)) => items.push(node),
                None => return Ok(node),
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_nested_lists_with_positions() {
        let e = read("; c\n(Define (A ?x)\n  b)", "f.pddl").unwrap();
        let items = e.list().unwrap();
        assert_eq!(items[0].atom(), Some("define"));
        assert_eq!(items[1].pos(), Pos { line: 2, column: 9 });
        assert_eq!(items[2].atom(), Some("b"));
        assert_eq!(items[2].pos(), Pos { line: 3, column: 3 });
    }

    #[test]
    fn unbalanced_input_names_the_place() {
        let err = read("(define (a)\n", "d.pddl").unwrap_err().to_string();
        assert!(err.starts_with("d.pddl:2:1: expected `)`"), "{err}");
        let err = read("(a))", "d.pddl").unwrap_err().to_string();
        assert!(err.starts_with("d.pddl:1:4:"), "{err}");
    }

    #[test]
    fn nesting_is_limited_and_the_limit_itself_is_accepted() {
        let ok = format!("{}{}", "(".repeat(MAX_DEPTH), ")".repeat(MAX_DEPTH));
        assert!(read(&ok, "f").is_ok());
        let deep = format!("\n  {}{}", "(".repeat(20_000), ")".repeat(20_000));
        let err = read(&deep, "f.pddl").unwrap_err().to_string();
        // The first `(` beyond the limit stands at column 3 + MAX_DEPTH of line 2.
        let at = format!(
            "f.pddl:2:{}: lists nested more than {MAX_DEPTH}",
            3 + MAX_DEPTH
        );
        assert!(err.starts_with(&at), "{err}");
    }
}
