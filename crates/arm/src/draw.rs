//! Pictures of an arm moving along a path among obstacles: three orthographic views as
//! SVG ([`orthographic_svg`]) and a self-contained HTML page that plays the motion in 3D
//! ([`player_html`]).
//!
//! Both functions return text; writing it is the caller's business (this crate does no
//! IO but reading its input files). Both are byte-stable: the same model, scene, path and
//! options give the same text, so committed pictures change only when the drawing does.
//!
//! Poses are placed along the path at equal fractions of its joint-space length
//! (Euclidean in the joint coordinates, the metric piano's planners use for arms), so a
//! long segment gets more of them than a short one. The end-effector trace follows the
//! origin of one link (by default the deepest link of the tree) through densely spaced
//! configurations.
//!
//! The HTML page embeds its data as JSON in a `<script type="application/json">` element
//! and draws it with about a hundred lines of hand-written canvas-2D code: no external
//! scripts, styles or fonts, so it opens offline. Spheres are drawn as shaded discs and
//! capsules as round-capped strokes, both exact under the orthographic projection it uses.

use crate::ArmError;
use crate::collision::{Environment, Obstacle};
use crate::model::ArmModel;
use glam::{DMat3, DVec3};
use piano_geom::svg::{Style, Svg, side_by_side};
use piano_geom::{Aabb2, Vec2, convex_hull};
use serde::Serialize;
use std::fmt::Write as _;

/// What to draw and how large.
#[derive(Clone, Debug, PartialEq)]
pub struct DrawOptions {
    /// Arm poses drawn in each orthographic view, spread evenly along the path (at least
    /// 1; with 1 only the start is drawn). Default 6.
    pub poses: usize,
    /// Frames of the HTML player (at least 2). Default 72.
    pub frames: usize,
    /// Points of the end-effector trace (at least 2). Default 200.
    pub trace_points: usize,
    /// Width of each orthographic view in pixels (at least 50). Default 360.
    pub view_px: f64,
    /// The link whose origin is traced; `None`: the deepest link of the tree (the first
    /// in tree order among equally deep ones).
    pub end_effector: Option<String>,
    /// A title for the pictures (the first view's caption and the page's heading; keep it
    /// short, about 30 characters fit above a 360-pixel view).
    pub title: String,
}

impl Default for DrawOptions {
    fn default() -> Self {
        Self {
            poses: 6,
            frames: 72,
            trace_points: 200,
            view_px: 360.0,
            end_effector: None,
            title: String::new(),
        }
    }
}

/// One of the three orthographic views: which world axes go right and up, and which way
/// the viewer looks.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum View {
    /// From above, looking down −z: x to the right, y up.
    Top,
    /// From −y, looking along +y: x to the right, z up.
    Front,
    /// From +x, looking along −x: y to the right, z up.
    Side,
}

impl View {
    /// The three views in the order they are drawn.
    pub const ALL: [View; 3] = [View::Top, View::Front, View::Side];

    /// The view's name as captions show it.
    pub fn name(self) -> &'static str {
        match self {
            View::Top => "top (x right, y up)",
            View::Front => "front (x right, z up)",
            View::Side => "side (y right, z up)",
        }
    }

    /// The point on the picture plane and its depth (larger is nearer the viewer).
    pub fn project(self, p: DVec3) -> (Vec2, f64) {
        match self {
            View::Top => (Vec2::new(p.x, p.y), p.z),
            View::Front => (Vec2::new(p.x, p.z), -p.y),
            View::Side => (Vec2::new(p.y, p.z), p.x),
        }
    }
}

/// The configurations of the path, checked, with the cumulative joint-space length at
/// each waypoint.
struct Route {
    points: Vec<Vec<f64>>,
    cumulative: Vec<f64>,
}

