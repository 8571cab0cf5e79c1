//! Argument parsing of `taskspace-sim` (`cargo xtask paper | sim | compliance | identify |
//! faults | sweep`).
//!
//! Every problem is reported as one line naming the flag and the value at fault; the binary
//! prints it and exits with status 2 (usage) or 1 (a failed run), never with a panic.
use crate::experiments::compliance::ComplianceOptions;
use crate::experiments::faults::{FaultOptions, INJECT_AT};
use crate::experiments::models::ModelChoice;
use crate::experiments::paper::PaperOptions;
use crate::runner::run::Push;
use std::path::PathBuf;
use taskspace_control::NullObjective;

pub mod args;
pub mod own_arm;
pub mod sweep;

pub use args::{default_out, parse_model, DEFAULT_MODEL, DEFAULT_MODEL_SEED};
use args::{
    non_negative, number, one_to_eight, pairs, parse_list, parse_push, parse_seeds, positive,
};

/// Usage text.
pub const USAGE: &str = "usage: taskspace-sim <command> [flags]

commands:
  paper        all tasks x controllers x seeds on the built-in arm: results/runs.csv,
               results/tables.md, results/tracking_task{1,4,6}.png
  sim          one run: per-tick CSV log and a tracking plot
  compliance   push during the slow figure 8, per controller: results/compliance.md
  identify     excitation on the emulated arm, OLS / virtual-parameter / log-Cholesky fits:
               results/identified/{ols,virtual,log_cholesky}.json, results/identification.md
  faults       fault injection during task 1 under each controller: results/faults.md
               (flags: --controller N or --controllers LIST (default 1-8; with --robot: 5),
               --task K, --seed S, --duration S, --out DIR)
  sweep        a grid of model error, payload, sensor noise, gains, actuator bandwidth x
               controllers x tasks x seeds: results/sweep/<name>/{runs.csv,report.md,*.png};
               --shard K/N runs one slice (part-K-of-N.csv), --merge DIR joins them
  limits       a figure 8 next to a joint limit, controllers 1-8 with the posture, limits
               and both null-space objectives: results/limits.md (flags: --controllers LIST,
               --cycles N measured figure-8 cycles (default 1), --out DIR)
  actuator     the physical hydraulic actuator of each joint under its torque loop:
               results/actuator.md, results/actuator_bode.png (flags: --joint J --out DIR)
  help         this text

paper flags:
  --controllers LIST   controllers to run (default 1-8); LIST like 1,3,5 or 2-6 or all
  --tasks LIST         tasks to run (default 1-8)
  --seeds LIST         noise seeds (default 1,2,3)
sim flags:
  --controller N       controller 1-8 (required)
  --task K             task 1-8 (required)
  --seed S             noise seed (default 1)
  --payload KG         point mass at the end effector, unknown to the controller (default 0)
  --push N@T           push of N newtons at pattern time T s, towards the body
  --push-duration S    duration of the push (default 0.3 s)
  --max-time S         stop after S seconds of the pattern (a preview)
  --null-space OBJ     what the redundancy is spent on: posture (default) | limits (joint-
                       limit avoidance) | both
compliance flags:
  --controllers LIST   (default 1-8)
  --seed S             (default 1)
  --force N            push force (default 30 N)
  --at T               push start, pattern time (default 5 s: the first measured cycle)
  --push-duration S    (default 0.3 s)
identify flags:
  --seed S             excitation and noise seed (default 1)
  --quick              short excitation (8 s), 1,000 postures, no gradient descent (tests)
  --no-controllers     skip running controllers 3, 4, 6-8 on the identified models
sweep flags:
  --preset NAME        a named grid: robustness (RMS vs model error, controllers 1-8,
                       tasks 1 and 7, 20 seeds); other flags override its parts
  --axis NAME=VALUES   a swept axis, repeatable; NAME model-error (0 = the --model itself,
                       by default identified) | payload (kg) | noise-scale | gain-scale |
                       bandwidth (Hz); VALUES START:STOP:COUNT or a,b,c
  --controllers LIST   (default 1-8)   --tasks LIST (default 1)   --seeds 1-20,25 (default 1-3)
  --name NAME          output folder results/sweep/NAME (default: the preset's, or custom)
  --shard K/N          run the K-th of N slices only: OUT/part-K-of-N.csv
  --merge DIR          join DIR's part files into OUT (default DIR)/runs.csv and the report
  --max-time S         stop every run after S seconds of the pattern (a preview)
common flags:
  --model M            controller model (paper, sim, compliance): identified (the
                       virtual-parameter model; default) | ols | log_cholesky | virtual |
                       identified:ESTIMATOR | file:PATH | true | perturbed:F[:SEED]; identified
                       models come from OUT/identified/, identified first if missing
  --noiseless          no sensor noise or quantisation
  --no-friction        no joint friction (with --model true --noiseless: the ideal case)
  --jobs J             worker threads (default: available cores)
  --out DIR            output directory (default: results/ in the workspace root)
  --no-plots           skip the PNG plots (paper, sim)
  --actuators KIND     the built-in arm's drives (paper, sim, compliance): reduced (default:
                       the second-order 60 Hz torque loops) | hydraulic (the physical
                       actuators under the taskspace-torque loops at 5 kHz; controller model
                       from results/identified/, that of the default emulator)
