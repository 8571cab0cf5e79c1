//! The link receiver on arbitrary bytes: the COBS deframer and the three frame decoders.
//! No input may panic, every delimiter yields exactly one result, and a payload that
//! decodes as a frame must be exactly that frame's encoding (so nothing but a well-formed
//! frame with a matching CRC is ever acted on).
#![no_main]
use libfuzzer_sys::fuzz_target;
use taskspace_wire::{
    CommandFrame, Deframer, LinkStats, SensorFrame, SetpointFrame, MAX_PAYLOAD, MAX_WIRE,
};

const N: usize = 7;

fuzz_target!(|data: &[u8]| {
    let mut rx = Deframer::<MAX_WIRE>::new();
    let mut stats = [LinkStats::default(); 3];
    let mut delimiters = 0u32;
    let mut buf = [0u8; MAX_PAYLOAD];
    for &b in data {
        delimiters += u32::from(b == 0);
        let Some(r) = rx.push(b) else { continue };
        let Ok(p) = r else {
            stats[0].record(&r);
            continue;
        };
        let s = SensorFrame::<N>::decode(p);
        if let Ok(f) = s {
            let n = f.encode(&mut buf).unwrap_or(0);
            assert_eq!(&buf[..n], p);
        }
        stats[0].record(&s);
        let c = CommandFrame::<N>::decode(p);
        if let Ok(f) = c {
            let n = f.encode(&mut buf).unwrap_or(0);
            assert_eq!(&buf[..n], p);
        }
        stats[1].record(&c);
        let t = SetpointFrame::decode(p);
        if let Ok(f) = t {
            let n = f.encode(&mut buf).unwrap_or(0);
            assert_eq!(&buf[..n], p);
        }
        stats[2].record(&t);
        assert!(u32::from(s.is_ok()) + u32::from(c.is_ok()) + u32::from(t.is_ok()) <= 1);
    }
    let seen = stats[0].good + stats[0].empty + stats[0].rejected();
    assert_eq!(seen, delimiters);
});
