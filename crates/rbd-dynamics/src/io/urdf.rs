//! URDF loader: a [`crate::ModelSpec`] of the chain from the root link to an end-effector link.
//!
//! What it builds is what Pinocchio's `buildModel` followed by `buildReducedModel` builds:
//! - The moving joints (revolute, continuous, prismatic) on the path from the root link to
//!   the end-effector link are the model's joints, base first. A joint's frame is its child
//!   link's frame; its placement is the product of the URDF `<origin>`s from the previous
//!   moving joint's child link (or the root link, which is the world frame) down to it.
//! - Every other joint is rigid: fixed joints as they are, moving joints off the chain locked
//!   at 0 or at a value given in `locked` (a revolute joint locked at `q` contributes
//!   `origin * Rot(axis, q)`, a prismatic one `origin * Trans(axis q)`).
//! - Each link's inertia is added, transformed into the frame of the moving joint it hangs
//!   from (the first chain joint met walking up towards the root), to that joint's body
//!   (masses add, centres of mass average, inertias about the common centre of mass add by
//!   the parallel-axis theorem; a body made of one massive link keeps its numbers exactly).
//!   Links that hang from no chain joint belong to the fixed base and are dropped.
//! - The end-effector frame is the named link's frame, fixed in the body it hangs from.
//!
//! Conversions: `rpy` is `R = Rz(yaw) Ry(pitch) Rx(roll)`; an `<inertial>` `<origin>` places
//! the centre of mass (`xyz`) and turns the inertia tensor (`rpy`): `I_link = R I R^T` about
//! the COM; `ixy`, `ixz`, `iyz` are the matrix entries (URDF's convention). Axes are normalised.
//! Limits: `lower`, `upper`, `velocity`, `effort` from `<limit>`; infinite values (URDF 1.2
//! "no limit"), an effort or velocity of 0, and `lower = upper = 0` (what an absent `<limit>`
//! reads as) become [`UNLIMITED`]; a continuous joint has no position limits. Viscous
//! friction is `<dynamics damping>`; Coulomb friction and armature are not read. Floating,
//! planar and spherical joints are refused anywhere in the file, as are unknown types. Mimic
//! relations are ignored (locked joints are rigid anyway).
//!
//! Before urdf-rs sees it, the text is checked against the loaders' [`limits`] in one
//! streaming pass: at most 8 MiB, 32 levels of nesting, 4 KiB per name, attribute value or
//! text run, 64 attributes per element, 65,536 elements, 1024 `<link>`s and 1024 `<joint>`s,
//! and no document type declaration (so no entity, and no entity expansion).
use super::{limits, rpy_to_rot};
use super::{read_text, DynDescription, Format, LoadError, RobotDescription, GRAVITY, UNLIMITED};
use crate::joint::X_p_i;
use crate::model::{checks_f64, Joint, JointSpec};
use spatial_algebra::{Axis, Inertia, JointType, Mat3, Transform, Vec3};
use std::collections::HashMap;
use std::path::Path;
use std::string::{String, ToString};
use std::vec::Vec;
use std::{format, vec};
use urdf_rs::JointType as UJ;

fn mat3(r: &[[f64; 3]; 3]) -> Mat3<f64> {
    Mat3::from_fn(|i, j| r[i][j])
}

fn rows(m: &Mat3<f64>) -> [[f64; 3]; 3] {
    [0, 1, 2].map(|i| [0, 1, 2].map(|j| m[(i, j)]))
}

fn pose(p: &urdf_rs::Pose) -> Transform<f64> {
    Transform::new(mat3(&rpy_to_rot(*p.rpy)), Vec3::from(*p.xyz))
}

fn type_name(t: &UJ) -> &'static str {
    match t {
        UJ::Revolute => "revolute",
        UJ::Continuous => "continuous",
        UJ::Prismatic => "prismatic",
        UJ::Fixed => "fixed",
        UJ::Floating => "floating",
        UJ::Planar => "planar",
        UJ::Spherical => "spherical",
    }
}

