//! Car following along the whole path (ours, `docs/PROTOCOL.md` §17; [`crate::rules::Rules::path_following`]):
//! the cars ahead of a car on its own path — on its incoming lane, inside the intersection on the
//! part of its path they share, and on its outgoing lane — and when a car may commit behind them.
//!
//! The paper's COND2 (Alg. 1) makes a car follow "an obstacle in front of the vehicle on its lane",
//! and its SD rule and MAINCTRL guard the intersection against cars of the *other* lanes only. A
//! car of the own lane that is inside is neither: a follower that commits behind a slow leader
//! inside drives into it once the leader's rear has left the first subsection (its front sensor
//! showed it no longer). This module closes that gap with the responsibility-sensitive safety
//! distance (Shalev-Shwartz et al., 2017, "On a Formal Model of Safe and Scalable Self-driving
//! Cars", Def. 1) on a one-slot response time:
//!
//! * [`safe_gap_m`] — the gap from which a follower at `v`, after one more slot at up to
//!   `accel_max`, can still stop at `brake_max` behind a leader at `v_ahead` that starts braking
//!   at `brake_max` now, with [`FOLLOW_MIN_GAP_M`] to spare;
//! * [`leader`] — every sensed car that may be ahead on the own path: a car of the own arm ahead
//!   whose rear is still on the part of the path both routes share (the whole own path, and the
//!   outgoing lane, if its route is not known or is the own route), and a car of another arm that
//!   has left the intersection onto the own outgoing lane (every outgoing lane, if its route is
//!   not known); cars of other arms before or inside the intersection are the SD rule's and the
//!   guards';
//! * [`path_clear`] — the commit condition: every leader is at least the safe gap ahead of the
//!   own car's reach, and a leader of the own arm still before its line has committed (a car that
//!   has not may stop at the line, and a committed follower behind it would hold up the cars that
//!   wait for the follower);
//! * [`a_path`] — car following on the leaders of the own arm inside the intersection: the follow
//!   law, and full braking below the safe gap (the front sensor follows the others).
//!
//! Safety (`docs/PROTOCOL.md` §17): while the gap is at least the safe gap the follower may take
//! any acceleration up to `accel_max` for one slot and still stop behind the leader; below it the
//! follower brakes fully, which never shrinks the margin between the two stopping points. So a
//! car that commits with the safe gap and brakes below it never touches the leader, as long as
//! the leader brakes no harder than `brake_max` and the sensors see it every slot.

use crate::alg::tuning::{
    FOLLOW_GAP_GAIN, FOLLOW_GAP_M, FOLLOW_MIN_GAP_M, FOLLOW_SPEED_GAIN, FOLLOW_TIME_GAP_S,
};
use crate::junction::kinematics::{clamp, stopping_distance, Reach};
use crate::junction::model::MovementId;
use crate::junction::view::JunctionView;
use crate::params::Params;
use crate::perceive::indicator;
use crate::perceive::sensor::{DetectedCar, Light, Zone, SPEED_MARGIN};

/// The responsibility-sensitive safe gap (rear of the car ahead to the own front), metres: the
/// own car at `v` accelerates at `accel_max` for one slot and then brakes at `brake_max`; the car
/// ahead at `v_ahead` brakes at `brake_max` from now; the own car stops [`FOLLOW_MIN_GAP_M`]
/// behind where the car ahead stops. Never below [`FOLLOW_MIN_GAP_M`].
pub fn safe_gap_m(v: f32, v_ahead: f32, p: &Params) -> f32 {
    let (t, a) = (p.paper.slot_s, p.vehicle.accel_max);
    let v = v.max(0.0);
    let v_resp = v + a * t;
    let own = v * t + 0.5 * a * t * t + stopping_distance(v_resp, p.vehicle.brake_max);
    let ahead = stopping_distance(v_ahead.max(0.0), p.vehicle.brake_max);
    (own - ahead + FOLLOW_MIN_GAP_M).max(FOLLOW_MIN_GAP_M)
}

/// A car that may be ahead on the own path.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Leader {
    /// Its rear's nearest possible position less the own front and the sensing margin, metres.
    pub gap_m: f32,
    /// Its sensed speed, m/s.
    pub speed: f32,
    /// A car of the own arm that is still before its line.
    pub approaching: bool,
    /// A car of the own arm inside the intersection.
    pub inside: bool,
    /// It has committed (light [`Light::Crossing`]) and is connected.
    pub committed: bool,
}

/// The position along the path of movement `m` of the rear of `c`, if `c` may be ahead on it
/// (see the module doc); `None` if it cannot be.
fn rear_on_path(j: &JunctionView, m: MovementId, c: &DetectedCar, p: &Params) -> Option<f32> {
    let l = p.vehicle.car_length_m;
    let front = -c.distance_m;
    let route = indicator::signalled_movement(j, c, p);
    if Some(c.lane) == j.from(m) {
        let rear = front - l;
        return (rear < j.shared_m(m, route) + p.sensing.sense_margin_m).then_some(rear);
    }
    if c.zone != Zone::Exited {
        return None; // before or inside: the SD rule's and the guards'
    }
    // its front's distance past its path's end, the nearest it may be
    let out = match route {
        Some(r) if j.to(r) != j.to(m) => return None,
        Some(r) => front - j.length_m(r)?,
        None => (front - j.longest_m()).max(0.0),
    };
    Some(j.length_m(m)? + out - l)
}

