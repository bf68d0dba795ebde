//! One car: the composition of Alg. 1 (SD override), Alg. 2a (ENTER), MAINCTRL and Alg. 2b
//! (EXIT) behind one sans-IO call per slot.
//!
//! ```text
//! let mut car: Controller<4> = Controller::new(uid, route, params)?;
//! // once per slot t, with the sensors of slot t and the frames received during slot t-1:
//! let out = car.step(t, &sensor_frame, &received);
//! // out.tx: the frame to broadcast in slot t; out.accel: the acceleration command
//! ```
//!
//! Phases: [`Phase::Approach`] (SD, Alg. 1) → [`Phase::Enter`]/[`Phase::Ack`] (V2V, Alg. 2a) →
//! MAINCTRL → [`Phase::Proceed`] or [`Phase::Yield`] (Alg. 2b) → [`Phase::Crossing`] →
//! [`Phase::Done`]. Failures past `F` or an EXIT wait past its deadline lead to
//! [`Phase::SdOnly`]: SD for the rest of this intersection (the paper's footnote in Sec. IV-B).
//!
//! Whatever the phase, a car never enters the intersection without a permission: an SD commit
//! ([`crate::sd::sd_clear`]) or a MAINCTRL priority checked by [`crate::sd::v2v_clear`]. Without
//! one, it brakes at its decision point (the last slot in which it can still stop before the line).

use crate::enter::{EnterRound, Progress, RoundError, RoundState, RxOutcome};
use crate::estimator::{self, EstimatorError, Kalman};
use crate::exit::{ExitStatus, ExitWait};
use crate::geometry::Route;
use crate::kinematics;
use crate::mainctrl::{Agreement, Decision};
use crate::message::{Frame, LaneSet, MessageError, MsgAck, MsgEnter, MAX_FRAME};
use crate::params::{Params, ParamsError};
use crate::sd::{self, Cond3Latch};
use crate::sensor::{DetectedCar, Light, SensorFrame, TrackMap};
use core::fmt;

/// Largest number of events one [`SlotOutput`] holds; more are counted in `events_dropped`.
pub const MAX_EVENTS: usize = 8;

/// Largest `τ_MTI` sent, seconds (a car that would stop first is sent with its restart time).
pub const TAU_CAP_S: f32 = 3600.0;

/// Which system makes the crossing decision.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum Mode {
    /// The sensor detector (Alg. 1, SD crossing rule).
    Sd,
    /// V2V (Alg. 2a, MAINCTRL).
    V2v,
}

/// Where the car is in the algorithm.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum Phase {
    /// Approaching under SD (Alg. 1); may switch to V2V.
    Approach,
    /// Alg. 2a, ENTER state.
    Enter,
    /// Alg. 2a, ACK state.
    Ack,
    /// MAINCTRL gave priority (or no collision is possible): proceed with `a_PR`.
    Proceed,
    /// MAINCTRL gave no priority: slow down with `a_NOPR` and wait (Alg. 2b).
    Yield,
    /// Fell back to SD; no V2V for this intersection any more.
    SdOnly,
    /// Committed to crossing, or in the intersection.
    Crossing,
    /// Left the intersection.
    Done,
}

impl Phase {
    /// The light this phase shows to other cars' sensors.
    pub fn light(self) -> Light {
        match self {
            Phase::Approach | Phase::SdOnly | Phase::Done => Light::Off,
            Phase::Enter | Phase::Ack => Light::Negotiating,
            Phase::Proceed | Phase::Yield => Light::Decided,
            Phase::Crossing => Light::Crossing,
        }
    }
}

/// Why a car fell back to SD.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum FallbackReason {
    /// `f > F` in Alg. 2a.
    Failures,
    /// The EXIT wait passed its deadline (DESIGN.md §3.4).
    ExitTimeout,
    /// A car with priority could not commit by its deadline (an earlier car never cleared).
    ProceedTimeout,
    /// Another car on the own lane sent an `MSGENTER`: competitors are no longer identified.
    SameLane,
}

