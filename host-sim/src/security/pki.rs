//! Keys and certificates for signed frames (`docs/SECURITY.md`): a trust anchor, one certificate
//! per car, a keyring of verified certificates, and the two [`Authenticator`]s the host drives the
//! core with — ECDSA P-256 (RustCrypto `p256`, RFC 6979 deterministic nonces) for the simulator,
//! and a symbolic one for the model checker.
//!
//! A certificate binds a UID to a P-256 public key for a validity period and is signed by the
//! anchor, like an IEEE 1609.2 pseudonym certificate (start and end in seconds of the run's
//! clock, as 1609.2's `Time32` start and duration; no permissions, which the simulator has no
//! use for). A car admits a certificate into its keyring once, after checking the anchor's
//! signature and that it is not revoked ([`crate::security::revocation`]); from then on a frame claiming
//! that UID is checked against that key and that period at the time it is read ([`P256Auth`]).
//! Every key is derived from the run's seed, so runs reproduce.

use ftic_core::wire::auth::{AuthError, Authenticator};
use ftic_core::wire::message::Signature;
use p256::ecdsa::signature::{Signer, Verifier};
use p256::ecdsa::{SigningKey, VerifyingKey};
use sha2::{Digest, Sha256};
use std::collections::{HashMap, HashSet};

/// Domain tag of a certificate's to-be-signed bytes.
const CERT_DOMAIN: &[u8; 8] = b"ftic-ce3";
/// Domain tag of a symbolic signature.
const SYMBOLIC_DOMAIN: &[u8; 8] = b"ftic-sy3";

/// A P-256 key derived from `label`, the seed and `n` (retrying the rare digest that is not a
/// valid scalar).
fn derive_key(label: &[u8], seed: u64, n: u32) -> SigningKey {
    (0u32..)
        .find_map(|ctr| {
            let d = Sha256::new()
                .chain_update(label)
                .chain_update(seed.to_le_bytes())
                .chain_update(n.to_le_bytes())
                .chain_update(ctr.to_le_bytes())
                .finalize();
            SigningKey::from_slice(&d).ok()
        })
        .unwrap_or_else(|| unreachable!("a SHA-256 digest is a valid P-256 scalar almost always"))
}

fn to_core(sig: &p256::ecdsa::Signature) -> Signature {
    let bytes = sig.to_bytes();
    let mut raw = [0u8; 64];
    raw.copy_from_slice(&bytes);
    Signature::from_bytes(&raw)
}

fn from_core(sig: &Signature) -> Result<p256::ecdsa::Signature, AuthError> {
    p256::ecdsa::Signature::from_slice(&sig.to_bytes()).map_err(|_| AuthError::BadSignature)
}

/// `key`'s signature over `tbs` (RFC 6979: deterministic).
fn sign_with(key: &SigningKey, tbs: &[u8]) -> Signature {
    let sig: p256::ecdsa::Signature = key.sign(tbs);
    to_core(&sig)
}

/// `Ok` if `sig` is `key`'s signature over `tbs`, else `BadSignature`.
fn verify_with(key: &VerifyingKey, tbs: &[u8], sig: &Signature) -> Result<(), AuthError> {
    key.verify(tbs, &from_core(sig)?)
        .map_err(|_| AuthError::BadSignature)
}

/// When a certificate may be used: seconds of the run's clock, `start` included, `end` not.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Validity {
    /// First second of use.
    pub start_s: u32,
    /// First second after it.
    pub end_s: u32,
}

impl Validity {
    /// A week from the run's start: longer than any run (1609.2 pseudonym certificates live
    /// about that long).
    pub const WEEK: Validity = Validity {
        start_s: 0,
        end_s: 7 * 24 * 3600,
    };

    /// True if `now_s` lies in the period.
    pub fn contains(&self, now_s: u32) -> bool {
        (self.start_s..self.end_s).contains(&now_s)
    }
}

/// A car's certificate: its UID, public key (SEC 1 compressed) and validity, signed by the
/// anchor.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Certificate {
    /// The UID it certifies.
    pub uid: u32,
    /// The car's public key, SEC 1 compressed (33 bytes).
    pub key: Vec<u8>,
    /// When it may be used.
    pub validity: Validity,
    /// The anchor's signature over [`Certificate::tbs`].
    pub sig: Signature,
}

