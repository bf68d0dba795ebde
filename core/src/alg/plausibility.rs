//! The plausibility of a peer's `τ_MTI` (ours, `docs/PROTOCOL.md` §16, `docs/SECURITY.md`;
//! [`crate::rules::Rules::plausible_mti`]): an insider — a car with a valid certificate — can sign any
//! `τ_MTI`, and a small one ranks it first in MAINCTRL (Sec. III-C). What it claims can be held
//! against what the own sensors see of it: an honest car's `τ_MTI` is computed for the cruise
//! law (`kinematics::time_to_cover_cruise`), which never accelerates harder than `a_max` nor
//! faster than `max(v, v_des)`, and it is fixed when its round starts, so by the time it is
//! received the car can only have come closer. No honest car therefore claims less than the
//! fastest time in which the car the sensors see could reach `x_S` ([`earliest_mti`]), up to the
//! sensing and estimation errors this module allows for. A claim below that is evidence of a
//! lie (or of a sensor fault); the round cannot be trusted, and the car leaves V2V.

use crate::junction::kinematics;
use crate::junction::view::JunctionView;
use crate::params::Params;
use crate::perceive::sensor::{self, DetectedCar};
use crate::wire::message::MsgEnter;

/// Distance by which the check lets the peer be nearer than sensed, on top of
/// [`Sensing::sense_margin_m`](crate::params::Sensing::sense_margin_m): the peer's own estimation error (metres).
pub const ESTIMATE_MARGIN_M: f32 = 3.0;
/// Speed by which the check lets the peer be faster than sensed, m/s.
pub const SPEED_MARGIN: f32 = 1.0;
/// Time by which a claim may undercut the bound (the slot integration of the cruise law and
/// rounding), seconds.
pub const TIME_TOLERANCE_S: f32 = 0.5;

/// The least `τ_MTI` an honest car sensed as `c` can claim: the fastest time to `x_S` of its
/// lane ([`JunctionView::centre_m`]; on the paper's cross one lane width past its line) from the
/// sensed distance less the margins, at the sensed speed plus [`SPEED_MARGIN`], accelerating at
/// `a_max` up to `max(v, v_des)`.
pub fn earliest_mti(j: &JunctionView, c: &DetectedCar, p: &Params) -> f32 {
    let x_s = j.centre_m(c.lane).unwrap_or(0.0);
    let d = c.distance_m + x_s - p.sensing.sense_margin_m - ESTIMATE_MARGIN_M;
    let v = c.speed + SPEED_MARGIN;
    let v_cap = if v > p.vehicle.cruise_speed {
        v
    } else {
        p.vehicle.cruise_speed
    };
    kinematics::fastest_time(d, v, v_cap, p.vehicle.accel_max)
}

/// True if `e` claims a `τ_MTI` that the car the sensors see on its lane cannot achieve. `false`
/// when nobody approaching is seen there (the blind-lane check of `docs/PROTOCOL.md` §12 judges
/// that case) or when the rule is off.
pub fn is_implausible(j: &JunctionView, e: &MsgEnter, seen: &[DetectedCar], p: &Params) -> bool {
    if !p.rules.plausible_mti {
        return false;
    }
    if !e.tau_mti.is_finite() {
        return true;
    }
    j.lane_of(e.from)
        .and_then(|lane| sensor::front_approaching(lane, seen))
        .is_some_and(|c| e.tau_mti + TIME_TOLERANCE_S < earliest_mti(j, c, p))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::alg::sd::tests::car;
    use crate::junction::geometry::{Arm, Route, Turn};
    use crate::perceive::sensor::{Light, Zone};

    fn claim(arm: Arm, tau: f32) -> MsgEnter {
        MsgEnter::new(
            7,
            crate::junction::cross::ids(Route::with_turn(arm, Turn::Straight)),
            crate::junction::cross::default_digest(),
            tau,
        )
        .unwrap()
    }

    #[test]
    fn an_honest_claim_passes_and_an_impossible_one_does_not() {
        let p = Params::default();
        let j = JunctionView::cross(Route::with_turn(Arm::A1, Turn::Straight), 3.5);
        let seen = [car(
            Arm::A2,
            100.0,
            12.0,
            Zone::Approaching,
            Light::Negotiating,
        )];
        // the honest cruise-law MTI at the sensed state
        let honest = kinematics::time_to_cover_cruise(
            100.0 + p.vehicle.lane_width_m,
            12.0,
            p.vehicle.cruise_speed,
            p.vehicle.accel_max,
            p.paper.slot_s,
            10_000,
        )
        .time()
        .unwrap();
        assert!(!is_implausible(&j, &claim(Arm::A2, honest), &seen, &p));
        // a claim made earlier (larger) is plausible too
        assert!(!is_implausible(
            &j,
            &claim(Arm::A2, honest + 3.0),
            &seen,
            &p
        ));
        // "I am there in 2 s" from 100 m at 12 m/s is not
        assert!(is_implausible(&j, &claim(Arm::A2, 2.0), &seen, &p));
        // the bound allows for the margins: a few metres nearer, a little faster
        assert!(earliest_mti(&j, &seen[0], &p) < honest - 0.3);
        // nobody seen on the lane: not judged here (the blind-lane check is)
        assert!(!is_implausible(&j, &claim(Arm::A3, 0.0), &seen, &p));
        // off in the paper's model
        assert!(!is_implausible(
            &j,
            &claim(Arm::A2, 2.0),
            &seen,
            &Params::paper()
        ));
    }

    #[test]
    fn a_car_at_its_line_may_claim_little() {
        let p = Params::default();
        let j = JunctionView::cross(Route::with_turn(Arm::A2, Turn::Straight), 3.5);
        let seen = [car(
            Arm::A1,
            1.0,
            0.0,
            Zone::Approaching,
            Light::Negotiating,
        )];
        assert!(!is_implausible(&j, &claim(Arm::A1, 1.0), &seen, &p));
    }
}
