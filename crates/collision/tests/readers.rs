//! The readers of this crate never panic and build nothing larger than their input
//! justifies, on random bytes and on the fixtures mutated at random; and each mistake
//! issue 11 found is refused with a message naming the file and the field or key.
//!
//! Readers (the entry points the fuzz targets call, no IO):
//! * scene JSON: `Scene::parse(text, source, base_dir)`;
//! * OMPL.app `.cfg`: `CfgFile::parse(text, file)` and
//!   `OmplAppProblem::from_text(text, file, robot, world, robot_centre)`;
//! * Wavefront OBJ: `TriangleMesh::parse_obj(bytes, source)`.
//!
//! Size caps checked here: a mesh from `n` bytes has at most `n / 2` vertices and `n / 2`
//! triangles; a scene has at most one obstacle per 10 bytes of JSON; every loaded problem
//! can build its space and check its start.

use piano_collision::TriangleMesh;
use piano_collision::omplapp::{CfgFile, OmplAppProblem};
use piano_collision::omplapp_mesh::{MeshFormat, OmplAppMesh, ReferencePoint};
use piano_collision::scene::{Scene, SpaceKind, Workspace};
use piano_geom::Vec3;
use piano_testkit::mutate::{Edit, TokenMutator};
use proptest::prelude::*;
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn read(rel: &str) -> String {
    std::fs::read_to_string(root().join(rel)).unwrap()
}

const SCENES: &[&str] = &[
    "fixtures/scenes/point_maze.scene.json",
    "fixtures/scenes/piano_movers.scene.json",
    "fixtures/scenes/two_link_arm.scene.json",
    "fixtures/scenes/four_link_arm.scene.json",
    "fixtures/scenes/sphere_cage.scene.json",
    "fixtures/scenes/cart_pillars.scene.json",
    "fixtures/scenes/window_se3.scene.json",
    "fixtures/scenes/disc_forest.scene.json",
    "fixtures/kinodynamic/car_maze.scene.json",
];

const MESHES: &[&str] = &[
    "fixtures/meshes/cart.obj",
    "fixtures/meshes/pillars.obj",
    "fixtures/meshes/l_robot.obj",
    "fixtures/meshes/window_wall.obj",
];

/// An OMPL.app-style cfg for the cart among the pillars (the meshes are passed in).
const CFG: &str = "[problem]
name = cart
robot = cart.dae
world = pillars.dae
start.x = -4
start.y = -4
start.theta = 0
goal.x = 4
goal.y = 4.2
goal.theta = 1.57
volume.min.x = -5
volume.max.x = 5
volume.min.y = -5
volume.max.y = 5
threshold = 0.01

[benchmark]
time_limit = 5
run_count = 3

[planner]
rrtconnect=
rrtconnect.range=2
";

/// The same problem in 3D (SE(3): `start.z` present).
const CFG3: &str = "[problem]
robot = cart.dae
world = pillars.dae
start.x = -4
start.y = -4
start.z = 0
start.axis.x = 0
start.axis.y = 0
start.axis.z = 1
start.theta = 0
goal.x = 4
goal.y = 4
goal.z = 0
volume.min.x = -5
volume.max.x = 5
volume.min.y = -5
volume.max.y = 5
volume.min.z = -1
volume.max.z = 1
";

fn mesh(rel: &str) -> TriangleMesh {
    TriangleMesh::load_obj(&root().join(rel)).unwrap()
}

/// Tokens that provoke the readers: huge, tiny, negative and non-finite numbers, broken
/// structure, long runs.
const TOKENS: &[&str] = &[
    "1e300",
    "-1e300",
    "1e-300",
    "-0",
    "0",
    "-1",
    "4000000000",
    "18446744073709551616",
    "NaN",
    "nan",
    "inf",
    "\"",
    "[",
    "]",
    "{",
    "}",
    ",",
    ":",
    "null",
    "[]",
    "{}",
    "\"x\"",
    "true",
    "=",
    "#",
    "\n",
    "f 1 2 3\n",
    "v 1e38 1e38 1e38\n",
    "f -1 -2 -3\n",
    "f 1/1/1 2//2 3/3\n",
    "f 1\n",
    "v\n",
    "[problem]\n",
    "volume.min.x = 9\n",
    "start.z = 0\n",
    "\u{0}",
    "é",
];

