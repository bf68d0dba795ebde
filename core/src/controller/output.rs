//! What one slot of a [`super::Controller`] returns: the frame to broadcast, the acceleration
//! command, who decides, the phase and light, and the events of the slot.

use super::clock_fault::ClockFault;
use super::late::late_accel;
pub use super::mode::{FallbackReason, Mode};
use super::state::Phase;
use crate::alg::enter::RxOutcome;
use crate::alg::estimator::EstimatorError;
use crate::junction::model::{LaneId, LaneSet};
use crate::perceive::sensor::Light;
use crate::wire::auth::AuthError;
use crate::wire::message::{MessageError, Signature, ValidFrame, MAX_FRAME};
use serde::{Deserialize, Serialize};

/// Largest number of events one [`SlotOutput`] holds; more are counted in `events_dropped`.
pub const MAX_EVENTS: usize = 8;

/// Something that happened in a slot, for traces, time diagrams and logs.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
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
    /// The own frame could not be built or validated (it is not sent).
    Encode(MessageError),
    /// A received frame carried the car's own UID.
    OwnEcho,
    /// A received frame was sent in another slot than the last one (delayed, stale or
    /// replayed): dropped unread (`docs/PROTOCOL.md` §13).
    Stale {
        /// The slot the frame says it was sent in.
        sent: u32,
    },
    /// A received message was not used.
    Ignored(RxOutcome),
    /// A received message that would have changed this car's state failed authentication
    /// ([`crate::rules::Rules::signed_frames`], [`crate::wire::auth`]): dropped unread.
    Unauthentic {
        /// The UID the frame claims.
        sender: u32,
        /// Why.
        error: AuthError,
    },
    /// This car's own message could not be signed: the frame is not sent.
    SignFailed(AuthError),
    /// An estimator input was rejected.
    Estimator(EstimatorError),
    /// A detected car had non-finite fields or a lane the junction does not have (treated as
    /// blocking).
    BadDetection,
    /// More competitors than the capacity: the car stays in SD (`docs/DESIGN.md` §3.2).
    TooManyPeers,
    /// Slots were skipped by the driver (counted as failures in a round).
    SlotGap(u32),
    /// The slot index repeated, stepped back or jumped: the car re-synchronised to it
    /// ([`super::clock`]).
    Clock(ClockFault),
    /// No position estimate yet: the car brakes.
    NoEstimate,
    /// A V2V frame came from a lane (its id) on which the sensors show no car: the lane blocks
    /// commits for a while ([`crate::perceive::crosscheck`]).
    Unseen(LaneId),
    /// The sensors repeated a view of moving cars bit for bit: a commit is blocked
    /// ([`crate::perceive::crosscheck`]).
    SensorStuck,
    /// More detections than the merged list holds ([`crate::perceive::track_memory::MERGED_MAX`]): this
    /// many of the farthest on their arms were left out.
    DetectionsLeftOut(u16),
    /// A frame whose `MSGENTER` names another junction than this car's (its
    /// [`crate::junction::model::JunctionDigest`] differs): the two cars hold different maps,
    /// so the frame is ignored, as if lost, and no round agrees with its sender.
    OtherJunction {
        /// The frame's sender.
        sender: u32,
    },
}

/// What one [`super::Controller::step`] returns: the frame to send, and what the step decided.
#[derive(Clone, Debug, PartialEq)]
pub struct SlotOutput {
    /// The frame to broadcast in this slot, if any; validated ([`ValidFrame`]), so
    /// [`SlotOutput::tx_bytes`] (the radio's edge) encodes it without checking it again.
    pub tx: Option<ValidFrame>,
    /// Its signature, with signed frames ([`crate::rules::Rules::signed_frames`]): sent after it.
    pub seal: Option<Signature>,
    /// What the step decided.
    pub decision: StepDecision,
}

/// What a step decided, apart from the frame it sends: the commands, who decides, the phase,
/// the light and the step's events. The ECU link carries it as it is
/// ([`crate::ecu::link::SlotReport`]), so a field added here reaches the bench.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct StepDecision {
    /// The acceleration command, m/s², within `[−brake_max, accel_max]`.
    pub accel: f32,
    /// The command the actuator holds if the next slot's command is late (the ECU's tick missed
    /// its slot; [`SlotOutput::late_accel`]): `accel` if the car has committed (stopping inside
    /// the intersection helps nobody) or can still stop before the line after
    /// [`super::late::LATE_HOLD_SLOTS`] more slots at `accel`; full braking otherwise, because
    /// the decision point assumes the car can brake from the next slot.
    pub hold_accel: f32,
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

impl StepDecision {
    /// A decision to apply `accel` (and hold it), with no events.
    pub fn new(accel: f32, mode: Mode, phase: Phase, light: Light) -> StepDecision {
        StepDecision {
            accel,
            hold_accel: accel,
            mode,
            phase,
            light,
            events: heapless::Vec::new(),
            events_dropped: 0,
        }
    }
}

impl SlotOutput {
    /// The output of a slot in which the controller did not run (its tick was late): the
    /// actuator applies `hold` ([`StepDecision::hold_accel`] of the last step), nothing is sent.
    pub fn held(hold: f32, mode: Mode, phase: Phase) -> SlotOutput {
        SlotOutput::new(hold, mode, phase)
    }

    /// The actuator's command in the `late`-th slot in a row (from 1) without a new step after
    /// this output: [`StepDecision::hold_accel`] for up to [`super::late::LATE_HOLD_SLOTS`] slots
    /// or once committed, then `-brake_max`.
    pub fn late_accel(&self, late: u32, brake_max: f32) -> f32 {
        late_accel(
            self.decision.hold_accel,
            self.decision.phase,
            late,
            brake_max,
        )
    }

    /// An output that repeats `accel` with nothing sent and no events.
    pub(super) fn new(accel: f32, mode: Mode, phase: Phase) -> SlotOutput {
        SlotOutput::silent(StepDecision::new(accel, mode, phase, phase.light()))
    }

    /// An output that sends nothing.
    pub fn silent(decision: StepDecision) -> SlotOutput {
        SlotOutput {
            tx: None,
            seal: None,
            decision,
        }
    }

    /// Records `e`; counts it in `events_dropped` if the output is full.
    pub(super) fn push(&mut self, e: Event) {
        let d = &mut self.decision;
        if d.events.push(e).is_err() {
            d.events_dropped = d.events_dropped.saturating_add(1);
        }
    }

    /// The bytes of [`SlotOutput::tx`] and its [`SlotOutput::seal`] for the radio. A frame in
    /// `tx` is a [`ValidFrame`] and fits [`MAX_FRAME`] (a compile-time bound), so this is `None`
    /// only when nothing is sent.
    pub fn tx_bytes(&self) -> Option<heapless::Vec<u8, MAX_FRAME>> {
        self.tx?.encode_sealed(self.seal.as_ref())
    }
}
