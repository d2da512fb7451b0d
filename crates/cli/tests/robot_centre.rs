//! `piano plan --robot-centre` on a user's OMPL.app cfg whose robot mesh is in a format
//! piano reads only through its `.obj` conversion (PLY here), so OMPL.app's reference
//! point cannot be recomputed: without the flag the cfg is refused (exit 2, the message
//! names the flag); with the point OMPL.app computes for the same mesh, the plan is the
//! one piano makes for the original `.obj` cfg, path for path, with the same seed.
//! The problems are piano_collision::omplapp_gen's (clutter, SE(2) and SE(3)).

use piano_collision::omplapp::OmplSpace;
use piano_collision::omplapp_gen::{GeneratedProblem, GeneratorSpec, Layout};
use piano_collision::omplapp_mesh::{OmplAppMesh, ReferencePoint};
use piano_geom::Vec3;
use std::path::{Path, PathBuf};
use std::process::Command;

/// Runs piano: (exit code, stdout, stderr).
fn piano(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_piano"))
        .args(args)
        .output()
        .expect("run piano");
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into_owned(),
        String::from_utf8_lossy(&out.stderr).into_owned(),
    )
}

/// A fresh folder for one test.
fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("piano-robot-centre-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// The same mesh as ASCII PLY: the OBJ's `v` lines as vertices, its `f` lines as faces
/// (the generator writes plain `v x y z` and `f i j k l` lines, 1-based).
fn obj_to_ply(obj: &str) -> String {
    let mut vertices = Vec::new();
    let mut faces = Vec::new();
    for line in obj.lines() {
        let mut parts = line.split_whitespace();
        match parts.next() {
            Some("v") => vertices.push(parts.collect::<Vec<_>>().join(" ")),
            Some("f") => {
                let idx: Vec<usize> = parts
                    .map(|t| t.split('/').next().unwrap().parse::<usize>().unwrap() - 1)
                    .collect();
                let list: Vec<String> = idx.iter().map(usize::to_string).collect();
                faces.push(format!("{} {}", idx.len(), list.join(" ")));
            }
            _ => {}
        }
    }
    assert!(
        !vertices.is_empty() && !faces.is_empty(),
        "no mesh in\n{obj}"
    );
    let mut out = format!(
        "ply\nformat ascii 1.0\nelement vertex {}\nproperty float x\nproperty float y\nproperty float z\n\
         element face {}\nproperty list uchar int vertex_indices\nend_header\n",
        vertices.len(),
        faces.len()
    );
    for v in vertices.iter().chain(&faces) {
        out.push_str(v);
        out.push('\n');
    }
    out
}

/// Writes `p` as generated (robot `.obj`) into `dir/obj`, and as a user's PLY robot
/// (`.ply` named by the cfg, its `.obj` conversion next to it) into `dir/ply`; returns
/// both cfgs and OMPL.app's reference point of the `.obj` robot.
fn write_both(p: &GeneratedProblem, dir: &Path) -> (PathBuf, PathBuf, Vec3) {
    assert!(p.robot_file.ends_with(".obj"), "{}", p.robot_file);
    let obj_cfg = p.write(&dir.join("obj")).unwrap();
    let ply_dir = dir.join("ply");
    let ply_cfg = p.write(&ply_dir).unwrap();
    let ply_name = p.robot_file.replace(".obj", ".ply");
    let obj_text = String::from_utf8(p.robot_bytes.clone()).unwrap();
    std::fs::write(ply_dir.join(&ply_name), obj_to_ply(&obj_text)).unwrap();
    let cfg = p.cfg.replace(&p.robot_file, &ply_name);
    assert_ne!(cfg, p.cfg, "the cfg names its robot");
    std::fs::write(&ply_cfg, cfg).unwrap();
    let mesh = OmplAppMesh::load(&obj_cfg.with_file_name(&p.robot_file)).unwrap();
    let ReferencePoint::Computed { point, .. } = mesh.reference_point else {
        panic!("the generated .obj's reference point is computed")
    };
    (obj_cfg, ply_cfg, point)
}

/// The `path` of `piano plan --json` (exit 0 expected).
fn planned_path(cfg: &Path, extra: &[&str]) -> serde_json::Value {
    let cfg = cfg.to_str().unwrap();
    let mut args = vec![
        "plan",
        cfg,
        "--planner",
        "rrt-connect",
        "--seed",
        "3",
        "--time",
        "120",
        "--json",
    ];
    args.extend_from_slice(extra);
    let (code, out, err) = piano(&args);
    assert_eq!(code, 0, "{args:?}: exit {code}\n{out}{err}");
    let report: serde_json::Value = serde_json::from_str(&out).unwrap();
    assert_eq!(report["solved"], true, "{out}");
    report["path"].clone()
}

/// Exit 2, no panic, and every `needle` in stderr.
fn refused(args: &[&str], needles: &[&str]) {
    let (code, out, err) = piano(args);
    assert_eq!(code, 2, "{args:?}: exit {code}\n{out}{err}");
    for n in needles {
        assert!(err.contains(n), "{args:?}: no {n:?} in\n{err}");
    }
    assert!(!err.contains("panicked"), "{err}");
}

#[test]
fn ply_robot_se2_needs_the_flag_and_then_plans_as_the_obj_does() {
    let p = GeneratorSpec {
        layout: Layout::Clutter,
        space: OmplSpace::SE2,
        seed: 1,
    }
    .generate();
    let dir = scratch("se2");
    let (obj_cfg, ply_cfg, c) = write_both(&p, &dir);
    let ply = ply_cfg.to_str().unwrap();
    refused(
        &["plan", ply, "--iterations", "10"],
        &[
            ply,
            "reference point",
            "--robot-centre",
            "problem.robot_centre",
        ],
    );
    let flag = format!("--robot-centre={},{}", c.x, c.y);
    assert_eq!(
        planned_path(&ply_cfg, &[&flag]),
        planned_path(&obj_cfg, &[])
    );
    // A z is allowed in SE(2) and ignored, as OMPL.app ignores it.
    let with_z = format!("--robot-centre={},{},{}", c.x, c.y, c.z + 7.0);
    assert_eq!(
        planned_path(&ply_cfg, &[&with_z]),
        planned_path(&obj_cfg, &[])
    );
}

#[test]
fn ply_robot_se3_needs_x_y_z() {
    let p = GeneratorSpec {
        layout: Layout::Clutter,
        space: OmplSpace::SE3,
        seed: 1,
    }
    .generate();
    let dir = scratch("se3");
    let (obj_cfg, ply_cfg, c) = write_both(&p, &dir);
    let ply = ply_cfg.to_str().unwrap();
    refused(
        &["plan", ply, "--iterations", "10"],
        &[ply, "--robot-centre"],
    );
    let two = format!("--robot-centre={},{}", c.x, c.y);
    refused(&["plan", ply, &two], &["--robot-centre", ply, "X,Y,Z"]);
    let three = format!("--robot-centre={},{},{}", c.x, c.y, c.z);
    assert_eq!(
        planned_path(&ply_cfg, &[&three]),
        planned_path(&obj_cfg, &[])
    );
}

#[test]
fn bad_values_and_places_are_refused() {
    let p = GeneratorSpec {
        layout: Layout::Clutter,
        space: OmplSpace::SE2,
        seed: 2,
    }
    .generate();
    let dir = scratch("bad");
    let (obj_cfg, _, _) = write_both(&p, &dir);
    let obj = obj_cfg.to_str().unwrap();
    for bad in ["1", "1,2,3,4", "1,x", "1,inf", ""] {
        let flag = format!("--robot-centre={bad}");
        refused(&["plan", obj, &flag], &["--robot-centre", "X,Y"]);
    }
    let scene = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../fixtures/scenes/narrow_passage.scene.json");
    refused(
        &[
            "plan",
            scene.to_str().unwrap(),
            "--robot-centre=1,2",
            "--iterations",
            "10",
        ],
        &["--robot-centre", "applies only to OMPL.app .cfg"],
    );
}