impl Certificate {
    /// What the anchor signs: a domain tag, the UID, start and end (LE) and the key.
    pub fn tbs(uid: u32, validity: Validity, key: &[u8]) -> Vec<u8> {
        [
            &CERT_DOMAIN[..],
            &uid.to_le_bytes(),
            &validity.start_s.to_le_bytes(),
            &validity.end_s.to_le_bytes(),
            key,
        ]
        .concat()
    }

    /// Its name on a revocation list: the last 8 bytes of the SHA-256 of its bytes (to-be-signed
    /// part and signature), as IEEE 1609.2's `HashedId8`.
    pub fn hashed_id8(&self) -> HashedId8 {
        let d = Sha256::new()
            .chain_update(Certificate::tbs(self.uid, self.validity, &self.key))
            .chain_update(self.sig.to_bytes())
            .finalize();
        let mut id = [0u8; 8];
        id.copy_from_slice(&d[24..]);
        HashedId8(id)
    }
}

/// A certificate's 8-byte name ([`Certificate::hashed_id8`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct HashedId8(pub [u8; 8]);

/// The trust anchor (a certificate authority's root key).
#[derive(Clone, Debug)]
pub struct TrustAnchor {
    key: SigningKey,
}

impl TrustAnchor {
    /// The anchor of the run with `seed`.
    pub fn from_seed(seed: u64) -> TrustAnchor {
        TrustAnchor {
            key: derive_key(b"ftic-anchor", seed, 0),
        }
    }

    /// Its public key, as a car's image holds it.
    pub fn public(&self) -> VerifyingKey {
        *self.key.verifying_key()
    }

    /// Issues the certificate of `uid` for `key`, valid for `validity`.
    pub fn issue(&self, uid: u32, key: &VerifyingKey, validity: Validity) -> Certificate {
        let key = key.to_sec1_point(true).as_bytes().to_vec();
        let sig = sign_with(&self.key, &Certificate::tbs(uid, validity, &key));
        Certificate {
            uid,
            key,
            validity,
            sig,
        }
    }

    /// Signs `tbs` with the anchor's key (a revocation list, [`crate::security::revocation`]).
    pub(crate) fn sign(&self, tbs: &[u8]) -> Signature {
        sign_with(&self.key, tbs)
    }
}

/// A certificate a keyring admitted: the key, its validity and its name.
#[derive(Clone, Debug)]
struct Admitted {
    key: VerifyingKey,
    validity: Validity,
    id: HashedId8,
}

/// The certificates a car has verified, by UID, and the certificates revoked.
#[derive(Clone, Debug)]
pub struct Keyring {
    anchor: VerifyingKey,
    keys: HashMap<u32, Admitted>,
    revoked: HashSet<HashedId8>,
    refused: HashMap<u32, AuthError>,
}

impl Keyring {
    /// An empty keyring trusting `anchor`.
    pub fn new(anchor: VerifyingKey) -> Keyring {
        Keyring {
            anchor,
            keys: HashMap::new(),
            revoked: HashSet::new(),
            refused: HashMap::new(),
        }
    }

    /// The anchor's public key.
    pub fn anchor(&self) -> &VerifyingKey {
        &self.anchor
    }

    /// Verifies `cert` against the anchor and, if it holds and the certificate is not revoked,
    /// admits its key for its UID (its validity is checked at each use, [`Keyring::key_at`]).
    pub fn admit(&mut self, cert: &Certificate) -> Result<(), AuthError> {
        let sig = from_core(&cert.sig)?;
        self.anchor
            .verify(&Certificate::tbs(cert.uid, cert.validity, &cert.key), &sig)
            .map_err(|_| AuthError::BadSignature)?;
        let id = cert.hashed_id8();
        if self.revoked.contains(&id) {
            self.refused.insert(cert.uid, AuthError::Revoked);
            return Err(AuthError::Revoked);
        }
        let key = VerifyingKey::from_sec1_bytes(&cert.key).map_err(|_| AuthError::BadSignature)?;
        let validity = cert.validity;
        self.keys.insert(cert.uid, Admitted { key, validity, id });
        Ok(())
    }