/// True if `c`, a car of the incoming lane of movement `m`, has its rear on the part of the
/// path of `m` that their movements share (see the module doc); whether it is ahead is the
/// caller's.
pub fn on_shared_part(j: &JunctionView, m: MovementId, c: &DetectedCar, p: &Params) -> bool {
    Some(c.lane) == j.from(m) && rear_on_path(j, m, c, p).is_some()
}

/// The car `c` of `others` as a leader of a car on `own` whose front is at `own_front` (metres
/// past its stop line), if it may be ahead on its path (the module doc); a car of the own arm
/// whose fields are not finite is at the own front (no gap), the safe side.
pub fn leader(own: &JunctionView, own_front: f32, c: &DetectedCar, p: &Params) -> Option<Leader> {
    let same_arm = c.lane == own.own_lane();
    if !c.is_finite() {
        return same_arm.then_some(Leader {
            gap_m: 0.0,
            speed: 0.0,
            approaching: true,
            inside: false,
            committed: false,
        });
    }
    if same_arm && -c.distance_m <= own_front {
        return None; // behind, or the own car itself
    }
    let rear = rear_on_path(own, own.own(), c, p)?;
    Some(Leader {
        gap_m: rear - own_front - p.sensing.sense_margin_m,
        speed: c.speed,
        approaching: same_arm && c.zone == Zone::Approaching,
        inside: same_arm && c.zone == Zone::Inside,
        committed: c.light == Light::Crossing && !crate::perceive::sensor::is_unconnected(c, p),
    })
}

/// The commit condition of `docs/PROTOCOL.md` §17: every car that may be ahead on the own path
/// is at least [`safe_gap_m`] ahead of the own car at `reach` (at its sensed speed less the
/// sensing margin), and every car of the own arm ahead that is still before its line has
/// committed. `own_front` tells which cars of the own arm are ahead (the estimated front).
pub fn path_clear(
    own: &JunctionView,
    own_front: f32,
    reach: &Reach,
    others: &[DetectedCar],
    p: &Params,
) -> bool {
    if !reach.is_known() {
        return false;
    }
    others
        .iter()
        .filter_map(|c| leader(own, own_front, c, p))
        .all(|l| {
            let v_ahead = l.speed - SPEED_MARGIN;
            (!l.approaching || l.committed)
                && l.gap_m + own_front - reach.front_m >= safe_gap_m(reach.speed, v_ahead, p)
        })
}

