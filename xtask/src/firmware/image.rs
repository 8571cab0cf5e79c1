//! One measured image: its run under QEMU ([`super::qemu`]) and its sections
//! ([`super::size`]).
use super::qemu::{self, Run};
use super::size::{self, Sizes};
use std::path::Path;

/// One image's run and sections.
#[derive(Debug, Default, PartialEq)]
pub struct Image {
    /// Whether it holds one controller only.
    pub single: bool,
    /// Whether its servo loop runs the momentum observer and collision detection.
    pub contact: bool,
    /// Whether it was built with the generic algorithms for comparison (`generic-model`).
    pub generic: bool,
    pub run: Run,
    pub sizes: Sizes,
    /// Software double-precision routines linked into the image (see [`size::soft_double`]).
    pub soft_double: Vec<String>,
}

impl Image {
    /// The task dimension the image reported.
    pub fn m(&self) -> u64 {
        self.run.m
    }

    /// Whether it is the torque-loop image.
    pub fn is_torque(&self) -> bool {
        self.run.cases.iter().any(|c| c.torque)
    }

    pub fn label(&self) -> String {
        if self.is_torque() {
            return "torque loops".to_string();
        }
        let generic = if self.generic { ", generic model" } else { "" };
        let contact = if self.contact { ", collision detection" } else { "" };
        match (self.single, self.run.cases.first()) {
            (true, Some(c)) => format!("c{}, m = {}{contact}{generic}", c.controller, self.run.m),
            _ => format!("m = {}{generic}", self.run.m),
        }
    }
}

/// Runs one image under the plugin and reads its sections; whether it exited with success
/// and reported `result ok`.
pub fn measure(dir: &Path, elf: &Path) -> Result<(Image, bool), String> {
    let (run, exited_ok) = qemu::count(dir, elf)?;
    let (sizes, soft_double) = size::read(elf)?;
    let ok = exited_ok && run.ok;
    Ok((Image { run, sizes, soft_double, ..Image::default() }, ok))
}