impl Route {
    fn new<Q: AsRef<[f64]>>(model: &ArmModel, path: &[Q]) -> Result<Route, ArmError> {
        if path.is_empty() {
            return Err(ArmError::BadPath {
                problem: "the path has no configurations".into(),
            });
        }
        let mut points = Vec::with_capacity(path.len());
        for (i, q) in path.iter().enumerate() {
            let q = q.as_ref();
            if q.len() != model.dof() {
                return Err(ArmError::BadPath {
                    problem: format!(
                        "configuration {i} has {} values, robot \"{}\" has {} movable joints",
                        q.len(),
                        model.name(),
                        model.dof()
                    ),
                });
            }
            if let Some(j) = q.iter().position(|v| !v.is_finite()) {
                return Err(ArmError::BadPath {
                    problem: format!("configuration {i}: joint {j} is not a finite number"),
                });
            }
            points.push(q.to_vec());
        }
        let mut cumulative = vec![0.0];
        for w in points.windows(2) {
            let d = w[0]
                .iter()
                .zip(&w[1])
                .map(|(a, b)| (b - a) * (b - a))
                .sum::<f64>()
                .sqrt();
            cumulative.push(cumulative.last().unwrap() + d);
        }
        Ok(Route { points, cumulative })
    }

    /// The configuration at fraction `s` ∈ [0, 1] of the path's length (the start for a
    /// path of length 0).
    fn at(&self, s: f64) -> Vec<f64> {
        let total = *self.cumulative.last().unwrap();
        if total <= 0.0 || self.points.len() == 1 {
            return self.points[0].clone();
        }
        let target = s.clamp(0.0, 1.0) * total;
        // The last waypoint whose cumulative length is ≤ target.
        let i = self
            .cumulative
            .partition_point(|&c| c <= target)
            .clamp(1, self.points.len() - 1)
            - 1;
        let seg = self.cumulative[i + 1] - self.cumulative[i];
        if seg <= 0.0 {
            return self.points[i + 1].clone();
        }
        let t = ((target - self.cumulative[i]) / seg).clamp(0.0, 1.0);
        if t >= 1.0 {
            return self.points[i + 1].clone();
        }
        self.points[i]
            .iter()
            .zip(&self.points[i + 1])
            .map(|(a, b)| a + (b - a) * t)
            .collect()
    }

    /// `n` configurations at equal fractions of the length, both ends included.
    fn samples(&self, n: usize) -> Vec<Vec<f64>> {
        if n <= 1 {
            return vec![self.points[0].clone()];
        }
        (0..n)
            .map(|k| {
                if k == n - 1 {
                    self.points.last().unwrap().clone()
                } else {
                    self.at(k as f64 / (n - 1) as f64)
                }
            })
            .collect()
    }
}

fn check_options(o: &DrawOptions) -> Result<(), ArmError> {
    let bad = |field: &str, expected: &str| ArmError::BadOption {
        option: field.to_string(),
        expected: expected.to_string(),
    };
    if o.poses == 0 || o.poses > 1000 {
        return Err(bad("poses", "an integer from 1 to 1000"));
    }
    if o.frames < 2 || o.frames > 10_000 {
        return Err(bad("frames", "an integer from 2 to 10000"));
    }
    if o.trace_points < 2 || o.trace_points > 100_000 {
        return Err(bad("trace_points", "an integer from 2 to 100000"));
    }
    if !(o.view_px.is_finite() && (50.0..=10_000.0).contains(&o.view_px)) {
        return Err(bad("view_px", "a number of pixels from 50 to 10000"));
    }
    Ok(())
}

/// The index of the traced link.
fn end_effector(model: &ArmModel, name: Option<&str>) -> Result<usize, ArmError> {
    let links = model.links();
    if let Some(name) = name {
        return links
            .iter()
            .position(|l| l.name == name)
            .ok_or_else(|| ArmError::UnknownLink {
                file: "draw options (end_effector)".into(),
                link: name.to_string(),
                robot: model.name().to_string(),
            });
    }
    // Links come in tree order, so a parent's depth is known before its children's.
    let mut depth = vec![0usize; links.len()];
    let mut best = 0;
    for (i, l) in links.iter().enumerate() {
        if let Some(p) = l.parent {
            depth[i] = depth[p] + 1;
        }
        if depth[i] > depth[best] {
            best = i;
        }
    }
    Ok(best)
}

