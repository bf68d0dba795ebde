//! Per-slot trace records (JSON lines): what every car sensed, sent, received and decided.

use ftic_core::controller::{Event, Mode, Phase};
use ftic_core::Light;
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
    pub phase: Phase,
    /// Who decides (`v2v` or `sd`).
    pub mode: Mode,
    /// Light shown.
    pub light: Light,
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
    pub events: Vec<Event>,
}

/// Writes `records` as JSON lines to `path`.
pub fn write_jsonl(
    path: &std::path::Path,
    records: &[TraceRecord],
) -> Result<(), crate::error::SimError> {
    use std::io::Write;
    let io = |e| crate::error::SimError::io(path, e);
    let mut f = std::io::BufWriter::new(std::fs::File::create(path).map_err(io)?);
    for r in records {
        serde_json::to_writer(&mut f, r)?;
        writeln!(f).map_err(io)?;
    }
    f.flush().map_err(io)
}
