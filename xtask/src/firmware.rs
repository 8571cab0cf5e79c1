//! `cargo xtask firmware`: builds the Cortex-M4F images (`firmware/`, its own workspace),
//! runs them under `qemu-system-arm` (`mps2-an386`) with the instruction-count plugin, and
//! reports instructions per tick, stack, flash and RAM in `results/firmware.{md,csv}`.
//!
//! Steps: (1) `cargo build --release --features panic-never`: the two images, one per task
//! dimension (`taskspace-firmware-m3`, `taskspace-firmware-m6`, each with all eight controllers),
//! and the single-controller image `taskspace-firmware-c5-m6` (controller 5 at `M = 6`),
//! linked against a panic handler that does not exist, so the build fails if any panic
//! path is reachable in any; (2) `tools/qemu-insn/count.sh` runs each image: its
//! semihosting output says per case (controller) whether the torques matched the host's
//! and how much stack a tick took, the plugin prints one count per tick between
//! `probe_start` and `probe_stop`; (3) `arm-none-eabi-size -A` gives each image's sections.
//! Errors: a build or link failure, a torque mismatch (an image exits non-zero), a failed
//! run. With `--strict` also the enforced budgets of [`crate::firmware_budgets`] (where the
//! limits and targets are, as data); without, they are reported as PASS/FAIL.
use crate::cargo::root;
use crate::firmware_budgets::{self as budgets, Measured};
use std::path::Path;
use std::process::Command;

/// Host tools the command needs (Debian: qemu-system-arm, binutils-arm-none-eabi, gcc).
pub const TOOLS: [&str; 4] = ["qemu-system-arm", "arm-none-eabi-nm", "arm-none-eabi-size", "gcc"];
/// The images: binary suffix, task dimension, whether it holds one controller only.
const IMAGES: [(&str, u64, bool); 3] = [("m3", 3, false), ("m6", 6, false), ("c5-m6", 6, true)];

/// Whether `tool` runs (found on `PATH`).
pub fn have(tool: &str) -> bool {
    Command::new(tool).arg("--version").output().is_ok_and(|o| o.status.success())
}

/// The tools of [`TOOLS`] that are missing.
pub fn missing_tools() -> Vec<&'static str> {
    TOOLS.iter().copied().filter(|t| !have(t)).collect()
}

/// One `case` line of the image's output, with its probe windows.
#[derive(Clone, Debug, Default, PartialEq)]
struct Case {
    controller: u64,
    m: u64,
    ticks: u64,
    mismatches: u64,
    /// Ticks with a torque whose `f32` bits differ from the host's.
    inexact: u64,
    max_rel_e9: u64,
    stack: u64,
    insns: Vec<u64>,
}

impl Case {
    fn max_insns(&self) -> u64 {
        self.insns.iter().copied().max().unwrap_or(0)
    }
    fn mean_insns(&self) -> u64 {
        self.insns.iter().sum::<u64>() / (self.insns.len().max(1) as u64)
    }
}

/// `key=value` of a line.
fn field(line: &str, key: &str) -> Option<u64> {
    line.split_whitespace().find_map(|w| w.strip_prefix(key)?.strip_prefix('=')?.parse().ok())
}

/// What the run printed: the cases (controllers, then the dynamics-only case with
/// `controller = 0`), the stack summary and the verdict line.
#[derive(Debug, Default, PartialEq)]
struct Run {
    m: u64,
    frames: u64,
    cases: Vec<Case>,
    stack_image: u64,
    stack_init: u64,
    ok: bool,
}

