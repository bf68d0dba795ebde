//! Timed clearance (ours, `docs/PROTOCOL.md` §15.3; [`crate::rules::Rules::timed_clearance`]): a car may
//! commit while a conflicting car is still in their collision area, if that car surely leaves
//! the area before the own car can reach it.
//!
//! The paper's guards (the SD rule of Alg. 1 and the MAINCTRL order of Sec. III-C, with our
//! guards of `docs/PROTOCOL.md` §3 and §7) let a car commit only once a conflicting car inside
//! has left `COL`; a car waiting at its line then starts from rest, and the intersection stands
//! empty while it covers the metres to `COL` (about 1.5 s of every hand-over in queues). This
//! rule starts it earlier, on two bounds:
//!
//! * **the other car leaves `COL` by `t_c`**: it is connected, inside and shows
//!   [`Light::Crossing`] (it has committed, and a committed connected car drives the cruise law
//!   and car following only, never stops for the intersection), its route is known from its
//!   indicator ([`crate::perceive::indicator`]), it moves at `v_c` or faster (the sensed speed less
//!   [`SPEED_MARGIN`], at most the cruise speed: below it the cruise law never decelerates), and
//!   nothing ahead of it on its way can make car following slow it down before its rear is out
//!   ([`free_ahead`]); so its rear is `sense_margin_m` past `COL` after
//!   `t_c = (x_exit + margin − x_rear) / v_c`;
//! * **the own car reaches `COL` no earlier than `t_own`**: from the most advanced position the
//!   estimate allows and its fastest speed (three deviations each), at `accel_max` all the way
//!   (no cruise cap), it covers the distance to its entry into `COL` (eq. (6)'s `x_COL`) in
//!   `t_own`.
//!
//! The car commits if `t_c + ` [`CLEARANCE_MARGIN_S`] `≤ t_own`. Nothing else of the guards
//! changes: every other car is checked as before, and a car without V2V, with an unknown route,
//! a ghost of a lost track (kept standing, [`crate::perceive::track_memory`]) or any car whose state is
//! not finite never counts as clearing in time.

use crate::alg::own_path;
use crate::alg::tuning::{
    FOLLOW_GAP_GAIN, FOLLOW_GAP_M, FOLLOW_MIN_GAP_M, FOLLOW_SPEED_GAIN, FOLLOW_TIME_GAP_S,
};
use crate::junction::model::MovementId;
use crate::junction::view::JunctionView;
use crate::params::Params;
use crate::perceive::indicator;
use crate::perceive::sensor::{DetectedCar, Light, Zone};

/// Seconds between the other car's rear leaving `COL` and the own front reaching it, at least.
pub const CLEARANCE_MARGIN_S: f32 = 0.5;
pub use crate::junction::kinematics::Reach;
pub use crate::perceive::sensor::SPEED_MARGIN;
/// The other car must move at least this fast (after [`SPEED_MARGIN`]), m/s.
pub const MIN_SPEED: f32 = 1.0;

/// True if `c`, a car in the collision area of the own route `own`, surely leaves it before a
/// car with `reach` can get there (the module doc), with `others` the cars the sensors see
/// (`c` among them or not). Always `false` with [`crate::rules::Rules::timed_clearance`] off.
pub fn clears_in_time(
    own: &JunctionView,
    reach: &Reach,
    c: &DetectedCar,
    others: &[DetectedCar],
    p: &Params,
) -> bool {
    if !p.rules.timed_clearance
        || !reach.is_known()
        || c.zone != Zone::Inside
        || c.light != Light::Crossing
        || !c.is_finite()
    {
        return false;
    }
    let Some(r) = indicator::signalled_movement(own, c, p) else {
        return false;
    };
    let Some(entry) = own.path().col_entry(own.col(r)) else {
        return false;
    };
    let v_c = (c.speed - SPEED_MARGIN).min(p.vehicle.cruise_speed);
    if v_c.is_nan() || v_c < MIN_SPEED {
        return false;
    }
    let to_clear = indicator::rear_to_clear(own, r, c, p).max(0.0);
    let t_c = to_clear / v_c;
    t_c + CLEARANCE_MARGIN_S <= earliest_arrival(entry - reach.front_m, reach.speed, p)
        && free_ahead(
            own,
            c,
            r,
            Clearing {
                travel: to_clear,
                seconds: t_c,
            },
            others,
            p,
        )
}

/// What the other car has left to do before its rear is out of `COL`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Clearing {
    /// Metres its front still travels.
    pub travel: f32,
    /// Seconds it takes at most (at the lower bound of its speed).
    pub seconds: f32,
}

