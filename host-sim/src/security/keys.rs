//! The keys of a whole run with signed frames (`docs/SECURITY.md`): the trust anchor, every
//! connected car's keys and certificate ([`crate::security::pki`]) with the validity its scenario gives it
//! ([`CertStatus`]), and the keyring in which every certificate was verified and the anchor's
//! revocation list ([`crate::security::revocation`]) applied.

use crate::security::pki::{CarKeys, Keyring, P256Auth, TrustAnchor, Validity};
use crate::security::revocation::Crl;
use ftic_core::ecu::conformance::{PeerKey, VectorKeys, VECTOR_KEYS_MAX};
use ftic_core::wire::auth::AuthError;
use serde::{Deserialize, Serialize};
use std::collections::HashMap;

/// What a car's certificate is in a scenario (`certificate = { status = … }` of a car, for
/// signed frames): valid for the whole run (the default), expiring, not yet valid, or revoked
/// (on the revocation list every car holds from the start).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case", tag = "status", deny_unknown_fields)]
pub enum CertStatus {
    /// Valid for a week from the run's start ([`Validity::WEEK`]).
    #[default]
    Valid,
    /// Valid from the start until second `at_s` of the run.
    Expires {
        /// First second it is no longer valid.
        #[serde(deserialize_with = "whole_seconds")]
        at_s: u32,
    },
    /// Valid from second `at_s` of the run on.
    From {
        /// First second it is valid.
        #[serde(deserialize_with = "whole_seconds")]
        at_s: u32,
    },
    /// Valid, but revoked by the anchor's revocation list.
    Revoked,
}

/// A second of the run in a scenario file: a whole number from 0 to `u32::MAX` (an error that
/// names `at_s` otherwise, so that the scenario error names the field, not the table).
fn whole_seconds<'de, D: serde::Deserializer<'de>>(d: D) -> Result<u32, D::Error> {
    let v = f64::deserialize(d)?;
    if v.is_finite() && v >= 0.0 && v.fract() == 0.0 && v <= f64::from(u32::MAX) {
        Ok(v as u32)
    } else {
        Err(serde::de::Error::custom(format!(
            "field `at_s`: {v} is not a whole number of seconds from 0"
        )))
    }
}

impl CertStatus {
    /// True for the default (serde's `skip_serializing_if` form).
    pub fn is_valid(s: &CertStatus) -> bool {
        *s == CertStatus::Valid
    }

    fn validity(self) -> Validity {
        match self {
            CertStatus::Valid | CertStatus::Revoked => Validity::WEEK,
            CertStatus::Expires { at_s } => Validity {
                start_s: 0,
                end_s: at_s,
            },
            CertStatus::From { at_s } => Validity {
                start_s: at_s,
                ..Validity::WEEK
            },
        }
    }
}

/// The keys of a whole run: the anchor, every connected car's keys and one keyring in which
/// every car's certificate was verified and the anchor's revocation list applied (in a real
/// deployment each car builds its own from the certificates and lists it hears; here they
/// would all be equal).
#[derive(Clone, Debug)]
pub struct Pki {
    cars: HashMap<u32, CarKeys>,
    ring: Keyring,
}

impl Pki {
    /// Keys for the cars `uids` in the run with `seed`, every certificate valid.
    pub fn new(seed: u64, uids: impl IntoIterator<Item = u32>) -> Result<Pki, AuthError> {
        Pki::with_certificates(seed, uids.into_iter().map(|u| (u, CertStatus::Valid)))
    }

    /// Keys for the cars `(uid, status)` in the run with `seed`: certificates valid as their
    /// status says; the revoked ones on a revocation list the anchor signs, which the keyring
    /// applies.
    pub fn with_certificates(
        seed: u64,
        cars: impl IntoIterator<Item = (u32, CertStatus)>,
    ) -> Result<Pki, AuthError> {
        let anchor = TrustAnchor::from_seed(seed);
        let mut ring = Keyring::new(anchor.public());
        let mut keys = HashMap::new();
        let mut revoked = Vec::new();
        for (uid, status) in cars {
            let k = CarKeys::derive_valid(seed, uid, &anchor, status.validity());
            ring.admit(&k.cert)?;
            if status == CertStatus::Revoked {
                revoked.push(k.cert.hashed_id8());
            }
            keys.insert(uid, k);
        }
        if !revoked.is_empty() {
            Crl::issue(&anchor, 0, revoked).apply(&mut ring)?;
        }
        Ok(Pki { cars: keys, ring })
    }

