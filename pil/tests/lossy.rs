//! A lossy link never moves the arm harder: over 200 seeded loss patterns (drops and
//! corruption 0-50 % each, drawn independently for each direction, an outage of 0-500 ms at engagement or mid-task), the host `f32`
//! node against the emulated arm: the applied torque never changes faster than the
//! torque-rate limit, is always finite and within `tau_max`, the servo never latches a fault
//! and the arm never diverges. Short runs (0.4 s): within the watchdog's hold time (1 s),
//! after which a link that never recovers latches the sensor fault and takes the torque off,
//! as documented.
#![allow(clippy::unwrap_used)]
use rbd_dynamics::{robots::SARCOS_MASTER_ARM, Model};
use taskspace_pil::channel::PerDirection;
use taskspace_pil::controller::{node_config, HostNode, TORQUE_RATE};
use taskspace_pil::run::{run, PilSpec};
use taskspace_servo::ServoState;
use taskspace_sim::emulator::config::SimConfig;
use taskspace_sim::emulator::noise::Rng;

const PATTERNS: usize = 200;

#[test]
fn no_loss_pattern_steps_the_applied_torque_or_diverges_the_arm() {
    let mut cfg = SimConfig::builtin();
    // Short runs: 0.1 s at rest before the task starts, then 0.3 s of it.
    cfg.settle_time = 0.1;
    let tau_max = *Model::<f64, 7>::new(&SARCOS_MASTER_ARM).unwrap().tau_max();
    let config = node_config(&cfg).unwrap();
    let mut rng = Rng::new(0x1055_7715);
    let mut worst = 0.0f64;
    for k in 0..PATTERNS {
        let mut draw =
            || PerDirection { down: rng.uniform_in(0.0, 0.5), up: rng.uniform_in(0.0, 0.5) };
        let (drop, corrupt) = (draw(), draw());
        let length = rng.uniform_in(0.0, 0.5);
        // Half the outages start at engagement (the first cycle), half mid-task.
        let start = if k % 2 == 0 { -cfg.settle_time } else { rng.uniform_in(0.0, 0.2) };
        let spec = PilSpec {
            controller: 5,
            task: 1,
            seed: k as u64,
            drop,
            corrupt,
            burst: Some((start, length)),
            max_time: Some(0.3),
        };
        let mut node = HostNode::<3>::new(config);
        let r = run(&spec, &cfg, &mut node).unwrap();
        let what = format!(
            "pattern {k}: drop {drop}, corrupt {corrupt}, outage {start:.2} + {length:.2} s"
        );
        assert!(r.diverged.is_none(), "{what}: {:?}", r.diverged);
        assert!(
            r.max_rate <= f64::from(TORQUE_RATE) * (1.0 + 1e-6),
            "{what}: {} N m/s",
            r.max_rate
        );
        assert_eq!(r.non_finite, 0, "{what}");
        // Tracking, holding or not yet engaged (keeping the applied torque): never a
        // latched fault within the watchdog's hold time.
        assert_ne!(r.last_state, ServoState::CODE_FAULTED, "{what}");
        for row in &r.log {
            for (t, m) in row.tau.iter().zip(tau_max.iter()) {
                assert!(t.is_finite() && t.abs() <= *m, "{what}: t = {}: {t} N m", row.t);
            }
        }
        worst = worst.max(r.log.iter().map(|x| x.e_p).fold(0.0, f64::max));
    }
    // The arm held or tracked: well inside the divergence threshold everywhere.
    assert!(worst < 0.5 * cfg.divergence_m, "worst position error {worst} m");
}

/// The worst row, `--drop 0.3 --corrupt 0.1` over the whole task, with the
/// link-quality monitor on: the arm is held instead of diverging, and the applied torque
/// still never changes faster than the limit.
#[test]
fn the_link_monitor_holds_the_arm_on_a_link_too_poor_for_the_law() {
    let cfg = SimConfig::builtin();
    let mut config = node_config(&cfg).unwrap();
    assert!(config.link_monitor, "the PIL node runs the monitor");
    config.link_monitor = false;
    let spec = PilSpec {
        controller: 5,
        task: 1,
        seed: 1,
        drop: PerDirection::both(0.3),
        corrupt: PerDirection::both(0.1),
        burst: None,
        max_time: None,
    };
    let mut off = HostNode::<3>::new(config);
    let without = run(&spec, &cfg, &mut off).unwrap();
    config.link_monitor = true;
    let mut on = HostNode::<3>::new(config);
    let with = run(&spec, &cfg, &mut on).unwrap();
    println!(
        "without: {:?}, {} ticks; with: {:?}, {} link-poor ticks, {} watchdog ticks, rate {} N m/s, worst error {} m",
        without.diverged,
        without.ticks,
        with.diverged,
        with.link_poor_ticks,
        with.watchdog_ticks,
        with.max_rate,
        with.log.iter().map(|x| x.e_p).fold(0.0, f64::max)
    );
    assert!(without.diverged.is_some(), "the law alone diverges on this link");
    assert!(with.diverged.is_none(), "{:?}", with.diverged);
    assert!(with.link_poor_ticks > 0);
    assert!(with.max_rate <= f64::from(TORQUE_RATE) * (1.0 + 1e-6), "{}", with.max_rate);
    assert_eq!(with.non_finite, 0);
}
