//! The drives' own torque-rate limit: the torque a joint applies moves at most `max_step`
//! per servo period from the torque it applied last, whatever command arrives.
//!
//! In: per period, the command the drives took (`Some(tau)`, N joints, N m) or none (lost,
//! refused: the drives keep what they apply); the largest step per joint
//! `max_step_i = torque_rate_i * dt` (N m). Out: the applied torque,
//! `applied_i + clamp(tau_i - applied_i, -max_step_i, max_step_i)`.
//!
//! Why at the drives and not only in the controller: a controller can limit only the
//! commands it sends, against the torque it believes is applied; when a command is lost the
//! drives keep an older torque, and the next command, limited against the lost one, is a
//! step of up to two limits at the actuator. Limited here, against the torque the drives
//! themselves apply, no loss, refusal or re-engagement can step the torque. [`Slew::new`]
//! starts from the torque actually applied (zero when the drives start off), so engaging
//! does not step either. A step that is not a positive number (NaN included) holds the
//! joint, and so does a NaN command; the applied torque stays between the previous one and
//! the command, so within `+-tau_max` when both are. Reference: the slew-rate limit of a
//! drive's current/torque loop (e.g. the ramp limits of CiA 402 profile torque mode).
use core::ops::{Add, Neg, Sub};

/// The torque a set of drives applies, limited in rate against itself.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Slew<T: Copy, const N: usize> {
    applied: [T; N],
    max_step: [T; N],
}

impl<T, const N: usize> Slew<T, N>
where
    T: Copy + Default + PartialOrd + Add<Output = T> + Sub<Output = T> + Neg<Output = T>,
{
    /// Drives applying `applied` (N m), each joint moving at most `max_step_i` per period.
    pub fn new(applied: [T; N], max_step: [T; N]) -> Self {
        Self { applied, max_step }
    }

    /// The torque applied now (N m).
    pub fn applied(&self) -> [T; N] {
        self.applied
    }

    /// One period: moves the applied torque towards `command` (`None`: no command taken,
    /// the torque stays); the new applied torque.
    pub fn step(&mut self, command: Option<&[T; N]>) -> [T; N] {
        if let Some(tau) = command {
            for ((a, t), s) in self.applied.iter_mut().zip(tau.iter()).zip(self.max_step.iter()) {
                let (want, step) = (*t - *a, *s);
                // A non-positive or NaN step (`T::default()` is zero), a NaN command.
                #[allow(clippy::eq_op)]
                if !(step > T::default()) || want != want {
                    continue;
                }
                *a = if want > step {
                    *a + step
                } else if want < -step {
                    *a - step
                } else {
                    *t
                };
            }
        }
        self.applied
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_applied_torque_moves_at_most_one_step_per_period() {
        let mut s = Slew::new([0.0, 10.0, -5.0], [2.0, 2.0, 2.0]);
        assert_eq!(s.step(Some(&[5.0, 10.5, f64::NAN])), [2.0, 10.5, -5.0]);
        assert_eq!(s.step(None), [2.0, 10.5, -5.0], "nothing taken: nothing moves");
        assert_eq!(s.step(Some(&[-100.0, f64::INFINITY, -5.5])), [0.0, 12.5, -5.5]);
        let mut bad = Slew::new([1.0, 1.0], [-1.0, f64::NAN]);
        assert_eq!(bad.step(Some(&[3.0, 3.0])), [1.0, 1.0], "a step that is not positive holds");
        assert_eq!(s.applied(), [0.0, 12.5, -5.5]);
    }
}
