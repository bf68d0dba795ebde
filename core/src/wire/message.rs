//! `MSGENTER`, `MSGACK` and the radio frame (paper Sec. III-B), encoded with postcard.
//!
//! # On the wire
//!
//! A [`Frame`] is one broadcast packet of one car in one slot. postcard encodes it as:
//!
//! | field | encoding | bytes |
//! | --- | --- | --- |
//! | `version` | `u8` | 1 |
//! | `sender` (UID) | varint `u32` | 1–5 |
//! | `slot` (the slot it was sent in) | varint `u32` | 1–5 |
//! | `enter` tag | `0` none / `1` some | 1 |
//! | `enter` = [`MsgEnter`] | `uid` varint, `msg_type` varint, `CLANE` and `NLANE` as lane ids (`u8`), the junction digest (8 bytes), `tau_mti` `f32` LE | 16–20 |
//! | `ack` tag | `0` / `1` | 1 |
//! | `ack` = [`MsgAck`] | `uid` varint, `msg_type` varint, `held` varint `u16` (a set of incoming lanes), `digest` 16 bytes | 19–25 |
//! | seal, signed frames only ([`Sealed`]) | ECDSA P-256 `r ‖ s` over everything before it | 0 or 64 |
//!
//! So `MSGENTER` is 16 bytes for a UID below 128 and at most 20 bytes for any UID; `MSGACK` is
//! 19 bytes for a UID below 128, at most 22 bytes for a UID below 2^28 and 23 for any `u32` on
//! a junction of at most seven incoming lanes (the paper's cross has four), 25 with sixteen.
//! An unsigned frame is at most 58 bytes, a signed one at most 122 ([`MAX_FRAME`]).
//!
//! Lanes are named by their ids in the junction's description, as J2735 MAP names them by
//! `laneID` (the cross: incoming `H_kR` = `k`, outgoing `H_kL` = `4 + k`,
//! [`crate::junction::cross`]). Decoding does not know the junction: a receiver checks a decoded
//! frame against its own ([`Frame::fits`]: an id it does not have is
//! [`MessageError::UnknownLane`], two lanes without a movement between them
//! [`MessageError::NoMovement`], a held set with a lane it lacks [`MessageError::BadLaneSet`]).
//!
//! Five fields are not in the paper:
//! * `MSGENTER.junction`: the [`JunctionDigest`] of the junction description its sender holds.
//!   A receiver whose own differs ignores the frame ([`crate::Event::OtherJunction`]): two cars
//!   with different maps of one junction never agree, and each falls back to SD as if the other's
//!   frames were lost (`docs/PROTOCOL.md` §3).
//! * `slot`: the slot the frame was sent in. The paper's model delivers a frame in its own slot
//!   or not at all; a receiver now checks it and drops a frame of another slot (a delayed, stale
//!   or replayed one) as [`crate::Event::Stale`] (`docs/PROTOCOL.md` §13).
//! * `MSGACK.held`: the set of lanes whose `MSGENTER`s the sender holds. A receiver counts an
//!   `MSGACK` only if `held` equals its own set, which makes the agreement property hold even
//!   when cars' competitor sets differ (`docs/PROTOCOL.md`, "ACK carries the held set").
//! * `MSGACK.digest`: the [`HeldDigest`] of the held `MSGENTER`s' contents, so that two cars
//!   complete a round only on byte-identical `MSGENTER` sets ([`crate::wire::held_digest`]).
//! * the seal: with [`crate::rules::Rules::signed_frames`], the sender's ECDSA P-256 signature over the
//!   frame (its slot and both messages) follows it on the air ([`Sealed`], [`crate::wire::auth`]).
//!
//! Decoding never panics: every malformed input maps to a [`MessageError`].

use crate::junction::cross;
use crate::junction::geometry::Route;
use crate::junction::model::MovementId;
pub use crate::junction::model::{JunctionDigest, LaneId, LaneSet};
use crate::junction::view::JunctionView;
use core::fmt;
use serde::{Deserialize, Serialize};

/// Protocol version carried in the first byte of every frame.
pub const PROTOCOL_VERSION: u8 = 4;

/// Largest encoded frame in bytes; decoding rejects longer input as [`MessageError::Oversize`].
pub const MAX_FRAME: usize = 122;

/// Largest possible postcard encoding of a [`Frame`] (computed from the layout above).
pub const FRAME_MAX_ENCODED: usize = UNSIGNED_FRAME_MAX_ENCODED + SIGNATURE_LEN;
/// Largest unsigned frame (no seal): what the paper's protocol puts on the air.
pub const UNSIGNED_FRAME_MAX_ENCODED: usize =
    1 + 5 + 5 + 1 + MSG_ENTER_MAX_ENCODED + 1 + MSG_ACK_MAX_ENCODED;