/// Blue at the start to orange at the goal.
fn pose_colour(k: usize, n: usize) -> String {
    let t = if n <= 1 {
        0.0
    } else {
        k as f64 / (n - 1) as f64
    };
    let (a, b) = ([0x2b, 0x6c, 0xc4], [0xe0, 0x6c, 0x1b]);
    let c: Vec<u8> = (0..3)
        .map(|i| (a[i] as f64 + (b[i] as f64 - a[i] as f64) * t).round() as u8)
        .collect();
    format!("#{:02x}{:02x}{:02x}", c[0], c[1], c[2])
}

/// Points whose convex hull (in any projection) is the obstacle's outline; spheres and
/// capsules are drawn exactly instead and give their axis ends.
fn outline_points(o: &Obstacle) -> Vec<DVec3> {
    match *o {
        Obstacle::Sphere { center, .. } => vec![center],
        Obstacle::Capsule { a, b, .. } => vec![a, b],
        Obstacle::Cuboid {
            center,
            rotation,
            half_extents: h,
        } => {
            let mut out = Vec::with_capacity(8);
            for sx in [-1.0, 1.0] {
                for sy in [-1.0, 1.0] {
                    for sz in [-1.0, 1.0] {
                        out.push(center + rotation * DVec3::new(sx * h.x, sy * h.y, sz * h.z));
                    }
                }
            }
            out
        }
        Obstacle::Cylinder {
            center,
            rotation,
            radius,
            half_length,
        } => {
            // 32 points per rim: the outline is within r(1 − cos(π/32)) < 0.5% of r.
            let mut out = Vec::with_capacity(64);
            for end in [-half_length, half_length] {
                for k in 0..32 {
                    let a = k as f64 * std::f64::consts::TAU / 32.0;
                    out.push(
                        center + rotation * DVec3::new(radius * a.cos(), radius * a.sin(), end),
                    );
                }
            }
            out
        }
    }
}

/// The radius a projected outline point carries (spheres and capsules), 0 otherwise.
fn outline_radius(o: &Obstacle) -> f64 {
    match *o {
        Obstacle::Sphere { radius, .. } | Obstacle::Capsule { radius, .. } => radius,
        _ => 0.0,
    }
}

/// A round length near a quarter of `width`: 1, 2 or 5 times a power of ten.
fn scale_length(width: f64) -> f64 {
    let target = (width / 4.0).max(1e-9);
    let p = 10f64.powf(target.log10().floor());
    [5.0, 2.0, 1.0]
        .into_iter()
        .map(|m| m * p)
        .find(|&l| l <= target)
        .unwrap_or(p)
}

fn length_label(l: f64) -> String {
    if l >= 1.0 {
        format!("{} m", fmt_short(l))
    } else if l >= 0.01 {
        format!("{} cm", fmt_short(l * 100.0))
    } else {
        format!("{} mm", fmt_short(l * 1000.0))
    }
}

fn fmt_short(x: f64) -> String {
    let s = format!("{x:.3}");
    s.trim_end_matches('0').trim_end_matches('.').to_string()
}

