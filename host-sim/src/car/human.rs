//! Cars without V2V: simple human driver models for mixed traffic (outside the paper's model;
//! the connected cars' side is `ftic_core::alg::mixed`). A human driver sees what the simulated
//! sensors show (the same noisy detections a connected car gets), knows its own state, always
//! follows the car ahead on its lane, and shows no light ([`Light::Off`]). Three models:
//!
//! * [`Driver::Constant`] — keeps its speed and never yields: the worst case for the connected
//!   cars, who must stay clear of it on their own.
//! * [`Driver::StopGo`] — stops at the line, waits at least [`STOP_WAIT_S`], then goes when no
//!   car is in the intersection, none approaching on another arm is moving and due before it has
//!   crossed ([`Human::clear_time`]) plus [`HUMAN_GAP_S`], no human who stopped earlier (ties:
//!   the lower arm) is waiting and none is on its way through (at its line, inside, or unable to
//!   stop): an all-way stop. A stopped connected car does not hold it up (its light says it
//!   yields).
//! * [`Driver::Gap`] — drives on and, when it must decide (its comfortable stopping distance
//!   from the line), goes if no car is inside or due before it has crossed plus [`HUMAN_GAP_S`];
//!   otherwise it stops and continues as a stop-and-go driver.
//!
//! Among themselves the models are safe except for two constant-speed drivers on conflicting
//! arms, which the generators never put into one scenario, and a gap-taker crawling through the
//! intersection at walking pace into which a constant-speed driver enters (seed 11930 of the
//! random queues with faults, docs/ROBUSTNESS.md).

use crate::car::vehicle::Vehicle;
use ftic_core::junction::kinematics;
use ftic_core::perceive::sensor::STANDING_SPEED;
use ftic_core::{DetectedCar, FrontObstacle, Light, Params, Zone};
use serde::{Deserialize, Serialize};

/// Who drives a car.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Driver {
    /// An `ftic-core` controller (a connected car).
    #[default]
    V2v,
    /// A human at constant speed who never yields.
    Constant,
    /// A human who stops at the line and goes when the intersection is free (all-way stop).
    StopGo,
    /// A human who goes without stopping if the gap is large enough.
    Gap,
}

impl Driver {
    /// True for a connected car.
    pub fn is_connected(self) -> bool {
        self == Driver::V2v
    }

    /// True for a connected car (serde's `skip_serializing_if` form).
    pub fn is_v2v(d: &Driver) -> bool {
        d.is_connected()
    }

    /// The name used in scenario files and reports.
    pub fn name(self) -> &'static str {
        match self {
            Driver::V2v => "v2v",
            Driver::Constant => "constant",
            Driver::StopGo => "stop-go",
            Driver::Gap => "gap",
        }
    }

    /// The three human models.
    pub const HUMANS: [Driver; 3] = [Driver::Constant, Driver::StopGo, Driver::Gap];
}

/// Least time a stop-and-go driver stands at the line, seconds.
pub const STOP_WAIT_S: f64 = 1.0;
/// Time gap a human driver wants to other cars, seconds.
pub const HUMAN_GAP_S: f64 = 5.0;
/// Comfortable deceleration of a human driver, m/s².
pub const HUMAN_BRAKE: f64 = 3.0;
/// A human driver standing within this distance of its stopping point is waiting at its line,
/// metres.
pub const AT_LINE_M: f64 = 2.0;

/// Where a human driver is in its crossing.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum HumanState {
    /// Driving towards the line (a stop-and-go driver braking for it).
    Approach,
    /// Standing at the line since the given slot.
    Waiting {
        /// Slot in which it came to rest.
        since: u32,
    },
    /// Going through (no more yielding).
    Go,
}

/// One human driver.
#[derive(Clone, Debug, PartialEq)]
pub struct Human {
    /// Its model.
    pub model: Driver,
    /// Its speed of choice, m/s.
    pub desired_speed: f64,
    /// Where it is in its crossing.
    pub state: HumanState,
}

