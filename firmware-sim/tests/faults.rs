//! Fault injection on the emulated arm (short scenarios of `taskspace-sim faults`): every injected
//! fault is flagged within its documented time (and a detection after the deadline does not
//! count), no scenario makes the controller compute a non-finite torque or writes one above
//! the limits, and the latched faults latch; the command as a user runs it (every scenario
//! under each of the eight controllers) meets every requirement but the documented
//! exceptions, and writes `results/faults.md` as committed; the probe that sees non-finite torques sees them
//! before the servo replaces them; and `taskspace-sim` refuses bad command lines and missing
//! or malformed files with one error line naming the file and the reason, and a non-zero exit.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
use nalgebra::{SMatrix, SVector};
use rbd_dynamics::{Data, Dynamics};
use std::process::Command;
use taskspace_servo::testing::Constant;
use taskspace_servo::TickReport;
use taskspace_sim::cli::{parse, Command as Cli};
use taskspace_sim::emulator::arm::Arm;
use taskspace_sim::emulator::config::SimConfig;
use taskspace_sim::experiments::faults::{
    freest_joint, markdown, run, run_all, scenarios, Exception, FaultOptions, Injection, Outcome,
    Scenario, WALL_AHEAD,
};
use taskspace_sim::rig::probe::Probe;
use taskspace_sim::rig::{Flow, Hook, Rig};

/// The short runs of these tests: 0.1 s settling, the fault at 0.3 s, 0.8 s of the pattern,
/// task 1, seed 1, on the built-in arm; output under the temporary directory's `dir`.
fn short_run(dir: &str, controllers: Vec<u8>) -> (SimConfig<7>, Arm<7>, FaultOptions) {
    let mut cfg = SimConfig::builtin();
    cfg.settle_time = 0.1;
    let arm = Arm::builtin(&cfg).unwrap();
    let o = FaultOptions {
        controllers,
        task: 1,
        seed: 1,
        duration: 0.8,
        inject_at: 0.3,
        out: std::env::temp_dir().join(dir),
        robot_flags: String::new(),
    };
    (cfg, arm, o)
}

#[test]
fn every_fault_is_flagged_in_time_with_finite_bounded_torques() {
    let (cfg, arm, o) = short_run("taskspace-faults-test", vec![5]);
    let results = run_all(&o, &cfg, &arm).unwrap();
    assert_eq!(results.len(), scenarios(&cfg).len());
    // The wall is 2 s ahead of the injection: out of this short run, and said so.
    let (out, results): (Vec<Outcome>, Vec<Outcome>) =
        results.into_iter().partition(|r| matches!(r.exception, Some(Exception::NotApplicable(_))));
    assert_eq!(out.len(), 1, "{out:?}");
    assert!(matches!(out[0].scenario.injection, Injection::Wall(_)) && out[0].passed());
    for r in &results {
        let name = r.scenario.name;
        assert!(!r.non_finite, "{name}: non-finite torque");
        assert!(r.peak_ratio <= 1.0, "{name}: torque above its limit ({})", r.peak_ratio);
        if let Some(flag) = r.scenario.expect {
            assert!(r.detect_time.is_some(), "{name}: {flag:?} not raised in time");
        }
        assert_eq!(r.latched, r.scenario.latches, "{name}: latched {}", r.latched);
        assert!(r.passed(), "{name}");
    }
    // The short sensor glitches leave the run as good as the fault-free one.
    let base = results[0].max_error;
    for r in &results[1..5] {
        assert!(r.max_error <= base + 0.002, "{}: {} vs {base}", r.scenario.name, r.max_error);
        assert_eq!(r.recovery, Some(0.0), "{}", r.scenario.name);
    }
    let md = markdown(&o, &results);
    assert!(md.contains("| NaN sensor (1 tick) | non-finite | yes | 0 |"), "{md}");

    // A detection later than the deadline does not count: the first scenario detected after
    // the injection tick, with half that time as its deadline, is not detected and fails.
    let late = results.iter().find(|r| r.detect_time.is_some_and(|t| t > 0.0)).unwrap();
    let t = late.detect_time.unwrap();
    let strict = Scenario { deadline: 0.5 * t, ..late.scenario };
    let again = run(&strict, 5, &o, &cfg, &arm, base).unwrap();
    assert_eq!(again.detect_time, None, "{}: detected at {t} s", strict.name);
    assert!(!again.passed(), "{}", strict.name);
}

/// The outcome of the scenario named `name` under controller `c`.
fn outcome<'a>(results: &'a [Outcome], c: u8, name: &str) -> &'a Outcome {
    let found = results.iter().find(|r| r.controller == c && r.scenario.name.starts_with(name));
    found.unwrap_or_else(|| panic!("no {name} for controller {c}"))
}

