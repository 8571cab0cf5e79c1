//! The motion generator's probe image (`taskspace-firmware-motion`, `taskspace-motion` with
//! `f32` and 6 axes): its run under the plugin, the parsing of its output, its section of
//! `results/firmware.md`.
//!
//! The image has four probe windows: 0 a plan from rest to a target with velocities and
//! accelerations, 1 a sample of all six axes, 2 a re-plan from a mid-motion sample to a
//! moved target (the online target change), 3 a sample of that; it prints `motion
//! duration_ms=.. synchronised=.. result ok|fail` (fail: a plan failed or the sample at the
//! end is not the target). The budgets on the windows are in [`super::budgets`].
use super::budgets::{MOTION_REPLAN_GOAL, MOTION_REPLAN_LIMIT};
use super::qemu::field;
use super::tools::output;
use std::path::Path;
use std::process::Command;

/// The image's binary name.
pub const BIN: &str = "taskspace-firmware-motion";

/// The probe's windows and verdict.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Probe {
    /// Instructions of the plan from rest (window 0).
    pub plan: u64,
    /// Instructions of the samples (windows 1 and 3).
    pub samples: [u64; 2],
    /// Instructions of the re-plan (window 2).
    pub replan: u64,
    /// The re-plan's duration (ms) and whether it was synchronised.
    pub duration_ms: u64,
    pub synchronised: bool,
    /// `result ok` was printed.
    pub ok: bool,
}

impl Probe {
    /// The slower of the two samples.
    pub fn sample(&self) -> u64 {
        self.samples[0].max(self.samples[1])
    }
}

/// Parses the image's stdout and the plugin's stderr (exactly four windows).
pub fn parse(stdout: &str, stderr: &str) -> Result<Probe, String> {
    let w: Vec<u64> = stderr
        .lines()
        .filter(|l| l.starts_with("insncount: window"))
        .filter_map(|l| field(l, "insns"))
        .collect();
    let [plan, s0, replan, s1] = w[..] else {
        return Err(format!("the motion probe needs 4 windows, the plugin counted {}", w.len()));
    };
    let line = stdout.lines().find(|l| l.starts_with("motion ")).unwrap_or("");
    Ok(Probe {
        plan,
        samples: [s0, s1],
        replan,
        duration_ms: field(line, "duration_ms").unwrap_or(0),
        synchronised: field(line, "synchronised") == Some(1),
        ok: line.ends_with("result ok"),
    })
}

/// Runs `elf` under the plugin (`dir` is the firmware workspace), echoing its output; the
/// probe, and whether the image exited with success and said `result ok`.
pub fn count(dir: &Path, elf: &Path) -> Result<(Probe, bool), String> {
    let counted = output(
        Command::new("sh").arg(dir.join("tools/qemu-insn/count.sh")).arg(elf),
        "qemu-system-arm through count.sh (motion probe)",
    )?;
    let (stdout, stderr) =
        (String::from_utf8_lossy(&counted.stdout), String::from_utf8_lossy(&counted.stderr));
    print!("{stdout}");
    let probe = parse(&stdout, &stderr)?;
    let ok = probe.ok && counted.status.success();
    Ok((probe, ok))
}

/// The section of `results/firmware.md`.
pub fn section(p: &Probe) -> String {
    format!(
        "Motion generator (`{BIN}`: `taskspace-motion`, `f32`, 6 axes, linked with \
         `panic-never` too), instructions per call:\n\n\
         | call | instructions |\n|---|---|\n\
         | plan, rest to a target with velocities and accelerations | {} |\n\
         | sample of all six axes | {} |\n\
         | re-plan from a mid-motion sample to a moved target | {} |\n\
         | sample of all six axes after it | {} |\n\n\
         The re-plan's motion lasts {} ms{}. The sample is a limit per tick, the re-plan's \
         {MOTION_REPLAN_LIMIT} instructions a limit (enforced by `--strict`) and its \
         {MOTION_REPLAN_GOAL} instructions (the issue's figure) a goal, reported: {}.\n\n",
        p.plan,
        p.samples[0],
        p.replan,
        p.samples[1],
        p.duration_ms,
        if p.synchronised { ", all axes synchronised" } else { ", not synchronised" },
        if p.replan <= MOTION_REPLAN_GOAL {
            "met"
        } else {
            "not met (each step-1 family's residual polynomial is fitted from end positions \
             integrated at its Chebyshev nodes, in both directions, and the synchronising \
             step 2 brackets its plateau residual from nine samples; residual coefficients in \
             closed form and a bracket of the plateau velocity from analytic bounds would \
             remove most of those integrations)"
        },
    )
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;

    const ERR: &str = "insncount: window 0: insns=1000 est_m4_cycles=1
insncount: window 1: insns=500 est_m4_cycles=1
insncount: window 2: insns=2000 est_m4_cycles=1
insncount: window 3: insns=510 est_m4_cycles=1
";

    #[test]
    fn four_windows_in_order() {
        let p = parse("motion duration_ms=825 synchronised=1 result ok\n", ERR).unwrap();
        assert_eq!((p.plan, p.samples, p.replan, p.sample()), (1000, [500, 510], 2000, 510));
        assert!(p.ok && p.synchronised && p.duration_ms == 825);
        assert!(
            section(&p).contains("| re-plan from a mid-motion sample to a moved target | 2000 |")
        );
        let fail = parse("motion duration_ms=825 synchronised=0 result fail\n", ERR).unwrap();
        assert!(!fail.ok && !fail.synchronised);
        assert!(parse("result ok\n", "insncount: window 0: insns=1 est_m4_cycles=1\n").is_err());
    }
}
