//! Animated SVG pictures (`--animate FILE`): a planner's tree growing, a grid search's
//! open and closed sets, a bug robot driving, values spreading over sweeps.
//!
//! The files play in a browser without script: every change is a SMIL `<set>` element
//! with a `begin` time, and `fill="freeze"` keeps the last frame on screen when the
//! animation ends. One recorded event becomes one `<set>`, so the file grows with the
//! events: the writers cap them ([`MAX_EVENTS`] one by one; beyond that, the rest appears
//! whole in the last frame) and bunch them into at most [`MAX_FRAMES`] frames over
//! [`DURATION_S`] seconds.
//!
//! ```
//! use piano_cli::animate::{Element, Timeline};
//! let timeline = Timeline::new(10);
//! let mut dot = Element::hidden("circle", r#"cx="5" cy="5" r="2""#);
//! dot.show_at(timeline.begin(9));
//! assert!(dot.to_string().contains(r#"<set attributeName="visibility" to="visible" begin="8s" fill="freeze"/>"#));
//! ```

use crate::draw::{GOAL, PATH, PlanPicture, START, SceneView, TREES, densify};
use piano_cspace::{Real, StateSpace};
use piano_geom::Vec2;
use piano_geom::svg::{Style, Svg, num};
use piano_sampling::Planner;
use piano_sampling::record::{GraphEvent, Recorder};
use std::collections::HashMap;
use std::fmt;

/// How long the animation plays, in seconds (the last frame then stays).
pub const DURATION_S: Real = 8.0;
/// At most this many distinct begin times.
pub const MAX_FRAMES: usize = 400;
/// At most this many events are animated one by one.
pub const MAX_EVENTS: usize = 6000;

/// When each of `n` events happens: event `k` in frame `k · frames / n`, frames spread
/// evenly over [`DURATION_S`].
#[derive(Clone, Copy, Debug)]
pub struct Timeline {
    events: usize,
    frames: usize,
}

impl Timeline {
    /// A timeline for `events` events (at least one frame).
    pub fn new(events: usize) -> Self {
        Self {
            events: events.max(1),
            frames: events.clamp(1, MAX_FRAMES),
        }
    }

    /// The number of frames.
    pub fn frames(&self) -> usize {
        self.frames
    }

    /// The begin time of event `k` (0-based), in seconds.
    pub fn begin(&self, k: usize) -> Real {
        let frame = (k.min(self.events - 1) * self.frames) / self.events;
        DURATION_S * frame as Real / self.frames as Real
    }

    /// The time of the last frame (the final state), just after the last event.
    pub fn end(&self) -> Real {
        DURATION_S
    }
}

/// One SVG element with the `<set>` changes of its attributes.
#[derive(Clone, Debug)]
pub struct Element {
    tag: &'static str,
    attributes: String,
    sets: Vec<(&'static str, String, Real)>,
}

impl Element {
    /// An element with these attributes (already formatted, `name="value"` pairs),
    /// visible from the start.
    pub fn new(tag: &'static str, attributes: &str) -> Self {
        Self {
            tag,
            attributes: attributes.to_string(),
            sets: Vec::new(),
        }
    }

    /// An element hidden until [`Element::show_at`].
    pub fn hidden(tag: &'static str, attributes: &str) -> Self {
        Self::new(tag, &format!("{attributes} visibility=\"hidden\""))
    }

    /// Sets `attribute` to `value` at time `at` (seconds).
    pub fn set_at(&mut self, attribute: &'static str, value: String, at: Real) {
        self.sets.push((attribute, value, at));
    }

    /// Makes the element visible at time `at`.
    pub fn show_at(&mut self, at: Real) {
        self.set_at("visibility", "visible".into(), at);
    }

    /// Hides the element at time `at`.
    pub fn hide_at(&mut self, at: Real) {
        self.set_at("visibility", "hidden".into(), at);
    }

    /// The number of `<set>` changes.
    pub fn changes(&self) -> usize {
        self.sets.len()
    }
}

impl fmt::Display for Element {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.sets.is_empty() {
            return write!(f, "<{} {}/>", self.tag, self.attributes);
        }
        write!(f, "<{} {}>", self.tag, self.attributes)?;
        for (attribute, value, at) in &self.sets {
            write!(
                f,
                "<set attributeName=\"{attribute}\" to=\"{value}\" begin=\"{}s\" fill=\"freeze\"/>",
                num(*at)
            )?;
        }
        write!(f, "</{}>", self.tag)
    }
}