#[test]
fn every_controller_meets_every_scenario_as_the_command_runs_it() {
    // `cargo xtask faults` as a user runs it: all eight controllers, the default options.
    let Cli::Faults(o) = parse(&["faults".to_string()]).unwrap() else { panic!("not faults") };
    assert_eq!(o.controllers, (1..=8).collect::<Vec<u8>>());
    let cfg = SimConfig::builtin();
    let arm = Arm::builtin(&cfg).unwrap();
    let results = run_all(&o, &cfg, &arm).unwrap();
    assert_eq!(results.len(), 8 * scenarios(&cfg).len());
    for r in &results {
        assert!(r.passed(), "controller {}: {} failed: {r:?}", r.controller, r.scenario.name);
        assert!(!r.non_finite && r.peak_ratio <= 1.0, "{}: {r:?}", r.scenario.name);
    }
    // The stimuli reach every controller they apply to: the 1000 m/s^2 demand saturates
    // controllers 3-8 on the tick it starts, and the null space of every controller drives
    // the freest joint (the built-in arm's wrist rotation, joint 5) into its limit zone.
    assert_eq!(freest_joint(&arm, false), 4);
    for c in 1..=8u8 {
        let sat = outcome(&results, c, "saturation");
        assert!(matches!(sat.scenario.injection, Injection::Accel(a) if a == 1000.0));
        if c <= 2 {
            assert!(matches!(sat.exception, Some(Exception::NotApplicable(_))), "{c}");
        } else {
            assert_eq!((sat.exception, sat.detect_time), (None, Some(0.0)), "{c}");
        }
        assert!(outcome(&results, c, "joint-limit").detect_time.is_some(), "{c}");
    }
    // Only the documented exceptions: saturation for 1-2, the singular target for 2.
    let excepted: Vec<(u8, &str)> = results
        .iter()
        .filter(|r| r.exception.is_some())
        .map(|r| (r.controller, r.scenario.name.split(':').next().unwrap_or("")))
        .collect();
    assert_eq!(excepted, [(1, "saturation"), (2, "saturation"), (2, "singular")]);
    // The committed report is this run's.
    let committed = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../results/faults.md"),
    )
    .unwrap();
    assert_eq!(committed, markdown(&o, &results), "results/faults.md: run `cargo xtask faults`");
}

#[test]
#[allow(non_snake_case)]
fn the_stimuli_reach_the_controllers_for_the_documented_reasons() {
    let (cfg, arm, o) = short_run("taskspace-faults-reasons", vec![6, 7, 8]);
    // 300 m/s^2 stays within the limits of controllers 6-8: not clamped, so not flagged.
    let all = scenarios(&cfg);
    let sat = all.iter().find(|s| matches!(s.injection, Injection::Accel(_))).unwrap();
    let low = Scenario { injection: Injection::Accel(300.0), ..*sat };
    for c in [6, 7, 8] {
        assert_eq!(run(&low, c, &o, &cfg, &arm, 1.0).unwrap().detect_time, None, "{c}");
    }
    // At the start posture the wrist rotation (joint 5) does not move the hand, so every
    // projector leaves it free; the last joint keeps 2 % under `I - Jbar J`.
    let mut d = Data::<f64, 7>::new();
    arm.truth.compute_all(&mut d, &arm.q0, &SVector::zeros());
    let J: SMatrix<f64, 3, 7> = d.J.fixed_rows::<3>(0).into_owned();
    assert!(J.column(4).norm() < 1e-9, "{}", J.column(4).norm());
    let Minv = d.M.try_inverse().unwrap();
    let X = Minv * J.transpose();
    let Jbar = X * (J * X).try_inverse().unwrap();
    let kept = 1.0 - (Jbar * J)[(6, 6)];
    assert!(kept > 0.0 && kept < 0.03, "{kept}");
}

/// Counts the ticks whose written command is finite.
struct Finite(usize);

impl Hook<7, Probe<Constant<f64>>> for Finite {
    fn reference(&mut self, _: u64, _: &mut Rig<7, Probe<Constant<f64>>>) -> Result<(), String> {
        Ok(())
    }

    fn observe(
        &mut self,
        _: u64,
        rig: &Rig<7, Probe<Constant<f64>>>,
        _: &TickReport<(), 7>,
    ) -> Result<Flow, String> {
        self.0 += usize::from(rig.actuators.command.iter().all(|x| x.is_finite()));
        Ok(Flow::Continue)
    }
}

#[test]
fn the_probe_sees_the_non_finite_torque_that_the_servo_never_writes() {
    let cfg = SimConfig::builtin();
    let arm = Arm::builtin(&cfg).unwrap();
    let law = Probe::new(Constant(f64::NAN));
    let mut rig = Rig::new(&cfg, &arm, arm.truth, arm.q0, arm.truth, law, 1).unwrap();
    let mut hook = Finite(0);
    rig.run(20, &mut hook).unwrap();
    assert_eq!(hook.0, 20, "the servo writes only finite torques");
    assert!(rig.servo.law().non_finite, "the probe saw the law's NaN");
}

