//! The controller's phase machine: [`State`] holds each phase's data, so a combination the
//! algorithm cannot be in (a round while crossing, an EXIT wait while proceeding, a proceed
//! deadline without an agreement) cannot be written. [`Phase`] is its public, data-free name.
//!
//! ```text
//!                 switch (Alg. 1)              MAINCTRL (Sec. III-C)
//!   Approach ───────────────────▶ Negotiating ─────────────┬──▶ Proceed ──commit──▶ Crossing ──▶ Done
//!      ▲  │                       (Enter ⇄ Ack)            │        │                  ▲
//!      │  └──────────── SD commit (Alg. 1, COND1) ─────────┼────────┼──────────────────┤
//!      │                                                   └──▶ Yield                 │
//!      └────────────── Released (Alg. 2b) ◀────────────────────────┘                  │
//!   f > F, same lane, EXIT/proceed timeout ──▶ SdOnly ──SD commit───────────────────────┘
//!   (any phase before Crossing: the estimate past the line ──▶ Crossing, `Overshoot`)
//! ```
//!
//! Every assignment of the state happens in `Controller::apply`, from a
//! [`Transition`] that a stage of the slot returns.

use super::mode::{FallbackReason, Mode};
use crate::alg::enter::{EnterRound, RoundState};
use crate::alg::exit::ExitWait;
use crate::alg::mainctrl::MAX_ROUND;
use crate::alg::sd::Cond3Latch;
use crate::junction::model::{LaneSet, MovementId};
use crate::perceive::sensor::Light;
use crate::perceive::tracks::TrackMap;
use serde::{Deserialize, Serialize};

/// Where the car is in the algorithm (the data-free name of [`State`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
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

    /// The light this phase shows under `p`: with mixed traffic a connected car that does not
    /// compete shows [`Light::Sd`] instead of [`Light::Off`] ([`crate::alg::mixed`]), and with
    /// [`crate::rules::Rules::sd_only_light`] one that fell back shows [`Light::SdOnly`].
    pub fn light_for(self, p: &crate::Params) -> Light {
        match self.light() {
            Light::Off if self == Phase::SdOnly && p.rules.sd_only_light => Light::SdOnly,
            Light::Off if p.rules.mixed_traffic => Light::Sd,
            l => l,
        }
    }
}

/// What a car with MAINCTRL priority needs until it commits (Sec. III-C and our guards,
/// `docs/PROTOCOL.md` §3).
#[derive(Clone, Debug, PartialEq)]
pub struct Priority {
    /// Sensor tracks of the round's members, recorded at MAINCTRL.
    pub tracks: TrackMap,
    /// Lanes whose crossing MAINCTRL already orders ([`crate::alg::guard::v2v_clear`]).
    pub trusted: LaneSet,
    /// Movements of the conflicting proceeding members ahead in the crossing order, which must
    /// clear first ([`crate::alg::guard::member_cleared`]); `None` is a member whose route did not
    /// decode, which never clears.
    pub ahead: heapless::Vec<Option<MovementId>, MAX_ROUND>,
    /// Last slot in which the car may still commit; later it falls back to SD.
    pub deadline: u32,
}

/// What a car without priority needs while it waits (Alg. 2b, eq. (5)).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Waiting {
    /// The bounded wait for the proceeding cars to exit.
    pub wait: ExitWait,
    /// `a_NOPR`, eq. (5): the slow-down that gives up `D` before the collision area.
    pub a_nopr: f32,
}

/// The controller's phase with its data.
#[derive(Clone, Debug, PartialEq)]
pub enum State<const N: usize> {
    /// Alg. 1 under SD; may switch to V2V. The COND3 latch is read only here: a car re-enters
    /// `Approach` only through `Release`, with the latch released for good.
    Approach(Cond3Latch),
    /// Alg. 2a: a running ENTER round (its own ENTER/ACK state inside).
    Negotiating(EnterRound<N>),
    /// MAINCTRL gave priority.
    Proceed(Priority),
    /// MAINCTRL gave no priority.
    Yield(Waiting),
    /// SD for the rest of this intersection.
    SdOnly,
    /// Committed (by this mode) or inside.
    Crossing(Mode),
    /// Left the intersection (committed by this mode).
    Done(Mode),
}

impl<const N: usize> State<N> {
    /// The data-free name.
    pub fn phase(&self) -> Phase {
        match self {
            State::Approach(_) => Phase::Approach,
            State::Negotiating(r) => match r.state() {
                RoundState::Enter => Phase::Enter,
                RoundState::Ack => Phase::Ack,
            },
            State::Proceed(_) => Phase::Proceed,
            State::Yield(_) => Phase::Yield,
            State::SdOnly => Phase::SdOnly,
            State::Crossing(_) => Phase::Crossing,
            State::Done(_) => Phase::Done,
        }
    }

    /// Who decides now.
    pub fn mode(&self) -> Mode {
        match self {
            State::Crossing(m) | State::Done(m) => *m,
            State::Negotiating(_) | State::Proceed(_) | State::Yield(_) => Mode::V2v,
            State::Approach(_) | State::SdOnly => Mode::Sd,
        }
    }

    /// True once committed or through.
    pub fn is_committed(&self) -> bool {
        matches!(self, State::Crossing(_) | State::Done(_))
    }
}

/// A change of [`State`], returned by a stage of the slot and applied by
/// `Controller::apply`.
#[derive(Clone, Debug, PartialEq)]
pub enum Transition<const N: usize> {
    /// Alg. 1 → Alg. 2a: a round starts in `slot` with the own `MSGENTER` and the competitor
    /// lanes (the round is built in place, in the state).
    StartRound {
        /// The own `MSGENTER`, fixed for the round.
        own: crate::wire::message::MsgEnter,
        /// Competitor lanes.
        peers: LaneSet,
        /// The round's first slot.
        slot: u32,
    },
    /// MAINCTRL: priority.
    Proceed(Priority),
    /// MAINCTRL: no priority.
    Yield(Waiting),
    /// Back to SD for this intersection.
    FallBack(FallbackReason),
    /// Alg. 2b: the proceeding cars are gone; re-compete.
    Release,
    /// Permission at the decision point, by this mode.
    Commit(Mode),
    /// Past the line without a permission.
    Overshoot,
    /// Out of the intersection.
    Exit,
}
