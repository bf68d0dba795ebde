//! Framing for a serial radio modem: each frame's postcard bytes are COBS-encoded (the `cobs`
//! crate, the same encoding as postcard's COBS flavour) and terminated by `0x00`; on receive,
//! [`LinkRx`] collects bytes from any number of partial reads and yields each frame's postcard
//! bytes, checked but not re-encoded. Corrupt input and oversize frames are dropped with a typed
//! error and the stream resynchronizes at the next `0x00`.

use crate::wire::message::{Frame, MessageError, MAX_FRAME};

/// Largest COBS-encoded frame on the serial line, terminator included.
pub const MAX_WIRE: usize = MAX_FRAME + MAX_FRAME / 254 + 2;

/// What the receiver made of the bytes fed so far.
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum LinkEvent {
    /// A whole frame: its postcard bytes, passed through as received (they decode and validate
    /// as a [`Frame`]; the controller decodes them again like any radio input).
    Frame(heapless::Vec<u8, MAX_FRAME>),
    /// A frame longer than the buffer was skipped up to its terminator.
    Oversize,
    /// A terminated chunk that was not a valid frame.
    Corrupt(MessageError),
}

/// Encodes `frame` for the serial line into `buf` (COBS + `0x00`).
pub fn encode(frame: &Frame, buf: &mut [u8]) -> Result<usize, MessageError> {
    frame.validate()?;
    postcard::to_slice_cobs(frame, buf)
        .map(|b| b.len())
        .map_err(|_| MessageError::BufferTooSmall)
}

/// Encodes already-encoded postcard frame `bytes` for the serial line into `buf` (COBS +
/// `0x00`), after checking that they are a valid frame; nothing is decoded and re-encoded.
pub fn encode_bytes(bytes: &[u8], buf: &mut [u8]) -> Result<usize, MessageError> {
    Frame::decode(bytes)?;
    if buf.len() < cobs::max_encoding_length(bytes.len()) + 1 {
        return Err(MessageError::BufferTooSmall);
    }
    let n = cobs::try_encode(bytes, buf).map_err(|_| MessageError::BufferTooSmall)?;
    let end = buf.get_mut(n).ok_or(MessageError::BufferTooSmall)?;
    *end = 0;
    Ok(n + 1)
}

/// What a [`CobsRx`] made of one byte.
#[derive(Debug, PartialEq)]
pub enum Chunk<'a> {
    /// A terminated chunk, COBS-decoded: its bytes (valid until the next push).
    Data(&'a [u8]),
    /// A chunk longer than the buffer was skipped up to its terminator.
    Oversize,
    /// A terminated chunk that is not valid COBS.
    Corrupt,
}

/// The byte-level receiver of a COBS-framed stream with room for `CAP` encoded bytes per chunk:
/// push bytes one at a time, from any number of partial reads; every `0x00` ends a chunk, which
/// is decoded in place. Shared by the modem link ([`LinkRx`]) and the ECU link
/// ([`crate::ecu::link`]). Never panics; after an oversize or corrupt chunk the stream
/// resynchronizes at the next `0x00`.
pub struct CobsRx<const CAP: usize> {
    buf: heapless::Vec<u8, CAP>,
    overflow: bool,
    done: bool,
}

impl<const CAP: usize> Default for CobsRx<CAP> {
    fn default() -> Self {
        CobsRx::new()
    }
}

impl<const CAP: usize> CobsRx<CAP> {
    /// An empty receiver.
    pub const fn new() -> Self {
        CobsRx {
            buf: heapless::Vec::new(),
            overflow: false,
            done: false,
        }
    }

    /// Pushes one byte; at a terminator, returns the chunk it ends.
    pub fn push(&mut self, b: u8) -> Option<Chunk<'_>> {
        if self.done {
            self.buf.clear();
            self.overflow = false;
            self.done = false;
        }
        if b != 0 {
            if self.buf.push(b).is_err() {
                self.overflow = true;
            }
            return None;
        }
        self.done = true;
        if self.overflow {
            return Some(Chunk::Oversize);
        }
        match cobs::decode_in_place(&mut self.buf) {
            Ok(n) => Some(Chunk::Data(self.buf.get(..n).unwrap_or(&[]))),
            Err(_) => Some(Chunk::Corrupt),
        }
    }
}

/// The receiving half of the modem link: feed it bytes as they arrive.
pub struct LinkRx {
    cobs: CobsRx<MAX_WIRE>,
}

impl Default for LinkRx {
    fn default() -> Self {
        LinkRx::new()
    }
}

impl LinkRx {
    /// An empty receiver.
    pub const fn new() -> LinkRx {
        LinkRx {
            cobs: CobsRx::new(),
        }
    }

