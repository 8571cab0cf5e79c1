//! The controller's model and the plant's payload.
//!
//! The simulation separates the true plant from the model the controllers use (SPEC
//! section 8). Choices (`--model`):
//! - `true`: the plant's own rigid-body model (the ideal case);
//! - `perturbed:F[:SEED]`: every link's mass and rotational inertia about its centre of mass
//!   scaled by independent factors drawn uniformly from `[1 - F, 1 + F]`, and its centre of
//!   mass shifted by up to `F` times its radius of gyration per axis (seeded stream
//!   [`Stream::Model`] of `SEED`, default [`DEFAULT_MODEL_SEED`]; the model is the same
//!   for every noise seed of an experiment, so runs differ only in their noise);
//! - `identified` (the default of the experiments: the virtual-parameter model, as on the
//!   real arm), `identified:ESTIMATOR` or just `ESTIMATOR` with `ESTIMATOR` one of
//!   `virtual`, `ols`, `log_cholesky`: the model identified on the emulated arm
//!   ([`crate::identify`]), read from `<out>/identified/ESTIMATOR.json` or, when that is
//!   missing or from another version of the identification, identified first (a few
//!   seconds) and written there;
//! - `file:PATH`: a model file in the JSON model format (kinematics and limits must be those
//!   of the built-in arm; inertias the strict loader refuses are accepted with a warning, see
//!   [`crate::identify::files`]).
//!
//! The last two are *resolved* before the runs ([`crate::identify::resolve_model`]) into
//! [`ModelChoice::Given`], which holds the model itself (leaked once per process, so that
//! the choice stays `Copy` inside every run spec); [`ModelChoice::build`] refuses an
//! unresolved choice.
//!
//! Physical consistency: `m' = a m > 0` for `F < 1`; `I_c' = b I_c` with `b > 0` keeps the COM
//! inertia positive semidefinite and its principal moments inside the triangle
//! inequalities (both are invariant under positive scaling); the spatial inertia about the
//! joint origin is then rebuilt from `(m', c', I_c')` by the parallel-axis theorem, so it is
//! the inertia of a real body.
//!
//! A payload (`--payload KG`) is a point mass at the end-effector origin, merged into the
//! plant's last body only: the controller does not know about it, as with the cup of water
//! of the original experiment.
use crate::config::N;
use crate::identify::Estimator;
use crate::noise::{Rng, Stream};
use rbd_dynamics::Model;
use spatial_algebra::{Inertia, Mat3, Vec3};
use std::path::{Path, PathBuf};

/// Model seed used when `perturbed:F` names none.
pub const DEFAULT_MODEL_SEED: u64 = 1;

