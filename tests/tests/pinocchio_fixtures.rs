//! The dynamics algorithms reproduce Pinocchio 4.1.0 on the two fixture arms
//! (`tests/fixtures/*_public.json`, 10 states each), with the model built both from the
//! fixture's JSON model and from the URDF.
//!
//! Every fixture field is compared: `tau` (RNEA), `nle` (RNEA at qdd = 0), `g`, `M` (CRBA),
//! `qdd` (ABA at `tau_rand`), `ee_translation`, `ee_rotation`, `ee_quat_wxyz` (hamilton-quat),
//! `J_ee_lwa`, `ee_vel_lwa` (`J v`), `ee_acc_bias_lwa` (classical `Jdot v`), and
//! `ee_acc_bias_spatial_lwa` through its relation to the classical bias; the one-pass
//! `compute_all` is compared too. Every field goes through the [`Dynamics`] seam twice: the
//! generic algorithms (`Model`) and the robot-specialised generated code
//! (`rbd_dynamics::generated`, wrapping the URDF's model).
//!
//! Tolerance, per entry: `|x - ref| <= tol * max(1, |ref|)` (absolute below 1, relative
//! above), `tol = 1e-10` in `f64` and `1e-4` in `f32`. Seen when written: worst `1.3e-13`
//! (f64, `qdd`) and `1.6e-5` (f32, `qdd`); every other field below `1e-14` / `3.2e-6`. Run
//! with `--nocapture` to print the worst error per field.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use hamilton_quat::Quat;
use nalgebra::{SMatrix, SVector};
use rbd_dynamics::generated::{Iiwa, Panda};
use rbd_dynamics::io::json::{self, FixtureState};
use rbd_dynamics::io::{urdf, RobotDescription};
use rbd_dynamics::{Data, Dynamics, Model, Real};
use std::path::PathBuf;

fn fixture(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("fixtures").join(name)
}

/// Worst `|x - ref| / max(1, |ref|)` of a field, with the entry where it occurs.
struct Worst {
    err: f64,
    at: usize,
}

fn worst(x: &[f64], reference: &[f64]) -> Worst {
    assert_eq!(x.len(), reference.len());
    let mut w = Worst { err: 0.0, at: 0 };
    for (k, (a, r)) in x.iter().zip(reference).enumerate() {
        let e = (a - r).abs() / r.abs().max(1.0);
        if e.is_nan() || e > w.err {
            w = Worst { err: e, at: k };
        }
    }
    w
}

fn flat(m: &[Vec<f64>]) -> Vec<f64> {
    m.iter().flatten().copied().collect()
}

fn vector<T: Real>(x: &[f64]) -> SVector<T, 7> {
    SVector::from_fn(|i, _| T::c(x[i]))
}

fn rows<T: Real, const R: usize, const C: usize>(m: &SMatrix<T, R, C>) -> Vec<f64> {
    (0..R).flat_map(|r| (0..C).map(move |c| m[(r, c)].f64())).collect()
}

fn list<T: Real>(x: impl IntoIterator<Item = T>) -> Vec<f64> {
    x.into_iter().map(|v| v.f64()).collect()
}

/// Every field of one state, computed in `T`: (field name, ours, reference).
fn fields<T: Real, D: Dynamics<T, 7>>(
    model: &D,
    s: &FixtureState,
) -> Vec<(&'static str, Vec<f64>, Vec<f64>)> {
    let (q, v, a) = (vector::<T>(&s.q), vector::<T>(&s.v), vector::<T>(&s.a));
    let mut d = Data::<T, 7>::new();
    let mut out = Vec::new();
    let tau = list(model.rnea(&mut d, &q, &v, &a).iter().copied());
    out.push(("tau", tau, s.tau.clone()));
    let nle = list(model.nle(&mut d, &q, &v).iter().copied());
    out.push(("nle", nle, s.nle.clone()));
    let g = list(model.gravity(&mut d, &q).iter().copied());
    out.push(("g", g, s.g.clone()));
    let m = rows(model.crba(&mut d, &q));
    out.push(("M", m, flat(&s.M)));
    let qdd = list(model.aba(&mut d, &q, &v, &vector(&s.tau_rand)).iter().copied());
    out.push(("qdd", qdd, s.qdd.clone()));

    model.jacobian(&mut d, &q);
    model.jacobian_bias(&mut d, &q, &v);
    out.push(("ee_translation", list(d.oX_ee.trans.iter().copied()), s.ee_translation.clone()));
    out.push(("ee_rotation", rows(&d.oX_ee.rot), flat(&s.ee_rotation)));
    let quat = Quat::from_rotation_matrix(&d.oX_ee.rot).to_array();
    out.push(("ee_quat_wxyz", list(quat), s.ee_quat_wxyz.clone()));
    out.push(("J_ee_lwa", rows(&d.J), flat(&s.J_ee_lwa)));
    out.push(("ee_vel_lwa", list((d.J * v).iter().copied()), s.ee_vel_lwa.clone()));
    let bias = list(d.ee_bias.iter().copied());
    out.push(("ee_acc_bias_lwa", bias.clone(), s.ee_acc_bias_lwa.clone()));
    // Spatial = classical - w x v_linear in the linear part (fixture README).
    let (vl, w) = (&s.ee_vel_lwa[..3], &s.ee_vel_lwa[3..]);
    let wxv =
        [w[1] * vl[2] - w[2] * vl[1], w[2] * vl[0] - w[0] * vl[2], w[0] * vl[1] - w[1] * vl[0]];
    let spatial: Vec<f64> =
        (0..6).map(|k| if k < 3 { bias[k] - wxv[k] } else { bias[k] }).collect();
    out.push(("ee_acc_bias_spatial_lwa", spatial, s.ee_acc_bias_spatial_lwa.clone()));

    let mut e = Data::<T, 7>::new();
    model.compute_all(&mut e, &q, &v);
    out.push(("compute_all J", rows(&e.J), flat(&s.J_ee_lwa)));
    out.push(("compute_all ee_bias", list(e.ee_bias.iter().copied()), s.ee_acc_bias_lwa.clone()));
    out.push(("compute_all M", rows(&e.M), flat(&s.M)));
    out.push(("compute_all nle", list(e.nle.iter().copied()), s.nle.clone()));
    out.push((
        "compute_all ee_translation",
        list(e.oX_ee.trans.iter().copied()),
        s.ee_translation.clone(),
    ));
    out
}

