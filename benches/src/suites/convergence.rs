//! Anytime planners in the geometric suites: cost-versus-time convergence plots and the
//! table that compares piano's best cost over time with the peer's.
//!
//! A run's best cost is a step function of time (its [`ProgressPoint`]s, or the OMPL
//! log's progress properties); at a time `t` a run that has no solution yet counts as an
//! infinite cost. Medians and quartiles over the runs are taken at each time, so a median
//! is finite once more than half the runs have a solution.
//!
//! `--suite convergence` runs the asymptotically optimal planners (all five of
//! piano-optimal unless `--planners` says otherwise) and writes, per problem, the
//! convergence plot `<problem>_convergence.svg`, the OMPL log with `best cost REAL`
//! progress properties (Planner Arena draws its progress plots from them) and the table
//! of costs at 1 s and at the limit:
//!
//! ```text
//! cargo xtask bench --suite convergence --runs 10 --time-limit 10      # fixtures/visgraph
//! cargo xtask bench --suite convergence --data ../shared/benchmarks/omplapp \
//!     --problems RandomPolygons,Maze,BugTrap,cubicles --runs 5 --time-limit 10 \
//!     --peer /tmp/ompl-bench/ompl_bench                                # side by side with OMPL
//! ```
//!
//! With `--data` pointing at OMPL.app's problems it runs those (the OMPL harness runs
//! OMPL's RRTstar, InformedRRTstar, PRMstar, BITstar and FMT on them with `--peer`);
//! otherwise the project's planar fixtures `fixtures/visgraph/` (or `--data DIR` of
//! scene files), whose exact optima the certified-gap tests know.
//!
//! [`ProgressPoint`]: piano_sampling::ProgressPoint

use super::geometric::{BenchProblem, PeerResult, RunRecord, run_suite};
use crate::BenchArgs;
use crate::report::markdown_table;
use piano_cspace::Real;
use std::fmt::Write as _;
use std::path::PathBuf;

/// The planners the suite runs by default (piano-optimal's, in its registry's order).
pub const OPTIMAL_PLANNERS: &[&str] = &[
    "rrt-star",
    "informed-rrt-star",
    "prm-star",
    "bit-star",
    "fmt-star",
];

/// Runs the suite.
pub fn run(args: &BenchArgs) -> Result<(), String> {
    let mut args = args.clone();
    if args.planners.is_empty() {
        args.planners = OPTIMAL_PLANNERS.iter().map(|p| p.to_string()).collect();
    }
    match &args.data {
        Some(d) if d.join("problems.json").exists() => super::omplapp::run_as("convergence", &args),
        data => {
            let dir = data.clone().unwrap_or_else(|| {
                PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../fixtures/visgraph")
            });
            let problems = super::scenes::load(&dir, &args.problems)?;
            run_suite("convergence", &problems, &args, &|_, _| None, &|_, _| None)
        }
    }
}

/// A run's best-cost history: `(seconds, cost)` pairs in time order.
pub type History = Vec<(Real, Real)>;

/// The history of one piano run.
pub fn history(r: &RunRecord) -> History {
    r.progress.iter().map(|p| (p.time, p.best_cost)).collect()
}

/// The best cost of a run at time `t` (infinite before its first solution).
pub fn cost_at(h: &[(Real, Real)], t: Real) -> Real {
    h.iter()
        .take_while(|(time, _)| *time <= t)
        .map(|(_, c)| *c)
        .fold(Real::INFINITY, Real::min)
}

/// The first time a run's cost is at most `target` (infinite if never).
pub fn time_to(h: &[(Real, Real)], target: Real) -> Real {
    h.iter()
        .find(|(_, c)| *c <= target)
        .map_or(Real::INFINITY, |(t, _)| *t)
}

/// The `p`-quantile (0..1) of values that may be infinite, by linear interpolation
/// between order statistics (infinite where either neighbour is).
pub fn quantile(values: &[Real], p: Real) -> Option<Real> {
    if values.is_empty() {
        return None;
    }
    let mut v = values.to_vec();
    v.sort_by(Real::total_cmp);
    let x = p * (v.len() - 1) as Real;
    let (lo, hi) = (x.floor() as usize, x.ceil() as usize);
    if v[lo].is_infinite() || v[hi].is_infinite() {
        return Some(Real::INFINITY);
    }
    Some(v[lo] + (v[hi] - v[lo]) * (x - lo as Real))
}

