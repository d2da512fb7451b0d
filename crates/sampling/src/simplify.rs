//! Path post-processing: make a planner's path shorter and smoother while keeping every
//! motion valid at the motion validator's resolution.
//!
//! | step | what it does |
//! |---|---|
//! | [`reduce_vertices`] | joins two random vertices directly when the motion is valid, dropping those between |
//! | [`collapse_close_vertices`] | the same for vertex pairs closer than the average step |
//! | [`shortcut`] | joins two random points *anywhere on* the path (inside segments) |
//! | [`smooth_bspline`] | subdivides, then moves every other vertex to the midpoint of its neighbours' midpoints (a B-spline-like corner cutting), where valid |
//! | [`simplify`] | all of the above in OMPL's order within a [`Termination`] budget |
//! | [`Pipeline`] | a configurable sequence ([`Routine`]s repeated for some rounds), e.g. VAMP's: the straight line first, then a greedy [`Routine::Shortcut`] and one [`Routine::BSpline`] step per round |
//!
//! Every change is accepted only after a motion check approves the new motions, so a
//! valid path stays valid. The checks go through [`MotionChecker`]:
//! [`SpaceInformation`] is one (its [`check_motion`](SpaceInformation::check_motion)), and
//! a checker with a faster motion test of its own (piano-arm's 8-lane rake) is another;
//! each function `f` here has an `f_with` twin that takes any [`MotionChecker`]. Random
//! choices come from the caller's generator.
//!
//! ## Pipelines
//!
//! [`simplify`] is thorough and slow: it reduces, collapses, shortcuts and smooths until
//! nothing changes. [`Pipeline::vamp`] is VAMP's default post-processing (Thomason et al.,
//! ICRA 2024): try the straight motion from the first state to the last; otherwise, up to
//! 5 rounds of a greedy shortcut (from each vertex, join the farthest later vertex the
//! motion to which is valid) followed by one B-spline step, stopping at the first round
//! that changes nothing. Unlike VAMP's B-spline, [`Routine::BSpline`] never leaves a
//! motion unchecked: subdividing a segment makes halves that a discrete check samples at
//! other points, so a half next to a moved vertex is checked (and the move undone when it
//! fails), and a segment whose two ends did not move is kept whole.
//!
//! # References
//! R. Geraerts and M. H. Overmars, "Creating high-quality paths for motion planning",
//! IJRR 26(8), 2007. OMPL's `PathSimplifier` uses the same operations.

use crate::Termination;
use piano_cspace::validity::SpaceInformation;
use piano_cspace::{Real, Rng, StateSpace};
use rand::RngExt;

/// What simplification needs of a problem: the space (metric and interpolation) and a
/// motion check.
///
/// # Example
/// ```
/// use piano_cspace::{RealVectorSpace, seeded_rng};
/// use piano_sampling::Termination;
/// use piano_sampling::simplify::{MotionChecker, Pipeline};
///
/// // The plane with a wall x = 1 between y = -1 and y = 1; a motion is valid when it does
/// // not cross the wall (checked exactly, as a fast checker of its own would).
/// struct Wall(RealVectorSpace<2>);
/// impl MotionChecker<RealVectorSpace<2>> for Wall {
///     fn space(&self) -> &RealVectorSpace<2> { &self.0 }
///     fn check_motion(&self, a: &[f64; 2], b: &[f64; 2]) -> bool {
///         if (a[0] - 1.0) * (b[0] - 1.0) > 0.0 || a[0] == b[0] { return true; }
///         let t = (1.0 - a[0]) / (b[0] - a[0]);
///         (a[1] + t * (b[1] - a[1])).abs() > 1.0
///     }
/// }
/// let wall = Wall(RealVectorSpace::new([-5.0; 2], [5.0; 2]).unwrap());
/// let mut path = vec![[0.0, 0.0], [0.0, 2.0], [1.0, 3.0], [2.0, 2.0], [2.5, 2.0], [2.0, 0.0]];
/// Pipeline::vamp().run(&wall, &mut path, &mut Termination::time(1.0), &mut seeded_rng(1));
/// // Fewer vertices, every motion still clear of the wall.
/// assert!(path.len() < 6);
/// assert!(path.windows(2).all(|w| wall.check_motion(&w[0], &w[1])));
/// assert_eq!((path[0], *path.last().unwrap()), ([0.0, 0.0], [2.0, 0.0]));
/// ```
pub trait MotionChecker<S: StateSpace> {
    /// The space: its metric measures paths and its interpolation makes new states.
    fn space(&self) -> &S;