/// Parses the image's stdout and the plugin's stderr; windows go to the cases in order.
fn parse(stdout: &str, stderr: &str) -> Result<Run, String> {
    let mut run = Run::default();
    for line in stdout.lines() {
        if line.starts_with("taskspace-firmware ") {
            run.m = field(line, "m").unwrap_or(0);
            run.frames = field(line, "frames").unwrap_or(0);
        } else if line.starts_with("case ") || line.starts_with("dynamics ") {
            let get = |k| field(line, k).unwrap_or(0);
            // An image that does not report exactness must not pass as bit-identical.
            let inexact = match field(line, "inexact") {
                Some(n) => n,
                None if line.starts_with("case ") => {
                    return Err(format!("the image's `case` line has no `inexact=`: {line}"))
                }
                None => 0,
            };
            run.cases.push(Case {
                controller: get("controller"),
                m: get("m"),
                ticks: get("ticks"),
                mismatches: get("mismatches"),
                inexact,
                max_rel_e9: get("max_rel_e9"),
                stack: get("stack"),
                insns: Vec::new(),
            });
        } else if line.starts_with("stack ") {
            run.stack_image = field(line, "image").unwrap_or(0);
            run.stack_init = field(line, "init").unwrap_or(0);
        } else if line == "result ok" {
            run.ok = true;
        }
    }
    let windows: Vec<u64> = stderr
        .lines()
        .filter(|l| l.starts_with("insncount: window"))
        .filter_map(|l| field(l, "insns"))
        .collect();
    let expected: u64 = run.cases.iter().map(|c| c.ticks).sum();
    if run.cases.is_empty() || windows.len() as u64 != expected {
        return Err(format!(
            "the image printed {} cases with {expected} ticks but the plugin counted {} windows",
            run.cases.len(),
            windows.len()
        ));
    }
    let mut rest = windows.as_slice();
    for c in &mut run.cases {
        let (mine, tail) = rest.split_at(c.ticks as usize);
        c.insns = mine.to_vec();
        rest = tail;
    }
    Ok(run)
}

/// Flash and RAM of an ELF from `arm-none-eabi-size -A` (bytes), and the share of the
/// embedded test vector (`frames::*` symbols, from `arm-none-eabi-nm -S`).
#[derive(Debug, Default, PartialEq)]
struct Sizes {
    text: u64,
    rodata: u64,
    data: u64,
    bss: u64,
    test_vector: u64,
}

impl Sizes {
    fn flash(&self) -> u64 {
        self.text + self.rodata + self.data
    }
    fn ram(&self) -> u64 {
        self.data + self.bss
    }
}

fn parse_sizes(out: &str) -> Sizes {
    let mut s = Sizes::default();
    for line in out.lines() {
        let mut w = line.split_whitespace();
        let (Some(name), Some(size)) = (w.next(), w.next().and_then(|x| x.parse::<u64>().ok()))
        else {
            continue;
        };
        match name {
            ".vector_table" | ".text" => s.text += size,
            ".rodata" => s.rodata += size,
            ".data" => s.data += size,
            ".bss" | ".uninit" => s.bss += size,
            _ => {}
        }
    }
    s
}

/// Total size of the symbols of module `frames` in `nm -S -C` output.
fn test_vector_bytes(nm: &str) -> u64 {
    nm.lines()
        .filter(|l| l.contains("taskspace_firmware::frames::"))
        .filter_map(|l| u64::from_str_radix(l.split_whitespace().nth(1)?, 16).ok())
        .sum()
}

/// The software double-precision routines (compiler-rt / libgcc names) among the symbols of
/// `nm -S -C` output: the Cortex-M4F's FPU is single precision, so any of them means `f64`
/// arithmetic somewhere in the image.
fn soft_double(nm: &str) -> Vec<String> {
    const ROUTINES: [&str; 22] = [
        "__aeabi_dadd",
        "__aeabi_dsub",
        "__aeabi_drsub",
        "__aeabi_dmul",
        "__aeabi_ddiv",
        "__aeabi_d2f",
        "__aeabi_f2d",
        "__aeabi_d2iz",
        "__aeabi_d2uiz",
        "__aeabi_d2lz",
        "__aeabi_d2ulz",
        "__aeabi_i2d",
        "__aeabi_ui2d",
        "__aeabi_l2d",
        "__aeabi_ul2d",
        "__aeabi_dcmpeq",
        "__aeabi_dcmplt",
        "__aeabi_dcmpun",
        "__adddf3",
        "__muldf3",
        "__divdf3",
        "__extendsfdf2",
    ];
    let mut found: Vec<String> = nm
        .lines()
        .filter_map(|l| l.split_whitespace().last())
        .filter(|name| ROUTINES.contains(name))
        .map(String::from)
        .collect();
    found.sort();
    found.dedup();
    found
}

fn output(cmd: &mut Command, what: &str) -> Result<std::process::Output, String> {
    cmd.output().map_err(|e| format!("could not start {what}: {e}"))
}

/// `cargo ARGS` in the firmware workspace, its target directory pinned to `firmware/target`,
/// with the built-in arm's test vector.
fn firmware_cargo(dir: &Path, args: &[&str]) -> Result<(), String> {
    firmware_cargo_with(dir, args, false)
}

