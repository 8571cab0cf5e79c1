//! The axes of a sweep and the `NAME=VALUES` syntax of `--axis`.
//!
//! | axis | column of `runs.csv` | unit | neutral | domain | what it changes in a run |
//! |---|---|---|---|---|---|
//! | `model-error` | `model_error` | fraction | 0 | `[0, 1)` | the controller's model: the base model (`--model`, by default the identified one) perturbed as `perturbed:F` does, the perturbation drawn from the run's seed; 0 is the base model itself |
//! | `payload` | `payload_kg` | kg | 0 | `>= 0` | point mass at the end effector, unknown to the controller |
//! | `noise-scale` | `noise_scale` | factor | 1 | `>= 0` | joint-position and load-cell noise standard deviations (quantisation unchanged) |
//! | `gain-scale` | `gain_scale` | factor | 1 | `> 0` | task gains: stiffnesses times `s`, dampings times `sqrt s` (same damping ratio) |
//! | `bandwidth` | `bandwidth_hz` | Hz | 60 | `> 0` | torque-loop bandwidth of every actuator |
//!
//! Values: `A:B:K` is `K >= 1` evenly spaced values from `A` to `B` inclusive (`A <= B`;
//! `K = 1` needs `A = B`), each rounded to 11 significant digits so that `0:1:11` gives
//! `0.3` and not `0.30000000000000004`; `a,b,c` is a list. Values are sorted and must be
//! distinct and finite. Every problem is one line naming the axis and the value.
use core::fmt;

/// One axis of a sweep.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum AxisKind {
    /// Amplitude `F` of the perturbation of the controller's model.
    ModelError,
    /// Payload at the end effector (kg).
    Payload,
    /// Factor on the sensor noise.
    NoiseScale,
    /// Factor on the task gains.
    GainScale,
    /// Actuator torque-loop bandwidth (Hz).
    Bandwidth,
}

/// Every axis, in the column order of `runs.csv`.
pub const ALL_AXES: [AxisKind; 5] = [
    AxisKind::ModelError,
    AxisKind::Payload,
    AxisKind::NoiseScale,
    AxisKind::GainScale,
    AxisKind::Bandwidth,
];

/// Default actuator bandwidth of the emulator (Hz), the neutral value of `bandwidth`; a test
/// checks it against `SimConfig`.
pub const NEUTRAL_BANDWIDTH_HZ: f64 = 60.0;

impl AxisKind {
    /// The name used by `--axis`.
    pub fn name(self) -> &'static str {
        match self {
            AxisKind::ModelError => "model-error",
            AxisKind::Payload => "payload",
            AxisKind::NoiseScale => "noise-scale",
            AxisKind::GainScale => "gain-scale",
            AxisKind::Bandwidth => "bandwidth",
        }
    }

    /// The column of `runs.csv`.
    pub fn column(self) -> &'static str {
        match self {
            AxisKind::ModelError => "model_error",
            AxisKind::Payload => "payload_kg",
            AxisKind::NoiseScale => "noise_scale",
            AxisKind::GainScale => "gain_scale",
            AxisKind::Bandwidth => "bandwidth_hz",
        }
    }

    /// An axis label for plots.
    pub fn label(self) -> &'static str {
        match self {
            AxisKind::ModelError => "model error F (0 = identified model)",
            AxisKind::Payload => "payload (kg)",
            AxisKind::NoiseScale => "sensor noise scale",
            AxisKind::GainScale => "task gain scale",
            AxisKind::Bandwidth => "actuator bandwidth (Hz)",
        }
    }

    /// The value of a run that does not sweep this axis.
    pub fn neutral(self) -> f64 {
        match self {
            AxisKind::ModelError | AxisKind::Payload => 0.0,
            AxisKind::NoiseScale | AxisKind::GainScale => 1.0,
            AxisKind::Bandwidth => NEUTRAL_BANDWIDTH_HZ,
        }
    }

    /// The axis called `name`.
    pub fn parse(name: &str) -> Result<Self, String> {
        ALL_AXES.into_iter().find(|a| a.name() == name).ok_or_else(|| {
            let names: Vec<&str> = ALL_AXES.iter().map(|a| a.name()).collect();
            format!("--axis: unknown axis `{name}` (expected one of {})", names.join(", "))
        })
    }

    /// Why `v` is outside this axis's domain, if it is.
    fn check(self, v: f64) -> Result<(), String> {
        let why = match self {
            AxisKind::ModelError if !(0.0..1.0).contains(&v) => "must lie in [0, 1)",
            AxisKind::Payload if v < 0.0 => "is a negative payload",
            AxisKind::NoiseScale if v < 0.0 => "is a negative noise scale",
            AxisKind::GainScale | AxisKind::Bandwidth if !(v > 0.0) => "must be positive",
            _ => return Ok(()),
        };
        Err(format!("--axis {}: {v} {why}", self.name()))
    }
}

