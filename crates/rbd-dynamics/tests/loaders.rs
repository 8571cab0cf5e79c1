//! The JSON and URDF loaders agree with each other and with Pinocchio's model of the two
//! fixture arms, JSON round-trips exactly, malformed input gives the specific error, and the
//! data conventions (quaternion order, linear-first spatial vectors, inertial parameter
//! order) are pinned.
#![cfg(feature = "std")]
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use rbd_dynamics::io::{json, urdf, Format, LoadError, RobotDescription};
use rbd_dynamics::params::params_from_inertia;
use rbd_dynamics::{Model, ModelSpec};
use spatial_algebra::{Inertia, JointType, Mat3, Vec3};
use std::path::PathBuf;

fn fixture(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../tests/fixtures").join(name)
}

fn text(name: &str) -> String {
    std::fs::read_to_string(fixture(name)).unwrap()
}

fn panda_json() -> RobotDescription<7> {
    json::load(fixture("panda_public.json")).unwrap()
}

fn panda_urdf() -> RobotDescription<7> {
    urdf::load(fixture("panda.urdf"), "panda_hand_tcp").unwrap()
}

fn iiwa_json() -> RobotDescription<7> {
    json::load(fixture("iiwa_public.json")).unwrap()
}

fn iiwa_urdf() -> RobotDescription<7> {
    urdf::load(fixture("iiwa_pybullet.urdf"), "lbr_iiwa_link_7").unwrap()
}

fn close(what: &str, a: &[f64], b: &[f64], tol: f64) {
    assert_eq!(a.len(), b.len(), "{what}");
    for (k, (x, y)) in a.iter().zip(b).enumerate() {
        assert!((x - y).abs() <= tol, "{what}[{k}]: {x} vs {y} (diff {:e})", (x - y).abs());
    }
}

fn flat(m: &[[f64; 3]; 3]) -> Vec<f64> {
    m.iter().flatten().copied().collect()
}

/// Spatial inertia about the joint origin as `[m, h, I]`: independent of how a loader split
/// it into COM and rotational inertia.
fn spatial(j: &rbd_dynamics::JointSpec) -> Vec<f64> {
    let i = Inertia::from_com(j.mass, Vec3::from(j.com), Mat3::from_fn(|r, c| j.inertia_com[r][c]));
    [vec![i.m], i.h.iter().copied().collect(), i.I.iter().copied().collect()].concat()
}

/// Everything but viscous friction (the JSON fixtures carry none) agrees to `tol`.
fn same_model(a: &ModelSpec<7>, b: &ModelSpec<7>, tol: f64) {
    for (i, (x, y)) in a.joints.iter().zip(&b.joints).enumerate() {
        assert_eq!(x.kind, y.kind, "joint {i} kind");
        assert_eq!(x.parent, y.parent, "joint {i} parent");
        close(&format!("joint {i} axis"), &x.axis, &y.axis, tol);
        close(&format!("joint {i} xyz"), &x.xyz, &y.xyz, tol);
        close(&format!("joint {i} rot"), &flat(&x.rot), &flat(&y.rot), tol);
        close(&format!("joint {i} inertia"), &spatial(x), &spatial(y), tol);
        let limits = |j: &rbd_dynamics::JointSpec| [j.q_min, j.q_max, j.qd_max, j.tau_max];
        close(&format!("joint {i} limits"), &limits(x), &limits(y), tol);
    }
    close("gravity", &a.gravity, &b.gravity, tol);
    assert_eq!(a.ee_parent, b.ee_parent);
    close("ee xyz", &a.ee_xyz, &b.ee_xyz, tol);
    close("ee rot", &flat(&a.ee_rot), &flat(&b.ee_rot), tol);
}

#[test]
fn panda_json_and_urdf_agree() {
    let (j, u) = (panda_json(), panda_urdf());
    same_model(&j.spec, &u.spec, 1e-12);
    assert_eq!(j.joint_names, u.joint_names);
    assert_eq!(j.ee_name, "panda_hand_tcp");
    assert_eq!(u.name, "panda");
    // Fingers (2 x 0.015 kg) and hand (0.73 kg) merged into link 7 (0.735522 kg).
    assert!((u.spec.joints[6].mass - 1.495522).abs() < 1e-12);
    assert!(j.spec.joints.iter().all(|js| js.viscous == 0.0));
    assert!(u.spec.joints.iter().all(|js| js.viscous == 0.003));
}

