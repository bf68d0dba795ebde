//! Conformance vectors: one car's every slot of a simulated run — inputs (sensor frame, received
//! frame bytes) and expected outputs (sent bytes, acceleration, mode, phase) — so that another
//! build of this core (the firmware on the MCU) can replay them and prove it decides exactly as
//! the host did.
//!
//! A vector is a postcard [`VectorHeader`] followed by `slots` postcard [`SlotRecord`]s,
//! concatenated. [`Replay`] reads and checks one record at a time with fixed capacity and no
//! allocation, so it runs from flash on a small MCU.
//!
//! A vector of a run with signed frames ([`crate::rules::Rules::signed_frames`], `docs/SECURITY.md`) carries
//! the keys its car's step needs ([`VectorKeys`]): its own private scalar and the public keys
//! of the cars whose certificates it had admitted. Its records hold the frames as they went on
//! the air, seals included, so a replay that matches bit for bit has verified every peer's
//! signature the host verified (a frame that fails is dropped unread and the outputs would
//! differ) and signed every frame exactly as the host did (RFC 6979: deterministic). The
//! certificate checks themselves (the anchor's signature, validity, revocation) are the
//! keyring's, done before the slot loop; the vector holds their outcome.

use crate::controller::{Controller, ControllerError, Mode, Phase};
use crate::junction::geometry::{Arm, Route};
use crate::params::Params;
use crate::perceive::sensor::{DetectedCar, FrontObstacle, OwnMeasurement, SensorFrame};
use crate::wire::auth::{Authenticator, Unsigned};
use crate::wire::message::MAX_FRAME;
use core::fmt;
use serde::{Deserialize, Serialize};

/// Version of the vector format (2: the header carries the keys of a signed run; 3: its frames
/// are of wire version 4, lanes by id and the junction's digest in every `MSGENTER`; 4: the
/// header's `Params` carry the follow-in-order and confirmed-tracks switches,
/// [`crate::rules::Rules::follow_in_order`], [`crate::rules::Rules::confirmed_tracks`]).
pub const VECTOR_VERSION: u8 = 4;
/// Most detected cars one record holds.
pub const MAX_OTHERS: usize = 8;
/// Most received frames one record holds.
pub const MAX_RX: usize = 4;
/// Most peers' keys a signed vector holds.
pub const MAX_KEYS: usize = 8;

/// A peer's P-256 public key as its affine coordinates, big-endian (SEC 1 uncompressed without
/// the `04` prefix: a verifier need not decompress points).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct PeerKey {
    /// The UID its certificate binds it to.
    pub uid: u32,
    /// `x`.
    pub x: [u8; 32],
    /// `y`.
    pub y: [u8; 32],
}

/// Bytes of one [`PeerKey`] in [`VectorKeys`]: the UID (little-endian), `x` and `y`.
pub const PEER_KEY_LEN: usize = 4 + 32 + 32;

impl PeerKey {
    /// The SEC 1 uncompressed encoding `04 ‖ x ‖ y`.
    pub fn to_uncompressed(&self) -> [u8; 65] {
        let mut out = [4u8; 65];
        for (o, b) in out
            .iter_mut()
            .skip(1)
            .zip(self.x.iter().chain(self.y.iter()))
        {
            *o = *b;
        }
        out
    }

    fn from_bytes(b: &[u8]) -> Option<PeerKey> {
        let mut k = PeerKey {
            uid: u32::from_le_bytes(b.get(..4)?.try_into().ok()?),
            x: [0; 32],
            y: [0; 32],
        };
        k.x.copy_from_slice(b.get(4..36)?);
        k.y.copy_from_slice(b.get(36..PEER_KEY_LEN)?);
        Some(k)
    }

    fn write(&self, out: &mut [u8]) -> Option<()> {
        out.get_mut(..4)?.copy_from_slice(&self.uid.to_le_bytes());
        out.get_mut(4..36)?.copy_from_slice(&self.x);
        out.get_mut(36..PEER_KEY_LEN)?.copy_from_slice(&self.y);
        Some(())
    }
}

/// The keys of a signed vector's car, as the header carries them: its private scalar
/// (big-endian, 32 bytes), then one [`PeerKey`] ([`PEER_KEY_LEN`] bytes) per car whose
/// certificate it admitted. Test keys of a simulated run (derived from its seed), never a real
/// car's. Kept as the header's bytes and read in place, so that an image decodes no more than it
/// uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct VectorKeys<'a> {
    bytes: &'a [u8],
}

/// Most bytes of [`VectorKeys`]: the secret and [`MAX_KEYS`] peers.
pub const VECTOR_KEYS_MAX: usize = 32 + MAX_KEYS * PEER_KEY_LEN;

