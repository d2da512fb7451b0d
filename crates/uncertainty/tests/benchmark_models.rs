//! Reads every model of the shared benchmark set, `../shared/benchmarks/pomdp` next to
//! the workspace (or the folder `PIANO_POMDP_DATA` names). Ignored by default; it fails
//! when the data is missing.

use piano_uncertainty::pomdp::{ModelOptions, read_pomdp_file};
use std::path::PathBuf;

fn data() -> PathBuf {
    let dir = match std::env::var_os("PIANO_POMDP_DATA") {
        Some(p) => PathBuf::from(p),
        None => PathBuf::from(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../../shared/benchmarks/pomdp"
        )),
    };
    assert!(
        dir.is_dir(),
        "{}: the shared POMDP benchmark set is missing",
        dir.display()
    );
    dir
}

#[test]
#[ignore = "needs ../shared/benchmarks/pomdp"]
fn every_shared_model_reads_with_its_published_size() {
    let dir = data();
    let expect: &[(&str, usize, usize, usize)] = &[
        ("pomdp-org/tiger.95.POMDP", 2, 3, 2),
        ("pomdp-org/4x3.95.POMDP", 11, 4, 6),
        ("pomdp-org/4x4.95.POMDP", 16, 4, 2),
        ("pomdp-org/4x5x2.95.POMDP", 39, 4, 4),
        ("pomdp-org/aloha.10.POMDP", 30, 9, 3),
        ("pomdp-org/cheese.95.POMDP", 11, 4, 7),
        ("pomdp-org/hallway.POMDP", 60, 5, 21),
        ("pomdp-org/hallway2.POMDP", 92, 5, 17),
        ("pomdp-org/milos-aaai97.POMDP", 20, 6, 8),
        ("pomdp-org/network.POMDP", 7, 4, 2),
        ("pomdp-org/paint.95.POMDP", 4, 4, 2),
        ("pomdp-org/shuttle.95.POMDP", 8, 3, 5),
        ("pomdp-org/stand-tiger.95.POMDP", 4, 4, 4),
        ("pomdp-org/tiger-grid.POMDP", 36, 5, 17),
        ("sarsop/Tiger.pomdp", 2, 3, 2),
        ("sarsop/TagAvoid.pomdp", 870, 5, 30),
        ("zmdp-rocksample/RockSample_4_4.pomdp", 257, 9, 2),
        ("zmdp-rocksample/RockSample_5_5.pomdp", 801, 10, 2),
        ("zmdp-rocksample/RockSample_5_7.pomdp", 3201, 12, 2),
        ("zmdp-rocksample/RockSample_7_8.pomdp.gz", 12545, 13, 2),
    ];
    for &(file, ns, na, no) in expect {
        let t = std::time::Instant::now();
        let p = read_pomdp_file(dir.join(file), &ModelOptions::default())
            .unwrap_or_else(|e| panic!("{e}"));
        println!(
            "{file}: {} states, {} actions, {} observations, read in {:.2?}",
            p.num_states(),
            p.num_actions(),
            p.num_observations(),
            t.elapsed()
        );
        assert_eq!(
            (p.num_states(), p.num_actions(), p.num_observations()),
            (ns, na, no),
            "{file}"
        );
    }
    // mini-hall2's goal state has no transition rows: rejected by default, terminal when repaired.
    let mini = dir.join("pomdp-org/mini-hall2.pomdp");
    let e = read_pomdp_file(&mini, &ModelOptions::default())
        .unwrap_err()
        .to_string();
    assert!(e.contains("T: 0 : 12 sums to 0"), "{e}");
    let p = read_pomdp_file(
        &mini,
        &ModelOptions {
            repair_rows: true,
            ..ModelOptions::default()
        },
    )
    .unwrap();
    assert_eq!(p.terminal_rows(), 3);
}