/// [`firmware_cargo`]; `robot`: with the test vector of `firmware/target/robot/frames.rs`
/// (`firmware/build.rs`), whatever the caller's environment says.
pub fn firmware_cargo_with(dir: &Path, args: &[&str], robot: bool) -> Result<(), String> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let mut cmd = Command::new(&cargo);
    cmd.args(args).current_dir(dir).env("CARGO_TARGET_DIR", dir.join("target"));
    if robot {
        cmd.env(ROBOT_ENV, "1");
    } else {
        cmd.env_remove(ROBOT_ENV);
    }
    let status = cmd.status().map_err(|e| format!("could not start `{cargo}`: {e}"))?;
    if status.success() {
        Ok(())
    } else {
        Err(format!("`cargo {}` in firmware/ failed ({status})", args.join(" ")))
    }
}

fn controller_name(n: u64) -> &'static str {
    match n {
        1 => "velocity, integrated",
        2 => "velocity",
        3 => "Hsu-Hauser-Sastry",
        4 => "simplified, M null space",
        5 => "simplified",
        6 => "operational space",
        7 => "decoupling, torque",
        8 => "decoupling, acceleration",
        _ => "compute_all only",
    }
}

/// The switch of `firmware/build.rs` to another arm's test vector.
pub const ROBOT_ENV: &str = "TASKSPACE_FIRMWARE_ROBOT";

/// One image's run and sections.
#[derive(Debug, Default, PartialEq)]
pub struct Image {
    /// Whether it holds one controller only.
    single: bool,
    /// Whether it was built with the generic algorithms for comparison (`generic-model`).
    generic: bool,
    run: Run,
    sizes: Sizes,
    /// Software double-precision routines linked into the image (see [`soft_double`]).
    soft_double: Vec<String>,
}

impl Image {
    /// The task dimension the image reported.
    pub fn m(&self) -> u64 {
        self.run.m
    }

    fn label(&self) -> String {
        let generic = if self.generic { ", generic model" } else { "" };
        match (self.single, self.run.cases.first()) {
            (true, Some(c)) => format!("c{}, m = {}{generic}", c.controller, self.run.m),
            _ => format!("m = {}{generic}", self.run.m),
        }
    }
}

/// The controller cases of the eight-controller images, in table order (m = 3, then m = 6).
fn laws(images: &[Image]) -> impl Iterator<Item = &Case> {
    images
        .iter()
        .filter(|i| !i.single && !i.generic)
        .flat_map(|i| i.run.cases.iter().filter(|c| c.controller > 0))
}

/// The case of the comparison images (generic model) with the controller and `m` of `c`.
fn generic_of<'a>(images: &'a [Image], c: &Case) -> Option<&'a Case> {
    images
        .iter()
        .filter(|i| i.generic)
        .flat_map(|i| &i.run.cases)
        .find(|g| g.controller == c.controller && g.m == c.m)
}

/// The controller cases of every image (the host comparison covers them all).
fn all_laws(images: &[Image]) -> impl Iterator<Item = &Case> {
    images.iter().flat_map(|i| i.run.cases.iter().filter(|c| c.controller > 0))
}

/// What the budgets read, from the images' runs and sections (not the comparison images').
fn measured(images: &[Image]) -> Measured {
    let c5 = laws(images).find(|c| c.controller == 5 && c.m == 6).map_or(0, Case::max_insns);
    let worst = laws(images)
        .filter(|c| c.m == 6)
        .map(|c| (c.controller, c.max_insns()))
        .max_by_key(|w| w.1)
        .unwrap_or_default();
    let shipped = || images.iter().filter(|i| !i.generic);
    let stack = shipped().flat_map(|i| &i.run.cases).map(|c| c.stack).max().unwrap_or(0);
    let flash = |i: &Image| (i.label(), i.sizes.flash());
    Measured {
        insns_c5_m6: c5,
        insns_worst_m6: worst,
        tick_stack: stack,
        soft_double: images.iter().map(|i| i.soft_double.len() as u64).sum(),
        flash_each: shipped().filter(|i| !i.single).map(flash).collect(),
        flash_single: shipped().find(|i| i.single).map(flash),
    }
}

