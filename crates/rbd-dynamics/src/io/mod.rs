//! Host-side robot description I/O (feature `std`): JSON and URDF loaders, a JSON writer and
//! the fixtures' quantities for a robot file (the code generators are `taskspace-codegen`).
//!
//! Every loader returns a [`RobotDescription<N>`]: the plain-`f64` [`ModelSpec<N>`] the
//! algorithms are built from, plus the names a human needs (robot, joints, end-effector
//! frame). Loading goes through a size-erased [`DynDescription`] (the DOF of a file is known
//! only when it is read), then [`DynDescription::to_fixed`] checks it against the const `N`.
//!
//! Everything a loader returns has passed [`DynDescription::check`], which is [`Model::new`](crate::Model::new)'s
//! check (the error's joint index mapped to the joint's name) plus a positive mass per moving
//! body, so a [`Model`](crate::Model) built from it is always `Ok`. Loaders refuse, with a [`LoadError`]
//! naming the joint or body at fault:
//! - non-finite numbers (`NaN`, `inf`, literals out of `f64` range);
//! - a moving body of zero or negative total mass (a massless distal body makes `M(q)`
//!   singular and ABA divide by zero), or a URDF link of negative mass (massless links, such
//!   as tool frames, are fine when merged into a body that has mass);
//! - inertias that are not physically consistent (about the centre of mass: not symmetric, not
//!   positive semidefinite, or principal moments violating the triangle inequalities);
//! - joint types other than revolute, continuous, prismatic and fixed;
//! - a DOF different from `N`;
//! - files beyond the limits of [`limits`] (size, URDF nesting depth, value sizes, link and
//!   joint counts, document type declarations), before any parser sees them.
//!
//! Conventions (those of the fixtures and of Pinocchio): SI units, row-major matrices,
//! `placement` = `X_parent_joint` at `q = 0` (`p_parent = R p_joint + xyz`), URDF `rpy` =
//! `Rz(yaw) Ry(pitch) Rx(roll)`. Missing limits become [`UNLIMITED`].

pub mod evaluate;
pub mod file;
pub mod json;
pub mod limits;
mod prepass;
pub mod urdf;

use crate::model::{check_frame_spec, check_joint_spec, JointSpec, ModelError, ModelSpec};
use core::fmt;
use std::path::Path;
use std::string::{String, ToString};
use std::vec::Vec;

/// Stand-in for "no limit" (position, velocity or torque), since a [`ModelSpec`] holds only
/// finite numbers: `1e9` is far beyond any physical arm and still finite, and exact, in `f32`.
pub const UNLIMITED: f64 = 1.0e9;

/// Gravity used when a format carries none (URDF): `[0, 0, -9.81]` m/s^2, world `z` up.
pub const GRAVITY: [f64; 3] = [0.0, 0.0, -9.81];

/// A loaded robot: the model and the names that go with it.
#[derive(Clone, Debug, PartialEq)]
pub struct RobotDescription<const N: usize> {
    /// Robot name (URDF `<robot name>`, JSON `meta.robot`).
    pub name: String,
    /// Names of the `N` moving joints, base first (index = joint index of `spec`).
    pub joint_names: Vec<String>,
    /// Name of the end-effector frame.
    pub ee_name: String,
    /// The model.
    pub spec: ModelSpec<N>,
}

/// A robot description whose DOF is known only at run time (what a file holds).
#[derive(Clone, Debug, PartialEq)]
pub struct DynDescription {
    /// Robot name.
    pub name: String,
    /// Joint names, base first; same length as `joints`.
    pub joint_names: Vec<String>,
    /// Name of the end-effector frame.
    pub ee_name: String,
    /// The moving joints, parents first.
    pub joints: Vec<JointSpec>,
    /// Gravity in the world frame (m/s^2).
    pub gravity: [f64; 3],
    /// Joint the end-effector frame is fixed to.
    pub ee_parent: usize,
    /// End-effector origin in that joint's frame.
    pub ee_xyz: [f64; 3],
    /// End-effector rotation in that joint's frame, row-major.
    pub ee_rot: [[f64; 3]; 3],
}

/// The file format a [`LoadError::Parse`] or [`LoadError::Truncated`] refers to.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// The JSON model format of the fixtures.
    Json,
    /// URDF (XML).
    Urdf,
}

