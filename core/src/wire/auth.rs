//! Signed frames (ours, `docs/PROTOCOL.md` §14, `docs/SECURITY.md`): what is signed, and the
//! capability that signs and verifies.
//!
//! The paper assumes every frame is genuine. With [`crate::rules::Rules::signed_frames`] a car signs
//! every frame it sends and acts on a received frame only if its sender's signature over it
//! verifies, the way IEEE 1609.2 / ETSI TS 103 097 sign V2X messages with ECDSA P-256. The
//! signature covers the whole frame ([`frame_tbs`]): the sender, **the slot it is sent in** and
//! both messages. So a frame that verifies was sent by its sender in the slot it says, and (by
//! the stale-frame rule) in the slot before the one it is read in: a copy of it in another slot,
//! an altered copy, or a frame in another car's name fails.
//!
//! A receiver verifies a frame only if acting on it could change its state
//! ([`crate::alg::enter::EnterRound::holds`], [`crate::alg::enter::EnterRound::ack_matters`]): a
//! peer's `MSGENTER` once per round (a repeat of the one it holds is a duplicate), and an
//! `MSGACK` only when it would count. A frame that fails is dropped before anything reads it
//! ([`crate::Event::Unauthentic`]), which turns every forgery into a receive omission, the
//! fault the paper's protocol tolerates (`docs/PROTOCOL.md` §14).
//!
//! The core holds no keys and does no curve arithmetic: the driver passes an [`Authenticator`]
//! into [`crate::Controller::step_with`] (RustCrypto `p256` on the host, the MCU's own
//! implementation on the target), which also resolves a sender's UID to its certified key.
//! Signatures must be deterministic (RFC 6979), so that a run stays a pure function of its
//! inputs and golden vectors reproduce.

use crate::wire::message::{Frame, Signature, SIGNATURE_LEN, UNSIGNED_FRAME_MAX_ENCODED};
use core::fmt;

/// Domain tag of a signed frame.
pub const FRAME_DOMAIN: &[u8; 8] = b"ftic-sf3";

/// Largest to-be-signed string: the tag and the largest unsigned frame.
pub const FRAME_TBS_MAX: usize = 8 + UNSIGNED_FRAME_MAX_ENCODED;

/// Why a message could not be signed or verified.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum AuthError {
    /// This car has no signing key.
    NoKey,
    /// No valid certificate is known for the sender's UID.
    UnknownSigner,
    /// The signature does not verify.
    BadSignature,
    /// A frame that must be signed came without a signature.
    Unsigned,
    /// The sender's certificate is not valid at this time (expired, or not yet valid).
    Expired,
    /// The sender's certificate is on a revocation list the trust anchor signed.
    Revoked,
}

impl fmt::Display for AuthError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            AuthError::NoKey => write!(f, "no signing key"),
            AuthError::UnknownSigner => write!(f, "no valid certificate for the sender"),
            AuthError::BadSignature => write!(f, "signature does not verify"),
            AuthError::Unsigned => write!(f, "frame is not signed"),
            AuthError::Expired => write!(f, "the sender's certificate is not valid now"),
            AuthError::Revoked => write!(f, "the sender's certificate is revoked"),
        }
    }
}

impl core::error::Error for AuthError {}

/// Signs this car's messages and verifies other cars': the capability a driver passes in.
pub trait Authenticator {
    /// Signs `tbs` with this car's key (deterministically).
    fn sign(&mut self, tbs: &[u8]) -> Result<Signature, AuthError>;
    /// Checks that the car with UID `signer` signed `tbs`.
    fn verify(&mut self, signer: u32, tbs: &[u8], sig: &Signature) -> Result<(), AuthError>;
}

/// No keys: signs nothing and accepts no signature. What [`crate::Controller::step`] uses; with
/// [`crate::rules::Rules::signed_frames`] a car without keys stays in SD.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Unsigned;

impl Authenticator for Unsigned {
    fn sign(&mut self, _tbs: &[u8]) -> Result<Signature, AuthError> {
        Err(AuthError::NoKey)
    }

