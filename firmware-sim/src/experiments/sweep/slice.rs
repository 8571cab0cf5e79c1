//! Selections of a sweep's rows: one curve point, one cell, the nominal values of the axes.
//!
//! A plot against axis `A` or a table at `A = v` holds every other axis at its *nominal*
//! value: the neutral value ([`AxisKind::neutral`]) when the grid has it, else the axis's
//! first (smallest) value. Inputs are the grid and its rows; outputs the per-seed values,
//! in seed order, so that two controllers' samples pair by seed.
use super::axis::{AxisKind, ALL_AXES};
use super::grid::Grid;
use super::row::Row;

/// The nominal value of `kind` in `grid`.
pub fn nominal(grid: &Grid, kind: AxisKind) -> f64 {
    match grid.axis(kind) {
        Some(a) if a.values.contains(&kind.neutral()) => kind.neutral(),
        Some(a) => a.values.first().copied().unwrap_or(kind.neutral()),
        None => kind.neutral(),
    }
}

/// What to read from a row.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Measure {
    /// RMS position error (m).
    Position,
    /// RMS orientation error `|e_o|`.
    Orientation,
}

impl Measure {
    /// The value of `r`, if it has one.
    pub fn of(self, r: &Row) -> Option<f64> {
        match self {
            Measure::Position => Some(r.rms_position),
            Measure::Orientation => r.rms_orientation,
        }
    }
}

/// The rows of `controller` on `task` with axis `kind` at `value` and every other axis
/// nominal, in seed order.
pub fn rows_at<'a>(
    grid: &Grid,
    rows: &'a [Row],
    controller: u8,
    task: u8,
    kind: AxisKind,
    value: f64,
) -> Vec<&'a Row> {
    let want: Vec<(usize, f64)> = ALL_AXES
        .iter()
        .map(|&a| (a as usize, if a == kind { value } else { nominal(grid, a) }))
        .collect();
    let mut out: Vec<&Row> = rows
        .iter()
        .filter(|r| r.controller == controller && r.task == task)
        .filter(|r| want.iter().all(|&(i, v)| r.values[i] == v))
        .collect();
    out.sort_by_key(|r| r.seed);
    out
}

/// The values of `measure` of [`rows_at`].
pub fn values_at(
    grid: &Grid,
    rows: &[Row],
    controller: u8,
    task: u8,
    kind: AxisKind,
    value: f64,
    measure: Measure,
) -> Vec<f64> {
    rows_at(grid, rows, controller, task, kind, value)
        .into_iter()
        .filter_map(|r| measure.of(r))
        .collect()
}

/// Description of the nominal values of the axes other than `kind` that the grid sweeps
/// (empty if none), e.g. `payload 0 kg, gain-scale 1`.
pub fn others(grid: &Grid, kind: Option<AxisKind>) -> String {
    let parts: Vec<String> = grid
        .axes
        .iter()
        .filter(|a| Some(a.kind) != kind)
        .map(|a| format!("{} {}", a.kind.name(), nominal(grid, a.kind)))
        .collect();
    parts.join(", ")
}