/// Token edits over the scene, mesh and cfg vocabulary.
const EDITS: TokenMutator = TokenMutator::new(TOKENS);

/// Parses a scene and, if it loads, builds its problem and checks the start: must not
/// panic, and the scene must be no larger than its text.
fn exercise_scene(text: &str) {
    let base = root().join("fixtures/scenes");
    let Ok(scene) = Scene::parse(text, "fuzz.scene.json", Some(&base)) else {
        return;
    };
    let obstacles = match scene.workspace() {
        Workspace::Planar(w) => w.obstacles().len(),
        Workspace::Spatial(w) => w.obstacles().len(),
    };
    assert!(
        obstacles * 10 <= text.len(),
        "{obstacles} obstacles from {} bytes",
        text.len()
    );
    assert!(
        scene
            .bounds_min()
            .iter()
            .zip(scene.bounds_max())
            .all(|(l, h)| l < h)
    );
    // Build the problem, check the start and a few random states and motions (a width
    // that overflowed made the uniform sampler panic).
    fn probe<S: piano_cspace::StateSpace>(p: &piano_cspace::problem::PlanningProblem<S>) {
        let mut rng = piano_cspace::seeded_rng(1);
        let space = p.si.space();
        assert!(space.maximum_extent().is_finite());
        let mut last = p.start.clone();
        p.si.is_valid(&last);
        for _ in 0..4 {
            let s = space.sample_uniform(&mut rng);
            assert!(space.satisfies_bounds(&s));
            p.si.check_motion(&last, &s);
            last = s;
        }
    }
    let ok = match scene.kind() {
        SpaceKind::R2 => scene.r2_problem().map(|p| probe(&p)).is_ok(),
        SpaceKind::SE2 => scene.se2_problem().map(|p| probe(&p)).is_ok(),
        SpaceKind::R3 => scene.r3_problem().map(|p| probe(&p)).is_ok(),
        SpaceKind::SE3 => scene.se3_problem().map(|p| probe(&p)).is_ok(),
        SpaceKind::Rn => {
            scene.rn_problem::<2>().map(|p| probe(&p)).is_ok()
                || scene.rn_problem::<4>().map(|p| probe(&p)).is_ok()
        }
        SpaceKind::Tn => true,
    };
    assert!(ok, "a loaded scene builds its problem");
}

fn exercise_obj(bytes: &[u8]) {
    if let Ok(m) = TriangleMesh::parse_obj(bytes, "fuzz.obj") {
        assert!(
            m.vertices.len() <= bytes.len() / 2,
            "{} vertices",
            m.vertices.len()
        );
        assert!(
            m.triangles.len() <= bytes.len() / 2,
            "{} triangles",
            m.triangles.len()
        );
        assert!(m.vertices.iter().all(|v| v.is_finite()));
        let n = m.vertices.len() as u32;
        assert!(m.triangles.iter().flatten().all(|&k| k < n));
    }
}

/// The OMPL.app mesh files of `fixtures/omplapp/meshes` (OBJ, COLLADA, ASCII and binary
/// STL, OFF), read as assimp delivers them.
const OMPLAPP_MESHES: &[&str] = &[
    "fixtures/omplapp/meshes/blob.obj",
    "fixtures/omplapp/meshes/multi.obj",
    "fixtures/omplapp/meshes/instanced.dae",
    "fixtures/omplapp/meshes/joined.dae",
    "fixtures/omplapp/meshes/single.dae",
    "fixtures/omplapp/meshes/blob_ascii.stl",
    "fixtures/omplapp/meshes/blob_bin.stl",
    "fixtures/omplapp/meshes/blob.off",
];