    fn verify(&mut self, _signer: u32, _tbs: &[u8], _sig: &Signature) -> Result<(), AuthError> {
        Err(AuthError::UnknownSigner)
    }
}

/// A frame's to-be-signed string ([`frame_tbs`]), built in place.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Tbs {
    buf: [u8; FRAME_TBS_MAX],
    len: usize,
}

impl Tbs {
    /// Its bytes.
    pub fn as_bytes(&self) -> &[u8] {
        self.buf.get(..self.len).unwrap_or(&[])
    }
}

/// What the sender of `f` signs: [`FRAME_DOMAIN`] and the canonical encoding of `f` (the seal
/// follows it on the air, [`crate::wire::message::Sealed`]).
pub fn frame_tbs(f: &Frame) -> Tbs {
    let mut buf = [0u8; FRAME_TBS_MAX];
    for (o, b) in buf.iter_mut().zip(FRAME_DOMAIN.iter()) {
        *o = *b;
    }
    // every unsigned frame fits (a compile-time layout, `message.rs`); on failure the string is
    // the tag alone, which no genuine signature covers
    let len = match buf.get_mut(8..).map(|rest| postcard::to_slice(f, rest)) {
        Some(Ok(used)) => 8 + used.len(),
        _ => 8,
    };
    Tbs { buf, len }
}

/// The signature of `auth`'s car over `f` (what follows `f` on the air).
pub fn sign_frame<A: Authenticator + ?Sized>(
    f: &Frame,
    auth: &mut A,
) -> Result<Signature, AuthError> {
    auth.sign(frame_tbs(f).as_bytes())
}

/// Checks that `seal` (the 64 bytes after `f` on the air, if any) is `f`'s sender's signature
/// over `f`.
pub fn verify_frame<A: Authenticator + ?Sized>(
    f: &Frame,
    seal: Option<&[u8; SIGNATURE_LEN]>,
    auth: &mut A,
) -> Result<(), AuthError> {
    let sig = Signature::from_bytes(seal.ok_or(AuthError::Unsigned)?);
    auth.verify(f.sender, frame_tbs(f).as_bytes(), &sig)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::junction::geometry::{Arm, Route, Turn};
    use crate::wire::message::{HeldDigest, MsgAck, MsgEnter};

    #[test]
    fn the_string_binds_slot_sender_messages_and_domain() {
        let e = MsgEnter::new(
            300,
            crate::junction::cross::ids(Route::with_turn(Arm::A1, Turn::Left)),
            crate::junction::cross::default_digest(),
            2.5,
        )
        .unwrap();
        let a = MsgAck::new(
            300,
            crate::junction::cross::lanes_of(&[Arm::A1]),
            HeldDigest([9; 16]),
        );
        let f = Frame::new(300, 10, Some(e), Some(a));
        let t = frame_tbs(&f);
        assert_eq!(&t.as_bytes()[..8], FRAME_DOMAIN);
        assert_eq!(&t.as_bytes()[8..], f.encode_vec().unwrap().as_slice());
        assert_ne!(t.as_bytes(), frame_tbs(&Frame { slot: 11, ..f }).as_bytes());
        assert_ne!(
            t.as_bytes(),
            frame_tbs(&Frame { ack: None, ..f }).as_bytes()
        );
        let widest = Frame::new(
            u32::MAX,
            u32::MAX,
            Some(MsgEnter { uid: u32::MAX, ..e }),
            Some(MsgAck {
                uid: u32::MAX,
                held: crate::junction::model::LaneSet(u16::MAX),
                ..a
            }),
        );
        assert_eq!(frame_tbs(&widest).as_bytes().len(), FRAME_TBS_MAX);
    }

    #[test]
    fn unsigned_signs_and_accepts_nothing() {
        let mut u = Unsigned;
        assert_eq!(u.sign(b"x"), Err(AuthError::NoKey));
        let sig = Signature {
            r: [0; 32],
            s: [0; 32],
        };
        assert_eq!(u.verify(1, b"x", &sig), Err(AuthError::UnknownSigner));
    }
}
