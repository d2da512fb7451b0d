//! The Moving AI `.map` and `.map.scen` readers never panic and never allocate more than
//! the input justifies: random bytes, mutated fixture files, and the named regression
//! cases of issue 11. The fuzz entry points are `Grid::parse_movingai_bytes` and
//! `grid::parse_scenarios_bytes` (and the `&str` forms `Grid::parse_movingai`,
//! `grid::parse_scenarios`).

use piano_search::SearchError;
use piano_search::grid::{Grid, MAX_CELLS, parse_scenarios, parse_scenarios_bytes};
use proptest::prelude::*;
use proptest::test_runner::RngSeed;
use std::path::Path;
use std::time::Instant;

const MAP: &str = include_str!("../../../fixtures/movingai/arena.map");
const SCEN: &str = include_str!("../../../fixtures/movingai/arena.map.scen");

fn name() -> &'static Path {
    Path::new("fuzz.map")
}

/// A parsed grid is no larger than its text (one character per cell).
fn exercise_map(bytes: &[u8]) {
    match Grid::parse_movingai_bytes(bytes, name()) {
        Ok(g) => {
            assert!(g.width() >= 1 && g.height() >= 1);
            assert!(g.width() * g.height() <= bytes.len());
        }
        Err(e) => check_message(&e),
    }
}

fn exercise_scen(bytes: &[u8]) {
    match parse_scenarios_bytes(bytes, name()) {
        Ok(s) => {
            assert!(s.len() <= bytes.len());
            for sc in &s {
                assert!(sc.start.0 < sc.map_width && sc.goal.1 < sc.map_height);
                assert!(sc.optimal.is_finite() && sc.optimal >= 0.0);
            }
        }
        Err(e) => check_message(&e),
    }
}

/// Every error names the file and a real line, and stays short.
fn check_message(e: &SearchError) {
    let m = e.to_string();
    assert!(m.starts_with("fuzz.map:"), "{m}");
    if let SearchError::Parse { line, .. } = e {
        assert!(*line >= 1, "{m}");
    }
    assert!(m.chars().count() < 400, "{} characters: {m:.200}", m.len());
}

/// One edit of a mutation: replace, insert or delete a byte, duplicate or drop a line,
/// or replace a number with an extreme one.
#[derive(Clone, Debug)]
enum Edit {
    Set(usize, u8),
    Insert(usize, u8),
    Delete(usize),
    DupLine(usize),
    DropLine(usize),
    Number(usize, &'static str),
}

const NUMBERS: [&str; 9] = [
    "0",
    "1",
    "100000",
    "18446744073709551615",
    "18446744073709551616",
    "-1",
    "1e308",
    "NaN",
    "67108865",
];

fn edit() -> impl Strategy<Value = Edit> {
    let pos = any::<prop::sample::Index>();
    prop_oneof![
        (pos.clone(), any::<u8>()).prop_map(|(i, b)| Edit::Set(i.index(usize::MAX), b)),
        (
            pos.clone(),
            prop::sample::select(b".@TGSOW\n\r\t 9".to_vec())
        )
            .prop_map(|(i, b)| Edit::Insert(i.index(usize::MAX), b)),
        pos.clone().prop_map(|i| Edit::Delete(i.index(usize::MAX))),
        pos.clone().prop_map(|i| Edit::DupLine(i.index(usize::MAX))),
        pos.clone()
            .prop_map(|i| Edit::DropLine(i.index(usize::MAX))),
        (pos, prop::sample::select(NUMBERS.to_vec()))
            .prop_map(|(i, n)| Edit::Number(i.index(usize::MAX), n)),
    ]
}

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
                // Replace the run of digits at or after position i.
                let start = (at(i, b.len().max(1))..b.len()).find(|&j| b[j].is_ascii_digit());
                if let Some(s) = start {
                    let end = (s..b.len())
                        .find(|&j| !b[j].is_ascii_digit())
                        .unwrap_or(b.len());
                    b.splice(s..end, n.bytes());
                }
            }
            _ => {}
        }
    }
    b
}

