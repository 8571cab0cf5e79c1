//! The servo loop's parameters: the loop itself ([`ServoConfig`]) and its fault model
//! ([`FaultConfig`], the thresholds and gains of the tables in [`crate::fault`]).
use fpu_real::Real;
use nalgebra::SVector;
use rbd_dynamics::Model;
use taskspace_law::SoftLimit;

/// Configuration of the loop.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ServoConfig<T: Real, const N: usize> {
    /// Servo period (s).
    pub dt: T,
    /// Cut-off of the low-pass of the velocity estimate (Hz,
    /// [`fpu_real::Differentiator`]); `None`: the raw difference. A `Some` must be a
    /// positive finite number ([`ServoConfig::validate`]).
    pub velocity_cutoff_hz: Option<T>,
    /// Torque saturation per joint (N m), applied after the law: the law's model's
    /// [`Model::tau_max`], the one source of the limits, which the law saturates to as well.
    /// The loop saturates to its model's limits; this is the configuration's statement of
    /// them, and [`ServoConfig::validate`] refuses a configuration whose limits are not
    /// equal to the model's ([`ServoConfigError::TorqueLimit`]). A limit that is not a
    /// positive number gives zero torque on that joint (the meaning of
    /// [`rbd_dynamics::safe`]).
    pub tau_max: SVector<T, N>,
    /// How far past its limits a measured position may be before the frame is rejected
    /// (rad); a sensor reading far outside the mechanical range is a sensor fault.
    pub limit_margin: T,
    /// Bad frames tolerated in a row before the loop faults.
    pub max_missed: u32,
}

/// What [`ServoConfig::validate`] refuses.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ServoConfigError {
    /// `velocity_cutoff_hz` is `Some` of a number that is not positive and finite.
    VelocityCutoff,
    /// `tau_max` of this joint (0-based) is not the model's torque limit.
    TorqueLimit(usize),
    /// The collision monitor's observer runs at another period than the loop.
    CollisionPeriod,
}

impl core::fmt::Display for ServoConfigError {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Self::VelocityCutoff => f.write_str(
                "velocity_cutoff_hz must be a positive finite frequency (None: no low-pass)",
            ),
            Self::TorqueLimit(i) => write!(
                f,
                "tau_max of joint {i} is not the model's torque limit (the loop saturates to \
                 the model's, as the law does)"
            ),
            Self::CollisionPeriod => f.write_str(
                "the collision observer's period is not the loop's dt (its gains are per period)",
            ),
        }
    }
}

impl<T: Real, const N: usize> ServoConfig<T, N> {
    /// Checks the configuration for a loop whose law runs on `model`: the velocity
    /// filter's cut-off is `None` or a positive finite frequency (zero or a negative number
    /// does not mean "no filter"; that is `None`), and `tau_max` equals the model's (the
    /// first joint that differs is named; a NaN equals nothing).
    pub fn validate(&self, model: &Model<T, N>) -> Result<(), ServoConfigError> {
        if let Some(f) = self.velocity_cutoff_hz {
            if !f.positive_finite() {
                return Err(ServoConfigError::VelocityCutoff);
            }
        }
        let limits = model.tau_max();
        match (0..N).find(|&i| self.tau_max[i] != limits[i]) {
            Some(i) => Err(ServoConfigError::TorqueLimit(i)),
            None => Ok(()),
        }
    }
}

