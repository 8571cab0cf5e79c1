//! Phase margin of one joint-space or null-space loop behind the servo's lags: the stability
//! criterion of gain derivation and of setup ([`crate::config`], [`crate::check()`]).
//!
//! A loop `tau = -D (k_d qd + k_p e)` on an arm `M qdd = tau` decouples at one posture into
//! modes `s^2 + mu k_d s + mu k_p`, one per eigenvalue `mu` of `M^-1 D` (of `M^-1 P D` for a
//! loop projected by `P`). Each mode's open loop, with what lies between a sample and the
//! torque it causes, is
//!
//! ```text
//! L(s) = mu (k_p + k_d s V(s)) A(s) exp(-s T) / s^2
//! T    = (delay_ticks + 1/2) dt                      the computation's delay and the hold
//! V(s) = exp(-s dt/2) / (1 + s / w_v)                the velocity estimate: a backward
//!                                                    difference, low-passed at w_v
//! A(s) = w_a^2 / (s^2 + 2 zeta w_a s + w_a^2)        the actuators' closed torque loop
//! ```
//!
//! Controllers 1 and 2 add a velocity reference `qd_r = -R q` fed back from the measured
//! posture (`R = J+ K J + alpha (I - J+ J)` at one posture), which reaches the torque through
//! the backward difference `qdd_r`, through `k_d qd_r` and, in controller 1, through the
//! integrated `q_r`. A mode of rate `r` of `R` on a joint mode `mu` then has
//!
//! ```text
//! L(s) = [mu (k_p + k_d s V(s)) + r (s exp(-s dt/2) + mu k_d + mu k_p / s)] A(s) exp(-s T) / s^2
//! ```
//!
//! ([`reference_margin`]; `r = 0` is the loop above). The reference's path has no low-pass,
//! so it takes less phase than the damping's, but it adds to the same crossover.
//!
//! In: `mu` (1/kg m^2 times the gains' inertia, dimensionless for rate gains), `k_p` (1/s^2),
//! `k_d` (1/s) and the [`LoopTiming`]. Out: the phase margin `pi + arg L(j w_c)` (rad) at the
//! gain crossover `|L(j w_c)| = 1`, and the largest factor on `mu` that keeps a required
//! margin. A faster mode crosses over higher, where the lags take more phase, so the fastest
//! mode of a loop is the one to check. Reference: K. J. Astrom, R. M. Murray, *Feedback
//! Systems*, 2nd ed., 2021, ch. 10 (phase margin, time delay).
use fpu_real::Real;

/// What lies between a sensor sample and the torque it causes (module docs).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LoopTiming<T> {
    /// Servo period `dt` (s).
    pub dt: T,
    /// Whole ticks between a sample and the command computed from it taking effect.
    pub delay_ticks: T,
    /// -3 dB bandwidth of the actuators' torque loop (Hz); the slowest joint's.
    pub actuator_hz: T,
    /// Damping ratio `zeta` of the torque loop.
    pub actuator_damping: T,
    /// Cut-off of the velocity estimate's low-pass (Hz); `None`: the raw difference.
    pub velocity_cutoff_hz: Option<T>,
}

impl<T: Real> LoopTiming<T> {
    /// The built-in arm's loop in the simulator: a 500 Hz servo, one tick of delay, 60 Hz
    /// torque loops with `zeta = 1/sqrt 2` and a 40 Hz velocity low-pass (what
    /// `taskspace_sim`'s `SimConfig::builtin().loop_timing()` gives, tested there).
    pub fn builtin_hydraulic() -> Self {
        Self {
            dt: T::c(0.002),
            delay_ticks: T::one(),
            actuator_hz: T::c(60.0),
            actuator_damping: T::c(core::f64::consts::FRAC_1_SQRT_2),
            velocity_cutoff_hz: Some(T::c(40.0)),
        }
    }

    /// Whether every number is a positive finite value (the delay may be zero).
    pub fn is_valid(&self) -> bool {
        self.dt.positive_finite()
            && self.delay_ticks.finite()
            && self.delay_ticks >= T::zero()
            && self.actuator_hz.positive_finite()
            && self.actuator_damping.positive_finite()
            && self.velocity_cutoff_hz.is_none_or(|f| f.positive_finite())
    }
}

/// The phase margin every derived loop keeps: 30 degrees.
pub fn required_margin<T: Real>() -> T {
    T::c(30.0 * core::f64::consts::PI / 180.0)
}

