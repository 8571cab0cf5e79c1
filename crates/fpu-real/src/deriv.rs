//! Causal numerical differentiation with an optional first-order low-pass (SPEC sec. 6): the
//! one velocity filter of the workspace, for the derivatives of controllers 1-3
//! (`taskspace-control`) and the servo loop's joint velocity estimate (`taskspace-servo`).
//!
//! In: a sample `x_k` (any fixed-size matrix, `R x C`; the servo's is `N x 1`) per tick, the
//! time `h > 0` since the previous sample and the cut-off `f_c` (`None`: no low-pass). Out:
//!
//! ```text
//! d_k = (x_k - x_{k-1}) * (1 / h)
//! y_k = y_{k-1} + a (d_k - y_{k-1}),   a = w h / (1 + w h),   w = 2 pi f_c
//! ```
//!
//! `a` is the backward-Euler discretisation of `1 / (1 + s / w)`: it needs no `exp`, lies in
//! `(0, 1)` for every `h > 0` and tends to the exact `1 - exp(-w h)` for `w h << 1`. Without
//! a cut-off `y_k = d_k`.
//!
//! Priming: after [`Differentiator::new`] or [`Differentiator::reset`] the first sample has
//! no predecessor and yields zero (a controller starts without a derivative kick);
//! [`Differentiator::at_rest`] and [`Differentiator::reset_at_rest`] start from a given
//! sample at rest (the servo loop's engage).
//!
//! Bad input: a period `h` that is not a positive finite number leaves the state unchanged
//! and returns the last output. A cut-off that is not a positive finite number is refused by
//! the configurations' checks (`taskspace_control::Config::validate`,
//! `taskspace_servo::ServoConfig::validate`); should one reach
//! [`Differentiator::update`] anyway, the sample is differentiated without low-pass, the
//! fallback that stays a true derivative (a held output would not).
use crate::Real;
use nalgebra::SMatrix;

/// The state of one differentiator: the previous sample and the filter output.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Differentiator<T: Real, const R: usize, const C: usize> {
    prev: SMatrix<T, R, C>,
    out: SMatrix<T, R, C>,
    primed: bool,
}

impl<T: Real, const R: usize, const C: usize> Default for Differentiator<T, R, C> {
    fn default() -> Self {
        Self::new()
    }
}

impl<T: Real, const R: usize, const C: usize> Differentiator<T, R, C> {
    /// A differentiator waiting for its first sample, which will yield zero.
    pub fn new() -> Self {
        Self { prev: SMatrix::zeros(), out: SMatrix::zeros(), primed: false }
    }

    /// A differentiator at rest at `x`: output zero, `x` the previous sample.
    pub fn at_rest(x: &SMatrix<T, R, C>) -> Self {
        Self { prev: *x, out: SMatrix::zeros(), primed: true }
    }

    /// Forgets the history: the next sample yields zero.
    pub fn reset(&mut self) {
        *self = Self::new();
    }

    /// Restarts at rest at `x` (see [`Differentiator::at_rest`]).
    pub fn reset_at_rest(&mut self, x: &SMatrix<T, R, C>) {
        *self = Self::at_rest(x);
    }

    /// The last output.
    pub fn value(&self) -> &SMatrix<T, R, C> {
        &self.out
    }

    /// Feeds sample `x` taken `h` after the previous one; returns the (filtered)
    /// derivative. `cutoff_hz = None` disables the low-pass.
    pub fn update(&mut self, x: &SMatrix<T, R, C>, h: T, cutoff_hz: Option<T>) -> SMatrix<T, R, C> {
        if !self.primed {
            self.reset_at_rest(x);
            return self.out;
        }
        if !h.positive_finite() {
            return self.out;
        }
        let inv_h = T::one() / h;
        // Element by element, no temporaries (the servo tick's budget).
        match cutoff_hz {
            Some(f) if f.positive_finite() => {
                let wh = T::two_pi() * f * h;
                let a = wh / (T::one() + wh);
                for i in 0..R * C {
                    let raw = (x[i] - self.prev[i]) * inv_h;
                    let y = self.out[i];
                    self.out[i] = y + a * (raw - y);
                }
            }
            _ => {
                for i in 0..R * C {
                    self.out[i] = (x[i] - self.prev[i]) * inv_h;
                }
            }
        }
        self.prev = *x;
        self.out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Vector1, Vector2, Vector3};

    const TWO_PI: f64 = 2.0 * core::f64::consts::PI;

    #[test]
    fn first_sample_is_zero_then_differences() {
        let mut d = Differentiator::<f64, 2, 1>::new();
        assert_eq!(d.update(&Vector2::new(1.0, 2.0), 0.1, None), Vector2::zeros());
        let v = d.update(&Vector2::new(1.5, 1.0), 0.1, None);
        assert!((v - Vector2::new(5.0, -10.0)).norm() < 1e-12);
        d.reset();
        assert_eq!(d.update(&Vector2::new(9.0, 9.0), 0.1, None), Vector2::zeros());
    }

