//! What an identification produced ([`Identification`]): the identified models, their
//! figures and the records they came from; and which estimator is which ([`Estimator`]).
use super::estimate::Estimates;
use super::evaluate::HeldOut;
use super::protocol::Protocol;
use super::samples::TorqueSource;
use inertial_ident::{ChainParams, LinkConsistency, MassMatrixCheck};
use rbd_dynamics::io::RobotDescription;
use rbd_dynamics::Model;
use std::path::{Path, PathBuf};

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
pub struct IdentifiedModel<const N: usize> {
    /// Which estimator.
    pub estimator: Estimator,
    /// What is written to the file.
    pub desc: RobotDescription<N>,
    /// The model built from it.
    pub model: Model<f64, N>,
}

/// The figures of one model.
#[derive(Clone, Debug, PartialEq)]
pub struct Evaluated<const N: usize> {
    /// Row label.
    pub name: String,
    /// Parameters.
    pub theta: ChainParams<N>,
    /// Held-out prediction.
    pub held_out: HeldOut<N>,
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

/// The result of [`super::run::identify`].
#[derive(Clone, Debug, PartialEq)]
pub struct Identification<const N: usize> {
    /// The protocol.
    pub protocol: Protocol,
    /// The torque the regression used.
    pub torque: TorqueSource,
    /// The plant: which arm on which drives, and the emulator's figures (for the report).
    pub plant: String,
    /// The arm's flags of the command that reproduces the run (empty: the built-in arm).
    pub robot_flags: String,
    /// The arm's joint names (the report's columns and rows).
    pub joint_names: Vec<String>,
    /// Training record.
    pub train: RecordSummary,
    /// Test record.
    pub test: RecordSummary,
    /// Validation samples (they select the prior's width).
    pub validation_samples: usize,
    /// Training samples refused as non-finite.
    pub refused: usize,
    /// The estimators' raw results.
    pub estimates: Estimates<N>,
    /// The identified models, in [`Estimator::ALL`] order.
    pub models: Vec<IdentifiedModel<N>>,
    /// Rows of the report: true, nominal, OLS, virtual, log-Cholesky, virtual from the
    /// nominal, gradient descent.
    pub rows: Vec<Evaluated<N>>,
    /// Wall-clock seconds per phase (printed, not written to the report).
    pub timings: Vec<(&'static str, f64)>,
}

impl<const N: usize> Identification<N> {
    /// The identified model of `e`.
    pub fn model(&self, e: Estimator) -> Option<&IdentifiedModel<N>> {
        self.models.iter().find(|m| m.estimator == e)
    }

    /// The report row called `name`.
    pub fn row(&self, name: &str) -> Option<&Evaluated<N>> {
        self.rows.iter().find(|r| r.name == name)
    }
}