    /// Whether the motion from `a` (valid) to `b` is valid, `b` included.
    fn check_motion(&self, a: &S::State, b: &S::State) -> bool;
}

impl<S: StateSpace> MotionChecker<S> for SpaceInformation<S> {
    fn space(&self) -> &S {
        SpaceInformation::space(self)
    }

    fn check_motion(&self, a: &S::State, b: &S::State) -> bool {
        SpaceInformation::check_motion(self, a, b)
    }
}

fn path_length<S: StateSpace>(space: &S, path: &[S::State]) -> Real {
    path.windows(2).map(|w| space.distance(&w[0], &w[1])).sum()
}

/// Joins random vertex pairs (at most `range_ratio` of the path apart) by direct motions.
/// Stops after `max_steps` tries or `max_empty_steps` tries in a row without change.
/// Returns whether the path changed.
pub fn reduce_vertices<S: StateSpace>(
    si: &SpaceInformation<S>,
    path: &mut Vec<S::State>,
    max_steps: usize,
    max_empty_steps: usize,
    rng: &mut dyn Rng,
) -> bool {
    reduce_vertices_with(si, path, max_steps, max_empty_steps, 0.33, rng)
}

/// [`reduce_vertices`] through any [`MotionChecker`], with the pair range as a fraction
/// of the path's vertex count (`range_ratio`; [`reduce_vertices`] uses OMPL's 0.33).
pub fn reduce_vertices_with<S: StateSpace, C: MotionChecker<S> + ?Sized>(
    si: &C,
    path: &mut Vec<S::State>,
    max_steps: usize,
    max_empty_steps: usize,
    range_ratio: Real,
    rng: &mut dyn Rng,
) -> bool {
    let mut changed = false;
    let mut empty = 0;
    for _ in 0..max_steps {
        if path.len() < 3 || empty >= max_empty_steps {
            break;
        }
        let n = path.len();
        let range = 1 + (n as Real * range_ratio).round() as usize;
        let p1 = rng.random_range(0..n);
        let lo = p1.saturating_sub(range);
        let hi = (p1 + range).min(n - 1);
        let p2 = rng.random_range(lo..=hi);
        let (a, b) = (p1.min(p2), p1.max(p2));
        if b - a < 2 {
            empty += 1;
            continue;
        }
        if si.check_motion(&path[a], &path[b]) {
            path.drain(a + 1..b);
            changed = true;
            empty = 0;
        } else {
            empty += 1;
        }
    }
    changed
}

/// Joins vertex pairs that are closer than the path's average step.
pub fn collapse_close_vertices<S: StateSpace>(
    si: &SpaceInformation<S>,
    path: &mut Vec<S::State>,
    max_steps: usize,
    rng: &mut dyn Rng,
) -> bool {
    collapse_close_vertices_with(si, path, max_steps, rng)
}

/// [`collapse_close_vertices`] through any [`MotionChecker`].
pub fn collapse_close_vertices_with<S: StateSpace, C: MotionChecker<S> + ?Sized>(
    si: &C,
    path: &mut Vec<S::State>,
    max_steps: usize,
    rng: &mut dyn Rng,
) -> bool {
    if path.len() < 3 {
        return false;
    }
    let space = si.space();
    let threshold = path_length(space, path) / (path.len() - 1) as Real;
    let mut changed = false;
    for _ in 0..max_steps {
        let n = path.len();
        if n < 3 {
            break;
        }
        let a = rng.random_range(0..n - 2);
        // The farthest later vertex within the threshold.
        let mut b = None;
        for j in (a + 2..n).rev() {
            if space.distance(&path[a], &path[j]) < threshold {
                b = Some(j);
                break;
            }
        }
        if let Some(b) = b
            && si.check_motion(&path[a], &path[b])
        {
            path.drain(a + 1..b);
            changed = true;
        }
    }
    changed
}

