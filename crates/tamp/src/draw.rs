//! The storyboard: one panel per scene state (the start, then after each action), the
//! action's gripper path drawn in the panel it leads to.

use crate::scene::Rect;
use crate::solve::{Problem, RefinedStep, resting_boxes};
use crate::world::moving_boxes;
use std::fmt::Write as _;

const PALETTE: [&str; 8] = [
    "#4e79a7", "#f28e2b", "#59a14f", "#edc948", "#b07aa1", "#76b7b2", "#9c755f", "#bab0ac",
];

/// An SVG of the scene after each action of `steps` (the first panel: the start).
pub fn storyboard(p: &Problem, steps: &[RefinedStep]) -> String {
    let b = &p.scene.bounds;
    let (w, h) = (b.max[0] - b.min[0], b.max[1] - b.min[1].min(0.0) + 0.5);
    let scale = 40.0;
    let cols = 3usize;
    let panels = steps.len() + 1;
    let rows = panels.div_ceil(cols);
    let (pw, ph) = (w * scale + 20.0, h * scale + 40.0);
    let mut s = String::new();
    let _ = writeln!(
        s,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{:.0}" height="{:.0}" font-family="sans-serif" font-size="12">"#,
        pw * cols as f64,
        ph * rows as f64
    );
    let mut state = p.task.initial_state();
    let mut conf = p.scene.gripper.home;
    for k in 0..panels {
        if k > 0 {
            p.task.apply(steps[k - 1].op, &mut state);
            if let Some(last) = steps[k - 1].trajectory.last() {
                conf = *last;
            }
        }
        let world = p.world(&state);
        let (ox, oy) = ((k % cols) as f64 * pw + 10.0, (k / cols) as f64 * ph + 20.0);
        let tx = |x: f64| ox + (x - b.min[0]) * scale;
        let ty = |y: f64| oy + (b.max[1] - y) * scale;
        let rect = |s: &mut String, r: &Rect, fill: &str, extra: &str| {
            let _ = writeln!(
                s,
                r#"<rect x="{:.1}" y="{:.1}" width="{:.1}" height="{:.1}" fill="{fill}" {extra}/>"#,
                tx(r.min[0]),
                ty(r.max[1]),
                (r.max[0] - r.min[0]) * scale,
                (r.max[1] - r.min[1]) * scale
            );
        };
        let title = if k == 0 {
            "start".to_string()
        } else {
            format!("{k}. {}", steps[k - 1].action)
        };
        let _ = writeln!(
            s,
            r#"<text x="{:.1}" y="{:.1}">{title}</text>"#,
            ox,
            oy - 6.0
        );
        let _ = writeln!(
            s,
            r##"<rect x="{:.1}" y="{:.1}" width="{:.1}" height="{:.1}" fill="none" stroke="#ccc"/>"##,
            ox,
            oy,
            w * scale,
            h * scale
        );
        for (name, r) in &p.scene.regions {
            let fill = if name.eq_ignore_ascii_case("red") {
                "#e15759"
            } else {
                "#999"
            };
            rect(
                &mut s,
                &Rect {
                    min: [r[0], -0.15],
                    max: [r[1], 0.0],
                },
                fill,
                "",
            );
        }
        for o in &p.scene.obstacles {
            rect(
                &mut s,
                &Rect {
                    min: o.min,
                    max: o.max,
                },
                "#555",
                "",
            );
        }
        for (i, r) in resting_boxes(p, &world).iter().enumerate() {
            if let Some(r) = r {
                rect(&mut s, r, PALETTE[i % PALETTE.len()], r#"stroke="black""#);
                let _ = writeln!(
                    s,
                    r#"<text x="{:.1}" y="{:.1}" text-anchor="middle">{}</text>"#,
                    tx((r.min[0] + r.max[0]) / 2.0),
                    ty((r.min[1] + r.max[1]) / 2.0) + 4.0,
                    p.blocks[i]
                );
            }
        }
        let boxes = moving_boxes(&p.scene, &p.sizes, world.held, conf);
        rect(&mut s, &boxes[0], "#333", "");
        if let (Some(r), Some(bi)) = (boxes.get(1), world.held) {
            rect(&mut s, r, PALETTE[bi % PALETTE.len()], r#"stroke="black""#);
        }
        if k > 0 && steps[k - 1].trajectory.len() > 1 {
            let pts: Vec<String> = steps[k - 1]
                .trajectory
                .iter()
                .map(|q| format!("{:.1},{:.1}", tx(q[0]), ty(q[1])))
                .collect();
            let _ = writeln!(
                s,
                r##"<polyline points="{}" fill="none" stroke="#e15759" stroke-width="2" stroke-dasharray="4 3"/>"##,
                pts.join(" ")
            );
        }
    }
    s.push_str("</svg>\n");
    s
}
