//! `POST /api/grid`: a grid search on a Moving AI map sent as text, with the expansion
//! order for the page to animate; `GET /api/maps[/NAME]`: the bundled fixture maps.

use super::{ApiError, App, parse_body};
use axum::body::Bytes;
use axum::extract::rejection::BytesRejection;
use axum::extract::{Path as UrlPath, State};
use axum::http::{StatusCode, header};
use axum::response::{IntoResponse, Response};
use piano_search::dstar_lite::navigate;
use piano_search::grid::{Connectivity, Grid, GridResult, GridSearcher, Heuristic};
use serde::Deserialize;
use serde_json::{Value, json};
use std::path::Path;
use std::time::Instant;

/// The most cells a playground grid may have (a 1024 × 1024 map).
pub(crate) const MAX_GRID_CELLS: usize = 1 << 20;
/// The most entries of the expansion order sent back (the count is always exact).
const MAX_TRACE: usize = 1 << 20;
/// The largest weight of weighted A* (as `piano grid --weight`).
const MAX_WEIGHT: f64 = 1e6;

/// The Moving AI maps of `fixtures/movingai`, compiled in (name, text).
const MAPS: [(&str, &str); 3] = [
    (
        "arena",
        include_str!("../../../../fixtures/movingai/arena.map"),
    ),
    (
        "den312d",
        include_str!("../../../../fixtures/movingai/den312d.map"),
    ),
    (
        "ht_chantry",
        include_str!("../../../../fixtures/movingai/ht_chantry.map"),
    ),
];

/// The searches, as `piano grid --algo` spells them, plus `dfs`.
const ALGOS: [&str; 8] = [
    "bfs",
    "dfs",
    "dijkstra",
    "astar",
    "wastar",
    "jps",
    "jps-plus",
    "dstar-lite",
];

/// A grid search request.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct GridRequest {
    /// The map in Moving AI's text format.
    map: String,
    /// Start cell `[x, y]`.
    start: [usize; 2],
    /// Goal cell `[x, y]`.
    goal: [usize; 2],
    /// The search (see [`ALGOS`]).
    #[serde(default = "astar")]
    algo: String,
    /// Weighted A*'s weight.
    #[serde(default = "two")]
    weight: f64,
    /// 4-connected moves (default 8 without corner cutting).
    #[serde(default)]
    four: bool,
    /// D* Lite's sensor range in cells.
    #[serde(default = "two_cells")]
    sensor: usize,
}

fn astar() -> String {
    "astar".into()
}
fn two() -> f64 {
    2.0
}
fn two_cells() -> usize {
    2
}

/// `GET /api/maps`: the bundled maps' names and sizes.
pub(crate) async fn maps() -> Response {
    let list: Vec<Value> = MAPS
        .iter()
        .map(|(name, text)| {
            let g = Grid::parse_movingai(text, Path::new(name)).ok();
            json!({
                "name": name,
                "file": format!("fixtures/movingai/{name}.map"),
                "width": g.as_ref().map(Grid::width),
                "height": g.as_ref().map(Grid::height),
            })
        })
        .collect();
    axum::Json(Value::Array(list)).into_response()
}

/// `GET /api/maps/NAME`: one bundled map's text.
pub(crate) async fn map(UrlPath(name): UrlPath<String>) -> Response {
    let name = name.strip_suffix(".map").unwrap_or(&name);
    match MAPS.iter().find(|(n, _)| *n == name) {
        Some((_, text)) => ([(header::CONTENT_TYPE, "text/plain")], *text).into_response(),
        None => ApiError::new(
            StatusCode::NOT_FOUND,
            format!(
                "no bundled map {name:?} (there are {})",
                MAPS.map(|m| m.0).join(", ")
            ),
        )
        .into_response(),
    }
}

/// `POST /api/grid`.
pub(crate) async fn search(
    State(app): State<App>,
    body: Result<Bytes, BytesRejection>,
) -> Result<Response, ApiError> {
    let req: GridRequest = parse_body(body)?;
    let out = app.job(move |_cancel| run(&req)).await?;
    Ok(axum::Json(out).into_response())
}