/// The state at arc length `s` along the path, and the index of the segment it is on.
fn point_at<S: StateSpace>(
    space: &S,
    path: &[S::State],
    cumulative: &[Real],
    s: Real,
) -> (usize, S::State) {
    let i = match cumulative.binary_search_by(|c| c.total_cmp(&s)) {
        Ok(i) => i.min(path.len() - 2),
        Err(i) => i.saturating_sub(1).min(path.len() - 2),
    };
    let len = cumulative[i + 1] - cumulative[i];
    let t = if len > 0.0 {
        ((s - cumulative[i]) / len).clamp(0.0, 1.0)
    } else {
        0.0
    };
    (i, space.interpolate(&path[i], &path[i + 1], t))
}

/// Joins random points anywhere on the path (inside segments too) by direct motions when
/// that is shorter. Returns whether the path changed.
pub fn shortcut<S: StateSpace>(
    si: &SpaceInformation<S>,
    path: &mut Vec<S::State>,
    max_steps: usize,
    max_empty_steps: usize,
    rng: &mut dyn Rng,
) -> bool {
    shortcut_with(si, path, max_steps, max_empty_steps, rng)
}

/// [`shortcut`] through any [`MotionChecker`].
pub fn shortcut_with<S: StateSpace, C: MotionChecker<S> + ?Sized>(
    si: &C,
    path: &mut Vec<S::State>,
    max_steps: usize,
    max_empty_steps: usize,
    rng: &mut dyn Rng,
) -> bool {
    let space = si.space();
    let mut changed = false;
    let mut empty = 0;
    for _ in 0..max_steps {
        if path.len() < 3 || empty >= max_empty_steps {
            break;
        }
        let mut cumulative = Vec::with_capacity(path.len());
        cumulative.push(0.0);
        for w in path.windows(2) {
            let last = *cumulative.last().unwrap();
            cumulative.push(last + space.distance(&w[0], &w[1]));
        }
        let total = *cumulative.last().unwrap();
        if total <= 0.0 {
            break;
        }
        let (mut s1, mut s2) = (rng.random_range(0.0..total), rng.random_range(0.0..total));
        if s1 > s2 {
            std::mem::swap(&mut s1, &mut s2);
        }
        let (i, a) = point_at(space, path, &cumulative, s1);
        let (j, b) = point_at(space, path, &cumulative, s2);
        // Only a shortcut that skips at least one vertex changes anything.
        if j <= i {
            empty += 1;
            continue;
        }
        let old =
            (cumulative[i + 1] - s1) + (cumulative[j] - cumulative[i + 1]) + (s2 - cumulative[j]);
        let new = space.distance(&a, &b);
        if new >= old - 1e-12 * total.max(1.0) {
            empty += 1;
            continue;
        }
        if si.check_motion(&path[i], &a)
            && si.check_motion(&a, &b)
            && si.check_motion(&b, &path[j + 1])
        {
            let mut replaced: Vec<S::State> = path[..=i].to_vec();
            if space.distance(&path[i], &a) > 0.0 {
                replaced.push(a);
            }
            replaced.push(b.clone());
            let tail = &path[j + 1..];
            if space.distance(&b, &tail[0]) == 0.0 {
                replaced.extend_from_slice(&tail[1..]);
            } else {
                replaced.extend_from_slice(tail);
            }
            *path = replaced;
            changed = true;
            empty = 0;
        } else {
            empty += 1;
        }
    }
    changed
}

/// Subdivides the path and moves vertices towards their neighbours' midpoints where the
/// new motions are valid; repeats up to `max_steps` times while something moved by more
/// than `min_change`.
pub fn smooth_bspline<S: StateSpace>(
    si: &SpaceInformation<S>,
    path: &mut Vec<S::State>,
    max_steps: usize,
    min_change: Real,
) {
    smooth_bspline_with(si, path, max_steps, min_change)
}