/// Why a robot description could not be loaded or saved.
#[derive(Clone, Debug, PartialEq)]
pub enum LoadError {
    /// The file does not exist.
    NotFound {
        /// The path as given.
        path: String,
    },
    /// The file exists but could not be read or written.
    Io {
        /// The path as given.
        path: String,
        /// The operating system's message.
        message: String,
    },
    /// The text ended before the document did.
    Truncated {
        /// Format being read.
        format: Format,
        /// 1-based line where the text ended (0 if unknown).
        line: usize,
        /// 1-based column (0 if unknown).
        column: usize,
    },
    /// Syntax or schema error.
    Parse {
        /// Format being read.
        format: Format,
        /// 1-based line (0 if the parser did not say).
        line: usize,
        /// 1-based column (0 if the parser did not say).
        column: usize,
        /// The parser's message.
        message: String,
    },
    /// A number is NaN or infinite (or out of `f64` range).
    NonFinite {
        /// Where: a joint/body/frame name, or `line L column C`.
        location: String,
    },
    /// The requested end-effector frame (a URDF link) does not exist.
    MissingFrame {
        /// The requested name.
        name: String,
    },
    /// A URDF was given without naming its end-effector frame.
    NoFrameGiven {
        /// The path as given.
        path: String,
    },
    /// A file that is neither a URDF nor a JSON model.
    UnknownFormat {
        /// The path as given.
        path: String,
    },
    /// A JSON model's end-effector frame is not the one requested.
    OtherFrame {
        /// The requested name.
        requested: String,
        /// The frame the file describes.
        found: String,
    },
    /// The end-effector frame's parent is not one of the joints.
    BadEndEffector {
        /// Frame name.
        name: String,
        /// The parent index given.
        parent: i64,
    },
    /// A joint references a link that does not exist.
    UnknownLink {
        /// Joint name.
        joint: String,
        /// The missing link.
        link: String,
    },
    /// The links and joints do not form a tree (several roots, a link with two parents, a
    /// cycle, duplicate names).
    NotATree {
        /// What is wrong.
        reason: String,
    },
    /// A joint's parent index is not an earlier joint.
    BadParent {
        /// Joint name.
        joint: String,
        /// The parent index given.
        parent: i64,
    },
    /// A joint type that is unknown or not supported (only revolute, continuous, prismatic,
    /// fixed).
    JointType {
        /// Joint name.
        joint: String,
        /// The type as written.
        kind: String,
    },
    /// A joint to lock is missing or lies on the base-to-end-effector chain.
    BadLockedJoint {
        /// Joint name.
        joint: String,
        /// Why it cannot be locked.
        reason: &'static str,
    },
    /// The number of moving joints differs from the model size `N`.
    DofMismatch {
        /// `N`.
        expected: usize,
        /// Moving joints in the description.
        found: usize,
    },
    /// A joint axis of zero length.
    ZeroAxis {
        /// Joint name.
        joint: String,
    },
    /// A rotation that is not orthonormal with determinant 1.
    BadRotation {
        /// Joint or frame name.
        frame: String,
    },
    /// Zero or negative mass.
    BadMass {
        /// Body (joint) or link name.
        body: String,
        /// The mass (kg).
        mass: f64,
    },
    /// The inertia is not physically consistent: about the centre of mass not symmetric, not
    /// positive semidefinite, or violating the triangle inequalities.
    NonPhysicalInertia {
        /// Body or link name.
        body: String,
    },
    /// Lower position limit above the upper one, or a negative velocity/torque limit or
    /// damping.
    BadLimits {
        /// Joint name.
        joint: String,
    },
    /// Refused by [`Model::new`](crate::Model::new) for a reason not covered above.
    Invalid(ModelError),
    /// The file is larger than [`limits::MAX_FILE_BYTES`] (it is not read further).
    TooLarge {
        /// The path as given.
        path: String,
        /// The largest size accepted (bytes).
        max: usize,
    },
    /// The text exceeds one of the loaders' [`limits`], checked before it is parsed.
    Refused {
        /// Format being read.
        format: Format,
        /// 1-based line where the limit is exceeded (0: the whole file).
        line: usize,
        /// 1-based column (0: the whole file).
        column: usize,
        /// Which limit.
        limit: limits::Limit,
    },
}

