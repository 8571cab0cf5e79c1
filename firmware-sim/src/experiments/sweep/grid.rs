//! The grid of a sweep and the enumeration of its runs.
//!
//! A grid is the product `axis_1 x ... x axis_k x controllers x tasks x seeds`; run `i`
//! (0-based) is the `i`-th combination in row-major order with the seed varying fastest and
//! the first `--axis` slowest. Axes that are not swept take their neutral value
//! ([`AxisKind::neutral`]), so every run has a value on every axis. Settings that change
//! results without being axes (the base model, switches, a preview length) are carried as
//! opaque `key=value` strings so that part files of different sweeps never merge.
use super::axis::{Axis, AxisKind, ALL_AXES};

/// Largest grid accepted (runs).
pub const MAX_RUNS: usize = 10_000_000;

/// A sweep's grid.
#[derive(Clone, Debug, PartialEq)]
pub struct Grid {
    /// Name (the output folder `results/sweep/<name>`).
    pub name: String,
    /// Swept axes, slowest first; each kind at most once.
    pub axes: Vec<Axis>,
    /// Controllers (1-8).
    pub controllers: Vec<u8>,
    /// Tasks (1-8).
    pub tasks: Vec<u8>,
    /// Noise seeds.
    pub seeds: Vec<u64>,
    /// Settings that change results (`key=value`), in a fixed order.
    pub settings: Vec<String>,
}

/// One run of the grid.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cell {
    /// Run index in the grid.
    pub index: usize,
    /// Value of every axis, in the order of [`ALL_AXES`].
    pub values: [f64; 5],
    /// Controller.
    pub controller: u8,
    /// Task.
    pub task: u8,
    /// Seed.
    pub seed: u64,
}

impl Cell {
    /// The value of axis `kind`.
    pub fn value(&self, kind: AxisKind) -> f64 {
        self.values[kind as usize]
    }

    /// `controller 3, task 1, seed 4, model-error 0.2` (the swept axes of `grid`).
    pub fn describe(&self, grid: &Grid) -> String {
        let mut s = format!(
            "run {}: controller {}, task {}, seed {}",
            self.index, self.controller, self.task, self.seed
        );
        for a in &grid.axes {
            s.push_str(&format!(", {} {}", a.kind.name(), self.value(a.kind)));
        }
        s
    }
}

impl Grid {
    /// Checks the grid: something to run, each axis once, not too large.
    pub fn validate(&self) -> Result<(), String> {
        for (i, a) in self.axes.iter().enumerate() {
            if self.axes[..i].iter().any(|b| b.kind == a.kind) {
                return Err(format!("--axis {}: given twice", a.kind.name()));
            }
            if a.values.is_empty() {
                return Err(format!("--axis {}: no values", a.kind.name()));
            }
        }
        for (what, empty) in [
            ("--controllers", self.controllers.is_empty()),
            ("--tasks", self.tasks.is_empty()),
            ("--seeds", self.seeds.is_empty()),
        ] {
            if empty {
                return Err(format!("{what}: empty list"));
            }
        }
        match self.checked_len() {
            Some(n) if n <= MAX_RUNS => Ok(()),
            _ => Err(format!("the grid has more than {MAX_RUNS} runs")),
        }
    }

    fn checked_len(&self) -> Option<usize> {
        let mut n = self.controllers.len().checked_mul(self.tasks.len())?;
        n = n.checked_mul(self.seeds.len())?;
        for a in &self.axes {
            n = n.checked_mul(a.values.len())?;
        }
        Some(n)
    }

    /// Number of runs.
    pub fn len(&self) -> usize {
        self.checked_len().unwrap_or(usize::MAX)
    }

    /// Whether the grid has no run.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The axis `kind`, if swept.
    pub fn axis(&self, kind: AxisKind) -> Option<&Axis> {
        self.axes.iter().find(|a| a.kind == kind)
    }

    /// Run `index`, `None` past the end.
    pub fn cell(&self, index: usize) -> Option<Cell> {
        if index >= self.len() {
            return None;
        }
        let mut rest = index;
        let mut digit = |n: usize| {
            let d = rest % n;
            rest /= n;
            d
        };
        let seed = self.seeds[digit(self.seeds.len())];
        let task = self.tasks[digit(self.tasks.len())];
        let controller = self.controllers[digit(self.controllers.len())];
        let mut values = ALL_AXES.map(AxisKind::neutral);
        for a in self.axes.iter().rev() {
            values[a.kind as usize] = a.values[digit(a.values.len())];
        }
        Some(Cell { index, values, controller, task, seed })
    }

    /// Every run, in order.
    pub fn cells(&self) -> impl Iterator<Item = Cell> + '_ {
        (0..self.len()).map_while(|i| self.cell(i))
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::super::axis::parse_axis;
    use super::*;

    pub(crate) fn small() -> Grid {
        Grid {
            name: "t".into(),
            axes: vec![parse_axis("payload=0,1").unwrap(), parse_axis("gain-scale=1,2,3").unwrap()],
            controllers: vec![1, 5],
            tasks: vec![1],
            seeds: vec![7, 8],
            settings: vec![],
        }
    }

    #[test]
    fn enumeration_is_row_major_with_seeds_fastest() {
        let g = small();
        assert_eq!(g.len(), 2 * 3 * 2 * 2);
        let cells: Vec<Cell> = g.cells().collect();
        assert_eq!(cells.len(), 24);
        assert_eq!((cells[0].seed, cells[1].seed), (7, 8));
        assert_eq!(cells[2].controller, 5);
        assert_eq!(cells[4].value(AxisKind::GainScale), 2.0);
        assert_eq!(cells[12].value(AxisKind::Payload), 1.0);
        assert_eq!(cells[23].value(AxisKind::NoiseScale), 1.0, "not swept: neutral");
        assert!(g.cell(24).is_none());
        let mut keys: Vec<String> = cells.iter().map(|c| format!("{c:?}")).collect();
        keys.iter_mut().for_each(|k| *k = k.split_once(',').unwrap().1.to_string());
        keys.sort();
        keys.dedup();
        assert_eq!(keys.len(), 24, "every combination once");
    }

    #[test]
    fn validation() {
        let mut g = small();
        g.axes.push(parse_axis("payload=3").unwrap());
        assert!(g.validate().unwrap_err().contains("given twice"));
        let mut g = small();
        g.seeds.clear();
        assert!(g.validate().unwrap_err().contains("--seeds"));
        assert!(small().validate().is_ok());
    }
}
