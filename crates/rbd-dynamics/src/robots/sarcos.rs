//! The default plant: a 7-DOF anthropomorphic hydraulic arm in the layout of the Sarcos
//! Master Arm, with human-arm anthropometrics (de Leva 1996) plus actuator masses.
//!
//! No manufacturer data for the Sarcos Master Arm is public. The arm is human-sized (it is the
//! master of a teleoperation system, built around a human operator's arm), so its links are
//! modelled on a male reference person: segment lengths, mass fractions, centre-of-mass
//! positions and radii of gyration from P. de Leva, *Adjustments to Zatsiorsky-Seluyanov's
//! segment inertia parameters*, J. Biomech. 29(9):1223-1230, 1996, table 4 (males; lengths
//! are the sample means for a stature of 1.741 m, used unscaled), applied to a body mass of
//! [`BODY_MASS`] = 75 kg; plus one hydraulic rotary actuator per joint. Every number below is
//! either such a table value or an assumption stated here.
//!
//! # Layout and frames
//!
//! Right arm, base frame at the shoulder joint centre (SJC): `x` forward, `y` left, `z` up,
//! gravity `[0, 0, -9.81]`, so the arm hangs and works in front of the shoulder. `q = 0` is
//! the anatomical posture: upper arm hanging straight down, elbow straight, palm facing the
//! body (thumb forward), wrist straight. Positive angles are the anatomical directions.
//! The three shoulder axes intersect at the SJC, the two wrist axes at the wrist joint centre
//! (WJC); the elbow (EJC) is `L_ua` below the shoulder, the wrist `L_fa` below the elbow, the
//! end-effector frame at the third metacarpal head (MET3), `L_h` below the wrist, with the
//! base frame's orientation at `q = 0`. So that every axis is a positive coordinate axis of
//! its joint frame (the fast path of the algorithms), joints 1, 6 and 7 turn their frames by
//! 180 degrees about `z` (all centres of mass lie on `z`, so this changes no inertia).
//!
//! | # | joint | axis (joint frame) | axis (world, q = 0) | positive q | limits (deg) | qd max (rad/s) | tau max (N m) | viscous (N m s/rad) |
//! |---|---|---|---|---|---|---|---|---|
//! | 1 | SFE shoulder flexion | +y | -y | flexion (arm forward) | -60 .. 180 | 3 | 150 | 2.0 |
//! | 2 | SAA shoulder abduction | +x | -x | abduction (arm sideways, out) | -30 .. 180 | 3 | 150 | 2.0 |
//! | 3 | HR humeral rotation | +z | +z | internal rotation | -90 .. 70 | 4 | 80 | 1.5 |
//! | 4 | EB elbow flexion | +y | -y | flexion | 0 .. 150 | 4 | 80 | 1.5 |
//! | 5 | WR wrist rotation | +z | +z | pronation | -80 .. 80 | 6 | 30 | 0.5 |
//! | 6 | WFE wrist flexion | +x | +x | flexion (towards the palm) | -70 .. 80 | 6 | 25 | 0.5 |
//! | 7 | WAA wrist abduction | +y | -y | radial deviation | -40 .. 40 | 6 | 25 | 0.5 |
//!
//! # Bodies
//!
//! | body | contents (z of each COM in the body frame) | mass (kg) |
//! |---|---|---|
//! | 1 | SAA actuator at the SJC | 2.5 |
//! | 2 | HR actuator at the SJC | 2.5 |
//! | 3 | upper arm, COM at `-0.5772 L_ua`; EB actuator at the EJC, `-L_ua` | 2.0325 + 2.0 |
//! | 4 | WR actuator, `-0.25 L_fa` (in the proximal forearm) | 1.5 |
//! | 5 | forearm, COM at `-0.4574 L_fa`; WFE actuator at the WJC, `-L_fa` | 1.215 + 1.0 |
//! | 6 | WAA actuator at the WJC | 1.0 |
//! | 7 | hand, COM at `-0.7900 L_h` | 0.4575 |
//!
//! Total moving mass 14.205 kg (3.705 kg of segments, 10.5 kg of actuators). The SFE
//! actuator sits on the base and does not move.
//!
//! # Sources and assumptions
//!
//! | quantity | value | source |
//! |---|---|---|
//! | upper arm length `L_ua` (SJC-EJC) | 0.2817 m | de Leva table 4, male |
//! | forearm length `L_fa` (EJC-WJC) | 0.2689 m | de Leva table 4, male |
//! | hand length `L_h` (WJC-MET3) | 0.0862 m | de Leva table 4, male |
//! | mass fractions upper arm / forearm / hand | 2.71 / 1.62 / 0.61 % | de Leva table 4, male |
//! | COM from the proximal joint | 57.72 / 45.74 / 79.00 % of length | de Leva table 4, male |
//! | radii of gyration, upper arm (sagittal, transverse, longitudinal) | 28.5 / 26.9 / 15.8 % | de Leva table 4 |
//! | radii of gyration, forearm | 27.6 / 26.5 / 12.1 % | de Leva table 4 |
//! | radii of gyration, hand | 62.8 / 51.3 / 40.1 % | de Leva table 4 |
//! | body mass of the reference person | 75 kg | assumption (de Leva's sample mean is 73.0 kg) |
//! | sagittal / transverse axes | `x` (antero-posterior) / `y` (medio-lateral) at q = 0 | Zatsiorsky's axis naming (de Leva's table leaves it implicit) |
//! | actuator masses | shoulder 2.5, elbow 2.0, wrist rotation 1.5, wrist 1.0 kg | assumption: compact hydraulic rotary actuators with manifolds |
//! | actuator inertia | isotropic radius of gyration 0.05 / 0.04 / 0.03 m (shoulder / elbow and wrist rotation / wrist) | assumption: bodies of about 0.1-0.16 m diameter |
//! | WR actuator position | a quarter of the forearm below the elbow | assumption |
//! | joint limits | the table above | typical adult active ranges of motion (AAOS), rounded; except WAA, see below |
//! | WAA range | -40 .. 40 deg | assumption: the robot's wrist is a hydraulic rotary actuator, not a human wrist, and its stroke is not bound by the human abduction range (-30 .. 20 deg, AAOS); holding the hand's orientation fixed through the figure 8 of tasks 7-8 sweeps WAA over about 42 deg, which the human range cannot give with margin |
//! | velocity limits | 3 / 4 / 6 rad/s | assumption: servo-valve flow limits, well below human peak speeds |
//! | torque limits | 150 / 80 / 30 / 25 N m | assumption: supply pressure x vane area of such actuators, about 4.6 times the 32.3 N m that gravity needs at the shoulder with the arm horizontal in front |
//! | viscous friction | 2.0 / 1.5 / 0.5 N m s/rad | assumption: seal and valve damping of hydraulic actuators |
use crate::model::{JointSpec, ModelSpec};
use spatial_algebra::JointType;