/// The least phase margin setup accepts ([`crate::check()`]): 25 degrees. Below the derived
/// loops' 30, so that they pass whatever the rounding of a recomputed mode, and below the
/// 29 that SPEC sec. 7's orientation gains (`K_o = 1000`, `K_w_o = sqrt 1000`, damping
/// ratio 1/2) keep behind the built-in arm's loop.
pub fn accepted_margin<T: Real>() -> T {
    T::c(25.0 * core::f64::consts::PI / 180.0)
}

/// `atan(t)` for `t` in `[0, 1]`: three half-angle steps bring `t` below `tan(pi/32)`, where
/// the series to `t^11` is within 1e-13 (and within `f32` rounding).
fn atan_unit<T: Real>(t: T) -> T {
    let half = |x: T| x / (T::one() + (T::one() + x * x).root());
    let x = half(half(half(t)));
    let x2 = x * x;
    let mut sum = T::zero();
    for k in (0..6u32).rev() {
        let (n, sign) = (T::from_count(2 * k + 1), if k % 2 == 0 { T::one() } else { -T::one() });
        sum = sum * x2 + sign / n;
    }
    T::c(8.0) * x * sum
}

/// The angle of `(x, y)` in `(-pi, pi]`; `0` at the origin.
fn atan2<T: Real>(y: T, x: T) -> T {
    let (ax, ay) = (x.abs(), y.abs());
    if !(ax > T::zero() || ay > T::zero()) {
        return T::zero();
    }
    let a = if ay > ax { T::frac_pi_2() - atan_unit(ax / ay) } else { atan_unit(ay / ax) };
    let a = if x < T::zero() { T::pi() - a } else { a };
    if y < T::zero() {
        -a
    } else {
        a
    }
}

/// The numerator of `L` at `s = j w`, as `(re, im)`: `mu (k_p + k_d s V(s))` plus, for a
/// reference rate `r > 0`, `r (s exp(-s dt/2) + mu k_d + mu k_p / s)`.
fn numerator<T: Real>(mu: T, kp: T, kd: T, r: T, w: T, t: &LoopTiming<T>) -> (T, T) {
    let (s, c) = (w * t.dt * T::c(0.5)).sincos();
    // j w exp(-j w dt/2) = w (sin, cos), then over (1 + j w / w_v).
    let (d_re, d_im) = (w * s, w * c);
    let (mut re, mut im) = (d_re, d_im);
    if let Some(f) = t.velocity_cutoff_hz {
        let x = w / (T::two_pi() * f);
        let den = T::one() + x * x;
        (re, im) = ((re + im * x) / den, (im - re * x) / den);
    }
    let (re, im) = (mu * (kp + kd * re), mu * kd * im);
    if r > T::zero() {
        // 1 / (j w) = -j / w.
        (re + r * (d_re + mu * kd), im + r * (d_im - mu * kp / w))
    } else {
        (re, im)
    }
}

/// `|A(j w)|` and the phase lag of `A` (rad, in `[0, pi)`).
fn actuator<T: Real>(w: T, t: &LoopTiming<T>) -> (T, T) {
    let r = w / (T::two_pi() * t.actuator_hz);
    let (re, im) = (T::one() - r * r, T::c(2.0) * t.actuator_damping * r);
    (T::one() / (re * re + im * im).root(), atan2(im, re))
}

/// `|L(j w)|`.
fn gain<T: Real>(mu: T, kp: T, kd: T, r: T, w: T, t: &LoopTiming<T>) -> T {
    let (re, im) = numerator(mu, kp, kd, r, w, t);
    (re * re + im * im).root() * actuator(w, t).0 / (w * w)
}

/// The phase margin (rad) of the mode `mu` of the loop `(k_p, k_d)`; `None` if there is no
/// loop (`mu k_p` and `mu k_d` zero), the inputs are not finite and non-negative, or the
/// timing is invalid. Negative: the mode is unstable.
pub fn phase_margin<T: Real>(mu: T, kp: T, kd: T, t: &LoopTiming<T>) -> Option<T> {
    reference_margin(mu, kp, kd, T::zero(), t)
}

