//! The TAMP scene reader never panics on random bytes or on the fixture scenes mutated at
//! random, and binding a scene that reads to the blocked domain never panics either; bad
//! input is refused with a message naming the file. The fuzz target `tamp_scene` calls
//! the same entry points (`Scene::parse`, `Problem::parse`).

use piano_tamp::{Problem, Scene};
use proptest::prelude::*;

const DOMAIN: &str = include_str!("../../../fixtures/tamp/blocked/domain.pddl");
const PROBLEM: &str = include_str!("../../../fixtures/tamp/blocked/blocked-2.pddl");
const SCENES: [&str; 2] = [
    include_str!("../../../fixtures/tamp/blocked/blocked-2.tamp.json"),
    include_str!("../../../fixtures/tamp/blocked/lidded-2.tamp.json"),
];

/// Applies byte edits (position modulo the length, new byte) to `text`, keeping UTF-8.
fn mutate(text: &str, edits: &[(usize, u8)]) -> String {
    let mut bytes = text.as_bytes().to_vec();
    for &(at, b) in edits {
        if bytes.is_empty() {
            break;
        }
        let i = at % bytes.len();
        match b % 4 {
            0 => bytes[i] = b"0123456789-.e,[]{}\" :"[usize::from(b / 4) % 21],
            1 => {
                bytes.remove(i);
            }
            2 => bytes.insert(i, b"9e9-0.,]"[usize::from(b / 4) % 8]),
            _ => bytes.truncate(i),
        }
    }
    String::from_utf8_lossy(&bytes).into_owned()
}

fn exercise(text: &str) {
    match Scene::parse(text, "mut.tamp.json") {
        Ok(scene) => {
            for b in scene.blocks.values() {
                assert!(b.size.iter().all(|s| s.is_finite() && *s > 0.0));
            }
            if let Err(e) = Problem::parse(
                DOMAIN,
                "domain.pddl",
                PROBLEM,
                "blocked-2.pddl",
                text,
                "mut.tamp.json",
            ) {
                let m = e.to_string();
                assert!(m.contains("mut.tamp.json") || m.contains(".pddl"), "{m}");
            }
        }
        Err(e) => assert!(e.to_string().contains("mut.tamp.json"), "{e}"),
    }
}

#[test]
fn the_fixture_scenes_bind() {
    for s in SCENES {
        Scene::parse(s, "fixture.tamp.json").unwrap();
    }
    Problem::parse(
        DOMAIN,
        "domain.pddl",
        PROBLEM,
        "blocked-2.pddl",
        SCENES[0],
        "blocked-2.tamp.json",
    )
    .unwrap();
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    #[test]
    fn mutated_scenes_never_panic(
        which in 0usize..2,
        edits in prop::collection::vec((any::<usize>(), any::<u8>()), 1..8),
    ) {
        exercise(&mutate(SCENES[which], &edits));
    }

    #[test]
    fn random_text_never_panics(text in "\\PC{0,200}") {
        exercise(&text);
    }
}
