//! Where each controller starts to diverge as the model error grows.
//!
//! Input: the grid and its rows. Output: one Markdown table, a row per controller and two
//! columns per task: the smallest model error `F` of the grid at which at least one seed
//! diverged, and the smallest at which at least half of the seeds did (other axes nominal,
//! see [`super::slice`]). "Diverged" is the emulator's stop rule: position error above
//! 0.5 m, a non-finite state or a latched servo fault ([`crate::runner::run`]).
use super::axis::AxisKind;
use super::grid::Grid;
use super::row::Row;
use super::slice::{others, rows_at};
use std::fmt::Write as _;

/// First axis value whose `(diverged, runs)` satisfy `pred`, or `-`.
fn first(points: &[(f64, usize, usize)], pred: impl Fn(usize, usize) -> bool) -> String {
    points
        .iter()
        .find(|&&(_, d, n)| n > 0 && pred(d, n))
        .map_or_else(|| "-".to_string(), |(f, _, _)| format!("{f}"))
}

/// The section, or `None` when the grid does not sweep the model error.
pub fn section(grid: &Grid, rows: &[Row]) -> Option<String> {
    let axis = grid.axis(AxisKind::ModelError)?;
    let mut s = String::from("## Model error at which each controller first diverges\n\n");
    let held = others(grid, Some(AxisKind::ModelError));
    let _ = writeln!(
        s,
        "Smallest model error `F` of the grid ({} values, {} to {}) at which at least one \
         seed (*any*) and at least half of the {} seeds (*half*) diverged{}; `-`: none did. \
         Diverged runs count the 0.5 m threshold for the rest of the window.\n",
        axis.values.len(),
        axis.values.first().copied().unwrap_or(0.0),
        axis.values.last().copied().unwrap_or(0.0),
        grid.seeds.len(),
        if held.is_empty() { String::new() } else { format!(" ({held})") }
    );
    s.push_str("| controller |");
    for t in &grid.tasks {
        let _ = write!(s, " task {t}: any | task {t}: half |");
    }
    let _ = writeln!(s, "\n|---:|{}", "---:|---:|".repeat(grid.tasks.len()));
    for &c in &grid.controllers {
        let _ = write!(s, "| {c} |");
        for &t in &grid.tasks {
            let points: Vec<(f64, usize, usize)> = axis
                .values
                .iter()
                .map(|&f| {
                    let rs = rows_at(grid, rows, c, t, AxisKind::ModelError, f);
                    (f, rs.iter().filter(|r| r.diverged).count(), rs.len())
                })
                .collect();
            let _ = write!(
                s,
                " {} | {} |",
                first(&points, |d, _| d > 0),
                first(&points, |d, n| 2 * d >= n)
            );
        }
        s.push('\n');
    }
    s.push('\n');
    Some(s)
}
