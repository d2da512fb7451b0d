//! Pictures of scenes, planner graphs and paths, as SVG.
//!
//! A [`SceneView`] says how to draw a scene's background and how to place a state of its
//! space in the picture (a disc's centre, a polygon's outline, an arm's links, a mesh's
//! shadow seen from above). [`draw_plan`] combines it with a planner's graph and path.

use piano_collision::robot::{ChainRobot, DiscRobot, MeshRobot, RigidPolygonRobot};
use piano_collision::{Shape2, Shape3, World2, World3};
use piano_cspace::{Real, RealVectorSpace, SE2Space, SE3Space, Se2, Se3, StateSpace, TorusSpace};
use piano_geom::svg::{Style, Svg};
use piano_geom::{Aabb2, Polygon, Vec2, Vec3, convex_hull};
use piano_sampling::PlannerGraph;
use std::sync::Arc;

/// Obstacle fill colour.
pub const OBSTACLE: &str = "#5b6470";
/// Start colour.
pub const START: &str = "#1a9850";
/// Goal colour.
pub const GOAL: &str = "#d73027";
/// Path colour.
pub const PATH: &str = "#2166ac";
/// Colour of a simplified path.
pub const SIMPLIFIED: &str = "#1a9850";
/// Tree colours (start tree, goal tree, further components).
pub const TREES: [&str; 4] = ["#f4a582", "#92c5de", "#b8e186", "#c2a5cf"];

/// How a scene and the states of its space appear in a top-down picture.
pub trait SceneView<S: StateSpace> {
    /// The part of the plane the picture shows.
    fn view_box(&self) -> Aabb2;
    /// Draws the bounds and obstacles.
    fn draw_background(&self, svg: &mut Svg);
    /// Where a state appears as a tree vertex.
    fn point(&self, state: &S::State) -> Vec2;
    /// Draws the robot placed at `state`.
    fn draw_robot(&self, state: &S::State, svg: &mut Svg, style: &Style);
    /// Whether `point` is affine along the space's interpolation (edges may then be drawn
    /// as straight segments).
    fn straight_edges(&self) -> bool {
        true
    }

    /// A second picture to show beside the workspace (the C-space of a 2-joint arm).
    fn extra_panel(&self, _picture: &PlanPicture<'_, S>) -> Option<Svg> {
        None
    }
}

/// Draws the obstacles of a planar world.
pub fn draw_world2(svg: &mut Svg, world: &World2) {
    let style = Style::fill(OBSTACLE);
    for o in world.obstacles() {
        match &o.shape {
            Shape2::Circle { center, radius } => svg.circle(*center, *radius, &style),
            other => svg.polygon(
                other.to_polygon().expect("boxes and polygons").vertices(),
                &style,
            ),
        }
    }
}

fn project(p: Vec3) -> Vec2 {
    Vec2::new(p.x, p.y)
}

/// Draws the obstacles of a spatial world seen from above (+z towards the viewer).
pub fn draw_world3_top(svg: &mut Svg, world: &World3) {
    let solid = Style::fill(OBSTACLE).with_opacity(0.55);
    for o in world.obstacles() {
        match &o.shape {
            Shape3::Sphere { center, radius } => svg.circle(project(*center), *radius, &solid),
            Shape3::Mesh(mesh) => {
                let faint = Style::fill(OBSTACLE).with_opacity(0.18);
                for t in &mesh.triangles {
                    let pts: Vec<Vec2> = t
                        .iter()
                        .map(|&i| project(mesh.vertices[i as usize]))
                        .collect();
                    if Polygon::new(pts.clone()).area() > 1e-12 {
                        svg.polygon(&pts, &faint);
                    }
                }
            }
            other => {
                // Hull of the projected corners (cuboid) or sampled rims (capsule, cylinder).
                let pts = spatial_outline(other);
                svg.polygon(convex_hull(&pts).vertices(), &solid);
            }
        }
    }
}

