//! # ftic-core
//!
//! The protocol core of **ftic**: the distributed, fault-tolerant V2V intersection-crossing
//! algorithm of Savic, Schiller and Papatriantafilou, *"Aiding Autonomous Vehicles with
//! Fault-tolerant V2V Communication"*, as a `#![no_std]`, allocation-free, panic-free,
//! sans-IO library.
//!
//! One module per concept of the paper:
//!
//! | module | paper |
//! | --- | --- |
//! | [`geometry`] | Sec. III-A: arms, lanes `H_kR`/`H_kL`, subsections `S1..S4`, routes, `COL` |
//! | [`message`] | Sec. III-B: `MSGENTER`, `MSGACK`, the frame on the wire |
//! | [`held_digest`] | ours: the digest of the held `MSGENTER`s an `MSGACK` certifies |
//! | [`auth`] | ours: signed frames, and the capability that signs and verifies them |
//! | [`kinematics`] | eq. (3) MTI, eq. (5) `a_NOPR`, eq. (6) `τ_COL`, the capture area |
//! | [`estimator`] | eq. (2): Kalman predictive distribution and the send-ENTER condition |
//! | [`sensor`] | the sensor-detector (SD) inputs of Alg. 1 |
//! | [`sd`] | Alg. 1: COND1–COND3 and the SD-mode crossing rule |
//! | [`enter`] | Alg. 2a: the ENTER/ACK exchange with counters `t`, `f` and threshold `F` |
//! | [`mainctrl`] | Sec. III-C: `MAINCTRL`, FCFS by MTI with the UID tie-break |
//! | [`exit`] | Alg. 2b: the (bounded) EXIT wait |
//! | [`params`] | the protocol constants `T, F, ε, τ_TH, D, R` and the dynamics limits |
//! | [`mixed`] | ours: cars without V2V next to connected ones (outside the paper's model) |
//! | [`holding`] | ours: when a connected car holds a car without V2V queued behind it |
//! | [`own_path`] | ours: car following along the whole path, and committing behind a leader |
//! | [`controller`] | one car: composes all of the above behind [`Controller::step`] |
//! | [`link`] | COBS framing of frames for a serial radio modem |
//! | [`conformance`] | golden vectors: replay a host run on another build (the firmware) |
//! | [`ecu_link`] | ours: the per-slot messages between the vehicle side and the ECU |
//! | [`ecu`] | ours: the ECU application behind that link (one car's controller) |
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

pub mod arm_order;
pub mod auth;
pub mod conformance;
pub mod controller;
pub mod crosscheck;
pub mod digest;
pub mod ecu;
pub mod ecu_link;
pub mod enter;
pub mod estimator;
pub mod exit;
#[cfg(any(test, feature = "fixtures"))]
pub mod fixture;
pub mod geometry;
pub mod guard;
pub mod held_digest;
pub mod holding;
pub mod indicator;
pub mod kinematics;
pub mod link;
pub mod mainctrl;
pub mod message;
pub mod mixed;
pub mod own_path;
pub mod params;
pub mod plausibility;
pub mod sd;
pub mod sensor;
pub mod slot_clock;
pub mod timed_clearance;
pub mod track_memory;
pub mod tracks;

pub use controller::{Controller, ControllerError, Event, Mode, Phase, SlotOutput};
pub use geometry::{Arm, ArmSet, Route, RouteError, Subsection, SubsectionSet};
pub use message::{Frame, MessageError, MsgAck, MsgEnter, MsgType, MAX_FRAME};
pub use params::{Params, ParamsError};
pub use sensor::{DetectedCar, FrontObstacle, Light, OwnMeasurement, SensorFrame, Zone};
