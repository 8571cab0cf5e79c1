//! What `cargo xtask test` needs from outside the workspace, and what it does about each.
//!
//! - **Rust parts** (`rust-toolchain.toml`'s `components` and `targets`): installed with
//!   `rustup` when missing. rustup installs them with a toolchain it installs, but not into
//!   a toolchain that is already there, which is the usual state of a fresh machine.
//! - **System packages** (QEMU, the ARM binutils, a C compiler for the instruction-count
//!   plugin, python3 with venv): named, never installed, since that needs the system's
//!   package manager and its privileges. [`Missing::install_line`] is the one line printed
//!   at the start, and the steps that need a missing package are skipped (an error under
//!   `CI`) and listed in the summary.
use crate::cargo::root;
use std::process::Command;

/// The parts of `rust-toolchain.toml` that rustup can add.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Toolchain {
    /// `channel`, e.g. `1.95.0`.
    pub channel: String,
    /// `components`, e.g. `rustfmt`, `clippy`.
    pub components: Vec<String>,
    /// `targets`, e.g. `thumbv7em-none-eabihf`.
    pub targets: Vec<String>,
}

/// The strings of a one-line TOML array `["a", "b"]`.
fn string_array(value: &str) -> Vec<String> {
    let inner = value.trim().trim_start_matches('[').trim_end_matches(']');
    inner
        .split(',')
        .map(|s| s.trim().trim_matches('"'))
        .filter(|s| !s.is_empty())
        .map(String::from)
        .collect()
}

impl Toolchain {
    /// Reads the `[toolchain]` table's `channel`, `components` and `targets` (one line each,
    /// as the file writes them).
    pub fn parse(text: &str) -> Result<Self, String> {
        let mut tc = Self::default();
        for line in text.lines() {
            let Some((key, value)) = line.split_once('=') else { continue };
            match key.trim() {
                "channel" => tc.channel = value.trim().trim_matches('"').to_string(),
                "components" => tc.components = string_array(value),
                "targets" => tc.targets = string_array(value),
                _ => {}
            }
        }
        if tc.channel.is_empty() {
            return Err("rust-toolchain.toml: no `channel`".into());
        }
        Ok(tc)
    }

    /// The workspace's `rust-toolchain.toml`.
    pub fn workspace() -> Result<Self, String> {
        let path = root().join("rust-toolchain.toml");
        let text =
            std::fs::read_to_string(&path).map_err(|e| format!("{}: {e}", path.display()))?;
        Self::parse(&text)
    }
}

/// The names `rustup LIST --installed` prints for the toolchain, without the host suffix
/// that components carry (`clippy-x86_64-unknown-linux-gnu`).
fn rustup_installed(channel: &str, what: &str) -> Result<Vec<String>, String> {
    let out = Command::new("rustup")
        .args([what, "list", "--installed", "--toolchain", channel])
        .output()
        .map_err(|e| format!("could not start `rustup`: {e}"))?;
    if !out.status.success() {
        return Err(format!(
            "`rustup {what} list --toolchain {channel}` failed: {}",
            String::from_utf8_lossy(&out.stderr).trim()
        ));
    }
    Ok(String::from_utf8_lossy(&out.stdout).lines().map(|l| l.trim().to_string()).collect())
}

/// Whether `name` is in rustup's installed list (components are listed as `name-HOST`).
fn listed(installed: &[String], name: &str) -> bool {
    installed.iter().any(|l| l == name || l.strip_prefix(name).is_some_and(|r| r.starts_with('-')))
}

