//! The firmware's budgets, as data: what is measured, its limit, and whether
//! `cargo xtask firmware --strict` fails on it.
//!
//! The limits ([`Gate::Limit`]) hold and `--strict` enforces them: controller 5 at `M = 6`
//! at most 8,000 instructions per tick, every controller at `M = 6` at most 10,000, the
//! tick's stack at most 2 KiB, no software double precision, each eight-controller image
//! within 64 KiB of flash, the single-controller image within 36 KiB (32 KiB until the
//! servo gained the link-quality monitor and the collision hook and every law the
//! joint-limit terms of its null-space objective), controller 5 at `M = 6` with the momentum
//! observer and collision detection on (the contact image) at most 10,000 instructions per tick
//! and within the 64 KiB of an eight-controller image (the 36 KiB of the single-controller
//! image measure one law alone; the contact image carries the observer, the detector, the
//! reactions and the derivation of the thresholds on top), a sample of the
//! motion generator's six axes at most 800 instructions, its re-plan after a new target at
//! most 120,000 (at the probe's estimated 1.9 cycles per instruction, under 2/3 of one
//! 2 ms tick at 168 MHz). The stretch goals (6,000 instructions for controller 5, 30,000
//! for the motion generator's re-plan, the figure) are only reported. In: the
//! measured values ([`Measured`]); out: one
//! [`Check`] per row of the table in `results/firmware.md`.

/// What a budget bounds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Metric {
    /// Instructions per tick of controller 5 at `M = 6` (eight-controller image).
    InsnsC5M6,
    /// Instructions per tick of the slowest controller at `M = 6`.
    InsnsWorstM6,
    /// The deepest tick stack of every case of every image (bytes).
    TickStack,
    /// Software double-precision routines linked, all images.
    SoftDouble,
    /// Flash of each eight-controller image (bytes).
    FlashEach,
    /// Flash of the single-controller image (bytes).
    FlashSingle,
    /// Instructions of a sample of all axes of the motion probe (6 axes, `f32`).
    MotionSample,
    /// Instructions of the motion probe's re-plan.
    MotionReplan,
    /// Instructions per tick of the seven joint torque loops (torque-loop image).
    InsnsTorque,
    /// Instructions per tick of controller 5 at `M = 6` with collision detection on (contact
    /// image).
    InsnsContact,
    /// Flash of the contact image (bytes).
    FlashContact,
}

/// What `--strict` does with a budget.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Gate {
    /// An error under `--strict`.
    Limit,
    /// Reported only.
    Stretch,
}

impl Gate {
    /// Whether `--strict` fails on a missed budget of this gate.
    pub fn enforced(self) -> bool {
        self == Gate::Limit
    }

    fn label(self) -> &'static str {
        match self {
            Gate::Limit => "limit, enforced",
            Gate::Stretch => "stretch goal, reported",
        }
    }
}

/// One budget: the measured value must be at most `limit`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Budget {
    /// What it bounds.
    pub metric: Metric,
    /// The largest allowed value.
    pub limit: u64,
    /// What `--strict` does with it.
    pub gate: Gate,
}

/// Every budget of the firmware, in the order of the report.
pub const BUDGETS: [Budget; 13] = [
    Budget { metric: Metric::InsnsC5M6, limit: 8_000, gate: Gate::Limit },
    Budget { metric: Metric::InsnsC5M6, limit: 6_000, gate: Gate::Stretch },
    Budget { metric: Metric::InsnsWorstM6, limit: 10_000, gate: Gate::Limit },
    Budget { metric: Metric::TickStack, limit: 2048, gate: Gate::Limit },
    Budget { metric: Metric::SoftDouble, limit: 0, gate: Gate::Limit },
    Budget { metric: Metric::FlashEach, limit: 65_536, gate: Gate::Limit },
    Budget { metric: Metric::FlashSingle, limit: 36_864, gate: Gate::Limit },
    Budget { metric: Metric::InsnsContact, limit: 10_000, gate: Gate::Limit },
    Budget { metric: Metric::FlashContact, limit: 65_536, gate: Gate::Limit },
    Budget { metric: Metric::MotionSample, limit: 800, gate: Gate::Limit },
    Budget { metric: Metric::MotionReplan, limit: MOTION_REPLAN_LIMIT, gate: Gate::Limit },
    Budget { metric: Metric::MotionReplan, limit: MOTION_REPLAN_GOAL, gate: Gate::Stretch },
    Budget { metric: Metric::InsnsTorque, limit: 1_500, gate: Gate::Limit },
];

