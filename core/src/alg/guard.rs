//! The V2V guards: the checks a car with MAINCTRL priority makes at its decision point before
//! it commits (our addition to Sec. III-C, `docs/PROTOCOL.md` §3): no unordered car is inside
//! or committed, and every conflicting proceeding car ahead of it in the crossing order has
//! cleared the collision area.

use crate::alg::sd::blocks_as_committed;
use crate::alg::timed_clearance::{self, Reach};
use crate::junction::model::{LaneSet, MovementId};
use crate::junction::view::JunctionView;
use crate::params::Params;
use crate::perceive::indicator;
use crate::perceive::sensor::{DetectedCar, Light, Zone};
use crate::perceive::tracks::TrackMap;

/// The guard a V2V car with priority applies before committing: no car on another arm is
/// inside or committed, except on the `trusted` lanes: round members whose crossing MAINCTRL
/// already orders (earlier proceeding cars, checked by [`member_cleared`], and proceeding cars
/// whose routes do not conflict). Every other member that is crossing has left the round
/// (fallen back to SD) and is treated like any other car: as in the SD rule, with route-aware
/// SD one whose signalled route cannot conflict with `own` any more blocks nothing
/// ([`indicator::cannot_conflict`]), and with timed clearance neither does one that surely
/// leaves the collision area before the own car, at most at `reach`, can get there
/// ([`timed_clearance::clears_in_time`]).
pub fn v2v_clear(
    own: &JunctionView,
    reach: &Reach,
    trusted: LaneSet,
    tracks: &TrackMap,
    others: &[DetectedCar],
    p: &Params,
) -> bool {
    others.iter().all(|c| {
        own.has_lane(c.lane)
            && (c.lane == own.own_lane()
                || (trusted.contains(c.lane) && tracks.is_member(c))
                || !blocks_as_committed(c, p)
                || indicator::cannot_conflict(own, c, p)
                || timed_clearance::clears_in_time(own, reach, c, others, p))
    })
}

