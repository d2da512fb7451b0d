//! The conformance suite every state space must pass.
//!
//! [`check_states`] checks the [`StateSpace`] contract on given states;
//! [`check_space`] draws states from the space's own samplers and checks them. Property
//! tests call these with proptest-generated seeds and parameters (see this crate's
//! `tests/conformance.rs`); a new space, such as a Dubins space in another crate, gets the
//! same checks by calling them from its own tests.

use crate::{Real, SeededRng, StateSpace, seeded_rng};
use std::fmt;

/// Absolute tolerance of the checks, scaled by `max(1, distance)` where distances are
/// compared.
pub const TOLERANCE: Real = 1e-7;

/// A broken property, with the states that broke it.
#[derive(Clone, Debug, PartialEq)]
pub struct ConformanceFailure {
    /// Which property failed.
    pub property: &'static str,
    /// The states and numbers involved.
    pub details: String,
}

impl fmt::Display for ConformanceFailure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}: {}", self.property, self.details)
    }
}

impl std::error::Error for ConformanceFailure {}

fn fail(property: &'static str, details: String) -> Result<(), ConformanceFailure> {
    Err(ConformanceFailure { property, details })
}

/// Checks the contract on three states `a, b, c` (inside the bounds) and a parameter
/// `t ∈ [0, 1]`, with `rng` feeding the sampler checks.
pub fn check_states<S: StateSpace>(
    space: &S,
    a: &S::State,
    b: &S::State,
    c: &S::State,
    t: Real,
    rng: &mut SeededRng,
) -> Result<(), ConformanceFailure> {
    for s in [a, b, c] {
        if !space.satisfies_bounds(s) {
            return fail("input inside bounds", format!("{s:?}"));
        }
    }
    let dab = space.distance(a, b);
    let dba = space.distance(b, a);
    let dbc = space.distance(b, c);
    let dac = space.distance(a, c);
    let scale = 1.0 + dab.max(dbc).max(dac);
    // Metric axioms.
    if !(dab >= 0.0 && dab.is_finite()) {
        return fail(
            "distance non-negative and finite",
            format!("d({a:?}, {b:?}) = {dab}"),
        );
    }
    if space.distance(a, a).abs() > TOLERANCE {
        return fail(
            "d(a, a) = 0",
            format!("d({a:?}, {a:?}) = {}", space.distance(a, a)),
        );
    }
    if (dab - dba).abs() > TOLERANCE * scale {
        return fail(
            "symmetry",
            format!("d(a, b) = {dab}, d(b, a) = {dba} for {a:?}, {b:?}"),
        );
    }
    if dac > dab + dbc + TOLERANCE * scale {
        return fail(
            "triangle inequality",
            format!(
                "d(a, c) = {dac} > d(a, b) + d(b, c) = {} for {a:?}, {b:?}, {c:?}",
                dab + dbc
            ),
        );
    }
    if dab > space.maximum_extent() + TOLERANCE * scale {
        return fail(
            "distance at most the maximum extent",
            format!("d = {dab} > extent {}", space.maximum_extent()),
        );
    }
    // Interpolation end points and the geodesic property.
    let i0 = space.interpolate(a, b, 0.0);
    let i1 = space.interpolate(a, b, 1.0);
    if space.distance(&i0, a) > TOLERANCE * scale {
        return fail("interpolate(a, b, 0) = a", format!("{i0:?} vs {a:?}"));
    }
    if space.distance(&i1, b) > TOLERANCE * scale {
        return fail("interpolate(a, b, 1) = b", format!("{i1:?} vs {b:?}"));
    }
    let it = space.interpolate(a, b, t);
    if !space.satisfies_bounds(&it) {
        return fail(
            "interpolated state inside bounds",
            format!("{it:?} at t = {t}"),
        );
    }
    if space.interpolation_is_geodesic() {
        let d_at = space.distance(a, &it);
        let d_rest = space.distance(&it, b);
        if (d_at - t * dab).abs() > TOLERANCE * scale
            || (d_rest - (1.0 - t) * dab).abs() > TOLERANCE * scale
        {
            return fail(
                "geodesic: d(a, x_t) = t·d(a, b)",
                format!("t = {t}, d(a, b) = {dab}, d(a, x_t) = {d_at}, d(x_t, b) = {d_rest}"),
            );
        }
    }
    // Samplers stay in bounds and near-samples stay near.
    let r = 0.1 * space.maximum_extent() * t.max(0.01);
    let near = space.sample_uniform_near(a, r, rng);
    if !space.satisfies_bounds(&near) {
        return fail("sample_uniform_near inside bounds", format!("{near:?}"));
    }
    if space.distance(a, &near) > r + TOLERANCE * scale {
        return fail(
            "sample_uniform_near within the distance",
            format!("d = {} > {r} around {a:?}", space.distance(a, &near)),
        );
    }
    let g = space.sample_gaussian(a, r, rng);
    if !space.satisfies_bounds(&g) {
        return fail("sample_gaussian inside bounds", format!("{g:?}"));
    }
    // Bounds enforcement: result in bounds, idempotent, a no-op inside the bounds.
    let coords = space.coordinates(b);
    let stretched: Vec<Real> = coords.iter().map(|x| 3.0 * x + 1.0).collect();
    if let Ok(mut wild) = space.state_from_coordinates(&stretched) {
        space.enforce_bounds(&mut wild);
        if !space.satisfies_bounds(&wild) {
            return fail("enforce_bounds result inside bounds", format!("{wild:?}"));
        }
        let mut again = wild.clone();
        space.enforce_bounds(&mut again);
        if space.distance(&again, &wild) > TOLERANCE {
            return fail(
                "enforce_bounds idempotent",
                format!("{wild:?} became {again:?}"),
            );
        }
    }
    let mut same = b.clone();
    space.enforce_bounds(&mut same);
    if space.distance(&same, b) > TOLERANCE * scale {
        return fail(
            "enforce_bounds leaves valid states alone",
            format!("{b:?} became {same:?}"),
        );
    }
    // Coordinates round trip.
    match space.state_from_coordinates(&coords) {
        Ok(back) if space.distance(&back, b) <= TOLERANCE * scale => {}
        Ok(back) => {
            return fail(
                "coordinates round trip",
                format!("{b:?} came back as {back:?}"),
            );
        }
        Err(e) => return fail("coordinates round trip", format!("{b:?}: {e}")),
    }
    if coords.len() != space.coordinate_count() {
        return fail(
            "coordinate_count",
            format!(
                "{} coordinates written, {} declared",
                coords.len(),
                space.coordinate_count()
            ),
        );
    }
    Ok(())
}

/// Draws `samples` triples of states from the space (uniform, and near each other for
/// close-range cases) and checks each with [`check_states`].
pub fn check_space<S: StateSpace>(
    space: &S,
    seed: u64,
    samples: usize,
) -> Result<(), ConformanceFailure> {
    let mut rng = seeded_rng(seed);
    for i in 0..samples {
        let a = space.sample_uniform(&mut rng);
        let (b, c) = if i % 2 == 0 {
            (
                space.sample_uniform(&mut rng),
                space.sample_uniform(&mut rng),
            )
        } else {
            // Close states exercise wrap-around seams and the near-equal branches.
            let r = 0.01 * space.maximum_extent();
            (
                space.sample_uniform_near(&a, r, &mut rng),
                space.sample_uniform_near(&a, r, &mut rng),
            )
        };
        let t = crate::uniform_in(&mut rng, 0.0, 1.0);
        check_states(space, &a, &b, &c, t, &mut rng)?;
    }
    Ok(())
}
