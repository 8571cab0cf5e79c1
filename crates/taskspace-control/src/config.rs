//! Gains and parameters of all eight controllers in one configuration (SPEC sec. 2, 6, 7).
//!
//! Task gains are scalars (SPEC sec. 7: "all matrices are the scalar times identity");
//! joint-space gains are per-joint diagonals. [`Config::high`] and [`Config::low`] are the
//! two settings of SPEC sec. 7. What the SPEC leaves open is chosen once, for every
//! controller alike, as the constants below; why each value, and what was tried before, is
//! in the crate's `DESIGN.md`.
//!
//! - **Joint gains** (controllers 1, 2, the safe torque) and the **null-space torque
//!   inertia** `D_n` of controllers 5-7 come from the arm and the loop's timing by the rule
//!   of [`crate::derive()`]: as designed (`K_qp = 100 D`, `K_qd = 20 D`, `K_safe = 10 D` with
//!   `D = diag M_ii(q_rest)`), scaled down where the fastest mode would keep less than the
//!   required phase margin; the null-space inertias `D_n` of controllers 5-7 the stiffest
//!   the margin allows ([`crate::null_inertia`]).
//! - **Null space** (SPEC sec. 2): `K_w = I`, `alpha = 50`, so `h = -50 (q - q_rest)` rad/s
//!   (controller 3; controllers 1 and 2 at the derived `alpha_v <= 50`,
//!   [`NullSpace::alpha_velocity`]), and a scalar `K_N = 10 /s` (controller 3; only a scalar gives
//!   `(I - J+ J) d/dt e_N = -K_N e_N`).
//! - **`xi_2 = qdd_0 = -K_qd qd - alpha grad G` is an acceleration** (controllers 4 and 8
//!   premultiply it by `M`) with its own damping [`NullSpace::kqd`] `= 7 I` (1/s): the same
//!   null-space dynamics on every joint (`sqrt(50)` rad/s, damping ratio 0.5).
//! - **Controller 3** has its own task gains [`Config::hhs`]: `K_o = 400`, `K_w_o = 20` in
//!   `high()`, the common gains in `low()`.
//! - **Damping** of the pseudo-inverses ([`crate::pinv`]): threshold `eps = 0.02` on the
//!   estimate `s` of the smallest singular value of `J` (m/rad for the position rows),
//!   `lambda_max = 0.05`.
//! - **Differentiation** (controllers 1-3): no low-pass by default (`cutoff_hz = None`);
//!   analytic `Jdot` and `d/dt(J+)` for controller 3.
use crate::derive::{derive, inertia_diagonal, Derivation};
use crate::margin::LoopTiming;
use fpu_real::Real;
use nalgebra::SVector;
use rbd_dynamics::{mass_matrix, Data, Dynamics};

/// Joint stiffness rate of controller 1: `K_qp = JOINT_KP D` (1/s^2).
pub const JOINT_KP: f64 = 100.0;
/// Joint damping rate of controllers 1, 2: `K_qd = JOINT_KD D` (1/s).
pub const JOINT_KD: f64 = 20.0;
/// Largest fastest joint-space mode `lambda_max(M^-1 D)` the joint gains are used at
/// ([`crate::derive()`]); the built-in arm's is 3.5.
pub const JOINT_COUPLING_MAX: f64 = 4.0;
/// Damping rate of the safe torque: `K_safe = SAFE_KD D` (1/s).
pub const SAFE_KD: f64 = 10.0;
/// Natural frequency of the servo's soft joint limits as designed (Hz): a critically
/// damped spring `w_l^2 D`, `2 w_l D` on each joint's own inertia, scaled with `D` to the
/// margin ([`crate::derive()`]).
pub const SOFT_LIMIT_HZ: f64 = 5.0;
/// Null-space damping rate `K_qd` of `xi_2` (1/s, every joint).
pub const NULL_KD: f64 = 7.0;
/// The static null-space sag under gravity (rad, every joint) that controller 6's null-space
/// inertia is raised to hold ([`crate::null_inertia`]): small against the joints' ranges,
/// large enough that an arm whose null space already holds keeps controller 7's inertia.
pub const GRAVITY_SAG: f64 = 0.3;
/// The share of each joint's own inertia in controller 7's (and 6's) null-space inertia
/// ([`crate::null_inertia`]): a soft posture loop (`sqrt(50 x 0.1)` = 2.2 rad/s on the
/// joint's own inertia), stiff enough that the null space does not drift under a cyclic
/// task and soft enough not to fight the joints' Coulomb friction.
pub const NULL_INERTIA_FRACTION: f64 = 0.1;
/// `alpha` of `h = -alpha grad G` (with `K_w = I`: 1/s at the velocity level, 1/s^2 in
/// `xi_2`).
pub const ALPHA: f64 = 50.0;

