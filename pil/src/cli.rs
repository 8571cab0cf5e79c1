//! `taskspace-pil --controller N|all --task K [--seed S] [--drop P] [--corrupt P]
//! [--burst START,LENGTH] [--max-time S] [--firmware DIR] [--out STEM]`: per controller, the
//! run against the image in QEMU and against the host node, the checks, the console
//! summary; writes `STEM.md` (default `results/pil.md`) and `STEM.csv` (the per-tick log
//! of the last run).
//!
//! Checks (any failure is an error): the PIL RMS within 1 % of the host `f32` RMS; every
//! frame the line corrupted was rejected by its receiver and every dropped one seen as
//! empty (image counters for setpoint and sensor frames, the arm side's for commands);
//! no accepted torque non-finite or above `tau_max`, no applied torque changing faster than
//! the torque-rate limit, no divergence of the arm (a diverged run still reports, up to
//! then); `--drop` and `--corrupt` take any probability in `[0, 1)`; with `--burst`, the watchdog engaged and the run ended running again; the image ran every cycle, ended on
//! the end-of-run setpoint and reported `result ok`; one instruction count per tick; the
//! image within [`LINK_MAX_FLASH`] and its run's stack within [`LINK_MAX_STACK`].
use crate::controller::{node_config, Controller, HostNode, TORQUE_RATE};
use crate::qemu::{self, Qemu};
use crate::report::{self, Case};
use crate::run::{end_cycle, run, PilResult, PilSpec};
use std::path::{Path, PathBuf};
use taskspace_servo::ServoState;
use taskspace_sim::emulator::config::SimConfig;
use taskspace_sim::runner::tasks::task;

/// Flash budget of a link image (bytes): 96 KiB. The replay images' 64 KiB carry a 6 KB
/// test vector; a link image carries instead the wire codec (CRC table, COBS, frames),
/// the UART driver and the construction of the servo loop at run time, including the
/// derivation of both gain sets from the model and their stability margins (mode analysis,
/// null-space inertias with the sag solve, the margin loops), about 10 KB of it.
pub const LINK_MAX_FLASH: u64 = 98_304;

/// Stack budget of a link image's run (bytes): 16 KiB, the high-water mark of every cycle
/// after the first (deframing, decoding, engaging, the ticks, the hold and the re-engage
/// the link faults bring), measured by painting the stack below the first cycle's.
pub const LINK_MAX_STACK: u64 = 16_384;

/// Parsed arguments.
#[derive(Clone, Debug, PartialEq)]
pub struct Args {
    /// Controllers to run.
    pub controllers: Vec<u8>,
    /// The run (its controller is replaced per case).
    pub spec: PilSpec,
    /// Directory of the firmware images.
    pub firmware: PathBuf,
    /// Output stem.
    pub out: PathBuf,
}

fn prob(v: &str, flag: &str) -> Result<f64, String> {
    match v.parse::<f64>() {
        Ok(p) if (0.0..1.0).contains(&p) => Ok(p),
        _ => Err(format!("{flag} wants a probability in [0, 1), got `{v}`")),
    }
}

