//! The drive stage of a slot: the desired acceleration `a_PR` (eq. (4)), car following
//! (COND2), the slow-down `a_NOPR` of a car without priority (eq. (5)), and the decision point,
//! where a car commits if it holds a permission and brakes to stop before the line if not.

use super::output::Mode;
use super::state::{Priority, State, Transition};
use super::Controller;
use crate::alg::timed_clearance::Reach;
use crate::alg::tuning::{
    DECISION_MARGIN_M, FOLLOW_GAP_GAIN, FOLLOW_GAP_M, FOLLOW_MIN_GAP_M, FOLLOW_SPEED_GAIN,
    FOLLOW_TIME_GAP_S, MTI_HORIZON_FACTOR, POSITION_SIGMAS, TAU_CAP_S,
};
use crate::junction::model::LaneSet;
use crate::perceive::sensor::SensorFrame;
use crate::{alg::guard, alg::holding, alg::mixed, alg::own_path, alg::sd, junction::kinematics};

impl<const N: usize> Controller<N> {
    /// Desired acceleration `a_PR` (eq. (4)): steer towards the cruise speed.
    pub(super) fn a_pr(&self, v: f32) -> f32 {
        kinematics::cruise_accel(
            v,
            self.params.vehicle.cruise_speed,
            self.params.vehicle.accel_max,
        )
    }

    /// Car following (COND2): keep a gap of [`FOLLOW_GAP_M`] + [`FOLLOW_TIME_GAP_S`]·v to the
    /// front obstacle; with [`crate::rules::Rules::path_following`] brake fully below the safe gap
    /// ([`own_path::safe_gap_m`]) and follow the cars ahead on the own path past their line too
    /// ([`own_path::a_path`], `docs/PROTOCOL.md` §17).
    fn a_follow(&self, sense: &SensorFrame<'_>, v: f32) -> Option<f32> {
        let p = &self.params;
        let on_path = p
            .rules
            .path_following
            .then(|| own_path::a_path(&self.view, self.kf.position(), v, sense.others, p))
            .flatten();
        let Some(f) = sense.front else {
            return on_path;
        };
        if !(f.gap_m.is_finite() && f.speed.is_finite()) {
            return Some(-p.vehicle.brake_max);
        }
        let gap_des = FOLLOW_GAP_M + FOLLOW_TIME_GAP_S * v;
        let too_close = f.gap_m < FOLLOW_MIN_GAP_M
            || (p.rules.path_following && f.gap_m < own_path::safe_gap_m(v, f.speed, p));
        let a = if too_close {
            -p.vehicle.brake_max
        } else {
            FOLLOW_GAP_GAIN * (f.gap_m - gap_des) + FOLLOW_SPEED_GAIN * (f.speed - v)
        };
        let a = kinematics::clamp(a, -p.vehicle.brake_max, p.vehicle.accel_max);
        Some(on_path.map_or(a, |b| b.min(a)))
    }

    /// The worst-case front position: the estimate plus [`POSITION_SIGMAS`] deviations.
    pub(super) fn worst_position(&self) -> f32 {
        self.kf.position() + POSITION_SIGMAS * self.kf.position_std()
    }

    /// Distance left to the stopping point before the line, from the worst-case position.
    fn distance_left(&self) -> f32 {
        -self.worst_position() - self.params.tuning.stop_gap_m
    }

    /// True if, after one more slot at `a`, the car could no longer stop before the line.
    fn at_decision_point(&self, a: f32) -> bool {
        !self.stops_after(a, 1)
    }

    /// True if, after `slots` slots at `a`, the car could still stop before the line.
    pub(super) fn stops_after(&self, a: f32, slots: u32) -> bool {
        let p = &self.params;
        let v = self.kf.velocity().max(0.0);
        let d = self.distance_left();
        let (dx, vn) = kinematics::advance(0.0, v, a, p.paper.slot_s * slots as f32);
        d - dx > kinematics::stopping_distance(vn, p.vehicle.brake_max) + DECISION_MARGIN_M
    }

    /// `τ_MTI` for the own `MSGENTER`: eq. (3) for the acceleration the car will really apply,
    /// the cruise law `a_PR` (see [`kinematics::time_to_cover_cruise`]); a car at rest or braking
    /// is sent with the time it needs when it resumes. The paper's eq. (3) with the current
    /// (estimated) acceleration extrapolates noise over many seconds and made MAINCTRL unsafe in
    /// our simulations (`docs/PROTOCOL.md`).
    pub(super) fn own_mti(&self) -> f32 {
        let p = &self.params;
        let d = self.view.own_centre_m() - self.kf.position(); // x_S: the junction's centre
        let max_steps = p.tuning.tj_max_slots.saturating_mul(MTI_HORIZON_FACTOR);
        let t = kinematics::time_to_cover_cruise(
            d,
            self.kf.velocity(),
            p.vehicle.cruise_speed,
            p.vehicle.accel_max,
            p.paper.slot_s,
            max_steps,
        )
        .time()
        .unwrap_or(TAU_CAP_S);
        kinematics::clamp(t, 0.0, TAU_CAP_S)
    }

    /// The V2V permission of a car with priority: [`guard::v2v_clear`] for unordered cars and
    /// [`guard::member_cleared`] for every conflicting proceeding car ahead in the order.
    fn v2v_permitted(&self, pr: &Priority, sense: &SensorFrame<'_>, p: &crate::Params) -> bool {
        let (own, reach) = (&self.view, self.reach());
        guard::v2v_clear(own, &reach, pr.trusted, &pr.tracks, sense.others, p)
            && pr.ahead.iter().all(|m| match m {
                None => false,
                Some(r) => guard::member_cleared(own, &reach, *r, &pr.tracks, sense.others, p),
            })
    }