impl fmt::Display for Format {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Format::Json => "JSON",
            Format::Urdf => "URDF",
        })
    }
}

/// ` at line L, column C`, or nothing when the position is unknown.
struct At(usize, usize);

impl fmt::Display for At {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.0 > 0 {
            write!(f, " at line {}, column {}", self.0, self.1)?;
        }
        Ok(())
    }
}

impl fmt::Display for LoadError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        use LoadError::*;
        match self {
            NotFound { path } => write!(f, "file not found: {path}"),
            Io { path, message } => write!(f, "cannot access {path}: {message}"),
            Truncated { format, line, column } => {
                write!(f, "{format} text ends early{} (truncated file?)", At(*line, *column))
            }
            Parse { format, line, column, message } => {
                write!(f, "{format} parse error{}: {message}", At(*line, *column))
            }
            NonFinite { location } => {
                write!(f, "non-finite number (NaN or infinite) in {location}")
            }
            MissingFrame { name } => write!(f, "end-effector frame `{name}` not found"),
            NoFrameGiven { path } => {
                write!(f, "{path} is a URDF: name its end-effector link with `--ee FRAME`")
            }
            UnknownFormat { path } => write!(
                f,
                "{path} is neither a URDF (XML) nor a JSON model (name it .urdf or .json)"
            ),
            OtherFrame { requested, found } => write!(
                f,
                "end-effector frame `{requested}` requested, but the model's frame is `{found}`"
            ),
            BadEndEffector { name, parent } => {
                write!(f, "end-effector frame `{name}`: parent joint {parent} does not exist")
            }
            UnknownLink { joint, link } => {
                write!(f, "joint `{joint}` refers to link `{link}`, which does not exist")
            }
            NotATree { reason } => write!(f, "links and joints do not form a tree: {reason}"),
            BadParent { joint, parent } => {
                write!(f, "joint `{joint}`: parent {parent} is not an earlier joint (or -1)")
            }
            JointType { joint, kind } => write!(
                f,
                "joint `{joint}` has type `{kind}`: only revolute, continuous, prismatic and \
                 fixed joints are supported"
            ),
            BadLockedJoint { joint, reason } => write!(f, "cannot lock joint `{joint}`: {reason}"),
            DofMismatch { expected, found } => write!(
                f,
                "the description has {found} moving joints, the model type expects {expected}"
            ),
            ZeroAxis { joint } => write!(f, "joint `{joint}` has a zero-length axis"),
            BadRotation { frame } => {
                write!(f, "rotation of `{frame}` is not orthonormal with determinant 1")
            }
            BadMass { body, mass } => {
                write!(f, "body `{body}` has mass {mass} kg (moving bodies need > 0, links >= 0)")
            }
            NonPhysicalInertia { body } => write!(
                f,
                "body `{body}`: inertia not physically consistent (not symmetric, not positive \
                 semidefinite, or principal moments violating the triangle inequality)"
            ),
            BadLimits { joint } => write!(
                f,
                "joint `{joint}`: lower limit above upper, or negative velocity/effort limit \
                 or damping"
            ),
            Invalid(e) => write!(f, "model refused: {e:?}"),
            TooLarge { path, max } => {
                write!(f, "{path} is larger than {max} bytes (the loaders' limit)")
            }
            Refused { format, line, column, limit } => {
                write!(f, "{format} refused{}: {limit} (the loaders' limit)", At(*line, *column))
            }
        }
    }
}

impl std::error::Error for LoadError {}

/// Reads a whole robot file of at most [`limits::MAX_FILE_BYTES`], telling "not found" apart
/// from other failures.
pub(crate) fn read_text(path: &Path) -> Result<String, LoadError> {
    limits::read_at_most(path, limits::MAX_FILE_BYTES)
}

/// Writes a whole file.
pub(crate) fn write_text(path: &Path, text: &str) -> Result<(), LoadError> {
    std::fs::write(path, text)
        .map_err(|e| LoadError::Io { path: path.display().to_string(), message: e.to_string() })
}

