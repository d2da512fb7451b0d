//! `piano grid`: search a Moving AI grid map, one query or every scenario of a `.scen`.
//!
//! ```text
//! piano grid MAP [--scen FILE | --start X,Y --goal X,Y] [--algo astar|dijkstra|bfs|jps|jps-plus|wastar|dstar-lite]
//!                [--weight W] [--four] [--sensor R] [--picture N] [--svg FILE] [--json]
//! ```
//!
//! A single query (`--start`, `--goal`) prints its length and path; a `--scen` run one
//! line per scenario and how many optimal lengths matched. With `--json` one object:
//! `map`, `algorithm`, `status` (`solved`, or `unreachable` when some goal is), `results`
//! (per scenario: `start`, `goal`, `length`, `expected`, `expansions`, and for a single
//! query `path`, its cells), `scenarios`, `matches` (lengths within 1e-4 of the expected
//! optimum, or the file's printed precision), `search_time_s` (searches only, the map
//! already loaded) and `time_s` (searches and the jump table). `dstar-lite` simulates a robot that starts
//! knowing nothing and senses cells within `--sensor` cells: its `length` is the length it
//! drove, which need not be optimal. The picture shows the expanded cells of one
//! scenario (`--picture N`, default the last one) as a heat map in expansion order.
//! `jps-plus` builds the map's jump table once, before the searches: its build time is
//! `table_time_s` in the JSON object and not part of `search_time_s`.

use crate::{CliError, Outcome};
use piano_cli::animate::GridSearchPicture;
use piano_geom::svg::{Style, Svg};
use piano_geom::{Aabb2, Vec2};
use piano_search::dstar_lite::navigate;
use piano_search::grid::{
    Connectivity, Grid, GridResult, GridSearcher, Heuristic, Scenario, check_scenarios,
    load_scenarios,
};
use piano_search::jps::JumpTable;
use serde_json::json;
use std::path::PathBuf;
use std::time::Instant;

/// The largest `--weight` accepted (beyond it weighted A* is greedy best-first search
/// in all but name).
const MAX_WEIGHT: f64 = 1e6;

/// Arguments of `piano grid`.
#[derive(clap::Args, Debug)]
#[command(after_long_help = piano_cli::choices::grid_help())]
pub struct Args {
    /// The Moving AI `.map` file.
    pub map: PathBuf,
    /// A `.map.scen` file: run every scenario in it.
    #[arg(long)]
    pub scen: Option<PathBuf>,
    /// One query instead of a scenario file: start cell `X,Y`.
    #[arg(long)]
    pub start: Option<String>,
    /// Goal cell `X,Y` of the single query.
    #[arg(long)]
    pub goal: Option<String>,
    /// The search: astar, dijkstra, bfs, jps, jps-plus (JPS with a precomputed jump
    /// table), wastar (weighted A*), dstar-lite.
    #[arg(long, default_value = "astar")]
    pub algo: String,
    /// Weight of weighted A* (1 to 10⁶).
    #[arg(long, default_value_t = 2.0)]
    pub weight: f64,
    /// 4-connected moves (default: 8-connected without corner cutting, the Moving AI rules).
    #[arg(long)]
    pub four: bool,
    /// D* Lite: the robot senses cells within this many cells (Chebyshev distance, at
    /// least 1; a range beyond the map's sides senses the whole map).
    #[arg(long, default_value_t = 2)]
    pub sensor: usize,
    /// Which scenario (0-based, below the number of scenarios) the `--svg` picture shows
    /// (default: the last).
    #[arg(long)]
    pub picture: Option<usize>,
    /// Write a picture of the expanded cells and the path.
    #[arg(long)]
    pub svg: Option<PathBuf>,
    /// Write an animated SVG of the search (the same scenario as --svg): the closed set
    /// growing expansion by expansion, the open set around it, the path last; JPS and
    /// JPS+ show their expanded jump points. The first 6000 expansions are animated (over
    /// 8 s, at most 400 frames), the rest appear whole at the end. Not for dstar-lite.
    #[arg(long, value_name = "FILE")]
    pub animate: Option<PathBuf>,
    /// Print one JSON object instead of text.
    #[arg(long)]
    pub json: bool,
}

