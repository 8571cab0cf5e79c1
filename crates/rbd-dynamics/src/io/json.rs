//! The JSON model format of the fixtures (`tests/fixtures/*_public.json`): read, write, and
//! read the reference states.
//!
//! A file is an object with an optional `meta` (`meta.robot` is the robot's name), a `model`
//! and, in fixtures, `states` (read by [`parse_states`]). The `model`:
//!
//! ```text
//! { "nq": 7, "nv": 7,                                   (optional; checked if present)
//!   "gravity": { "linear": [0, 0, -9.81], "angular": [0, 0, 0] },
//!   "joints": [ { "name": "j1", "parent": -1,            (-1 = base, else an earlier index)
//!                 "type": "revolute",                    (or "continuous", "prismatic")
//!                 "axis": [0, 0, 1],                     (joint frame)
//!                 "placement": { "xyz": [..], "rotation": [[..], [..], [..]] },
//!                 "limits": { "lower": .., "upper": .., "velocity": .., "effort": .. },
//!                 "viscous": 0.0,                        (N m s/rad; optional, default 0)
//!                 "inertia": { "mass": .., "com": [..], "inertia_about_com": [[..]x3] } } ],
//!   "ee_frame": { "name": "tcp", "parent_joint": 6, "placement": { .. } } }
//! ```
//!
//! `placement` is `X_parent_joint` at `q = 0`: `rotation` (row-major, parent_R_joint) is
//! authoritative; without it, `rpy` (URDF order, `Rz Ry Rx`) is used; without both, the
//! identity. Other keys (`index`, `pinocchio_type`, `quat_wxyz`, `urdf_origin`, ...) are
//! ignored; the list order is the joint order. `limits` and each of its entries are optional
//! (the fixtures carry all four): missing ones become `-UNLIMITED`/`UNLIMITED` (see
//! [`super::UNLIMITED`]). A `continuous` joint is revolute.
//!
//! Files and texts are read within the loaders' [`limits`]: at most 8 MiB, 1024 joints,
//! 4 KiB per name.
//!
//! [`to_string`] writes the same format (with `nq`, `nv`, `index` and `viscous`); numbers are
//! printed shortest-round-trip and read back correctly rounded (serde_json's
//! `float_roundtrip`), so write -> read gives back exactly the same description.
use super::limits::{self, Limit};
use super::{read_text, write_text, DynDescription, Format, LoadError, RobotDescription};
use super::{rpy_to_rot, UNLIMITED};
use crate::model::JointSpec;
use serde::{Deserialize, Serialize};
use spatial_algebra::JointType;
use std::format;
use std::path::Path;
use std::string::{String, ToString};
use std::vec::Vec;

const IDENTITY: [[f64; 3]; 3] = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];

#[derive(Serialize, Deserialize)]
struct FileJson {
    #[serde(default)]
    meta: MetaJson,
    model: ModelJson,
}

#[derive(Serialize, Deserialize, Default)]
struct MetaJson {
    #[serde(default, deserialize_with = "limits::short_string")]
    robot: String,
}

#[derive(Serialize, Deserialize)]
struct ModelJson {
    #[serde(default)]
    nq: Option<usize>,
    #[serde(default)]
    nv: Option<usize>,
    gravity: GravityJson,
    #[serde(deserialize_with = "limits::at_most_joints")]
    joints: Vec<JointJson>,
    ee_frame: FrameJson,
}

#[derive(Serialize, Deserialize)]
struct GravityJson {
    linear: [f64; 3],
    #[serde(default)]
    angular: [f64; 3],
}

#[derive(Serialize, Deserialize)]
struct JointJson {
    #[serde(default)]
    index: Option<usize>,
    #[serde(deserialize_with = "limits::short_string")]
    name: String,
    parent: i64,
    #[serde(rename = "type", deserialize_with = "limits::short_string")]
    kind: String,
    axis: [f64; 3],
    placement: PlacementJson,
    #[serde(default)]
    limits: LimitsJson,
    #[serde(default)]
    viscous: f64,
    inertia: InertiaJson,
}

#[derive(Serialize, Deserialize)]
struct PlacementJson {
    xyz: [f64; 3],
    #[serde(default)]
    rotation: Option<[[f64; 3]; 3]>,
    #[serde(default, skip_serializing_if = "Option::is_none")]
    rpy: Option<[f64; 3]>,
}

#[derive(Serialize, Deserialize)]
struct LimitsJson {
    #[serde(default = "neg_unlimited")]
    lower: f64,
    #[serde(default = "unlimited")]
    upper: f64,
    #[serde(default = "unlimited")]
    velocity: f64,
    #[serde(default = "unlimited")]
    effort: f64,
}

