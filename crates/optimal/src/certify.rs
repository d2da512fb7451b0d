//! The exact optimum of a point or disc robot among polygons, so that a planner's cost
//! gap is certified rather than guessed.
//!
//! The shortest path of a point among polygonal obstacles runs along the visibility
//! graph (piano-search's [`VisibilityGraph`]). Here the scene's bounds become four
//! obstacles framing the box (the configuration must stay inside it), and a disc of
//! radius `ρ` becomes a point among the obstacles grown by `ρ`. Growing by a disc gives
//! arcs; a polygonal approximation of the disc with `n` sides brackets the optimum:
//!
//! * the **upper bound** grows the obstacles by the `n`-gon circumscribed about the disc
//!   (piano-search's [`grow_obstacles`]): the grown set contains the true C-obstacle, so
//!   its shortest path is feasible for the disc and no shorter than the optimum;
//! * the **lower bound** grows them by the `n`-gon inscribed in the disc: the grown set
//!   lies inside the true C-obstacle, so its shortest path is no longer than the optimum.
//!
//! Circular obstacles are bracketed the same way (inscribed and circumscribed polygons
//! of radius `R + ρ`). For a point robot among polygons both bounds are the exact
//! optimum. The two differ by a factor below `1/cos(π/n)`, 1.2·10⁻³ at the default
//! `n = 64`. A planner's **certified gap** is `(cost − lower) / lower`: the true relative
//! gap is at most that.

use crate::OptimalError;
use piano_geom::{Aabb2, PointLocation, Polygon, Real, Vec2};
use piano_search::visgraph::{Method, VisibilityGraph, grow_obstacles};

// The problem a certificate is for: a translating point or disc among planar obstacles,
// described in piano-cspace so that scene loaders (piano-collision) can build it.
pub use piano_cspace::cobstacle::{PlanarObstacle, PlanarWorld};

/// The certified optimum: the true shortest length lies in `[lower, upper]`.
#[derive(Clone, Debug, PartialEq)]
pub struct Certificate {
    /// No path is shorter.
    pub lower: Real,
    /// A feasible path this long exists (`path`).
    pub upper: Real,
    /// The path of length `upper`.
    pub path: Vec<Vec2>,
    /// Sides of the polygons standing for discs.
    pub segments: usize,
}

impl Certificate {
    /// The certified relative gap of a path of cost `cost`: `(cost − lower) / lower`
    /// (0 when the optimum is 0).
    pub fn gap(&self, cost: Real) -> Real {
        if self.lower > 0.0 {
            (cost - self.lower) / self.lower
        } else {
            0.0
        }
    }

    /// The bounds when the path may stop up to `tolerance` short of the goal (a scene's
    /// goal tolerance): the lower bound drops by `tolerance` (not below 0), the upper
    /// bound stays.
    pub fn with_goal_tolerance(mut self, tolerance: Real) -> Self {
        self.lower = (self.lower - tolerance).max(0.0);
        self
    }
}

fn regular_polygon(center: Vec2, circumradius: Real, n: usize) -> Polygon {
    Polygon::new(
        (0..n)
            .map(|i| {
                let a = (i as Real + 0.5) * std::f64::consts::TAU / n as Real;
                center + Vec2::new(circumradius * a.cos(), circumradius * a.sin())
            })
            .collect(),
    )
}

/// Four boxes framing `b` from outside, touching it along its sides. The bottom and top
/// boxes overlap the left and right ones at the corners: boxes that merely touched would
/// leave a zero-width seam, which the visibility graph treats as a passage out of the box.
fn frame(b: &Aabb2) -> Vec<Polygon> {
    let t = (b.max - b.min).length().max(1.0);
    let (lo, hi) = (b.min, b.max);
    vec![
        Polygon::rectangle(Vec2::new(lo.x - t, lo.y - t), Vec2::new(lo.x, hi.y + t)),
        Polygon::rectangle(Vec2::new(hi.x, lo.y - t), Vec2::new(hi.x + t, hi.y + t)),
        Polygon::rectangle(Vec2::new(lo.x - t, lo.y - t), Vec2::new(hi.x + t, lo.y)),
        Polygon::rectangle(Vec2::new(lo.x - t, hi.y), Vec2::new(hi.x + t, hi.y + t)),
    ]
}

/// The shortest length among the obstacles grown by the disc of radius `rho` approximated
/// by an `n`-gon whose circumradius is `rho` (inscribed, `lower`) or whose inradius is
/// `rho` (circumscribed).
fn shortest(
    world: &PlanarWorld,
    n: usize,
    inscribed: bool,
) -> Result<(Vec<Vec2>, Real), OptimalError> {
    let rho = world.radius;
    let shrink = (std::f64::consts::PI / n as Real).cos();
    let mut polys: Vec<Polygon> = Vec::new();
    let mut plain: Vec<Polygon> = Vec::new();
    for o in &world.obstacles {
        match o {
            PlanarObstacle::Polygon(p) => plain.push(p.clone()),
            PlanarObstacle::Circle { center, radius } => {
                let r = radius + rho;
                let circum = if inscribed { r } else { r / shrink };
                polys.push(regular_polygon(*center, circum, n));
            }
        }
    }
    if rho > 0.0 {
        let grow_by = if inscribed { rho * shrink } else { rho };
        polys.extend(grow_obstacles(&plain, grow_by, n)?);
    } else {
        polys.extend(plain);
    }
    if let Some(b) = &world.bounds {
        polys.extend(frame(b));
    }
    // The frame and the grown pieces may overlap; the builder then uses the naive method.
    let vg = VisibilityGraph::build(&polys, world.start, world.goal, Method::Auto)?;
    vg.shortest_path().ok_or(OptimalError::Unreachable)
}