#[test]
fn fault_flags_parse_and_refuse() {
    let parse_args = |v: &[&str]| {
        let args: Vec<String> = ["faults"].iter().chain(v).map(|s| s.to_string()).collect();
        parse(&args).map(|c| match c {
            Cli::Faults(o) => o,
            other => panic!("{other:?}"),
        })
    };
    let args = |v: &[&'static str]| v.to_vec();
    let o = parse_args(&args(&["--controller", "7", "--task=2", "--duration", "3"])).unwrap();
    assert_eq!((o.controllers, o.task, o.duration), (vec![7], 2, 3.0));
    assert_eq!(parse_args(&[]).unwrap().controllers, (1..=8).collect::<Vec<u8>>());
    assert_eq!(parse_args(&args(&["--controllers", "2-4"])).unwrap().controllers, [2, 3, 4]);
    assert!(parse_args(&args(&["--controller", "9"])).unwrap_err().contains("1 to 8"));
    assert!(parse_args(&args(&["--duration", "nan"])).unwrap_err().contains("--duration"));
    assert!(parse_args(&args(&["--bogus"])).unwrap_err().contains("unknown flag `--bogus`"));
    assert!(parse_args(&args(&["--seed"])).unwrap_err().contains("missing value"));
}

/// Runs `taskspace-sim`; asserts a non-zero exit with exactly one `error:` line on stderr and no
/// panic; returns the line.
fn sim_fails(args: &[&str]) -> String {
    let out = Command::new(env!("CARGO_BIN_EXE_taskspace-sim"))
        .args(args)
        .env("RUST_BACKTRACE", "1")
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr).to_string();
    assert!(!out.status.success(), "{args:?} succeeded");
    assert!(!err.contains("panicked") && !err.contains("backtrace"), "{args:?}: {err}");
    let lines: Vec<&str> = err.lines().filter(|l| !l.trim().is_empty()).collect();
    assert_eq!(lines.len(), 1, "{args:?}: one error line, got {err:?}");
    assert!(lines[0].starts_with("error: "), "{err}");
    lines[0].to_string()
}