fn csv(images: &[Image]) -> String {
    let mut s = String::from(
        "controller,m,instructions_per_tick,stack_bytes,instructions_per_tick_generic\n",
    );
    for c in laws(images) {
        let generic = generic_of(images, c).map_or(String::new(), |g| g.max_insns().to_string());
        s.push_str(&format!("{},{},{},{},{generic}\n", c.controller, c.m, c.max_insns(), c.stack));
    }
    s
}

/// The host comparison: exact ticks (equal `f32` bits), else the largest relative difference.
fn host_comparison(images: &[Image]) -> String {
    let ticks: u64 = all_laws(images).map(|c| c.ticks).sum();
    let inexact: u64 = all_laws(images).map(|c| c.inexact).sum();
    let worst = all_laws(images).map(|c| c.max_rel_e9).max().unwrap_or(0);
    let mism: u64 = all_laws(images).map(|c| c.mismatches).sum();
    let exactness = if inexact == 0 {
        format!("bit-identical (`f32::to_bits`) at all {ticks} ticks")
    } else {
        let rel =
            if worst == 0 { "below 1e-9".into() } else { format!("{:.1e}", worst as f64 * 1e-9) };
        format!("{inexact} of {ticks} ticks not bit-identical (`f32::to_bits`), largest relative difference {rel}")
    };
    format!(
        "Host vs target torques: {exactness}; tolerance 1e-4 of the tick's largest torque; \
         {mism} mismatching ticks."
    )
}

/// The first paragraphs of `results/firmware.md`.
const INTRO: &str = "# Firmware on a Cortex-M4F (QEMU mps2-an386)\n\n\
         Written by `cargo xtask firmware`. Two images (`firmware/`, `thumbv7em-none-eabihf`, \
         opt-level 3, fat LTO, `panic = \"abort\"`), one per task dimension m = 3 and 6, each \
         with all eight controllers, and a third with controller 5 alone at m = 6, replay \
         recorded sensor frames through the servo loop and check the torques against the \
         host's `f32` results. Instructions are guest \
         instructions counted exactly by a QEMU TCG plugin between `probe_start` and \
         `probe_stop` around each servo tick (sensor read, velocity estimate, controller \
         tick, saturation, actuator write), the maximum over the frames; QEMU has no timing \
         model, so these are instructions, not cycles. Stack: painted below the stack \
         pointer before the ticks, the deepest overwritten word after them (the tick's own \
         call frame included).\n\n";

/// The report of `images`, after the paragraphs `intro`.
pub fn markdown(intro: &str, images: &[Image]) -> String {
    let mut s = String::from(intro);
    let frames = images.first().map_or(0, |i| i.run.frames);
    s.push_str(&format!("Frames per case: {frames}.\n\n"));
    let compare = images.iter().any(|i| i.generic);
    if compare {
        s.push_str(
            "Instructions with the built-in arm's generated kinematics and dynamics (what the \
             images run), and with the generic algorithms (feature `generic-model`, the same \
             images otherwise):\n\n",
        );
        s.push_str("| controller | name | m | instructions per tick (max) | mean | generic model (max) | stack bytes |\n");
        s.push_str("|---|---|---|---|---|---|---|\n");
    } else {
        s.push_str(
            "| controller | name | m | instructions per tick (max) | mean | stack bytes |\n",
        );
        s.push_str("|---|---|---|---|---|---|\n");
    }
    let row = |s: &mut String, c: &Case, g: Option<&Case>, id: String, m: String| {
        let generic = match (compare, g) {
            (true, Some(g)) => format!(" {} |", g.max_insns()),
            (true, None) => " - |".to_string(),
            (false, _) => String::new(),
        };
        s.push_str(&format!(
            "| {id} | {} | {m} | {} | {} |{generic} {} |\n",
            controller_name(c.controller),
            c.max_insns(),
            c.mean_insns(),
            c.stack
        ));
    };
    for c in laws(images) {
        row(&mut s, c, generic_of(images, c), c.controller.to_string(), c.m.to_string());
    }
    for i in images.iter().filter(|i| i.single) {
        for c in &i.run.cases {
            let (id, m) = (c.controller.to_string(), format!("{} (image {})", c.m, i.label()));
            row(&mut s, c, None, id, m);
        }
    }
    for i in images.iter().filter(|i| !i.generic && !i.single) {
        for c in i.run.cases.iter().filter(|c| c.controller == 0) {
            let g = images
                .iter()
                .filter(|g| g.generic && g.run.m == i.run.m)
                .flat_map(|g| g.run.cases.iter().find(|c| c.controller == 0))
                .next();
            row(&mut s, c, g, "-".into(), format!("(image m = {})", i.run.m));
        }
    }
    s.push_str(&format!("\n{}\n\n", host_comparison(images)));
    s.push_str("| image | flash | .text (+ vectors) | .rodata | of which test vector | RAM (.data + .bss) | stack high-water, whole run | stack at the first case |\n");
    s.push_str("|---|---|---|---|---|---|---|---|\n");
    for i in images {
        let z = &i.sizes;
        s.push_str(&format!(
            "| {} | {} | {} | {} | {} | {} | {} | {} |\n",
            i.label(),
            z.flash(),
            z.text,
            z.rodata,
            z.test_vector,
            z.ram(),
            i.run.stack_image,
            i.run.stack_init
        ));
    }
    s.push_str(
        "\nBytes. Flash is `.vector_table + .text + .rodata + .data`; the test vector is the \
         embedded model, frames and host torques; RAM holds the servo loop (a static), the \
         stack comes on top. The whole run's stack high-water is set by the setup of each \
         case (the servo loop, some 6 KB, is built on the stack and moved into its static), \
         not by the ticks. All images are linked against the `panic-never` crate's panic \
         handler, a function that does not exist: they link, so no panic path is reachable \
         anywhere in them.\n\n",
    );
    let doubles: Vec<&str> =
        images.iter().flat_map(|i| i.soft_double.iter().map(String::as_str)).collect();
    s.push_str(&format!(
        "Software double-precision routines (`__aeabi_d*`, `__*df3`, ...) linked: {}. The \
         FPU is single precision, so the `f32` path, tick and setup, runs on it alone.\n\n",
        if doubles.is_empty() { "none".to_string() } else { doubles.join(", ") }
    ));
    s.push_str(&budgets::table(&budgets::checks(&measured(images))));
    s
}

