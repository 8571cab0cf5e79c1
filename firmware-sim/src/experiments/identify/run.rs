//! The identification run: excitation on the emulator, samples, fits, models, evaluation
//! (the steps of the table in [`super`]).
use super::excitation::Recording;
use super::outcome::{Estimator, Evaluated, Identification, IdentifiedModel, RecordSummary};
use super::protocol::nominal_model;
use super::protocol::{DataSource, Protocol};
use super::samples::{Sample, TorqueSource};
use super::{cache, estimate, evaluate, excitation, files, plant, samples};
use crate::emulator::arm::Arm;
use crate::emulator::config::SimConfig;
use inertial_ident::{model_params, ChainParams};
use rbd_dynamics::io::RobotDescription;
use rbd_dynamics::params::PARAMS_PER_LINK;
use rbd_dynamics::Model;
use std::time::Instant;

fn summary<const N: usize>(rec: &Recording<N>, samples: &[Sample<N>]) -> RecordSummary {
    RecordSummary {
        samples: samples.len(),
        seconds: rec.q.len().saturating_sub(rec.start) as f64 * rec.dt,
        peak_tracking_error: rec.peak_tracking_error,
        saturated_ticks: rec.saturated_ticks,
        stop_ticks: rec.stop_ticks,
    }
}

/// The excitation runs of a protocol.
#[derive(Clone, Debug, PartialEq)]
pub struct Recordings<const N: usize> {
    /// The nominal model (the excitation controller's model and the prior).
    pub nominal: Model<f64, N>,
    /// Training record.
    pub train: Recording<N>,
    /// Held-out test record.
    pub test: Recording<N>,
    /// Validation record (selects the prior's width).
    pub validation: Recording<N>,
    /// Wall-clock seconds they took.
    pub seconds: f64,
}

/// Runs the excitation trajectories of `p` on the emulator `cfg`, `arm`.
pub fn record<const N: usize>(
    p: &Protocol,
    cfg: &SimConfig<N>,
    arm: &Arm<N>,
) -> Result<Recordings<N>, String> {
    let started = Instant::now();
    let nominal = nominal_model(&arm.truth, p.nominal_fraction, p.nominal_seed);
    let train = excitation::record(&p.train, cfg, arm, &nominal, p.train.seed)?;
    let test = excitation::record(&p.test, cfg, arm, &nominal, p.test.seed)?;
    let validation = excitation::record(&p.validation, cfg, arm, &nominal, p.validation.seed)?;
    Ok(Recordings { nominal, train, test, validation, seconds: started.elapsed().as_secs_f64() })
}

/// Runs the identification of `p` on the emulator `cfg`, `arm`.
pub fn identify<const N: usize, const P: usize>(
    p: &Protocol,
    cfg: &SimConfig<N>,
    arm: &Arm<N>,
) -> Result<Identification<N>, String> {
    identify_recorded::<N, P>(p, cfg, arm, &record(p, cfg, arm)?)
}

/// The identification of `p` from recordings made with `cfg`, `arm` ([`record`]).
pub fn identify_recorded<const N: usize, const P: usize>(
    p: &Protocol,
    cfg: &SimConfig<N>,
    arm: &Arm<N>,
    rec: &Recordings<N>,
) -> Result<Identification<N>, String> {
    const { assert!(P == PARAMS_PER_LINK * N, "P must be 11 N") };
    let mut timings = vec![("excitation (emulated arm)", rec.seconds)];
    let mut clock = Instant::now();
    let mut lap = |name: &'static str, timings: &mut Vec<(&'static str, f64)>| {
        timings.push((name, clock.elapsed().as_secs_f64()));
        clock = Instant::now();
    };
    let (nominal, train_rec, test_rec) = (rec.nominal, &rec.train, &rec.test);
    let torque =
        if cfg.sensors.load_cells { TorqueSource::LoadCell } else { TorqueSource::Command };
    let (train, test, validation) = match p.data {
        DataSource::Measured => (
            samples::measured(train_rec, &p.processing, torque)?,
            samples::measured(test_rec, &p.processing, torque)?,
            samples::measured(&rec.validation, &p.processing, torque)?,
        ),
        DataSource::Exact => (
            samples::exact(train_rec, p.processing.decimate),
            samples::exact(test_rec, p.processing.decimate),
            samples::exact(&rec.validation, p.processing.decimate),
        ),
    };
    let (ne, refused) = estimate::accumulate::<N, P>(&arm.truth, &train)?;
    let (ne_val, _) = estimate::accumulate::<N, P>(&arm.truth, &validation)?;
    lap("filtering, normal equations", &mut timings);
    let est = estimate::estimate(&ne, Some(&ne_val), &model_params(&nominal), &p.settings)?;
    lap("fits (OLS, virtual LM, log-Cholesky LM, GD)", &mut timings);

    let key = cache::key(cfg, arm, p);
    let mut models = Vec::new();
    for e in Estimator::ALL {
        let theta = match e {
            Estimator::Ols => est.ols,
            Estimator::Virtual => est.virt.theta,
            Estimator::LogCholesky => est.log_chol.theta,
        };
        let base =
            RobotDescription { name: cache::model_name(arm, e, p.seed, &key), ..arm.desc.clone() };
        let desc = files::with_theta(&base, &theta)?;
        let model = files::model_of(&desc)?;
        models.push(IdentifiedModel { estimator: e, desc, model });
    }
    let mut named: Vec<(String, ChainParams<N>, Model<f64, N>)> = vec![
        ("true (plant)".into(), model_params(&arm.truth), arm.truth),
        ("nominal".into(), model_params(&nominal), nominal),
    ];
    for (m, label) in models.iter().zip(["OLS", "virtual", "log-Cholesky"]) {
        named.push((label.into(), model_params(&m.model), m.model));
    }
    let label = format!("virtual, from the nominal ({:?})", est.virt_nominal.report.stop);
    let theta = est.virt_nominal.theta;
    named.push((label, theta, inertial_ident::with_params(&arm.truth, &theta)));
    if let Some(gd) = &est.gd {
        let label = format!("gradient descent ({} it.)", gd.report.iterations);
        named.push((label, gd.theta, inertial_ident::with_params(&arm.truth, &gd.theta)));
    }
    let thetas: Vec<ChainParams<N>> = named.iter().map(|n| n.1).collect();
    let held = evaluate::held_out(&arm.truth, &test, &thetas);
    let postures = evaluate::postures(&arm.truth, p.postures, p.seed);
    let rows = named
        .into_iter()
        .zip(held)
        .map(|((name, theta, model), held_out)| Evaluated {
            name,
            theta,
            held_out,
            links: evaluate::links(&theta),
            mass: evaluate::mass_matrix(&model, &postures),
        })
        .collect();
    lap("evaluation (held-out, consistency, M(q))", &mut timings);
    let plant = plant::describe(arm, cfg);
    Ok(Identification {
        protocol: *p,
        torque,
        plant: plant.text,
        robot_flags: plant.robot_flags,
        joint_names: plant.joint_names,
        train: summary(train_rec, &train),
        test: summary(test_rec, &test),
        validation_samples: validation.len(),
        refused,
        estimates: est,
        models,
        rows,
        timings,
    })
}