/// Velocity-based task gains (controllers 1, 2): SPEC eq. (3) and sec. 4.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VelocityGains<T> {
    /// Position gain `K_p` (1/s).
    pub kp: T,
    /// Orientation gain `K_o` (1/s).
    pub ko: T,
}

/// Acceleration-based task gains (controllers 3-8): SPEC eq. (8) and sec. 4.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AccelGains<T> {
    /// Position stiffness `K_p` (1/s^2).
    pub kp: T,
    /// Position damping `K_d` (1/s).
    pub kd: T,
    /// Orientation stiffness `K_o` (1/s^2).
    pub ko: T,
    /// Angular-velocity damping `K_w_o` (1/s).
    pub kwo: T,
}

/// Joint-space gains (per joint).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointGains<T: Real, const N: usize> {
    /// Position gain `K_qp` of controller 1.
    pub kqp: SVector<T, N>,
    /// Velocity gain `K_qd` of controllers 1, 2 (controllers 4-8 damp their null space with
    /// [`NullSpace::kqd`] instead).
    pub kqd: SVector<T, N>,
    /// Joint damping `K_safe` of the safe torque `g(q) - K_safe qd`.
    pub ksafe: SVector<T, N>,
    /// Stiffness of the servo's soft joint limits (N m / rad; [`crate::derive()`]).
    pub klimit: SVector<T, N>,
    /// Damping of the servo's soft joint limits (N m s / rad).
    pub dlimit: SVector<T, N>,
}

/// Null-space objective and gains (SPEC sec. 2 and controller 3).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NullSpace<T: Real, const N: usize> {
    /// `alpha > 0`: gain of `h = -alpha grad G`.
    pub alpha: T,
    /// `alpha_v > 0`: the same gain in controllers 1 and 2's velocity reference, derived
    /// from their joint loop's margin ([`crate::derive()`]; at most `alpha`).
    pub alpha_velocity: T,
    /// Diagonal of `K_w` in `G = 1/2 (q - q_rest)^T K_w (q - q_rest)`.
    pub kw: SVector<T, N>,
    /// The preferred posture `q_rest`.
    pub q_rest: SVector<T, N>,
    /// `K_N` of controller 3 (scalar, 1/s).
    pub kn: T,
    /// Null-space damping `K_qd` of `xi_2 = qdd_0 = -K_qd qd - alpha grad G` at the
    /// acceleration level (1/s, per joint); see the module docs.
    pub kqd: SVector<T, N>,
    /// `D_n` of controller 7 (kg m^2, per joint): converts the acceleration `xi_2` into its
    /// null-space torque `tau_null = D_n xi_2` ([`crate::null_inertia`]).
    pub inertia: SVector<T, N>,
    /// `D_n` of controller 6 (kg m^2, per joint): controller 7's, raised where the null space
    /// must hold the gravity controller 6 leaves uncompensated ([`crate::null_inertia`]).
    pub osc_inertia: SVector<T, N>,
    /// `d` of controller 5's `D_n = d I` (kg m^2): a scalar, so that its kinematically
    /// projected torque `(I - J+ J) d xi_2` stays passive ([`crate::derive()`]).
    pub kinematic_inertia: T,
}

/// Damping of the pseudo-inverses near singular postures (SPEC sec. 6), see [`crate::pinv`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Damping<T> {
    /// Threshold on the estimate `s` of the smallest singular value of `J` below which
    /// damping starts.
    pub eps: T,
    /// Damping `lambda` reached at `s = 0`.
    pub lambda_max: T,
}

