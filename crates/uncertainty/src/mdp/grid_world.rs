//! The course's grid world with slip, and its picture.

use crate::error::{Result, UncertaintyError};
use crate::mdp::lrtdp::ShortestPathProblem;
use crate::mdp::{Mdp, Transition};
use std::fmt::Write as _;

/// One cell of a [`GridWorld`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Cell {
    /// The robot may stand here; each move from it earns the step reward.
    Free,
    /// An obstacle: moving into it (or off the grid) leaves the robot where it was.
    Wall,
    /// The episode ends here, earning this reward (the exit is a move of its own, so
    /// the cell's value is exactly this reward).
    Terminal(f64),
}

/// The four moves, in action order.
pub const MOVES: [(&str, i64, i64); 4] = [
    ("north", 0, -1),
    ("east", 1, 0),
    ("south", 0, 1),
    ("west", -1, 0),
];

/// A grid world with slip: the robot moves as commanded with probability
/// `success_probability` and slides to either side (perpendicular to the command) with
/// half the remaining probability each; a move into a wall or off the grid leaves it in
/// place.
///
/// Cells are stored row by row from the **top** row; in names and pictures columns are
/// numbered from 1 at the left and rows from 1 at the **bottom**, as in Russell & Norvig,
/// so the 4×3 world's start is `(1,1)`.
#[derive(Clone, Debug, PartialEq)]
pub struct GridWorld {
    /// Number of columns.
    pub width: usize,
    /// Number of rows.
    pub height: usize,
    /// `width × height` cells, top row first.
    pub cells: Vec<Cell>,
    /// Probability of moving as commanded.
    pub success_probability: f64,
    /// Reward of every move from a free cell.
    pub step_reward: f64,
    /// Discount γ.
    pub discount: f64,
    /// The start cell `(column, row)` counted from the top-left at 0, if any.
    pub start: Option<(usize, usize)>,
}

/// Side of a cell in [`GridWorld::policy_svg`], in pixels.
pub const SVG_CELL: f64 = 80.0;
/// Margin around the grid of [`GridWorld::policy_svg`], in pixels (the caption and the
/// row and column numbers sit in it).
pub const SVG_MARGIN: f64 = 30.0;

/// The MDP of a [`GridWorld`], with the map between its states and the cells.
#[derive(Clone, Debug)]
pub struct GridMdp {
    /// The MDP: one state per free or terminal cell, then (when there are terminal cells)
    /// an absorbing `done` state.
    pub mdp: Mdp,
    /// The cell index (`row * width + column`, top row 0) of every state; `None` for `done`.
    pub cell_of_state: Vec<Option<usize>>,
    /// The state of every cell; `None` for walls.
    pub state_of_cell: Vec<Option<usize>>,
}

impl GridWorld {
    /// Russell & Norvig's 4×3 world (AIMA Figure 17.1): a wall at (2,2), +1 at (4,3),
    /// −1 at (4,2), slip 0.8, step reward −0.04, no discount, start (1,1).
    pub fn russell_norvig() -> Self {
        GridWorld::from_rows(
            &["...+", ".#.-", "S..."],
            &[('+', 1.0), ('-', -1.0)],
            0.8,
            -0.04,
            1.0,
        )
        .expect("the 4x3 layout is valid")
    }

    /// A grid from text rows (top row first): `.` free, `#` wall, `S` the start (free);
    /// any other character must be listed in `terminals` with its reward.
    ///
    /// # Errors
    /// Rows of different lengths, an unknown character, two starts, a probability
    /// outside [0, 1] or a discount outside (0, 1].
    pub fn from_rows(
        rows: &[&str],
        terminals: &[(char, f64)],
        success_probability: f64,
        step_reward: f64,
        discount: f64,
    ) -> Result<Self> {
        let height = rows.len();
        let width = rows.first().map_or(0, |r| r.chars().count());
        if width == 0 || height == 0 {
            return Err(UncertaintyError::InvalidModel(
                "grid.rows: the grid is empty".into(),
            ));
        }
        if !(0.0..=1.0).contains(&success_probability) {
            return Err(UncertaintyError::InvalidModel(format!(
                "grid.success_probability: {success_probability} is not in [0, 1]"
            )));
        }
        if !(discount > 0.0 && discount <= 1.0) {
            return Err(UncertaintyError::InvalidModel(format!(
                "discount {discount} is not in (0, 1]"
            )));
        }
        let mut cells = Vec::with_capacity(width * height);
        let mut start = None;
        for (r, row) in rows.iter().enumerate() {
            if row.chars().count() != width {
                return Err(UncertaintyError::InvalidModel(format!(
                    "grid.rows[{r}]: {} cells, but the first row has {width}",
                    row.chars().count()
                )));
            }
            for (c, ch) in row.chars().enumerate() {
                cells.push(match ch {
                    '.' => Cell::Free,
                    '#' => Cell::Wall,
                    'S' => {
                        if start.is_some() {
                            return Err(UncertaintyError::InvalidModel(format!("grid.rows[{r}]: a second start `S`")));
                        }
                        start = Some((c, r));
                        Cell::Free
                    }
                    other => match terminals.iter().find(|t| t.0 == other) {
                        Some(&(_, reward)) => Cell::Terminal(reward),
                        None => {
                            return Err(UncertaintyError::InvalidModel(format!(
                                "grid.rows[{r}]: `{other}` is neither `.`, `#`, `S` nor a terminal listed in grid.terminals"
                            )));
                        }
                    },
                });
            }
        }
        Ok(GridWorld {
            width,
            height,
            cells,
            success_probability,
            step_reward,
            discount,
            start,
        })
    }