/// The certified optimum of the world, with discs approximated by `segments`-gons
/// (64 is a good default).
///
/// # Errors
/// [`OptimalError::VisibilityGraph`] when an obstacle is not a simple polygon or the
/// start or goal lies inside a (grown) obstacle, [`OptimalError::Unreachable`] when no
/// path exists.
///
/// # Example
/// ```
/// use piano_geom::{Polygon, Vec2};
/// use piano_optimal::certify::{PlanarObstacle, PlanarWorld, certify};
/// let wall = Polygon::rectangle(Vec2::new(4.5, 0.0), Vec2::new(5.5, 8.0));
/// let world = PlanarWorld {
///     obstacles: vec![PlanarObstacle::Polygon(wall)],
///     bounds: None,
///     radius: 0.0,
///     start: Vec2::new(1.0, 1.0),
///     goal: Vec2::new(9.0, 1.0),
/// };
/// let c = certify(&world, 64).unwrap();
/// // Without bounds the shortest way is below the wall, past its corners (4.5, 0) and
/// // (5.5, 0).
/// let want = 2.0 * (3.5f64 * 3.5 + 1.0).sqrt() + 1.0;
/// assert!((c.lower - want).abs() < 1e-9 && (c.upper - want).abs() < 1e-9);
/// ```
pub fn certify(world: &PlanarWorld, segments: usize) -> Result<Certificate, OptimalError> {
    if !(world.radius.is_finite() && world.radius >= 0.0) {
        return Err(OptimalError::BadRadius(world.radius));
    }
    let n = segments.max(8);
    let (path, upper) = shortest(world, n, false)?;
    let has_discs = world.radius > 0.0
        || world
            .obstacles
            .iter()
            .any(|o| matches!(o, PlanarObstacle::Circle { .. }));
    let lower = if has_discs {
        shortest(world, n, true)?.1
    } else {
        upper
    };
    Ok(Certificate {
        lower,
        upper,
        path,
        segments: n,
    })
}

/// Whether a point lies strictly inside any polygon obstacle (a quick sanity check for
/// callers building worlds by hand).
pub fn inside_a_polygon(world: &PlanarWorld, p: Vec2) -> bool {
    world.obstacles.iter().any(|o| match o {
        PlanarObstacle::Polygon(q) => q.locate(p) == PointLocation::Inside,
        PlanarObstacle::Circle { center, radius } => center.distance(p) < *radius,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_disc_around_a_square_is_bracketed_tightly() {
        // A disc of radius 0.5 passing a square: the optimum is two tangents and an arc.
        let sq = Polygon::rectangle(Vec2::new(-1.0, -1.0), Vec2::new(1.0, 1.0));
        let world = PlanarWorld {
            obstacles: vec![PlanarObstacle::Polygon(sq)],
            bounds: None,
            radius: 0.5,
            start: Vec2::new(-4.0, 0.0),
            goal: Vec2::new(4.0, 0.0),
        };
        let c = certify(&world, 64).unwrap();
        assert!(c.lower <= c.upper);
        assert!(c.upper / c.lower - 1.0 < 2e-3, "{c:?}");
        // Exact value: by symmetry, around the corner (1, 1) at distance 0.5.
        // Tangent from (−4, 0) to the circle of radius 0.5 about (−1, 1), an arc, the top
        // side 2, and the mirror image.
        let d = (3f64 * 3.0 + 1.0).sqrt();
        let tangent = (d * d - 0.25).sqrt();
        let to_centre = (1.0f64 / 3.0).atan(); // direction of the centre from the start
        let tangent_angle = to_centre + (0.5 / d).asin(); // the tangent line's slope angle
        let exact = 2.0 * tangent + 2.0 + 2.0 * 0.5 * tangent_angle;
        assert!(
            c.lower <= exact + 1e-9 && exact <= c.upper + 1e-9,
            "{exact} not in {c:?}"
        );
    }

    #[test]
    fn bounds_can_force_the_long_way_round() {
        // A wall rising through the floor of a box whose top is at y = 9, up to y = 8:
        // the only gap is above the wall; without the bounds the path passes below it.
        // (A wall ending exactly on the floor would leave a gap of width zero, which the
        // visibility graph, like every shortest-path-among-open-obstacles method, treats
        // as passable.)
        let wall = Polygon::rectangle(Vec2::new(4.0, -1.0), Vec2::new(6.0, 8.0));
        let mut world = PlanarWorld {
            obstacles: vec![PlanarObstacle::Polygon(wall)],
            bounds: Some(Aabb2::new(Vec2::new(0.0, 0.0), Vec2::new(10.0, 9.0))),
            radius: 0.0,
            start: Vec2::new(1.0, 1.0),
            goal: Vec2::new(9.0, 1.0),
        };
        let c = certify(&world, 64).unwrap();
        let want = 2.0 * (9.0f64 + 49.0).sqrt() + 2.0;
        assert!((c.upper - want).abs() < 1e-9, "{c:?}");
        world.bounds = None;
        let free = certify(&world, 64).unwrap();
        assert!(free.upper < c.upper);
        // A wall that crosses the box completely leaves no path.
        world.obstacles = vec![PlanarObstacle::Polygon(Polygon::rectangle(
            Vec2::new(4.0, -1.0),
            Vec2::new(6.0, 10.0),
        ))];
        world.bounds = Some(Aabb2::new(Vec2::new(0.0, 0.0), Vec2::new(10.0, 9.0)));
        assert_eq!(certify(&world, 64), Err(OptimalError::Unreachable));
    }
}
