//! The ECU link: one message per slot in each direction between the vehicle side (sensors, V2X
//! modem and actuators — the simulator, or a gateway on a bench) and the ECU that runs the
//! controller (`docs/FIRMWARE.md`).
//!
//! In: [`ToEcu`] — the car's set-up once, then each slot's index, sensor frame and the radio
//! frames received (the inputs of [`crate::Controller::step`]). Out: [`FromEcu`] — the frame to
//! broadcast, the acceleration command, mode, phase, light and events (its [`SlotOutput`]).
//!
//! On the wire a message is its postcard bytes, a CRC-32C of them (little-endian, the `crc`
//! crate), COBS-encoded and terminated by `0x00` — the framing of [`crate::wire::link`], through the
//! same [`CobsRx`]. A serial line flips and drops bytes: COBS alone resynchronizes at the next
//! terminator but would pass a flipped byte in a float, so every message carries the CRC and a
//! chunk that fails it is dropped with [`EcuLinkError::Checksum`]. A missing message is a lost
//! slot, never a guess.

use crate::alg::mainctrl::Agreement;
use crate::controller::{SlotOutput, StepDecision};
use crate::junction::geometry::Arm;
use crate::params::Params;
use crate::perceive::sensor::{DetectedCar, FrontObstacle, OwnMeasurement};
use crate::wire::link::{Chunk, CobsRx};
use crate::wire::message::{MessageError, ValidFrame, MAX_FRAME};
use core::fmt;
use core::marker::PhantomData;
use serde::de::DeserializeOwned;
use serde::{Deserialize, Serialize};

pub use crate::ecu::conformance::{MAX_OTHERS, MAX_RX};

/// Version of the ECU link's messages; a [`CarSetup`] of another version is refused (2: the
/// frames it carries are of wire version 4, up to [`crate::wire::message::MAX_FRAME`] = 122 B, and a
/// step's events include `OtherJunction`).
pub const ECU_LINK_VERSION: u8 = 2;
/// Largest [`ToEcu`] on the wire, CRC, COBS overhead and terminator included.
pub const MAX_TO_ECU_WIRE: usize = 768;
/// Largest [`FromEcu`] on the wire, CRC, COBS overhead and terminator included.
pub const MAX_FROM_ECU_WIRE: usize = 512;

/// The CRC of every message: CRC-32C (Castagnoli), whose Hamming distance is at least 4 for
/// messages of this size.
const CRC: crc::Crc<u32> = crc::Crc::<u32>::new(&crc::CRC_32_ISCSI);
/// Bytes of the CRC after the postcard bytes.
const CRC_LEN: usize = 4;

/// Which car the ECU drives: sent once before its first slot (again to restart).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct CarSetup {
    /// [`ECU_LINK_VERSION`] of the sender.
    pub version: u8,
    /// The car's UID.
    pub uid: u32,
    /// Its incoming arm.
    pub clane: Arm,
    /// Its outgoing arm.
    pub nlane: Arm,
    /// The protocol parameters.
    pub params: Params,
}

/// One slot's inputs: what [`crate::Controller::step`] takes.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct SlotInputs {
    /// The slot index.
    pub slot: u32,
    /// Own measurements.
    pub own: OwnMeasurement,
    /// Obstacle ahead.
    pub front: Option<FrontObstacle>,
    /// Detected cars (at most [`MAX_OTHERS`]).
    pub others: heapless::Vec<DetectedCar, MAX_OTHERS>,
    /// Radio frames received during the previous slot (at most [`MAX_RX`]).
    pub rx: heapless::Vec<heapless::Vec<u8, MAX_FRAME>, MAX_RX>,
}

/// A message to the ECU.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
// no allocator to box the large variant in, and only one message is held at a time
#[allow(clippy::large_enum_variant)]
pub enum ToEcu {
    /// Build a fresh controller for this car; answered by [`FromEcu::Ready`] or
    /// [`FromEcu::Refused`].
    Start(CarSetup),
    /// Step the controller; answered by [`FromEcu::Slot`] (or [`FromEcu::Refused`] before a
    /// start).
    Slot(SlotInputs),
    /// End of the run; answered by [`FromEcu::Summary`].
    Stop,
}

/// One slot's outputs: a [`SlotOutput`] as bytes, plus what the bench wants to see.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct SlotReport {
    /// The slot it answers.
    pub slot: u32,
    /// The frame to broadcast, as the radio sends it ([`SlotOutput::tx_bytes`]).
    pub tx: Option<heapless::Vec<u8, MAX_FRAME>>,
    /// What the step decided ([`SlotOutput::decision`]).
    pub decision: StepDecision,
    /// The MAINCTRL agreement, in the slot in which one was concluded
    /// ([`crate::Controller::agreement`]): for a monitor of agreement on the bench.
    pub agreement: Option<Agreement>,
    /// The step's cost in the ECU's cycle counter (SysTick counts on the firmware).
    pub step_cycles: u32,
    /// Link errors the ECU has counted so far (chunks dropped: [`EcuLinkError`]).
    pub link_errors: u32,
}

