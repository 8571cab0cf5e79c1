//! Streaming accumulation of the least-squares normal equations from regressor rows, so that
//! identification data never has to be stored (it can run on the controller itself).
//!
//! In: per sample, `Y(q, qd, qdd)` (N x P, [`Regressor`]) and the measured `tau` (N). Out:
//! `A = sum Y^T Y` (P x P, symmetric), `b = sum Y^T tau` (P), `sum |tau|^2` and the sample
//! count; then `|Y theta - tau|^2 = theta^T A theta - 2 b^T theta + sum |tau|^2` over all
//! samples, which is all the estimators need (Gauss-Newton needs only `A` and `b`).
//!
//! Always `f64`, whatever the regressor's scalar: `A`'s condition number is that of `Y`
//! squared (1e8 and more for an arm), so `f32` would lose the weakly excited parameters;
//! sums of many samples also need the extra precision. Memory: `8 (P^2 + P)` bytes, 47 KB for
//! P = 77 (7 links). `P` is a separate const generic (stable Rust cannot write `11 * N` in a
//! type), checked by [`NormalEquations::new`].
use crate::chol::Square;
use fpu_real::Real;
use nalgebra::SVector;
use rbd_dynamics::params::PARAMS_PER_LINK;
use rbd_dynamics::regressor::Regressor;

/// `P` is not `11 N`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SizeMismatch {
    /// Links (`N`).
    pub links: usize,
    /// Parameters requested (`P`).
    pub params: usize,
}

/// A sample contained NaN or infinity; it was not added.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct NonFiniteSample;

/// The normal equations of an `N`-link chain with `P = 11 N` parameters. The fields are
/// private so that `P == 11 N` holds for every value (the estimators index by it).
#[derive(Clone, Debug, PartialEq)]
pub struct NormalEquations<const N: usize, const P: usize> {
    pub(crate) A: Square<P>,
    pub(crate) b: [f64; P],
    pub(crate) tau_sq: f64,
    pub(crate) samples: usize,
}

impl<const N: usize, const P: usize> NormalEquations<N, P> {
    /// Empty normal equations; fails unless `P == 11 N`.
    pub const fn new() -> Result<Self, SizeMismatch> {
        if P != PARAMS_PER_LINK * N {
            return Err(SizeMismatch { links: N, params: P });
        }
        Ok(Self { A: [[0.0; P]; P], b: [0.0; P], tau_sq: 0.0, samples: 0 })
    }

    /// `sum Y^T Y` (symmetric; both triangles stored).
    pub fn A(&self) -> &Square<P> {
        &self.A
    }

    /// `sum Y^T tau`.
    pub fn b(&self) -> &[f64; P] {
        &self.b
    }

    /// `sum |tau|^2`.
    pub fn tau_sq(&self) -> f64 {
        self.tau_sq
    }

    /// Number of samples added (each one `N` torque rows).
    pub fn samples(&self) -> usize {
        self.samples
    }

    /// Adds one sample `(Y, tau)`; a sample with a non-finite entry is refused whole, so one
    /// bad sensor reading cannot poison the sums.
    pub fn add<T: Real>(
        &mut self,
        Y: &Regressor<T, N>,
        tau: &SVector<T, N>,
    ) -> Result<(), NonFiniteSample> {
        let rows_finite = Y.Y.iter().flatten().flatten().all(|y| y.finite());
        if !rows_finite || !tau.iter().all(|t| t.finite()) {
            return Err(NonFiniteSample);
        }
        for (Y_i, tau_i) in Y.Y.iter().zip(tau.iter()) {
            let mut y = [0.0; P];
            for (dst, src) in y.iter_mut().zip(Y_i.iter().flatten()) {
                *dst = src.f64();
            }
            let t = tau_i.f64();
            // Serial chains make the rows sparse (joint i sees only links i..N): skip zeros.
            for (p, &y_p) in y.iter().enumerate() {
                if y_p == 0.0 {
                    continue;
                }
                for (a, &y_q) in self.A[p].iter_mut().zip(&y) {
                    *a += y_p * y_q;
                }
                self.b[p] += y_p * t;
            }
            self.tau_sq += t * t;
        }
        self.samples += 1;
        Ok(())
    }

    /// Adds another set of sums (e.g. recorded in separate runs).
    pub fn merge(&mut self, other: &Self) {
        for (row, other_row) in self.A.iter_mut().zip(&other.A) {
            for (a, o) in row.iter_mut().zip(other_row) {
                *a += o;
            }
        }
        for (b, o) in self.b.iter_mut().zip(&other.b) {
            *b += o;
        }
        self.tau_sq += other.tau_sq;
        self.samples += other.samples;
    }

    /// `sum |Y theta - tau|^2 = theta^T A theta - 2 b^T theta + sum |tau|^2`. Cancels badly
    /// when the residual is far below the torques (rounding `~1e-16 sum |tau|^2`): for a
    /// report, not a convergence test (the fits use differences, see [`crate::fit`]).
    pub fn residual_sq(&self, theta: &[f64; P]) -> f64 {
        let A_theta = crate::chol::mat_vec(&self.A, theta);
        let quad: f64 = A_theta.iter().zip(theta).map(|(a, t)| a * t).sum();
        let lin: f64 = self.b.iter().zip(theta).map(|(b, t)| b * t).sum();
        quad - 2.0 * lin + self.tau_sq
    }
}