    /// The cell at `(column, row)` counted from the top-left.
    pub fn cell(&self, column: usize, row: usize) -> Cell {
        self.cells[row * self.width + column]
    }

    /// The cell name in Russell & Norvig's convention, `(column,row)` from the bottom-left at 1.
    pub fn cell_name(&self, index: usize) -> String {
        let (c, r) = (index % self.width, index / self.width);
        format!("({},{})", c + 1, self.height - r)
    }

    /// Where a move from `index` in direction `dir` ends (the same cell when blocked).
    fn step(&self, index: usize, dir: usize) -> usize {
        let (c, r) = ((index % self.width) as i64, (index / self.width) as i64);
        let (nc, nr) = (c + MOVES[dir].1, r + MOVES[dir].2);
        if nc < 0 || nr < 0 || nc >= self.width as i64 || nr >= self.height as i64 {
            return index;
        }
        let next = nr as usize * self.width + nc as usize;
        if self.cells[next] == Cell::Wall {
            index
        } else {
            next
        }
    }

    /// The outcomes `(cell, probability)` of commanding `dir` in a free cell, merged.
    pub fn move_outcomes(&self, index: usize, dir: usize) -> Vec<(usize, f64)> {
        let slip = (1.0 - self.success_probability) / 2.0;
        let mut out: Vec<(usize, f64)> = Vec::with_capacity(3);
        for (d, p) in [
            (dir, self.success_probability),
            ((dir + 1) % 4, slip),
            ((dir + 3) % 4, slip),
        ] {
            if p == 0.0 {
                continue;
            }
            let n = self.step(index, d);
            match out.iter_mut().find(|e| e.0 == n) {
                Some(e) => e.1 += p,
                None => out.push((n, p)),
            }
        }
        out
    }

    /// The explicit MDP.
    pub fn to_mdp(&self) -> GridMdp {
        let mut state_of_cell = vec![None; self.cells.len()];
        let mut cell_of_state = Vec::new();
        let mut names = Vec::new();
        for (i, c) in self.cells.iter().enumerate() {
            if *c != Cell::Wall {
                state_of_cell[i] = Some(cell_of_state.len());
                cell_of_state.push(Some(i));
                names.push(self.cell_name(i));
            }
        }
        let has_terminal = self.cells.iter().any(|c| matches!(c, Cell::Terminal(_)));
        let done = cell_of_state.len();
        if has_terminal {
            cell_of_state.push(None);
            names.push("done".into());
        }
        let mut transitions = Vec::new();
        for (i, c) in self.cells.iter().enumerate() {
            let Some(s) = state_of_cell[i] else { continue };
            for a in 0..4 {
                match *c {
                    Cell::Terminal(reward) => {
                        transitions.push(Transition {
                            from: s,
                            action: a,
                            to: done,
                            probability: 1.0,
                            reward,
                        });
                    }
                    Cell::Free => {
                        for (n, p) in self.move_outcomes(i, a) {
                            let to = state_of_cell[n].expect("moves end in open cells");
                            transitions.push(Transition {
                                from: s,
                                action: a,
                                to,
                                probability: p,
                                reward: self.step_reward,
                            });
                        }
                    }
                    Cell::Wall => {}
                }
            }
        }
        let actions = MOVES.iter().map(|m| m.0.to_string()).collect();
        let mdp = Mdp::new(names, actions, &transitions, self.discount)
            .expect("a grid world is a valid MDP");
        GridMdp {
            mdp,
            cell_of_state,
            state_of_cell,
        }
    }

