//! Protocol memory about other cars: which sensor track is the round member of each lane,
//! recorded when MAINCTRL starts, so that the V2V guards ([`crate::alg::guard`]) and the EXIT wait
//! ([`crate::alg::exit`]) follow that car and not a follower on its lane.

use crate::junction::model::{InLane, LaneSet};
use crate::perceive::sensor::{DetectedCar, Light, Zone};

/// Which sensor track is the round member of each lane, recorded when MAINCTRL starts, so
/// that the guards and the EXIT wait follow that car and not a follower on its lane.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct TrackMap([Option<u16>; TRACKED_LANES]);

/// The lanes a [`TrackMap`] records members for: `InLane` 0 to 3, the paper's cross's four. A
/// lane past them has no recorded member (`is_member` false, `may_be_member` true: the
/// conservative readings).
pub const TRACKED_LANES: usize = 4;

impl TrackMap {
    /// For each lane in `lanes`, the car on it that has not exited and is most likely its
    /// member ([`member_rank`]).
    pub fn from_sensors(lanes: LaneSet, others: &[DetectedCar]) -> TrackMap {
        let mut m = TrackMap::default();
        for (i, slot) in m.0.iter_mut().enumerate() {
            let lane = InLane(i as u8);
            if !lanes.contains(lane) {
                continue;
            }
            let best = others
                .iter()
                .filter(|c| c.lane == lane && c.zone != Zone::Exited && c.is_finite())
                .min_by(|a, b| {
                    let (ka, kb) = (member_rank(a), member_rank(b));
                    ka.0.cmp(&kb.0).then(ka.1.total_cmp(&kb.1))
                });
            if let Some(c) = best {
                *slot = Some(c.track);
            }
        }
        m
    }

    /// The member track of `lane`, if known.
    pub fn get(&self, lane: InLane) -> Option<u16> {
        self.0.get(usize::from(lane.index())).copied().flatten()
    }

    /// True only if `c` is the recorded member of its lane.
    pub fn is_member(&self, c: &DetectedCar) -> bool {
        self.get(c.lane) == Some(c.track)
    }

    /// True if `c` is the recorded member of its lane, or no member was recorded for the lane
    /// (the conservative reading for waits).
    pub fn may_be_member(&self, c: &DetectedCar) -> bool {
        self.get(c.lane).is_none_or(|t| t == c.track)
    }
}

/// The order in which the cars of a lane are taken for its member, lowest first: a lit car
/// that has not committed (still deciding or waiting; members are lit), the nearest first;
/// then a committed one ([`Light::Crossing`]: a member that concluded and committed before this
/// car did), the rear-most first — a member is behind every car of its lane that had committed
/// when its round started (those are never competitors, [`crate::alg::sd::competitors`]), and
/// taking the front-most of them took a car that crossed before the round for the member, so
/// that the V2V guard trusted it (found by timed clearance, `docs/PROTOCOL.md` §15.3); then any
/// other car, the nearest first.
pub fn member_rank(c: &DetectedCar) -> (u8, f32) {
    match c.light {
        Light::Crossing => (1, -c.distance_m),
        l if l.is_on() => (0, c.distance_m),
        _ => (2, c.distance_m),
    }
}

impl TrackMap {
    /// Feeds every recorded track into `h` ([`crate::wire::digest`]).
    pub fn write_digest<H: core::hash::Hasher>(&self, h: &mut H) {
        for t in self.0 {
            h.write_u32(t.map_or(u32::MAX, u32::from));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::alg::sd::tests::car;
    use crate::junction::cross::in_lane;
    use crate::junction::geometry::Arm;

    #[test]
    fn the_member_is_not_a_car_that_crossed_before_it() {
        let gone_in = DetectedCar {
            track: 7,
            ..car(Arm::A4, -9.9, 6.7, Zone::Inside, Light::Crossing)
        };
        let member = DetectedCar {
            track: 8,
            ..car(Arm::A4, 1.0, 0.0, Zone::Approaching, Light::Decided)
        };
        let follower = DetectedCar {
            track: 9,
            ..car(Arm::A4, 8.0, 0.0, Zone::Approaching, Light::Sd)
        };
        let lanes = LaneSet::single(in_lane(Arm::A4));
        let m = TrackMap::from_sensors(lanes, &[gone_in, member, follower]);
        assert_eq!(m.get(in_lane(Arm::A4)), Some(8));
        // the member committed too: the rear-most committed car is it
        let committed = DetectedCar {
            light: Light::Crossing,
            ..member
        };
        let m = TrackMap::from_sensors(lanes, &[gone_in, committed, follower]);
        assert_eq!(m.get(in_lane(Arm::A4)), Some(8));
        // no lit car: the front-most
        let m = TrackMap::from_sensors(lanes, &[follower]);
        assert_eq!(m.get(in_lane(Arm::A4)), Some(9));
    }
}
