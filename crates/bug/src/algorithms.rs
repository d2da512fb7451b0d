//! The four algorithms and the simulation loop.

use crate::BugError;
use crate::world::{BoundaryPos, FollowSide, MAX_COORD, World, check_coordinate};
use piano_geom::{Segment2, Turn, Vec2, turn};

/// Which bug algorithm to run.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Algorithm {
    /// Leave the boundary as soon as the goal direction is free (incomplete).
    Bug0,
    /// Tour the whole obstacle, leave at the point closest to the goal.
    Bug1,
    /// Leave on the m-line, closer to the goal than the hit point.
    Bug2,
    /// Range sensor: head for the best sensed corner; follow boundaries while nothing
    /// sensed is closer to the goal than the boundary already met.
    TangentBug,
}

impl Algorithm {
    /// The algorithm's lower-case name (`bug0`, `bug1`, `bug2`, `tangent`).
    pub fn name(self) -> &'static str {
        match self {
            Algorithm::Bug0 => "bug0",
            Algorithm::Bug1 => "bug1",
            Algorithm::Bug2 => "bug2",
            Algorithm::TangentBug => "tangent",
        }
    }
}

/// Parameters of a simulation.
#[derive(Clone, Debug, PartialEq)]
pub struct BugParams {
    /// Which way to follow boundaries (default: obstacle on the right).
    pub side: FollowSide,
    /// TangentBug's sensor radius (default 2).
    pub sensor_range: f64,
    /// TangentBug's step length (default 0.05); the contact algorithms move from event to
    /// event exactly.
    pub step: f64,
    /// Give up after driving this far (default: `None`, meaning
    /// 4·(D + 2·Σ perimeters) + 10, well above every algorithm's bound).
    pub max_length: Option<f64>,
}

impl Default for BugParams {
    fn default() -> Self {
        Self {
            side: FollowSide::Right,
            sensor_range: 2.0,
            step: 0.05,
            max_length: None,
        }
    }
}

/// How a run ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Status {
    /// At the goal.
    Reached,
    /// The algorithm proved the goal unreachable (Bug1, Bug2, TangentBug).
    Unreachable,
    /// The robot came back to a hit point it had already left: it would loop forever
    /// (Bug0's failure mode).
    LoopDetected,
    /// The length budget ran out.
    LimitReached,
}

impl Status {
    /// A lower-case name for output.
    pub fn name(self) -> &'static str {
        match self {
            Status::Reached => "reached",
            Status::Unreachable => "unreachable",
            Status::LoopDetected => "loop detected",
            Status::LimitReached => "length limit reached",
        }
    }
}

/// What happened at a point of the trace.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum EventKind {
    /// Contact with an obstacle: boundary following starts.
    Hit {
        /// The obstacle.
        obstacle: usize,
    },
    /// Boundary following ends: motion to the goal resumes.
    Leave {
        /// The obstacle.
        obstacle: usize,
    },
    /// The run ended (see [`Run::status`]).
    End,
}

/// An event and where it happened.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Event {
    /// What.
    pub kind: EventKind,
    /// Where.
    pub at: Vec2,
    /// The index of the trace point where it happened.
    pub index: usize,
}

/// The result of a simulation.
#[derive(Clone, Debug, PartialEq)]
pub struct Run {
    /// The algorithm.
    pub algorithm: Algorithm,
    /// How it ended.
    pub status: Status,
    /// The robot's path: every point it drove through, from the start.
    pub trace: Vec<Vec2>,
    /// Hits and leaves, in order.
    pub events: Vec<Event>,
    /// The length of the trace.
    pub length: f64,
}

struct Sim<'a> {
    world: &'a World,
    goal: Vec2,
    trace: Vec<Vec2>,
    events: Vec<Event>,
    length: f64,
    budget: f64,
}

