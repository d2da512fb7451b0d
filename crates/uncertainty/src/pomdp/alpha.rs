//! α-vector value functions and policies, and their file format (SARSOP's `.policy`
//! XML).
//!
//! A set Γ of α-vectors, each tagged with an action, represents the piecewise-linear
//! convex value function `V(b) = max_{α∈Γ} α·b`; the policy does the action of the
//! maximising vector. Every solver of this crate except POMCP produces one.
//!
//! ## File format
//!
//! The same XML that SARSOP's `pomdpsol` writes and `pomdpsim` reads, so policies move
//! between the two programs in both directions:
//!
//! ```xml
//! <?xml version="1.0" encoding="ISO-8859-1"?>
//! <Policy version="0.1" type="value" model="tiger.95.POMDP" xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="policyx.xsd">
//! <AlphaVector vectorLength="2" numObsValue="1" numVectors="2">
//! <Vector action="0" obsValue="0">19.3711 19.3711 </Vector>
//! <SparseVector action="1" obsValue="0"><Entry>1 28.4</Entry></SparseVector>
//! </AlphaVector> </Policy>
//! ```
//!
//! `vectorLength` is the number of states, `action` a 0-based action index; a
//! `SparseVector` lists only its non-zero entries. `obsValue` is SARSOP's index of the
//! fully observed part of a factored (MOMDP) model; for a flat `.pomdp` model it is
//! always 0 and `numObsValue` 1, and piano rejects anything else. piano writes each value
//! with the fewest digits that read the same `f64` back, and a vector sparse when at
//! least half its entries are zero, so a policy read back is the same policy.
//!
//! ## Size
//!
//! Three things keep a policy file small, none of which changes the policy:
//!
//! - **Pruning**: the solvers drop every vector that another one dominates entry by
//!   entry ([`AlphaPolicy::prune_dominated`]) before they return, so no vector the greedy
//!   controller could never need is written. (Vectors that are merely never best at the
//!   beliefs a solver happened to see are *kept*: other vectors' plans may continue with
//!   them, and dropping them broke the bound of issue 21.)
//! - **Sparse vectors**, as above.
//! - **gzip**: [`PolicyEncoding::XmlGzip`] (a file name ending in `.gz`) compresses the
//!   XML; the readers recognise gzip by its magic bytes.
//!
//! SARSOP's `pomdpsim` reads only plain XML, and (in its public source) scans each
//! `<Entry>` value with a `float` conversion into a `double`, so it misreads sparse
//! vectors; SARSOP's own solver writes dense `<Vector>`s only.
//!
//! The readers hold at most [`MAX_POLICY_TEXT_BYTES`] of (unpacked) text, checked while
//! reading, and at most [`MAX_POLICY_VALUES`] values.

use crate::error::{Position, Result, UncertaintyError};
use crate::pomdp::{Belief, Pomdp};
use std::fmt::Write as _;
use std::io::{Read, Write};

/// Most values (vectors × `vectorLength`) a `.policy` file may hold: 2²⁶, 512 MiB of
/// `f64`. The reader checks it before allocating each vector, since a `SparseVector`
/// of a few bytes stands for `vectorLength` values; a dense `<Vector>` must also fit its
/// values in the bytes left. (RockSample(7,8)'s 60-s policy of issue 21 held 2¹⁵·⁰.)
pub const MAX_POLICY_VALUES: usize = 1 << 26;

/// One α-vector: the value of following some conditional plan that starts with
/// `action`, as a linear function of the belief.
#[derive(Clone, Debug, PartialEq)]
pub struct AlphaVector {
    /// The plan's first action.
    pub action: usize,
    /// The plan's value in each state.
    pub values: Vec<f64>,
}

impl AlphaVector {
    /// `α · b`.
    #[inline]
    pub fn dot(&self, b: &Belief) -> f64 {
        b.dot(&self.values)
    }
}

