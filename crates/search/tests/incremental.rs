//! LPA* and D* Lite against outside truths: the optimal lengths published with the
//! Moving AI scenarios (fixtures/movingai, ODC-By; see SOURCE.md) and a from-scratch A*
//! on the current map after every change.
//!
//! Before lengths were exact (`a + b√2`), D* Lite's termination test broke ties by
//! rounding: `robot_on_den312d_reaches_the_goal` (the case of `piano grid
//! fixtures/movingai/den312d.map --start 10,12 --goal 41,10 --algo dstar-lite`, reported
//! unreachable after driving in circles) and the replanning checks here failed.

use piano_search::dstar_lite::{DStarLite, navigate};
use piano_search::grid::{
    Connectivity, Grid, GridSearcher, Heuristic, Scenario, check_scenarios, load_scenarios,
    scenario_map_path,
};
use piano_search::lpa_star::LpaStar;
use std::path::{Path, PathBuf};

const MAPS: [&str; 4] = ["arena", "arena2", "den312d", "ht_chantry"];

fn fixtures() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../fixtures/movingai")
}

fn load(name: &str) -> (Grid, Vec<Scenario>) {
    let scen = fixtures().join(format!("{name}.map.scen"));
    let scenarios = load_scenarios(&scen).unwrap();
    let grid = Grid::load_movingai(&scenario_map_path(&scen, &scenarios).unwrap()).unwrap();
    check_scenarios(&grid, &scenarios, &scen).unwrap();
    (grid, scenarios)
}

/// A fresh A* from `from` to `goal` on `map` (∞ when unreachable).
fn fresh(s: &mut GridSearcher, map: &Grid, from: (usize, usize), goal: (usize, usize)) -> f64 {
    s.astar(map, from, goal, Connectivity::Eight, Heuristic::Octile, 1.0)
        .unwrap()
        .cost()
        .unwrap_or(f64::INFINITY)
}

fn same(a: f64, b: f64) -> bool {
    a == b || (a - b).abs() <= 1e-9 * b.abs().max(1.0)
}

/// SplitMix64: reproducible draws without a dependency.
struct Rng(u64);
impl Rng {
    fn below(&mut self, n: usize) -> usize {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        ((z ^ (z >> 31)) % n as u64) as usize
    }
}

/// A path that is legal on `map`, from `a` to `b`, of length `want`.
fn check_path(map: &Grid, p: &[(usize, usize)], a: (usize, usize), b: (usize, usize), want: f64) {
    assert_eq!(p.first(), Some(&a));
    assert_eq!(p.last(), Some(&b));
    let len = map
        .path_length(p, Connectivity::Eight)
        .expect("a legal path");
    assert!(same(len, want), "path length {len}, optimum {want}");
}

/// Applies the same change to both planners.
fn change(lpa: &mut LpaStar, d: &mut DStarLite, cell: (usize, usize), free: bool) {
    let a = lpa.set_cell(cell, free).unwrap();
    let b = d.set_cell(cell, free).unwrap();
    assert_eq!(a, b);
}

/// Both planners' costs equal a fresh A* on the current map, and their paths are
/// shortest paths on it.
fn agree_with_astar(s: &mut GridSearcher, lpa: &LpaStar, d: &DStarLite, sc: &Scenario, when: &str) {
    let map = lpa.map();
    assert_eq!(map, d.known());
    let want = fresh(s, map, sc.start, sc.goal);
    let got = lpa.cost().unwrap_or(f64::INFINITY);
    assert!(
        same(got, want),
        "line {} {when}: LPA* {got}, A* {want}",
        sc.line
    );
    let got = d.cost_to_goal();
    assert!(
        same(got, want),
        "line {} {when}: D* Lite {got}, A* {want}",
        sc.line
    );
    if want.is_finite() {
        check_path(map, &lpa.path().unwrap(), sc.start, sc.goal, want);
        check_path(map, &d.planned_path(), sc.start, sc.goal, want);
    }
}