/// What a human driver sees in one slot.
#[derive(Clone, Copy, Debug)]
pub struct HumanView<'a> {
    /// The slot.
    pub slot: u32,
    /// Its own true state.
    pub me: &'a Vehicle,
    /// The car ahead on its lane.
    pub front: Option<FrontObstacle>,
    /// The other cars the sensors show.
    pub others: &'a [DetectedCar],
    /// No human who stopped earlier (ties: lower arm) waits on another arm, and none who left
    /// its wait is still on its way through.
    pub first_in_line: bool,
}

impl Human {
    /// A driver of `model` whose speed of choice is `speed` (at least 1 m/s).
    pub fn new(model: Driver, speed: f64) -> Human {
        Human {
            model,
            desired_speed: speed.max(1.0),
            state: HumanState::Approach,
        }
    }

    /// The acceleration command of this slot, m/s².
    pub fn accel(&mut self, view: &HumanView<'_>, p: &Params) -> f64 {
        let me = view.me;
        let cruise =
            kinematics::cruise_accel(me.v as f32, self.desired_speed as f32, p.vehicle.accel_max);
        let mut a = f64::from(cruise.min(follow(me.v, view.front, p).unwrap_or(f32::MAX)));
        if me.x > 0.0 || self.model == Driver::Constant {
            self.state = HumanState::Go;
            return a;
        }
        let to_line = -me.x - f64::from(p.tuning.stop_gap_m);
        if self.state == HumanState::Approach && self.model == Driver::Gap {
            let decide_at =
                me.v * me.v / (2.0 * HUMAN_BRAKE) + me.v * f64::from(p.paper.slot_s) + 2.0;
            if to_line <= decide_at {
                let own = self.clear_time(me, p);
                self.state = if intersection_free(view.others, own + HUMAN_GAP_S) {
                    HumanState::Go
                } else {
                    // from now on a stop-and-go driver
                    self.model = Driver::StopGo;
                    HumanState::Approach
                };
            }
        }
        match self.state {
            HumanState::Go => {}
            HumanState::Approach if self.model == Driver::StopGo => {
                let brake_from =
                    me.v * me.v / (2.0 * HUMAN_BRAKE) + me.v * f64::from(p.paper.slot_s) + 1.0;
                if to_line <= brake_from {
                    let stop = f64::from(kinematics::stop_within(
                        to_line as f32,
                        me.v as f32,
                        p.vehicle.brake_max,
                    ));
                    a = a.min(stop);
                }
                if me.v < 0.05 && to_line < AT_LINE_M {
                    self.state = HumanState::Waiting { since: view.slot };
                }
            }
            HumanState::Approach => {}
            HumanState::Waiting { since } => {
                let waited = f64::from(view.slot.saturating_sub(since)) * f64::from(p.paper.slot_s);
                if waited >= STOP_WAIT_S
                    && view.first_in_line
                    && intersection_free(view.others, self.clear_time(me, p) + HUMAN_GAP_S)
                {
                    self.state = HumanState::Go;
                } else {
                    a = -f64::from(p.vehicle.brake_max);
                }
            }
        }
        a
    }
}

impl Human {
    /// Seconds until its rear has left the intersection: from its speed, accelerating at
    /// `accel_max` to its speed of choice (or keeping a higher speed).
    pub fn clear_time(&self, me: &Vehicle, p: &Params) -> f64 {
        let d = -me.x + f64::from(me.way.path_m + p.vehicle.car_length_m);
        let (v, a) = (me.v.max(0.0), f64::from(p.vehicle.accel_max));
        let top = self.desired_speed.max(v).max(f64::from(STANDING_SPEED));
        let t_ramp = (top - v) / a;
        let d_ramp = v * t_ramp + 0.5 * a * t_ramp * t_ramp;
        if d <= d_ramp {
            ((v * v + 2.0 * a * d).sqrt() - v) / a
        } else {
            t_ramp + (d - d_ramp) / top
        }
    }
}