/// A set of α-vectors: a value function and the policy it induces.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct AlphaPolicy {
    /// The vectors.
    pub vectors: Vec<AlphaVector>,
}

impl AlphaPolicy {
    /// A policy from vectors.
    pub fn new(vectors: Vec<AlphaVector>) -> Self {
        AlphaPolicy { vectors }
    }

    /// `max_α α·b` and the index of the maximising vector (`None` when empty).
    pub fn best(&self, b: &Belief) -> Option<(usize, f64)> {
        let mut best: Option<(usize, f64)> = None;
        for (i, a) in self.vectors.iter().enumerate() {
            let v = a.dot(b);
            if best.is_none_or(|(_, bv)| v > bv) {
                best = Some((i, v));
            }
        }
        best
    }

    /// `V(b) = max_α α·b` (−∞ when empty).
    pub fn value(&self, b: &Belief) -> f64 {
        self.best(b).map_or(f64::NEG_INFINITY, |x| x.1)
    }

    /// The action of the maximising vector.
    ///
    /// # Panics
    /// When the policy has no vectors.
    pub fn action(&self, b: &Belief) -> usize {
        self.vectors[self.best(b).expect("an empty policy has no action").0].action
    }

    /// Removes every vector that another one dominates entry by entry (`α ≤ β`
    /// everywhere; of equal vectors the first stays). Returns how many went.
    ///
    /// # Guarantees
    /// `V(b)` is unchanged at every belief, and the greedy policy still earns what the
    /// value function promises: wherever the dropped α would have been used, β is worth
    /// at least as much and its own plan keeps its promise.
    ///
    /// # Complexity
    /// `O(n²)` pair tests of `O(|S|)` each, most ending at the first entry that differs.
    pub fn prune_dominated(&mut self) -> usize {
        let n = self.vectors.len();
        let mut keep = vec![true; n];
        // Each vector's best state: a ≤ b must hold there first. Vectors that agree on
        // most states (RockSample's share their values away from the robot's cell) differ
        // at their best states, so this probe settles most pairs in O(1).
        let peak: Vec<usize> = self
            .vectors
            .iter()
            .map(|v| {
                (0..v.values.len())
                    .max_by(|&x, &y| v.values[x].total_cmp(&v.values[y]))
                    .unwrap_or(0)
            })
            .collect();
        let (vectors, peak_ref) = (&self.vectors, &peak);
        // `le(i, j)`: vector i ≤ vector j everywhere.
        let le = |i: usize, j: usize| {
            let (a, b) = (&vectors[i].values, &vectors[j].values);
            let probe = |k: usize| a.get(k).zip(b.get(k)).is_none_or(|(x, y)| x <= y);
            probe(peak_ref[i]) && probe(peak_ref[j]) && a.iter().zip(b.iter()).all(|(x, y)| x <= y)
        };
        for i in 0..n {
            if !keep[i] {
                continue;
            }
            for j in (i + 1)..n {
                if !keep[j] {
                    continue;
                }
                if le(j, i) {
                    keep[j] = false;
                } else if le(i, j) {
                    keep[i] = false;
                    break;
                }
            }
        }
        let mut k = keep.iter();
        self.vectors.retain(|_| *k.next().unwrap());
        n - self.vectors.len()
    }

    /// Checks that the policy fits `pomdp` (vector lengths and action indices).
    ///
    /// # Errors
    /// [`UncertaintyError::PolicyMismatch`] naming the first misfit.
    pub fn check(&self, pomdp: &Pomdp) -> Result<()> {
        if self.vectors.is_empty() {
            return Err(UncertaintyError::PolicyMismatch(
                "the policy has no vectors".into(),
            ));
        }
        for (i, v) in self.vectors.iter().enumerate() {
            if v.values.len() != pomdp.num_states() {
                return Err(UncertaintyError::PolicyMismatch(format!(
                    "vector {i} has {} entries but the model has {} states",
                    v.values.len(),
                    pomdp.num_states()
                )));
            }
            if v.action >= pomdp.num_actions() {
                return Err(UncertaintyError::PolicyMismatch(format!(
                    "vector {i} has action {} but the model has {} actions",
                    v.action,
                    pomdp.num_actions()
                )));
            }
        }
        Ok(())
    }