fn parse_cell(s: &str) -> Result<(usize, usize), String> {
    let (x, y) = s
        .split_once(',')
        .ok_or_else(|| format!("expected X,Y (two whole numbers), got {}", echo(s)))?;
    let num = |v: &str, what: &str| {
        v.trim()
            .parse()
            .map_err(|_| format!("{what} {} is not a whole number", echo(v.trim())))
    };
    Ok((num(x, "x")?, num(y, "y")?))
}

/// `s` quoted, cut to 60 characters with `…`.
fn echo(s: &str) -> String {
    if s.chars().count() <= 60 {
        format!("{s:?}")
    } else {
        format!("{:?}…", s.chars().take(60).collect::<String>())
    }
}

/// One query's outcome.
struct Row {
    start: (usize, usize),
    goal: (usize, usize),
    length: Option<f64>,
    expected: Option<f64>,
    matches: bool,
    expansions: usize,
    path: Vec<(usize, usize)>,
    order: Vec<(usize, usize)>,
}

/// Checks `piano check` for `.map` files: parses the map.
pub fn check_map_file(path: &std::path::Path) -> Result<String, CliError> {
    let g = Grid::load_movingai(path).map_err(|e| CliError::Input(e.to_string()))?;
    Ok(format!(
        "{} x {} grid, {} free cells",
        g.width(),
        g.height(),
        g.free_count()
    ))
}

/// `piano check` for `.map.scen` files: parses the scenarios and checks them against
/// their map (found next to the file).
pub fn check_scen_file(path: &std::path::Path) -> Result<String, CliError> {
    let s = load_scenarios(path).map_err(|e| CliError::Input(e.to_string()))?;
    let Some(map) = piano_search::grid::scenario_map_path(path, &s) else {
        return Ok("no scenarios".into());
    };
    let g = Grid::load_movingai(&map).map_err(|e| CliError::Input(e.to_string()))?;
    check_scenarios(&g, &s, path).map_err(|e| CliError::Input(e.to_string()))?;
    Ok(format!("{} scenarios on {}", s.len(), map.display()))
}