/// The phase margin (rad) of the mode `mu` of the loop `(k_p, k_d)` carrying a velocity
/// reference of rate `r` (1/s; module docs); as [`phase_margin`] otherwise, which is
/// `r = 0`.
pub fn reference_margin<T: Real>(mu: T, kp: T, kd: T, r: T, t: &LoopTiming<T>) -> Option<T> {
    let ok = |x: T| x.finite() && x >= T::zero();
    let any = mu * (kp + kd) > T::zero() || r > T::zero();
    if !(ok(mu) && ok(kp) && ok(kd) && ok(r) && t.is_valid() && any) {
        return None;
    }
    // |L| falls from infinity to zero over the bracket; bisect on a logarithmic scale.
    let (mut lo, mut hi) = (T::c(1e-4), T::c(1e7));
    for _ in 0..64 {
        let mid = (lo * hi).root();
        if gain(mu, kp, kd, r, mid, t) > T::one() {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    let w = (lo * hi).root();
    let (re, im) = numerator(mu, kp, kd, r, w, t);
    let delay = w * t.dt * (t.delay_ticks + T::c(0.5));
    Some(atan2(im, re) - delay - actuator(w, t).1)
}

/// The largest factor `s` in `(0, 1]` for which `holds(s)`: `1` if it holds there, else
/// found by halving `s` until it holds and bisecting back up (64 steps each). `None` if no
/// factor down to `2^-64` holds.
fn largest_factor<T: Real>(holds: impl Fn(T) -> bool) -> Option<T> {
    if holds(T::one()) {
        return Some(T::one());
    }
    let (mut lo, mut hi) = (T::c(0.5), T::one());
    let mut found = false;
    for _ in 0..64 {
        if holds(lo) {
            found = true;
            break;
        }
        (lo, hi) = (lo * T::c(0.5), lo);
    }
    if !found {
        return None;
    }
    for _ in 0..64 {
        let mid = (lo + hi) * T::c(0.5);
        if holds(mid) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    Some(lo)
}

/// The largest factor `s` in `(0, 1]` on `mu` whose mode keeps the margin `required`: `1` if
/// `mu` itself does (or there is no loop). `None` if no factor down to `2^-64` holds it.
pub fn largest_scale<T: Real>(mu: T, kp: T, kd: T, t: &LoopTiming<T>, required: T) -> Option<T> {
    largest_factor(|s: T| phase_margin(s * mu, kp, kd, t).is_none_or(|pm| pm >= required))
}

/// The largest factor `s` in `(0, 1]` on the reference rate `r` that keeps the margin
/// `required` on the mode `mu` of the loop `(k_p, k_d)` ([`reference_margin`]). `None` if
/// no factor down to `2^-64` holds it (the loop without the reference is already short).
pub fn largest_reference_rate<T: Real>(
    mu: T,
    kp: T,
    kd: T,
    r: T,
    t: &LoopTiming<T>,
    required: T,
) -> Option<T> {
    largest_factor(|s: T| reference_margin(mu, kp, kd, s * r, t).is_none_or(|pm| pm >= required))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// No actuator lag worth the name and no filter: only the delay and the hold.
    fn ideal(dt: f64) -> LoopTiming<f64> {
        LoopTiming {
            dt,
            delay_ticks: 1.0,
            actuator_hz: 1e9,
            actuator_damping: 0.7,
            velocity_cutoff_hz: None,
        }
    }

    #[test]
    fn atan2_matches_libm_on_every_quadrant() {
        for i in 0..400 {
            let a = -3.1 + 0.0155 * f64::from(i);
            for r in [1e-6, 0.3, 1.0, 7e5] {
                let (s, c) = (r * libm::sin(a), r * libm::cos(a));
                let (ours, theirs) = (atan2(s, c), libm::atan2(s, c));
                assert!((ours - theirs).abs() < 1e-12, "{a} {r}: {ours} {theirs}");
                let ours32 = atan2(s as f32, c as f32);
                assert!((f64::from(ours32) - theirs).abs() < 1e-6, "{a} {r}: {ours32}");
            }
        }
        assert_eq!(atan2(0.0, 0.0), 0.0);
        assert!((atan2(0.0, -1.0) - core::f64::consts::PI).abs() < 1e-15);
    }

    #[test]
    fn a_damping_loop_behind_a_delay_has_the_textbook_margin() {
        // mu k_d / s behind exp(-s (1.5 dt)) and the half tick of the difference: the
        // crossover is at mu k_d, the margin pi/2 - w (2 dt).
        let t = ideal(0.002);
        for w in [5.0, 50.0, 300.0] {
            let pm = phase_margin(w, 0.0, 1.0, &t).unwrap_or(f64::NAN);
            let expected = core::f64::consts::FRAC_PI_2 - w * 2.0 * t.dt;
            assert!((pm - expected).abs() < 1e-6, "{w}: {pm} {expected}");
        }
    }

    #[test]
    fn faster_modes_and_slower_actuators_lose_margin() {
        let t = LoopTiming::<f64>::builtin_hydraulic();
        let pm = |mu: f64, t: &LoopTiming<f64>| phase_margin(mu, 100.0, 20.0, t).unwrap_or(0.0);
        assert!(pm(3.5, &t) > pm(7.0, &t) && pm(7.0, &t) > pm(14.0, &t));
        let slow = LoopTiming { actuator_hz: 20.0, ..t };
        assert!(pm(3.5, &slow) < pm(3.5, &t));
        // The 400 D, 40 D joint gains once tried on the built-in arm (coupling 3.5) rang
        // at 25 Hz; the loop has no margin left there.
        assert!(phase_margin(3.5, 400.0 / 40.0 * 40.0, 40.0, &t).unwrap_or(1.0) < 0.1);
    }

    #[test]
    fn the_largest_scale_keeps_exactly_the_required_margin() {
        let t = LoopTiming::<f64>::builtin_hydraulic();
        let req = required_margin::<f64>();
        assert_eq!(largest_scale(1.0, 100.0, 20.0, &t, req), Some(1.0));
        let s = largest_scale(20.0, 100.0, 20.0, &t, req).unwrap_or(0.0);
        assert!(s > 0.0 && s < 1.0, "{s}");
        let at = phase_margin(s * 20.0, 100.0, 20.0, &t).unwrap_or(0.0);
        assert!(at >= req && at - req < 1e-9, "{at}");
        // No loop, and a timing no gain survives.
        assert_eq!(largest_scale(0.0, 100.0, 20.0, &t, req), Some(1.0));
        let hopeless = LoopTiming { delay_ticks: 1e9, ..t };
        assert_eq!(largest_scale(1.0, 100.0, 20.0, &hopeless, req), None);
    }

    #[test]
    fn bad_inputs_give_no_margin() {
        let t = LoopTiming::<f64>::builtin_hydraulic();
        assert_eq!(phase_margin(f64::NAN, 1.0, 1.0, &t), None);
        assert_eq!(phase_margin(1.0, -1.0, 1.0, &t), None);
        assert_eq!(phase_margin(1.0, 1.0, 1.0, &LoopTiming { dt: 0.0, ..t }), None);
        let no_filter = LoopTiming { velocity_cutoff_hz: Some(f64::INFINITY), ..t };
        assert_eq!(phase_margin(1.0, 1.0, 1.0, &no_filter), None);
        assert_eq!(reference_margin(1.0, 1.0, 1.0, -1.0, &t), None);
        assert_eq!(reference_margin(1.0, 1.0, 1.0, f64::NAN, &t), None);
    }

    #[test]
    fn a_reference_alone_behind_a_delay_has_the_textbook_margin() {
        // r s exp(-s dt/2) / s^2 behind exp(-s (1.5 dt)): crossover at r, margin
        // pi/2 - r (2 dt), as the damping loop without a filter.
        let t = ideal(0.002);
        for r in [5.0, 50.0, 300.0] {
            let pm = reference_margin(0.0, 0.0, 0.0, r, &t).unwrap_or(f64::NAN);
            let expected = core::f64::consts::FRAC_PI_2 - r * 2.0 * t.dt;
            assert!((pm - expected).abs() < 1e-6, "{r}: {pm} {expected}");
        }
    }

    #[test]
    fn a_faster_reference_takes_margin_from_the_joint_loop() {
        let t = LoopTiming::<f64>::builtin_hydraulic();
        let pm = |r: f64| reference_margin(3.5, 100.0, 20.0, r, &t).unwrap_or(f64::NAN);
        assert_eq!(pm(0.0).to_bits(), phase_margin(3.5, 100.0, 20.0, &t).unwrap_or(0.0).to_bits());
        assert!(pm(0.0) > pm(5.0) && pm(5.0) > pm(25.0) && pm(25.0) > pm(50.0));
        // The joint loop alone keeps the required 30 deg; with the posture fed back at the
        // former alpha = 50 it keeps under 10.
        assert!(pm(0.0) > required_margin::<f64>() && pm(50.0) < 10f64.to_radians());
    }

    #[test]
    fn the_largest_reference_rate_keeps_exactly_the_required_margin() {
        let t = LoopTiming::<f64>::builtin_hydraulic();
        let req = required_margin::<f64>();
        let s = largest_reference_rate(3.5, 100.0, 20.0, 50.0, &t, req).unwrap_or(0.0);
        assert!(s > 0.0 && s < 1.0, "{s}");
        let at = reference_margin(3.5, 100.0, 20.0, s * 50.0, &t).unwrap_or(0.0);
        assert!(at >= req && at - req < 1e-9, "{at}");
        assert_eq!(largest_reference_rate(0.1, 100.0, 20.0, 1.0, &t, req), Some(1.0));
        // A joint loop already short of the margin leaves no rate for the reference.
        assert_eq!(largest_reference_rate(20.0, 100.0, 20.0, 50.0, &t, req), None);
    }
}