    /// The policy in SARSOP's XML format; `model` is written into the `model` attribute.
    pub fn to_xml(&self, model: &str) -> String {
        let mut out = Vec::new();
        self.write_xml(model, &mut out)
            .expect("writing into memory cannot fail");
        String::from_utf8(out).expect("the writer writes ASCII and the escaped model name")
    }

    /// Writes the policy in SARSOP's XML format to `out` (see the notes of this module on
    /// sparse vectors and digits), without building the text in memory first.
    ///
    /// # Errors
    /// Whatever `out` returns.
    pub fn write_xml<W: Write>(&self, model: &str, out: &mut W) -> std::io::Result<()> {
        let n = self.vectors.first().map_or(0, |v| v.values.len());
        out.write_all(b"<?xml version=\"1.0\" encoding=\"ISO-8859-1\"?>\n")?;
        writeln!(
            out,
            "<Policy version=\"0.1\" type=\"value\" model=\"{}\" xmlns:xsi=\"http://www.w3.org/2001/XMLSchema-instance\" xsi:noNamespaceSchemaLocation=\"policyx.xsd\">",
            xml_escape(model)
        )?;
        writeln!(
            out,
            "<AlphaVector vectorLength=\"{n}\" numObsValue=\"1\" numVectors=\"{}\">",
            self.vectors.len()
        )?;
        let mut line = String::new();
        for v in &self.vectors {
            line.clear();
            // Sparse where at least half the entries are zero: an <Entry> costs about
            // twice a dense value.
            let zeros = v.values.iter().filter(|x| **x == 0.0).count();
            if 2 * zeros >= v.values.len() && !v.values.is_empty() {
                let _ = write!(
                    line,
                    "<SparseVector action=\"{}\" obsValue=\"0\">",
                    v.action
                );
                for (i, x) in v.values.iter().enumerate() {
                    // -0.0 == 0.0, but it is written, so that it reads back bit for bit.
                    if *x != 0.0 || x.is_sign_negative() {
                        let _ = write!(line, "<Entry>{i} {x:?}</Entry>");
                    }
                }
                line.push_str("</SparseVector>\n");
            } else {
                let _ = write!(line, "<Vector action=\"{}\" obsValue=\"0\">", v.action);
                for x in &v.values {
                    let _ = write!(line, "{x:?} ");
                }
                line.push_str("</Vector>\n");
            }
            out.write_all(line.as_bytes())?;
        }
        out.write_all(b"</AlphaVector> </Policy>\n")
    }

    /// Writes the policy in `encoding` to `out` and returns the number of bytes written
    /// (after compression).
    ///
    /// # Errors
    /// Whatever `out` returns.
    pub fn write_encoded<W: Write>(
        &self,
        model: &str,
        encoding: PolicyEncoding,
        out: W,
    ) -> std::io::Result<u64> {
        let mut counted = CountingWriter {
            inner: std::io::BufWriter::with_capacity(1 << 16, out),
            bytes: 0,
        };
        match encoding {
            PolicyEncoding::Xml => self.write_xml(model, &mut counted)?,
            PolicyEncoding::XmlGzip => {
                let mut gz =
                    flate2::write::GzEncoder::new(&mut counted, flate2::Compression::default());
                self.write_xml(model, &mut gz)?;
                gz.finish()?;
            }
        }
        counted.flush()?;
        Ok(counted.bytes)
    }