/// [`smooth_bspline`] through any [`MotionChecker`] (the final re-check is every motion
/// of the result; the first state is the original's and stays valid).
pub fn smooth_bspline_with<S: StateSpace, C: MotionChecker<S> + ?Sized>(
    si: &C,
    path: &mut Vec<S::State>,
    max_steps: usize,
    min_change: Real,
) {
    let space = si.space();
    if path.len() < 3 {
        return;
    }
    let original = path.clone();
    for _ in 0..max_steps {
        // Subdivide: a midpoint on every segment.
        let mut sub = Vec::with_capacity(2 * path.len());
        for w in path.windows(2) {
            sub.push(w[0].clone());
            sub.push(space.interpolate(&w[0], &w[1], 0.5));
        }
        sub.push(path.last().unwrap().clone());
        *path = sub;
        let mut moved = 0;
        let mut i = 2;
        while i + 1 < path.len() {
            let m1 = space.interpolate(&path[i - 1], &path[i], 0.5);
            let m2 = space.interpolate(&path[i], &path[i + 1], 0.5);
            let target = space.interpolate(&m1, &m2, 0.5);
            if space.distance(&path[i], &target) > min_change
                && si.check_motion(&path[i - 1], &target)
                && si.check_motion(&target, &path[i + 1])
            {
                path[i] = target;
                moved += 1;
            }
            i += 2;
        }
        if moved == 0 {
            break;
        }
    }
    // Halves of checked motions are checked at other discrete points: re-check the whole
    // result and keep the original when anything fails.
    if !path.windows(2).all(|w| si.check_motion(&w[0], &w[1])) {
        *path = original;
    }
}

/// OMPL's simplification sequence within a budget: vertex reduction, collapsing close
/// vertices, more reductions, shortcuts, then B-spline smoothing and a final vertex
/// reduction; every step keeps the path valid.
pub fn simplify<S: StateSpace>(
    si: &SpaceInformation<S>,
    path: &mut Vec<S::State>,
    budget: &mut Termination,
    rng: &mut dyn Rng,
) {
    simplify_with(si, path, budget, rng)
}

/// [`simplify`] (OMPL's sequence) through any [`MotionChecker`].
pub fn simplify_with<S: StateSpace, C: MotionChecker<S> + ?Sized>(
    si: &C,
    path: &mut Vec<S::State>,
    budget: &mut Termination,
    rng: &mut dyn Rng,
) {
    if path.len() < 3 {
        return;
    }
    let mut try_more = true;
    let mut rounds = 0;
    while try_more && !budget.should_stop() && rounds < 20 {
        rounds += 1;
        let n = path.len();
        try_more = reduce_vertices_with(si, path, n, n, 0.33, rng);
        if budget.is_exhausted() {
            break;
        }
        collapse_close_vertices_with(si, path, path.len(), rng);
        let mut times = 0;
        while try_more && !budget.is_exhausted() && times < 5 {
            times += 1;
            let n = path.len();
            try_more = reduce_vertices_with(si, path, n, n, 0.33, rng);
        }
        if budget.is_exhausted() {
            break;
        }
        let n = path.len();
        try_more |= shortcut_with(si, path, 2 * n, n, rng);
    }
    if !budget.is_exhausted() {
        let len = path_length(si.space(), path);
        smooth_bspline_with(si, path, 3, len / 100.0);
        let n = path.len();
        reduce_vertices_with(si, path, n, n, 0.33, rng);
    }
}

/// VAMP's greedy shortcut: from each vertex in turn, join the farthest later vertex that
/// a valid motion reaches, dropping the vertices between. Deterministic; at most
/// `n (n − 1) / 2` motion checks on a path of `n` vertices. Returns whether the path
/// changed. Stops early (the path valid) when `budget` is exhausted.
pub fn shortcut_greedy_with<S: StateSpace, C: MotionChecker<S> + ?Sized>(
    checker: &C,
    path: &mut Vec<S::State>,
    budget: &Termination,
) -> bool {
    let mut changed = false;
    let mut i = 0;
    while i + 2 < path.len() {
        if budget.is_exhausted() {
            break;
        }
        for j in (i + 2..path.len()).rev() {
            if checker.check_motion(&path[i], &path[j]) {
                path.drain(i + 1..j);
                changed = true;
                break;
            }
        }
        i += 1;
    }
    changed
}

