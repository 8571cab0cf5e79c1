//! The controller's model: which one ([`ModelChoice`]) and its resolution, once per
//! experiment, into a plain value ([`ControllerModel`]) that every run spec holds.
//!
//! The simulation separates the true plant from the model the controllers use (SPEC
//! section 8). Choices:
//! - true: the plant's own rigid-body model (the ideal case);
//! - perturbed by `F` with a seed: [`crate::emulator::perturb::perturb`] of the plant's model;
//!   the same for every noise seed of an experiment, so runs differ only in their noise;
//! - identified by an estimator (the default of the experiments: the virtual-parameter
//!   model, as on the real arm): the model identified on the emulated arm
//!   ([`crate::experiments::identify`]), read from `<out>/identified/ESTIMATOR.json` when that
//!   file carries the key of the standard identification ([`DEFAULT_SEED`]) on the default
//!   emulator, else identified first (a few seconds) and written there
//!   ([`crate::experiments::identify::cache`]);
//! - a model file in the JSON model format (kinematics and limits must be those of the arm;
//!   inertias the strict loader refuses are accepted with a note, see
//!   [`crate::experiments::identify::files`]).
use crate::emulator::arm::Arm;
use crate::emulator::config::{SimConfig, BUILTIN_N};
use crate::emulator::perturb::perturb;
use crate::experiments::identify::{self, cache, evaluate, files, Estimator, Protocol};
use inertial_ident::model_params;
use rbd_dynamics::Model;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Seed of the identification the experiments use.
pub const DEFAULT_SEED: u64 = 1;

/// Which model the controllers get.
#[derive(Clone, Debug, PartialEq)]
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
    /// The model an estimator identified on the emulated arm.
    Identified(Estimator),
    /// A model file.
    File(PathBuf),
}

impl ModelChoice {
    /// A short label (`true`, `perturbed:0.2:1`, `identified:virtual`, `file:PATH`).
    pub fn label(&self) -> String {
        match self {
            ModelChoice::True => "true".into(),
            ModelChoice::Perturbed { fraction, seed } => format!("perturbed:{fraction}:{seed}"),
            ModelChoice::Identified(e) => format!("identified:{}", e.name()),
            ModelChoice::File(p) => format!("file:{}", p.display()),
        }
    }
}

/// A resolved model, with the label the tables show.
#[derive(Clone, Debug, PartialEq)]
pub struct ControllerModel<const N: usize> {
    /// Label ([`ModelChoice::label`]).
    pub label: String,
    /// The model.
    pub model: Model<f64, N>,
}

impl<const N: usize> ControllerModel<N> {
    /// The plant's own model of `arm`.
    pub fn truth(arm: &Arm<N>) -> Self {
        Self { label: ModelChoice::True.label(), model: arm.truth }
    }

    /// The plant's model of `arm` perturbed by `fraction` with `seed`.
    pub fn perturbed(arm: &Arm<N>, fraction: f64, seed: u64) -> Self {
        Self {
            label: ModelChoice::Perturbed { fraction, seed }.label(),
            model: perturb(&arm.truth, fraction, seed),
        }
    }
}

/// What the user should know about a loaded model the strict loader refused.
fn consistency_note<const N: usize>(label: &str, loaded: &files::Loaded<N>) -> Option<String> {
    let why = loaded.refused.as_ref()?;
    let links = evaluate::links(&model_params(&loaded.model));
    let triangle = links.iter().filter(|c| !c.consistent(1e-12)).count();
    Some(if links.iter().all(|c| c.semidefinite(1e-12)) {
        format!(
            "note: model {label}: {triangle} links break the triangle inequalities of their \
             principal moments (the virtual parametrisation does not enforce them), so the strict \
             loader refuses the file ({why}); masses and COM inertias are non-negative, so M(q) \
             stays positive definite"
        )
    } else {
        format!(
            "warning: model {label} is not physically consistent ({why}): M(q) may be \
             indefinite; a controller that finds it so reports MODEL_FAULT with the safe torque \
             and the servo loop stops the run"
        )
    })
}

