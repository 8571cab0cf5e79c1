//! The link-fault table: controller 5 on task 1 against the image in QEMU under each
//! pattern of [`TABLE`] (the lossy-link issue's patterns, then losses in one direction
//! only), each row judged by every check of `taskspace-pil` ([`crate::cli::failures`]) and
//! by what the link-quality monitor must do on it; writes `STEM.md` and `STEM.csv` (one
//! line per row; default `results/pil_faults`).
//!
//! The expectation of a row follows from its pattern and the monitor's thresholds
//! (`taskspace_servo::LinkQuality`, derived from the loop's delay margin): the monitor
//! counts the good sensor frames, so outside an outage a fraction `f = 1 - drop_down -
//! corrupt_down` of its window is good on average. Below the entry fraction
//! (`enter_below / window`) the link is poor: the monitor must raise `LINK_POOR` and hold
//! the arm (*hold*). At or above the exit fraction (`exit_at / window`) the link is good: the
//! arm must end the run tracking (servo state running, or degraded: the law riding over a
//! few rejected frames; *track*). In between either may
//! hold at the end (*either*). Every row: no failed check, no divergence. The monitor sees
//! only the sensor frames: commands lost on the way up are invisible to it, so the row with
//! losses up only expects tracking, and shows that the loop tracks through them.
use crate::channel::PerDirection;
use crate::cli::{self, failures, Image, LINK_MAX_FLASH};
use crate::report::Case;
use crate::run::PilSpec;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};
use taskspace_servo::{LinkQuality, ServoState};
use taskspace_sim::emulator::config::SimConfig;

pub mod report;

/// The patterns: `cargo xtask pil` flags after `--controller 5 --task 1 --max-time S`.
pub const TABLE: [&[&str]; 9] = [
    &["--seed", "1", "--drop", "0.1"],
    &["--seed", "1", "--burst", "3,0.3"],
    &["--seed", "1", "--corrupt", "0.1"],
    &["--seed", "3", "--corrupt", "0.1"],
    &["--seed", "1", "--drop", "0.1", "--corrupt", "0.1"],
    &["--seed", "1", "--drop", "0.1", "--corrupt", "0.1", "--burst", "3,0.3"],
    &["--seed", "1", "--drop", "0.3", "--corrupt", "0.1"],
    &["--seed", "1", "--drop-down", "0.3", "--corrupt-down", "0.1"],
    &["--seed", "1", "--drop-up", "0.3", "--corrupt-up", "0.1"],
];

/// Default pattern time per row (s): the 4 s ramp cycle and 2 s of the task's window.
pub const MAX_TIME: f64 = 6.0;

/// The servo states in which the law controls the arm: running, or degraded (riding over a
/// few rejected frames on the last command, `taskspace_servo::fault`).
const LAW_STATES: [u8; 2] = [ServoState::CODE_RUNNING, ServoState::CODE_DEGRADED];

/// What a row must show besides passing every check.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Expect {
    /// The link is good: the run ends under the law (running or degraded).
    Track,
    /// The link is poor: the monitor raises `LINK_POOR`.
    Hold,
    /// Between the thresholds: tracking or held.
    Either,
}

impl Expect {
    /// The expectation for a loss pattern under the monitor's thresholds `q` (module docs);
    /// without a monitor nothing is expected of it.
    pub fn of(drop: PerDirection, corrupt: PerDirection, q: Option<LinkQuality>) -> Self {
        let Some(q) = q else { return Expect::Either };
        let f = 1.0 - drop.down - corrupt.down;
        let w = f64::from(q.window.max(1));
        if f < f64::from(q.enter_below) / w {
            Expect::Hold
        } else if f >= f64::from(q.exit_at) / w {
            Expect::Track
        } else {
            Expect::Either
        }
    }

    /// Whether `c` shows it; if not, why.
    pub fn check(self, c: &Case) -> Option<String> {
        let p = &c.pil;
        match self {
            Expect::Track if !LAW_STATES.contains(&p.last_state) => Some(format!(
                "ended in state code {}, not under the law (running or degraded)",
                p.last_state
            )),
            Expect::Hold if p.link_poor_ticks == 0 => Some("LINK_POOR never raised".into()),
            _ => None,
        }
    }