/// Something that happened in a slot, for traces, time diagrams and logs.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum Event {
    /// A V2V round started with these competitor lanes.
    RoundStarted {
        /// Competitor lanes.
        peers: LaneSet,
    },
    /// The round was extended by a lane whose `MSGENTER` arrived.
    RoundExtended {
        /// The round's lanes now.
        lanes: LaneSet,
    },
    /// A failure was counted; `f` is the counter after it.
    Failure {
        /// The failure counter.
        f: u16,
    },
    /// MAINCTRL was initiated.
    MainCtrl {
        /// `t_EN` in slots.
        t_en: u32,
        /// Position in the crossing order.
        rank: u8,
        /// Whether the car proceeds.
        proceed: bool,
        /// Lanes of the round.
        members: LaneSet,
    },
    /// Fell back to SD.
    Fallback(FallbackReason),
    /// The EXIT wait ended: the proceeding cars are gone; the car re-competes.
    Released,
    /// Committed to entering the intersection, by this mode's decision.
    Commit(Mode),
    /// Left the intersection.
    Exited,
    /// The estimate shows the car past the stop line without a permission.
    Overshoot,
    /// A received frame was malformed.
    Decode(MessageError),
    /// The own frame could not be encoded (it is not sent).
    Encode(MessageError),
    /// A received frame carried the car's own UID.
    OwnEcho,
    /// A received message was not used.
    Ignored(RxOutcome),
    /// An estimator input was rejected.
    Estimator(EstimatorError),
    /// A detected car had non-finite fields (treated as blocking).
    BadDetection,
    /// More competitors than the capacity: the car stays in SD (DESIGN.md §3.2).
    TooManyPeers,
    /// Slots were skipped by the driver (counted as failures in a round).
    SlotGap(u32),
    /// The slot index did not increase: the step was ignored.
    NonMonotonicSlot,
    /// No position estimate yet: the car brakes.
    NoEstimate,
}

/// What one [`Controller::step`] returns.
#[derive(Clone, Debug, PartialEq)]
pub struct SlotOutput {
    /// The frame to broadcast in this slot (postcard bytes), if any.
    pub tx: Option<heapless::Vec<u8, MAX_FRAME>>,
    /// The acceleration command, m/s², within `[−brake_max, accel_max]`.
    pub accel: f32,
    /// Who decides.
    pub mode: Mode,
    /// The phase after this step.
    pub phase: Phase,
    /// The light to show.
    pub light: Light,
    /// Events of this step.
    pub events: heapless::Vec<Event, MAX_EVENTS>,
    /// Events that did not fit into `events`.
    pub events_dropped: u16,
}

impl SlotOutput {
    fn push(&mut self, e: Event) {
        if self.events.push(e).is_err() {
            self.events_dropped = self.events_dropped.saturating_add(1);
        }
    }
}

/// Why a controller could not be built.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum ControllerError {
    /// A parameter is invalid.
    Params(ParamsError),
    /// `MAX_PEERS` must be in `1..=31`.
    Capacity,
}

impl fmt::Display for ControllerError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ControllerError::Params(e) => write!(f, "{e}"),
            ControllerError::Capacity => write!(f, "MAX_PEERS must be in 1..=31"),
        }
    }
}

impl core::error::Error for ControllerError {}

impl From<ParamsError> for ControllerError {
    fn from(e: ParamsError) -> Self {
        ControllerError::Params(e)
    }
}

/// The protocol state of one car, with room for `MAX_PEERS` competitors per round.
#[derive(Clone, Debug, PartialEq)]
pub struct Controller<const MAX_PEERS: usize> {
    uid: u32,
    route: Route,
    params: Params,
    kf: Kalman,
    phase: Phase,
    last_slot: Option<u32>,
    v2v_allowed: bool,
    cond3: Cond3Latch,
    round: Option<EnterRound<MAX_PEERS>>,
    agreement: Option<Agreement>,
    decision: Option<Decision>,
    exit_wait: Option<ExitWait>,
    a_nopr: f32,
    proceed_deadline: u32,
    z_eps: f32,
    linger: Option<(MsgAck, u32)>,
    tracks: TrackMap,
    crossing_mode: Mode,
    last_accel: f32,
    last_t_en: Option<u32>,
    rounds: u16,
}

