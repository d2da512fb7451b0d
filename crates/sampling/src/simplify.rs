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
//!
//! Every change is accepted only after [`SpaceInformation::check_motion`] approves the new
//! motions, so a valid path stays valid. Random choices come from the caller's generator.
//!
//! # References
//! R. Geraerts and M. H. Overmars, "Creating high-quality paths for motion planning",
//! IJRR 26(8), 2007. OMPL's `PathSimplifier` uses the same operations.

use crate::Termination;
use piano_cspace::validity::SpaceInformation;
use piano_cspace::{Real, Rng, StateSpace};
use rand::RngExt;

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
    let range_ratio = 0.33;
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
    if !si.check_path(path) {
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
    if path.len() < 3 {
        return;
    }
    let mut try_more = true;
    let mut rounds = 0;
    while try_more && !budget.should_stop() && rounds < 20 {
        rounds += 1;
        let n = path.len();
        try_more = reduce_vertices(si, path, n, n, rng);
        if budget.is_exhausted() {
            break;
        }
        collapse_close_vertices(si, path, path.len(), rng);
        let mut times = 0;
        while try_more && !budget.is_exhausted() && times < 5 {
            times += 1;
            let n = path.len();
            try_more = reduce_vertices(si, path, n, n, rng);
        }
        if budget.is_exhausted() {
            break;
        }
        let n = path.len();
        try_more |= shortcut(si, path, 2 * n, n, rng);
    }
    if !budget.is_exhausted() {
        let len = path_length(si.space(), path);
        smooth_bspline(si, path, 3, len / 100.0);
        let n = path.len();
        reduce_vertices(si, path, n, n, rng);
    }
}