impl SlotReport {
    /// The report of `out`, the output of the step of `slot`.
    pub fn new(slot: u32, out: &SlotOutput, agreement: Option<Agreement>) -> SlotReport {
        SlotReport {
            slot,
            tx: out.tx_bytes(),
            decision: out.decision.clone(),
            agreement,
            step_cycles: 0,
            link_errors: 0,
        }
    }

    /// The [`SlotOutput`] it reports; the frame is decoded (and so validated) again, as any
    /// receiver of it would. Signed frames are not carried on the link (`seal` is `None`).
    pub fn output(&self) -> Result<SlotOutput, MessageError> {
        let tx = match &self.tx {
            Some(bytes) => Some(ValidFrame::decode(bytes)?),
            None => None,
        };
        Ok(SlotOutput {
            tx,
            seal: None,
            decision: self.decision.clone(),
        })
    }
}

/// Why the ECU did not run a message.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum EcuRefusal {
    /// A [`CarSetup`] of another link version (the one received).
    Version(u8),
    /// The route of the set-up is not a route.
    Route,
    /// The parameters are invalid (`Params::validate`).
    Params,
    /// Signed frames need keys that the link does not carry.
    Signed,
    /// A slot before any [`ToEcu::Start`].
    NotStarted,
}

impl fmt::Display for EcuRefusal {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            EcuRefusal::Version(v) => {
                write!(f, "ECU link version {v}, expected {ECU_LINK_VERSION}")
            }
            EcuRefusal::Route => write!(f, "the set-up's route is not a route"),
            EcuRefusal::Params => write!(f, "the set-up's parameters are invalid"),
            EcuRefusal::Signed => write!(f, "signed frames are not carried on the ECU link"),
            EcuRefusal::NotStarted => write!(f, "a slot before the car was set up"),
        }
    }
}

impl core::error::Error for EcuRefusal {}

/// What the ECU reports at the end of a run.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct EcuSummary {
    /// Slots stepped.
    pub slots: u32,
    /// Chunks dropped on the link (corrupt, oversize, failed CRC, undecodable).
    pub link_errors: u32,
    /// The most expensive step, in the ECU's cycle counter.
    pub max_step_cycles: u32,
    /// Sum of all steps' cycles (for the mean).
    pub total_step_cycles: u64,
    /// Stack high-water mark in bytes (0 where not measured).
    pub stack_bytes: u32,
    /// The most expensive slot message, from its terminator to its answer encoded (CRC,
    /// decoding, the step, encoding), in the ECU's cycle counter ([`crate::ecu::Ecu::encode`]).
    pub max_message_cycles: u32,
    /// Sum over all answered slot messages (for the mean).
    pub total_message_cycles: u64,
}

/// A message from the ECU.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
#[allow(clippy::large_enum_variant)] // as for `ToEcu`
pub enum FromEcu {
    /// The controller is built.
    Ready {
        /// The UID it drives.
        uid: u32,
        /// Frequency of the ECU's cycle counter, Hz.
        counter_hz: u32,
    },
    /// One slot's outputs.
    Slot(SlotReport),
    /// A message the ECU did not run.
    Refused(EcuRefusal),
    /// The answer to [`ToEcu::Stop`].
    Summary(EcuSummary),
}

/// Why a message could not be encoded or a chunk of the line not be decoded.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum EcuLinkError {
    /// The message does not fit the wire buffer.
    BufferTooSmall,
    /// A chunk longer than the largest message.
    Oversize,
    /// A chunk that is not valid COBS.
    Cobs,
    /// A chunk whose CRC does not match (bytes flipped or lost on the line).
    Checksum,
    /// A chunk with a good CRC that does not decode as a message.
    Malformed,
}

impl fmt::Display for EcuLinkError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            EcuLinkError::BufferTooSmall => "message does not fit the wire buffer",
            EcuLinkError::Oversize => "chunk longer than the largest message",
            EcuLinkError::Cobs => "chunk is not valid COBS",
            EcuLinkError::Checksum => "chunk fails its CRC",
            EcuLinkError::Malformed => "chunk does not decode as a message",
        })
    }
}

impl core::error::Error for EcuLinkError {}