impl<const MAX_PEERS: usize> Controller<MAX_PEERS> {
    /// A controller for the car `uid` on `route`; validates `params`.
    pub fn new(uid: u32, route: Route, params: Params) -> Result<Self, ControllerError> {
        if MAX_PEERS == 0 || MAX_PEERS > 31 {
            return Err(ControllerError::Capacity);
        }
        params.validate()?;
        Ok(Controller {
            uid,
            route,
            params,
            kf: Kalman::new(),
            phase: Phase::Approach,
            last_slot: None,
            v2v_allowed: true,
            cond3: Cond3Latch::default(),
            round: None,
            agreement: None,
            decision: None,
            exit_wait: None,
            a_nopr: 0.0,
            proceed_deadline: u32::MAX,
            z_eps: estimator::tail_quantile(params.epsilon),
            linger: None,
            tracks: TrackMap::default(),
            crossing_mode: Mode::Sd,
            last_accel: 0.0,
            last_t_en: None,
            rounds: 0,
        })
    }

    /// The car's UID.
    pub fn uid(&self) -> u32 {
        self.uid
    }

    /// The car's route.
    pub fn route(&self) -> Route {
        self.route
    }

    /// The parameters.
    pub fn params(&self) -> &Params {
        &self.params
    }

    /// The current phase.
    pub fn phase(&self) -> Phase {
        self.phase
    }

    /// Who decides now.
    pub fn mode(&self) -> Mode {
        match self.phase {
            Phase::Enter | Phase::Ack | Phase::Proceed | Phase::Yield => Mode::V2v,
            Phase::Crossing | Phase::Done => self.crossing_mode,
            Phase::Approach | Phase::SdOnly => Mode::Sd,
        }
    }

    /// The running ENTER round, if any.
    pub fn round(&self) -> Option<&EnterRound<MAX_PEERS>> {
        self.round.as_ref()
    }

    /// The last MAINCTRL agreement (the agreed `MSGENTER` set in crossing order).
    pub fn agreement(&self) -> Option<&Agreement> {
        self.agreement.as_ref()
    }

    /// This car's decision in the last agreement.
    pub fn decision(&self) -> Option<&Decision> {
        self.decision.as_ref()
    }

    /// `t_EN` of the last completed round.
    pub fn last_t_en(&self) -> Option<u32> {
        self.last_t_en
    }

    /// Rounds started so far.
    pub fn rounds(&self) -> u16 {
        self.rounds
    }

    /// The own-state estimator.
    pub fn estimator(&self) -> &Kalman {
        &self.kf
    }

    fn new_output(&self) -> SlotOutput {
        SlotOutput {
            tx: None,
            accel: self.last_accel,
            mode: self.mode(),
            phase: self.phase,
            light: self.phase.light(),
            events: heapless::Vec::new(),
            events_dropped: 0,
        }
    }

    fn finish(&mut self, mut out: SlotOutput, accel: f32) -> SlotOutput {
        let p = &self.params;
        let a = kinematics::clamp(accel, -p.brake_max, p.accel_max);
        self.last_accel = a;
        out.accel = a;
        out.mode = self.mode();
        out.phase = self.phase;
        out.light = self.phase.light();
        out
    }

    /// Desired acceleration `a_PR` (eq. (4)): steer towards the cruise speed.
    fn a_pr(&self, v: f32) -> f32 {
        kinematics::cruise_accel(v, self.params.cruise_speed, self.params.accel_max)
    }

    /// Car following (COND2): keep a gap of 2 m + 1 s.
    fn a_follow(&self, sense: &SensorFrame<'_>, v: f32) -> Option<f32> {
        let p = &self.params;
        let f = sense.front?;
        if !(f.gap_m.is_finite() && f.speed.is_finite()) {
            return Some(-p.brake_max);
        }
        let gap_des = 2.0 + 1.0 * v;
        let a = if f.gap_m < 1.0 {
            -p.brake_max
        } else {
            0.25 * (f.gap_m - gap_des) + 0.6 * (f.speed - v)
        };
        Some(kinematics::clamp(a, -p.brake_max, p.accel_max))
    }

    /// Distance left to the stopping point before the line, from the worst-case position.
    fn distance_left(&self) -> f32 {
        -(self.kf.position() + 3.0 * self.kf.position_std()) - self.params.stop_gap_m
    }