impl Default for LimitsJson {
    fn default() -> Self {
        Self { lower: -UNLIMITED, upper: UNLIMITED, velocity: UNLIMITED, effort: UNLIMITED }
    }
}

fn unlimited() -> f64 {
    UNLIMITED
}

fn neg_unlimited() -> f64 {
    -UNLIMITED
}

#[derive(Serialize, Deserialize)]
struct InertiaJson {
    mass: f64,
    com: [f64; 3],
    inertia_about_com: [[f64; 3]; 3],
}

#[derive(Serialize, Deserialize)]
struct FrameJson {
    #[serde(deserialize_with = "limits::short_string")]
    name: String,
    parent_joint: i64,
    placement: PlacementJson,
}

/// One reference state of a fixture file (Pinocchio's results; see `tests/fixtures/README.md`).
/// Vectors have `N` entries, `M` is `N x N`, `J_ee_lwa` is `6 x N`; spatial quantities are
/// `[linear; angular]`, world-aligned axes at the end-effector origin.
#[allow(non_snake_case)]
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FixtureState {
    /// Joint positions.
    pub q: Vec<f64>,
    /// Joint velocities.
    pub v: Vec<f64>,
    /// Joint accelerations.
    pub a: Vec<f64>,
    /// `RNEA(q, v, a)`.
    pub tau: Vec<f64>,
    /// `RNEA(q, v, 0) = C + g`.
    pub nle: Vec<f64>,
    /// Gravity torques `g(q)`.
    pub g: Vec<f64>,
    /// Joint-space inertia matrix (full, symmetric), row-major.
    pub M: Vec<Vec<f64>>,
    /// Torques fed to ABA.
    pub tau_rand: Vec<f64>,
    /// `ABA(q, v, tau_rand)`.
    pub qdd: Vec<f64>,
    /// End-effector position in the world.
    pub ee_translation: Vec<f64>,
    /// End-effector rotation `world_R_ee`, row-major.
    pub ee_rotation: Vec<Vec<f64>>,
    /// End-effector orientation as a unit quaternion `[w, x, y, z]`, `w >= 0`.
    pub ee_quat_wxyz: Vec<f64>,
    /// End-effector Jacobian, 6 x N, rows `[linear; angular]`.
    pub J_ee_lwa: Vec<Vec<f64>>,
    /// End-effector velocity `J v`, `[linear; angular]`.
    pub ee_vel_lwa: Vec<f64>,
    /// Classical acceleration bias `Jdot v`, `[linear; angular]`.
    pub ee_acc_bias_lwa: Vec<f64>,
    /// Spatial acceleration at `qdd = 0`, `[linear; angular]`.
    pub ee_acc_bias_spatial_lwa: Vec<f64>,
}

#[derive(Deserialize)]
struct StatesJson {
    states: Vec<FixtureState>,
}

/// A fixture file: the robot and its reference states.
#[derive(Clone, Debug, PartialEq)]
pub struct Fixture<const N: usize> {
    /// The model.
    pub robot: RobotDescription<N>,
    /// The reference states.
    pub states: Vec<FixtureState>,
}

/// Maps a serde_json error to a [`LoadError`]; `NaN`/`Infinity` tokens (which Python writes
/// but JSON does not have) and out-of-range literals become [`LoadError::NonFinite`].
fn json_error(text: &str, e: serde_json::Error) -> LoadError {
    let (line, column) = (e.line(), e.column());
    if e.classify() == serde_json::error::Category::Eof {
        return LoadError::Truncated { format: Format::Json, line, column };
    }
    let here = text.lines().nth(line.saturating_sub(1)).unwrap_or("");
    let from = here.char_indices().nth(column.saturating_sub(2)).map_or(here.len(), |(i, _)| i);
    let rest = here[from..].trim_start_matches([' ', ':', ',', '[', '-']);
    let mut message = e.to_string();
    if let Some(i) = message.rfind(" at line ") {
        message.truncate(i); // the position is reported separately
    }
    if ["NaN", "Infinity", "nan", "inf"].iter().any(|t| rest.starts_with(t))
        || message.contains("number out of range")
    {
        return LoadError::NonFinite { location: format!("line {line} column {column}") };
    }
    if let Some(limit) = Limit::in_message(&message) {
        return LoadError::Refused { format: Format::Json, line, column, limit };
    }
    LoadError::Parse { format: Format::Json, line, column, message }
}

