//! One car: the composition of Alg. 1 (SD override), Alg. 2a (ENTER), MAINCTRL and Alg. 2b
//! (EXIT) behind one sans-IO call per slot.
//!
//! ```text
//! let mut car: Controller<4> = Controller::new(uid, route, params)?;
//! // once per slot t, with the sensors of slot t and the frames received during slot t-1:
//! let out = car.step(t, &sensor_frame, &received);
//! // out.tx: the frame to broadcast in slot t (out.tx_bytes() for the radio); out.accel: the command
//! ```
//!
//! A slot runs as named stages, in this order ([`Controller::step`]): **clock** (a repeated,
//! older or far-jumping index is a clock fault: re-synchronise, [`clock`]), **estimate**,
//! **sense** (ghosts of missed tracks, the frozen-view check, [`crate::perceive::track_memory`]), (Kalman, eq. (2)), **receive** (last slot's frames into the round),
//! **round** (Alg. 2a's end-of-slot transition, MAINCTRL), **wait** (Alg. 2b, the commit
//! deadline), **switch** (Alg. 1: COND1–COND3, eq. (2), a new round), **drive** (a_PR, a_NOPR,
//! the decision point and the commit), **position** (overshoot, exit) and **transmit**. Stages
//! return [`state::Transition`]s; `Controller::apply` is the one place the phase changes. The
//! phase machine and its diagram are in [`state`].
//!
//! Whatever the phase, a car never enters the intersection without a permission: an SD commit
//! ([`crate::alg::sd::sd_clear`]) or a MAINCTRL priority checked by the guards of [`crate::alg::guard`].
//! Without one, it brakes at its decision point (the last slot in which it can still stop
//! before the line).

mod authenticate;
pub mod clock;
mod clock_fault;
mod drive;
mod estimate;
mod late;
mod mode;
mod negotiate;
pub mod output;
mod sense;
pub mod state;
pub mod transmit;

pub use crate::alg::tuning::TAU_CAP_S;
pub use output::{Event, FallbackReason, Mode, SlotOutput, StepDecision, MAX_EVENTS};
pub use state::Phase;

use crate::alg::enter::EnterRound;
use crate::alg::estimator::{self, Kalman};
use crate::alg::mainctrl::{Agreement, Decision};
use crate::alg::sd::{self, Cond3Latch};
use crate::junction::geometry::Route;
use crate::junction::kinematics;
use crate::junction::model::{Junction, JunctionDigest, MovementId};
use crate::junction::view::JunctionView;
use crate::params::{Params, ParamsError};
use crate::perceive::crosscheck::CrossCheck;
use crate::perceive::sensor::SensorFrame;
use crate::perceive::track_memory::TrackMemory;
use crate::wire::auth::{Authenticator, Unsigned};
use clock::LATE_HOLD_SLOTS;
use core::fmt;
use state::{State, Transition};
use transmit::Linger;

/// Why a controller could not be built.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum ControllerError {
    /// A parameter is invalid.
    Params(ParamsError),
    /// `MAX_PEERS` must be in `1..=31`.
    Capacity,
    /// The movement is not one of the junction's ([`Controller::on_junction`]).
    Movement(MovementId),
}

impl fmt::Display for ControllerError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ControllerError::Params(e) => write!(f, "{e}"),
            ControllerError::Capacity => write!(f, "MAX_PEERS must be in 1..=31"),
            ControllerError::Movement(m) => {
                write!(f, "movement {} is not one of the junction's", m.index())
            }
        }
    }
}

impl core::error::Error for ControllerError {}

impl From<ParamsError> for ControllerError {
    fn from(e: ParamsError) -> Self {
        ControllerError::Params(e)
    }
}

/// Bound on the postcard encoding of [`Params`] ([`Params::ENCODED_MAX`], from the list of
/// parameters); `params_fit_the_digest_buffer` checks it.
const PARAMS_ENCODED_MAX: usize = Params::ENCODED_MAX;

/// What a controller reports about its past; never read by the protocol (and so not part of
/// its [`Controller::write_digest`]).
#[derive(Clone, Debug, Default, PartialEq)]
struct History {
    rounds: u16,
    last_round: Option<Concluded>,
}