/// An axis with its values (sorted, distinct).
#[derive(Clone, Debug, PartialEq)]
pub struct Axis {
    /// Which axis.
    pub kind: AxisKind,
    /// Its values.
    pub values: Vec<f64>,
}

impl fmt::Display for Axis {
    /// `NAME=v1,v2,...`: the canonical spelling, which parses back to the same axis.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let vals: Vec<String> = self.values.iter().map(|v| format!("{v}")).collect();
        write!(f, "{}={}", self.kind.name(), vals.join(","))
    }
}

/// Rounds to 11 significant digits (through the decimal form, hence exactly reproducible).
fn round11(v: f64) -> f64 {
    format!("{v:.10e}").parse().unwrap_or(v)
}

fn number(kind: AxisKind, s: &str) -> Result<f64, String> {
    match s.trim().parse::<f64>() {
        Ok(v) if v.is_finite() => Ok(v),
        _ => Err(format!("--axis {}: `{s}` is not a finite number", kind.name())),
    }
}

/// Parses `NAME=A:B:K` or `NAME=a,b,c`.
pub fn parse_axis(spec: &str) -> Result<Axis, String> {
    let (name, vals) = spec.split_once('=').ok_or_else(|| {
        format!("--axis: `{spec}` is not NAME=VALUES (e.g. model-error=0:0.5:11)")
    })?;
    let kind = AxisKind::parse(name.trim())?;
    let empty = || format!("--axis {}: empty range `{vals}`", kind.name());
    let mut values = if vals.contains(':') {
        let parts: Vec<&str> = vals.split(':').collect();
        let [a, b, k] = parts[..] else {
            return Err(format!("--axis {}: `{vals}` is not START:STOP:COUNT", kind.name()));
        };
        let (a, b) = (number(kind, a)?, number(kind, b)?);
        let k: usize = k.trim().parse().map_err(|_| {
            format!("--axis {}: count `{k}` is not a non-negative integer", kind.name())
        })?;
        if k == 0 || a > b || (k == 1 && a != b) {
            return Err(empty());
        }
        if k > 100_000 {
            return Err(format!("--axis {}: {k} values is more than 100000", kind.name()));
        }
        let step = if k > 1 { (b - a) / (k - 1) as f64 } else { 0.0 };
        (0..k).map(|i| if i + 1 == k { b } else { round11(a + step * i as f64) }).collect()
    } else {
        if vals.trim().is_empty() {
            return Err(empty());
        }
        vals.split(',').map(|x| number(kind, x)).collect::<Result<Vec<f64>, _>>()?
    };
    values.sort_by(f64::total_cmp);
    if let Some(w) = values.windows(2).find(|w| w[0] == w[1]) {
        return Err(format!("--axis {}: value {} is repeated", kind.name(), w[0]));
    }
    for &v in &values {
        kind.check(v)?;
    }
    Ok(Axis { kind, values })
}

#[cfg(test)]
#[allow(clippy::unwrap_used)]
mod tests {
    use super::*;

    #[test]
    fn ranges_and_lists() {
        let a = parse_axis("model-error=0:0.5:11").unwrap();
        assert_eq!(a.kind, AxisKind::ModelError);
        assert_eq!(a.values.len(), 11);
        assert_eq!(a.values[3], 0.15);
        assert_eq!(a.values[10], 0.5);
        assert_eq!(parse_axis("payload=1,0,0.5").unwrap().values, vec![0.0, 0.5, 1.0]);
        assert_eq!(parse_axis("gain-scale=2:2:1").unwrap().values, vec![2.0]);
        let canon = parse_axis(&a.to_string()).unwrap();
        assert_eq!(canon, a);
    }

    #[test]
    fn bad_specs_are_one_line_each() {
        for (spec, needle) in [
            ("model-error=0:0.5:0", "empty range"),
            ("model-error=0.5:0:3", "empty range"),
            ("payload=", "empty range"),
            ("payload=1:2:1", "empty range"),
            ("stiffness=1,2", "unknown axis `stiffness`"),
            ("noise-scale=-1,1", "negative noise scale"),
            ("model-error=0,1", "[0, 1)"),
            ("gain-scale=0,1", "must be positive"),
            ("payload=a", "not a finite number"),
            ("payload=1,1", "repeated"),
            ("payload", "NAME=VALUES"),
            ("bandwidth=1:2", "START:STOP:COUNT"),
        ] {
            let e = parse_axis(spec).unwrap_err();
            assert!(e.contains(needle), "{spec}: {e}");
            assert!(!e.contains('\n'), "{spec}: one line");
        }
    }
}
