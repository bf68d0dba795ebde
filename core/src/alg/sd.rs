//! Alg. 1 of the paper (Sec. IV-A): the sensor-detector (SD) conditions COND1–COND3, the switch
//! to V2V, and the SD-mode crossing rule the paper leaves open (`docs/DESIGN.md` §3.3).
//!
//! * COND1 — no vehicle within the radius on the other incoming lanes: cross in SD.
//! * COND2 — an obstacle ahead on the own lane: follow it in SD.
//! * COND3 — another car is already competing (its light shows it has decided or is crossing):
//!   wait in SD until at least one lit car exits; after that the car may join the next V2V round.
//! * none — switch to V2V (start Alg. 2a).
//!
//! The SD crossing rule treats the intersection as one critical section guarded by what the
//! sensors see (every other arm is assumed to conflict: SD does not know other cars' routes):
//! a car may commit to entering only if no car on another arm is inside or committed (light
//! [`Light::Crossing`]), and no car on another arm that has precedence is close enough to claim
//! the intersection. Precedence: lit cars (V2V) first, then lower arm index.

use crate::alg::mixed;
use crate::alg::timed_clearance::{self, Reach};
use crate::junction::kinematics::stopping_distance;
use crate::junction::model::{InLane, LaneSet, MAX_INCOMING};
use crate::junction::view::JunctionView;
use crate::params::Params;
use crate::perceive::indicator;
use crate::perceive::sensor::{DetectedCar, Light, SensorFrame, Zone};

/// COND1–COND3 evaluated on one sensor frame.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Conditions {
    /// COND1: nobody to compete with.
    pub cond1: bool,
    /// COND2: an obstacle ahead on the own lane.
    pub cond2: bool,
    /// COND3: another car is already competing (after the latch of [`Cond3Latch`]).
    pub cond3: bool,
}

impl Conditions {
    /// True if none holds: Alg. 1 switches to V2V.
    pub fn switch_to_v2v(&self) -> bool {
        !(self.cond1 || self.cond2 || self.cond3)
    }
}

/// Distance within which a car on another arm competes with us: `R` plus its stopping distance
/// plus the sensing margin (the same look-ahead as its own send-ENTER condition, eq. (2)).
pub fn competitor_radius(speed: f32, p: &Params) -> f32 {
    p.paper.range_m + stopping_distance(speed, p.vehicle.brake_max) + p.sensing.sense_margin_m
}

/// The competitors of a car on `own`: per other arm, the front-most approaching car that is not
/// committed and is within [`competitor_radius`] (`docs/DESIGN.md` §3.2). Returned as a lane set.
/// A car that shows [`Light::SdOnly`] stays a competitor: leaving it out of some rounds but not
/// others broke agreement in the checker (`docs/PROTOCOL.md` §15); a round that has it ends at
/// once instead (`FallbackReason::PeerLeft`).
pub fn competitors(own: InLane, others: &[DetectedCar], p: &Params) -> LaneSet {
    // per lane, the first of the nearest candidates (one pass)
    let mut front: [Option<&DetectedCar>; MAX_INCOMING] = [None; MAX_INCOMING];
    for c in others {
        if c.lane == own
            || !c.is_finite()
            || c.zone != Zone::Approaching
            || c.light == Light::Crossing
            || crate::perceive::sensor::is_unconnected(c, p)
        {
            continue;
        }
        if let Some(best) = front.get_mut(usize::from(c.lane.index())) {
            if best.is_none_or(|b| c.distance_m.total_cmp(&b.distance_m).is_lt()) {
                *best = Some(c);
            }
        }
    }
    let mut set = LaneSet::EMPTY;
    for c in front.into_iter().flatten() {
        if c.distance_m <= competitor_radius(c.speed, p) {
            set = set.with(c.lane);
        }
    }
    set
}

