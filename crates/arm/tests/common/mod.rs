//! Paths and loaders shared by the tests.
#![allow(dead_code)]

use piano_arm::{ArmModel, DisabledPairs, Robot, SphereModel};
use std::path::PathBuf;

/// `fixtures/arm/…` in the repository.
pub fn fixture(rel: &str) -> PathBuf {
    PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures/arm")).join(rel)
}

/// The MBM Panda data: `$PIANO_MBM_DIR` or `../shared/benchmarks/mbm` next to the
/// workspace. Panics (failing the test) when it is missing.
pub fn mbm_dir() -> PathBuf {
    let dir = std::env::var_os("PIANO_MBM_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| {
            PathBuf::from(concat!(
                env!("CARGO_MANIFEST_DIR"),
                "/../../../shared/benchmarks/mbm"
            ))
        });
    assert!(
        dir.join("panda/raw/panda_spherized.urdf").is_file(),
        "MBM data not found at {} (set PIANO_MBM_DIR)",
        dir.display()
    );
    dir
}

/// The Panda from the small fixture copy of the spherised URDF and SRDF.
pub fn fixture_panda() -> ArmModel {
    let urdf = fixture("panda/panda_spherized.urdf");
    ArmModel::from_files(&urdf, &urdf, Some(&fixture("panda/panda.srdf"))).unwrap()
}

/// The Panda from the MBM data's `raw/` files, as a user would load it: kinematics from
/// `panda.urdf`, spheres from `panda_spherized.urdf`, disabled pairs from `panda.srdf`.
pub fn mbm_panda() -> ArmModel {
    let raw = mbm_dir().join("panda/raw");
    let robot = Robot::from_urdf_file(&raw.join("panda.urdf")).unwrap();
    let spheres = SphereModel::from_urdf_file(&raw.join("panda_spherized.urdf")).unwrap();
    let srdf = DisabledPairs::from_srdf_file(&raw.join("panda.srdf")).unwrap();
    ArmModel::new(&robot, &spheres, Some(&srdf)).unwrap()
}

/// Reads a JSON file.
pub fn json(path: &std::path::Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap()
}

/// A JSON array of numbers as a vector.
pub fn floats(v: &serde_json::Value) -> Vec<f64> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect()
}
