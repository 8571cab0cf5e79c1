//! `sin x` and `cos x` of an `f32`, in `f32` arithmetic only.
//!
//! In: `x` (rad). Out: `(sin x, cos x)`. A single-precision FPU (Cortex-M4F) has no `f64`
//! hardware, and `libm::sinf`/`cosf` reduce and evaluate in `f64`, i.e. in software there;
//! this kernel keeps every operation in `f32`.
//!
//! Method (Cody & Waite, *Software Manual for the Elementary Functions*, 1980, ch. 8):
//! `x = k pi/2 + r` with `k` the nearest integer to `x 2/pi` and `|r| <= pi/4` (up to
//! rounding), `pi/2 = P1 + P2 + P3` where `P1` and `P2` have 11 significant bits, so that
//! `k P1` and `k P2` are exact for `|k| < 2^13`; then `sin r = r + r^3 S(r^2)` (degree 7)
//! and `cos r = 1 - r^2/2 + r^4 C(r^2)` (degree 8), with `S`, `C` minimax on
//! `r^2 <= (pi/4)^2` (Remez exchange; relative error of `sin` below 3.8e-9, absolute error
//! of `cos` below 2e-10 before rounding the coefficients to `f32`); `k mod 4` picks and signs
//! the pair.
//!
//! Beyond [`REDUCE_MAX`], where `k P1` would no longer be exact, the reduction is Payne &
//! Hanek's (*Radian reduction for trigonometric functions*, SIGNUM Newsl. 18(1), 1983) in
//! integer arithmetic: `x 2/pi mod 4` from the 24-bit mantissa times a 128-bit window of the
//! bits of `2/pi`, so every finite `x` is reduced exactly and no `f64` is involved (slow,
//! but never reached by joint angles). Non-finite input gives NaN.
//!
//! Error bound: absolute error at most [`MAX_ABS_ERROR`] = 1e-7 (1.7 ulp at 1) for every
//! finite `x`, and `sin x` within 1 ulp of `x` for `|x| < 2^-12`; the tests check both
//! against `f64` on dense grids.

/// Largest `|x|` of the Cody-Waite path: `|k| = |round(x 2/pi)| < 2^13` keeps `k P1`, `k P2`
/// exact.
pub const REDUCE_MAX: f32 = 12_800.0;

/// Tested bound on `|sincos(x) - (sin x, cos x)|` for finite `x`.
pub const MAX_ABS_ERROR: f32 = 1.0e-7;

/// `2/pi` rounded to `f32`.
const FRAC_2_PI: f32 = 0.636_619_75;
/// `1.5 * 2^23`: adding it to `|y| < 2^22` rounds `y` to the nearest integer (ties to even),
/// which then sits in the low mantissa bits of the sum.
const SHIFTER: f32 = 12_582_912.0;
/// `pi/2` in three parts: 11 significant bits, 11 significant bits, the `f32` rest.
const PIO2_1: f32 = 1.570_312_5; // exactly 0x1.92p0
const PIO2_2: f32 = 4.837_513e-4; // exactly 0x1.fb4p-12
const PIO2_3: f32 = 7.549_79e-8;

/// `S(z)`, `sin r = r + r^3 S(r^2)`.
const S1: f32 = -0.166_666_55;
const S2: f32 = 8.332_16e-3;
const S3: f32 = -1.951_528_2e-4;
/// `C(z)`, `cos r = 1 - r^2/2 + r^4 C(r^2)`.
const C1: f32 = 4.166_665_3e-2;
const C2: f32 = -1.388_765_4e-3;
const C3: f32 = 2.446_383_8e-5;