/// Lanes (any, including the own) with a lit car that has decided or is crossing and has not
/// exited: the cars COND3 waits for.
pub fn decided_lanes(others: &[DetectedCar]) -> LaneSet {
    let mut set = LaneSet::EMPTY;
    for c in others {
        if c.zone != Zone::Exited && matches!(c.light, Light::Decided | Light::Crossing) {
            set = set.with(c.lane);
        }
    }
    set
}

/// The COND3 latch: once a car sees others competing it waits "for at least one vehicle to exit
/// the intersection" (Sec. IV-A). An exit is a lit car seen in one slot and gone (or exited) the
/// next. After an exit the latch is released for good and COND3 no longer holds.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Cond3Latch {
    prev_lit: LaneSet,
    latched: bool,
    released: bool,
}

impl Cond3Latch {
    /// Updates with this slot's sensing; returns COND3.
    pub fn update(&mut self, own: InLane, others: &[DetectedCar]) -> bool {
        let lit = decided_lanes(others);
        let exit_seen = !self.prev_lit.minus(lit).is_empty();
        self.prev_lit = lit;
        if self.released {
            return false;
        }
        let competing_other = !lit.without(own).is_empty();
        if exit_seen && (self.latched || competing_other) {
            self.released = true;
            self.latched = false;
            return false;
        }
        if competing_other {
            self.latched = true;
        }
        self.latched
    }

    /// A latch already released for good (a car that took part in a round and re-competes).
    pub const fn released() -> Cond3Latch {
        Cond3Latch {
            prev_lit: LaneSet::EMPTY,
            latched: false,
            released: true,
        }
    }

    /// True once released.
    pub fn is_released(&self) -> bool {
        self.released
    }
}

impl Cond3Latch {
    /// Feeds the latch into `h` ([`crate::wire::digest`]).
    pub fn write_digest<H: core::hash::Hasher>(&self, h: &mut H) {
        self.prev_lit.write_digest(h);
        h.write_u8(u8::from(self.latched) | (u8::from(self.released) << 1));
    }
}

/// Evaluates COND1–COND3 (COND3 through `latch`).
pub fn conditions(
    own: InLane,
    frame: &SensorFrame<'_>,
    p: &Params,
    latch: &mut Cond3Latch,
) -> Conditions {
    let cond3 = latch.update(own, frame.others);
    Conditions {
        cond1: competitors(own, frame.others, p).is_empty(),
        cond2: frame.front.is_some(),
        cond3,
    }
}

/// How close a car at `speed` must be to its stop line to claim the intersection: it could
/// enter within the next two slots at full acceleration, or cannot stop any more; plus the
/// sensing margin.
pub fn claim_distance(speed: f32, p: &Params) -> f32 {
    let v = if speed > 0.0 { speed } else { 0.0 };
    let v2 = v + 2.0 * p.vehicle.accel_max * p.paper.slot_s;
    stopping_distance(v2, p.vehicle.brake_max)
        + 2.0 * v2 * p.paper.slot_s
        + p.sensing.sense_margin_m
        + p.tuning.stop_gap_m
}

/// The SD rule's precedence: a car on incoming lane `lane` whose light `lit` is on, or whose
/// lane comes first in the junction's precedence order (the order its incoming lanes are
/// declared in; on the paper's cross the arms'), goes before a car on `other`
/// (`docs/PROTOCOL.md` §7); [`crate::alg::holding::holds`] relies on the same order.
pub fn precedes(lit: bool, lane: InLane, other: InLane) -> bool {
    lit || lane.index() < other.index()
}

/// True if `c` must be treated as committed: inside, or lit `Crossing` while approaching, or
/// with non-finite fields (unknown state: assume the worst); with mixed traffic also any car
/// that cannot stop before its line any more ([`mixed::cannot_stop`]).
pub(crate) fn blocks_as_committed(c: &DetectedCar, p: &Params) -> bool {
    if !c.is_finite() {
        return true; // unknown state: assume the worst
    }
    c.zone == Zone::Inside
        || (c.zone == Zone::Approaching && c.light == Light::Crossing)
        || (p.rules.mixed_traffic && mixed::cannot_stop(c, p))
}