fn moving_kind(t: &UJ) -> Option<JointType> {
    match t {
        UJ::Revolute | UJ::Continuous => Some(JointType::Revolute),
        UJ::Prismatic => Some(JointType::Prismatic),
        _ => None,
    }
}

/// The value of attribute `key` in the text of one start tag.
fn attribute<'a>(tag: &'a str, key: &str) -> Option<&'a str> {
    let mut rest = tag;
    while let Some(i) = rest.find(key) {
        let before_ok = rest[..i].ends_with(char::is_whitespace);
        let after = rest[i + key.len()..].trim_start();
        if let (true, Some(v)) = (before_ok, after.strip_prefix('=')) {
            let v = v.trim_start();
            let quote = v.chars().next()?;
            let v = v.get(1..)?;
            return v.find(quote).map(|end| &v[..end]);
        }
        rest = &rest[i + key.len()..];
    }
    None
}

/// After a failed parse: the first `<joint>` with a type urdf-rs does not know, if any
/// (comments skipped), so that the error can name it.
fn unknown_joint_type(text: &str) -> Option<(String, String)> {
    const KNOWN: [&str; 7] =
        ["revolute", "continuous", "prismatic", "fixed", "floating", "planar", "spherical"];
    let mut plain = String::with_capacity(text.len());
    let mut rest = text;
    while let Some(i) = rest.find("<!--") {
        plain.push_str(&rest[..i]);
        rest = rest[i..].find("-->").map_or("", |j| &rest[i + j + 3..]);
    }
    plain.push_str(rest);
    let mut rest = plain.as_str();
    while let Some(i) = rest.find("<joint") {
        let tag = &rest[i + 6..];
        let end = tag.find('>').unwrap_or(tag.len());
        if let Some(kind) = attribute(&tag[..end], "type") {
            if !KNOWN.contains(&kind) {
                let name = attribute(&tag[..end], "name").unwrap_or("?");
                return Some((name.to_string(), kind.to_string()));
            }
        }
        rest = &tag[end..];
    }
    None
}

/// `line L column C` / `L:C` in a parser message, if there is one.
fn position(message: &str) -> (usize, usize) {
    let nums: Vec<usize> = message
        .split(|c: char| !c.is_ascii_digit())
        .filter(|s| !s.is_empty())
        .filter_map(|s| s.parse().ok())
        .collect();
    let has = message.contains("line") || message.contains(':');
    match (has, nums.as_slice()) {
        (true, [l, c, ..]) => (*l, *c),
        _ => (0, 0),
    }
}

fn urdf_error(text: &str, e: urdf_rs::UrdfError) -> LoadError {
    let trimmed = text.trim_end();
    if !trimmed.ends_with("</robot>") && !trimmed.ends_with("/>") {
        let line = trimmed.lines().count();
        let column = trimmed.lines().last().map_or(0, |l| l.chars().count());
        return LoadError::Truncated { format: Format::Urdf, line, column };
    }
    if let Some((joint, kind)) = unknown_joint_type(text) {
        return LoadError::JointType { joint, kind };
    }
    let message = e.to_string();
    let (line, column) = position(&message);
    LoadError::Parse { format: Format::Urdf, line, column, message }
}

/// The links and joints of a parsed URDF, indexed.
struct Tree<'a> {
    robot: &'a urdf_rs::Robot,
    /// Parent link of each joint.
    parent_link: Vec<usize>,
    /// Parent joint of each link (`None` for the root).
    parent_joint: Vec<Option<usize>>,
    /// Model index of each joint on the chain, `None` for rigid ones.
    chain_index: Vec<Option<usize>>,
    /// `X_parent_child` of each rigid joint.
    rigid: Vec<Transform<f64>>,
}

