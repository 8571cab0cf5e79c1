//! The eight benchmark tasks of SPEC section 7.
//!
//! | # | pattern | timing | gains | task |
//! |---|---|---|---|---|
//! | 1 | figure 8 | 4 s per cycle | high | position (M = 3) |
//! | 2 | figure 8 | 2 s per cycle | high | position |
//! | 3 | star | 1 s per stroke | high | position |
//! | 4 | star | 0.5 s per stroke | high | position |
//! | 5 | star | 1 s per stroke | low | position |
//! | 6 | star | 0.5 s per stroke | low | position |
//! | 7 | figure 8 | 4 s per cycle | high | position + fixed orientation (M = 6) |
//! | 8 | figure 8 | 2 s per cycle | high | position + fixed orientation |
//!
//! Sizes (figure-8 height and width, star stroke length) and the number of measured
//! figure-8 cycles come from [`SimConfig`].
use crate::emulator::arm::Arm;
use crate::emulator::config::SimConfig;
use crate::runner::trajectory::{Figure8, Pattern, Plane, Star};

/// Gain setting of SPEC section 7.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Gains {
    /// "high".
    High,
    /// "low".
    Low,
}

/// One benchmark task.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Task {
    /// SPEC number 1-8.
    pub number: u8,
    /// Short description.
    pub name: &'static str,
    /// The reference pattern.
    pub pattern: Pattern,
    /// Task gain setting.
    pub gains: Gains,
    /// Whether the orientation is controlled too (M = 6).
    pub orientation: bool,
}

/// Task numbers, in order.
pub const ALL: [u8; 8] = [1, 2, 3, 4, 5, 6, 7, 8];

/// Task `number` (1-8) with the sizes of `cfg`; `None` for any other number.
pub fn task<const N: usize>(number: u8, cfg: &SimConfig<N>) -> Option<Task> {
    let fig = |period| {
        Pattern::Figure8(Figure8 { size: cfg.figure8_size, period, cycles: cfg.figure8_cycles })
    };
    let star = |stroke_time| Pattern::Star(Star { length: cfg.stroke_length, stroke_time });
    let (name, pattern, gains, orientation) = match number {
        1 => ("figure 8, slow", fig(4.0), Gains::High, false),
        2 => ("figure 8, fast", fig(2.0), Gains::High, false),
        3 => ("star, slow, high gain", star(1.0), Gains::High, false),
        4 => ("star, fast, high gain", star(0.5), Gains::High, false),
        5 => ("star, slow, low gain", star(1.0), Gains::Low, false),
        6 => ("star, fast, low gain", star(0.5), Gains::Low, false),
        7 => ("figure 8 + orientation, slow", fig(4.0), Gains::High, true),
        8 => ("figure 8 + orientation, fast", fig(2.0), Gains::High, true),
        _ => return None,
    };
    Some(Task { number, name, pattern, gains, orientation })
}

/// The task plane of `arm`: vertical, through the start hand position `p0`, its normal the
/// horizontal direction from the shoulder (the first joint's origin) to `p0`.
pub fn plane<const N: usize>(arm: &Arm<N>) -> Plane {
    Plane::facing(arm.o_p0, arm.o_p0 - arm.o_shoulder, -arm.truth.gravity())
}
