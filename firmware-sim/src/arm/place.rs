//! Where the benchmark patterns go on an arm of one's own, and how large they are.
//!
//! - Plane: as for the built-in arm (see [`crate::runner::tasks::plane`]), vertical, through
//!   the hand position at the start posture, its normal the horizontal direction from the first
//!   joint's origin (the base axis) to the hand.
//! - Size: the built-in sizes (figure 8 of 0.225 m, strokes of 0.1125 m) for arms whose
//!   reach is at least 0.9 m, scaled by `reach / 0.9 m` below, so that the figure 8 spans a
//!   quarter of the reach at most. `reach` is the largest distance from the second joint's
//!   origin (the shoulder) to the end effector over the postures [`reach`] samples.
//!
//! In: the model (world frame at its root) and the start posture. Out: the plane and the
//! scale factor of the pattern sizes.
use crate::runner::trajectory::{Figure8, Pattern, Plane, Star, Vec3};
use nalgebra::SVector;
use rbd_dynamics::{kinematics, Data, Model};

/// Reach at and above which the built-in pattern sizes are kept (m).
pub const FULL_SIZE_REACH: f64 = 0.9;
/// Postures [`reach`] samples.
pub const REACH_SAMPLES: usize = 4096;

/// The task plane through the hand at `q0`.
pub fn plane<const N: usize>(model: &Model<f64, N>, q0: &SVector<f64, N>) -> Plane {
    let mut d = Data::new();
    kinematics::forward_kinematics(model, &mut d, q0);
    let p0 = d.oX_ee.trans;
    Plane::facing(p0, p0 - d.oX_i[0].trans, -model.gravity())
}

/// The shoulder: the second joint's origin (the first one's for a one-joint chain), world.
pub fn shoulder<const N: usize>(model: &Model<f64, N>, q: &SVector<f64, N>) -> Vec3 {
    let mut d = Data::new();
    kinematics::forward_kinematics(model, &mut d, q);
    d.oX_i.get(1).or(d.oX_i.first()).map_or(Vec3::zeros(), |x| x.trans)
}

/// The range of joint `i` used for sampling: its limits, or `-pi..pi` where unlimited.
pub fn range<const N: usize>(model: &Model<f64, N>, i: usize) -> (f64, f64) {
    let pi = core::f64::consts::PI;
    (model.q_min()[i].max(-pi), model.q_max()[i].min(pi))
}

/// Largest shoulder-to-hand distance over deterministic samples of the joint ranges (m).
pub fn reach<const N: usize>(model: &Model<f64, N>) -> f64 {
    let mut rng = crate::emulator::noise::Rng::new(0x5EAC4);
    let mut d = Data::new();
    let mut best = 0.0_f64;
    for _ in 0..REACH_SAMPLES {
        let q = SVector::<f64, N>::from_fn(|i, _| {
            let (lo, hi) = range(model, i);
            rng.uniform_in(lo, hi)
        });
        kinematics::forward_kinematics(model, &mut d, &q);
        let s = d.oX_i.get(1).or(d.oX_i.first()).map_or(Vec3::zeros(), |x| x.trans);
        best = best.max((d.oX_ee.trans - s).norm());
    }
    best
}

/// The factor on the built-in pattern sizes for an arm of reach `reach` (m).
pub fn size_scale(reach: f64) -> f64 {
    (reach / FULL_SIZE_REACH).clamp(0.0, 1.0)
}

/// `pattern` with its size (figure 8) or stroke length (star) multiplied by `scale`.
pub fn scaled(pattern: Pattern, scale: f64) -> Pattern {
    match pattern {
        Pattern::Figure8(f) => Pattern::Figure8(Figure8 { size: f.size * scale, ..f }),
        Pattern::Star(s) => Pattern::Star(Star { length: s.length * scale, ..s }),
    }
}
