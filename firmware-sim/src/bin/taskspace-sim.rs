//! `taskspace-sim`: the benchmark, single runs, the compliance experiment, the identification,
//! fault injection and the sweeps on the emulated arm. See `taskspace-sim --help`;
//! `cargo xtask paper | sim | compliance | identify | faults | sweep` call it in release mode.
//!
//! The controller's model (`--model`, default `identified`) is resolved once before any run,
//! identified models from `OUT/identified/` or by identifying first
//! (`taskspace_sim::experiments::models::resolve`).
use rbd_dynamics::io::DynDescription;
use std::path::Path;
use std::process::ExitCode;
use std::time::Instant;
use taskspace_control::ControllerKind;
use taskspace_sim::arm::file::{load_robot, tag};
use taskspace_sim::arm::ready::{ready, Ready};
use taskspace_sim::arm::setup::Drives;
use taskspace_sim::cli::own_arm;
use taskspace_sim::cli::{
    default_out, flags_of, parse, Command, IdentifyOptions, LimitsOptions, SimOptions, USAGE,
};
use taskspace_sim::emulator::arm::Arm;
use taskspace_sim::emulator::config::{SimConfig, BUILTIN_N};
use taskspace_sim::experiments::compliance::compliance;
use taskspace_sim::experiments::faults;
use taskspace_sim::experiments::identify::{self, controllers, Protocol};
use taskspace_sim::experiments::models::{
    resolve, resolve_on, ControllerModel, IdentifiedOn, ModelChoice,
};
use taskspace_sim::experiments::paper::paper;
use taskspace_sim::experiments::plot::{write_panels, Panel};
use taskspace_sim::experiments::sweep::{merge_into, sweep, SweepOptions};
use taskspace_sim::runner::run::{describe_gains, log_csv, run, Record, RunSpec};
use taskspace_sim::runner::tasks::task;

/// The controllers' model for runs on `arm` (notes printed).
fn resolved(
    choice: &ModelChoice,
    arm: &Arm<BUILTIN_N>,
    out: &Path,
) -> Result<ControllerModel<BUILTIN_N>, String> {
    let (model, notes) = resolve(choice, arm, out)?;
    for n in notes {
        println!("{n}");
    }
    Ok(model)
}

/// The built-in arm's configuration and arm for `drives` with the ideal-case switches, and
/// the controllers' model: with `--actuators hydraulic` the arm runs on the physical drives
/// ([`Arm::with_hydraulic`]) and its controllers' model is the one of the default emulator
/// (identified on the reduced plant, from the workspace's `results/identified/`), so that the
/// plant is all that differs from the default.
fn builtin(
    drives: Drives,
    (noiseless, frictionless): (bool, bool),
    choice: &ModelChoice,
    out: &Path,
) -> Result<(SimConfig<BUILTIN_N>, Arm<BUILTIN_N>, ControllerModel<BUILTIN_N>), String> {
    let mut cfg = SimConfig::builtin().ideal(noiseless, frictionless);
    let arm = Arm::builtin(&cfg)?;
    if drives == Drives::Hydraulic {
        let model = resolved(choice, &arm, &default_out())?;
        let arm = arm.with_hydraulic(&mut cfg)?;
        return Ok((cfg, arm, model));
    }
    let model = resolved(choice, &arm, out)?;
    Ok((cfg, arm, model))
}

fn sim(o: &SimOptions, drives: Drives) -> Result<(), String> {
    let (cfg, arm, model) = builtin(drives, (o.noiseless, o.frictionless), &o.model, &o.out)?;
    sim_on(o, &cfg, &arm, &model)
}

/// `limits`: the joint-limit benchmark for each controller and objective, `limits.md`.
fn limits_cmd(o: &LimitsOptions) -> Result<(), String> {
    use taskspace_control::NullObjective as O;
    use taskspace_sim::experiments::limits::{limits_run, limits_table};
    let mut rows = Vec::new();
    for &c in &o.controllers {
        for obj in [O::Posture, O::Limits, O::Both] {
            rows.push(limits_run(c, obj, o.cycles)?);
        }
    }
    let md = limits_table(&rows);
    println!("{md}");
    std::fs::create_dir_all(&o.out)
        .map_err(|e| format!("cannot create {}: {e}", o.out.display()))?;
    let path = o.out.join("limits.md");
    std::fs::write(&path, md).map_err(|e| format!("cannot write {}: {e}", path.display()))?;
    println!("wrote {}", path.display());
    Ok(())
}

