//! The lockstep run against the host node (no QEMU): deterministic, every corrupted frame
//! rejected and every dropped one seen as empty, torques finite and within limits.
#![allow(clippy::unwrap_used)]
use taskspace_pil::channel::PerDirection;
use taskspace_pil::controller::{node_config, HostNode};
use taskspace_pil::run::{run, PilSpec};
use taskspace_servo::ServoState;
use taskspace_sim::emulator::config::SimConfig;

fn spec(drop: f64, corrupt: f64) -> PilSpec {
    PilSpec {
        controller: 5,
        task: 1,
        seed: 3,
        drop: PerDirection::both(drop),
        corrupt: PerDirection::both(corrupt),
        burst: None,
        max_time: Some(1.0),
    }
}

#[test]
fn faulty_link_runs_are_deterministic_and_every_bad_frame_is_caught() {
    let cfg = SimConfig::builtin();
    let mut a = HostNode::<3>::new(node_config(&cfg).unwrap());
    let ra = run(&spec(0.02, 0.02), &cfg, &mut a).unwrap();
    let mut b = HostNode::<3>::new(node_config(&cfg).unwrap());
    let rb = run(&spec(0.02, 0.02), &cfg, &mut b).unwrap();
    assert_eq!(ra, rb, "same seed, same run");
    let (n, s) = (a.node(), ra.down);
    assert!(s[1] > 10 && s[2] > 10, "faults were injected: {s:?}");
    assert_eq!(u64::from(n.sensors.rejected() + n.setpoints.rejected()), s[2]);
    assert_eq!(u64::from(n.sensors.empty + n.setpoints.empty), s[1]);
    assert_eq!(u64::from(ra.arm_rx.rejected()), ra.up[2]);
    assert_eq!(u64::from(ra.arm_rx.empty), ra.up[1]);
    assert_eq!(ra.non_finite, 0);
    // Over every decoded command, refused ones included: the node never sent one over the
    // limit.
    assert!(ra.peak_ratio > 0.0 && ra.peak_ratio <= 1.0, "peak {}", ra.peak_ratio);
    // A clean run of the same length differs only by the faults.
    let mut c = HostNode::<3>::new(node_config(&cfg).unwrap());
    let rc = run(&spec(0.0, 0.0), &cfg, &mut c).unwrap();
    assert_eq!((rc.down[1], rc.down[2], rc.arm_rx.rejected()), (0, 0, 0));
    assert_eq!(c.node().sensors.good as u64, rc.ticks);
}

#[test]
fn a_100_ms_outage_is_held_and_recovered_smoothly() {
    let cfg = SimConfig::builtin();
    let mut spec = spec(0.0, 0.0);
    spec.burst = Some((1.0, 0.1));
    spec.max_time = Some(2.5);
    let mut node = HostNode::<3>::new(node_config(&cfg).unwrap());
    let r = run(&spec, &cfg, &mut node).unwrap();
    let at = |t: f64| &r.log[(t / 0.002).round() as usize];
    // Settling 1 s: the outage spans run time [2.0, 2.1) s.
    // No frame either way during the outage: the drives keep the last command; the first
    // commands after it are the watchdog's hold (the controller saw the gap), kept by the
    // link-quality monitor until its window of 32 ticks holds 25 good frames again (its
    // exit threshold at the gains' delay margin of 3.1 ticks): 23 held commands (the
    // window's newest frames; the watchdog's 10 in a row are reached long before).
    let held: Vec<_> = r.log.iter().filter(|row| row.bits & 0b1000 != 0).collect();
    assert_eq!(held.len(), 23);
    assert!((held[0].t - 2.1).abs() < 1e-9 && (held[22].t - 2.144).abs() < 1e-9);
    assert!(
        held.iter().all(|row| row.bits & 0b10 != 0 && row.state == ServoState::CODE_WATCHDOG),
        "hold bits"
    );
    assert!(r.log.iter().filter(|x| x.t >= 2.0 && x.t < 2.1).all(|x| x.fates == [1, 1, 1]));
    // Smooth: no torque step, the error stays within twice the error before the outage
    // and is back to it at the end.
    assert!(r.max_rate <= 1000.0 * (1.0 + 1e-4), "no torque step: {} N m/s", r.max_rate);
    let before = at(1.99).e_p;
    let peak = r.log.iter().filter(|x| x.t >= 2.0).map(|x| x.e_p).fold(0.0, f64::max);
    assert!(peak < 2.0 * before, "peak {peak} vs {before} before");
    assert!(r.log.last().unwrap().e_p < 1.2 * before);
    assert_eq!(r.last_state, ServoState::CODE_RUNNING, "running again");
    assert_eq!(r.watchdog_ticks, 23);
    assert!(r.link_poor_ticks > 0);
}
