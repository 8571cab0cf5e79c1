//! One run's line of `runs.csv` and of the part files.
//!
//! Columns: `run` (index in the grid), the five axis values (`model_error`, `payload_kg`,
//! `noise_scale`, `gain_scale`, `bandwidth_hz`), `controller`, `task`, `seed`,
//! `rms_position_m`, `rms_orientation` (`|e_o|`, empty for tasks 1-6), `diverged` (0 or 1:
//! stopped early, see [`crate::runner::run`]), then one `ticks_<flag>` column per servo flag
//! (`taskspace_servo::Flags::NAMED`, `-` written `_`): the number of ticks on which the
//! servo loop raised it. Floats are in Rust's shortest round-trip form, so a line parses back
//! to the same numbers and prints to the same bytes.
use super::axis::ALL_AXES;
use taskspace_servo::Flags;

/// Number of fault-count columns.
pub const FLAGS: usize = Flags::NAMED.len();

/// One run's outcome.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Row {
    /// Run index in the grid.
    pub index: usize,
    /// Axis values, in the order of [`ALL_AXES`].
    pub values: [f64; 5],
    /// Controller.
    pub controller: u8,
    /// Task.
    pub task: u8,
    /// Seed.
    pub seed: u64,
    /// RMS position error (m).
    pub rms_position: f64,
    /// RMS orientation error (tasks 7-8).
    pub rms_orientation: Option<f64>,
    /// Stopped early.
    pub diverged: bool,
    /// Ticks on which each flag of `Flags::NAMED` was raised.
    pub flag_ticks: [u32; FLAGS],
}

/// The header line (no newline).
pub fn header() -> String {
    let mut cols: Vec<String> = vec!["run".into()];
    cols.extend(ALL_AXES.iter().map(|a| a.column().to_string()));
    for c in ["controller", "task", "seed", "rms_position_m", "rms_orientation", "diverged"] {
        cols.push(c.into());
    }
    cols.extend(Flags::NAMED.iter().map(|(_, n)| format!("ticks_{}", n.replace('-', "_"))));
    cols.join(",")
}

impl Row {
    /// The CSV line (no newline).
    pub fn line(&self) -> String {
        let mut f: Vec<String> = vec![self.index.to_string()];
        f.extend(self.values.iter().map(|v| format!("{v}")));
        f.push(self.controller.to_string());
        f.push(self.task.to_string());
        f.push(self.seed.to_string());
        f.push(format!("{}", self.rms_position));
        f.push(self.rms_orientation.map(|x| format!("{x}")).unwrap_or_default());
        f.push(u8::from(self.diverged).to_string());
        f.extend(self.flag_ticks.iter().map(u32::to_string));
        f.join(",")
    }

    /// Parses a line written by [`Row::line`].
    pub fn parse(line: &str) -> Result<Self, String> {
        let f: Vec<&str> = line.split(',').collect();
        let want = 12 + FLAGS;
        if f.len() != want {
            return Err(format!("{} fields, expected {want}", f.len()));
        }
        fn num<T: core::str::FromStr>(what: &str, s: &str) -> Result<T, String> {
            s.parse().map_err(|_| format!("{what} `{s}` is not a number"))
        }
        let mut values = [0.0; 5];
        for (i, a) in ALL_AXES.iter().enumerate() {
            values[i] = num(a.column(), f[1 + i])?;
        }
        let mut flag_ticks = [0u32; FLAGS];
        for (i, t) in flag_ticks.iter_mut().enumerate() {
            *t = num("fault count", f[12 + i])?;
        }
        Ok(Row {
            index: num("run", f[0])?,
            values,
            controller: num("controller", f[6])?,
            task: num("task", f[7])?,
            seed: num("seed", f[8])?,
            rms_position: num("rms_position_m", f[9])?,
            rms_orientation: match f[10] {
                "" => None,
                s => Some(num("rms_orientation", s)?),
            },
            diverged: match f[11] {
                "0" => false,
                "1" => true,
                s => return Err(format!("diverged `{s}` is not 0 or 1")),
            },
            flag_ticks,
        })
    }
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    #[test]
    fn lines_round_trip_bit_for_bit() {
        let mut flag_ticks = [0; FLAGS];
        flag_ticks[6] = 12;
        let r = Row {
            index: 41,
            values: [0.1, 0.0, 1.0, 1.5, 60.0],
            controller: 6,
            task: 7,
            seed: 3,
            rms_position: 0.1 + 0.2,
            rms_orientation: Some(1.0 / 3.0),
            diverged: true,
            flag_ticks,
        };
        let l = r.line();
        let back = Row::parse(&l).unwrap();
        assert_eq!(back, r);
        assert_eq!(back.line(), l);
        assert_eq!(header().split(',').count(), l.split(',').count());
        assert!(header().contains(",ticks_saturated,"));
        let no_o = Row { rms_orientation: None, diverged: false, ..r };
        assert_eq!(Row::parse(&no_o.line()).unwrap(), no_o);
        assert!(Row::parse("1,2").unwrap_err().contains("fields"));
    }
}