/// `2/pi` with 16 leading zero bits, 256 bits after the binary point (big-endian words):
/// `2/pi = 0.A2F9836E 4E441529 FC2757D1 ...` (hex).
const TWO_OVER_PI_BITS: [u32; 8] = [
    0x0000_A2F9,
    0x836E_4E44,
    0x1529_FC27,
    0x57D1_F534,
    0xDDC0_DB62,
    0x9599_3C43,
    0x9041_FE51,
    0x63AB_DEBB,
];
/// `pi/2 * 2^62`, rounded.
const PIO2_FIXED_62: i128 = 0x6487_ED51_10B4_611A;
/// `2^-62`.
const TWO_POW_M62: f32 = f32::from_bits((127 - 62) << 23);

/// `(sin x, cos x)` in `f32` (and integer) arithmetic; see the module docs for the error
/// bound.
#[inline]
pub fn sincos_f32(x: f32) -> (f32, f32) {
    let (quadrant, r) = if x.abs() <= REDUCE_MAX {
        cody_waite(x)
    } else if x.is_finite() {
        let (k, r) = payne_hanek(x.abs());
        // sin and cos of -x: -x = (-k) pi/2 + (-r).
        if x < 0.0 {
            (k.wrapping_neg(), -r)
        } else {
            (k, r)
        }
    } else {
        return (f32::NAN, f32::NAN);
    };
    let z = r * r;
    let s = r + r * z * (S1 + z * (S2 + z * S3));
    let c = 1.0 - 0.5 * z + z * z * (C1 + z * (C2 + z * C3));
    match quadrant & 3 {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    }
}

/// `x = k pi/2 + r` for `|x| <= REDUCE_MAX`: `(k mod 4, r)`.
#[inline(always)]
fn cody_waite(x: f32) -> (u32, f32) {
    let t = x * FRAC_2_PI + SHIFTER;
    let k = t - SHIFTER;
    // `x - k P1` is exact (Sterbenz), `k P1` and `k P2` are exact products.
    let r = ((x - k * PIO2_1) - k * PIO2_2) - k * PIO2_3;
    // The low bits of `t` are `k` in two's complement, so `& 3` is `k mod 4` for either sign.
    (t.to_bits() & 3, r)
}

/// `x = k pi/2 + r` for finite `x > REDUCE_MAX`: `(k mod 4, r)`, `|r| <= pi/4`.
///
/// With `x = m 2^E` (24-bit `m`), `x 2/pi mod 4 = 4 frac(m frac(2^(E-2) 2/pi))`; the bits of
/// `2/pi` above position `E - 2` only add multiples of 4, and 128 bits below it leave an error
/// far under one `f32` ulp of `r`.
#[inline(never)]
fn payne_hanek(x: f32) -> (u32, f32) {
    let bits = x.to_bits();
    let m = u128::from((bits & 0x007f_ffff) | 0x0080_0000);
    // Offset of the window in TWO_OVER_PI_BITS: (E - 2) + 16 with E = exponent - 150; at
    // least 4 above REDUCE_MAX, at most 118 (and `min` keeps every index in range).
    let offset = (bits >> 23).saturating_sub(136).min(118);
    let (w, sh) = ((offset / 32) as usize, offset % 32);
    let w = w.min(3);
    let t = &TWO_OVER_PI_BITS;
    let a = (u128::from(t[w]) << 96)
        | (u128::from(t[w + 1]) << 64)
        | (u128::from(t[w + 2]) << 32)
        | u128::from(t[w + 3]);
    let window = if sh == 0 { a } else { (a << sh) | u128::from(t[w + 4] >> (32 - sh)) };
    // (x 2/pi mod 4) 2^126: quadrant in the top two bits, the fraction below.
    let p = m.wrapping_mul(window);
    let k = (p.wrapping_add(1 << 125) >> 126) as u32;
    // Fraction rounded to the nearest quadrant: [-1/2, 1/2) 2^128 as a signed number.
    let f = (p << 2) as i128;
    let r_62 = ((f >> 64) * PIO2_FIXED_62) >> 64;
    (k, r_62 as i64 as f32 * TWO_POW_M62)
}

#[cfg(test)]
mod tests {
    use super::*;
    extern crate std;

