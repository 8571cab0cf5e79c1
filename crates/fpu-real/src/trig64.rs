//! `sin x` and `cos x` of an `f64` together, with one range reduction and no data-dependent
//! branch for `|x| <= REDUCE_MAX`.
//!
//! In: `x` (rad). Out: `(sin x, cos x)`. `libm::sin` and `libm::cos` each reduce `x` on
//! their own, through branches on the size of `x` and on the quadrant that random joint
//! angles mispredict; a control tick takes 7 of these pairs, so one shared straight-line
//! reduction pays.
//!
//! Method (Cody & Waite, *Software Manual for the Elementary Functions*, 1980, ch. 8):
//! `x = k pi/2 + r` with `k` the nearest integer to `x 2/pi` and `|r| <= pi/4` (up to
//! rounding); `pi/2 = P1 + P2 + P3` where `P1` and `P2` have at most 33 significant bits,
//! so `k P1` and `k P2` are exact for `|k| <= 2^20`, `x - k P1` is exact (Sterbenz), and the
//! rounding error of `(x - k P1) - k P2` is recovered exactly (Dekker's Fast2Sum), giving
//! `r = hi + lo` to about 2^-100 absolute. Then `sin r = r + r^3 S(r^2)` (degree 13) and
//! `cos r = 1 - r^2/2 + r^4 C(r^2)` (degree 14), evaluated with the `lo` correction in the
//! arrangement of fdlibm's `__kernel_sin` / `__kernel_cos` (Sun Microsystems, 1993), whose
//! published minimax coefficients `S1..S6`, `C1..C6` (and the split of `pi/2`) are used here
//! as data. `k mod 4` swaps and signs the pair by bit operations, not branches.
//!
//! Beyond [`REDUCE_MAX`] (where `k P1` would stop being exact) and for non-finite `x` the
//! pair comes from `libm::sin` / `libm::cos` (Payne-Hanek reduction; NaN for NaN and
//! infinities); joint angles never go there.
//!
//! Error (tested against `libm` on dense grids): at most [`MAX_ABS_ERROR`] absolute for
//! `|x| <= 2 pi`, at most 1e-15 for `|x| <= 1e4`; `sincos(-x) = -sin, cos` exactly.

/// Largest `|x|` of the inline path: `|k| = |round(x 2/pi)| < 2^20` keeps `k P1`, `k P2`
/// exact.
pub const REDUCE_MAX: f64 = 1.6e6;

/// Tested bound on `|sincos(x) - (sin x, cos x)|` for `|x| <= 2 pi`.
pub const MAX_ABS_ERROR: f64 = 2.0e-16;

/// `2/pi` rounded to `f64`.
const FRAC_2_PI: f64 = core::f64::consts::FRAC_2_PI;
/// `1.5 * 2^52`: adding it to `|y| < 2^51` rounds `y` to the nearest integer (ties to even,
/// so `k(-x) = -k(x)`), which then sits in the low mantissa bits of the sum.
const SHIFTER: f64 = 6_755_399_441_055_744.0;

// fdlibm's `__ieee754_rem_pio2` split of pi/2 (bit patterns 0x3FF921FB_54400000,
// 0x3DD0B461_1A600000, 0x3BA3198A_2E037073).
/// First 33 bits of `pi/2`.
const PIO2_1: f64 = f64::from_bits(0x3FF9_21FB_5440_0000);
/// Next 33 bits of `pi/2`.
const PIO2_2: f64 = f64::from_bits(0x3DD0_B461_1A60_0000);
/// `pi/2 - PIO2_1 - PIO2_2`, rounded.
const PIO2_3: f64 = f64::from_bits(0x3BA3_198A_2E03_7073);

