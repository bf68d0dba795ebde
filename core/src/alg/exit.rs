//! Alg. 2b of the paper (Sec. IV-B): the SD-based EXIT algorithm.
//!
//! The car with priority crosses and, once its position estimate shows it left `S`, switches
//! back to SD. A car without priority waits for the proceeding cars to exit, then re-competes
//! with the remaining cars (a new ENTER round). The wait is bounded (`docs/DESIGN.md` §3.4): if the
//! sensors do not show every proceeding car gone by the deadline, the car returns to SD.

use crate::junction::model::LaneSet;
use crate::perceive::sensor::{DetectedCar, Zone};
use crate::perceive::tracks::TrackMap;

/// What the waiting car should do this slot.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum ExitStatus {
    /// A proceeding car is still approaching or inside.
    Waiting,
    /// Every proceeding car has exited: start a new ENTER round.
    Released,
    /// The deadline passed first: fall back to SD.
    TimedOut,
}

/// The bounded wait of a car without priority.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct ExitWait {
    /// Lanes of the proceeding cars.
    pub wait_for: LaneSet,
    /// Last slot to wait in.
    pub deadline_slot: u32,
    /// The sensor tracks of the proceeding cars.
    pub tracks: TrackMap,
}

impl ExitWait {
    /// Waits for the cars on `wait_for` until `deadline_slot`.
    pub fn new(wait_for: LaneSet, deadline_slot: u32, tracks: TrackMap) -> ExitWait {
        ExitWait {
            wait_for,
            deadline_slot,
            tracks,
        }
    }

    /// The deadline for a wait that starts at `slot`: the latest proceeding car's `τ_MTI`, plus
    /// its time to clear the intersection, plus the margin, in slots. A received `τ_MTI` is
    /// taken at most as [`crate::alg::tuning::TAU_CAP_S`] (the largest any car sends), so a huge
    /// value (up to `f32::MAX`) waits as long as the cap says instead of overflowing to no wait.
    pub fn deadline(
        slot: u32,
        max_tau_s: f32,
        clear_time_s: f32,
        slot_s: f32,
        margin_slots: u16,
    ) -> u32 {
        let tau = if max_tau_s > 0.0 {
            max_tau_s.min(crate::alg::tuning::TAU_CAP_S)
        } else {
            0.0
        };
        let t = (tau + clear_time_s) / slot_s;
        let slots = if t.is_finite() && t > 0.0 {
            libm::ceilf(t).min(1.0e6) as u32
        } else {
            0
        };
        slot.saturating_add(slots)
            .saturating_add(u32::from(margin_slots))
    }

    /// True if the sensors show no lit, non-exited car on a lane of `wait_for`. A proceeding car
    /// keeps its light on ([`crate::perceive::sensor::Light::Decided`], then `Crossing`) until it leaves
    /// `S`; any light counts, since the sensors may still show last slot's `Negotiating`.
    pub fn all_exited(&self, others: &[DetectedCar]) -> bool {
        !others.iter().any(|c| {
            self.wait_for.contains(c.lane)
                && self.tracks.may_be_member(c)
                && c.zone != Zone::Exited
                && c.light.is_on()
        })
    }

    /// Feeds the wait into `h` ([`crate::wire::digest`]).
    pub fn write_digest<H: core::hash::Hasher>(&self, h: &mut H) {
        self.wait_for.write_digest(h);
        h.write_u32(self.deadline_slot);
        self.tracks.write_digest(h);
    }

    /// Polls the wait in `slot`.
    pub fn poll(&self, slot: u32, others: &[DetectedCar]) -> ExitStatus {
        if self.all_exited(others) {
            ExitStatus::Released
        } else if slot > self.deadline_slot {
            ExitStatus::TimedOut
        } else {
            ExitStatus::Waiting
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::junction::geometry::Arm;
    use crate::perceive::sensor::Light;

    #[test]
    fn released_when_the_priority_car_exits_and_bounded_otherwise() {
        let w = ExitWait::new(
            crate::junction::cross::lanes_of(&[Arm::A2]),
            ExitWait::deadline(10, 2.0, 3.0, 0.1, 5),
            TrackMap::default(),
        );
        assert_eq!(w.deadline_slot, 65);
        let mut c = DetectedCar {
            track: 1,
            lane: Arm::A2.in_lane(),
            distance_m: 5.0,
            speed: 8.0,
            zone: Zone::Approaching,
            light: Light::Decided,
            indicator: None,
        };
        assert_eq!(w.poll(11, &[c]), ExitStatus::Waiting);
        // last slot's light may still read Negotiating
        assert_eq!(
            w.poll(
                11,
                &[DetectedCar {
                    light: Light::Negotiating,
                    ..c
                }]
            ),
            ExitStatus::Waiting
        );
        c.zone = Zone::Inside;
        c.light = Light::Crossing;
        assert_eq!(w.poll(30, &[c]), ExitStatus::Waiting);
        assert_eq!(w.poll(66, &[c]), ExitStatus::TimedOut);
        c.zone = Zone::Exited;
        assert_eq!(w.poll(40, &[c]), ExitStatus::Released);
        // a car on another lane does not hold the wait
        let other = DetectedCar {
            lane: Arm::A3.in_lane(),
            zone: Zone::Inside,
            ..c
        };
        assert_eq!(w.poll(40, &[other]), ExitStatus::Released);
        assert_eq!(
            ExitWait::deadline(u32::MAX - 1, f32::NAN, 1.0, 0.1, 5),
            u32::MAX
        );
        // τ_MTI = f32::MAX (a valid frame) waits for the cap, not for no time at all
        let cap = crate::alg::tuning::TAU_CAP_S;
        let huge = ExitWait::deadline(100, f32::MAX, 2.0, 0.1, 5);
        assert_eq!(huge, ExitWait::deadline(100, cap, 2.0, 0.1, 5));
        assert!(huge > 100 + 36_000);
    }
}
