//! `rbd-model dynamics` (`cargo xtask dynamics`): every quantity of the reference fixtures,
//! computed by this library for a list of states of any robot file, so that it can be
//! compared with another library on the same arm.
//!
//! In: a robot file (URDF with `--ee FRAME`, or a JSON model; see [`super::file`]) with 1 to 7
//! moving joints, and a states file in the fixtures' shape,
//! `{"states": [{"q": [N], "v": [N], "a": [N], "tau_rand": [N], ...}, ...]}` (other fields
//! ignored). Out: `{"states": [...]}`, per state the inputs and, with the fixtures' names and
//! conventions (`tests/fixtures/README.md`): `tau` = RNEA(q, v, a), `nle` = RNEA(q, v, 0),
//! `g`, `M` (N x N, row-major), `qdd` = ABA(q, v, tau_rand), `ee_translation`, `ee_rotation`
//! (3 x 3, `world_R_ee`), `ee_quat_wxyz` (`w >= 0`), `J_ee_lwa` (6 x N, rows
//! `[linear; angular]`, world-aligned axes at the frame), `ee_vel_lwa` (`J v`),
//! `ee_acc_bias_lwa` (classical `Jdot v`) and `ee_acc_bias_spatial_lwa` (its spatial
//! counterpart: the linear part less `w x v`). All in `f64`; numbers are written
//! shortest-round-trip.
//!
//! The DOF is that of the file; the const-generic algorithms are dispatched on it here, at
//! the command-line edge. A state with a vector of the wrong length, a non-finite input or
//! result, a bad file or flag is an error naming it.
use super::limits::read_at_most;
use super::{file, write_text, DynDescription, LoadError, RobotDescription};
use crate::{aba, crba, jacobian, kinematics, rnea, Data, Model};
use hamilton_quat::Quat;
use nalgebra::{SMatrix, SVector};
use serde::{Deserialize, Serialize};
use std::format;
use std::path::Path;
use std::string::{String, ToString};
use std::vec::Vec;

/// Largest states file (bytes): data, not a robot, so beyond the robot files' 8 MiB (a
/// fixture state of 7 joints is about 3 KB of JSON), but bounded.
pub const MAX_STATES_BYTES: usize = 256 << 20;