    /// True if, after one more slot at `a`, the car could no longer stop before the line.
    fn at_decision_point(&self, a: f32) -> bool {
        let p = &self.params;
        let v = self.kf.velocity().max(0.0);
        let d = self.distance_left();
        let (dx, vn) = kinematics::advance(0.0, v, a, p.slot_s);
        d - dx <= kinematics::stopping_distance(vn, p.brake_max) + 0.1
    }

    /// `τ_MTI` for the own `MSGENTER`: eq. (3) for the acceleration the car will really apply,
    /// the cruise law `a_PR` (see [`kinematics::time_to_cover_cruise`]); a car at rest or braking
    /// is sent with the time it needs when it resumes. The paper's eq. (3) with the current
    /// (estimated) acceleration extrapolates noise over many seconds and made MAINCTRL unsafe in
    /// our simulations (`docs/PROTOCOL.md`).
    fn own_mti(&self) -> f32 {
        let p = &self.params;
        let d = p.lane_width_m - self.kf.position(); // x_S: the centre of S, one lane width past the line
        let max_steps = p.tj_max_slots.saturating_mul(4);
        let t = kinematics::time_to_cover_cruise(
            d,
            self.kf.velocity(),
            p.cruise_speed,
            p.accel_max,
            p.slot_s,
            max_steps,
        )
        .time()
        .unwrap_or(TAU_CAP_S);
        kinematics::clamp(t, 0.0, TAU_CAP_S)
    }

    fn start_round(&mut self, slot: u32, peers: LaneSet, out: &mut SlotOutput) -> bool {
        let own = match MsgEnter::new(self.uid, self.route, self.own_mti()) {
            Ok(m) => m,
            Err(e) => {
                out.push(Event::Encode(e));
                return false;
            }
        };
        match EnterRound::new(own, peers, slot) {
            Ok(r) => {
                self.round = Some(r);
                self.phase = Phase::Enter;
                self.rounds = self.rounds.saturating_add(1);
                out.push(Event::RoundStarted { peers });
                true
            }
            Err(RoundError::TooManyPeers) => {
                out.push(Event::TooManyPeers);
                false
            }
        }
    }

    fn fall_back(&mut self, why: FallbackReason, out: &mut SlotOutput) {
        self.round = None;
        self.exit_wait = None;
        self.v2v_allowed = false;
        self.phase = Phase::SdOnly;
        out.push(Event::Fallback(why));
    }

    fn main_ctrl(&mut self, slot: u32, t_en: u32, others: &[DetectedCar], out: &mut SlotOutput) {
        let Some(round) = self.round.take() else {
            return;
        };
        let agreement = Agreement::new(round.members(), self.params.tau_th_s);
        // keep confirming the agreed set for F + 1 slots (docs/PROTOCOL.md, "ACK linger")
        self.linger = self.params.ack_linger.then(|| {
            (
                MsgAck::new(self.uid, round.held()),
                slot.saturating_add(u32::from(self.params.max_failures) + 1),
            )
        });
        let Some(d) = agreement.decision(self.uid) else {
            self.fall_back(FallbackReason::Failures, out);
            return;
        };
        self.last_t_en = Some(t_en);
        out.push(Event::MainCtrl {
            t_en,
            rank: d.rank,
            proceed: d.proceed,
            members: d.members,
        });
        self.tracks = TrackMap::from_sensors(d.members, others);
        let p = &self.params;
        let clear = libm::sqrtf(2.0 * (3.0 * p.lane_width_m + p.car_length_m) / p.accel_max);
        if d.proceed {
            let latest = agreement
                .order
                .iter()
                .map(|m| m.tau_mti)
                .fold(0.0f32, f32::max);
            self.proceed_deadline =
                ExitWait::deadline(slot, latest, 2.0 * clear, p.slot_s, p.exit_margin_slots);
            self.phase = Phase::Proceed;
        } else {
            self.exit_wait = Some(ExitWait::new(
                d.proceeding,
                ExitWait::deadline(
                    slot,
                    d.max_proceeding_tau,
                    clear,
                    p.slot_s,
                    p.exit_margin_slots,
                ),
                self.tracks,
            ));
            // eq. (5)/(6): slow down by D before the collision area with the proceeding cars
            let mut col = crate::geometry::SubsectionSet::EMPTY;
            for (k, m) in agreement.order.iter().enumerate() {
                if agreement.proceed & (1 << k) != 0 {
                    if let Ok(r) = m.route() {
                        col = col.union(self.route.col(r));
                    }
                }
            }
            let x_col = self.route.col_entry(col, p.lane_width_m).unwrap_or(0.0);
            let v = self.kf.velocity().max(0.0);
            let a_pr = self.a_pr(v);
            let x_max = self.kf.position() + 3.0 * self.kf.position_std() + v * p.slot_s;
            let tau_col = kinematics::tau_col(x_col, x_max, v, a_pr);
            self.a_nopr =
                kinematics::a_nopr(a_pr, p.slow_down_m, tau_col, p.accel_max, p.brake_max);
            self.phase = Phase::Yield;
        }
        self.agreement = Some(agreement);
        self.decision = Some(d);
    }

