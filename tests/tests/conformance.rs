//! Conformance vectors replayed on the host: a fresh controller fed every recorded input gives
//! every recorded output, bit for bit; a corrupted vector is caught. The firmware runs the same
//! replay on the emulated MCU (`firmware/`).

use ftic_core::conformance::{Replay, VectorError};
use ftic_host_sim::{sweep, world, Scenario};

fn replay(bytes: &[u8]) -> Result<(u32, u32), VectorError> {
    let mut r: Replay<4> = Replay::new(bytes)?;
    let (mut slots, mut bad) = (0, 0);
    while let Some(x) = r.next_slot() {
        let (_, check) = x?;
        slots += 1;
        bad += u32::from(!check.ok());
    }
    Ok((slots, bad))
}

#[test]
fn vectors_replay_bit_exactly_on_the_host() {
    let mut cases: Vec<(Scenario, u32)> = ["fig6b", "fig6c", "fig6d"]
        .iter()
        .map(|n| (Scenario::builtin(n).unwrap(), 2))
        .collect();
    cases.push((sweep::scenario(sweep::Kind::Rounds, 15831), 32));
    for (s, uid) in cases {
        let index = s.cars.iter().position(|c| c.uid == uid).unwrap();
        let v = world::vector(&s, index, 10_000).unwrap();
        let (slots, bad) = replay(&v).unwrap();
        assert!(slots > 100, "{}: {slots}", s.name);
        assert_eq!(bad, 0, "{}", s.name);
    }
}

#[test]
fn a_corrupted_vector_is_caught() {
    let s = Scenario::builtin("fig6c").unwrap();
    let v = world::vector(&s, 1, 10_000).unwrap();
    // the last record ends with accel_bits (varint), mode, phase: flip the low bit of the last
    // accel byte, which keeps the vector decodable but the expected acceleration wrong
    let mut bad = v.clone();
    let k = bad.len() - 3;
    bad[k] ^= 0x01;
    assert_eq!(replay(&bad).map(|(_, mismatches)| mismatches), Ok(1));
    assert!(
        replay(&v[..v.len() - 1]).is_err(),
        "a truncated vector is an error"
    );
}

/// The decoder's fuzz seeds (`fuzz/corpus/decode_frame`) are valid frames of this wire
/// version, so fuzzing starts from every shape of frame, signed included.
#[test]
fn the_fuzz_seeds_are_valid_frames() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../fuzz/corpus/decode_frame");
    let mut signed = 0;
    for entry in std::fs::read_dir(&dir).unwrap() {
        let path = entry.unwrap().path();
        let bytes = std::fs::read(&path).unwrap();
        let f =
            ftic_core::message::Sealed::decode(&bytes).unwrap_or_else(|e| panic!("{path:?}: {e}"));
        signed += usize::from(f.seal.is_some());
    }
    assert!(signed > 0);
}