/// Encodes `msg` for the line into `buf`: postcard, CRC-32C, COBS, `0x00`. Returns the bytes
/// used.
pub fn encode<T: Serialize>(msg: &T, buf: &mut [u8]) -> Result<usize, EcuLinkError> {
    let mut raw = [0u8; MAX_TO_ECU_WIRE];
    let n = postcard::to_slice(msg, &mut raw)
        .map_err(|_| EcuLinkError::BufferTooSmall)?
        .len();
    let crc = CRC.checksum(raw.get(..n).unwrap_or(&[])).to_le_bytes();
    let end = raw
        .get_mut(n..n + CRC_LEN)
        .ok_or(EcuLinkError::BufferTooSmall)?;
    end.copy_from_slice(&crc);
    let body = raw.get(..n + CRC_LEN).unwrap_or(&[]);
    if buf.len() < cobs::max_encoding_length(body.len()) + 1 {
        return Err(EcuLinkError::BufferTooSmall);
    }
    let k = cobs::try_encode(body, buf).map_err(|_| EcuLinkError::BufferTooSmall)?;
    *buf.get_mut(k).ok_or(EcuLinkError::BufferTooSmall)? = 0;
    Ok(k + 1)
}

/// Decodes one COBS-decoded chunk: checks the CRC, then decodes the message.
fn decode<T: DeserializeOwned>(chunk: &[u8]) -> Result<T, EcuLinkError> {
    let split = chunk
        .len()
        .checked_sub(CRC_LEN)
        .ok_or(EcuLinkError::Checksum)?;
    let (body, crc) = chunk.split_at(split);
    let mut want = [0u8; CRC_LEN];
    want.copy_from_slice(crc);
    if CRC.checksum(body) != u32::from_le_bytes(want) {
        return Err(EcuLinkError::Checksum);
    }
    match postcard::take_from_bytes::<T>(body) {
        Ok((msg, [])) => Ok(msg),
        _ => Err(EcuLinkError::Malformed),
    }
}

/// The receiving half of the ECU link for messages of type `T` (a [`ToEcu`] on the ECU, a
/// [`FromEcu`] on the vehicle side), with room for `CAP` wire bytes per message.
pub struct MessageRx<T, const CAP: usize> {
    cobs: CobsRx<CAP>,
    message: PhantomData<T>,
}

impl<T: DeserializeOwned, const CAP: usize> Default for MessageRx<T, CAP> {
    fn default() -> Self {
        MessageRx::new()
    }
}

impl<T: DeserializeOwned, const CAP: usize> MessageRx<T, CAP> {
    /// An empty receiver.
    pub const fn new() -> Self {
        MessageRx {
            cobs: CobsRx::new(),
            message: PhantomData,
        }
    }