fn exercise_omplapp_mesh(bytes: &[u8], format: MeshFormat) {
    match OmplAppMesh::parse(bytes, "fuzz-mesh", format) {
        Ok(m) => {
            assert!(m.triangles.vertices.iter().all(|v| v.is_finite()));
            let n = m.triangles.vertices.len() as u32;
            assert!(m.triangles.triangles.iter().flatten().all(|&k| k < n));
            if let ReferencePoint::Computed { point, .. } = m.reference_point {
                assert!(point.is_finite());
            }
        }
        Err(e) => assert!(e.to_string().contains("fuzz-mesh"), "{e}"),
    }
}

fn exercise_cfg(text: &str) {
    let Ok(cfg) = CfgFile::parse(text, "fuzz.cfg") else {
        return;
    };
    assert!(cfg.values.len() <= text.len());
    let (robot, world) = (mesh(MESHES[0]), mesh(MESHES[1]));
    if let Ok(p) = OmplAppProblem::from_cfg(&cfg, "fuzz.cfg", robot, world, Vec3::ZERO) {
        assert!(p.bounds_min.iter().zip(&p.bounds_max).all(|(l, h)| l < h));
        // The spaces the CLI builds from a loaded cfg exist.
        let built = p.se2_problem().is_some() || p.se3_problem().is_some();
        assert!(built, "a loaded cfg builds its space");
    }
}

/// Values that provoke a scene reader when put anywhere in the document.
fn wild() -> impl Strategy<Value = serde_json::Value> {
    use serde_json::json;
    prop_oneof![
        Just(json!(0)),
        Just(json!(-1)),
        Just(json!(1e300)),
        Just(json!(-1e300)),
        Just(json!(1e-300)),
        Just(json!(4_000_000_000u64)),
        Just(json!("x".repeat(300))),
        Just(json!(null)),
        Just(json!([])),
        Just(json!([0, 0])),
        Just(json!([1e300, -1e300, 0])),
        Just(json!([[0, 0], [0, 0], [0, 0]])),
        Just(json!({})),
        Just(json!("polygon")),
        Just(json!("R3")),
        Just(json!("SE3")),
        (-20f64..20.0).prop_map(|x| json!(x)),
    ]
}

/// Every place in a JSON document (object keys and array elements), as paths.
fn json_paths(
    v: &serde_json::Value,
    prefix: &mut Vec<serde_json::Value>,
    out: &mut Vec<Vec<serde_json::Value>>,
) {
    let children: Vec<(serde_json::Value, &serde_json::Value)> = match v {
        serde_json::Value::Object(o) => o.iter().map(|(k, c)| (serde_json::json!(k), c)).collect(),
        serde_json::Value::Array(a) => a
            .iter()
            .enumerate()
            .map(|(i, c)| (serde_json::json!(i), c))
            .collect(),
        _ => return,
    };
    for (key, child) in children {
        prefix.push(key);
        out.push(prefix.clone());
        json_paths(child, prefix, out);
        prefix.pop();
    }
}