/// Largest possible encoding of a [`MsgEnter`]: varint UID (5) + the message type + two lane
/// ids + the junction digest + `f32`.
pub const MSG_ENTER_MAX_ENCODED: usize = 5 + 1 + 1 + 1 + JUNCTION_DIGEST_LEN + 4;
/// Largest possible encoding of a [`MsgAck`]: varint UID (5) + enum + varint `u16` lane set +
/// digest.
pub const MSG_ACK_MAX_ENCODED: usize = 5 + 1 + 3 + HELD_DIGEST_LEN;
/// Bytes of a [`JunctionDigest`] on the wire.
pub const JUNCTION_DIGEST_LEN: usize = 8;

const _: () = assert!(
    FRAME_MAX_ENCODED <= MAX_FRAME,
    "MAX_FRAME must hold the largest frame"
);
const _: () = assert!(
    MSG_ENTER_MAX_ENCODED <= 20,
    "MSGENTER must stay within 20 bytes"
);

/// Bytes of a [`HeldDigest`] on the wire.
pub const HELD_DIGEST_LEN: usize = 16;

/// The 128-bit digest of a set of held `MSGENTER`s that an `MSGACK` certifies; computed by
/// [`HeldDigest::of`] ([`crate::wire::held_digest`]).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct HeldDigest(pub [u8; HELD_DIGEST_LEN]);

/// Bytes of a [`Signature`] on the wire.
pub const SIGNATURE_LEN: usize = 64;

/// An ECDSA P-256 signature `(r, s)`, big-endian (the fixed-size form of SEC 1 / IEEE 1609.2);
/// made and checked by a [`crate::wire::auth::Authenticator`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Signature {
    /// `r`.
    pub r: [u8; 32],
    /// `s`.
    pub s: [u8; 32],
}

impl Signature {
    /// The 64 bytes `r ‖ s`.
    pub fn to_bytes(&self) -> [u8; SIGNATURE_LEN] {
        let mut out = [0u8; SIGNATURE_LEN];
        for (o, b) in out.iter_mut().zip(self.r.iter().chain(self.s.iter())) {
            *o = *b;
        }
        out
    }

    /// From the 64 bytes `r ‖ s`.
    pub fn from_bytes(bytes: &[u8; SIGNATURE_LEN]) -> Signature {
        let mut sig = Signature {
            r: [0; 32],
            s: [0; 32],
        };
        for (o, b) in sig.r.iter_mut().chain(sig.s.iter_mut()).zip(bytes.iter()) {
            *o = *b;
        }
        sig
    }
}

/// `MSGTYPE ∈ {'ENTER', 'ACK'}` (paper Sec. III-B).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum MsgType {
    /// `'ENTER'`.
    Enter,
    /// `'ACK'`.
    Ack,
}

/// `MSGENTER_j = {UID_j, MSGTYPE_j, CLANE_j, NLANE_j, τ_MTI,j}` (paper Sec. III-B), plus the
/// digest of the junction its sender holds. `CLANE` and `NLANE` are lane ids in the junction's
/// description (on the cross [`cross::incoming_id`], [`cross::outgoing_id`]), as J2735 MAP names
/// lanes by `laneID` / `connectsTo`: the movement is the one between them. Decoding does not
/// know the junction; a receiver checks the movement against its own ([`Frame::fits`]).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct MsgEnter {
    /// `UID_j`.
    pub uid: u32,
    /// Always [`MsgType::Enter`]; anything else is rejected on decode.
    pub msg_type: MsgType,
    /// `CLANE_j`: the id of the sender's incoming lane.
    pub from: LaneId,
    /// `NLANE_j`: the id of its outgoing lane.
    pub to: LaneId,
    /// The digest of the junction description the sender holds ([`JunctionDigest`]); a
    /// receiver holding another ignores the frame ([`crate::Event::OtherJunction`]).
    pub junction: JunctionDigest,
    /// `τ_MTI,j` in seconds (eq. (3)); finite and non-negative.
    pub tau_mti: f32,
}

impl MsgEnter {
    /// A well-formed `MSGENTER` for `uid` on the movement from lane `from` to lane `to` (ids) of
    /// the junction `junction` with mean time to intersection `tau_mti`.
    pub fn new(
        uid: u32,
        (from, to): (LaneId, LaneId),
        junction: JunctionDigest,
        tau_mti: f32,
    ) -> Result<MsgEnter, MessageError> {
        let m = MsgEnter {
            uid,
            msg_type: MsgType::Enter,
            from,
            to,
            junction,
            tau_mti,
        };
        m.validate()?;
        Ok(m)
    }

    /// Feeds every field into `h` ([`crate::wire::digest`]).
    pub fn write_digest<H: core::hash::Hasher>(&self, h: &mut H) {
        h.write_u32(self.uid);
        h.write_u8(self.msg_type as u8);
        h.write_u8(self.from.0);
        h.write_u8(self.to.0);
        h.write(&self.junction.0);
        crate::wire::digest::write_f32(h, self.tau_mti);
    }