/// One B-spline step that leaves no motion unchecked: each interior vertex `v` moves to
/// `v/2 + (m₋ + m₊)/4` (`m₋`, `m₊` the midpoints of its two segments, `ratio` = 0.5 the
/// points between `v` and them) when it moves by more than `min_change` and the motions
/// `m₋ → v'` and `v' → m₊` are valid. A segment whose two ends stayed is kept whole (it
/// was valid before); a segment with one end moved becomes two halves through its
/// midpoint, and the half at the unmoved end — a motion no check has seen, since a
/// discrete check samples a half at other points than the whole — is checked, the move
/// undone when it fails. Returns whether any vertex moved.
pub fn bspline_step_with<S: StateSpace, C: MotionChecker<S> + ?Sized>(
    checker: &C,
    path: &mut Vec<S::State>,
    min_change: Real,
    ratio: Real,
) -> bool {
    let n = path.len();
    if n < 3 {
        return false;
    }
    let space = checker.space();
    let mids: Vec<S::State> = path
        .windows(2)
        .map(|w| space.interpolate(&w[0], &w[1], 0.5))
        .collect();
    let mut moved: Vec<Option<S::State>> = vec![None; n];
    for i in 1..n - 1 {
        let t1 = space.interpolate(&path[i], &mids[i - 1], ratio);
        let t2 = space.interpolate(&path[i], &mids[i], ratio);
        let target = space.interpolate(&t1, &t2, 0.5);
        if space.distance(&path[i], &target) > min_change
            && checker.check_motion(&mids[i - 1], &target)
            && checker.check_motion(&target, &mids[i])
        {
            moved[i] = Some(target);
        }
    }
    if moved.iter().all(Option::is_none) {
        return false;
    }
    // The halves at an unmoved end: (segment, 0 = from its start, 1 = to its end), each
    // checked at most once (an unmoved vertex never moves again).
    let mut half_ok: Vec<[Option<bool>; 2]> = vec![[None; 2]; n - 1];
    let mut from = 0;
    loop {
        let mut undo = None;
        for s in from..n - 1 {
            let side = match (moved[s].is_some(), moved[s + 1].is_some()) {
                (true, false) => 1,
                (false, true) => 0,
                _ => continue,
            };
            let ok = *half_ok[s][side].get_or_insert_with(|| {
                if side == 0 {
                    checker.check_motion(&path[s], &mids[s])
                } else {
                    checker.check_motion(&mids[s], &path[s + 1])
                }
            });
            if !ok {
                undo = Some(if side == 0 { s + 1 } else { s });
                break;
            }
        }
        match undo {
            // Undoing vertex v changes segments v − 1 and v only.
            Some(v) => {
                moved[v] = None;
                from = v.saturating_sub(1);
            }
            None => break,
        }
    }
    if moved.iter().all(Option::is_none) {
        return false;
    }
    let mut out = Vec::with_capacity(2 * n);
    out.push(path[0].clone());
    let mut start_moved = false;
    for (s, mid) in mids.into_iter().enumerate() {
        let end = moved[s + 1].take();
        if start_moved || end.is_some() {
            out.push(mid);
        }
        start_moved = end.is_some();
        out.push(end.unwrap_or_else(|| path[s + 1].clone()));
    }
    *path = out;
    true
}