/// The earliest time a car at `v` covers `d` metres at `accel_max` (0 if `d ≤ 0`).
fn earliest_arrival(d: f32, v: f32, p: &Params) -> f32 {
    if d.is_nan() || d <= 0.0 {
        return 0.0;
    }
    let v = v.max(0.0);
    let a = p.vehicle.accel_max;
    (libm::sqrtf(v * v + 2.0 * a * d) - v) / a
}

/// The gap (rear of the car ahead to the front of the car) that keeps car following (COND2,
/// [`crate::alg::tuning`]) from slowing a car while it covers `travel` metres at speeds
/// up to `v_max`, with the car ahead at `v_ahead` or faster: the follow law's output
/// `GAIN·(g − GAP − TGAP·v) + SPEED_GAIN·(v_f − v)` is not negative for `v ≤ v_max`,
/// `v_f ≥ v_ahead` and every gap `g` down to the returned one minus `travel` (and that gap is
/// above the full-braking gap); plus the sensing margin.
pub fn free_gap_m(travel: f32, v_max: f32, v_ahead: f32, p: &Params) -> f32 {
    let follow = FOLLOW_GAP_M
        + FOLLOW_TIME_GAP_S * v_max
        + FOLLOW_SPEED_GAIN / FOLLOW_GAP_GAIN * (v_max - v_ahead);
    travel + follow.max(FOLLOW_MIN_GAP_M) + p.sensing.sense_margin_m
}

/// True if no car the sensors see can be ahead of `c` (on route `r`) on its way closer than
/// [`free_gap_m`] while `c` clears: every other car inside or gone whose route is known and
/// leads to `c`'s outgoing lane is behind `c` or far enough ahead; a car whose route is not
/// known may be on any outgoing lane after any path through the intersection, so every place it
/// may be must be behind `c` or far enough ahead. Approaching cars are behind every car inside.
/// While `c` clears, its speed stays below its sensed speed plus [`SPEED_MARGIN`] plus what
/// `accel_max` adds (or the cruise speed, if higher), and a car ahead stays above its sensed
/// speed less the margin less what braking at `brake_max` takes off.
pub fn free_ahead(
    j: &JunctionView,
    c: &DetectedCar,
    r: MovementId,
    clearing: Clearing,
    others: &[DetectedCar],
    p: &Params,
) -> bool {
    let Some(length) = j.length_m(r) else {
        return false;
    };
    // positions along the outgoing lane: the front's distance past the end of the path
    let s_c = -c.distance_m - length;
    let v_now = c.speed + SPEED_MARGIN;
    let v_max =
        v_now.max((v_now + p.vehicle.accel_max * clearing.seconds).min(p.vehicle.cruise_speed));
    others.iter().all(|d| {
        if d.zone == Zone::Approaching || core::ptr::eq(d, c) || same_car(d, c) {
            return true;
        }
        if !d.is_finite() {
            return false;
        }
        let v_ahead = (d.speed - SPEED_MARGIN - p.vehicle.brake_max * clearing.seconds).max(0.0);
        let need = free_gap_m(clearing.travel, v_max, v_ahead, p) + p.vehicle.car_length_m;
        // a car of its own arm ahead on the part of its path they share (PROTOCOL §17)
        let ahead = c.distance_m - d.distance_m;
        if p.rules.path_following && ahead > 0.0 && own_path::on_shared_part(j, r, d, p) {
            return ahead >= need;
        }
        let route = indicator::signalled_movement(j, d, p);
        let (nearest, farthest) = match route.map(|rd| (rd, j.length_m(rd))) {
            Some((rd, _)) if j.to(rd) != j.to(r) => return true,
            Some((_, Some(l))) => {
                let s = -d.distance_m - l;
                (s, s)
            }
            // a path from the shortest to the longest of the junction
            _ => (
                -d.distance_m - j.longest_m(),
                -d.distance_m - j.shortest_m(),
            ),
        };
        farthest <= s_c || nearest - s_c >= need
    })
}

