//! The `.pomdp` reader's gzip path answers exactly as its plain path: the fixtures,
//! mutated at random (seeded), are read once as text and once gzipped, and both give the
//! same model or the same error. Mutating the compressed bytes themselves (as
//! `readers_never_panic.rs` does) mostly breaks the stream; compressing mutated text
//! sends every case through the decompressor into the model reader. The fuzz target
//! `pomdp_gz` (in `fuzz/`) does the same with libFuzzer's inputs (issue 11).

use piano_uncertainty::pomdp::{ModelOptions, parse_pomdp_bytes};
use proptest::prelude::*;
use proptest::test_runner::RngSeed;
use std::io::Write;

const TIGER: &str = include_str!("../../../fixtures/pomdp/tiger.95.POMDP");
const MINI_HALL: &str = include_str!("../../../fixtures/pomdp/mini-hall2.pomdp");
const FOUR_BY_THREE: &str = include_str!("../../../fixtures/pomdp/4x3.95.POMDP");

fn gzip(bytes: &[u8]) -> Vec<u8> {
    let mut e = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::fast());
    e.write_all(bytes).unwrap();
    e.finish().unwrap()
}

/// What the reader makes of `bytes`: the model's full debug form or the error text.
fn read(bytes: &[u8], repair: bool) -> Result<String, String> {
    let options = ModelOptions {
        repair_rows: repair,
        ..ModelOptions::default()
    };
    parse_pomdp_bytes(bytes, "m.pomdp.gz", &options)
        .map(|m| format!("{m:?}"))
        .map_err(|e| e.to_string())
}

fn same_both_ways(text: &[u8]) {
    let packed = gzip(text);
    assert_ne!(packed.as_slice(), text);
    for repair in [false, true] {
        let plain = read(text, repair);
        let unpacked = read(&packed, repair);
        assert_eq!(plain, unpacked, "repair_rows = {repair}");
        if let Err(e) = &unpacked {
            assert!(e.starts_with("m.pomdp.gz"), "names no file: {e}");
        }
    }
}

/// A model text with a few bytes replaced, inserted or deleted, or a number swapped for
/// one that provokes (huge counts, zero, negative, not a number).
fn mutated(base: &'static str) -> impl Strategy<Value = Vec<u8>> {
    let edit = (any::<prop::sample::Index>(), any::<u8>(), 0u8..4);
    prop::collection::vec(edit, 1..6).prop_map(move |edits| {
        let mut b = base.as_bytes().to_vec();
        for (at, byte, kind) in edits {
            let i = at.index(b.len().max(1)).min(b.len());
            match kind {
                0 if i < b.len() => b[i] = byte,
                1 => b.insert(i, byte),
                2 if i < b.len() => {
                    b.remove(i);
                }
                _ => {
                    let numbers: [&[u8]; 6] = [b"0", b"-1", b"100000", b"1e308", b"nan", b"2"];
                    if let Some(s) = (i..b.len()).find(|&j| b[j].is_ascii_digit()) {
                        let e = (s..b.len())
                            .find(|&j| !b[j].is_ascii_digit())
                            .unwrap_or(b.len());
                        b.splice(s..e, numbers[usize::from(byte) % 6].iter().copied());
                    }
                }
            }
        }
        b
    })
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 150,
        rng_seed: RngSeed::Fixed(11),
        failure_persistence: None,
        ..ProptestConfig::default()
    })]

    #[test]
    fn gzip_and_plain_agree_on_mutated_tiger(text in mutated(TIGER)) {
        same_both_ways(&text);
    }

    #[test]
    fn gzip_and_plain_agree_on_mutated_mini_hall(text in mutated(MINI_HALL)) {
        same_both_ways(&text);
    }

    #[test]
    fn gzip_and_plain_agree_on_mutated_4x3(text in mutated(FOUR_BY_THREE)) {
        same_both_ways(&text);
    }
}

#[test]
fn the_fixtures_read_the_same_gzipped() {
    for text in [TIGER, MINI_HALL, FOUR_BY_THREE] {
        let first = text.lines().next().unwrap_or_default();
        read(text.as_bytes(), true).unwrap_or_else(|e| panic!("{first}: {e}"));
        same_both_ways(text.as_bytes());
    }
}
