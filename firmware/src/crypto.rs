//! ECDSA P-256 on the Cortex-M4 (feature `signed`, `docs/SECURITY.md`): the firmware's
//! [`Authenticator`] for signed frames, on `p256-cm4` (a Rust port of Emil Lenngren's
//! P256-Cortex-M4 assembly; vendored with one fix, `vendor/p256-cm4/VENDORED.md`) with RFC 6979
//! nonces from the `rfc6979` crate, the one RustCrypto's `p256` uses on the host — so a frame
//! signed here is bit for bit the frame the host signs: the signed golden vectors
//! (`replay::SIGNED_VECTORS`) replay bit for bit only if every frame is signed as the host
//! signed it and every peer's host-made signature verifies; [`ReplayAuth::rejects_forgeries`]
//! checks the other side, that altered bytes or signatures do not verify.
//!
//! `p256-cm4` holds 256-bit integers as eight little-endian words; keys and signatures on the
//! wire are big-endian bytes. Public keys are taken uncompressed: the crate's point
//! decompression gives a wrong `y` under QEMU (`VENDORED.md`).

use crypto_bigint::U256;
use ftic_core::ecu::conformance::{VectorKeys, MAX_KEYS};
use ftic_core::wire::auth::{AuthError, Authenticator};
use ftic_core::wire::message::Signature;
use sha2::{Digest, Sha256};

/// The order `n` of the P-256 group.
const ORDER: U256 =
    U256::from_be_hex("FFFFFFFF00000000FFFFFFFFFFFFFFFFBCE6FAADA7179E84F3B9CAC2FC632551");

/// Eight little-endian words from 32 big-endian bytes.
fn words(be: &[u8; 32]) -> [u32; 8] {
    let mut w = [0u32; 8];
    for (i, chunk) in be.rchunks_exact(4).enumerate() {
        w[i] = u32::from_be_bytes([chunk[0], chunk[1], chunk[2], chunk[3]]);
    }
    w
}

/// 32 big-endian bytes from eight little-endian words.
fn bytes(w: &[u32; 8]) -> [u8; 32] {
    let mut be = [0u8; 32];
    for (i, chunk) in be.rchunks_exact_mut(4).enumerate() {
        chunk.copy_from_slice(&w[i].to_be_bytes());
    }
    be
}

/// A public key as an affine point.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct PublicKey {
    x: [u32; 8],
    y: [u32; 8],
}

impl PublicKey {
    /// From its uncompressed SEC 1 encoding (`04 ‖ x ‖ y`); `None` if it is not a curve point.
    pub fn from_uncompressed(sec1: &[u8; 65]) -> Option<PublicKey> {
        let (mut x, mut y) = ([0u32; 8], [0u32; 8]);
        p256_cm4::octet_string_to_point(&mut x, &mut y, sec1).then_some(PublicKey { x, y })
    }
}

/// One car's key and the keys of up to `K` cars it has certificates for.
#[derive(Clone, Debug)]
pub struct McuAuth<const K: usize> {
    secret: [u8; 32],
    d: [u32; 8],
    public: PublicKey,
    ring: heapless::Vec<(u32, PublicKey), K>,
}

impl<const K: usize> McuAuth<K> {
    /// The car with private scalar `secret` (big-endian); `None` if it is not in `1..n`.
    pub fn new(secret: [u8; 32]) -> Option<McuAuth<K>> {
        let d = words(&secret);
        let (mut x, mut y) = ([0u32; 8], [0u32; 8]);
        p256_cm4::keygen(&mut x, &mut y, &d).then_some(McuAuth {
            secret,
            d,
            public: PublicKey { x, y },
            ring: heapless::Vec::new(),
        })
    }

    /// Its own public key.
    pub fn public(&self) -> PublicKey {
        self.public
    }

    /// Trusts `key` for `uid` (after its certificate was checked); false if the ring is full.
    pub fn admit(&mut self, uid: u32, key: PublicKey) -> bool {
        self.ring.push((uid, key)).is_ok()
    }
}