    /// Its name in the report.
    pub fn name(self) -> &'static str {
        match self {
            Expect::Track => "track",
            Expect::Hold => "hold",
            Expect::Either => "either",
        }
    }
}

/// One row's outcome.
pub struct Outcome {
    /// The row's flags.
    pub flags: String,
    /// Its runs.
    pub case: Case,
    /// What it had to show.
    pub expect: Expect,
    /// The failed checks and the unmet expectation.
    pub failed: Vec<String>,
}

/// Options: pattern time per row, rows run at once, firmware directory, output stem.
struct Options {
    max_time: f64,
    jobs: usize,
    firmware: PathBuf,
    out: PathBuf,
}

fn parse(args: &[String], root: &Path) -> Result<Options, String> {
    let mut o = Options {
        max_time: MAX_TIME,
        jobs: std::thread::available_parallelism().map_or(1, |n| n.get()),
        firmware: root.join("firmware/target/thumbv7em-none-eabihf/release"),
        out: root.join("results/pil_faults"),
    };
    let mut it = args.iter();
    while let Some(flag) = it.next() {
        let val = it.next().ok_or_else(|| format!("{flag} needs a value"))?;
        match flag.as_str() {
            "--max-time" => match val.parse::<f64>() {
                Ok(t) if t.is_finite() && t > 0.0 => o.max_time = t,
                _ => return Err(format!("--max-time wants seconds > 0, got `{val}`")),
            },
            "--jobs" => match val.parse::<usize>() {
                Ok(j) if j > 0 => o.jobs = j,
                _ => return Err(format!("--jobs wants an integer > 0, got `{val}`")),
            },
            "--firmware" => o.firmware = PathBuf::from(val),
            "--out" => o.out = PathBuf::from(val),
            other => return Err(format!("unknown flag `{other}` ({USAGE})")),
        }
    }
    Ok(o)
}

const USAGE: &str =
    "usage: taskspace-pil pil-faults [--max-time S] [--jobs J] [--firmware DIR] [--out STEM]";

/// The run of a row: its flags after the fixed ones, parsed as `taskspace-pil` parses them.
fn spec(flags: &[&str], o: &Options, root: &Path) -> Result<PilSpec, String> {
    let max_time = o.max_time.to_string();
    let fixed = ["--controller", "5", "--task", "1", "--max-time", max_time.as_str()];
    let words: Vec<String> = fixed.iter().chain(flags).map(|w| w.to_string()).collect();
    let a = cli::parse(&words, root)?;
    Ok(PilSpec { controller: a.controllers.first().copied().unwrap_or(5), ..a.spec })
}

/// Runs one row and judges it.
fn row(
    flags: &[&str],
    spec: &PilSpec,
    cfg: &SimConfig<7>,
    image: &Image,
) -> Result<Outcome, String> {
    let case = cli::case(spec, cfg, image)?;
    let expect = Expect::of(spec.drop, spec.corrupt, case.quality);
    let mut failed = failures(&case);
    failed.extend(expect.check(&case));
    let flags = flags.join(" ");
    let verdict = if failed.is_empty() {
        "PASS".to_string()
    } else {
        format!("FAIL ({})", failed.join("; "))
    };
    println!(
        "{flags}: rms {:.3} mm, watchdog {}, link-poor {}, hold {}, expect {}: {verdict}",
        1e3 * case.pil.rms_position,
        case.pil.watchdog_ticks,
        case.pil.link_poor_ticks,
        case.pil.hold_ticks,
        expect.name(),
    );
    Ok(Outcome { flags, case, expect, failed })
}

