//! Generates a `const` Rust model from a description, for firmware that cannot parse files.
//!
//! The output is a complete module: a doc header saying where it came from and how to
//! regenerate it, `pub const NAME: ModelSpec<N>`, `pub const NAME_JOINT_NAMES: [&str; N]`
//! and `pub const NAME_EE_NAME: &str`. Numbers are printed with `{:?}`, which for `f64` is the
//! shortest text that parses back to the same bits, so the constant equals the loaded
//! description exactly. The items carry `#[rustfmt::skip]`: the generator owns the layout, so
//! `cargo fmt` never rewrites a generated file and the byte-for-byte staleness test holds.
//!
//! [`Request`] is the command line of `cargo xtask codegen-model` (which runs the
//! `rbd-model codegen` binary of this crate): [`USAGE`] documents it, and
//! [`Request::command`] is the canonical command quoted in a generated file's header.
use super::{urdf, DynDescription, LoadError};
use crate::model::JointSpec;
use core::fmt::Write;
use spatial_algebra::JointType;
use std::path::Path;
use std::string::{String, ToString};
use std::vec::Vec;
use std::{format, vec};

/// Command-line help of `codegen-model`.
pub const USAGE: &str =
    "usage: cargo xtask codegen-model (--urdf FILE --ee FRAME | --builtin ROBOT) \
[--dynamics] [--name NAME] [--out FILE] [--lock JOINT=VALUE]... [--crate PATH]

  --urdf FILE         URDF to read (relative to the workspace root)
  --ee FRAME          end-effector link; the chain is the root link -> FRAME
  --builtin ROBOT     a built-in model instead of a URDF (sarcos, panda, iiwa)
  --dynamics          write robot-specialised kinematics and dynamics (a type implementing
                      `Dynamics`) instead of the `const` model
  --name NAME         constant name (default: the robot name in upper case)
  --out FILE          write there instead of standard output
  --lock JOINT=VALUE  lock a moving joint off the chain at VALUE (default: all at 0)
  --crate PATH        path of rbd-dynamics in the generated code (default rbd_dynamics;
                      `crate` for models inside rbd-dynamics)";

/// One `codegen-model` invocation.
#[derive(Clone, Debug, PartialEq)]
pub struct Request {
    /// URDF path as given.
    pub urdf: String,
    /// End-effector link.
    pub ee: String,
    /// Constant name; `None`: derived from the robot name.
    pub name: Option<String>,
    /// Output path as given; `None`: standard output.
    pub out: Option<String>,
    /// Joints locked at given values.
    pub locked: Vec<(String, f64)>,
    /// Path of rbd-dynamics in the generated code.
    pub crate_path: String,
    /// A built-in robot as the source instead of a URDF.
    pub builtin: Option<String>,
    /// Write the specialised kinematics and dynamics instead of the `const` model.
    pub dynamics: bool,
}

impl Request {
    /// Parses the flags (everything after `codegen-model`).
    pub fn from_args(args: &[String]) -> Result<Self, String> {
        let mut r = Request {
            urdf: String::new(),
            ee: String::new(),
            name: None,
            out: None,
            locked: vec![],
            crate_path: "rbd_dynamics".to_string(),
            builtin: None,
            dynamics: false,
        };
        let mut it = args.iter();
        while let Some(flag) = it.next() {
            let mut value = || it.next().cloned().ok_or(format!("`{flag}` needs a value"));
            match flag.as_str() {
                "--urdf" => r.urdf = value()?,
                "--ee" => r.ee = value()?,
                "--name" => r.name = Some(value()?),
                "--out" => r.out = Some(value()?),
                "--crate" => r.crate_path = value()?,
                "--builtin" => r.builtin = Some(value()?),
                "--dynamics" => r.dynamics = true,
                "--lock" => {
                    let v = value()?;
                    let (joint, q) =
                        v.split_once('=').ok_or(format!("`--lock {v}`: want JOINT=VALUE"))?;
                    let q: f64 =
                        q.parse().map_err(|_| format!("`--lock {v}`: `{q}` is not a number"))?;
                    r.locked.push((joint.to_string(), q));
                }
                other => return Err(format!("unknown flag `{other}`")),
            }
        }
        match &r.builtin {
            Some(b) if !r.urdf.is_empty() || !r.ee.is_empty() => {
                return Err(format!("`--builtin {b}` replaces `--urdf` and `--ee`"));
            }
            Some(b) if crate::robots::by_name(b).is_none() => {
                return Err(format!("`--builtin {b}`: not a built-in robot (sarcos, panda, iiwa)"));
            }
            Some(_) if !r.dynamics => {
                return Err("`--builtin` needs `--dynamics` (the const model exists)".to_string());
            }
            Some(_) => {}
            None if r.urdf.is_empty() || r.ee.is_empty() => {
                return Err("`--urdf FILE` and `--ee FRAME` (or `--builtin ROBOT`) are required"
                    .to_string());
            }
            None => {}
        }
        if let Some(n) = &r.name {
            if !is_const_name(n) {
                return Err(format!("`--name {n}`: want an upper-case Rust constant name"));
            }
        }
        Ok(r)
    }