/// Three orthographic views (top, front, side) of the arm at `options.poses`
/// configurations spread along `path`, its end-effector trace and the obstacles of `env`,
/// side by side in one SVG document, each with a scale bar.
///
/// # Behavior
/// Obstacles are drawn in grey: boxes and cylinders as the convex hull of their projected
/// corners (32 points per cylinder rim), spheres as circles, capsules as round-capped
/// strokes (exact). Each pose's spheres are drawn as circles, one `<circle>` per sphere per
/// view inside a `<g class="arm">` group, coloured from blue (start) to orange (goal),
/// far ones first. The trace is a dark polyline through `options.trace_points`
/// configurations, in a `<g class="trace">` group.
///
/// # Errors
/// [`ArmError::BadPath`] for an empty path or a configuration with the wrong number of
/// values or a non-finite one; [`ArmError::BadOption`] for an option out of its range;
/// [`ArmError::UnknownLink`] for an end-effector name the robot lacks.
///
/// # Example
/// ```
/// use piano_arm::{ArmModel, Environment, Obstacle, draw};
/// use glam::DVec3;
/// let urdf = r#"<robot name="one"><link name="base"/>
///   <link name="arm"><collision><geometry><sphere radius="0.1"/></geometry>
///     <origin xyz="0.5 0 0"/></collision></link>
///   <joint name="j" type="revolute"><parent link="base"/><child link="arm"/>
///     <axis xyz="0 0 1"/><limit lower="-3" upper="3"/></joint></robot>"#;
/// let model = ArmModel::from_texts((urdf, "one.urdf"), (urdf, "one.urdf"), None).unwrap();
/// let env = Environment::new(vec![Obstacle::Sphere { center: DVec3::new(0.0, 0.6, 0.0), radius: 0.2 }]);
/// let svg = draw::orthographic_svg(&model, &env, &[[0.0], [1.5]], &Default::default()).unwrap();
/// assert!(svg.starts_with("<svg"));
/// ```
pub fn orthographic_svg<Q: AsRef<[f64]>>(
    model: &ArmModel,
    env: &Environment,
    path: &[Q],
    options: &DrawOptions,
) -> Result<String, ArmError> {
    check_options(options)?;
    let route = Route::new(model, path)?;
    let ee = end_effector(model, options.end_effector.as_deref())?;
    let poses: Vec<Vec<(DVec3, f64)>> = route
        .samples(options.poses)
        .iter()
        .map(|q| model.world_spheres(q))
        .collect();
    let trace: Vec<DVec3> = route
        .samples(options.trace_points)
        .iter()
        .map(|q| model.link_poses(q)[ee].translation)
        .collect();
    let mut views = Vec::with_capacity(3);
    for view in View::ALL {
        // The view's extent: everything drawn, plus a margin for the scale bar.
        let mut bounds = Aabb2::new(Vec2::splat(f64::INFINITY), Vec2::splat(f64::NEG_INFINITY));
        let mut grow = |p: Vec2, r: f64| {
            bounds = bounds
                .including(p - Vec2::splat(r))
                .including(p + Vec2::splat(r));
        };
        for pose in &poses {
            for &(c, r) in pose {
                grow(view.project(c).0, r);
            }
        }
        for o in &env.obstacles {
            let r = outline_radius(o);
            for p in outline_points(o) {
                grow(view.project(p).0, r);
            }
        }
        for &p in &trace {
            grow(view.project(p).0, 0.0);
        }
        let ext = bounds.extents().max(Vec2::splat(0.1));
        let pad = 0.06 * ext.x.max(ext.y);
        let view_box = Aabb2::new(
            bounds.min - Vec2::new(pad, 2.5 * pad),
            bounds.min + ext + Vec2::splat(pad),
        );
        let mut svg = Svg::with_header(view_box, options.view_px, 22.0);
        let scale = svg.scale();
        // The first view carries the title (the views are too narrow to repeat it).
        let caption = match (view, options.title.is_empty()) {
            (View::Top, false) => format!("{}: {}", options.title, view.name()),
            _ => view.name().to_string(),
        };
        svg.caption(&caption, 11.0);

        // Obstacles, far ones first.
        let mut order: Vec<(f64, usize)> = env
            .obstacles
            .iter()
            .enumerate()
            .map(|(i, o)| {
                let pts = outline_points(o);
                let depth = pts.iter().map(|&p| view.project(p).1).sum::<f64>() / pts.len() as f64;
                (depth, i)
            })
            .collect();
        order.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        svg.raw("<g class=\"obstacles\">");
        let grey = Style::fill_stroke("#9a9a9a", "#555555", 0.8).with_opacity(0.55);
        for &(_, i) in &order {
            let o = &env.obstacles[i];
            match *o {
                Obstacle::Sphere { center, radius } => {
                    svg.circle(view.project(center).0, radius, &grey)
                }
                Obstacle::Capsule { a, b, radius } => {
                    let (pa, pb) = (view.project(a).0, view.project(b).0);
                    if (pa - pb).length() * scale < 0.01 {
                        // Seen along its axis: a disc (a zero-length stroke may not show).
                        svg.circle(pa, radius, &grey);
                    } else {
                        let style =
                            Style::stroke("#9a9a9a", 2.0 * radius * scale).with_opacity(0.55);
                        svg.polyline(&[pa, pb], &style);
                    }
                }
                Obstacle::Cuboid { .. } | Obstacle::Cylinder { .. } => {
                    let pts: Vec<Vec2> = outline_points(o)
                        .iter()
                        .map(|&p| view.project(p).0)
                        .collect();
                    let hull = convex_hull(&pts);
                    svg.polygon(hull.vertices(), &grey);
                }
            }
        }
        svg.raw("</g>");

        // The arm: every sphere of every pose, far ones first; ties keep pose order.
        let mut spheres: Vec<(f64, usize, usize)> = Vec::new();
        for (k, pose) in poses.iter().enumerate() {
            for (s, &(c, _)) in pose.iter().enumerate() {
                spheres.push((view.project(c).1, k, s));
            }
        }
        spheres.sort_by(|a, b| a.0.total_cmp(&b.0).then((a.1, a.2).cmp(&(b.1, b.2))));
        let styles: Vec<Style> = (0..poses.len())
            .map(|k| {
                Style::fill_stroke(&pose_colour(k, poses.len()), "#1d2a3a", 0.4).with_opacity(0.8)
            })
            .collect();
        svg.raw("<g class=\"arm\">");
        for &(_, k, s) in &spheres {
            let (c, r) = poses[k][s];
            svg.circle(view.project(c).0, r, &styles[k]);
        }
        svg.raw("</g>");

        svg.raw("<g class=\"trace\">");
        let trace2: Vec<Vec2> = trace.iter().map(|&p| view.project(p).0).collect();
        svg.polyline(&trace2, &Style::stroke("#202020", 1.4));
        svg.raw("</g>");

        // Scale bar in the band below the drawing.
        let len = scale_length(ext.x);
        let y = bounds.min.y - 1.6 * pad;
        let x0 = bounds.min.x;
        svg.raw("<g class=\"scale\">");
        svg.polyline(
            &[Vec2::new(x0, y), Vec2::new(x0 + len, y)],
            &Style::stroke("#202020", 2.0),
        );
        svg.text(
            Vec2::new(x0 + len + 0.2 * pad, y - 0.3 * pad),
            &length_label(len),
            11.0,
            "#202020",
        );
        svg.raw("</g>");
        views.push(svg);
    }
    Ok(side_by_side(views, 8.0))
}

