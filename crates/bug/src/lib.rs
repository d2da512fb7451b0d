//! # piano-bug — bug algorithms: planning with sensors and no map
//!
//! A bug robot knows where the goal is and where it is itself, and nothing else about
//! the world: it senses obstacles by touching them (Bug0, Bug1, Bug2) or with a range
//! sensor of radius R (TangentBug). Each algorithm alternates two behaviours, *motion to
//! the goal* and *boundary following*, and differs only in when it leaves an obstacle:
//!
//! | algorithm | leaves the boundary when | guarantee |
//! |---|---|---|
//! | Bug0 | the goal direction is free | none: some worlds trap it in a loop |
//! | Bug1 | after a full tour, at the point closest to the goal | complete; path ≤ D + 1.5·Σ pᵢ |
//! | Bug2 | it meets the start–goal line (m-line) closer to the goal than where it hit | complete; path ≤ D + ½·Σ nᵢ pᵢ |
//! | TangentBug | a sensed point is closer to the goal than any point met on the boundary | complete; usually much shorter paths |
//!
//! (D: start–goal distance; pᵢ: perimeter of obstacle i; nᵢ: crossings of the m-line with
//! obstacle i.)
//!
//! ## The key decision: the algorithms only ask the sensors
//!
//! The simulated [`World`] owns the polygons; the algorithms get its answers only through
//! the sensor calls a real robot would have — "move straight until contact", "which way
//! does the boundary go here", "what does the range sensor see" — so the code of each
//! algorithm reads like its textbook pseudo-code and cannot cheat by looking at the map.
//! Every run returns its full [`Trace`](Run::trace) (the polyline the robot drove) and the
//! events (hits, leaves) for pictures and for checking the path-length bounds.
//!
//! ## Example
//!
//! ```
//! use piano_bug::{Algorithm, BugParams, Status, World, simulate};
//! use piano_geom::{Polygon, Vec2};
//!
//! let world = World::new(vec![Polygon::rectangle(Vec2::new(2.0, -1.0), Vec2::new(4.0, 1.0))]).unwrap();
//! let run = simulate(&world, Vec2::new(0.0, 0.0), Vec2::new(6.0, 0.0), Algorithm::Bug2, &BugParams::default()).unwrap();
//! assert_eq!(run.status, Status::Reached);
//! // Around the box: 2 to it, 1 + 2 + 1 around it, 2 to the goal.
//! assert!((run.length - 8.0).abs() < 1e-9);
//! ```
//!
//! # References
//! V. Lumelsky, A. Stepanov, "Path-planning strategies for a point mobile automaton
//! moving amidst unknown obstacles of arbitrary shape", Algorithmica 2, 1987 (Bug1,
//! Bug2); I. Kamon, E. Rivlin, E. Rimon, "TangentBug: a range-sensor-based navigation
//! algorithm", IJRR 17(9), 1998; H. Choset et al., *Principles of Robot Motion*, MIT Press
//! 2005, ch. 2 (Bug0 and its failure).

mod algorithms;
mod world;

pub use algorithms::{Algorithm, BugParams, Event, EventKind, MAX_STEPS, Run, Status, simulate};
pub use world::{BoundaryPos, EPS, FollowSide, MAX_COORD, World, enters_wedge};

/// Errors of `piano-bug`: bad worlds and impossible queries.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum BugError {
    /// An obstacle that is not a simple polygon.
    #[error("obstacle {index}: {message}")]
    BadObstacle {
        /// Its index.
        index: usize,
        /// What is wrong.
        message: String,
    },
    /// Two obstacles that touch or overlap.
    #[error("obstacles {a} and {b} touch or overlap; bug algorithms need disjoint obstacles")]
    TouchingObstacles {
        /// First obstacle.
        a: usize,
        /// Second obstacle.
        b: usize,
    },
    /// The start inside an obstacle.
    #[error("the start ({x:?}, {y:?}) is inside obstacle {obstacle}")]
    StartInObstacle {
        /// x.
        x: f64,
        /// y.
        y: f64,
        /// The obstacle.
        obstacle: usize,
    },
    /// A coordinate (of the start, the goal or an obstacle vertex) outside
    /// ±[`MAX_COORD`] or not finite.
    #[error("{what} = {value:?} is outside the coordinate range |c| <= 1e6")]
    BadCoordinate {
        /// Which coordinate, e.g. `start x` or `obstacle 2 vertex 5 y`.
        what: String,
        /// Its value.
        value: f64,
    },
    /// A parameter out of range.
    #[error("parameter {name}: {message}")]
    BadParameter {
        /// The parameter.
        name: &'static str,
        /// What is wrong.
        message: String,
    },
}
