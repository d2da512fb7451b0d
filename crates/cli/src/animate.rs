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
//! // The last of 10 events is frame 9 of 10: it begins at 9/10 of the 8 s, and the final
//! // state stays on screen from `timeline.end()`.
//! dot.show_at(timeline.begin(9));
//! assert!(dot.to_string().contains(r#"<set attributeName="visibility" to="visible" begin="7.2s" fill="freeze"/>"#));
//! assert_eq!(timeline.end(), 8.0);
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
    text: Option<String>,
    sets: Vec<(&'static str, String, Real)>,
}

impl Element {
    /// An element with these attributes (already formatted, `name="value"` pairs),
    /// visible from the start.
    pub fn new(tag: &'static str, attributes: &str) -> Self {
        Self {
            tag,
            attributes: attributes.to_string(),
            text: None,
            sets: Vec::new(),
        }
    }

    /// The element's text content (for `<text>`), escaped for XML.
    pub fn with_text(mut self, text: &str) -> Self {
        self.text = Some(
            text.replace('&', "&amp;")
                .replace('<', "&lt;")
                .replace('>', "&gt;"),
        );
        self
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
        if self.sets.is_empty() && self.text.is_none() {
            return write!(f, "<{} {}/>", self.tag, self.attributes);
        }
        write!(f, "<{} {}>", self.tag, self.attributes)?;
        if let Some(text) = &self.text {
            f.write_str(text)?;
        }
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
            "--animate {}: planner {} does not record its growth; rrt, rrt-connect, est, biest, prm, lazy-prm, rrt-star, informed-rrt-star, prm-star, fmt-star and bit-star do",
            file.display(),
            planner.name()
        ))
    }
}

