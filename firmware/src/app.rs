//! One image's whole run: every case at its task dimension `M`, one line each over
//! semihosting, and the verdict.
//!
//! Output (integers only; the plugin's instruction counts come separately, one window per
//! tick in the order of the `case` lines):
//!
//! ```text
//! taskspace-firmware m=6 frames=8 tolerance_e9=100000
//! case controller=1 m=6 ticks=8 mismatches=0 inexact=0 max_rel_e9=0 stack=1234 status=8 healthy=1
//! ...
//! dynamics ticks=8 stack=456 healthy=1
//! stack image=5678 init=1234
//! result ok
//! ```
use crate::replay::{self, Arm, Servo, N};
use crate::single::Only;
use crate::{frames, report::Out, stack};
use core::mem::MaybeUninit;
use cortex_m_semihosting::debug;
use taskspace_servo::ServoLoop;

/// Runs and reports every case at task dimension `M`; whether all torques matched the
/// host's and every tick ran the control law.
pub fn run<const M: usize>(slot: &mut MaybeUninit<Servo<M>>) -> bool {
    let init = header(M);
    report(init, &replay::run_all::<M>(&frames::MODEL, slot))
}

/// Runs and reports controller `C` alone at task dimension `M` (the single-controller
/// image: no other law, no dynamics-only case).
pub fn run_single<const C: u8, const M: usize>(
    slot: &mut MaybeUninit<ServoLoop<f32, N, Only<C, M>, Arm>>,
) -> bool {
    let init = header(M);
    let model = &frames::MODEL;
    let host = replay::host_torques::<M>().and_then(|h| h.get(usize::from(C) - 1).copied());
    let case = match host {
        Some(host) => {
            replay::run_case::<_, _, M>(slot, model, Only::<C, M>::KIND, Only, Some, host).0
        }
        None => replay::CaseResult { controller: C, m: M as u8, ..Default::default() },
    };
    report(init, &[case])
}

/// Runs and reports controller `C` alone at task dimension `M` with collision detection on
/// (the contact image, [`crate::contact`]).
pub fn run_contact<const C: u8, const M: usize>(
    slot: &mut MaybeUninit<crate::contact::Servo<C, M>>,
) -> bool {
    let init = header(M);
    report(init, &[crate::contact::run(slot)])
}

/// Runs and reports the torque-loop image: one `torque` line, the stack summary, the
/// verdict; whether every current matched the host's.
pub fn run_torque(slot: &mut MaybeUninit<crate::torque::Loops>) -> bool {
    let init = header(0);
    let r = crate::torque::run(slot);
    let mut out = Out::new();
    out.str("torque").kv("joints", crate::torque_frames::JOINTS as u32).kv("ticks", r.ticks);
    out.kv("mismatches", r.mismatches).kv("inexact", r.inexact).kv("max_rel_e9", r.max_rel_e9);
    out.kv("stack", r.stack_bytes).kv("status", r.status.into());
    out.kv("healthy", u32::from(r.healthy)).str("\n");
    let ok = r.healthy && r.mismatches == 0 && r.ticks == crate::torque_frames::TICKS as u32;
    let image = stack::top() - stack::deepest(stack::top());
    out.str("stack").kv("image", image as u32).kv("init", init as u32).str("\n");
    out.str(if ok { "result ok\n" } else { "result MISMATCH\n" });
    ok
}

/// The first line; the stack the image used before its first case.
#[inline(always)]
fn header(m: usize) -> usize {
    let mut out = Out::new();
    out.str("taskspace-firmware").kv("m", m as u32).kv("frames", frames::FRAMES as u32);
    out.kv("tolerance_e9", (replay::TOLERANCE * 1e9) as u32).str("\n");
    stack::top() - stack::deepest(stack::top())
}

/// One line per case, the stack summary and the verdict; whether every case passed.
#[inline(always)]
fn report(init: usize, cases: &[replay::CaseResult]) -> bool {
    let mut out = Out::new();
    let mut ok = true;
    let mut deepest = stack::top();
    for c in cases {
        if c.ticks > 0 {
            deepest = deepest.min(c.deepest as usize);
        }
        if c.controller == 0 {
            out.str("dynamics").kv("ticks", c.ticks).kv("stack", c.stack_bytes);
            out.kv("healthy", u32::from(c.healthy)).str("\n");
            ok &= c.healthy && c.ticks == frames::FRAMES as u32;
            continue;
        }
        out.str("case").kv("controller", c.controller.into()).kv("m", c.m.into());
        out.kv("ticks", c.ticks).kv("mismatches", c.mismatches).kv("inexact", c.inexact);
        out.kv("max_rel_e9", c.max_rel_e9).kv("stack", c.stack_bytes);
        out.kv("status", c.status.into()).kv("healthy", u32::from(c.healthy)).str("\n");
        ok &= c.healthy && c.mismatches == 0 && c.ticks == frames::FRAMES as u32;
    }
    let image = stack::top() - deepest.min(stack::deepest(stack::top()));
    out.str("stack").kv("image", image as u32).kv("init", init as u32).str("\n");
    out.str(if ok { "result ok\n" } else { "result MISMATCH\n" });
    ok
}

/// Ends the QEMU run with exit status 0 if `ok`, 1 otherwise.
pub fn exit(ok: bool) -> ! {
    loop {
        debug::exit(if ok { debug::EXIT_SUCCESS } else { debug::EXIT_FAILURE });
    }
}