/// Parses the arguments after the program name.
pub fn parse(args: &[String], root: &Path) -> Result<Args, String> {
    let mut spec = PilSpec {
        controller: 0,
        task: 0,
        seed: 1,
        drop: 0.0,
        corrupt: 0.0,
        burst: None,
        max_time: None,
    };
    let mut controllers = Vec::new();
    let mut firmware = root.join("firmware/target/thumbv7em-none-eabihf/release");
    let mut out = root.join("results/pil");
    let mut it = args.iter();
    while let Some(flag) = it.next() {
        let val = it.next().ok_or_else(|| format!("{flag} needs a value"))?;
        match flag.as_str() {
            "--controller" => {
                controllers = if val == "all" {
                    (1..=8).collect()
                } else {
                    match val.parse::<u8>() {
                        Ok(n) if (1..=8).contains(&n) => vec![n],
                        _ => return Err(format!("--controller wants 1-8 or all, got `{val}`")),
                    }
                }
            }
            "--task" => match val.parse::<u8>() {
                Ok(n) if (1..=8).contains(&n) => spec.task = n,
                _ => return Err(format!("--task wants 1-8, got `{val}`")),
            },
            "--seed" => {
                spec.seed =
                    val.parse().map_err(|_| format!("--seed wants an integer, got `{val}`"))?
            }
            "--drop" => spec.drop = prob(val, "--drop")?,
            "--corrupt" => spec.corrupt = prob(val, "--corrupt")?,
            "--burst" => {
                let (a, b) = val.split_once(',').ok_or("--burst wants START,LENGTH (s)")?;
                match (a.parse::<f64>(), b.parse::<f64>()) {
                    (Ok(a), Ok(b)) if a.is_finite() && b.is_finite() && b >= 0.0 => {
                        spec.burst = Some((a, b))
                    }
                    _ => return Err(format!("--burst wants START,LENGTH (s), got `{val}`")),
                }
            }
            "--max-time" => match val.parse::<f64>() {
                Ok(t) if t.is_finite() && t > 0.0 => spec.max_time = Some(t),
                _ => return Err(format!("--max-time wants seconds > 0, got `{val}`")),
            },
            "--firmware" => firmware = PathBuf::from(val),
            "--out" => out = PathBuf::from(val),
            other => return Err(format!("unknown flag `{other}`")),
        }
    }
    if controllers.is_empty() || spec.task == 0 {
        return Err("usage: taskspace-pil --controller N|all --task K [--seed S] [--drop P] [--corrupt P] [--burst START,LENGTH] [--max-time S] [--firmware DIR] [--out STEM]".into());
    }
    Ok(Args { controllers, spec, firmware, out })
}

/// Frames of each kind the line corrupted and dropped: (setpoint, sensor, command).
fn fates(r: &PilResult, code: u8) -> [u64; 3] {
    let mut n = [0u64; 3];
    for row in &r.log {
        for (k, f) in row.fates.iter().enumerate() {
            n[k] += u64::from(*f == code);
        }
    }
    n
}

/// The failed checks of a case.
pub fn failures(c: &Case) -> Vec<String> {
    let mut f = Vec::new();
    let p = &c.pil;
    if !(c.rel_diff() <= 0.01) {
        f.push(format!("PIL RMS differs from host f32 RMS by {:.3e} (> 1 %)", c.rel_diff()));
    }
    let (bad, lost) = (fates(p, 2), fates(p, 1));
    let seen = [
        ("corrupted setpoints", bad[0], c.guest("setpoint_rejected")),
        ("corrupted sensor frames", bad[1], c.guest("sensor_rejected")),
        ("corrupted commands", bad[2], u64::from(p.arm_rx.rejected())),
        ("dropped setpoints", lost[0], c.guest("setpoint_empty")),
        ("dropped sensor frames", lost[1], c.guest("sensor_empty")),
        ("dropped commands", lost[2], u64::from(p.arm_rx.empty)),
    ];
    for (what, sent, got) in seen {
        if sent != got {
            f.push(format!("{what}: {sent} on the line, {got} seen by the receiver"));
        }
    }
    if let Some(d) = &p.diverged {
        f.push(format!("the arm {d}"));
    }
    if c.stack > LINK_MAX_STACK {
        f.push(format!("run stack {} > {LINK_MAX_STACK} bytes", c.stack));
    }
    if p.non_finite > 0 || !(p.peak_ratio <= 1.0) {
        f.push(format!(
            "torques: {} non-finite, peak {:.3} of tau_max",
            p.non_finite, p.peak_ratio
        ));
    }
    if !(p.max_rate <= f64::from(TORQUE_RATE) * (1.0 + 1e-4)) {
        f.push(format!(
            "an applied torque changed at {:.1} N m/s (limit {TORQUE_RATE})",
            p.max_rate
        ));
    }
    if c.spec.burst.is_some() && (p.watchdog_ticks == 0 || p.last_state != ServoState::CODE_RUNNING)
    {
        f.push(format!(
            "outage: {} watchdog ticks, final state code {} (want > 0 and 1, running)",
            p.watchdog_ticks, p.last_state
        ));
    }
    if c.insns.len() as u64 != p.ticks || c.guest("cycles") != p.ticks + 1 {
        f.push(format!(
            "the image counted {} windows and {} cycles for {} ticks",
            c.insns.len(),
            c.guest("cycles"),
            p.ticks
        ));
    }
    f
}