fn rotation(p: &PlacementJson) -> [[f64; 3]; 3] {
    match (p.rotation, p.rpy) {
        (Some(r), _) => r,
        (None, Some(rpy)) => rpy_to_rot(rpy),
        (None, None) => IDENTITY,
    }
}

fn joint_spec(i: usize, j: &JointJson) -> Result<JointSpec, LoadError> {
    let kind = match j.kind.as_str() {
        "revolute" | "continuous" => JointType::Revolute,
        "prismatic" => JointType::Prismatic,
        _ => return Err(LoadError::JointType { joint: j.name.clone(), kind: j.kind.clone() }),
    };
    let parent = match j.parent {
        -1 => None,
        p if p >= 0 && (p as usize) < i => Some(p as usize),
        p => return Err(LoadError::BadParent { joint: j.name.clone(), parent: p }),
    };
    let (lo, hi) = match j.kind.as_str() {
        "continuous" => (-UNLIMITED, UNLIMITED),
        _ => (j.limits.lower, j.limits.upper),
    };
    Ok(JointSpec {
        kind,
        axis: j.axis,
        parent,
        xyz: j.placement.xyz,
        rot: rotation(&j.placement),
        mass: j.inertia.mass,
        com: j.inertia.com,
        inertia_com: j.inertia.inertia_about_com,
        q_min: lo,
        q_max: hi,
        qd_max: j.limits.velocity,
        tau_max: j.limits.effort,
        viscous: j.viscous,
    })
}

/// A text longer than [`limits::MAX_FILE_BYTES`], refused before it is parsed.
fn check_size(text: &str) -> Result<(), LoadError> {
    if text.len() > limits::MAX_FILE_BYTES {
        let limit = Limit::FileSize;
        return Err(LoadError::Refused { format: Format::Json, line: 0, column: 0, limit });
    }
    Ok(())
}

/// Parses a JSON model of any size (not yet checked against a const `N`) within the
/// loaders' [`limits`].
pub fn parse_dyn(text: &str) -> Result<DynDescription, LoadError> {
    check_size(text)?;
    let file: FileJson = serde_json::from_str(text).map_err(|e| json_error(text, e))?;
    let m = file.model;
    for n in [m.nq, m.nv].into_iter().flatten() {
        if n != m.joints.len() {
            return Err(LoadError::DofMismatch { expected: n, found: m.joints.len() });
        }
    }
    let joints = m.joints.iter().enumerate().map(|(i, j)| joint_spec(i, j));
    let joints = joints.collect::<Result<Vec<_>, _>>()?;
    let ee = &m.ee_frame;
    let ee_parent = usize::try_from(ee.parent_joint)
        .ok()
        .filter(|&p| p < joints.len())
        .ok_or(LoadError::BadEndEffector { name: ee.name.clone(), parent: ee.parent_joint })?;
    let desc = DynDescription {
        name: file.meta.robot,
        joint_names: m.joints.iter().map(|j| j.name.clone()).collect(),
        ee_name: ee.name.clone(),
        joints,
        gravity: m.gravity.linear,
        ee_parent,
        ee_xyz: ee.placement.xyz,
        ee_rot: rotation(&ee.placement),
    };
    desc.check()?;
    Ok(desc)
}

/// Parses a JSON model with exactly `N` joints.
pub fn parse<const N: usize>(text: &str) -> Result<RobotDescription<N>, LoadError> {
    parse_dyn(text)?.to_fixed()
}

/// Loads a JSON model of any size from a file; see [`parse_dyn`].
pub fn load_dyn(path: impl AsRef<Path>) -> Result<DynDescription, LoadError> {
    parse_dyn(&read_text(path.as_ref())?)
}

/// Loads a JSON model with exactly `N` joints from a file.
pub fn load<const N: usize>(path: impl AsRef<Path>) -> Result<RobotDescription<N>, LoadError> {
    parse(&read_text(path.as_ref())?)
}

fn check_len(state: usize, field: &str, len: usize, want: usize) -> Result<(), LoadError> {
    if len == want {
        return Ok(());
    }
    Err(LoadError::Parse {
        format: Format::Json,
        line: 0,
        column: 0,
        message: format!("state {state}: `{field}` has {len} entries (rows), expected {want}"),
    })
}

