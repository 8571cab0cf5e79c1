//! One entry point for a robot file of either format: a URDF (the end-effector link must be
//! named) or a JSON model (its end-effector frame is the file's; a name, if given, must match).
//!
//! In: a path and an optional end-effector frame name. Out: a size-erased, checked
//! [`DynDescription`] (fix its size with [`DynDescription::to_fixed`]). The format is taken from
//! the extension (`.urdf`, `.xml`, `.json`), else from the first non-blank character (`<` is
//! XML, `{` is JSON); moving joints off the base-to-end-effector chain of a URDF are locked at 0.
use super::{json, read_text, urdf, DynDescription, Format, LoadError};
use std::path::Path;
use std::string::ToString;

/// The format of a robot file, from its extension or, failing that, its first character.
fn format_of(path: &Path, text: &str) -> Option<Format> {
    let ext = path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase);
    match ext.as_deref() {
        Some("urdf" | "xml") => Some(Format::Urdf),
        Some("json") => Some(Format::Json),
        _ => match text.trim_start().chars().next() {
            Some('<') => Some(Format::Urdf),
            Some('{') => Some(Format::Json),
            _ => None,
        },
    }
}

/// Loads a URDF or JSON robot file; see the module docs.
pub fn load_dyn(path: &Path, ee: Option<&str>) -> Result<DynDescription, LoadError> {
    let text = read_text(path)?;
    match format_of(path, &text) {
        Some(Format::Urdf) => {
            let ee =
                ee.ok_or_else(|| LoadError::NoFrameGiven { path: path.display().to_string() })?;
            urdf::parse_dyn(&text, ee, &[])
        }
        Some(Format::Json) => {
            let desc = json::parse_dyn(&text)?;
            match ee {
                Some(name) if name != desc.ee_name => {
                    Err(LoadError::OtherFrame { requested: name.to_string(), found: desc.ee_name })
                }
                _ => Ok(desc),
            }
        }
        None => Err(LoadError::UnknownFormat { path: path.display().to_string() }),
    }
}
