//! Part files of a sharded sweep and their merge (`--shard K/N`, `--merge DIR`).
//!
//! A part file (`part-K-of-N.csv`) is the `runs.csv` of one slice behind a header that
//! names the slice and the whole grid, so that a merge needs nothing but the files:
//!
//! ```text
//! # sweep part 2/3
//! # name: robustness
//! # axis: model-error=0,0.1,0.2
//! # controllers: 1,2,3,4,5,6,7,8
//! # tasks: 1,7
//! # seeds: 1,2,3
//! # setting: model=identified:virtual
//! run,model_error,...            (the header of runs.csv, then one line per run)
//! ```
//!
//! The merge reads every `*.csv` in the folder that starts with `# sweep part` (whatever its
//! name, so a renamed copy is caught as a duplicate), and refuses, with one line naming the
//! file or part: parts of different grids or of different `N`, a part present twice, missing
//! parts, a run outside its part's slice or not matching the grid, a run twice, and missing
//! runs (listed). The merged rows are in grid order, so `runs.csv` is the same bytes as that
//! of the unsharded sweep.
use super::axis::{parse_axis, ALL_AXES};
use super::grid::Grid;
use super::row::{header, Row};
use super::shard::Shard;
use std::path::{Path, PathBuf};

const MAGIC: &str = "# sweep part ";

fn list<T: ToString>(v: &[T]) -> String {
    v.iter().map(T::to_string).collect::<Vec<_>>().join(",")
}

/// The header lines that describe `grid` (each ends with a newline).
pub fn grid_header(grid: &Grid) -> String {
    let mut s = format!("# name: {}\n", grid.name);
    for a in &grid.axes {
        s.push_str(&format!("# axis: {a}\n"));
    }
    s.push_str(&format!("# controllers: {}\n", list(&grid.controllers)));
    s.push_str(&format!("# tasks: {}\n", list(&grid.tasks)));
    s.push_str(&format!("# seeds: {}\n", list(&grid.seeds)));
    for x in &grid.settings {
        s.push_str(&format!("# setting: {x}\n"));
    }
    s
}

/// `runs.csv`: the header and `rows` in the given order.
pub fn runs_csv(rows: &[Row]) -> String {
    let mut s = header();
    s.push('\n');
    for r in rows {
        s.push_str(&r.line());
        s.push('\n');
    }
    s
}

/// The part file of `shard` with its `rows`.
pub fn part_text(grid: &Grid, shard: Shard, rows: &[Row]) -> String {
    format!("{MAGIC}{shard}\n{}{}", grid_header(grid), runs_csv(rows))
}

fn parse_list<T: core::str::FromStr>(what: &str, s: &str) -> Result<Vec<T>, String> {
    s.split(',').map(|x| x.parse().map_err(|_| format!("bad {what} `{x}`"))).collect()
}

/// Parses a part file: its slice, the grid and the rows.
pub fn parse_part(text: &str) -> Result<(Shard, Grid, Vec<Row>), String> {
    let mut lines = text.lines().enumerate();
    let first = lines.next().map_or("", |(_, l)| l);
    let shard = Shard::parse(first.strip_prefix(MAGIC).ok_or("not a sweep part file")?)?;
    let mut grid = Grid {
        name: String::new(),
        axes: vec![],
        controllers: vec![],
        tasks: vec![],
        seeds: vec![],
        settings: vec![],
    };
    let mut rows = Vec::new();
    let mut header_seen = false;
    for (n, line) in lines {
        let at = |e: String| format!("line {}: {e}", n + 1);
        if let Some(h) = line.strip_prefix("# ") {
            let (key, val) = h.split_once(": ").ok_or_else(|| at(format!("bad header `{h}`")))?;
            match key {
                "name" => grid.name = val.to_string(),
                "axis" => grid.axes.push(parse_axis(val).map_err(at)?),
                "controllers" => grid.controllers = parse_list("controller", val).map_err(at)?,
                "tasks" => grid.tasks = parse_list("task", val).map_err(at)?,
                "seeds" => grid.seeds = parse_list("seed", val).map_err(at)?,
                "setting" => grid.settings.push(val.to_string()),
                _ => return Err(at(format!("unknown header `{key}`"))),
            }
        } else if !header_seen {
            if line != header() {
                return Err(at("the column header is not that of this version".into()));
            }
            header_seen = true;
        } else {
            rows.push(Row::parse(line).map_err(at)?);
        }
    }
    if !header_seen {
        return Err("no column header (truncated file?)".into());
    }
    grid.validate()?;
    Ok((shard, grid, rows))
}

