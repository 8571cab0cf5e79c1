//! The cache of identified models in `OUT/identified/`, keyed by what determines them.
//!
//! An identification is a function of the emulator configuration, the arm, the protocol
//! (seed, trajectories, filter, estimator settings) and the code that runs it. Its key is
//! the 64-bit FNV-1a hash (Fowler, Noll, Vo) of the crate's name and version, the
//! configuration and the protocol as printed by `Debug` (floats in their shortest
//! round-trip form, so different values print differently) and the arm's description in
//! the JSON model format; written in the model's name (`... identified: virtual, seed 1,
//! key 0123456789abcdef`), the key tells whether a file is the identification an experiment
//! asks for. A file with another key (other settings, another arm, another version) is not
//! used; the experiments then identify again and replace it.
use super::files::{self, Loaded};
use super::outcome::Estimator;
use super::protocol::Protocol;
use crate::emulator::arm::Arm;
use crate::emulator::config::SimConfig;
use rbd_dynamics::io::json as model_json;
use std::path::Path;

/// FNV-1a, 64 bits.
fn fnv1a(bytes: &[u8]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &b in bytes {
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

/// The key of the identification of `protocol` on `arm` emulated with `cfg` (16 hex digits).
pub fn key<const N: usize>(cfg: &SimConfig<N>, arm: &Arm<N>, protocol: &Protocol) -> String {
    let arm_text = model_json::to_string(&arm.desc).unwrap_or_else(|_| format!("{:?}", arm.desc));
    let text = format!(
        "{} {}\n{cfg:?}\n{protocol:?}\n{arm_text}",
        env!("CARGO_PKG_NAME"),
        env!("CARGO_PKG_VERSION")
    );
    format!("{:016x}", fnv1a(text.as_bytes()))
}

/// The name of the model file of `e` (the arm's name, the estimator, the seed, the key).
pub fn model_name<const N: usize>(arm: &Arm<N>, e: Estimator, seed: u64, key: &str) -> String {
    format!("{} identified: {}, seed {seed}, key {key}", arm.desc.name, e.name())
}

/// The model file of `e` in `out` if it exists and carries `key`.
pub fn cached<const N: usize>(out: &Path, e: Estimator, key: &str) -> Option<Loaded<N>> {
    let loaded = files::load(&e.path(out)).ok()?;
    loaded.desc.name.ends_with(&format!(", key {key}")).then_some(loaded)
}

#[cfg(test)]
mod tests {
    use super::fnv1a;

    #[test]
    fn fnv1a_matches_the_published_test_vectors() {
        // From the FNV reference test suite (Noll, "FNV hash", isthe.com/chongo/tech/comp/fnv).
        assert_eq!(fnv1a(b""), 0xcbf2_9ce4_8422_2325);
        assert_eq!(fnv1a(b"a"), 0xaf63_dc4c_8601_ec8c);
        assert_eq!(fnv1a(b"foobar"), 0x8594_4171_f739_67e8);
    }
}
