//! The arm of `--robot PATH [--ee FRAME]`: a URDF (the end-effector link is required) or a
//! JSON model of the fixtures' format, with 6 or 7 moving joints.
//!
//! In: the path and the frame name. Out: the checked, size-erased description (the caller
//! fixes `N` at the command-line edge). Refused with one message naming the problem: a file
//! that is missing or malformed, a joint type other than revolute, continuous, prismatic or
//! fixed (from `rbd_dynamics::io`), fewer than 6 or more than 7 moving joints between the
//! root and the end effector.
use rbd_dynamics::io::{file::load_dyn, DynDescription};
use std::path::Path;

/// Fewest moving joints an arm may have (a full 6-D task needs 6).
pub const MIN_DOF: usize = 6;
/// Most moving joints an arm may have (the controllers are built for up to 7).
pub const MAX_DOF: usize = 7;

/// Loads the arm of `--robot PATH --ee FRAME`; see the module docs.
pub fn load_robot(path: &Path, ee: Option<&str>) -> Result<DynDescription, String> {
    let desc = load_dyn(path, ee).map_err(|e| format!("--robot {}: {e}", path.display()))?;
    let n = desc.joints.len();
    if !(MIN_DOF..=MAX_DOF).contains(&n) {
        return Err(format!(
            "--robot {}: the chain to `{}` has {n} moving joints; --robot needs {MIN_DOF} or \
             {MAX_DOF}",
            path.display(),
            desc.ee_name
        ));
    }
    Ok(desc)
}

/// A file-name-safe tag of an arm (its robot name, else the file stem), for per-arm caches.
pub fn tag(desc: &DynDescription, path: &Path) -> String {
    let name = if desc.name.is_empty() {
        path.file_stem().and_then(|s| s.to_str()).unwrap_or("arm").to_string()
    } else {
        desc.name.clone()
    };
    name.chars()
        .map(|c| if c.is_ascii_alphanumeric() { c.to_ascii_lowercase() } else { '_' })
        .collect()
}
