//! The built-in arm's test vector: meaningful (the arm moves, controllers differ, generated
//! and generic dynamics agree) and the committed `firmware/src/frames.rs` up to date.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]
use super::args::target;
use super::host::generic_host;
use super::record::record;
use super::source::{builtin, sarcos_host};
use super::text::generate;
use super::FRAMES;
use rbd_dynamics::Model;
use taskspace_control::ControllerKind;

#[test]
fn frames_are_current_and_meaningful() {
    let src = builtin().unwrap();
    let rec = record(&src).unwrap();
    assert_eq!((rec.q.len(), rec.desired.len()), (FRAMES, FRAMES));
    // The arm moves over the frames, and two controllers give different torques.
    let (first, last) = (rec.q[0], rec.q[FRAMES - 1]);
    assert!((0..7).any(|i| first[i] != last[i]));
    let model = Model::<f32, 7>::new(&src.spec).unwrap();
    let t4 = generic_host(&rec, &model, ControllerKind::C4, 6).unwrap();
    let t5 = generic_host(&rec, &model, ControllerKind::C5, 6).unwrap();
    assert_ne!(t4, t5);
    // Every controller through the generated code agrees with the generic algorithms to
    // `f32` rounding (a law reading what the generated code leaves unset would not), which
    // controllers 1 and 2 amplify by differentiating `qd_r` over one tick (1 / dt = 500):
    // up to 1.5e-4 there, under 1e-4 elsewhere.
    for kind in ControllerKind::ALL {
        for m in [3, 6] {
            let g = sarcos_host(&rec, &model, kind, m).unwrap();
            let t = generic_host(&rec, &model, kind, m).unwrap();
            for (a, b) in g.iter().flatten().zip(t.iter().flatten()) {
                assert!((a - b).abs() <= 5e-4 * (1.0 + b.abs()), "{kind:?} m = {m}: {a} vs {b}");
            }
        }
    }
    let text = generate(&src, &rec).unwrap();
    let committed = std::fs::read_to_string(target()).unwrap();
    assert!(
        text == committed,
        "firmware/src/frames.rs is stale: run `cargo run -p taskspace-codegen --bin gen-firmware-frames`"
    );
}
