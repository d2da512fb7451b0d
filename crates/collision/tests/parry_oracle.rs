//! piano's triangle–triangle test and mesh–mesh verdicts against an independent oracle:
//! parry's GJK distance between the same triangles (parry's code, not piano's).
//!
//! # Tolerance policy
//! Floating-point tests may decide contacts within rounding error either way, and GJK
//! itself converges only to a tolerance. So a pair is compared only where the oracle is
//! unambiguous at a margin far above both errors:
//! * **apart**: parry's distance between the triangles exceeds `FAR = 1e-9 · s` (`s` the
//!   pair's coordinate scale) → piano must say "disjoint";
//! * **overlapping**: parry's distance between the two triangles each *shrunk* about its
//!   centroid by `SHRINK = 1e-6` (relative) is zero → the originals overlap by a margin,
//!   so piano must say "intersect";
//! * anything else (contacts within about 10⁻⁶ of the triangles' size) is the grey band:
//!   skipped and counted, and the band must stay a small fraction of the generic cases.
//!
//! Exactly touching pairs (a shared vertex or edge, a vertex exactly on the other's
//! interior, coplanar pairs sharing an edge) have exactly representable contacts, so there
//! piano's closed-triangle test must say "intersect", and the oracle must agree (distance
//! zero).

use parry3d_f64::query;
use parry3d_f64::shape::Triangle;
use piano_collision::TriangleMesh;
use piano_collision::mesh_bvh::MeshBvh;
use piano_cspace::{SeededRng, seeded_rng};
use piano_geom::{Pose3, Quat, Triangle3, Vec3, triangles_intersect};
use rand::RngExt;
use std::path::Path;

const FAR: f64 = 1e-9;
const SHRINK: f64 = 1e-6;

/// What the oracle says about a pair.
#[derive(Debug, PartialEq)]
enum Oracle {
    Apart,
    Overlap,
    Band,
}

fn parry_distance(a: &[Vec3; 3], b: &[Vec3; 3]) -> f64 {
    let ta = Triangle::new(a[0], a[1], a[2]);
    let tb = Triangle::new(b[0], b[1], b[2]);
    query::distance(&Pose3::IDENTITY, &ta, &Pose3::IDENTITY, &tb)
        .expect("parry measures triangle pairs")
        .distance
}

fn shrunk(t: &[Vec3; 3]) -> [Vec3; 3] {
    let c = (t[0] + t[1] + t[2]) / 3.0;
    t.map(|v| c + (v - c) * (1.0 - SHRINK))
}

fn scale(a: &[Vec3; 3], b: &[Vec3; 3]) -> f64 {
    a.iter()
        .chain(b)
        .map(|v| v.abs().max_element())
        .fold(1.0, f64::max)
}

fn oracle(a: &[Vec3; 3], b: &[Vec3; 3]) -> Oracle {
    let s = scale(a, b);
    if parry_distance(a, b) > FAR * s {
        Oracle::Apart
    } else if parry_distance(&shrunk(a), &shrunk(b)) == 0.0 {
        Oracle::Overlap
    } else {
        Oracle::Band
    }
}

fn piano(a: &[Vec3; 3], b: &[Vec3; 3]) -> bool {
    triangles_intersect(
        &Triangle3::new(a[0], a[1], a[2]),
        &Triangle3::new(b[0], b[1], b[2]),
    )
}

/// Compares piano with the oracle on `pairs`; returns (apart, overlap, band) counts.
fn compare(kind: &str, pairs: &[([Vec3; 3], [Vec3; 3])]) -> (usize, usize, usize) {
    let mut counts = (0, 0, 0);
    for (i, (a, b)) in pairs.iter().enumerate() {
        let p = piano(a, b);
        match oracle(a, b) {
            Oracle::Apart => {
                counts.0 += 1;
                assert!(
                    !p,
                    "{kind} pair {i}: parry says apart, piano intersect: {a:?} {b:?}"
                );
            }
            Oracle::Overlap => {
                counts.1 += 1;
                assert!(
                    p,
                    "{kind} pair {i}: parry says overlap, piano disjoint: {a:?} {b:?}"
                );
            }
            Oracle::Band => counts.2 += 1,
        }
        // The test is symmetric.
        assert_eq!(p, piano(b, a), "{kind} pair {i}: asymmetric verdict");
    }
    counts
}