fn run(req: &GridRequest) -> Result<Value, ApiError> {
    let grid = Grid::parse_movingai(&req.map, Path::new("map"))
        .map_err(|e| ApiError::bad(format!("field map: {e}")))?;
    if grid.width() * grid.height() > MAX_GRID_CELLS {
        return Err(ApiError::bad(format!(
            "field map: {} x {} cells is more than the playground's {MAX_GRID_CELLS}",
            grid.width(),
            grid.height()
        )));
    }
    let algo = req.algo.as_str();
    if !ALGOS.contains(&algo) {
        return Err(ApiError::bad(format!(
            "field algo: unknown search {algo:?} ({})",
            ALGOS.join(", ")
        )));
    }
    let start = (req.start[0], req.start[1]);
    let goal = (req.goal[0], req.goal[1]);
    for (what, (x, y)) in [("start", start), ("goal", goal)] {
        if !grid.in_bounds(x, y) {
            return Err(ApiError::bad(format!(
                "field {what}: {x},{y} is outside the {} x {} grid",
                grid.width(),
                grid.height()
            )));
        }
        if !grid.is_free(x, y) {
            return Err(ApiError::bad(format!(
                "field {what}: {x},{y} is a blocked cell"
            )));
        }
    }
    if algo == "wastar" && !(req.weight >= 1.0 && req.weight <= MAX_WEIGHT) {
        return Err(ApiError::bad(format!(
            "field weight: {} is outside [1, {MAX_WEIGHT:e}]",
            req.weight
        )));
    }
    if matches!(algo, "jps" | "jps-plus" | "dstar-lite") && req.four {
        return Err(ApiError::bad(format!(
            "field four: {algo} uses 8-connected moves"
        )));
    }
    if algo == "dstar-lite" && req.sensor == 0 {
        return Err(ApiError::bad(
            "field sensor: 0 is outside 1.. (the robot must sense its neighbours)",
        ));
    }
    let conn = if req.four {
        Connectivity::Four
    } else {
        Connectivity::Eight
    };
    let cells = |v: &[(usize, usize)]| -> Vec<[usize; 2]> {
        v.iter().take(MAX_TRACE).map(|&(x, y)| [x, y]).collect()
    };
    let t0 = Instant::now();
    let mut extra = json!({});
    let (length, expansions, path, order) = match algo {
        "dstar-lite" => {
            let nav = navigate(&grid, start, goal, req.sensor)
                .map_err(|e| ApiError::bad(e.to_string()))?;
            let exp = nav.replans.iter().map(|r| r.expansions).sum();
            extra = json!({
                "replans": nav.replans.iter().map(|r| json!({
                    "position": [r.position.0, r.position.1],
                    "cost": finite(r.cost),
                    "expansions": r.expansions,
                })).collect::<Vec<_>>(),
            });
            (nav.reached.then_some(nav.length), exp, nav.path, Vec::new())
        }
        "dfs" => {
            let r = piano_search::dfs(
                &start,
                |&(x, y)| grid.neighbors(x, y, conn).into_iter().map(|(c, _)| c),
                |&c| c == goal,
            );
            let path = r.solution.map(|s| s.path).unwrap_or_default();
            let length = if path.is_empty() {
                None
            } else {
                grid.path_length(&path, conn)
            };
            (length, r.expansions, path, r.order)
        }
        _ => {
            let mut searcher = GridSearcher::new(&grid);
            searcher.record_order = true;
            let r: GridResult = match algo {
                "astar" => searcher.astar(&grid, start, goal, conn, Heuristic::natural(conn), 1.0),
                "dijkstra" => searcher.astar(&grid, start, goal, conn, Heuristic::Zero, 1.0),
                "wastar" => searcher.astar(
                    &grid,
                    start,
                    goal,
                    conn,
                    Heuristic::natural(conn),
                    req.weight,
                ),
                "bfs" => searcher.bfs(&grid, start, goal, conn),
                "jps-plus" => {
                    let table = piano_search::jps::JumpTable::new(&grid)
                        .map_err(|e| ApiError::bad(e.to_string()))?;
                    searcher.jps_plus(&table, start, goal)
                }
                _ => searcher.jps(&grid, start, goal),
            }
            .map_err(|e| ApiError::bad(e.to_string()))?;
            (
                r.cost(),
                r.expansions,
                r.path.map(|p| p.cells).unwrap_or_default(),
                r.order,
            )
        }
    };
    let search_time_s = t0.elapsed().as_secs_f64();
    let mut out = json!({
        "algorithm": algo,
        "connectivity": if req.four { 4 } else { 8 },
        "width": grid.width(),
        "height": grid.height(),
        "start": req.start,
        "goal": req.goal,
        "length": length,
        "expansions": expansions,
        "path": cells(&path),
        "order": cells(&order),
        "order_truncated": order.len() > MAX_TRACE,
        "search_time_s": search_time_s,
    });
    if let (Value::Object(o), Value::Object(e)) = (&mut out, extra) {
        o.extend(e);
    }
    Ok(out)
}

/// A number for JSON: infinities and NaN become `null`.
fn finite(v: f64) -> Option<f64> {
    v.is_finite().then_some(v)
}
