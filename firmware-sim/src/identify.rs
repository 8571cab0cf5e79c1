//! `taskspace-sim identify`: physically consistent identification of the arm's rigid-body
//! parameters on the emulated arm (SPEC sections 5 and 8), and the identified models that
//! the experiments' controllers use.
//!
//! Pipeline (deterministic: the same seed gives the same files, bit for bit):
//!
//! | step | what | module |
//! |---|---|---|
//! | protocol | trajectories, filter, weights and budgets, the nominal model | [`protocol`] |
//! | nominal | the "CAD" model: the built-in arm with every link's mass, COM inertia and viscous friction scaled by seeded factors in `[0.7, 1.3]` and its COM moved by up to 0.3 radii of gyration per axis ([`nominal_model`]); the prior of every estimator and the model of the excitation controller | [`crate::models::perturb`] |
//! | excitation | a training, a validation and a held-out test trajectory (different Fourier coefficients, periods 10 s, 7 s and 7 s) run on the emulated arm (ABA plant, 60 Hz torque loops, Coulomb/Stribeck friction, encoder noise and quantisation, noisy load cells) under PD + nominal feedforward | [`excitation`] |
//! | samples | encoder `q` and load-cell torque filtered by a zero-phase 2nd-order Butterworth (8 Hz), `qd`, `qdd` by central differences | [`samples`], [`filter`] |
//! | fits | streaming normal equations, OLS (ridge to the nominal), then the MAP prior (entropic divergence from the nominal, weight `sigma^2 / rho^2`, `rho` chosen on a validation trajectory) for virtual parameters (LM from the nominal and from the log-Cholesky solution, the better kept), log-Cholesky (LM) and gradient descent for comparison | [`estimate`] |
//! | files | `DIR/identified/{ols,virtual,log_cholesky}.json` in the fixtures' model format | [`files`] |
//! | report | held-out torque RMS per joint, per-link consistency, `min eig M(q)` over 10,000 random postures, optionally controllers 3, 4, 6-8 on every identified model; `DIR/identification.md` | [`evaluate`], [`report`], [`controllers`] |
//!
//! The experiments (`paper`, `sim`, `compliance`) use these models through
//! `--model identified|ols|log_cholesky|file:PATH` ([`resolve_model`], [`resolve`]): the files in
//! `DIR/identified/` are used when present and written by this version of the
//! identification (the robot name in the file carries [`TAG`] and the seed); otherwise the
//! identification runs in-process first with [`DEFAULT_SEED`] on the default emulator
//! (about a second in release) and writes them. So a fresh clone needs no manual step,
//! and `cargo xtask identify --seed S` chooses which identification the experiments use.
pub mod controllers;
pub mod estimate;
pub mod evaluate;
pub mod excitation;
pub mod files;
pub mod filter;
pub mod protocol;
pub mod report;
pub mod resolve;
pub mod run;
pub mod samples;

pub use protocol::{nominal_model, DataSource, Protocol};
pub use resolve::{cached, resolve_model};
pub use run::{identify, identify_recorded, record, Recordings};

use crate::config::N;
use inertial_ident::{ChainParams, LinkConsistency, MassMatrixCheck};
use rbd_dynamics::io::RobotDescription;
use rbd_dynamics::Model;
use std::path::{Path, PathBuf};

/// Marks files written by this version of the identification (part of the robot name).
pub const TAG: &str = "taskspace-sim identify v2";

/// Seed of the in-process identification of the experiments.
pub const DEFAULT_SEED: u64 = 1;

/// Which identified model.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Estimator {
    /// Regularised ordinary least squares.
    Ols,
    /// Virtual parameters (SPEC section 5), Levenberg-Marquardt.
    Virtual,
    /// Log-Cholesky parametrisation, Levenberg-Marquardt.
    LogCholesky,
}

impl Estimator {
    /// In file order.
    pub const ALL: [Estimator; 3] = [Estimator::Ols, Estimator::Virtual, Estimator::LogCholesky];