/// The SD-mode crossing rule (`docs/DESIGN.md` §3.3): may a car on route `own` commit to
/// entering now?
///
/// Blocked by any car on another arm that is inside or committed, by any lit (V2V) car on
/// another arm within its claim distance, and by any car on a lower-index arm within its claim
/// distance. Safe with no radio at all; deadlock-free because the precedence is a total order and
/// committed cars never wait. With route-aware SD ([`crate::perceive::indicator`], `docs/PROTOCOL.md`
/// §15) a car that signals a route that cannot conflict with `own` any more blocks nothing, and
/// with timed clearance ([`crate::alg::timed_clearance`]) neither does a committed car that surely
/// leaves the collision area before the own car, at most at `reach`, can get there.
pub fn sd_clear(own: &JunctionView, reach: &Reach, others: &[DetectedCar], p: &Params) -> bool {
    for c in others {
        let lane = c.lane;
        if !own.has_lane(lane) {
            return false; // a lane the junction does not have: unknown state, assume the worst
        }
        if lane == own.own_lane()
            || indicator::cannot_conflict(own, c, p)
            || timed_clearance::clears_in_time(own, reach, c, others, p)
        {
            continue;
        }
        if blocks_as_committed(c, p) {
            return false;
        }
        if c.zone != Zone::Approaching {
            continue;
        }
        let near = c.distance_m <= claim_distance(c.speed, p);
        if near && precedes(c.light.is_on(), lane, own.own_lane()) {
            return false;
        }
    }
    true
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::junction::cross::lanes_of;
    use crate::junction::geometry::Arm;
    use crate::junction::geometry::{Route, Turn};

    /// A detected car on `arm` whose track is the arm's index (shared with the guard tests).
    pub(crate) fn car(arm: Arm, d: f32, v: f32, zone: Zone, light: Light) -> DetectedCar {
        DetectedCar {
            track: arm.index() as u16,
            lane: arm.in_lane(),
            distance_m: d,
            speed: v,
            zone,
            light,
            indicator: None,
        }
    }

    #[test]
    fn competitors_take_the_front_car_per_arm_within_the_radius() {
        let p = Params::default();
        let mut others = [
            car(Arm::A2, 100.0, 12.0, Zone::Approaching, Light::Sd),
            car(Arm::A2, 120.0, 12.0, Zone::Approaching, Light::Sd),
            car(Arm::A3, 500.0, 12.0, Zone::Approaching, Light::Sd),
            car(Arm::A4, 5.0, 3.0, Zone::Approaching, Light::Crossing),
            car(Arm::A1, 10.0, 3.0, Zone::Approaching, Light::Sd), // own arm
        ];
        let s = competitors(Arm::A1.in_lane(), &others, &p);
        assert_eq!(s, lanes_of(&[Arm::A2]));
        // a car with its light off has no V2V: no competitor, unless every car is connected
        for c in &mut others {
            if c.light == Light::Sd {
                c.light = Light::Off;
            }
        }
        assert!(competitors(Arm::A1.in_lane(), &others, &p).is_empty());
        let paper = Params::paper();
        assert_eq!(
            competitors(Arm::A1.in_lane(), &others, &paper),
            lanes_of(&[Arm::A2])
        );
    }

    #[test]
    fn sd_rule_yields_to_committed_lit_and_lower_arms() {
        let p = Params::default();
        let far = car(Arm::A1, 80.0, 12.0, Zone::Approaching, Light::Off);
        assert!(sd_clear(
            &JunctionView::cross(Route::with_turn(Arm::A2, Turn::Straight), 3.5),
            &Reach::UNKNOWN,
            &[far],
            &p
        ));
        let near_low = car(Arm::A1, 2.0, 0.0, Zone::Approaching, Light::Off);
        assert!(!sd_clear(
            &JunctionView::cross(Route::with_turn(Arm::A2, Turn::Straight), 3.5),
            &Reach::UNKNOWN,
            &[near_low],
            &p
        ));
        // the lower arm does not yield to the higher one
        let near_high = car(Arm::A2, 2.0, 0.0, Zone::Approaching, Light::Off);
        assert!(sd_clear(
            &JunctionView::cross(Route::with_turn(Arm::A1, Turn::Straight), 3.5),
            &Reach::UNKNOWN,
            &[near_high],
            &p
        ));
        let lit = car(Arm::A3, 2.0, 0.0, Zone::Approaching, Light::Decided);
        assert!(!sd_clear(
            &JunctionView::cross(Route::with_turn(Arm::A1, Turn::Straight), 3.5),
            &Reach::UNKNOWN,
            &[lit],
            &p
        ));
        let inside = car(Arm::A4, -2.0, 5.0, Zone::Inside, Light::Off);
        assert!(!sd_clear(
            &JunctionView::cross(Route::with_turn(Arm::A1, Turn::Straight), 3.5),
            &Reach::UNKNOWN,
            &[inside],
            &p
        ));
        let committed = car(Arm::A4, 30.0, 12.0, Zone::Approaching, Light::Crossing);
        assert!(!sd_clear(
            &JunctionView::cross(Route::with_turn(Arm::A1, Turn::Straight), 3.5),
            &Reach::UNKNOWN,
            &[committed],
            &p
        ));
        let nan = car(Arm::A4, f32::NAN, 12.0, Zone::Approaching, Light::Off);
        assert!(!sd_clear(
            &JunctionView::cross(Route::with_turn(Arm::A1, Turn::Straight), 3.5),
            &Reach::UNKNOWN,
            &[nan],
            &p
        ));
        let exited = car(Arm::A4, -20.0, 12.0, Zone::Exited, Light::Off);
        assert!(sd_clear(
            &JunctionView::cross(Route::with_turn(Arm::A1, Turn::Straight), 3.5),
            &Reach::UNKNOWN,
            &[exited],
            &p
        ));
    }

    #[test]
    fn a_car_on_a_lane_the_junction_lacks_blocks_the_sd_rule() {
        let p = Params::default();
        let own = JunctionView::cross(Route::with_turn(Arm::A1, Turn::Straight), 3.5);
        let far = car(Arm::A2, 80.0, 12.0, Zone::Approaching, Light::Off);
        assert!(sd_clear(&own, &Reach::UNKNOWN, &[far], &p));
        // the cross has incoming lanes 0..=3: lane 4 is an unknown state, even far and unlit
        let nowhere = DetectedCar {
            lane: InLane::new(4).unwrap(),
            ..far
        };
        assert!(!sd_clear(&own, &Reach::UNKNOWN, &[nowhere], &p));
    }

    #[test]
    fn cond3_latches_until_a_lit_car_exits() {
        let mut l = Cond3Latch::default();
        let decided = [
            car(Arm::A2, 10.0, 5.0, Zone::Approaching, Light::Decided),
            car(Arm::A3, 12.0, 5.0, Zone::Approaching, Light::Decided),
        ];
        assert!(!l.update(Arm::A1.in_lane(), &[]));
        assert!(l.update(Arm::A1.in_lane(), &decided));
        assert!(l.update(Arm::A1.in_lane(), &decided));
        // A2 exits, A3 still decided: released anyway (waited for at least one exit)
        let after = [
            car(Arm::A2, -20.0, 5.0, Zone::Exited, Light::Off),
            decided[1],
        ];
        assert!(!l.update(Arm::A1.in_lane(), &after));
        assert!(l.is_released());
        assert!(!l.update(Arm::A1.in_lane(), &decided));
    }
}
