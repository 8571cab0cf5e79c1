//! The JSON model loader on arbitrary text. It must return `Ok` or an error, never panic;
//! an `Ok` description must build a [`Model`] (the loader's documented guarantee) and
//! survive a write and re-read unchanged.
#![no_main]
use libfuzzer_sys::fuzz_target;
use rbd_dynamics::io::json;
use rbd_dynamics::Model;

fn fixed<const N: usize>(text: &str) {
    if let Ok(desc) = json::parse::<N>(text) {
        assert!(Model::<f64, N>::new(&desc.spec).is_ok(), "loaded but refused by Model::new");
        assert!(Model::<f32, N>::new(&desc.spec).is_ok(), "loaded but refused in f32");
    }
}

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else { return };
    let _ = json::parse_states(text);
    let Ok(desc) = json::parse_dyn(text) else { return };
    let written = json::to_string_dyn(&desc).expect("a loaded description can be written");
    let again = json::parse_dyn(&written).expect("a written description loads again");
    assert_eq!(again, desc, "write and re-read changed the description");
    match desc.joints.len() {
        1 => fixed::<1>(text),
        2 => fixed::<2>(text),
        3 => fixed::<3>(text),
        6 => fixed::<6>(text),
        7 => fixed::<7>(text),
        _ => {}
    }
});