    /// The route of the paper's cross that the message names, if it names one.
    pub fn cross_route(&self) -> Option<Route> {
        let (from, to) = (
            cross::incoming_arm(self.from)?,
            cross::outgoing_arm(self.to)?,
        );
        Route::new(from, to).ok()
    }

    /// Checks the invariants a decoded message must satisfy.
    pub fn validate(&self) -> Result<(), MessageError> {
        if self.msg_type != MsgType::Enter {
            return Err(MessageError::WrongMsgType);
        }
        if !self.tau_mti.is_finite() {
            return Err(MessageError::NonFiniteTau);
        }
        if self.tau_mti < 0.0 {
            return Err(MessageError::NegativeTau);
        }
        Ok(())
    }
}

/// `MSGACK_j = {UID_j, MSGTYPE_j}` (paper Sec. III-B) plus `held`, the lanes whose `MSGENTER`s
/// the sender holds, and `digest`, what they contain (our additions; see the module docs).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct MsgAck {
    /// `UID_j`.
    pub uid: u32,
    /// Always [`MsgType::Ack`]; anything else is rejected on decode.
    pub msg_type: MsgType,
    /// Incoming lanes (including the sender's own) whose `MSGENTER`s the sender holds.
    pub held: LaneSet,
    /// The digest of the `MSGENTER`s the sender holds, its own included.
    pub digest: HeldDigest,
}

impl MsgAck {
    /// A well-formed `MSGACK` certifying the lanes `held` with contents `digest`.
    pub fn new(uid: u32, held: LaneSet, digest: HeldDigest) -> MsgAck {
        MsgAck {
            uid,
            msg_type: MsgType::Ack,
            held,
            digest,
        }
    }

    /// Feeds every field into `h` ([`crate::wire::digest`]).
    pub fn write_digest<H: core::hash::Hasher>(&self, h: &mut H) {
        h.write_u32(self.uid);
        h.write_u8(self.msg_type as u8);
        h.write_u16(self.held.bits());
        h.write(&self.digest.0);
    }

    /// True if this `MSGACK` certifies what `other` certifies: the same held lanes and, with
    /// `contents` ([`crate::rules::Rules::content_acks`]), the same `MSGENTER` contents.
    pub fn certifies_same(&self, other: &MsgAck, contents: bool) -> bool {
        self.held == other.held && (!contents || self.digest == other.digest)
    }
}

/// One car's broadcast in one slot: the sender, a protocol version, and at most one `MSGENTER`
/// and one `MSGACK` (the paper's "send both", Sec. IV-B).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Frame {
    /// Must equal [`PROTOCOL_VERSION`].
    pub version: u8,
    /// UID of the sending car; must equal the UID inside each message.
    pub sender: u32,
    /// The slot the frame is sent in (its receivers read it in the next slot).
    pub slot: u32,
    /// The sender's `MSGENTER`, if it sends one this slot.
    pub enter: Option<MsgEnter>,
    /// The sender's `MSGACK`, if it sends one this slot.
    pub ack: Option<MsgAck>,
}

/// A [`Frame`] that passed [`Frame::validate`]: what the controller sends. Only
/// [`ValidFrame::new`] makes one, so its encoding ([`ValidFrame::encode_sealed`]) need not check
/// it again on the way to the radio.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct ValidFrame(Frame);

impl ValidFrame {
    /// `frame` if it is valid, else why not.
    pub fn new(frame: Frame) -> Result<ValidFrame, MessageError> {
        frame.validate()?;
        Ok(ValidFrame(frame))
    }

    /// Decodes a frame from exactly `bytes` ([`Frame::decode`], which validates it).
    pub fn decode(bytes: &[u8]) -> Result<ValidFrame, MessageError> {
        Frame::decode(bytes).map(ValidFrame)
    }

    /// Its canonical bytes followed by `seal`, as [`Sealed::encode`] writes them, without
    /// validating again. Every frame fits [`MAX_FRAME`] with its seal (the compile-time layout
    /// below), so this is `None` never in practice.
    pub fn encode_sealed(&self, seal: Option<&Signature>) -> Option<heapless::Vec<u8, MAX_FRAME>> {
        let mut buf = [0u8; MAX_FRAME];
        let n = postcard::to_slice(&self.0, &mut buf).ok()?.len();
        let end = match seal {
            Some(sig) => {
                let end = n + SIGNATURE_LEN;
                buf.get_mut(n..end)?.copy_from_slice(&sig.to_bytes());
                end
            }
            None => n,
        };
        heapless::Vec::from_slice(buf.get(..end)?).ok()
    }
}

impl core::ops::Deref for ValidFrame {
    type Target = Frame;
    fn deref(&self) -> &Frame {
        &self.0
    }
}

