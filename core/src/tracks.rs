//! Protocol memory about other cars: which sensor track is the round member of each lane,
//! recorded when MAINCTRL starts, so that the V2V guards ([`crate::guard`]) and the EXIT wait
//! ([`crate::exit`]) follow that car and not a follower on its lane.

use crate::geometry::{Arm, ArmSet};
use crate::sensor::{DetectedCar, Zone};

/// Which sensor track is the round member of each lane, recorded when MAINCTRL starts, so
/// that the guards and the EXIT wait follow that car and not a follower on its lane.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct TrackMap([Option<u16>; 4]);

impl TrackMap {
    /// For each lane in `lanes`, the front-most car on it that has not exited, preferring a
    /// lit one (members are lit).
    pub fn from_sensors(lanes: ArmSet, others: &[DetectedCar]) -> TrackMap {
        let mut m = TrackMap::default();
        for arm in Arm::ALL {
            if !lanes.contains(arm) {
                continue;
            }
            let best = others
                .iter()
                .filter(|c| c.arm == arm && c.zone != Zone::Exited && c.is_finite())
                .min_by(|a, b| {
                    b.light
                        .is_on()
                        .cmp(&a.light.is_on())
                        .then(a.distance_m.total_cmp(&b.distance_m))
                });
            if let (Some(slot), Some(c)) = (m.0.get_mut(usize::from(arm.index())), best) {
                *slot = Some(c.track);
            }
        }
        m
    }

    /// The member track of `arm`, if known.
    pub fn get(&self, arm: Arm) -> Option<u16> {
        self.0.get(usize::from(arm.index())).copied().flatten()
    }

    /// True only if `c` is the recorded member of its lane.
    pub fn is_member(&self, c: &DetectedCar) -> bool {
        self.get(c.arm) == Some(c.track)
    }

    /// True if `c` is the recorded member of its lane, or no member was recorded for the lane
    /// (the conservative reading for waits).
    pub fn may_be_member(&self, c: &DetectedCar) -> bool {
        self.get(c.arm).is_none_or(|t| t == c.track)
    }
}

impl TrackMap {
    /// Feeds every recorded track into `h` ([`crate::digest`]).
    pub fn write_digest<H: core::hash::Hasher>(&self, h: &mut H) {
        for t in self.0 {
            h.write_u32(t.map_or(u32::MAX, u32::from));
        }
    }
}
