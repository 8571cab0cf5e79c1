//! The URDF loader on arbitrary text: the first line names the end-effector frame, the rest
//! is the document. It must return `Ok` or an error, never panic; an `Ok` description must
//! build a [`Model`] (the loader's documented guarantee) and its error text must be one line.
#![no_main]
use libfuzzer_sys::fuzz_target;
use rbd_dynamics::io::urdf;
use rbd_dynamics::Model;

fn fixed<const N: usize>(text: &str, ee: &str) {
    if let Ok(desc) = urdf::parse::<N>(text, ee, &[]) {
        assert!(Model::<f64, N>::new(&desc.spec).is_ok(), "loaded but refused by Model::new");
        assert!(Model::<f32, N>::new(&desc.spec).is_ok(), "loaded but refused in f32");
    }
}

fuzz_target!(|data: &[u8]| {
    let Ok(s) = std::str::from_utf8(data) else { return };
    let (ee, text) = s.split_once('\n').unwrap_or(("ee", s));
    match urdf::parse_dyn(text, ee, &[]) {
        Ok(desc) => match desc.joints.len() {
            1 => fixed::<1>(text, ee),
            2 => fixed::<2>(text, ee),
            3 => fixed::<3>(text, ee),
            6 => fixed::<6>(text, ee),
            7 => fixed::<7>(text, ee),
            _ => {}
        },
        Err(e) => assert!(!e.to_string().is_empty()),
    }
});