    /// Marks `id` revoked and drops an admitted certificate of that name (true if there was
    /// one); the caller has checked the anchor's signature over the list
    /// ([`crate::security::revocation::Crl::apply`]).
    pub(crate) fn revoke(&mut self, id: HashedId8) -> bool {
        self.revoked.insert(id);
        let Some(uid) = self.keys.iter().find(|(_, a)| a.id == id).map(|(u, _)| *u) else {
            return false;
        };
        self.keys.remove(&uid);
        self.refused.insert(uid, AuthError::Revoked);
        true
    }

    /// Every admitted certificate's UID, key and validity (revoked ones are not admitted).
    pub fn admitted(&self) -> impl Iterator<Item = (u32, &VerifyingKey, Validity)> {
        self.keys.iter().map(|(u, a)| (*u, &a.key, a.validity))
    }

    /// The verified key of `uid` for use at `now_s`: `Revoked` for a revoked certificate,
    /// `UnknownSigner` without an admitted one, `Expired` outside its validity.
    pub fn key_at(&self, uid: u32, now_s: u32) -> Result<&VerifyingKey, AuthError> {
        let refused = self.refused.get(&uid).copied();
        let a = self
            .keys
            .get(&uid)
            .ok_or(refused.unwrap_or(AuthError::UnknownSigner))?;
        if a.validity.contains(now_s) {
            Ok(&a.key)
        } else {
            Err(AuthError::Expired)
        }
    }
}

/// One car's signing key and certificate.
#[derive(Clone, Debug)]
pub struct CarKeys {
    signing: SigningKey,
    /// Its certificate.
    pub cert: Certificate,
}

impl CarKeys {
    /// The keys of `uid` in the run with `seed`, certified by `anchor` for a week
    /// ([`Validity::WEEK`]).
    pub fn derive(seed: u64, uid: u32, anchor: &TrustAnchor) -> CarKeys {
        CarKeys::derive_valid(seed, uid, anchor, Validity::WEEK)
    }

    /// The same with a certificate valid for `validity`.
    pub fn derive_valid(seed: u64, uid: u32, anchor: &TrustAnchor, validity: Validity) -> CarKeys {
        let signing = derive_key(b"ftic-car", seed, uid);
        let cert = anchor.issue(uid, signing.verifying_key(), validity);
        CarKeys { signing, cert }
    }

    /// The public key, SEC 1 uncompressed (65 bytes): what a verifier that cannot decompress
    /// points is given (the firmware's, `docs/SECURITY.md`).
    pub fn public_uncompressed(&self) -> Vec<u8> {
        self.signing
            .verifying_key()
            .to_sec1_point(false)
            .as_bytes()
            .to_vec()
    }

    /// The private scalar, big-endian: for the test vectors that check another implementation
    /// (the firmware's) against this one. Never leaves a real car.
    pub fn secret_bytes(&self) -> [u8; 32] {
        let mut out = [0u8; 32];
        out.copy_from_slice(&self.signing.to_bytes());
        out
    }
}

/// Signs with a car's key and verifies against a keyring at a time: what a car's driver passes
/// to [`ftic_core::Controller::step_with`].
#[derive(Clone, Copy, Debug)]
pub struct P256Auth<'a> {
    /// The car's own keys.
    pub car: &'a CarKeys,
    /// The certificates it has verified.
    pub ring: &'a Keyring,
    /// The time of the slot, seconds of the run's clock: a sender's certificate must be valid
    /// then.
    pub now_s: u32,
}

impl Authenticator for P256Auth<'_> {
    fn sign(&mut self, tbs: &[u8]) -> Result<Signature, AuthError> {
        Ok(sign_with(&self.car.signing, tbs))
    }

    fn verify(&mut self, signer: u32, tbs: &[u8], sig: &Signature) -> Result<(), AuthError> {
        verify_with(self.ring.key_at(signer, self.now_s)?, tbs, sig)
    }
}

/// A conformance vector's keys ([`ftic_core::ecu::conformance::VectorKeys`]) as an authenticator:
/// what the host's replay of a signed vector signs and verifies with (the firmware's is
/// `firmware/src/crypto.rs`). The keyring is the vector's: its certificates were checked when
/// it was recorded.
#[derive(Clone, Debug)]
pub struct VectorAuth {
    signing: SigningKey,
    ring: Vec<(u32, VerifyingKey)>,
}

