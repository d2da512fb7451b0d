//! Ground truth: the visibility-graph scenes of fixtures/visgraph (lengths from
//! pyvisgraph 0.2.1, cross-checked by brute force; see its SOURCE.md), and the sweep
//! against the naive reference on random scenes with many collinearities.

use piano_geom::{Polygon, Vec2};
use piano_search::visgraph::{Method, VisibilityGraph};
use proptest::prelude::*;
use std::path::Path;

fn load(name: &str) -> (Vec<Polygon>, Vec2, Vec2, f64) {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../fixtures/visgraph")
        .join(name);
    let v: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    let pt = |p: &serde_json::Value| Vec2::new(p[0].as_f64().unwrap(), p[1].as_f64().unwrap());
    let obstacles = v["obstacles"]
        .as_array()
        .unwrap()
        .iter()
        .map(|poly| Polygon::new(poly.as_array().unwrap().iter().map(pt).collect()))
        .collect();
    (
        obstacles,
        pt(&v["start"]),
        pt(&v["goal"]),
        v["length"].as_f64().unwrap(),
    )
}

#[test]
fn fixture_scenes_match_the_reference_lengths() {
    for name in [
        "mixed.json",
        "square.json",
        "two_blocks.json",
        "u_trap.json",
        "visible.json",
    ] {
        let (obs, s, g, want) = load(name);
        let naive = VisibilityGraph::build(&obs, s, g, Method::Naive).unwrap();
        let sweep = VisibilityGraph::build(&obs, s, g, Method::Auto).unwrap();
        assert_eq!(
            sweep.method,
            Method::Sweep,
            "{name}: obstacles do not cross"
        );
        assert_eq!(naive.edges, sweep.edges, "{name}");
        let (_, len) = sweep.shortest_path().unwrap();
        assert!((len - want).abs() < 1e-9, "{name}: {len} vs {want}");
    }
}

/// A scene on an integer lattice: boxes and triangles in the cells of a 4 × 4 layout,
/// each inside its own cell (so they may touch along cell borders but never cross), with
/// vertices on integer coordinates (so many triples are exactly collinear).
fn scene_strategy() -> impl Strategy<Value = (Vec<Polygon>, Vec2, Vec2)> {
    let cell = (0u8..5, 0i32..3, 0i32..3, 1i32..4, 1i32..4);
    (
        proptest::collection::vec(cell, 16),
        (0i32..13, 0i32..13),
        (0i32..13, 0i32..13),
    )
        .prop_map(|(cells, s, g)| {
            let mut polys = Vec::new();
            for (k, &(kind, x0, y0, w, h)) in cells.iter().enumerate() {
                let (cx, cy) = (3 * (k as i32 % 4), 3 * (k as i32 / 4));
                let (x0, y0) = (cx + x0.min(3 - w), cy + y0.min(3 - h));
                let (x1, y1) = (x0 + w, y0 + h);
                let f = |x: i32, y: i32| Vec2::new(x as f64, y as f64);
                match kind {
                    0 | 1 => polys.push(Polygon::rectangle(f(x0, y0), f(x1, y1))),
                    2 => polys.push(Polygon::new(vec![f(x0, y0), f(x1, y0), f(x0, y1)])),
                    3 => polys.push(Polygon::new(vec![f(x0, y0), f(x1, y1), f(x0, y1)])),
                    _ => {} // empty cell
                }
            }
            let f = |(x, y): (i32, i32)| Vec2::new(x as f64, y as f64);
            (polys, f(s), f(g))
        })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]
    #[test]
    fn sweep_equals_naive_on_random_lattice_scenes((polys, s, g) in scene_strategy()) {
        let inside = |p: Vec2| polys.iter().any(|q| q.locate(p) == piano_geom::PointLocation::Inside);
        prop_assume!(!inside(s) && !inside(g));
        let naive = VisibilityGraph::build(&polys, s, g, Method::Naive).unwrap();
        let sweep = VisibilityGraph::build(&polys, s, g, Method::Sweep).unwrap();
        prop_assert_eq!(&naive.edges, &sweep.edges);
        let a = naive.shortest_path().map(|p| p.1);
        let b = sweep.shortest_path().map(|p| p.1);
        prop_assert_eq!(a, b);
    }
}

/// The problem-file reader never panics on the fixtures mutated at random, and a file it
/// accepts either builds a visibility graph or is refused with the field named (a
/// coordinate out of range, a polygon that is not simple, an endpoint inside an obstacle).
mod file_reader {
    use piano_search::visgraph::{Method, VisgraphFile, VisibilityGraph};
    use piano_testkit::mutate::{byte_edits, mutate_text};
    use proptest::prelude::*;

    const FILES: [&str; 3] = [
        include_str!("../../../fixtures/visgraph/mixed.json"),
        include_str!("../../../fixtures/visgraph/u_trap.json"),
        include_str!("../../../fixtures/visgraph/two_blocks.json"),
    ];

    proptest! {
        #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

        #[test]
        fn mutated_files_never_panic(
            which in 0usize..3,
            edits in byte_edits(),
        ) {
            match VisgraphFile::parse(&mutate_text(FILES[which], &edits), "mut.json") {
                Ok(p) => {
                    if let Ok(g) = VisibilityGraph::build(&p.obstacles, p.start, p.goal, Method::Auto)
                        && let Some((_, length)) = g.shortest_path()
                    {
                        prop_assert!(length.is_finite() && length >= p.start.distance(p.goal) * (1.0 - 1e-12));
                    }
                }
                Err(e) => prop_assert!(e.to_string().starts_with("mut.json:"), "{}", e),
            }
        }
    }
}
