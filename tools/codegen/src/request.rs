//! The command line of `cargo xtask codegen-model` (which runs the `codegen-model` binary of
//! this crate): [`USAGE`] documents it, [`Request::from_args`] parses it,
//! [`Request::generate`] reads the URDF (or takes the built-in robot) and writes the `const`
//! model ([`crate::model`]) or the robot-specialised code (`crate::dynamics`), and
//! [`Request::command`] is the canonical command quoted in a generated file's header.
use crate::model::{const_name_for, is_const_name, rust_source, Options};
use core::fmt::Write;
use rbd_dynamics::io::{urdf, LoadError};
use std::path::Path;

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
            Some(b) if rbd_dynamics::robots::by_name(b).is_none() => {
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
            Some(b) => crate::dynamics::builtin(b)?,
            None => {
                let locked: Vec<(&str, f64)> =
                    self.locked.iter().map(|(j, q)| (j.as_str(), *q)).collect();
                urdf::load_dyn(base.join(&self.urdf), &self.ee, &locked)?
            }
        };
        let name = self.name.clone().unwrap_or_else(|| const_name_for(&desc.name));
        if self.dynamics {
            let source = match &self.builtin {
                Some(b) => format!("built-in model `{b}`"),
                None => self.urdf.clone(),
            };
            return crate::dynamics::dynamics_source(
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