fn spatial_outline(shape: &Shape3) -> Vec<Vec2> {
    let ring = |c: Vec3, r: Real, rot: piano_geom::Quat| -> Vec<Vec2> {
        (0..24)
            .map(|i| {
                let a = i as Real * std::f64::consts::TAU / 24.0;
                project(c + rot * Vec3::new(r * a.cos(), r * a.sin(), 0.0))
            })
            .collect()
    };
    match shape {
        Shape3::Cuboid {
            center,
            half_extents,
            rotation,
        } => (0..8)
            .map(|i| {
                let s = Vec3::new(
                    if i & 1 == 0 { -1.0 } else { 1.0 },
                    if i & 2 == 0 { -1.0 } else { 1.0 },
                    if i & 4 == 0 { -1.0 } else { 1.0 },
                );
                project(*center + *rotation * (s * *half_extents))
            })
            .collect(),
        Shape3::Capsule { a, b, radius } => {
            let mut v = Vec::new();
            for c in [a, b] {
                for i in 0..24 {
                    let t = i as Real * std::f64::consts::TAU / 24.0;
                    v.push(project(*c) + Vec2::new(t.cos(), t.sin()) * *radius);
                }
            }
            v
        }
        Shape3::Cylinder {
            center,
            half_height,
            radius,
            rotation,
        } => {
            let axis = *rotation * Vec3::Z * *half_height;
            let mut v = ring(*center + axis, *radius, *rotation);
            v.extend(ring(*center - axis, *radius, *rotation));
            v
        }
        Shape3::Sphere { center, radius } => ring(*center, *radius, piano_geom::Quat::IDENTITY),
        Shape3::Mesh(m) => m.vertices.iter().map(|&p| project(p)).collect(),
    }
}

fn bounds_box(min: &[Real], max: &[Real]) -> Aabb2 {
    Aabb2::new(Vec2::new(min[0], min[1]), Vec2::new(max[0], max[1]))
}

fn draw_bounds(svg: &mut Svg, b: Aabb2) {
    svg.rect(b, &Style::fill_stroke("#fbfbf8", "#999999", 1.0));
}

/// A point or disc robot in R².
pub struct DiscView {
    /// The obstacles.
    pub world: Arc<World2>,
    /// The position bounds.
    pub bounds: Aabb2,
    /// The disc radius (0 for a point).
    pub radius: Real,
}

impl DiscView {
    /// The view of a disc robot's scene.
    pub fn disc(robot: &DiscRobot, bounds_min: &[Real], bounds_max: &[Real]) -> Self {
        Self {
            world: robot.world.clone(),
            bounds: bounds_box(bounds_min, bounds_max),
            radius: robot.radius,
        }
    }
}

impl SceneView<RealVectorSpace<2>> for DiscView {
    fn view_box(&self) -> Aabb2 {
        self.bounds
    }
    fn draw_background(&self, svg: &mut Svg) {
        draw_bounds(svg, self.bounds);
        draw_world2(svg, &self.world);
    }
    fn point(&self, s: &[Real; 2]) -> Vec2 {
        Vec2::new(s[0], s[1])
    }
    fn draw_robot(&self, s: &[Real; 2], svg: &mut Svg, style: &Style) {
        if self.radius > 0.0 {
            svg.circle(self.point(s), self.radius, style);
        } else {
            svg.dot(self.point(s), 4.0, style);
        }
    }
}

/// A rigid polygon in SE(2).
pub struct PolygonView {
    /// The robot (with its world).
    pub robot: RigidPolygonRobot,
    /// The position bounds.
    pub bounds: Aabb2,
}

impl SceneView<SE2Space> for PolygonView {
    fn view_box(&self) -> Aabb2 {
        self.bounds
    }
    fn draw_background(&self, svg: &mut Svg) {
        draw_bounds(svg, self.bounds);
        draw_world2(svg, &self.robot.world);
    }
    fn point(&self, s: &Se2) -> Vec2 {
        s.position()
    }
    fn draw_robot(&self, s: &Se2, svg: &mut Svg, style: &Style) {
        svg.polygon(self.robot.placed(s).vertices(), style);
    }
}

/// A planar chain; tree vertices are drawn at the chain's tip.
pub struct ChainView {
    /// The robot (with its world).
    pub robot: ChainRobot,
    /// The picture's extent: the obstacles and everything the arm can reach.
    pub bounds: Aabb2,
    /// Joint limits (`None` for unlimited revolute joints).
    pub limits: Option<(Vec<Real>, Vec<Real>)>,
}

