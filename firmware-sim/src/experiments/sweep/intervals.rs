//! Bootstrap confidence intervals of the paper's table at model error 0.
//!
//! Input: the grid and its rows. Output: Markdown tables of the mean RMS error over seeds
//! of every (task, controller) cell with its 95 % bootstrap interval
//! ([`super::bootstrap`]), at model error 0 (the base model: by default the identified
//! one, as in `cargo xtask paper`) and the other axes nominal; then, per task, the ranking
//! with the paired interval of the difference between neighbours, which says which steps
//! of the ranking are more than seed-to-seed noise.
use super::axis::AxisKind;
use super::bootstrap::{mean_interval, paired_difference, Interval, SEED};
use super::grid::Grid;
use super::row::Row;
use super::slice::{others, values_at, Measure};
use std::fmt::Write as _;

fn cells(grid: &Grid, rows: &[Row], t: u8, m: Measure) -> Vec<(u8, Vec<f64>, Interval)> {
    grid.controllers
        .iter()
        .filter_map(|&c| {
            let v = values_at(grid, rows, c, t, AxisKind::ModelError, 0.0, m);
            let ci = mean_interval(&v, SEED)?;
            Some((c, v, ci))
        })
        .collect()
}

fn table(
    s: &mut String,
    grid: &Grid,
    rows: &[Row],
    tasks: &[u8],
    m: Measure,
    name: &dyn Fn(u8) -> String,
) {
    let _ = write!(s, "| task |");
    grid.controllers.iter().for_each(|c| {
        let _ = write!(s, " {c} |");
    });
    let _ = writeln!(s, "\n|---|{}", "---:|".repeat(grid.controllers.len()));
    for &t in tasks {
        let cs = cells(grid, rows, t, m);
        let best = cs.iter().min_by(|a, b| a.2.estimate.total_cmp(&b.2.estimate)).map(|x| x.0);
        let _ = write!(s, "| {t} {} |", name(t));
        for &c in &grid.controllers {
            match cs.iter().find(|x| x.0 == c) {
                Some((_, _, ci)) => {
                    let text = format!(
                        "{:.2} [{:.2}, {:.2}]",
                        ci.estimate * 1e3,
                        ci.lo * 1e3,
                        ci.hi * 1e3
                    );
                    let _ = if best == Some(c) {
                        write!(s, " **{text}** |")
                    } else {
                        write!(s, " {text} |")
                    };
                }
                None => s.push_str(" - |"),
            }
        }
        s.push('\n');
    }
}

/// The section, or a note when model error 0 is not in the grid.
pub fn section(grid: &Grid, rows: &[Row], task_name: &dyn Fn(u8) -> String) -> String {
    let mut s = String::from("## Confidence intervals at model error 0 (identified model)\n\n");
    if grid.axis(AxisKind::ModelError).is_some_and(|a| !a.values.contains(&0.0)) {
        s.push_str("Model error 0 is not in the grid.\n");
        return s;
    }
    let held = others(grid, Some(AxisKind::ModelError));
    let _ = writeln!(
        s,
        "Mean over the {} seeds of each cell and its 95 % percentile bootstrap interval \
         ({} resamples of the seeds, resampling seed {SEED}){}; lowest mean in **bold**.\n",
        grid.seeds.len(),
        super::bootstrap::RESAMPLES,
        if held.is_empty() { String::new() } else { format!("; {held}") }
    );
    s.push_str("### RMS position error (mm)\n\n");
    table(&mut s, grid, rows, &grid.tasks, Measure::Position, task_name);
    let orient: Vec<u8> = grid.tasks.iter().copied().filter(|&t| t >= 7).collect();
    if !orient.is_empty() {
        s.push_str("\n### RMS orientation error |e_o| (x 10^-3)\n\n");
        table(&mut s, grid, rows, &orient, Measure::Orientation, task_name);
    }
    s.push_str(
        "\n### Ranking (RMS position)\n\nControllers by mean, best first; after each, \
         the difference to the next one's mean with its paired 95 % bootstrap interval \
         (the seeds resampled jointly; at model error 0 the seeds differ only in their \
         sensor noise). *yes*: the interval excludes zero, the order of the two is more than \
         noise; *no*: the two are indistinguishable.\n\n\
         | task | rank | controller | mean (mm) | to the next (mm) | real |\n\
         |---|---:|---:|---:|---:|---|\n",
    );
    for &t in &grid.tasks {
        let mut cs = cells(grid, rows, t, Measure::Position);
        cs.sort_by(|a, b| a.2.estimate.total_cmp(&b.2.estimate).then(a.0.cmp(&b.0)));
        for (i, (c, v, ci)) in cs.iter().enumerate() {
            let next = cs.get(i + 1).and_then(|(_, w, _)| paired_difference(w, v, SEED));
            let (diff, real) = match next {
                Some(d) => (
                    format!("{:.2} [{:.2}, {:.2}]", d.estimate * 1e3, d.lo * 1e3, d.hi * 1e3),
                    if d.lo > 0.0 || d.hi < 0.0 { "yes" } else { "no" },
                ),
                None => ("-".to_string(), "-"),
            };
            let task = if i == 0 { format!("{t} {}", task_name(t)) } else { String::new() };
            let _ = writeln!(
                s,
                "| {task} | {} | {c} | {:.2} | {diff} | {real} |",
                i + 1,
                ci.estimate * 1e3
            );
        }
    }
    s
}