impl<'a> VectorKeys<'a> {
    /// The keys in `bytes`; `None` unless it is a secret and whole peer keys, at most
    /// [`MAX_KEYS`] of them.
    pub fn parse(bytes: &'a [u8]) -> Option<VectorKeys<'a>> {
        let peers = bytes.len().checked_sub(32)?;
        (peers % PEER_KEY_LEN == 0 && peers / PEER_KEY_LEN <= MAX_KEYS)
            .then_some(VectorKeys { bytes })
    }

    /// The car's private scalar, big-endian.
    pub fn secret(&self) -> [u8; 32] {
        let mut s = [0u8; 32];
        if let Some(b) = self.bytes.get(..32) {
            s.copy_from_slice(b);
        }
        s
    }

    /// The peers' keys.
    pub fn peers(&self) -> impl Iterator<Item = PeerKey> + 'a {
        self.bytes
            .get(32..)
            .unwrap_or(&[])
            .chunks_exact(PEER_KEY_LEN)
            .filter_map(PeerKey::from_bytes)
    }

    /// Writes `secret` and `peers` into `out` (host side); the number of bytes, or `None` if
    /// they do not fit in `out` or exceed [`MAX_KEYS`].
    pub fn encode(secret: &[u8; 32], peers: &[PeerKey], out: &mut [u8]) -> Option<usize> {
        if peers.len() > MAX_KEYS {
            return None;
        }
        out.get_mut(..32)?.copy_from_slice(secret);
        for (i, p) in peers.iter().enumerate() {
            p.write(out.get_mut(32 + i * PEER_KEY_LEN..)?)?;
        }
        Some(32 + peers.len() * PEER_KEY_LEN)
    }
}

/// What the vector is about.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct VectorHeader<'a> {
    /// [`VECTOR_VERSION`].
    pub version: u8,
    /// The car's UID.
    pub uid: u32,
    /// Its incoming arm.
    pub clane: Arm,
    /// Its outgoing arm.
    pub nlane: Arm,
    /// The parameters its controller ran with.
    pub params: Params,
    /// Number of records that follow.
    pub slots: u32,
    /// With signed frames: the keys its step signs and verifies with, as bytes
    /// ([`VectorHeader::keys`] reads them).
    #[serde(borrow)]
    pub key_bytes: Option<&'a [u8]>,
}

impl<'a> VectorHeader<'a> {
    /// The keys of a signed vector: `None` for an unsigned one, `Some(Err)` if the bytes are not
    /// keys.
    pub fn keys(&self) -> Option<Result<VectorKeys<'a>, VectorError>> {
        self.key_bytes
            .map(|b| VectorKeys::parse(b).ok_or(VectorError::Malformed))
    }
}

/// One slot: the inputs of `Controller::step` and what it returned on the host.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct SlotRecord {
    /// Slot index.
    pub slot: u32,
    /// Own measurements.
    pub own: OwnMeasurement,
    /// Obstacle ahead.
    pub front: Option<FrontObstacle>,
    /// Detected cars.
    pub others: heapless::Vec<DetectedCar, MAX_OTHERS>,
    /// Frames received during the previous slot.
    pub rx: heapless::Vec<heapless::Vec<u8, MAX_FRAME>, MAX_RX>,
    /// Expected frame sent.
    pub tx: Option<heapless::Vec<u8, MAX_FRAME>>,
    /// Expected acceleration command, as IEEE-754 bits (compared bit for bit).
    pub accel_bits: u32,
    /// Expected mode.
    pub mode: Mode,
    /// Expected phase.
    pub phase: Phase,
}

/// Why a vector could not be replayed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum VectorError {
    /// The bytes do not decode as a vector.
    Malformed,
    /// Another format version.
    Version(u8),
    /// The controller could not be built from the header.
    Controller(ControllerError),
    /// Fewer records than the header says.
    Truncated,
    /// Bytes left after the last record.
    Trailing,
}

impl fmt::Display for VectorError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            VectorError::Malformed => write!(f, "malformed vector"),
            VectorError::Version(v) => {
                write!(f, "vector format version {v}, expected {VECTOR_VERSION}")
            }
            VectorError::Controller(e) => write!(f, "controller: {e}"),
            VectorError::Truncated => write!(f, "vector truncated"),
            VectorError::Trailing => write!(f, "bytes after the last record"),
        }
    }
}

impl core::error::Error for VectorError {}

/// How one replayed slot compared.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct SlotCheck {
    /// Sent bytes differ.
    pub tx: bool,
    /// Acceleration bits differ.
    pub accel: bool,
    /// Mode differs.
    pub mode: bool,
    /// Phase differs.
    pub phase: bool,
}