#[test]
fn iiwa_json_and_urdf_agree() {
    let (j, u) = (iiwa_json(), iiwa_urdf());
    same_model(&j.spec, &u.spec, 1e-12);
    assert_eq!(j.joint_names, u.joint_names);
    assert_eq!(u.joint_names[0], "lbr_iiwa_joint_1");
    assert!(u.spec.joints.iter().all(|js| js.viscous == 0.5));
    assert_eq!(u.spec.ee_xyz, [0.0; 3]);
}

#[test]
fn loaded_models_validate_in_f32_and_f64() {
    for d in [panda_json(), panda_urdf(), iiwa_json(), iiwa_urdf()] {
        Model::<f64, 7>::new(&d.spec).unwrap();
        Model::<f32, 7>::new(&d.spec).unwrap();
    }
}

#[test]
fn fixture_limits_are_read() {
    let p = panda_json().spec;
    assert_eq!([p.joints[3].q_min, p.joints[3].q_max], [-3.0718, -0.0698]);
    assert_eq!([p.joints[4].qd_max, p.joints[4].tau_max], [2.61, 12.0]);
}

fn bits(d: &RobotDescription<7>) -> Vec<u64> {
    let mut v = Vec::new();
    for j in &d.spec.joints {
        let scalars = [j.mass, j.q_min, j.q_max, j.qd_max, j.tau_max, j.viscous];
        v.extend(j.axis.iter().chain(&j.xyz).chain(&j.com).chain(&scalars).map(|x| x.to_bits()));
        v.extend(j.rot.iter().chain(&j.inertia_com).flatten().map(|x| x.to_bits()));
    }
    v.extend(d.spec.gravity.iter().chain(&d.spec.ee_xyz).map(|x| x.to_bits()));
    v.extend(d.spec.ee_rot.iter().flatten().map(|x| x.to_bits()));
    v
}

#[test]
fn json_write_read_round_trip_is_exact() {
    for d in [panda_json(), panda_urdf(), iiwa_json(), iiwa_urdf()] {
        let text = json::to_string(&d).unwrap();
        let back: RobotDescription<7> = json::parse(&text).unwrap();
        assert_eq!(back, d);
        assert_eq!(bits(&back), bits(&d), "bit-exact");
        assert_eq!(json::to_string(&back).unwrap(), text, "writing is deterministic");
    }
    let path = std::env::temp_dir().join(format!("rbd-loaders-{}.json", std::process::id()));
    json::save(&path, &panda_urdf()).unwrap();
    assert_eq!(json::load::<7>(&path).unwrap(), panda_urdf());
    std::fs::remove_file(&path).unwrap();
}

#[test]
fn fixture_states_are_read_with_checked_sizes() {
    let f = json::load_fixture::<7>(fixture("panda_public.json")).unwrap();
    assert_eq!(f.states.len(), 10);
    assert_eq!(f.states[0].M.len(), 7);
    assert_eq!(f.states[0].J_ee_lwa.len(), 6);
    assert_eq!(f.robot, panda_json());
    let bad =
        text("panda_public.json").replacen("\"ee_quat_wxyz\": [", "\"ee_quat_wxyz\": [0.0, ", 1);
    let e = json::parse_fixture::<7>(&bad).unwrap_err();
    assert!(matches!(e, LoadError::Parse { .. }), "{e}");
    assert!(e.to_string().contains("ee_quat_wxyz"), "{e}");
}

// ---- malformed input ----

fn urdf_err(text: &str, ee: &str) -> LoadError {
    urdf::parse::<7>(text, ee, &[]).unwrap_err()
}

#[test]
fn missing_file_and_missing_ee_frame() {
    let e = json::load::<7>(fixture("no_such_file.json")).unwrap_err();
    assert!(matches!(e, LoadError::NotFound { .. }), "{e}");
    assert!(e.to_string().contains("no_such_file.json"));
    let e = urdf_err(&text("panda.urdf"), "panda_tool");
    assert_eq!(e, LoadError::MissingFrame { name: "panda_tool".into() });
    assert!(e.to_string().contains("panda_tool"));
    let bad = text("panda_public.json").replace("\"parent_joint\": 6", "\"parent_joint\": 7");
    let e = json::parse::<7>(&bad).unwrap_err();
    assert!(matches!(e, LoadError::BadEndEffector { parent: 7, .. }), "{e}");
}

