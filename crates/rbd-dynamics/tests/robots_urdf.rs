//! The built-in `const` models generated from URDFs (`robots/{panda,iiwa}.rs`) equal the URDF
//! loader's output bit for bit (that the files are what the generator writes today is a test
//! of `taskspace-codegen`).
#![cfg(feature = "std")]
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use rbd_dynamics::io::urdf;
use rbd_dynamics::robots::{
    IIWA, IIWA_EE_NAME, IIWA_JOINT_NAMES, PANDA, PANDA_EE_NAME, PANDA_JOINT_NAMES,
};
use rbd_dynamics::ModelSpec;
use std::path::PathBuf;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn bits(spec: &ModelSpec<7>) -> Vec<u64> {
    let mut v = Vec::new();
    for j in &spec.joints {
        let scalars = [j.mass, j.q_min, j.q_max, j.qd_max, j.tau_max, j.viscous];
        v.extend(j.axis.iter().chain(&j.xyz).chain(&j.com).chain(&scalars).map(|x| x.to_bits()));
        v.extend(j.rot.iter().chain(&j.inertia_com).flatten().map(|x| x.to_bits()));
    }
    v.extend(spec.gravity.iter().chain(&spec.ee_xyz).map(|x| x.to_bits()));
    v.extend(spec.ee_rot.iter().flatten().map(|x| x.to_bits()));
    v
}

#[test]
fn generated_constants_equal_the_urdf_loader_bit_for_bit() {
    let fixtures = root().join("tests/fixtures");
    let panda = urdf::load::<7>(fixtures.join("panda.urdf"), "panda_hand_tcp").unwrap();
    assert_eq!(PANDA, panda.spec);
    assert_eq!(bits(&PANDA), bits(&panda.spec));
    assert_eq!(PANDA_JOINT_NAMES.to_vec(), panda.joint_names);
    assert_eq!(PANDA_EE_NAME, panda.ee_name);
    let iiwa = urdf::load::<7>(fixtures.join("iiwa_pybullet.urdf"), "lbr_iiwa_link_7").unwrap();
    assert_eq!(IIWA, iiwa.spec);
    assert_eq!(bits(&IIWA), bits(&iiwa.spec));
    assert_eq!(IIWA_JOINT_NAMES.to_vec(), iiwa.joint_names);
    assert_eq!(IIWA_EE_NAME, iiwa.ee_name);
}
