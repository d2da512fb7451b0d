//! `POST /api/grid`: a grid search on a Moving AI map sent as text, with the expansion
//! order for the page to animate; `GET /api/maps[/NAME]`: the bundled fixture maps.

use super::{ApiError, App, parse_body};
use axum::body::Bytes;
use axum::extract::rejection::BytesRejection;
use axum::extract::{Path as UrlPath, State};
use axum::http::{StatusCode, header};
use axum::response::{IntoResponse, Response};
use piano_search::dstar_lite::DStarLite;
use piano_search::grid::{Connectivity, Grid, GridResult, GridSearcher, Heuristic, SQRT2};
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
    /// D* Lite: changes of the true map while the robot drives.
    #[serde(default)]
    edits: Vec<MapEdit>,
}

/// A change of the true map while D* Lite's robot drives: once the robot has made `step`
/// moves, before it senses there, `cell` becomes blocked (or free).
#[derive(Clone, Copy, Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct MapEdit {
    /// The robot's moves so far when the change happens (0: before it starts).
    step: usize,
    /// The cell `[x, y]`.
    cell: [usize; 2],
    /// Blocked (true) or free (false).
    #[serde(default = "yes")]
    blocked: bool,
}

fn yes() -> bool {
    true
}

/// The most map edits one request may carry.
const MAX_EDITS: usize = 10_000;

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
    if !req.edits.is_empty() && algo != "dstar-lite" {
        return Err(ApiError::bad(format!(
            "field edits: only dstar-lite drives while the map changes, not {algo}"
        )));
    }
    if req.edits.len() > MAX_EDITS {
        return Err(ApiError::bad(format!(
            "field edits: {} edits is more than the playground's {MAX_EDITS}",
            req.edits.len()
        )));
    }
    for (i, e) in req.edits.iter().enumerate() {
        let [x, y] = e.cell;
        if !grid.in_bounds(x, y) {
            return Err(ApiError::bad(format!(
                "field edits[{i}].cell: {x},{y} is outside the {} x {} grid",
                grid.width(),
                grid.height()
            )));
        }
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
            let nav = drive(&grid, start, goal, req.sensor, &req.edits)?;
            let exp = nav.replans.iter().map(|r| r.expansions).sum();
            extra = json!({
                "replans": nav.replans.iter().map(|r| json!({
                    "step": r.step,
                    "position": [r.position.0, r.position.1],
                    "cost": finite(r.cost),
                    "expansions": r.expansions,
                    "plan": cells(&r.plan),
                })).collect::<Vec<_>>(),
                "edits_applied": nav.applied,
                "edits_ignored": nav.ignored,
                "reached": nav.reached,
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

/// One (re)planning of [`drive`]'s robot.
struct Repair {
    /// The robot's moves so far.
    step: usize,
    /// Where it was.
    position: (usize, usize),
    /// The optimal cost to the goal on the map it knew then (∞: unreachable).
    cost: f64,
    /// Expansions of the repair.
    expansions: usize,
    /// The path it planned then, from its cell to the goal.
    plan: Vec<(usize, usize)>,
}

/// What [`drive`]'s robot did.
struct Drive {
    path: Vec<(usize, usize)>,
    length: f64,
    reached: bool,
    replans: Vec<Repair>,
    /// Edits that changed the true map.
    applied: usize,
    /// Edits that were not made: blocking the robot's own cell (it stands there) or the
    /// goal, or cells already as asked.
    ignored: usize,
}

/// A robot on the true map `truth` that knows nothing at first (every cell assumed
/// free), senses the cells within Chebyshev distance `sensor` after each move, and
/// replans with D* Lite (piano-search's `DStarLite`, repaired, not searched afresh),
/// while `edits` change the true map under it. Without edits this is
/// `piano_search::dstar_lite::navigate` (the same moves, replans and expansions), and
/// each repair also keeps the path planned then, for the page to show.
fn drive(
    truth: &Grid,
    start: (usize, usize),
    goal: (usize, usize),
    sensor: usize,
    edits: &[MapEdit],
) -> Result<Drive, ApiError> {
    let err = |e: piano_search::SearchError| ApiError::bad(e.to_string());
    let mut truth = truth.clone();
    let (w, h) = (truth.width(), truth.height());
    let r = sensor.min(w.max(h));
    let mut by_step: Vec<&MapEdit> = edits.iter().collect();
    by_step.sort_by_key(|e| e.step);
    let mut next_edit = 0;
    let (mut applied, mut ignored) = (0, 0);
    let mut apply = |truth: &mut Grid, step: usize, robot: (usize, usize)| {
        while next_edit < by_step.len() && by_step[next_edit].step <= step {
            let e = by_step[next_edit];
            next_edit += 1;
            let cell = (e.cell[0], e.cell[1]);
            let blocks_robot = e.blocked && (cell == robot || cell == goal);
            if blocks_robot || truth.is_free(cell.0, cell.1) != e.blocked {
                ignored += 1;
            } else {
                truth.set_free(cell.0, cell.1, !e.blocked);
                applied += 1;
            }
        }
    };
    let sense = |d: &mut DStarLite, truth: &Grid| -> Result<bool, ApiError> {
        let (x, y) = d.position();
        let mut changed = false;
        for yy in y.saturating_sub(r)..=(y + r).min(h - 1) {
            for xx in x.saturating_sub(r)..=(x + r).min(w - 1) {
                changed |= d.set_cell((xx, yy), truth.is_free(xx, yy)).map_err(err)?;
            }
        }
        Ok(changed)
    };
    apply(&mut truth, 0, start);
    let mut d = DStarLite::new(Grid::new(w, h), start, goal).map_err(err)?;
    sense(&mut d, &truth)?;
    let e = d.compute();
    let mut replans = vec![Repair {
        step: 0,
        position: start,
        cost: d.cost_to_goal(),
        expansions: e,
        plan: d.planned_path(),
    }];
    let mut path = vec![start];
    let mut length = 0.0;
    // navigate's guard (two moves per cell between map changes, one change per blocked
    // cell), with each edit able to cause one more change.
    let cells = w * h;
    let changes = cells - truth.free_count() + by_step.len() + 1;
    let limit = changes.saturating_mul(2 * cells + 2).min(MAX_TRACE);
    while d.position() != goal && path.len() < limit {
        let Some(next) = d.next_step() else { break };
        let here = d.position();
        length += if next.0 != here.0 && next.1 != here.1 {
            SQRT2
        } else {
            1.0
        };
        d.move_to(next).map_err(err)?;
        path.push(next);
        apply(&mut truth, path.len() - 1, next);
        if sense(&mut d, &truth)? {
            let e = d.compute();
            replans.push(Repair {
                step: path.len() - 1,
                position: next,
                cost: d.cost_to_goal(),
                expansions: e,
                plan: d.planned_path(),
            });
        }
    }
    Ok(Drive {
        reached: d.position() == goal,
        path,
        length,
        replans,
        applied,
        ignored,
    })
}