fn random_triangle(rng: &mut SeededRng, centre: Vec3, size: f64) -> [Vec3; 3] {
    std::array::from_fn(|_| {
        centre
            + Vec3::new(
                rng.random_range(-1.0..1.0),
                rng.random_range(-1.0..1.0),
                rng.random_range(-1.0..1.0),
            ) * size
    })
}

#[test]
fn generic_random_triangle_pairs_agree_with_parry() {
    let mut rng = seeded_rng(11);
    let pairs: Vec<_> = (0..20_000)
        .map(|_| {
            let a = random_triangle(&mut rng, Vec3::ZERO, 1.0);
            let offset = Vec3::new(
                rng.random_range(-0.5..0.5),
                rng.random_range(-0.5..0.5),
                rng.random_range(-0.5..0.5),
            );
            (a, random_triangle(&mut rng, offset, 1.0))
        })
        .collect();
    let (apart, overlap, band) = compare("generic", &pairs);
    eprintln!("generic: {apart} apart, {overlap} overlap, {band} band");
    // Both verdicts occur often, and the grey band is rare for generic pairs.
    assert!(
        apart > 2_000 && overlap > 2_000,
        "{apart} apart, {overlap} overlap"
    );
    assert!(
        band * 1000 < pairs.len(),
        "{band} of {} in the band",
        pairs.len()
    );
}

#[test]
fn near_degenerate_triangles_agree_with_parry() {
    let mut rng = seeded_rng(12);
    let mut pairs = Vec::new();
    for _ in 0..5_000 {
        // Slivers: the third vertex within 1e-4 of the first edge; needles; far from the
        // origin (large coordinates, small triangles).
        let a = random_triangle(&mut rng, Vec3::ZERO, 1.0);
        let t = rng.random_range(0.0..1.0);
        let lift = Vec3::new(
            rng.random_range(-1e-4..1e-4),
            rng.random_range(-1e-4..1e-4),
            rng.random_range(-1e-4..1e-4),
        );
        let sliver = [a[0], a[1], a[0].lerp(a[1], t) + lift];
        let b = random_triangle(&mut rng, Vec3::ZERO, 1.0);
        pairs.push((sliver, b));
        let far = Vec3::new(1e4, -2e4, 3e4);
        let c = random_triangle(&mut rng, far, 1e-2);
        let d = random_triangle(&mut rng, far, 1e-2);
        pairs.push((c, d));
    }
    let (apart, overlap, band) = compare("near-degenerate", &pairs);
    eprintln!("near-degenerate: {apart} apart, {overlap} overlap, {band} band");
    assert!(
        apart > 500 && overlap > 500,
        "{apart} apart, {overlap} overlap"
    );
    assert!(
        band * 100 < pairs.len(),
        "{band} of {} in the band",
        pairs.len()
    );
}

#[test]
fn coplanar_triangle_pairs_agree_with_parry() {
    let mut rng = seeded_rng(13);
    // Random planes through random points: both triangles in the same plane (up to the
    // rounding of placing them there), overlapping or apart in it.
    let mut pairs = Vec::new();
    for _ in 0..5_000 {
        let rotation = Quat::from_rotation_x(rng.random_range(-3.0..3.0))
            * Quat::from_rotation_y(rng.random_range(-3.0..3.0))
            * Quat::from_rotation_z(rng.random_range(-3.0..3.0));
        let origin = Vec3::new(
            rng.random_range(-2.0..2.0),
            rng.random_range(-2.0..2.0),
            rng.random_range(-2.0..2.0),
        );
        let flat = |rng: &mut SeededRng, c: (f64, f64)| -> [Vec3; 3] {
            std::array::from_fn(|_| {
                origin
                    + rotation
                        * Vec3::new(
                            c.0 + rng.random_range(-1.0..1.0),
                            c.1 + rng.random_range(-1.0..1.0),
                            0.0,
                        )
            })
        };
        let a = flat(&mut rng, (0.0, 0.0));
        let shift = (rng.random_range(-1.5..1.5), rng.random_range(-1.5..1.5));
        let b = flat(&mut rng, shift);
        pairs.push((a, b));
    }
    let (apart, overlap, band) = compare("coplanar", &pairs);
    eprintln!("coplanar: {apart} apart, {overlap} overlap, {band} band");
    assert!(
        apart > 500 && overlap > 500,
        "{apart} apart, {overlap} overlap"
    );
    assert!(
        band * 50 < pairs.len(),
        "{band} of {} in the band",
        pairs.len()
    );
}