/// The last round that reached MAINCTRL with this car as a member.
#[derive(Clone, Debug, PartialEq)]
struct Concluded {
    t_en: u32,
    agreement: Agreement,
    decision: Decision,
}

/// The protocol state of one car, with room for `MAX_PEERS` competitors per round.
#[derive(Clone, Debug, PartialEq)]
#[repr(C)]
pub struct Controller<const MAX_PEERS: usize> {
    uid: u32,
    /// The route, when the junction is the paper's cross ([`Controller::route`]).
    route: Option<Route>,
    params: Params,
    /// The digest of the junction's description ([`Junction::digest`]; on the paper's cross
    /// with the lane width of `params`, [`crate::junction::cross::digest`]): every `MSGENTER`
    /// carries it, and a frame with another is ignored ([`Event::OtherJunction`]).
    junction: JunctionDigest,
    /// The standard-normal quantile of `ε` (eq. (2)), derived from `params` once.
    z_eps: f32,
    kf: Kalman,
    last_slot: Option<u32>,
    state: State<MAX_PEERS>,
    linger: Linger,
    last_accel: f32,
    memory: TrackMemory,
    cross: CrossCheck,
    history: History,
    /// The junction as this car's rules read it: its own movement's path and what they ask of
    /// every other movement (built once, for its movement of the junction).
    // Last, and the struct laid out in declaration order: the 1.2 KB table after the fields the
    // step reads most keeps their offsets small (short load encodings on an MCU, less code than
    // with the table first, where the compiler put it; the image's size is in docs/MEMORY.md).
    view: JunctionView,
}

impl<const MAX_PEERS: usize> Controller<MAX_PEERS> {
    /// A controller for the car `uid` on `route` of the paper's cross with the lane width of
    /// `params` ([`Junction::four_arm_cross`], whose view it builds from the routes without
    /// the junction); validates `params`.
    pub fn new(uid: u32, route: Route, params: Params) -> Result<Self, ControllerError> {
        let w = params.vehicle.lane_width_m;
        let digest = crate::junction::cross::digest(w);
        Self::with_view(
            uid,
            Some(route),
            params,
            JunctionView::cross(route, w),
            digest,
        )
    }

    /// A controller for the car `uid` on `movement` of junction `junction` (any junction of the
    /// model, `docs/JUNCTIONS.md`); validates `params` and the movement. Its `MSGENTER`s name
    /// the movement by its lanes' ids and carry `junction`'s digest. On the paper's cross
    /// ([`Junction::four_arm_cross`] with the lane width of `params`) it is the controller
    /// [`Controller::new`] builds for the movement's route.
    pub fn on_junction(
        uid: u32,
        junction: &Junction,
        movement: MovementId,
        params: Params,
    ) -> Result<Self, ControllerError> {
        let view =
            JunctionView::new(junction, movement).ok_or(ControllerError::Movement(movement))?;
        let digest = junction.digest();
        let cross = crate::junction::cross::digest(params.vehicle.lane_width_m);
        let route = (digest == cross)
            .then(|| crate::junction::cross::route(movement))
            .flatten();
        Self::with_view(uid, route, params, view, digest)
    }

    /// Built in its place (an MCU's stack holds one controller, not a copy on the way).
    #[inline(always)]
    fn with_view(
        uid: u32,
        route: Option<Route>,
        params: Params,
        view: JunctionView,
        junction: JunctionDigest,
    ) -> Result<Self, ControllerError> {
        if MAX_PEERS == 0 || MAX_PEERS > 31 {
            return Err(ControllerError::Capacity);
        }
        params.validate()?;
        Ok(Controller {
            uid,
            route,
            params,
            junction,
            view,
            z_eps: estimator::tail_quantile(params.paper.epsilon),
            kf: Kalman::new(),
            last_slot: None,
            state: State::Approach(Cond3Latch::default()),
            linger: Linger::Idle,
            last_accel: 0.0,
            memory: TrackMemory::new(),
            cross: CrossCheck::new(),
            history: History::default(),
        })
    }