/// Checks every field of every state; returns the worst error per field for the report.
fn check<T: Real, D: Dynamics<T, 7> + From<Model<T, 7>>>(
    label: &str,
    robot: &RobotDescription<7>,
    states: &[FixtureState],
    tol: f64,
) {
    let model = D::from(Model::<T, 7>::new(&robot.spec).unwrap());
    let mut failures = Vec::new();
    let mut summary: Vec<(&str, f64)> = Vec::new();
    for (k, s) in states.iter().enumerate() {
        for (name, ours, reference) in fields(&model, s) {
            let w = worst(&ours, &reference);
            match summary.iter_mut().find(|(n, _)| *n == name) {
                Some((_, e)) => *e = e.max(w.err),
                None => summary.push((name, w.err)),
            }
            if w.err.is_nan() || w.err > tol {
                failures.push(format!(
                    "{label} state {k} {name}[{}]: ours {} ref {} (rel err {:e} > {tol:e})",
                    w.at, ours[w.at], reference[w.at], w.err
                ));
            }
        }
    }
    println!("{label}: worst relative error per field:");
    for (name, e) in &summary {
        println!("  {name:28} {e:.2e}");
    }
    assert!(failures.is_empty(), "{} mismatches:\n{}", failures.len(), failures.join("\n"));
}

fn robots(json_name: &str, urdf_name: &str, ee: &str) -> [(String, RobotDescription<7>); 2] {
    let from_json = json::load::<7>(fixture(json_name)).unwrap();
    let from_urdf = urdf::load::<7>(fixture(urdf_name), ee).unwrap();
    [(format!("{json_name} (JSON)"), from_json), (format!("{urdf_name} (URDF)"), from_urdf)]
}

/// The generic algorithms on both models, and the generated code `G` on the URDF's.
fn run<G64, G32>(json_name: &str, urdf_name: &str, ee: &str)
where
    G64: Dynamics<f64, 7> + From<Model<f64, 7>>,
    G32: Dynamics<f32, 7> + From<Model<f32, 7>>,
{
    let states = json::load_fixture::<7>(fixture(json_name)).unwrap().states;
    assert_eq!(states.len(), 10);
    for (label, robot) in robots(json_name, urdf_name, ee) {
        check::<f64, Model<f64, 7>>(&format!("{label} f64"), &robot, &states, 1e-10);
        check::<f32, Model<f32, 7>>(&format!("{label} f32"), &robot, &states, 1e-4);
    }
    let robot = urdf::load::<7>(fixture(urdf_name), ee).unwrap();
    check::<f64, G64>(&format!("{urdf_name} generated f64"), &robot, &states, 1e-10);
    check::<f32, G32>(&format!("{urdf_name} generated f32"), &robot, &states, 1e-4);
}

#[test]
fn panda_matches_pinocchio() {
    run::<Panda<f64>, Panda<f32>>("panda_public.json", "panda.urdf", "panda_hand_tcp");
}

#[test]
fn iiwa_matches_pinocchio() {
    run::<Iiwa<f64>, Iiwa<f32>>("iiwa_public.json", "iiwa_pybullet.urdf", "lbr_iiwa_link_7");
}