impl Sim<'_> {
    fn here(&self) -> Vec2 {
        *self.trace.last().expect("the trace starts at the start")
    }

    fn go(&mut self, p: Vec2) {
        let h = self.here();
        if h.distance(p) > 0.0 {
            self.length += h.distance(p);
            self.trace.push(p);
        }
    }

    fn event(&mut self, kind: EventKind) {
        let at = self.here();
        self.events.push(Event {
            kind,
            at,
            index: self.trace.len() - 1,
        });
    }

    fn over_budget(&self) -> bool {
        self.length > self.budget
    }

    /// Motion to the goal: straight until contact. `Ok(None)` at the goal.
    fn drive_to_goal(&mut self) -> Option<BoundaryPos> {
        let x = self.here();
        match self.world.move_until_contact(x, self.goal) {
            None => {
                self.go(self.goal);
                None
            }
            Some((_, b)) => {
                let p = self.world.point(b);
                self.go(p);
                self.event(EventKind::Hit {
                    obstacle: b.obstacle,
                });
                Some(b)
            }
        }
    }

    fn finish(mut self, algorithm: Algorithm, status: Status) -> Run {
        self.event(EventKind::End);
        Run {
            algorithm,
            status,
            trace: self.trace,
            events: self.events,
            length: self.length,
        }
    }
}

/// Where a boundary walk piece meets a point `h` strictly after its start (for
/// detecting the return to a hit point): the fraction along `from → to`.
fn passes(from: Vec2, to: Vec2, h: Vec2) -> Option<f64> {
    let s = Segment2::new(from, to);
    let (q, u) = s.closest_point(h);
    (q.distance(h) <= 1e-9 && from.distance(h) > 1e-9).then_some(u)
}

/// The boundary position of the point at fraction `u` of a walk piece.
fn pos_on_piece(world: &World, b: BoundaryPos, side: FollowSide, u: f64) -> BoundaryPos {
    let e = world.walk_edge(b, side);
    let (from, to, _) = world.walk(b, side);
    let p = from + (to - from) * u;
    let (a, c) = world.edge(b.obstacle, e);
    let len2 = (c - a).length_squared();
    let t = if len2 > 0.0 {
        ((p - a).dot(c - a) / len2).clamp(0.0, 1.0)
    } else {
        0.0
    };
    world.canonical(BoundaryPos { edge: e, t, ..b })
}

/// The most steps TangentBug may need to drive its length budget: 10⁶ (which bounds the
/// run's time and its trace to a few tens of megabytes).
pub const MAX_STEPS: f64 = 1e6;

/// Runs `algorithm` from `start` to `goal` in `world`.
///
/// # Errors
/// [`BugError::StartInObstacle`] for a start strictly inside an obstacle, and
/// [`BugError::BadParameter`] for a step outside (0, 10⁶], a non-positive sensor range,
/// a non-positive or infinite `max_length`, or (TangentBug) a step so small that the
/// length budget would take more than [`MAX_STEPS`] steps; [`BugError::BadCoordinate`]
/// for a start or goal coordinate outside ±[`MAX_COORD`]. A goal inside an
/// obstacle is not an error: it is what the algorithms must discover
/// ([`Status::Unreachable`], or [`Status::LoopDetected`] for Bug0).
pub fn simulate(
    world: &World,
    start: Vec2,
    goal: Vec2,
    algorithm: Algorithm,
    params: &BugParams,
) -> Result<Run, BugError> {
    for (what, p) in [("start", start), ("goal", goal)] {
        check_coordinate(p.x, || format!("{what} x"))?;
        check_coordinate(p.y, || format!("{what} y"))?;
    }
    if let Some(o) = world.inside(start) {
        return Err(BugError::StartInObstacle {
            x: start.x,
            y: start.y,
            obstacle: o,
        });
    }
    if !(params.step > 0.0 && params.step <= MAX_COORD) {
        return Err(BugError::BadParameter {
            name: "step",
            message: format!("must be in (0, 1e6], got {:?}", params.step),
        });
    }
    if params.sensor_range.is_nan() || params.sensor_range <= 0.0 {
        return Err(BugError::BadParameter {
            name: "sensor_range",
            message: format!("must be positive, got {:?}", params.sensor_range),
        });
    }
    if let Some(m) = params.max_length
        && !(m > 0.0 && m.is_finite())
    {
        return Err(BugError::BadParameter {
            name: "max_length",
            message: format!("must be positive and finite, got {m:?}"),
        });
    }
    let perimeters: f64 = (0..world.obstacles().len())
        .map(|o| world.perimeter(o))
        .sum();
    let budget = params
        .max_length
        .unwrap_or(4.0 * (start.distance(goal) + 2.0 * perimeters) + 10.0);
    // TangentBug drives in steps: bound their number (and the trace's size) up front.
    let steps = budget / params.step;
    if algorithm == Algorithm::TangentBug && steps > MAX_STEPS {
        return Err(BugError::BadParameter {
            name: "step",
            message: format!(
                "{:?} is too small for this world: the length budget {budget:.6} would take {steps:.3e} steps (at most {MAX_STEPS:e}); use a step of at least {:.3e}",
                params.step,
                budget / MAX_STEPS
            ),
        });
    }
    let mut sim = Sim {
        world,
        goal,
        trace: vec![start],
        events: Vec::new(),
        length: 0.0,
        budget,
    };
    let status = match algorithm {
        Algorithm::Bug0 => bug0(&mut sim, params.side),
        Algorithm::Bug1 => bug1(&mut sim, params.side),
        Algorithm::Bug2 => bug2(&mut sim, start, params.side),
        Algorithm::TangentBug => tangent_bug(&mut sim, params),
    };
    Ok(sim.finish(algorithm, status))
}