/// True if `d` is the detection `c` (same track and arm: the sensors' identity of a car).
fn same_car(d: &DetectedCar, c: &DetectedCar) -> bool {
    d.track == c.track && d.lane == c.lane
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::alg::sd::tests::car;
    use crate::junction::cross;
    use crate::junction::geometry::{Arm, Route, Turn};

    fn crossing(arm: Arm, turn: Turn, d: f32, v: f32) -> DetectedCar {
        DetectedCar {
            indicator: Some(turn),
            ..car(arm, d, v, Zone::Inside, Light::Crossing)
        }
    }

    /// A car at rest at its line (its front 1.5 m before it).
    const AT_LINE: Reach = Reach {
        front_m: -1.5,
        speed: 0.0,
    };

    #[test]
    fn a_car_leaving_fast_clears_in_time_and_a_slow_or_unknown_one_does_not() {
        let p = Params::default();
        let own = &JunctionView::cross(Route::with_turn(Arm::A1, Turn::Straight), 3.5);
        // A2 straight crosses A1 straight; its front 6 m past its line at 10 m/s
        let fast = crossing(Arm::A2, Turn::Straight, -6.0, 10.0);
        assert!(!own
            .col(cross::movement(Route::with_turn(Arm::A2, Turn::Straight)))
            .is_empty());
        assert!(clears_in_time(own, &AT_LINE, &fast, &[fast], &p));
        // too slow to leave first
        let slow = crossing(Arm::A2, Turn::Straight, -1.0, 2.5);
        assert!(!clears_in_time(own, &AT_LINE, &slow, &[slow], &p));
        // the own car already rolling fast reaches COL first
        let rolling = Reach {
            front_m: -1.5,
            speed: 12.0,
        };
        assert!(!clears_in_time(own, &rolling, &fast, &[fast], &p));
        // no indicator, no V2V light, not committed, the rule off, the own car unknown
        let unsignalled = DetectedCar {
            indicator: None,
            ..fast
        };
        assert!(!clears_in_time(own, &AT_LINE, &unsignalled, &[], &p));
        let not_committed = DetectedCar {
            light: Light::Decided,
            ..fast
        };
        assert!(!clears_in_time(own, &AT_LINE, &not_committed, &[], &p));
        let off = Params {
            rules: crate::rules::Rules {
                timed_clearance: false,
                ..p.rules
            },
            ..p
        };
        assert!(!clears_in_time(own, &AT_LINE, &fast, &[fast], &off));
        assert!(!clears_in_time(own, &Reach::UNKNOWN, &fast, &[fast], &p));
        let nan = DetectedCar {
            speed: f32::NAN,
            ..fast
        };
        assert!(!clears_in_time(own, &AT_LINE, &nan, &[nan], &p));
    }

    #[test]
    fn a_car_ahead_on_its_way_or_of_unknown_route_keeps_the_rule_off() {
        let p = Params::default();
        let own = &JunctionView::cross(Route::with_turn(Arm::A1, Turn::Straight), 3.5);
        let fast = crossing(Arm::A2, Turn::Straight, -6.0, 10.0);
        let r = Route::with_turn(Arm::A2, Turn::Straight);
        // a car gone down the same outgoing lane, 15 m ahead: car following may slow `fast`
        let ahead = DetectedCar {
            track: 9,
            ..crossing(Arm::A2, Turn::Straight, -6.0 - 15.0, 0.0)
        };
        assert!(!clears_in_time(own, &AT_LINE, &fast, &[fast, ahead], &p));
        // far enough ahead, or on another outgoing lane: no effect
        let far = DetectedCar {
            distance_m: -6.0 - 120.0,
            ..ahead
        };
        assert!(clears_in_time(own, &AT_LINE, &fast, &[fast, far], &p));
        let other_lane = DetectedCar {
            lane: Arm::A3.in_lane(),
            indicator: Some(Turn::Straight),
            ..ahead
        };
        assert_ne!(Route::with_turn(Arm::A3, Turn::Straight).nlane(), r.nlane());
        assert!(clears_in_time(
            own,
            &AT_LINE,
            &fast,
            &[fast, other_lane],
            &p
        ));
        // a car of unknown route that may be just ahead
        let unknown = DetectedCar {
            indicator: None,
            light: Light::Off,
            ..ahead
        };
        assert!(!clears_in_time(own, &AT_LINE, &fast, &[fast, unknown], &p));
        // behind it whatever its route: no effect
        let behind = DetectedCar {
            distance_m: -0.5,
            zone: Zone::Inside,
            ..unknown
        };
        assert!(clears_in_time(own, &AT_LINE, &fast, &[fast, behind], &p));
    }

    #[test]
    fn the_free_gap_keeps_the_follow_law_from_braking() {
        let p = Params::default();
        for (travel, v, v_f) in [(17.0, 12.0, 0.0), (8.0, 6.0, 3.0), (3.0, 4.0, 9.0)] {
            let g0 = free_gap_m(travel, v, v_f, &p) - p.sensing.sense_margin_m;
            // the worst the follow law sees: the gap shrunk by `travel`, the car ahead slowest
            let g = g0 - travel;
            assert!(g >= FOLLOW_MIN_GAP_M);
            let a = FOLLOW_GAP_GAIN * (g - FOLLOW_GAP_M - FOLLOW_TIME_GAP_S * v)
                + FOLLOW_SPEED_GAIN * (v_f - v);
            assert!(a >= -1e-4, "{a}");
        }
    }
}
