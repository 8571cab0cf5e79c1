//! `taskspace-pil --controller N|all --task K [--seed S] [--drop P] [--corrupt P]
//! [--drop-down P] [--drop-up P] [--corrupt-down P] [--corrupt-up P]
//! [--burst START,LENGTH] [--max-time S] [--firmware DIR] [--out STEM]`: per controller, the
//! run against the image in QEMU and against the host node, the checks, the console
//! summary; writes `STEM.md` (default `results/pil.md`) and `STEM.csv` (the per-tick log
//! of the last run). `--drop` and `--corrupt` set both directions, the `-down` flags
//! (arm to controller: setpoint and sensor frames) and `-up` flags (controller to arm:
//! commands) one; flags apply in order, so `--drop 0.1 --drop-up 0.3` drops 10 % down and
//! 30 % up.
//!
//! Checks (any failure is an error): the PIL RMS within 1 % of the host `f32` RMS; every
//! frame the line corrupted was rejected by its receiver and every dropped one seen as
//! empty (image counters for setpoint and sensor frames, the arm side's for commands);
//! no accepted torque non-finite or above `tau_max`, no applied torque changing faster than
//! the torque-rate limit, no divergence of the arm (a diverged run still reports, up to
//! then); `--drop` and `--corrupt` take any probability in `[0, 1)`; with `--burst`, the watchdog engaged and the run ended running again; the image ran every cycle, ended on
//! the end-of-run setpoint and reported `result ok`; one instruction count per tick; the
//! image within [`LINK_MAX_FLASH`] and its run's stack within [`LINK_MAX_STACK`].
use crate::channel::PerDirection;
use crate::controller::{node_config, Controller, HostNode, TORQUE_RATE};
use crate::qemu::{self, Qemu};
use crate::report::{self, Case};
use crate::run::{end_cycle, run, PilResult, PilSpec};
use std::path::{Path, PathBuf};
use taskspace_servo::ServoState;
use taskspace_sim::emulator::config::SimConfig;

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
        drop: PerDirection::both(0.0),
        corrupt: PerDirection::both(0.0),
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
            "--drop" => spec.drop = PerDirection::both(prob(val, flag)?),
            "--drop-down" => spec.drop.down = prob(val, flag)?,
            "--drop-up" => spec.drop.up = prob(val, flag)?,
            "--corrupt" => spec.corrupt = PerDirection::both(prob(val, flag)?),
            "--corrupt-down" => spec.corrupt.down = prob(val, flag)?,
            "--corrupt-up" => spec.corrupt.up = prob(val, flag)?,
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
        return Err("usage: taskspace-pil --controller N|all --task K [--seed S] [--drop P] [--corrupt P] [--drop-down P] [--drop-up P] [--corrupt-down P] [--corrupt-up P] [--burst START,LENGTH] [--max-time S] [--firmware DIR] [--out STEM]".into());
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

/// The link image for a task and the instruction-counting plugin.
#[derive(Clone, Debug)]
pub struct Image {
    /// Task dimension of the image (3 or 6).
    pub m: usize,
    /// The ELF file.
    pub elf: PathBuf,
    /// Its flash (bytes).
    pub flash: u64,
    /// The TCG plugin.
    pub plugin: PathBuf,
}

impl Image {
    /// The image `firmware` holds for `task` (`taskspace-firmware-link-m3` or `-m6`), and the
    /// plugin built from `root`'s sources.
    pub fn find(task: u8, firmware: &Path, root: &Path) -> Result<Self, String> {
        let t = taskspace_sim::runner::tasks::task(task, &SimConfig::builtin())
            .ok_or_else(|| format!("no task {task}"))?;
        let m = if t.orientation { 6 } else { 3 };
        let elf = firmware.join(format!("taskspace-firmware-link-m{m}"));
        if !elf.exists() {
            return Err(format!("{} not found (cargo xtask pil builds it)", elf.display()));
        }
        let flash = qemu::flash(&elf)?;
        let plugin = qemu::plugin(&root.join("firmware/tools/qemu-insn/insncount.c"))?;
        Ok(Self { m, elf, flash, plugin })
    }
}

/// One case: `spec` against the image in QEMU and against the host node.
pub fn case(spec: &PilSpec, cfg: &SimConfig<7>, image: &Image) -> Result<Case, String> {
    if image.m == 6 {
        one::<6>(spec, cfg, &image.elf, &image.plugin)
    } else {
        one::<3>(spec, cfg, &image.elf, &image.plugin)
    }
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
    let quality = host.node().servo().and_then(|s| s.faults().link_quality);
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
    Ok(Case { spec: *spec, pil, host: host_run, insns, guest, stack, quality })
}

/// Runs the command; `root` is the repository root.
pub fn main(args: &[String], root: &Path) -> Result<(), String> {
    let a = parse(args, root)?;
    let cfg = SimConfig::builtin();
    let image = Image::find(a.spec.task, &a.firmware, root)?;
    let (m, flash) = (image.m, image.flash);
    println!("{}: {flash} bytes of flash (budget {LINK_MAX_FLASH})", image.elf.display());
    let mut cases = Vec::new();
    let mut failed = Vec::new();
    for &n in &a.controllers {
        let spec = PilSpec { controller: n, ..a.spec };
        let case = case(&spec, &cfg, &image)?;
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

#[cfg(test)]
mod tests {
    use super::*;

    fn words(s: &str) -> Vec<String> {
        s.split_whitespace().map(String::from).collect()
    }

    #[test]
    fn loss_flags_set_both_directions_or_one_in_order() {
        let root = Path::new("/r");
        let loss = |w: &str| parse(&words(w), root).map(|a| (a.spec.drop, a.spec.corrupt));
        assert_eq!(
            loss("--controller 5 --task 1 --drop 0.1 --corrupt 0.2"),
            Ok((PerDirection::both(0.1), PerDirection::both(0.2)))
        );
        assert_eq!(
            loss("--controller 5 --task 1 --drop 0.1 --drop-up 0.3 --corrupt-down 0.05"),
            Ok((PerDirection { down: 0.1, up: 0.3 }, PerDirection { down: 0.05, up: 0.0 }))
        );
        assert_eq!(PerDirection { down: 0.1, up: 0.3 }.to_string(), "0.1 down, 0.3 up");
        // A later `--drop` sets both again.
        let a = parse(&words("--controller 5 --task 1 --drop-up 0.3 --drop 0.2"), root);
        assert_eq!(a.map(|a| a.spec.drop), Ok(PerDirection::both(0.2)));
        for bad in ["--drop-up 1", "--corrupt-down -0.1", "--drop-down x"] {
            let r = parse(&words(&format!("--controller 5 --task 1 {bad}")), root);
            assert!(r.is_err_and(|e| e.contains("probability")), "{bad}");
        }
    }
}
