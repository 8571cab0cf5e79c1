//! The lockstep run against the host node (no QEMU): deterministic, every corrupted frame
//! rejected and every dropped one seen as empty, torques finite and within limits.
#![allow(clippy::unwrap_used)]
use taskspace_pil::controller::{node_config, HostNode};
use taskspace_pil::run::{run, PilSpec};
use taskspace_sim::emulator::config::SimConfig;

fn spec(drop: f64, corrupt: f64) -> PilSpec {
    PilSpec { controller: 5, task: 1, seed: 3, drop, corrupt, burst: None, max_time: Some(1.0) }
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
    assert!(ra.peak_ratio <= 1.0);
    // A clean run of the same length differs only by the faults.
    let mut c = HostNode::<3>::new(node_config(&cfg).unwrap());
    let rc = run(&spec(0.0, 0.0), &cfg, &mut c).unwrap();
    assert_eq!((rc.down[1], rc.down[2], rc.arm_rx.rejected()), (0, 0, 0));
    assert_eq!(c.node().sensors.good as u64, rc.ticks);
}