/// How controller 3 obtains `Jdot` (the full matrix) and `d/dt(J+)`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum Derivatives {
    /// From the kinematics (`crate::jdot`) and the closed form of `d/dt(J+)` (default).
    Analytic,
    /// Causal finite differences of `J` and `J+` over one tick, low-passed with
    /// [`Config::cutoff_hz`]: the original experiments' method and noise sensitivity.
    /// With the `numerical-derivatives` feature only: its differentiator state and code
    /// stay out of firmware that does not use it.
    #[cfg(feature = "numerical-derivatives")]
    Numerical,
}

/// When to require a positive-definite estimated `M`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum MassCheck {
    /// Every controller faults on an `M` that is not positive definite (default).
    Always,
    /// Only controllers that solve with `M` (6-8) fault; 1-5 multiply by it and run on.
    WhenInverted,
}

/// Everything a controller needs besides the model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Config<T: Real, const N: usize> {
    /// Task gains of controllers 1, 2.
    pub vel: VelocityGains<T>,
    /// Task gains of controllers 4-8.
    pub acc: AccelGains<T>,
    /// Task gains of controller 3.
    pub hhs: AccelGains<T>,
    /// Joint gains.
    pub joint: JointGains<T, N>,
    /// Null-space objective.
    pub null: NullSpace<T, N>,
    /// Pseudo-inverse damping.
    pub damping: Damping<T>,
    /// Cut-off (Hz) of the first-order low-pass after each numerical derivative; `None`:
    /// the raw causal difference.
    pub cutoff_hz: Option<T>,
    /// Analytic or numerical `Jdot`, `d/dt(J+)` in controller 3.
    pub hhs_derivatives: Derivatives,
    /// Which controllers fault on an indefinite `M`.
    pub mass_check: MassCheck,
    /// Feed back the shorter of the two rotations to the desired orientation (`a_d` or
    /// `-a_d`, whichever is nearer the current `a`); `false`: `a_d` as given.
    pub shortest_path: bool,
}

/// Whether every entry is finite and non-negative; this and [`non_negative`] out of line,
/// so that the vector checks of [`Config::validate`] share one copy of the test in firmware
/// (flash) instead of one per entry.
#[inline(never)]
fn all_non_negative<T: Real>(v: &[T]) -> bool {
    v.iter().all(|&x| non_negative(x))
}

/// Whether `x` is finite and non-negative.
#[inline(never)]
fn non_negative<T: Real>(x: T) -> bool {
    x.finite() && x >= T::zero()
}

/// A configuration value is not finite, or a gain is negative.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct ConfigError;

/// `m_i = M_ii(q_rest)` of `model`, floored at `1e-3 max_j M_jj` (and `1` if `M` is
/// unusable there): the joint-inertia diagonal `D` that scales every joint-space gain.
pub fn joint_inertia<T: Real, const N: usize>(
    model: &impl Dynamics<T, N>,
    q_rest: &SVector<T, N>,
) -> SVector<T, N> {
    let mut data = Data::new();
    inertia_diagonal(mass_matrix(model, &mut data, q_rest))
}

impl<T: Real, const N: usize> Config<T, N> {
    fn with_task(
        derived: &Derivation<T, N>,
        q_rest: &SVector<T, N>,
        vel: VelocityGains<T>,
        acc: AccelGains<T>,
        hhs: AccelGains<T>,
    ) -> Self {
        Self {
            vel,
            acc,
            hhs,
            joint: derived.joint,
            null: NullSpace {
                alpha: T::c(ALPHA),
                alpha_velocity: derived.velocity_alpha,
                kw: SVector::repeat(T::one()),
                q_rest: *q_rest,
                kn: T::c(10.0),
                kqd: SVector::repeat(T::c(NULL_KD)),
                inertia: derived.decoupled_inertia,
                osc_inertia: derived.osc_inertia,
                kinematic_inertia: derived.kinematic_inertia,
            },
            damping: Damping { eps: T::c(0.02), lambda_max: T::c(0.05) },
            cutoff_hz: None,
            hhs_derivatives: Derivatives::Analytic,
            mass_check: MassCheck::Always,
            shortest_path: true,
        }
    }