/// The limit of the motion probe's re-plan (instructions), enforced.
pub const MOTION_REPLAN_LIMIT: u64 = 120_000;

/// The goal for the motion probe's re-plan (instructions), reported only.
pub const MOTION_REPLAN_GOAL: u64 = 30_000;

/// The measured values the budgets read.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Measured {
    /// Controller 5 at `M = 6`, maximum over the frames.
    pub insns_c5_m6: u64,
    /// The slowest controller at `M = 6` (number, maximum over the frames).
    pub insns_worst_m6: (u64, u64),
    /// Deepest tick stack (bytes).
    pub tick_stack: u64,
    /// Software double-precision routines linked, all images.
    pub soft_double: u64,
    /// Flash of each eight-controller image: (label, bytes).
    pub flash_each: Vec<(String, u64)>,
    /// Flash of the single-controller image: (label, bytes), if it was built.
    pub flash_single: Option<(String, u64)>,
    /// The motion probe's slower sample and its re-plan (instructions), if it was run.
    pub motion: Option<(u64, u64)>,
    /// The seven joint torque loops, maximum over the recorded ticks, if that image was run.
    pub insns_torque: Option<u64>,
    /// Controller 5 at `M = 6` with collision detection on, maximum over the frames, if the
    /// contact image was run.
    pub insns_contact: Option<u64>,
    /// Flash of the contact image: (label, bytes), if it was built.
    pub flash_contact: Option<(String, u64)>,
}

/// One row of the budget table.
#[derive(Clone, Debug, PartialEq)]
pub struct Check {
    /// What was measured.
    pub what: String,
    /// The value.
    pub measured: u64,
    /// Its budget.
    pub limit: u64,
    /// What `--strict` does with it.
    pub gate: Gate,
    /// `measured <= limit`.
    pub pass: bool,
}

/// The rows of every budget for the measured values `m`.
pub fn checks(m: &Measured) -> Vec<Check> {
    let mut out = Vec::new();
    for b in BUDGETS {
        let rows: Vec<(String, u64)> = match b.metric {
            Metric::InsnsC5M6 => {
                vec![("instructions per tick, controller 5, m = 6".into(), m.insns_c5_m6)]
            }
            Metric::InsnsWorstM6 => vec![(
                format!(
                    "instructions per tick, every controller at m = 6 (worst: {})",
                    m.insns_worst_m6.0
                ),
                m.insns_worst_m6.1,
            )],
            Metric::TickStack => vec![("tick stack, worst case (bytes)".into(), m.tick_stack)],
            Metric::SoftDouble => vec![(
                "software double-precision routines linked, all images".into(),
                m.soft_double,
            )],
            Metric::FlashEach => m
                .flash_each
                .iter()
                .map(|(l, v)| (format!("flash, {l} with all eight controllers (bytes)"), *v))
                .collect(),
            Metric::FlashSingle => m
                .flash_single
                .iter()
                .map(|(l, v)| (format!("flash, single-controller image {l} (bytes)"), *v))
                .collect(),
            Metric::MotionSample => m
                .motion
                .iter()
                .map(|(s, _)| ("instructions per sample, motion generator, 6 axes".into(), *s))
                .collect(),
            Metric::MotionReplan => m
                .motion
                .iter()
                .map(|(_, r)| ("instructions per re-plan, motion generator, 6 axes".into(), *r))
                .collect(),
            Metric::InsnsTorque => m
                .insns_torque
                .iter()
                .map(|v| ("instructions per torque-loop tick, 7 joints".to_string(), *v))
                .collect(),
            Metric::InsnsContact => m
                .insns_contact
                .iter()
                .map(|v| {
                    let what = "instructions per tick, controller 5, m = 6, observer and \
                                collision detection on";
                    (what.to_string(), *v)
                })
                .collect(),
            Metric::FlashContact => m
                .flash_contact
                .iter()
                .map(|(l, v)| (format!("flash, contact image {l} (bytes)"), *v))
                .collect(),
        };
        for (what, measured) in rows {
            let pass = measured <= b.limit;
            out.push(Check { what, measured, limit: b.limit, gate: b.gate, pass });
        }
    }
    out
}

