//! Square root of an `f32`: the FPU's `vsqrt.f32` on hard-float ARM, `libm::sqrtf` elsewhere.
//!
//! In: `x`. Out: the correctly rounded `sqrt x` (IEEE 754; NaN for `x < 0`), so the ARM and
//! host paths agree bit for bit. Why not `libm::sqrtf` everywhere: on `thumbv7em-none-eabihf`
//! it is a software routine (libm 0.2 has no ARM arch path), and `f32::sqrt` is not in
//! `core` on Rust 1.95 (`core_float_math` is unstable).

/// `sqrt x`, correctly rounded.
#[cfg(all(target_arch = "arm", target_abi = "eabihf"))]
#[inline(always)]
#[allow(unsafe_code)]
pub fn sqrt_f32(x: f32) -> f32 {
    let mut bits = x.to_bits();
    // SAFETY: the instructions only move between core and FPU registers and run
    // `vsqrt.f32`, which every VFP (all hard-float ARM targets) has; `s0` is saved to and
    // restored from a core register, so no register changes but the declared operands, and
    // no memory, stack or flag is touched. (Rust 1.95 refuses `sreg` operands on this target
    // because it does not see the `vfp2` feature, hence the trip through core registers.)
    unsafe {
        core::arch::asm!(
            "vmov {saved}, s0",
            "vmov s0, {x}",
            "vsqrt.f32 s0, s0",
            "vmov {x}, s0",
            "vmov s0, {saved}",
            x = inout(reg) bits,
            saved = out(reg) _,
            options(pure, nomem, nostack, preserves_flags),
        );
    }
    f32::from_bits(bits)
}

/// `sqrt x`, correctly rounded.
#[cfg(not(all(target_arch = "arm", target_abi = "eabihf")))]
#[inline(always)]
pub fn sqrt_f32(x: f32) -> f32 {
    libm::sqrtf(x)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_squares_and_special_values() {
        assert_eq!(sqrt_f32(4.0), 2.0);
        assert_eq!(sqrt_f32(0.25), 0.5);
        assert_eq!(sqrt_f32(0.0), 0.0);
        assert!(sqrt_f32(-0.0).is_sign_negative());
        assert!(sqrt_f32(-1.0).is_nan());
        assert_eq!(sqrt_f32(f32::INFINITY), f32::INFINITY);
    }

    #[test]
    fn correctly_rounded() {
        // The f64 root of an f32, rounded once to f32, is the correctly rounded f32 root.
        let mut x = 1e-30_f32;
        while x < 1e30 {
            assert_eq!(sqrt_f32(x), libm::sqrt(f64::from(x)) as f32, "sqrt {x:e}");
            x *= 1.000_37;
        }
    }
}
