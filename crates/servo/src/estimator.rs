//! Joint velocity estimate of the servo loop: causal finite difference of the measured
//! positions, then a first-order low-pass (SPEC section 6).
//!
//! In: `q_k` (N, measured), the time `h` since the previous accepted sample. Out: `qd_k` (N).
//!
//! ```text
//! qd_raw = (q_k - q_{k-1}) / h
//! qd_k   = qd_{k-1} + a (qd_raw - qd_{k-1}),   a = w_c h / (1 + w_c h)
//! ```
//!
//! The coefficient is the backward-Euler discretisation of `1 / (1 + s / w_c)`,
//! `w_c = 2 pi f_c`: it needs no `exp`, lies in `(0, 1]` for every `h > 0`, and tends to the
//! exact `1 - exp(-w_c h)` for `w_c h << 1`. A cut-off of zero or below (or not finite) means
//! no filter (`a = 1`).
use fpu_real::Real;
use nalgebra::SVector;

/// Differentiating low-pass velocity estimator.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct VelocityEstimator<T: Real, const N: usize> {
    /// Cut-off frequency `f_c` (Hz); `<= 0` disables the filter.
    pub cutoff_hz: T,
    q_prev: SVector<T, N>,
    qd: SVector<T, N>,
    primed: bool,
}

impl<T: Real, const N: usize> VelocityEstimator<T, N> {
    /// An estimator with cut-off `cutoff_hz`, waiting for its first sample.
    pub fn new(cutoff_hz: T) -> Self {
        Self { cutoff_hz, q_prev: SVector::zeros(), qd: SVector::zeros(), primed: false }
    }

    /// Starts from `q` at rest (the first sample has no predecessor to difference with).
    pub fn reset(&mut self, q: &SVector<T, N>) {
        self.q_prev = *q;
        self.qd = SVector::zeros();
        self.primed = true;
    }

    /// The filter coefficient `a` for a sample interval `h`.
    pub fn coefficient(&self, h: T) -> T {
        let wc = T::two_pi() * self.cutoff_hz;
        // `wc > 0` is false for NaN too.
        if wc.partial_cmp(&T::zero()) != Some(core::cmp::Ordering::Greater) || !wc.finite() {
            return T::one();
        }
        let x = wc * h;
        x / (T::one() + x)
    }

    /// Accepts `q` measured `h` seconds after the previous sample; returns the estimate.
    /// A non-positive or non-finite `h` leaves the estimate unchanged.
    pub fn update(&mut self, q: &SVector<T, N>, h: T) -> SVector<T, N> {
        if !self.primed {
            self.reset(q);
            return self.qd;
        }
        if h > T::zero() && h.finite() {
            let a = self.coefficient(h);
            let inv_h = T::one() / h;
            for i in 0..N {
                let raw = (q[i] - self.q_prev[i]) * inv_h;
                let step = a * (raw - self.qd[i]);
                self.qd[i] += step;
            }
            self.q_prev = *q;
        }
        self.qd
    }

    /// The current estimate.
    pub fn velocity(&self) -> SVector<T, N> {
        self.qd
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector1;

    #[test]
    fn unfiltered_difference_is_exact_on_a_ramp() {
        let mut e = VelocityEstimator::<f64, 1>::new(0.0);
        e.reset(&Vector1::new(1.0));
        let v = e.update(&Vector1::new(1.004), 0.002);
        assert!((v[0] - 2.0).abs() < 1e-12);
    }

    #[test]
    fn filtered_estimate_converges_with_the_filter_time_constant() {
        // Ramp of 1 rad/s sampled at 1 kHz through a 10 Hz filter: after one time constant
        // (1 / (2 pi 10) s) the estimate is close to 1 - 1/e of the true rate.
        let (h, fc) = (1e-3, 10.0);
        let mut e = VelocityEstimator::<f64, 1>::new(fc);
        e.reset(&Vector1::new(0.0));
        let tau = 1.0 / (2.0 * core::f64::consts::PI * fc);
        let n = (tau / h + 0.5) as usize;
        let mut v = 0.0;
        for k in 1..=n {
            v = e.update(&Vector1::new(k as f64 * h), h)[0];
        }
        // 1 - 1/e.
        assert!((v - 0.632_120_558_828_557_7).abs() < 0.02, "{v}");
        let a = e.coefficient(h);
        assert!((a - 0.0628318 / 1.0628318).abs() < 1e-6);
    }

    #[test]
    fn bad_interval_keeps_the_estimate() {
        let mut e = VelocityEstimator::<f32, 1>::new(20.0);
        e.reset(&Vector1::new(0.0));
        let v = e.update(&Vector1::new(1.0), 0.0);
        assert_eq!(v[0], 0.0);
        let v = e.update(&Vector1::new(1.0), f32::NAN);
        assert_eq!(v[0], 0.0);
    }
}
