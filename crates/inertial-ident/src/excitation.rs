//! Periodic excitation trajectories: a finite Fourier series per joint (Swevers, Ganseman,
//! Tukel, De Schutter & Van Brussel 1997, "Optimal robot excitation and identification",
//! IEEE T-RA 13(5)), scaled into the joint limits.
//!
//! In: fundamental angular frequency `omega` (rad/s; period `2 pi / omega`), offsets `q0`
//! (N) and per joint `L` harmonic coefficients `a`, `b` (rad/s). Out, at time `t`:
//!
//! ```text
//! q_i   = q0_i + sum_l a_il / (omega l) sin(omega l t) - b_il / (omega l) cos(omega l t)
//! qd_i  =        sum_l a_il cos(omega l t) + b_il sin(omega l t)
//! qdd_i =        sum_l omega l (b_il cos(omega l t) - a_il sin(omega l t))
//! ```
//!
//! Periodic, so that data can be averaged over periods and differentiated exactly; the
//! bounds `|q - q0| <= sum_l |(a, b)_l| / (omega l)`, `|qd| <= sum_l |(a, b)_l|`,
//! `|qdd| <= sum_l omega l |(a, b)_l|` are what [`Fourier::scale_into`] enforces. Choosing the
//! coefficients (Swevers et al. minimise the condition number of the regressor) is the
//! caller's business: random coefficients already excite every identifiable combination.
use fpu_real::Real;
use nalgebra::SVector;

/// A Fourier-series joint trajectory with `L` harmonics.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Fourier<T: Real, const N: usize, const L: usize> {
    /// Fundamental angular frequency (rad/s).
    pub omega: T,
    /// Mean joint positions.
    pub q0: SVector<T, N>,
    /// Sine coefficients of the velocity, `a[joint][harmonic]`.
    pub a: [[T; L]; N],
    /// Cosine coefficients of the velocity.
    pub b: [[T; L]; N],
}

impl<T: Real, const N: usize, const L: usize> Fourier<T, N, L> {
    /// `(q, qd, qdd)` at time `t`.
    pub fn eval(&self, t: T) -> (SVector<T, N>, SVector<T, N>, SVector<T, N>) {
        let (mut q, mut qd, mut qdd) = (self.q0, SVector::zeros(), SVector::zeros());
        for l in 0..L {
            let w = self.omega * T::c((l + 1) as f64);
            let (s, c) = (w * t).sincos();
            for i in 0..N {
                let (a, b) = (self.a[i][l], self.b[i][l]);
                q[i] += (a * s - b * c) / w;
                qd[i] += a * c + b * s;
                qdd[i] += w * (b * c - a * s);
            }
        }
        (q, qd, qdd)
    }

    /// The amplitude bounds of joint `i`: `(position about q0, velocity, acceleration)`.
    pub fn bounds(&self, i: usize) -> (T, T, T) {
        let (mut q, mut qd, mut qdd) = (T::zero(), T::zero(), T::zero());
        if let (Some(a), Some(b)) = (self.a.get(i), self.b.get(i)) {
            for l in 0..L {
                let w = self.omega * T::c((l + 1) as f64);
                let r = (a[l] * a[l] + b[l] * b[l]).root();
                q += r / w;
                qd += r;
                qdd += r * w;
            }
        }
        (q, qd, qdd)
    }

