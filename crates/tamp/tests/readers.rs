//! The TAMP scene reader never panics on random bytes or on the fixture scenes mutated at
//! random, and binding a scene that reads to the blocked domain never panics either; bad
//! input is refused with a message naming the file. The fuzz target `tamp_scene` calls
//! the same entry points (`Scene::parse`, `Problem::parse`).

use piano_tamp::{Problem, Scene};
use piano_testkit::mutate::{byte_edits, mutate_text};
use proptest::prelude::*;

const DOMAIN: &str = include_str!("../../../fixtures/tamp/blocked/domain.pddl");
const PROBLEM: &str = include_str!("../../../fixtures/tamp/blocked/blocked-2.pddl");
const SCENES: [&str; 2] = [
    include_str!("../../../fixtures/tamp/blocked/blocked-2.tamp.json"),
    include_str!("../../../fixtures/tamp/blocked/lidded-2.tamp.json"),
];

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
        edits in byte_edits(),
    ) {
        exercise(&mutate_text(SCENES[which], &edits));
    }

    #[test]
    fn random_text_never_panics(text in "\\PC{0,200}") {
        exercise(&text);
    }
}