/// An animation of a planner's recorded growth: each added state's edge (or a root's
/// dot, or a roadmap sample's small dot) appears, links (roadmap and batch-tree edges)
/// appear and go, rewired edges move to their new parent, pruned states vanish with
/// their links, and each
/// new best path replaces the last; the last frame shows the planner's final path as
/// `draw_plan` draws it (the same polyline points). States appear at
/// [`SceneView::point`] (an SE(2) robot's position), edges are straight.
pub fn animate_plan<S: StateSpace>(
    view: &dyn SceneView<S>,
    picture: &PlanPicture<'_, S>,
    events: &[GraphEvent<S::State>],
) -> (String, AnimationStats) {
    let mut svg = crate::draw::plan_canvas(view, &picture.title);
    let space = picture.space;
    let shown = events.len().min(MAX_EVENTS);
    let capped = events.len() > shown;
    let timeline = Timeline::new(shown);
    let px = |svg: &Svg, s: &S::State| svg.to_px(view.point(s));
    let line = |a: Vec2, b: Vec2| format!("M{} {}L{} {}", num(a.x), num(a.y), num(b.x), num(b.y));
    let mut elements: Vec<Element> = Vec::new();
    // Serial number -> (its element, its pixel position, its tree).
    let mut vertex: HashMap<usize, (usize, Vec2, u32)> = HashMap::new();
    // Links (roadmap and batch-tree edges) by their pair of ends, and each vertex's links.
    let mut links: HashMap<(usize, usize), usize> = HashMap::new();
    let mut incident: HashMap<usize, Vec<(usize, usize)>> = HashMap::new();
    // Trees that have their root (their first state without a parent) already.
    let mut rooted: Vec<u32> = Vec::new();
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
                    Some(&(_, q, _)) => Element::hidden(
                        "path",
                        &format!(
                            "d=\"{}\" {}",
                            line(q, p),
                            style_attributes(&Style::stroke(colour, 1.0))
                        ),
                    ),
                    None => {
                        // A tree's root is a large dot, a roadmap's or batch's sample a
                        // small one.
                        let root = !rooted.contains(tree);
                        if root {
                            rooted.push(*tree);
                        }
                        Element::hidden(
                            "circle",
                            &format!(
                                "cx=\"{}\" cy=\"{}\" r=\"{}\" {}",
                                num(p.x),
                                num(p.y),
                                if root { "3" } else { "1.5" },
                                style_attributes(&Style::fill(colour))
                            ),
                        )
                    }
                };
                e.show_at(at);
                vertex.insert(*id, (elements.len(), p, *tree));
                elements.push(e);
            }
            GraphEvent::Rewire { id, parent } => {
                if let (Some(&(e, p, _)), Some(&(_, q, _))) = (vertex.get(id), vertex.get(parent)) {
                    elements[e].set_at("d", line(q, p), at);
                }
            }
            GraphEvent::Remove { id } => {
                if let Some((e, _, _)) = vertex.remove(id) {
                    elements[e].hide_at(at);
                }
                for key in incident.remove(id).unwrap_or_default() {
                    if let Some(e) = links.remove(&key) {
                        elements[e].hide_at(at);
                    }
                }
            }
            GraphEvent::Link { a, b } => {
                let key = ((*a).min(*b), (*a).max(*b));
                if let (Some(&(_, p, tree)), Some(&(_, q, _))) = (vertex.get(a), vertex.get(b)) {
                    let colour = TREES[(tree as usize).min(TREES.len() - 1)];
                    let mut e = Element::hidden(
                        "path",
                        &format!(
                            "d=\"{}\" {}",
                            line(p, q),
                            style_attributes(&Style::stroke(colour, 1.0))
                        ),
                    );
                    e.show_at(at);
                    links.insert(key, elements.len());
                    incident.entry(*a).or_default().push(key);
                    incident.entry(*b).or_default().push(key);
                    elements.push(e);
                }
            }
            GraphEvent::Unlink { a, b } => {
                let key = ((*a).min(*b), (*a).max(*b));
                if let Some(e) = links.remove(&key) {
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

/// A bug robot's range sensor, for [`animate_bug`]: the world it senses and its radius
/// (TangentBug).
#[derive(Clone, Copy)]
pub struct RangeSensor<'a> {
    /// The world, asked through [`piano_bug::World::visible_within`] as the algorithm asks it.
    pub world: &'a piano_bug::World,
    /// The sensor radius.
    pub range: Real,
}

/// Colour of the robot while it follows a boundary.
pub const FOLLOWING: &str = crate::draw::HIT;

/// Where a bug robot is at each step of its animation: `steps + 1` positions at equal
/// arc length along the trace (the first its start, the last its end), the trace
/// pieces driven in each step (piece `k − 1` ends at position `k`), and the step at which
/// each trace vertex is reached.
struct Drive {
    positions: Vec<Vec2>,
    pieces: Vec<Vec<Vec2>>,
    step_of_vertex: Vec<usize>,
}

fn drive(trace: &[Vec2], steps: usize) -> Drive {
    let mut cum = vec![0.0; trace.len()];
    for j in 1..trace.len() {
        cum[j] = cum[j - 1] + trace[j - 1].distance(trace[j]);
    }
    let total = cum.last().copied().unwrap_or(0.0);
    let mut d = Drive {
        positions: vec![trace[0]],
        pieces: Vec::new(),
        step_of_vertex: vec![0; trace.len()],
    };
    let mut j = 1;
    for k in 1..=steps {
        let s = total * k as Real / steps as Real;
        let mut piece = vec![*d.positions.last().expect("the start")];
        // The last step takes every remaining vertex, whatever the rounding of `s`.
        while j < trace.len() && (k == steps || cum[j] <= s) {
            piece.push(trace[j]);
            d.step_of_vertex[j] = k;
            j += 1;
        }
        let q = if j < trace.len() {
            let (a, b) = (trace[j - 1], trace[j]);
            a + (b - a) * ((s - cum[j - 1]) / (cum[j] - cum[j - 1]))
        } else {
            *trace.last().expect("a trace")
        };
        if piece.last() != Some(&q) {
            piece.push(q);
        }
        d.positions.push(q);
        d.pieces.push(piece);
    }
    d
}

/// An animation of a bug run: the robot drives along its trace at constant speed, in
/// steps of equal length (about 1/300 of the picture's width each, at most
/// [`MAX_FRAMES`]` − 1`), one frame per step, and the driven trace grows behind it
/// (`class="driven"`, one piece per step). Contact is the bug's sensor: hit and leave
/// points (`class="hit"`, `"leave"`) appear when the robot reaches them, and the robot
/// (`class="robot"`) turns orange while it follows a boundary. With a range sensor
/// (TangentBug) its disc (`class="sensor"`) moves with the robot and rays
/// (`class="seen"`) point at what it reports at each step: the corners it sees and the
/// points where a boundary leaves the disc. The last frame shows the whole trace, as
/// [`crate::draw::draw_bug`] draws it.
pub fn animate_bug(
    p: &crate::draw::BugPicture<'_>,
    sensor: Option<RangeSensor<'_>>,
) -> (String, AnimationStats) {
    let mut svg = crate::draw::bug_canvas(p);
    let trace: Vec<Vec2> = if p.trace.is_empty() {
        vec![p.start]
    } else {
        p.trace.to_vec()
    };
    let length: Real = trace.windows(2).map(|w| w[0].distance(w[1])).sum();
    let world_width = (svg.width() - 20.0) / svg.scale();
    let steps = if length > 0.0 {
        ((length / (world_width / 300.0)).ceil() as usize).clamp(1, MAX_FRAMES - 1)
    } else {
        0
    };
    let d = drive(&trace, steps);
    let timeline = Timeline::new(steps + 1);
    let mut elements: Vec<Element> = Vec::new();
    for (k, piece) in d.pieces.iter().enumerate() {
        let mut e = Element::hidden(
            "polyline",
            &format!(
                "class=\"driven\" points=\"{}\" {}",
                svg.points(piece),
                Style::stroke(PATH, 2.5).attributes()
            ),
        );
        e.show_at(timeline.begin(k + 1));
        elements.push(e);
    }
    for e in p.events {
        let (class, colour) = match e.kind {
            piano_bug::EventKind::Hit { .. } => ("hit", crate::draw::HIT),
            piano_bug::EventKind::Leave { .. } => ("leave", crate::draw::LEAVE),
            piano_bug::EventKind::End => continue,
        };
        let q = svg.to_px(e.at);
        let mut dot = Element::hidden(
            "circle",
            &format!(
                "class=\"{class}\" cx=\"{}\" cy=\"{}\" r=\"4\" {}",
                num(q.x),
                num(q.y),
                Style::fill(colour).attributes()
            ),
        );
        let step = d.step_of_vertex[e.index.min(trace.len() - 1)];
        dot.show_at(timeline.begin(step));
        elements.push(dot);
    }
    let start_px = svg.to_px(d.positions[0]);
    let mut sensor_disc = sensor.map(|s| {
        Element::new(
            "circle",
            &format!(
                "class=\"sensor\" cx=\"{}\" cy=\"{}\" r=\"{}\" {}",
                num(start_px.x),
                num(start_px.y),
                num(s.range * svg.scale()),
                Style::fill_stroke(OPEN, "#b35806", 1.0)
                    .with_opacity(0.3)
                    .attributes()
            ),
        )
    });
    let mut seen = sensor.map(|_| {
        Element::new(
            "path",
            &format!(
                "class=\"seen\" d=\"\" {}",
                Style::stroke("#b35806", 1.0).attributes()
            ),
        )
    });
    let mut robot = Element::new(
        "circle",
        &format!(
            "class=\"robot\" cx=\"{}\" cy=\"{}\" r=\"5\" {}",
            num(start_px.x),
            num(start_px.y),
            Style::fill_stroke(PATH, "#222222", 1.0).attributes()
        ),
    );
    // Boundary following from each hit to the next leave (or the end).
    let mut following = false;
    let mut mode_changes: Vec<(usize, bool)> = Vec::new();
    for e in p.events {
        let now = matches!(e.kind, piano_bug::EventKind::Hit { .. });
        if now != following {
            mode_changes.push((d.step_of_vertex[e.index.min(trace.len() - 1)], now));
            following = now;
        }
    }
    for (k, &q) in d.positions.iter().enumerate() {
        let at = timeline.begin(k);
        let px = svg.to_px(q);
        for e in [Some(&mut robot), sensor_disc.as_mut()]
            .into_iter()
            .flatten()
        {
            e.set_at("cx", num(px.x), at);
            e.set_at("cy", num(px.y), at);
        }
        if let (Some(s), Some(rays)) = (sensor, seen.as_mut()) {
            let mut path = String::new();
            for v in s.world.visible_within(q, s.range) {
                let w = svg.to_px(v);
                path.push_str(&format!(
                    "M{} {}L{} {}",
                    num(px.x),
                    num(px.y),
                    num(w.x),
                    num(w.y)
                ));
            }
            rays.set_at("d", path, at);
        }
        for &(_, on) in mode_changes.iter().filter(|(step, _)| *step == k) {
            let fill = if on { FOLLOWING } else { PATH };
            robot.set_at("fill", fill.to_string(), at);
        }
    }
    let mut body = String::new();
    for e in elements
        .iter()
        .chain(sensor_disc.as_ref())
        .chain(seen.as_ref())
        .chain([&robot])
    {
        body.push_str(&e.to_string());
        body.push('\n');
    }
    svg.raw(&body);
    svg.dot(p.start, 5.0, &Style::fill(START));
    svg.dot(p.goal, 5.0, &Style::fill(GOAL));
    let changes = elements
        .iter()
        .chain(sensor_disc.as_ref())
        .chain(seen.as_ref())
        .chain([&robot])
        .map(Element::changes)
        .sum();
    let stats = AnimationStats {
        events: steps + 1,
        changes,
        frames: timeline.frames(),
        capped: false,
    };
    (svg.finish(), stats)
}

/// Value iteration's value vectors, kept for [`animate_values`] while the sweeps run: at
/// most [`MAX_FRAMES`]` − 1` of them, evenly spread. Every sweep is kept until that many
/// are held; then every other one is dropped and only every second sweep kept from then
/// on (the stride doubles again when the vector fills up), so memory stays bounded
/// however many sweeps the solver takes.
#[derive(Clone, Debug)]
pub struct ValueHistory {
    snapshots: Vec<(usize, Vec<f64>)>,
    stride: usize,
}

impl Default for ValueHistory {
    fn default() -> Self {
        Self::new()
    }
}

impl ValueHistory {
    /// An empty history.
    pub fn new() -> Self {
        Self {
            snapshots: Vec::new(),
            stride: 1,
        }
    }

    /// Keeps the values after `sweep` (numbered from 1) if the stride takes it.
    pub fn record(&mut self, sweep: usize, values: &[f64]) {
        if !sweep.is_multiple_of(self.stride) {
            return;
        }
        self.snapshots.push((sweep, values.to_vec()));
        if self.snapshots.len() >= MAX_FRAMES - 1 {
            self.stride *= 2;
            let stride = self.stride;
            self.snapshots.retain(|(k, _)| k % stride == 0);
        }
    }

    /// The kept sweeps in order, ending with the solver's final values after sweep
    /// `last` (added unless already kept).
    pub fn finish(mut self, last: usize, values: &[f64]) -> Vec<(usize, Vec<f64>)> {
        if self.snapshots.last().map(|s| s.0) != Some(last) {
            self.snapshots.push((last, values.to_vec()));
        }
        self.snapshots
    }
}

/// An animation of value iteration on a grid world: the values start at 0 and spread
/// from the terminal cells sweep by sweep, each free cell (`class="value"`) changing its
/// shade as [`piano_uncertainty::mdp::GridWorld::policy_svg`] shades it, on the scale of
/// the final values, with a label `sweep k of N` (`class="sweep"`) per kept sweep; in
/// the last frame the static picture `final_svg` (that function's output for the final
/// values and the greedy policy: values printed, the policy's arrows) appears on top.
pub fn animate_values(
    world: &piano_uncertainty::mdp::GridWorld,
    grid_mdp: &piano_uncertainty::mdp::GridMdp,
    sweeps: &[(usize, Vec<f64>)],
    final_svg: &str,
    title: &str,
) -> (String, AnimationStats) {
    use piano_uncertainty::mdp::{Cell, SVG_CELL, SVG_MARGIN};
    let (open_tag, rest) = final_svg.split_once('\n').unwrap_or((final_svg, ""));
    let overlay = rest.trim_end().strip_suffix("</svg>").unwrap_or(rest);
    let final_values = sweeps.last().map(|s| s.1.as_slice());
    let range = final_values.map_or((0.0, 0.0), |v| world.value_range(grid_mdp, v));
    let zeros = vec![0.0; grid_mdp.mdp.num_states()];
    let timeline = Timeline::new(sweeps.len() + 1);
    let mut cells: Vec<Element> = Vec::new();
    for (i, c) in world.cells.iter().enumerate() {
        let (x, y) = world.svg_cell_origin(i);
        let class = if *c == Cell::Free { "value" } else { "fixed" };
        let mut fill = world.cell_fill(grid_mdp, &zeros, i, range);
        let mut e = Element::new(
            "rect",
            &format!(
                "class=\"{class}\" x=\"{}\" y=\"{}\" width=\"{}\" height=\"{}\" fill=\"{fill}\" stroke=\"#222\" stroke-width=\"1\"",
                num(x),
                num(y),
                num(SVG_CELL),
                num(SVG_CELL)
            ),
        );
        if *c == Cell::Free {
            for (k, (_, values)) in sweeps.iter().enumerate() {
                let now = world.cell_fill(grid_mdp, values, i, range);
                if now != fill {
                    e.set_at("fill", now.clone(), timeline.begin(k + 1));
                    fill = now;
                }
            }
        }
        cells.push(e);
    }
    let total = sweeps.last().map_or(0, |s| s.0);
    let label_y = SVG_MARGIN + 10.0 + world.height as f64 * SVG_CELL + 28.0;
    let mut labels: Vec<Element> = Vec::new();
    for (k, (sweep, _)) in sweeps.iter().enumerate() {
        let mut e = Element::hidden(
            "text",
            &format!(
                "class=\"sweep\" x=\"{}\" y=\"{}\" font-size=\"13\"",
                num(SVG_MARGIN),
                num(label_y)
            ),
        )
        .with_text(&format!("sweep {sweep} of {total}"));
        e.show_at(timeline.begin(k + 1));
        e.hide_at(if k + 1 < sweeps.len() {
            timeline.begin(k + 2)
        } else {
            timeline.end()
        });
        labels.push(e);
    }
    let mut doc = String::with_capacity(final_svg.len() * 2);
    doc.push_str(open_tag);
    doc.push('\n');
    doc.push_str("<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n");
    doc.push_str(
        &Element::new(
            "text",
            &format!("x=\"{}\" y=\"20\" font-size=\"14\"", num(SVG_MARGIN)),
        )
        .with_text(title)
        .to_string(),
    );
    doc.push('\n');
    for e in cells.iter().chain(&labels) {
        doc.push_str(&e.to_string());
        doc.push('\n');
    }
    doc.push_str(&format!(
        "<g class=\"final\" visibility=\"hidden\"><set attributeName=\"visibility\" to=\"visible\" begin=\"{}s\" fill=\"freeze\"/>\n{overlay}\n</g>\n</svg>\n",
        num(timeline.end())
    ));
    let changes = cells
        .iter()
        .chain(&labels)
        .map(Element::changes)
        .sum::<usize>()
        + 1;
    let stats = AnimationStats {
        events: sweeps.len(),
        changes,
        frames: timeline.frames() + 1,
        capped: false,
    };
    (doc, stats)
}