/// URDF's `rpy` rotation `R = Rz(yaw) Ry(pitch) Rx(roll)`, row-major.
pub fn rpy_to_rot(rpy: [f64; 3]) -> [[f64; 3]; 3] {
    let (sr, cr) = rpy[0].sin_cos();
    let (sp, cp) = rpy[1].sin_cos();
    let (sy, cy) = rpy[2].sin_cos();
    [
        [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
        [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
        [-sp, cp * sr, cp * cr],
    ]
}

impl DynDescription {
    /// Checks what [`Model::new`](crate::Model::new) checks, with the same code, and a positive mass per moving
    /// body; errors name the joint or frame.
    pub fn check(&self) -> Result<(), LoadError> {
        for (i, js) in self.joints.iter().enumerate() {
            check_joint_spec(i, js).map_err(|e| self.named(e))?;
            // The loader's one rule beyond the model's: a massless distal body makes `M(q)`
            // singular, and a file describing one is wrong.
            if js.mass <= 0.0 {
                return Err(LoadError::BadMass { body: self.name(i), mass: js.mass });
            }
        }
        let (n, ee) = (self.joints.len(), (&self.ee_xyz, &self.ee_rot));
        check_frame_spec(n, &self.gravity, self.ee_parent, ee.0, ee.1).map_err(|e| self.named(e))
    }

    /// Fixes the size to `N`, after [`DynDescription::check`].
    pub fn to_fixed<const N: usize>(&self) -> Result<RobotDescription<N>, LoadError> {
        let joints: [JointSpec; N] = self
            .joints
            .clone()
            .try_into()
            .map_err(|_| LoadError::DofMismatch { expected: N, found: self.joints.len() })?;
        if self.joint_names.len() != N {
            return Err(LoadError::DofMismatch { expected: N, found: self.joint_names.len() });
        }
        self.check()?;
        let spec = ModelSpec {
            joints,
            gravity: self.gravity,
            ee_parent: self.ee_parent,
            ee_xyz: self.ee_xyz,
            ee_rot: self.ee_rot,
        };
        Ok(RobotDescription {
            name: self.name.clone(),
            joint_names: self.joint_names.clone(),
            ee_name: self.ee_name.clone(),
            spec,
        })
    }

    /// The name of joint `i`, or of the end-effector frame for `i = N` (the index
    /// [`ModelError`] gives it).
    fn name(&self, i: usize) -> String {
        self.joint_names.get(i).cloned().unwrap_or_else(|| self.ee_name.clone())
    }

    /// A [`ModelError`] with the joint's or frame's name in place of its index.
    fn named(&self, e: ModelError) -> LoadError {
        match e {
            ModelError::NonFinite(i) if i < self.joints.len() => {
                LoadError::NonFinite { location: std::format!("joint `{}`", self.name(i)) }
            }
            ModelError::NonFinite(_) => LoadError::NonFinite {
                location: std::format!("end-effector frame `{}` or gravity", self.ee_name),
            },
            ModelError::BadParent(i) => LoadError::BadParent {
                joint: self.name(i),
                parent: self.joints.get(i).and_then(|j| j.parent).map_or(-1, |p| p as i64),
            },
            ModelError::ZeroAxis(i) => LoadError::ZeroAxis { joint: self.name(i) },
            ModelError::BadRotation(i) => LoadError::BadRotation { frame: self.name(i) },
            ModelError::NegativeMass(i) => LoadError::BadMass {
                body: self.name(i),
                mass: self.joints.get(i).map_or(f64::NAN, |j| j.mass),
            },
            ModelError::BadInertia(i) => LoadError::NonPhysicalInertia { body: self.name(i) },
            ModelError::BadLimits(i) => LoadError::BadLimits { joint: self.name(i) },
            ModelError::BadEndEffector => LoadError::BadEndEffector {
                name: self.ee_name.clone(),
                parent: self.ee_parent as i64,
            },
        }
    }
}

impl<const N: usize> RobotDescription<N> {
    /// The same description with its size erased.
    pub fn to_dyn(&self) -> DynDescription {
        DynDescription {
            name: self.name.clone(),
            joint_names: self.joint_names.clone(),
            ee_name: self.ee_name.clone(),
            joints: self.spec.joints.to_vec(),
            gravity: self.spec.gravity,
            ee_parent: self.spec.ee_parent,
            ee_xyz: self.spec.ee_xyz,
            ee_rot: self.spec.ee_rot,
        }
    }
}