    /// Reads a policy from the bytes of a `.policy` file: SARSOP's XML, or that XML
    /// gzip-compressed (recognised by the gzip magic bytes, whatever the file name). The
    /// text, once unpacked, may be at most [`MAX_POLICY_TEXT_BYTES`] long; the limit is
    /// checked while unpacking, so a small compressed file cannot expand without bound.
    ///
    /// # Errors
    /// An oversized, corrupt or non-UTF-8 stream (naming `file`), or anything
    /// [`AlphaPolicy::from_xml`] refuses.
    pub fn from_bytes(bytes: &[u8], file: &str) -> Result<Self> {
        let text = policy_text(bytes, file, None, MAX_POLICY_TEXT_BYTES)?;
        Self::from_xml(&text, file)
    }

    /// Reads a `.policy` or `.policy.gz` file (see [`AlphaPolicy::from_bytes`]). Memory
    /// stays bounded: at most [`MAX_POLICY_TEXT_BYTES`] of text (the file's length is
    /// checked before reading, the unpacked length while unpacking) plus at most
    /// [`MAX_POLICY_VALUES`] stored values.
    ///
    /// # Errors
    /// The file cannot be read, is too long, or its content is refused (the error names
    /// the file, and for syntax errors line and column).
    pub fn read_file(path: impl AsRef<std::path::Path>) -> Result<Self> {
        let path = path.as_ref();
        let name = path.display().to_string();
        let io = |e| UncertaintyError::Io {
            path: name.clone(),
            source: e,
        };
        let file = std::fs::File::open(path).map_err(io)?;
        let len = file.metadata().map_err(io)?.len();
        let text = policy_text(
            std::io::BufReader::new(file),
            &name,
            Some(len),
            MAX_POLICY_TEXT_BYTES,
        )?;
        Self::from_xml(&text, &name)
    }

