//! Per-slot trace records (JSON lines): what every car sensed, sent, received and decided.

use serde::{Deserialize, Serialize};

/// One car in one slot.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct TraceRecord {
    /// Slot index.
    pub slot: u32,
    /// UID.
    pub uid: u32,
    /// True front position along the route after the slot, metres.
    pub x: f64,
    /// True speed after the slot, m/s.
    pub v: f64,
    /// Acceleration command, m/s².
    pub accel: f32,
    /// Controller phase after the step.
    pub phase: String,
    /// `v2v` or `sd`.
    pub mode: String,
    /// Light shown.
    pub light: String,
    /// The frame sent in this slot carried `MSGENTER`.
    pub sent_enter: bool,
    /// The frame sent in this slot carried `MSGACK`.
    pub sent_ack: bool,
    /// Bytes sent.
    pub tx_bytes: usize,
    /// UIDs whose frames of this slot reached this car (processed in the next step).
    pub rx_from: Vec<u32>,
    /// UIDs whose frames of this slot were lost at this car.
    pub lost_from: Vec<u32>,
    /// Controller events of the step.
    pub events: Vec<String>,
}