#[test]
fn taskspace_sim_refuses_bad_input_with_one_line() {
    assert!(sim_fails(&[]).contains("missing command"));
    assert!(sim_fails(&["frobnicate"]).contains("unknown command `frobnicate`"));
    assert!(sim_fails(&["faults", "--task", "0"]).contains("--task"));
    assert!(sim_fails(&["faults", "--bogus"]).contains("--bogus"));
    assert!(sim_fails(&["sim", "--controller", "3"]).contains("--task"));
    assert!(sim_fails(&["sim", "--controller", "x", "--task", "1"]).contains("--controller"));
    assert!(sim_fails(&["paper", "--seeds", "1,1"]).contains("repeats"));
    assert!(sim_fails(&["sim", "--controller", "1", "--task", "1", "--payload", "-1"])
        .contains("--payload"));
    assert!(sim_fails(&["sim", "--controller", "1", "--task", "1", "--model", "bogus"])
        .contains("--model"));
    // A model file that does not exist, and one that is not a model.
    let dir = std::env::temp_dir().join(format!("taskspace-sim-cli-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    // A hostile robot file (200,000 nested elements) is refused before it is parsed.
    let deep = dir.join("deep.urdf");
    let n = 200_000;
    std::fs::write(
        &deep,
        format!("<robot name=\"r\">{}{}</robot>", "<a>".repeat(n), "</a>".repeat(n)),
    )
    .unwrap();
    let robot = ["sim", "--robot", deep.to_str().unwrap(), "--ee", "tip", "--controller", "5"];
    let e = sim_fails(&[&robot[..], &["--task", "1"]].concat());
    assert!(e.contains("elements nested deeper than 32 levels"), "{e}");
    let common = ["sim", "--controller", "5", "--task", "1", "--max-time", "0.01", "--no-plots"];
    let out = format!("--out={}", dir.display());
    let mut a: Vec<&str> = common.to_vec();
    a.extend(["--model", "file:/nonexistent/model.json", out.as_str()]);
    let e = sim_fails(&a);
    assert!(e.contains("/nonexistent/model.json"), "{e}");
    for (tag, text, reason) in [
        (
            "truncated",
            "{\"meta\": {\"robot\": \"x\"}, \"model\": {\"joints\": [",
            "JSON text ends early",
        ),
        ("garbage", "not json at all", "JSON parse error at line 1"),
        (
            "nan",
            "{\"meta\": {\"robot\": \"x\"}, \"model\": {\"gravity\": NaN}}",
            "non-finite number",
        ),
    ] {
        let p = dir.join(format!("{tag}.json"));
        std::fs::write(&p, text).unwrap();
        let m = format!("file:{}", p.display());
        let mut a: Vec<&str> = common.to_vec();
        a.extend(["--model", m.as_str(), out.as_str()]);
        let e = sim_fails(&a);
        // The file, then why it was refused (the tag alone would match the file name).
        let (file, why) = e.split_once(".json: ").unwrap_or_else(|| panic!("{tag}: {e}"));
        assert!(file.ends_with(&format!("model {}", p.with_extension("").display())), "{e}");
        assert!(why.contains(reason), "{tag}: {e}");
    }
}

#[test]
fn the_wall_is_felt_by_every_controller_and_only_there_is_detection_on() {
    let cfg = SimConfig::builtin();
    let arm = Arm::builtin(&cfg).unwrap();
    let Cli::Faults(o) = parse(&["faults".to_string()]).unwrap() else { panic!("not faults") };
    let all = scenarios(&cfg);
    let wall = all.iter().find(|s| matches!(s.injection, Injection::Wall(_))).unwrap();
    assert_eq!(wall.expect, Some(taskspace_servo::Flags::COLLISION));
    // Only the wall's scenario switches collision detection on.
    assert_eq!(all.iter().filter(|s| s.expect == wall.expect).count(), 1);
    for c in 1..=8u8 {
        let r = run(wall, c, &o, &cfg, &arm, f64::INFINITY).unwrap();
        // After the reference reaches the wall: no false alarm on the way.
        let t = r.detect_time.unwrap_or_else(|| panic!("controller {c}: {r:?}"));
        assert!(t > WALL_AHEAD, "controller {c}: detected at {t} s");
        assert!(r.latched && r.passed() && r.peak_ratio <= 1.0, "controller {c}: {r:?}");
    }
}

#[test]
fn the_lossy_link_holds_where_the_monitors_thresholds_say_and_re_engages() {
    use taskspace_servo::{Flags, LinkQuality};
    use taskspace_sim::experiments::faults::{PHASES, PHASE_WINDOWS};
    let (cfg, arm, o) = short_run("taskspace-faults-link", vec![1, 8]);
    let all = scenarios(&cfg);
    let sc = all.iter().find(|s| s.injection == Injection::LossyLink).unwrap();
    let phase = PHASE_WINDOWS * LinkQuality::WINDOW;
    assert!(sc.name.contains(&format!("({PHASES} x {phase} ticks)")), "{}", sc.name);
    // The thresholds are the link node's rule on the task's gains.
    let timing = cfg.loop_timing();
    let gains = taskspace_control::Config::high(&arm.truth, &arm.q0, &timing);
    let d = taskspace_link::delay::delay_margin(&gains, &arm.truth, &arm.q0, &timing);
    let quality = LinkQuality::from_delay_margin(d);
    assert!(quality.enter_below > 1 && quality.exit_at > quality.enter_below, "{quality:?}");
    // The velocity-based controller and the decoupling one: the same requirement.
    for c in [1, 8] {
        let r = run(sc, c, &o, &cfg, &arm, f64::INFINITY).unwrap();
        let l = r.link.unwrap();
        assert_eq!((l.link.delay_margin, l.link.quality), (d, quality), "controller {c}");
        assert_eq!((l.held_at_entry, l.released), (0, 0), "controller {c}: {l:?}");
        assert!(l.hold.is_some_and(|t| t <= l.hold_deadline), "controller {c}: {l:?}");
        assert!(l.engage.is_some_and(|t| t <= l.engage_deadline), "controller {c}: {l:?}");
        assert!(r.passed() && !r.latched && r.seen.contains(Flags::LINK_POOR), "{c}: {r:?}");
        // Detected in the phase below the entry, not at it.
        let t = r.detect_time.unwrap();
        assert!(t >= f64::from(phase) * cfg.servo_dt() && t <= sc.deadline, "{c}: {t}");
        // The gaps stay shorter than the watchdog's time: the hold is the monitor's.
        let n = u64::from(PHASES * phase);
        let (mut gap, mut longest) = (0u32, 0u32);
        for i in 0..n {
            gap = if l.link.delivers(i) { 0 } else { gap + 1 };
            longest = longest.max(gap);
        }
        let watchdog = taskspace_sim::experiments::faults::OUTAGE_WATCHDOG.time;
        assert!(f64::from(longest) * cfg.servo_dt() < watchdog, "{c}: {longest} ticks lost");
    }
    // A run that ends before the law can re-engage says so instead of failing.
    let short = FaultOptions { duration: 0.7, ..o };
    let r = run(sc, 5, &short, &cfg, &arm, f64::INFINITY).unwrap();
    assert!(matches!(r.exception, Some(Exception::NotApplicable(_))) && r.passed(), "{r:?}");
}
