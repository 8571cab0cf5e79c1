//! The start posture of an arm of one's own (also the controllers' rest posture `q_rest`):
//! `--start q1,...,qN` in degrees, or chosen automatically.
//!
//! The automatic choice, deterministic: [`CANDIDATES`] postures drawn (fixed seed) with every
//! joint in the middle 70% of its range (at least 15% of the range from each limit;
//! unlimited joints count as `-pi..pi`); kept are those whose hand is at a horizontal
//! distance of 0.35 to 0.75 `reach` from the base axis and within 0.3 `reach` of the
//! shoulder's height ([`crate::arm::place`]), so that the patterns fit around it; of these,
//! the one of greatest manipulability `sqrt(det(J J^T))` (Yoshikawa 1985, the full 6-row
//! Jacobian: away from singularities of position and orientation alike) that passes the
//! caller's test (every task inside the workspace and the limits, [`crate::arm::reach`]).
use super::place;
use nalgebra::SVector;
use rbd_dynamics::{jacobian, kinematics, Data, Model};

/// Postures the automatic choice draws.
pub const CANDIDATES: usize = 2048;
/// Fraction of each joint's range kept clear at either end.
pub const MARGIN: f64 = 0.15;

/// Parses `--start q1,...,qN` (degrees) and checks it against the limits; radians out.
pub fn parse_deg<const N: usize>(
    text: &str,
    model: &Model<f64, N>,
    names: &[String],
) -> Result<SVector<f64, N>, String> {
    let parts: Vec<&str> = text.split(',').map(str::trim).collect();
    if parts.len() != N {
        return Err(format!(
            "--start {text}: {} angles given, the arm has {N} joints",
            parts.len()
        ));
    }
    let mut q = SVector::<f64, N>::zeros();
    for (i, p) in parts.iter().enumerate() {
        let deg: f64 = p.parse().map_err(|_| format!("--start {text}: `{p}` is not a number"))?;
        if !deg.is_finite() {
            return Err(format!("--start {text}: `{p}` is not finite"));
        }
        q[i] = deg.to_radians();
        if q[i] < model.q_min()[i] || q[i] > model.q_max()[i] {
            let name = names.get(i).map_or("?", String::as_str);
            return Err(format!(
                "--start {text}: joint {} (`{name}`) at {deg} deg is outside its limits {:.1} .. \
                 {:.1} deg",
                i + 1,
                model.q_min()[i].to_degrees(),
                model.q_max()[i].to_degrees()
            ));
        }
    }
    Ok(q)
}

/// `sqrt(det(J J^T))` of the end-effector Jacobian at `q` (0 when singular).
pub fn manipulability<const N: usize>(model: &Model<f64, N>, q: &SVector<f64, N>) -> f64 {
    let mut d = Data::new();
    kinematics::forward_kinematics(model, &mut d, q);
    jacobian::ee_jacobian(model, &mut d);
    (d.J * d.J.transpose()).determinant().max(0.0).sqrt()
}

/// The automatic start posture (module docs); `None` when no candidate passes `fits`.
pub fn automatic<const N: usize>(
    model: &Model<f64, N>,
    fits: impl Fn(&SVector<f64, N>) -> bool,
) -> Option<SVector<f64, N>> {
    let reach = place::reach(model);
    let mut rng = crate::emulator::noise::Rng::new(0x57A27);
    let mut d = Data::new();
    let base = {
        kinematics::forward_kinematics(model, &mut d, &SVector::zeros());
        d.oX_i[0].trans
    };
    let mut scored: Vec<(f64, SVector<f64, N>)> = Vec::new();
    for _ in 0..CANDIDATES {
        let q = SVector::<f64, N>::from_fn(|i, _| {
            let (lo, hi) = place::range(model, i);
            let m = MARGIN * (hi - lo);
            rng.uniform_in(lo + m, hi - m)
        });
        kinematics::forward_kinematics(model, &mut d, &q);
        let hand = d.oX_ee.trans - base;
        let shoulder = place::shoulder(model, &q) - base;
        let horizontal = (hand.x * hand.x + hand.y * hand.y).sqrt();
        let ok = (0.35 * reach..=0.75 * reach).contains(&horizontal)
            && (hand.z - shoulder.z).abs() <= 0.3 * reach;
        if ok {
            scored.push((manipulability(model, &q), q));
        }
    }
    scored.sort_by(|a, b| b.0.total_cmp(&a.0));
    scored.into_iter().map(|(_, q)| q).find(|q| fits(q))
}