fn check_state(k: usize, s: &FixtureState, n: usize) -> Result<(), LoadError> {
    let vectors = [("q", &s.q), ("v", &s.v), ("a", &s.a), ("tau", &s.tau), ("nle", &s.nle)];
    let more = [("g", &s.g), ("tau_rand", &s.tau_rand), ("qdd", &s.qdd)];
    for (field, x) in vectors.iter().chain(&more) {
        check_len(k, field, x.len(), n)?;
    }
    let fixed = [
        ("ee_translation", &s.ee_translation, 3),
        ("ee_quat_wxyz", &s.ee_quat_wxyz, 4),
        ("ee_vel_lwa", &s.ee_vel_lwa, 6),
        ("ee_acc_bias_lwa", &s.ee_acc_bias_lwa, 6),
        ("ee_acc_bias_spatial_lwa", &s.ee_acc_bias_spatial_lwa, 6),
    ];
    for (field, x, want) in fixed {
        check_len(k, field, x.len(), want)?;
    }
    for (field, m, rows, cols) in
        [("M", &s.M, n, n), ("ee_rotation", &s.ee_rotation, 3, 3), ("J_ee_lwa", &s.J_ee_lwa, 6, n)]
    {
        check_len(k, field, m.len(), rows)?;
        for row in m.iter() {
            check_len(k, field, row.len(), cols)?;
        }
    }
    Ok(())
}

/// Reads the `states` array of a fixture file (sizes not checked; see [`parse_fixture`]).
pub fn parse_states(text: &str) -> Result<Vec<FixtureState>, LoadError> {
    check_size(text)?;
    let file: StatesJson = serde_json::from_str(text).map_err(|e| json_error(text, e))?;
    Ok(file.states)
}

/// Parses a whole fixture file: the model (`N` joints) and its states, every state's
/// vectors and matrices checked to have the sizes `N`, `6 x N`, ... .
pub fn parse_fixture<const N: usize>(text: &str) -> Result<Fixture<N>, LoadError> {
    let robot = parse::<N>(text)?;
    let states = parse_states(text)?;
    for (k, s) in states.iter().enumerate() {
        check_state(k, s, N)?;
    }
    Ok(Fixture { robot, states })
}

/// Loads a whole fixture file.
pub fn load_fixture<const N: usize>(path: impl AsRef<Path>) -> Result<Fixture<N>, LoadError> {
    parse_fixture(&read_text(path.as_ref())?)
}

/// Writes a description as JSON (pretty-printed, trailing newline). Refuses descriptions
/// that [`DynDescription::check`] refuses (JSON cannot hold NaN).
pub fn to_string_dyn(desc: &DynDescription) -> Result<String, LoadError> {
    desc.check()?;
    let placement = |xyz, rotation| PlacementJson { xyz, rotation: Some(rotation), rpy: None };
    let joints = desc.joints.iter().enumerate().map(|(i, j)| JointJson {
        index: Some(i),
        name: desc.joint_names.get(i).cloned().unwrap_or_else(|| i.to_string()),
        parent: j.parent.map_or(-1, |p| p as i64),
        kind: match j.kind {
            JointType::Revolute => "revolute".to_string(),
            JointType::Prismatic => "prismatic".to_string(),
        },
        axis: j.axis,
        placement: placement(j.xyz, j.rot),
        limits: LimitsJson {
            lower: j.q_min,
            upper: j.q_max,
            velocity: j.qd_max,
            effort: j.tau_max,
        },
        viscous: j.viscous,
        inertia: InertiaJson { mass: j.mass, com: j.com, inertia_about_com: j.inertia_com },
    });
    let file = FileJson {
        meta: MetaJson { robot: desc.name.clone() },
        model: ModelJson {
            nq: Some(desc.joints.len()),
            nv: Some(desc.joints.len()),
            gravity: GravityJson { linear: desc.gravity, angular: [0.0; 3] },
            joints: joints.collect(),
            ee_frame: FrameJson {
                name: desc.ee_name.clone(),
                parent_joint: desc.ee_parent as i64,
                placement: placement(desc.ee_xyz, desc.ee_rot),
            },
        },
    };
    let mut text = serde_json::to_string_pretty(&file).map_err(|e| LoadError::Parse {
        format: Format::Json,
        line: 0,
        column: 0,
        message: e.to_string(),
    })?;
    text.push('\n');
    Ok(text)
}

/// Writes a description as JSON; see [`to_string_dyn`].
pub fn to_string<const N: usize>(desc: &RobotDescription<N>) -> Result<String, LoadError> {
    to_string_dyn(&desc.to_dyn())
}

/// Writes a description to a JSON file; see [`to_string_dyn`].
pub fn save<const N: usize>(
    path: impl AsRef<Path>,
    desc: &RobotDescription<N>,
) -> Result<(), LoadError> {
    write_text(path.as_ref(), &to_string(desc)?)
}