/// A human's car following: the same gap law and constants as a connected car's, with its
/// full braking below the safe gap (docs/PROTOCOL.md §17).
fn follow(v: f64, front: Option<FrontObstacle>, p: &Params) -> Option<f32> {
    use ftic_core::alg::tuning::*;
    let f = front?;
    let v = v as f32;
    let too_close = f.gap_m < FOLLOW_MIN_GAP_M
        || (p.rules.path_following
            && f.gap_m < ftic_core::alg::own_path::safe_gap_m(v, f.speed, p));
    let a = if too_close {
        -p.vehicle.brake_max
    } else {
        FOLLOW_GAP_GAIN * (f.gap_m - (FOLLOW_GAP_M + FOLLOW_TIME_GAP_S * v))
            + FOLLOW_SPEED_GAIN * (f.speed - v)
    };
    Some(kinematics::clamp(
        a,
        -p.vehicle.brake_max,
        p.vehicle.accel_max,
    ))
}

/// No car inside, none approaching that shows it has committed (light `Crossing`), and none
/// approaching that moves and is due at its line within `window` seconds.
fn intersection_free(others: &[DetectedCar], window: f64) -> bool {
    others.iter().all(|c| match c.zone {
        Zone::Inside => false,
        Zone::Exited => true,
        Zone::Approaching => {
            let v = f64::from(c.speed);
            c.light != Light::Crossing
                && (v < f64::from(STANDING_SPEED) || f64::from(c.distance_m) / v > window)
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use ftic_core::junction::geometry::{Arm, Turn};
    use ftic_core::Route;

    fn me(x: f64, v: f64) -> Vehicle {
        Vehicle {
            uid: 9,
            way: crate::car::way::Way::on_cross(Route::with_turn(Arm::A2, Turn::Straight), 3.5),
            x,
            v,
            a: 0.0,
            light: Light::Off,
        }
    }

    fn view<'a>(
        slot: u32,
        me: &'a Vehicle,
        others: &'a [DetectedCar],
        first: bool,
    ) -> HumanView<'a> {
        HumanView {
            slot,
            me,
            front: None,
            others,
            first_in_line: first,
        }
    }

    #[test]
    fn a_stop_and_go_driver_stops_waits_and_goes_when_free() {
        let p = Params::default();
        let mut h = Human::new(Driver::StopGo, 10.0);
        let far = me(-100.0, 10.0);
        assert!(h.accel(&view(1, &far, &[], true), &p) >= 0.0);
        let near = me(-8.0, 6.0);
        assert!(h.accel(&view(2, &near, &[], true), &p) < 0.0);
        let at = me(-0.6, 0.0);
        assert!(h.accel(&view(3, &at, &[], true), &p) < 0.0);
        assert_eq!(h.state, HumanState::Waiting { since: 3 });
        // waits its second, then goes; but not while someone is inside or was first
        assert!(h.accel(&view(8, &at, &[], true), &p) < 0.0);
        assert!(h.accel(&view(13, &at, &[], false), &p) < 0.0);
        let inside = DetectedCar {
            track: 1,
            lane: Arm::A1.in_lane(),
            distance_m: -3.0,
            speed: 5.0,
            zone: Zone::Inside,
            light: Light::Crossing,
            indicator: None,
        };
        assert!(h.accel(&view(13, &at, &[inside], true), &p) < 0.0);
        assert!(h.accel(&view(13, &at, &[], true), &p) > 0.0);
        assert_eq!(h.state, HumanState::Go);
    }

    #[test]
    fn a_constant_driver_never_brakes_for_the_intersection() {
        let p = Params::default();
        let mut h = Human::new(Driver::Constant, 12.0);
        assert_eq!(h.accel(&view(1, &me(-3.0, 12.0), &[], true), &p), 0.0);
    }
}