fn bug0(sim: &mut Sim, side: FollowSide) -> Status {
    let mut hits: Vec<Vec2> = Vec::new();
    loop {
        let Some(mut b) = sim.drive_to_goal() else {
            return Status::Reached;
        };
        let h = sim.world.point(b);
        if hits.iter().any(|p| p.distance(h) <= 1e-7) {
            return Status::LoopDetected;
        }
        hits.push(h);
        let perimeter = sim.world.perimeter(b.obstacle);
        let mut arc = 0.0;
        // Follow until the goal direction is free; it cannot change along an edge, so
        // the robot checks at each corner. A whole tour without leaving is a loop too.
        loop {
            let (from, to, end) = sim.world.walk(b, side);
            sim.go(to);
            arc += from.distance(to);
            b = end;
            if sim.over_budget() {
                return Status::LimitReached;
            }
            if arc > perimeter + 1e-6 {
                return Status::LoopDetected;
            }
            if !sim.world.enters(b, sim.goal) {
                sim.event(EventKind::Leave {
                    obstacle: b.obstacle,
                });
                break;
            }
        }
    }
}

/// Walks from `b` on `side` for `distance` along the boundary; returns the end position.
fn walk_distance(
    sim: &mut Sim,
    mut b: BoundaryPos,
    side: FollowSide,
    mut distance: f64,
) -> BoundaryPos {
    while distance > 1e-12 {
        let (from, to, end) = sim.world.walk(b, side);
        let len = from.distance(to);
        if len >= distance {
            let u = if len > 0.0 { distance / len } else { 1.0 };
            let pos = pos_on_piece(sim.world, b, side, u);
            sim.go(from + (to - from) * u);
            return pos;
        }
        sim.go(to);
        distance -= len;
        b = end;
    }
    b
}

fn bug1(sim: &mut Sim, side: FollowSide) -> Status {
    loop {
        let Some(hit) = sim.drive_to_goal() else {
            return Status::Reached;
        };
        let h = sim.world.point(hit);
        let perimeter = sim.world.perimeter(hit.obstacle);
        // Full tour back to the hit point, remembering the point closest to the goal.
        let mut best = (h.distance(sim.goal), 0.0f64);
        let mut arc = 0.0;
        let mut b = hit;
        loop {
            let (from, to, end) = sim.world.walk(b, side);
            let closing = if arc > 1e-9 {
                passes(from, to, h)
            } else {
                None
            };
            let stop_u = closing.unwrap_or(1.0);
            let piece_end = from + (to - from) * stop_u;
            let (c, _) = Segment2::new(from, piece_end).closest_point(sim.goal);
            let dc = c.distance(sim.goal);
            if dc < best.0 - 1e-12 {
                best = (dc, arc + from.distance(c));
            }
            arc += from.distance(piece_end);
            sim.go(piece_end);
            if sim.over_budget() {
                return Status::LimitReached;
            }
            if closing.is_some() || arc >= perimeter + 1e-6 {
                break;
            }
            b = end;
        }
        // Back to the closest point by the shorter way round.
        let leave = if best.1 <= perimeter / 2.0 {
            walk_distance(sim, hit, side, best.1)
        } else {
            walk_distance(sim, hit, side.flipped(), perimeter - best.1)
        };
        if sim.world.enters(leave, sim.goal) {
            return Status::Unreachable;
        }
        sim.event(EventKind::Leave {
            obstacle: hit.obstacle,
        });
        if sim.over_budget() {
            return Status::LimitReached;
        }
    }
}