    /// Reads SARSOP's XML policy format; `file` names the source in errors. The entry
    /// point for fuzzing: it never panics and stores at most [`MAX_POLICY_VALUES`] values.
    ///
    /// # Errors
    /// Malformed XML, a missing attribute, a vector of the wrong length, a number that
    /// does not parse, or a factored (MOMDP) policy, each with line and column.
    pub fn from_xml(text: &str, file: &str) -> Result<Self> {
        let mut r = XmlReader { text, pos: 0, file };
        let mut vectors = Vec::new();
        let mut length: Option<usize> = None;
        let mut declared: Option<usize> = None;
        while let Some(tag) = r.next_tag()? {
            match tag.name {
                "AlphaVector" if !tag.closing => {
                    length = Some(r.usize_attr(&tag, "vectorLength")?);
                    declared = Some(r.usize_attr(&tag, "numVectors")?);
                    if let Some(k) = tag.attr("numObsValue")
                        && k.trim() != "1"
                    {
                        return Err(r.error(tag.at, "a factored (MOMDP) policy with numObsValue other than 1 does not fit a .pomdp model"));
                    }
                }
                "Vector" | "SparseVector" if !tag.closing => {
                    let Some(n) = length else {
                        return Err(r.error(tag.at, "a vector before the <AlphaVector> element"));
                    };
                    let action = r.usize_attr(&tag, "action")?;
                    if let Some(o) = tag.attr("obsValue")
                        && o.trim() != "0"
                    {
                        return Err(r.error(
                            tag.at,
                            "obsValue other than 0 belongs to a factored (MOMDP) policy",
                        ));
                    }
                    let stored = vectors.len().checked_mul(n).and_then(|v| v.checked_add(n));
                    if stored.is_none_or(|v| v > MAX_POLICY_VALUES) {
                        return Err(r.error(
                            tag.at,
                            format!(
                                "vector {} of length {n} takes the policy beyond the reader's limit of {MAX_POLICY_VALUES} values",
                                vectors.len()
                            ),
                        ));
                    }
                    let values = if tag.name == "Vector" {
                        let (body, at) = r.body("Vector")?;
                        // Each value takes at least two bytes ("0 ").
                        let mut values = Vec::with_capacity(n.min(body.len() / 2 + 1));
                        for (word, wat) in words(body, at) {
                            values.push(
                                word.parse::<f64>().map_err(|_| {
                                    r.error(wat, format!("`{word}` is not a number"))
                                })?,
                            );
                        }
                        if values.len() != n {
                            return Err(r.error(
                                tag.at,
                                format!(
                                    "this vector has {} values but vectorLength is {n}",
                                    values.len()
                                ),
                            ));
                        }
                        values
                    } else {
                        let mut values = vec![0.0; n];
                        if !tag.self_closing {
                            loop {
                                let Some(entry) = r.next_tag()? else {
                                    return Err(r.error(
                                        text.len(),
                                        "the file ends inside a <SparseVector>",
                                    ));
                                };
                                if entry.name == "SparseVector" && entry.closing {
                                    break;
                                }
                                if entry.name != "Entry" || entry.closing {
                                    return Err(r.error(
                                        entry.at,
                                        format!("unexpected <{}> in a <SparseVector>", entry.name),
                                    ));
                                }
                                let (body, at) = r.body("Entry")?;
                                let w: Vec<(&str, usize)> = words(body, at).collect();
                                if w.len() != 2 {
                                    return Err(
                                        r.error(at, "an <Entry> holds a state index and a value")
                                    );
                                }
                                let i: usize = w[0]
                                    .0
                                    .parse()
                                    .map_err(|_| r.error(w[0].1, "not a state index"))?;
                                if i >= n {
                                    return Err(r.error(
                                        w[0].1,
                                        format!("state {i} is out of range (vectorLength {n})"),
                                    ));
                                }
                                values[i] = w[1].0.parse().map_err(|_| {
                                    r.error(w[1].1, format!("`{}` is not a number", w[1].0))
                                })?;
                            }
                        }
                        values
                    };
                    vectors.push(AlphaVector { action, values });
                }
                _ => {}
            }
        }
        if length.is_none() {
            return Err(r.error(0, "no <AlphaVector> element: not a SARSOP policy file"));
        }
        if declared.is_some_and(|d| d != vectors.len()) {
            return Err(r.error(
                0,
                format!(
                    "numVectors is {} but the file holds {} vectors",
                    declared.unwrap(),
                    vectors.len()
                ),
            ));
        }
        Ok(AlphaPolicy { vectors })
    }
}

/// Most bytes of XML a policy file may hold once unpacked: 2³⁰ (1 GiB). RockSample(7,8)'s
/// 60-s policy of issue 21 was 589 MB of XML before its vectors were pruned and
/// compressed; [`MAX_POLICY_VALUES`] bounds what the text may expand to.
pub const MAX_POLICY_TEXT_BYTES: u64 = 1 << 30;

/// How [`AlphaPolicy::write_encoded`] writes a policy.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PolicyEncoding {
    /// SARSOP's XML, as `pomdpsol` writes it.
    Xml,
    /// The same XML, gzip-compressed (a `.policy.gz` file; unpack it with `gunzip` for
    /// SARSOP's tools, which read plain XML only).
    XmlGzip,
}

impl PolicyEncoding {
    /// The encoding a file name asks for: gzip when it ends in `.gz`, else plain XML.
    pub fn for_path(path: &std::path::Path) -> Self {
        match path.extension() {
            Some(e) if e.eq_ignore_ascii_case("gz") => PolicyEncoding::XmlGzip,
            _ => PolicyEncoding::Xml,
        }
    }
}

struct CountingWriter<W: Write> {
    inner: W,
    bytes: u64,
}

impl<W: Write> Write for CountingWriter<W> {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        let n = self.inner.write(buf)?;
        self.bytes += n as u64;
        Ok(n)
    }
    fn flush(&mut self) -> std::io::Result<()> {
        self.inner.flush()
    }
}

