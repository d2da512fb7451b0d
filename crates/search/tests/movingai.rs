//! Ground truth: every scenario of the fixture maps (Moving AI benchmarks, ODC-By; see
//! fixtures/movingai/SOURCE.md) is solved by A*, Dijkstra and JPS with the published
//! optimal length (1e-4, or the printed precision of the file).
//!
//! Set `PIANO_MOVINGAI=/path/to/movingai` (a folder searched recursively for
//! `*.map.scen`) to run A* and JPS over every scenario of a full benchmark set.

use piano_search::grid::{
    Connectivity, Grid, GridSearcher, Heuristic, Scenario, check_scenarios, load_scenarios,
    scenario_map_path,
};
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

fn check_all(grid: &Grid, scenarios: &[Scenario], name: &str, dijkstra: bool) {
    let mut s = GridSearcher::new(grid);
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
        let jp = j.path.unwrap();
        let replay = grid
            .path_length(&jp.cells, Connectivity::Eight)
            .expect("legal JPS path");
        assert!((replay - jl).abs() < 1e-6);
        assert!(j.expansions <= a.expansions.max(1));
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

#[test]
fn opt_in_full_moving_ai_set() {
    let Some(dir) = std::env::var_os("PIANO_MOVINGAI") else {
        println!("PIANO_MOVINGAI is not set: skipping the full Moving AI check");
        return;
    };
    let mut scens = Vec::new();
    find_scens(Path::new(&dir), &mut scens);
    assert!(
        !scens.is_empty(),
        "no .map.scen under {}",
        Path::new(&dir).display()
    );
    for scen in scens {
        let (grid, scenarios) = load(&scen);
        check_all(&grid, &scenarios, &scen.display().to_string(), false);
        println!("{}: {} scenarios optimal", scen.display(), scenarios.len());
    }
}
