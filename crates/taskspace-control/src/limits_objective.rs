//! Joint-limit avoidance as a null-space objective: a margin-activated criterion `G_L(q)`
//! that is exactly zero away from the limits, and how it combines with the rest posture
//! ([`NullObjective`]).
//!
//! In: `q`, `qd` (N, rad, rad/s), the limits `q_min < q_max` (N, rad; the model's). Out: the
//! gradient `grad G_L` (N, rad, the units of the posture gradient `K_w (q - q_rest)`) and
//! the product `H_L qd` of its (diagonal) Hessian with `qd` (N, rad/s), which controller 3
//! needs for `hdot`.
//!
//! Per joint, with the range `r = q_max - q_min`, the zone width `w = ZONE_FRACTION r` and the
//! penetration `p` into the zone at either end (`p = q_min + w - q` at the lower end,
//! `q - q_max + w` at the upper, zero outside the zones), the gradient pushes away from the
//! limit with magnitude
//!
//! ```text
//! g(p) = k p^2 / (2 w)        0 <= p <= w   (zero and zero slope at the zone's edge: C^1)
//! g(p) = k (p - w / 2)        p > w         (past the limit: linear, same slope k)
//! ```
//!
//! so `G_L` is C^2, its Hessian `k min(p, w) / w` continuous and never above `k`.
//!
//! Why this one and not the classic `sum r^2 / ((q_max - q)(q - q_min))` (Liegeois 1977;
//! Chan, Dubey 1995): that criterion acts everywhere, so it would move the null space of
//! every task that never comes near a limit, and its gradient and Hessian grow without bound
//! at the limit, where an unbounded null-space stiffness would break the phase margin the
//! derivation gives the null-space loop. The margin-activated one leaves the rest of the
//! range to the posture objective and has a bounded stiffness.
//!
//! The gain (the rule, [`JointLimits::from_limits`]): `k = K_w`, the posture weight. With
//! `alpha`, the null-space damping `K_qd` and the inertias `D_n` the derivation made for the
//! posture loop ([`crate::derive()`]), the limit loop's stiffness is then at most the
//! posture loop's: alone ([`NullObjective::Limits`]) it never runs faster than the loop the
//! margin was derived for; with the posture ([`NullObjective::Both`]) the two add, at most
//! twice the posture stiffness, and only inside a zone. That is what the acceleration-level
//! null spaces (controllers 3-8) run; at the velocity level (controllers 1, 2) the sum is
//! scaled per joint by `max(K_w, k) / (K_w + k)`, never stiffer than either part alone
//! ([`crate::nullspace::grad_velocity`]; why: the crate's `DESIGN.md`). No gain in N m/rad
//! appears.
use crate::config::ConfigError;
use fpu_real::Real;
use nalgebra::SVector;

/// Width of each avoidance zone as a fraction of the joint's range: wide enough that the
/// zone's spring (`sqrt(alpha)` rad/s on the posture gains) stops a joint at task speeds
/// before the servo's soft-limit zone (0.05 rad), narrow enough to leave most of the range
/// to the posture objective.
pub const ZONE_FRACTION: f64 = 0.15;

/// What the redundancy is spent on.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum NullObjective {
    /// The rest posture only: `grad G = K_w (q - q_rest)` (SPEC sec. 2; default).
    #[default]
    Posture,
    /// Joint-limit avoidance only: `grad G = grad G_L`.
    Limits,
    /// Both: `grad G = K_w (q - q_rest) + grad G_L` (at the velocity level scaled, see the
    /// module docs).
    Both,
}

/// The limit criterion's parameters per joint (module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointLimits<T: Real, const N: usize> {
    /// Lower limits (rad).
    pub q_min: SVector<T, N>,
    /// Upper limits (rad).
    pub q_max: SVector<T, N>,
    /// Zone widths `w` (rad).
    pub zone: SVector<T, N>,
    /// Weights `k` (dimensionless, as `K_w`).
    pub weight: SVector<T, N>,
}

impl<T: Real, const N: usize> JointLimits<T, N> {
    /// No criterion: zero zones, zero gradient everywhere.
    pub fn none() -> Self {
        let z = SVector::zeros();
        Self { q_min: z, q_max: z, zone: z, weight: z }
    }

    /// The rule of the module docs: `w = ZONE_FRACTION (q_max - q_min)`, `k = K_w`. `Err`
    /// if a limit is not finite, a range not positive or a weight negative.
    pub fn from_limits(
        q_min: &SVector<T, N>,
        q_max: &SVector<T, N>,
        kw: &SVector<T, N>,
    ) -> Result<Self, ConfigError> {
        let lim = Self {
            q_min: *q_min,
            q_max: *q_max,
            zone: (q_max - q_min) * T::c(ZONE_FRACTION),
            weight: *kw,
        };
        lim.validate().map(|()| lim)
    }

    /// Whether every number is finite, each range and zone non-negative, no zone wider than
    /// half its range and every weight non-negative.
    pub fn validate(&self) -> Result<(), ConfigError> {
        let ok = (0..N).all(|i| {
            let (lo, hi, w, k) = (self.q_min[i], self.q_max[i], self.zone[i], self.weight[i]);
            let finite = lo.finite() && hi.finite() && w.finite() && k.finite();
            finite && hi >= lo && w >= T::zero() && w * T::c(2.0) <= hi - lo && k >= T::zero()
        });
        if ok {
            Ok(())
        } else {
            Err(ConfigError)
        }
    }