/// Whether `row` is run `row.index` of `grid`.
fn matches(grid: &Grid, row: &Row) -> bool {
    grid.cell(row.index).is_some_and(|c| {
        c.controller == row.controller
            && c.task == row.task
            && c.seed == row.seed
            && ALL_AXES.iter().all(|&a| c.value(a) == row.values[a as usize])
    })
}

fn name(p: &Path) -> String {
    p.file_name().map_or_else(|| p.display().to_string(), |f| f.to_string_lossy().into_owned())
}

/// Joins the part files of `dir`: the grid and all its rows in grid order.
pub fn merge(dir: &Path) -> Result<(Grid, Vec<Row>), String> {
    let entries =
        std::fs::read_dir(dir).map_err(|e| format!("cannot read {}: {e}", dir.display()))?;
    let mut files: Vec<PathBuf> = entries
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "csv"))
        .collect();
    files.sort();
    let mut parts = Vec::new();
    for f in files {
        let text =
            std::fs::read_to_string(&f).map_err(|e| format!("cannot read {}: {e}", f.display()))?;
        if text.starts_with(MAGIC) {
            let part = parse_part(&text).map_err(|e| format!("{}: {e}", name(&f)))?;
            parts.push((f, part));
        }
    }
    let Some((first, (s0, grid, _))) = parts.first() else {
        return Err(format!("no part files (part-K-of-N.csv) in {}", dir.display()));
    };
    let (grid, n) = (grid.clone(), s0.n);
    for (f, (s, g, _)) in &parts {
        if *g != grid || s.n != n {
            return Err(format!(
                "{}: part {s} is not of the sweep of {} (part {s0}): grids differ",
                name(f),
                name(first)
            ));
        }
    }
    let mut missing = Vec::new();
    for k in 1..=n {
        let holders: Vec<String> =
            parts.iter().filter(|(_, (s, _, _))| s.k == k).map(|(f, _)| name(f)).collect();
        match holders.len() {
            0 => missing.push(format!("{} ({})", Shard { k, n }, Shard { k, n }.file_name())),
            1 => {}
            _ => return Err(format!("part {k}/{n} is present twice: {}", holders.join(", "))),
        }
    }
    if !missing.is_empty() {
        return Err(format!("missing part(s) of {n}: {}", missing.join(", ")));
    }
    let mut slots: Vec<Option<Row>> = vec![None; grid.len()];
    for (f, (s, _, rows)) in &parts {
        for r in rows {
            if !matches(&grid, r) {
                return Err(format!("{}: run {} does not match the grid", name(f), r.index));
            }
            if !s.contains(r.index) {
                return Err(format!("{}: run {} is not in part {s}", name(f), r.index));
            }
            if slots[r.index].replace(*r).is_some() {
                return Err(format!("{}: run {} is present twice", name(f), r.index));
            }
        }
    }
    let absent: Vec<usize> = (0..grid.len()).filter(|&i| slots[i].is_none()).collect();
    if let Some(&i) = absent.first() {
        let shown: Vec<String> = absent
            .iter()
            .take(5)
            .filter_map(|&j| grid.cell(j))
            .map(|c| format!("{} (part {})", c.describe(&grid), Shard { k: j_part(c.index, n), n }))
            .collect();
        let more = if absent.len() > 5 { ", ..." } else { "" };
        return Err(format!(
            "{} of {} runs missing (from run {i}): {}{more}",
            absent.len(),
            grid.len(),
            shown.join("; ")
        ));
    }
    Ok((grid, slots.into_iter().flatten().collect()))
}

fn j_part(index: usize, n: usize) -> usize {
    index % n.max(1) + 1
}
