//! Identification on the emulated arm (`taskspace-sim identify`): on noise-free data every
//! estimator reproduces the held-out torques; with the emulator's noise and unmodelled
//! effects the consistent estimators stay consistent and positive definite and predict as
//! well as OLS; the written models read back to the same `Model`; the experiments use them;
//! bad flags and paths are clear errors.
//!
//! The protocols are short (a few seconds of excitation) so that the debug build stays fast;
//! the standard protocol's numbers are in `results/identification.md`.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
use rbd_dynamics::io::json;
use rbd_dynamics::Model;
use std::path::PathBuf;
use std::process::Command;
use taskspace_sim::cli::parse_model;
use taskspace_sim::emulator::arm::Arm;
use taskspace_sim::emulator::config::{SimConfig, BUILTIN_N as N};
use taskspace_sim::emulator::perturb::perturb;
use taskspace_sim::experiments::identify::{
    self, cache, evaluate, files, record, DataSource, Estimator, Identification, Protocol,
};
use taskspace_sim::experiments::models::{resolve, ModelChoice, DEFAULT_SEED};

/// Stacked parameters of the built-in arm (`11 N`).
const P: usize = 11 * N;

/// A short protocol: 5 s of training, 2 s of test data, 500 postures, short fit budgets.
fn tiny(seed: u64) -> Protocol {
    let mut p = Protocol::quick(seed);
    (p.train.period, p.train.periods, p.train.ramp) = (2.5, 2, 1.0);
    (p.test.period, p.test.periods, p.test.ramp) = (2.0, 1, 0.5);
    p.settings.opts.max_iterations = 100;
    p.settings.newton_iterations = 100;
    p.postures = 500;
    p
}

fn relative(ident: &Identification<N>, row: &str) -> f64 {
    ident.row(row).unwrap().held_out.relative
}

fn tmp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("inertial-identify-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    dir
}

fn taskspace_sim(args: &[&str]) -> (i32, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_taskspace-sim")).args(args).output().unwrap();
    (
        out.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&out.stdout).into(),
        String::from_utf8_lossy(&out.stderr).into(),
    )
}

#[test]
fn noise_free_emulator_every_estimator_reproduces_held_out_torques() {
    let cfg = SimConfig::builtin().noiseless().frictionless();
    let a = Arm::builtin(&cfg).unwrap();
    let mut p = tiny(3);
    p.settings.rel = 1e-10;
    let rec = record(&p, &cfg, &a).unwrap();
    assert_eq!((rec.train.saturated_ticks, rec.train.stop_ticks), (0, 0));
    // The plant's exact state and actuator torque: the model class is exact, so only the
    // prior's bias and rounding remain.
    let exact = Protocol { data: DataSource::Exact, ..p };
    let ident = identify::identify_recorded::<N, P>(&exact, &cfg, &a, &rec).unwrap();
    let rms: Vec<f64> = ["OLS", "virtual", "log-Cholesky"].map(|r| relative(&ident, r)).to_vec();
    println!("exact data: rank {}, relative held-out RMS OLS/virtual/log-Cholesky {rms:?}, nominal {:.2e}", ident.estimates.rank, relative(&ident, "nominal"));
    assert_eq!(ident.estimates.rank, 52);
    assert!(rms.iter().all(|&x| x < 1e-6), "{rms:?}");
    assert!(relative(&ident, "nominal") > 1e-2);
    // The same runs through the sensors, the zero-phase filter and central differences:
    // close, limited by the differentiation of the sampled motion.
    let ident = identify::identify_recorded::<N, P>(&p, &cfg, &a, &rec).unwrap();
    let rms: Vec<f64> = ["OLS", "virtual", "log-Cholesky"].map(|r| relative(&ident, r)).to_vec();
    println!("filtered data: {rms:?}, true model {:.2e}", relative(&ident, "true (plant)"));
    assert!(rms.iter().all(|&x| x < 5e-3), "{rms:?}");
    assert!(relative(&ident, "true (plant)") < 5e-3);
}