/// The XML text of a policy file read from `source` (gzip unpacked), at most
/// [`MAX_POLICY_TEXT_BYTES`]; `len` is the file's length when known.
fn policy_text<R: std::io::BufRead>(
    mut source: R,
    file: &str,
    len: Option<u64>,
    max: u64,
) -> Result<String> {
    let io = |e| UncertaintyError::Io {
        path: file.to_string(),
        source: e,
    };
    let invalid = |m: String| io(std::io::Error::new(std::io::ErrorKind::InvalidData, m));
    let too_long = |what: &str| {
        invalid(format!(
            "the policy {what} more than {max} bytes ({} MiB), the reader's limit",
            max >> 20
        ))
    };
    let gzip = source.fill_buf().map_err(io)?.starts_with(&[0x1f, 0x8b]);
    let mut out = Vec::new();
    // One byte more than the limit tells an oversized stream from one that fits.
    let limit = max + 1;
    if gzip {
        flate2::bufread::MultiGzDecoder::new(source)
            .take(limit)
            .read_to_end(&mut out)
            .map_err(io)?;
        if out.len() as u64 > max {
            return Err(too_long("unpacks to"));
        }
    } else {
        if len.is_some_and(|l| l > max) {
            return Err(too_long("file holds"));
        }
        source.take(limit).read_to_end(&mut out).map_err(io)?;
        if out.len() as u64 > max {
            return Err(too_long("file holds"));
        }
    }
    String::from_utf8(out).map_err(|e| invalid(format!("not UTF-8 text: {e}")))
}

fn xml_escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('"', "&quot;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

fn words(body: &str, at: usize) -> impl Iterator<Item = (&str, usize)> {
    let base = body.as_ptr() as usize;
    body.split_ascii_whitespace()
        .map(move |w| (w, at + (w.as_ptr() as usize - base)))
}

struct Tag<'a> {
    name: &'a str,
    closing: bool,
    self_closing: bool,
    attrs: Vec<(&'a str, &'a str)>,
    at: usize,
}

impl<'a> Tag<'a> {
    fn attr(&self, key: &str) -> Option<&'a str> {
        self.attrs.iter().find(|a| a.0 == key).map(|a| a.1)
    }
}

struct XmlReader<'a> {
    text: &'a str,
    pos: usize,
    file: &'a str,
}

impl<'a> XmlReader<'a> {
    fn error(&self, at: usize, message: impl Into<String>) -> UncertaintyError {
        let before = &self.text[..at.min(self.text.len())];
        let line = before.matches('\n').count() + 1;
        let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
        UncertaintyError::Parse {
            file: self.file.to_string(),
            position: Position { line, column },
            message: message.into(),
        }
    }