/// One run on any arm, its log, plot and the RMS lines.
fn sim_on<const N: usize>(
    o: &SimOptions,
    cfg: &SimConfig<N>,
    arm: &Arm<N>,
    model: &ControllerModel<N>,
) -> Result<(), String> {
    let cfg = &SimConfig { null_objective: o.null_space, ..*cfg };
    let spec = RunSpec {
        controller: o.controller,
        task: o.task,
        seed: o.seed,
        model: model.model,
        payload_kg: o.payload_kg,
        push: o.push,
        record: Record { log: true, path: true, trace: false },
        max_time: o.max_time,
    };
    let kind = ControllerKind::from_number(o.controller)
        .ok_or_else(|| format!("controller {}: expected 1-8", o.controller))?;
    for line in describe_gains(&model.model, &arm.q0, cfg, kind) {
        println!("{line}");
    }
    let r = run(&spec, cfg, arm)?;
    std::fs::create_dir_all(&o.out)
        .map_err(|e| format!("cannot create {}: {e}", o.out.display()))?;
    let stem = format!("sim_c{}_t{}_s{}", o.controller, o.task, o.seed);
    let csv = o.out.join(format!("{stem}.csv"));
    std::fs::write(&csv, log_csv(&r.log))
        .map_err(|e| format!("cannot write {}: {e}", csv.display()))?;
    println!(
        "controller {}, task {}, seed {}, model {}",
        o.controller, o.task, o.seed, model.label
    );
    // A preview that stops before the RMS window has no error to report (not 0 mm).
    let w0 = task(o.task, cfg).map_or(0.0, |t| t.pattern.window().0);
    match o.max_time {
        Some(m) if m <= w0 => println!(
            "rms position error: none (--max-time {m} s stops before the measured window, \
             from {w0} s)"
        ),
        _ => {
            println!("rms position error: {:.3} mm", r.rms_position * 1e3);
            if let Some(x) = r.rms_orientation {
                println!("rms orientation error |e_o|: {x:.5}");
            }
        }
    }
    if let Some(n) = &r.diverged {
        println!("note: {n}");
    }
    println!("log: {}", csv.display());
    if o.plots {
        let png = o.out.join(format!("{stem}.png"));
        let panel = Panel {
            title: format!("controller {}", o.controller),
            desired: r.path_desired,
            actual: r.path_actual,
        };
        write_panels(
            &png,
            &format!("Task {}: desired (black) vs actual (red)", o.task),
            &[panel],
            1,
        )?;
        println!("plot: {}", png.display());
    }
    Ok(())
}

fn identify_cmd(o: &IdentifyOptions) -> Result<(), String> {
    let cfg = SimConfig::builtin().ideal(o.noiseless, o.frictionless);
    let arm = Arm::builtin(&cfg)?;
    identify_on::<BUILTIN_N, { 11 * BUILTIN_N }>(o, &cfg, &arm, None)
}

/// `identify` on any arm (`P = 11 N`); `robot_flags` as the report should print them.
fn identify_on<const N: usize, const P: usize>(
    o: &IdentifyOptions,
    cfg: &SimConfig<N>,
    arm: &Arm<N>,
    robot_flags: Option<&str>,
) -> Result<(), String> {
    identify::prepare_out(&o.out)?;
    let started = Instant::now();
    let protocol = if o.quick { Protocol::quick(o.seed) } else { Protocol::standard(o.seed) };
    let mut ident = identify::identify::<N, P>(&protocol, cfg, arm)?;
    if let Some(flags) = robot_flags {
        ident.robot_flags = flags.to_string();
    }
    let identified = started.elapsed().as_secs_f64();
    let comparison =
        if o.controllers { Some(controllers::compare(&ident, cfg, arm, 1, o.jobs)?) } else { None };
    let files = identify::write(&ident, comparison.as_ref(), &o.out)?;
    println!("{}", identify::report::markdown(&ident, comparison.as_ref()));
    for (phase, secs) in &ident.timings {
        println!("time: {phase}: {secs:.2} s");
    }
    println!("time: identification in all: {identified:.2} s");
    if comparison.is_some() {
        let runs = started.elapsed().as_secs_f64() - identified;
        println!("time: controllers 3, 4, 6-8 on the identified models: {runs:.2} s");
    }
    for f in &files {
        println!("wrote {}", f.display());
    }
    Ok(())
}

