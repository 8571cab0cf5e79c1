//! Causal numerical differentiation with an optional first-order low-pass (SPEC sec. 6).
//!
//! In: a sample `x_k` (any fixed-size matrix, `R x C`) per tick and the tick period `dt`.
//! Out: `d_k = (x_k - x_{k-1}) / dt`, then optionally `y_k = y_{k-1} + a (d_k - y_{k-1})`
//! with `a = w dt / (1 + w dt)`, `w = 2 pi f_c` (the backward-Euler discretisation of
//! `1 / (1 + s / w)`). The first sample after [`Differentiator::reset`] has no predecessor
//! and yields zero, so a controller starts without a derivative kick (bumpless).
use fpu_real::Real;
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
    /// A differentiator waiting for its first sample.
    pub fn new() -> Self {
        Self { prev: SMatrix::zeros(), out: SMatrix::zeros(), primed: false }
    }

    /// Forgets the history: the next sample yields zero.
    pub fn reset(&mut self) {
        *self = Self::new();
    }

    /// The last output.
    pub fn value(&self) -> &SMatrix<T, R, C> {
        &self.out
    }

    /// Feeds sample `x` taken `dt > 0` after the previous one; returns the (filtered)
    /// derivative. `cutoff_hz = None` disables the low-pass.
    pub fn update(
        &mut self,
        x: &SMatrix<T, R, C>,
        dt: T,
        cutoff_hz: Option<T>,
    ) -> SMatrix<T, R, C> {
        if !self.primed {
            self.prev = *x;
            self.out = SMatrix::zeros();
            self.primed = true;
            return self.out;
        }
        let raw = (x - self.prev) / dt;
        self.prev = *x;
        self.out = match cutoff_hz {
            Some(f) => {
                let wdt = T::two_pi() * f * dt;
                let a = wdt / (T::one() + wdt);
                self.out + (raw - self.out) * a
            }
            None => raw,
        };
        self.out
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::Vector2;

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
    fn low_pass_step_response() {
        // A ramp of slope 1 gives a raw derivative step of 1; the filtered output approaches
        // it as 1 - (1 - a)^k with a = w dt / (1 + w dt).
        let (dt, f) = (1e-3, 10.0);
        let mut d = Differentiator::<f64, 1, 1>::new();
        let a =
            (2.0 * core::f64::consts::PI * f * dt) / (1.0 + 2.0 * core::f64::consts::PI * f * dt);
        let mut y = 0.0;
        for k in 0..=20 {
            y = d.update(&nalgebra::Vector1::new(k as f64 * dt), dt, Some(f))[0];
        }
        assert!((y - (1.0 - (1.0 - a).powi(20))).abs() < 1e-12);
    }
}