/// `cargo fmt --check` and `cargo clippy -D warnings` (all targets, `panic-never` on) of
/// the firmware workspace, which the workspace-wide checks do not reach. Needs no QEMU.
pub fn lint() -> Result<(), String> {
    let dir = root().join("firmware");
    firmware_cargo(&dir, &["fmt", "--check"])?;
    // With and without `panic-never`: the panic handler exists only without it.
    for features in [&["--features", "panic-never"][..], &[]] {
        let mut args = vec!["clippy", "--release", "--all-targets"];
        args.extend(features);
        args.extend(["--", "-D", "warnings"]);
        firmware_cargo(&dir, &args)?;
    }
    Ok(())
}

/// Builds every image of the firmware workspace `dir` (release, `panic-never`).
pub fn build_images(dir: &Path) -> Result<(), String> {
    firmware_cargo(dir, &["build", "--release", "--features", "panic-never"])
}

/// Runs the whole firmware check; `--strict` makes the budgets errors, `--robot PATH [--ee
/// FRAME]` runs it on another arm ([`crate::firmware_robot`]).
pub fn run(args: &[String]) -> Result<(), String> {
    let (mut strict, mut robot, mut ee) = (false, None, None);
    let mut it = args.iter();
    while let Some(a) = it.next() {
        let mut value = || it.next().cloned().ok_or(format!("`{a}` needs a value"));
        match a.as_str() {
            "--strict" => strict = true,
            "--robot" => robot = Some(value()?),
            "--ee" => ee = Some(value()?),
            other => {
                return Err(format!(
                    "unknown flag `{other}` for `firmware` (known: --strict, --robot, --ee)"
                ))
            }
        }
    }
    let missing = missing_tools();
    if !missing.is_empty() {
        return Err(format!(
            "missing {} (Debian: apt-get install -y qemu-system-arm binutils-arm-none-eabi gcc)",
            missing.join(", ")
        ));
    }
    match (robot, ee) {
        (Some(robot), ee) => crate::firmware_robot::run(&robot, ee.as_deref(), strict),
        (None, Some(_)) => Err("`--ee` needs `--robot PATH`".into()),
        (None, None) => builtin(strict),
    }
}

