//! OMPL.app's robot reference points and triangles, recomputed from the mesh files,
//! against the truth: the points recorded from OMPL.app's own code path (assimp 5.2.5
//! with OMPL.app's flags) in `../shared/benchmarks/omplapp/problems.json`, and the
//! triangle counts FCL received there.

use piano_collision::omplapp_mesh::{OmplAppMesh, ReferencePoint};
use std::path::PathBuf;

fn omplapp_dir() -> PathBuf {
    PathBuf::from(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../../shared/benchmarks/omplapp"
    ))
}

#[test]
#[ignore = "needs ../shared/benchmarks/omplapp"]
fn reference_points_of_the_omplapp_robots_equal_the_recorded_ones() {
    let dir = omplapp_dir();
    let text = std::fs::read_to_string(dir.join("problems.json")).expect("problems.json");
    let entries: Vec<serde_json::Value> = serde_json::from_str(&text).unwrap();
    let mut checked = 0;
    let mut failures = Vec::new();
    for e in &entries {
        let robot = e["robot"].as_str().unwrap();
        let mesh = OmplAppMesh::load(&dir.join(robot)).unwrap();
        let recorded: Vec<f64> = e["robot_centre"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap())
            .collect();
        let ReferencePoint::Computed { point, vertices } = mesh.reference_point else {
            panic!("{robot}: {:?}", mesh.reference_point);
        };
        // The 2D problems record z = 0 (OMPL.app zeroes it for planar robots).
        let is_2d = e["space"] == "SE2";
        let computed = [point.x, point.y, if is_2d { 0.0 } else { point.z }];
        // The record has 9 significant digits of an f32: equal as f32.
        let same = computed
            .iter()
            .zip(&recorded)
            .all(|(c, r)| *c as f32 == *r as f32);
        if !same {
            failures.push(format!(
                "{robot}: computed {computed:?} ({vertices} vertices), recorded {recorded:?}"
            ));
        }
        assert_eq!(
            mesh.triangles.triangles.len() as u64,
            e["robot_triangles"].as_u64().unwrap(),
            "{robot}: triangle count"
        );
        checked += 1;
    }
    assert!(failures.is_empty(), "{}", failures.join("\n"));
    assert_eq!(checked, entries.len());
}

#[test]
#[ignore = "needs ../shared/benchmarks/omplapp"]
fn triangles_read_from_the_collada_files_equal_the_recorded_obj_conversions() {
    // The .obj files were written by the OMPL harness from assimp's triangles (node
    // transforms applied, 9 significant digits: exact for f32).
    let dir = omplapp_dir();
    let mut checked = 0;
    let mut exact_files = 0;
    for sub in ["2D", "3D"] {
        let mut names: Vec<PathBuf> = std::fs::read_dir(dir.join(sub))
            .unwrap()
            .map(|e| e.unwrap().path())
            .filter(|p| p.extension().is_some_and(|e| e == "dae"))
            .collect();
        names.sort();
        for dae in names {
            let ours = OmplAppMesh::load(&dae).unwrap().triangles;
            let obj = piano_collision::TriangleMesh::load_obj(&dae.with_extension("obj")).unwrap();
            assert_eq!(
                ours.triangles.len(),
                obj.triangles.len(),
                "{}",
                dae.display()
            );
            // As sets of triangles: bit for bit, except where assimp's OptimizeGraph joins
            // nodes: it moves their vertices by an f32 inverse that piano computes in f64
            // (a few f32 ulps), and the walk order of instanced nodes may differ.
            let extent = obj.aabb().max.distance(obj.aabb().min);
            let key = |m: &piano_collision::TriangleMesh| {
                let mut t: Vec<[[f32; 3]; 3]> = (0..m.triangles.len())
                    .map(|i| {
                        m.triangle(i)
                            .vertices
                            .map(|p| p.to_array().map(|x| x as f32))
                    })
                    .collect();
                t.sort_by(|a, b| a.partial_cmp(b).unwrap());
                t
            };
            let (a, b) = (key(&ours), key(&obj));
            let exact = a == b;
            let (ba, bb) = (ours.aabb(), obj.aabb());
            let worst = ba.min.distance(bb.min).max(ba.max.distance(bb.max));
            assert!(
                worst <= 1e-6 * extent,
                "{}: bounds {worst} apart, extent {extent}",
                dae.display()
            );
            if !exact {
                eprintln!("{}: not bit for bit", dae.display());
            }
            exact_files += usize::from(exact);
            checked += 1;
        }
    }
    assert_eq!(checked, 16);
    eprintln!("{exact_files} of {checked} meshes bit for bit");
    // Every robot mesh and every single-node environment.
    assert!(exact_files >= 12, "{exact_files}");
}

#[test]
#[ignore = "needs ../shared/benchmarks/omplapp"]
fn every_omplapp_cfg_loads_without_problems_json_and_keeps_the_recorded_centre() {
    // The cfgs copied into a folder without problems.json: the reference point must come
    // from the meshes alone.
    let dir = omplapp_dir();
    let text = std::fs::read_to_string(dir.join("problems.json")).unwrap();
    let entries: Vec<serde_json::Value> = serde_json::from_str(&text).unwrap();
    let tmp = std::env::temp_dir().join(format!("piano-omplapp-nojson-{}", std::process::id()));
    for e in &entries {
        let cfg = dir.join(e["cfg"].as_str().unwrap());
        let sub = tmp.join(cfg.parent().unwrap().file_name().unwrap());
        std::fs::create_dir_all(&sub).unwrap();
        let copy = sub.join(cfg.file_name().unwrap());
        std::fs::copy(&cfg, &copy).unwrap();
        for key in ["robot", "world"] {
            let mesh = dir.join(e[key].as_str().unwrap());
            let to = sub.join(mesh.file_name().unwrap());
            if !to.exists() {
                std::fs::copy(&mesh, &to).unwrap();
            }
        }
        let p = piano_collision::omplapp::OmplAppProblem::load(&copy).unwrap();
        let recorded: Vec<f32> = e["robot_centre"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap() as f32)
            .collect();
        let got = p.robot_centre.to_array().map(|x| x as f32);
        assert_eq!(got.to_vec(), recorded, "{}", e["cfg"]);
    }
    std::fs::remove_dir_all(&tmp).ok();
}

#[test]
fn generated_meshes_give_assimps_vertex_counts_and_means() {
    // fixtures/omplapp/meshes/expected.json: assimp 5.2.5's own figures (ompl_bench export).
    let dir = PathBuf::from(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../fixtures/omplapp/meshes"
    ));
    let text = std::fs::read_to_string(dir.join("expected.json")).unwrap();
    let entries: Vec<serde_json::Value> = serde_json::from_str(&text).unwrap();
    assert_eq!(entries.len(), 10);
    for e in &entries {
        let name = e["mesh"].as_str().unwrap();
        let mesh = OmplAppMesh::load(&dir.join(name)).unwrap();
        assert_eq!(
            mesh.triangles.triangles.len() as u64,
            e["triangles"].as_u64().unwrap(),
            "{name}"
        );
        let ReferencePoint::Computed { point, vertices } = mesh.reference_point else {
            panic!("{name}: {:?}", mesh.reference_point);
        };
        assert_eq!(
            vertices as u64,
            e["assimp_vertices"].as_u64().unwrap(),
            "{name}"
        );
        let want: Vec<f32> = e["vertex_mean"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_f64().unwrap() as f32)
            .collect();
        assert_eq!(point.to_array().map(|x| x as f32).to_vec(), want, "{name}");
    }
}
