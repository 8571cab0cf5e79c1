//! The image's run under QEMU with the instruction-count plugin (`tools/qemu-insn/count.sh`)
//! and the parsing of what it printed: the image's `case` lines on stdout, the plugin's
//! probe windows on stderr.
use super::tools::output;
use std::path::Path;
use std::process::Command;

/// One `case` line of the image's output, with its probe windows.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Case {
    pub controller: u64,
    pub m: u64,
    pub ticks: u64,
    pub mismatches: u64,
    /// Ticks with a torque whose `f32` bits differ from the host's.
    pub inexact: u64,
    pub max_rel_e9: u64,
    pub stack: u64,
    /// The torque-loop case (a `torque` line: `TorqueLoops<f32, 7>`, no controller).
    pub torque: bool,
    pub insns: Vec<u64>,
}

impl Case {
    pub fn max_insns(&self) -> u64 {
        self.insns.iter().copied().max().unwrap_or(0)
    }
    pub fn mean_insns(&self) -> u64 {
        self.insns.iter().sum::<u64>() / (self.insns.len().max(1) as u64)
    }
}

/// `key=value` of a line.
pub(super) fn field(line: &str, key: &str) -> Option<u64> {
    line.split_whitespace().find_map(|w| w.strip_prefix(key)?.strip_prefix('=')?.parse().ok())
}

/// What the run printed: the cases (controllers, then the dynamics-only case with
/// `controller = 0`), the stack summary and the verdict line.
#[derive(Debug, Default, PartialEq)]
pub struct Run {
    pub m: u64,
    pub frames: u64,
    pub cases: Vec<Case>,
    pub stack_image: u64,
    pub stack_init: u64,
    pub ok: bool,
}

/// Parses the image's stdout and the plugin's stderr; windows go to the cases in order.
pub fn parse(stdout: &str, stderr: &str) -> Result<Run, String> {
    let mut run = Run::default();
    for line in stdout.lines() {
        if line.starts_with("taskspace-firmware ") {
            run.m = field(line, "m").unwrap_or(0);
            run.frames = field(line, "frames").unwrap_or(0);
        } else if line.starts_with("case ")
            || line.starts_with("dynamics ")
            || line.starts_with("torque ")
        {
            let get = |k| field(line, k).unwrap_or(0);
            // An image that does not report exactness must not pass as bit-identical.
            let inexact = match field(line, "inexact") {
                Some(n) => n,
                None if !line.starts_with("dynamics ") => {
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
                torque: line.starts_with("torque "),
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

/// Runs `elf` under the plugin (the firmware workspace `dir` holds `count.sh`), echoing the
/// image's output; what it printed, and whether it exited with success.
pub fn count(dir: &Path, elf: &Path) -> Result<(Run, bool), String> {
    let counted = output(
        Command::new("sh").arg(dir.join("tools/qemu-insn/count.sh")).arg(elf),
        "qemu-system-arm through count.sh",
    )?;
    let (stdout, stderr) =
        (String::from_utf8_lossy(&counted.stdout), String::from_utf8_lossy(&counted.stderr));
    print!("{stdout}");
    Ok((parse(&stdout, &stderr)?, counted.status.success()))
}

#[cfg(test)]
pub mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;

    /// An image's output with one controller case and the dynamics-only case (also read by
    /// the report's tests).
    pub const OUT: &str = "taskspace-firmware m=6 frames=2 tolerance_e9=100000
case controller=5 m=6 ticks=2 mismatches=0 inexact=1 max_rel_e9=7 stack=3000 status=0 healthy=1
dynamics ticks=1 stack=300 healthy=1
stack image=9000 init=2000
result ok
";
    /// The plugin's windows for [`OUT`].
    pub const ERR: &str = "insncount: window 0: insns=100 est_m4_cycles=1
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
    }

    #[test]
    fn a_torque_line_is_the_torque_case() {
        let out = "taskspace-firmware m=0 frames=8 tolerance_e9=100000\n\
                   torque joints=7 ticks=2 mismatches=0 inexact=0 max_rel_e9=0 stack=76 status=0 healthy=1\n\
                   stack image=600 init=148\nresult ok\n";
        let err = "insncount: window 0: insns=1300 est_m4_cycles=1\n\
                   insncount: window 1: insns=1310 est_m4_cycles=1\n";
        let run = parse(out, err).unwrap();
        assert!(run.ok && run.cases.len() == 1 && run.cases[0].torque);
        assert_eq!((run.cases[0].controller, run.cases[0].max_insns()), (0, 1310));
        assert!(parse(&out.replace(" inexact=0", ""), err).is_err(), "exactness must be reported");
    }

    #[test]
    fn window_count_must_match_the_ticks() {
        assert!(parse(OUT, "insncount: window 0: insns=100 est_m4_cycles=1\n").is_err());
        assert!(parse(&OUT.replace("result ok\n", ""), ERR).is_ok_and(|r| !r.ok));
    }
}
