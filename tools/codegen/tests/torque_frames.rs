//! The torque-loop image's test vector (`firmware/src/torque_frames.rs`) is what
//! `gen-torque-frames` writes today, and it exercises the loops: every current finite and
//! nonzero, none saturated.
#![allow(clippy::unwrap_used)]

use taskspace_codegen::torque::{generate, host, record, PATH};

#[test]
fn the_committed_vector_is_current() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    let committed = std::fs::read_to_string(root.join(PATH)).unwrap();
    assert!(
        generate().unwrap() == committed,
        "{PATH} is stale: cargo run -p taskspace-codegen --bin gen-torque-frames"
    );
}

#[test]
fn the_recorded_ticks_drive_the_valves_within_their_range() {
    let rec = record().unwrap();
    let (currents, statuses) = host(&rec).unwrap();
    for (tick, (c, s)) in currents.iter().zip(&statuses).enumerate() {
        for (j, (i, st)) in c.iter().zip(s).enumerate() {
            let rated = rec.0[j].rated_current;
            assert!(
                i.is_finite() && i.abs() > 0.0 && i.abs() < rated,
                "tick {tick} joint {j}: {i}"
            );
            assert_eq!(*st, 0, "tick {tick} joint {j}: status {st}");
        }
    }
}