    /// This controller made what [`Controller::new`]`(uid, route, params)` builds, in place: an
    /// ECU keeps one controller and restarts it for its next car instead of building a new one
    /// on its stack (2 KB, more than once on the way into its place). On an error it is left as
    /// it was.
    #[inline(never)]
    pub fn restart(
        &mut self,
        uid: u32,
        route: Route,
        params: Params,
    ) -> Result<(), ControllerError> {
        params.validate()?;
        self.uid = uid;
        self.route = Some(route);
        self.params = params;
        self.junction = crate::junction::cross::digest(params.vehicle.lane_width_m);
        self.view.become_cross(route, params.vehicle.lane_width_m);
        self.z_eps = estimator::tail_quantile(params.paper.epsilon);
        self.kf = Kalman::new();
        self.last_slot = None;
        self.state = State::Approach(Cond3Latch::default());
        self.linger = Linger::Idle;
        self.last_accel = 0.0;
        self.memory = TrackMemory::new();
        self.cross = CrossCheck::new();
        self.history = History::default();
        Ok(())
    }

    /// The car's UID.
    pub fn uid(&self) -> u32 {
        self.uid
    }

    /// The car's route of the paper's cross; `None` on another junction.
    pub fn route(&self) -> Option<Route> {
        self.route
    }

    /// The car's movement of its junction.
    pub fn movement(&self) -> MovementId {
        self.view.own()
    }

    /// The junction as this car's rules read it ([`JunctionView`]).
    pub fn view(&self) -> &JunctionView {
        &self.view
    }

    /// The digest of the junction description this car holds ([`JunctionDigest`]): every
    /// `MSGENTER` it sends carries it, and it ignores a frame that names another.
    pub fn junction_digest(&self) -> JunctionDigest {
        self.junction
    }

    /// This controller holding the junction description of digest `junction` instead of the
    /// one its parameters describe: a car with another map of the junction (an old or a
    /// differently surveyed one), whose frames and the others' are ignored by each other
    /// ([`Event::OtherJunction`]).
    pub fn with_junction_digest(mut self, junction: JunctionDigest) -> Self {
        self.junction = junction;
        self
    }

    /// The parameters.
    pub fn params(&self) -> &Params {
        &self.params
    }

    /// The current phase.
    pub fn phase(&self) -> Phase {
        self.state.phase()
    }

    /// Who decides now.
    pub fn mode(&self) -> Mode {
        self.state.mode()
    }

    /// The running ENTER round, if any.
    pub fn round(&self) -> Option<&EnterRound<MAX_PEERS>> {
        match &self.state {
            State::Negotiating(r) => Some(r),
            _ => None,
        }
    }

    /// The last MAINCTRL agreement (the agreed `MSGENTER` set in crossing order).
    pub fn agreement(&self) -> Option<&Agreement> {
        self.history.last_round.as_ref().map(|c| &c.agreement)
    }

    /// This car's decision in the last agreement.
    pub fn decision(&self) -> Option<&Decision> {
        self.history.last_round.as_ref().map(|c| &c.decision)
    }

    /// `t_EN` of the last completed round.
    pub fn last_t_en(&self) -> Option<u32> {
        self.history.last_round.as_ref().map(|c| c.t_en)
    }

    /// Rounds started so far.
    pub fn rounds(&self) -> u16 {
        self.history.rounds
    }

    /// The own-state estimator.
    pub fn estimator(&self) -> &Kalman {
        &self.kf
    }

    /// Feeds every piece of state that can influence the controller's future outputs into `h`
    /// ([`crate::wire::digest`]): identity and parameters, the estimator, the slot clock, the phase
    /// with its data (the COND3 latch is `Approach`'s), the ACK linger and the last command. Two
    /// controllers that feed the same bytes return the same outputs for the same inputs from
    /// then on.
    pub fn write_digest<H: core::hash::Hasher>(&self, h: &mut H) {
        h.write_u32(self.uid);
        // the own movement's lanes (on the cross the arms' indices)
        h.write_u8(self.view.own_lane().index());
        h.write_u8(self.view.path().to().index());
        let mut buf = [0u8; PARAMS_ENCODED_MAX];
        h.write(postcard::to_slice(&self.params, &mut buf).map_or(&[][..], |b| &*b));
        self.kf.write_digest(h);
        crate::wire::digest::write_opt_u32(h, self.last_slot);
        self.write_state_digest(h);
        self.linger.write_digest(h);
        crate::wire::digest::write_f32(h, self.last_accel);
        self.memory.write_digest(h);
        self.cross.write_digest(h);
    }

