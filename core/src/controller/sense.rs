//! The sense stage of a slot (ours, `Rules::sensor_checks`; `docs/PROTOCOL.md` §12): the
//! frozen-view check on the raw detections, and the detections with ghosts of the tracks the
//! sensors missed ([`crate::perceive::track_memory`]), which every later stage reads instead.

use super::clock::Tick;
use super::output::{Event, SlotOutput};
use super::Controller;
use crate::perceive::sensor::DetectedCar;
use crate::perceive::track_memory::Merged;

impl<const N: usize> Controller<N> {
    /// Sense: `None` keeps the raw detections (checks off).
    pub(super) fn sense(
        &mut self,
        raw: &[DetectedCar],
        tick: Tick,
        out: &mut SlotOutput,
    ) -> Option<Merged> {
        if !self.params.rules.sensor_checks {
            return None;
        }
        if self.cross.view(raw) {
            out.push(Event::SensorStuck);
        }
        let (merged, left_out) =
            self.memory
                .merge(raw, tick.least_elapsed(), tick.uncertain(), &self.params);
        if left_out > 0 {
            out.push(Event::DetectionsLeftOut(
                u16::try_from(left_out).unwrap_or(u16::MAX),
            ));
        }
        Some(merged)
    }
}