// fdlibm `__kernel_sin` / `__kernel_cos` minimax coefficients on [-pi/4, pi/4]; the digits
// are the published decimal forms of the exact f64 values.
/// `S(z)`, `sin r = r + r^3 (S1 + z S2 + ... + z^5 S6)`, `z = r^2`.
#[allow(clippy::excessive_precision)]
const S: [f64; 6] = [
    -1.666_666_666_666_663_243_48e-1,
    8.333_333_333_322_489_461_24e-3,
    -1.984_126_982_985_794_931_34e-4,
    2.755_731_370_707_006_767_89e-6,
    -2.505_076_025_340_686_341_95e-8,
    1.589_690_995_211_550_102_21e-10,
];
/// `C(z)`, `cos r = 1 - z/2 + z^2 (C1 + z C2 + ... + z^5 C6)`.
#[allow(clippy::excessive_precision)]
const C: [f64; 6] = [
    4.166_666_666_666_660_190_37e-2,
    -1.388_888_888_887_410_957_49e-3,
    2.480_158_728_947_672_941_78e-5,
    -2.755_731_435_139_066_330_35e-7,
    2.087_572_321_298_174_827_90e-9,
    -1.135_964_755_778_819_482_65e-11,
];

/// `(sin x, cos x)`; see the module docs for the method and error bounds.
#[inline]
pub fn sincos_f64(x: f64) -> (f64, f64) {
    if x.abs() <= REDUCE_MAX {
        let (quadrant, hi, lo) = cody_waite(x);
        let (s, c) = (sin_kernel(hi, lo), cos_kernel(hi, lo));
        // Quadrant q: (sin, cos) = (s, c), (c, -s), (-s, -c), (-c, s).
        let swap = 0u64.wrapping_sub(quadrant & 1);
        let (sb, cb) = (s.to_bits(), c.to_bits());
        let d = (sb ^ cb) & swap;
        let sin_sign = (quadrant & 2) << 62;
        let cos_sign = (quadrant.wrapping_add(1) & 2) << 62;
        (f64::from_bits((sb ^ d) ^ sin_sign), f64::from_bits((cb ^ d) ^ cos_sign))
    } else {
        libm_pair(x)
    }
}

/// The out-of-range and non-finite case, kept out of line so the fast path stays small.
#[cold]
#[inline(never)]
fn libm_pair(x: f64) -> (f64, f64) {
    (libm::sin(x), libm::cos(x))
}

/// `x = k pi/2 + hi + lo` for `|x| <= REDUCE_MAX`: `(k mod 4, hi, lo)`, `|lo| <= ulp(hi)/2`.
#[inline(always)]
fn cody_waite(x: f64) -> (u64, f64, f64) {
    let t = x * FRAC_2_PI + SHIFTER;
    let k = t - SHIFTER;
    let a = x - k * PIO2_1;
    let b = k * PIO2_2;
    let r = a - b;
    // Fast2Sum error of `a - b` (exact when |a| >= |b|; otherwise both are below 2^-13 and
    // the residue is far below the error budget), then the last part of pi/2.
    let lo = ((a - r) - b) - k * PIO2_3;
    let hi = r + lo;
    // The low bits of `t` are `k` in two's complement, so `& 3` is `k mod 4` for either sign.
    (t.to_bits() & 3, hi, (r - hi) + lo)
}

/// `sin(x + y)` for `|x| <= pi/4`, `|y| <= ulp(x)/2` (fdlibm's arrangement).
#[inline(always)]
fn sin_kernel(x: f64, y: f64) -> f64 {
    let z = x * x;
    let w = z * z;
    let r = S[1] + z * (S[2] + z * S[3]) + z * w * (S[4] + z * S[5]);
    let v = z * x;
    x - ((z * (0.5 * y - v * r) - y) - v * S[0])
}

/// `cos(x + y)` for `|x| <= pi/4`, `|y| <= ulp(x)/2` (fdlibm's arrangement: `1 - z/2` is
/// formed with its rounding error carried into the tail).
#[inline(always)]
fn cos_kernel(x: f64, y: f64) -> f64 {
    let z = x * x;
    let w = z * z;
    let r = z * (C[0] + z * (C[1] + z * C[2])) + w * w * (C[3] + z * (C[4] + z * C[5]));
    let hz = 0.5 * z;
    let one_minus_hz = 1.0 - hz;
    one_minus_hz + (((1.0 - one_minus_hz) - hz) + (z * r - x * y))
}

#[cfg(test)]
mod tests {
    use super::*;
    extern crate std;