/// The SVG attributes of a style (for [`Element`]s).
pub fn style_attributes(style: &Style) -> String {
    style.attributes()
}

/// What an animation file holds.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct AnimationStats {
    /// Events recorded by the library.
    pub events: usize,
    /// `<set>` elements written (one per animated event, plus the last frame's changes).
    pub changes: usize,
    /// Distinct frames.
    pub frames: usize,
    /// Whether events beyond [`MAX_EVENTS`] were shown whole in the last frame.
    pub capped: bool,
}

impl fmt::Display for AnimationStats {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{} events, {} changes in {} frames",
            self.events, self.changes, self.frames
        )?;
        if self.capped {
            write!(f, "; after the first {MAX_EVENTS} the graph appears whole")?;
        }
        Ok(())
    }
}

/// A recorder attached to `planner` when an animation is asked for (`file` is given);
/// an error naming the planner when it does not record its growth.
pub fn recorder_for<S: StateSpace>(
    planner: &mut dyn Planner<S>,
    file: Option<&std::path::Path>,
) -> Result<Option<Recorder<S::State>>, String> {
    let Some(file) = file else {
        return Ok(None);
    };
    let recorder = Recorder::new();
    if planner.set_recorder(Some(recorder.clone())) {
        Ok(Some(recorder))
    } else {
        Err(format!(
            "--animate {}: planner {} does not record its growth; rrt, rrt-connect, est, biest, rrt-star and informed-rrt-star do",
            file.display(),
            planner.name()
        ))
    }
}

/// An animation of a planner's recorded growth: each added state's edge (or a root's
/// dot) appears, rewired edges move to their new parent, pruned states vanish, and each
/// new best path replaces the last; the last frame shows the planner's final path as
/// `draw_plan` draws it (the same polyline points). States appear at
/// [`SceneView::point`] (an SE(2) robot's position), edges are straight.
pub fn animate_plan<S: StateSpace>(
    view: &dyn SceneView<S>,
    picture: &PlanPicture<'_, S>,
    events: &[GraphEvent<S::State>],
) -> (String, AnimationStats) {
    let bounds = view.view_box();
    let mut svg = Svg::with_header(
        bounds.loosened(0.02 * bounds.extents().max_element()),
        800.0,
        28.0,
    );
    svg.caption(&picture.title, 15.0);
    view.draw_background(&mut svg);
    let space = picture.space;
    let shown = events.len().min(MAX_EVENTS);
    let capped = events.len() > shown;
    let timeline = Timeline::new(shown);
    let px = |svg: &Svg, s: &S::State| svg.to_px(view.point(s));
    let line = |a: Vec2, b: Vec2| format!("M{} {}L{} {}", num(a.x), num(a.y), num(b.x), num(b.y));
    let mut elements: Vec<Element> = Vec::new();
    // Serial number -> (its element, its pixel position).
    let mut vertex: HashMap<usize, (usize, Vec2)> = HashMap::new();
    let mut best = Element::new(
        "polyline",
        &format!(
            "points=\"\" {}",
            style_attributes(&Style::stroke(PATH, 2.5))
        ),
    );
    let path_points = |path: &[S::State], svg: &Svg| {
        let length: Real = path.windows(2).map(|w| space.distance(&w[0], &w[1])).sum();
        let dense = if length > 0.0 {
            densify(space, path, length / 400.0)
        } else {
            path.to_vec()
        };
        let pts: Vec<Vec2> = dense.iter().map(|s| view.point(s)).collect();
        svg.points(&pts)
    };
    for (k, event) in events[..shown].iter().enumerate() {
        let at = timeline.begin(k);
        match event {
            GraphEvent::Add {
                id,
                parent,
                tree,
                state,
            } => {
                let p = px(&svg, state);
                let colour = TREES[(*tree as usize).min(TREES.len() - 1)];
                let mut e = match parent.and_then(|q| vertex.get(&q)) {
                    Some(&(_, q)) => Element::hidden(
                        "path",
                        &format!(
                            "d=\"{}\" {}",
                            line(q, p),
                            style_attributes(&Style::stroke(colour, 1.0))
                        ),
                    ),
                    None => Element::hidden(
                        "circle",
                        &format!(
                            "cx=\"{}\" cy=\"{}\" r=\"3\" {}",
                            num(p.x),
                            num(p.y),
                            style_attributes(&Style::fill(colour))
                        ),
                    ),
                };
                e.show_at(at);
                vertex.insert(*id, (elements.len(), p));
                elements.push(e);
            }
            GraphEvent::Rewire { id, parent } => {
                if let (Some(&(e, p)), Some(&(_, q))) = (vertex.get(id), vertex.get(parent)) {
                    elements[e].set_at("d", line(q, p), at);
                }
            }
            GraphEvent::Remove { id } => {
                if let Some((e, _)) = vertex.remove(id) {
                    elements[e].hide_at(at);
                }
            }
            GraphEvent::Best { path, .. } => best.set_at("points", path_points(path, &svg), at),
        }
    }
    // The last frame: the final graph whole when the events were capped, and the final
    // path as `draw_plan` draws it.
    let mut tail: Vec<Element> = Vec::new();
    if capped {
        let g = picture.graph;
        let mut d = String::new();
        for &(a, b) in &g.edges {
            d.push_str(&line(px(&svg, &g.states[a]), px(&svg, &g.states[b])));
        }
        let mut whole = Element::hidden(
            "path",
            &format!(
                "d=\"{d}\" {}",
                style_attributes(&Style::stroke(TREES[0], 1.0))
            ),
        );
        whole.show_at(timeline.end());
        tail.push(whole);
    }
    let last = best.sets.last().map(|(_, v, _)| v.clone());
    if let Some(path) = picture.path {
        let pts = path_points(path, &svg);
        if last.as_deref() != Some(pts.as_str()) {
            best.set_at("points", pts, timeline.end());
        }
    }
    let mut body = String::new();
    if capped {
        // The animated edges give way to the whole final graph.
        body.push_str("<g>");
        body.push_str(&format!(
            "<set attributeName=\"visibility\" to=\"hidden\" begin=\"{}s\" fill=\"freeze\"/>",
            num(timeline.end())
        ));
    }
    for e in &elements {
        body.push_str(&e.to_string());
        body.push('\n');
    }
    if capped {
        body.push_str("</g>\n");
    }
    for e in &tail {
        body.push_str(&e.to_string());
        body.push('\n');
    }
    body.push_str(&best.to_string());
    svg.raw(&body);
    crate::draw::draw_start_and_goal(view, picture, &mut svg);
    let changes = elements
        .iter()
        .chain(&tail)
        .map(Element::changes)
        .sum::<usize>()
        + best.changes()
        + usize::from(capped);
    let stats = AnimationStats {
        events: events.len(),
        changes,
        frames: timeline.frames() + 1,
        capped,
    };
    (svg.finish(), stats)
}

