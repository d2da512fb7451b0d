//! The three readers (`.pomdp`, MDP JSON, SARSOP `.policy`) never panic and never
//! allocate far beyond their input on random and mutated inputs (issue 11), plus the
//! explicit regression cases.
//!
//! Memory is bounded from outside: the test re-runs itself in a child process whose
//! address space `ulimit -v` caps at [`ADDRESS_SPACE_KIB`] (2 GiB), where an allocation
//! of the sizes these inputs once asked for (24 GB) aborts the child and fails the test.
//! (The workspace forbids `unsafe`, so a counting allocator is not an option.) Where no
//! POSIX shell exists the cases run in-process, checking only "never panics".

use piano_uncertainty::mdp::parse_mdp_bytes;
use piano_uncertainty::pomdp::{AlphaPolicy, MAX_TEXT_BYTES, ModelOptions, parse_pomdp_bytes};
use proptest::prelude::*;
use proptest::test_runner::{Config, TestRunner};

/// The child's address-space limit, in KiB.
const ADDRESS_SPACE_KIB: u64 = 2 << 20;

fn fixture(path: &str) -> Vec<u8> {
    std::fs::read(format!(
        "{}/../../fixtures/{path}",
        env!("CARGO_MANIFEST_DIR")
    ))
    .unwrap()
}

fn pomdp(bytes: &[u8]) {
    for repair in [false, true] {
        let options = ModelOptions {
            repair_rows: repair,
            ..ModelOptions::default()
        };
        let _ = parse_pomdp_bytes(bytes, "fuzz.pomdp", &options);
    }
}

fn mdp(bytes: &[u8]) {
    let _ = parse_mdp_bytes(bytes, "fuzz.mdp.json");
}

fn policy(bytes: &[u8]) {
    if let Ok(text) = std::str::from_utf8(bytes) {
        let _ = AlphaPolicy::from_xml(text, "fuzz.policy");
    }
}

/// Bytes that make the readers' tokens: keywords, numbers (huge ones too), separators.
fn token_soup() -> impl Strategy<Value = Vec<u8>> {
    let tokens = prop::sample::select(vec![
        "discount:",
        "0.95",
        "values:",
        "reward",
        "cost",
        "states:",
        "actions:",
        "observations:",
        "start:",
        "start include:",
        "uniform",
        "identity",
        "T:",
        "O:",
        "R:",
        "*",
        ":",
        "0",
        "1",
        "2",
        "100000",
        "4294967295",
        "1e308",
        "-1",
        "0.5",
        "a",
        "b",
        "\n",
        " ",
        "#c\n",
        "{",
        "}",
        "[",
        "]",
        "\"states\":",
        "\"discount\":",
        "\"transitions\":",
        "<AlphaVector vectorLength=\"100000000\" numVectors=\"9\">",
        "<Vector action=\"0\" obsValue=\"0\">",
        "</Vector>",
        "<SparseVector action=\"0\">",
        "<Entry>",
        "</Entry>",
        "</SparseVector>",
        "</AlphaVector>",
        "é",
        "\u{0}",
    ]);
    prop::collection::vec(tokens, 0..80).prop_map(|t| t.join(" ").into_bytes())
}

/// A fixture with a few bytes replaced, inserted or cut.
fn mutated(base: Vec<u8>) -> impl Strategy<Value = Vec<u8>> {
    let n = base.len();
    prop::collection::vec((0..n.max(1), any::<u8>(), 0u8..3), 1..8).prop_map(move |edits| {
        let mut b = base.clone();
        for (at, byte, kind) in edits {
            let at = at.min(b.len());
            match kind {
                0 if at < b.len() => b[at] = byte,
                1 => b.insert(at, byte),
                _ => b.truncate(at.max(1)),
            }
        }
        b
    })
}

fn run(strategy: impl Strategy<Value = Vec<u8>>, reader: fn(&[u8]), cases: u32) {
    // A fixed seed: the same inputs on every run.
    let config = Config {
        cases,
        failure_persistence: None,
        rng_algorithm: proptest::test_runner::RngAlgorithm::ChaCha,
        ..Config::default()
    };
    let mut runner = TestRunner::new_with_rng(
        config,
        proptest::test_runner::TestRng::from_seed(
            proptest::test_runner::RngAlgorithm::ChaCha,
            &[7; 32],
        ),
    );
    runner
        .run(&strategy, |bytes| {
            reader(&bytes);
            Ok(())
        })
        .unwrap();
}

/// A named input and the reader it goes to.
type Case<'a> = (&'a str, fn(&[u8]), &'a [u8]);

