//! The firmware's torque-loop test vector: recorded inputs of the seven joint torque loops of
//! the built-in arm and the host's `f32` valve currents for them (`firmware/src/torque_frames.rs`).
//!
//! Recording: each joint's physical actuator (`hydraulic::defaults::for_model`) on the bench,
//! free, carrying the arm's inertia `M_jj` at the start posture, under its `f64` torque loop
//! at [`RATE_HZ`] (derived gains, velocity compensation and pressure feedback on, the
//! heavier path) stepping from 0 to 20 % of `tau_max`; the loop's inputs of ticks
//! [`FIRST_TICK`]`..+`[`TICKS`] (reference, load cell with seeded noise, velocity,
//! displacement, chamber pressures) rounded to `f32`. Host result: a fresh
//! `TorqueLoops<f32, 7>` with the `f32` linearised models and gains derived in `f32` (what the
//! image does at setup) replaying those inputs; per tick the seven currents (A) and statuses.
use std::fmt::Write as _;
use taskspace_sim::emulator::arm::Arm;
use taskspace_sim::emulator::config::SimConfig;
use taskspace_sim::emulator::hydraulic::bench::{Bench, LinkLoad, Load};
use taskspace_sim::emulator::hydraulic::defaults;
use taskspace_sim::emulator::hydraulic::geometry::kinematics;
use taskspace_sim::emulator::hydraulic::linear::linearised;
use taskspace_sim::emulator::hydraulic::load_cell::LoadCell;
use taskspace_torque::{
    ActuatorModel, Gains, JointTorqueLoop, LoopConfig, TorqueInput, TorqueLoops,
};

/// Joints of the built-in arm.
pub const JOINTS: usize = 7;
/// Recorded ticks.
pub const TICKS: usize = 8;
/// First recorded tick (after the step, while the torque still rises).
pub const FIRST_TICK: usize = 6;
/// Torque-loop rate (Hz).
pub const RATE_HZ: f64 = 5000.0;
/// Load-cell noise (N m, 1 sigma) and resolution (N m) of the recording.
pub const LOAD_CELL: (f64, f64) = (0.05, 0.001);
/// Seed of the load-cell noise.
pub const SEED: u64 = 1;
/// Where the vector is committed, relative to the workspace root.
pub const PATH: &str = "firmware/src/torque_frames.rs";

/// The loop configuration of both the recording and the replay.
fn config<T: fpu_real::Real>() -> LoopConfig<T> {
    let mut c = LoopConfig::default_config();
    c.rate_hz = T::c(RATE_HZ);
    c.pressure_feedback = true;
    c
}

/// The recording: `f32` models per joint and inputs per tick and joint.
pub type Recording = ([ActuatorModel<f32>; JOINTS], Vec<[TorqueInput<f32>; JOINTS]>);

/// Records the inputs (module docs).
pub fn record() -> Result<Recording, String> {
    let cfg = SimConfig::builtin();
    let arm = Arm::builtin(&cfg)?;
    let params = defaults::for_model(&arm.truth);
    let mut data = rbd_dynamics::Data::new();
    let M = *rbd_dynamics::crba::crba(&arm.truth, &mut data, &arm.q0);
    let none = TorqueInput {
        tau_ref: 0.0,
        tau_measured: 0.0,
        velocity: 0.0,
        displacement: 0.0,
        pressures: None,
    };
    let mut models = Vec::new();
    let mut ticks = vec![[none; JOINTS]; TICKS];
    for (j, p) in params.iter().enumerate().take(JOINTS) {
        let (q0, tau_max) = (arm.q0[j], arm.truth.tau_max()[j]);
        let m = linearised(p, q0, tau_max);
        models.push(m.to_f32());
        let gains = Gains::derive(&m, RATE_HZ).map_err(|e| e.to_string())?;
        let mut lp = JointTorqueLoop::new(m, gains, config());
        let link = LinkLoad { inertia: M[(j, j)], mass_moment: 0.0, gravity: 0.0, damping: 0.0 };
        let mut bench = Bench::new(*p, Load::Link(link), 1.0 / (8.0 * RATE_HZ), q0, 0.0)
            .map_err(|e| e.to_string())?;
        let mut cell = LoadCell::new(LOAD_CELL.0, LOAD_CELL.1, SEED, j);
        let target = 0.2 * tau_max;
        for k in 0..FIRST_TICK + TICKS {
            let kin = kinematics(&bench.params().geometry, bench.y[0]);
            let input = TorqueInput {
                tau_ref: target,
                tau_measured: cell.measure(bench.torque()),
                velocity: bench.y[1],
                displacement: kin.arm * kin.area_a,
                pressures: Some((bench.y[4], bench.y[5])),
            };
            let (current, _) = lp.update(&input);
            if let Some(slot) = k.checked_sub(FIRST_TICK).and_then(|i| ticks.get_mut(i)) {
                slot[j] = TorqueInput {
                    tau_ref: input.tau_ref as f32,
                    tau_measured: input.tau_measured as f32,
                    velocity: input.velocity as f32,
                    displacement: input.displacement as f32,
                    pressures: input.pressures.map(|(a, b)| (a as f32, b as f32)),
                };
            }
            bench.step(current, lp.period());
        }
    }
    let models: [ActuatorModel<f32>; JOINTS] =
        models.try_into().map_err(|_| "the arm has seven joints".to_string())?;
    Ok((models, ticks))
}