    #[test]
    fn at_rest_differences_from_the_given_sample() {
        let mut d = Differentiator::<f64, 1, 1>::at_rest(&Vector1::new(1.0));
        assert_eq!(*d.value(), Vector1::zeros());
        // Unfiltered difference is exact on a ramp.
        let v = d.update(&Vector1::new(1.004), 0.002, None);
        assert!((v[0] - 2.0).abs() < 1e-12, "{v}");
        d.reset_at_rest(&Vector1::new(5.0));
        assert_eq!(*d.value(), Vector1::zeros());
        assert!((d.update(&Vector1::new(5.01), 0.01, None)[0] - 1.0).abs() < 1e-12);
    }

    #[test]
    fn low_pass_step_response() {
        // A ramp of slope 1 gives a raw derivative step of 1; the filtered output approaches
        // it as 1 - (1 - a)^k with a = w dt / (1 + w dt).
        let (dt, f) = (1e-3, 10.0);
        let mut d = Differentiator::<f64, 1, 1>::new();
        let a = (TWO_PI * f * dt) / (1.0 + TWO_PI * f * dt);
        let mut y = 0.0;
        for k in 0..=20 {
            y = d.update(&Vector1::new(k as f64 * dt), dt, Some(f))[0];
        }
        assert!((y - (1.0 - (1.0 - a).powi(20))).abs() < 1e-12);
    }

    #[test]
    fn filtered_estimate_converges_with_the_filter_time_constant() {
        // Ramp of 1 rad/s sampled at 1 kHz through a 10 Hz filter: after one time constant
        // (1 / (2 pi 10) s) the estimate is close to 1 - 1/e of the true rate.
        let (h, fc) = (1e-3, 10.0);
        let mut d = Differentiator::<f64, 1, 1>::at_rest(&Vector1::new(0.0));
        let n = (1.0 / (TWO_PI * fc) / h + 0.5) as usize;
        let mut v = 0.0;
        for k in 1..=n {
            v = d.update(&Vector1::new(k as f64 * h), h, Some(fc))[0];
        }
        assert!((v - (1.0 - (-1.0f64).exp())).abs() < 0.02, "{v}");
    }

    #[test]
    fn bad_interval_keeps_the_state() {
        let mut d = Differentiator::<f32, 1, 1>::at_rest(&Vector1::new(0.0));
        for h in [0.0, -1e-3, f32::NAN, f32::INFINITY] {
            assert_eq!(d.update(&Vector1::new(1.0), h, Some(20.0))[0], 0.0);
        }
        // The previous sample is still the one before the bad intervals.
        assert_eq!(d.update(&Vector1::new(0.5), 0.5, None)[0], 1.0);
    }

    #[test]
    fn invalid_cutoff_falls_back_to_the_raw_difference() {
        for f in [0.0, -3.0, f64::NAN, f64::INFINITY] {
            let mut d = Differentiator::<f64, 1, 1>::at_rest(&Vector1::new(0.0));
            assert_eq!(d.update(&Vector1::new(0.3), 0.1, Some(f))[0], 0.3 * (1.0 / 0.1));
        }
    }

    /// The arithmetic the servo loop's results rest on, bit for bit: the difference times
    /// `1 / h`, then `y += a (raw - y)` with `a = w h / (1 + w h)`, `w = 2 pi f_c`.
    #[test]
    fn arithmetic_is_bit_exact() {
        fn check<T: Real>(to_bits: fn(T) -> u64) {
            let (f, h) = (T::c(40.0), T::c(0.002));
            let mut d = Differentiator::<T, 3, 1>::at_rest(&Vector3::zeros());
            let (mut p, mut y) = (Vector3::<T>::zeros(), Vector3::<T>::zeros());
            for k in 1..50 {
                let kf = T::c(k as f64);
                let q = Vector3::new(
                    (kf * T::c(0.013)).sincos().0,
                    kf * kf * T::c(1e-4),
                    T::c(0.7) - kf * T::c(3e-3),
                );
                let wc = T::two_pi() * f;
                let x = wc * h;
                let a = x / (T::one() + x);
                let inv_h = T::one() / h;
                for i in 0..3 {
                    let raw = (q[i] - p[i]) * inv_h;
                    let step = a * (raw - y[i]);
                    y[i] += step;
                }
                p = q;
                let out = d.update(&q, h, Some(f));
                for i in 0..3 {
                    assert_eq!(to_bits(out[i]), to_bits(y[i]), "tick {k}, joint {i}");
                }
            }
        }
        check::<f64>(f64::to_bits);
        check::<f32>(|x| u64::from(x.to_bits()));
    }
}