/// A frame as it goes on the air: the [`Frame`]'s encoding, followed, with signed frames, by its
/// sender's 64-byte signature over it ([`crate::rules::Rules::signed_frames`],
/// [`crate::wire::auth::frame_tbs`]). The seal is outside the signed bytes and outside the `Frame`, so
/// an unsigned frame is byte for byte what it was before signing existed (but for the version).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sealed {
    /// The frame.
    pub frame: Frame,
    /// Its sender's signature, if frames are signed.
    pub seal: Option<Signature>,
}

/// Everything that can be wrong with a frame, on encode or decode.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum MessageError {
    /// The input ends before the frame does.
    Truncated,
    /// Bytes remain after a complete frame.
    TrailingBytes,
    /// The input is longer than [`MAX_FRAME`].
    Oversize,
    /// The first byte is not [`PROTOCOL_VERSION`] (the byte found).
    BadVersion(u8),
    /// An enum discriminant (the message type) out of range.
    BadEnum,
    /// An `Option` tag other than 0 or 1.
    BadOption,
    /// A malformed varint.
    BadVarint,
    /// Any other postcard decoding error.
    Malformed,
    /// `τ_MTI` is NaN or infinite.
    NonFiniteTau,
    /// `τ_MTI` is negative.
    NegativeTau,
    /// A message carries the other message's `MSGTYPE`.
    WrongMsgType,
    /// A message's UID differs from the frame's sender.
    UidMismatch,
    /// The `held` lane set names a lane the receiver's junction does not have ([`Frame::fits`]).
    BadLaneSet,
    /// `CLANE` or `NLANE` is an id no incoming (respectively outgoing) lane of the receiver's
    /// junction has ([`Frame::fits`]).
    UnknownLane(LaneId),
    /// `CLANE` and `NLANE` are lanes of the receiver's junction with no movement between them
    /// (a U-turn on the paper's cross, [`Frame::fits`]).
    NoMovement {
        /// `CLANE`.
        from: LaneId,
        /// `NLANE`.
        to: LaneId,
    },
    /// A frame with neither message.
    Empty,

    /// The output buffer is too small to encode the frame.
    BufferTooSmall,
    /// The bytes decode, but are not the frame's own encoding (an overlong varint such as
    /// `0x85 0x00` for 5): a frame has exactly one valid byte string, so two receivers, a digest
    /// or a signature can never see two spellings of one frame.
    NonCanonical,
}

impl fmt::Display for MessageError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            MessageError::Truncated => write!(f, "frame truncated"),
            MessageError::TrailingBytes => write!(f, "trailing bytes after frame"),
            MessageError::Oversize => write!(f, "frame longer than {MAX_FRAME} bytes"),
            MessageError::BadVersion(v) => {
                write!(f, "protocol version {v}, expected {PROTOCOL_VERSION}")
            }
            MessageError::BadEnum => write!(f, "enum discriminant out of range"),
            MessageError::BadOption => write!(f, "bad option tag"),
            MessageError::BadVarint => write!(f, "malformed varint"),
            MessageError::Malformed => write!(f, "malformed frame"),
            MessageError::NonFiniteTau => write!(f, "tau_MTI is not finite"),
            MessageError::NegativeTau => write!(f, "tau_MTI is negative"),
            MessageError::WrongMsgType => write!(f, "message carries the wrong MSGTYPE"),
            MessageError::UidMismatch => write!(f, "message UID differs from the frame sender"),
            MessageError::BadLaneSet => {
                write!(f, "lane set names a lane the junction does not have")
            }
            MessageError::UnknownLane(id) => write!(f, "the junction has no such {id}"),
            MessageError::NoMovement { from, to } => {
                write!(f, "no movement from {from} to {to} at the junction")
            }
            MessageError::Empty => write!(f, "frame carries no message"),
            MessageError::BufferTooSmall => write!(f, "output buffer too small"),
            MessageError::NonCanonical => write!(f, "frame not in its canonical encoding"),
        }
    }
}

impl core::error::Error for MessageError {}

fn map_postcard(e: postcard::Error) -> MessageError {
    use postcard::Error as E;
    match e {
        E::DeserializeUnexpectedEnd => MessageError::Truncated,
        // serde's derived enums report an unknown variant index as a custom error
        E::DeserializeBadEnum | E::SerdeDeCustom => MessageError::BadEnum,
        E::DeserializeBadOption => MessageError::BadOption,
        E::DeserializeBadVarint => MessageError::BadVarint,
        E::SerializeBufferFull => MessageError::BufferTooSmall,
        _ => MessageError::Malformed,
    }
}

impl Frame {
    /// A frame from `sender`, sent in `slot`, carrying the given messages.
    pub fn new(sender: u32, slot: u32, enter: Option<MsgEnter>, ack: Option<MsgAck>) -> Frame {
        Frame {
            version: PROTOCOL_VERSION,
            sender,
            slot,
            enter,
            ack,
        }
    }

    /// This frame with `seal` after it.
    pub fn with_seal(self, seal: Option<Signature>) -> Sealed {
        Sealed { frame: self, seal }
    }

