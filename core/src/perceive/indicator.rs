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

use crate::junction::geometry::{Route, SubsectionSet};
use crate::params::Params;
use crate::perceive::sensor::{DetectedCar, Zone};

/// The route `c` signals, if route-aware SD is on, its indicator is seen and it is trusted
/// (a connected car).
pub fn signalled_route(c: &DetectedCar, p: &Params) -> Option<Route> {
    if !p.rules.route_aware_sd || crate::perceive::sensor::is_unconnected(c, p) || !c.is_finite() {
        return None;
    }
    Some(Route::with_turn(c.arm, c.indicator?))
}

/// The collision area of `own` with the route `c` signals: `Some(∅)` if they cannot conflict,
/// `None` if the route is not known (every subsection may conflict).
fn col_with(own: Route, c: &DetectedCar, p: &Params) -> Option<(Route, SubsectionSet)> {
    let r = signalled_route(c, p)?;
    Some((r, own.col(r)))
}

/// True if `c` can never share a subsection with a car on `own` from now on: its signalled
/// route does not conflict with `own`, or it is inside and its rear has left their collision
/// area by the sensing margin. `false` whenever its route is not known.
pub fn cannot_conflict(own: Route, c: &DetectedCar, p: &Params) -> bool {
    let Some((r, col)) = col_with(own, c, p) else {
        return false;
    };
    if col.is_empty() {
        return true;
    }
    c.zone == Zone::Inside && rear_to_clear(r, col, c, p) <= 0.0
}

/// Metres the rear of `c`, on route `r`, still has to go to be the sensing margin past the far
/// end of `col` (≤ 0: it has cleared; infinite if `r` does not cross `col`).
pub fn rear_to_clear(r: Route, col: SubsectionSet, c: &DetectedCar, p: &Params) -> f32 {
    let exit = r
        .col_exit(col, p.vehicle.lane_width_m)
        .unwrap_or(f32::INFINITY);
    exit + p.sensing.sense_margin_m - (-c.distance_m - p.vehicle.car_length_m)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::alg::sd::tests::car;
    use crate::junction::geometry::{Arm, Turn};
    use crate::perceive::sensor::Light;

    fn signalling(mut c: DetectedCar, t: Turn) -> DetectedCar {
        c.indicator = Some(t);
        c
    }

    #[test]
    fn only_a_trusted_indicator_of_a_non_conflicting_or_cleared_car_counts() {
        let p = Params::default();
        let own = Route::with_turn(Arm::A1, Turn::Straight); // S1, S2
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
}