    /// Clamps `q0` into the limits and scales each joint's coefficients (never up) so that
    /// its bounds stay within `1 - margin` of the room left to the position limits and of
    /// `qd_max`, `qdd_max`. Returns the scale factors; a joint whose bounds are not finite,
    /// or an `omega` that is not positive, gets 0 (it stays at `q0`).
    pub fn scale_into(
        &mut self,
        q_min: &SVector<T, N>,
        q_max: &SVector<T, N>,
        qd_max: &SVector<T, N>,
        qdd_max: &SVector<T, N>,
        margin: T,
    ) -> [T; N] {
        let keep = T::one() - fpu_real::clamp(margin, T::zero(), T::one());
        let mut scales = [T::zero(); N];
        for i in 0..N {
            self.q0[i] = fpu_real::clamp(self.q0[i], q_min[i], q_max[i]);
            let room = (self.q0[i] - q_min[i]).min(q_max[i] - self.q0[i]);
            let (bq, bqd, bqdd) = self.bounds(i);
            let mut s = T::one();
            for (limit, bound) in [(room, bq), (qd_max[i], bqd), (qdd_max[i], bqdd)] {
                if bound > limit * keep {
                    s = s.min(limit * keep / bound);
                }
            }
            let ok = self.omega > T::zero() && s.finite() && s >= T::zero();
            let s = if ok { s } else { T::zero() };
            for l in 0..L {
                self.a[i][l] *= s;
                self.b[i][l] *= s;
            }
            scales[i] = s;
        }
        scales
    }
}

#[cfg(test)]
mod tests {
    #![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
    use super::*;
    use core::f64::consts::PI;

    fn example() -> Fourier<f64, 2, 3> {
        Fourier {
            omega: 2.0 * PI / 5.0,
            q0: SVector::from([0.3, -0.2]),
            a: [[1.0, -0.5, 0.2], [0.4, 0.3, -0.8]],
            b: [[0.2, 0.7, -0.1], [-0.6, 0.1, 0.5]],
        }
    }

    #[test]
    fn hand_computed_single_harmonic() {
        // q = q0 + (a sin wt - b cos wt) / w with a = 2, b = 0, w = 1: q(pi/2) = q0 + 2,
        // qd(0) = 2, qdd(pi/2) = -2.
        let f =
            Fourier::<f64, 1, 1> { omega: 1.0, q0: SVector::from([0.5]), a: [[2.0]], b: [[0.0]] };
        let (q, _, qdd) = f.eval(PI / 2.0);
        assert!((q[0] - 2.5).abs() < 1e-15 && (qdd[0] + 2.0).abs() < 1e-15);
        assert!((f.eval(0.0).1[0] - 2.0).abs() < 1e-15);
    }

    #[test]
    fn derivatives_are_consistent_and_the_trajectory_is_periodic() {
        let f = example();
        let h = 1e-5;
        for k in 0..50 {
            let t = 0.1 * k as f64;
            let (q, qd, qdd) = f.eval(t);
            let (qp, qdp, _) = f.eval(t + h);
            let (qm, qdm, _) = f.eval(t - h);
            assert!(((qp - qm) / (2.0 * h) - qd).amax() < 1e-8);
            assert!(((qdp - qdm) / (2.0 * h) - qdd).amax() < 1e-8);
            let (q2, qd2, qdd2) = f.eval(t + 2.0 * PI / f.omega);
            assert!((q2 - q).amax() < 1e-12 && (qd2 - qd).amax() < 1e-12);
            assert!((qdd2 - qdd).amax() < 1e-12);
        }
    }

    #[test]
    fn scaled_trajectory_stays_within_limits() {
        let mut f = example();
        let (q_min, q_max) = (SVector::from([-0.5, -0.4]), SVector::from([0.6, 1.0]));
        let (qd_max, qdd_max) = (SVector::from([0.8, 5.0]), SVector::from([10.0, 0.7]));
        let s = f.scale_into(&q_min, &q_max, &qd_max, &qdd_max, 0.05);
        assert!(s.iter().all(|&s| s > 0.0 && s < 1.0), "{s:?}");
        let mut reached = [0.0_f64; 2];
        for k in 0..5000 {
            let (q, qd, qdd) = f.eval(5.0 * k as f64 / 5000.0);
            for i in 0..2 {
                assert!(q[i] > q_min[i] && q[i] < q_max[i] && qd[i].abs() < qd_max[i]);
                assert!(qdd[i].abs() < qdd_max[i]);
                reached[i] = reached[i].max((q[i] - f.q0[i]).abs());
            }
        }
        // The bound is conservative but not vacuous: the motion uses a good part of it.
        assert!(reached[0] > 0.1 && reached[1] > 0.05, "{reached:?}");
    }
}
