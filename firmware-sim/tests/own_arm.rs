//! The pieces for an arm of one's own (`taskspace_sim::arm`) on the Panda, the iiwa and the
//! 6-DOF test arm: loading (6 or 7 DOF only), the automatic start posture (inside the limits,
//! manipulable, every task of SPEC sec. 7 reachable from it), the reach check refusing a
//! pattern that leaves the workspace or the limits, and `--start` parsing.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use nalgebra::SVector;
use rbd_dynamics::io::DynDescription;
use rbd_dynamics::Model;
use std::path::PathBuf;
use taskspace_sim::arm::{file, place, reach, setup, start};
use taskspace_sim::emulator::config::SimConfig;
use taskspace_sim::runner::tasks;
use taskspace_sim::runner::trajectory::Pattern;

fn fixture(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../tests/fixtures").join(name)
}

fn arms() -> Vec<(DynDescription, &'static str)> {
    vec![
        (file::load_robot(&fixture("panda.urdf"), Some("panda_hand_tcp")).unwrap(), "panda"),
        (file::load_robot(&fixture("iiwa_public.json"), None).unwrap(), "iiwa"),
        (file::load_robot(&fixture("testarm6.urdf"), Some("tool")).unwrap(), "testarm6"),
    ]
}

/// The eight tasks' patterns at the built-in sizes scaled by `scale`, and whether each
/// holds the orientation.
fn patterns(scale: f64) -> Vec<(u8, Pattern, bool)> {
    let cfg = SimConfig::builtin();
    tasks::ALL
        .iter()
        .map(|&n| {
            let t = tasks::task(n, &cfg).unwrap();
            (n, place::scaled(t.pattern, scale), t.orientation)
        })
        .collect()
}

fn every_task_fits<const N: usize>(
    model: &Model<f64, N>,
    names: &[String],
    q: &SVector<f64, N>,
) -> bool {
    let scale = place::size_scale(place::reach(model));
    let plane = place::plane(model, q);
    patterns(scale).iter().all(|(_, p, o)| reach::check(model, q, &plane, p, *o, names).is_ok())
}

fn automatic_start<const N: usize>(desc: &DynDescription, label: &str) {
    let robot = desc.to_fixed::<N>().unwrap();
    let model = Model::<f64, N>::new(&robot.spec).unwrap();
    let names = &robot.joint_names;
    let q0 = start::automatic(&model, |q| every_task_fits(&model, names, q)).unwrap();
    for i in 0..N {
        let (lo, hi) = place::range(&model, i);
        let m = start::MARGIN * (hi - lo);
        assert!(q0[i] >= lo + m - 1e-12 && q0[i] <= hi - m + 1e-12, "{label} joint {i}");
    }
    let w = start::manipulability(&model, &q0);
    let reach = place::reach(&model);
    println!(
        "{label}: reach {reach:.3} m, start {:?} deg, manipulability {w:.4}",
        q0.iter().map(|x| (x.to_degrees() * 10.0).round() / 10.0).collect::<Vec<_>>()
    );
    assert!(w > 1e-3, "{label}: manipulability {w}");
    assert!(every_task_fits(&model, names, &q0));
}