/// The built-in arm's images: first the comparison images with the generic algorithms, then
/// those with the generated code.
fn builtin(strict: bool) -> Result<(), String> {
    let dir = root().join("firmware");
    let bin = dir.join("target/thumbv7em-none-eabihf/release");
    let mut images = Vec::new();
    let mut failed_runs = Vec::new();
    firmware_cargo(&dir, &["build", "--release", "--features", "panic-never,generic-model"])?;
    for (name, m, _) in IMAGES.iter().filter(|i| !i.2) {
        let elf = bin.join(format!("taskspace-firmware-{name}"));
        let (mut image, ok) = measure(&dir, &elf)?;
        image.generic = true;
        if !ok || image.run.m != *m {
            failed_runs.push(format!("{name} (generic model)"));
        }
        images.push(image);
    }
    build_images(&dir)?;
    for (name, m, single) in IMAGES {
        let elf = bin.join(format!("taskspace-firmware-{name}"));
        let (mut image, ok) = measure(&dir, &elf)?;
        image.single = single;
        if !ok || image.run.m != m {
            failed_runs.push(name.to_string());
        }
        images.push(image);
    }

    report(INTRO, &images, &failed_runs, &root().join("results"), strict)
}

/// Writes `firmware.{md,csv}` of `images` into `out`; an error for a failed run, and with
/// `strict` for a missed enforced budget.
pub fn report(
    intro: &str,
    images: &[Image],
    failed_runs: &[String],
    out: &Path,
    strict: bool,
) -> Result<(), String> {
    let md = markdown(intro, images);
    println!("\n{md}");
    std::fs::create_dir_all(out).map_err(|e| format!("{}: {e}", out.display()))?;
    for (name, text) in [("firmware.md", md.clone()), ("firmware.csv", csv(images))] {
        let p = out.join(name);
        std::fs::write(&p, text).map_err(|e| format!("{}: {e}", p.display()))?;
        println!("wrote {}", p.strip_prefix(root()).unwrap_or(&p).display());
    }
    if !failed_runs.is_empty() {
        return Err(format!(
            "the firmware image(s) {} reported a torque mismatch or a fault (see above)",
            failed_runs.join(", ")
        ));
    }
    let failed = budgets::failures(&budgets::checks(&measured(images)));
    if strict && !failed.is_empty() {
        return Err(format!("budgets exceeded: {}", failed.join("; ")));
    }
    Ok(())
}