/// Without replanning: the first search of both planners has the Moving AI optimum and
/// a shortest path on the map.
fn first_search_is_optimal(lpa: &LpaStar, d: &DStarLite, grid: &Grid, sc: &Scenario, name: &str) {
    let c = lpa.cost().unwrap();
    assert!(
        sc.matches(c),
        "{name}:{}: LPA* {c} vs {}",
        sc.line,
        sc.optimal
    );
    check_path(grid, &lpa.path().unwrap(), sc.start, sc.goal, c);
    let c = d.cost_to_goal();
    assert!(
        sc.matches(c),
        "{name}:{}: D* Lite {c} vs {}",
        sc.line,
        sc.optimal
    );
    check_path(grid, &d.planned_path(), sc.start, sc.goal, c);
}

/// Every fixture scenario: the first search matches the published optimum; then three
/// rounds of changes (cells of the current path blocked, blocked cells opened), each
/// repair equal to a fresh A*; then the changes undone in two batches, again equal to a
/// fresh A*, and finally the published optimum again.
#[test]
fn optima_first_then_repairs_equal_fresh_astar_then_optima_again() {
    let mut rng = Rng(11);
    let mut total = 0;
    for name in MAPS {
        let (grid, scenarios) = load(name);
        let mut s = GridSearcher::new(&grid);
        for sc in &scenarios {
            let mut lpa = LpaStar::new(grid.clone(), sc.start, sc.goal).unwrap();
            let mut d = DStarLite::new(grid.clone(), sc.start, sc.goal).unwrap();
            lpa.compute();
            d.compute();
            first_search_is_optimal(&lpa, &d, &grid, sc, name);
            total += 1;
            let mut changed = Vec::new();
            for round in 0..3 {
                // Block two cells of the current shortest path (the distance grows) and
                // open two blocked cells anywhere (shortcuts: it may shrink).
                if let Some(p) = lpa.path().filter(|p| p.len() > 2) {
                    for _ in 0..2 {
                        let c = p[1 + rng.below(p.len() - 2)];
                        if lpa.map().is_free(c.0, c.1) {
                            change(&mut lpa, &mut d, c, false);
                            changed.push(c);
                        }
                    }
                }
                for _ in 0..2 {
                    let c = (rng.below(grid.width()), rng.below(grid.height()));
                    if !lpa.map().is_free(c.0, c.1) {
                        change(&mut lpa, &mut d, c, true);
                        changed.push(c);
                    }
                }
                lpa.compute();
                d.compute();
                agree_with_astar(&mut s, &lpa, &d, sc, &format!("{name} change {round}"));
            }
            // Undo the changes in two batches: back on the original map.
            let half = changed.len() / 2;
            for batch in [&changed[half..], &changed[..half]] {
                for &c in batch {
                    change(&mut lpa, &mut d, c, grid.is_free(c.0, c.1));
                }
                lpa.compute();
                d.compute();
                agree_with_astar(&mut s, &lpa, &d, sc, &format!("{name} undo"));
            }
            assert_eq!(lpa.map(), &grid);
            let c = lpa.cost().unwrap();
            assert!(sc.matches(c), "{name}:{}: LPA* after undo {c}", sc.line);
            let c = d.cost_to_goal();
            assert!(sc.matches(c), "{name}:{}: D* Lite after undo {c}", sc.line);
        }
    }
    assert_eq!(total, 130 + 910 + 320 + 470);
}