/// Parameters of the fault model (see the module table); [`FaultConfig::new`] gives the
/// documented defaults.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FaultConfig<T: Real, const N: usize> {
    /// Allowed lateness of a tick start beyond the period (s).
    pub overrun_tolerance: T,
    /// Compute budget of one tick, read to write (s).
    pub budget: T,
    /// Overrunning ticks tolerated in a row before [`crate::Fault::Overrun`].
    pub max_overruns: u32,
    /// Largest age of a frame at the tick start (s), with a clock.
    pub max_age: T,
    /// Width `w` of the soft-limit zone inside each joint limit (rad or m).
    pub limit_zone: T,
    /// Soft-limit stiffness `k` per joint (N m / rad): the repulsion at the limit is `k w`.
    pub limit_stiffness: SVector<T, N>,
    /// Soft-limit damping per joint (N m s / rad) of the motion towards a limit.
    pub limit_damping: SVector<T, N>,
    /// Joint damping `D` per joint (N m s / rad) of the fault hold.
    pub damping: SVector<T, N>,
    /// How long the fault hold lasts before the torque goes off (s).
    pub hold_time: T,
    /// Fresh frames with a bit-identical reading of one joint that reject the frame as
    /// stuck; 0 disables the check (see [`crate::fault`] for when it is sound).
    pub stuck_frames: u32,
    /// The command watchdog ([`Watchdog`]); `None`: the `max_missed` rule alone (more
    /// rejected frames in a row latch [`crate::Fault::Sensor`]).
    pub watchdog: Option<Watchdog<T>>,
    /// Largest torque rate per joint (N m/s) of every written command, applied after
    /// saturation, so that no transition (engaging, a fault, the watchdog's hold, recovery,
    /// torque off) steps the torque; `None`: no limit. A joint whose limit is not a
    /// positive number keeps its last command.
    pub torque_rate: Option<SVector<T, N>>,
    /// The link-quality monitor ([`crate::link`]; with the watchdog only): a poor link
    /// holds the arm as the watchdog does until it is good again; `None`: off.
    pub link_quality: Option<crate::link::LinkQuality>,
}

/// The command watchdog: no accepted frame for `time` (s, counted in periods) engages the
/// safe hold ([`crate::ServoState::Watchdog`]: gravity compensation and joint damping); a
/// run of `recovery_frames` good frames in a row re-engages the law; a hold longer than
/// [`FaultConfig::hold_time`] without recovery latches [`crate::Fault::Sensor`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Watchdog<T> {
    /// Time without an accepted frame that engages the hold (s).
    pub time: T,
    /// Good frames in a row that end the hold.
    pub recovery_frames: u32,
}

/// The inertia `m` of a joint whose law declares a positive damping `d`, else zero. This and
/// [`positive_or_zero`] out of line: one copy for all joints in firmware (flash).
#[inline(never)]
fn limited_inertia<T: Real>(m: T, d: T) -> T {
    if d > T::zero() && m.finite() && m > T::zero() {
        m
    } else {
        T::zero()
    }
}

/// `x` if it is positive and finite, else zero.
#[inline(never)]
fn positive_or_zero<T: Real>(x: T) -> T {
    if x.finite() && x > T::zero() {
        x
    } else {
        T::zero()
    }
}

impl<T: Real, const N: usize> FaultConfig<T, N> {
    /// Defaults for period `dt`, the joint inertias `m` (diagonal of `M`) and the law's
    /// joint damping `D`: tolerance `dt / 4`, budget `dt`, 5 overruns, age `2 dt`, zone
    /// 0.05 rad, hold 1 s, no stuck-encoder check, no watchdog, no torque-rate limit; where the law declares damping, a soft limit of
    /// `w_l = 2 pi 5 Hz` per joint, `k = w_l^2 m` and damping `2 w_l m` (critically damped
    /// on the joint's own inertia, slow enough for a 500 Hz loop behind a torque loop of
    /// tens of Hz: a stiffer sampled spring rings on the light wrist joints), and no soft
    /// limit (flag only) elsewhere. A law that derives its own soft limit for its loop
    /// replaces these gains ([`Self::with_soft_limit`], as [`crate::ServoLoop::new`] does).
    pub fn new(dt: T, m: &SVector<T, N>, damping: &SVector<T, N>) -> Self {
        let zone = T::c(0.05);
        let wl = T::two_pi() * T::c(5.0);
        // The inertias of the joints with a soft limit, zero elsewhere: one selection for
        // both gains (`m_i scale` has the bits of `scale m_i`).
        let m_on = SVector::<T, N>::from_fn(|i, _| limited_inertia(m[i], damping[i]));
        let gain = |scale: T| m_on * scale;
        Self {
            overrun_tolerance: dt * T::c(0.25),
            budget: dt,
            max_overruns: 5,
            max_age: dt + dt,
            limit_zone: zone,
            limit_stiffness: gain(wl * wl),
            limit_damping: gain(wl + wl),
            damping: damping.map(positive_or_zero),
            hold_time: T::one(),
            stuck_frames: 0,
            watchdog: None,
            torque_rate: None,
            link_quality: None,
        }
    }