    /// Max absolute error of both outputs against `f64` on `n + 1` evenly spaced points of
    /// `[-a, a]` (points rounded to `f32`, the reference evaluated at the rounded point).
    fn max_abs_error(a: f64, n: u32) -> f64 {
        let mut worst = 0.0_f64;
        for i in 0..=n {
            let x = (-a + 2.0 * a * f64::from(i) / f64::from(n)) as f32;
            let (s, c) = sincos_f32(x);
            let xd = f64::from(x);
            worst = worst
                .max((f64::from(s) - libm::sin(xd)).abs())
                .max((f64::from(c) - libm::cos(xd)).abs());
            assert!(s.abs() <= 1.0 && c.abs() <= 1.0, "out of [-1, 1] at {x}");
        }
        worst
    }

    #[test]
    fn error_bound_holds_on_wide_range() {
        let e = max_abs_error(1e4, 2_000_003);
        std::println!("max abs error on |x| <= 1e4: {e:e}");
        assert!(e <= f64::from(MAX_ABS_ERROR), "max abs error {e:e}");
    }

    #[test]
    fn error_bound_holds_on_joint_range_densely() {
        // Every 2^-19 rad over [-2 pi, 2 pi]: where joint angles live.
        let e = max_abs_error(2.0 * core::f64::consts::PI, 6_588_397);
        std::println!("max abs error on |x| <= 2 pi: {e:e}");
        assert!(e <= f64::from(MAX_ABS_ERROR), "max abs error {e:e}");
    }

    #[test]
    fn sine_is_relative_accurate_near_zero() {
        let mut x = 1.0_f32 / 4096.0;
        while x > 1e-38 {
            for v in [x, -x] {
                let (s, c) = sincos_f32(v);
                assert!((s - v).abs() <= v.abs() * f32::EPSILON, "sin {v:e} = {s:e}");
                assert_eq!(c, 1.0);
            }
            x *= 0.75;
        }
        assert_eq!(sincos_f32(-0.0), (0.0, 1.0));
    }

    #[test]
    fn quadrants_have_the_right_signs() {
        // Hand-checked values: sin/cos of 1, 2, 4, 5 (one per quadrant) and of -2.
        let cases = [
            (1.0_f32, 0.841_470_98_f32, 0.540_302_3_f32),
            (2.0, 0.909_297_4, -0.416_146_84),
            (4.0, -0.756_802_5, -0.653_643_6),
            (5.0, -0.958_924_3, 0.283_662_2),
            (-2.0, -0.909_297_4, -0.416_146_84),
        ];
        for (x, s0, c0) in cases {
            let (s, c) = sincos_f32(x);
            assert!((s - s0).abs() < 2e-7 && (c - c0).abs() < 2e-7, "{x}: ({s}, {c})");
        }
    }

    #[test]
    fn large_arguments_are_reduced_exactly() {
        // Log-spaced from REDUCE_MAX to f32::MAX, both signs, against f64 (whose own
        // reduction is exact).
        let mut worst = 0.0_f64;
        let mut x = REDUCE_MAX * 0.999;
        while x.is_finite() {
            for v in [x, -x, f32::from_bits(x.to_bits() + 1)] {
                let (s, c) = sincos_f32(v);
                let vd = f64::from(v);
                worst = worst
                    .max((f64::from(s) - libm::sin(vd)).abs())
                    .max((f64::from(c) - libm::cos(vd)).abs());
            }
            x *= 1.000_3;
        }
        std::println!("max abs error on |x| > REDUCE_MAX: {worst:e}");
        assert!(worst <= f64::from(MAX_ABS_ERROR), "max abs error {worst:e}");
    }

    #[test]
    fn non_finite_input_gives_nan() {
        for x in [f32::NAN, f32::INFINITY, f32::NEG_INFINITY] {
            let (s, c) = sincos_f32(x);
            assert!(s.is_nan() && c.is_nan());
        }
    }
}