#[test]
fn exactly_touching_triangles_intersect_for_both() {
    let mut rng = seeded_rng(14);
    // Small integer coordinates: every contact below is exactly representable.
    let int = |rng: &mut SeededRng| {
        Vec3::new(
            rng.random_range(-8..=8) as f64,
            rng.random_range(-8..=8) as f64,
            rng.random_range(-8..=8) as f64,
        )
    };
    let mut checked = 0;
    for i in 0..3_000 {
        let a: [Vec3; 3] = std::array::from_fn(|_| int(&mut rng));
        if (a[1] - a[0]).cross(a[2] - a[0]).length() == 0.0 {
            continue;
        }
        let b = match i % 3 {
            // A shared vertex.
            0 => [a[0], int(&mut rng), int(&mut rng)],
            // A shared edge.
            1 => [a[1], a[2], int(&mut rng)],
            // A vertex on the other triangle, at a point with a power-of-two
            // barycentric combination (exact in floating point).
            _ => {
                let on = (a[0] * 2.0 + a[1] + a[2]) * 0.25;
                [on, int(&mut rng), int(&mut rng)]
            }
        };
        assert!(
            piano(&a, &b),
            "touching pair {i}: piano says disjoint: {a:?} {b:?}"
        );
        assert!(
            parry_distance(&a, &b) <= 1e-9 * scale(&a, &b),
            "touching pair {i}: parry's distance {}",
            parry_distance(&a, &b)
        );
        checked += 1;
    }
    assert!(checked > 2_500);
}

/// A mesh–mesh verdict of the oracle: every triangle pair compared as above.
fn mesh_oracle(a: &TriangleMesh, pose: &Pose3, b: &TriangleMesh) -> Oracle {
    let placed: Vec<[Vec3; 3]> = (0..a.triangles.len())
        .map(|i| a.triangle(i).vertices.map(|v| pose.transform_point(v)))
        .collect();
    let mut band = false;
    for ta in &placed {
        for j in 0..b.triangles.len() {
            match oracle(ta, &b.triangle(j).vertices) {
                Oracle::Overlap => return Oracle::Overlap,
                Oracle::Band => band = true,
                Oracle::Apart => {}
            }
        }
    }
    if band { Oracle::Band } else { Oracle::Apart }
}

fn fixture_mesh(name: &str) -> TriangleMesh {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../fixtures/meshes")
        .join(name);
    TriangleMesh::load_obj(&path).unwrap()
}

#[test]
fn mesh_verdicts_agree_with_parry_over_random_poses() {
    let mut rng = seeded_rng(15);
    for (robot, world, extent) in [
        ("cart.obj", "pillars.obj", 5.0),
        ("l_robot.obj", "window_wall.obj", 3.0),
    ] {
        let (a, b) = (fixture_mesh(robot), fixture_mesh(world));
        let (ta, tb) = (MeshBvh::new(&a), MeshBvh::new(&b));
        let (mut hits, mut misses, mut band) = (0, 0, 0);
        for k in 0..300 {
            let position = Vec3::new(
                rng.random_range(-extent..extent),
                rng.random_range(-extent..extent),
                rng.random_range(-extent..extent),
            );
            let axis = Vec3::new(
                rng.random_range(-1.0..1.0),
                rng.random_range(-1.0..1.0),
                rng.random_range(-1.0..1.0),
            )
            .normalize_or(Vec3::Z);
            let pose = Pose3::from_parts(
                position,
                Quat::from_axis_angle(axis, rng.random_range(-3.1..3.1)),
            );
            let verdict = ta.intersects(&pose, &tb);
            match mesh_oracle(&a, &pose, &b) {
                Oracle::Overlap => {
                    hits += 1;
                    assert!(
                        verdict,
                        "{robot} in {world}, pose {k}: parry overlap, piano free"
                    );
                }
                Oracle::Apart => {
                    misses += 1;
                    assert!(
                        !verdict,
                        "{robot} in {world}, pose {k}: parry apart, piano hit"
                    );
                }
                Oracle::Band => band += 1,
            }
        }
        assert!(
            hits > 20 && misses > 20,
            "{robot}: {hits} hits, {misses} misses"
        );
        assert!(band < 10, "{robot}: {band} poses in the band");
    }
}
