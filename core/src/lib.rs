//! # ftic-core
//!
//! The protocol core of **ftic**: the distributed, fault-tolerant V2V intersection-crossing
//! algorithm of Savic, Schiller and Papatriantafilou, *"Aiding Autonomous Vehicles with
//! Fault-tolerant V2V Communication"*, as a `#![no_std]`, allocation-free, panic-free,
//! sans-IO library.
//!
//! ## Layers
//!
//! One folder per layer; a layer imports only the layers above it in this table (and
//! [`params`]/[`rules`], which every layer reads). One module per concept of the paper, and one
//! per rule of ours:
//!
//! | layer | module | paper |
//! | --- | --- | --- |
//! | config | [`params`] | the protocol constants `T, F, ε, τ_TH, D, R`, the vehicle, its sensing and our tuning, from one list ([`with_params!`]) |
//! | | [`rules`] | ours: the switch of every departure from the paper, from one list |
//! | [`junction`] | [`junction::geometry`] | Sec. III-A: arms, lanes `H_kR`/`H_kL`, subsections `S1..S4`, routes, `COL` |
//! | | [`junction::model`] | ours: any junction — lanes, movements and the conflict zones they pass (`COL` generalized) |
//! | | [`junction::build`] | ours: building and validating a junction, and its digest |
//! | | [`junction::cross`] | Sec. III-A: the paper's intersection as a junction of the model |
//! | | [`junction::view`] | ours: one car's view of the junction, what every rule reads (COL, `x_COL`, `x_S`, path lengths) |
//! | | [`junction::kinematics`] | eq. (3) MTI, eq. (5) `a_NOPR`, eq. (6) `τ_COL`, the capture area |
//! | [`wire`] | [`wire::message`] | Sec. III-B: `MSGENTER`, `MSGACK`, the frame on the wire |
//! | | [`wire::digest`] | protocol-state digests |
//! | | [`wire::held_digest`] | ours: the digest of the held `MSGENTER`s an `MSGACK` certifies |
//! | | [`wire::auth`] | ours: signed frames, and the capability that signs and verifies them |
//! | | [`wire::link`] | COBS framing of frames for a serial radio modem |
//! | [`perceive`] | [`perceive::sensor`] | the sensor-detector (SD) inputs of Alg. 1 |
//! | | [`perceive::tracks`] | which sensor track is which round member |
//! | | [`perceive::track_memory`] | ours: tracks remembered across slots (ghosts of missed tracks) |
//! | | [`perceive::arm_order`] | ours: which detections a full list keeps |
//! | | [`perceive::crosscheck`] | ours: heard-but-not-seen, frozen views |
//! | | [`perceive::indicator`] | ours: when a signalled route can no longer conflict |
//! | [`alg`] | [`alg::sd`] | Alg. 1: COND1–COND3 and the SD-mode crossing rule |
//! | | [`alg::enter`] | Alg. 2a: the ENTER/ACK exchange with counters `t`, `f` and threshold `F` |
//! | | [`alg::mainctrl`] | Sec. III-C: `MAINCTRL`, FCFS by MTI with the UID tie-break |
//! | | [`alg::exit`] | Alg. 2b: the (bounded) EXIT wait |
//! | | [`alg::estimator`] | eq. (2): Kalman predictive distribution and the send-ENTER condition |
//! | | [`alg::guard`] | ours: the V2V guards at the decision point |
//! | | [`alg::mixed`] | ours: cars without V2V next to connected ones (outside the paper's model) |
//! | | [`alg::holding`] | ours: when a connected car holds a car without V2V queued behind it |
//! | | [`alg::own_path`] | ours: car following along the whole path, and committing behind a leader |
//! | | [`alg::timed_clearance`] | ours: a car inside that surely leaves before the own car gets there |
//! | | [`alg::plausibility`] | ours: a peer's `τ_MTI` against the sensed car |
//! | | [`alg::tuning`] | the constants the paper leaves open |
//! | [`controller`] | [`controller`] | one car: composes all of the above behind [`Controller::step`] |
//! | [`ecu`] | [`ecu`] | ours: the ECU application behind the ECU link (one car's controller) |
//! | | [`ecu::link`] | ours: the per-slot messages between the vehicle side and the ECU |
//! | | [`ecu::conformance`] | golden vectors: replay a host run on another build (the firmware) |
//! | | [`ecu::slot_clock`] | a driver's time-to-slot arithmetic and slot deadline |
//! | | `ecu::fixture` | benchmark fixtures (feature `fixtures`) |
//!
//! The core never reads a clock, never allocates and owns no I/O: the slot index, the sensor
//! frame and the bytes received by the radio are passed into [`Controller::step`], which returns
//! the bytes to broadcast and the acceleration command. A run is a pure function of its inputs.
//!
//! See `docs/PROTOCOL.md` for our reading of the paper and every place we differ from it.
// no_std for every real build; unit tests run with std's test harness.
#![cfg_attr(not(test), no_std)]
#![forbid(unsafe_code)]
#![cfg_attr(
    not(test),
    deny(
        clippy::unwrap_used,
        clippy::expect_used,
        clippy::panic,
        clippy::indexing_slicing
    )
)]
#![cfg_attr(
    test,
    allow(
        clippy::unwrap_used,
        clippy::expect_used,
        clippy::indexing_slicing,
        clippy::panic
    )
)]

pub mod params;
pub mod rules;

pub mod junction;

pub mod wire;

pub mod perceive;

pub mod alg;

pub mod controller;

pub mod ecu;

pub use controller::{Controller, ControllerError, Event, Mode, Phase, SlotOutput, StepDecision};
pub use junction::geometry::{Arm, Route, RouteError, Subsection, SubsectionSet};
pub use junction::model::LaneSet;
pub use params::{Params, ParamsError};
pub use perceive::sensor::{DetectedCar, FrontObstacle, Light, OwnMeasurement, SensorFrame, Zone};
pub use rules::{Rule, Rules, RulesError};
pub use wire::message::{Frame, MessageError, MsgAck, MsgEnter, MsgType, MAX_FRAME};