    /// Lanes the V2V guard trusts MAINCTRL for: proceeding members ahead of this car in the
    /// order, and proceeding members whose routes do not conflict with this car's.
    fn trusted_lanes(&self) -> LaneSet {
        let (Some(a), Some(d)) = (self.agreement.as_ref(), self.decision.as_ref()) else {
            return LaneSet::EMPTY;
        };
        let mut trusted = LaneSet::EMPTY;
        for (k, m) in a.order.iter().enumerate() {
            let conflicts = m.route().map_or(true, |r| self.route.conflicts(r));
            if a.proceed & (1 << k) != 0
                && m.uid != self.uid
                && (k < usize::from(d.rank) || !conflicts)
            {
                trusted = trusted.with(m.clane);
            }
        }
        trusted
    }

    /// [`sd::member_cleared`] for every conflicting proceeding car ahead in the agreed order.
    fn earlier_members_clear(&self, sense: &SensorFrame<'_>) -> bool {
        let (Some(a), Some(d)) = (self.agreement.as_ref(), self.decision.as_ref()) else {
            return true;
        };
        a.order
            .iter()
            .enumerate()
            .take(usize::from(d.rank))
            .all(|(k, m)| {
                let Ok(r) = m.route() else { return false };
                let col = self.route.col(r);
                a.proceed & (1 << k) == 0
                    || col.is_empty()
                    || sd::member_cleared(r, col, &self.tracks, sense.others, &self.params)
            })
    }

    /// Kalman time and measurement updates for one slot; rejected inputs become events.
    fn estimate(
        &mut self,
        own: &crate::sensor::OwnMeasurement,
        elapsed: u32,
        out: &mut SlotOutput,
    ) {
        let p = self.params;
        if !self.kf.is_initialized() {
            // first fix: initialize from every measurement the sensors give
            let (v, sv) = match own.velocity {
                Some(v) if v.is_finite() => (v, p.sigma_vel),
                _ => (0.0, 30.0),
            };
            let (a, sa) = match own.acceleration {
                Some(a) if a.is_finite() => (a, p.sigma_acc),
                _ => (0.0, 5.0),
            };
            if let Err(e) = self.kf.init(own.position, v, a, p.sigma_pos_m, sv, sa) {
                out.push(Event::Estimator(e));
            }
            return;
        }
        let results = [
            self.kf.predict(p.slot_s * elapsed as f32, p.jerk_psd),
            self.kf.update_position(own.position, p.sigma_pos_m),
            own.velocity
                .map_or(Ok(()), |v| self.kf.update_velocity(v, p.sigma_vel)),
            own.acceleration
                .map_or(Ok(()), |a| self.kf.update_acceleration(a, p.sigma_acc)),
        ];
        for r in results {
            if let Err(e) = r {
                out.push(Event::Estimator(e));
            }
        }
        self.kf.constrain_forward();
    }