#[test]
fn negative_and_zero_mass() {
    let bad = text("iiwa_pybullet.urdf").replacen("<mass value=\"4\"/>", "<mass value=\"-4\"/>", 1);
    let e = urdf_err(&bad, "lbr_iiwa_link_7");
    assert_eq!(e, LoadError::BadMass { body: "lbr_iiwa_link_1".into(), mass: -4.0 });
    let bad = text("iiwa_pybullet.urdf").replace("<mass value=\"0.3\"/>", "<mass value=\"0\"/>");
    let e = urdf_err(&bad, "lbr_iiwa_link_7");
    assert!(e == LoadError::BadMass { body: "lbr_iiwa_joint_7".into(), mass: 0.0 }, "{e}");
    let bad = text("panda_public.json").replacen("\"mass\": 4.970684", "\"mass\": -4.970684", 1);
    let e = json::parse::<7>(&bad).unwrap_err();
    assert!(matches!(&e, LoadError::BadMass { body, .. } if body == "panda_joint1"), "{e}");
}

#[test]
fn bad_inertias() {
    // The fixture's first inertia_about_com row is [0.70337, -0.000139, 0.006772].
    let bad = text("panda_public.json").replacen("-0.000139", "-0.5", 1);
    let e = json::parse::<7>(&bad).unwrap_err();
    assert_eq!(e, LoadError::NonPhysicalInertia { body: "panda_joint1".into() });
    // Joint 3's ixx above iyy + izz: the model's check refuses joint index 2, the loader
    // names it.
    let bad = text("panda_public.json").replacen("0.037242", "0.9", 1);
    let e = json::parse::<7>(&bad).unwrap_err();
    assert_eq!(e, LoadError::NonPhysicalInertia { body: "panda_joint3".into() });
    assert!(e.to_string().starts_with("body `panda_joint3`: inertia not physically consistent"));
    // izz > ixx + iyy violates the triangle inequality.
    let bad = text("iiwa_pybullet.urdf").replacen("izz=\"0.02\"", "izz=\"0.5\"", 1);
    let e = urdf_err(&bad, "lbr_iiwa_link_7");
    assert_eq!(e, LoadError::NonPhysicalInertia { body: "lbr_iiwa_link_1".into() });
}

#[test]
fn bad_rotation() {
    let t = text("panda_public.json");
    let at = t.find("\"rotation\": [").unwrap();
    let one = at + t[at..].find("1.0").unwrap();
    let bad = format!("{}2.0{}", &t[..one], &t[one + 3..]);
    let e = json::parse::<7>(&bad).unwrap_err();
    assert_eq!(e, LoadError::BadRotation { frame: "panda_joint1".into() });
}

#[test]
fn unknown_and_unsupported_joint_types() {
    let bad = text("iiwa_pybullet.urdf").replacen(
        "name=\"lbr_iiwa_joint_3\" type=\"revolute\"",
        "name=\"lbr_iiwa_joint_3\" type=\"screw\"",
        1,
    );
    let e = urdf_err(&bad, "lbr_iiwa_link_7");
    assert_eq!(e, LoadError::JointType { joint: "lbr_iiwa_joint_3".into(), kind: "screw".into() });
    let bad = text("iiwa_pybullet.urdf").replacen("type=\"revolute\"", "type=\"floating\"", 1);
    let e = urdf_err(&bad, "lbr_iiwa_link_7");
    assert_eq!(
        e,
        LoadError::JointType { joint: "lbr_iiwa_joint_1".into(), kind: "floating".into() }
    );
    let bad =
        text("panda_public.json").replacen("\"type\": \"revolute\"", "\"type\": \"spherical\"", 1);
    let e = json::parse::<7>(&bad).unwrap_err();
    assert_eq!(e, LoadError::JointType { joint: "panda_joint1".into(), kind: "spherical".into() });
}

#[test]
fn nan_and_infinite_numbers() {
    let bad = text("panda_public.json").replacen("0.333", "NaN", 1);
    let e = json::parse::<7>(&bad).unwrap_err();
    assert!(matches!(e, LoadError::NonFinite { .. }), "{e}");
    let bad = text("panda_public.json").replacen("0.333", "1e999", 1);
    assert!(matches!(json::parse::<7>(&bad).unwrap_err(), LoadError::NonFinite { .. }));
    let bad = text("iiwa_pybullet.urdf").replacen("xyz=\"0 0 0.2025\"", "xyz=\"0 nan 0.2025\"", 1);
    let e = urdf_err(&bad, "lbr_iiwa_link_7");
    assert_eq!(e, LoadError::NonFinite { location: "joint `lbr_iiwa_joint_2`".into() });
    let bad =
        text("iiwa_pybullet.urdf").replacen("<mass value=\"4\"/>", "<mass value=\"NaN\"/>", 1);
    assert!(matches!(urdf_err(&bad, "lbr_iiwa_link_7"), LoadError::NonFinite { .. }));
}