/// `sweep`: the identified model comes from the workspace's `results/identified/` (that of
/// `paper`), whatever the output folder.
fn sweep_cmd(o: &SweepOptions) -> Result<(), String> {
    let started = Instant::now();
    let cfg = SimConfig::builtin().ideal(o.noiseless, o.frictionless);
    let arm = Arm::builtin(&cfg)?;
    let model = resolved(&o.model, &arm, &default_out())?;
    let out = sweep(o, &model, &cfg, &arm)?;
    let secs = started.elapsed().as_secs_f64();
    let n = out.rows.len();
    let diverged = out.rows.iter().filter(|r| r.diverged).count();
    println!(
        "{n} runs ({diverged} diverged) in {secs:.1} s on {} threads: {:.1} runs/s",
        o.jobs,
        n as f64 / secs.max(1e-9)
    );
    for f in &out.files {
        println!("wrote {}", f.display());
    }
    Ok(())
}

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let (flags, args) = match own_arm::split(&args) {
        Ok(x) => x,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    if let Some(flags) = flags {
        return finish(own(&flags, args));
    }
    let (drives, args) = match own_arm::builtin_drives(args) {
        Ok(x) => x,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    let cmd = match parse(&args) {
        Ok(c) => c,
        Err(e) => {
            eprintln!("error: {e}");
            return ExitCode::from(2);
        }
    };
    let result = match cmd {
        Command::Help => {
            println!("{USAGE}");
            Ok(())
        }
        Command::Sim(o) => sim(&o, drives),
        Command::Limits(o) => limits_cmd(&o),
        Command::Actuator(o) => {
            taskspace_sim::experiments::actuator::main(o.joint, &o.out).map(|md| {
                println!("{md}");
                println!("wrote {}", o.out.join("actuator.md").display());
            })
        }
        Command::Faults(o) => {
            let cfg = SimConfig::builtin();
            Arm::builtin(&cfg).and_then(|a| faults::main(&o, &cfg, &a))
        }
        Command::Identify(o) => identify_cmd(&o),
        Command::Sweep(o) => sweep_cmd(&o),
        Command::Merge(o) => merge_into(&o.dir, &o.out, o.plots).map(|out| {
            println!("merged {} runs", out.rows.len());
            for f in &out.files {
                println!("wrote {}", f.display());
            }
        }),
        Command::Paper(o) => {
            let started = Instant::now();
            builtin(drives, (o.noiseless, o.frictionless), &o.model, &o.out)
                .and_then(|(cfg, a, m)| paper(&o, &m, &cfg, &a))
                .map(|out| {
                    println!("{}", out.tables);
                    println!(
                        "{} runs in {:.1} s",
                        out.results.len(),
                        started.elapsed().as_secs_f64()
                    );
                    for f in &out.files {
                        println!("wrote {}", f.display());
                    }
                })
        }
        Command::Compliance(o) => builtin(drives, (o.noiseless, o.frictionless), &o.model, &o.out)
            .and_then(|(cfg, a, m)| compliance(&o, &m, &cfg, &a))
            .and_then(|(_, md)| {
                std::fs::create_dir_all(&o.out)
                    .map_err(|e| format!("cannot create {}: {e}", o.out.display()))?;
                let p = o.out.join("compliance.md");
                std::fs::write(&p, &md)
                    .map_err(|e| format!("cannot write {}: {e}", p.display()))?;
                println!("{md}");
                println!("wrote {}", p.display());
                Ok(())
            }),
    };
    finish(result)
}

fn finish(result: Result<(), String>) -> ExitCode {
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}

/// A command on an arm of one's own (`--robot`): the arm loaded, its DOF fixed here.
fn own(flags: &own_arm::ArmFlags, rest: Vec<String>) -> Result<(), String> {
    let desc = load_robot(&flags.robot, flags.ee.as_deref())?;
    let dir = default_out().join("arms").join(tag(&desc, &flags.robot));
    let mut rest = own_arm::with_out(rest, &dir);
    // `identify` and `faults` use the plant's own model and refuse `--model`.
    let takes_model = rest.first().is_some_and(|c| flags_of(c).contains(&"--model"));
    if takes_model && !rest.iter().any(|a| a == "--model" || a.starts_with("--model=")) {
        rest.extend(["--model".to_string(), "true".to_string()]);
    }
    // `faults` runs controller 5 unless told otherwise: the scenarios' exceptions per
    // controller are established on the built-in arm.
    let faults = rest.first().is_some_and(|c| c == "faults");
    if faults && !rest.iter().any(|a| a.starts_with("--controller")) {
        rest.extend(["--controller".to_string(), "5".to_string()]);
    }
    let cmd = parse(&rest)?;
    match desc.joints.len() {
        6 => own_n::<6, 66>(flags, &desc, cmd),
        7 => own_n::<7, 77>(flags, &desc, cmd),
        n => Err(format!("{n} joints: --robot needs 6 or 7")),
    }
}

/// The tasks a command runs.
fn tasks_of(cmd: &Command) -> Vec<u8> {
    match cmd {
        Command::Sim(o) => vec![o.task],
        Command::Paper(o) => o.tasks.clone(),
        Command::Faults(o) => vec![o.task],
        _ => vec![1],
    }
}

/// The arm flags of `flags` as a command line would give them (for the reports).
fn robot_flags(flags: &own_arm::ArmFlags, ee: &str) -> String {
    let mut s = format!(" --robot {} --ee {ee}", flags.robot.display());
    if flags.drives != Drives::Electric {
        s.push_str(&format!(" --actuators {}", flags.drives.name()));
    }
    if let Some(start) = &flags.start {
        s.push_str(&format!(" --start {start}"));
    }
    s
}

/// A command on an `N`-joint arm of one's own; `P = 11 N` (identification).
fn own_n<const N: usize, const P: usize>(
    flags: &own_arm::ArmFlags,
    desc: &DynDescription,
    cmd: Command,
) -> Result<(), String> {
    let robot = desc.to_fixed::<N>().map_err(|e| e.to_string())?;
    let (noiseless, frictionless) = match &cmd {
        Command::Sim(o) => (o.noiseless, o.frictionless),
        Command::Paper(o) => (o.noiseless, o.frictionless),
        Command::Compliance(o) => (o.noiseless, o.frictionless),
        Command::Identify(o) => (o.noiseless, o.frictionless),
        _ => (false, false),
    };
    let start = flags.start.as_deref();
    let tasks = tasks_of(&cmd);
    let own = ready(robot, start, flags.drives, &tasks, noiseless, frictionless)?;
    println!("{}", own.summary());
    let Ready { cfg, arm, base, .. } = &own;
    let base_arm = Arm::new(arm.desc.clone(), base)?;
    let flags_text = robot_flags(flags, &arm.desc.ee_name);
    let on = IdentifiedOn { cfg: base, arm: &base_arm, robot_flags: Some(&flags_text) };
    let model = |choice: &ModelChoice, out: &Path| -> Result<ControllerModel<N>, String> {
        let (model, notes) = resolve_on::<N, P>(choice, arm, &on, out)?;
        for n in notes {
            println!("{n}");
        }
        Ok(model)
    };
    match cmd {
        Command::Sim(o) => sim_on(&o, cfg, arm, &model(&o.model, &o.out)?),
        Command::Identify(o) => identify_on::<N, P>(&o, cfg, arm, Some(&flags_text)),
        Command::Paper(o) => {
            let out = paper(&o, &model(&o.model, &o.out)?, cfg, arm)?;
            println!("{}", out.tables);
            for f in &out.files {
                println!("wrote {}", f.display());
            }
            Ok(())
        }
        Command::Compliance(o) => {
            let (_, md) = compliance(&o, &model(&o.model, &o.out)?, cfg, arm)?;
            std::fs::create_dir_all(&o.out)
                .map_err(|e| format!("cannot create {}: {e}", o.out.display()))?;
            let p = o.out.join("compliance.md");
            std::fs::write(&p, &md).map_err(|e| format!("cannot write {}: {e}", p.display()))?;
            println!("{md}");
            println!("wrote {}", p.display());
            Ok(())
        }
        Command::Faults(o) => {
            faults::main(&faults::FaultOptions { robot_flags: flags_text, ..o }, cfg, arm)
        }
        _ => Err(format!("--robot is taken by {}", own_arm::COMMANDS.join(", "))),
    }
}