proptest! {
    #![proptest_config(ProptestConfig {
        cases: 400,
        rng_seed: RngSeed::Fixed(11),
        ..ProptestConfig::default()
    })]

    #[test]
    fn map_reader_survives_random_bytes(bytes in prop::collection::vec(any::<u8>(), 0..300)) {
        exercise_map(&bytes);
    }

    #[test]
    fn scen_reader_survives_random_bytes(bytes in prop::collection::vec(any::<u8>(), 0..300)) {
        exercise_scen(&bytes);
    }

    #[test]
    fn map_reader_survives_random_headers(
        h in prop::sample::select(NUMBERS.to_vec()),
        w in prop::sample::select(NUMBERS.to_vec()),
        body in "[.@T\n]{0,80}",
    ) {
        let text = format!("type octile\nheight {h}\nwidth {w}\nmap\n{body}");
        exercise_map(text.as_bytes());
    }

    #[test]
    fn map_reader_survives_mutated_fixtures(edits in prop::collection::vec(edit(), 1..6)) {
        exercise_map(&mutate(MAP, &edits));
    }

    #[test]
    fn scen_reader_survives_mutated_fixtures(edits in prop::collection::vec(edit(), 1..6)) {
        exercise_scen(&mutate(SCEN, &edits));
    }
}

fn map_error(text: &str) -> String {
    let e = Grid::parse_movingai(text, name()).unwrap_err();
    check_message(&e);
    e.to_string()
}

fn scen_error(text: &str) -> String {
    let e = parse_scenarios(text, name()).unwrap_err();
    check_message(&e);
    e.to_string()
}

#[test]
fn huge_declared_map_is_rejected_before_allocating() {
    // Issue 11: a 50-byte file declaring 100000 x 100000 took 10 GB and never answered.
    let t0 = Instant::now();
    let m = map_error("type octile\nheight 100000\nwidth 100000\nmap\n..\n");
    assert!(
        m.contains("more than 67108864 cells") && m.contains(":3:"),
        "{m}"
    );
    let m = map_error("type octile\nheight 8000\nwidth 8000\nmap\n..\n");
    assert!(
        m.contains("only 42 bytes") && m.contains("8000 x 8000"),
        "{m}"
    );
    let m = map_error("type octile\nheight 18446744073709551615\nwidth 2\nmap\n");
    assert!(m.contains("height") && m.contains("1 to 67108864"), "{m}");
    assert!(t0.elapsed().as_secs() < 5);
    assert_eq!(MAX_CELLS, 67_108_864);
}

#[test]
fn zero_by_zero_map_is_rejected() {
    let m = map_error("type octile\nheight 0\nwidth 0\nmap\n");
    assert!(
        m.contains("fuzz.map:2: height \"0\" is not a whole number from 1"),
        "{m}"
    );
    let m = scen_error("version 1\n0\tm.map\t0\t0\t0\t0\t0\t0\t0\n");
    assert!(m.contains("fuzz.map:2:") && m.contains("at least 1"), "{m}");
}

#[test]
fn long_tokens_are_cut_in_messages() {
    let token = "9".repeat(100_000);
    let m = map_error(&format!("type octile\nheight {token}\nwidth 3\nmap\n"));
    assert!(m.contains('…') && m.len() < 200, "{m:.300}");
    let m = scen_error(&format!("version 1\n0 m.map 3 3 {token} 0 0 0 1\n"));
    assert!(
        m.contains('…') && m.contains("field 5 (start x)"),
        "{m:.300}"
    );
    let m = map_error(&format!("type {token}\n"));
    assert!(m.contains('…'), "{m:.300}");
}

#[test]
fn scen_numbers_are_checked_and_printed_readably() {
    let m = scen_error("version 1\n0 m.map 3 3 0 0 1 1 1e308\n");
    assert!(m.contains("1e308") && m.len() < 200, "{m}");
    let m = scen_error("version 1\n0 m.map 3 3 0 0 3 1 1\n");
    assert!(m.contains("goal (3, 1) is outside the 3 x 3 map"), "{m}");
    let m = scen_error("version 1\n0 m.map 100000 100000 0 0 1 1 1\n");
    assert!(m.contains("67108864"), "{m}");
}

#[test]
fn truncated_map_names_a_real_line() {
    let m = map_error("type octile\nheight 3\nwidth 2\nmap\n..\n");
    assert!(
        m.contains("fuzz.map:5: the map has 1 rows, the header says height 3"),
        "{m}"
    );
    let m = map_error("type octile\n");
    assert!(
        m.contains("fuzz.map:1: the file ends before the `height` line"),
        "{m}"
    );
    let e = Grid::parse_movingai_bytes(b"type octile\nheight 1\nwidth 1\nmap\n\xff\n", name())
        .unwrap_err()
        .to_string();
    assert!(e.contains("fuzz.map:5: the text is not UTF-8"), "{e}");
}

#[cfg(unix)]
#[test]
fn endless_input_is_refused_at_the_byte_cap() {
    let e = Grid::load_movingai(Path::new("/dev/zero"))
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with("/dev/zero: larger than 268435456 bytes"),
        "{e}"
    );
    let e = piano_search::grid::load_scenarios(Path::new("/dev/zero")).unwrap_err();
    assert!(e.to_string().contains("256 MiB"), "{e}");
}