/// Car following on the cars of the own arm inside the intersection ahead on the own path (the
/// part a front sensor that looks along the own lane loses, `docs/PROTOCOL.md` §17): the follow
/// law (COND2's, [`crate::alg::tuning`]) on each, `-brake_max` if one is nearer than
/// [`safe_gap_m`] at the own speed `v`; `None` if there is none. The cars before their line and
/// on the outgoing lanes are the front sensor's: a car of unknown route on some outgoing lane
/// is a leader for [`path_clear`], the safe side of a commit, but following it would slow a car
/// down for a car that is most likely elsewhere.
pub fn a_path(
    own: &JunctionView,
    own_front: f32,
    v: f32,
    others: &[DetectedCar],
    p: &Params,
) -> Option<f32> {
    let mut accel: Option<f32> = None;
    for l in others.iter().filter_map(|c| leader(own, own_front, c, p)) {
        if !l.inside {
            continue;
        }
        let v_ahead = l.speed - SPEED_MARGIN;
        let a = if l.gap_m < safe_gap_m(v, v_ahead, p) {
            -p.vehicle.brake_max
        } else {
            let gap_des = FOLLOW_GAP_M + FOLLOW_TIME_GAP_S * v;
            FOLLOW_GAP_GAIN * (l.gap_m - gap_des) + FOLLOW_SPEED_GAIN * (v_ahead - v)
        };
        let a = clamp(a, -p.vehicle.brake_max, p.vehicle.accel_max);
        accel = Some(accel.map_or(a, |b| b.min(a)));
    }
    accel
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::alg::sd::tests::car;
    use crate::junction::geometry::{Arm, Route, Turn};

    const OWN: Route = Route::with_turn(Arm::A1, Turn::Left);

    /// The own car's view of the cross.
    fn own() -> JunctionView {
        JunctionView::cross(OWN, 3.5)
    }

    fn reach(front_m: f32, speed: f32) -> Reach {
        Reach { front_m, speed }
    }

    #[test]
    fn the_safe_gap_is_the_difference_of_stopping_distances_after_one_slot() {
        let p = Params::default();
        // at rest behind a car at rest: the response slot and the spare gap
        let g0 = safe_gap_m(0.0, 0.0, &p);
        assert!(
            (g0 - (0.01 + 0.04 / 12.0 + FOLLOW_MIN_GAP_M)).abs() < 1e-4,
            "{g0}"
        );
        // 10 m/s behind 1 m/s: about 9 m more
        let g = safe_gap_m(10.0, 1.0, &p);
        assert!((g - (1.0 + 0.01 + 10.2 * 10.2 / 12.0 - 1.0 / 12.0 + 1.0)).abs() < 1e-3);
        // behind a faster car the spare gap remains
        assert_eq!(safe_gap_m(5.0, 20.0, &p), FOLLOW_MIN_GAP_M);
    }

    /// The case: a slow human inside on the own route, its rear past the first
    /// subsection; the follower at its decision point may not commit at speed, and may at a
    /// crawl far enough back.
    #[test]
    fn a_slow_leader_inside_on_the_own_path_blocks_a_fast_commit() {
        let p = Params::default();
        // leader front 9 m past the line (rear at 4.5 m, past S1's 3.5 m), 1 m/s, light off
        let lead = DetectedCar {
            indicator: Some(Turn::Left),
            ..car(Arm::A1, -9.0, 1.0, Zone::Inside, Light::Off)
        };
        assert!(!path_clear(&own(), -6.0, &reach(-6.0, 10.0), &[lead], &p));
        assert!(path_clear(&own(), -6.0, &reach(-6.0, 1.0), &[lead], &p));
        // 9 m back it can still stop behind it at 10 m/s: the safe gap holds
        assert!(path_clear(&own(), -9.0, &reach(-9.0, 10.0), &[lead], &p));
        // once its rear has left the own path (a right turn from the own arm, S1 and the
        // sensing margin behind it) it is no leader; a connected car is trusted, one without V2V
        // is not
        let right = DetectedCar {
            indicator: Some(Turn::Right),
            light: Light::Crossing,
            distance_m: -11.0,
            ..lead
        };
        assert!(path_clear(&own(), -6.0, &reach(-6.0, 10.0), &[right], &p));
        let human_right = DetectedCar {
            light: Light::Off,
            ..right
        };
        assert!(!path_clear(
            &own(),
            -6.0,
            &reach(-6.0, 10.0),
            &[human_right],
            &p
        ));
        // following: full braking at speed, nothing to do far back at a crawl
        assert_eq!(
            a_path(&own(), -6.0, 10.0, &[lead], &p),
            Some(-p.vehicle.brake_max)
        );
        assert!(a_path(&own(), -30.0, 1.0, &[lead], &p).is_some_and(|a| a > 0.0));
    }

    /// A car of the own arm still before its line ahead of the own car blocks a commit unless it
    /// has committed; a car behind never does.
    #[test]
    fn an_uncommitted_car_ahead_before_its_line_blocks_a_commit() {
        let p = Params::default();
        let ahead = car(Arm::A1, 2.0, 10.0, Zone::Approaching, Light::Sd);
        let r = reach(-25.0, 10.0);
        assert!(!path_clear(&own(), -25.0, &r, &[ahead], &p));
        let committed = DetectedCar {
            light: Light::Crossing,
            ..ahead
        };
        assert!(path_clear(&own(), -25.0, &r, &[committed], &p));
        let behind = car(Arm::A1, 40.0, 10.0, Zone::Approaching, Light::Sd);
        assert!(path_clear(&own(), -25.0, &r, &[behind], &p));
        // the front sensor follows a car before its line, not this module
        assert_eq!(a_path(&own(), -25.0, 10.0, &[ahead], &p), None);
    }

    /// A car of another arm on the own outgoing lane (arm 4's, for a left turn from arm 1) just
    /// past the exit blocks; one on another outgoing lane does not; one of unknown route counts
    /// at the nearest place it may be.
    #[test]
    fn a_slow_car_just_out_on_the_own_outgoing_lane_blocks() {
        let p = Params::default();
        // arm 3's right turn leaves onto arm 4's lane: path 3.5 m, front 6 m out
        let out = DetectedCar {
            indicator: Some(Turn::Right),
            ..car(Arm::A3, -9.5, 1.0, Zone::Exited, Light::Sd)
        };
        let r = reach(-2.0, 12.0);
        assert!(!path_clear(&own(), -2.0, &r, &[out], &p));
        let elsewhere = DetectedCar {
            indicator: Some(Turn::Straight),
            ..out
        };
        assert!(path_clear(&own(), -2.0, &r, &[elsewhere], &p));
        let unknown = DetectedCar {
            indicator: None,
            ..elsewhere
        };
        assert!(!path_clear(&own(), -2.0, &r, &[unknown], &p));
        // far down the lane it is no obstacle
        let far = DetectedCar {
            distance_m: -80.0,
            ..out
        };
        assert!(path_clear(&own(), -2.0, &r, &[far], &p));
    }
}
