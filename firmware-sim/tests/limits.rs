//! The joint-limit benchmark ([`taskspace_sim::experiments::limits`]) on all eight
//! controllers, one measured figure-8 cycle after the ramp cycle (the numbers of
//! `results/limits.md`).
//!
//! What holds: with the rest posture alone the shoulder abduction enters the servo's
//! soft-limit zone under controllers 1-5, 7 and 8 (under 6 it stops 0.024 rad short); with
//! joint-limit avoidance alone no joint enters it under controllers 1-5 and 7, whose RMS
//! position error grows by at most `RMS_ALLOWANCE` (it falls for 1-5); with both objectives
//! no run diverges, no joint enters the zone under 3, 4 and 6, and under 1 and 2 (their sum
//! scaled at the velocity level, at the derived null-space rate) the shoulder goes less
//! deep into the zone than with the posture alone and the error falls below the posture's. What does not, and is asserted
//! so that a change shows: under 6 with avoidance alone (its null space sinks under the
//! gravity it leaves uncompensated) and under 8 with every objective (its null-space
//! acceleration is projected in the metric of `M`, which drops a light wrist joint's push) a
//! wrist joint still enters it.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
use taskspace_control::NullObjective;
use taskspace_sim::experiments::limits::{limits_run, limits_table, RMS_ALLOWANCE, SERVO_ZONE};

#[test]
fn avoidance_keeps_the_joints_out_of_the_servo_zone() {
    let mut rows = Vec::new();
    for c in 1..=8u8 {
        let posture = limits_run(c, NullObjective::Posture, 1).unwrap();
        let limits = limits_run(c, NullObjective::Limits, 1).unwrap();
        let both = limits_run(c, NullObjective::Both, 1).unwrap();
        assert!(posture.diverged.is_none() && limits.diverged.is_none(), "{c}");
        assert_eq!(posture.min_margin < SERVO_ZONE, c != 6, "{posture:?}");
        if c != 6 && c != 8 {
            assert!(posture.zone_ticks > 0 && posture.joint == 1, "{posture:?}");
            assert!(limits.min_margin > SERVO_ZONE && limits.zone_ticks == 0, "{limits:?}");
            assert!(limits.rms_position <= posture.rms_position + RMS_ALLOWANCE, "{c}");
        } else {
            assert!(limits.zone_ticks > 0 && limits.joint >= 5, "{limits:?}");
        }
        assert!(both.diverged.is_none(), "{both:?}");
        assert_eq!(both.zone_ticks == 0, [3, 4, 6].contains(&c), "{both:?}");
        if c <= 2 {
            assert!(both.penetration < posture.penetration, "{both:?}");
            assert!(both.rms_position < posture.rms_position, "{both:?}");
        }
        rows.extend([posture, limits, both]);
    }
    let md = limits_table(&rows);
    let body = md.lines().filter(|l| l.starts_with("| ") && !l.starts_with("| controller"));
    assert_eq!(body.count(), 24);
}