    /// True if every other car's sensors see this car within its claim distance
    /// ([`sd::claim_distance`]): its farthest possible distance to the line, `POSITION_SIGMAS`
    /// deviations back, is inside the claim distance of its slowest possible speed less the
    /// sensing margin (the other cars' sensing error). A car that leaves V2V for the SD rule
    /// (yield to SD, `docs/PROTOCOL.md` §15.4) commits only then, so that a car which yields to it
    /// by the SD rule never misses that it claims the intersection.
    fn surely_claiming(&self) -> bool {
        let p = &self.params;
        let sigmas = POSITION_SIGMAS;
        let farthest = -(self.kf.position() - sigmas * self.kf.position_std());
        let slowest = self.kf.velocity() - sigmas * self.kf.velocity_std();
        farthest <= sd::claim_distance(slowest, p) - p.sensing.sense_margin_m
    }

    /// Where the car can be at most ([`Reach`]): the worst-case position and
    /// the estimated speed plus [`POSITION_SIGMAS`] deviations.
    fn reach(&self) -> Reach {
        Reach {
            front_m: self.worst_position(),
            speed: self.kf.velocity() + POSITION_SIGMAS * self.kf.velocity_std(),
        }
    }

    /// The permission to commit now, by the current state's rule (with yield to SD, the SD rule
    /// also for a car that V2V makes wait), and with mixed traffic the arrival-gap rule for cars
    /// without V2V ([`mixed::unconnected_clear`]); `None` if it gives none. A car with an
    /// unconnected car behind it decides by the rules without the efficiency exemptions
    /// ([`holding::release_params`]). `shown_lit`: the own light was on when the others sensed
    /// it.
    fn permission(&self, sense: &SensorFrame<'_>, shown_lit: bool) -> Option<Mode> {
        let own = self.view.own_lane();
        let release;
        let p = if holding::has_unconnected_follower(own, sense.others, &self.params) {
            release = holding::release_params(&self.params);
            &release
        } else {
            &self.params
        };
        let sd_rule = || {
            let clear = sd::sd_clear(&self.view, &self.reach(), sense.others, p);
            (clear.then_some(Mode::Sd), LaneSet::EMPTY)
        };
        let (mode, trusted) = match &self.state {
            State::Approach(_) | State::SdOnly => sd_rule(),
            State::Negotiating(_) | State::Yield(_)
                if p.rules.yield_to_sd && self.surely_claiming() =>
            {
                sd_rule()
            }
            State::Proceed(pr) => (
                self.v2v_permitted(pr, sense, p).then_some(Mode::V2v),
                pr.trusted,
            ),
            _ => (None, LaneSet::EMPTY),
        };
        let mode = mode?;
        let reach = self.reach();
        if p.rules.path_following
            && !own_path::path_clear(&self.view, self.kf.position(), &reach, sense.others, p)
        {
            return None;
        }
        if !mixed::any_unconnected(own, sense.others, p) {
            return Some(mode);
        }
        let rear_bound = self.kf.position() - POSITION_SIGMAS * self.kf.position_std();
        let length = self.view.path().length_m();
        let t_clear = mixed::clear_time(length, rear_bound, self.kf.velocity().max(0.0), p);
        let claim = holding::OwnClaim {
            lane: own,
            trusted,
            shown_lit,
        };
        let held = |c: &_| holding::held(c, &claim, sense.others, p);
        mixed::unconnected_clear(own, t_clear, sense.others, p, held).then_some(mode)
    }

    /// The acceleration command of this slot, and the commit if the car is at its decision
    /// point with a permission. Without one — or while the sensor cross-checks block commits
    /// ([`crate::perceive::crosscheck`]) — it brakes to stop before the line.
    pub(super) fn drive(
        &self,
        sense: &SensorFrame<'_>,
        shown_lit: bool,
    ) -> (f32, Option<Transition<N>>) {
        let p = &self.params;
        let v = self.kf.velocity().max(0.0);
        let mut base = self.a_pr(v);
        if let Some(af) = self.a_follow(sense, v) {
            base = base.min(af);
        }
        if self.state.is_committed() {
            return (base, None);
        }
        let mut accel = base;
        if let State::Yield(w) = &self.state {
            accel = accel.min(w.a_nopr);
        }
        if !self.at_decision_point(accel) {
            return (accel, None);
        }
        let blocked = self.params.rules.sensor_checks && self.cross.blocks();
        match self.permission(sense, shown_lit).filter(|_| !blocked) {
            Some(mode) => (base, Some(Transition::Commit(mode))),
            None => {
                let stop = kinematics::stop_within(self.distance_left(), v, p.vehicle.brake_max);
                (accel.min(stop), None)
            }
        }
    }

    /// Where the estimate puts the car: surely past the line without a permission
    /// (`Overshoot`: even its rear-most bound, [`POSITION_SIGMAS`] deviations back, is past it),
    /// or out of the intersection (`Exit`). A car that is only perhaps past the line is not
    /// let through: it keeps needing a permission and brakes without one (a stopped car
    /// protruding into the intersection is seen as inside by everyone's sensors and waited for;
    /// a car let through on a noisy estimate is a collision).
    pub(super) fn position_check(&self) -> Option<Transition<N>> {
        let p = &self.params;
        match self.state {
            State::Done(_) => None,
            State::Crossing(_) => (self.kf.position() - p.vehicle.car_length_m
                >= self.view.path().length_m())
            .then_some(Transition::Exit),
            _ => (self.kf.position() - POSITION_SIGMAS * self.kf.position_std() > 0.0)
                .then_some(Transition::Overshoot),
        }
    }
}