    /// The penetration of joint `i` into its lower and upper zones (rad, `>= 0`).
    #[inline]
    fn penetration(&self, i: usize, q: T) -> (T, T) {
        let w = self.zone[i];
        let lo = (self.q_min[i] + w - q).max(T::zero());
        let hi = (q - self.q_max[i] + w).max(T::zero());
        (lo, hi)
    }

    /// `grad G_L` (N, rad): positive below a lower zone's edge, negative above an upper one's,
    /// zero between and for a zero-width zone.
    pub fn gradient(&self, q: &SVector<T, N>) -> SVector<T, N> {
        SVector::from_fn(|i, _| {
            let (lo, hi) = self.penetration(i, q[i]);
            let w = self.zone[i];
            let g = |p: T| {
                if !(p > T::zero() && w > T::zero()) {
                    T::zero()
                } else if p <= w {
                    p * p / (w * T::c(2.0))
                } else {
                    p - w * T::c(0.5)
                }
            };
            self.weight[i] * (g(hi) - g(lo))
        })
    }

    /// `H_L qd` (N, rad/s): the time derivative of [`Self::gradient`] along `qd`.
    pub fn hessian_mul(&self, q: &SVector<T, N>, qd: &SVector<T, N>) -> SVector<T, N> {
        SVector::from_fn(|i, _| {
            let (lo, hi) = self.penetration(i, q[i]);
            let w = self.zone[i];
            // The slope `min(p, w) / w` of each side; the lower side's gradient falls as `q`
            // rises, so its slope enters with the same sign as the upper's.
            let s = |p: T| if p > T::zero() && w > T::zero() { p.min(w) / w } else { T::zero() };
            self.weight[i] * (s(lo) + s(hi)) * qd[i]
        })
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used)]
    use super::*;
    use nalgebra::Vector2;

    fn limits() -> JointLimits<f64, 2> {
        let (lo, hi) = (Vector2::new(-1.0, 0.0), Vector2::new(1.0, 3.0));
        JointLimits::from_limits(&lo, &hi, &Vector2::new(1.0, 2.0)).unwrap()
    }

    #[test]
    fn zero_away_from_the_limits_and_pushing_away_inside_the_zones() {
        let l = limits();
        // Zones 0.3 and 0.45 wide.
        assert!((l.zone - Vector2::new(0.3, 0.45)).norm() < 1e-15);
        let qd = Vector2::new(1.0, -1.0);
        let mid = Vector2::new(0.0, 1.5);
        assert_eq!(l.gradient(&mid), Vector2::zeros());
        assert_eq!(l.hessian_mul(&mid, &qd), Vector2::zeros());
        // Joint 0 0.2 into its lower zone: g = -0.04 / 0.6; joint 1 at its upper limit:
        // g = 2 * 0.45 / 2.
        let g = l.gradient(&Vector2::new(-0.9, 3.0));
        assert!((g - Vector2::new(-0.04 / 0.6, 0.45)).norm() < 1e-15, "{g}");
        // Past the limit: linear with the slope k.
        let g = l.gradient(&Vector2::new(-1.5, 0.0));
        assert!((g - Vector2::new(-(0.8 - 0.15), -2.0 * 0.225)).norm() < 1e-15, "{g}");
    }

    #[test]
    fn hessian_is_the_derivative_of_the_gradient_and_continuous_at_the_edges() {
        let l = limits();
        let qd = Vector2::new(1.0, 1.0);
        for i in 0..400 {
            let q = Vector2::new(-1.6 + 0.008 * f64::from(i), -0.6 + 0.0105 * f64::from(i));
            let h = 1e-7;
            let fd = (l.gradient(&(q + qd * h)) - l.gradient(&(q - qd * h))) / (2.0 * h);
            assert!((fd - l.hessian_mul(&q, &qd)).norm() < 1e-6, "{q}: {fd}");
        }
        // At a zone's edge the gradient and its slope are zero from both sides (C^1).
        let edge = Vector2::new(-0.7, 1.5);
        for side in [-1e-9, 1e-9] {
            let q = edge + Vector2::new(side, 0.0);
            assert!(l.gradient(&q).norm() < 1e-17 && l.hessian_mul(&q, &qd).norm() < 1e-8);
        }
    }

    #[test]
    fn bad_limits_are_refused_and_no_limits_do_nothing() {
        let k = Vector2::new(1.0, 1.0);
        let bad = [
            (Vector2::new(1.0, 0.0), Vector2::new(0.0, 1.0)),
            (Vector2::new(f64::NAN, 0.0), Vector2::new(1.0, 1.0)),
        ];
        for (lo, hi) in bad {
            assert_eq!(JointLimits::from_limits(&lo, &hi, &k), Err(ConfigError));
        }
        let lo = Vector2::new(0.0, 0.0);
        assert_eq!(JointLimits::from_limits(&lo, &k, &-k), Err(ConfigError));
        let none = JointLimits::<f64, 2>::none();
        let q = Vector2::new(-5.0, 5.0);
        assert_eq!(none.gradient(&q), Vector2::zeros());
        assert_eq!(none.hessian_mul(&q, &k), Vector2::zeros());
    }
}