fn json_set(v: &mut serde_json::Value, path: &[serde_json::Value], value: serde_json::Value) {
    match path {
        [] => *v = value,
        [k, rest @ ..] => {
            let child = match k {
                serde_json::Value::String(k) => v.get_mut(k.as_str()),
                serde_json::Value::Number(i) => v.get_mut(i.as_u64().unwrap_or(0) as usize),
                _ => None,
            };
            if let Some(c) = child {
                json_set(c, rest, value);
            }
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(1000))]

    #[test]
    fn scene_reader_survives_wild_values_anywhere(
        which in 0..SCENES.len(),
        picks in prop::collection::vec((any::<prop::sample::Index>(), wild()), 1..4),
    ) {
        let mut doc: serde_json::Value = serde_json::from_str(&read(SCENES[which])).unwrap();
        for (i, value) in picks {
            let mut all = Vec::new();
            json_paths(&doc, &mut Vec::new(), &mut all);
            if all.is_empty() {
                break;
            }
            let path = i.get(&all).clone();
            json_set(&mut doc, &path, value);
        }
        exercise_scene(&doc.to_string());
    }

    #[test]
    fn scene_reader_survives_mutated_fixtures(
        which in 0..SCENES.len(),
        edits in prop::collection::vec(EDITS.edit(), 1..6),
    ) {
        let bytes = EDITS.mutate(read(SCENES[which]).as_bytes(), &edits);
        exercise_scene(&String::from_utf8_lossy(&bytes));
    }

    #[test]
    fn obj_reader_survives_mutated_fixtures(
        which in 0..MESHES.len(),
        edits in prop::collection::vec(EDITS.edit(), 1..8),
    ) {
        exercise_obj(&EDITS.mutate(read(MESHES[which]).as_bytes(), &edits));
    }

    #[test]
    fn omplapp_mesh_readers_survive_mutated_fixtures(
        which in 0..OMPLAPP_MESHES.len(),
        edits in prop::collection::vec(EDITS.edit(), 1..8),
    ) {
        let path = root().join(OMPLAPP_MESHES[which]);
        let format = MeshFormat::from_path(&path).unwrap();
        exercise_omplapp_mesh(&EDITS.mutate(&std::fs::read(&path).unwrap(), &edits), format);
    }

    #[test]
    fn cfg_reader_survives_mutated_fixtures(
        three_d in any::<bool>(),
        edits in prop::collection::vec(EDITS.edit(), 1..6),
    ) {
        let text = if three_d { CFG3 } else { CFG };
        let bytes = EDITS.mutate(text.as_bytes(), &edits);
        exercise_cfg(&String::from_utf8_lossy(&bytes));
    }

    #[test]
    fn readers_survive_random_input(bytes in prop::collection::vec(any::<u8>(), 0..400)) {
        let text = String::from_utf8_lossy(&bytes);
        exercise_scene(&text);
        exercise_obj(&bytes);
        exercise_cfg(&text);
        for format in [MeshFormat::Obj, MeshFormat::Collada, MeshFormat::Stl, MeshFormat::Off] {
            exercise_omplapp_mesh(&bytes, format);
        }
    }
}

#[test]
fn the_unmutated_inputs_load() {
    for s in SCENES {
        Scene::load(&root().join(s)).unwrap();
    }
    for m in MESHES {
        let bytes = std::fs::read(root().join(m)).unwrap();
        assert_eq!(TriangleMesh::parse_obj(&bytes, m).unwrap(), mesh(m));
    }
    for text in [CFG, CFG3] {
        OmplAppProblem::from_text(text, "t.cfg", mesh(MESHES[0]), mesh(MESHES[1]), Vec3::ZERO)
            .unwrap();
    }
}

// ---------- the regressions of issue 11, by name ----------