/// What a grid search did, for [`animate_grid`].
pub struct GridSearchPicture<'a> {
    /// The map.
    pub grid: &'a piano_search::grid::Grid,
    /// The moves the search used (its open set is the expanded cells' neighbours).
    pub conn: piano_search::grid::Connectivity,
    /// The expanded cells in order (`GridSearcher::record_order`).
    pub expanded: &'a [(usize, usize)],
    /// The path found (empty: none).
    pub path: &'a [(usize, usize)],
    /// The start and goal cells.
    pub start: (usize, usize),
    /// The goal cell.
    pub goal: (usize, usize),
    /// Whether `expanded` are jump points (JPS, JPS+): drawn as dots, without an open
    /// set (the searches' successors are jump points, not neighbours).
    pub jump_points: bool,
    /// A caption.
    pub title: String,
}

/// Open fill of a grid animation.
pub const OPEN: &str = "#fdb863";
/// Closed fill of a grid animation.
pub const CLOSED: &str = "#8073ac";

/// An animation of a grid search: with each expansion the cell turns closed (purple)
/// and its legal neighbours not yet closed join the open set (orange), as A*, Dijkstra,
/// weighted A* and BFS push them; for JPS the expanded jump points appear as dots. The
/// path appears in the last frame. Elements carry `class="closed"`, `"open"`,
/// `"path"`: one `<set>` per expansion on the closed cells.
pub fn animate_grid(p: &GridSearchPicture<'_>) -> (String, AnimationStats) {
    let grid = p.grid;
    let (w, h) = (grid.width(), grid.height());
    let view = piano_geom::Aabb2::new(Vec2::ZERO, Vec2::new(w as f64, h as f64));
    let mut svg = Svg::with_header(view, 900.0_f64.min(40.0 + 8.0 * w as f64).max(300.0), 26.0);
    svg.caption(&p.title, 14.0);
    svg.rect(view, &Style::fill("#ffffff"));
    for y in 0..h {
        let mut x = 0;
        while x < w {
            if grid.is_free(x, y) {
                x += 1;
                continue;
            }
            let mut x1 = x + 1;
            while x1 < w && !grid.is_free(x1, y) {
                x1 += 1;
            }
            svg.rect(cell_box(h, x, y, x1 - x), &Style::fill("#4d4d4d"));
            x = x1;
        }
    }
    let shown = p.expanded.len().min(MAX_EVENTS);
    let capped = p.expanded.len() > shown;
    let timeline = Timeline::new(shown);
    let scale = svg.scale();
    let rect = |svg: &Svg, (x, y): (usize, usize), class: &str, fill: &str| {
        let b = cell_box(h, x, y, 1);
        let q = svg.to_px(Vec2::new(b.min.x, b.max.y));
        Element::hidden(
            "rect",
            &format!(
                "class=\"{class}\" x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" {}",
                num(q.x),
                num(q.y),
                num(scale),
                num(scale),
                Style::fill(fill).attributes()
            ),
        )
    };
    let centre = |(x, y): (usize, usize)| Vec2::new(x as f64 + 0.5, (h - y) as f64 - 0.5);
    let mut open: Vec<Element> = Vec::new();
    let mut closed: Vec<Element> = Vec::new();
    let mut seen = vec![false; w * h];
    for (k, &c) in p.expanded[..shown].iter().enumerate() {
        let at = timeline.begin(k);
        if p.jump_points {
            let q = svg.to_px(centre(c));
            let mut e = Element::hidden(
                "circle",
                &format!(
                    "class=\"closed\" cx=\"{}\" cy=\"{}\" r=\"{}\" {}",
                    num(q.x),
                    num(q.y),
                    num((0.45 * scale).max(2.0)),
                    Style::fill(CLOSED).attributes()
                ),
            );
            e.show_at(at);
            closed.push(e);
            continue;
        }
        seen[c.1 * w + c.0] = true;
        for ((x, y), _) in grid.neighbors(c.0, c.1, p.conn) {
            if !std::mem::replace(&mut seen[y * w + x], true) {
                let mut e = rect(&svg, (x, y), "open", OPEN);
                e.show_at(at);
                open.push(e);
            }
        }
        let mut e = rect(&svg, c, "closed", CLOSED);
        e.show_at(at);
        closed.push(e);
    }
    let mut tail = Vec::new();
    if capped {
        // The rest of the closed set, whole, in the last frame.
        let mut d = String::new();
        for &(x, y) in &p.expanded[shown..] {
            let q = svg.to_px(centre((x, y)));
            write_cell(&mut d, q, scale);
        }
        let mut e = Element::hidden(
            "path",
            &format!(
                "class=\"rest\" d=\"{d}\" {}",
                Style::fill(CLOSED).attributes()
            ),
        );
        e.show_at(timeline.end());
        tail.push(e);
    }
    if p.path.len() > 1 {
        let pts: Vec<Vec2> = p.path.iter().map(|&c| centre(c)).collect();
        let mut e = Element::hidden(
            "polyline",
            &format!(
                "class=\"path\" points=\"{}\" {}",
                svg.points(&pts),
                Style::stroke(PATH, 2.0).attributes()
            ),
        );
        e.show_at(timeline.end());
        tail.push(e);
    }
    let mut body = String::new();
    for e in open.iter().chain(&closed).chain(&tail) {
        body.push_str(&e.to_string());
        body.push('\n');
    }
    svg.raw(&body);
    svg.dot(centre(p.start), 4.0, &Style::fill(START));
    svg.dot(centre(p.goal), 4.0, &Style::fill(GOAL));
    let changes = open
        .iter()
        .chain(&closed)
        .chain(&tail)
        .map(Element::changes)
        .sum();
    let stats = AnimationStats {
        events: p.expanded.len(),
        changes,
        frames: timeline.frames() + 1,
        capped,
    };
    (svg.finish(), stats)
}

/// Cells `x..x + run` of file row `y` (row 0 on top) in world coordinates.
fn cell_box(h: usize, x: usize, y: usize, run: usize) -> piano_geom::Aabb2 {
    piano_geom::Aabb2::new(
        Vec2::new(x as f64, (h - y - 1) as f64),
        Vec2::new((x + run) as f64, (h - y) as f64),
    )
}

/// A square path of side `side` pixels centred on `q`.
fn write_cell(d: &mut String, q: Vec2, side: Real) {
    let half = side / 2.0;
    d.push_str(&format!(
        "M{} {}h{}v{}h{}z",
        num(q.x - half),
        num(q.y - half),
        num(side),
        num(side),
        num(-side)
    ));
}