fn fmt_cost(c: Option<Real>) -> String {
    match c {
        Some(c) if c.is_finite() => format!("{c:.2}"),
        Some(_) => "∞".into(),
        None => "–".into(),
    }
}

fn fmt_ratio(a: Option<Real>, b: Option<Real>) -> String {
    match (a, b) {
        (Some(a), Some(b)) if a.is_finite() && b.is_finite() && b > 0.0 => format!("{:.3}", a / b),
        (Some(a), Some(b)) if a.is_finite() && b.is_infinite() => "piano only".into(),
        _ => "–".into(),
    }
}

/// The times at which the table reports costs: 1 s (when the limit allows) and the limit.
fn checkpoints(limit: Real) -> Vec<Real> {
    let mut t = vec![];
    if limit > 1.0 {
        t.push(1.0);
    }
    t.push(limit);
    t
}

/// The Markdown comparison of best costs over time, one row per problem and planner.
pub fn table(
    problems: &[BenchProblem],
    planners: &[String],
    records: &[RunRecord],
    peers: &[(String, String, PeerResult)],
    limit: Real,
) -> String {
    let times = checkpoints(limit);
    let mut header: Vec<String> = vec!["problem".into(), "planner".into()];
    for &t in &times {
        header.push(format!("piano cost @{t} s"));
        header.push(format!("OMPL cost @{t} s"));
        header.push(format!("piano/OMPL @{t} s"));
    }
    header.push(format!("piano time to OMPL's {limit} s median"));
    header.push("time ratio (≤ 0.333 asked)".into());
    let mut rows = Vec::new();
    for p in problems {
        for planner in planners {
            let runs: Vec<History> = records
                .iter()
                .filter(|r| r.problem == p.name && r.planner == *planner)
                .map(history)
                .collect();
            if runs.iter().all(|h| h.is_empty()) {
                continue;
            }
            let peer = peers
                .iter()
                .find(|(n, pl, _)| *n == p.name && pl == planner)
                .map(|(_, _, r)| r);
            let mut row = vec![p.name.clone(), planner.clone()];
            for &t in &times {
                let ours: Vec<Real> = runs.iter().map(|h| cost_at(h, t)).collect();
                let mine = quantile(&ours, 0.5);
                let theirs = peer.and_then(|r| {
                    let v: Vec<Real> = r.progress.iter().map(|h| cost_at(h, t)).collect();
                    quantile(&v, 0.5)
                });
                row.push(fmt_cost(mine));
                row.push(fmt_cost(theirs));
                row.push(fmt_ratio(mine, theirs));
            }
            let target = peer.and_then(|r| {
                let v: Vec<Real> = r.progress.iter().map(|h| cost_at(h, limit)).collect();
                quantile(&v, 0.5)
            });
            match target {
                Some(target) if target.is_finite() => {
                    let reach: Vec<Real> = runs.iter().map(|h| time_to(h, target)).collect();
                    let t = quantile(&reach, 0.5);
                    row.push(match t {
                        Some(t) if t.is_finite() => format!("{t:.3} s"),
                        _ => "not reached".into(),
                    });
                    row.push(match t {
                        Some(t) if t.is_finite() => format!("{:.3}", t / limit),
                        _ => "–".into(),
                    });
                }
                _ => {
                    row.push("–".into());
                    row.push("–".into());
                }
            }
            rows.push(row);
        }
    }
    if rows.is_empty() {
        return String::new();
    }
    let header: Vec<&str> = header.iter().map(String::as_str).collect();
    let mut s = String::new();
    writeln!(s, "\n## Best cost over time (anytime planners)\n").unwrap();
    writeln!(
        s,
        "Median best cost over the runs at each time (∞: fewer than half the runs have a solution); OMPL's from its progress properties (sampled every 0.05 s; final solution length for planners without them). The last columns: the median time piano's runs take to reach OMPL's median cost at {limit} s, and that time over {limit} s.\n"
    )
    .unwrap();
    s.push_str(&markdown_table(&header, &rows));
    s
}

const COLOURS: &[&str] = &[
    "#d7301f", "#2171b5", "#238b45", "#6a51a3", "#cc4c02", "#737373", "#ae017e", "#0570b0",
];