an arm of one's own (paper, sim, compliance, faults, identify):
  --robot PATH         URDF or JSON model of a 6- or 7-DOF arm (default: the built-in arm);
                       output in results/arms/NAME/ unless --out is given
  --ee FRAME           end-effector link (required for a URDF)
  --actuators KIND     electric (default for --robot: derived from the effort and velocity
                       limits) | reduced (the built-in arm's 60 Hz torque loops) | hydraulic
                       (physical actuators sized from the limits, taskspace-torque loops)
  --start Q1,...,QN    start and rest posture in degrees (default: chosen automatically:
                       within the limits, manipulable, every task reachable)
                       --model: true (default for --robot) | perturbed:F[:SEED] |
                       identified (that arm's, from OUT/identified/, identified first
                       on its default emulator if missing) | ols | log_cholesky | file:PATH";

/// `--null-space`: `posture`, `limits` or `both`.
pub fn parse_null_space(v: &str) -> Result<NullObjective, String> {
    match v {
        "posture" => Ok(NullObjective::Posture),
        "limits" => Ok(NullObjective::Limits),
        "both" => Ok(NullObjective::Both),
        _ => Err(format!("--null-space: `{v}` is not one of posture, limits, both")),
    }
}

/// Options of `taskspace-sim sim`.
#[derive(Clone, Debug, PartialEq)]
pub struct SimOptions {
    /// Controller 1-8.
    pub controller: u8,
    /// Task 1-8.
    pub task: u8,
    /// Noise seed.
    pub seed: u64,
    /// The controller's model.
    pub model: ModelChoice,
    /// Payload (kg).
    pub payload_kg: f64,
    /// Push.
    pub push: Option<Push>,
    /// No sensor noise.
    pub noiseless: bool,
    /// No joint friction.
    pub frictionless: bool,
    /// Output directory.
    pub out: PathBuf,
    /// Write the plot.
    pub plots: bool,
    /// Stop after this much pattern time (s).
    pub max_time: Option<f64>,
    /// The null-space objective (`--null-space posture|limits|both`).
    pub null_space: NullObjective,
}

/// A parsed command line.
#[derive(Clone, Debug, PartialEq)]
pub enum Command {
    /// `paper`.
    Paper(PaperOptions),
    /// `sim`.
    Sim(SimOptions),
    /// `compliance`.
    Compliance(ComplianceOptions),
    /// `identify`.
    Identify(IdentifyOptions),
    /// `faults`.
    Faults(FaultOptions),
    /// `sweep` (a grid or one of its shards).
    Sweep(crate::experiments::sweep::SweepOptions),
    /// `sweep --merge DIR`.
    Merge(sweep::MergeOptions),
    /// `actuator` (the hydraulic actuator report).
    Actuator(ActuatorOptions),
    /// `limits` (the joint-limit benchmark).
    Limits(LimitsOptions),
    /// `help`, `--help`.
    Help,
}

/// Options of `taskspace-sim limits`.
#[derive(Clone, Debug, PartialEq)]
pub struct LimitsOptions {
    /// Controllers to run.
    pub controllers: Vec<u8>,
    /// Measured figure-8 cycles after the ramp cycle.
    pub cycles: u32,
    /// Output directory (`limits.md`).
    pub out: PathBuf,
}

/// `limits [--controllers LIST] [--cycles N] [--out DIR]`.
fn parse_limits(rest: &[String]) -> Result<Command, String> {
    let flags = pairs("limits", rest, &[], &["--controllers", "--cycles", "--out"])?;
    let mut o = LimitsOptions { controllers: (1..=8).collect(), cycles: 1, out: default_out() };
    for (k, v) in &flags {
        let val = v.as_deref().unwrap_or("");
        match k.as_str() {
            "--help" => return Ok(Command::Help),
            "--controllers" => o.controllers = parse_list(k, val)?,
            "--cycles" => {
                o.cycles = match val.parse::<u32>() {
                    Ok(c) if c >= 1 => c,
                    _ => return Err(format!("--cycles: `{val}` is not a positive integer")),
                }
            }
            _ => o.out = PathBuf::from(val),
        }
    }
    Ok(Command::Limits(o))
}

/// Options of `taskspace-sim actuator`.
#[derive(Clone, Debug, PartialEq)]
pub struct ActuatorOptions {
    /// One joint (0-based), or all.
    pub joint: Option<usize>,
    /// Output directory (`actuator.md`, `actuator_bode.png`).
    pub out: PathBuf,
}

/// `actuator [--joint J] [--out DIR]`, `J` 1-based.
fn parse_actuator(rest: &[String]) -> Result<Command, String> {
    let mut o = ActuatorOptions { joint: None, out: default_out() };
    let mut it = rest.iter();
    while let Some(k) = it.next() {
        let (key, inline) = match k.split_once('=') {
            Some((a, b)) => (a, Some(b.to_string())),
            None => (k.as_str(), None),
        };
        if key == "--help" {
            return Ok(Command::Help);
        }
        let val = match inline {
            Some(v) => v,
            None => it.next().cloned().ok_or_else(|| format!("actuator: {key} needs a value"))?,
        };
        match key {
            "--joint" => {
                let j: usize = number(key, &val)?;
                if j == 0 {
                    return Err(format!("--joint {j}: joints are numbered from 1"));
                }
                o.joint = Some(j - 1);
            }
            "--out" => o.out = PathBuf::from(val),
            other => {
                return Err(format!("actuator: unknown flag `{other}` (--joint J, --out DIR)"))
            }
        }
    }
    Ok(Command::Actuator(o))
}

/// Options of `taskspace-sim identify`.
#[derive(Clone, Debug, PartialEq)]
pub struct IdentifyOptions {
    /// Excitation and noise seed.
    pub seed: u64,
    /// Output directory (`identified/*.json`, `identification.md`).
    pub out: PathBuf,
    /// No sensor noise.
    pub noiseless: bool,
    /// No joint friction.
    pub frictionless: bool,
    /// The short test protocol.
    pub quick: bool,
    /// Run controllers 3, 4, 6-8 on the identified models.
    pub controllers: bool,
    /// Worker threads (controller runs).
    pub jobs: usize,
}

/// The flags `cmd` (`paper`, `sim`, `compliance`, `identify` or `faults`) accepts, none for
/// any other; `--robot` adds its default `--model true` only where this lists `--model`.
pub fn flags_of(cmd: &str) -> &'static [&'static str] {
    match cmd {
        "paper" => &[
            "--controllers",
            "--tasks",
            "--seeds",
            "--model",
            "--jobs",
            "--out",
            "--noiseless",
            "--no-friction",
            "--no-plots",
        ],
        "sim" => &[
            "--controller",
            "--task",
            "--seed",
            "--model",
            "--payload",
            "--push",
            "--push-duration",
            "--out",
            "--noiseless",
            "--no-friction",
            "--no-plots",
            "--jobs",
            "--max-time",
            "--null-space",
        ],
        "faults" => &["--controller", "--controllers", "--task", "--seed", "--duration", "--out"],
        "identify" => &[
            "--seed",
            "--out",
            "--noiseless",
            "--no-friction",
            "--quick",
            "--no-controllers",
            "--jobs",
        ],
        "compliance" => &[
            "--controllers",
            "--seed",
            "--model",
            "--force",
            "--at",
            "--push-duration",
            "--jobs",
            "--out",
            "--noiseless",
            "--no-friction",
        ],
        _ => &[],
    }
}

