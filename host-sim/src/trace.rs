//! Per-slot trace records (JSON lines): what every car sensed, sent, received and decided.

use crate::world::CarSlot;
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

impl From<&CarSlot> for TraceRecord {
    fn from(r: &CarSlot) -> TraceRecord {
        let frame = r.out.tx.as_ref();
        TraceRecord {
            slot: r.slot,
            uid: r.vehicle.uid,
            x: (r.vehicle.x * 1000.0).round() / 1000.0,
            v: (r.vehicle.v * 1000.0).round() / 1000.0,
            accel: r.out.accel,
            phase: r.out.phase,
            mode: r.out.mode,
            light: r.out.light,
            sent_enter: frame.is_some_and(|f| f.enter.is_some()),
            sent_ack: frame.is_some_and(|f| f.ack.is_some()),
            tx_bytes: r.tx.as_ref().map_or(0, |b| b.len()),
            rx_from: r.rx_from.clone(),
            lost_from: r.lost_from.clone(),
            events: r.out.events.to_vec(),
        }
    }
}

/// Writes `records` as JSON lines to `path`.
pub fn write_jsonl(path: &std::path::Path, records: &[TraceRecord]) -> Result<(), crate::SimError> {
    use std::io::Write;
    let io = |e| crate::SimError::io(path, e);
    let mut f = std::io::BufWriter::new(std::fs::File::create(path).map_err(io)?);
    for r in records {
        serde_json::to_writer(&mut f, r)?;
        writeln!(f).map_err(io)?;
    }
    f.flush().map_err(io)
}