/// Adds the components and targets of `tc` that the toolchain lacks; what it added.
pub fn ensure_rust(tc: &Toolchain) -> Result<Vec<String>, String> {
    let mut added = Vec::new();
    for (what, names) in [("component", &tc.components), ("target", &tc.targets)] {
        let installed = rustup_installed(&tc.channel, what)?;
        let missing: Vec<&str> =
            names.iter().map(String::as_str).filter(|n| !listed(&installed, n)).collect();
        if missing.is_empty() {
            continue;
        }
        println!("rustup {what} add --toolchain {} {}", tc.channel, missing.join(" "));
        let status = Command::new("rustup")
            .args([what, "add", "--toolchain", &tc.channel])
            .args(&missing)
            .status()
            .map_err(|e| format!("could not start `rustup`: {e}"))?;
        if !status.success() {
            return Err(format!("`rustup {what} add {}` failed ({status})", missing.join(" ")));
        }
        added.extend(missing.iter().map(|m| m.to_string()));
    }
    Ok(added)
}

/// A system package and the command whose success shows it is there.
struct Package {
    /// Debian's name.
    name: &'static str,
    /// Program and arguments that succeed when it is installed.
    probe: &'static [&'static str],
}

/// What the Python package's tests need: python3 that can make a virtual environment (on
/// Debian, `venv` without `ensurepip` is what a missing python3-venv leaves).
const PYTHON: [Package; 1] =
    [Package { name: "python3-venv", probe: &["python3", "-c", "import venv, ensurepip"] }];

fn installed(p: &Package) -> bool {
    let (program, args) = (p.probe[0], &p.probe[1..]);
    Command::new(program).args(args).output().is_ok_and(|o| o.status.success())
}

/// The system packages that are missing, per step.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Missing {
    /// For the firmware in QEMU.
    pub firmware: Vec<&'static str>,
    /// For the Python package.
    pub python: Vec<&'static str>,
}

impl Missing {
    /// Probes the machine (the firmware's tools are [`crate::firmware::missing_packages`]'s).
    pub fn probe() -> Self {
        let python = PYTHON.iter().filter(|p| !installed(p)).map(|p| p.name).collect();
        Self { firmware: crate::firmware::missing_packages(), python }
    }

    /// The one line that installs everything missing, or `None` if nothing is.
    pub fn install_line(&self, root_user: bool) -> Option<String> {
        let all: Vec<&str> = self.firmware.iter().chain(&self.python).copied().collect();
        if all.is_empty() {
            return None;
        }
        let sudo = if root_user { "" } else { "sudo " };
        Some(format!(
            "missing system packages: {0}; install them with: {sudo}apt-get install -y {0} \
             (until then the steps that need them are skipped)",
            all.join(" ")
        ))
    }
}

/// Whether this process runs as root (so the install line needs no `sudo`).
pub fn is_root() -> bool {
    Command::new("id")
        .arg("-u")
        .output()
        .is_ok_and(|o| String::from_utf8_lossy(&o.stdout).trim() == "0")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_the_workspace_toolchain_file() {
        let tc = Toolchain::workspace().unwrap_or_default();
        assert_eq!(tc.channel, "1.95.0");
        assert_eq!(tc.components, ["rustfmt", "clippy"]);
        assert_eq!(tc.targets, ["thumbv7em-none-eabihf"]);
    }

    #[test]
    fn a_file_without_channel_is_an_error() {
        assert!(Toolchain::parse("[toolchain]\ntargets = [\"x\"]\n").is_err());
    }

    #[test]
    fn components_match_with_and_without_host_suffix() {
        let installed =
            ["clippy-x86_64-unknown-linux-gnu".to_string(), "thumbv7em-none-eabihf".into()];
        assert!(listed(&installed, "clippy"));
        assert!(listed(&installed, "thumbv7em-none-eabihf"));
        assert!(!listed(&installed, "rustfmt"));
        // A prefix of another name is not that name.
        assert!(!listed(&installed, "clip"));
    }

    #[test]
    fn one_install_line_names_every_missing_package() {
        let m = Missing { firmware: vec!["qemu-system-arm", "gcc"], python: vec!["python3-venv"] };
        let line = m.install_line(false).unwrap_or_default();
        assert!(
            line.contains("sudo apt-get install -y qemu-system-arm gcc python3-venv"),
            "{line}"
        );
        assert!(!m.install_line(true).unwrap_or_default().contains("sudo"));
        assert_eq!(Missing::default().install_line(false), None);
    }
}