impl ChainView {
    /// The view of a chain robot's scene.
    pub fn new(robot: &ChainRobot, limits: Option<(Vec<Real>, Vec<Real>)>) -> Self {
        let reach: Real = robot.arm.link_lengths.iter().sum::<Real>() + robot.half_width;
        let arm_box = Aabb2::new(
            robot.arm.base - Vec2::splat(reach),
            robot.arm.base + Vec2::splat(reach),
        );
        let w = robot.world.aabb();
        let bounds = if w.is_empty() {
            arm_box
        } else {
            arm_box.merged(&w)
        };
        Self {
            robot: robot.clone(),
            bounds: bounds.loosened(0.05 * reach),
            limits,
        }
    }

    /// The configuration space of a 2-joint chain over (θ₁, θ₂) ∈ [−π, π)²: blocked cells
    /// (rasterised with the robot's own checker), joint limits, the planner's graph and
    /// the path, with edges that wrap round the torus split at the seam.
    pub fn cspace_panel<S: StateSpace>(
        &self,
        picture: &PlanPicture<'_, S>,
        joints: impl Fn(&S::State) -> [Real; 2],
    ) -> Svg {
        use piano_geom::PI;
        let view = Aabb2::new(Vec2::splat(-PI), Vec2::splat(PI));
        let mut svg = Svg::with_header(view.loosened(0.05), 560.0, 28.0);
        svg.caption("configuration space (θ₁, θ₂), torus coordinates", 15.0);
        svg.rect(view, &Style::fill_stroke("#fbfbf8", "#999999", 1.0));
        let n = 128;
        let raster = piano_cspace::arm::rasterize_2d(n, |q| !self.robot.is_valid_joints(&q));
        let cell = std::f64::consts::TAU / n as Real;
        let blocked = Style::fill(OBSTACLE);
        for j in 0..n {
            // Merge runs of blocked cells in a row into one rectangle.
            let mut i = 0;
            while i < n {
                if raster.is_blocked(i, j) {
                    let start = i;
                    while i < n && raster.is_blocked(i, j) {
                        i += 1;
                    }
                    let lo = Vec2::new(-PI + start as Real * cell, -PI + j as Real * cell);
                    // Slightly taller than a cell so anti-aliasing leaves no seams between rows.
                    let hi = Vec2::new(-PI + i as Real * cell, -PI + (j as Real + 1.25) * cell);
                    svg.rect(Aabb2::new(lo, hi), &blocked);
                } else {
                    i += 1;
                }
            }
        }
        if let Some((lo, hi)) = &self.limits {
            let shade = Style::fill("#d9b38c").with_opacity(0.5);
            let inside = Aabb2::new(Vec2::new(lo[0], lo[1]), Vec2::new(hi[0], hi[1]));
            for b in [
                Aabb2::new(view.min, Vec2::new(inside.min.x, view.max.y)),
                Aabb2::new(Vec2::new(inside.max.x, view.min.y), view.max),
                Aabb2::new(
                    Vec2::new(inside.min.x, view.min.y),
                    Vec2::new(inside.max.x, inside.min.y),
                ),
                Aabb2::new(
                    Vec2::new(inside.min.x, inside.max.y),
                    Vec2::new(inside.max.x, view.max.y),
                ),
            ] {
                if !b.is_empty() && b.measure() > 0.0 {
                    svg.rect(b, &shade);
                }
            }
        }
        // Splits a motion into drawable pieces, breaking where it wraps round.
        let pieces = |a: &S::State, b: &S::State| -> Vec<Vec<Vec2>> {
            let mut out = vec![vec![]];
            for k in 0..=8 {
                let s = picture.space.interpolate(a, b, k as Real / 8.0);
                let q = joints(&s);
                let p = Vec2::new(q[0], q[1]);
                if let Some(last) = out.last().and_then(|l: &Vec<Vec2>| l.last().copied())
                    && (p - last).abs().max_element() > PI
                {
                    out.push(vec![]);
                }
                out.last_mut().unwrap().push(p);
            }
            out
        };
        let mut segs = Vec::new();
        for &(a, b) in &picture.graph.edges {
            for piece in pieces(&picture.graph.states[a], &picture.graph.states[b]) {
                segs.extend(piece.windows(2).map(|w| (w[0], w[1])));
            }
        }
        svg.segments(&segs, &Style::stroke(TREES[0], 1.0));
        if let Some(path) = picture.path {
            for w in path.windows(2) {
                for piece in pieces(&w[0], &w[1]) {
                    svg.polyline(&piece, &Style::stroke(PATH, 2.5));
                }
            }
        }
        let dot = |svg: &mut Svg, s: &S::State, colour: &str| {
            let q = joints(s);
            svg.dot(
                Vec2::new(q[0], q[1]),
                5.0,
                &Style::fill_stroke(colour, "#222222", 1.0),
            );
        };
        dot(&mut svg, picture.start, START);
        if let Some(g) = picture.goal {
            dot(&mut svg, g, GOAL);
        }
        svg
    }

