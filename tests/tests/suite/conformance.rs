//! Conformance vectors replayed on the host: a fresh controller fed every recorded input gives
//! every recorded output, bit for bit; a corrupted vector is caught. The firmware runs the same
//! replay on the emulated MCU (`firmware/`).

use ftic_core::ecu::conformance::{PeerKey, Replay, VectorError, VectorKeys, VECTOR_KEYS_MAX};
use ftic_core::wire::auth::{Authenticator, Unsigned};
use ftic_host_sim::scenario::seeded;
use ftic_host_sim::security::pki::VectorAuth;
use ftic_host_sim::{world, Scenario};

fn replay(bytes: &[u8]) -> Result<(u32, u32), VectorError> {
    replay_with(bytes, &mut Unsigned)
}

fn replay_with(bytes: &[u8], auth: &mut dyn Authenticator) -> Result<(u32, u32), VectorError> {
    let mut r: Replay<4> = Replay::new(bytes)?;
    let (mut slots, mut bad) = (0, 0);
    while let Some(x) = r.next_slot_with(auth) {
        let (_, check) = x?;
        slots += 1;
        bad += u32::from(!check.ok());
    }
    Ok((slots, bad))
}

/// The keys in a vector's header: the secret and the peers'.
fn keys(bytes: &[u8]) -> ([u8; 32], Vec<PeerKey>) {
    let r: Replay<4> = Replay::new(bytes).unwrap();
    let k = r
        .header
        .keys()
        .expect("a signed vector carries keys")
        .unwrap();
    (k.secret(), k.peers().collect())
}

fn auth(secret: &[u8; 32], peers: &[PeerKey]) -> VectorAuth {
    let mut buf = [0u8; VECTOR_KEYS_MAX];
    let n = VectorKeys::encode(secret, peers, &mut buf).unwrap();
    VectorAuth::new(&VectorKeys::parse(&buf[..n]).unwrap()).unwrap()
}

/// A signed run's vector: fig6b's car 2 and the random round's car 32, with `--signed`.
fn signed_vectors() -> Vec<(String, Vec<u8>)> {
    let mut b = Scenario::builtin("fig6b").unwrap();
    b.params.signed_frames = Some(true);
    let mut r = seeded::scenario(seeded::Kind::Rounds, 15831);
    r.params.signed_frames = Some(true);
    [(b, 2), (r, 32)]
        .into_iter()
        .map(|(s, uid)| {
            let index = s.cars.iter().position(|c| c.uid == uid).unwrap();
            (s.name.clone(), world::vector(&s, index, 10_000).unwrap())
        })
        .collect()
}

/// A signed vector replays bit for bit with the keys it carries — every frame signed as the
/// host signed it and every peer's seal verified — and not without them: unsigned, or with the
/// peers' keys replaced by keys of another run, the step drops frames or sends other bytes.
#[test]
fn signed_vectors_replay_bit_exactly_with_their_keys_and_not_without() {
    let vectors = signed_vectors();
    for (i, (name, v)) in vectors.iter().enumerate() {
        let (secret, peers) = keys(v);
        assert!(!peers.is_empty(), "{name}");
        let (slots, bad) = replay_with(v, &mut auth(&secret, &peers)).unwrap();
        assert!(slots > 100, "{name}: {slots}");
        assert_eq!(bad, 0, "{name}");
        let (_, unsigned) = replay(v).unwrap();
        assert!(unsigned > 0, "{name}: replays unsigned");
        let stranger = keys(&vectors[(i + 1) % vectors.len()].1).1[0];
        let mut wrong = peers.clone();
        for p in wrong.iter_mut() {
            (p.x, p.y) = (stranger.x, stranger.y);
        }
        let (_, forged) = replay_with(v, &mut auth(&secret, &wrong)).unwrap();
        assert!(forged > 0, "{name}: replays with the wrong peer keys");
    }
}

#[test]
fn vectors_replay_bit_exactly_on_the_host() {
    let mut cases: Vec<(Scenario, u32)> = ["fig6b", "fig6c", "fig6d"]
        .iter()
        .map(|n| (Scenario::builtin(n).unwrap(), 2))
        .collect();
    cases.push((seeded::scenario(seeded::Kind::Rounds, 15831), 32));
    for (mut s, uid) in cases {
        s.params.signed_frames = Some(false);
        let index = s.cars.iter().position(|c| c.uid == uid).unwrap();
        let v = world::vector(&s, index, 10_000).unwrap();
        let (slots, bad) = replay(&v).unwrap();
        assert!(slots > 100, "{}: {slots}", s.name);
        assert_eq!(bad, 0, "{}", s.name);
    }
}

#[test]
fn a_corrupted_vector_is_caught() {
    let mut s = Scenario::builtin("fig6c").unwrap();
    s.params.signed_frames = Some(false);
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
        let f = ftic_core::wire::message::Sealed::decode(&bytes)
            .unwrap_or_else(|e| panic!("{path:?}: {e}"));
        signed += usize::from(f.seal.is_some());
    }
    assert!(signed > 0);
}