/// An obstacle as the player's JSON describes it.
#[derive(Serialize)]
#[serde(tag = "type", rename_all = "snake_case")]
enum JsonObstacle {
    Sphere {
        center: [f64; 3],
        radius: f64,
    },
    Box {
        center: [f64; 3],
        /// The box's local axes (the rotation's columns).
        axes: [[f64; 3]; 3],
        half_extents: [f64; 3],
    },
    Capsule {
        a: [f64; 3],
        b: [f64; 3],
        radius: f64,
    },
    Cylinder {
        center: [f64; 3],
        axes: [[f64; 3]; 3],
        radius: f64,
        half_length: f64,
    },
}

/// The data embedded in the player page.
#[derive(Serialize)]
struct PlayerData<'a> {
    title: &'a str,
    robot: &'a str,
    joint_names: &'a [String],
    /// The path's configurations, exactly as given.
    path: Vec<Vec<f64>>,
    /// For each frame, every sphere `[x, y, z, r]` (0.1 mm precision).
    frames: Vec<Vec<[f64; 4]>>,
    /// The traced link's origin in each frame.
    trace: Vec<[f64; 3]>,
    obstacles: Vec<JsonObstacle>,
}

/// Rounded to 0.1 mm: enough for a picture, and it keeps the page small.
fn r4(x: f64) -> f64 {
    (x * 1e4).round() / 1e4
}

fn r4v(v: DVec3) -> [f64; 3] {
    [r4(v.x), r4(v.y), r4(v.z)]
}

fn axes(m: &DMat3) -> [[f64; 3]; 3] {
    [r4v(m.x_axis), r4v(m.y_axis), r4v(m.z_axis)]
}

