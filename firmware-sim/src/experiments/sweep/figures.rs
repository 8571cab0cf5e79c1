//! The sweep's figures: per task and per swept axis, the RMS errors against that axis.
//!
//! One PNG `task<T>_<axis column>.png` per task and per axis with more than one value:
//! median RMS position error (mm) over the seeds and its 10-90 % band, one curve per
//! controller, the other axes nominal ([`super::slice`]); tasks with orientation get a
//! second panel with `|e_o|` (x 10^-3).
use super::grid::Grid;
use super::plots::{write_band_plot, BandPanel, Series};
use super::row::Row;
use super::slice::{others, values_at, Measure};
use super::stats::{band, Band};
use std::path::{Path, PathBuf};

/// The file name of the figure of task `t` against axis `column`.
pub fn file_name(t: u8, column: &str) -> String {
    format!("task{t}_{column}.png")
}

/// Writes every figure into `out`; the paths, in the order of the grid's tasks and axes.
pub fn write_all(
    grid: &Grid,
    rows: &[Row],
    task_name: &dyn Fn(u8) -> String,
    out: &Path,
) -> Result<Vec<PathBuf>, String> {
    let mut files = Vec::new();
    for &t in &grid.tasks {
        for axis in grid.axes.iter().filter(|a| a.values.len() > 1) {
            let series = |m: Measure, scale: f64| -> Vec<Series> {
                grid.controllers
                    .iter()
                    .map(|&c| Series {
                        controller: c,
                        points: axis
                            .values
                            .iter()
                            .filter_map(|&v| {
                                let b = band(&values_at(grid, rows, c, t, axis.kind, v, m))?;
                                let b =
                                    Band { lo: b.lo * scale, mid: b.mid * scale, hi: b.hi * scale };
                                Some((v, b))
                            })
                            .collect(),
                    })
                    .collect()
            };
            let mut panels = vec![BandPanel {
                title: "RMS position error".into(),
                y_label: "RMS position error (mm)".into(),
                series: series(Measure::Position, 1e3),
            }];
            if t >= 7 {
                panels.push(BandPanel {
                    title: "RMS orientation error".into(),
                    y_label: "RMS |e_o| (x 10^-3)".into(),
                    series: series(Measure::Orientation, 1e3),
                });
            }
            let held = others(grid, Some(axis.kind));
            let title = format!(
                "Task {t}: {}; median and 10-90 % of {} seeds{}",
                task_name(t),
                grid.seeds.len(),
                if held.is_empty() { String::new() } else { format!(" ({held})") }
            );
            let p = out.join(file_name(t, axis.kind.column()));
            write_band_plot(&p, &title, axis.kind.label(), &panels)?;
            files.push(p);
        }
    }
    Ok(files)
}
