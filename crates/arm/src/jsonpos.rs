//! Finds the line of a field in JSON text from its path (`problems[3].obstacles[0].radius`),
//! so that errors found after parsing (a value out of range) can name the line too.
//!
//! A small scanner over the raw text: it only skips values, it never builds them, and it
//! gives up (returns `None`) on anything it does not understand rather than guess.

enum Step<'a> {
    Key(&'a str),
    Index(usize),
}

/// The steps of a path like `a.b[2].c`; `None` when it is not of that form.
fn steps(path: &str) -> Option<Vec<Step<'_>>> {
    let mut out = Vec::new();
    for part in path.split('.') {
        let (key, mut rest) = match part.find('[') {
            Some(i) => (&part[..i], &part[i..]),
            None => (part, ""),
        };
        if !key.is_empty() {
            out.push(Step::Key(key));
        }
        while let Some(r) = rest.strip_prefix('[') {
            let end = r.find(']')?;
            out.push(Step::Index(r[..end].parse().ok()?));
            rest = &r[end + 1..];
        }
        if !rest.is_empty() {
            return None;
        }
    }
    Some(out)
}

fn skip_ws(b: &[u8], mut i: usize) -> usize {
    while i < b.len() && b[i].is_ascii_whitespace() {
        i += 1;
    }
    i
}

/// The index just past the string starting at `i` (a `"`).
fn skip_string(b: &[u8], mut i: usize) -> Option<usize> {
    i += 1;
    while i < b.len() {
        match b[i] {
            b'\\' => i += 2,
            b'"' => return Some(i + 1),
            _ => i += 1,
        }
    }
    None
}

/// The index just past the value starting at `i`.
fn skip_value(b: &[u8], i: usize) -> Option<usize> {
    match *b.get(i)? {
        b'"' => skip_string(b, i),
        b'{' | b'[' => {
            // Brackets balance outside strings.
            let mut depth = 0usize;
            let mut j = i;
            while j < b.len() {
                match b[j] {
                    b'"' => {
                        j = skip_string(b, j)?;
                        continue;
                    }
                    b'{' | b'[' => depth += 1,
                    b'}' | b']' => {
                        depth -= 1;
                        if depth == 0 {
                            return Some(j + 1);
                        }
                    }
                    _ => {}
                }
                j += 1;
            }
            None
        }
        _ => {
            let mut j = i;
            while j < b.len() && !matches!(b[j], b',' | b'}' | b']') && !b[j].is_ascii_whitespace()
            {
                j += 1;
            }
            (j > i).then_some(j)
        }
    }
}

/// The byte offset of the value at `path` in `text`.
fn offset_of(text: &str, path: &str) -> Option<usize> {
    let b = text.as_bytes();
    let mut i = skip_ws(b, 0);
    for step in steps(path)? {
        match step {
            Step::Key(key) => {
                if *b.get(i)? != b'{' {
                    return None;
                }
                i = skip_ws(b, i + 1);
                loop {
                    if *b.get(i)? != b'"' {
                        return None;
                    }
                    let end = skip_string(b, i)?;
                    let name = &text[i + 1..end - 1];
                    i = skip_ws(b, end);
                    if *b.get(i)? != b':' {
                        return None;
                    }
                    i = skip_ws(b, i + 1);
                    if name == key {
                        break;
                    }
                    i = skip_ws(b, skip_value(b, i)?);
                    if *b.get(i)? != b',' {
                        return None;
                    }
                    i = skip_ws(b, i + 1);
                }
            }
            Step::Index(n) => {
                if *b.get(i)? != b'[' {
                    return None;
                }
                i = skip_ws(b, i + 1);
                for _ in 0..n {
                    i = skip_ws(b, skip_value(b, i)?);
                    if *b.get(i)? != b',' {
                        return None;
                    }
                    i = skip_ws(b, i + 1);
                }
                if *b.get(i)? == b']' {
                    return None;
                }
            }
        }
    }
    Some(i)
}

/// The 1-based line where the value at `path` starts, if the path is found.
pub(crate) fn line_of(text: &str, path: &str) -> Option<usize> {
    offset_of(text, path).map(|o| text.as_bytes()[..o].iter().filter(|&&c| c == b'\n').count() + 1)
}

#[cfg(test)]
mod tests {
    use super::line_of;

    #[test]
    fn finds_nested_fields() {
        let text = "{\n \"a\": [1,\n  {\"x\": \"]}\\\"\", \"y\": 2},\n  3],\n \"b\": {\"c\": [[0],\n [5]]}\n}";
        assert_eq!(line_of(text, "a"), Some(2));
        assert_eq!(line_of(text, "a[1].y"), Some(3));
        assert_eq!(line_of(text, "a[2]"), Some(4));
        assert_eq!(line_of(text, "b.c[1][0]"), Some(6));
        assert_eq!(line_of(text, "a[3]"), None);
        assert_eq!(line_of(text, "z"), None);
        assert_eq!(line_of(text, "a.x"), None);
    }
}
