//! The identification's output files: the identified models and `identification.md`.
use super::controllers::Comparison;
use super::files;
use super::outcome::Identification;
use super::report;
use std::path::{Path, PathBuf};

/// Creates `dir` (and `dir/identified`), so that a bad `--out` fails before any work.
pub fn prepare_out(out: &Path) -> Result<(), String> {
    let dir = out.join("identified");
    std::fs::create_dir_all(&dir).map_err(|e| format!("cannot create {}: {e}", dir.display()))
}

/// Writes the model files and `identification.md` to `out`; returns the paths.
pub fn write<const N: usize>(
    ident: &Identification<N>,
    comparison: Option<&Comparison<N>>,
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
