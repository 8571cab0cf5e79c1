//! Round trips of every frame through payload and wire bytes (property tests), rejection of
//! every single and double bit flip on the wire, and resynchronisation after garbage.
#![allow(clippy::unwrap_used)]
use proptest::prelude::*;
use taskspace_wire::frames::{KIND_COMMAND, KIND_SENSOR};
use taskspace_wire::*;

const N: usize = 7;

fn wire(payload: &[u8]) -> Vec<u8> {
    let mut out = [0u8; MAX_WIRE];
    let n = encode_frame(payload, &mut out).unwrap();
    out[..n].to_vec()
}

fn sensor_wire(f: &SensorFrame<N>) -> Vec<u8> {
    let mut p = [0u8; MAX_PAYLOAD];
    let n = f.encode(&mut p).unwrap();
    assert_eq!(n, SensorFrame::<N>::LEN);
    wire(&p[..n])
}

/// Every payload the deframer yields for `bytes`.
fn receive(bytes: &[u8]) -> Vec<Result<Vec<u8>, FrameError>> {
    let mut d = Deframer::<{ MAX_WIRE }>::new();
    bytes.iter().filter_map(|b| d.push(*b).map(|r| r.map(<[u8]>::to_vec))).collect()
}

fn f32s<const K: usize>() -> impl Strategy<Value = [f32; K]> {
    proptest::array::uniform::<_, K>(any::<f32>().prop_filter("NaN", |x| !x.is_nan()))
}

fn sensor() -> impl Strategy<Value = SensorFrame<N>> {
    (any::<u32>(), proptest::array::uniform7(any::<i32>()), f32s::<N>(), f32s::<N>(), any::<u16>())
        .prop_map(|(sequence, counts, tau, tau_applied, status)| SensorFrame {
            sequence,
            counts,
            tau,
            tau_applied,
            status,
        })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(512))]

    #[test]
    fn sensor_frames_round_trip(f in sensor()) {
        let got = receive(&sensor_wire(&f));
        prop_assert_eq!(got.len(), 1);
        let payload = got[0].clone().unwrap();
        prop_assert_eq!(SensorFrame::<N>::decode(&payload), Ok(f));
    }

    #[test]
    fn command_frames_round_trip(
        sequence in any::<u32>(), ack in any::<u32>(), tau in f32s::<N>(),
        bits in any::<u8>(), state in any::<u8>(), flags in any::<u32>(),
    ) {
        let f = CommandFrame::<N> { sequence, ack, tau, bits, state, flags };
        let mut p = [0u8; MAX_PAYLOAD];
        let n = f.encode(&mut p).unwrap();
        prop_assert_eq!(n, CommandFrame::<N>::LEN);
        let got = receive(&wire(&p[..n]));
        prop_assert_eq!(CommandFrame::<N>::decode(got[0].as_ref().unwrap()), Ok(f));
        // Decoded as the other kinds it fails (length differs).
        prop_assert!(SensorFrame::<N>::decode(got[0].as_ref().unwrap()).is_err());
    }

    #[test]
    fn setpoint_frames_round_trip(
        sequence in any::<u32>(), mode in any::<u8>(), p in f32s::<3>(), quat in f32s::<4>(),
        v in f32s::<3>(), w in f32s::<3>(), a in f32s::<3>(), wd in f32s::<3>(),
    ) {
        let f = SetpointFrame { sequence, mode, p, quat, p_dot: v, w, p_ddot: a, w_dot: wd };
        let mut buf = [0u8; MAX_PAYLOAD];
        let n = f.encode(&mut buf).unwrap();
        prop_assert_eq!(n, SetpointFrame::LEN);
        let got = receive(&wire(&buf[..n]));
        prop_assert_eq!(SetpointFrame::decode(got[0].as_ref().unwrap()), Ok(f));
    }

    /// Garbage in front of a frame costs at most one error; the frame after it decodes.
    #[test]
    fn resynchronises_after_garbage(garbage in proptest::collection::vec(any::<u8>(), 0..400), f in sensor()) {
        let mut bytes = garbage.clone();
        bytes.push(0);
        bytes.extend(sensor_wire(&f));
        let got = receive(&bytes);
        let last = got.last().unwrap().clone().unwrap();
        prop_assert_eq!(SensorFrame::<N>::decode(&last), Ok(f));
        prop_assert!(got.len() <= 2 + garbage.iter().filter(|b| **b == 0).count());
    }

    /// Any bytes at all: no panic, and nothing decodes as a frame unless its CRC matches.
    #[test]
    fn arbitrary_bytes_are_rejected_or_valid(bytes in proptest::collection::vec(any::<u8>(), 0..300)) {
        for r in receive(&bytes).into_iter().flatten() {
            if let Ok(f) = SensorFrame::<N>::decode(&r) {
                prop_assert_eq!(sensor_wire(&f), wire(&r));
            }
        }
    }
}

