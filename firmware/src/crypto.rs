//! ECDSA P-256 on the Cortex-M4 (feature `signed`, `docs/SECURITY.md`): the firmware's
//! [`Authenticator`] for signed frames, on RustCrypto's `p256` (the host's implementation, built
//! for the M4: RFC 6979 nonces, so a frame signed here is bit for bit the frame the host signs).
//!
//! `p256-cm4` (a Rust port of the P256-Cortex-M4 assembly, ~10× faster by its authors'
//! figures) was evaluated first and is not used: under QEMU's mps2-an386 its point
//! decompression returned a point off the curve and `verify`/`sign` hard-faulted
//! (`docs/SECURITY.md`).

use ftic_core::auth::{AuthError, Authenticator};
use ftic_core::message::Signature;
use p256::ecdsa::signature::{Signer, Verifier};
use p256::ecdsa::{SigningKey, VerifyingKey};

fn to_core(sig: &p256::ecdsa::Signature) -> Signature {
    let bytes = sig.to_bytes();
    let mut raw = [0u8; 64];
    raw.copy_from_slice(&bytes);
    Signature::from_bytes(&raw)
}

/// One car's key and the keys of the cars it has certificates for (at most `K`).
#[derive(Clone, Debug)]
pub struct McuAuth<const K: usize> {
    key: SigningKey,
    ring: heapless::Vec<(u32, VerifyingKey), K>,
}

impl<const K: usize> McuAuth<K> {
    /// The car with private scalar `secret` (big-endian); `None` if it is not in `1..n`.
    pub fn new(secret: [u8; 32]) -> Option<McuAuth<K>> {
        Some(McuAuth {
            key: SigningKey::from_slice(&secret).ok()?,
            ring: heapless::Vec::new(),
        })
    }

    /// Its own public key.
    pub fn public(&self) -> VerifyingKey {
        *self.key.verifying_key()
    }

    /// Trusts `key` for `uid` (after its certificate was checked); false if the ring is full.
    pub fn admit(&mut self, uid: u32, key: VerifyingKey) -> bool {
        self.ring.push((uid, key)).is_ok()
    }
}

impl<const K: usize> Authenticator for McuAuth<K> {
    fn sign(&mut self, tbs: &[u8]) -> Result<Signature, AuthError> {
        let sig: p256::ecdsa::Signature = self.key.sign(tbs);
        Ok(to_core(&sig))
    }

    fn verify(&mut self, signer: u32, tbs: &[u8], sig: &Signature) -> Result<(), AuthError> {
        let (_, key) = self
            .ring
            .iter()
            .find(|(uid, _)| *uid == signer)
            .ok_or(AuthError::UnknownSigner)?;
        let sig = p256::ecdsa::Signature::from_slice(&sig.to_bytes())
            .map_err(|_| AuthError::BadSignature)?;
        key.verify(tbs, &sig).map_err(|_| AuthError::BadSignature)
    }
}

/// Checks this build against the host's (`crypto_vector.rs`): the host's public key decodes to
/// this key pair's, the host's signature verifies, a changed byte does not, and the signature
/// made here over the same bytes is the host's, bit for bit. `true` if all hold.
pub fn self_test() -> bool {
    use crate::crypto_vector as v;
    let Some(mut me) = McuAuth::<1>::new(v::SECRET) else {
        return false;
    };
    let same_key = VerifyingKey::from_sec1_bytes(&v::PUBLIC).ok() == Some(me.public());
    let admitted = me.admit(v::UID, me.public());
    let host_sig = Signature::from_bytes(&v::SIG);
    let verifies = me.verify(v::UID, &v::TBS, &host_sig).is_ok();
    let mut bad = v::TBS;
    bad[10] ^= 1;
    let rejects = me.verify(v::UID, &bad, &host_sig) == Err(AuthError::BadSignature);
    let same_sig = me.sign(&v::TBS).map(|s| s.to_bytes()) == Ok(v::SIG);
    defmt::info!(
        "P-256 against the host: key {} verify {} reject {} RFC 6979 signature identical {}",
        same_key,
        verifies,
        rejects,
        same_sig
    );
    same_key && admitted && verifies && rejects && same_sig
}