/// Runs `piano grid`.
pub fn run(args: Args) -> Result<Outcome, CliError> {
    // Reader errors name their file and line; any other error is about the map.
    let input = |e: piano_search::SearchError| {
        CliError::Input(match e {
            piano_search::SearchError::Parse { .. } | piano_search::SearchError::Io { .. } => {
                e.to_string()
            }
            e => format!("{}: {e}", args.map.display()),
        })
    };
    let grid = Grid::load_movingai(&args.map).map_err(input)?;
    // Parsed here rather than by clap, whose message would repeat a whole long token.
    let cell = |flag: &str, v: &Option<String>| -> Result<Option<(usize, usize)>, CliError> {
        v.as_deref()
            .map(|s| parse_cell(s).map_err(|e| CliError::Input(format!("piano grid: {flag}: {e}"))))
            .transpose()
    };
    let (start, goal) = (cell("--start", &args.start)?, cell("--goal", &args.goal)?);
    let scenarios: Vec<Scenario> = match (&args.scen, start, goal) {
        (Some(scen), None, None) => {
            let s = load_scenarios(scen).map_err(input)?;
            check_scenarios(&grid, &s, scen).map_err(input)?;
            s
        }
        (None, Some(start), Some(goal)) => vec![Scenario {
            bucket: 0,
            map: args.map.display().to_string(),
            map_width: grid.width(),
            map_height: grid.height(),
            start,
            goal,
            optimal: f64::NAN,
            decimals: 8,
            line: 0,
        }],
        _ => {
            return Err(CliError::Input(
                "piano grid: give either --scen FILE or both --start X,Y and --goal X,Y".into(),
            ));
        }
    };
    for (flag, cell) in [("--start", start), ("--goal", goal)] {
        let Some((x, y)) = cell else { continue };
        if !grid.in_bounds(x, y) {
            return Err(CliError::Input(format!(
                "piano grid: {flag} {x},{y} is outside the {} x {} grid of {} (x < {}, y < {})",
                grid.width(),
                grid.height(),
                args.map.display(),
                grid.width(),
                grid.height()
            )));
        }
        if !grid.is_free(x, y) {
            return Err(CliError::Input(format!(
                "piano grid: {flag} {x},{y} is a blocked cell of {}",
                args.map.display()
            )));
        }
    }
    if let Some(p) = args.picture {
        if args.svg.is_none() && args.animate.is_none() {
            return Err(CliError::Input(
                "piano grid: --picture chooses the scenario of the --svg picture (and --animate); give --svg FILE too"
                    .into(),
            ));
        }
        if p >= scenarios.len() {
            return Err(CliError::Input(format!(
                "piano grid: --picture {p} is outside 0..={} (the run has {} scenario{})",
                scenarios.len().saturating_sub(1),
                scenarios.len(),
                if scenarios.len() == 1 { "" } else { "s" }
            )));
        }
    }
    if args.algo == "dstar-lite" && args.sensor == 0 {
        return Err(CliError::Input(
            "piano grid: --sensor 0 is outside 1.. (the robot must sense its neighbours)".into(),
        ));
    }
    if args.algo == "wastar" && !(args.weight >= 1.0 && args.weight <= MAX_WEIGHT) {
        return Err(CliError::Input(format!(
            "piano grid: --weight {:?} is outside [1, {MAX_WEIGHT:e}]",
            args.weight
        )));
    }
    let conn = if args.four {
        Connectivity::Four
    } else {
        Connectivity::Eight
    };
    let algo = args.algo.as_str();
    let names: Vec<&str> = piano_cli::choices::GRID_ALGORITHMS
        .iter()
        .map(|a| a.0)
        .collect();
    if !names.contains(&algo) {
        return Err(CliError::Input(format!(
            "piano grid: unknown --algo {} ({})",
            echo(algo),
            names.join(", ")
        )));
    }
    if (algo == "jps" || algo == "jps-plus") && args.four {
        return Err(CliError::Input(format!(
            "piano grid: {algo} needs 8-connected moves (drop --four)"
        )));
    }
    if algo == "dstar-lite" && args.animate.is_some() {
        return Err(CliError::Input(
            "piano grid: --animate shows a search's expansions; dstar-lite navigates (use --svg)"
                .into(),
        ));
    }
    if algo == "dstar-lite" && args.four {
        return Err(CliError::Input(
            "piano grid: dstar-lite uses 8-connected moves (drop --four)".into(),
        ));
    }
    let picture = args.picture.unwrap_or(scenarios.len().saturating_sub(1));
    let mut searcher = GridSearcher::new(&grid);
    let t0 = Instant::now();
    let table = if algo == "jps-plus" {
        Some(JumpTable::new(&grid).map_err(input)?)
    } else {
        None
    };
    let table_time = t0.elapsed().as_secs_f64();
    let mut rows = Vec::with_capacity(scenarios.len());
    let mut search_time = 0.0;
    for (k, s) in scenarios.iter().enumerate() {
        searcher.record_order = (args.svg.is_some() || args.animate.is_some()) && k == picture;
        let t0 = Instant::now();
        let (length, expansions, path, order) = if algo == "dstar-lite" {
            let nav = navigate(&grid, s.start, s.goal, args.sensor).map_err(input)?;
            let exp = nav.replans.iter().map(|r| r.expansions).sum();
            (nav.reached.then_some(nav.length), exp, nav.path, Vec::new())
        } else {
            let r: GridResult = match algo {
                "astar" => {
                    searcher.astar(&grid, s.start, s.goal, conn, Heuristic::natural(conn), 1.0)
                }
                "dijkstra" => searcher.astar(&grid, s.start, s.goal, conn, Heuristic::Zero, 1.0),
                "wastar" => searcher.astar(
                    &grid,
                    s.start,
                    s.goal,
                    conn,
                    Heuristic::natural(conn),
                    args.weight,
                ),
                "bfs" => searcher.bfs(&grid, s.start, s.goal, conn),
                "jps-plus" => {
                    let table = table.as_ref().expect("built for jps-plus");
                    searcher.jps_plus(table, s.start, s.goal)
                }
                _ => searcher.jps(&grid, s.start, s.goal),
            }
            .map_err(input)?;
            let len = r.cost();
            (
                len,
                r.expansions,
                r.path.map(|p| p.cells).unwrap_or_default(),
                r.order,
            )
        };
        search_time += t0.elapsed().as_secs_f64();
        let expected = (!s.optimal.is_nan()).then_some(s.optimal);
        rows.push(Row {
            start: s.start,
            goal: s.goal,
            length,
            expected,
            matches: matches!((length, expected), (Some(l), Some(_)) if s.matches(l)),
            expansions,
            path,
            order,
        });
    }
    let found_all = rows.iter().all(|r| r.length.is_some());
    let single = args.scen.is_none();
    let matches = rows.iter().filter(|r| r.matches).count();
    if let Some(svg_path) = &args.svg
        && let Some(row) = rows.get(picture)
    {
        crate::error::write_text(svg_path, &picture_of(&grid, row, algo))?;
        crate::error::say_written("picture", svg_path, args.json);
    }
    if let Some(path) = &args.animate
        && let Some(row) = rows.get(picture)
    {
        let (svg, stats) = piano_cli::animate::animate_grid(&GridSearchPicture {
            grid: &grid,
            conn,
            expanded: &row.order,
            path: &row.path,
            start: row.start,
            goal: row.goal,
            jump_points: algo.starts_with("jps"),
            title: caption(row, algo),
        });
        crate::error::write_text(path, &svg)?;
        if !args.json {
            println!("animation written to {} ({stats})", path.display());
        }
    }
    if args.json {
        let results: Vec<_> = rows
            .iter()
            .map(|r| {
                let mut o = json!({
                    "start": [r.start.0, r.start.1],
                    "goal": [r.goal.0, r.goal.1],
                    "length": r.length,
                    "expected": r.expected,
                    "expansions": r.expansions,
                });
                if single {
                    o["path"] = json!(r.path.iter().map(|c| [c.0, c.1]).collect::<Vec<_>>());
                }
                o
            })
            .collect();
        let mut out = json!({
            "map": args.map.display().to_string(),
            "algorithm": algo,
            "connectivity": if args.four { 4 } else { 8 },
            "results": results,
            "scenarios": rows.len(),
            "matches": matches,
            "search_time_s": search_time,
            "time_s": search_time + table_time,
            "status": if found_all { "solved" } else { "unreachable" },
        });
        if table.is_some() {
            out["table_time_s"] = json!(table_time);
        }
        println!("{out}");
    } else if single {
        // One query: its path, not a scenario summary.
        let r = &rows[0];
        match r.length {
            Some(l) => {
                let cells: Vec<String> =
                    r.path.iter().map(|c| format!("{},{}", c.0, c.1)).collect();
                println!(
                    "{algo}: ({}, {}) -> ({}, {}): length {l:.6}, {} cells, {} expansions, search time {search_time:.4} s",
                    r.start.0,
                    r.start.1,
                    r.goal.0,
                    r.goal.1,
                    r.path.len(),
                    r.expansions
                );
                println!("path: {}", cells.join(" "));
            }
            None => println!(
                "{algo}: ({}, {}) -> ({}, {}): no path (the goal is unreachable), {} expansions",
                r.start.0, r.start.1, r.goal.0, r.goal.1, r.expansions
            ),
        }
    } else {
        for r in &rows {
            println!(
                "({}, {}) -> ({}, {}): length {}{} expansions {}",
                r.start.0,
                r.start.1,
                r.goal.0,
                r.goal.1,
                r.length
                    .map_or("none (unreachable)".into(), |l| format!("{l:.6}")),
                r.expected
                    .map_or(String::new(), |e| format!(" (expected {e})")),
                r.expansions
            );
        }
        println!(
            "{algo}: {} scenarios, {matches} optimal lengths matched, search time {search_time:.4} s",
            rows.len()
        );
    }
    Ok(Outcome::from_found(found_all))
}