    /// The law's own soft-limit gains ([`taskspace_law::ControlLaw::soft_limit`]) on the
    /// joints where the law declares damping (as in [`Self::new`]), negative or non-finite
    /// gains as zero.
    pub fn with_soft_limit(mut self, limit: &SoftLimit<T, N>) -> Self {
        for i in 0..N {
            let on = self.damping[i] > T::zero();
            let gain = |x: T| if on { positive_or_zero(x) } else { T::zero() };
            self.limit_stiffness[i] = gain(limit.stiffness[i]);
            self.limit_damping[i] = gain(limit.damping[i]);
        }
        self
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    use rbd_dynamics::robots::SARCOS_MASTER_ARM;

    fn cfg(f: Option<f32>, model: &Model<f32, 7>) -> ServoConfig<f32, 7> {
        ServoConfig {
            dt: 2e-3,
            velocity_cutoff_hz: f,
            tau_max: *model.tau_max(),
            limit_margin: 0.1,
            max_missed: 3,
        }
    }

    #[test]
    fn a_laws_soft_limit_replaces_the_default_where_the_law_damps() {
        let m = SVector::<f64, 3>::new(1.0, 2.0, 3.0);
        let damping = SVector::<f64, 3>::new(1.0, 0.0, 1.0);
        let base = FaultConfig::new(2e-3, &m, &damping);
        let limit = SoftLimit {
            stiffness: SVector::<f64, 3>::new(10.0, 20.0, -1.0),
            damping: SVector::<f64, 3>::new(f64::NAN, 2.0, 3.0),
        };
        let c = base.with_soft_limit(&limit);
        // Joint 2 declares no damping: flag only, as before; bad gains become zero.
        assert_eq!(c.limit_stiffness, SVector::<f64, 3>::new(10.0, 0.0, 0.0));
        assert_eq!(c.limit_damping, SVector::<f64, 3>::new(0.0, 0.0, 3.0));
        assert_eq!(base.limit_stiffness[1], 0.0);
        assert_eq!(
            FaultConfig {
                limit_stiffness: base.limit_stiffness,
                limit_damping: base.limit_damping,
                ..c
            },
            base
        );
    }

    #[test]
    fn validate_refuses_a_cutoff_that_is_not_a_positive_frequency() {
        let Ok(model) = Model::new(&SARCOS_MASTER_ARM) else { unreachable!("built-in arm") };
        assert_eq!(cfg(None, &model).validate(&model), Ok(()));
        assert_eq!(cfg(Some(40.0), &model).validate(&model), Ok(()));
        for f in [0.0, -1.0, f32::NAN, f32::INFINITY] {
            let e = cfg(Some(f), &model).validate(&model);
            assert_eq!(e, Err(ServoConfigError::VelocityCutoff), "{f}");
        }
    }

    #[test]
    fn validate_names_the_first_joint_whose_torque_limit_is_not_the_models() {
        let Ok(model) = Model::new(&SARCOS_MASTER_ARM) else { unreachable!("built-in arm") };
        for (i, x) in [(2, 0.5), (5, 2.0), (6, f32::NAN)] {
            let mut c = cfg(None, &model);
            c.tau_max[i] *= x;
            c.tau_max[6] += if i == 6 { 0.0 } else { 1.0 };
            assert_eq!(c.validate(&model), Err(ServoConfigError::TorqueLimit(i)));
        }
    }
}
