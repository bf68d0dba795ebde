//! The interfaces a board implements: sensors and a broadcast radio. The slot loop in
//! `main.rs` only sees these traits.

use ftic_core::ecu::conformance::MAX_RX;
use ftic_core::{DetectedCar, FrontObstacle, OwnMeasurement, MAX_FRAME};

/// Received frames of one slot.
pub type RxFrames = heapless::Vec<heapless::Vec<u8, MAX_FRAME>, MAX_RX>;

/// One slot's sensor readings.
pub struct Readings<'a> {
    /// Own measurements.
    pub own: OwnMeasurement,
    /// Obstacle ahead.
    pub front: Option<FrontObstacle>,
    /// Detected cars.
    pub others: &'a [DetectedCar],
}

/// The sensor detector.
pub trait Sensors {
    /// Readings for `slot`.
    fn read(&mut self, slot: u32) -> Option<Readings<'_>>;
}

/// A broadcast radio with one frame per slot.
pub trait Radio {
    /// Frames received during the previous slot.
    fn received(&mut self) -> RxFrames;
    /// Broadcasts this slot's frame.
    fn transmit(&mut self, frame: &[u8]);
}

/// A byte-stream port to a serial radio modem (a UART on a real board).
pub trait SerialPort {
    /// Writes all of `bytes`.
    fn write(&mut self, bytes: &[u8]);
    /// Reads what has arrived into `buf`, returning how many bytes (0 if none).
    fn read(&mut self, buf: &mut [u8]) -> usize;
}

/// A [`Radio`] over a serial modem: frames are COBS-framed postcard bytes
/// (`ftic_core::wire::link`); the receiver reassembles partial reads and drops corrupt or oversize
/// input, counting it.
pub struct ModemRadio<P: SerialPort> {
    port: P,
    rx: ftic_core::wire::link::LinkRx,
    /// Corrupt or oversize chunks dropped so far.
    pub dropped: u32,
}

impl<P: SerialPort> ModemRadio<P> {
    /// A radio on `port`.
    pub fn new(port: P) -> Self {
        ModemRadio {
            port,
            rx: ftic_core::wire::link::LinkRx::new(),
            dropped: 0,
        }
    }
}

impl<P: SerialPort> Radio for ModemRadio<P> {
    fn received(&mut self) -> RxFrames {
        let mut out = RxFrames::new();
        let mut buf = [0u8; 64];
        loop {
            let n = self.port.read(&mut buf);
            if n == 0 {
                break;
            }
            let dropped = &mut self.dropped;
            self.rx.feed(buf.get(..n).unwrap_or(&[]), |e| match e {
                ftic_core::wire::link::LinkEvent::Frame(bytes) => {
                    if out.push(bytes).is_err() {
                        *dropped += 1;
                    }
                }
                _ => *dropped += 1,
            });
        }
        out
    }

    fn transmit(&mut self, frame: &[u8]) {
        let mut buf = [0u8; ftic_core::wire::link::MAX_WIRE];
        if let Ok(n) = ftic_core::wire::link::encode_bytes(frame, &mut buf) {
            self.port.write(buf.get(..n).unwrap_or(&[]));
        }
    }
}
