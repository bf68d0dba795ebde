//! The conformance replay board: sensors and radio fed from a golden vector exported by
//! `ftic-sim vector`, and every output of `Controller::step` compared with the host's.

use crate::io::{Radio, Readings, RxFrames, Sensors};
use ftic_core::controller::SlotOutput;
use ftic_core::ecu::conformance::{SlotRecord, VectorHeader, VECTOR_VERSION};
use ftic_core::MAX_FRAME;

/// The vectors of unsigned runs built into every image: scenario name and bytes.
pub const VECTORS: [(&str, &[u8]); 4] = [
    ("fig6b car 2", include_bytes!("../vectors/fig6b_car2.bin")),
    ("fig6c car 2", include_bytes!("../vectors/fig6c_car2.bin")),
    ("fig6d car 2", include_bytes!("../vectors/fig6d_car2.bin")),
    (
        "random-15831 car 32",
        include_bytes!("../vectors/random15831_car32.bin"),
    ),
];

/// The vectors of signed runs (`ftic-sim vector --signed`), built into the signed image: their
/// headers carry the keys (`ftic_core::ecu::conformance::VectorKeys`).
#[cfg(feature = "signed")]
pub const SIGNED_VECTORS: [(&str, &[u8]); 2] = [
    (
        "fig6b car 2 signed",
        include_bytes!("../vectors/fig6b_car2_signed.bin"),
    ),
    (
        "random-15831 car 32 signed",
        include_bytes!("../vectors/random15831_car32_signed.bin"),
    ),
];

/// No signed vectors without the `signed` feature.
#[cfg(not(feature = "signed"))]
pub const SIGNED_VECTORS: [(&str, &[u8]); 0] = [];

/// A vector being replayed.
pub struct VectorIo {
    rest: &'static [u8],
    left: u32,
    index: u32,
    current: Option<SlotRecord>,
    sent: Option<heapless::Vec<u8, MAX_FRAME>>,
    /// Slots whose outputs differed.
    pub mismatches: u32,
    /// Slots replayed.
    pub slots: u32,
}

impl VectorIo {
    /// Opens a vector; `None` if its header does not decode.
    pub fn open(bytes: &'static [u8]) -> Option<(VectorHeader<'static>, VectorIo)> {
        let (h, rest): (VectorHeader<'static>, _) = postcard::take_from_bytes(bytes).ok()?;
        if h.version != VECTOR_VERSION {
            return None;
        }
        let left = h.slots;
        Some((
            h,
            VectorIo {
                rest,
                left,
                index: 0,
                current: None,
                sent: None,
                mismatches: 0,
                slots: 0,
            },
        ))
    }

    /// Moves to the next record; its slot, or `None` at the end (or on a malformed record,
    /// which counts as a mismatch).
    pub fn advance(&mut self) -> Option<u32> {
        if self.left == 0 {
            return None;
        }
        match postcard::take_from_bytes::<SlotRecord>(self.rest) {
            Ok((mut rec, rest)) => {
                if cfg!(feature = "corrupt-vector") && self.index == 10 {
                    rec.accel_bits ^= 1; // a deliberately wrong expectation
                }
                self.rest = rest;
                self.left -= 1;
                self.index += 1;
                let slot = rec.slot;
                self.current = Some(rec);
                Some(slot)
            }
            Err(_) => {
                self.mismatches += 1;
                self.left = 0;
                None
            }
        }
    }

    /// Compares the controller's output of this slot with the host's.
    pub fn verify(&mut self, out: &SlotOutput) {
        let Some(rec) = self.current.as_ref() else {
            return;
        };
        self.slots += 1;
        let ok = out.tx_bytes().as_deref() == rec.tx.as_deref()
            && self.sent.as_deref() == rec.tx.as_deref()
            && out.decision.accel.to_bits() == rec.accel_bits
            && out.decision.mode == rec.mode
            && out.decision.phase == rec.phase;
        if !ok {
            self.mismatches += 1;
            defmt::warn!(
                "slot {}: mismatch (accel {} vs bits {=u32:x}, phase {} vs {})",
                rec.slot,
                out.decision.accel,
                rec.accel_bits,
                out.decision.phase,
                rec.phase
            );
        }
        self.sent = None;
    }
}

impl Sensors for VectorIo {
    fn read(&mut self, _slot: u32) -> Option<Readings<'_>> {
        let rec = self.current.as_ref()?;
        Some(Readings {
            own: rec.own,
            front: rec.front,
            others: &rec.others,
        })
    }
}

impl Radio for VectorIo {
    fn received(&mut self) -> RxFrames {
        self.current
            .as_ref()
            .map(|r| r.rx.clone())
            .unwrap_or_default()
    }

    fn transmit(&mut self, frame: &[u8]) {
        self.sent = heapless::Vec::from_slice(frame).ok();
    }
}
