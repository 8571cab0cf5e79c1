//! Offline zero-phase low-pass filtering and differentiation of sampled joint signals (host
//! only: the whole record is available, so the filter may run backwards in time).
//!
//! In: a signal `x[k]` sampled every `h` seconds (one joint, `K` samples). Out: the filtered
//! signal and its first and second derivatives (`K` samples each).
//!
//! - Low pass: second-order Butterworth by the bilinear transform with the cut-off prewarped,
//!   `K = tan(pi f_c h)`, `b = K^2 (1, 2, 1) / n`, `a = (1, 2 (K^2 - 1) / n,
//!   (1 - sqrt2 K + K^2) / n)`, `n = 1 + sqrt2 K + K^2` (A. V. Oppenheim & R. W. Schafer,
//!   *Discrete-Time Signal Processing*, 3rd ed., 2010, sec. 7.3), transposed direct form II.
//! - Zero phase: run forward, then backward over the reversed result (F. Gustafsson,
//!   "Determining the initial states in forward-backward filtering", IEEE TSP 44(4), 1996):
//!   the phase cancels, the magnitude is squared (-6 dB at `f_c`, 4th-order roll-off). Each
//!   pass starts in the steady state of its first sample, so a signal that begins at rest
//!   (the excitation starts with the arm held still) has no start-up transient; the end of a
//!   record, where the backward pass starts mid-motion, should be trimmed by a few time
//!   constants `1 / f_c`.
//! - Derivatives: central differences of the filtered signal, `xd = (x[k+1] - x[k-1]) / 2h`,
//!   `xdd = (x[k+1] - 2 x[k] + x[k-1]) / h^2` (error `O(h^2 w^2)` relative at frequency `w`,
//!   negligible below `f_c`); the end samples copy their neighbours.
//!
//! Why filter the torque too (with the same filter): the regression `tau = Y(q, qd, qdd)
//! theta` then compares signals with the same bandwidth, the "parallel filtering" of
//! identification practice (M. Gautier, "Dynamic identification of robots with power model",
//! ICRA 1997); with zero phase nothing is delayed relative to anything else.

/// A second-order section `y = (b0 + b1 z^-1 + b2 z^-2) / (1 + a1 z^-1 + a2 z^-2) x`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Biquad {
    /// Numerator `b0, b1, b2`.
    pub b: [f64; 3],
    /// Denominator `a1, a2` (`a0 = 1`).
    pub a: [f64; 2],
}

impl Biquad {
    /// The second-order Butterworth low pass of cut-off `cutoff_hz` at `sample_hz`; refused
    /// unless `0 < cutoff_hz < sample_hz / 2`.
    pub fn butterworth(cutoff_hz: f64, sample_hz: f64) -> Result<Self, String> {
        if !(cutoff_hz > 0.0 && sample_hz.is_finite() && cutoff_hz < 0.5 * sample_hz) {
            return Err(format!(
                "filter cut-off {cutoff_hz} Hz must lie in (0, {} Hz) (half the sample rate)",
                0.5 * sample_hz
            ));
        }
        let k = libm::tan(core::f64::consts::PI * cutoff_hz / sample_hz);
        let r2 = core::f64::consts::SQRT_2;
        let n = 1.0 + r2 * k + k * k;
        let b0 = k * k / n;
        Ok(Self { b: [b0, 2.0 * b0, b0], a: [2.0 * (k * k - 1.0) / n, (1.0 - r2 * k + k * k) / n] })
    }

    /// Filters `x` in place, forward, starting in the steady state of `x[0]`.
    pub fn run(&self, x: &mut [f64]) {
        let Some(&x0) = x.first() else { return };
        let ([b0, b1, b2], [a1, a2]) = (self.b, self.a);
        // Steady state of a constant input x0 (unit DC gain, so the output is x0 too).
        let mut z2 = (b2 - a2) * x0;
        let mut z1 = (b1 - a1) * x0 + z2;
        for v in x.iter_mut() {
            let u = *v;
            let y = b0 * u + z1;
            z1 = b1 * u - a1 * y + z2;
            z2 = b2 * u - a2 * y;
            *v = y;
        }
    }

