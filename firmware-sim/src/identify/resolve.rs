//! Identified and file models for the experiments: the cache in `OUT/identified/` and the
//! resolution of a [`ModelChoice`] into the model itself.
use super::{evaluate, files, write, Estimator, Protocol, DEFAULT_SEED, TAG};
use crate::config::SimConfig;
use crate::experiment::arm;
use crate::models::{GivenModel, ModelChoice};
use inertial_ident::model_params;
use rbd_dynamics::robots::SARCOS_MASTER_ARM;
use std::path::Path;
use std::time::Instant;

/// The model file of `e` in `out` if it exists and comes from this version ([`TAG`]).
pub fn cached(out: &Path, e: Estimator) -> Option<files::Loaded> {
    let loaded = files::load(&e.path(out)).ok()?;
    loaded.desc.name.contains(TAG).then_some(loaded)
}

/// What the user should know about a loaded model the strict loader refused.
fn consistency_note(label: &str, loaded: &files::Loaded) -> Option<String> {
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

/// Resolves an identified or file model choice into [`ModelChoice::Given`] (others are
/// returned unchanged), identifying first if the files in `out` are missing (module docs).
/// Returns the choice and notes for the user.
pub fn resolve_model(
    choice: ModelChoice,
    out: &Path,
) -> Result<(ModelChoice, Vec<String>), String> {
    let mut notes = Vec::new();
    let (label, loaded) = match choice {
        ModelChoice::Identified(e) => {
            let loaded = match cached(out, e) {
                Some(l) => l,
                None => {
                    let started = Instant::now();
                    let cfg = SimConfig::for_arm(&SARCOS_MASTER_ARM);
                    let ident =
                        super::identify(&Protocol::standard(DEFAULT_SEED), &cfg, &arm(&cfg)?)?;
                    let files = write(&ident, None, out)?;
                    notes.push(format!(
                        "no identified models in {}: identified them ({:.1} s), wrote {}",
                        out.join("identified").display(),
                        started.elapsed().as_secs_f64(),
                        files
                            .iter()
                            .map(|f| f.display().to_string())
                            .collect::<Vec<_>>()
                            .join(", ")
                    ));
                    cached(out, e).ok_or_else(|| {
                        format!("{} unreadable after writing it", e.path(out).display())
                    })?
                }
            };
            notes.push(format!("model identified:{}: {}", e.name(), e.path(out).display()));
            (format!("identified:{}", e.name()), loaded)
        }
        ModelChoice::File(path) => (format!("file:{}", path.display()), files::load(path)?),
        other => return Ok((other, notes)),
    };
    notes.extend(consistency_note(&label, &loaded));
    let given = Box::leak(Box::new(GivenModel { label, model: loaded.model }));
    Ok((ModelChoice::Given(given), notes))
}