    fn tip(&self, q: &[Real]) -> Vec2 {
        *self
            .robot
            .arm
            .joint_positions(q)
            .last()
            .expect("at least one link")
    }

    fn draw_arm(&self, q: &[Real], svg: &mut Svg, style: &Style) {
        if self.robot.half_width > 0.0 {
            for p in self.robot.link_polygons(q) {
                svg.polygon(p.vertices(), style);
            }
        } else {
            let line = Style::stroke(&style.fill, 3.0).with_opacity(style.opacity);
            svg.polyline(&self.robot.arm.joint_positions(q), &line);
        }
        svg.dot(self.robot.arm.base, 3.0, &Style::fill("#333333"));
    }
}

impl<const N: usize> SceneView<RealVectorSpace<N>> for ChainView {
    fn view_box(&self) -> Aabb2 {
        self.bounds
    }
    fn draw_background(&self, svg: &mut Svg) {
        draw_world2(svg, &self.robot.world);
    }
    fn point(&self, q: &[Real; N]) -> Vec2 {
        self.tip(q)
    }
    fn draw_robot(&self, q: &[Real; N], svg: &mut Svg, style: &Style) {
        self.draw_arm(q, svg, style);
    }
    fn straight_edges(&self) -> bool {
        false
    }
    fn extra_panel(&self, picture: &PlanPicture<'_, RealVectorSpace<N>>) -> Option<Svg> {
        (N == 2).then(|| self.cspace_panel(picture, |q: &[Real; N]| [q[0], q[1]]))
    }
}

impl<const N: usize> SceneView<TorusSpace<N>> for ChainView {
    fn view_box(&self) -> Aabb2 {
        self.bounds
    }
    fn draw_background(&self, svg: &mut Svg) {
        draw_world2(svg, &self.robot.world);
    }
    fn point(&self, q: &[Real; N]) -> Vec2 {
        self.tip(q)
    }
    fn draw_robot(&self, q: &[Real; N], svg: &mut Svg, style: &Style) {
        self.draw_arm(q, svg, style);
    }
    fn straight_edges(&self) -> bool {
        false
    }
    fn extra_panel(&self, picture: &PlanPicture<'_, TorusSpace<N>>) -> Option<Svg> {
        (N == 2).then(|| self.cspace_panel(picture, |q: &[Real; N]| [q[0], q[1]]))
    }
}

/// A spatial scene seen from above: sphere robots in R³ and mesh robots in SE(2)/SE(3).
pub struct TopView {
    /// The obstacles.
    pub world: Arc<World3>,
    /// The position bounds (x and y).
    pub bounds: Aabb2,
    /// The robot's vertices in its own frame (empty for a sphere).
    pub robot_vertices: Vec<Vec3>,
    /// The sphere radius (for sphere robots).
    pub radius: Real,
}

impl TopView {
    /// The view of a mesh robot's scene.
    pub fn mesh(robot: &MeshRobot, bounds_min: &[Real], bounds_max: &[Real]) -> Self {
        Self {
            world: robot.world.clone(),
            bounds: bounds_box(bounds_min, bounds_max),
            robot_vertices: robot.mesh.vertices.clone(),
            radius: 0.0,
        }
    }

    fn shadow(&self, pose: &piano_geom::Pose3) -> Polygon {
        let pts: Vec<Vec2> = self
            .robot_vertices
            .iter()
            .map(|&v| project(pose.transform_point(v)))
            .collect();
        convex_hull(&pts)
    }

    fn background(&self, svg: &mut Svg) {
        draw_bounds(svg, self.bounds);
        draw_world3_top(svg, &self.world);
    }
}

impl SceneView<RealVectorSpace<3>> for TopView {
    fn view_box(&self) -> Aabb2 {
        self.bounds
    }
    fn draw_background(&self, svg: &mut Svg) {
        self.background(svg);
    }
    fn point(&self, s: &[Real; 3]) -> Vec2 {
        Vec2::new(s[0], s[1])
    }
    fn draw_robot(&self, s: &[Real; 3], svg: &mut Svg, style: &Style) {
        if self.radius > 0.0 {
            svg.circle(Vec2::new(s[0], s[1]), self.radius, style);
        } else {
            svg.dot(Vec2::new(s[0], s[1]), 4.0, style);
        }
    }
}

