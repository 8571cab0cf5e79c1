//! Where each controller starts to diverge as the model error grows.
//!
//! Input: the grid and its rows. Output: a Markdown table per task with, for each
//! controller, the smallest model error `F` of the grid at which at least one seed
//! diverged, the smallest at which at least half of the seeds did, and the diverged runs
//! over the whole curve (other axes nominal, see [`super::slice`]). "Diverged" is the
//! emulator's stop rule: position error above 0.5 m, a non-finite state or a latched servo
//! fault ([`crate::runner::run`]).
use super::axis::AxisKind;
use super::grid::Grid;
use super::row::Row;
use super::slice::{others, rows_at};
use std::fmt::Write as _;

/// First axis value at which `diverged(count, of)` holds.
fn first(points: &[(f64, usize, usize)], pred: impl Fn(usize, usize) -> bool) -> String {
    points
        .iter()
        .find(|&&(_, d, n)| n > 0 && pred(d, n))
        .map_or_else(|| "-".to_string(), |(f, _, _)| format!("{f}"))
}

/// The section, or `None` when the grid does not sweep the model error.
pub fn section(grid: &Grid, rows: &[Row], task_name: &dyn Fn(u8) -> String) -> Option<String> {
    let axis = grid.axis(AxisKind::ModelError)?;
    let mut s = String::from("## Model error at which each controller first diverges\n\n");
    let held = others(grid, Some(AxisKind::ModelError));
    let _ = writeln!(
        s,
        "Smallest model error `F` of the grid ({} values, {} to {}) at which at least one \
         seed, and at least half of the seeds, diverged{}; `-`: none did.\n",
        axis.values.len(),
        axis.values.first().copied().unwrap_or(0.0),
        axis.values.last().copied().unwrap_or(0.0),
        if held.is_empty() { String::new() } else { format!(" ({held})") }
    );
    for &t in &grid.tasks {
        let _ = writeln!(s, "### Task {t}: {}\n", task_name(t));
        s.push_str(
            "| controller | first F, any seed | first F, half the seeds | diverged runs |\n",
        );
        s.push_str("|---:|---:|---:|---:|\n");
        for &c in &grid.controllers {
            let points: Vec<(f64, usize, usize)> = axis
                .values
                .iter()
                .map(|&f| {
                    let rs = rows_at(grid, rows, c, t, AxisKind::ModelError, f);
                    (f, rs.iter().filter(|r| r.diverged).count(), rs.len())
                })
                .collect();
            let total: usize = points.iter().map(|p| p.1).sum();
            let runs: usize = points.iter().map(|p| p.2).sum();
            let _ = writeln!(
                s,
                "| {c} | {} | {} | {total} of {runs} |",
                first(&points, |d, _| d > 0),
                first(&points, |d, n| 2 * d >= n)
            );
        }
        s.push('\n');
    }
    Some(s)
}
