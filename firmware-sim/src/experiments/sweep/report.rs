//! `report.md` of a sweep: what was run, the figures, where the controllers diverge and the
//! confidence intervals of the paper's table at model error 0.
//!
//! Input: the grid and its rows (as read back from `runs.csv` or the part files, so that a
//! merged and an unsharded sweep give the same bytes). Nothing in it depends on the machine
//! or the time it ran.
use super::axis::AxisKind;
use super::figures::file_name;
use super::grid::Grid;
use super::row::Row;
use super::{divergence, intervals};
use std::fmt::Write as _;

/// The Markdown report; `plots` says whether the figures were written.
pub fn markdown(
    grid: &Grid,
    rows: &[Row],
    task_name: &dyn Fn(u8) -> String,
    plots: bool,
) -> String {
    let mut s = format!("# Sweep `{}`\n\n", grid.name);
    let diverged = rows.iter().filter(|r| r.diverged).count();
    let _ = writeln!(
        s,
        "{} runs ({diverged} diverged): controllers {}, tasks {}, {} seeds ({} to {}).",
        rows.len(),
        join(&grid.controllers),
        join(&grid.tasks),
        grid.seeds.len(),
        grid.seeds.iter().min().copied().unwrap_or(0),
        grid.seeds.iter().max().copied().unwrap_or(0)
    );
    for a in &grid.axes {
        let _ = writeln!(s, "Axis `{a}` ({}).", a.kind.label());
    }
    for x in &grid.settings {
        let _ = writeln!(s, "Setting `{x}`.");
    }
    s.push_str(
        "\nModel error `F`: the controllers' model is the base model (`model` setting; \
         `identified:virtual` is the model identified on the emulated arm, as in `cargo \
         xtask paper`) with every link's mass and COM inertia scaled by factors in \
         `[1 - F, 1 + F]` and its COM shifted by up to `F` radii of gyration, drawn from \
         the run's seed (as `--model perturbed:F:SEED` does to the true model). `F = 0` is \
         the base model itself. Each seed thus draws its own sensor noise and its own model \
         error, and the bands show the spread over both. Axes not plotted are held at their \
         neutral value (model error 0, payload 0, scales 1, bandwidth 60 Hz) when the grid \
         has it, else at their smallest value.\n\n",
    );
    if plots {
        s.push_str("## Figures\n\n");
        for &t in &grid.tasks {
            for a in grid.axes.iter().filter(|a| a.values.len() > 1) {
                let f = file_name(t, a.kind.column());
                let _ = writeln!(s, "![task {t}, {}]({f})\n", a.kind.name());
            }
        }
    }
    if let Some(d) = divergence::section(grid, rows) {
        s.push_str(&d);
    }
    s.push_str(&intervals::section(grid, rows, task_name));
    if grid.axis(AxisKind::ModelError).is_none() {
        s.push_str("\n(The model error is not swept: every run uses the base model.)\n");
    }
    s
}

fn join<T: ToString>(v: &[T]) -> String {
    v.iter().map(T::to_string).collect::<Vec<_>>().join(",")
}