fn example() -> SensorFrame<N> {
    SensorFrame {
        sequence: 0x0102_0304,
        counts: [0, -1, 65535, 1 << 20, -7, 12345, 3],
        tau: [0.0, -1.5, 2.25, 100.0, -0.001, 7.0, 1e-9],
        tau_applied: [0.5, -1.0, 2.0, 99.0, 0.0, 6.5, -3.0],
        status: 0x807f,
    }
}

/// Flips the bits `bits` of the wire bytes (never the delimiter); `None` when the flips
/// would create or remove a delimiter (a bus-level framing error, not a payload error).
fn flipped(w: &[u8], bits: &[usize]) -> Option<Vec<u8>> {
    let mut w = w.to_vec();
    for b in bits {
        w[b / 8] ^= 1 << (b % 8);
    }
    w[..w.len() - 1].iter().all(|x| *x != 0).then_some(w)
}

fn rejected(w: &[u8]) -> bool {
    let got = receive(w);
    got.len() == 1 && got[0].as_ref().map_or(true, |p| SensorFrame::<N>::decode(p).is_err())
}

#[test]
fn every_single_and_double_bit_flip_is_rejected() {
    let w = sensor_wire(&example());
    let bits = (w.len() - 1) * 8;
    let (mut doubles, mut stats) = (0u32, LinkStats::default());
    for i in 0..bits {
        if let Some(x) = flipped(&w, &[i]) {
            assert!(rejected(&x), "bit {i}");
        }
        for j in i + 1..bits {
            if let Some(x) = flipped(&w, &[i, j]) {
                assert!(rejected(&x), "bits {i}, {j}");
                let got = receive(&x);
                let r = got[0].as_ref().map_err(|e| *e).and_then(|p| SensorFrame::<N>::decode(p));
                stats.record(&r);
                doubles += 1;
            }
        }
    }
    assert!(doubles as usize > bits * bits / 3, "most flips keep the framing: {doubles}");
    assert_eq!((stats.good, stats.empty, stats.rejected()), (0, 0, doubles));
    assert!(stats.crc > doubles / 2, "most are caught by the CRC: {stats:?}");
}

#[test]
fn the_reader_checks_version_kind_and_length() {
    let mut p = [0u8; MAX_PAYLOAD];
    let n = example().encode(&mut p).unwrap();
    assert_eq!(SensorFrame::<N>::decode(&p[..n - 1]), Err(FrameError::Length));
    // Right CRC, wrong version or kind: rewrite the header and re-seal.
    let reseal = |q: &mut [u8]| {
        let c = taskspace_wire::codec::crc32c(&q[..n - 4]).to_le_bytes();
        q[n - 4..n].copy_from_slice(&c);
    };
    let mut q = p;
    q[0] = VERSION + 1;
    reseal(&mut q);
    assert_eq!(SensorFrame::<N>::decode(&q[..n]), Err(FrameError::Version));
    let mut q = p;
    q[1] = KIND_COMMAND;
    reseal(&mut q);
    assert_eq!(SensorFrame::<N>::decode(&q[..n]), Err(FrameError::Kind));
    assert_eq!(q[1], KIND_COMMAND);
    assert_eq!(p[1], KIND_SENSOR);
    // A small buffer is an error, not a panic.
    assert_eq!(example().encode(&mut [0u8; 10]), Err(FrameError::Buffer));
    assert_eq!(encode_frame(&p[..n], &mut [0u8; 10]), Err(FrameError::Buffer));
    // Sixteen joints do not fit the status word.
    let big = SensorFrame::<16> {
        sequence: 0,
        counts: [0; 16],
        tau: [0.0; 16],
        tau_applied: [0.0; 16],
        status: 0,
    };
    assert_eq!(big.encode(&mut [0u8; 300]), Err(FrameError::Joints));
}

#[test]
fn overflow_and_empty_runs_are_reported_and_then_frames_decode() {
    let mut bytes = vec![0u8];
    bytes.extend(std::iter::repeat_n(7u8, 3 * MAX_WIRE));
    bytes.push(0);
    bytes.extend(sensor_wire(&example()));
    let got = receive(&bytes);
    assert_eq!(got[0], Err(FrameError::Empty));
    assert_eq!(got[1], Err(FrameError::Overflow));
    assert_eq!(SensorFrame::<N>::decode(got[2].as_ref().unwrap()), Ok(example()));
    assert!(example().valid(6) && !example().valid(7));
}
