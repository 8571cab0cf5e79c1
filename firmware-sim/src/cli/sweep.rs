//! Argument parsing of `taskspace-sim sweep` (`cargo xtask sweep`).
//!
//! `sweep [--preset NAME] [--axis NAME=VALUES]... [--controllers L] [--tasks L] [--seeds S]
//! [--name N] [--out DIR] [--shard K/N] [--model M] [--jobs J] [--noiseless] [--no-friction]
//! [--no-plots] [--max-time S]` runs a grid; `sweep --merge DIR [--out OUT] [--no-plots]`
//! joins its part files. A preset gives the grid and the name; explicit flags override
//! its parts (`--axis` replaces all its axes). Seeds are a list of numbers and ranges
//! `a-b`. The output folder defaults to `results/sweep/<name>` (name `custom` without a
//! preset) and, for a merge, to `DIR`.
use super::args::{default_out, pairs, parse_list, parse_model, positive, DEFAULT_MODEL};
use crate::experiments::models::ModelChoice;
use crate::experiments::sweep::axis::{parse_axis, AxisKind};
use crate::experiments::sweep::grid::Grid;
use crate::experiments::sweep::preset::preset;
use crate::experiments::sweep::shard::Shard;
use crate::experiments::sweep::SweepOptions;
use std::path::PathBuf;

/// A parsed `sweep` command line.
#[derive(Clone, Debug, PartialEq)]
pub enum Sweep {
    /// `--help`.
    Help,
    /// A grid or one of its shards.
    Run(SweepOptions),
    /// `--merge DIR`.
    Merge(MergeOptions),
}

/// `taskspace-sim sweep --merge`.
#[derive(Clone, Debug, PartialEq)]
pub struct MergeOptions {
    /// Folder of the part files.
    pub dir: PathBuf,
    /// Output folder.
    pub out: PathBuf,
    /// Write the figures.
    pub plots: bool,
}

const FLAGS: [&str; 15] = [
    "--preset",
    "--axis",
    "--controllers",
    "--tasks",
    "--seeds",
    "--name",
    "--out",
    "--shard",
    "--merge",
    "--model",
    "--jobs",
    "--noiseless",
    "--no-friction",
    "--no-plots",
    "--max-time",
];

/// Seeds: numbers and ranges `a-b`, in the order given, without repeats.
pub fn parse_seed_ranges(flag: &str, v: &str) -> Result<Vec<u64>, String> {
    let num = |s: &str| {
        s.trim().parse::<u64>().map_err(|_| format!("{flag}: `{s}` is not an unsigned integer"))
    };
    let mut out = Vec::new();
    for part in v.split(',') {
        match part.split_once('-') {
            Some((a, b)) => {
                let (a, b) = (num(a)?, num(b)?);
                if a > b || b - a >= 1_000_000 {
                    return Err(format!("{flag}: empty or too long range `{part}`"));
                }
                out.extend(a..=b);
            }
            None => out.push(num(part)?),
        }
    }
    let mut seen = out.clone();
    seen.sort_unstable();
    seen.dedup();
    if seen.len() != out.len() {
        return Err(format!("{flag}: `{v}` repeats a seed"));
    }
    Ok(out)
}

/// Parses the arguments after `sweep`.
pub fn parse(args: &[String]) -> Result<Sweep, String> {
    let flags = pairs("sweep", args, &["--noiseless", "--no-friction", "--no-plots"], &FLAGS)?;
    if flags.iter().any(|(k, _)| k == "--help") {
        return Ok(Sweep::Help);
    }
    let get = |name: &str| {
        flags.iter().rev().find(|(k, _)| k == name).map(|(_, v)| v.as_deref().unwrap_or(""))
    };
    let has = |name: &str| flags.iter().any(|(k, _)| k == name);
    let plots = !has("--no-plots");
    if let Some(dir) = get("--merge") {
        if let Some((k, _)) =
            flags.iter().find(|(k, _)| !["--merge", "--out", "--no-plots"].contains(&k.as_str()))
        {
            return Err(format!(
                "--merge: `{k}` does not apply to a merge (only --out, --no-plots)"
            ));
        }
        let dir = PathBuf::from(dir);
        let out = get("--out").map_or_else(|| dir.clone(), PathBuf::from);
        return Ok(Sweep::Merge(MergeOptions { dir, out, plots }));
    }
    let mut grid = Grid {
        name: "custom".into(),
        axes: vec![],
        controllers: (1..=8).collect(),
        tasks: vec![1],
        seeds: vec![1, 2, 3],
        settings: vec![],
    };
    if let Some(p) = get("--preset") {
        let p = preset(p)?;
        grid = Grid {
            name: p.name.into(),
            axes: p.axes,
            controllers: p.controllers,
            tasks: p.tasks,
            seeds: p.seeds,
            settings: vec![],
        };
    }
    let axes: Vec<&str> = flags
        .iter()
        .filter(|(k, _)| k == "--axis")
        .map(|(_, v)| v.as_deref().unwrap_or(""))
        .collect();
    if !axes.is_empty() {
        grid.axes = axes.into_iter().map(parse_axis).collect::<Result<_, _>>()?;
    }
    if let Some(v) = get("--controllers") {
        grid.controllers = parse_list("--controllers", v)?;
    }
    if let Some(v) = get("--tasks") {
        grid.tasks = parse_list("--tasks", v)?;
    }
    if let Some(v) = get("--seeds") {
        grid.seeds = parse_seed_ranges("--seeds", v)?;
    }
    if let Some(v) = get("--name") {
        if v.is_empty() || !v.chars().all(|c| c.is_ascii_alphanumeric() || c == '-' || c == '_') {
            return Err(format!("--name: `{v}` must be letters, digits, `-` or `_`"));
        }
        grid.name = v.into();
    }
    grid.validate()?;
    let model = parse_model(get("--model").unwrap_or(DEFAULT_MODEL))
        .map_err(|e| format!("--model: {e}"))?;
    if grid.axis(AxisKind::ModelError).is_some() && matches!(model, ModelChoice::Perturbed { .. }) {
        return Err("--model: the model-error axis perturbs the base model itself; give `true`, an identified or a file model".into());
    }
    let jobs = match get("--jobs") {
        None => std::thread::available_parallelism().map_or(2, |n| n.get()),
        Some(v) => match v.parse::<usize>() {
            Ok(j) if j >= 1 => j,
            _ => return Err(format!("--jobs: `{v}` is not a positive integer")),
        },
    };
    let out =
        get("--out").map_or_else(|| default_out().join("sweep").join(&grid.name), PathBuf::from);
    Ok(Sweep::Run(SweepOptions {
        model,
        shard: get("--shard").map(Shard::parse).transpose()?,
        jobs,
        out,
        noiseless: has("--noiseless"),
        frictionless: has("--no-friction"),
        max_time: get("--max-time").map(|v| positive("--max-time", v)).transpose()?,
        plots,
        progress: true,
        grid,
    }))
}
