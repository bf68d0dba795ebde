//! Mixed traffic: cars without V2V (human drivers, older cars) next to connected ones. This is
//! outside the paper's model (Sec. III-A assumes every car runs the protocol); the rules here
//! are ours and are switched on by [`crate::rules::Rules::mixed_traffic`] (`docs/PROTOCOL.md` §10).
//!
//! A connected car that does not compete shows [`crate::perceive::sensor::Light::Sd`]: "I decide by the SD rule". A
//! sensed car with its light [`crate::perceive::sensor::Light::Off`] is therefore *unconnected*: it sends no `MSGENTER`
//! (so it is no competitor and never a round member) and it follows no rule of ours (so it may
//! drive into the intersection whenever it reaches it). The guards treat it as a moving
//! obstacle whose arrival they must stay clear of:
//!
//! * **cannot stop** — any approaching car (connected or not) that could not stop before its
//!   stop line any more, even braking at `brake_max`, counts as committed
//!   ([`cannot_stop`]);
//! * **arrival gap** — a car may commit only if every unconnected car approaching on another
//!   arm reaches its stop line, at the earliest ([`earliest_arrival`]: accelerating at
//!   [`UNCONNECTED_ACCEL_MAX`] up to the larger of its speed and [`UNCONNECTED_SPEED_FACTOR`] ×
//!   the cruise speed), at least [`UNCONNECTED_GAP_S`] after the own car's rear has left the
//!   whole intersection ([`clear_time`]: the cruise law from the worst-case own position).
//!   SD does not know other cars' routes, so every other arm is assumed to conflict.
//!
//! The guarantee holds for any unconnected driver who keeps within those bounds and follows the
//! car ahead on its own lane; it does not hold for one who accelerates harder or overtakes.

use crate::junction::kinematics::{self, stopping_distance};
use crate::junction::model::InLane;
use crate::params::Params;
use crate::perceive::sensor::{is_unconnected, DetectedCar, Zone, STANDING_SPEED};

/// The largest acceleration assumed for an unconnected car, m/s² (a brisk human start).
pub const UNCONNECTED_ACCEL_MAX: f32 = 3.0;
/// An unconnected car is assumed to reach up to this multiple of the cruise speed.
pub const UNCONNECTED_SPEED_FACTOR: f32 = 1.25;
/// Time between the own car leaving the intersection and an unconnected car arriving at its
/// stop line, at the least, seconds.
pub const UNCONNECTED_GAP_S: f32 = 1.0;
/// Slots of cruise-law integration for [`clear_time`] (a car that cannot clear within them
/// does not commit next to an unconnected car).
pub const CLEAR_HORIZON_SLOTS: u32 = 600;

/// True if `c` approaches, moves, and could not stop before its stop line any more (the sensed
/// distance less the sensing margin is within its stopping distance at `brake_max`). A
/// standing car can always stop.
pub fn cannot_stop(c: &DetectedCar, p: &Params) -> bool {
    c.zone == Zone::Approaching
        && c.speed >= STANDING_SPEED
        && c.distance_m - p.sensing.sense_margin_m < stopping_distance(c.speed, p.vehicle.brake_max)
}

/// The earliest time at which `c`'s front can reach its stop line, seconds: from its sensed
/// distance less the sensing margin, accelerating at [`UNCONNECTED_ACCEL_MAX`] up to the larger
/// of its speed and [`UNCONNECTED_SPEED_FACTOR`] × `cruise_speed`, then at that speed.
pub fn earliest_arrival(c: &DetectedCar, p: &Params) -> f32 {
    let d = c.distance_m - p.sensing.sense_margin_m;
    let v0 = c.speed.max(0.0);
    if !(d.is_finite() && v0.is_finite()) || d <= 0.0 {
        return 0.0;
    }
    let a = UNCONNECTED_ACCEL_MAX;
    let vcap = v0.max(UNCONNECTED_SPEED_FACTOR * p.vehicle.cruise_speed);
    let t1 = (vcap - v0) / a;
    let d1 = v0 * t1 + 0.5 * a * t1 * t1;
    if d <= d1 {
        (libm::sqrtf(v0 * v0 + 2.0 * a * d) - v0) / a
    } else {
        t1 + (d - d1) / vcap
    }
}

/// The time the own car, on a path `path_m` long, needs until its rear has left the whole
/// junction, seconds, under the cruise law from the worst-case (rearmost) position
/// `x_rear_bound` and speed `v`; infinite if it does not within [`CLEAR_HORIZON_SLOTS`].
pub fn clear_time(path_m: f32, x_rear_bound: f32, v: f32, p: &Params) -> f32 {
    let d = path_m + p.vehicle.car_length_m + p.sensing.sense_margin_m - x_rear_bound;
    kinematics::time_to_cover_cruise(
        d,
        v,
        p.vehicle.cruise_speed,
        p.vehicle.accel_max,
        p.paper.slot_s,
        CLEAR_HORIZON_SLOTS,
    )
    .time()
    .unwrap_or(f32::INFINITY)
}