#[test]
fn noisy_emulator_consistent_models_stay_consistent_and_files_round_trip() {
    let cfg = SimConfig::builtin();
    let a = Arm::builtin(&cfg).unwrap();
    let p = tiny(5);
    let rec = record(&p, &cfg, &a).unwrap();
    let ident = identify::identify_recorded::<N, P>(&p, &cfg, &a, &rec).unwrap();
    let (ols, virt, lc) = (
        ident.row("OLS").unwrap(),
        ident.row("virtual").unwrap(),
        ident.row("log-Cholesky").unwrap(),
    );
    println!(
        "noisy: held-out relative OLS {:.4}, virtual {:.4}, log-Cholesky {:.4}; OLS M(q) not PD at {} of {}",
        ols.held_out.relative,
        virt.held_out.relative,
        lc.held_out.relative,
        ols.mass.not_positive_definite,
        ols.mass.postures
    );
    assert!(virt.links.iter().all(|c| c.semidefinite(1e-12)), "{:?}", virt.links);
    assert!(evaluate::fully_consistent(&lc.links), "{:?}", lc.links);
    for r in [virt, lc] {
        assert_eq!((r.mass.postures, r.mass.not_positive_definite), (500, 0), "{}", r.name);
        assert!(r.mass.min_eigenvalue > 0.0);
        assert!(r.held_out.relative <= 1.1 * ols.held_out.relative, "{}", r.name);
    }
    assert!(identify::report::checks(&ident).iter().all(|l| !l.starts_with("FAIL")));
    // The MAP prior: its width is the validation winner, and with it the weakly excited
    // links keep physical masses (a rank-only prior gave wrist links of 0.016 kg).
    let e = &ident.estimates;
    let best = e.validation.iter().map(|v| v.1).fold(f64::INFINITY, f64::min);
    assert!(e.validation.iter().any(|&(rho, rms)| rho == e.prior_std && rms == best), "{e:?}");
    assert!(e.noise_var > 0.0 && e.prior_std > 0.0);
    assert!(evaluate::fully_consistent(&virt.links), "{:?}", virt.links);
    let truth = ident.row("true (plant)").unwrap();
    for (j, (t, v)) in truth.theta.iter().zip(&virt.theta).enumerate() {
        let ratio = v[0] / t[0];
        assert!((0.3..3.0).contains(&ratio), "link {}: mass {} vs true {}", j + 1, v[0], t[0]);
    }

    // The files: deterministic text, read back to the same model; the strict loader of
    // rbd-dynamics reads the fully consistent one.
    let dir = tmp("files");
    let written = identify::write(&ident, None, &dir).unwrap();
    assert_eq!(written.len(), 4);
    for m in &ident.models {
        let path = m.estimator.path(&dir);
        let text = std::fs::read_to_string(&path).unwrap();
        assert_eq!(text, files::to_json(&m.desc).unwrap(), "{path:?}");
        let loaded = files::load(&path).unwrap();
        assert_eq!(loaded.model, m.model, "{path:?}");
        assert_eq!(loaded.desc, m.desc);
        match json::load::<7>(&path) {
            Ok(desc) => {
                assert_eq!(desc, m.desc);
                assert_eq!(Model::<f64, 7>::new(&desc.spec).unwrap(), m.model);
                assert!(loaded.refused.is_none());
            }
            Err(e) => {
                assert_ne!(m.estimator, Estimator::LogCholesky, "{e}");
                assert!(loaded.refused.is_some());
            }
        }
    }
    // Regenerating from the same recordings gives the same bytes.
    let again = identify::identify_recorded::<N, P>(&p, &cfg, &a, &rec).unwrap();
    for (x, y) in ident.models.iter().zip(&again.models) {
        assert_eq!(files::to_json(&x.desc).unwrap(), files::to_json(&y.desc).unwrap());
    }
    assert_eq!(identify::report::markdown(&ident, None), identify::report::markdown(&again, None));

    // The files carry the key of their identification: the experiments' lookup (the
    // standard protocol) does not take them, nor files of another key.
    let own = cache::key(&cfg, &a, &p);
    let standard = cache::key(&cfg, &a, &Protocol::standard(DEFAULT_SEED));
    assert_ne!(own, standard);
    for e in Estimator::ALL {
        assert!(cache::cached::<N>(&dir, e, &own).is_some(), "{e:?}");
        assert!(cache::cached::<N>(&dir, e, &standard).is_none(), "{e:?}");
    }
    // Named with the standard key, the experiments pick the files up (no identification
    // run), and an OLS model whose M(q) is indefinite at the start posture makes the
    // controller fault on its first tick.
    for m in &ident.models {
        let name = cache::model_name(&a, m.estimator, DEFAULT_SEED, &standard);
        files::save(&m.estimator.path(&dir), &json_named(&m.desc, name)).unwrap();
    }
    let d = dir.to_str().unwrap();
    let (code, out, err) = taskspace_sim(&[
        "sim",
        "--controller",
        "3",
        "--task",
        "1",
        "--max-time",
        "0.1",
        "--no-plots",
        "--out",
        d,
    ]);
    assert_eq!(code, 0, "{err}");
    assert!(
        out.contains("model identified:virtual: ") && !out.contains("identified them"),
        "{out}"
    );
    assert!(out.contains("controller 3, task 1, seed 1, model identified:virtual"), "{out}");
    if ols.mass.not_positive_definite == ols.mass.postures {
        let (code, out, err) = taskspace_sim(&[
            "sim",
            "--controller",
            "6",
            "--task",
            "1",
            "--max-time",
            "0.1",
            "--no-plots",
            "--model",
            "ols",
            "--out",
            d,
        ]);
        assert_eq!(code, 0, "{err}");
        assert!(
            out.contains("warning: model identified:ols is not physically consistent"),
            "{out}"
        );
        assert!(out.contains("diverged at t = -1.000 s: servo fault"), "{out}");
    }
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_same_seed_records_the_same_excitation() {
    let cfg = SimConfig::builtin();
    let a = Arm::builtin(&cfg).unwrap();
    let mut p = tiny(9);
    (p.train.period, p.train.periods, p.train.ramp) = (1.0, 1, 0.2);
    (p.test.period, p.test.periods, p.test.ramp) = (1.0, 1, 0.2);
    let (x, y) = (record(&p, &cfg, &a).unwrap(), record(&p, &cfg, &a).unwrap());
    assert_eq!((&x.train, &x.test), (&y.train, &y.test));
    assert!(x.train.q_meas.len() > 500 && x.train.tau_meas != x.train.tau_act, "noisy load cells");
    p.seed = 10;
    p.train.seed = 20;
    assert_ne!(record(&p, &cfg, &a).unwrap().train.q_meas, x.train.q_meas);
}

/// `desc` renamed.
fn json_named(
    desc: &rbd_dynamics::io::RobotDescription<7>,
    name: String,
) -> rbd_dynamics::io::RobotDescription<7> {
    rbd_dynamics::io::RobotDescription { name, ..desc.clone() }
}

#[test]
fn model_choices_and_their_resolution() {
    let parse = |s: &str| parse_model(s).unwrap();
    assert_eq!(parse("identified"), ModelChoice::Identified(Estimator::Virtual));
    assert_eq!(parse("identified:ols"), ModelChoice::Identified(Estimator::Ols));
    assert_eq!(parse("log_cholesky"), ModelChoice::Identified(Estimator::LogCholesky));
    assert_eq!(parse("virtual").label(), "identified:virtual");
    assert_eq!(parse("file:a/b.json").label(), "file:a/b.json");
    for bad in ["identified:", "identified:foo", "file:", "olss"] {
        assert!(parse_model(bad).is_err(), "{bad}");
    }
    let a = Arm::builtin(&SimConfig::builtin()).unwrap();
    let truth = a.truth;
    // A file model: written from the true parameters, resolved into the model itself.
    let dir = tmp("resolve");
    let base = json_named(&a.desc, "test".into());
    let desc = files::with_theta(&base, &inertial_ident::model_params(&truth)).unwrap();
    let path = dir.join("m.json");
    files::save(&path, &desc).unwrap();
    let (m, notes) = resolve(&ModelChoice::File(path.clone()), &a, &dir).unwrap();
    assert!(notes.is_empty(), "{notes:?}");
    assert_eq!(m.label, format!("file:{}", path.display()));
    let m = m.model;
    assert_eq!(m, files::model_of(&desc).unwrap());
    let (mass, h) = (
        m.inertias()[3].m - truth.inertias()[3].m,
        (m.inertias()[3].h - truth.inertias()[3].h).norm(),
    );
    assert!(mass.abs() < 1e-12 && h < 1e-12 && (m.viscous() - truth.viscous()).norm() < 1e-15);
    let (m, _) = resolve(&ModelChoice::True, &a, &dir).unwrap();
    assert_eq!((m.label.as_str(), m.model), ("true", truth));
    let (m, _) = resolve(&parse("perturbed:0.2:3"), &a, &dir).unwrap();
    assert_eq!((m.label.as_str(), m.model), ("perturbed:0.2:3", perturb(&truth, 0.2, 3)));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn the_cache_key_changes_with_what_determines_the_identification() {
    let cfg = SimConfig::builtin();
    let a = Arm::builtin(&cfg).unwrap();
    let p = Protocol::standard(DEFAULT_SEED);
    let k = cache::key(&cfg, &a, &p);
    assert_eq!(k.len(), 16);
    assert_eq!(k, cache::key(&cfg, &a, &p));
    assert_ne!(k, cache::key(&cfg.noiseless(), &a, &p));
    assert_ne!(k, cache::key(&cfg, &a, &Protocol::standard(DEFAULT_SEED + 1)));
    assert_ne!(k, cache::key(&cfg, &a, &Protocol::quick(DEFAULT_SEED)));
    let mut heavier = a.clone();
    heavier.desc.spec.joints[6].mass *= 1.01;
    assert_ne!(k, cache::key(&cfg, &heavier, &p));
}

#[test]
fn bad_flags_and_paths_are_clear_errors() {
    let cases: &[(&[&str], i32, &str)] = &[
        (&["identify", "--frob"], 2, "unknown flag `--frob` for `identify`"),
        (&["identify", "--model", "ols"], 2, "unknown flag `--model` for `identify`"),
        (&["identify", "--seed", "x"], 2, "--seed: `x` is not a valid number"),
        (&["identify", "--out"], 2, "--out: missing value"),
        (&["identify", "--out", "/dev/null/x"], 1, "cannot create /dev/null/x/identified"),
        (&["paper", "--model", "identified:foo"], 2, "unknown model `identified:foo`"),
        (&["paper", "--model", "file:"], 2, "names no file"),
        (
            &["sim", "--controller", "3", "--task", "1", "--model", "file:/nonexistent/m.json"],
            1,
            "cannot read model /nonexistent/m.json",
        ),
    ];
    for (args, want, msg) in cases {
        let (code, out, err) = taskspace_sim(args);
        assert_eq!(code, *want, "{args:?}: exit code {code}, stderr {err}");
        assert!(out.is_empty(), "{args:?}: nothing on stdout: {out}");
        assert_eq!(err.lines().count(), 1, "{args:?}: one line: {err}");
        assert!(err.starts_with("error: ") && err.contains(msg), "{args:?}: {err}");
        assert!(!err.contains("panicked"));
    }
}

/// The committed identification carries the built-in configuration's current key, so that
/// `cargo xtask paper` on a fresh clone uses `results/identified/` instead of identifying
/// again and rewriting it (a configuration change that leaves the parameters as they are
/// still changes the key).
#[test]
fn the_committed_identification_carries_the_current_key() {
    let cfg = SimConfig::builtin();
    let a = Arm::builtin(&cfg).unwrap();
    let key = cache::key(&cfg, &a, &Protocol::standard(DEFAULT_SEED));
    let results = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../results");
    for e in Estimator::ALL {
        let stale = format!("{} is not key {key}: run `cargo xtask identify`", e.name());
        assert!(cache::cached::<N>(&results, e, &key).is_some(), "{stale}");
    }
}