    /// The top-left corner of cell `i` (`row * width + column`) in
    /// [`GridWorld::policy_svg`], in pixels; cells are [`SVG_CELL`] pixels wide.
    pub fn svg_cell_origin(&self, i: usize) -> (f64, f64) {
        let (col, row) = (i % self.width, i / self.width);
        (
            SVG_MARGIN + col as f64 * SVG_CELL,
            SVG_MARGIN + 10.0 + row as f64 * SVG_CELL,
        )
    }

    /// The lowest and highest value of the free cells (NaN values left out): the span of
    /// [`GridWorld::policy_svg`]'s colour scale.
    pub fn value_range(&self, grid_mdp: &GridMdp, values: &[f64]) -> (f64, f64) {
        (0..self.cells.len())
            .filter(|&i| self.cells[i] == Cell::Free)
            .filter_map(|i| grid_mdp.state_of_cell[i].map(|s| values[s]))
            .filter(|v| !v.is_nan())
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
                (lo.min(v), hi.max(v))
            })
    }

    /// The fill [`GridWorld::policy_svg`] gives cell `i`: walls dark, terminal cells
    /// green (reward ≥ 0) or red, free cells from pale yellow (the value `range.0`) to
    /// pale blue (`range.1`), values outside the range at its ends, grey for NaN.
    pub fn cell_fill(
        &self,
        grid_mdp: &GridMdp,
        values: &[f64],
        i: usize,
        (lo, hi): (f64, f64),
    ) -> String {
        let s = grid_mdp.state_of_cell[i];
        match self.cells[i] {
            Cell::Wall => "#444444".to_string(),
            Cell::Terminal(r) if r >= 0.0 => "#7fc97f".to_string(),
            Cell::Terminal(_) => "#f0027f".to_string(),
            Cell::Free if s.is_some_and(|s| values[s].is_nan()) => "#eeeeee".to_string(),
            Cell::Free => {
                let v = s.map_or(0.0, |s| values[s]);
                let t = if hi > lo {
                    ((v - lo) / (hi - lo)).clamp(0.0, 1.0)
                } else {
                    1.0
                };
                let g = (200.0 + 55.0 * t) as u8;
                let b = (255.0 - 90.0 * t) as u8;
                format!("#{:02x}{:02x}{:02x}", 255 - (40.0 * t) as u8, g, b)
            }
        }
    }

    /// An SVG picture: walls dark, terminal cells green or red with their reward, every
    /// free cell shaded by its value with the value printed and the policy's move as an
    /// arrow. `values` and `policy` are indexed by the states of [`GridWorld::to_mdp`]; a
    /// NaN value marks a cell the solver never looked at (drawn grey, without a value).
    pub fn policy_svg(
        &self,
        grid_mdp: &GridMdp,
        values: &[f64],
        policy: &[Option<usize>],
        title: &str,
    ) -> String {
        let (cell, margin) = (SVG_CELL, SVG_MARGIN);
        let w = (self.width as f64 * cell + 2.0 * margin)
            .max(2.0 * margin + 7.5 * title.chars().count() as f64);
        let h = self.height as f64 * cell + 2.0 * margin + 20.0;
        let range = self.value_range(grid_mdp, values);
        let mut out = String::new();
        let _ = writeln!(
            out,
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="sans-serif">"#
        );
        let _ = writeln!(out, r#"<rect width="{w}" height="{h}" fill="white"/>"#);
        let _ = writeln!(
            out,
            r#"<text x="{margin}" y="20" font-size="14">{}</text>"#,
            escape(title)
        );
        for (i, c) in self.cells.iter().enumerate() {
            let (col, row) = (i % self.width, i / self.width);
            let (x, y) = self.svg_cell_origin(i);
            let s = grid_mdp.state_of_cell[i];
            let fill = self.cell_fill(grid_mdp, values, i, range);
            let _ = writeln!(
                out,
                r##"<rect x="{x}" y="{y}" width="{cell}" height="{cell}" fill="{fill}" stroke="#222" stroke-width="1"/>"##
            );
            let (cx, cy) = (x + cell / 2.0, y + cell / 2.0);
            match *c {
                Cell::Terminal(r) => {
                    let _ = writeln!(
                        out,
                        r#"<text x="{cx}" y="{}" font-size="18" text-anchor="middle">{}</text>"#,
                        cy + 6.0,
                        format_reward(r)
                    );
                }
                Cell::Free => {
                    if let Some(s) = s.filter(|&s| !values[s].is_nan()) {
                        let _ = writeln!(
                            out,
                            r#"<text x="{cx}" y="{}" font-size="13" text-anchor="middle">{:.3}</text>"#,
                            y + cell - 8.0,
                            values[s]
                        );
                        if let Some(a) = policy[s] {
                            let (dx, dy) = (MOVES[a].1 as f64, MOVES[a].2 as f64);
                            let len = 22.0;
                            let (x1, y1) = (cx - dx * len * 0.6, cy - 8.0 - dy * len * 0.6);
                            let (x2, y2) = (cx + dx * len, cy - 8.0 + dy * len);
                            let (px, py) = (-dy, dx);
                            let head = 8.0;
                            let _ = writeln!(
                                out,
                                r##"<line x1="{x1:.1}" y1="{y1:.1}" x2="{x2:.1}" y2="{y2:.1}" stroke="#1f3b73" stroke-width="3"/>"##
                            );
                            let _ = writeln!(
                                out,
                                r##"<polygon points="{:.1},{:.1} {:.1},{:.1} {:.1},{:.1}" fill="#1f3b73"/>"##,
                                x2 + dx * head,
                                y2 + dy * head,
                                x2 + px * head * 0.7,
                                y2 + py * head * 0.7,
                                x2 - px * head * 0.7,
                                y2 - py * head * 0.7
                            );
                        }
                    }
                }
                Cell::Wall => {}
            }
            if Some((col, row)) == self.start {
                let _ = writeln!(
                    out,
                    r#"<text x="{}" y="{}" font-size="11">start</text>"#,
                    x + 4.0,
                    y + 13.0
                );
            }
        }
        for col in 0..self.width {
            let _ = writeln!(
                out,
                r##"<text x="{}" y="{}" font-size="11" text-anchor="middle" fill="#555">{}</text>"##,
                margin + (col as f64 + 0.5) * cell,
                margin + 10.0 + self.height as f64 * cell + 14.0,
                col + 1
            );
        }
        for row in 0..self.height {
            let _ = writeln!(
                out,
                r##"<text x="{}" y="{}" font-size="11" text-anchor="middle" fill="#555">{}</text>"##,
                margin - 12.0,
                margin + 10.0 + (row as f64 + 0.5) * cell + 4.0,
                self.height - row
            );
        }
        out.push_str("</svg>\n");
        out
    }
}

