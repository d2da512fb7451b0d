//! The S-expression reader under the PDDL parser: text to a tree of atoms and lists,
//! each node carrying its line and column. Comments (`;` to the end of the line) are
//! skipped; atoms are lower-cased, since PDDL is case-insensitive.

use crate::TampError;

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
            SExpr::Atom(s, _) => format!("`{s}`"),
            SExpr::List(items, _) => match items.first().and_then(|h| h.atom()) {
                Some(head) => format!("a list `({head} ...)`"),
                None => "a list".to_string(),
            },
        }
    }
}

/// Reads exactly one S-expression from `text` (anything but comments after it is an error).
pub fn read(text: &str, file: &str) -> Result<SExpr, TampError> {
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
        if c == '\n' {
            self.pos.line += 1;
            self.pos.column = 1;
        } else {
            self.pos.column += 1;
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

    fn error(&self, pos: Pos, message: String) -> TampError {
        TampError::Parse {
            file: self.file.to_string(),
            line: pos.line,
            column: pos.column,
            message,
        }
    }

    fn expr(&mut self) -> Result<SExpr, TampError> {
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
}
