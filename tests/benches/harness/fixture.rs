//! The Pinocchio fixture files of `tests/fixtures` (schema in its README), read with
//! `rbd_dynamics::io::json`, for benches that need the real arms and reference values.
use rbd_dynamics::io::json::{load_fixture, FixtureState};
use rbd_dynamics::ModelSpec;

/// Reads `tests/fixtures/<robot>_public.json`: the model and its reference states.
pub fn load(robot: &str) -> (ModelSpec<7>, Vec<FixtureState>) {
    let path = format!("{}/fixtures/{robot}_public.json", env!("CARGO_MANIFEST_DIR"));
    let fixture = load_fixture::<7>(&path).unwrap_or_else(|e| panic!("{path}: {e:?}"));
    (fixture.robot.spec, fixture.states)
}