/// Inputs that once used gigabytes or panicked.
fn regressions() {
    let bomb = gzip_spaces(MAX_TEXT_BYTES + (44 << 20));
    let cases: &[Case] = &[
        // 120 bytes that asked for |S|² = 10¹⁰ transition entries (24 GB).
        (
            "uniform T over 100000 states",
            pomdp,
            b"discount: 0.95\nvalues: reward\nstates: 100000\nactions: 1\nobservations: 1\nT: * uniform\nO: * uniform\nR: * : * : * : * 1\n",
        ),
        ("a wildcard row over 100000 states", pomdp, b"discount: 0.9 states: 100000 actions: 2 observations: 1 T: * : * : * 0.5"),
        ("a declared matrix far beyond the text", pomdp, b"discount: 0.9 states: 1000000 actions: 1 observations: 1 T: 0 0.5"),
        ("a count beyond u32", pomdp, b"discount: 0.9 states: 99999999999999999999 actions: 1"),
        ("rows beyond the limit", pomdp, b"discount: 0.9 states: 1000000 actions: 60000 observations: 1 T: 0 : 0 : 0 1"),
        ("a sparse vector of 10^8 entries", policy, b"<AlphaVector vectorLength=\"100000000\" numVectors=\"1\"><SparseVector action=\"0\" obsValue=\"0\"></SparseVector></AlphaVector>"),
        ("many long sparse vectors", policy, b"<AlphaVector vectorLength=\"40000000\" numVectors=\"3\"><SparseVector action=\"0\"/><SparseVector action=\"0\"/><SparseVector action=\"0\"/></AlphaVector>"),
        ("a dense vector of 10^18 values", policy, b"<AlphaVector vectorLength=\"1000000000000000000\" numVectors=\"1\"><Vector action=\"0\">1 2</Vector></AlphaVector>"),
        ("JSON with many states and actions", mdp, &json_states_actions(3000, 3000)),
        // 300 KB of gzip that unpack to 300 MiB of spaces, beyond MAX_TEXT_BYTES.
        ("a gzip bomb", pomdp, &bomb),
    ];
    for (what, reader, bytes) in cases {
        eprintln!("regression: {what}");
        reader(bytes);
    }
    // And they are refused with a reason, not accepted.
    let e = parse_pomdp_bytes(cases[0].2, "u.pomdp", &ModelOptions::default())
        .unwrap_err()
        .to_string();
    assert!(e.contains("u.pomdp:6:6") && e.contains("limit"), "{e}");
    let e = AlphaPolicy::from_xml(std::str::from_utf8(cases[5].2).unwrap(), "p")
        .unwrap_err()
        .to_string();
    assert!(e.contains("limit of 67108864 values"), "{e}");
    let e = parse_pomdp_bytes(&bomb, "b.pomdp.gz", &ModelOptions::default())
        .unwrap_err()
        .to_string();
    assert!(
        e.contains("b.pomdp.gz") && e.contains("unpacks to more than"),
        "{e}"
    );
}

fn json_states_actions(ns: usize, na: usize) -> Vec<u8> {
    let names = |p: &str, n: usize| {
        (0..n)
            .map(|i| format!("\"{p}{i}\""))
            .collect::<Vec<_>>()
            .join(",")
    };
    format!(
        "{{\"discount\": 0.9, \"states\": [{}], \"actions\": [{}], \"transitions\": []}}",
        names("s", ns),
        names("a", na)
    )
    .into_bytes()
}

fn gzip_spaces(n: usize) -> Vec<u8> {
    use std::io::Write;
    let mut e = flate2::write::GzEncoder::new(Vec::new(), flate2::Compression::fast());
    let chunk = vec![b' '; 1 << 20];
    for _ in 0..n.div_ceil(chunk.len()) {
        e.write_all(&chunk).unwrap();
    }
    e.finish().unwrap()
}

#[test]
fn readers_never_panic_and_stay_within_bounded_memory() {
    const CHILD: &str = "PIANO_READERS_CHILD";
    if std::env::var_os(CHILD).is_none() && std::path::Path::new("/bin/sh").exists() {
        let me = std::env::current_exe().unwrap();
        let status = std::process::Command::new("/bin/sh")
            .arg("-c")
            .arg(format!(
                "ulimit -v {ADDRESS_SPACE_KIB} && exec \"$0\" --exact readers_never_panic_and_stay_within_bounded_memory --test-threads 1"
            ))
            .arg(me)
            .env(CHILD, "1")
            .status()
            .unwrap();
        assert!(
            status.success(),
            "the readers panicked or ran out of a {ADDRESS_SPACE_KIB} KiB address space: {status}"
        );
        return;
    }
    all_cases();
}

fn all_cases() {
    regressions();
    run(token_soup(), pomdp, 400);
    run(token_soup(), mdp, 200);
    run(token_soup(), policy, 200);
    run(mutated(fixture("pomdp/tiger.95.POMDP")), pomdp, 300);
    run(mutated(fixture("pomdp/paint.95.POMDP")), pomdp, 200);
    run(mutated(fixture("pomdp/tiger.95.POMDP.gz")), pomdp, 100);
    run(
        mutated(fixture("mdp/russell_norvig_4x3.mdp.json")),
        mdp,
        300,
    );
    let tiger_policy = {
        let p = AlphaPolicy::new(vec![
            piano_uncertainty::pomdp::AlphaVector {
                action: 0,
                values: vec![1.5, -2.0],
            },
            piano_uncertainty::pomdp::AlphaVector {
                action: 2,
                values: vec![0.0, 0.0],
            },
        ]);
        p.to_xml("tiger").into_bytes()
    };
    run(mutated(tiger_policy), policy, 300);
}
