//! `cargo xtask`: the project's task runner. Thin by design: each command runs `cargo` on
//! the crate that does the work (in release builds) and only parses its own few flags.
//!
//! Commands:
//! - `test`: fmt check, clippy `-D warnings` on all targets, all tests, docs with
//!   `-D warnings`, `cargo package` of every library crate, a release build of each for
//!   `thumbv7em-none-eabihf` and the firmware in QEMU (the README's test command, `test.rs`).
//! - `paper`, `sim`, `compliance`, `identify`, `sweep`: the benchmark experiment, single runs,
//!   the push experiment, the identification of the arm's parameters and the sensitivity
//!   sweeps, and (`actuator`) the hydraulic actuator under its torque loop (`taskspace-sim`
//!   of `firmware-sim`).
//! - `bench dynamics|controllers|sweep|plant`: timing harnesses of the `tests` package.
//! - `codegen-model`: const Rust model from a URDF, or (`--dynamics`) the robot's generated
//!   kinematics and dynamics (`codegen-model` of `taskspace-codegen`, `tools/codegen`).
//! - `dynamics`: RNEA, CRBA, ABA, kinematics and Jacobians of a robot file for given states,
//!   in the fixtures' format (`rbd-model` of `rbd-dynamics`).
//! - `firmware`: the Cortex-M4F image under QEMU: torques vs host, instructions per tick,
//!   stack, flash (`firmware.rs`, `firmware/`).
//! - `pil`: processor in the loop, the link image in QEMU against the emulated arm
//!   (`pil.rs`, `taskspace-pil`); `pil-faults`: the same under each link-fault pattern.
use std::process::ExitCode;

mod cargo;
mod firmware;
mod pil;
mod prereq;
mod python;
mod test;

const USAGE: &str = "usage: cargo xtask <command> [args]

commands:
  test [--no-thumb] [--no-python]
                               fmt, clippy, tests, the Python package's tests, docs,
                               packages, thumbv7em builds, firmware (what CI runs)
  paper [flags]                8 controllers x 8 tasks x 3 seeds on the built-in arm
  sim --controller N --task K  one run, CSV log and plot
  faults [flags]               fault injection scenarios: results/faults.md
  compliance [flags]           push during the slow figure 8, per controller
                               sim, paper, compliance, faults, identify on an arm of your own:
                               --robot URDF|JSON --ee FRAME
                               [--actuators electric|reduced|hydraulic] [--start DEG,...];
                               paper, sim, compliance on the built-in arm's physical
                               hydraulic drives: --actuators hydraulic (default reduced)
  identify [--seed S] [--quick] [--out DIR]
                               excitation, OLS / virtual / log-Cholesky fits on the emulated
                               arm: results/identified/*.json, results/identification.md
                               (with --robot: results/arms/NAME/)
  sweep [--preset robustness | --axis NAME=VALUES ...] [--shard K/N] | --merge DIR
                               grids of model error, payload, noise, gains, bandwidth:
                               results/sweep/<name>/{runs.csv,report.md,*.png}
  actuator [--joint J]         the physical hydraulic actuator of each joint under its torque
                               loop: results/actuator.md, results/actuator_bode.png
  limits [--controllers LIST]  a figure 8 next to a joint limit with the posture, limits and
                               both null-space objectives: results/limits.md
  bench dynamics|controllers|sweep|plant
                               timing harnesses (median ns per call; plant: per emulator
                               step; sweep: runs/s)
  codegen-model (--urdf FILE --ee FRAME | --builtin ROBOT) [--dynamics] [--name NAME]
      [--out FILE]             const Rust model for firmware; --dynamics: its generated
                               kinematics and dynamics (a type implementing Dynamics)
  dynamics --model FILE [--ee FRAME] --states FILE --out FILE
                               tau, nle, g, M, qdd, pose, Jacobian, Jdot v per state
  firmware [--strict] [--robot URDF --ee FRAME]
                               Cortex-M4F images in QEMU: instructions/tick, stack, flash
                               (--robot: on an arm of your own with its generated code,
                               results/arms/<arm>/)
  pil --controller N|all --task K [--seed S] [--drop P] [--corrupt P] [--burst T0,LEN]
      [--drop-down P] [--drop-up P] [--corrupt-down P] [--corrupt-up P]
      [--max-time S] [--out STEM]
                               processor in the loop: the image in QEMU controls the
                               emulated arm over the serial link: results/pil.{md,csv}
                               (--drop, --corrupt: both directions; -down: arm to
                               controller, -up: controller to arm)
  pil-faults [--max-time S] [--jobs J] [--out STEM]
                               the PIL run under each link-fault pattern (controller 5,
                               task 1): results/pil_faults.{md,csv}
  help                         this text";

fn main() -> ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let Some((cmd, rest)) = args.split_first() else {
        eprintln!("{USAGE}");
        return ExitCode::from(2);
    };
    let result = match cmd.as_str() {
        "test" => test::run(rest),
        "paper" | "sim" | "compliance" | "identify" | "faults" | "sweep" | "actuator"
        | "limits" => cargo::run_bin("taskspace-sim", "taskspace-sim", &[], &[cmd.as_str()], rest),
        "codegen-model" => cargo::run_bin("taskspace-codegen", "codegen-model", &[], &[], rest),
        "dynamics" => cargo::run_bin("rbd-dynamics", "rbd-model", &["std"], &["dynamics"], rest),
        "bench" => bench(rest),
        "firmware" => firmware::run(rest),
        "pil" => pil::run(rest),
        "pil-faults" => pil::faults(rest),
        "help" | "-h" | "--help" => {
            println!("{USAGE}");
            Ok(())
        }
        other => Err(format!("unknown command `{other}` (try `cargo xtask help`)")),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}

fn bench(args: &[String]) -> Result<(), String> {
    match args {
        [which] if ["dynamics", "controllers", "sweep", "plant"].contains(&which.as_str()) => {
            cargo::cargo(&["bench", "--quiet", "-p", "taskspace-tests", "--bench", which])
        }
        _ => Err("usage: cargo xtask bench dynamics|controllers|sweep|plant".into()),
    }
}