fn cfg_error(text: &str) -> String {
    match OmplAppProblem::from_text(text, "t.cfg", mesh(MESHES[0]), mesh(MESHES[1]), Vec3::ZERO) {
        Ok(_) => panic!("accepted:\n{text}"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn cfg_volume_min_above_max_is_refused_in_se2_and_se3() {
    // It used to load and then panic at the CLI's `expect`s.
    let e = cfg_error(&CFG.replace("volume.min.x = -5", "volume.min.x = 7"));
    assert_eq!(
        e,
        "t.cfg:11: problem.volume.min.x = 7 must be below problem.volume.max.x = 5 (every axis of the volume needs a positive width)"
    );
    let e = cfg_error(&CFG3.replace("volume.min.z = -1", "volume.min.z = 2"));
    assert!(
        e.starts_with("t.cfg:18: problem.volume.min.z = 2 must be below"),
        "{e}"
    );
    let e = cfg_error(&CFG.replace("volume.min.y = -5", "volume.min.y = 5"));
    assert!(e.contains("problem.volume.min.y = 5 must be below"), "{e}");
}

#[test]
fn cfg_numbers_and_counts_name_their_key() {
    let e = cfg_error(&CFG.replace("threshold = 0.01", "threshold = -1"));
    assert!(
        e.starts_with("t.cfg:15: problem.threshold must be a positive number"),
        "{e}"
    );
    let e = cfg_error(&CFG.replace("run_count = 3", "run_count = 2.5"));
    assert!(
        e.contains("benchmark.run_count must be a whole number"),
        "{e}"
    );
    let e = cfg_error(&CFG.replace("start.x = -4", &format!("start.x = {}", "9".repeat(400))));
    // 10^400 overflows to infinity, which is refused; the echo of the digits is capped.
    assert!(
        e.contains("problem.start.x: expected a finite number"),
        "{e}"
    );
    assert!(e.len() < 200, "{} bytes: {e}", e.len());
}

fn scene_error(text: &str) -> String {
    match Scene::parse(text, "t.scene.json", None) {
        Ok(_) => panic!("accepted:\n{text}"),
        Err(e) => e.to_string(),
    }
}

const R2: &str = r#"{"space": "R2", "bounds": {"min": [0, 0], "max": [10, 10]},
    "robot": {"type": "point"}, "start": [1, 1], "goal": [9, 9]}"#;

#[test]
fn scene_bounds_of_zero_width_are_refused() {
    // min = max used to be "solved" with length -0.0000.
    let e = scene_error(&R2.replace(r#""max": [10, 10]"#, r#""max": [0, 10]"#));
    assert_eq!(
        e,
        "t.scene.json: bounds: min[0] = 0 must be below max[0] = 0 (every axis needs a positive width)"
    );
}

#[test]
fn scene_bounds_beyond_the_limit_are_refused() {
    // Bounds of ±1e308 overflowed the width to infinity and the sampler panicked.
    let e = scene_error(&R2.replace(r#""min": [0, 0]"#, r#""min": [-1e308, 0]"#));
    assert_eq!(
        e,
        "t.scene.json: bounds.min[0]: -1e308 is beyond ±10^12, the largest bound piano plans in"
    );
    let e = cfg_error(&CFG.replace("volume.max.x = 5", "volume.max.x = 1e300"));
    assert!(
        e.starts_with("t.cfg:11: problem.volume.min.x = -5, problem.volume.max.x = 1e300"),
        "{e}"
    );
}

#[test]
fn scene_polygons_are_capped_so_loading_stays_fast() {
    // A 100 000-vertex polygon (4 MB of JSON) took minutes to triangulate.
    let circle = |n: usize| -> String {
        let v: Vec<String> = (0..n)
            .map(|i| {
                let a = i as f64 * std::f64::consts::TAU / n as f64;
                format!("[{}, {}]", 5.0 + 4.0 * a.cos(), 5.0 + 4.0 * a.sin())
            })
            .collect();
        format!(r#"{{"type": "polygon", "vertices": [{}]}}"#, v.join(", "))
    };
    let with = |obstacles: &[String]| {
        R2.replace(
            r#""start""#,
            &format!(r#""obstacles": [{}], "start""#, obstacles.join(", ")),
        )
        .replace("[1, 1]", "[0.5, 0.5]")
    };
    let e = scene_error(&with(&[circle(10_001)]));
    assert_eq!(
        e,
        "t.scene.json: obstacles[0].vertices: 10001 vertices; a polygon has at most 10000"
    );
    let many: Vec<String> = (0..11).map(|_| circle(10_000)).collect();
    let e = scene_error(&with(&many));
    assert!(e.contains("110000 polygon vertices in all"), "{e}");
    // Below the caps a detailed outline still loads.
    Scene::parse(&with(&[circle(2_000)]), "t.scene.json", None).unwrap();
}

#[test]
fn scene_resolution_and_rotation_weight_have_ranges() {
    // resolution 1e-300 overflowed the segment count of a motion check (a panic in
    // debug builds, a check that never ends in release).
    let e = scene_error(&R2.replace(r#""start""#, r#""resolution": 1e-300, "start""#));
    assert_eq!(
        e,
        "t.scene.json: resolution: must be a fraction of the space's extent in [1e-6, 1], got 1e-300"
    );
    let e = scene_error(&R2.replace(r#""start""#, r#""rotation_weight": 1e300, "start""#));
    assert_eq!(
        e,
        "t.scene.json: rotation_weight: must be a number > 0 and <= 1e6, got 1e300"
    );
}

#[test]
fn mesh_offsets_beyond_the_limit_are_refused() {
    // An offset of 1e308 was accepted: the mesh silently left every finite scene.
    let text = read("fixtures/scenes/cart_pillars.scene.json").replace(
        r#""file": "../meshes/cart.obj""#,
        r#""file": "../meshes/cart.obj", "offset": [1e308, 0, 0]"#,
    );
    let e = Scene::parse(&text, "m.scene.json", Some(&root().join("fixtures/scenes")))
        .expect_err("refused")
        .to_string();
    assert_eq!(
        e,
        "m.scene.json: robot.offset: beyond ±10^12, the largest coordinate piano plans in"
    );
}

#[test]
fn scene_start_outside_the_bounds_is_refused() {
    // It used to be planned and reported as "no solution" (exit 1).
    let e = scene_error(&R2.replace(r#""start": [1, 1]"#, r#""start": [1, 11]"#));
    assert_eq!(
        e,
        "t.scene.json: start[1]: 11 is outside the bounds [0, 10]"
    );
    let e = scene_error(&R2.replace(r#""goal": [9, 9]"#, r#""goal": [-1e300, 9]"#));
    assert_eq!(
        e,
        "t.scene.json: goal[0]: -1e300 is outside the bounds [0, 10]"
    );
}

#[test]
fn scene_messages_are_short_readable_and_never_say_where_is_unknown() {
    let huge = format!(r#"{{"type": "{}"}}"#, "z".repeat(100_000));
    let e = scene_error(&R2.replace(r#"{"type": "point"}"#, &huge));
    assert!(e.len() < 400, "{} bytes", e.len());
    assert!(e.starts_with("t.scene.json: robot"), "{e}");
    assert!(!e.contains('?'), "{e}");
    let e = scene_error(&R2.replace(
        r#"{"type": "point"}"#,
        r#"{"type": "disc", "radius": -1e300}"#,
    ));
    assert_eq!(
        e,
        "t.scene.json: robot.radius: must be a positive number, got -1e300"
    );
    // A mistake inside a tagged obstacle: the path stops at the obstacle, no `?`.
    let e = scene_error(&R2.replace(
        r#""start""#,
        r#""obstacles": [{"type": "circle", "center": [1, 1], "radius": "r"}], "start""#,
    ));
    assert!(e.starts_with("t.scene.json: obstacles[0] (line"), "{e}");
    assert!(!e.contains('?'), "{e}");
}

#[test]
fn obj_indices_out_of_range_and_empty_meshes_name_the_source() {
    let e = TriangleMesh::parse_obj(b"v 0 0 0\nv 1 0 0\nf 1 2 3\n", "m.obj").unwrap_err();
    assert!(e.to_string().starts_with("m.obj: "), "{e}");
    let e = TriangleMesh::parse_obj(b"v 0 0 0\n", "m.obj").unwrap_err();
    assert!(e.to_string().starts_with("m.obj: "), "{e}");
}

/// Found by the `obj_mesh` fuzz target (2026-12-22): a relative texture index before the
/// first texture coordinate (`f 1/-33`) overflowed tobj's `vt * 2 + 1` and panicked; so
/// did a normal index (`vn * 3 + 2`). Texture coordinates and normals are not read now,
/// and a mesh with them is the mesh without them.
#[test]
fn obj_texture_and_normal_indices_before_the_first_are_not_a_panic() {
    let plain = b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";
    let want = TriangleMesh::parse_obj(plain, "m.obj").unwrap();
    for text in [
        &b"v 0 0 0\nv 1 0 0\nv 0 1 0\nvt 0 0\nf 1/-33 2/-33 3/-33\n"[..],
        b"v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//-9 2//-9 3//-9\n",
        b"v 0 0 0\r\nv 1 0 0\r\nv 0 1 0\r\n vt 0 0\r\nvn 0 0 1\r\nf 1/1/1 2/1/1 3/1/1\r\n",
    ] {
        let m = TriangleMesh::parse_obj(text, "m.obj").unwrap();
        assert_eq!(
            (m.vertices, m.triangles),
            (want.vertices.clone(), want.triangles.clone())
        );
    }
    // The fuzzer's input itself (faces referring to missing vertices): an error naming
    // the file.
    let found = b"\n\nf 1 3/-33/-3\n\n\n# An3\nv 0.9 0.7 0.3\nf 1 3 3\n01 -3 5 -0.5 \nv 0.1 0.5 -0.5\n\
v -0.1 4 -0.5\nv 0.1 3 -0.\nA walr l2\nf / 332 36 \nvt 1 2 5\nf 2 6 5\nf 15\nf 30 1\nf\x00\x061 1315\n\
\x07f 14 12 14\nf 12 16 14\n";
    let e = TriangleMesh::parse_obj(found, "m.obj").unwrap_err();
    assert!(e.to_string().starts_with("m.obj: "), "{e}");
}

/// The mutation tests above are not vacuous: single random edits leave a fair share of
/// inputs loadable (so the checks after loading run) and break a fair share.
#[test]
fn single_edits_keep_some_inputs_loadable_and_break_others() {
    use rand::RngExt;
    let mut rng = piano_cspace::seeded_rng(5);
    let random_edit = |rng: &mut piano_cspace::SeededRng| match rng.random_range(0..4) {
        0 => Edit::Insert(
            rng.random::<u32>() as usize,
            rng.random_range(0..TOKENS.len()),
        ),
        1 => Edit::Replace(
            rng.random::<u32>() as usize,
            rng.random_range(1..4),
            rng.random_range(0..TOKENS.len()),
        ),
        2 => Edit::Delete(rng.random::<u32>() as usize, rng.random_range(1..4)),
        _ => Edit::Byte(rng.random::<u32>() as usize, rng.random()),
    };
    let (mut scenes_ok, mut objs_ok, mut cfgs_ok) = (0, 0, 0);
    let n = 400;
    for i in 0..n {
        let edit = [random_edit(&mut rng)];
        let scene = EDITS.mutate(read(SCENES[i % SCENES.len()]).as_bytes(), &edit);
        let text = String::from_utf8_lossy(&scene);
        exercise_scene(&text);
        scenes_ok +=
            Scene::parse(&text, "x", Some(&root().join("fixtures/scenes"))).is_ok() as usize;
        let obj = EDITS.mutate(read(MESHES[i % MESHES.len()]).as_bytes(), &edit);
        exercise_obj(&obj);
        objs_ok += TriangleMesh::parse_obj(&obj, "x").is_ok() as usize;
        let cfg = String::from_utf8_lossy(&EDITS.mutate(CFG.as_bytes(), &edit)).to_string();
        exercise_cfg(&cfg);
        cfgs_ok +=
            OmplAppProblem::from_text(&cfg, "x", mesh(MESHES[0]), mesh(MESHES[1]), Vec3::ZERO)
                .is_ok() as usize;
    }
    for (what, ok) in [
        ("scenes", scenes_ok),
        ("meshes", objs_ok),
        ("cfgs", cfgs_ok),
    ] {
        eprintln!("{what}: {ok} of {n} loadable after one edit");
        assert!(
            ok > n / 20 && ok < n - n / 20,
            "{what}: {ok} of {n} loadable"
        );
    }
}

/// Found by `omplapp_mesh_readers_survive_mutated_fixtures`: vertices finite in f32 whose
/// f32 sum overflows gave an infinite reference point; now the file is refused.
#[test]
fn omplapp_mesh_reference_point_overflow_is_refused() {
    let obj = b"v 3e38 0 0\nv 3e38 0 0\nv 3e38 1 0\nf 1 2 3\n";
    let e = OmplAppMesh::parse(obj, "huge.obj", MeshFormat::Obj)
        .unwrap_err()
        .to_string();
    assert!(e.contains("huge.obj") && e.contains("not finite"), "{e}");
    let fine = b"v 1e30 0 0\nv 1e30 0 0\nv 1e30 1 0\nf 1 2 3\n";
    assert!(OmplAppMesh::parse(fine, "fine.obj", MeshFormat::Obj).is_ok());
}