    /// The next element tag (skipping the XML declaration, comments and text).
    fn next_tag(&mut self) -> Result<Option<Tag<'a>>> {
        loop {
            let Some(off) = self.text[self.pos..].find('<') else {
                return Ok(None);
            };
            let at = self.pos + off;
            let rest = &self.text[at..];
            if rest.starts_with("<?") || rest.starts_with("<!") {
                let end = if rest.starts_with("<!--") {
                    rest.find("-->").map(|e| e + 3)
                } else {
                    rest.find('>').map(|e| e + 1)
                };
                let Some(end) = end else {
                    return Err(self.error(at, "unterminated markup"));
                };
                self.pos = at + end;
                continue;
            }
            let Some(end) = rest.find('>') else {
                return Err(self.error(at, "unterminated tag"));
            };
            let inner = &rest[1..end];
            self.pos = at + end + 1;
            let closing = inner.starts_with('/');
            let self_closing = inner.ends_with('/');
            let inner = inner.trim_start_matches('/').trim_end_matches('/');
            let name_end = inner
                .find(|c: char| c.is_whitespace())
                .unwrap_or(inner.len());
            let name = &inner[..name_end];
            let mut attrs = Vec::new();
            let mut s = &inner[name_end..];
            loop {
                s = s.trim_start();
                if s.is_empty() {
                    break;
                }
                let Some(eq) = s.find('=') else {
                    return Err(self.error(at, format!("malformed attributes in <{name}>")));
                };
                let key = s[..eq].trim();
                let v = s[eq + 1..].trim_start();
                let quote = v.chars().next().filter(|c| *c == '"' || *c == '\'');
                let Some(q) = quote else {
                    return Err(
                        self.error(at, format!("attribute `{key}` of <{name}> is not quoted"))
                    );
                };
                let Some(close) = v[1..].find(q) else {
                    return Err(
                        self.error(at, format!("attribute `{key}` of <{name}> is not closed"))
                    );
                };
                attrs.push((key, &v[1..1 + close]));
                s = &v[close + 2..];
            }
            return Ok(Some(Tag {
                name,
                closing,
                self_closing,
                attrs,
                at,
            }));
        }
    }

    fn usize_attr(&self, tag: &Tag<'a>, key: &str) -> Result<usize> {
        let v = tag.attr(key).ok_or_else(|| {
            self.error(tag.at, format!("<{}> has no `{key}` attribute", tag.name))
        })?;
        v.trim()
            .parse()
            .map_err(|_| self.error(tag.at, format!("`{key}=\"{v}\"` is not a whole number")))
    }

    /// The text up to the closing tag `</name>`, and its offset.
    fn body(&mut self, name: &str) -> Result<(&'a str, usize)> {
        let close = format!("</{name}>");
        let start = self.pos;
        let Some(off) = self.text[start..].find(&close) else {
            return Err(self.error(start, format!("no closing </{name}>")));
        };
        self.pos = start + off + close.len();
        Ok((&self.text[start..start + off], start))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn xml_round_trip_and_sarsop_files() {
        let p = AlphaPolicy::new(vec![
            AlphaVector {
                action: 1,
                values: vec![-81.59751, 28.4025],
            },
            AlphaVector {
                action: 0,
                values: vec![0.1 + 0.2, 1e-300],
            },
        ]);
        let xml = p.to_xml("tiger & co");
        assert!(xml.contains("model=\"tiger &amp; co\""));
        assert_eq!(AlphaPolicy::from_xml(&xml, "p.policy").unwrap(), p);
        let sarsop = r#"<?xml version="1.0" encoding="ISO-8859-1"?>
<Policy version="0.1" type="value" model="x" xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance" xsi:noNamespaceSchemaLocation="policyx.xsd">
<AlphaVector vectorLength="3" numObsValue="1" numVectors="2">
<Vector action="2" obsValue="0">1 2.5 -3 </Vector>
<SparseVector action="0" obsValue="0"><Entry>2 7.5</Entry></SparseVector>
</AlphaVector> </Policy>"#;
        let q = AlphaPolicy::from_xml(sarsop, "s.policy").unwrap();
        assert_eq!(q.vectors[0].values, vec![1.0, 2.5, -3.0]);
        assert_eq!(q.vectors[1].values, vec![0.0, 0.0, 7.5]);
        assert_eq!(q.action(&Belief::point(2)), 0);
        assert_eq!(q.action(&Belief::point(1)), 2);
    }

    #[test]
    fn dominated_vectors_go_and_sparse_vectors_read_back_exactly() {
        let v = |action, values: &[f64]| AlphaVector {
            action,
            values: values.to_vec(),
        };
        let mut p = AlphaPolicy::new(vec![
            v(0, &[1.0, 0.0, 0.0, 0.0]),
            v(1, &[2.0, 0.0, -0.0, 0.5]),
            v(2, &[0.0, 3.0, 0.0, 0.0]),
            v(3, &[2.0, 0.0, -0.0, 0.5]),
        ]);
        // The first is below the second everywhere, the fourth equals the second.
        assert_eq!(p.prune_dominated(), 2);
        assert_eq!(
            p.vectors.iter().map(|v| v.action).collect::<Vec<_>>(),
            [1, 2]
        );
        let xml = p.to_xml("m");
        assert!(
            xml.contains(
                "<SparseVector action=\"2\" obsValue=\"0\"><Entry>1 3.0</Entry></SparseVector>"
            ),
            "{xml}"
        );
        let q = AlphaPolicy::from_xml(&xml, "p").unwrap();
        assert_eq!(q, p);
        assert!(q.vectors[0].values[2].is_sign_negative());
    }

    #[test]
    fn malformed_policies_are_located() {
        let e = AlphaPolicy::from_xml("<AlphaVector vectorLength=\"2\" numVectors=\"1\">\n<Vector action=\"0\" obsValue=\"0\">1 x</Vector>", "p")
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("p:2:35: `x` is not a number"), "{e}");
        let e = AlphaPolicy::from_xml(
            "<AlphaVector vectorLength=\"2\" numVectors=\"1\">\n<Vector action=\"0\">1</Vector>",
            "p",
        )
        .unwrap_err()
        .to_string();
        assert!(
            e.contains("p:2:1: this vector has 1 values but vectorLength is 2"),
            "{e}"
        );
        assert!(
            AlphaPolicy::from_xml("hello", "p")
                .unwrap_err()
                .to_string()
                .contains("not a SARSOP policy")
        );
    }

    #[test]
    fn gzip_policies_read_back_exactly_and_the_unpacked_size_is_capped() {
        let p = AlphaPolicy::new(vec![
            AlphaVector {
                action: 1,
                values: vec![-81.59751, 28.4025, 0.0, 0.0, -0.0],
            },
            AlphaVector {
                action: 0,
                values: vec![0.1 + 0.2, 1e-300, 3.0, 4.0, 5.0],
            },
        ]);
        let mut xml = Vec::new();
        let plain = p.write_encoded("m", PolicyEncoding::Xml, &mut xml).unwrap();
        assert_eq!(plain as usize, xml.len());
        assert_eq!(String::from_utf8(xml.clone()).unwrap(), p.to_xml("m"));
        let mut gz = Vec::new();
        let packed = p
            .write_encoded("m", PolicyEncoding::XmlGzip, &mut gz)
            .unwrap();
        assert_eq!(packed as usize, gz.len());
        assert!(gz.starts_with(&[0x1f, 0x8b]));
        // Both forms read back to the very same policy, sparse vector and -0.0 included.
        for bytes in [&xml, &gz] {
            let q = AlphaPolicy::from_bytes(bytes, "p.policy.gz").unwrap();
            assert_eq!(q, p);
            assert!(q.vectors[0].values[4].is_sign_negative());
        }
        assert_eq!(
            PolicyEncoding::for_path(std::path::Path::new("a/b.policy.GZ")),
            PolicyEncoding::XmlGzip
        );
        assert_eq!(
            PolicyEncoding::for_path(std::path::Path::new("b.policy")),
            PolicyEncoding::Xml
        );
        // The cap holds while unpacking: a stream one byte longer than the limit is
        // refused, with the file named; one that fits is read.
        let n = xml.len() as u64;
        assert!(policy_text(&gz[..], "p.gz", None, n).is_ok());
        let e = policy_text(&gz[..], "p.gz", None, n - 1)
            .unwrap_err()
            .to_string();
        assert!(
            e.starts_with("p.gz: the policy unpacks to more than"),
            "{e}"
        );
        let e = policy_text(&xml[..], "p", Some(n), n - 1)
            .unwrap_err()
            .to_string();
        assert!(e.contains("p: the policy file holds more than"), "{e}");
        // A corrupt gzip stream is an error, not a panic.
        let mut bad = gz.clone();
        let mid = bad.len() / 2;
        bad[mid] ^= 0xff;
        bad.truncate(mid + 4);
        assert!(AlphaPolicy::from_bytes(&bad, "bad.gz").is_err());
    }
}
