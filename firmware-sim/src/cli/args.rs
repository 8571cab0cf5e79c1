//! The flag values of `taskspace-sim`'s command line: numbers, lists, seeds, the `--model`
//! syntax, and the split of `--flag value` / `--flag=value` pairs. Every problem is one line
//! naming the flag and the value at fault.
use crate::experiments::identify::Estimator;
use crate::experiments::models::ModelChoice;
use std::path::PathBuf;

/// Model seed used when `perturbed:F` names none.
pub const DEFAULT_MODEL_SEED: u64 = 1;

/// The accepted spellings (for error messages).
const SYNTAX: &str = "`true`, `perturbed:FRACTION[:SEED]`, `identified[:ESTIMATOR]`, \
                      `virtual`, `ols`, `log_cholesky` or `file:PATH`";

/// Parses the `--model` syntax: `true`, `perturbed:F[:SEED]` (seed default
/// [`DEFAULT_MODEL_SEED`]), `identified` (the virtual-parameter model),
/// `identified:ESTIMATOR` or just `ESTIMATOR`, `file:PATH`.
pub fn parse_model(s: &str) -> Result<ModelChoice, String> {
    if s == "true" {
        return Ok(ModelChoice::True);
    }
    if s == "identified" {
        return Ok(ModelChoice::Identified(Estimator::Virtual));
    }
    if let Some(e) = Estimator::parse(s.strip_prefix("identified:").unwrap_or(s)) {
        return Ok(ModelChoice::Identified(e));
    }
    if let Some(path) = s.strip_prefix("file:") {
        if path.is_empty() {
            return Err("model `file:` names no file".into());
        }
        return Ok(ModelChoice::File(PathBuf::from(path)));
    }
    let Some(rest) = s.strip_prefix("perturbed:") else {
        return Err(format!("unknown model `{s}` (expected {SYNTAX})"));
    };
    let mut parts = rest.split(':');
    let f = parts.next().unwrap_or("");
    let fraction: f64 =
        f.parse().map_err(|_| format!("model perturbation `{f}` is not a number"))?;
    if !(0.0..1.0).contains(&fraction) {
        return Err(format!("model perturbation {fraction} must lie in [0, 1)"));
    }
    let seed = match parts.next() {
        Some(x) => x.parse().map_err(|_| format!("model seed `{x}` is not an unsigned integer"))?,
        None => DEFAULT_MODEL_SEED,
    };
    if parts.next().is_some() {
        return Err(format!("model `{s}` has too many `:` fields"));
    }
    Ok(ModelChoice::Perturbed { fraction, seed })
}

/// The default model of the controllers: identified on the emulated arm, virtual parameters
/// (as on the real arm).
pub const DEFAULT_MODEL: &str = "identified";

/// `results/` of the workspace: the current directory's when it is the workspace root
/// (where `cargo xtask` runs), else the one next to this crate's sources.
pub fn default_out() -> PathBuf {
    let cwd = std::env::current_dir().unwrap_or_else(|_| PathBuf::from("."));
    if cwd.join("firmware-sim").is_dir() && cwd.join("Cargo.toml").is_file() {
        return cwd.join("results");
    }
    let here = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    match here.parent() {
        Some(root) if root.join("Cargo.toml").is_file() => root.join("results"),
        _ => cwd.join("results"),
    }
}

/// `v` as a number.
pub fn number<T: std::str::FromStr>(flag: &str, v: &str) -> Result<T, String> {
    v.parse().map_err(|_| format!("{flag}: `{v}` is not a valid number"))
}

/// `v` as a finite positive number.
pub fn positive(flag: &str, v: &str) -> Result<f64, String> {
    let x: f64 = number(flag, v)?;
    if x.is_finite() && x > 0.0 {
        Ok(x)
    } else {
        Err(format!("{flag}: `{v}` must be a positive number"))
    }
}

/// `v` as a finite non-negative number.
pub fn non_negative(flag: &str, v: &str) -> Result<f64, String> {
    let x: f64 = number(flag, v)?;
    if x.is_finite() && x >= 0.0 {
        Ok(x)
    } else {
        Err(format!("{flag}: `{v}` must be a non-negative number"))
    }
}

/// A controller or task number 1-8.
pub fn one_to_eight(flag: &str, v: &str) -> Result<u8, String> {
    match v.parse::<u8>() {
        Ok(n) if (1..=8).contains(&n) => Ok(n),
        _ => Err(format!("{flag}: `{v}` is not a number from 1 to 8")),
    }
}

/// `all`, or comma-separated numbers 1-8 and ranges `a-b`; sorted, without duplicates.
pub fn parse_list(flag: &str, v: &str) -> Result<Vec<u8>, String> {
    if v == "all" {
        return Ok((1..=8).collect());
    }
    let mut out = Vec::new();
    for part in v.split(',') {
        match part.split_once('-') {
            Some((a, b)) => {
                let (a, b) = (one_to_eight(flag, a)?, one_to_eight(flag, b)?);
                if a > b {
                    return Err(format!("{flag}: empty range `{part}`"));
                }
                out.extend(a..=b);
            }
            None => out.push(one_to_eight(flag, part)?),
        }
    }
    out.sort_unstable();
    out.dedup();
    Ok(out)
}

/// Comma-separated seeds, none repeated.
pub fn parse_seeds(flag: &str, v: &str) -> Result<Vec<u64>, String> {
    let mut out = Vec::new();
    for part in v.split(',') {
        out.push(
            part.parse::<u64>()
                .map_err(|_| format!("{flag}: `{part}` is not an unsigned integer seed"))?,
        );
    }
    let mut seen = out.clone();
    seen.sort_unstable();
    seen.dedup();
    if seen.len() != out.len() {
        return Err(format!("{flag}: `{v}` repeats a seed"));
    }
    Ok(out)
}

/// `NEWTONS@SECONDS`.
pub fn parse_push(v: &str) -> Result<(f64, f64), String> {
    let (f, t) =
        v.split_once('@').ok_or_else(|| format!("--push: `{v}` is not NEWTONS@SECONDS"))?;
    Ok((non_negative("--push", f)?, non_negative("--push", t)?))
}

/// Splits `--flag=value` and `--flag value` into pairs; bare switches get no value; a flag
/// not in `allowed` is an error before any value is taken.
pub fn pairs(
    cmd: &str,
    args: &[String],
    switches: &[&str],
    allowed: &[&str],
) -> Result<Vec<(String, Option<String>)>, String> {
    let mut out = Vec::new();
    let mut it = args.iter();
    while let Some(a) = it.next() {
        if !a.starts_with("--") {
            return Err(format!("unexpected argument `{a}` (flags start with --; see --help)"));
        }
        let name = a.split_once('=').map_or(a.as_str(), |(k, _)| k);
        if name != "--help" && !allowed.contains(&name) {
            return Err(format!("unknown flag `{name}` for `{cmd}` (see --help)"));
        }
        if let Some((k, v)) = a.split_once('=') {
            out.push((k.to_string(), Some(v.to_string())));
        } else if switches.contains(&a.as_str()) || a == "--help" {
            out.push((a.clone(), None));
        } else {
            let v = it.next().ok_or_else(|| format!("{a}: missing value"))?;
            out.push((a.clone(), Some(v.clone())));
        }
    }
    Ok(out)
}
