//! The learning readers never panic on random bytes or on the fixtures mutated at random,
//! and what they accept is usable: a database's retrievals run on planar test problems, a
//! family's problems become tasks. Bad input is refused with a message naming the file.
//! The fuzz targets `learn_db` and `learn_family` call the same entry points
//! (`ExperienceDb::parse`, `plane::PlaneFamily::parse`).

use piano_learn::ExperienceDb;
use piano_learn::plane::{PlaneFamily, task};
use piano_learn::sampler::{experience_centres, local_centres};
use piano_testkit::mutate::{byte_edits, mutate_text};
use proptest::prelude::*;

const DB: &str = include_str!("../../../fixtures/learn/three_passages.db.json");
const FAMILY: &str = include_str!("../../../fixtures/learn/passages_test.json");

fn exercise_db(text: &str) {
    match ExperienceDb::parse(text, "mut.db.json") {
        Ok(db) if db.dof == 2 => {
            let family = PlaneFamily::parse(FAMILY, "passages_test.json").unwrap();
            for p in family.problems.iter().take(2) {
                let t = task(p, &family.family);
                let local = local_centres::<2>(&db, &t.workspace);
                assert!(local.len() <= db.critical_count());
                let (centres, _) = experience_centres::<2>(&db, &t.start, &t.goals, &t.workspace);
                assert!(centres.iter().flatten().all(|x| x.is_finite()));
            }
        }
        Ok(_) => {}
        Err(e) => assert!(e.to_string().contains("mut.db.json"), "{e}"),
    }
}

fn exercise_family(text: &str) {
    match PlaneFamily::parse(text, "mut.json") {
        Ok(f) => {
            for p in &f.problems {
                let t = task(p, &f.family);
                assert!(t.start.iter().all(|x| (0.0..=1.0).contains(x)));
            }
        }
        Err(e) => assert!(e.to_string().contains("mut.json"), "{e}"),
    }
}

#[test]
fn the_fixtures_read() {
    let db = ExperienceDb::parse(DB, "three_passages.db.json").unwrap();
    assert_eq!((db.dof, db.entries.len()), (2, 3));
    exercise_db(DB);
    exercise_family(FAMILY);
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    #[test]
    fn mutated_databases_never_panic(edits in byte_edits()) {
        exercise_db(&mutate_text(DB, &edits));
    }

    #[test]
    fn mutated_families_never_panic(edits in byte_edits()) {
        exercise_family(&mutate_text(FAMILY, &edits));
    }

    #[test]
    fn random_text_never_panics(text in "\\PC{0,200}") {
        exercise_db(&text);
        exercise_family(&text);
    }
}