/// Body mass of the reference person (kg); segment masses are de Leva's fractions of it.
pub const BODY_MASS: f64 = 75.0;
/// Upper arm length SJC-EJC (m), de Leva 1996, male.
pub const L_UPPER_ARM: f64 = 0.2817;
/// Forearm length EJC-WJC (m), de Leva 1996, male.
pub const L_FOREARM: f64 = 0.2689;
/// Hand length WJC-MET3 (m), de Leva 1996, male.
pub const L_HAND: f64 = 0.0862;

/// Joint names (the Sarcos/SL abbreviations), base first.
pub const SARCOS_MASTER_ARM_JOINT_NAMES: [&str; 7] = ["SFE", "SAA", "HR", "EB", "WR", "WFE", "WAA"];

/// Name of the end-effector frame (at the third metacarpal head).
pub const SARCOS_MASTER_ARM_EE_NAME: &str = "hand";

/// A point-like part of a body: mass, COM height on the body's `z` axis, and radii of
/// gyration about its own COM along `x`, `y`, `z`.
#[derive(Clone, Copy)]
struct Part {
    m: f64,
    z: f64,
    r: [f64; 3],
}

/// A de Leva segment: mass fraction, length, COM fraction from the proximal joint, radii of
/// gyration (fractions of the length) about the sagittal (`x`), transverse (`y`) and
/// longitudinal (`z`) axes. Hangs down (`-z`) from `z0`.
const fn segment(mass_frac: f64, len: f64, com_frac: f64, r: [f64; 3], z0: f64) -> Part {
    Part {
        m: mass_frac * BODY_MASS,
        z: z0 - com_frac * len,
        r: [r[0] * len, r[1] * len, r[2] * len],
    }
}

/// An actuator of mass `m` at height `z`, isotropic radius of gyration `rg`.
const fn actuator(m: f64, z: f64, rg: f64) -> Part {
    Part { m, z, r: [rg, rg, rg] }
}

const NO_PART: Part = Part { m: 0.0, z: 0.0, r: [0.0; 3] };

const UPPER_ARM: Part = segment(0.0271, L_UPPER_ARM, 0.5772, [0.285, 0.269, 0.158], 0.0);
const FOREARM: Part = segment(0.0162, L_FOREARM, 0.4574, [0.276, 0.265, 0.121], 0.0);
const HAND: Part = segment(0.0061, L_HAND, 0.7900, [0.628, 0.513, 0.401], 0.0);