/// Parses the arguments after the program name.
pub fn parse(args: &[String]) -> Result<Command, String> {
    let Some((cmd, rest)) = args.split_first() else {
        return Err("missing command (paper, sim, compliance, identify; see --help)".into());
    };
    let switches = ["--noiseless", "--no-friction", "--no-plots", "--quick", "--no-controllers"];
    match cmd.as_str() {
        "help" | "--help" | "-h" => return Ok(Command::Help),
        "actuator" => return parse_actuator(rest),
        "limits" => return parse_limits(rest),
        "sweep" => {
            return sweep::parse(rest).map(|s| match s {
                sweep::Sweep::Help => Command::Help,
                sweep::Sweep::Run(o) => Command::Sweep(o),
                sweep::Sweep::Merge(o) => Command::Merge(o),
            })
        }
        "paper" | "sim" | "compliance" | "identify" | "faults" => {}
        other => {
            return Err(format!(
                "unknown command `{other}` (paper, sim, compliance, identify; see --help)"
            ))
        }
    }
    let flags = pairs(cmd, rest, &switches, flags_of(cmd))?;
    if flags.iter().any(|(k, _)| k == "--help") {
        return Ok(Command::Help);
    }
    let jobs_default = std::thread::available_parallelism().map_or(2, |n| n.get());
    let mut model = parse_model(DEFAULT_MODEL)?;
    let (mut jobs, mut out, mut noiseless, mut plots) = (jobs_default, default_out(), false, true);
    let mut frictionless = false;
    let (mut controllers, mut tasks, mut seeds) =
        ((1..=8).collect::<Vec<u8>>(), (1..=8).collect::<Vec<u8>>(), vec![1u64, 2, 3]);
    let (mut controller, mut task, mut seed) = (None, None, 1u64);
    let (mut payload, mut push, mut push_duration) = (0.0, None, 0.3);
    let (mut force, mut at) = (30.0, 5.0);
    let (mut max_time, mut duration) = (None, 6.0);
    let (mut quick, mut controllers_check) = (false, true);
    let mut null_space = NullObjective::Posture;
    for (k, v) in &flags {
        let val = v.as_deref().unwrap_or("");
        match k.as_str() {
            "--controllers" => controllers = parse_list(k, val)?,
            "--tasks" => tasks = parse_list(k, val)?,
            "--seeds" => seeds = parse_seeds(k, val)?,
            "--model" => model = parse_model(val).map_err(|e| format!("--model: {e}"))?,
            "--jobs" => {
                jobs = match val.parse::<usize>() {
                    Ok(j) if j >= 1 => j,
                    _ => return Err(format!("--jobs: `{val}` is not a positive integer")),
                }
            }
            "--out" => out = PathBuf::from(val),
            "--noiseless" => noiseless = true,
            "--no-friction" => frictionless = true,
            "--no-plots" => plots = false,
            "--quick" => quick = true,
            "--no-controllers" => controllers_check = false,
            "--controller" => controller = Some(one_to_eight(k, val)?),
            "--task" => task = Some(one_to_eight(k, val)?),
            "--seed" => seed = number(k, val)?,
            "--payload" => payload = non_negative(k, val)?,
            "--push" => push = Some(parse_push(val)?),
            "--push-duration" => push_duration = positive(k, val)?,
            "--force" => force = positive(k, val)?,
            "--at" => at = non_negative(k, val)?,
            "--max-time" => max_time = Some(positive(k, val)?),
            "--null-space" => null_space = parse_null_space(val)?,
            "--duration" => {
                duration = match val.parse::<f64>() {
                    Ok(x) if x.is_finite() && x >= INJECT_AT + 0.5 => x,
                    _ => {
                        return Err(format!("{k}: `{val}` must be a number >= {}", INJECT_AT + 0.5))
                    }
                }
            }
            _ => return Err(format!("unknown flag `{k}`")),
        }
    }
    Ok(match cmd.as_str() {
        "paper" => Command::Paper(PaperOptions {
            controllers,
            tasks,
            seeds,
            model,
            jobs,
            out,
            noiseless,
            frictionless,
            plots,
            progress: true,
        }),
        "sim" => Command::Sim(SimOptions {
            controller: controller.ok_or("sim: --controller N is required")?,
            task: task.ok_or("sim: --task K is required")?,
            seed,
            model,
            payload_kg: payload,
            push: push.map(|(force, start)| Push { force, start, duration: push_duration }),
            noiseless,
            frictionless,
            out,
            plots,
            max_time,
            null_space,
        }),
        "faults" => Command::Faults(FaultOptions {
            controllers: controller.map_or(controllers, |c| vec![c]),
            task: task.unwrap_or(1),
            seed,
            duration,
            inject_at: INJECT_AT,
            out,
            robot_flags: String::new(),
        }),
        "identify" => Command::Identify(IdentifyOptions {
            seed,
            out,
            noiseless,
            frictionless,
            quick,
            controllers: controllers_check,
            jobs,
        }),
        _ => Command::Compliance(ComplianceOptions {
            controllers,
            seed,
            model,
            force,
            start: at,
            duration: push_duration,
            observe: 3.0,
            jobs,
            out,
            noiseless,
            frictionless,
        }),
    })
}