fn format_reward(r: f64) -> String {
    if r > 0.0 {
        format!("+{r}")
    } else {
        format!("{r}")
    }
}

pub(crate) fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// The grid as a stochastic shortest-path problem: reaching any terminal cell is the
/// goal, each move costs `−step_reward` (which must be negative for the costs to be
/// positive), terminal rewards are ignored. The heuristic is the Manhattan distance to
/// the nearest terminal cell times the move cost: admissible, since a move changes the
/// Manhattan distance by at most one.
impl ShortestPathProblem for GridWorld {
    type State = usize;

    fn initial_state(&self) -> usize {
        let (c, r) = self.start.unwrap_or((0, 0));
        r * self.width + c
    }

    fn is_goal(&self, s: &usize) -> bool {
        matches!(self.cells[*s], Cell::Terminal(_))
    }

    fn num_actions(&self, _s: &usize) -> usize {
        4
    }

    fn outcomes(&self, s: &usize, a: usize, out: &mut Vec<(usize, f64)>) {
        out.clear();
        out.extend(self.move_outcomes(*s, a));
    }

    fn cost(&self, _s: &usize, _a: usize) -> f64 {
        -self.step_reward
    }

    fn heuristic(&self, s: &usize) -> f64 {
        let (c, r) = ((*s % self.width) as i64, (*s / self.width) as i64);
        let mut best = i64::MAX;
        for (i, cell) in self.cells.iter().enumerate() {
            if matches!(cell, Cell::Terminal(_)) {
                let (tc, tr) = ((i % self.width) as i64, (i / self.width) as i64);
                best = best.min((tc - c).abs() + (tr - r).abs());
            }
        }
        if best == i64::MAX {
            0.0
        } else {
            best as f64 * (-self.step_reward).max(0.0)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mdp::{
        ModifiedPolicyIterationParams, PolicyIterationParams, ValueIterationParams,
        modified_policy_iteration, policy_iteration, value_iteration,
    };

    /// AIMA (3rd ed.) Figure 17.3: the utilities of the 4×3 world with R = −0.04, γ = 1.
    const TEXTBOOK: [(&str, f64); 9] = [
        ("(1,3)", 0.812),
        ("(2,3)", 0.868),
        ("(3,3)", 0.918),
        ("(1,2)", 0.762),
        ("(3,2)", 0.660),
        ("(1,1)", 0.705),
        ("(2,1)", 0.655),
        ("(3,1)", 0.611),
        ("(4,1)", 0.388),
    ];

    fn value_of(g: &GridMdp, values: &[f64], name: &str) -> f64 {
        let s = g.mdp.state_names().iter().position(|n| n == name).unwrap();
        values[s]
    }

    #[test]
    fn russell_norvig_utilities_to_three_decimals() {
        let grid = GridWorld::russell_norvig();
        let g = grid.to_mdp();
        assert_eq!(g.mdp.num_states(), 12); // 11 cells and `done`
        let vi = value_iteration(
            &g.mdp,
            &ValueIterationParams {
                epsilon: 1e-9,
                ..Default::default()
            },
        );
        assert!(vi.converged);
        let pi = policy_iteration(&g.mdp, &PolicyIterationParams::default()).unwrap();
        assert!(pi.converged);
        let mpi = modified_policy_iteration(
            &g.mdp,
            &ModifiedPolicyIterationParams {
                epsilon: 1e-9,
                ..Default::default()
            },
        )
        .unwrap();
        for (name, want) in TEXTBOOK {
            for (solver, sol) in [("vi", &vi), ("pi", &pi), ("mpi", &mpi)] {
                let got = value_of(&g, &sol.values, name);
                assert!(
                    (got - want).abs() < 5e-4,
                    "{solver} {name}: {got:.4} vs the textbook's {want}"
                );
            }
        }
        assert_eq!(value_of(&g, &vi.values, "(4,3)"), 1.0);
        assert_eq!(value_of(&g, &vi.values, "(4,2)"), -1.0);
        // The textbook's policy (Figure 17.2a): up from the start, the long way round
        // from (3,1) and (4,1), north from (3,2) past the −1.
        let action = |name: &str| {
            let s = g.mdp.state_names().iter().position(|n| n == name).unwrap();
            MOVES[pi.policy[s].unwrap()].0
        };
        assert_eq!(action("(1,1)"), "north");
        assert_eq!(action("(3,2)"), "north");
        assert_eq!(action("(3,1)"), "west");
        assert_eq!(action("(4,1)"), "west");
        assert_eq!(action("(3,3)"), "east");
        assert_eq!(vi.policy, pi.policy);
    }

    #[test]
    fn discounted_grid_bounds_hold() {
        let grid = GridWorld::from_rows(
            &["...+", ".#.-", "S..."],
            &[('+', 1.0), ('-', -1.0)],
            0.8,
            -0.04,
            0.9,
        )
        .unwrap();
        let g = grid.to_mdp();
        let exact = policy_iteration(&g.mdp, &PolicyIterationParams::default()).unwrap();
        let rough = value_iteration(
            &g.mdp,
            &ValueIterationParams {
                epsilon: 0.05,
                ..Default::default()
            },
        );
        let bound = rough.value_error_bound.unwrap();
        for s in 0..g.mdp.num_states() {
            assert!((rough.values[s] - exact.values[s]).abs() <= bound + 1e-12);
        }
        assert!(rough.policy_loss_bound.unwrap() <= 0.05);
    }

    #[test]
    fn the_picture_has_an_arrow_per_free_cell() {
        let grid = GridWorld::russell_norvig();
        let g = grid.to_mdp();
        let vi = value_iteration(&g.mdp, &ValueIterationParams::default());
        let svg = grid.policy_svg(&g, &vi.values, &vi.policy, "4x3");
        assert_eq!(svg.matches("<polygon").count(), 9);
        assert!(svg.contains("0.705") && svg.contains("+1") && svg.contains("-1"));
    }

    #[test]
    fn layouts_are_checked() {
        assert!(GridWorld::from_rows(&["..", "."], &[], 0.8, -1.0, 1.0).is_err());
        let e = GridWorld::from_rows(&[".x"], &[], 0.8, -1.0, 1.0)
            .unwrap_err()
            .to_string();
        assert!(e.contains("grid.rows[0]") && e.contains("`x`"), "{e}");
    }
}
