//! Ground truth: every scenario of the fixture maps (Moving AI benchmarks, ODC-By; see
//! fixtures/movingai/SOURCE.md) is solved by A*, Dijkstra and JPS with the published
//! optimal length (1e-4, or the printed precision of the file), and JPS+ (looked-up jumps)
//! expands exactly the jump points JPS expands, in the same order.
//!
//! Expansion counts: a search with a consistent heuristic expands only nodes with
//! f ≤ C* (the optimal cost), so every cell A* or JPS expands must satisfy
//! octile(start, n) + octile(n, goal) ≤ C*; that is checked for every expanded cell. JPS
//! does *not* always expand fewer nodes than A* on every single problem: among nodes with
//! f = C* the two break ties differently, and on random512-10-0 (lines 146 and 153) JPS
//! expands 70 and 67 jump points where A* expands 65 and 62 cells (the same with the
//! JPS of commit ffbc2d0, before JPS+). So the count is compared per map, in total.
//!
//! The ignored test `full_moving_ai_set` (`cargo test -p piano-search --test movingai --
//! --ignored`) runs A*, JPS and JPS+ over the benchmark set at
//! `../shared/benchmarks/movingai` (next to the workspace; `PIANO_MOVINGAI=/path` names
//! another folder, searched recursively for `*.map.scen`). It fails when the folder is
//! missing or holds no scenario file. On the 10 maps (about 29 000 scenarios) of that
//! set it took 151 s of CPU in the dev profile (4 min 56 s of wall time on a loaded
//! 2-core machine), well inside CI's budget, so it checks every scenario.

use piano_search::grid::{
    Connectivity, Grid, GridSearcher, Heuristic, Scenario, check_scenarios, load_scenarios, octile,
    scenario_map_path,
};
use piano_search::jps::JumpTable;
use std::path::{Path, PathBuf};

fn fixtures() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/movingai")
}

fn load(scen: &Path) -> (Grid, Vec<Scenario>) {
    let scenarios = load_scenarios(scen).unwrap();
    let map = scenario_map_path(scen, &scenarios).unwrap();
    let grid = Grid::load_movingai(&map).unwrap();
    check_scenarios(&grid, &scenarios, scen).unwrap();
    (grid, scenarios)
}

/// Every expanded cell lies in the ellipse f ≤ C* of the octile lower bounds.
fn within_optimal_ellipse(sc: &Scenario, order: &[(usize, usize)], cost: f64, what: &str) {
    let d = |a: (usize, usize), b: (usize, usize)| {
        octile(a.0 as f64 - b.0 as f64, a.1 as f64 - b.1 as f64)
    };
    for &n in order {
        let f = d(sc.start, n) + d(n, sc.goal);
        assert!(
            f <= cost + 1e-9,
            "line {}: {what} expanded {n:?} with f >= {f} > C* = {cost}",
            sc.line
        );
    }
}

fn check_all(grid: &Grid, scenarios: &[Scenario], name: &str, dijkstra: bool) {
    let mut s = GridSearcher::new(grid);
    s.record_order = true;
    let table = JumpTable::new(grid).unwrap();
    let (mut astar_total, mut jps_total) = (0usize, 0usize);
    for sc in scenarios {
        let a = s
            .astar(
                grid,
                sc.start,
                sc.goal,
                Connectivity::Eight,
                Heuristic::Octile,
                1.0,
            )
            .unwrap();
        let len = a.cost().unwrap_or(f64::NAN);
        assert!(
            sc.matches(len),
            "{name}:{}: A* {len} vs {}",
            sc.line,
            sc.optimal
        );
        let p = a.path.unwrap();
        let replay = grid
            .path_length(&p.cells, Connectivity::Eight)
            .expect("legal path");
        assert!((replay - len).abs() < 1e-9);
        let j = s.jps(grid, sc.start, sc.goal).unwrap();
        let jl = j.cost().unwrap_or(f64::NAN);
        assert!(
            sc.matches(jl),
            "{name}:{}: JPS {jl} vs {}",
            sc.line,
            sc.optimal
        );
        let jp = j.path.as_ref().unwrap();
        let replay = grid
            .path_length(&jp.cells, Connectivity::Eight)
            .expect("legal JPS path");
        assert!((replay - jl).abs() < 1e-6);
        within_optimal_ellipse(sc, &a.order, len, "A*");
        within_optimal_ellipse(sc, &j.order, len, "JPS");
        assert_eq!(a.order.len(), a.expansions);
        assert_eq!(j.order.len(), j.expansions);
        astar_total += a.expansions;
        jps_total += j.expansions;
        // JPS+ looks the jumps up and must expand exactly the same jump points.
        let plus = s.jps_plus(&table, sc.start, sc.goal).unwrap();
        assert_eq!(plus.cost(), j.cost(), "{name}:{}: JPS+", sc.line);
        assert_eq!(plus.expansions, j.expansions, "{name}:{}: JPS+", sc.line);
        assert_eq!(plus.order, j.order, "{name}:{}: JPS+ order", sc.line);
        assert_eq!(plus.path, j.path, "{name}:{}: JPS+ path", sc.line);
        if dijkstra {
            let d = s
                .astar(
                    grid,
                    sc.start,
                    sc.goal,
                    Connectivity::Eight,
                    Heuristic::Zero,
                    1.0,
                )
                .unwrap();
            let dl = d.cost().unwrap();
            assert!(
                sc.matches(dl),
                "{name}:{}: Dijkstra {dl} vs {}",
                sc.line,
                sc.optimal
            );
            assert!(d.expansions >= a.expansions);
        }
    }
    assert!(
        jps_total < astar_total,
        "{name}: JPS expanded {jps_total} jump points in total, A* {astar_total} cells"
    );
}