/// What the identified models of an arm are identified on: the arm's default emulator (not
/// the `--noiseless` or `--no-friction` variant of a run) and the arm on it, with the arm
/// flags the report names (`None`: [`identify::plant::describe`]'s).
#[derive(Clone, Copy, Debug)]
pub struct IdentifiedOn<'a, const N: usize> {
    /// The default emulator of the arm.
    pub cfg: &'a SimConfig<N>,
    /// The arm on it.
    pub arm: &'a Arm<N>,
    /// `--robot PATH --ee FRAME` as the report should print them.
    pub robot_flags: Option<&'a str>,
}

/// The identified model of `e` from the cache in `out`, identifying first on `on` when the
/// cache does not hold it (module docs). `P = 11 N` ([`identify::identify`]).
fn identified<const N: usize, const P: usize>(
    e: Estimator,
    on: &IdentifiedOn<'_, N>,
    out: &Path,
    notes: &mut Vec<String>,
) -> Result<files::Loaded<N>, String> {
    let (cfg, arm) = (on.cfg, on.arm);
    let protocol = Protocol::standard(DEFAULT_SEED);
    let key = cache::key(cfg, arm, &protocol);
    if let Some(l) = cache::cached(out, e, &key) {
        return Ok(l);
    }
    let started = Instant::now();
    let mut ident = identify::identify::<N, P>(&protocol, cfg, arm)?;
    if let Some(flags) = on.robot_flags {
        ident.robot_flags = flags.to_string();
    }
    let written = identify::write(&ident, None, out)?;
    notes.push(format!(
        "no identified models with key {key} in {}: identified them ({:.1} s), wrote {}",
        out.join("identified").display(),
        started.elapsed().as_secs_f64(),
        written.iter().map(|f| f.display().to_string()).collect::<Vec<_>>().join(", ")
    ));
    cache::cached(out, e, &key)
        .ok_or_else(|| format!("{} unreadable after writing it", e.path(out).display()))
}

/// Resolves `choice` for runs on the built-in arm `arm` (identified models from the cache
/// in `out`, identified on the built-in arm's default emulator; see the module docs); returns
/// the model and notes for the user.
pub fn resolve(
    choice: &ModelChoice,
    arm: &Arm<BUILTIN_N>,
    out: &Path,
) -> Result<(ControllerModel<BUILTIN_N>, Vec<String>), String> {
    let cfg = SimConfig::builtin();
    let default_arm = Arm::builtin(&cfg)?;
    let on = IdentifiedOn { cfg: &cfg, arm: &default_arm, robot_flags: None };
    resolve_on::<BUILTIN_N, { 11 * BUILTIN_N }>(choice, arm, &on, out)
}

/// Resolves `choice` for runs on `arm`, any `N`-joint arm, identified models from the cache
/// in `out` or identified on `on` (`P = 11 N`).
pub fn resolve_on<const N: usize, const P: usize>(
    choice: &ModelChoice,
    arm: &Arm<N>,
    on: &IdentifiedOn<'_, N>,
    out: &Path,
) -> Result<(ControllerModel<N>, Vec<String>), String> {
    let mut notes = Vec::new();
    let label = choice.label();
    let loaded = match choice {
        ModelChoice::True => return Ok((ControllerModel::truth(arm), notes)),
        ModelChoice::Perturbed { fraction, seed } => {
            return Ok((ControllerModel::perturbed(arm, *fraction, *seed), notes))
        }
        ModelChoice::Identified(e) => {
            let loaded = identified::<N, P>(*e, on, out, &mut notes)?;
            notes.push(format!("model {label}: {}", e.path(out).display()));
            loaded
        }
        ModelChoice::File(path) => files::load(path)?,
    };
    notes.extend(consistency_note(&label, &loaded));
    Ok((ControllerModel { label, model: loaded.model }, notes))
}

/// Resolves `choice` for runs on an arm of one's own: the true or a perturbed model
/// (identification on such an arm is not available).
pub fn resolve_own<const N: usize>(
    choice: &ModelChoice,
    arm: &Arm<N>,
) -> Result<ControllerModel<N>, String> {
    match choice {
        ModelChoice::True => Ok(ControllerModel::truth(arm)),
        ModelChoice::Perturbed { fraction, seed } => {
            Ok(ControllerModel::perturbed(arm, *fraction, *seed))
        }
        other => Err(format!(
            "--model {}: an arm of one's own takes true or perturbed:F (identification on it \
             is not available)",
            other.label()
        )),
    }
}
