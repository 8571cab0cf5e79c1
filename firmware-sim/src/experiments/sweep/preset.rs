//! Named sweeps (`--preset NAME`).
//!
//! `robustness`: the headline figure, RMS error against the model error `F` for the eight
//! controllers on tasks 1 (figure 8, position) and 7 (figure 8 with orientation), 20 seeds
//! per point. Its size is chosen so that it finishes on 2 cores in minutes (see the README
//! for the measured time).
use super::axis::{parse_axis, Axis};

/// A preset grid, before the settings of the command line.
#[derive(Clone, Debug, PartialEq)]
pub struct Preset {
    /// Name, also the output folder.
    pub name: &'static str,
    /// Axes.
    pub axes: Vec<Axis>,
    /// Controllers.
    pub controllers: Vec<u8>,
    /// Tasks.
    pub tasks: Vec<u8>,
    /// Seeds.
    pub seeds: Vec<u64>,
}

/// Names of the presets.
pub const NAMES: [&str; 1] = ["robustness"];

/// The preset `name`.
pub fn preset(name: &str) -> Result<Preset, String> {
    match name {
        "robustness" => Ok(Preset {
            name: "robustness",
            axes: vec![parse_axis("model-error=0:0.9:10")?],
            controllers: (1..=8).collect(),
            tasks: vec![1, 7],
            seeds: (1..=20).collect(),
        }),
        other => Err(format!("--preset: unknown preset `{other}` (expected {})", NAMES.join(", "))),
    }
}