#[test]
fn every_fixture_scenario_is_solved_optimally() {
    let mut total = 0;
    for name in ["arena", "arena2", "den312d", "ht_chantry"] {
        let scen = fixtures().join(format!("{name}.map.scen"));
        let (grid, scenarios) = load(&scen);
        assert!(!scenarios.is_empty());
        check_all(&grid, &scenarios, name, true);
        total += scenarios.len();
    }
    assert_eq!(total, 130 + 910 + 320 + 470);
}

#[test]
fn weighted_astar_is_within_its_bound_and_bfs_is_legal() {
    let (grid, scenarios) = load(&fixtures().join("den312d.map.scen"));
    let mut s = GridSearcher::new(&grid);
    for sc in scenarios.iter().step_by(7) {
        let w = s
            .astar(
                &grid,
                sc.start,
                sc.goal,
                Connectivity::Eight,
                Heuristic::Octile,
                1.5,
            )
            .unwrap();
        assert!(w.cost().unwrap() <= 1.5 * sc.optimal + sc.tolerance());
        assert!(w.cost().unwrap() >= sc.optimal - sc.tolerance());
        let b = s
            .bfs(&grid, sc.start, sc.goal, Connectivity::Eight)
            .unwrap();
        assert!(b.cost().unwrap() >= sc.optimal - sc.tolerance());
    }
}

fn find_scens(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(rd) = std::fs::read_dir(dir) else {
        return;
    };
    let mut entries: Vec<PathBuf> = rd.filter_map(|e| e.ok().map(|e| e.path())).collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            find_scens(&p, out);
        } else if p.to_string_lossy().ends_with(".map.scen") {
            out.push(p);
        }
    }
}

/// The benchmark folder: `PIANO_MOVINGAI`, else `../shared/benchmarks/movingai` beside
/// the workspace.
fn movingai_dir() -> PathBuf {
    match std::env::var_os("PIANO_MOVINGAI") {
        Some(d) => PathBuf::from(d),
        None => PathBuf::from(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/../../../shared/benchmarks/movingai"
        )),
    }
}

#[test]
#[ignore = "needs ../shared/benchmarks/movingai"]
fn full_moving_ai_set() {
    let dir = movingai_dir();
    assert!(
        dir.is_dir(),
        "the Moving AI set is missing: {} is not a folder (set PIANO_MOVINGAI)",
        dir.display()
    );
    let mut scens = Vec::new();
    find_scens(&dir, &mut scens);
    assert!(!scens.is_empty(), "no .map.scen under {}", dir.display());
    // The files are independent: spread them over the cores (CI runs this test alone).
    let checked: usize = piano_testkit::threads::map_in_parallel(scens, |scen| {
        let (grid, scenarios) = load(&scen);
        check_all(&grid, &scenarios, &scen.display().to_string(), false);
        println!("{}: {} scenarios optimal", scen.display(), scenarios.len());
        scenarios.len()
    })
    .into_iter()
    .sum();
    assert!(checked > 0);
}
