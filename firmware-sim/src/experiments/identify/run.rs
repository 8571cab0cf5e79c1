//! The identification run: excitation on the emulator, samples, fits, models, evaluation
//! (the steps of the table in [`super`]).
use super::excitation::Recording;
use super::outcome::{Estimator, Evaluated, Identification, IdentifiedModel, RecordSummary};
use super::protocol::nominal_model;
use super::protocol::{DataSource, Protocol};
use super::samples::{Sample, TorqueSource};
use super::{cache, estimate, evaluate, excitation, files, samples};
use crate::emulator::arm::Arm;
use crate::emulator::config::{SimConfig, BUILTIN_N as N};
use inertial_ident::{model_params, ChainParams};
use rbd_dynamics::io::RobotDescription;
use rbd_dynamics::Model;
use std::time::Instant;

fn summary(rec: &Recording, samples: &[Sample]) -> RecordSummary {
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
pub struct Recordings {
    /// The nominal model (the excitation controller's model and the prior).
    pub nominal: Model<f64, N>,
    /// Training record.
    pub train: Recording,
    /// Held-out test record.
    pub test: Recording,
    /// Validation record (selects the prior's width).
    pub validation: Recording,
    /// Wall-clock seconds they took.
    pub seconds: f64,
}

/// Runs the excitation trajectories of `p` on the emulator `cfg`, `arm`.
pub fn record(p: &Protocol, cfg: &SimConfig<N>, arm: &Arm<N>) -> Result<Recordings, String> {
    let started = Instant::now();
    let nominal = nominal_model(&arm.truth, p.nominal_fraction, p.nominal_seed);
    let train = excitation::record(&p.train, cfg, arm, &nominal, p.train.seed)?;
    let test = excitation::record(&p.test, cfg, arm, &nominal, p.test.seed)?;
    let validation = excitation::record(&p.validation, cfg, arm, &nominal, p.validation.seed)?;
    Ok(Recordings { nominal, train, test, validation, seconds: started.elapsed().as_secs_f64() })
}

/// Runs the identification of `p` on the emulator `cfg`, `arm`.
pub fn identify(p: &Protocol, cfg: &SimConfig<N>, arm: &Arm<N>) -> Result<Identification, String> {
    identify_recorded(p, cfg, arm, &record(p, cfg, arm)?)
}

/// The identification of `p` from recordings made with `cfg`, `arm` ([`record`]).
pub fn identify_recorded(
    p: &Protocol,
    cfg: &SimConfig<N>,
    arm: &Arm<N>,
    rec: &Recordings,
) -> Result<Identification, String> {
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
    let (ne, refused) = estimate::accumulate(&arm.truth, &train)?;
    let (ne_val, _) = estimate::accumulate(&arm.truth, &validation)?;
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
    let s = &cfg.sensors;
    let coulomb = cfg.friction.iter().map(|f| format!("{}", f.coulomb)).collect::<Vec<_>>();
    let emulator = format!(
        "encoder resolution {:.3e} rad and noise {:.1e} rad, load-cell noise {} N m, Coulomb \
         friction {} N m",
        s.resolution,
        s.position_noise,
        if s.load_cells { s.torque_noise.to_string() } else { "- (no load cells)".into() },
        coulomb.join(" / ")
    );
    Ok(Identification {
        protocol: *p,
        torque,
        emulator,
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