    /// Zero-phase filtering of `x` in place: forward, then backward.
    pub fn filtfilt(&self, x: &mut [f64]) {
        self.run(x);
        x.reverse();
        self.run(x);
        x.reverse();
    }
}

/// Central first and second differences of `x` with step `h` (end samples copied from their
/// neighbours; fewer than three samples give zeros).
pub fn derivatives(x: &[f64], h: f64) -> (Vec<f64>, Vec<f64>) {
    let n = x.len();
    let (mut d1, mut d2) = (vec![0.0; n], vec![0.0; n]);
    if n < 3 {
        return (d1, d2);
    }
    for k in 1..n - 1 {
        d1[k] = (x[k + 1] - x[k - 1]) / (2.0 * h);
        d2[k] = (x[k + 1] - 2.0 * x[k] + x[k - 1]) / (h * h);
    }
    (d1[0], d2[0]) = (d1[1], d2[1]);
    (d1[n - 1], d2[n - 1]) = (d1[n - 2], d2[n - 2]);
    (d1, d2)
}

/// Column `j` of per-sample arrays.
pub fn column<const N: usize>(rows: &[[f64; N]], j: usize) -> Vec<f64> {
    rows.iter().map(|r| r[j]).collect()
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
    use super::*;
    use core::f64::consts::PI;

    #[test]
    fn hand_computed_coefficients_at_a_quarter_of_the_sample_rate() {
        // f_c = fs / 4: K = tan(pi / 4) = 1, n = 2 + sqrt 2, b0 = 1 / n, a1 = 0,
        // a2 = (2 - sqrt 2) / n.
        let f = Biquad::butterworth(250.0, 1000.0).unwrap();
        let n = 2.0 + 2f64.sqrt();
        assert!((f.b[0] - 1.0 / n).abs() < 1e-15 && (f.b[1] - 2.0 / n).abs() < 1e-15);
        assert!(f.a[0].abs() < 1e-15 && (f.a[1] - (2.0 - 2f64.sqrt()) / n).abs() < 1e-15);
        assert!(Biquad::butterworth(0.0, 500.0).is_err());
        assert!(Biquad::butterworth(250.0, 500.0).is_err());
    }

    #[test]
    fn constant_passes_unchanged_and_gain_at_cutoff_is_half() {
        let f = Biquad::butterworth(10.0, 500.0).unwrap();
        let mut c = vec![3.5; 100];
        f.filtfilt(&mut c);
        assert!(c.iter().all(|x| (x - 3.5).abs() < 1e-12));
        // A sine at the cut-off: Butterworth -3 dB per pass, squared by filtfilt.
        let h = 1.0 / 500.0;
        let mut s: Vec<f64> = (0..5000).map(|k| (2.0 * PI * 10.0 * k as f64 * h).sin()).collect();
        f.filtfilt(&mut s);
        let amp = s[2000..3000].iter().fold(0.0_f64, |m, x| m.max(x.abs()));
        assert!((amp - 0.5).abs() < 0.01, "{amp}");
    }

    #[test]
    fn zero_phase_and_exact_derivatives_of_a_slow_sine() {
        let (fs, w) = (500.0, 2.0 * PI * 0.5);
        let h = 1.0 / fs;
        let x: Vec<f64> = (0..5000).map(|k| (w * k as f64 * h).sin()).collect();
        let mut y = x.clone();
        Biquad::butterworth(10.0, fs).unwrap().filtfilt(&mut y);
        let (d1, d2) = derivatives(&y, h);
        for k in 500..4000 {
            let t = k as f64 * h;
            assert!((y[k] - x[k]).abs() < 1e-5, "no delay, unit gain");
            assert!((d1[k] - w * (w * t).cos()).abs() < 1e-4);
            assert!((d2[k] + w * w * (w * t).sin()).abs() < 1e-3);
        }
        assert_eq!(derivatives(&[1.0, 2.0], h), (vec![0.0; 2], vec![0.0; 2]));
    }
}