    /// Checks every invariant of a frame (also applied to decoded frames).
    pub fn validate(&self) -> Result<(), MessageError> {
        if self.version != PROTOCOL_VERSION {
            return Err(MessageError::BadVersion(self.version));
        }
        if self.enter.is_none() && self.ack.is_none() {
            return Err(MessageError::Empty);
        }
        if let Some(e) = &self.enter {
            e.validate()?;
            if e.uid != self.sender {
                return Err(MessageError::UidMismatch);
            }
        }
        if let Some(a) = &self.ack {
            if a.msg_type != MsgType::Ack {
                return Err(MessageError::WrongMsgType);
            }
            if a.uid != self.sender {
                return Err(MessageError::UidMismatch);
            }
        }
        Ok(())
    }

    /// Checks a decoded frame against the receiver's junction `j` (decoding does not know it):
    /// an `MSGENTER` names a movement of `j` by its lane ids, an `MSGACK`'s held set only lanes
    /// of `j`. A frame that does not fit is dropped like one that does not decode. The junction
    /// digest is checked before, by the receiver ([`crate::Event::OtherJunction`]).
    ///
    /// Returns the `MSGENTER`'s movement, if the frame has one.
    pub fn fits(&self, j: &JunctionView) -> Result<Option<MovementId>, MessageError> {
        if let Some(a) = &self.ack {
            if !a.held.within(j.lane_count()) {
                return Err(MessageError::BadLaneSet);
            }
        }
        let Some(e) = &self.enter else {
            return Ok(None);
        };
        match j.movement_by_ids(e.from, e.to) {
            Some(m) => Ok(Some(m)),
            None if j.lane_of(e.from).is_none() => Err(MessageError::UnknownLane(e.from)),
            None if j.out_lane_of(e.to).is_none() => Err(MessageError::UnknownLane(e.to)),
            None => Err(MessageError::NoMovement {
                from: e.from,
                to: e.to,
            }),
        }
    }

    /// Encodes into `buf`, returning the used prefix. Validates first, so a frame that would be
    /// rejected by [`Frame::decode`] is never sent.
    pub fn encode<'b>(&self, buf: &'b mut [u8]) -> Result<&'b mut [u8], MessageError> {
        self.validate()?;
        postcard::to_slice(self, buf).map_err(map_postcard)
    }

    /// Encodes into a fixed-capacity vector of [`MAX_FRAME`] bytes.
    pub fn encode_vec(&self) -> Result<heapless::Vec<u8, MAX_FRAME>, MessageError> {
        let mut buf = [0u8; MAX_FRAME];
        let used = self.encode(&mut buf)?;
        heapless::Vec::from_slice(used).map_err(|_| MessageError::BufferTooSmall)
    }

    /// Decodes one frame from exactly `bytes` (a seal after it is allowed and dropped unchecked:
    /// a receiver that acts on frames decodes [`Sealed`] and verifies the seal), rejecting every
    /// malformed input with a typed error; only the canonical encoding (what [`Frame::encode`]
    /// writes) is accepted.
    pub fn decode(bytes: &[u8]) -> Result<Frame, MessageError> {
        Frame::decode_with_seal(bytes).map(|(f, _)| f)
    }

    /// Decodes a frame and borrows its seal, if any, from exactly `bytes`: after the frame come
    /// either no bytes or exactly [`SIGNATURE_LEN`] (anything else is
    /// [`MessageError::TrailingBytes`]). The seal is not checked here ([`crate::wire::auth`]); it stays
    /// in `bytes`, so the receive path copies no signature it does not verify.
    pub fn decode_with_seal(
        bytes: &[u8],
    ) -> Result<(Frame, Option<&[u8; SIGNATURE_LEN]>), MessageError> {
        if bytes.len() > MAX_FRAME {
            return Err(MessageError::Oversize);
        }
        match bytes.first() {
            None => return Err(MessageError::Truncated),
            Some(&v) if v != PROTOCOL_VERSION => return Err(MessageError::BadVersion(v)),
            Some(_) => {}
        }
        let (frame, rest): (Frame, &[u8]) =
            postcard::take_from_bytes(bytes).map_err(map_postcard)?;
        let seal = match <&[u8; SIGNATURE_LEN]>::try_from(rest) {
            Ok(sig) => Some(sig),
            Err(_) if rest.is_empty() => None,
            Err(_) => return Err(MessageError::TrailingBytes),
        };
        frame.validate()?;
        // validated above: the plain serializer gives the canonical bytes
        let body = bytes.len() - rest.len();
        let mut own = [0u8; UNSIGNED_FRAME_MAX_ENCODED];
        match postcard::to_slice(&frame, &mut own) {
            Ok(own) if Some(&*own) == bytes.get(..body) => Ok((frame, seal)),
            _ => Err(MessageError::NonCanonical),
        }
    }
}