/// A robot that starts knowing nothing and senses cells within `range`: after every
/// repair D* Lite's cost from the robot equals a fresh A* on the known map; it reaches
/// the goal on a path legal on the true map, no shorter than the optimum.
fn robot(truth: &Grid, sc: &Scenario, range: usize, s: &mut GridSearcher) {
    let nav = navigate(truth, sc.start, sc.goal, range).unwrap();
    assert!(
        nav.reached,
        "line {} range {range}: goal not reached",
        sc.line
    );
    let len = truth
        .path_length(&nav.path, Connectivity::Eight)
        .expect("legal on the true map");
    assert!(same(len, nav.length));
    assert!(len >= sc.optimal - sc.tolerance());
    // Replay the same walk step by step and check every repair.
    let mut d =
        DStarLite::new(Grid::new(truth.width(), truth.height()), sc.start, sc.goal).unwrap();
    let mut steps = 0;
    loop {
        let (x, y) = d.position();
        let mut changed = steps == 0;
        for yy in y.saturating_sub(range)..=(y + range).min(truth.height() - 1) {
            for xx in x.saturating_sub(range)..=(x + range).min(truth.width() - 1) {
                changed |= d.set_cell((xx, yy), truth.is_free(xx, yy)).unwrap();
            }
        }
        if changed {
            d.compute();
            let want = fresh(s, d.known(), d.position(), sc.goal);
            assert!(
                same(d.cost_to_goal(), want),
                "line {} range {range} at {:?}: D* Lite {}, A* {want}",
                sc.line,
                d.position(),
                d.cost_to_goal()
            );
        }
        match d.next_step() {
            Some(n) => d.move_to(n).unwrap(),
            None => break,
        }
        steps += 1;
        assert!(
            steps <= nav.path.len(),
            "line {}: the replay walks further",
            sc.line
        );
    }
    assert_eq!(d.position(), sc.goal);
}

#[test]
fn robot_repairs_equal_fresh_astar_on_every_fixture_map() {
    for name in MAPS {
        let (grid, scenarios) = load(name);
        let mut s = GridSearcher::new(&grid);
        // Every 10th scenario: short and long problems alike (the files are sorted by
        // length), three sensor ranges.
        for sc in scenarios.iter().step_by(10) {
            for range in [1, 2, 5] {
                robot(&grid, sc, range, &mut s);
            }
        }
    }
}

#[test]
fn robot_on_den312d_reaches_the_goal() {
    let (grid, _) = load("den312d");
    let nav = navigate(&grid, (10, 12), (41, 10), 2).unwrap();
    assert!(nav.reached);
    let mut s = GridSearcher::new(&grid);
    let opt = fresh(&mut s, &grid, (10, 12), (41, 10));
    assert!(same(opt, 40.556349186104), "A* {opt}");
    assert!(
        nav.length >= opt - 1e-9 && nav.length < 3.0 * opt,
        "drove {}",
        nav.length
    );
    let sc = Scenario {
        bucket: 0,
        map: "den312d.map".into(),
        map_width: grid.width(),
        map_height: grid.height(),
        start: (10, 12),
        goal: (41, 10),
        optimal: opt,
        decimals: 8,
        line: 0,
    };
    robot(&grid, &sc, 2, &mut s);
}

#[test]
fn cells_off_the_grid_are_errors_not_panics() {
    let g = Grid::new(5, 4);
    assert!(LpaStar::new(g.clone(), (5, 0), (0, 0)).is_err());
    assert!(DStarLite::new(g.clone(), (0, 0), (0, 4)).is_err());
    let mut l = LpaStar::new(g.clone(), (0, 0), (4, 3)).unwrap();
    assert!(l.set_cell((9, 9), false).is_err());
    let mut d = DStarLite::new(g.clone(), (0, 0), (4, 3)).unwrap();
    assert!(d.set_cell((0, 4), false).is_err());
    assert!(d.move_to((5, 3)).is_err());
    let msg = LpaStar::new(g, (7, 1), (0, 0)).unwrap_err().to_string();
    assert!(msg.contains("start") && msg.contains("5 x 4"), "{msg}");
    // A huge sensor range senses the whole map at once.
    let truth = Grid::from_fn(6, 6, |x, y| !(x == 3 && y < 5));
    let nav = navigate(&truth, (0, 0), (5, 0), usize::MAX).unwrap();
    assert!(nav.reached && nav.replans.len() == 1);
    assert!(navigate(&truth, (0, 0), (5, 0), 0).is_err());
}