fn bug2(sim: &mut Sim, start: Vec2, side: FollowSide) -> Status {
    let goal = sim.goal;
    let on_mline = |p: Vec2| -> bool {
        turn(start, goal, p) == Turn::Collinear
            && p.x >= start.x.min(goal.x)
            && p.x <= start.x.max(goal.x)
            && p.y >= start.y.min(goal.y)
            && p.y <= start.y.max(goal.y)
    };
    loop {
        let Some(hit) = sim.drive_to_goal() else {
            return Status::Reached;
        };
        let h = sim.world.point(hit);
        let dh = h.distance(goal);
        let mut arc = 0.0;
        let mut b = hit;
        let perimeter = sim.world.perimeter(hit.obstacle);
        'follow: loop {
            let (from, to, end) = sim.world.walk(b, side);
            let closing = if arc > 1e-9 {
                passes(from, to, h)
            } else {
                None
            };
            // A crossing of the m-line strictly inside this piece.
            let d = to - from;
            let m = goal - start;
            let denom = d.perp_dot(m);
            let mut leave_u = None;
            if denom.abs() > 1e-15 * d.length() * m.length() {
                let w = start - from;
                let u = w.perp_dot(m) / denom;
                let v = w.perp_dot(d) / denom;
                if u > 1e-9 && u < 1.0 - 1e-9 && (-1e-12..=1.0 + 1e-12).contains(&v) {
                    let p = from + d * u;
                    let pos = pos_on_piece(sim.world, b, side, u);
                    if p.distance(goal) < dh - 1e-9 && !sim.world.enters(pos, goal) {
                        leave_u = Some(u);
                    }
                }
            }
            match (leave_u, closing) {
                (Some(u), c) if c.is_none_or(|cu| u < cu) => {
                    sim.go(from + d * u);
                    sim.event(EventKind::Leave {
                        obstacle: hit.obstacle,
                    });
                    break 'follow;
                }
                (_, Some(cu)) => {
                    sim.go(from + d * cu);
                    return Status::Unreachable;
                }
                _ => {}
            }
            sim.go(to);
            arc += from.distance(to);
            b = end;
            if sim.over_budget() {
                return Status::LimitReached;
            }
            if arc > perimeter + 1e-6 {
                return Status::Unreachable;
            }
            // A corner on the m-line.
            if on_mline(to) && to.distance(goal) < dh - 1e-9 && !sim.world.enters(b, goal) {
                sim.event(EventKind::Leave {
                    obstacle: hit.obstacle,
                });
                break 'follow;
            }
        }
    }
}

/// TangentBug's estimate through a sensed point `o`: `|x − o| + |o − goal|`.
fn heuristic(x: Vec2, o: Vec2, goal: Vec2) -> f64 {
    x.distance(o) + o.distance(goal)
}

fn tangent_bug(sim: &mut Sim, params: &BugParams) -> Status {
    let (range, step) = (params.sensor_range, params.step);
    let goal = sim.goal;
    let mut h_prev = f64::INFINITY;
    loop {
        if sim.over_budget() {
            return Status::LimitReached;
        }
        let x = sim.here();
        let dg = x.distance(goal);
        if dg <= 1e-9 {
            return Status::Reached;
        }
        // Is the way to the goal blocked within sensor range?
        let blocked = match sim.world.move_until_contact(x, goal) {
            None => None,
            Some((s, b)) => (s * dg <= range).then_some(b),
        };
        let Some(contact) = blocked else {
            h_prev = f64::INFINITY;
            drive_step(sim, goal, step);
            continue;
        };
        let best = sim
            .world
            .visible_within(x, range)
            .into_iter()
            .filter(|o| o.distance(x) > 1e-9)
            .min_by(|a, b| heuristic(x, *a, goal).total_cmp(&heuristic(x, *b, goal)));
        if let Some(o) = best {
            let h = heuristic(x, o, goal);
            if h <= h_prev + 1e-9 {
                h_prev = h;
                drive_step(sim, o, step);
                continue;
            }
        }
        // A local minimum of the heuristic: follow the blocking obstacle, on the side of
        // the best sensed point, from where the robot touches it.
        let start = match sim.world.on_boundary(x) {
            Some(b) => sim.world.canonical(b),
            None => {
                sim.go(sim.world.point(contact));
                contact
            }
        };
        let side = match best {
            Some(o) => side_towards(sim.world, start, x, goal, o),
            None => params.side,
        };
        match follow_tangent(sim, start, side, range, step) {
            Err(status) => return status,
            Ok(target) => {
                // Leave straight for the sensed point closer to the goal than anything
                // met on the boundary (it is in view, so the way there is free).
                while sim.here().distance(target) > 1e-9 {
                    if sim.over_budget() {
                        return Status::LimitReached;
                    }
                    drive_step(sim, target, step);
                }
                h_prev = f64::INFINITY;
            }
        }
    }
}