#[test]
fn truncated_files() {
    let t = text("panda_public.json");
    let e = json::parse::<7>(&t[..t.len() / 2]).unwrap_err();
    assert!(
        matches!(e, LoadError::Truncated { format: Format::Json, line, .. } if line > 1),
        "{e}"
    );
    let t = text("panda.urdf");
    let e = urdf_err(&t[..t.len() / 2], "panda_hand_tcp");
    assert!(matches!(e, LoadError::Truncated { format: Format::Urdf, .. }), "{e}");
    let e = urdf_err("<robot name=\"x\"><link name=\"a\"></robot>", "a");
    assert!(matches!(e, LoadError::Parse { format: Format::Urdf, .. }), "{e}");
}

#[test]
fn dof_mismatch() {
    let e = json::load::<6>(fixture("panda_public.json")).unwrap_err();
    assert_eq!(e, LoadError::DofMismatch { expected: 6, found: 7 });
    let e = urdf::load::<7>(fixture("iiwa_pybullet.urdf"), "lbr_iiwa_link_5").unwrap_err();
    assert_eq!(e, LoadError::DofMismatch { expected: 7, found: 5 });
    assert!(e.to_string().contains("5 moving joints"));
    let five = urdf::load::<5>(fixture("iiwa_pybullet.urdf"), "lbr_iiwa_link_5").unwrap();
    assert_eq!(five.joint_names.last().unwrap(), "lbr_iiwa_joint_5");
}

#[test]
fn locked_joints() {
    let t = text("panda.urdf");
    let e = urdf::parse::<7>(&t, "panda_hand_tcp", &[("panda_joint3", 0.1)]).unwrap_err();
    assert!(matches!(e, LoadError::BadLockedJoint { .. }), "{e}");
    let e = urdf::parse::<7>(&t, "panda_hand_tcp", &[("nope", 0.1)]).unwrap_err();
    assert!(matches!(e, LoadError::BadLockedJoint { .. }), "{e}");
    // Opening both fingers by 0.04 m (along the hand's +y and -y) keeps the mass and the
    // first moment; the rotational inertia about the body origin grows by
    // 2 m d^2 (1 - u u^T), u the hand's y axis (perpendicular to z).
    let base = panda_urdf().spec.joints[6];
    let locked = [("panda_finger_joint1", 0.04), ("panda_finger_joint2", 0.04)];
    let open = urdf::parse::<7>(&t, "panda_hand_tcp", &locked).unwrap().spec.joints[6];
    assert_eq!(open.mass, base.mass);
    let (a, b) = (spatial(&base), spatial(&open));
    close("first moment", &a[1..4], &b[1..4], 1e-15);
    let d2m = 2.0 * 0.015 * 0.04 * 0.04;
    assert!((b[12] - a[12] - d2m).abs() < 1e-15, "I_zz");
    assert!(((b[4] + b[8] + b[12]) - (a[4] + a[8] + a[12]) - 2.0 * d2m).abs() < 1e-15, "trace");
}

#[test]
fn urdf_inertial_origin_rotation_and_axis_normalisation() {
    // One revolute joint about (0, 0, 2) -> (0, 0, 1); the link's inertial frame is turned
    // by 90 degrees about z, so its ixx and iyy swap in the link frame.
    let robot = r#"<robot name="one">
      <link name="base"/>
      <link name="arm"><inertial><origin xyz="0.1 0.2 0.3" rpy="0 0 1.5707963267948966"/>
        <mass value="2"/>
        <inertia ixx="0.01" ixy="0" ixz="0" iyy="0.02" iyz="0" izz="0.025"/></inertial></link>
      <joint name="j" type="continuous"><parent link="base"/><child link="arm"/>
        <origin xyz="1 2 3" rpy="0 0 0"/><axis xyz="0 0 2"/><dynamics damping="0.7"/></joint>
    </robot>"#;
    let d = urdf::parse::<1>(robot, "arm", &[]).unwrap();
    let j = &d.spec.joints[0];
    assert_eq!(j.axis, [0.0, 0.0, 1.0]);
    assert_eq!(j.xyz, [1.0, 2.0, 3.0]);
    assert_eq!(j.com, [0.1, 0.2, 0.3]);
    close(
        "rotated inertia",
        &flat(&j.inertia_com),
        &[0.02, 0.0, 0.0, 0.0, 0.01, 0.0, 0.0, 0.0, 0.025],
        1e-15,
    );
    assert_eq!([j.q_min, j.q_max], [-rbd_dynamics::io::UNLIMITED, rbd_dynamics::io::UNLIMITED]);
    assert_eq!(
        [j.qd_max, j.tau_max, j.viscous],
        [rbd_dynamics::io::UNLIMITED, rbd_dynamics::io::UNLIMITED, 0.7]
    );
    assert_eq!(j.kind, JointType::Revolute);
}