impl SceneView<SE2Space> for TopView {
    fn view_box(&self) -> Aabb2 {
        self.bounds
    }
    fn draw_background(&self, svg: &mut Svg) {
        self.background(svg);
    }
    fn point(&self, s: &Se2) -> Vec2 {
        s.position()
    }
    fn draw_robot(&self, s: &Se2, svg: &mut Svg, style: &Style) {
        svg.polygon(self.shadow(&MeshRobot::planar_pose(s)).vertices(), style);
    }
}

impl SceneView<SE3Space> for TopView {
    fn view_box(&self) -> Aabb2 {
        self.bounds
    }
    fn draw_background(&self, svg: &mut Svg) {
        self.background(svg);
    }
    fn point(&self, s: &Se3) -> Vec2 {
        project(s.position)
    }
    fn draw_robot(&self, s: &Se3, svg: &mut Svg, style: &Style) {
        svg.polygon(self.shadow(&s.pose()).vertices(), style);
    }
}

/// Dense states along a path, at most `step` apart in the space's metric.
pub fn densify<S: StateSpace>(space: &S, path: &[S::State], step: Real) -> Vec<S::State> {
    let mut out = Vec::new();
    for w in path.windows(2) {
        let n = ((space.distance(&w[0], &w[1]) / step).ceil() as usize).max(1);
        for j in 0..n {
            out.push(space.interpolate(&w[0], &w[1], j as Real / n as Real));
        }
    }
    if let Some(last) = path.last() {
        out.push(last.clone());
    }
    out
}

/// What to draw in a planning picture.
pub struct PlanPicture<'a, S: StateSpace> {
    /// The space (for interpolating edges and paths).
    pub space: &'a S,
    /// The planner's graph.
    pub graph: &'a PlannerGraph<S::State>,
    /// The path, if one was found.
    pub path: Option<&'a [S::State]>,
    /// The path after simplification, if asked for (drawn on top, dashed).
    pub simplified: Option<&'a [S::State]>,
    /// The start state.
    pub start: &'a S::State,
    /// The goal state.
    pub goal: Option<&'a S::State>,
    /// A caption.
    pub title: String,
}

/// Draws the scene, the planner's graph, the path with the robot's footprint along it,
/// and the start and goal.
pub fn draw_plan<S: StateSpace>(view: &dyn SceneView<S>, picture: &PlanPicture<'_, S>) -> Svg {
    let mut svg = plan_canvas(view, &picture.title);
    let space = picture.space;
    let g = picture.graph;
    // Edges, one path element per tree colour.
    let pieces = if view.straight_edges() { 1 } else { 6 };
    let mut by_label: Vec<Vec<(Vec2, Vec2)>> = vec![Vec::new(); TREES.len()];
    for &(a, b) in &g.edges {
        let label = (g.labels.get(b).copied().unwrap_or(0) as usize).min(TREES.len() - 1);
        let mut prev = view.point(&g.states[a]);
        for k in 1..=pieces {
            let s = if k == pieces {
                g.states[b].clone()
            } else {
                space.interpolate(&g.states[a], &g.states[b], k as Real / pieces as Real)
            };
            let p = view.point(&s);
            by_label[label].push((prev, p));
            prev = p;
        }
    }
    for (label, segs) in by_label.iter().enumerate() {
        svg.segments(segs, &Style::stroke(TREES[label], 1.0));
    }
    // Footprints along the path, then the path itself.
    if let Some(path) = picture.path {
        let length: Real = path.windows(2).map(|w| space.distance(&w[0], &w[1])).sum();
        if length > 0.0 {
            let dense = densify(space, path, length / 400.0);
            let shown = 16usize;
            for k in 1..shown {
                let s = &dense[k * (dense.len() - 1) / shown];
                view.draw_robot(
                    s,
                    &mut svg,
                    &Style::fill_stroke(PATH, PATH, 0.5).with_opacity(0.18),
                );
            }
            let line: Vec<Vec2> = dense.iter().map(|s| view.point(s)).collect();
            svg.polyline(&line, &Style::stroke(PATH, 2.5));
        }
    }
    if let Some(path) = picture.simplified {
        let length: Real = path.windows(2).map(|w| space.distance(&w[0], &w[1])).sum();
        if length > 0.0 {
            let dense = densify(space, path, length / 400.0);
            let line: Vec<Vec2> = dense.iter().map(|s| view.point(s)).collect();
            svg.polyline(&line, &Style::stroke(SIMPLIFIED, 2.5));
        }
    }
    draw_start_and_goal(view, picture, &mut svg);
    svg
}