impl Tree<'_> {
    /// `(body, X_body_link)`: the chain joint the link hangs from (`None`: the base) and the
    /// link's frame in that body's frame.
    fn frame_in_body(&self, link: usize) -> Result<(Option<usize>, Transform<f64>), LoadError> {
        let mut x = Transform::identity();
        let mut l = link;
        for _ in 0..=self.robot.joints.len() {
            let Some(j) = self.parent_joint[l] else { return Ok((None, x)) };
            if let Some(k) = self.chain_index[j] {
                return Ok((Some(k), x));
            }
            x = self.rigid[j] * x;
            l = self.parent_link[j];
        }
        Err(LoadError::NotATree { reason: "the joints form a cycle".to_string() })
    }
}

/// A link's mass, centre of mass and rotational inertia about it, in some frame.
#[derive(Clone, Copy)]
struct Part {
    m: f64,
    c: Vec3<f64>,
    I_c: Mat3<f64>,
}

impl Part {
    /// The same part seen from frame a, given `X_a_self`.
    fn transformed(&self, X: &Transform<f64>) -> Part {
        Part { m: self.m, c: X.point(&self.c), I_c: X.rot * self.I_c * X.rot.transpose() }
    }
}

/// Mass, centre of mass and inertia about it of rigid parts (parallel-axis theorem). A body
/// with a single massive part keeps that part's numbers as they are, bit for bit (massless
/// parts add only their rotational inertia).
fn merge(parts: &[Part]) -> Part {
    let m: f64 = parts.iter().map(|p| p.m).sum();
    let massive: Vec<&Part> = parts.iter().filter(|p| p.m != 0.0).collect();
    let c = match massive.as_slice() {
        [] => Vec3::zeros(),
        [one] => one.c,
        many => many.iter().map(|p| p.c * p.m).sum::<Vec3<f64>>() / m,
    };
    let mut I_c = Mat3::zeros();
    for p in parts {
        I_c += p.I_c;
        if massive.len() > 1 {
            let d = p.c - c;
            I_c += (Mat3::identity() * d.norm_squared() - d * d.transpose()) * p.m;
        }
    }
    Part { m, c, I_c }
}

/// The inertia of one link in its own frame.
fn link_inertia(link: &urdf_rs::Link) -> Result<Part, LoadError> {
    let inertial = &link.inertial;
    let i = &inertial.inertia;
    let m = inertial.mass.value;
    let numbers = [m, i.ixx, i.ixy, i.ixz, i.iyy, i.iyz, i.izz];
    let origin = inertial.origin.xyz.iter().chain(inertial.origin.rpy.iter());
    if !numbers.iter().chain(origin).all(|x| x.is_finite()) {
        return Err(LoadError::NonFinite { location: format!("link `{}` inertial", link.name) });
    }
    if m < 0.0 {
        return Err(LoadError::BadMass { body: link.name.clone(), mass: m });
    }
    let I = Mat3::new(i.ixx, i.ixy, i.ixz, i.ixy, i.iyy, i.iyz, i.ixz, i.iyz, i.izz);
    // The model's own check of a body, on the link alone (its name is in the error).
    if !checks_f64::is_physical(&Inertia::from_com(m, Vec3::zeros(), I)) {
        return Err(LoadError::NonPhysicalInertia { body: link.name.clone() });
    }
    let part = Part { m, c: Vec3::zeros(), I_c: I };
    Ok(part.transformed(&pose(&inertial.origin)))
}

fn limits(j: &urdf_rs::Joint) -> Result<(f64, f64, f64, f64), LoadError> {
    let l = &j.limit;
    if [l.lower, l.upper, l.velocity, l.effort].iter().any(|x| x.is_nan()) {
        return Err(LoadError::NonFinite { location: format!("joint `{}` limit", j.name) });
    }
    let or_unlimited = |x: f64| if x.is_finite() && x != 0.0 { x } else { UNLIMITED };
    let absent = l.lower == 0.0 && l.upper == 0.0;
    let (lo, hi) = if j.joint_type == UJ::Continuous || absent {
        (-UNLIMITED, UNLIMITED)
    } else {
        (l.lower.max(-UNLIMITED), l.upper.min(UNLIMITED))
    };
    Ok((lo, hi, or_unlimited(l.velocity), or_unlimited(l.effort)))
}