/// The host's currents (A) and status bits, per tick and joint.
pub type HostOutputs = (Vec<[f32; JOINTS]>, Vec<[u8; JOINTS]>);

/// The host's outputs for `rec`.
pub fn host(rec: &Recording) -> Result<HostOutputs, String> {
    let (models, ticks) = rec;
    let mut joints = Vec::new();
    for m in models {
        let g = Gains::derive(m, RATE_HZ as f32).map_err(|e| e.to_string())?;
        joints.push(JointTorqueLoop::new(*m, g, config()));
    }
    let joints: [JointTorqueLoop<f32>; JOINTS] =
        joints.try_into().map_err(|_| "seven joints".to_string())?;
    let mut loops = TorqueLoops { joints };
    let (mut currents, mut statuses) = (Vec::new(), Vec::new());
    for t in ticks {
        let (c, s) = loops.update(t);
        currents.push(c);
        statuses.push(s.map(|s| s.0));
    }
    Ok((currents, statuses))
}

fn input_expr(i: &TorqueInput<f32>) -> String {
    let p = i.pressures.map_or("None".into(), |(a, b)| format!("Some(({a:?}, {b:?}))"));
    format!(
        "TorqueInput {{ tau_ref: {:?}, tau_measured: {:?}, velocity: {:?}, displacement: {:?}, pressures: {p} }}",
        i.tau_ref, i.tau_measured, i.velocity, i.displacement
    )
}

fn model_expr(m: &ActuatorModel<f32>) -> String {
    format!(
        "ActuatorModel {{ displacement: {:?}, chamber_volume: {:?}, bulk_modulus: {:?}, flow_coefficient: {:?}, supply_pressure: {:?}, tank_pressure: {:?}, leakage: {:?}, valve_bandwidth_hz: {:?}, rated_current: {:?}, tau_max: {:?} }}",
        m.displacement, m.chamber_volume, m.bulk_modulus, m.flow_coefficient, m.supply_pressure,
        m.tank_pressure, m.leakage, m.valve_bandwidth_hz, m.rated_current, m.tau_max
    )
}

/// The text of `torque_frames.rs`.
pub fn generate() -> Result<String, String> {
    let rec = record()?;
    let (currents, statuses) = host(&rec)?;
    let mut s = String::new();
    let w = &mut s;
    let _ = writeln!(
        w,
        "//! Recorded inputs of the built-in arm's seven joint torque loops and the host's `f32`
//! valve currents for them: the torque-loop image's test vector.
//!
//! GENERATED by `cargo run -p taskspace-codegen --bin gen-torque-frames` (how:
//! `tools/codegen/src/torque.rs`); do not edit. Source: each joint's physical actuator on the
//! bench carrying `M_jj` at the start posture, a step to 20 % `tau_max` under its `f64` loop at
//! {RATE_HZ} Hz (pressure feedback on), ticks {FIRST_TICK}..{}, load-cell noise {} N m, seed {SEED}.
#![allow(clippy::excessive_precision, clippy::approx_constant, clippy::unreadable_literal)]
use taskspace_torque::{{ActuatorModel, TorqueInput}};

/// Joints.
pub const JOINTS: usize = {JOINTS};
/// Recorded ticks.
pub const TICKS: usize = {TICKS};
/// Loop rate (Hz).
pub const RATE_HZ: f32 = {:?};
/// The linearised actuator of each joint (`f32`).
pub static MODELS: [ActuatorModel<f32>; JOINTS] = [",
        FIRST_TICK + TICKS,
        LOAD_CELL.0,
        RATE_HZ as f32
    );
    for m in &rec.0 {
        let _ = writeln!(w, "    {},", model_expr(m));
    }
    let _ = writeln!(w, "];\n\n/// The loops' inputs per tick and joint.\npub static INPUTS: [[TorqueInput<f32>; JOINTS]; TICKS] = [");
    for t in &rec.1 {
        let _ = writeln!(w, "    [");
        for i in t {
            let _ = writeln!(w, "        {},", input_expr(i));
        }
        let _ = writeln!(w, "    ],");
    }
    let _ = writeln!(w, "];\n\n/// The host's valve currents (A) per tick and joint.\npub static CURRENTS: [[f32; JOINTS]; TICKS] = [");
    for c in &currents {
        let v: Vec<String> = c.iter().map(|x| format!("{x:?}")).collect();
        let _ = writeln!(w, "    [{}],", v.join(", "));
    }
    let _ = writeln!(w, "];\n\n/// The host's status bits per tick and joint.\npub static STATUSES: [[u8; JOINTS]; TICKS] = [");
    for st in &statuses {
        let v: Vec<String> = st.iter().map(|x| x.to_string()).collect();
        let _ = writeln!(w, "    [{}],", v.join(", "));
    }
    let _ = writeln!(w, "];");
    Ok(s)
}