#[test]
fn loads_6_and_7_dof_arms_only() {
    let dofs: Vec<usize> = arms().iter().map(|(d, _)| d.joints.len()).collect();
    assert_eq!(dofs, [7, 7, 6]);
    // Five joints: the Panda's chain to its fifth link.
    let e = file::load_robot(&fixture("panda.urdf"), Some("panda_link5")).unwrap_err();
    assert!(e.contains("5 moving joints") && e.contains("6 or 7"), "{e}");
    let e = file::load_robot(&fixture("panda.urdf"), None).unwrap_err();
    assert!(e.contains("--ee"), "{e}");
    let text = std::fs::read_to_string(fixture("testarm6.urdf")).unwrap();
    let dir = std::env::temp_dir().join(format!("own-arm-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let helical = dir.join("helical.urdf");
    std::fs::write(&helical, text.replacen("type=\"revolute\"", "type=\"planar\"", 1)).unwrap();
    let e = file::load_robot(&helical, Some("tool")).unwrap_err();
    assert!(e.contains("joint_1") && e.contains("planar"), "{e}");
}

#[test]
fn automatic_start_postures() {
    for (desc, label) in arms() {
        match desc.joints.len() {
            6 => automatic_start::<6>(&desc, label),
            _ => automatic_start::<7>(&desc, label),
        }
    }
}

#[test]
fn out_of_reach_is_refused_with_where() {
    let (desc, _) = arms().remove(2);
    let robot = desc.to_fixed::<6>().unwrap();
    let model = Model::<f64, 6>::new(&robot.spec).unwrap();
    let q0 = SVector::<f64, 6>::from_column_slice(&[0.0, 0.6, 1.2, 0.0, 0.8, 0.0]);
    let plane = place::plane(&model, &q0);
    // A figure 8 of 3 m cannot be reached by a 1 m arm.
    let big = place::scaled(patterns(1.0)[0].1, 3.0 / 0.225);
    let e = reach::check(&model, &q0, &plane, &big, false, &robot.joint_names).unwrap_err();
    // The first failing sample is where the path crosses the workspace's boundary.
    assert!(e.residual_m > reach::TOL_P, "{e}");
    let shoulder = place::shoulder(&model, &q0);
    assert!((e.point - shoulder).norm() > 0.95 * place::reach(&model), "{e}");
    let text = e.to_string();
    assert!(text.contains("pattern time") && text.contains(" m: "), "{text}");
    // The normal size fits.
    let fig = patterns(1.0)[0].1;
    reach::check(&model, &q0, &plane, &fig, false, &robot.joint_names).unwrap();
    // Joint 1 confined to +-1 deg around the start: the figure 8 with the orientation held
    // needs it to turn.
    let mut tight = robot.spec;
    tight.joints[0].q_min = q0[0] - 0.0175;
    tight.joints[0].q_max = q0[0] + 0.0175;
    let tight = Model::<f64, 6>::new(&tight).unwrap();
    let e = reach::check(&tight, &q0, &plane, &fig, true, &robot.joint_names).unwrap_err();
    let (joint, _) = e.limit.clone().unwrap();
    assert_eq!(joint, "joint_1", "{e}");
    assert!(e.to_string().contains("joint `joint_1` stops at its"), "{e}");
    // --start parsing.
    let names = &robot.joint_names;
    let q = start::parse_deg::<6>("0, 30, 60, 0, 45, 0", &model, names).unwrap();
    assert!((q[1] - 30f64.to_radians()).abs() < 1e-15);
    let e = start::parse_deg::<6>("0,30,60,0,45", &model, names).unwrap_err();
    assert!(e.contains("5 angles") && e.contains("6 joints"), "{e}");
    let e = start::parse_deg::<6>("0,30,200,0,45,0", &model, names).unwrap_err();
    assert!(e.contains("joint 3 (`joint_3`) at 200 deg is outside its limits"), "{e}");
    assert!(start::parse_deg::<6>("0,x,0,0,0,0", &model, names).unwrap_err().contains("`x`"));
}

#[test]
fn setup_refuses_a_task_out_of_reach_and_builds_the_electric_arm() {
    let (desc, _) = arms().remove(2);
    let robot = desc.to_fixed::<6>().unwrap();
    let shapes: Vec<(u8, String, Pattern, bool)> = {
        let cfg = SimConfig::builtin();
        tasks::ALL
            .iter()
            .map(|&n| {
                let t = tasks::task(n, &cfg).unwrap();
                (n, t.name.to_string(), t.pattern, t.orientation)
            })
            .collect()
    };
    let all: Vec<setup::TaskShape<'_>> =
        shapes.iter().map(|(n, s, p, o)| (*n, s.as_str(), *p, *o)).collect();
    // Straight up: the figure 8 rises above the stretched arm.
    let e =
        setup::build(robot.clone(), Some("0,0,0,0,0,0"), setup::Drives::Reduced, &all[..1], &all)
            .unwrap_err();
    assert!(
        e.starts_with("task 1 (figure 8, slow) leaves what `testarm6` can reach at pattern time"),
        "{e}"
    );
    let arm = setup::build(robot, None, setup::Drives::Electric, &all, &all).unwrap();
    assert!(!arm.start_given);
    let act = arm.electric_actuators().unwrap();
    assert!(act.iter().all(|a| (20.0..=100.0).contains(&a.bandwidth_hz)));
    assert_eq!(act[2].tau_max, 35.0);
    assert!(setup::Drives::parse("pneumatic").unwrap_err().contains("hydraulic or electric"));
}
