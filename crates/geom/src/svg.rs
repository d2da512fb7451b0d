//! A small SVG writer for pictures of scenes, trees, roadmaps and paths.
//!
//! World coordinates (y up) are mapped onto a pixel canvas (y down) that keeps the
//! aspect ratio. Building the picture produces a `String`; writing it to a file is the
//! caller's business. Output is byte-stable: the same drawing gives the same text.
//!
//! # Example
//! ```
//! use piano_geom::{svg::{Svg, Style}, Aabb2, Vec2};
//! let mut svg = Svg::new(Aabb2::new(Vec2::ZERO, Vec2::new(10.0, 5.0)), 400.0);
//! svg.circle(Vec2::new(1.0, 1.0), 0.3, &Style::fill("#2a7"));
//! svg.polyline(&[Vec2::ZERO, Vec2::new(10.0, 5.0)], &Style::stroke("#c22", 2.0));
//! let text = svg.finish();
//! assert!(text.starts_with("<svg"));
//! ```

use crate::{Aabb2, Real, Vec2};
use std::fmt::Write as _;

/// Fill, stroke and opacity of a drawn element.
#[derive(Clone, Debug, PartialEq)]
pub struct Style {
    /// Fill colour (`"none"` for no fill).
    pub fill: String,
    /// Stroke colour (`"none"` for no outline).
    pub stroke: String,
    /// Stroke width in pixels.
    pub stroke_width: Real,
    /// Opacity in `[0, 1]`.
    pub opacity: Real,
}

impl Style {
    /// A filled shape without outline.
    pub fn fill(colour: &str) -> Self {
        Self {
            fill: colour.into(),
            stroke: "none".into(),
            stroke_width: 0.0,
            opacity: 1.0,
        }
    }

    /// An outline without fill, `width` pixels wide.
    pub fn stroke(colour: &str, width: Real) -> Self {
        Self {
            fill: "none".into(),
            stroke: colour.into(),
            stroke_width: width,
            opacity: 1.0,
        }
    }

    /// Filled and outlined.
    pub fn fill_stroke(fill: &str, stroke: &str, width: Real) -> Self {
        Self {
            fill: fill.into(),
            stroke: stroke.into(),
            stroke_width: width,
            opacity: 1.0,
        }
    }

    /// The same style with this opacity.
    pub fn with_opacity(mut self, opacity: Real) -> Self {
        self.opacity = opacity;
        self
    }

    /// The style as SVG attributes (`fill="..." stroke="..."` and so on).
    pub fn attributes(&self) -> String {
        let mut s = format!("fill=\"{}\" stroke=\"{}\"", self.fill, self.stroke);
        if self.stroke != "none" {
            write!(
                s,
                " stroke-width=\"{}\" stroke-linejoin=\"round\" stroke-linecap=\"round\"",
                num(self.stroke_width)
            )
            .unwrap();
        }
        if self.opacity < 1.0 {
            write!(s, " opacity=\"{}\"", num(self.opacity)).unwrap();
        }
        s
    }
}

/// Formats a number with at most two decimals, without trailing zeros (how every
/// coordinate of the writer is printed).
pub fn num(x: Real) -> String {
    let s = format!("{:.2}", x);
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" { "0".into() } else { s.to_string() }
}

/// An SVG picture of a rectangle of the world.
#[derive(Clone, Debug)]
pub struct Svg {
    view: Aabb2,
    scale: Real,
    margin: Real,
    header: Real,
    width: Real,
    height: Real,
    body: String,
    caption: String,
}

impl Svg {
    /// A canvas showing `view`, `width_px` pixels wide (height from the aspect ratio).
    pub fn new(view: Aabb2, width_px: Real) -> Self {
        Self::with_header(view, width_px, 0.0)
    }

    /// A canvas like [`Svg::new`] with a band of `header_px` pixels on top for a caption
    /// (see [`Svg::caption`]).
    pub fn with_header(view: Aabb2, width_px: Real, header_px: Real) -> Self {
        let ext = view.extents().max(Vec2::splat(1e-9));
        let margin = 10.0;
        let scale = (width_px - 2.0 * margin) / ext.x;
        let height = ext.y * scale + 2.0 * margin + header_px;
        Self {
            view,
            scale,
            margin,
            header: header_px,
            width: width_px,
            height,
            body: String::new(),
            caption: String::new(),
        }
    }

    /// Writes a caption in the header band (drawn on top of everything, on white).
    pub fn caption(&mut self, text: &str, size_px: Real) {
        let escaped = text
            .replace('&', "&amp;")
            .replace('<', "&lt;")
            .replace('>', "&gt;");
        self.caption = format!(
            "<rect width=\"{}\" height=\"{}\" fill=\"white\"/>\n<text x=\"{}\" y=\"{}\" font-family=\"sans-serif\" font-size=\"{}\" fill=\"#222222\">{escaped}</text>\n",
            num(self.width),
            num(self.header.max(size_px + 6.0)),
            num(self.margin),
            num(self.margin + size_px),
            num(size_px)
        );
    }

    /// The canvas width in pixels.
    pub fn width(&self) -> Real {
        self.width
    }

    /// The canvas height in pixels.
    pub fn height(&self) -> Real {
        self.height
    }

    /// Pixels per world unit.
    pub fn scale(&self) -> Real {
        self.scale
    }