fn unit_axis(j: &urdf_rs::Joint) -> Result<[f64; 3], LoadError> {
    let a = Vec3::from(*j.axis.xyz);
    if !a.iter().all(|x| x.is_finite()) {
        return Err(LoadError::NonFinite { location: format!("joint `{}` axis", j.name) });
    }
    let n = a.norm();
    if n < 1e-12 {
        return Err(LoadError::ZeroAxis { joint: j.name.clone() });
    }
    Ok([a.x / n, a.y / n, a.z / n])
}

fn build(text: &str, ee_frame: &str, locked: &[(&str, f64)]) -> Result<DynDescription, LoadError> {
    // Before urdf-rs, whose parsers recurse per level and store everything (see `limits`).
    limits::check_urdf(text)?;
    let robot = urdf_rs::read_from_string(text).map_err(|e| urdf_error(text, e))?;
    let tree_err = |reason: String| LoadError::NotATree { reason };
    let mut link_index = HashMap::new();
    for (i, l) in robot.links.iter().enumerate() {
        if link_index.insert(l.name.as_str(), i).is_some() {
            return Err(tree_err(format!("link `{}` is defined twice", l.name)));
        }
    }
    let mut joint_index = HashMap::new();
    let mut parent_link = vec![0; robot.joints.len()];
    let mut parent_joint = vec![None; robot.links.len()];
    for (j, joint) in robot.joints.iter().enumerate() {
        if moving_kind(&joint.joint_type).is_none() && joint.joint_type != UJ::Fixed {
            let kind = type_name(&joint.joint_type).to_string();
            return Err(LoadError::JointType { joint: joint.name.clone(), kind });
        }
        if joint_index.insert(joint.name.as_str(), j).is_some() {
            return Err(tree_err(format!("joint `{}` is defined twice", joint.name)));
        }
        let find = |name: &str| {
            let unknown =
                || LoadError::UnknownLink { joint: joint.name.clone(), link: name.into() };
            link_index.get(name).copied().ok_or_else(unknown)
        };
        parent_link[j] = find(&joint.parent.link)?;
        let child = find(&joint.child.link)?;
        if parent_joint[child].replace(j).is_some() {
            return Err(tree_err(format!("link `{}` has two parent joints", joint.child.link)));
        }
    }
    let roots: Vec<&str> = (0..robot.links.len())
        .filter(|&l| parent_joint[l].is_none())
        .map(|l| robot.links[l].name.as_str())
        .collect();
    if roots.len() != 1 {
        return Err(tree_err(format!("expected one root link, found {roots:?}")));
    }
    let ee_link = *link_index
        .get(ee_frame)
        .ok_or_else(|| LoadError::MissingFrame { name: ee_frame.to_string() })?;

    // The chain: joints from the end effector up to the root, then reversed.
    let mut chain = Vec::new();
    let mut l = ee_link;
    while let Some(j) = parent_joint[l] {
        if chain.len() > robot.joints.len() {
            return Err(tree_err("the joints form a cycle".to_string()));
        }
        chain.push(j);
        l = parent_link[j];
    }
    chain.reverse();
    chain.retain(|&j| moving_kind(&robot.joints[j].joint_type).is_some());
    let mut chain_index = vec![None; robot.joints.len()];
    for (k, &j) in chain.iter().enumerate() {
        chain_index[j] = Some(k);
    }

    let mut lock_value = vec![0.0; robot.joints.len()];
    for &(name, value) in locked {
        let bad = |reason| LoadError::BadLockedJoint { joint: name.to_string(), reason };
        let &j = joint_index.get(name).ok_or_else(|| bad("no joint of that name"))?;
        if chain_index[j].is_some() {
            return Err(bad("it is on the chain from the root to the end effector"));
        }
        if robot.joints[j].joint_type == UJ::Fixed {
            return Err(bad("it is a fixed joint"));
        }
        if !value.is_finite() {
            return Err(bad("the value is not finite"));
        }
        lock_value[j] = value;
    }
    let mut rigid = Vec::with_capacity(robot.joints.len());
    for (j, joint) in robot.joints.iter().enumerate() {
        let origin = pose(&joint.origin);
        rigid.push(match moving_kind(&joint.joint_type) {
            Some(kind) => {
                let a = Axis::General(Vec3::from(unit_axis(joint)?));
                X_p_i(&Joint::new(kind, a, None, origin), lock_value[j])
            }
            None => origin,
        });
    }
    let tree = Tree { robot: &robot, parent_link, parent_joint, chain_index, rigid };

    let mut parts = vec![Vec::new(); chain.len()];
    for (l, link) in robot.links.iter().enumerate() {
        if let (Some(k), X_body_link) = tree.frame_in_body(l)? {
            parts[k].push(link_inertia(link)?.transformed(&X_body_link));
        }
    }
    let mut joints = Vec::with_capacity(chain.len());
    for (k, &j) in chain.iter().enumerate() {
        let joint = &robot.joints[j];
        let (_, X_body_parent) = tree.frame_in_body(tree.parent_link[j])?;
        let placement = X_body_parent * pose(&joint.origin);
        let body = merge(&parts[k]);
        let (q_min, q_max, qd_max, tau_max) = limits(joint)?;
        joints.push(JointSpec {
            kind: moving_kind(&joint.joint_type).unwrap_or(JointType::Revolute),
            axis: unit_axis(joint)?,
            parent: k.checked_sub(1),
            xyz: placement.trans.into(),
            rot: rows(&placement.rot),
            mass: body.m,
            com: body.c.into(),
            inertia_com: rows(&body.I_c),
            q_min,
            q_max,
            qd_max,
            tau_max,
            viscous: joint.dynamics.as_ref().map_or(0.0, |d| d.damping),
        });
    }
    let (ee_body, X_body_ee) = tree.frame_in_body(ee_link)?;
    Ok(DynDescription {
        name: robot.name.clone(),
        joint_names: chain.iter().map(|&j| robot.joints[j].name.clone()).collect(),
        ee_name: ee_frame.to_string(),
        joints,
        gravity: GRAVITY,
        ee_parent: ee_body.unwrap_or(0),
        ee_xyz: X_body_ee.trans.into(),
        ee_rot: rows(&X_body_ee.rot),
    })
}

