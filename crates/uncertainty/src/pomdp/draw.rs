//! Pictures: the α-vectors of a two-state model, and bounds over solver time.

use crate::mdp::grid_world::escape;
use crate::pomdp::{AlphaPolicy, Pomdp, TracePoint};
use std::fmt::Write as _;

const COLOURS: [&str; 8] = [
    "#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#e377c2", "#17becf",
];

fn nice_range(lo: f64, hi: f64) -> (f64, f64) {
    if !(lo.is_finite() && hi.is_finite()) {
        return (0.0, 1.0);
    }
    if hi - lo < 1e-9 {
        return (lo - 1.0, hi + 1.0);
    }
    let pad = (hi - lo) * 0.05;
    (lo - pad, hi + pad)
}

/// The value function of a two-state POMDP over the belief `b(second state)` ∈ [0, 1]:
/// every α-vector as a line coloured by its action, their upper envelope (the value
/// function, piecewise linear and convex) in black. `None` unless the model has exactly
/// two states.
pub fn alpha_vectors_svg(pomdp: &Pomdp, policy: &AlphaPolicy, title: &str) -> Option<String> {
    if pomdp.num_states() != 2 || policy.vectors.is_empty() {
        return None;
    }
    let (w, h, left, right, top, bottom) = (640.0, 420.0, 70.0, 170.0, 40.0, 50.0);
    let (pw, ph) = (w - left - right, h - top - bottom);
    let lo = policy
        .vectors
        .iter()
        .flat_map(|v| v.values.iter().copied())
        .fold(f64::INFINITY, f64::min);
    let hi = policy
        .vectors
        .iter()
        .flat_map(|v| v.values.iter().copied())
        .fold(f64::NEG_INFINITY, f64::max);
    let (lo, hi) = nice_range(lo, hi);
    let x = |p: f64| left + p * pw;
    let y = |v: f64| top + (hi - v) / (hi - lo) * ph;
    let mut out = String::new();
    let _ = writeln!(
        out,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="sans-serif">"#
    );
    let _ = writeln!(out, r#"<rect width="{w}" height="{h}" fill="white"/>"#);
    let _ = writeln!(
        out,
        r#"<text x="{left}" y="24" font-size="15">{}</text>"#,
        escape(title)
    );
    let _ = writeln!(
        out,
        r##"<rect x="{left}" y="{top}" width="{pw}" height="{ph}" fill="none" stroke="#888"/>"##
    );
    for k in 0..=4 {
        let v = lo + (hi - lo) * k as f64 / 4.0;
        let _ = writeln!(
            out,
            r##"<text x="{}" y="{:.1}" font-size="11" text-anchor="end" fill="#555">{v:.1}</text>"##,
            left - 6.0,
            y(v) + 4.0
        );
        let p = k as f64 / 4.0;
        let _ = writeln!(
            out,
            r##"<text x="{:.1}" y="{}" font-size="11" text-anchor="middle" fill="#555">{p:.2}</text>"##,
            x(p),
            top + ph + 16.0
        );
    }
    let names = pomdp.state_names();
    let _ = writeln!(
        out,
        r#"<text x="{:.1}" y="{}" font-size="12" text-anchor="middle">belief b({}) (b({}) = 1 − b({}))</text>"#,
        left + pw / 2.0,
        h - 12.0,
        escape(&names[1]),
        escape(&names[0]),
        escape(&names[1])
    );
    for v in &policy.vectors {
        let c = COLOURS[v.action % COLOURS.len()];
        let _ = writeln!(
            out,
            r#"<line x1="{:.1}" y1="{:.1}" x2="{:.1}" y2="{:.1}" stroke="{c}" stroke-width="1.2" opacity="0.7"/>"#,
            x(0.0),
            y(v.values[0]),
            x(1.0),
            y(v.values[1])
        );
    }
    let mut pts = String::new();
    for k in 0..=200 {
        let p = k as f64 / 200.0;
        let val = policy
            .vectors
            .iter()
            .map(|v| (1.0 - p) * v.values[0] + p * v.values[1])
            .fold(f64::NEG_INFINITY, f64::max);
        let _ = write!(pts, "{:.1},{:.1} ", x(p), y(val));
    }
    let _ = writeln!(
        out,
        r#"<polyline points="{pts}" fill="none" stroke="black" stroke-width="2.5"/>"#
    );
    let mut actions: Vec<usize> = policy.vectors.iter().map(|v| v.action).collect();
    actions.sort_unstable();
    actions.dedup();
    for (i, &a) in actions.iter().enumerate() {
        let ly = top + 10.0 + i as f64 * 18.0;
        let lx = left + pw + 15.0;
        let _ = writeln!(
            out,
            r#"<line x1="{lx}" y1="{ly}" x2="{}" y2="{ly}" stroke="{}" stroke-width="3"/>"#,
            lx + 20.0,
            COLOURS[a % COLOURS.len()]
        );
        let _ = writeln!(
            out,
            r#"<text x="{}" y="{}" font-size="12">{}</text>"#,
            lx + 26.0,
            ly + 4.0,
            escape(&pomdp.action_names()[a])
        );
    }
    let ly = top + 10.0 + actions.len() as f64 * 18.0;
    let lx = left + pw + 15.0;
    let _ = writeln!(
        out,
        r#"<line x1="{lx}" y1="{ly}" x2="{}" y2="{ly}" stroke="black" stroke-width="3"/>"#,
        lx + 20.0
    );
    let _ = writeln!(
        out,
        r#"<text x="{}" y="{}" font-size="12">V(b) = max α·b</text>"#,
        lx + 26.0,
        ly + 4.0
    );
    out.push_str("</svg>\n");
    Some(out)
}

/// Lower and upper bounds at b₀ over solver time, one colour per labelled trace (solid:
/// lower bound, dashed: upper bound).
pub fn bounds_svg(traces: &[(&str, &[TracePoint])], title: &str) -> String {
    let (w, h, left, right, top, bottom) = (680.0, 420.0, 70.0, 170.0, 40.0, 50.0);
    let (pw, ph) = (w - left - right, h - top - bottom);
    let values = traces
        .iter()
        .flat_map(|(_, t)| t.iter().flat_map(|p| [p.lower_bound, p.upper_bound]))
        .flatten();
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for v in values {
        lo = lo.min(v);
        hi = hi.max(v);
    }
    let (lo, hi) = nice_range(lo, hi);
    let tmax = traces
        .iter()
        .flat_map(|(_, t)| t.iter().map(|p| p.time_s))
        .fold(0.0, f64::max)
        .max(1e-3);
    let x = |t: f64| left + (t / tmax) * pw;
    let y = |v: f64| top + (hi - v) / (hi - lo) * ph;
    let mut out = String::new();
    let _ = writeln!(
        out,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="sans-serif">"#
    );
    let _ = writeln!(out, r#"<rect width="{w}" height="{h}" fill="white"/>"#);
    let _ = writeln!(
        out,
        r#"<text x="{left}" y="24" font-size="15">{}</text>"#,
        escape(title)
    );
    let _ = writeln!(
        out,
        r##"<rect x="{left}" y="{top}" width="{pw}" height="{ph}" fill="none" stroke="#888"/>"##
    );
    for k in 0..=4 {
        let v = lo + (hi - lo) * k as f64 / 4.0;
        let _ = writeln!(
            out,
            r##"<text x="{}" y="{:.1}" font-size="11" text-anchor="end" fill="#555">{v:.3}</text>"##,
            left - 6.0,
            y(v) + 4.0
        );
        let t = tmax * k as f64 / 4.0;
        let _ = writeln!(
            out,
            r##"<text x="{:.1}" y="{}" font-size="11" text-anchor="middle" fill="#555">{t:.2}</text>"##,
            x(t),
            top + ph + 16.0
        );
    }
    let _ = writeln!(
        out,
        r#"<text x="{:.1}" y="{}" font-size="12" text-anchor="middle">solver time (s)</text>"#,
        left + pw / 2.0,
        h - 12.0
    );
    for (i, (label, trace)) in traces.iter().enumerate() {
        let c = COLOURS[i % COLOURS.len()];
        for (upper, dash) in [(false, ""), (true, r#" stroke-dasharray="6,4""#)] {
            let mut pts = String::new();
            let mut last: Option<f64> = None;
            for p in trace.iter() {
                let Some(v) = (if upper { p.upper_bound } else { p.lower_bound }) else {
                    continue;
                };
                if let Some(prev) = last {
                    let _ = write!(pts, "{:.1},{:.1} ", x(p.time_s), y(prev));
                }
                let _ = write!(pts, "{:.1},{:.1} ", x(p.time_s), y(v));
                last = Some(v);
            }
            if !pts.is_empty() {
                let _ = writeln!(
                    out,
                    r#"<polyline points="{pts}" fill="none" stroke="{c}" stroke-width="2"{dash}/>"#
                );
            }
        }
        let ly = top + 10.0 + i as f64 * 18.0;
        let lx = left + pw + 15.0;
        let _ = writeln!(
            out,
            r#"<line x1="{lx}" y1="{ly}" x2="{}" y2="{ly}" stroke="{c}" stroke-width="3"/>"#,
            lx + 20.0
        );
        let _ = writeln!(
            out,
            r#"<text x="{}" y="{}" font-size="12">{}</text>"#,
            lx + 26.0,
            ly + 4.0,
            escape(label)
        );
    }
    let ly = top + 10.0 + traces.len() as f64 * 18.0 + 8.0;
    let lx = left + pw + 15.0;
    let _ = writeln!(
        out,
        r##"<text x="{lx}" y="{ly}" font-size="11" fill="#555">solid: lower bound</text>"##
    );
    let _ = writeln!(
        out,
        r##"<text x="{lx}" y="{}" font-size="11" fill="#555">dashed: upper bound</text>"##,
        ly + 15.0
    );
    out.push_str("</svg>\n");
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pomdp::examples::tiger;
    use crate::pomdp::{AlphaVector, TracePoint};

    #[test]
    fn pictures_have_their_parts() {
        let p = tiger();
        let pol = AlphaPolicy::new(vec![
            AlphaVector {
                action: 0,
                values: vec![19.0, 19.0],
            },
            AlphaVector {
                action: 1,
                values: vec![-81.0, 28.0],
            },
        ]);
        let svg = alpha_vectors_svg(&p, &pol, "tiger").unwrap();
        assert_eq!(svg.matches("<line").count(), 2 + 3);
        assert!(svg.contains("open-left") && svg.contains("<polyline"));
        let t = [TracePoint {
            time_s: 0.0,
            lower_bound: Some(-20.0),
            upper_bound: Some(87.0),
            iterations: 0,
            vectors: 3,
        }];
        let svg = bounds_svg(&[("sarsop", &t)], "tiger");
        assert_eq!(svg.matches("<polyline").count(), 2);
    }
}