    /// The canonical command line that makes this request.
    pub fn command(&self) -> String {
        let mut c = match &self.builtin {
            Some(b) => format!("cargo xtask codegen-model --builtin {b}"),
            None => format!("cargo xtask codegen-model --urdf {} --ee {}", self.urdf, self.ee),
        };
        if self.dynamics {
            c.push_str(" --dynamics");
        }
        if let Some(n) = &self.name {
            let _ = write!(c, " --name {n}");
        }
        for (j, q) in &self.locked {
            let _ = write!(c, " --lock {j}={q}");
        }
        if self.crate_path != "rbd_dynamics" {
            let _ = write!(c, " --crate {}", self.crate_path);
        }
        if let Some(o) = &self.out {
            let _ = write!(c, " --out {o}");
        }
        c
    }

    /// Reads the URDF (`urdf` relative to `base`) and returns the generated source.
    pub fn generate(&self, base: &Path) -> Result<String, LoadError> {
        let desc = match &self.builtin {
            Some(b) => super::gen::builtin(b)?,
            None => {
                let text = super::read_text(&base.join(&self.urdf))?;
                let locked: Vec<(&str, f64)> =
                    self.locked.iter().map(|(j, q)| (j.as_str(), *q)).collect();
                urdf::parse_dyn(&text, &self.ee, &locked)?
            }
        };
        let name = self.name.clone().unwrap_or_else(|| const_name_for(&desc.name));
        if self.dynamics {
            let source = match &self.builtin {
                Some(b) => format!("built-in model `{b}`"),
                None => self.urdf.clone(),
            };
            return super::gen::dynamics_source(
                &desc,
                &name,
                &source,
                &self.crate_path,
                &self.command(),
            );
        }
        let options = Options {
            const_name: &name,
            crate_path: &self.crate_path,
            source: &self.urdf,
            command: &self.command(),
        };
        Ok(rust_source(&desc, &options))
    }
}

/// How to name and document the generated module.
#[derive(Clone, Copy, Debug)]
pub struct Options<'a> {
    /// Name of the constant, e.g. `PANDA` (see [`is_const_name`]).
    pub const_name: &'a str,
    /// Path of the dynamics crate as seen from the generated module: `crate` inside
    /// rbd-dynamics, `rbd_dynamics` elsewhere.
    pub crate_path: &'a str,
    /// Where the description came from, e.g. `tests/fixtures/panda.urdf`.
    pub source: &'a str,
    /// The command that regenerates the file (quoted in the header).
    pub command: &'a str,
}

/// Whether `s` is a valid SCREAMING_SNAKE_CASE constant name.
pub fn is_const_name(s: &str) -> bool {
    let mut chars = s.chars();
    chars.next().is_some_and(|c| c.is_ascii_uppercase() || c == '_')
        && chars.all(|c| c.is_ascii_uppercase() || c.is_ascii_digit() || c == '_')
        && s != "_"
}

/// A constant name derived from a robot name: `lbr_iiwa` -> `LBR_IIWA`.
pub fn const_name_for(robot: &str) -> String {
    let mut s: String = robot
        .chars()
        .map(|c| if c.is_ascii_alphanumeric() { c.to_ascii_uppercase() } else { '_' })
        .collect();
    if !s.starts_with(|c: char| c.is_ascii_uppercase() || c == '_') {
        s.insert(0, '_');
    }
    if s == "_" {
        s.push_str("ROBOT");
    }
    s
}

fn v3(x: &[f64; 3]) -> String {
    std::format!("[{:?}, {:?}, {:?}]", x[0], x[1], x[2])
}

/// Writes a 3x3 matrix field, one row per line when it does not fit on one.
fn m3(out: &mut String, indent: &str, field: &str, m: &[[f64; 3]; 3]) {
    let one = std::format!("{indent}{field}: [{}, {}, {}],", v3(&m[0]), v3(&m[1]), v3(&m[2]));
    if one.len() <= 100 {
        out.push_str(&one);
        out.push('\n');
        return;
    }
    let _ = writeln!(out, "{indent}{field}: [");
    for row in m {
        let _ = writeln!(out, "{indent}    {},", v3(row));
    }
    let _ = writeln!(out, "{indent}],");
}