impl<const K: usize> Authenticator for McuAuth<K> {
    fn sign(&mut self, tbs: &[u8]) -> Result<Signature, AuthError> {
        let z: [u8; 32] = Sha256::digest(tbs).into();
        let mut kgen = rfc6979::KGenerator::<Sha256, U256>::new(&self.secret, &z, &[], &ORDER);
        let (mut r, mut s) = ([0u32; 8], [0u32; 8]);
        // a nonce fails with probability ~2^-32 (r or s zero): RFC 6979 then draws the next
        for _ in 0..8 {
            let mut k = [0u8; 32];
            kgen.fill_next_k(&mut k);
            if p256_cm4::sign(&mut r, &mut s, &z, &self.d, &words(&k)) {
                return Ok(Signature {
                    r: bytes(&r),
                    s: bytes(&s),
                });
            }
        }
        Err(AuthError::NoKey)
    }

    fn verify(&mut self, signer: u32, tbs: &[u8], sig: &Signature) -> Result<(), AuthError> {
        let (_, key) = self
            .ring
            .iter()
            .find(|(uid, _)| *uid == signer)
            .ok_or(AuthError::UnknownSigner)?;
        if verifies(key, tbs, sig) {
            Ok(())
        } else {
            Err(AuthError::BadSignature)
        }
    }
}

/// True if `sig` is a signature of `tbs` under `key`.
fn verifies(key: &PublicKey, tbs: &[u8], sig: &Signature) -> bool {
    let z: [u8; 32] = Sha256::digest(tbs).into();
    p256_cm4::verify(&key.x, &key.y, &z, &words(&sig.r), &words(&sig.s))
}

/// What a vector's slots are replayed with in the signed image: the vector's keys
/// ([`VectorKeys`]) for a signed vector, none for an unsigned one (which then signs nothing
/// and accepts no signature, as `ftic_core::wire::auth::Unsigned`). One type for both, so that the
/// image holds one instance of the controller's step.
pub struct ReplayAuth(Option<McuAuth<MAX_KEYS>>);

impl ReplayAuth {
    /// From a vector header's keys; `None` if a key is not a valid scalar or curve point.
    pub fn new(keys: Option<VectorKeys<'_>>) -> Option<ReplayAuth> {
        let Some(k) = keys else {
            return Some(ReplayAuth(None));
        };
        let mut me = McuAuth::new(k.secret())?;
        for p in k.peers() {
            let key = PublicKey::from_uncompressed(&p.to_uncompressed())?;
            me.admit(p.uid, key).then_some(())?;
        }
        Some(ReplayAuth(Some(me)))
    }
}

impl ReplayAuth {
    /// Checks that this implementation rejects what it must (the signed vectors' bit-exact
    /// replay shows only that it accepts the host's signatures and reproduces them): a signature
    /// made here over a fixed string verifies under the car's own public key, and neither the
    /// string with one byte changed nor the signature with one byte changed does. `true` for an
    /// unsigned vector (nothing to check).
    pub fn rejects_forgeries(&mut self) -> bool {
        let Some(me) = self.0.as_mut() else {
            return true;
        };
        let tbs = *b"ftic: a forgery must not verify";
        let Ok(sig) = me.sign(&tbs) else {
            return false;
        };
        let (mut bad_tbs, mut bad_sig) = (tbs, sig);
        bad_tbs[5] ^= 1;
        bad_sig.s[31] ^= 1;
        let key = me.public();
        verifies(&key, &tbs, &sig)
            && !verifies(&key, &bad_tbs, &sig)
            && !verifies(&key, &tbs, &bad_sig)
    }
}

impl Authenticator for ReplayAuth {
    fn sign(&mut self, tbs: &[u8]) -> Result<Signature, AuthError> {
        self.0.as_mut().ok_or(AuthError::NoKey)?.sign(tbs)
    }

    fn verify(&mut self, signer: u32, tbs: &[u8], sig: &Signature) -> Result<(), AuthError> {
        let me = self.0.as_mut().ok_or(AuthError::UnknownSigner)?;
        me.verify(signer, tbs, sig)
    }
}
