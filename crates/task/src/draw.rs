//! Pictures: the search space of a small problem (Graphviz DOT or a self-contained SVG
//! with a layered layout), and the state sequence of a blocks-world plan as stacks.
//! Output is plain text, byte-stable for the same input.

use crate::search::SearchTrace;
use crate::task::{Task, has};
use std::collections::VecDeque;
use std::fmt::Write as _;

fn esc(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// The states along `plan`, the initial state first (`plan.len() + 1` bitsets).
pub fn plan_states(task: &Task, plan: &[usize]) -> Vec<Vec<u64>> {
    let mut s = task.initial_state();
    let mut out = vec![s.clone()];
    for &o in plan {
        task.apply(o, &mut s);
        out.push(s.clone());
    }
    out
}

/// The recorded search space in Graphviz DOT: one node per state (labelled with its
/// true facts and h), one edge per generated transition (labelled with the operator);
/// the plan's states and edges in red, expanded states filled.
pub fn search_dot(task: &Task, trace: &SearchTrace) -> String {
    let mut out = String::new();
    let _ = writeln!(
        out,
        "digraph search {{\n  rankdir=TB;\n  node [shape=box, fontsize=9, fontname=\"Helvetica\"];\n  edge [fontsize=8];"
    );
    let on_plan = |i: u32| trace.plan_states.contains(&i);
    let expanded: std::collections::HashSet<u32> = trace.expanded.iter().copied().collect();
    for (i, s) in trace.states.iter().enumerate() {
        let facts = task.describe_state(s).join("\\n");
        let h = trace
            .h
            .get(i)
            .copied()
            .flatten()
            .map_or("?".to_string(), |h| h.to_string());
        let mut attrs = String::new();
        if expanded.contains(&(i as u32)) {
            attrs.push_str(", style=filled, fillcolor=\"#e8e8e8\"");
        }
        if on_plan(i as u32) {
            attrs.push_str(", color=red, penwidth=2");
        }
        let _ = writeln!(
            out,
            "  s{i} [label=\"s{i}  h={h}\\n{}\"{attrs}];",
            facts.replace('"', "\\\"")
        );
    }
    let plan_edge = |a: u32, b: u32| trace.plan_states.windows(2).any(|w| w[0] == a && w[1] == b);
    for &(a, b, o) in &trace.edges {
        let style = if plan_edge(a, b) {
            ", color=red, penwidth=2"
        } else {
            ""
        };
        let _ = writeln!(
            out,
            "  s{a} -> s{b} [label=\"{}\"{style}];",
            task.operators[o as usize].name
        );
    }
    out.push_str("}\n");
    out
}

/// The recorded search space as an SVG: states in layers by their distance from the
/// initial state in the recorded graph, the plan in red, expanded states grey, each node
/// labelled with its heuristic value. At most `max_nodes` states are drawn.
pub fn search_svg(task: &Task, trace: &SearchTrace, max_nodes: usize) -> String {
    let n = trace.states.len().min(max_nodes);
    let mut adj = vec![Vec::new(); n];
    for &(a, b, _) in &trace.edges {
        if (a as usize) < n && (b as usize) < n {
            adj[a as usize].push(b as usize);
        }
    }
    let mut depth = vec![usize::MAX; n];
    let mut q = VecDeque::new();
    if n > 0 {
        depth[0] = 0;
        q.push_back(0);
    }
    while let Some(u) = q.pop_front() {
        for &v in &adj[u] {
            if depth[v] == usize::MAX {
                depth[v] = depth[u] + 1;
                q.push_back(v);
            }
        }
    }
    let max_depth = depth
        .iter()
        .copied()
        .filter(|&d| d != usize::MAX)
        .max()
        .unwrap_or(0);
    let mut layers: Vec<Vec<usize>> = vec![Vec::new(); max_depth + 1];
    for (i, &d) in depth.iter().enumerate() {
        if d != usize::MAX {
            layers[d].push(i);
        }
    }
    let widest = layers.iter().map(Vec::len).max().unwrap_or(1).max(1);
    let (dx, dy, r) = (34.0, 70.0, 11.0);
    let width = (widest as f64 * dx + 80.0).max(640.0);
    let height = (max_depth + 1) as f64 * dy + 90.0;
    let mut pos = vec![(0.0f64, 0.0f64); n];
    for (d, layer) in layers.iter().enumerate() {
        let w = layer.len() as f64 * dx;
        for (k, &i) in layer.iter().enumerate() {
            pos[i] = (
                (width - w) / 2.0 + (k as f64 + 0.5) * dx,
                60.0 + d as f64 * dy,
            );
        }
    }
    let on_plan: std::collections::HashSet<u32> = trace.plan_states.iter().copied().collect();
    let expanded: std::collections::HashSet<u32> = trace.expanded.iter().copied().collect();
    let plan_edge = |a: u32, b: u32| trace.plan_states.windows(2).any(|w| w[0] == a && w[1] == b);
    let mut out = String::new();
    let _ = writeln!(
        out,
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{width:.0}\" height=\"{height:.0}\" viewBox=\"0 0 {width:.0} {height:.0}\" font-family=\"Helvetica, Arial, sans-serif\">"
    );
    let _ = writeln!(out, "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>");
    let _ = writeln!(
        out,
        "<text x=\"10\" y=\"20\" font-size=\"13\">{} / {}: {} states, {} expanded (grey), plan in red; numbers are h</text>",
        esc(&task.domain),
        esc(&task.problem),
        n,
        trace.expanded.len()
    );
    for &(a, b, o) in &trace.edges {
        let (a, b) = (a as usize, b as usize);
        if a >= n || b >= n || depth[a] == usize::MAX || depth[b] == usize::MAX {
            continue;
        }
        let red = plan_edge(a as u32, b as u32);
        let (c, w) = if red {
            ("#d62728", 2.5)
        } else {
            ("#9a9a9a", 0.8)
        };
        let _ = writeln!(
            out,
            "<line x1=\"{:.1}\" y1=\"{:.1}\" x2=\"{:.1}\" y2=\"{:.1}\" stroke=\"{c}\" stroke-width=\"{w}\"><title>{}</title></line>",
            pos[a].0,
            pos[a].1,
            pos[b].0,
            pos[b].1,
            esc(&task.operators[o as usize].name)
        );
    }
    for i in 0..n {
        if depth[i] == usize::MAX {
            continue;
        }
        let fill = if expanded.contains(&(i as u32)) {
            "#dddddd"
        } else {
            "#ffffff"
        };
        let stroke = if on_plan.contains(&(i as u32)) {
            "#d62728"
        } else {
            "#444444"
        };
        let sw = if on_plan.contains(&(i as u32)) {
            2.5
        } else {
            1.0
        };
        let h = trace
            .h
            .get(i)
            .copied()
            .flatten()
            .map_or(String::new(), |h| h.to_string());
        let facts = esc(&task.describe_state(&trace.states[i]).join(" "));
        let _ = writeln!(
            out,
            "<g><title>s{i}: {facts}</title><circle cx=\"{:.1}\" cy=\"{:.1}\" r=\"{r}\" fill=\"{fill}\" stroke=\"{stroke}\" stroke-width=\"{sw}\"/><text x=\"{:.1}\" y=\"{:.1}\" font-size=\"9\" text-anchor=\"middle\">{h}</text></g>",
            pos[i].0,
            pos[i].1,
            pos[i].0,
            pos[i].1 + 3.0
        );
    }
    out.push_str("</svg>\n");
    out
}

/// Is this a blocks-world task (predicates `on`/2 and `ontable`/1)?
pub fn is_blocks_world(task: &Task) -> bool {
    let has_pred = |p: &str, k: usize| task.fact_atoms.iter().any(|(q, a)| q == p && a.len() == k);
    has_pred("on", 2) && has_pred("ontable", 1)
}

/// The stacks of a blocks-world state: each stack bottom first, sorted by bottom block;
/// and the block held, if any.
pub fn blocks_stacks(task: &Task, s: &[u64]) -> (Vec<Vec<String>>, Option<String>) {
    let mut on: Vec<(String, String)> = Vec::new();
    let mut table: Vec<String> = Vec::new();
    let mut held = None;
    for (f, (p, a)) in task.fact_atoms.iter().enumerate() {
        if !has(s, f as u32) {
            continue;
        }
        match (p.as_str(), a.len()) {
            ("on", 2) => on.push((a[0].clone(), a[1].clone())),
            ("ontable", 1) => table.push(a[0].clone()),
            ("holding", 1) => held = Some(a[0].clone()),
            _ => {}
        }
    }
    table.sort();
    let stacks = table
        .into_iter()
        .map(|bottom| {
            let mut stack = vec![bottom];
            while let Some((x, _)) = on.iter().find(|(_, y)| y == stack.last().unwrap()) {
                if stack.contains(x) {
                    break;
                }
                stack.push(x.clone());
            }
            stack
        })
        .collect();
    (stacks, held)
}

/// The state sequence of a blocks-world plan as an SVG of stacks, one panel per state
/// with the action that leads to the next; `None` when the task is not blocks world.
pub fn blocks_svg(task: &Task, plan: &[usize]) -> Option<String> {
    if !is_blocks_world(task) {
        return None;
    }
    let states = plan_states(task, plan);
    let all: Vec<(Vec<Vec<String>>, Option<String>)> =
        states.iter().map(|s| blocks_stacks(task, s)).collect();
    let nblocks = task
        .fact_atoms
        .iter()
        .filter(|(p, a)| p == "ontable" && a.len() == 1)
        .count()
        .max(1);
    let max_stacks = all.iter().map(|(st, _)| st.len()).max().unwrap_or(1).max(1);
    let (bw, bh) = (30.0, 20.0);
    let pw = max_stacks as f64 * (bw + 8.0) + 24.0;
    let ph = (nblocks + 2) as f64 * bh + 50.0;
    let per_row = ((900.0 / pw).floor() as usize).clamp(1, 8);
    let rows = states.len().div_ceil(per_row);
    let width = per_row as f64 * pw + 20.0;
    let height = rows as f64 * ph + 40.0;
    let mut out = String::new();
    let _ = writeln!(
        out,
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{width:.0}\" height=\"{height:.0}\" viewBox=\"0 0 {width:.0} {height:.0}\" font-family=\"Helvetica, Arial, sans-serif\">"
    );
    let _ = writeln!(out, "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>");
    let _ = writeln!(
        out,
        "<text x=\"10\" y=\"20\" font-size=\"13\">{}: a plan of {} steps, state by state</text>",
        esc(&task.problem),
        plan.len()
    );
    for (i, (stacks, held)) in all.iter().enumerate() {
        let x0 = 10.0 + (i % per_row) as f64 * pw;
        let y0 = 34.0 + (i / per_row) as f64 * ph;
        let floor = y0 + ph - 28.0;
        let _ = writeln!(
            out,
            "<rect x=\"{x0:.1}\" y=\"{y0:.1}\" width=\"{:.1}\" height=\"{:.1}\" fill=\"none\" stroke=\"#cccccc\"/>",
            pw - 6.0,
            ph - 6.0
        );
        let _ = writeln!(
            out,
            "<line x1=\"{:.1}\" y1=\"{floor:.1}\" x2=\"{:.1}\" y2=\"{floor:.1}\" stroke=\"#444\" stroke-width=\"2\"/>",
            x0 + 4.0,
            x0 + pw - 10.0
        );
        for (k, stack) in stacks.iter().enumerate() {
            let x = x0 + 10.0 + k as f64 * (bw + 8.0);
            for (j, b) in stack.iter().enumerate() {
                let y = floor - (j + 1) as f64 * bh;
                let _ = writeln!(
                    out,
                    "<rect x=\"{x:.1}\" y=\"{y:.1}\" width=\"{bw}\" height=\"{bh}\" fill=\"#9ecae1\" stroke=\"#08519c\"/><text x=\"{:.1}\" y=\"{:.1}\" font-size=\"11\" text-anchor=\"middle\">{}</text>",
                    x + bw / 2.0,
                    y + 14.0,
                    esc(b)
                );
            }
        }
        if let Some(b) = held {
            let x = x0 + pw - bw - 16.0;
            let y = y0 + 6.0;
            let _ = writeln!(
                out,
                "<rect x=\"{x:.1}\" y=\"{y:.1}\" width=\"{bw}\" height=\"{bh}\" fill=\"#fdae6b\" stroke=\"#a63603\"/><text x=\"{:.1}\" y=\"{:.1}\" font-size=\"11\" text-anchor=\"middle\">{}</text>",
                x + bw / 2.0,
                y + 14.0,
                esc(b)
            );
        }
        let label = if i < plan.len() {
            format!("then {}. {}", i + 1, task.operators[plan[i]].name)
        } else {
            "goal".to_string()
        };
        let _ = writeln!(
            out,
            "<text x=\"{:.1}\" y=\"{:.1}\" font-size=\"10\">{}</text>",
            x0 + 6.0,
            floor + 16.0,
            esc(&label)
        );
    }
    out.push_str("</svg>\n");
    Some(out)
}
