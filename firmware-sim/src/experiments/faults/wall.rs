//! The obstacle of the collision scenario: a stiff spring-damper wall across the hand's
//! path, and the servo's collision monitor that is on for that scenario only.
//!
//! Wall: a plane through `at` (world, m) with the unit normal `into` pointing into the wall
//! (the direction the reference moves when it reaches `at`); the hand's depth
//! `d = (p - at) . into` (m) and its rate (m/s, differenced over a servo period) give the
//! contact force `f = -into max(0, k d + c dd)` for `d > 0`, zero outside (a wall pushes and
//! never pulls), with `k` = [`WALL_STIFFNESS`] and `c` = [`WALL_DAMPING`] (a contact in the
//! Hunt-Crossley sense without the depth factor: K. H. Hunt, F. R. E. Crossley, "Coefficient
//! of restitution interpreted as damping in vibroimpact", J. Appl. Mech. 42(2), 1975). The
//! force is computed from the plant's state at the end of each servo period and held over
//! the next (the rig's external force, [`crate::rig::Hook::force`]); at `k` = 10^4 N/m and a
//! hand of some kilograms the contact's period is tens of servo periods, so the hold does not
//! destabilise it. The controllers' task stiffness is low (a reference 10 cm into the wall
//! presses with some 10 N), so what the residual sees first is the impact of the hand at the
//! pattern's full speed: the wall is placed where the reference crosses the figure 8's centre
//! after the ramp, at some 0.3 m/s ([`super::scenario::WALL_AHEAD`]).
//!
//! Monitor: the observer at the rule gain of `taskspace_contact::gains` (`K_O = 0.1 / dt`),
//! the thresholds `1.5 peak + 0.5 N m` over the residual's peak in a contact-free run of the
//! same controller, task and duration with another noise seed
//! (`taskspace_contact::Margin::rule()`), [`FILTER_TICKS`] ticks of filter, the compliant
//! reaction at the outage scenario's torque rate.
use super::scenario::OUTAGE_TORQUE_RATE;
use crate::runner::trajectory::Vec3;
use nalgebra::SVector;
use taskspace_contact::gains::RULE_GAIN_TIMES_DT;
use taskspace_contact::{Margin, NoContactPeak};
use taskspace_servo::{CollisionConfig, CollisionMonitor, Reaction};

/// Wall stiffness (N/m).
pub const WALL_STIFFNESS: f64 = 10000.0;
/// Wall damping (N s/m).
pub const WALL_DAMPING: f64 = 100.0;
/// Ticks the residual must stay over a threshold.
pub const FILTER_TICKS: u16 = 3;
/// The reaction of the scenario.
pub const REACTION: Reaction = Reaction::Compliant;

/// The wall and the hand's last depth.
pub(super) struct Wall {
    at: Vec3,
    into: Vec3,
    last: Option<f64>,
}

impl Wall {
    /// The wall through `at` facing the motion `velocity` (m/s, world); `None` for a reference
    /// at rest there.
    pub(super) fn new(at: Vec3, velocity: Vec3) -> Option<Self> {
        let into = velocity.try_normalize(1e-6)?;
        Some(Wall { at, into, last: None })
    }

    /// The force on the hand at `p` (world, m), `dt` (s) after the previous call.
    pub(super) fn force(&mut self, p: &Vec3, dt: f64) -> Vec3 {
        let depth = (p - self.at).dot(&self.into);
        let rate = self.last.map_or(0.0, |d| (depth - d) / dt);
        self.last = Some(depth);
        if depth <= 0.0 {
            return Vec3::zeros();
        }
        -self.into * (WALL_STIFFNESS * depth + WALL_DAMPING * rate).max(0.0)
    }
}

/// The monitor of the scenario at the period `dt` (s) with thresholds over `peak`; a
/// threshold of `f64::MAX` on every joint for the calibration run (`peak` `None`).
pub(super) fn monitor<const N: usize>(
    dt: f64,
    peak: Option<&NoContactPeak<f64, N>>,
) -> Result<CollisionMonitor<f64, N>, String> {
    let hz = [RULE_GAIN_TIMES_DT / (2.0 * core::f64::consts::PI * dt); N];
    let (th, p) = match peak {
        Some(p) => (p.thresholds(&Margin::rule()).map_err(|e| format!("{e:?}"))?, *p.peak()),
        None => (SVector::repeat(f64::MAX), SVector::zeros()),
    };
    let rate = SVector::repeat(OUTAGE_TORQUE_RATE);
    let c = CollisionConfig::new(dt, &hz, &th, FILTER_TICKS, &p, REACTION, &rate)
        .map_err(|e| format!("collision configuration rejected: {e}"))?;
    Ok(CollisionMonitor::new(c))
}