fn json_obstacle(o: &Obstacle) -> JsonObstacle {
    match *o {
        Obstacle::Sphere { center, radius } => JsonObstacle::Sphere {
            center: r4v(center),
            radius: r4(radius),
        },
        Obstacle::Cuboid {
            center,
            rotation,
            half_extents,
        } => JsonObstacle::Box {
            center: r4v(center),
            axes: axes(&rotation),
            half_extents: r4v(half_extents),
        },
        Obstacle::Capsule { a, b, radius } => JsonObstacle::Capsule {
            a: r4v(a),
            b: r4v(b),
            radius: r4(radius),
        },
        Obstacle::Cylinder {
            center,
            rotation,
            radius,
            half_length,
        } => JsonObstacle::Cylinder {
            center: r4v(center),
            axes: axes(&rotation),
            radius: r4(radius),
            half_length: r4(half_length),
        },
    }
}

/// The id of the `<script type="application/json">` element that holds the player's data.
pub const PLAYER_DATA_ID: &str = "piano-arm-data";

/// A self-contained HTML page that plays the arm's motion along `path` among the
/// obstacles of `env` in 3D: drag to orbit, the wheel to zoom, a play/pause button and a
/// time slider.
///
/// # Behavior
/// The data — the path's configurations as given, `options.frames` frames of sphere
/// centres at equal fractions of the path's joint-space length, the traced link's origin
/// per frame and the obstacles — is embedded as JSON in the element with id
/// [`PLAYER_DATA_ID`] (with `</` written `<\/` so it cannot end the element). The page
/// loads nothing: no scripts, styles, fonts or images from anywhere.
///
/// # Errors
/// As [`orthographic_svg`].
pub fn player_html<Q: AsRef<[f64]>>(
    model: &ArmModel,
    env: &Environment,
    path: &[Q],
    options: &DrawOptions,
) -> Result<String, ArmError> {
    check_options(options)?;
    let route = Route::new(model, path)?;
    let ee = end_effector(model, options.end_effector.as_deref())?;
    let configs = route.samples(options.frames);
    let data = PlayerData {
        title: &options.title,
        robot: model.name(),
        joint_names: model.joint_names(),
        path: route.points.clone(),
        frames: configs
            .iter()
            .map(|q| {
                model
                    .sphere_centers(q)
                    .into_iter()
                    .map(|s| [r4(s[0]), r4(s[1]), r4(s[2]), r4(s[3])])
                    .collect()
            })
            .collect(),
        trace: configs
            .iter()
            .map(|q| r4v(model.link_poses(q)[ee].translation))
            .collect(),
        obstacles: env.obstacles.iter().map(json_obstacle).collect(),
    };
    // Serialising plain numbers and strings cannot fail.
    let json = serde_json::to_string(&data)
        .expect("player data is plain numbers and strings")
        .replace("</", "<\\/");
    let title = html_escape(if options.title.is_empty() {
        model.name()
    } else {
        &options.title
    });
    let mut page = String::with_capacity(json.len() + PLAYER_JS.len() + 2048);
    write!(
        page,
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<title>{title}</title>\n\
         <style>{PLAYER_CSS}</style>\n</head>\n<body>\n<h1>{title}</h1>\n\
         <canvas id=\"view\" width=\"720\" height=\"540\"></canvas>\n\
         <div class=\"controls\"><button id=\"play\">pause</button>\
         <input id=\"time\" type=\"range\" min=\"0\" max=\"{max}\" value=\"0\" step=\"1\">\
         <span id=\"label\"></span></div>\n\
         <p class=\"help\">Drag to orbit, wheel to zoom. Grey: obstacles; blue to orange: the arm's spheres from start to goal; dark line: the end-effector trace. Made by piano-arm.</p>\n\
         <script type=\"application/json\" id=\"{PLAYER_DATA_ID}\">{json}</script>\n\
         <script>{PLAYER_JS}</script>\n</body>\n</html>\n",
        max = options.frames - 1
    )
    .expect("writing to a String cannot fail");
    Ok(page)
}

fn html_escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

