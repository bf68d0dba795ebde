//! The interfaces a board implements: sensors and a broadcast radio. The slot loop in
//! `main.rs` only sees these traits.

use ftic_core::conformance::MAX_RX;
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