fn joint(out: &mut String, name: &str, j: &JointSpec) {
    let i = "            ";
    let kind = match j.kind {
        JointType::Revolute => "Revolute",
        JointType::Prismatic => "Prismatic",
    };
    let parent = match j.parent {
        Some(p) => std::format!("Some({p})"),
        None => String::from("None"),
    };
    let _ = writeln!(out, "        // {name:?}");
    let _ = writeln!(out, "        JointSpec {{");
    let _ = writeln!(out, "{i}kind: JointType::{kind},");
    let _ = writeln!(out, "{i}axis: {},", v3(&j.axis));
    let _ = writeln!(out, "{i}parent: {parent},");
    let _ = writeln!(out, "{i}xyz: {},", v3(&j.xyz));
    m3(out, i, "rot", &j.rot);
    let _ = writeln!(out, "{i}mass: {:?},", j.mass);
    let _ = writeln!(out, "{i}com: {},", v3(&j.com));
    m3(out, i, "inertia_com", &j.inertia_com);
    let _ = writeln!(out, "{i}q_min: {:?},", j.q_min);
    let _ = writeln!(out, "{i}q_max: {:?},", j.q_max);
    let _ = writeln!(out, "{i}qd_max: {:?},", j.qd_max);
    let _ = writeln!(out, "{i}tau_max: {:?},", j.tau_max);
    let _ = writeln!(out, "{i}viscous: {:?},", j.viscous);
    let _ = writeln!(out, "        }},");
}

/// The Rust source of a module holding `desc` as constants (see the module docs).
pub fn rust_source(desc: &DynDescription, opt: &Options<'_>) -> String {
    let (name, n) = (opt.const_name, desc.joints.len());
    let mut out = String::new();
    let _ = writeln!(
        out,
        "//! Robot {:?} from `{}`, end-effector frame {:?}, {n} joints.",
        desc.name, opt.source, desc.ee_name
    );
    let _ = writeln!(out, "//!");
    let _ = writeln!(out, "//! Generated by `{}`.", opt.command);
    let _ = writeln!(
        out,
        "//! Do not edit: a test regenerates this file and compares it byte for byte."
    );
    let _ = writeln!(out, "use {}::{{JointSpec, ModelSpec}};", opt.crate_path);
    let _ = writeln!(out, "use spatial_algebra::JointType;");
    let _ = writeln!(out);
    let _ = writeln!(out, "/// Names of the joints of [`{name}`], base first.");
    let _ = writeln!(out, "#[rustfmt::skip]");
    let _ = writeln!(out, "pub const {name}_JOINT_NAMES: [&str; {n}] = [");
    for jn in &desc.joint_names {
        let _ = writeln!(out, "    {jn:?},");
    }
    let _ = writeln!(out, "];");
    let _ = writeln!(out);
    let _ = writeln!(out, "/// Name of the end-effector frame of [`{name}`].");
    let _ = writeln!(out, "#[rustfmt::skip]");
    let _ = writeln!(out, "pub const {name}_EE_NAME: &str = {:?};", desc.ee_name);
    let _ = writeln!(out);
    let _ = writeln!(
        out,
        "/// Robot {:?}: joints base first, end-effector frame {:?}.",
        desc.name, desc.ee_name
    );
    let _ = writeln!(out, "#[rustfmt::skip]");
    // The numbers are data from the file: a value near a constant like 1/sqrt(2) is not one.
    let _ = writeln!(out, "#[allow(clippy::approx_constant)]");
    let _ = writeln!(out, "pub const {name}: ModelSpec<{n}> = ModelSpec {{");
    let _ = writeln!(out, "    joints: [");
    for (k, j) in desc.joints.iter().enumerate() {
        joint(&mut out, desc.joint_names.get(k).map_or("", |s| s.as_str()), j);
    }
    let _ = writeln!(out, "    ],");
    let _ = writeln!(out, "    gravity: {},", v3(&desc.gravity));
    let _ = writeln!(out, "    ee_parent: {},", desc.ee_parent);
    let _ = writeln!(out, "    ee_xyz: {},", v3(&desc.ee_xyz));
    m3(&mut out, "    ", "ee_rot", &desc.ee_rot);
    let _ = writeln!(out, "}};");
    out
}
