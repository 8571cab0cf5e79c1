//! `taskspace-firmware-motion`: the instruction probe of the jerk-limited motion generator
//! (`taskspace-motion`, `f32`, 6 axes). Probe windows: 0 the first plan (rest to a target
//! with velocities and accelerations), 1 one sample of all six axes, 2 a re-plan from a
//! mid-motion sample to a new target (the online target change), 3 one sample of that.
//! Prints `motion duration_ms=.. synchronised=.. result ok|fail`; fails if a plan fails or
//! the sample at the end is not the target.
#![no_std]
#![no_main]

use core::hint::black_box;
use cortex_m_rt::entry;
use taskspace_firmware::app;
use taskspace_firmware::probe::{probe_start, probe_stop};
use taskspace_firmware::report::Out;
use taskspace_motion::{Limits, Motion, State};

/// Six axes of a small arm's joints: rad, rad/s, rad/s^2, rad/s^3.
fn limits() -> [Limits<f32>; 6] {
    let l = |v, a, j| Limits::new(v, a, j);
    [
        l(2.0, 8.0, 40.0),
        l(2.0, 8.0, 40.0),
        l(2.5, 10.0, 50.0),
        l(3.0, 12.0, 60.0),
        l(3.0, 12.0, 60.0),
        l(3.5, 15.0, 80.0),
    ]
}

#[entry]
fn main() -> ! {
    let mut out = Out::new();
    let Ok(mut m) = Motion::new(black_box(limits())) else { app::exit(false) };
    let z = State::new(0.0f32, 0.0, 0.0);
    let start = black_box([z; 6]);
    let target = black_box([
        State::new(1.0, 0.0, 0.0),
        State::new(-0.5, 0.2, 0.0),
        State::new(0.3, -0.4, 1.0),
        State::new(1.2, 0.5, -2.0),
        State::new(-0.8, 0.0, 0.0),
        State::new(0.1, 1.0, 3.0),
    ]);
    probe_start();
    let first = m.plan(&start, &target);
    probe_stop();
    let t = black_box(0.4f32);
    probe_start();
    let s = m.sample(t);
    probe_stop();
    let here = s.map(|x| State::new(x.p, x.v, x.a));
    let mut moved = target;
    for (k, g) in moved.iter_mut().enumerate() {
        g.p -= 0.2 * (k as f32 + 1.0);
    }
    let moved = black_box(moved);
    probe_start();
    let second = m.plan(&here, &moved);
    probe_stop();
    probe_start();
    let s2 = m.sample(black_box(0.3f32));
    probe_stop();
    black_box(s2);
    let ok = match (first, second) {
        (Ok(_), Ok(p)) => {
            let end = m.sample(p.duration);
            out.str("motion").kv("duration_ms", (p.duration * 1000.0) as u32);
            out.kv("synchronised", u32::from(p.synchronised));
            end.iter().zip(moved.iter()).all(|(e, g)| e.p == g.p && e.v == g.v && e.a == g.a)
        }
        _ => false,
    };
    out.str(if ok { " result ok\n" } else { " result fail\n" });
    app::exit(ok)
}