impl SlotCheck {
    /// True if everything matched.
    pub fn ok(&self) -> bool {
        !(self.tx || self.accel || self.mode || self.phase)
    }
}

/// Appends the postcard encoding of `v` to `out` (host side).
pub fn encode_into<T: Serialize>(v: &T, out: &mut [u8]) -> Result<usize, VectorError> {
    postcard::to_slice(v, out)
        .map(|b| b.len())
        .map_err(|_| VectorError::Malformed)
}

/// Reads a vector's header and then its records, of any format version whose layout is this
/// one's (versions 2 and 3 differ only in the frame bytes they hold): what a comparison of two
/// vectors reads (`ftic-sim vector-diff`); [`Replay`] checks the version.
pub fn read(bytes: &[u8]) -> Result<(VectorHeader<'_>, Records<'_>), VectorError> {
    let (header, rest): (VectorHeader<'_>, _) =
        postcard::take_from_bytes(bytes).map_err(|_| VectorError::Malformed)?;
    let records = Records {
        rest,
        left: header.slots,
    };
    Ok((header, records))
}

/// The records of a vector, in order ([`read`]).
pub struct Records<'v> {
    rest: &'v [u8],
    left: u32,
}

impl Iterator for Records<'_> {
    type Item = Result<SlotRecord, VectorError>;

    fn next(&mut self) -> Option<Self::Item> {
        if self.left == 0 {
            return (!self.rest.is_empty()).then_some(Err(VectorError::Trailing));
        }
        match postcard::take_from_bytes(self.rest) {
            Ok((rec, rest)) => {
                self.rest = rest;
                self.left -= 1;
                Some(Ok(rec))
            }
            Err(_) => {
                self.left = 0;
                self.rest = &[];
                Some(Err(VectorError::Truncated))
            }
        }
    }
}

/// A replay of one vector through a fresh controller with room for `N` competitors.
pub struct Replay<'v, const N: usize> {
    records: Records<'v>,
    /// The vector's header.
    pub header: VectorHeader<'v>,
    /// The controller under test.
    pub controller: Controller<N>,
}

impl<'v, const N: usize> Replay<'v, N> {
    /// Reads the header and builds the controller.
    pub fn new(bytes: &'v [u8]) -> Result<Self, VectorError> {
        let (header, records) = read(bytes)?;
        if header.version != VECTOR_VERSION {
            return Err(VectorError::Version(header.version));
        }
        let route = Route::new(header.clane, header.nlane).map_err(|_| VectorError::Malformed)?;
        let controller =
            Controller::new(header.uid, route, header.params).map_err(VectorError::Controller)?;
        Ok(Replay {
            records,
            header,
            controller,
        })
    }

    /// Replays the next record unsigned; `None` when all are done (`Err(Trailing)` if bytes
    /// remain).
    pub fn next_slot(&mut self) -> Option<Result<(u32, SlotCheck), VectorError>> {
        self.next_slot_with(&mut Unsigned)
    }

    /// Replays the next record, signing and verifying with `auth` (built from
    /// [`VectorHeader::keys`] for a signed vector).
    pub fn next_slot_with<A: Authenticator + ?Sized>(
        &mut self,
        auth: &mut A,
    ) -> Option<Result<(u32, SlotCheck), VectorError>> {
        Some(match self.records.next()? {
            Ok(rec) => Ok((rec.slot, self.check_with(&rec, auth))),
            Err(e) => Err(e),
        })
    }

    /// Steps the controller with `rec`'s inputs, unsigned, and compares with its outputs.
    pub fn check(&mut self, rec: &SlotRecord) -> SlotCheck {
        self.check_with(rec, &mut Unsigned)
    }

    /// Steps the controller with `rec`'s inputs and `auth`, and compares with its outputs.
    pub fn check_with<A: Authenticator + ?Sized>(
        &mut self,
        rec: &SlotRecord,
        auth: &mut A,
    ) -> SlotCheck {
        let mut rx: heapless::Vec<&[u8], MAX_RX> = heapless::Vec::new();
        for b in rec.rx.iter() {
            let _ = rx.push(b.as_slice());
        }
        let frame = SensorFrame {
            own: rec.own,
            front: rec.front,
            others: &rec.others,
        };
        let out = self.controller.step_with(rec.slot, &frame, &rx, auth);
        SlotCheck {
            tx: out.tx_bytes().as_deref() != rec.tx.as_deref(),
            accel: out.decision.accel.to_bits() != rec.accel_bits,
            mode: out.decision.mode != rec.mode,
            phase: out.decision.phase != rec.phase,
        }
    }
}