    /// Runs slot `slot`: `sense` is this slot's sensor frame, `rx` the frames the radio received
    /// during the previous slot (postcard bytes, in any order, possibly malformed).
    pub fn step(&mut self, slot: u32, sense: &SensorFrame<'_>, rx: &[&[u8]]) -> SlotOutput {
        let mut out = self.new_output();
        let p = self.params;

        // --- the slot clock: strictly increasing; gaps count as lost slots
        let gap = match self.last_slot {
            Some(l) if slot <= l => {
                out.push(Event::NonMonotonicSlot);
                return out;
            }
            Some(l) => slot - l - 1,
            None => 0,
        };
        if gap > 0 {
            out.push(Event::SlotGap(gap));
        }
        let elapsed = if self.last_slot.is_some() {
            gap.saturating_add(1)
        } else {
            0
        };
        self.last_slot = Some(slot);

        // --- estimator
        self.estimate(&sense.own, elapsed, &mut out);
        if !self.kf.is_initialized() {
            out.push(Event::NoEstimate);
            let brake = -p.brake_max;
            return self.finish(out, brake);
        }
        if sense.others.iter().any(|c| !c.is_finite()) {
            out.push(Event::BadDetection);
        }
        let own_arm = self.route.clane();
        let competitors = sd::competitors(own_arm, sense.others, &p);

        // --- radio: what slot-1 delivered
        if let Some(r) = self.round.as_mut() {
            r.begin_slot();
            if gap > 0 {
                r.miss_slots(gap);
            }
        }
        let mut same_lane = false;
        for bytes in rx {
            match Frame::decode(bytes) {
                Err(e) => out.push(Event::Decode(e)),
                Ok(f) if f.sender == self.uid => out.push(Event::OwnEcho),
                Ok(f) => {
                    if let Some(r) = self.round.as_mut() {
                        let may_extend = f
                            .enter
                            .map(|e| competitors.contains(e.clane))
                            .unwrap_or(false);
                        let (e, a) = r.on_frame(&f, may_extend);
                        for o in [e, a].into_iter().flatten() {
                            match o {
                                RxOutcome::Stored | RxOutcome::Acked | RxOutcome::Duplicate => {}
                                RxOutcome::Extended => {
                                    out.push(Event::RoundExtended { lanes: r.lanes() })
                                }
                                other => {
                                    same_lane |= other == RxOutcome::OwnLane;
                                    out.push(Event::Ignored(other))
                                }
                            }
                        }
                    }
                }
            }
        }

        // Another car on the own lane is negotiating: lanes no longer identify the competitors,
        // so agreement cannot be guaranteed; leave V2V (docs/PROTOCOL.md, "one car per lane").
        if same_lane && self.round.is_some() {
            self.fall_back(FallbackReason::SameLane, &mut out);
        }

        // --- Alg. 2a transitions
        if let Some(r) = self.round.as_mut() {
            if r.start_slot() != slot {
                match r.end_slot(slot, p.max_failures) {
                    Progress::Pending { failure } => {
                        if failure {
                            out.push(Event::Failure { f: r.failures() });
                        }
                    }
                    Progress::Complete { t_en } => {
                        self.main_ctrl(slot, t_en, sense.others, &mut out)
                    }
                    Progress::Fallback => {
                        let f = r.failures();
                        out.push(Event::Failure { f });
                        self.fall_back(FallbackReason::Failures, &mut out);
                    }
                }
            }
        }

        // --- Alg. 2b wait
        if self.phase == Phase::Yield {
            if let Some(w) = self.exit_wait {
                match w.poll(slot, sense.others) {
                    ExitStatus::Waiting => {}
                    ExitStatus::Released => {
                        self.exit_wait = None;
                        self.phase = Phase::Approach;
                        self.cond3.release();
                        out.push(Event::Released);
                    }
                    ExitStatus::TimedOut => self.fall_back(FallbackReason::ExitTimeout, &mut out),
                }
            }
        }

        if self.phase == Phase::Proceed && slot > self.proceed_deadline {
            self.fall_back(FallbackReason::ProceedTimeout, &mut out);
        }

        // --- Alg. 1: COND1–COND3 and the switch to V2V
        let conds = sd::conditions(own_arm, sense, &p, &mut self.cond3);
        if self.phase == Phase::Approach && self.v2v_allowed && conds.switch_to_v2v() {
            let send = estimator::send_enter_fast(
                &self.kf,
                p.range_m,
                p.slot_s,
                p.brake_max,
                self.z_eps,
                p.tj_max_slots,
            );
            if send {
                self.start_round(slot, competitors, &mut out);
            }
        }

        // --- acceleration, permissions, commit
        let v = self.kf.velocity().max(0.0);
        let mut base = self.a_pr(v);
        if let Some(af) = self.a_follow(sense, v) {
            base = base.min(af);
        }
        let mut accel = base;
        match self.phase {
            Phase::Crossing | Phase::Done => {}
            phase => {
                if phase == Phase::Yield {
                    accel = accel.min(self.a_nopr);
                }
                if self.at_decision_point(accel) {
                    let permitted = match phase {
                        Phase::Approach | Phase::SdOnly => sd::sd_clear(own_arm, sense.others, &p),
                        Phase::Proceed => {
                            sd::v2v_clear(own_arm, self.trusted_lanes(), &self.tracks, sense.others)
                                && self.earlier_members_clear(sense)
                        }
                        _ => false,
                    };
                    if permitted {
                        self.crossing_mode = if phase == Phase::Proceed {
                            Mode::V2v
                        } else {
                            Mode::Sd
                        };
                        self.phase = Phase::Crossing;
                        accel = base;
                        out.push(Event::Commit(self.crossing_mode));
                    } else {
                        accel = accel.min(kinematics::stop_within(
                            self.distance_left(),
                            v,
                            p.brake_max,
                        ));
                    }
                }
            }
        }
        if !matches!(self.phase, Phase::Crossing | Phase::Done) && self.kf.position() > 0.0 {
            out.push(Event::Overshoot);
            self.crossing_mode = self.mode();
            self.round = None;
            self.phase = Phase::Crossing;
        }
        if self.phase == Phase::Crossing
            && self.kf.position() - p.car_length_m >= self.route.path_length(p.lane_width_m)
        {
            self.phase = Phase::Done;
            out.push(Event::Exited);
        }

        // --- transmit
        if let Some(r) = self.round.as_mut() {
            let (enter, ack) = r.transmit();
            self.phase = match r.state() {
                RoundState::Enter => Phase::Enter,
                RoundState::Ack => Phase::Ack,
            };
            match Frame::new(self.uid, enter, ack).encode_vec() {
                Ok(bytes) => out.tx = Some(bytes),
                Err(e) => out.push(Event::Encode(e)),
            }
        } else if let Some((ack, until)) = self.linger {
            if slot <= until
                && matches!(self.phase, Phase::Proceed | Phase::Yield | Phase::Crossing)
            {
                match Frame::new(self.uid, None, Some(ack)).encode_vec() {
                    Ok(bytes) => out.tx = Some(bytes),
                    Err(e) => out.push(Event::Encode(e)),
                }
            } else {
                self.linger = None;
            }
        }
        self.finish(out, accel)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::{Arm, Turn};

    /// Fixed memory of one car (docs/MEMORY.md): `Controller<N>` ≤ 352 + 16·N bytes on a 64-bit
    /// host (340 + 16·N measured); a 1 KiB budget holds for N ≤ 42.
    #[test]
    fn size_of_controller_within_budget() {
        fn budget(n: usize) -> usize {
            352 + 16 * n
        }
        assert!(core::mem::size_of::<Controller<2>>() <= budget(2));
        assert!(core::mem::size_of::<Controller<4>>() <= budget(4));
        assert!(core::mem::size_of::<Controller<8>>() <= budget(8));
        assert!(core::mem::size_of::<Controller<16>>() <= budget(16));
        assert!(core::mem::size_of::<Controller<8>>() <= 1024);
        // one more peer costs one Peer slot
        let per_peer =
            core::mem::size_of::<Controller<16>>() - core::mem::size_of::<Controller<8>>();
        assert_eq!(per_peer, 8 * core::mem::size_of::<crate::enter::Peer>());
        assert!(
            core::mem::size_of::<SlotOutput>() <= 160,
            "{}",
            core::mem::size_of::<SlotOutput>()
        );
    }

    #[test]
    fn bad_params_and_capacity_are_rejected() {
        let r = Route::with_turn(Arm::A1, Turn::Left);
        let p = Params {
            epsilon: f32::NAN,
            ..Params::default()
        };
        assert_eq!(
            Controller::<4>::new(1, r, p).err(),
            Some(ControllerError::Params(ParamsError::NonFinite("epsilon")))
        );
        assert_eq!(
            Controller::<0>::new(1, r, Params::default()).err(),
            Some(ControllerError::Capacity)
        );
        assert_eq!(
            Controller::<32>::new(1, r, Params::default()).err(),
            Some(ControllerError::Capacity)
        );
    }
}
