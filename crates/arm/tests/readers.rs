//! The arm readers — URDF (kinematics and spheres), SRDF (disabled pairs) and the
//! MotionBenchMaker problem JSON — never panic and never build more than the input
//! justifies, on random bytes and on the fixtures mutated at random (seeded, so a
//! failure repeats). Each error names the file it is about. The fuzz targets
//! `arm_urdf`, `arm_srdf` and `mbm_problems` (in `fuzz/`) call the same entry points.

use piano_arm::urdf::DisabledPairs;
use piano_arm::{ArmModel, ProblemSet};
use proptest::prelude::*;
use proptest::test_runner::RngSeed;

const TREE: &str = include_str!("../../../fixtures/arm/robots/tree.urdf");
const UR5: &str = include_str!("../../../fixtures/arm/robots/ur5_dh.urdf");
const PANDA: &str = include_str!("../../../fixtures/arm/panda/panda_spherized.urdf");
const SRDF: &str = include_str!("../../../fixtures/arm/panda/panda.srdf");
const BOX: &str = include_str!("../../../fixtures/arm/panda/box.json");

/// One random change to a text.
#[derive(Clone, Debug)]
enum Edit {
    Set(usize, u8),
    Insert(usize, u8),
    Delete(usize),
    DupLine(usize),
    DropLine(usize),
    Number(usize, &'static str),
}

/// Numbers that provoke readers: zero, signs, huge, overflowing, not-a-number.
const NUMBERS: [&str; 10] = [
    "0",
    "-1",
    "1e308",
    "-1e308",
    "1e309",
    "NaN",
    "inf",
    "18446744073709551616",
    "4000000000",
    "0.5",
];

fn edit(specials: &'static [u8]) -> impl Strategy<Value = Edit> {
    let pos = any::<prop::sample::Index>();
    prop_oneof![
        (pos.clone(), any::<u8>()).prop_map(|(i, b)| Edit::Set(i.index(usize::MAX), b)),
        (pos.clone(), prop::sample::select(specials.to_vec()))
            .prop_map(|(i, b)| Edit::Insert(i.index(usize::MAX), b)),
        pos.clone().prop_map(|i| Edit::Delete(i.index(usize::MAX))),
        pos.clone().prop_map(|i| Edit::DupLine(i.index(usize::MAX))),
        pos.clone()
            .prop_map(|i| Edit::DropLine(i.index(usize::MAX))),
        (pos, prop::sample::select(NUMBERS.to_vec()))
            .prop_map(|(i, n)| Edit::Number(i.index(usize::MAX), n)),
    ]
}

/// `text` with `edits` applied, as (possibly invalid UTF-8) bytes.
fn mutate(text: &str, edits: &[Edit]) -> Vec<u8> {
    let mut b = text.as_bytes().to_vec();
    for e in edits {
        let at = |i: usize, len: usize| if len == 0 { 0 } else { i % len };
        match *e {
            Edit::Set(i, v) if !b.is_empty() => {
                let i = at(i, b.len());
                b[i] = v;
            }
            Edit::Insert(i, v) => {
                let i = at(i, b.len() + 1);
                b.insert(i, v);
            }
            Edit::Delete(i) if !b.is_empty() => {
                let i = at(i, b.len());
                b.remove(i);
            }
            Edit::DupLine(i) | Edit::DropLine(i) => {
                let mut lines: Vec<Vec<u8>> =
                    b.split(|&c| c == b'\n').map(<[u8]>::to_vec).collect();
                let k = at(i, lines.len());
                if matches!(e, Edit::DupLine(_)) {
                    let l = lines[k].clone();
                    lines.insert(k, l);
                } else {
                    lines.remove(k);
                }
                b = lines.join(&b'\n');
            }
            Edit::Number(i, n) => {
                // Replace the number (digits, sign, point) at or after position i.
                let num = |c: u8| c.is_ascii_digit() || c == b'.' || c == b'-';
                let start = (at(i, b.len().max(1))..b.len()).find(|&j| b[j].is_ascii_digit());
                if let Some(s) = start {
                    let s = (0..s).rev().take_while(|&j| num(b[j])).last().unwrap_or(s);
                    let end = (s..b.len()).find(|&j| !num(b[j])).unwrap_or(b.len());
                    b.splice(s..end, n.bytes());
                }
            }
            _ => {}
        }
    }
    b
}

/// The error's text names the file and stays readable.
fn check_message(message: &str, file: &str) {
    assert!(message.starts_with(file), "does not name {file}: {message}");
    assert!(!message.contains(":?"), "unknown location: {message}");
}

/// Builds the arm from a URDF (as kinematics and spheres) and an optional SRDF; an
/// accepted model has no more links, spheres or joints than the text has bytes, limits
/// that are ordered, and forward kinematics that answers for a configuration within them.
fn exercise_arm(urdf: &[u8], srdf: Option<&[u8]>) {
    let Ok(urdf) = std::str::from_utf8(urdf) else {
        return;
    };
    let srdf = match srdf.map(std::str::from_utf8) {
        Some(Ok(s)) => Some((s, "r.srdf")),
        Some(Err(_)) => return,
        None => None,
    };
    match ArmModel::from_texts((urdf, "r.urdf"), (urdf, "r.urdf"), srdf) {
        Ok(model) => {
            assert!(model.links().len() <= urdf.len());
            assert!(model.spheres().len() <= urdf.len());
            assert!(model.dof() <= urdf.len());
            assert_eq!(model.lower().len(), model.dof());
            let n = model.sphere_links().len();
            assert!(model.self_pairs().len() <= n * n);
            for (&lo, &hi) in model.lower().iter().zip(model.upper()) {
                assert!(lo <= hi, "limits {lo} > {hi}");
            }
            let q: Vec<f64> = model
                .lower()
                .iter()
                .zip(model.upper())
                .map(|(&lo, &hi)| lo / 2.0 + hi / 2.0)
                .collect();
            assert_eq!(model.link_poses(&q).len(), model.links().len());
            assert_eq!(model.sphere_centers(&q).len(), model.spheres().len());
        }
        Err(e) => {
            let m = e.to_string();
            assert!(
                m.starts_with("r.urdf") || m.starts_with("r.srdf"),
                "names no file: {m}"
            );
            assert!(!m.contains(":?"), "unknown location: {m}");
        }
    }
}

/// The SRDF alone: at most one pair per element.
fn exercise_srdf(bytes: &[u8]) {
    let Ok(text) = std::str::from_utf8(bytes) else {
        return;
    };
    match DisabledPairs::from_srdf(text, "r.srdf") {
        Ok(pairs) => assert!(pairs.pairs.len() <= text.matches("<disable_collisions").count()),
        Err(e) => check_message(&e.to_string(), "r.srdf"),
    }
}

/// A problem set: every accepted problem has joint vectors of the declared length.
fn exercise_mbm(bytes: &[u8]) {
    let Ok(text) = std::str::from_utf8(bytes) else {
        return;
    };
    match ProblemSet::parse(text, "p.json") {
        Ok(set) => {
            let n = set.joint_names.len();
            assert!(n >= 1 && set.problems.len() <= text.len());
            for p in &set.problems {
                assert_eq!(p.start.len(), n);
                assert!(!p.goals.is_empty() && p.goals.iter().all(|g| g.len() == n));
            }
        }
        Err(e) => check_message(&e.to_string(), "p.json"),
    }
}

const XML_SPECIALS: &[u8] = b"<>/=\"' \n-.0e";
const JSON_SPECIALS: &[u8] = b"{}[],:\" \n-.0e";

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 300,
        rng_seed: RngSeed::Fixed(11),
        ..ProptestConfig::default()
    })]

    #[test]
    fn arm_readers_survive_random_bytes(bytes in prop::collection::vec(any::<u8>(), 0..300)) {
        exercise_arm(&bytes, None);
        exercise_srdf(&bytes);
        exercise_mbm(&bytes);
    }

    #[test]
    fn urdf_reader_survives_mutated_fixtures(
        which in 0usize..3,
        edits in prop::collection::vec(edit(XML_SPECIALS), 1..6),
    ) {
        let base = [TREE, UR5, PANDA][which];
        exercise_arm(&mutate(base, &edits), None);
    }

    #[test]
    fn srdf_reader_survives_mutated_fixtures(
        edits in prop::collection::vec(edit(XML_SPECIALS), 1..6),
    ) {
        let srdf = mutate(SRDF, &edits);
        exercise_srdf(&srdf);
        exercise_arm(PANDA.as_bytes(), Some(&srdf));
    }

    #[test]
    fn mbm_reader_survives_mutated_fixtures(
        edits in prop::collection::vec(edit(JSON_SPECIALS), 1..6),
    ) {
        exercise_mbm(&mutate(BOX, &edits));
    }
}