const PLAYER_CSS: &str = "body{font-family:sans-serif;margin:16px;color:#222}\
canvas{border:1px solid #bbb;cursor:grab;touch-action:none}\
.controls{display:flex;gap:10px;align-items:center;width:720px;margin-top:6px}\
#time{flex:1}.help{font-size:13px;color:#555;width:720px}h1{font-size:18px}";

/// The renderer: orthographic projection after a yaw about z and a pitch, painter's
/// order (far first) over spheres, box faces, capsules and cylinder pieces.
const PLAYER_JS: &str = r##"
(function () {
  "use strict";
  var data = JSON.parse(document.getElementById("piano-arm-data").textContent);
  var canvas = document.getElementById("view"), ctx = canvas.getContext("2d");
  var slider = document.getElementById("time"), button = document.getElementById("play");
  var label = document.getElementById("label");
  var yaw = -0.6, pitch = 0.45, zoom = 1, frame = 0, playing = true, last = null;
  // Scene centre and radius from every frame's spheres and the obstacles' centres.
  var lo = [1e9, 1e9, 1e9], hi = [-1e9, -1e9, -1e9];
  function grow(p, r) { for (var i = 0; i < 3; i++) { lo[i] = Math.min(lo[i], p[i] - r); hi[i] = Math.max(hi[i], p[i] + r); } }
  data.frames.forEach(function (f) { f.forEach(function (s) { grow(s, s[3]); }); });
  data.obstacles.forEach(function (o) { grow(o.center || o.a, o.radius || 0); if (o.b) grow(o.b, o.radius); });
  var mid = [0, 1, 2].map(function (i) { return (lo[i] + hi[i]) / 2; });
  var ext = Math.max(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2], 0.1);
  function camera() {
    var cy = Math.cos(yaw), sy = Math.sin(yaw), cp = Math.cos(pitch), sp = Math.sin(pitch);
    // right, up and towards-viewer axes of the camera in world coordinates
    return { r: [cy, sy, 0], u: [-sy * sp, cy * sp, cp], f: [-sy * cp, cy * cp, -sp] };
  }
  function dot(a, b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
  function project(cam, p, scale) {
    var d = [p[0] - mid[0], p[1] - mid[1], p[2] - mid[2]];
    return { x: canvas.width / 2 + dot(d, cam.r) * scale, y: canvas.height / 2 - dot(d, cam.u) * scale, z: -dot(d, cam.f) };
  }
  function add(a, b, s) { return [a[0] + b[0] * s, a[1] + b[1] * s, a[2] + b[2] * s]; }
  function colour(t) {
    var a = [43, 108, 196], b = [224, 108, 27];
    return "rgb(" + [0, 1, 2].map(function (i) { return Math.round(a[i] + (b[i] - a[i]) * t); }).join(",") + ")";
  }
  function draw() {
    var cam = camera(), scale = zoom * Math.min(canvas.width, canvas.height) / (1.3 * ext);
    var items = [];
    data.obstacles.forEach(function (o) {
      if (o.type === "sphere") {
        var c = project(cam, o.center, scale);
        items.push({ z: c.z, f: function () { disc(c, o.radius * scale, "#a0a0a0"); } });
      } else if (o.type === "capsule") {
        var a = project(cam, o.a, scale), b = project(cam, o.b, scale);
        items.push({ z: (a.z + b.z) / 2, f: function () { stroke(a, b, 2 * o.radius * scale, "round"); } });
      } else if (o.type === "cylinder") {
        var e = o.axes[2], p = project(cam, add(o.center, e, -o.half_length), scale), q = project(cam, add(o.center, e, o.half_length), scale);
        items.push({ z: (p.z + q.z) / 2, f: function () { stroke(p, q, 2 * o.radius * scale, "butt"); } });
      } else if (o.type === "box") {
        var h = o.half_extents;
        for (var k = 0; k < 3; k++) {
          for (var s = -1; s <= 1; s += 2) {
            var n = o.axes[k], u = o.axes[(k + 1) % 3], v = o.axes[(k + 2) % 3];
            var hu = h[(k + 1) % 3], hv = h[(k + 2) % 3];
            var c0 = add(o.center, n, s * h[k]);
            var pts = [[-1, -1], [1, -1], [1, 1], [-1, 1]].map(function (w) { return project(cam, add(add(c0, u, w[0] * hu), v, w[1] * hv), scale); });
            var light = 0.55 + 0.35 * Math.abs(dot(n, cam.f));
            var g = Math.round(120 + 100 * light);
            items.push({ z: pts.reduce(function (m, p) { return m + p.z; }, 0) / 4, f: face(pts, "rgba(" + g + "," + g + "," + g + ",0.55)") });
          }
        }
      }
    });
    var spheres = data.frames[frame], t = frame / (data.frames.length - 1);
    spheres.forEach(function (s) {
      var c = project(cam, s, scale);
      items.push({ z: c.z, f: function () { disc(c, s[3] * scale, colour(t)); } });
    });
    items.sort(function (a, b) { return a.z - b.z; });
    ctx.fillStyle = "#ffffff"; ctx.fillRect(0, 0, canvas.width, canvas.height);
    items.forEach(function (it) { it.f(); });
    ctx.strokeStyle = "#202020"; ctx.lineWidth = 1.5; ctx.beginPath();
    data.trace.forEach(function (p, i) { var q = project(cam, p, scale); if (i === 0) ctx.moveTo(q.x, q.y); else ctx.lineTo(q.x, q.y); });
    ctx.stroke();
    label.textContent = "frame " + (frame + 1) + " / " + data.frames.length;
  }
  function disc(c, r, fill) {
    var g = ctx.createRadialGradient(c.x - r / 3, c.y - r / 3, r / 8, c.x, c.y, r);
    g.addColorStop(0, "#ffffff"); g.addColorStop(1, fill);
    ctx.fillStyle = g; ctx.beginPath(); ctx.arc(c.x, c.y, Math.max(r, 0.5), 0, 2 * Math.PI); ctx.fill();
  }
  function stroke(a, b, w, cap) {
    ctx.strokeStyle = "rgba(150,150,150,0.7)"; ctx.lineWidth = Math.max(w, 1); ctx.lineCap = cap;
    ctx.beginPath(); ctx.moveTo(a.x, a.y); ctx.lineTo(b.x, b.y); ctx.stroke(); ctx.lineCap = "butt";
  }
  function face(pts, fill) {
    return function () {
      ctx.fillStyle = fill; ctx.strokeStyle = "#666666"; ctx.lineWidth = 0.6; ctx.beginPath();
      pts.forEach(function (p, i) { if (i === 0) ctx.moveTo(p.x, p.y); else ctx.lineTo(p.x, p.y); });
      ctx.closePath(); ctx.fill(); ctx.stroke();
    };
  }
  var dragging = null;
  canvas.addEventListener("pointerdown", function (e) { dragging = [e.clientX, e.clientY]; canvas.setPointerCapture(e.pointerId); });
  canvas.addEventListener("pointermove", function (e) {
    if (!dragging) return;
    yaw -= (e.clientX - dragging[0]) * 0.01;
    pitch = Math.max(-1.5, Math.min(1.5, pitch + (e.clientY - dragging[1]) * 0.01));
    dragging = [e.clientX, e.clientY]; draw();
  });
  canvas.addEventListener("pointerup", function () { dragging = null; });
  canvas.addEventListener("wheel", function (e) { e.preventDefault(); zoom *= e.deltaY < 0 ? 1.1 : 1 / 1.1; draw(); }, { passive: false });
  slider.addEventListener("input", function () { frame = +slider.value; playing = false; button.textContent = "play"; draw(); });
  button.addEventListener("click", function () {
    playing = !playing; button.textContent = playing ? "pause" : "play";
    if (playing && frame === data.frames.length - 1) frame = 0;
  });
  function tick(now) {
    if (playing && (last === null || now - last > 40)) {
      last = now; frame = (frame + 1) % data.frames.length; slider.value = frame; draw();
    }
    requestAnimationFrame(tick);
  }
  draw(); requestAnimationFrame(tick);
})();
"##;
