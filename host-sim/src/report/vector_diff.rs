//! Two conformance vectors of one run compared in every field but the bytes of the frames
//! (`ftic-sim vector-diff OLD NEW`): what shows that a change of the wire format changed no
//! decision — every slot's inputs from the sensors, the number of frames received and sent,
//! the acceleration bits, the mode and the phase equal (README, "Firmware").

use ftic_core::ecu::conformance::{self, SlotRecord, VectorHeader};
use std::fmt;

/// What two vectors that agree hold.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Agreement {
    /// Records compared.
    pub slots: u32,
    /// Frames received, in all records.
    pub rx_frames: usize,
    /// Frames sent.
    pub tx_frames: usize,
    /// Frames (received or sent) whose bytes differ.
    pub frames_rewritten: usize,
}

impl fmt::Display for Agreement {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{} slots equal in every field but the frame bytes ({} frames received, {} sent, {} of them with other bytes)",
            self.slots, self.rx_frames, self.tx_frames, self.frames_rewritten
        )
    }
}

/// Compares `old` and `new`: `Ok` with what they hold if they agree in everything but frame
/// bytes, else the first field that differs (by slot).
pub fn compare(old: &[u8], new: &[u8]) -> Result<Agreement, String> {
    let (ho, ro) = conformance::read(old).map_err(|e| format!("old vector: {e}"))?;
    let (hn, rn) = conformance::read(new).map_err(|e| format!("new vector: {e}"))?;
    header(&ho, &hn)?;
    let mut a = Agreement::default();
    for (o, n) in ro.zip(rn) {
        let o = o.map_err(|e| format!("old vector: {e}"))?;
        let n = n.map_err(|e| format!("new vector: {e}"))?;
        record(&o, &n, &mut a)?;
    }
    Ok(a)
}

fn header(o: &VectorHeader<'_>, n: &VectorHeader<'_>) -> Result<(), String> {
    let differs = |what: &str| Err(format!("the headers' {what} differ"));
    if (o.uid, o.clane, o.nlane) != (n.uid, n.clane, n.nlane) {
        return differs("car (uid, lanes)");
    }
    if o.params != n.params {
        return differs("parameters");
    }
    if o.slots != n.slots {
        return differs("slot counts");
    }
    if o.key_bytes != n.key_bytes {
        return differs("keys");
    }
    Ok(())
}

fn record(o: &SlotRecord, n: &SlotRecord, a: &mut Agreement) -> Result<(), String> {
    let at = |what: &str| Err(format!("slot {}: {what} differ", o.slot));
    if o.slot != n.slot {
        return at("slot numbers");
    }
    if (o.own, o.front, &o.others) != (n.own, n.front, &n.others) {
        return at("sensor inputs");
    }
    if o.rx.len() != n.rx.len() {
        return at("numbers of frames received");
    }
    if o.tx.is_some() != n.tx.is_some() {
        return at("frames sent (one sends, the other not)");
    }
    if o.accel_bits != n.accel_bits {
        return at("accelerations");
    }
    if (o.mode, o.phase) != (n.mode, n.phase) {
        return at("modes or phases");
    }
    a.slots += 1;
    a.rx_frames += o.rx.len();
    a.tx_frames += usize::from(o.tx.is_some());
    let sent = o.tx.iter().zip(n.tx.iter());
    a.frames_rewritten +=
        o.rx.iter()
            .zip(n.rx.iter())
            .chain(sent)
            .filter(|(x, y)| x != y)
            .count();
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scenario::Scenario;

    fn vector(name: &str, accel_flip: bool) -> Vec<u8> {
        let mut s = Scenario::builtin(name).unwrap();
        s.params.signed_frames = Some(false);
        let mut v = crate::world::vector(&s, 1, 10_000).unwrap();
        if accel_flip {
            // the last record ends with accel_bits (varint), mode, phase
            let k = v.len() - 3;
            v[k] ^= 0x01;
        }
        v
    }

    /// A vector agrees with itself in every slot; one acceleration bit is found, by slot.
    #[test]
    fn a_vector_agrees_with_itself_and_one_bit_is_found() {
        let v = vector("fig6c", false);
        let a = compare(&v, &v).unwrap();
        assert!(a.slots > 100 && a.tx_frames > 0 && a.rx_frames > 0);
        assert_eq!(a.frames_rewritten, 0);
        let e = compare(&v, &vector("fig6c", true)).unwrap_err();
        assert!(e.ends_with("accelerations differ"), "{e}");
        let e = compare(&v, &vector("fig6b", false)).unwrap_err();
        assert!(e.contains("differ"), "{e}");
    }
}
