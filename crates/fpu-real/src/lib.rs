#![doc = include_str!("../README.md")]
//!
//! # Design
//!
//! Every numeric crate is generic over [`Real`], implemented for `f32` and `f64`. It extends
//! nalgebra's `RealField` (so fixed-size nalgebra matrices work with it) with the handful of
//! elementary functions the control tick needs, routed so that the `f32` path never falls into
//! software double precision on a single-precision FPU (Cortex-M4F): `libm::sinf`/`cosf`
//! compute in `f64` internally, so `f32` gets its own kernels here: [`trig::sincos_f32`]
//! (`f32`-only Cody-Waite reduction and minimax polynomials, tested error bound
//! [`trig::MAX_ABS_ERROR`]) and [`sqrt::sqrt_f32`] (the FPU's `vsqrt.f32` on hard-float ARM).
//! `f64` gets [`trig64::sincos_f64`]: one branch-free range reduction shared by both values,
//! where `libm::sin` and `libm::cos` would each reduce, with branches, on their own.
//!
//! Method names deliberately differ from `RealField`'s (`sincos`, `root`) so that calls are
//! never ambiguous when both traits are in scope.
//!
//! Besides the scalar: [`Differentiator`] ([`deriv`]), the causal numerical derivative with
//! an optional low-pass on fixed-size matrices of [`Real`]. It lives here, the lowest crate
//! with nalgebra, because two crates that must not depend on each other use it: the
//! controllers of `taskspace-control` (their derivatives) and the servo loop of
//! `taskspace-servo` (its joint velocity estimate).
#![no_std]
#![deny(unsafe_code)]
#![warn(missing_docs)]

pub mod deriv;
pub mod sqrt;
pub mod trig;
pub mod trig64;

pub use deriv::Differentiator;

/// A real scalar: `f32` or `f64`.
pub trait Real: nalgebra::RealField + Copy + Default + core::fmt::Debug + 'static {
    /// Converts from an `f64` constant (rounding for `f32`).
    fn c(x: f64) -> Self;
    /// Widens to `f64` (exact for both implementations).
    fn f64(self) -> f64;
    /// Converts a count (exact below 2^24 for `f32`): one FPU conversion, where `T::c` of a
    /// count would go through software `f64` on a single-precision FPU.
    fn from_count(n: u32) -> Self;
    /// `(sin x, cos x)` computed in this type's own precision.
    fn sincos(self) -> (Self, Self);
    /// Square root; `NaN` for negative input (the FPU instruction where one exists).
    fn root(self) -> Self;
    /// `e^x` computed in this type's own precision (`libm::expf` is `f32` throughout, so no
    /// software double; the same routine on host and target, so the same bits).
    fn exponential(self) -> Self;
    /// Machine epsilon of this type.
    const EPS: Self;
    /// Whether the value is neither infinite nor NaN.
    fn finite(self) -> bool;
    /// Whether the value is a positive finite number (false for NaN): two floating-point
    /// comparisons, where `x > 0 && x.finite()` tests the bits in integer registers.
    fn positive_finite(self) -> bool;
}

impl Real for f64 {
    #[inline(always)]
    fn c(x: f64) -> Self {
        x
    }
    #[inline(always)]
    fn f64(self) -> f64 {
        self
    }
    #[inline(always)]
    fn from_count(n: u32) -> Self {
        f64::from(n)
    }
    #[inline(always)]
    fn sincos(self) -> (Self, Self) {
        trig64::sincos_f64(self)
    }
    #[inline(always)]
    fn root(self) -> Self {
        libm::sqrt(self)
    }
    #[inline(always)]
    fn exponential(self) -> Self {
        libm::exp(self)
    }
    const EPS: Self = f64::EPSILON;
    #[inline(always)]
    fn finite(self) -> bool {
        self.is_finite()
    }
    #[inline(always)]
    fn positive_finite(self) -> bool {
        self > 0.0 && self <= f64::MAX
    }
}

