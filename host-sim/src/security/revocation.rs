//! Certificate revocation (`docs/SECURITY.md`): a list of revoked certificates, named by their
//! `HashedId8` as IEEE 1609.2 names them, signed by the trust anchor — the shape of a 1609.2 /
//! ETSI TS 102 941 certificate revocation list (CRL). A keyring applies a list only if the
//! anchor's signature over it verifies; from then on a revoked certificate is dropped and never
//! admitted again, and a frame of its UID fails as [`AuthError::Revoked`] — for the core a
//! receive omission, so the revoked car is a car that sends nothing (PROTOCOL §10).
//!
//! Distribution is outside the simulator: a car would fetch the list from the authority (or
//! hear it relayed) well before an intersection, as it does its peers' certificates.

use crate::security::pki::{HashedId8, Keyring, TrustAnchor};
use ftic_core::wire::auth::AuthError;
use ftic_core::wire::message::Signature;
use p256::ecdsa::signature::Verifier;

/// Domain tag of a revocation list's to-be-signed bytes.
const CRL_DOMAIN: &[u8; 8] = b"ftic-cr1";

/// A revocation list signed by the trust anchor.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Crl {
    /// When it was issued, seconds of the run's clock.
    pub issued_s: u32,
    /// The revoked certificates.
    pub revoked: Vec<HashedId8>,
    /// The anchor's signature over [`Crl::tbs`].
    pub sig: Signature,
}

impl Crl {
    /// What the anchor signs: a domain tag, the issue time and count (LE) and the names.
    pub fn tbs(issued_s: u32, revoked: &[HashedId8]) -> Vec<u8> {
        let mut out = [
            &CRL_DOMAIN[..],
            &issued_s.to_le_bytes(),
            &(revoked.len() as u32).to_le_bytes(),
        ]
        .concat();
        for id in revoked {
            out.extend_from_slice(&id.0);
        }
        out
    }

    /// The anchor's list of `revoked` certificates, issued at `issued_s`.
    pub fn issue(anchor: &TrustAnchor, issued_s: u32, revoked: Vec<HashedId8>) -> Crl {
        let sig = anchor.sign(&Crl::tbs(issued_s, &revoked));
        Crl {
            issued_s,
            revoked,
            sig,
        }
    }

    /// Checks the anchor's signature and revokes every listed certificate in `ring`: how many
    /// admitted certificates it dropped. A list the anchor did not sign changes nothing
    /// (`BadSignature`).
    pub fn apply(&self, ring: &mut Keyring) -> Result<usize, AuthError> {
        let sig = p256::ecdsa::Signature::from_slice(&self.sig.to_bytes())
            .map_err(|_| AuthError::BadSignature)?;
        ring.anchor()
            .verify(&Crl::tbs(self.issued_s, &self.revoked), &sig)
            .map_err(|_| AuthError::BadSignature)?;
        Ok(self.revoked.iter().filter(|id| ring.revoke(**id)).count())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::security::pki::{CarKeys, Validity};

    #[test]
    fn a_revoked_certificate_is_dropped_and_never_admitted_again() {
        let anchor = TrustAnchor::from_seed(3);
        let mut ring = Keyring::new(anchor.public());
        let keys = CarKeys::derive(3, 5, &anchor);
        let other = CarKeys::derive(3, 6, &anchor);
        ring.admit(&keys.cert).unwrap();
        ring.admit(&other.cert).unwrap();
        let crl = Crl::issue(&anchor, 10, vec![keys.cert.hashed_id8()]);
        assert_eq!(crl.apply(&mut ring), Ok(1));
        assert_eq!(ring.key_at(5, 20).err(), Some(AuthError::Revoked));
        assert!(ring.key_at(6, 20).is_ok());
        assert_eq!(ring.admit(&keys.cert), Err(AuthError::Revoked));
    }

    #[test]
    fn a_list_the_anchor_did_not_sign_changes_nothing() {
        let anchor = TrustAnchor::from_seed(3);
        let mut ring = Keyring::new(anchor.public());
        let keys = CarKeys::derive(3, 5, &anchor);
        ring.admit(&keys.cert).unwrap();
        let rogue = Crl::issue(&TrustAnchor::from_seed(4), 10, vec![keys.cert.hashed_id8()]);
        assert_eq!(rogue.apply(&mut ring), Err(AuthError::BadSignature));
        // a genuine list with a name added after signing
        let mut altered = Crl::issue(&anchor, 10, vec![]);
        altered.revoked.push(keys.cert.hashed_id8());
        assert_eq!(altered.apply(&mut ring), Err(AuthError::BadSignature));
        assert!(ring.key_at(5, 0).is_ok());
    }

    #[test]
    fn a_certificate_name_covers_its_validity() {
        let anchor = TrustAnchor::from_seed(3);
        let a = CarKeys::derive(3, 5, &anchor).cert;
        let short = Validity {
            start_s: 0,
            end_s: 60,
        };
        let b = CarKeys::derive_valid(3, 5, &anchor, short).cert;
        assert_ne!(a.hashed_id8(), b.hashed_id8());
        // a validity altered after issue breaks the anchor's signature
        let mut stretched = b.clone();
        stretched.validity = Validity::WEEK;
        let mut ring = Keyring::new(anchor.public());
        assert_eq!(ring.admit(&stretched), Err(AuthError::BadSignature));
    }
}