/// The convergence plot of one problem: median best cost (line) and quartiles (band)
/// over time, log-scaled time axis, one colour per planner; OMPL's dashed.
pub fn plot(
    problem: &BenchProblem,
    planners: &[String],
    records: &[RunRecord],
    peers: &[(String, String, PeerResult)],
    limit: Real,
) -> String {
    let mut series: Vec<(String, Vec<History>, bool, &str)> = Vec::new();
    for (i, planner) in planners.iter().enumerate() {
        let colour = COLOURS[i % COLOURS.len()];
        let runs: Vec<History> = records
            .iter()
            .filter(|r| r.planner == *planner)
            .map(history)
            .collect();
        if runs.iter().any(|h| !h.is_empty()) {
            series.push((format!("piano {planner}"), runs, false, colour));
        }
        if let Some((_, _, peer)) = peers
            .iter()
            .find(|(n, pl, _)| *n == problem.name && pl == planner)
            && peer.progress.iter().any(|h| !h.is_empty())
        {
            series.push((
                format!("OMPL {planner}"),
                peer.progress.clone(),
                true,
                colour,
            ));
        }
    }
    let (w, h) = (760.0, 460.0);
    let (left, right, top, bottom) = (70.0, 200.0, 40.0, 50.0);
    let t_lo: Real = series
        .iter()
        .flat_map(|(_, runs, _, _)| runs.iter().filter_map(|r| r.first().map(|p| p.0)))
        .fold(limit, Real::min)
        .max(limit * 1e-5)
        .max(1e-4);
    let t_hi = limit.max(t_lo * 10.0);
    let grid: Vec<Real> = (0..=120)
        .map(|i| (t_lo.ln() + (t_hi.ln() - t_lo.ln()) * i as Real / 120.0).exp())
        .collect();
    // Quartiles per series and grid time.
    let bands: Vec<Vec<(Real, Real, Real)>> = series
        .iter()
        .map(|(_, runs, _, _)| {
            grid.iter()
                .map(|&t| {
                    let v: Vec<Real> = runs.iter().map(|r| cost_at(r, t)).collect();
                    (
                        quantile(&v, 0.25).unwrap_or(Real::INFINITY),
                        quantile(&v, 0.5).unwrap_or(Real::INFINITY),
                        quantile(&v, 0.75).unwrap_or(Real::INFINITY),
                    )
                })
                .collect()
        })
        .collect();
    let finite: Vec<Real> = bands
        .iter()
        .flat_map(|b| b.iter().flat_map(|&(a, m, c)| [a, m, c]))
        .filter(|x| x.is_finite())
        .collect();
    let (c_lo, c_hi) = match (
        finite.iter().copied().reduce(Real::min),
        finite.iter().copied().reduce(Real::max),
    ) {
        (Some(a), Some(b)) if b > a => (a - 0.05 * (b - a), b + 0.05 * (b - a)),
        (Some(a), _) => (a * 0.95, a * 1.05 + 1e-9),
        _ => (0.0, 1.0),
    };
    let x = |t: Real| left + (w - left - right) * (t.ln() - t_lo.ln()) / (t_hi.ln() - t_lo.ln());
    let y = |c: Real| top + (h - top - bottom) * (1.0 - (c - c_lo) / (c_hi - c_lo));
    let mut s = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w}\" height=\"{h}\" viewBox=\"0 0 {w} {h}\" font-family=\"sans-serif\">\n<rect width=\"{w}\" height=\"{h}\" fill=\"white\"/>\n"
    );
    writeln!(
        s,
        "<text x=\"10\" y=\"22\" font-size=\"14\">{}: best cost over time (median, quartile band; {} runs per planner)</text>",
        problem.name,
        series.first().map_or(0, |s| s.1.len())
    )
    .unwrap();
    // Axes and ticks.
    writeln!(
        s,
        "<rect x=\"{left}\" y=\"{top}\" width=\"{}\" height=\"{}\" fill=\"none\" stroke=\"#999\"/>",
        w - left - right,
        h - top - bottom
    )
    .unwrap();
    let mut tick = 10f64.powf(t_lo.log10().floor());
    while tick <= t_hi * 1.0001 {
        if tick >= t_lo * 0.9999 {
            let xt = x(tick);
            writeln!(s, "<line x1=\"{xt:.1}\" x2=\"{xt:.1}\" y1=\"{top}\" y2=\"{}\" stroke=\"#eee\"/><text x=\"{:.1}\" y=\"{}\" font-size=\"11\">{tick}</text>", h - bottom, xt - 8.0, h - bottom + 16.0).unwrap();
        }
        tick *= 10.0;
    }
    writeln!(
        s,
        "<text x=\"{:.1}\" y=\"{}\" font-size=\"12\">time (s, log scale)</text>",
        left + 0.4 * (w - left - right),
        h - 12.0
    )
    .unwrap();
    for i in 0..=5 {
        let c = c_lo + (c_hi - c_lo) * i as Real / 5.0;
        let yc = y(c);
        writeln!(s, "<line x1=\"{left}\" x2=\"{}\" y1=\"{yc:.1}\" y2=\"{yc:.1}\" stroke=\"#eee\"/><text x=\"8\" y=\"{:.1}\" font-size=\"11\">{c:.2}</text>", w - right, yc + 4.0).unwrap();
    }
    for ((label, _, peer, colour), band) in series.iter().zip(&bands) {
        // The quartile band where both quartiles are finite.
        let pts: Vec<(Real, Real, Real)> = grid
            .iter()
            .zip(band)
            .filter(|(_, (a, _, c))| a.is_finite() && c.is_finite())
            .map(|(&t, &(a, _, c))| (t, a, c))
            .collect();
        if pts.len() > 1 {
            let mut d = String::new();
            for (i, (t, a, _)) in pts.iter().enumerate() {
                write!(
                    d,
                    "{}{:.1},{:.1} ",
                    if i == 0 { "M" } else { "L" },
                    x(*t),
                    y(*a)
                )
                .unwrap();
            }
            for (t, _, c) in pts.iter().rev() {
                write!(d, "L{:.1},{:.1} ", x(*t), y(*c)).unwrap();
            }
            writeln!(
                s,
                "<path d=\"{d}Z\" fill=\"{colour}\" fill-opacity=\"0.12\" stroke=\"none\"/>"
            )
            .unwrap();
        }
        let mut d = String::new();
        let mut pen = false;
        for (&t, &(_, m, _)) in grid.iter().zip(band) {
            if m.is_finite() {
                write!(d, "{}{:.1},{:.1} ", if pen { "L" } else { "M" }, x(t), y(m)).unwrap();
                pen = true;
            } else {
                pen = false;
            }
        }
        let dash = if *peer {
            " stroke-dasharray=\"6 4\""
        } else {
            ""
        };
        writeln!(
            s,
            "<path d=\"{d}\" fill=\"none\" stroke=\"{colour}\" stroke-width=\"2\"{dash}/>"
        )
        .unwrap();
        let _ = label;
    }
    // Legend.
    for (i, (label, _, peer, colour)) in series.iter().enumerate() {
        let ly = top + 10.0 + 18.0 * i as Real;
        let lx = w - right + 12.0;
        let dash = if *peer {
            " stroke-dasharray=\"6 4\""
        } else {
            ""
        };
        writeln!(s, "<line x1=\"{lx}\" x2=\"{}\" y1=\"{ly}\" y2=\"{ly}\" stroke=\"{colour}\" stroke-width=\"2\"{dash}/><text x=\"{}\" y=\"{}\" font-size=\"11\">{label}</text>", lx + 24.0, lx + 30.0, ly + 4.0).unwrap();
    }
    s.push_str("</svg>\n");
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn step_functions_and_quantiles() {
        let h = vec![(0.5, 10.0), (2.0, 8.0)];
        assert_eq!(cost_at(&h, 0.1), Real::INFINITY);
        assert_eq!(cost_at(&h, 1.0), 10.0);
        assert_eq!(cost_at(&h, 5.0), 8.0);
        assert_eq!(time_to(&h, 9.0), 2.0);
        assert_eq!(time_to(&h, 7.0), Real::INFINITY);
        assert_eq!(quantile(&[1.0, Real::INFINITY, 3.0], 0.5), Some(3.0));
        assert_eq!(
            quantile(&[Real::INFINITY, Real::INFINITY, 3.0], 0.5),
            Some(Real::INFINITY)
        );
        assert_eq!(quantile(&[1.0, 2.0, 3.0, 4.0], 0.5), Some(2.5));
    }
}