const fn deg(x: f64) -> f64 {
    x * (core::f64::consts::PI / 180.0)
}

/// Rotation by 180 degrees about `z`.
const RZ_PI: [[f64; 3]; 3] = [[-1.0, 0.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, 1.0]];
const EYE: [[f64; 3]; 3] = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];

/// Joint kinematics and limits: axis, placement translation and rotation, limits in degrees,
/// velocity limit, torque limit, viscous friction.
struct Kin {
    axis: [f64; 3],
    xyz: [f64; 3],
    rot: [[f64; 3]; 3],
    deg: [f64; 2],
    qd_max: f64,
    tau_max: f64,
    viscous: f64,
}

/// [`Kin`] from axis, placement, limits in degrees, velocity and torque limits, viscous
/// friction.
const fn kin(
    axis: [f64; 3],
    xyz: [f64; 3],
    rot: [[f64; 3]; 3],
    deg: [f64; 2],
    qd_max: f64,
    tau_max: f64,
    viscous: f64,
) -> Kin {
    Kin { axis, xyz, rot, deg, qd_max, tau_max, viscous }
}

/// Combines two parts into one rigid body (parallel-axis theorem along `z`).
const fn joint(index: usize, k: Kin, a: Part, b: Part) -> JointSpec {
    let m = a.m + b.m;
    let z = (a.m * a.z + b.m * b.z) / m;
    let (da, db) = (a.z - z, b.z - z);
    let ixx = a.m * (a.r[0] * a.r[0] + da * da) + b.m * (b.r[0] * b.r[0] + db * db);
    let iyy = a.m * (a.r[1] * a.r[1] + da * da) + b.m * (b.r[1] * b.r[1] + db * db);
    let izz = a.m * a.r[2] * a.r[2] + b.m * b.r[2] * b.r[2];
    JointSpec {
        kind: JointType::Revolute,
        axis: k.axis,
        parent: if index == 0 { None } else { Some(index - 1) },
        xyz: k.xyz,
        rot: k.rot,
        mass: m,
        com: [0.0, 0.0, z],
        inertia_com: [[ixx, 0.0, 0.0], [0.0, iyy, 0.0], [0.0, 0.0, izz]],
        q_min: deg(k.deg[0]),
        q_max: deg(k.deg[1]),
        qd_max: k.qd_max,
        tau_max: k.tau_max,
        viscous: k.viscous,
    }
}

const X: [f64; 3] = [1.0, 0.0, 0.0];
const Y: [f64; 3] = [0.0, 1.0, 0.0];
const Z: [f64; 3] = [0.0, 0.0, 1.0];
const O: [f64; 3] = [0.0, 0.0, 0.0];

/// The Sarcos-Master-Arm-like plant (see the module docs for every number's source).
pub const SARCOS_MASTER_ARM: ModelSpec<7> = ModelSpec {
    joints: [
        joint(
            0,
            kin(Y, O, RZ_PI, [-60.0, 180.0], 3.0, 150.0, 2.0),
            actuator(2.5, 0.0, 0.05),
            NO_PART,
        ),
        joint(
            1,
            kin(X, O, EYE, [-30.0, 180.0], 3.0, 150.0, 2.0),
            actuator(2.5, 0.0, 0.05),
            NO_PART,
        ),
        joint(
            2,
            kin(Z, O, EYE, [-90.0, 70.0], 4.0, 80.0, 1.5),
            UPPER_ARM,
            actuator(2.0, -L_UPPER_ARM, 0.04),
        ),
        joint(
            3,
            kin(Y, [0.0, 0.0, -L_UPPER_ARM], EYE, [0.0, 150.0], 4.0, 80.0, 1.5),
            actuator(1.5, -0.25 * L_FOREARM, 0.04),
            NO_PART,
        ),
        joint(
            4,
            kin(Z, O, EYE, [-80.0, 80.0], 6.0, 30.0, 0.5),
            FOREARM,
            actuator(1.0, -L_FOREARM, 0.03),
        ),
        joint(
            5,
            kin(X, [0.0, 0.0, -L_FOREARM], RZ_PI, [-70.0, 80.0], 6.0, 25.0, 0.5),
            actuator(1.0, 0.0, 0.03),
            NO_PART,
        ),
        joint(6, kin(Y, O, RZ_PI, [-40.0, 40.0], 6.0, 25.0, 0.5), HAND, NO_PART),
    ],
    gravity: [0.0, 0.0, -9.81],
    ee_parent: 6,
    ee_xyz: [0.0, 0.0, -L_HAND],
    ee_rot: RZ_PI,
};