fn one<const M: usize>(
    spec: &PilSpec,
    cfg: &SimConfig<7>,
    elf: &Path,
    so: &Path,
) -> Result<Case, String> {
    let config = node_config(cfg)?;
    let mut host = HostNode::<M>::new(config);
    let host_run = run(spec, cfg, &mut host as &mut dyn Controller)?;
    let mut q = Qemu::start(elf, so)?;
    let pil = run(spec, cfg, &mut q)?;
    let t = q.finish(&end_cycle()?)?;
    if !t.success || !t.stdout.contains("result ok") {
        return Err(format!("the image did not end cleanly:\n{}{}", t.stdout, t.stderr));
    }
    let mut insns = qemu::windows(&t.stderr);
    insns.pop(); // the end-of-run cycle's window
    let keys = [
        "cycles",
        "setpoint_good",
        "setpoint_empty",
        "setpoint_rejected",
        "sensor_good",
        "sensor_empty",
        "sensor_rejected",
        "sensor_crc",
        "refused",
        "stack_tick",
    ];
    let guest =
        keys.iter().map(|k| (k.to_string(), qemu::field(&t.stdout, k).unwrap_or(0))).collect();
    let stack = qemu::field(&t.stdout, "stack_tick").unwrap_or(0);
    Ok(Case { spec: *spec, pil, host: host_run, insns, guest, stack })
}

/// Runs the command; `root` is the repository root.
pub fn main(args: &[String], root: &Path) -> Result<(), String> {
    let a = parse(args, root)?;
    let cfg = SimConfig::builtin();
    let t = task(a.spec.task, &cfg).ok_or("no such task")?;
    let m = if t.orientation { 6 } else { 3 };
    let elf = a.firmware.join(format!("taskspace-firmware-link-m{m}"));
    if !elf.exists() {
        return Err(format!("{} not found (cargo xtask pil builds it)", elf.display()));
    }
    let flash = qemu::flash(&elf)?;
    println!("{}: {flash} bytes of flash (budget {LINK_MAX_FLASH})", elf.display());
    let so = qemu::plugin(&root.join("firmware/tools/qemu-insn/insncount.c"))?;
    let mut cases = Vec::new();
    let mut failed = Vec::new();
    for &n in &a.controllers {
        let spec = PilSpec { controller: n, ..a.spec };
        let case = if m == 6 {
            one::<6>(&spec, &cfg, &elf, &so)?
        } else {
            one::<3>(&spec, &cfg, &elf, &so)?
        };
        print!("{}", report::console(&case, cfg.servo_rate_hz));
        for e in failures(&case) {
            println!("FAIL: {e}");
            failed.push(format!("controller {n}: {e}"));
        }
        cases.push(case);
    }
    let mut command = String::from("cargo xtask pil");
    for w in args {
        command.push(' ');
        command.push_str(w);
    }
    if flash > LINK_MAX_FLASH {
        failed.push(format!("link image flash {flash} > {LINK_MAX_FLASH} bytes"));
    }
    let md = report::markdown(&cases, &command, cfg.servo_rate_hz, (m, flash));
    if let Some(dir) = a.out.parent() {
        std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    }
    let (md_path, csv_path) = (a.out.with_extension("md"), a.out.with_extension("csv"));
    std::fs::write(&md_path, md).map_err(|e| format!("{}: {e}", md_path.display()))?;
    let log = cases.last().map(|c| report::log_csv(&c.pil.log)).unwrap_or_default();
    std::fs::write(&csv_path, log).map_err(|e| format!("{}: {e}", csv_path.display()))?;
    println!("wrote {}, {}", md_path.display(), csv_path.display());
    if failed.is_empty() {
        Ok(())
    } else {
        Err(format!("checks failed: {}", failed.join("; ")))
    }
}