/// Parses a URDF into a chain of any size, moving joints off the chain locked at the values
/// in `locked` (`(joint name, q)`) or at 0.
pub fn parse_dyn(
    text: &str,
    ee_frame: &str,
    locked: &[(&str, f64)],
) -> Result<DynDescription, LoadError> {
    let desc = build(text, ee_frame, locked)?;
    desc.check()?;
    Ok(desc)
}

/// Parses a URDF into an `N`-joint chain; see [`parse_dyn`].
pub fn parse<const N: usize>(
    text: &str,
    ee_frame: &str,
    locked: &[(&str, f64)],
) -> Result<RobotDescription<N>, LoadError> {
    build(text, ee_frame, locked)?.to_fixed()
}

/// Loads a URDF file into a chain of any size; see [`parse_dyn`].
pub fn load_dyn(
    path: impl AsRef<Path>,
    ee_frame: &str,
    locked: &[(&str, f64)],
) -> Result<DynDescription, LoadError> {
    parse_dyn(&read_text(path.as_ref())?, ee_frame, locked)
}

/// Loads a URDF file into an `N`-joint chain, other moving joints locked at 0.
pub fn load<const N: usize>(
    path: impl AsRef<Path>,
    ee_frame: &str,
) -> Result<RobotDescription<N>, LoadError> {
    parse(&read_text(path.as_ref())?, ee_frame, &[])
}

/// Loads a URDF file into an `N`-joint chain with the given joints locked at given values.
pub fn load_with_locked<const N: usize>(
    path: impl AsRef<Path>,
    ee_frame: &str,
    locked: &[(&str, f64)],
) -> Result<RobotDescription<N>, LoadError> {
    parse(&read_text(path.as_ref())?, ee_frame, locked)
}