/// The caption of a query's pictures.
fn caption(row: &Row, algo: &str) -> String {
    format!(
        "{algo}: ({}, {}) -> ({}, {}), length {}, {} expansions",
        row.start.0,
        row.start.1,
        row.goal.0,
        row.goal.1,
        row.length.map_or("none".into(), |l| format!("{l:.3}")),
        row.expansions
    )
}

/// Expanded cells coloured by expansion rank (early: yellow, late: purple), blocked cells
/// grey, the path in blue. Cells are merged into horizontal runs per colour.
fn picture_of(grid: &Grid, row: &Row, algo: &str) -> String {
    let (w, h) = (grid.width(), grid.height());
    let view = Aabb2::new(Vec2::ZERO, Vec2::new(w as f64, h as f64));
    let mut svg = Svg::with_header(view, 900.0_f64.min(40.0 + 8.0 * w as f64).max(300.0), 26.0);
    svg.caption(&caption(row, algo), 14.0);
    svg.rect(view, &Style::fill("#ffffff"));
    // Heat: rank bucket of each cell (16 colours, viridis-like ramp).
    const RAMP: [&str; 16] = [
        "#fde725", "#d8e219", "#b0dd2f", "#89d548", "#65cb5e", "#46c06f", "#2eb37c", "#21a585",
        "#1f978b", "#23898e", "#297b8e", "#2e6d8e", "#355e8d", "#3d4e8a", "#433d84", "#472a7a",
    ];
    let mut bucket = vec![u8::MAX; w * h];
    let n = row.order.len().max(1);
    for (i, &(x, y)) in row.order.iter().enumerate() {
        bucket[y * w + x] = (i * 16 / n).min(15) as u8;
    }
    for y in 0..h {
        let mut x = 0;
        while x < w {
            let blocked = !grid.is_free(x, y);
            let b = bucket[y * w + x];
            let mut x1 = x + 1;
            while x1 < w && grid.is_free(x1, y) != blocked && bucket[y * w + x1] == b {
                x1 += 1;
            }
            let fill = if blocked {
                Some("#4d4d4d")
            } else if b != u8::MAX {
                Some(RAMP[b as usize])
            } else {
                None
            };
            if let Some(fill) = fill {
                // Row y (downwards in the file) is drawn at world height h - y - 1.
                let r = Aabb2::new(
                    Vec2::new(x as f64, (h - y - 1) as f64),
                    Vec2::new(x1 as f64, (h - y) as f64),
                );
                svg.rect(r, &Style::fill(fill));
            }
            x = x1;
        }
    }
    let centre = |(x, y): (usize, usize)| Vec2::new(x as f64 + 0.5, (h - y) as f64 - 0.5);
    if row.path.len() > 1 {
        let pts: Vec<Vec2> = row.path.iter().map(|&c| centre(c)).collect();
        svg.polyline(&pts, &Style::stroke("#2166ac", 2.0));
    }
    svg.dot(centre(row.start), 4.0, &Style::fill("#1a9850"));
    svg.dot(centre(row.goal), 4.0, &Style::fill("#d73027"));
    svg.finish()
}