#[test]
fn the_unmutated_fixtures_load() {
    for urdf in [TREE, UR5, PANDA] {
        ArmModel::from_texts((urdf, "r.urdf"), (urdf, "r.urdf"), None).unwrap();
    }
    ArmModel::from_texts((PANDA, "r.urdf"), (PANDA, "r.urdf"), Some((SRDF, "r.srdf"))).unwrap();
    assert!(
        !DisabledPairs::from_srdf(SRDF, "r.srdf")
            .unwrap()
            .pairs
            .is_empty()
    );
    assert!(
        !ProblemSet::parse(BOX, "p.json")
            .unwrap()
            .problems
            .is_empty()
    );
}

#[test]
fn single_edits_break_some_inputs_and_the_errors_name_the_place() {
    // The mutations reach the readers' checks, not only the XML/JSON layer: a joint
    // limit turned to NaN and a start vector cut short are refused, naming a line or
    // the field.
    let nan_limit = UR5.replacen("upper=\"", "upper=\"NaN", 1);
    let e = ArmModel::from_texts((&nan_limit, "r.urdf"), (&nan_limit, "r.urdf"), None)
        .err()
        .map(|e| e.to_string());
    assert!(
        e.as_deref().is_some_and(|m| m.starts_with("r.urdf:")),
        "{e:?}"
    );
    let set: serde_json::Value = serde_json::from_str(BOX).unwrap();
    let mut short = set.clone();
    short["problems"][0]["start"].as_array_mut().unwrap().pop();
    let e = ProblemSet::parse(&short.to_string(), "p.json")
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with("p.json") && e.contains("problems[0].start"),
        "{e}"
    );
}
