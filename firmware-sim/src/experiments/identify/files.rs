//! Identified models as files in the JSON model format of the fixtures
//! (`rbd_dynamics::io::json`), and the models the controllers get from them.
//!
//! A model file holds, per joint, `mass`, `com` and `inertia_about_com` (and `viscous`), so
//! `theta = [m, h, I, d]` (SPEC eq. 44) is written as `m`, `c = h / m` and
//! `I_c = I - m (|c|^2 1 - c c^T)` (parallel-axis theorem), the kinematics and limits those
//! of the arm. The controller's model is built from exactly these numbers
//! (`Inertia::from_com`, as `Model::new` does), so the model read back from a file is the
//! model that was identified, bit for bit (JSON numbers round-trip exactly).
//!
//! The loader of `rbd_dynamics` refuses what is not physical (a non-positive mass, an
//! indefinite COM inertia, broken triangle inequalities, negative friction), and so does its
//! writer. OLS can return exactly that, and the point of `--model ols` is to show what it does
//! to the controllers. So: a model the strict writer accepts is written by it; one it refuses
//! is written in the same format by patching the inertial entries into the strict writer's
//! output for a placeholder model (serde_json; keys then in alphabetical order). Reading
//! tries the strict loader first; if it refuses, the inertial entries are replaced by
//! placeholders, the rest (kinematics, limits, names, sizes) is checked strictly, and the
//! model is built from the original inertias with the refusal reported ([`Loaded::refused`]).
//! A zero mass cannot be written in this format (`c = h / m`) and is an error.
use inertial_ident::ChainParams;
use nalgebra::Vector3;
use rbd_dynamics::io::{json as model_json, RobotDescription};
use rbd_dynamics::{Model, ModelSpec};
use serde_json::{json, Value};
use spatial_algebra::{Inertia, Mat3, Vec3};
use std::path::Path;

/// Placeholder inertia used while checking everything but the inertias.
const PLACEHOLDER: ([f64; 3], [[f64; 3]; 3]) =
    ([0.0; 3], [[1e-3, 0.0, 0.0], [0.0, 1e-3, 0.0], [0.0, 0.0, 1e-3]]);

/// `base` with the inertial parameters and friction of `theta`.
pub fn with_theta<const N: usize>(
    base: &RobotDescription<N>,
    theta: &ChainParams<N>,
) -> Result<RobotDescription<N>, String> {
    let mut desc = base.clone();
    for (j, (js, th)) in desc.spec.joints.iter_mut().zip(theta).enumerate() {
        let m = th[0];
        if m == 0.0 || !th.iter().all(|x| x.is_finite()) {
            return Err(format!("link {}: mass {m} or a parameter cannot be written", j + 1));
        }
        let c = Vec3::new(th[1], th[2], th[3]) / m;
        let I = Mat3::new(th[4], th[5], th[6], th[5], th[7], th[8], th[6], th[8], th[9]);
        let Ic = I - (Mat3::identity() * c.norm_squared() - c * c.transpose()) * m;
        js.mass = m;
        js.com = c.into();
        js.inertia_com = core::array::from_fn(|r| core::array::from_fn(|k| Ic[(r, k)]));
        js.viscous = th[10];
    }
    Ok(desc)
}

/// `spec` with placeholder inertias and no friction (physical by construction).
fn placeholder<const N: usize>(spec: &ModelSpec<N>) -> ModelSpec<N> {
    let mut s = *spec;
    for js in s.joints.iter_mut() {
        (js.mass, js.com, js.inertia_com, js.viscous) = (1.0, PLACEHOLDER.0, PLACEHOLDER.1, 0.0);
    }
    s
}

/// The model of `desc`: everything but the inertias and friction checked by `Model::new`,
/// those taken as they are (see the module docs).
pub fn model_of<const N: usize>(desc: &RobotDescription<N>) -> Result<Model<f64, N>, String> {
    let kin = Model::<f64, N>::new(&placeholder(&desc.spec))
        .map_err(|e| format!("model `{}` rejected: {e:?}", desc.name))?;
    let inertias = desc.spec.joints.map(|js| {
        let Ic = Mat3::from_fn(|r, k| js.inertia_com[r][k]);
        Inertia::from_com(js.mass, Vector3::from(js.com), Ic)
    });
    let viscous = nalgebra::SVector::<f64, N>::from_fn(|i, _| desc.spec.joints[i].viscous);
    Ok(kin.with_inertias_unchecked(inertias).with_viscous_unchecked(viscous))
}