    /// Max absolute error of both outputs against `libm` on `n + 1` evenly spaced points of
    /// `[-a, a]`; also checks `|sin^2 + cos^2 - 1| <= 2 eps` and the output range.
    fn max_abs_error(a: f64, n: u32) -> f64 {
        let mut worst = 0.0_f64;
        for i in 0..=n {
            let x = -a + 2.0 * a * f64::from(i) / f64::from(n);
            let (s, c) = sincos_f64(x);
            worst = worst.max((s - libm::sin(x)).abs()).max((c - libm::cos(x)).abs());
            assert!(s.abs() <= 1.0 && c.abs() <= 1.0, "out of [-1, 1] at {x}");
            assert!((s * s + c * c - 1.0).abs() <= 2.0 * f64::EPSILON, "sin^2 + cos^2 at {x}");
        }
        worst
    }

    #[test]
    fn error_bound_holds_on_joint_range_densely() {
        // About every 2^-19 rad over [-2 pi, 2 pi], offset off the multiples of pi/4.
        let e = max_abs_error(2.0 * core::f64::consts::PI + 1e-9, 6_588_397);
        std::println!("max abs error on |x| <= 2 pi: {e:e}");
        assert!(e <= MAX_ABS_ERROR, "max abs error {e:e}");
    }

    #[test]
    fn error_bound_holds_on_wide_range() {
        let e = max_abs_error(1e4, 4_000_037);
        std::println!("max abs error on |x| <= 1e4: {e:e}");
        assert!(e <= 1e-15, "max abs error {e:e}");
    }

    #[test]
    fn near_multiples_of_pi_over_2_and_reduction_limit() {
        // Next to k pi/2 the reduction cancels most bits: check relative to 1 there, up to
        // the last reduced k, and on both sides of REDUCE_MAX (the libm fallback).
        let mut worst = 0.0_f64;
        for k in (0..1_018_000_i64).step_by(997).chain([1, 2, 3, 4]) {
            let x0 = k as f64 * core::f64::consts::FRAC_PI_2;
            for ulps in -3_i64..=3 {
                let x = f64::from_bits((x0.to_bits() as i64 + ulps) as u64);
                for v in [x, -x] {
                    let (s, c) = sincos_f64(v);
                    worst = worst.max((s - libm::sin(v)).abs()).max((c - libm::cos(v)).abs());
                }
            }
        }
        for x in [REDUCE_MAX, f64::from_bits(REDUCE_MAX.to_bits() + 1), 1e7, 1e300] {
            let (s, c) = sincos_f64(x);
            worst = worst.max((s - libm::sin(x)).abs()).max((c - libm::cos(x)).abs());
        }
        std::println!("max abs error near k pi/2: {worst:e}");
        assert!(worst <= 1e-15, "max abs error {worst:e}");
    }

    #[test]
    fn exact_identities() {
        assert_eq!(sincos_f64(0.0), (0.0, 1.0));
        assert_eq!(sincos_f64(-0.0), (0.0, 1.0));
        for i in 0..100_000 {
            let x = f64::from(i) * 1.234_567e-3 + 1e-7;
            let ((s, c), (sn, cn)) = (sincos_f64(x), sincos_f64(-x));
            assert!(sn == -s && cn == c, "odd/even symmetry at {x}");
        }
        // sin x = x to the last bit below 2^-27 (x^3/6 is under half an ulp).
        let mut x = 2.0_f64.powi(-27);
        while x > 1e-300 {
            assert_eq!(sincos_f64(x), (x, 1.0));
            x *= 0.7;
        }
    }

    #[test]
    fn quadrants_have_the_right_signs() {
        // Hand-checked values: one per quadrant, and a negative angle.
        let cases = [
            (1.0, 0.841_470_984_807_896_5, 0.540_302_305_868_139_8),
            (2.0, 0.909_297_426_825_681_7, -0.416_146_836_547_142_4),
            (4.0, -0.756_802_495_307_928_2, -0.653_643_620_863_611_9),
            (5.0, -0.958_924_274_663_138_5, 0.283_662_185_463_226_3),
            (-2.0, -0.909_297_426_825_681_7, -0.416_146_836_547_142_4),
        ];
        for (x, s0, c0) in cases {
            let (s, c) = sincos_f64(x);
            assert!((s - s0).abs() < 3e-16 && (c - c0).abs() < 3e-16, "{x}: ({s}, {c})");
        }
    }

    #[test]
    fn non_finite_input_gives_nan() {
        for x in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            let (s, c) = sincos_f64(x);
            assert!(s.is_nan() && c.is_nan());
        }
    }
}