/// Which model the controllers get.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum ModelChoice {
    /// The plant's own model.
    True,
    /// Seeded perturbation of every link by up to `fraction`.
    Perturbed {
        /// Relative amplitude `F` in `[0, 1)`.
        fraction: f64,
        /// Seed of the perturbation factors.
        seed: u64,
    },
    /// An identified model, not yet resolved.
    Identified(Estimator),
    /// A model file, not yet resolved.
    File(&'static Path),
    /// A resolved model.
    Given(&'static GivenModel),
    /// A resolved model perturbed as [`ModelChoice::Perturbed`] perturbs the true one
    /// (the model-error axis of `crate::sweep`); `fraction = 0` is the model itself.
    PerturbedGiven {
        /// The model to perturb.
        base: &'static GivenModel,
        /// Relative amplitude `F` in `[0, 1)`.
        fraction: f64,
        /// Seed of the perturbation factors.
        seed: u64,
    },
}

/// A model held by value, with the label the tables show.
#[derive(Clone, Debug, PartialEq)]
pub struct GivenModel {
    /// Label (e.g. `identified:virtual`).
    pub label: String,
    /// The model.
    pub model: Model<f64, N>,
}

/// The accepted spellings (for error messages).
const SYNTAX: &str = "`true`, `perturbed:FRACTION[:SEED]`, `identified[:ESTIMATOR]`, \
                      `virtual`, `ols`, `log_cholesky` or `file:PATH`";

impl ModelChoice {
    /// Parses the `--model` syntax of the module docs.
    pub fn parse(s: &str) -> Result<Self, String> {
        if s == "true" {
            return Ok(ModelChoice::True);
        }
        if s == "identified" {
            return Ok(ModelChoice::Identified(Estimator::Virtual));
        }
        if let Some(e) = Estimator::parse(s.strip_prefix("identified:").unwrap_or(s)) {
            return Ok(ModelChoice::Identified(e));
        }
        if let Some(path) = s.strip_prefix("file:") {
            if path.is_empty() {
                return Err("model `file:` names no file".into());
            }
            return Ok(ModelChoice::File(Box::leak(PathBuf::from(path).into_boxed_path())));
        }
        let Some(rest) = s.strip_prefix("perturbed:") else {
            return Err(format!("unknown model `{s}` (expected {SYNTAX})"));
        };
        let mut parts = rest.split(':');
        let f = parts.next().unwrap_or("");
        let fraction: f64 =
            f.parse().map_err(|_| format!("model perturbation `{f}` is not a number"))?;
        if !(0.0..1.0).contains(&fraction) {
            return Err(format!("model perturbation {fraction} must lie in [0, 1)"));
        }
        let seed = match parts.next() {
            Some(x) => {
                x.parse().map_err(|_| format!("model seed `{x}` is not an unsigned integer"))?
            }
            None => DEFAULT_MODEL_SEED,
        };
        if parts.next().is_some() {
            return Err(format!("model `{s}` has too many `:` fields"));
        }
        Ok(ModelChoice::Perturbed { fraction, seed })
    }

    /// The controller's model for a plant model `truth`; an unresolved choice is an error.
    pub fn build(&self, truth: &Model<f64, N>) -> Result<Model<f64, N>, String> {
        match *self {
            ModelChoice::True => Ok(*truth),
            ModelChoice::Perturbed { fraction, seed } => Ok(perturb(truth, fraction, seed)),
            ModelChoice::Given(g) => Ok(g.model),
            ModelChoice::PerturbedGiven { base, fraction: 0.0, .. } => Ok(base.model),
            ModelChoice::PerturbedGiven { base, fraction, seed } => {
                Ok(perturb(&base.model, fraction, seed))
            }
            ModelChoice::Identified(_) | ModelChoice::File(_) => Err(format!(
                "model `{}` was not resolved (identify::resolve_model) before the run",
                self.label()
            )),
        }
    }

    /// A short label (`true`, `perturbed:0.2:1`, `identified:virtual`, `file:PATH`).
    pub fn label(&self) -> String {
        match self {
            ModelChoice::True => "true".into(),
            ModelChoice::Perturbed { fraction, seed } => format!("perturbed:{fraction}:{seed}"),
            ModelChoice::Identified(e) => format!("identified:{}", e.name()),
            ModelChoice::File(p) => format!("file:{}", p.display()),
            ModelChoice::Given(g) => g.label.clone(),
            ModelChoice::PerturbedGiven { base, fraction, seed } => {
                format!("{}+perturbed:{fraction}:{seed}", base.label)
            }
        }
    }
}

/// Scales each link's mass and COM inertia by seeded factors in `[1 - f, 1 + f]` and shifts
/// its COM by up to `f` radii of gyration per axis (see the module docs).
pub fn perturb<const N: usize>(truth: &Model<f64, N>, f: f64, seed: u64) -> Model<f64, N> {
    let mut rng = Rng::stream(seed, Stream::Model);
    let mut inertias = truth.inertias;
    for body in inertias.iter_mut() {
        let a = rng.uniform_in(1.0 - f, 1.0 + f);
        let b = rng.uniform_in(1.0 - f, 1.0 + f);
        let shift = [rng.uniform_in(-f, f), rng.uniform_in(-f, f), rng.uniform_in(-f, f)];
        let Some(c) = body.com() else { continue };
        let I_c = body.inertia_about_com();
        let r_g = (I_c.trace() / (2.0 * body.m)).max(0.0).sqrt();
        let c2 = c + Vec3::new(shift[0], shift[1], shift[2]) * r_g;
        *body = Inertia::from_com(body.m * a, c2, I_c * b);
    }
    truth.with_inertias(inertias)
}

/// The plant model with a point mass `kg` at the end-effector origin.
pub fn with_payload<const N: usize>(truth: &Model<f64, N>, kg: f64) -> Model<f64, N> {
    let mut inertias = truth.inertias;
    if kg > 0.0 {
        if let Some(body) = inertias.get_mut(truth.ee_parent) {
            *body += Inertia::from_com(kg, truth.ee_placement.trans, Mat3::zeros());
        }
    }
    truth.with_inertias(inertias)
}