/// Command-line help of `dynamics`.
pub const USAGE: &str = "usage: cargo xtask dynamics --model FILE [--ee FRAME] --states FILE \
--out FILE

  --model FILE   URDF (then --ee is required) or JSON model (--ee optional, must match)
  --ee FRAME     end-effector frame: a URDF link; the chain is the root link -> FRAME
  --states FILE  {\"states\": [{\"q\": [..], \"v\": [..], \"a\": [..], \"tau_rand\": [..]}, ..]}
  --out FILE     where to write {\"states\": [..]} with tau, nle, g, M, qdd, ee_translation,
                 ee_rotation, ee_quat_wxyz, J_ee_lwa, ee_vel_lwa, ee_acc_bias_lwa,
                 ee_acc_bias_spatial_lwa (the fixtures' names and conventions)";

/// One `dynamics` invocation.
#[derive(Clone, Debug, PartialEq)]
pub struct Request {
    /// Robot file.
    pub model: String,
    /// End-effector frame, if given.
    pub ee: Option<String>,
    /// States file.
    pub states: String,
    /// Output file.
    pub out: String,
}

impl Request {
    /// Parses the flags (everything after `dynamics`).
    pub fn from_args(args: &[String]) -> Result<Self, String> {
        let (mut model, mut ee, mut states, mut out) = (None, None, None, None);
        let mut it = args.iter();
        while let Some(flag) = it.next() {
            let value = it.next().cloned().ok_or(format!("`{flag}` needs a value"));
            match flag.as_str() {
                "--model" => model = Some(value?),
                "--ee" => ee = Some(value?),
                "--states" => states = Some(value?),
                "--out" => out = Some(value?),
                other => return Err(format!("unknown flag `{other}`")),
            }
        }
        match (model, states, out) {
            (Some(model), Some(states), Some(out)) => Ok(Request { model, ee, states, out }),
            _ => Err("`--model FILE`, `--states FILE` and `--out FILE` are required".to_string()),
        }
    }

    /// Loads the files relative to `base`, computes every state and writes the output.
    /// Returns the number of states written.
    pub fn run(&self, base: &Path) -> Result<usize, String> {
        let desc = file::load_dyn(&base.join(&self.model), self.ee.as_deref())
            .map_err(|e| e.to_string())?;
        let states_path = base.join(&self.states);
        let text = read_at_most(&states_path, MAX_STATES_BYTES).map_err(|e| e.to_string())?;
        let states: StatesIn =
            serde_json::from_str(&text).map_err(|e| format!("{}: {e}", states_path.display()))?;
        let out = dispatch(&desc, &states.states)?;
        let mut json =
            serde_json::to_string_pretty(&StatesOut { states: out }).map_err(|e| e.to_string())?;
        json.push('\n');
        write_text(&base.join(&self.out), &json).map_err(|e| e.to_string())?;
        Ok(states.states.len())
    }
}

#[derive(Deserialize)]
struct StatesIn {
    states: Vec<StateIn>,
}

/// One input state (other fields of a fixture state are ignored).
#[derive(Deserialize)]
struct StateIn {
    q: Vec<f64>,
    v: Vec<f64>,
    a: Vec<f64>,
    tau_rand: Vec<f64>,
}

#[derive(Serialize)]
struct StatesOut {
    states: Vec<StateOut>,
}

/// One output state: the inputs and every computed field (module docs).
#[allow(non_snake_case)]
#[derive(Serialize)]
struct StateOut {
    q: Vec<f64>,
    v: Vec<f64>,
    a: Vec<f64>,
    tau_rand: Vec<f64>,
    tau: Vec<f64>,
    nle: Vec<f64>,
    g: Vec<f64>,
    M: Vec<Vec<f64>>,
    qdd: Vec<f64>,
    ee_translation: Vec<f64>,
    ee_rotation: Vec<Vec<f64>>,
    ee_quat_wxyz: Vec<f64>,
    J_ee_lwa: Vec<Vec<f64>>,
    ee_vel_lwa: Vec<f64>,
    ee_acc_bias_lwa: Vec<f64>,
    ee_acc_bias_spatial_lwa: Vec<f64>,
}

/// Fixes the size to the file's DOF (1 to 7) and computes every state.
fn dispatch(desc: &DynDescription, states: &[StateIn]) -> Result<Vec<StateOut>, String> {
    match desc.joints.len() {
        1 => compute::<1>(desc, states),
        2 => compute::<2>(desc, states),
        3 => compute::<3>(desc, states),
        4 => compute::<4>(desc, states),
        5 => compute::<5>(desc, states),
        6 => compute::<6>(desc, states),
        7 => compute::<7>(desc, states),
        n => Err(format!("the model has {n} moving joints; `dynamics` supports 1 to 7")),
    }
}

fn compute<const N: usize>(
    desc: &DynDescription,
    states: &[StateIn],
) -> Result<Vec<StateOut>, String> {
    let robot: RobotDescription<N> = desc.to_fixed().map_err(|e: LoadError| e.to_string())?;
    let model = Model::<f64, N>::new(&robot.spec).map_err(|e| format!("model refused: {e:?}"))?;
    let mut d = Data::<f64, N>::new();
    let mut out = Vec::with_capacity(states.len());
    for (k, s) in states.iter().enumerate() {
        let vector = |name: &str, x: &[f64]| -> Result<SVector<f64, N>, String> {
            if x.len() != N {
                return Err(format!("state {k}: `{name}` has {} entries, expected {N}", x.len()));
            }
            if !x.iter().all(|v| v.is_finite()) {
                return Err(format!("state {k}: `{name}` has a non-finite entry"));
            }
            Ok(SVector::from_fn(|i, _| x[i]))
        };
        let (q, v) = (vector("q", &s.q)?, vector("v", &s.v)?);
        let (a, tau_rand) = (vector("a", &s.a)?, vector("tau_rand", &s.tau_rand)?);
        let tau = rnea::rnea(&model, &mut d, &q, &v, &a).as_slice().to_vec();
        let nle = rnea::nle(&model, &mut d, &q, &v).as_slice().to_vec();
        let g = rnea::gravity(&model, &mut d, &q).as_slice().to_vec();
        let M = rows(crba::crba(&model, &mut d, &q));
        let qdd = aba::aba(&model, &mut d, &q, &v, &tau_rand).as_slice().to_vec();
        kinematics::forward_kinematics_vel(&model, &mut d, &q, &v);
        jacobian::ee_jacobian(&model, &mut d);
        jacobian::ee_acc_bias(&model, &mut d, &v);
        let vel = (d.J * v).as_slice().to_vec();
        let bias = d.ee_bias.as_slice().to_vec();
        // Spatial = classical - w x v_linear in the linear part (fixtures README).
        let (vl, w) = (
            nalgebra::Vector3::new(vel[0], vel[1], vel[2]),
            nalgebra::Vector3::new(vel[3], vel[4], vel[5]),
        );
        let wxv = w.cross(&vl);
        let spatial = (0..6).map(|i| if i < 3 { bias[i] - wxv[i] } else { bias[i] }).collect();
        let state = StateOut {
            q: s.q.clone(),
            v: s.v.clone(),
            a: s.a.clone(),
            tau_rand: s.tau_rand.clone(),
            tau,
            nle,
            g,
            M,
            qdd,
            ee_translation: d.oX_ee.trans.as_slice().to_vec(),
            ee_rotation: rows(&d.oX_ee.rot),
            ee_quat_wxyz: Quat::from_rotation_matrix(&d.oX_ee.rot).to_array().to_vec(),
            J_ee_lwa: rows(&d.J),
            ee_vel_lwa: vel,
            ee_acc_bias_lwa: bias,
            ee_acc_bias_spatial_lwa: spatial,
        };
        if !finite(&state) {
            return Err(format!("state {k}: a result is not finite (inputs out of range?)"));
        }
        out.push(state);
    }
    Ok(out)
}

fn rows<const R: usize, const C: usize>(m: &SMatrix<f64, R, C>) -> Vec<Vec<f64>> {
    (0..R).map(|r| (0..C).map(|c| m[(r, c)]).collect()).collect()
}

fn finite(s: &StateOut) -> bool {
    let vectors = [&s.tau, &s.nle, &s.g, &s.qdd, &s.ee_translation, &s.ee_quat_wxyz];
    let more = [&s.ee_vel_lwa, &s.ee_acc_bias_lwa, &s.ee_acc_bias_spatial_lwa];
    let matrices = s.M.iter().chain(&s.ee_rotation).chain(&s.J_ee_lwa);
    vectors.into_iter().chain(more).chain(matrices).flatten().all(|x| x.is_finite())
}