/// Runs the table, `--jobs` rows at once (default: the available cores; each row is one QEMU
/// and the lockstep loop, and the rows are independent, so the results do not depend on
/// it); `args`: `[--max-time S] [--jobs J] [--firmware DIR] [--out STEM]`; `root` is the
/// repository root. Errors if a row fails, after writing the report.
pub fn main(args: &[String], root: &Path) -> Result<(), String> {
    let o = parse(args, root)?;
    let cfg = SimConfig::builtin();
    let specs = TABLE.iter().map(|f| spec(f, &o, root)).collect::<Result<Vec<_>, _>>()?;
    let task = specs.first().map_or(1, |s| s.task);
    let image = Image::find(task, &o.firmware, root)?;
    let next = AtomicUsize::new(0);
    let mut done: Vec<(usize, Result<Outcome, String>)> = std::thread::scope(|s| {
        let workers: Vec<_> = (0..o.jobs.min(TABLE.len()))
            .map(|_| {
                s.spawn(|| {
                    let mut mine = Vec::new();
                    loop {
                        let i = next.fetch_add(1, Ordering::Relaxed);
                        let (Some(flags), Some(spec)) = (TABLE.get(i), specs.get(i)) else {
                            break mine;
                        };
                        mine.push((i, row(flags, spec, &cfg, &image)));
                    }
                })
            })
            .collect();
        workers
            .into_iter()
            .flat_map(|w| {
                w.join().unwrap_or_else(|_| vec![(0, Err("a row's run panicked".into()))])
            })
            .collect()
    });
    done.sort_by_key(|(i, _)| *i);
    let rows = done.into_iter().map(|(_, r)| r).collect::<Result<Vec<_>, _>>()?;
    let mut command = String::from("cargo xtask pil-faults");
    for w in args {
        command.push(' ');
        command.push_str(w);
    }
    if let Some(dir) = o.out.parent() {
        std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    }
    let (md_path, csv_path) = (o.out.with_extension("md"), o.out.with_extension("csv"));
    let q = rows.iter().find_map(|r| r.case.quality);
    let md = report::markdown(&rows, &command, o.max_time, image.flash, q);
    std::fs::write(&md_path, md).map_err(|e| format!("{}: {e}", md_path.display()))?;
    std::fs::write(&csv_path, report::csv(&rows))
        .map_err(|e| format!("{}: {e}", csv_path.display()))?;
    println!("wrote {}, {}", md_path.display(), csv_path.display());
    if image.flash > LINK_MAX_FLASH {
        return Err(format!("link image flash {} > {LINK_MAX_FLASH} bytes", image.flash));
    }
    let bad: Vec<String> = rows
        .iter()
        .filter(|r| !r.failed.is_empty())
        .map(|r| format!("`{}`: {}", r.flags, r.failed.join("; ")))
        .collect();
    if bad.is_empty() {
        Ok(())
    } else {
        Err(format!("rows failed: {}", bad.join(" | ")))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn expectations_follow_the_monitor_thresholds_on_the_sensor_frames() {
        // Thresholds of 21 and 25 of 32 (fractions 0.656 and 0.781; D = 3 ticks).
        let q = Some(LinkQuality { window: 32, enter_below: 21, exit_at: 25 });
        let b = PerDirection::both;
        assert_eq!(Expect::of(b(0.3), b(0.1), q), Expect::Hold);
        assert_eq!(Expect::of(b(0.1), b(0.1), q), Expect::Track);
        assert_eq!(Expect::of(b(0.2), b(0.1), q), Expect::Either);
        // Losses up only: the monitor sees every sensor frame.
        let up = |p| PerDirection { down: 0.0, up: p };
        assert_eq!(Expect::of(up(0.3), up(0.1), q), Expect::Track);
        assert_eq!(Expect::of(b(0.3), b(0.1), None), Expect::Either);
    }

    #[test]
    fn every_row_is_a_pil_run_of_controller_5_on_task_1() {
        let root = Path::new("/r");
        let o = parse(&[], root);
        assert!(o.as_ref().is_ok_and(|o| o.max_time == MAX_TIME && o.jobs >= 1));
        let Ok(o) = o else { return };
        for flags in TABLE {
            let s = spec(flags, &o, root);
            assert!(
                s.as_ref()
                    .is_ok_and(|s| (s.controller, s.task, s.max_time) == (5, 1, Some(MAX_TIME))),
                "{flags:?}: {s:?}"
            );
        }
        assert!(parse(&["--jobs".into(), "0".into()], root).is_err());
    }
}