    /// The pixel position of a world point.
    pub fn to_px(&self, p: Vec2) -> Vec2 {
        Vec2::new(
            self.margin + (p.x - self.view.min.x) * self.scale,
            self.margin + self.header + (self.view.max.y - p.y) * self.scale,
        )
    }

    /// The `points` attribute of a polyline through these world points, in pixels, as
    /// [`Svg::polyline`] writes it (for animations that set it later).
    pub fn points(&self, pts: &[Vec2]) -> String {
        let mut s = String::with_capacity(pts.len() * 12);
        for (i, &p) in pts.iter().enumerate() {
            let q = self.to_px(p);
            if i > 0 {
                s.push(' ');
            }
            write!(s, "{},{}", num(q.x), num(q.y)).unwrap();
        }
        s
    }

    /// A closed polygon.
    pub fn polygon(&mut self, pts: &[Vec2], style: &Style) {
        let p = self.points(pts);
        writeln!(
            self.body,
            "<polygon points=\"{p}\" {}/>",
            style.attributes()
        )
        .unwrap();
    }

    /// An open polyline.
    pub fn polyline(&mut self, pts: &[Vec2], style: &Style) {
        let p = self.points(pts);
        writeln!(
            self.body,
            "<polyline points=\"{p}\" {}/>",
            style.attributes()
        )
        .unwrap();
    }

    /// Many line segments in one path element (cheap for big trees).
    pub fn segments(&mut self, segs: &[(Vec2, Vec2)], style: &Style) {
        if segs.is_empty() {
            return;
        }
        let mut d = String::with_capacity(segs.len() * 24);
        for &(a, b) in segs {
            let (p, q) = (self.to_px(a), self.to_px(b));
            write!(d, "M{} {}L{} {}", num(p.x), num(p.y), num(q.x), num(q.y)).unwrap();
        }
        writeln!(self.body, "<path d=\"{d}\" {}/>", style.attributes()).unwrap();
    }

    /// A circle of world radius `r`.
    pub fn circle(&mut self, c: Vec2, r: Real, style: &Style) {
        let p = self.to_px(c);
        writeln!(
            self.body,
            "<circle cx=\"{}\" cy=\"{}\" r=\"{}\" {}/>",
            num(p.x),
            num(p.y),
            num(r * self.scale),
            style.attributes()
        )
        .unwrap();
    }

    /// A dot of `r_px` pixels, whatever the scale.
    pub fn dot(&mut self, c: Vec2, r_px: Real, style: &Style) {
        let p = self.to_px(c);
        writeln!(
            self.body,
            "<circle cx=\"{}\" cy=\"{}\" r=\"{}\" {}/>",
            num(p.x),
            num(p.y),
            num(r_px),
            style.attributes()
        )
        .unwrap();
    }

    /// An axis-aligned rectangle in world coordinates.
    pub fn rect(&mut self, b: Aabb2, style: &Style) {
        let p = self.to_px(Vec2::new(b.min.x, b.max.y));
        let e = b.extents() * self.scale;
        writeln!(
            self.body,
            "<rect x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" {}/>",
            num(p.x),
            num(p.y),
            num(e.x),
            num(e.y),
            style.attributes()
        )
        .unwrap();
    }

    /// Text at a world position, `size_px` high.
    pub fn text(&mut self, at: Vec2, text: &str, size_px: Real, colour: &str) {
        let p = self.to_px(at);
        let escaped = text
            .replace('&', "&amp;")
            .replace('<', "&lt;")
            .replace('>', "&gt;");
        writeln!(
            self.body,
            "<text x=\"{}\" y=\"{}\" font-family=\"sans-serif\" font-size=\"{}\" fill=\"{colour}\">{escaped}</text>",
            num(p.x),
            num(p.y),
            num(size_px)
        )
        .unwrap();
    }

    /// Raw SVG (for gradients or groups the builder does not offer).
    pub fn raw(&mut self, element: &str) {
        self.body.push_str(element);
        self.body.push('\n');
    }

    /// The finished document.
    pub fn finish(self) -> String {
        format!(
            "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" viewBox=\"0 0 {w} {h}\">\n<rect width=\"{w}\" height=\"{h}\" fill=\"white\"/>\n{}</svg>\n",
            self.body + &self.caption,
            w = num(self.width),
            h = num(self.height)
        )
    }
}

/// Lays several pictures side by side in one SVG document (each keeps its own scale).
pub fn side_by_side(pictures: Vec<Svg>, gap_px: Real) -> String {
    let mut x = 0.0;
    let mut body = String::new();
    let mut height: Real = 0.0;
    for p in &pictures {
        // A nested <svg> clips its content to its own viewport.
        writeln!(
            body,
            "<svg x=\"{}\" y=\"0\" width=\"{}\" height=\"{}\" viewBox=\"0 0 {} {}\">\n<rect width=\"{}\" height=\"{}\" fill=\"white\"/>\n{}</svg>",
            num(x),
            num(p.width),
            num(p.height),
            num(p.width),
            num(p.height),
            num(p.width),
            num(p.height),
            p.body.clone() + &p.caption
        )
        .unwrap();
        x += p.width + gap_px;
        height = height.max(p.height);
    }
    let w = (x - gap_px).max(0.0);
    format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" viewBox=\"0 0 {w} {h}\">\n<rect width=\"{w}\" height=\"{h}\" fill=\"white\"/>\n{body}</svg>\n",
        w = num(w),
        h = num(height)
    )
}