/// Drives one step (at most `step`) straight towards `target`.
fn drive_step(sim: &mut Sim, target: Vec2, step: f64) {
    let x = sim.here();
    let d = target.distance(x);
    if d <= step {
        sim.go(target);
    } else {
        sim.go(x + (target - x) * (step / d));
    }
}

/// Which way round the obstacle (from boundary position `at`) heads towards the sensed
/// point `o`, seen from `x` looking at the goal.
fn side_towards(world: &World, at: BoundaryPos, x: Vec2, goal: Vec2, o: Vec2) -> FollowSide {
    let left_of = |p: Vec2| (goal - x).perp_dot(p - x);
    let o_left = left_of(o) > 0.0;
    let (_, right_end, _) = world.walk(at, FollowSide::Right);
    let (_, left_end, _) = world.walk(at, FollowSide::Left);
    let right_goes_left = left_of(right_end) > left_of(left_end);
    if o_left == right_goes_left {
        FollowSide::Right
    } else {
        FollowSide::Left
    }
}

/// TangentBug's boundary following from `start` in steps, until a point the sensor
/// vouches for is closer to the goal than every boundary point met (`Ok(that point)`),
/// or the tour closes (`Err(Unreachable)`).
fn follow_tangent(
    sim: &mut Sim,
    start: BoundaryPos,
    side: FollowSide,
    range: f64,
    step: f64,
) -> Result<Vec2, Status> {
    let goal = sim.goal;
    sim.event(EventKind::Hit {
        obstacle: start.obstacle,
    });
    let perimeter = sim.world.perimeter(start.obstacle);
    let mut d_followed = sim.here().distance(goal);
    let mut arc = 0.0;
    let mut b = start;
    loop {
        if sim.over_budget() {
            return Err(Status::LimitReached);
        }
        if arc > perimeter + step {
            return Err(Status::Unreachable);
        }
        let (from, to, end) = sim.world.walk(b, side);
        let len = from.distance(to);
        let u = if len > step { step / len } else { 1.0 };
        let (q, _) = Segment2::new(from, from + (to - from) * u).closest_point(goal);
        d_followed = d_followed.min(q.distance(goal));
        b = if u < 1.0 {
            pos_on_piece(sim.world, b, side, u)
        } else {
            end
        };
        let p = sim.world.point(b);
        sim.go(p);
        arc += len * u;
        // d_reach: the point closest to the goal that the sensor vouches for.
        let dg = p.distance(goal);
        let free_reach = |s: f64| -> Option<Vec2> {
            let reach = (s * dg).min(range);
            (reach > 1e-9).then(|| p + (goal - p) * (reach / dg))
        };
        let mut target = match sim.world.move_until_contact(p, goal) {
            None => free_reach(1.0),
            Some((s, _)) if s * dg > range => free_reach(s),
            Some(_) => None,
        };
        for o in sim.world.visible_within(p, range) {
            if o.distance(p) > 1e-9 && target.is_none_or(|t| o.distance(goal) < t.distance(goal)) {
                target = Some(o);
            }
        }
        if let Some(t) = target
            && t.distance(goal) < d_followed - 1e-6
        {
            sim.event(EventKind::Leave {
                obstacle: start.obstacle,
            });
            return Ok(t);
        }
    }
}