    /// SPEC sec. 7 "high": `K_p = 10, K_o = 50` (velocity-based); `K_p = 50,
    /// K_d = sqrt(50), K_o = 1000, K_w_o = sqrt(1000)` (acceleration-based); controller 3
    /// with `K_o = 400, K_w_o = 20`. Joint and null-space parameters as in the module docs,
    /// derived for the loop's `timing`.
    pub fn high(
        model: &impl Dynamics<T, N>,
        q_rest: &SVector<T, N>,
        timing: &LoopTiming<T>,
    ) -> Self {
        Self::high_from(&derive(model, q_rest, timing), q_rest)
    }

    /// [`Self::high`] with the joint and null-space gains of a [`Derivation`] already made
    /// for `q_rest`, so that a caller who needs both settings, or reports the derivation,
    /// derives once.
    pub fn high_from(derived: &Derivation<T, N>, q_rest: &SVector<T, N>) -> Self {
        let kd = T::c(50.0).root();
        Self::with_task(
            derived,
            q_rest,
            VelocityGains { kp: T::c(10.0), ko: T::c(50.0) },
            AccelGains { kp: T::c(50.0), kd, ko: T::c(1000.0), kwo: T::c(1000.0).root() },
            AccelGains { kp: T::c(50.0), kd, ko: T::c(400.0), kwo: T::c(20.0) },
        )
    }

    /// SPEC sec. 7 "low": `K_p = 5, K_o = 25` (velocity-based); `K_p = 25, K_d = 5,
    /// K_o = 500, K_w_o = sqrt(500)` (acceleration-based, controller 3 included).
    pub fn low(
        model: &impl Dynamics<T, N>,
        q_rest: &SVector<T, N>,
        timing: &LoopTiming<T>,
    ) -> Self {
        Self::low_from(&derive(model, q_rest, timing), q_rest)
    }

    /// [`Self::low`] with a [`Derivation`] already made, as [`Self::high_from`].
    pub fn low_from(derived: &Derivation<T, N>, q_rest: &SVector<T, N>) -> Self {
        let acc =
            AccelGains { kp: T::c(25.0), kd: T::c(5.0), ko: T::c(500.0), kwo: T::c(500.0).root() };
        let vel = VelocityGains { kp: T::c(5.0), ko: T::c(25.0) };
        Self::with_task(derived, q_rest, vel, acc, acc)
    }

    /// Checks that every number is finite and every gain non-negative (`eps` positive).
    pub fn validate(&self) -> Result<(), ConfigError> {
        let ok = |x: T| x.finite() && x >= T::zero();
        let vec_ok = |v: &SVector<T, N>| all_non_negative(v.as_slice());
        let acc_ok = |g: &AccelGains<T>| ok(g.kp) && ok(g.kd) && ok(g.ko) && ok(g.kwo);
        let valid = ok(self.vel.kp)
            && ok(self.vel.ko)
            && acc_ok(&self.acc)
            && acc_ok(&self.hhs)
            && vec_ok(&self.joint.kqp)
            && vec_ok(&self.joint.kqd)
            && vec_ok(&self.joint.ksafe)
            && vec_ok(&self.joint.klimit)
            && vec_ok(&self.joint.dlimit)
            && ok(self.null.alpha)
            && ok(self.null.alpha_velocity)
            && vec_ok(&self.null.kw)
            && vec_ok(&self.null.kqd)
            && vec_ok(&self.null.inertia)
            && vec_ok(&self.null.osc_inertia)
            && ok(self.null.kinematic_inertia)
            && self.null.q_rest.iter().all(|x| x.finite())
            && ok(self.null.kn)
            && ok(self.damping.eps)
            && self.damping.eps > T::zero()
            && ok(self.damping.lambda_max)
            && self.cutoff_hz.is_none_or(|f| ok(f) && f > T::zero());
        if valid {
            Ok(())
        } else {
            Err(ConfigError)
        }
    }
}