    /// Feeds `bytes`; calls `on` for every frame or error found. Never panics.
    pub fn feed(&mut self, bytes: &[u8], mut on: impl FnMut(LinkEvent)) {
        for &b in bytes {
            match self.cobs.push(b) {
                None => {}
                Some(Chunk::Oversize) => on(LinkEvent::Oversize),
                Some(Chunk::Corrupt) => on(LinkEvent::Corrupt(MessageError::Malformed)),
                Some(Chunk::Data(bytes)) => on(frame_event(bytes)),
            }
        }
    }
}

/// A decoded chunk of the modem link, validated as a frame.
fn frame_event(bytes: &[u8]) -> LinkEvent {
    match Frame::decode(bytes) {
        Ok(_) => match heapless::Vec::from_slice(bytes) {
            Ok(v) => LinkEvent::Frame(v),
            Err(_) => LinkEvent::Oversize,
        },
        Err(e) => LinkEvent::Corrupt(e),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::junction::geometry::{Arm, Route, Turn};
    use crate::wire::message::{HeldDigest, MsgAck, MsgEnter};

    fn frame(uid: u32) -> Frame {
        Frame::new(
            uid,
            u32::MAX,
            Some(
                MsgEnter::new(
                    uid,
                    crate::junction::cross::ids(Route::with_turn(Arm::A1, Turn::Left)),
                    crate::junction::cross::default_digest(),
                    4.5,
                )
                .unwrap(),
            ),
            Some(MsgAck::new(
                uid,
                crate::junction::cross::lanes_of(&[Arm::A1]),
                HeldDigest([9; 16]),
            )),
        )
    }

    fn collect(rx: &mut LinkRx, bytes: &[u8]) -> std::vec::Vec<LinkEvent> {
        let mut v = std::vec::Vec::new();
        rx.feed(bytes, |e| v.push(e));
        v
    }

    #[test]
    fn frames_survive_any_split_into_partial_reads() {
        let mut wire = std::vec::Vec::new();
        for uid in [1, 300, u32::MAX] {
            let mut buf = [0u8; MAX_WIRE];
            let n = encode(&frame(uid), &mut buf).unwrap();
            let mut again = [0u8; MAX_WIRE];
            let bytes = frame(uid).encode_vec().unwrap();
            assert_eq!(encode_bytes(&bytes, &mut again), Ok(n));
            assert_eq!(again[..n], buf[..n]);
            assert_eq!(buf[n - 1], 0);
            assert!(buf[..n - 1].iter().all(|&b| b != 0));
            wire.extend_from_slice(&buf[..n]);
        }
        for chunk in 1..=wire.len() {
            let mut rx = LinkRx::new();
            let mut got = std::vec::Vec::new();
            for part in wire.chunks(chunk) {
                got.extend(collect(&mut rx, part));
            }
            assert_eq!(
                got,
                [1, 300, u32::MAX].map(|u| LinkEvent::Frame(frame(u).encode_vec().unwrap())),
                "chunk {chunk}"
            );
        }
    }

    #[test]
    fn corrupt_and_oversize_input_is_dropped_and_the_stream_resynchronizes() {
        let mut buf = [0u8; MAX_WIRE];
        let n = encode(&frame(7), &mut buf).unwrap();
        let good = &buf[..n];
        // a corrupted byte inside a frame (its version)
        let mut bad = good.to_vec();
        bad[1] ^= 0x40;
        // a run of garbage longer than any frame, then a terminator
        let mut wire = bad.clone();
        wire.extend(std::iter::repeat_n(0x55u8, MAX_FRAME + 8));
        wire.push(0);
        wire.extend_from_slice(good);
        let mut rx = LinkRx::new();
        let got = collect(&mut rx, &wire);
        assert_eq!(
            got.last(),
            Some(&LinkEvent::Frame(frame(7).encode_vec().unwrap()))
        );
        assert!(got.contains(&LinkEvent::Oversize), "{got:?}");
        assert!(
            got.iter().any(|e| matches!(e, LinkEvent::Corrupt(_))),
            "{got:?}"
        );
        // a valid COBS chunk that is not a valid frame (wrong version)
        let mut rx = LinkRx::new();
        let got = collect(&mut rx, &[0x03, 0x09, 0x05, 0x00]);
        assert!(matches!(got.as_slice(), [LinkEvent::Corrupt(_)]), "{got:?}");
        // empty input and lone terminators are harmless
        assert!(collect(&mut rx, &[]).is_empty());
        let got = collect(&mut rx, &[0, 0, 0]);
        assert!(got.iter().all(|e| matches!(e, LinkEvent::Corrupt(_))));
    }
}