/// True if any unconnected car approaches on another arm than `own` (the arrival-gap rule has
/// something to check).
pub fn any_unconnected(own: InLane, others: &[DetectedCar], p: &Params) -> bool {
    approaching_unconnected(others, p).any(|c| c.lane != own)
}

/// The unconnected cars of `others` that approach their line, on any arm.
pub fn approaching_unconnected<'a>(
    others: &'a [DetectedCar],
    p: &'a Params,
) -> impl Iterator<Item = &'a DetectedCar> + 'a {
    others
        .iter()
        .filter(move |c| c.zone == Zone::Approaching && is_unconnected(c, p))
}

/// The arrival-gap rule: every unconnected car approaching on another arm than `own`, and not
/// `held` ([`crate::alg::holding::held`]: behind a connected car on its lane that holds it), arrives
/// at least [`UNCONNECTED_GAP_S`] after `t_clear` (the own [`clear_time`]). Cars inside or
/// unable to stop are the committed-car rule's ([`crate::alg::sd::sd_clear`],
/// [`crate::alg::guard::v2v_clear`]).
pub fn unconnected_clear(
    own: InLane,
    t_clear: f32,
    others: &[DetectedCar],
    p: &Params,
    held: impl Fn(&DetectedCar) -> bool,
) -> bool {
    approaching_unconnected(others, p)
        .all(|c| c.lane == own || earliest_arrival(c, p) >= t_clear + UNCONNECTED_GAP_S || held(c))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::alg::sd::tests::car;
    use crate::junction::geometry::Arm;
    use crate::junction::geometry::{Route, Turn};
    use crate::perceive::sensor::Light;

    #[test]
    fn earliest_arrival_accelerates_to_the_cap() {
        let p = Params::default();
        // at rest 2 m out (0 after the margin): at once
        assert_eq!(
            earliest_arrival(&car(Arm::A2, 2.0, 0.0, Zone::Approaching, Light::Off), &p),
            0.0
        );
        // 15 m/s (the cap), 152 m out: 150 m at 15 m/s = 10 s
        let c = car(Arm::A2, 152.0, 15.0, Zone::Approaching, Light::Off);
        assert!((earliest_arrival(&c, &p) - 10.0).abs() < 1e-4);
        // from rest, 8 m (6 after the margin) at 3 m/s²: 2 s
        let c = car(Arm::A2, 8.0, 0.0, Zone::Approaching, Light::Off);
        assert!((earliest_arrival(&c, &p) - 2.0).abs() < 1e-4);
    }

    #[test]
    fn the_gap_rule_only_reads_unconnected_cars_on_other_arms() {
        let p = Params::default();
        let r = Route::with_turn(Arm::A1, Turn::Straight);
        let t = clear_time(r.path_length(p.vehicle.lane_width_m), -1.0, 0.0, &p);
        assert!(t > 3.0 && t < 5.0, "{t}");
        let clear = |others: &[DetectedCar], p: &Params| {
            unconnected_clear(Arm::A1.in_lane(), t, others, p, |_| false)
        };
        let near = car(Arm::A2, 40.0, 12.0, Zone::Approaching, Light::Off);
        assert!(!clear(&[near], &p));
        let far = car(Arm::A2, 150.0, 12.0, Zone::Approaching, Light::Off);
        assert!(clear(&[far], &p));
        for light in [Light::Sd, Light::Negotiating] {
            let c = car(Arm::A2, 40.0, 12.0, Zone::Approaching, light);
            assert!(clear(&[c], &p));
        }
        let own = car(Arm::A1, 40.0, 12.0, Zone::Approaching, Light::Off);
        assert!(clear(&[own], &p));
        let paper = Params {
            rules: crate::rules::Rules {
                mixed_traffic: false,
                ..p.rules
            },
            ..p
        };
        assert!(clear(&[near], &paper));
        // a held car is not waited for
        assert!(unconnected_clear(Arm::A1.in_lane(), t, &[near], &p, |_| {
            true
        }));
    }

    #[test]
    fn a_car_that_cannot_stop_is_recognised() {
        let p = Params::default();
        // 12 m/s needs 12 m at 6 m/s²
        assert!(cannot_stop(
            &car(Arm::A2, 13.0, 12.0, Zone::Approaching, Light::Off),
            &p
        ));
        assert!(!cannot_stop(
            &car(Arm::A2, 15.0, 12.0, Zone::Approaching, Light::Off),
            &p
        ));
        assert!(!cannot_stop(
            &car(Arm::A2, -1.0, 12.0, Zone::Inside, Light::Off),
            &p
        ));
        // standing at the line (within the sensing margin): it can stop
        assert!(!cannot_stop(
            &car(Arm::A2, 0.8, 0.2, Zone::Approaching, Light::Sd),
            &p
        ));
    }
}