impl Sealed {
    /// Encodes into `buf` (the frame, then the seal), returning the used prefix; validates first.
    pub fn encode<'b>(&self, buf: &'b mut [u8]) -> Result<&'b mut [u8], MessageError> {
        let n = self.frame.encode(buf)?.len();
        let Some(sig) = &self.seal else {
            return buf.get_mut(..n).ok_or(MessageError::BufferTooSmall);
        };
        let end = n + SIGNATURE_LEN;
        let tail = buf.get_mut(n..end).ok_or(MessageError::BufferTooSmall)?;
        tail.copy_from_slice(&sig.to_bytes());
        buf.get_mut(..end).ok_or(MessageError::BufferTooSmall)
    }

    /// Encodes into a fixed-capacity vector of [`MAX_FRAME`] bytes.
    pub fn encode_vec(&self) -> Result<heapless::Vec<u8, MAX_FRAME>, MessageError> {
        let mut buf = [0u8; MAX_FRAME];
        let used = self.encode(&mut buf)?;
        heapless::Vec::from_slice(used).map_err(|_| MessageError::BufferTooSmall)
    }

    /// Decodes a frame and its seal, if any, from exactly `bytes` ([`Frame::decode_with_seal`]).
    pub fn decode(bytes: &[u8]) -> Result<Sealed, MessageError> {
        let (frame, seal) = Frame::decode_with_seal(bytes)?;
        Ok(Sealed {
            frame,
            seal: seal.map(Signature::from_bytes),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::junction::geometry::Arm;
    use crate::junction::geometry::Turn;

    #[test]
    fn overlong_varints_are_rejected() {
        let f = Frame::new(
            5,
            9,
            None,
            Some(MsgAck::new(5, LaneSet::EMPTY, HeldDigest::default())),
        );
        let good = f.encode_vec().unwrap();
        assert_eq!(Frame::decode(&good), Ok(f));
        // the sender, 5, spelled as a two-byte varint
        assert_eq!(good[1], 5);
        assert_eq!(good[2], 9);
        let mut long: heapless::Vec<u8, MAX_FRAME> = heapless::Vec::new();
        long.extend_from_slice(&good[..1]).unwrap();
        long.extend_from_slice(&[0x85, 0x00]).unwrap();
        long.extend_from_slice(&good[2..]).unwrap();
        assert_eq!(Frame::decode(&long), Err(MessageError::NonCanonical));
    }

    fn route() -> Route {
        Route::with_turn(Arm::A2, Turn::Left)
    }

    fn full(uid: u32) -> Frame {
        Frame::new(
            uid,
            77,
            Some(
                MsgEnter::new(
                    uid,
                    crate::junction::cross::ids(route()),
                    crate::junction::cross::default_digest(),
                    3.25,
                )
                .unwrap(),
            ),
            Some(MsgAck::new(
                uid,
                crate::junction::cross::lanes_of(&[Arm::A2, Arm::A1]),
                HeldDigest([0xa5; 16]),
            )),
        )
    }

    fn enc(f: &Frame) -> heapless::Vec<u8, MAX_FRAME> {
        f.encode_vec().unwrap()
    }

    /// An `MSGENTER` and an `MSGACK` of `uid` on the cross.
    fn messages(uid: u32) -> (MsgEnter, MsgAck) {
        let e = MsgEnter::new(
            uid,
            crate::junction::cross::ids(route()),
            crate::junction::cross::default_digest(),
            12.5,
        );
        let held = crate::junction::cross::lanes_of(&[Arm::A4]);
        (e.unwrap(), MsgAck::new(uid, held, HeldDigest([7; 16])))
    }

    #[test]
    fn round_trips_every_shape() {
        for uid in [0, 1, 127, 128, 300_000, u32::MAX] {
            let (e, a) = messages(uid);
            for f in [
                Frame::new(uid, u32::MAX, Some(e), None),
                Frame::new(uid, 0, None, Some(a)),
                Frame::new(uid, 300, Some(e), Some(a)),
            ] {
                let bytes = enc(&f);
                assert_eq!(Frame::decode(&bytes).unwrap(), f);
            }
        }
    }

    /// A valid frame encodes at the edge without a second check to exactly what the checked
    /// encoder writes, with and without its seal; an invalid one is never a `ValidFrame`.
    #[test]
    fn valid_frames_encode_as_the_checked_encoder_does() {
        let sig = Signature::from_bytes(&[9; SIGNATURE_LEN]);
        for uid in [1, 300_000, u32::MAX] {
            let (e, a) = messages(uid);
            for f in [
                Frame::new(uid, u32::MAX, Some(e), None),
                Frame::new(uid, 300, Some(e), Some(a)),
            ] {
                let v = ValidFrame::new(f).unwrap();
                for seal in [None, Some(sig)] {
                    let want = f.with_seal(seal).encode_vec().unwrap();
                    assert_eq!(v.encode_sealed(seal.as_ref()), Some(want));
                }
                assert_eq!(ValidFrame::decode(&enc(&f)), Ok(v));
            }
        }
        let e = MsgEnter::new(
            4,
            crate::junction::cross::ids(route()),
            crate::junction::cross::default_digest(),
            1.0,
        )
        .unwrap();
        let not_its_own = Frame::new(5, 1, Some(e), None);
        assert_eq!(ValidFrame::new(not_its_own), Err(MessageError::UidMismatch));
    }

    #[test]
    fn wire_sizes() {
        let mut buf = [0u8; 64];
        let small = MsgEnter::new(
            7,
            crate::junction::cross::ids(route()),
            crate::junction::cross::default_digest(),
            1.0,
        )
        .unwrap();
        assert_eq!(postcard::to_slice(&small, &mut buf).unwrap().len(), 16);
        let big = MsgEnter::new(
            u32::MAX,
            crate::junction::cross::ids(route()),
            crate::junction::cross::default_digest(),
            1.0,
        )
        .unwrap();
        assert_eq!(postcard::to_slice(&big, &mut buf).unwrap().len(), 20);
        assert_eq!(
            postcard::to_slice(
                &MsgAck::new(7, LaneSet::EMPTY, HeldDigest::default()),
                &mut buf
            )
            .unwrap()
            .len(),
            19
        );
        assert_eq!(
            postcard::to_slice(
                &MsgAck::new((1 << 28) - 1, LaneSet::EMPTY, HeldDigest::default()),
                &mut buf
            )
            .unwrap()
            .len(),
            22
        );
        assert_eq!(
            postcard::to_slice(
                &MsgAck::new(u32::MAX, LaneSet::EMPTY, HeldDigest::default()),
                &mut buf
            )
            .unwrap()
            .len(),
            23
        );
        // version, sender, slot 77, tag, MSGENTER, tag, MSGACK
        assert_eq!(enc(&full(7)).len(), 1 + 1 + 1 + 1 + 16 + 1 + 19);
        // the widest: every varint at its longest, the lane set of sixteen lanes (a bound for
        // any junction; the cross's four fit one byte)
        let mut widest = Frame {
            slot: u32::MAX,
            ..full(u32::MAX)
        };
        if let Some(a) = widest.ack.as_mut() {
            a.held = LaneSet(u16::MAX);
        }
        let mut wide = [0u8; 2 * MAX_FRAME];
        assert_eq!(
            postcard::to_slice(&widest, &mut wide).unwrap().len(),
            UNSIGNED_FRAME_MAX_ENCODED
        );
        let sig = Signature {
            r: [1; 32],
            s: [2; 32],
        };
        let sealed = |f: Frame| f.with_seal(Some(sig)).encode_vec().unwrap();
        // on the cross the lane set fits one byte: its widest signed frame is two bytes short
        if let Some(a) = widest.ack.as_mut() {
            a.held = LaneSet(0x0f);
        }
        assert_eq!(sealed(widest).len(), FRAME_MAX_ENCODED - 2);
        // a signed two-car frame: 40 bytes of messages and 64 of signature
        assert_eq!(sealed(full(7)).len(), 40 + 64);
        let back = Sealed::decode(&sealed(full(7))).unwrap();
        assert_eq!(back, full(7).with_seal(Some(sig)));
        // the seal is not part of the frame; 1..63 or 65 bytes after it are not a seal
        assert_eq!(Frame::decode(&sealed(full(7))), Ok(full(7)));
        let mut long = std::vec::Vec::from(sealed(full(7)).as_slice());
        long.push(0);
        assert_eq!(Sealed::decode(&long), Err(MessageError::TrailingBytes));
        long.truncate(long.len() - 2);
        assert_eq!(Sealed::decode(&long), Err(MessageError::TrailingBytes));
        let bytes = Signature::from_bytes(&[3; SIGNATURE_LEN]).to_bytes();
        assert_eq!(bytes, [3; SIGNATURE_LEN]);
    }

    #[test]
    fn every_truncation_is_rejected() {
        let bytes = enc(&full(300));
        for n in 0..bytes.len() {
            assert_eq!(
                Frame::decode(&bytes[..n]),
                Err(MessageError::Truncated),
                "prefix {n}"
            );
        }
    }

    #[test]
    fn trailing_and_oversize_are_rejected() {
        let mut bytes = std::vec::Vec::from(enc(&full(5)).as_slice());
        bytes.push(0);
        assert_eq!(Frame::decode(&bytes), Err(MessageError::TrailingBytes));
        let long = [PROTOCOL_VERSION; MAX_FRAME + 1];
        assert_eq!(Frame::decode(&long), Err(MessageError::Oversize));
    }

    #[test]
    fn bad_version_enum_option_varint() {
        let mut bytes = enc(&full(5));
        bytes[0] = 9;
        assert_eq!(Frame::decode(&bytes), Err(MessageError::BadVersion(9)));
        // [ver, sender, slot, tag, uid, msg_type, from, to, junction x8, tau x4, tag, uid,
        //  msg_type, held, digest x16]
        let good = enc(&full(5));
        let mut b = good.clone();
        b[5] = 7; // msg_type discriminant
        assert_eq!(Frame::decode(&b), Err(MessageError::BadEnum));
        // lane ids decode whatever they are: the receiver's junction judges them
        // (`a_frame_fits_the_junction_or_names_what_does_not`)
        let mut b = good.clone();
        b[6] = 9;
        assert!(Frame::decode(&b).is_ok());
        let mut b = good.clone();
        b[3] = 2; // option tag
        assert_eq!(Frame::decode(&b), Err(MessageError::BadOption));
        let b = [PROTOCOL_VERSION, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0];
        assert_eq!(Frame::decode(&b), Err(MessageError::BadVarint));
    }

    #[test]
    fn semantic_errors() {
        let mut f = full(5);
        f.enter.as_mut().unwrap().tau_mti = f32::NAN;
        assert_eq!(f.encode_vec(), Err(MessageError::NonFiniteTau));
        // bypass encode-side validation to put bad values on the wire
        let raw =
            |f: &Frame| -> heapless::Vec<u8, 64> { postcard::heapless_v0_9::to_vec(f).unwrap() };
        for (tau, err) in [
            (f32::NAN, MessageError::NonFiniteTau),
            (f32::INFINITY, MessageError::NonFiniteTau),
            (f32::NEG_INFINITY, MessageError::NonFiniteTau),
            (-1.0, MessageError::NegativeTau),
        ] {
            let mut f = full(5);
            f.enter.as_mut().unwrap().tau_mti = tau;
            assert_eq!(Frame::decode(&raw(&f)), Err(err));
        }
        let mut f = full(5);
        f.enter.as_mut().unwrap().msg_type = MsgType::Ack;
        assert_eq!(Frame::decode(&raw(&f)), Err(MessageError::WrongMsgType));
        let mut f = full(5);
        f.ack.as_mut().unwrap().msg_type = MsgType::Enter;
        assert_eq!(Frame::decode(&raw(&f)), Err(MessageError::WrongMsgType));
        let mut f = full(5);
        f.ack.as_mut().unwrap().uid = 6;
        assert_eq!(Frame::decode(&raw(&f)), Err(MessageError::UidMismatch));
        let mut f = full(5);
        f.enter.as_mut().unwrap().uid = 6;
        assert_eq!(Frame::decode(&raw(&f)), Err(MessageError::UidMismatch));
        let f = Frame::new(5, 1, None, None);
        assert_eq!(Frame::decode(&raw(&f)), Err(MessageError::Empty));
        let mut small = [0u8; 4];
        assert_eq!(
            full(5).encode(&mut small),
            Err(MessageError::BufferTooSmall)
        );
    }

    /// Decoding does not know the junction; the receiver's check does: lane ids it lacks, two
    /// lanes without a movement, a held lane it lacks.
    #[test]
    fn a_frame_fits_the_junction_or_names_what_does_not() {
        let cross = JunctionView::cross(route(), 3.5);
        let m = crate::junction::cross::movement(route());
        assert_eq!(full(5).fits(&cross), Ok(Some(m)));
        let with = |change: fn(&mut Frame)| {
            let mut f = full(5);
            change(&mut f);
            // every one still decodes: the wire does not know the junction
            assert_eq!(Frame::decode(&enc(&f)), Ok(f));
            f.fits(&cross)
        };
        assert_eq!(
            with(|f| f.ack.as_mut().unwrap().held = LaneSet(0x10)),
            Err(MessageError::BadLaneSet)
        );
        assert_eq!(
            with(|f| f.enter.as_mut().unwrap().from = LaneId(9)),
            Err(MessageError::UnknownLane(LaneId(9)))
        );
        // an incoming lane's id as NLANE
        assert_eq!(
            with(|f| f.enter.as_mut().unwrap().to = LaneId(1)),
            Err(MessageError::UnknownLane(LaneId(1)))
        );
        // from A2's lane (2) back onto A2's outgoing lane (6): a U-turn
        assert_eq!(
            with(|f| f.enter.as_mut().unwrap().to = LaneId(6)),
            Err(MessageError::NoMovement {
                from: LaneId(2),
                to: LaneId(6)
            })
        );
    }

    #[test]
    fn decode_never_panics_on_any_short_input() {
        // exhaustive over all 1- and 2-byte inputs, plus single-byte corruptions of a valid frame
        for a in 0..=255u8 {
            let _ = Frame::decode(&[a]);
            for b in 0..=255u8 {
                let _ = Frame::decode(&[a, b]);
            }
        }
        let good = enc(&full(1234));
        for i in 0..good.len() {
            for v in 0..=255u8 {
                let mut b = good.clone();
                b[i] = v;
                if let Ok(f) = Frame::decode(&b) {
                    assert!(f.validate().is_ok());
                }
            }
        }
    }
}