/// The guard between two cars of one round that both proceed: a car may commit only once every
/// conflicting car ahead of it in the crossing order has committed and its rear has left the
/// collision area `col` (sensed as the member's track; an exited member is clear). This keeps
/// MAINCTRL's order even when the earlier car was delayed (e.g. by its own guard). With timed
/// clearance a committed member that surely leaves `col` before the own car on `own`, at most
/// at `reach`, can get there counts as cleared ([`timed_clearance::clears_in_time`]).
pub fn member_cleared(
    own: &JunctionView,
    reach: &Reach,
    member: MovementId,
    tracks: &TrackMap,
    others: &[DetectedCar],
    p: &Params,
) -> bool {
    let exit = own.col_exit_of(member).unwrap_or(0.0);
    let lane = own.from(member);
    others
        .iter()
        .filter(|c| {
            Some(c.lane) == lane
                && tracks.may_be_member(c)
                && c.zone != Zone::Exited
                && c.light.is_on()
        })
        .all(|c| {
            c.is_finite()
                && c.light == Light::Crossing
                && c.zone == Zone::Inside
                && (-c.distance_m - p.vehicle.car_length_m >= exit + p.sensing.sense_margin_m
                    || timed_clearance::clears_in_time(own, reach, c, others, p))
        })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::alg::sd::tests::car;
    use crate::junction::cross::{self, lanes_of};
    use crate::junction::geometry::{Arm, Route, Turn};

    /// The own route of the tests: A2 straight (crosses A1 straight in S2).
    const OWN: Route = Route::with_turn(Arm::A2, Turn::Straight);

    /// The own car's view of the cross.
    fn own() -> JunctionView {
        JunctionView::cross(OWN, 3.5)
    }

    #[test]
    fn v2v_guard_ignores_members() {
        let inside = car(Arm::A3, -2.0, 5.0, Zone::Inside, Light::Crossing);
        let tracks = TrackMap::from_sensors(lanes_of(&[Arm::A3]), &[inside]);
        assert!(v2v_clear(
            &own(),
            &Reach::UNKNOWN,
            lanes_of(&[Arm::A3]),
            &tracks,
            &[inside],
            &Params::default()
        ));
        assert!(!v2v_clear(
            &own(),
            &Reach::UNKNOWN,
            lanes_of(&[Arm::A2]),
            &tracks,
            &[inside],
            &Params::default()
        ));
        // a follower on the member's lane is not trusted
        let follower = DetectedCar {
            track: 99,
            distance_m: 3.0,
            zone: Zone::Approaching,
            ..inside
        };
        assert!(!v2v_clear(
            &own(),
            &Reach::UNKNOWN,
            lanes_of(&[Arm::A3]),
            &tracks,
            &[inside, follower],
            &Params::default()
        ));
    }

    /// An unordered car inside whose signalled route cannot conflict with the own one (route-aware
    /// SD, `docs/PROTOCOL.md` §15.1) blocks a V2V car no more than an SD one; without the rule, or
    /// on a conflicting route, it blocks.
    #[test]
    fn v2v_guard_skips_an_unordered_car_that_cannot_conflict() {
        let p = Params::default();
        // OWN is A2 straight; A4 straight (the opposite arm) shares no subsection with it
        let opposite = DetectedCar {
            indicator: Some(Turn::Straight),
            ..car(Arm::A4, -2.0, 5.0, Zone::Inside, Light::Crossing)
        };
        assert!(OWN
            .col(Route::with_turn(Arm::A4, Turn::Straight))
            .is_empty());
        let t = TrackMap::default();
        let clear = |c: DetectedCar, p: &Params| {
            v2v_clear(&own(), &Reach::UNKNOWN, LaneSet::EMPTY, &t, &[c], p)
        };
        assert!(clear(opposite, &p));
        assert!(!clear(opposite, &Params::paper()));
        let crossing = DetectedCar {
            lane: Arm::A1.in_lane(),
            ..opposite
        };
        assert!(!clear(crossing, &p));
        // a lane the cross does not have: unknown state, blocks even approaching far and unlit
        let far = car(Arm::A3, 80.0, 12.0, Zone::Approaching, Light::Off);
        assert!(clear(far, &p));
        let nowhere = DetectedCar {
            lane: crate::junction::model::InLane::new(9).unwrap(),
            ..far
        };
        assert!(!clear(nowhere, &p));
    }

    #[test]
    fn member_cleared_waits_for_commit_and_for_the_rear_to_leave_col() {
        let p = Params::default();
        // COL with the own route: S2, 3.5..7 m along m
        let m = cross::movement(Route::with_turn(Arm::A1, Turn::Straight));
        let at = |d: f32, zone, light| [car(Arm::A1, d, 10.0, zone, light)];
        let t = TrackMap::default();
        assert!(!member_cleared(
            &own(),
            &Reach::UNKNOWN,
            m,
            &t,
            &at(20.0, Zone::Approaching, Light::Decided),
            &p
        ));
        assert!(!member_cleared(
            &own(),
            &Reach::UNKNOWN,
            m,
            &t,
            &at(5.0, Zone::Approaching, Light::Crossing),
            &p
        ));
        assert!(!member_cleared(
            &own(),
            &Reach::UNKNOWN,
            m,
            &t,
            &at(-8.0, Zone::Inside, Light::Crossing),
            &p
        ));
        // rear at 13.5 - 4.5 = 9 m >= 7 + 2 m margin
        assert!(member_cleared(
            &own(),
            &Reach::UNKNOWN,
            m,
            &t,
            &at(-13.5, Zone::Inside, Light::Crossing),
            &p
        ));
        assert!(member_cleared(
            &own(),
            &Reach::UNKNOWN,
            m,
            &t,
            &at(-20.0, Zone::Exited, Light::Off),
            &p
        ));
        assert!(member_cleared(&own(), &Reach::UNKNOWN, m, &t, &[], &p));
    }
}