    /// Pushes one byte of the line; at a terminator, the message it ends or why it was dropped.
    pub fn push(&mut self, b: u8) -> Option<Result<T, EcuLinkError>> {
        Some(match self.cobs.push(b)? {
            Chunk::Data(chunk) => decode(chunk),
            Chunk::Oversize => Err(EcuLinkError::Oversize),
            Chunk::Corrupt => Err(EcuLinkError::Cobs),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::controller::{Event, Mode, Phase, MAX_EVENTS};
    use crate::ecu::fixture;
    use crate::junction::cross::lanes_of;
    use crate::junction::geometry::{Route, Turn};
    use crate::perceive::sensor::Light;
    use crate::wire::message::{Frame, HeldDigest, MsgAck, MsgEnter};

    fn full_frame(uid: u32) -> heapless::Vec<u8, MAX_FRAME> {
        let enter = MsgEnter::new(
            uid,
            crate::junction::cross::ids(Route::with_turn(Arm::A2, Turn::Left)),
            crate::junction::cross::default_digest(),
            1.0e9,
        )
        .unwrap();
        let ack = MsgAck::new(
            uid,
            crate::junction::cross::lanes_of(&[Arm::A1]),
            HeldDigest([0xff; 16]),
        );
        Frame::new(uid, u32::MAX, Some(enter), Some(ack))
            .encode_vec()
            .unwrap()
    }

    /// The largest `ToEcu` there is: every detection and frame slot filled with the widest
    /// values.
    fn largest_inputs() -> ToEcu {
        let mut others = heapless::Vec::new();
        for mut car in fixture::others(MAX_OTHERS, Light::Negotiating) {
            car.track = u16::MAX;
            car.distance_m = -1.0e30;
            car.indicator = Some(Turn::Left);
            others.push(car).unwrap();
        }
        let mut rx = heapless::Vec::new();
        for k in 0..MAX_RX {
            rx.push(full_frame(u32::MAX - k as u32)).unwrap();
        }
        ToEcu::Slot(SlotInputs {
            slot: u32::MAX,
            own: OwnMeasurement {
                position: -1.0e30,
                velocity: Some(1.0e30),
                acceleration: Some(-1.0e30),
            },
            front: Some(FrontObstacle {
                gap_m: 1.0e30,
                speed: 1.0e30,
            }),
            others,
            rx,
        })
    }

    fn roundtrip<T>(msg: &T, cap: usize)
    where
        T: Serialize + DeserializeOwned + PartialEq + fmt::Debug + Clone,
    {
        let mut buf = [0u8; MAX_TO_ECU_WIRE];
        let n = encode(msg, &mut buf[..cap]).unwrap();
        let mut rx: MessageRx<T, MAX_TO_ECU_WIRE> = MessageRx::new();
        let got: std::vec::Vec<_> = buf[..n].iter().filter_map(|&b| rx.push(b)).collect();
        assert_eq!(got, [Ok(msg.clone())]);
    }

    #[test]
    fn the_largest_messages_fit_their_wire_buffers() {
        roundtrip(&largest_inputs(), MAX_TO_ECU_WIRE);
        let mut events = heapless::Vec::new();
        for _ in 0..MAX_EVENTS {
            events
                .push(Event::MainCtrl {
                    t_en: u32::MAX,
                    rank: u8::MAX,
                    proceed: true,
                    members: lanes_of(&[Arm::A4]),
                })
                .unwrap();
        }
        let mut order = heapless::Vec::new();
        while order
            .push(
                MsgEnter::new(
                    u32::MAX,
                    crate::junction::cross::ids(Route::with_turn(Arm::A4, Turn::Left)),
                    crate::junction::cross::default_digest(),
                    1.0e9,
                )
                .unwrap(),
            )
            .is_ok()
        {}
        let report = FromEcu::Slot(SlotReport {
            slot: u32::MAX,
            tx: Some(full_frame(u32::MAX)),
            decision: StepDecision {
                accel: -1.0e30,
                hold_accel: -1.0e30,
                mode: Mode::Sd,
                phase: Phase::Crossing,
                light: Light::Sd,
                events,
                events_dropped: u16::MAX,
            },
            agreement: Some(Agreement {
                order,
                proceed: u8::MAX,
            }),
            step_cycles: u32::MAX,
            link_errors: u32::MAX,
        });
        roundtrip(&report, MAX_FROM_ECU_WIRE);
    }

    #[test]
    fn flipped_dropped_and_glued_bytes_are_dropped_and_the_line_resynchronizes() {
        let msg = largest_inputs();
        let mut buf = [0u8; MAX_TO_ECU_WIRE];
        let n = encode(&msg, &mut buf).unwrap();
        let good = buf[..n].to_vec();
        let mut rx: MessageRx<ToEcu, MAX_TO_ECU_WIRE> = MessageRx::new();
        // every single flipped bit of the body is caught (by COBS or by the CRC)
        for i in 0..n - 1 {
            for bit in 0..8 {
                let mut bad = good.clone();
                bad[i] ^= 1 << bit;
                let mut got: std::vec::Vec<_> = bad.iter().filter_map(|&b| rx.push(b)).collect();
                // a flipped bit may make a zero byte: then two chunks, both dropped
                got.extend(good.iter().filter_map(|&b| rx.push(b)));
                assert_eq!(got.last(), Some(&Ok(msg.clone())), "byte {i} bit {bit}");
                assert!(got[..got.len() - 1].iter().all(Result::is_err), "byte {i}");
            }
        }
        // a byte lost, a terminator lost (two messages glued), garbage longer than any message
        let mut wire = good[..10].to_vec();
        wire.extend_from_slice(&good[11..]);
        wire.extend_from_slice(&good[..n - 1]);
        wire.extend_from_slice(&good);
        wire.extend(std::iter::repeat_n(0x55, MAX_TO_ECU_WIRE + 1));
        wire.push(0);
        wire.extend_from_slice(&good);
        let got: std::vec::Vec<_> = wire.iter().filter_map(|&b| rx.push(b)).collect();
        assert_eq!(got.len(), 4, "{got:?}");
        assert!(got[0].is_err());
        assert!(got[1].is_err());
        assert_eq!(got[2], Err(EcuLinkError::Oversize));
        assert_eq!(got[3], Ok(msg));
    }

    #[test]
    fn a_report_gives_back_the_output_it_was_made_of() {
        let mut ctrl: crate::Controller<4> = crate::Controller::new(
            7,
            Route::with_turn(Arm::A1, Turn::Left),
            fixture::fixture_params(),
        )
        .unwrap();
        let others = fixture::others(1, Light::Negotiating);
        for t in 1..40 {
            let frame = crate::SensorFrame {
                own: fixture::own(t),
                front: None,
                others: &others,
            };
            let out = ctrl.step(t, &frame, &[]);
            let report = SlotReport::new(t, &out, ctrl.agreement().cloned());
            let back = report.output().unwrap();
            assert_eq!(back, out, "slot {t}");
            assert_eq!(back.tx_bytes(), out.tx_bytes());
        }
    }
}