impl VectorAuth {
    /// From a vector's keys; `NoKey` if the secret is not a valid scalar, `BadSignature` if a
    /// peer's key is not a curve point.
    pub fn new(keys: &ftic_core::ecu::conformance::VectorKeys) -> Result<VectorAuth, AuthError> {
        let signing = SigningKey::from_slice(&keys.secret()).map_err(|_| AuthError::NoKey)?;
        let ring = keys
            .peers()
            .map(|k| {
                VerifyingKey::from_sec1_bytes(&k.to_uncompressed())
                    .map(|v| (k.uid, v))
                    .map_err(|_| AuthError::BadSignature)
            })
            .collect::<Result<_, _>>()?;
        Ok(VectorAuth { signing, ring })
    }
}

impl Authenticator for VectorAuth {
    fn sign(&mut self, tbs: &[u8]) -> Result<Signature, AuthError> {
        Ok(sign_with(&self.signing, tbs))
    }

    fn verify(&mut self, signer: u32, tbs: &[u8], sig: &Signature) -> Result<(), AuthError> {
        let (_, key) = self
            .ring
            .iter()
            .find(|(u, _)| *u == signer)
            .ok_or(AuthError::UnknownSigner)?;
        verify_with(key, tbs, sig)
    }
}

/// Symbolic signatures for the model checker (the Dolev–Yao abstraction): a signature is a
/// digest of the signer and the signed bytes, which only [`Authenticator::sign`] produces. The
/// checker's adversary never calls it, so it can copy genuine signatures but not make new
/// ones — exactly what EUF-CMA security of ECDSA grants, at the cost of one SHA-256 instead of
/// a curve operation. Not a real signature: anyone could compute it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct SymbolicAuth {
    /// The car it signs for.
    pub signer: u32,
    /// UIDs with a certificate: `1..=cars`.
    pub cars: u32,
}

impl SymbolicAuth {
    fn tag(signer: u32, tbs: &[u8]) -> Signature {
        let d = Sha256::new()
            .chain_update(SYMBOLIC_DOMAIN)
            .chain_update(signer.to_le_bytes())
            .chain_update(tbs)
            .finalize();
        let mut r = [0u8; 32];
        r.copy_from_slice(&d);
        Signature { r, s: [0; 32] }
    }
}

impl Authenticator for SymbolicAuth {
    fn sign(&mut self, tbs: &[u8]) -> Result<Signature, AuthError> {
        Ok(SymbolicAuth::tag(self.signer, tbs))
    }

    fn verify(&mut self, signer: u32, tbs: &[u8], sig: &Signature) -> Result<(), AuthError> {
        if signer == 0 || signer > self.cars {
            return Err(AuthError::UnknownSigner);
        }
        if *sig == SymbolicAuth::tag(signer, tbs) {
            Ok(())
        } else {
            Err(AuthError::BadSignature)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_certificate_from_another_anchor_is_refused() {
        let mut ring = Keyring::new(TrustAnchor::from_seed(1).public());
        let rogue = TrustAnchor::from_seed(2);
        let keys = CarKeys::derive(2, 5, &rogue);
        assert_eq!(ring.admit(&keys.cert), Err(AuthError::BadSignature));
        let good = CarKeys::derive(1, 5, &TrustAnchor::from_seed(1));
        assert_eq!(ring.admit(&good.cert), Ok(()));
        // a certificate altered after issue is refused too
        let mut forged = good.cert.clone();
        forged.uid = 6;
        assert_eq!(ring.admit(&forged), Err(AuthError::BadSignature));
    }

    #[test]
    fn symbolic_signatures_are_bound_like_real_ones() {
        let mut a = SymbolicAuth { signer: 1, cars: 2 };
        let sig = a.sign(b"x").unwrap();
        assert_eq!(a.verify(1, b"x", &sig), Ok(()));
        assert_eq!(a.verify(2, b"x", &sig), Err(AuthError::BadSignature));
        assert_eq!(a.verify(1, b"y", &sig), Err(AuthError::BadSignature));
        assert_eq!(a.verify(3, b"x", &sig), Err(AuthError::UnknownSigner));
    }
}