    /// `ols`, `virtual`, `log_cholesky` (also the file stem).
    pub fn name(self) -> &'static str {
        match self {
            Estimator::Ols => "ols",
            Estimator::Virtual => "virtual",
            Estimator::LogCholesky => "log_cholesky",
        }
    }

    /// The estimator called `s`.
    pub fn parse(s: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|e| e.name() == s)
    }

    /// The model file in `out` (`out/identified/NAME.json`).
    pub fn path(self, out: &Path) -> PathBuf {
        out.join("identified").join(format!("{}.json", self.name()))
    }
}

/// One identified model: the file's description and the controller's model.
#[derive(Clone, Debug, PartialEq)]
pub struct IdentifiedModel {
    /// Which estimator.
    pub estimator: Estimator,
    /// What is written to the file.
    pub desc: RobotDescription<N>,
    /// The model built from it.
    pub model: Model<f64, N>,
}

/// The figures of one model.
#[derive(Clone, Debug, PartialEq)]
pub struct Evaluated {
    /// Row label.
    pub name: String,
    /// Parameters.
    pub theta: ChainParams<N>,
    /// Held-out prediction.
    pub held_out: evaluate::HeldOut,
    /// Per-link consistency.
    pub links: [LinkConsistency; N],
    /// `M(q)` over the random postures.
    pub mass: MassMatrixCheck,
}

/// What a recording looked like.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RecordSummary {
    /// Samples used.
    pub samples: usize,
    /// Seconds of Fourier trajectory.
    pub seconds: f64,
    /// Largest tracking error (rad).
    pub peak_tracking_error: f64,
    /// Ticks with a clipped command.
    pub saturated_ticks: usize,
    /// Ticks in an end stop.
    pub stop_ticks: usize,
}

/// The result of [`identify`].
#[derive(Clone, Debug, PartialEq)]
pub struct Identification {
    /// The protocol.
    pub protocol: Protocol,
    /// The torque the regression used.
    pub torque: samples::TorqueSource,
    /// What the emulator's sensors and friction were (for the report).
    pub emulator: String,
    /// Training record.
    pub train: RecordSummary,
    /// Test record.
    pub test: RecordSummary,
    /// Validation samples (they select the prior's width).
    pub validation_samples: usize,
    /// Training samples refused as non-finite.
    pub refused: usize,
    /// The estimators' raw results.
    pub estimates: estimate::Estimates,
    /// The identified models, in [`Estimator::ALL`] order.
    pub models: Vec<IdentifiedModel>,
    /// Rows of the report: true, nominal, OLS, virtual, log-Cholesky, virtual from the
    /// nominal, gradient descent.
    pub rows: Vec<Evaluated>,
    /// Wall-clock seconds per phase (printed, not written to the report).
    pub timings: Vec<(&'static str, f64)>,
}

impl Identification {
    /// The identified model of `e`.
    pub fn model(&self, e: Estimator) -> Option<&IdentifiedModel> {
        self.models.iter().find(|m| m.estimator == e)
    }

    /// The report row called `name`.
    pub fn row(&self, name: &str) -> Option<&Evaluated> {
        self.rows.iter().find(|r| r.name == name)
    }
}

/// Creates `dir` (and `dir/identified`), so that a bad `--out` fails before any work.
pub fn prepare_out(out: &Path) -> Result<(), String> {
    let dir = out.join("identified");
    std::fs::create_dir_all(&dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))
}

/// Writes the model files and `identification.md` to `out`; returns the paths.
pub fn write(
    ident: &Identification,
    comparison: Option<&controllers::Comparison>,
    out: &Path,
) -> Result<Vec<PathBuf>, String> {
    prepare_out(out)?;
    let mut written = Vec::new();
    for m in &ident.models {
        let path = m.estimator.path(out);
        files::save(&path, &m.desc)?;
        written.push(path);
    }
    let md = out.join("identification.md");
    std::fs::write(&md, report::markdown(ident, comparison))
        .map_err(|e| format!("cannot write {}: {e}", md.display()))?;
    written.push(md);
    Ok(written)
}
