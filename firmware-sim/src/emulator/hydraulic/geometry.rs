//! Actuator geometry: stroke and moment arm at a joint angle, and the output torque from the
//! chamber pressures less the seal friction.
//!
//! Rotary: stroke `s = q - q_lo` (rad), moment arm `ds/dq = 1`, areas = displacement
//! (m^3/rad). Lever: mount distance `L(q) = |R(q) c - b|` (`b` the base mount, `c` the link
//! mount, `R(q)` the planar rotation), stroke `s = L - L_0`, moment arm
//! `r = dL/dq = ((R c - b) . (R' c)) / L` (m/rad), so the joint torque of an extension force
//! `F` is `r F` by virtual work. Force `F = p_A A_A - p_B A_B - F_seal`, seal friction
//! `F_seal = F_c tanh(s' / v_s) + b s'` (smoothed Coulomb plus viscous, in stroke units).
use super::params::{Geometry, HydraulicParams};

/// The geometry at one joint angle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Kinematics {
    /// Stroke (m or rad).
    pub stroke: f64,
    /// Moment arm `ds/dq` (m/rad, 1 for rotary).
    pub arm: f64,
    /// Chamber A area (m^2 or m^3/rad).
    pub area_a: f64,
    /// Chamber B area.
    pub area_b: f64,
    /// Stroke length.
    pub stroke_length: f64,
}

/// Stroke and moment arm at joint angle `q` (rad).
pub fn kinematics(g: &Geometry, q: f64) -> Kinematics {
    match *g {
        Geometry::Rotary { displacement, q_lo, q_hi } => Kinematics {
            stroke: q - q_lo,
            arm: 1.0,
            area_a: displacement,
            area_b: displacement,
            stroke_length: q_hi - q_lo,
        },
        Geometry::Lever { area_a, area_b, base, link, offset_length, stroke_length } => {
            let (s, c) = (libm::sin(q), libm::cos(q));
            let rc = [c * link[0] - s * link[1], s * link[0] + c * link[1]];
            let d = [rc[0] - base[0], rc[1] - base[1]];
            let len = libm::hypot(d[0], d[1]);
            // R' c = (-rc_y, rc_x); a zero length (mounts coincide) has no arm.
            let arm = if len > 0.0 { (-d[0] * rc[1] + d[1] * rc[0]) / len } else { 0.0 };
            Kinematics { stroke: len - offset_length, arm, area_a, area_b, stroke_length }
        }
    }
}

/// Seal friction force (N, or N m) at stroke rate `s_dot`.
pub fn seal_friction(p: &HydraulicParams, s_dot: f64) -> f64 {
    p.seal_coulomb * libm::tanh(s_dot / p.seal_smoothing) + p.seal_viscous * s_dot
}

/// Joint torque (N m) at the chamber pressures, stroke rate `s_dot` and geometry `k`.
pub fn joint_torque(p: &HydraulicParams, k: &Kinematics, pa: f64, pb: f64, s_dot: f64) -> f64 {
    k.arm * (pa * k.area_a - pb * k.area_b - seal_friction(p, s_dot))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lever_arm_is_the_derivative_of_the_length() {
        let g = Geometry::Lever {
            area_a: 1e-3,
            area_b: 6e-4,
            base: [0.05, -0.25],
            link: [0.3, 0.02],
            offset_length: 0.2,
            stroke_length: 0.2,
        };
        for q in [-0.5, 0.0, 0.4, 1.0] {
            let h = 1e-6;
            let num = (kinematics(&g, q + h).stroke - kinematics(&g, q - h).stroke) / (2.0 * h);
            let k = kinematics(&g, q);
            assert!((num - k.arm).abs() < 1e-8, "q {q}: {num} vs {}", k.arm);
        }
    }
}