    fn write_state_digest<H: core::hash::Hasher>(&self, h: &mut H) {
        h.write_u8(self.phase() as u8);
        match &self.state {
            State::Approach(latch) => latch.write_digest(h),
            State::SdOnly => {}
            State::Negotiating(r) => r.write_digest(h),
            State::Proceed(pr) => {
                pr.tracks.write_digest(h);
                pr.trusted.write_digest(h);
                for m in &pr.ahead {
                    // on the cross, a movement as its route's lanes
                    let route = m.and_then(crate::junction::cross::route);
                    h.write_u16(route.map_or(u16::MAX, |r| {
                        u16::from(r.clane().index()) << 8 | u16::from(r.nlane().index())
                    }));
                }
                h.write_u32(pr.deadline);
            }
            State::Yield(w) => {
                w.wait.write_digest(h);
                crate::wire::digest::write_f32(h, w.a_nopr);
            }
            State::Crossing(m) | State::Done(m) => h.write_u8(*m as u8),
        }
    }

    /// A 64-bit FNV-1a digest of [`Controller::write_digest`].
    pub fn digest(&self) -> u64 {
        use core::hash::Hasher;
        let mut h = crate::wire::digest::Fnv64::default();
        self.write_digest(&mut h);
        h.finish()
    }

    /// The one place the phase changes: applies `t` and records its event.
    #[inline(always)]
    fn apply(&mut self, t: Transition<MAX_PEERS>, out: &mut output::SlotOutput) {
        match t {
            Transition::StartRound { own, peers, slot } => {
                match EnterRound::new(own, self.view.own_lane(), peers, slot) {
                    Ok(r) => {
                        self.state = State::Negotiating(r);
                        self.history.rounds = self.history.rounds.saturating_add(1);
                        out.push(Event::RoundStarted { peers });
                    }
                    Err(crate::alg::enter::RoundError::TooManyPeers) => {
                        out.push(Event::TooManyPeers)
                    }
                }
            }
            Transition::Proceed(p) => self.state = State::Proceed(p),
            Transition::Yield(w) => self.state = State::Yield(w),
            Transition::FallBack(why) => {
                self.state = State::SdOnly;
                out.push(Event::Fallback(why));
            }
            Transition::Release => {
                self.state = State::Approach(Cond3Latch::released());
                out.push(Event::Released);
            }
            Transition::Commit(mode) => {
                self.state = State::Crossing(mode);
                out.push(Event::Commit(mode));
            }
            Transition::Overshoot => {
                out.push(Event::Overshoot);
                self.state = State::Crossing(self.state.mode());
            }
            Transition::Exit => {
                self.state = State::Done(self.state.mode());
                out.push(Event::Exited);
            }
        }
    }

    #[inline(always)]
    fn apply_opt(&mut self, t: Option<Transition<MAX_PEERS>>, out: &mut SlotOutput) {
        if let Some(t) = t {
            self.apply(t, out);
        }
    }

    /// Clamps the command, remembers it and completes the output with the phase after the step.
    fn finish(&mut self, mut out: SlotOutput, accel: f32) -> SlotOutput {
        let p = &self.params;
        let a = kinematics::clamp(accel, -p.vehicle.brake_max, p.vehicle.accel_max);
        self.last_accel = a;
        out.decision.accel = a;
        out.decision.hold_accel =
            if self.state.is_committed() || self.stops_after(a, 1 + LATE_HOLD_SLOTS) {
                a
            } else {
                -p.vehicle.brake_max
            };
        out.decision.mode = self.mode();
        out.decision.phase = self.phase();
        out.decision.light = out.decision.phase.light_for(p);
        out
    }

    /// Runs slot `slot`: `sense` is this slot's sensor frame, `rx` the frames the radio received
    /// during the previous slot (postcard bytes, in any order, possibly malformed).
    // Out of line: a frame of its own instead of one merged into the caller's (an MCU's stack:
    // the replay's high-water 1 KB lower, docs/MEMORY.md).
    #[inline(never)]
    pub fn step(&mut self, slot: u32, sense: &SensorFrame<'_>, rx: &[&[u8]]) -> SlotOutput {
        self.step_with(slot, sense, rx, &mut Unsigned)
    }