/// The budget table of `results/firmware.md`.
pub fn table(checks: &[Check]) -> String {
    let mut s = String::from("| budget | measured | limit | | |\n|---|---|---|---|---|\n");
    for c in checks {
        s.push_str(&format!(
            "| {} | {} | {} | {} | {} |\n",
            c.what,
            c.measured,
            c.limit,
            c.gate.label(),
            if c.pass { "PASS" } else { "FAIL" }
        ));
    }
    s
}

/// The missed budgets `--strict` fails on.
pub fn failures(checks: &[Check]) -> Vec<String> {
    checks
        .iter()
        .filter(|c| !c.pass && c.gate.enforced())
        .map(|c| format!("{} = {} > {}", c.what, c.measured, c.limit))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn within() -> Measured {
        Measured {
            insns_c5_m6: 7_000,
            insns_worst_m6: (6, 9_000),
            tick_stack: 2_000,
            soft_double: 0,
            flash_each: vec![("m = 3".into(), 60_000), ("m = 6".into(), 61_000)],
            flash_single: Some(("c5, m = 6".into(), 30_000)),
            motion: Some((600, 100_000)),
            insns_torque: Some(1_400),
            insns_contact: Some(9_500),
            flash_contact: Some(("c5, m = 6, collision detection".into(), 47_000)),
        }
    }

    #[test]
    fn every_budget_has_a_row_and_passes_within() {
        let c = checks(&within());
        assert_eq!(c.len(), BUDGETS.len() + 1, "one flash row per eight-controller image");
        let without = checks(&Measured { insns_torque: None, ..within() });
        assert_eq!(without.len(), c.len() - 1, "no torque row without the torque-loop image");
        let without = checks(&Measured { insns_contact: None, flash_contact: None, ..within() });
        assert_eq!(without.len(), c.len() - 2, "no contact rows without the contact image");
        assert!(c.iter().all(|c| c.pass || c.gate == Gate::Stretch));
        assert!(c.iter().any(|c| !c.pass), "7,000 instructions miss the stretch goal");
        assert!(table(&c).contains("| instructions per re-plan, motion generator, 6 axes | 100000 | 120000 | limit, enforced | PASS |"));
        assert!(table(&c).contains("| instructions per re-plan, motion generator, 6 axes | 100000 | 30000 | stretch goal, reported | FAIL |"));
        assert!(failures(&c).is_empty());
        assert!(table(&c).contains("| flash, m = 6 with all eight controllers (bytes) | 61000 |"));
    }

    #[test]
    fn limits_fail_and_the_stretch_goal_never_does() {
        let mut m = within();
        m.flash_each[1].1 = 70_000;
        assert_eq!(failures(&checks(&m)).len(), 1, "flash is checked per image");
        let mut m = within();
        m.insns_c5_m6 = 8_001;
        m.insns_worst_m6 = (3, 10_001);
        m.tick_stack = 2_049;
        m.flash_single = Some(("c5, m = 6".into(), 36_865));
        m.motion = Some((801, 120_001));
        m.insns_torque = Some(1_501);
        m.insns_contact = Some(10_001);
        m.flash_contact = Some(("c5, m = 6, collision detection".into(), 65_537));
        let f = failures(&checks(&m));
        assert_eq!(f.len(), 9, "{f:?}");
        assert!(f.iter().any(|f| f.contains("observer and collision detection on = 10001")));
        assert!(f.iter().any(|f| f.starts_with("flash, contact image")));
        assert!(f.iter().any(|f| f.starts_with("instructions per sample, motion")));
        assert!(f.iter().any(|f| f.starts_with("instructions per re-plan, motion")));
        assert!(f.iter().any(|f| f.starts_with("instructions per torque-loop tick")));
        assert!(f.iter().any(|f| f.starts_with("tick stack")));
        assert!(f.iter().any(|f| f.starts_with("flash, single-controller image")));
        let mut m = within();
        m.insns_c5_m6 = 6_500;
        let c = checks(&m);
        let missed = c.iter().filter(|c| !c.pass && c.gate == Gate::Stretch).count();
        assert_eq!(missed, 2, "controller 5 and the motion generator's re-plan");
        assert!(failures(&c).is_empty(), "the stretch goals never fail");
    }
}