/// The canvas of a planning picture: the scene's view box with a small margin, the
/// caption and the background. The static picture and its animation start from it, so
/// that their coordinates agree point for point.
pub fn plan_canvas<S: StateSpace>(view: &dyn SceneView<S>, title: &str) -> Svg {
    let bounds = view.view_box();
    let mut svg = Svg::with_header(
        bounds.loosened(0.02 * bounds.extents().max_element()),
        800.0,
        28.0,
    );
    svg.caption(title, 15.0);
    view.draw_background(&mut svg);
    svg
}

/// Draws the robot at the picture's start (green) and goal (red), on top.
pub fn draw_start_and_goal<S: StateSpace>(
    view: &dyn SceneView<S>,
    picture: &PlanPicture<'_, S>,
    svg: &mut Svg,
) {
    view.draw_robot(
        picture.start,
        svg,
        &Style::fill_stroke(START, "#0b4f2a", 1.0).with_opacity(0.85),
    );
    if let Some(goal) = picture.goal {
        view.draw_robot(
            goal,
            svg,
            &Style::fill_stroke(GOAL, "#7f1010", 1.0).with_opacity(0.85),
        );
    }
}

/// Colour of a bug robot's hit points (where boundary following starts).
pub const HIT: &str = "#e66101";
/// Colour of a bug robot's leave points (where motion to the goal resumes).
pub const LEAVE: &str = "#5e3c99";

/// What the pictures of a bug algorithm's run show.
pub struct BugPicture<'a> {
    /// The obstacles the robot met (grown by a disc robot's radius).
    pub obstacles: &'a [Polygon],
    /// The polyline the robot drove, from the start.
    pub trace: &'a [Vec2],
    /// Its hits and leaves.
    pub events: &'a [piano_bug::Event],
    /// The start.
    pub start: Vec2,
    /// The goal.
    pub goal: Vec2,
    /// The scene's bounds, if it has any (the picture shows them too).
    pub bounds: Option<Aabb2>,
    /// A caption.
    pub title: String,
}

/// The canvas of a bug picture: everything the robot drove, the obstacles and the
/// bounds in view, the caption, the obstacles and the start–goal line (the m-line).
/// The static picture and its animation start from it, so their coordinates agree.
pub fn bug_canvas(p: &BugPicture<'_>) -> Svg {
    let mut bounds = Aabb2::from_points(p.trace.iter().copied().chain([p.start, p.goal]));
    for o in p.obstacles {
        bounds = bounds.merged(&o.aabb());
    }
    if let Some(b) = p.bounds {
        bounds = bounds.merged(&b);
    }
    let view = bounds.loosened(0.03 * bounds.extents().max_element().max(1.0));
    let mut svg = Svg::with_header(view, 720.0, 26.0);
    svg.caption(&p.title, 14.0);
    for o in p.obstacles {
        svg.polygon(o.vertices(), &Style::fill(OBSTACLE));
    }
    svg.polyline(&[p.start, p.goal], &Style::stroke("#bbbbbb", 1.0));
    svg
}

/// The picture of a bug run: the driven trace, its hit and leave points, start and goal.
pub fn draw_bug(p: &BugPicture<'_>) -> Svg {
    let mut svg = bug_canvas(p);
    svg.polyline(p.trace, &Style::stroke(PATH, 2.5));
    for e in p.events {
        match e.kind {
            piano_bug::EventKind::Hit { .. } => svg.dot(e.at, 4.0, &Style::fill(HIT)),
            piano_bug::EventKind::Leave { .. } => svg.dot(e.at, 4.0, &Style::fill(LEAVE)),
            piano_bug::EventKind::End => {}
        }
    }
    svg.dot(p.start, 5.0, &Style::fill(START));
    svg.dot(p.goal, 5.0, &Style::fill(GOAL));
    svg
}
