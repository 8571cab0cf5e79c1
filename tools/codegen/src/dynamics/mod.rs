//! Robot-specialised code generation: `cargo xtask codegen-model --dynamics` writes, for one
//! robot, `no_std` Rust generic over `T: Real` computing what a tick and the emulator need
//! (kinematics, Jacobian, `Jdot qd`, RNEA, `C + g`, `g`, CRBA, ABA), with the robot's
//! numbers folded in (see [`sym`] for what folding does, [`emit`] for how temporaries are
//! named and pruned). One file per algorithm family; [`bodies`] composes them per function
//! and [`module`] writes the file.
//!
//! The algorithms are the generic ones of `rbd-dynamics` run over symbolic scalars, so the
//! generated code computes the same quantities in the same order, minus the operations on
//! known zeros and ones; `rbd-dynamics`' tests check generated against generic to 1e-12
//! relative.
mod aba;
mod bodies;
mod crba;
mod emit;
mod joint;
mod kinematics;
mod module;
mod rnea;
mod spatial;
mod sym;

use joint::GenRobot;
use module::{module, Header};
use rbd_dynamics::io::{DynDescription, LoadError, RobotDescription};

/// A built-in robot as a description.
pub(crate) fn builtin(name: &str) -> Result<DynDescription, LoadError> {
    let b = rbd_dynamics::robots::by_name(name)
        .ok_or_else(|| LoadError::NotFound { path: format!("built-in robot `{name}`") })?;
    let d = RobotDescription {
        name: b.name.to_string(),
        joint_names: b.joint_names.iter().map(|s| s.to_string()).collect(),
        ee_name: b.ee_name.to_string(),
        spec: *b.spec,
    };
    Ok(d.to_dyn())
}

/// The specialised module of a description with `N` joints (see the module docs).
fn dynamics_fixed<const N: usize>(
    desc: &DynDescription,
    header: &Header<'_>,
) -> Result<String, LoadError> {
    let fixed = desc.to_fixed::<N>()?;
    let model = rbd_dynamics::Model::<f64, N>::new(&fixed.spec).map_err(LoadError::Invalid)?;
    let robot = GenRobot::from_model(&model, &fixed.joint_names);
    Ok(module(&robot, header))
}

/// `UPPER_SNAKE` to `UpperCamel`.
fn type_name(const_name: &str) -> String {
    const_name
        .split('_')
        .filter(|w| !w.is_empty())
        .map(|w| {
            let mut cs = w.chars();
            cs.next().map_or(String::new(), |c| {
                c.to_ascii_uppercase().to_string() + &cs.as_str().to_ascii_lowercase()
            })
        })
        .collect()
}

/// The generated module of `desc` (`cargo xtask codegen-model --dynamics`).
pub(crate) fn dynamics_source(
    desc: &DynDescription,
    const_name: &str,
    source: &str,
    crate_path: &str,
    command: &str,
) -> Result<String, LoadError> {
    let ty = type_name(const_name);
    let header = Header {
        robot: &desc.name,
        ee: &desc.ee_name,
        source,
        command,
        type_name: &ty,
        crate_path,
    };
    match desc.joints.len() {
        1 => dynamics_fixed::<1>(desc, &header),
        2 => dynamics_fixed::<2>(desc, &header),
        3 => dynamics_fixed::<3>(desc, &header),
        4 => dynamics_fixed::<4>(desc, &header),
        5 => dynamics_fixed::<5>(desc, &header),
        6 => dynamics_fixed::<6>(desc, &header),
        7 => dynamics_fixed::<7>(desc, &header),
        8 => dynamics_fixed::<8>(desc, &header),
        9 => dynamics_fixed::<9>(desc, &header),
        found => Err(LoadError::DofMismatch { expected: 7, found }),
    }
}