/// One routine of a [`Pipeline`].
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(tag = "routine", rename_all = "snake_case")]
pub enum Routine {
    /// [`shortcut_greedy_with`]: VAMP's deterministic shortcut.
    Shortcut,
    /// [`reduce_vertices_with`] with these settings; `0` steps means the path's vertex
    /// count (VAMP's convention).
    Reduce {
        /// Tries.
        max_steps: usize,
        /// Tries in a row without change before giving up.
        max_empty_steps: usize,
        /// How far apart (fraction of the vertex count) the two vertices may be.
        range_ratio: Real,
    },
    /// Up to `max_steps` [`bspline_step_with`] steps while something moves.
    BSpline {
        /// Steps.
        max_steps: usize,
        /// The smallest move that counts, in the space's metric.
        min_change: Real,
    },
    /// [`shortcut_with`]: random shortcuts between points anywhere on the path
    /// (`2n` tries, `n` in a row without change, `n` the vertex count).
    RandomShortcut,
}

/// What a [`Pipeline`] did.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct PipelineReport {
    /// Whether the straight motion from the first to the last state replaced the path.
    pub straight: bool,
    /// Rounds run (a round runs every routine once).
    pub rounds: usize,
}

/// A configurable simplification: optionally the straight motion first, then up to
/// `max_rounds` rounds of `routines`, stopping after the first round in which no routine
/// changed the path, or when the budget is exhausted (checked between routines). Every
/// routine keeps a valid path valid, so the result is valid at the checker's resolution.
///
/// [`Pipeline::vamp`] is VAMP's default; [`Pipeline::default`] is the same.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Pipeline {
    /// Try the motion from the first state to the last before anything else.
    pub straight_line_first: bool,
    /// The most rounds.
    pub max_rounds: usize,
    /// The routines of a round, in order.
    pub routines: Vec<Routine>,
}

impl Default for Pipeline {
    fn default() -> Self {
        Self::vamp()
    }
}

impl Pipeline {
    /// VAMP's default (`SimplifySettings` of v0.6.4): straight line first, then up to 5
    /// rounds of [`Routine::Shortcut`] and one [`Routine::BSpline`] step with a minimum
    /// change of 0.1.
    pub fn vamp() -> Self {
        Self {
            straight_line_first: true,
            max_rounds: 5,
            routines: vec![
                Routine::Shortcut,
                Routine::BSpline {
                    max_steps: 1,
                    min_change: 0.1,
                },
            ],
        }
    }

    /// Runs the pipeline on `path` (its motions valid) through `checker`.
    pub fn run<S: StateSpace, C: MotionChecker<S> + ?Sized>(
        &self,
        checker: &C,
        path: &mut Vec<S::State>,
        budget: &mut Termination,
        rng: &mut dyn Rng,
    ) -> PipelineReport {
        let mut report = PipelineReport::default();
        if path.len() < 3 {
            return report;
        }
        if self.straight_line_first && checker.check_motion(&path[0], &path[path.len() - 1]) {
            let last = path.pop().expect("three states");
            path.truncate(1);
            path.push(last);
            report.straight = true;
            return report;
        }
        while report.rounds < self.max_rounds && !budget.is_exhausted() {
            report.rounds += 1;
            let mut any = false;
            for routine in &self.routines {
                if path.len() < 3 || budget.is_exhausted() {
                    break;
                }
                any |= match *routine {
                    Routine::Shortcut => shortcut_greedy_with(checker, path, budget),
                    Routine::Reduce {
                        max_steps,
                        max_empty_steps,
                        range_ratio,
                    } => {
                        let n = path.len();
                        let steps = if max_steps == 0 { n } else { max_steps };
                        let empty = if max_empty_steps == 0 {
                            n
                        } else {
                            max_empty_steps
                        };
                        reduce_vertices_with(checker, path, steps, empty, range_ratio, rng)
                    }
                    Routine::BSpline {
                        max_steps,
                        min_change,
                    } => {
                        let mut moved = false;
                        for _ in 0..max_steps {
                            if !bspline_step_with(checker, path, min_change, 0.5) {
                                break;
                            }
                            moved = true;
                        }
                        moved
                    }
                    Routine::RandomShortcut => {
                        let n = path.len();
                        shortcut_with(checker, path, 2 * n, n, rng)
                    }
                };
            }
            if !any {
                break;
            }
        }
        report
    }
}
