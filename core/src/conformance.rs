//! Conformance vectors: one car's every slot of a simulated run — inputs (sensor frame, received
//! frame bytes) and expected outputs (sent bytes, acceleration, mode, phase) — so that another
//! build of this core (the firmware on the MCU) can replay them and prove it decides exactly as
//! the host did.
//!
//! A vector is a postcard [`VectorHeader`] followed by `slots` postcard [`SlotRecord`]s,
//! concatenated. [`Replay`] reads and checks one record at a time with fixed capacity and no
//! allocation, so it runs from flash on a small MCU.

use crate::controller::{Controller, ControllerError, Mode, Phase};
use crate::geometry::{Arm, Route};
use crate::message::MAX_FRAME;
use crate::params::Params;
use crate::sensor::{DetectedCar, FrontObstacle, OwnMeasurement, SensorFrame};
use core::fmt;
use serde::{Deserialize, Serialize};

/// Version of the vector format.
pub const VECTOR_VERSION: u8 = 1;
/// Most detected cars one record holds.
pub const MAX_OTHERS: usize = 8;
/// Most received frames one record holds.
pub const MAX_RX: usize = 4;

/// What the vector is about.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct VectorHeader {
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

/// A replay of one vector through a fresh controller with room for `N` competitors.
pub struct Replay<'v, const N: usize> {
    rest: &'v [u8],
    left: u32,
    /// The vector's header.
    pub header: VectorHeader,
    /// The controller under test.
    pub controller: Controller<N>,
}

impl<'v, const N: usize> Replay<'v, N> {
    /// Reads the header and builds the controller.
    pub fn new(bytes: &'v [u8]) -> Result<Self, VectorError> {
        let (header, rest): (VectorHeader, _) =
            postcard::take_from_bytes(bytes).map_err(|_| VectorError::Malformed)?;
        if header.version != VECTOR_VERSION {
            return Err(VectorError::Version(header.version));
        }
        let route = Route::new(header.clane, header.nlane).map_err(|_| VectorError::Malformed)?;
        let controller =
            Controller::new(header.uid, route, header.params).map_err(VectorError::Controller)?;
        Ok(Replay {
            rest,
            left: header.slots,
            header,
            controller,
        })
    }

    /// Replays the next record; `None` when all are done (`Err(Trailing)` if bytes remain).
    pub fn next_slot(&mut self) -> Option<Result<(u32, SlotCheck), VectorError>> {
        if self.left == 0 {
            return if self.rest.is_empty() {
                None
            } else {
                Some(Err(VectorError::Trailing))
            };
        }
        let (rec, rest): (SlotRecord, _) = match postcard::take_from_bytes(self.rest) {
            Ok(x) => x,
            Err(_) => return Some(Err(VectorError::Truncated)),
        };
        self.rest = rest;
        self.left -= 1;
        Some(Ok((rec.slot, self.check(&rec))))
    }

    /// Steps the controller with `rec`'s inputs and compares with its outputs.
    pub fn check(&mut self, rec: &SlotRecord) -> SlotCheck {
        let mut rx: heapless::Vec<&[u8], MAX_RX> = heapless::Vec::new();
        for b in rec.rx.iter() {
            let _ = rx.push(b.as_slice());
        }
        let frame = SensorFrame {
            own: rec.own,
            front: rec.front,
            others: &rec.others,
        };
        let out = self.controller.step(rec.slot, &frame, &rx);
        SlotCheck {
            tx: out.tx_bytes().as_deref() != rec.tx.as_deref(),
            accel: out.accel.to_bits() != rec.accel_bits,
            mode: out.mode != rec.mode,
            phase: out.phase != rec.phase,
        }
    }
}
