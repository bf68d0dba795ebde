//! Route-aware SD (ours, `docs/PROTOCOL.md` §15; [`crate::rules::Rules::route_aware_sd`]): what a sensed
//! car's indicator says about where it goes, and when it can no longer conflict with the own
//! route.
//!
//! The paper's SD mode knows nothing of other cars' routes, so the SD rule
//! ([`crate::alg::sd::sd_clear`]) treats the whole intersection as one critical section. A connected
//! car signals its turn on its indicator (left, right, or straight — as the light of Alg. 1, a
//! signal of the protocol that connected cars show truthfully); a car without V2V is never
//! trusted, whatever it signals. With the route of another car known, two facts hold whatever
//! either car does next, because cars only move forward along their routes:
//!
//! * routes with an empty collision area (`COL = ∅`, Sec. III-C) never share a subsection;
//! * a car whose rear has left `COL` (by the sensing margin) never enters it again.

use crate::junction::model::MovementId;
use crate::junction::view::JunctionView;
use crate::params::Params;
use crate::perceive::sensor::{DetectedCar, Zone};

/// The movement of junction `j` that `c` signals, if route-aware SD is on, its indicator is
/// seen and it is trusted (a connected car).
#[inline(never)] // read by most rules: one copy in an MCU image
pub fn signalled_movement(j: &JunctionView, c: &DetectedCar, p: &Params) -> Option<MovementId> {
    if !p.rules.route_aware_sd || crate::perceive::sensor::is_unconnected(c, p) || !c.is_finite() {
        return None;
    }
    j.with_turn(c.lane, c.indicator?)
}

/// True if `c` can never share a zone with the own car (the view `j`'s own movement) from now
/// on: its signalled movement does not conflict with the own one, or it is inside and its rear
/// has left their collision area by the sensing margin. `false` whenever its movement is not
/// known.
#[inline(never)] // called by every rule that reads indicators: one copy in an MCU image
pub fn cannot_conflict(j: &JunctionView, c: &DetectedCar, p: &Params) -> bool {
    let Some(r) = signalled_movement(j, c, p) else {
        return false;
    };
    if j.col(r).is_empty() {
        return true;
    }
    c.zone == Zone::Inside && rear_to_clear(j, r, c, p) <= 0.0
}

/// Metres the rear of `c`, on movement `r`, still has to go to be the sensing margin past the
/// far end of its collision area with the own movement (≤ 0: it has cleared; infinite if they
/// share no zone).
pub fn rear_to_clear(j: &JunctionView, r: MovementId, c: &DetectedCar, p: &Params) -> f32 {
    let exit = j.col_exit_of(r).unwrap_or(f32::INFINITY);
    exit + p.sensing.sense_margin_m - (-c.distance_m - p.vehicle.car_length_m)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::alg::sd::tests::car;
    use crate::junction::geometry::{Arm, Route, Turn};
    use crate::perceive::sensor::Light;

    fn signalling(mut c: DetectedCar, t: Turn) -> DetectedCar {
        c.indicator = Some(t);
        c
    }

    #[test]
    fn only_a_trusted_indicator_of_a_non_conflicting_or_cleared_car_counts() {
        let p = Params::default();
        let own = &JunctionView::cross(Route::with_turn(Arm::A1, Turn::Straight), 3.5); // S1, S2
                                                                                        // the opposite straight route uses S3, S4: no conflict, even inside
        let opposite = signalling(
            car(Arm::A3, -2.0, 5.0, Zone::Inside, Light::Crossing),
            Turn::Straight,
        );
        assert!(cannot_conflict(own, &opposite, &p));
        // without the rule, without an indicator, or from a car without V2V: unknown
        assert!(!cannot_conflict(own, &opposite, &Params::paper()));
        let p_off = Params {
            rules: crate::rules::Rules {
                route_aware_sd: false,
                ..p.rules
            },
            ..p
        };
        assert!(!cannot_conflict(own, &opposite, &p_off));
        let unsignalled = DetectedCar {
            indicator: None,
            ..opposite
        };
        assert!(!cannot_conflict(own, &unsignalled, &p));
        let human = DetectedCar {
            light: Light::Off,
            ..opposite
        };
        assert!(!cannot_conflict(own, &human, &p));
        // arm 2 straight crosses S2, S3; COL with own = S2 (3.5..7 m along arm 2's route)
        let crossing = |d| {
            signalling(
                car(Arm::A2, d, 5.0, Zone::Inside, Light::Crossing),
                Turn::Straight,
            )
        };
        assert!(!cannot_conflict(own, &crossing(-8.0), &p));
        // rear at 13.5 − 4.5 = 9 m ≥ 7 m + 2 m margin
        assert!(cannot_conflict(own, &crossing(-13.5), &p));
        // approaching cars on a conflicting route are never cleared
        let coming = signalling(
            car(Arm::A2, 30.0, 12.0, Zone::Approaching, Light::Sd),
            Turn::Straight,
        );
        assert!(!cannot_conflict(own, &coming, &p));
    }

    /// The rule reads the junction, not the cross: where lane 2's straight path passes none of
    /// the own path's zones, a car on it cannot conflict; on the cross it does (S2).
    #[test]
    fn the_rule_reads_the_junction() {
        use crate::junction::build::JunctionBuilder;
        use crate::junction::model::LaneId;
        let p = Params::default();
        let mut b = JunctionBuilder::new();
        b.incoming(LaneId(1), 0).unwrap();
        b.incoming(LaneId(2), 1).unwrap();
        b.outgoing(LaneId(5), 2).unwrap();
        b.outgoing(LaneId(6), 3).unwrap();
        let m0 = b
            .movement(LaneId(1), LaneId(5), Turn::Straight, 7.0)
            .unwrap();
        b.zone(m0, 0, 0.0, 7.0).unwrap();
        let m1 = b
            .movement(LaneId(2), LaneId(6), Turn::Straight, 7.0)
            .unwrap();
        b.zone(m1, 1, 0.0, 7.0).unwrap();
        let parallel = JunctionView::new(&b.build().unwrap(), m0).unwrap();
        let other = signalling(
            car(Arm::A2, -2.0, 5.0, Zone::Inside, Light::Crossing),
            Turn::Straight,
        );
        assert!(cannot_conflict(&parallel, &other, &p));
        let cross = JunctionView::cross(Route::with_turn(Arm::A1, Turn::Straight), 3.5);
        assert!(!cannot_conflict(&cross, &other, &p));
    }
}