    /// [`Controller::step`] with `auth`, the capability that signs this car's frames and
    /// verifies others' ([`crate::rules::Rules::signed_frames`], [`crate::wire::auth`]); with unsigned
    /// frames it is never called.
    pub fn step_with<A: Authenticator + ?Sized>(
        &mut self,
        slot: u32,
        sense: &SensorFrame<'_>,
        rx: &[&[u8]],
        auth: &mut A,
    ) -> SlotOutput {
        let mut out = SlotOutput::new(self.last_accel, self.mode(), self.phase());
        out.decision.light = out.decision.phase.light_for(&self.params);
        let shown_lit = out.decision.light.is_on();
        let tick = self.clock(slot, &mut out);
        self.estimate(&sense.own, tick, &mut out);
        let merged = self.sense(sense.others, tick, &mut out);
        let sense = &match merged.as_ref() {
            Some(m) => SensorFrame {
                others: m,
                ..*sense
            },
            None => *sense,
        };
        if !self.kf.is_initialized() {
            out.push(Event::NoEstimate);
            let brake = -self.params.vehicle.brake_max;
            return self.finish(out, brake);
        }
        if (sense.others.iter()).any(|c| !c.is_finite() || !self.view.has_lane(c.lane)) {
            out.push(Event::BadDetection);
        }
        let competitors = sd::competitors(self.view.own_lane(), sense.others, &self.params);
        let inbox = negotiate::Inbox {
            frames: rx,
            auth: &mut *auth,
        };
        let t = self.receive(slot, tick.gap(), competitors, inbox, sense.others, &mut out);
        self.apply_opt(t, &mut out);
        let t = self.end_round_slot(slot, sense.others, &mut out);
        self.apply_opt(t, &mut out);
        let t = self.poll_wait(slot, sense.others);
        self.apply_opt(t, &mut out);
        let t = self.switch_to_v2v(slot, sense, competitors, &mut out);
        self.apply_opt(t, &mut out);
        let (accel, t) = self.drive(sense, shown_lit);
        self.apply_opt(t, &mut out);
        // an overshoot puts the car in `Crossing`, which may already be its exit
        for _ in 0..2 {
            let t = self.position_check();
            self.apply_opt(t, &mut out);
        }
        self.transmit(slot, auth, &mut out);
        self.finish(out, accel)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::junction::geometry::{Arm, Turn};
    use crate::perceive::sensor::SensorFrame;

    /// Fixed memory of one car (docs/MEMORY.md): `Controller<N>` ≤ 2 072 + 24·N bytes on a 64-bit
    /// host (2 072 + 24·N measured, of which 1 248 B are the junction view, 392 B the track
    /// memory, 24 B the sensor cross-checks and 56 B the held-set digests of the round and the
    /// ACK linger; a peer's 24 B are mostly its 20-byte `MSGENTER`, the junction digest
    /// included); a 2¼ KiB budget holds for N ≤ 8.
    #[test]
    fn size_of_controller_within_budget() {
        fn budget(n: usize) -> usize {
            2_072 + 24 * n
        }
        assert!(core::mem::size_of::<Controller<2>>() <= budget(2));
        assert!(core::mem::size_of::<Controller<4>>() <= budget(4));
        assert!(core::mem::size_of::<Controller<8>>() <= budget(8));
        assert!(core::mem::size_of::<Controller<16>>() <= budget(16));
        assert!(core::mem::size_of::<Controller<8>>() <= 2_304);
        // one more peer costs one Peer slot
        let per_peer =
            core::mem::size_of::<Controller<16>>() - core::mem::size_of::<Controller<8>>();
        assert_eq!(
            per_peer,
            8 * core::mem::size_of::<crate::alg::enter::Peer>()
        );
        assert!(
            core::mem::size_of::<SlotOutput>() <= 256,
            "{}",
            core::mem::size_of::<SlotOutput>()
        );
    }

    /// A restarted controller is the one `new` builds, whatever it did before — with another
    /// UID, route, lane width (its junction digest and view) and `ε` (its quantile) too; a
    /// restart with bad parameters changes nothing.
    #[test]
    fn a_restart_is_a_new_controller() {
        use crate::perceive::sensor::OwnMeasurement;
        let p = Params::unsigned();
        let mut c: Controller<4> =
            Controller::new(1, Route::with_turn(Arm::A1, Turn::Left), p).unwrap();
        for t in 1..=40 {
            let own = OwnMeasurement {
                position: -100.0 + 10.0 * t as f32,
                velocity: Some(10.0),
                acceleration: None,
            };
            let frame = SensorFrame {
                own,
                front: None,
                others: &[],
            };
            c.step(t, &frame, &[]);
        }
        let mut q = Params::default().with_max_failures(5);
        q.vehicle.lane_width_m = 3.2;
        q.paper.epsilon *= 0.5;
        let route = Route::with_turn(Arm::A3, Turn::Right);
        let fresh: Controller<4> = Controller::new(9, route, q).unwrap();
        assert_ne!(c, fresh);
        let before = c.clone();
        let mut bad = q;
        bad.paper.epsilon = f32::NAN;
        assert!(c.restart(9, route, bad).is_err());
        assert_eq!(c, before);
        assert_eq!(c.restart(9, route, q), Ok(()));
        assert_eq!(c, fresh);
    }

    /// A controller for a movement of the paper's cross built as a junction of the model is the
    /// one `new` builds for its route; a movement the junction lacks is refused.
    #[test]
    fn a_controller_on_the_cross_junction_is_the_cross_controller() {
        let p = Params::default();
        let j = Junction::four_arm_cross(p.vehicle.lane_width_m).unwrap();
        for r in (0..12).filter_map(Route::from_index) {
            let m = crate::junction::cross::movement(r);
            let on: Controller<4> = Controller::on_junction(3, &j, m, p).unwrap();
            assert_eq!(on, Controller::new(3, r, p).unwrap());
            assert_eq!((on.route(), on.movement()), (Some(r), m));
        }
        let other = Junction::four_arm_cross(3.0).unwrap();
        let m = crate::junction::cross::movement(Route::with_turn(Arm::A2, Turn::Left));
        let on: Controller<4> = Controller::on_junction(3, &other, m, p).unwrap();
        assert_eq!((on.route(), on.junction_digest()), (None, other.digest()));
        let past = MovementId(12);
        assert_eq!(
            Controller::<4>::on_junction(3, &j, past, p).err(),
            Some(ControllerError::Movement(past))
        );
    }

    /// The COND3 latch is part of the digest while it can still matter (in `Approach`): two
    /// cars that saw different lights last slot do not merge.
    #[test]
    fn digest_covers_the_cond3_latch_in_approach() {
        use crate::perceive::sensor::{DetectedCar, Light, OwnMeasurement, Zone};
        let r = Route::with_turn(Arm::A1, Turn::Straight);
        let own = OwnMeasurement {
            position: -600.0,
            velocity: Some(12.0),
            acceleration: Some(0.0),
        };
        let car = |light| DetectedCar {
            track: 1,
            lane: Arm::A2.in_lane(),
            distance_m: 500.0,
            speed: 12.0,
            zone: Zone::Approaching,
            light,
            indicator: None,
        };
        let step = |light| {
            let mut c = Controller::<4>::new(1, r, Params::default()).unwrap();
            let others = [car(light)];
            let f = SensorFrame {
                own,
                front: None,
                others: &others,
            };
            c.step(1, &f, &[]);
            c
        };
        let (a, b) = (step(Light::Off), step(Light::Decided));
        assert_eq!(a.phase(), Phase::Approach);
        assert_eq!(b.phase(), Phase::Approach);
        assert_ne!(a.digest(), b.digest());
        assert_eq!(a.digest(), step(Light::Off).digest());
    }

    /// The digest's encoding buffer holds every `Params`, the widest varints included, and
    /// not one byte more.
    #[test]
    fn params_fit_the_digest_buffer() {
        let mut p = Params::default();
        p.paper.max_failures = u16::MAX;
        p.tuning.exit_margin_slots = u16::MAX;
        p.tuning.tj_max_slots = u32::MAX;
        let mut buf = [0u8; PARAMS_ENCODED_MAX];
        assert!(postcard::to_slice(&p, &mut buf).is_ok());
        let mut one_less = [0u8; PARAMS_ENCODED_MAX - 1];
        assert!(postcard::to_slice(&p, &mut one_less).is_err());
    }

    #[test]
    fn bad_params_and_capacity_are_rejected() {
        let r = Route::with_turn(Arm::A1, Turn::Left);
        let mut p = Params::default();
        p.paper.epsilon = f32::NAN;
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