    /// The keys a conformance vector of car `uid` over seconds `first_s..=last_s` of the run
    /// carries: its private scalar and the key of every other car whose certificate its keyring
    /// holds valid over that whole span. An error if `uid` has no keys, if a certificate's
    /// validity begins or ends inside the span (the vector's keyring has no clock), or if the
    /// keys do not fit the format. The bytes are [`VectorKeys`]'.
    pub fn vector_keys(&self, uid: u32, first_s: u32, last_s: u32) -> Result<Vec<u8>, String> {
        let own = self
            .cars
            .get(&uid)
            .ok_or(format!("car {uid} has no keys"))?;
        let mut admitted: Vec<_> = self.ring.admitted().filter(|a| a.0 != uid).collect();
        admitted.sort_by_key(|a| a.0);
        let mut peers = Vec::new();
        for (peer, key, validity) in admitted {
            match (validity.contains(first_s), validity.contains(last_s)) {
                (true, true) => {}
                (false, false) if validity.end_s <= first_s || validity.start_s > last_s => {
                    continue
                }
                _ => {
                    return Err(format!(
                        "the certificate of car {peer} is valid for only part of the recording"
                    ))
                }
            }
            let point = key.to_sec1_point(false);
            let affine = |r: std::ops::Range<usize>| point.as_bytes().get(r)?.try_into().ok();
            let (Some(x), Some(y)) = (affine(1..33), affine(33..65)) else {
                return Err(format!("the key of car {peer} is not an affine point"));
            };
            peers.push(PeerKey { uid: peer, x, y });
        }
        let mut out = vec![0u8; VECTOR_KEYS_MAX];
        let n = VectorKeys::encode(&own.secret_bytes(), &peers, &mut out).ok_or(format!(
            "more than {} peers' keys",
            ftic_core::ecu::conformance::MAX_KEYS
        ))?;
        out.truncate(n);
        Ok(out)
    }

    /// The authenticator of car `uid` at second `now_s` of the run, if it has keys.
    pub fn auth(&self, uid: u32, now_s: u32) -> Option<P256Auth<'_>> {
        Some(P256Auth {
            car: self.cars.get(&uid)?,
            ring: &self.ring,
            now_s,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use ftic_core::wire::auth::Authenticator;

    #[test]
    fn p256_signatures_verify_only_for_their_signer_and_bytes() {
        let pki = Pki::new(7, [1, 2]).unwrap();
        let mut a = pki.auth(1, 0).unwrap();
        let sig = a.sign(b"hello").unwrap();
        // deterministic (RFC 6979)
        assert_eq!(sig, a.sign(b"hello").unwrap());
        let mut b = pki.auth(2, 0).unwrap();
        assert_eq!(b.verify(1, b"hello", &sig), Ok(()));
        assert_eq!(b.verify(1, b"hellp", &sig), Err(AuthError::BadSignature));
        assert_eq!(b.verify(2, b"hello", &sig), Err(AuthError::BadSignature));
        assert_eq!(b.verify(3, b"hello", &sig), Err(AuthError::UnknownSigner));
        let mut bad = sig;
        bad.s[31] ^= 1;
        assert_eq!(b.verify(1, b"hello", &bad), Err(AuthError::BadSignature));
    }

    #[test]
    fn frames_are_checked_against_the_certificate_at_the_time_they_are_read() {
        let pki = Pki::with_certificates(
            8,
            [
                (1, CertStatus::Valid),
                (2, CertStatus::Expires { at_s: 30 }),
                (3, CertStatus::From { at_s: 30 }),
                (4, CertStatus::Revoked),
            ],
        )
        .unwrap();
        let sig = |uid| pki.auth(uid, 0).unwrap().sign(b"frame").unwrap();
        let verify = |uid, now_s| pki.auth(1, now_s).unwrap().verify(uid, b"frame", &sig(uid));
        assert_eq!(verify(2, 29), Ok(()));
        assert_eq!(verify(2, 30), Err(AuthError::Expired));
        assert_eq!(verify(3, 29), Err(AuthError::Expired));
        assert_eq!(verify(3, 30), Ok(()));
        assert_eq!(verify(4, 0), Err(AuthError::Revoked));
        assert_eq!(verify(1, 0), Ok(()));
    }
}