/// Runs one image under the plugin and reads its sections; whether it exited with success
/// and reported `result ok`.
pub fn measure(dir: &Path, elf: &Path) -> Result<(Image, bool), String> {
    let counted = output(
        Command::new("sh").arg(dir.join("tools/qemu-insn/count.sh")).arg(elf),
        "qemu-system-arm through count.sh",
    )?;
    let (stdout, stderr) =
        (String::from_utf8_lossy(&counted.stdout), String::from_utf8_lossy(&counted.stderr));
    print!("{stdout}");
    let run = parse(&stdout, &stderr)?;
    let size_out =
        output(Command::new("arm-none-eabi-size").arg("-A").arg(elf), "arm-none-eabi-size")?;
    let mut sizes = parse_sizes(&String::from_utf8_lossy(&size_out.stdout));
    let nm =
        output(Command::new("arm-none-eabi-nm").args(["-S", "-C"]).arg(elf), "arm-none-eabi-nm")?;
    let nm = String::from_utf8_lossy(&nm.stdout);
    sizes.test_vector = test_vector_bytes(&nm);
    let ok = counted.status.success() && run.ok;
    Ok((Image { single: false, generic: false, run, sizes, soft_double: soft_double(&nm) }, ok))
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;

    const OUT: &str = "taskspace-firmware m=6 frames=2 tolerance_e9=100000
case controller=5 m=6 ticks=2 mismatches=0 inexact=1 max_rel_e9=7 stack=3000 status=0 healthy=1
dynamics ticks=1 stack=300 healthy=1
stack image=9000 init=2000
result ok
";
    const ERR: &str = "insncount: window 0: insns=100 est_m4_cycles=1
insncount: window 1: insns=120 est_m4_cycles=1
insncount: window 2: insns=50 est_m4_cycles=1
";

    #[test]
    fn windows_go_to_cases_in_order() {
        let run = parse(OUT, ERR).unwrap();
        assert!(run.ok);
        assert_eq!((run.m, run.frames, run.stack_image, run.stack_init), (6, 2, 9000, 2000));
        assert_eq!(run.cases[0].insns, vec![100, 120]);
        assert_eq!((run.cases[0].max_insns(), run.cases[0].mean_insns()), (120, 110));
        assert_eq!((run.cases[1].controller, run.cases[1].insns.clone()), (0, vec![50]));
        let images = [Image { run, ..Image::default() }];
        assert_eq!(
            csv(&images),
            "controller,m,instructions_per_tick,stack_bytes,instructions_per_tick_generic\n\
             5,6,120,3000,\n"
        );
    }

    #[test]
    fn bit_identity_is_the_bits() {
        let mut images = [Image { run: parse(OUT, ERR).unwrap(), ..Image::default() }];
        let text = host_comparison(&images);
        assert!(
            text.contains("1 of 2 ticks not bit-identical") && text.contains("7.0e-9"),
            "{text}"
        );
        images[0].run.cases[0].inexact = 0;
        assert!(host_comparison(&images).contains("bit-identical (`f32::to_bits`) at all 2"));
        assert!(parse(&OUT.replace(" inexact=1", ""), ERR).is_err(), "exactness must be reported");
    }

    #[test]
    fn window_count_must_match_the_ticks() {
        assert!(parse(OUT, "insncount: window 0: insns=100 est_m4_cycles=1\n").is_err());
        assert!(parse(&OUT.replace("result ok\n", ""), ERR).is_ok_and(|r| !r.ok));
    }

    #[test]
    fn sizes_from_size_a() {
        let s = parse_sizes(
            "taskspace-firmware  :\nsection size addr\n.vector_table 1024 0\n.text 50000 1024\n\
             .rodata 9000 51024\n.data 16 536870912\n.bss 14000 536870928\n.uninit 0 0\n\
             .debug_info 99999 0\nTotal 1\n",
        );
        assert_eq!((s.flash(), s.ram()), (1024 + 50000 + 9000 + 16, 14016));
        let nm =
            "00001000 00000e00 r taskspace_firmware::frames::TAU_M3\n00002000 00000010 T main\n\
                  00003000 00000100 R taskspace_firmware::frames::MODEL\n";
        assert_eq!(test_vector_bytes(nm), 0xe00 + 0x100);
    }

    #[test]
    fn budgets_read_the_images() {
        let run = parse(OUT, ERR).unwrap();
        let small = Sizes { text: 100, ..Sizes::default() };
        let mut images = vec![Image { run, sizes: small, ..Image::default() }];
        let single = Image { single: true, run: parse(OUT, ERR).unwrap(), ..Image::default() };
        images.push(single);
        images[1].sizes.text = 200;
        images[1].run.cases[0].stack = 3100;
        let m = measured(&images);
        assert_eq!((m.insns_c5_m6, m.insns_worst_m6, m.tick_stack), (120, (5, 120), 3100));
        assert_eq!(m.flash_each, [("m = 6".to_string(), 100)]);
        assert_eq!(m.flash_single, Some(("c5, m = 6".to_string(), 200)));
        images[0].soft_double =
            soft_double("0000e174 00000010 t __aeabi_dmul\n00001 T __aeabi_l2f\n");
        assert_eq!(images[0].soft_double, ["__aeabi_dmul"]);
        assert!(
            budgets::failures(&budgets::checks(&measured(&images)))
                .iter()
                .any(|f| f.starts_with("software double")),
            "software f64 is a failure"
        );
        let mut generic =
            Image { generic: true, run: parse(OUT, ERR).unwrap(), ..Image::default() };
        generic.run.cases[0].insns = vec![900, 950];
        generic.run.cases[0].stack = 9000;
        generic.sizes.text = 99_000;
        images.push(generic);
        assert_eq!(measured(&images).tick_stack, 3100, "the comparison images have no budget");
        assert!(csv(&images).ends_with("5,6,120,3000,950\n"));
        images[0].sizes.text = 70_000;
        let md = markdown(INTRO, &images);
        assert!(md.contains("| 5 | simplified | 6 | 120 | 110 | 950 | 3000 |"), "{md}");
        assert!(md.contains("| m = 6, generic model | 99000 |"), "{md}");
        assert!(md.contains("| m = 6 | 70000 |") && md.contains("| c5, m = 6 | 200 |"), "{md}");
        assert!(md.contains("| 5 | simplified | 6 (image c5, m = 6) | 120 | 110 | - |"), "{md}");
    }
}