/// The JSON text of `desc` (see the module docs for models the strict writer refuses).
pub fn to_json<const N: usize>(desc: &RobotDescription<N>) -> Result<String, String> {
    if let Ok(text) = model_json::to_string(desc) {
        return Ok(text);
    }
    let holder = RobotDescription { spec: placeholder(&desc.spec), ..desc.clone() };
    let text = model_json::to_string(&holder).map_err(|e| format!("`{}`: {e}", desc.name))?;
    let mut v: Value = serde_json::from_str(&text).map_err(|e| e.to_string())?;
    let joints = joints_mut(&mut v)?;
    for (jv, js) in joints.iter_mut().zip(&desc.spec.joints) {
        let obj = jv.as_object_mut().ok_or("joint is not an object")?;
        obj.insert(
            "inertia".into(),
            json!({ "mass": js.mass, "com": js.com, "inertia_about_com": js.inertia_com }),
        );
        obj.insert("viscous".into(), json!(js.viscous));
    }
    let mut out = serde_json::to_string_pretty(&v).map_err(|e| e.to_string())?;
    out.push('\n');
    Ok(out)
}

fn joints_mut(v: &mut Value) -> Result<&mut Vec<Value>, String> {
    v.get_mut("model")
        .and_then(|m| m.get_mut("joints"))
        .and_then(Value::as_array_mut)
        .ok_or_else(|| "no `model.joints` array".to_string())
}

/// A model read from a file.
#[derive(Clone, Debug, PartialEq)]
pub struct Loaded<const N: usize> {
    /// The description (with the file's inertias).
    pub desc: RobotDescription<N>,
    /// The controller's model.
    pub model: Model<f64, N>,
    /// Why the strict loader refused the file, if it did (the model is then not physical).
    pub refused: Option<String>,
}

fn numbers<const K: usize>(v: Option<&Value>) -> Option<[f64; K]> {
    let a = v?.as_array()?;
    if a.len() != K {
        return None;
    }
    let mut out = [0.0; K];
    for (o, x) in out.iter_mut().zip(a) {
        *o = x.as_f64()?;
    }
    Some(out)
}

/// One joint's `(mass, com, inertia_about_com, viscous)`.
type InertialEntries = (f64, [f64; 3], [[f64; 3]; 3], f64);

/// Reads one joint's inertial entries and friction, and puts placeholders in their place.
fn take_inertia(jv: &mut Value) -> Option<InertialEntries> {
    let viscous = match jv.get("viscous") {
        None => 0.0,
        Some(x) => x.as_f64()?,
    };
    let inertia = jv.get("inertia")?;
    let mass = inertia.get("mass")?.as_f64()?;
    let com = numbers::<3>(inertia.get("com"))?;
    let rows = inertia.get("inertia_about_com")?.as_array()?;
    if rows.len() != 3 {
        return None;
    }
    let mut Ic = [[0.0; 3]; 3];
    for (dst, row) in Ic.iter_mut().zip(rows) {
        *dst = numbers::<3>(Some(row))?;
    }
    let obj = jv.as_object_mut()?;
    obj.insert(
        "inertia".into(),
        json!({ "mass": 1.0, "com": PLACEHOLDER.0, "inertia_about_com": PLACEHOLDER.1 }),
    );
    obj.insert("viscous".into(), json!(0.0));
    Some((mass, com, Ic, viscous))
}

/// Parses a model file (see the module docs).
pub fn parse<const N: usize>(text: &str) -> Result<Loaded<N>, String> {
    let strict = match model_json::parse::<N>(text) {
        Ok(desc) => {
            let model = model_of(&desc)?;
            return Ok(Loaded { desc, model, refused: None });
        }
        Err(e) => e.to_string(),
    };
    let mut v: Value = serde_json::from_str(text).map_err(|_| strict.clone())?;
    let joints = joints_mut(&mut v).map_err(|_| strict.clone())?;
    let mut inertial = Vec::new();
    for jv in joints.iter_mut() {
        inertial.push(take_inertia(jv).ok_or_else(|| strict.clone())?);
    }
    let text = serde_json::to_string(&v).map_err(|e| e.to_string())?;
    let mut desc = model_json::parse::<N>(&text).map_err(|_| strict.clone())?;
    for (js, (mass, com, Ic, viscous)) in desc.spec.joints.iter_mut().zip(inertial) {
        (js.mass, js.com, js.inertia_com, js.viscous) = (mass, com, Ic, viscous);
    }
    let model = model_of(&desc)?;
    Ok(Loaded { desc, model, refused: Some(strict) })
}

/// Reads a model file.
pub fn load<const N: usize>(path: &Path) -> Result<Loaded<N>, String> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| format!("cannot read model {}: {e}", path.display()))?;
    parse(&text).map_err(|e| format!("model {}: {e}", path.display()))
}

/// Writes a model file (creating its directory).
pub fn save<const N: usize>(path: &Path, desc: &RobotDescription<N>) -> Result<(), String> {
    let text = to_json(desc)?;
    if let Some(dir) = path.parent() {
        std::fs::create_dir_all(dir)
            .map_err(|e| format!("cannot create {}: {e}", dir.display()))?;
    }
    std::fs::write(path, text).map_err(|e| format!("cannot write {}: {e}", path.display()))
}