#[test]
fn urdf_rpy_is_z_y_x() {
    let r = rbd_dynamics::io::rpy_to_rot([0.3, -0.2, 1.1]);
    let rx =
        Mat3::new(1.0, 0.0, 0.0, 0.0, 0.3f64.cos(), -0.3f64.sin(), 0.0, 0.3f64.sin(), 0.3f64.cos());
    let (s, c) = (-0.2f64).sin_cos();
    let ry = Mat3::new(c, 0.0, s, 0.0, 1.0, 0.0, -s, 0.0, c);
    let (s, c) = 1.1f64.sin_cos();
    let rz = Mat3::new(c, -s, 0.0, s, c, 0.0, 0.0, 0.0, 1.0);
    let want = rz * ry * rx;
    close("rpy", &flat(&r), &(0..9).map(|k| want[(k / 3, k % 3)]).collect::<Vec<_>>(), 1e-15);
}

// ---- conventions of the fixture data ----

#[test]
fn fixture_quaternions_are_w_first() {
    for name in ["panda_public.json", "iiwa_public.json"] {
        for s in json::parse_states(&text(name)).unwrap() {
            let (r, q) = (&s.ee_rotation, &s.ee_quat_wxyz);
            let w = 0.5 * (1.0 + r[0][0] + r[1][1] + r[2][2]).sqrt();
            assert!(q[0] >= 0.0 && (q[0] - w).abs() < 1e-9, "{name}: w first, non-negative");
            let v = [
                (r[2][1] - r[1][2]) / (4.0 * w),
                (r[0][2] - r[2][0]) / (4.0 * w),
                (r[1][0] - r[0][1]) / (4.0 * w),
            ];
            close("xyz", &q[1..], &v, 1e-9);
        }
    }
}

#[test]
fn fixture_spatial_vectors_are_linear_first() {
    // Joint 1 of both arms turns about the world z axis through the origin, so its Jacobian
    // column is [z x p_ee; z] = [-p_y, p_x, 0; 0, 0, 1] in [linear; angular] order.
    for name in ["panda_public.json", "iiwa_public.json"] {
        for s in json::parse_states(&text(name)).unwrap() {
            let p = &s.ee_translation;
            let col: Vec<f64> = s.J_ee_lwa.iter().map(|row| row[0]).collect();
            close(name, &col, &[-p[1], p[0], 0.0, 0.0, 0.0, 1.0], 1e-12);
            let jv: Vec<f64> = s
                .J_ee_lwa
                .iter()
                .map(|row| row.iter().zip(&s.v).map(|(a, b)| a * b).sum())
                .collect();
            close("J v", &jv, &s.ee_vel_lwa, 1e-12);
        }
    }
}

#[test]
fn inertial_parameter_order() {
    // SPEC eq. 44: [m, m c, I_xx, I_xy, I_xz, I_yy, I_yz, I_zz, d], I about the joint
    // origin, I_xy the matrix entry. URDF's ixy is the matrix entry too.
    let m = Model::<f64, 7>::new(&panda_urdf().spec).unwrap();
    let theta = params_from_inertia(&m.inertias()[0], 0.003);
    let (mass, c) = (4.970684, [0.003875, 0.002081, -0.04762]);
    let want = [
        mass,
        mass * c[0],
        mass * c[1],
        mass * c[2],
        0.70337 + mass * (c[1] * c[1] + c[2] * c[2]),
        -0.000139 - mass * c[0] * c[1],
        0.006772 - mass * c[0] * c[2],
        0.70661 + mass * (c[0] * c[0] + c[2] * c[2]),
        0.019169 - mass * c[1] * c[2],
        0.009117 + mass * (c[0] * c[0] + c[1] * c[1]),
        0.003,
    ];
    close("theta", &theta, &want, 1e-12);
}