impl Real for f32 {
    #[inline(always)]
    fn c(x: f64) -> Self {
        x as f32
    }
    #[inline(always)]
    fn f64(self) -> f64 {
        self as f64
    }
    #[inline(always)]
    fn from_count(n: u32) -> Self {
        n as f32
    }
    #[inline(always)]
    fn sincos(self) -> (Self, Self) {
        trig::sincos_f32(self)
    }
    #[inline(always)]
    fn root(self) -> Self {
        sqrt::sqrt_f32(self)
    }
    #[inline(always)]
    fn exponential(self) -> Self {
        libm::expf(self)
    }
    const EPS: Self = f32::EPSILON;
    #[inline(always)]
    fn finite(self) -> bool {
        self.is_finite()
    }
    #[inline(always)]
    fn positive_finite(self) -> bool {
        self > 0.0 && self <= f32::MAX
    }
}

/// Whether every entry of `xs` is finite. `x * 0` is zero for a finite `x` and NaN for an
/// infinite or NaN one, so the sum of those products is finite exactly when every entry is:
/// one multiply-add per entry and one test at the end, where testing each entry's bits
/// takes integer instructions and a branch per entry on a Cortex-M4F.
#[inline]
pub fn all_finite<T: Real>(xs: &[T]) -> bool {
    xs.iter().fold(T::zero(), |s, &x| s + x * T::zero()).finite()
}

/// `x` clamped to `[lo, hi]`; NaN maps to `lo` so a bad value can never pass through.
#[inline]
pub fn clamp<T: Real>(x: T, lo: T, hi: T) -> T {
    if x >= lo {
        if x <= hi {
            x
        } else {
            hi
        }
    } else {
        lo
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn all_finite_is_false_for_any_infinity_or_nan() {
        assert!(all_finite(&[0.0_f32, -1.0, f32::MAX, -f32::MAX, f32::MIN_POSITIVE]));
        assert!(all_finite(&[f64::MAX, f64::MAX]), "no overflow: a sum of the entries would");
        assert!(all_finite::<f64>(&[]));
        for bad in [f64::INFINITY, f64::NEG_INFINITY, f64::NAN] {
            for i in 0..3 {
                let mut v = [1.0, -2.0, 3.0];
                v[i] = bad;
                assert!(!all_finite(&v), "{v:?}");
            }
        }
    }

    #[test]
    fn clamp_maps_nan_to_lower_bound() {
        assert_eq!(clamp(f64::NAN, -1.0, 1.0), -1.0);
        assert_eq!(clamp(2.0_f32, -1.0, 1.0), 1.0);
        assert_eq!(clamp(0.5_f64, -1.0, 1.0), 0.5);
    }

    #[test]
    fn positive_finite_is_the_bit_test() {
        fn each<T: Real>(xs: &[T]) {
            for &x in xs {
                assert_eq!(x.positive_finite(), x > T::zero() && x.finite(), "{x:?}");
            }
        }
        each(&[
            0.0,
            -0.0,
            1e-45,
            -1.0,
            3.0,
            f32::MAX,
            f32::MIN_POSITIVE,
            f32::INFINITY,
            f32::NEG_INFINITY,
            f32::NAN,
        ]);
        each(&[
            0.0,
            -0.0,
            5e-324,
            -1.0,
            3.0,
            f64::MAX,
            f64::MIN_POSITIVE,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
        ]);
    }

    #[test]
    fn counts_convert_exactly() {
        assert_eq!(f32::from_count(16_777_216), 16_777_216.0);
        assert_eq!(f32::from_count(3), 3.0);
        assert_eq!(f64::from_count(u32::MAX), 4_294_967_295.0);
    }

    #[test]
    fn sincos_matches_reference() {
        let (s, c) = 0.3_f64.sincos();
        assert!((s - 0.29552020666133955).abs() < 1e-16);
        assert!((c - 0.955336489125606).abs() < 1e-16);
        let (s, c) = 0.3_f32.sincos();
        assert!((s - 0.29552022).abs() < 1e-7);
        assert!((c - 0.9553365).abs() < 1e-7);
    }

    #[test]
    fn exponential_is_the_libm_routine_of_each_precision() {
        for x in [-1.0_f64, -0.1, 0.0, 0.5, 3.0] {
            assert_eq!(x.exponential(), libm::exp(x));
            let y = (x as f32).exponential();
            assert_eq!(y, libm::expf(x as f32));
            assert!((f64::from(y) - x.exp()).abs() <= 2.0 * f64::from(f32::EPSILON) * x.exp());
        }
        assert!(f32::NAN.exponential().is_nan());
    }
}
