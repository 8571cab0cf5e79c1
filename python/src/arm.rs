//! The size-erased robot: one `rbd-dynamics` model per precision, `N = 1..=7` joints chosen
//! when the description is loaded, and the `dispatch!` macro that gives each method its `N`.
//!
//! A loaded description has a run-time DOF; the algorithms are const-generic. [`AnyArm`]
//! holds an [`Arm<N>`] for the loaded `N`, and `dispatch!(arm, a => body)` expands `body`
//! once per `N` with `a: &mut Arm<N>`, so the binding keeps a single generic code path.
use crate::errors::LoadError;
use pyo3::PyErr;
use rbd_dynamics::io::DynDescription;
use rbd_dynamics::{Data, Model, ModelSpec};

/// Largest DOF the package dispatches to.
pub const MAX_DOF: usize = 7;

/// One robot with its workspaces, in `f64` and `f32`.
pub struct Arm<const N: usize> {
    /// The plain-`f64` description the models were built from.
    pub spec: ModelSpec<N>,
    /// The `f64` model.
    pub m64: Model<f64, N>,
    /// Its workspace.
    pub d64: Data<f64, N>,
    /// The `f32` model.
    pub m32: Model<f32, N>,
    /// Its workspace.
    pub d32: Data<f32, N>,
}

impl<const N: usize> Arm<N> {
    fn new(spec: ModelSpec<N>) -> Result<Box<Self>, PyErr> {
        let bad = |e| LoadError::new_err(format!("model refused: {e:?}"));
        Ok(Box::new(Self {
            spec,
            m64: Model::new(&spec).map_err(bad)?,
            d64: Data::new(),
            m32: Model::new(&spec).map_err(bad)?,
            d32: Data::new(),
        }))
    }
}

/// An [`Arm`] of any supported size.
pub enum AnyArm {
    /// 1 joint.
    N1(Box<Arm<1>>),
    /// 2 joints.
    N2(Box<Arm<2>>),
    /// 3 joints.
    N3(Box<Arm<3>>),
    /// 4 joints.
    N4(Box<Arm<4>>),
    /// 5 joints.
    N5(Box<Arm<5>>),
    /// 6 joints.
    N6(Box<Arm<6>>),
    /// 7 joints.
    N7(Box<Arm<7>>),
}

/// Runs `$body` with `$a` bound to the `Arm<N>` inside `$arm` (any expression of type
/// `&AnyArm` or `&mut AnyArm`).
#[macro_export]
macro_rules! dispatch {
    ($arm:expr, $a:ident => $body:expr) => {
        match $arm {
            $crate::arm::AnyArm::N1($a) => $body,
            $crate::arm::AnyArm::N2($a) => $body,
            $crate::arm::AnyArm::N3($a) => $body,
            $crate::arm::AnyArm::N4($a) => $body,
            $crate::arm::AnyArm::N5($a) => $body,
            $crate::arm::AnyArm::N6($a) => $body,
            $crate::arm::AnyArm::N7($a) => $body,
        }
    };
}

impl AnyArm {
    /// The arm of a loaded description, if its DOF is supported.
    pub fn from_description(desc: &DynDescription) -> Result<Self, PyErr> {
        let load = |e: rbd_dynamics::io::LoadError| LoadError::new_err(e.to_string());
        Ok(match desc.joints.len() {
            1 => AnyArm::N1(Arm::new(desc.to_fixed::<1>().map_err(load)?.spec)?),
            2 => AnyArm::N2(Arm::new(desc.to_fixed::<2>().map_err(load)?.spec)?),
            3 => AnyArm::N3(Arm::new(desc.to_fixed::<3>().map_err(load)?.spec)?),
            4 => AnyArm::N4(Arm::new(desc.to_fixed::<4>().map_err(load)?.spec)?),
            5 => AnyArm::N5(Arm::new(desc.to_fixed::<5>().map_err(load)?.spec)?),
            6 => AnyArm::N6(Arm::new(desc.to_fixed::<6>().map_err(load)?.spec)?),
            7 => AnyArm::N7(Arm::new(desc.to_fixed::<7>().map_err(load)?.spec)?),
            n => {
                return Err(LoadError::new_err(format!(
                    "`{}` has {n} moving joints; the Python package supports 1 to {MAX_DOF}",
                    desc.name
                )))
            }
        })
    }

    /// The built-in 7-joint arm `spec`.
    pub fn from_spec7(spec: ModelSpec<7>) -> Result<Self, PyErr> {
        Ok(AnyArm::N7(Arm::new(spec)?))
    }

    /// Number of joints.
    pub fn dof(&self) -> usize {
        dispatch!(self, a => a.spec.joints.len())
    }
}
