//! Cross-checks of the sensors for other cars (ours, outside the paper's model;
//! `docs/PROTOCOL.md` §12). Two faults of a sensor can be seen from inside the car:
//!
//! * **Heard but not seen.** A V2V frame carries an `MSGENTER` from a lane on which the sensors
//!   (with [`crate::perceive::track_memory`]'s ghosts) show no car that has not left: the sensors are
//!   blind to a car that is there. The arm is marked blind and the car does not commit while it
//!   is: it stops before its line (the minimal-risk manoeuvre; a driver or a remote operator
//!   takes over). The mark stays until a car is seen on that arm again (then the sensor only
//!   missed it for a while). Waiting for the heard car's frames to stop does not work: a car
//!   that falls back to SD sends nothing and is still there. The check assumes the sensing
//!   horizon reaches as far as `Paper::range_m`, within which cars compete.
//! * **A frozen view.** A sensor that reports bit-identical detections in two slots in a row
//!   while one of them moves is stuck: no commit while the view stays frozen.
//!
//! A blocked car brakes at its decision point, as without any permission. What cannot be seen
//! from inside the car — a blind sensor for a car that sends nothing, a frozen view of an empty
//! or standing road — is not covered.

use crate::junction::model::{InLane, LaneSet};
use crate::perceive::sensor::STANDING_SPEED;
use crate::perceive::sensor::{DetectedCar, Zone};

/// The cross-check state of one car.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct CrossCheck {
    /// Lanes heard but not seen: blind for the rest of the intersection.
    blind: LaneSet,
    /// Digest of the last slot's raw detections, if any moved.
    last_view: Option<u64>,
    /// This slot's view repeated the last one.
    stuck: bool,
}

impl CrossCheck {
    /// Nothing heard, nothing seen.
    pub const fn new() -> CrossCheck {
        CrossCheck {
            blind: LaneSet::EMPTY,
            last_view: None,
            stuck: false,
        }
    }

    /// Checks this slot's detections (`raw`, without ghosts) for a frozen view; true if it is
    /// one. An arm on which a car is seen again is no longer blind (the sensor missed it for a
    /// while, [`crate::perceive::track_memory`]'s ghosts covered that).
    pub fn view(&mut self, raw: &[DetectedCar]) -> bool {
        for d in raw.iter().filter(|d| d.zone != Zone::Exited) {
            self.blind = self.blind.without(d.lane);
        }
        let moving = raw.iter().any(|d| d.speed > STANDING_SPEED);
        let digest = moving.then(|| view_digest(raw));
        self.stuck = digest.is_some() && digest == self.last_view;
        self.last_view = digest;
        self.stuck
    }

    /// An `MSGENTER` heard from incoming lane `lane`; true if that lane shows no car in `seen`
    /// (it is then blind).
    pub fn heard(&mut self, lane: InLane, own: InLane, seen: &[DetectedCar]) -> bool {
        let unseen = CrossCheck::would_mark(lane, own, seen);
        if unseen {
            self.mark(lane);
        }
        unseen
    }

    /// Marks `lane` blind (an `MSGENTER` from it was heard, [`CrossCheck::would_mark`]).
    pub fn mark(&mut self, lane: InLane) {
        self.blind = self.blind.with(lane);
    }

    /// True if hearing an `MSGENTER` from `lane` would mark it blind: not the own lane, and no
    /// car in `seen` on it.
    pub fn would_mark(lane: InLane, own: InLane, seen: &[DetectedCar]) -> bool {
        lane != own
            && !seen
                .iter()
                .any(|d| d.lane == lane && d.zone != Zone::Exited)
    }

    /// True if a commit is blocked: a blind arm, or a frozen view.
    pub fn blocks(&self) -> bool {
        self.stuck || !self.blind.is_empty()
    }

    /// The lanes heard but not seen.
    pub fn blind(&self) -> LaneSet {
        self.blind
    }

    /// Feeds the state into `h` ([`crate::wire::digest`]).
    pub fn write_digest<H: core::hash::Hasher>(&self, h: &mut H) {
        self.blind.write_digest(h);
        h.write_u64(self.last_view.unwrap_or(0));
        h.write_u8(u8::from(self.stuck));
    }
}

/// A 64-bit digest of the detections' tracks, distances and speeds, one multiply-mix per
/// detection (byte-wise FNV cost ten: with a hundred cars in range this ran in every car's
/// every slot). Two views with equal digests are taken as equal; a collision could only make
/// a car wait (a frozen view blocks commits), never commit.
fn view_digest(raw: &[DetectedCar]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325 ^ raw.len() as u64;
    for d in raw {
        let w = u64::from(d.distance_m.to_bits()) | u64::from(d.speed.to_bits()) << 32;
        h = mix(h ^ w ^ u64::from(d.track).rotate_left(24));
    }
    h
}

/// A 64-bit finaliser (MurmurHash3's `fmix64`): every input bit reaches every output bit.
fn mix(mut x: u64) -> u64 {
    x ^= x >> 33;
    x = x.wrapping_mul(0xff51_afd7_ed55_8ccd);
    x ^= x >> 33;
    x = x.wrapping_mul(0xc4ce_b9fe_1a85_ec53);
    x ^ x >> 33
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::junction::cross::in_lane;
    use crate::junction::geometry::Arm;
    use crate::perceive::sensor::Light;

    fn det(arm: Arm, distance_m: f32, speed: f32) -> DetectedCar {
        DetectedCar {
            track: 1,
            lane: arm.in_lane(),
            distance_m,
            speed,
            zone: Zone::Approaching,
            light: Light::Sd,
            indicator: None,
        }
    }

    #[test]
    fn a_heard_lane_without_a_sensed_car_is_blind_until_a_car_is_seen_there() {
        let mut c = CrossCheck::new();
        let e = Arm::A2.in_lane();
        assert!(!c.heard(e, Arm::A1.in_lane(), &[det(Arm::A2, 30.0, 10.0)]));
        assert!(!c.blocks());
        assert!(c.heard(e, Arm::A1.in_lane(), &[det(Arm::A3, 30.0, 10.0)]));
        assert!(c.blocks() && c.blind().contains(in_lane(Arm::A2)));
        assert!(!c.heard(e, Arm::A1.in_lane(), &[det(Arm::A2, 30.0, 10.0)]));
        assert!(c.blocks(), "blind until a car is seen there");
        c.view(&[det(Arm::A2, 30.0, 10.0)]);
        assert!(!c.blocks());
        let own = Arm::A1.in_lane();
        assert!(!CrossCheck::new().heard(own, Arm::A1.in_lane(), &[]));
    }

    #[test]
    fn a_frozen_view_of_moving_cars_is_stuck_a_standing_one_is_not() {
        let mut c = CrossCheck::new();
        let moving = [det(Arm::A2, 30.0, 10.0)];
        assert!(!c.view(&moving));
        assert!(c.view(&moving) && c.blocks());
        assert!(!c.view(&[det(Arm::A2, 29.0, 10.0)]));
        let standing = [det(Arm::A2, 1.0, 0.0)];
        assert!(!c.view(&standing) && !c.view(&standing));
        assert!(!c.view(&[]) && !c.view(&[]));
    }
}
