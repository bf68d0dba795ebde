//! Alg. 2a of the paper (Sec. IV-B): the V2V ENTER algorithm of one car for one round.
//!
//! Our reading, which reproduces every worked case of Sec. IV-C (`docs/DESIGN.md` §2):
//!
//! * **ENTER state** — send `MSGENTER`, plus `MSGACK` once all competitors' `MSGENTER`s are held.
//! * **ACK state** — send `MSGACK` only.
//! * At the end of each slot (with what that slot delivered):
//!   1. if the car's frame carried `MSGACK` and an `MSGACK` certifying the same held set came
//!      from every competitor, the round completes: MAINCTRL starts in the next slot;
//!   2. else in ACK state: a failure (`f += 1`), back to ENTER state (its next frame carries
//!      `MSGENTER` and `MSGACK`);
//!   3. else in ENTER state: if all `MSGENTER`s are held, move to ACK state; otherwise a failure;
//!   4. `f > F` falls back to SD.
//!
//! In the round's first slot the car only sends (`t = 0, f = 0`, "attempt to send MSGENTER").
//! `t_EN` counts slots from that first slot to the slot MAINCTRL is initiated, both included.
//!
//! Competitors are identified by lane (one competing car per arm, `docs/DESIGN.md` §3.2). A round may
//! grow: an `MSGENTER` from a lane the sensors show a competitor on is added. The held set (its
//! lanes and the [`HeldDigest`] of its contents) is carried in `MSGACK`, so cars that complete
//! always hold the same set, byte for byte (`docs/PROTOCOL.md` §2.1, §13).

use crate::junction::model::{InLane, LaneSet};
use crate::wire::message::{Frame, HeldDigest, MsgAck, MsgEnter};
use core::fmt;

/// The two states of Alg. 2a.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum RoundState {
    /// Sending `MSGENTER` (and `MSGACK` once all `MSGENTER`s are held).
    Enter,
    /// Sending `MSGACK` only.
    Ack,
}

/// One competitor in a round.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Peer {
    /// Its incoming lane.
    pub lane: InLane,
    /// Its `MSGENTER`, once received.
    pub enter: Option<MsgEnter>,
    /// Its `MSGACK` of the slot being read certified exactly what this car's own `MSGACK` of
    /// that slot certified.
    pub acked: bool,
}

/// What became of one received message.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum RxOutcome {
    /// A new `MSGENTER` was stored.
    Stored,
    /// A new competitor lane was added with its `MSGENTER`.
    Extended,
    /// The same `MSGENTER` again (replay or duplicate): nothing changes.
    Duplicate,
    /// An `MSGENTER` that contradicts the one held for that lane (other UID or content): with
    /// [`crate::rules::Rules::content_acks`] evidence of a fault (the car falls back to SD), otherwise
    /// ignored.
    Conflicting,
    /// From a lane that is not competing in this round: ignored.
    NotCompeting,
    /// From the car's own lane: ignored.
    OwnLane,
    /// The round is at capacity; the lane could not be added.
    Full,
    /// An `MSGACK` certifying this car's own held set was recorded for this slot.
    Acked,
    /// An `MSGACK` certifying another set (other lanes or other contents): it does not count.
    OtherSet,
    /// An `MSGACK` from a UID whose `MSGENTER` is not held: ignored.
    UnknownAck,
}

/// The end-of-slot result of [`EnterRound::end_slot`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum Progress {
    /// Still running; `failure` is true if this slot counted a failure.
    Pending {
        /// This slot incremented `f`.
        failure: bool,
    },
    /// All `MSGACK`s arrived: initiate MAINCTRL now; `t_en` slots since the first `MSGENTER`.
    Complete {
        /// `t_EN`, both ends included.
        t_en: u32,
    },
    /// `f > F`: fall back to SD.
    Fallback,
}

/// Why a round could not be set up.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum RoundError {
    /// More competitors than the capacity `N` (`docs/DESIGN.md` §3.2: stay in SD).
    TooManyPeers,
}

impl fmt::Display for RoundError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            RoundError::TooManyPeers => {
                write!(f, "more competitors than the controller's capacity")
            }
        }
    }
}

impl core::error::Error for RoundError {}

/// One round of Alg. 2a for one car with room for `N` competitors.
#[derive(Clone, Debug, PartialEq)]
pub struct EnterRound<const N: usize> {
    own: MsgEnter,
    own_lane: InLane,
    peers: heapless::Vec<Peer, N>,
    state: RoundState,
    failures: u16,
    sent_ack: Option<MsgAck>,
    start_slot: u32,
    /// The digest of the held set when `fresh`; recomputed only when an `MSGACK` is sent after
    /// the set changed (one SHA-256 per change, not one per stored `MSGENTER`).
    digest: HeldDigest,
    fresh: bool,
}

impl<const N: usize> EnterRound<N> {
    /// Starts a round in `slot` with the car's own (fixed) `MSGENTER`, its incoming lane and the
    /// competitor lanes.
    #[inline(always)] // built in its place in the state, not returned through the stack (an MCU's RAM)
    pub fn new(
        own: MsgEnter,
        own_lane: InLane,
        competitors: LaneSet,
        slot: u32,
    ) -> Result<Self, RoundError> {
        let mut r = EnterRound {
            own,
            own_lane,
            peers: heapless::Vec::new(),
            state: RoundState::Enter,
            failures: 0,
            sent_ack: None,
            start_slot: slot,
            digest: HeldDigest::default(),
            fresh: false,
        };
        for lane in competitors.without(own_lane).iter() {
            r.peers
                .push(Peer {
                    lane,
                    enter: None,
                    acked: false,
                })
                .map_err(|_| RoundError::TooManyPeers)?;
        }
        Ok(r)
    }

    /// The car's own `MSGENTER`.
    pub fn own(&self) -> &MsgEnter {
        &self.own
    }

    /// The competitors.
    pub fn peers(&self) -> &[Peer] {
        &self.peers
    }

    /// The current state.
    pub fn state(&self) -> RoundState {
        self.state
    }

    /// The failure counter `f`.
    pub fn failures(&self) -> u16 {
        self.failures
    }

    /// The `MSGACK` of the last frame sent, if it carried one.
    pub fn sent_ack(&self) -> Option<&MsgAck> {
        self.sent_ack.as_ref()
    }

    /// The digest of the held `MSGENTER`s ([`HeldDigest`]).
    pub fn held_digest(&self) -> HeldDigest {
        if self.fresh {
            self.digest
        } else {
            let own = core::iter::once(&self.own);
            HeldDigest::of(own.chain(self.peers.iter().filter_map(|p| p.enter.as_ref())))
        }
    }

    /// The `MSGACK` certifying what this car holds now.
    pub fn own_ack(&self) -> MsgAck {
        MsgAck::new(self.own.uid, self.held(), self.held_digest())
    }

    /// The slot of the round's first `MSGENTER`.
    pub fn start_slot(&self) -> u32 {
        self.start_slot
    }

    /// Lanes whose `MSGENTER`s are held, the own included.
    pub fn held(&self) -> LaneSet {
        self.peers
            .iter()
            .filter(|p| p.enter.is_some())
            .fold(LaneSet::single(self.own_lane), |s, p| s.with(p.lane))
    }

    /// Lanes of the round, the own included.
    pub fn lanes(&self) -> LaneSet {
        self.peers
            .iter()
            .fold(LaneSet::single(self.own_lane), |s, p| s.with(p.lane))
    }

    /// True if every competitor's `MSGENTER` is held.
    pub fn holds_all(&self) -> bool {
        self.peers.iter().all(|p| p.enter.is_some())
    }

    /// Every held `MSGENTER`, the own first.
    pub fn members(&self) -> impl Iterator<Item = MsgEnter> + '_ {
        core::iter::once(self.own).chain(self.peers.iter().filter_map(|p| p.enter))
    }

    /// Feeds the round's state into `h` ([`crate::wire::digest`]): the own `MSGENTER`, every
    /// competitor's lane and held `MSGENTER`, the ENTER/ACK state, `f`, the last sent held set
    /// and the first slot. Last slot's `MSGACK`s are left out: [`EnterRound::begin_slot`] clears
    /// them before anything reads them.
    pub fn write_digest<H: core::hash::Hasher>(&self, h: &mut H) {
        self.own.write_digest(h);
        h.write_usize(self.peers.len());
        for p in &self.peers {
            h.write_u8(p.lane.index());
            match &p.enter {
                None => h.write_u8(0),
                Some(e) => {
                    h.write_u8(1);
                    e.write_digest(h);
                }
            }
        }
        h.write_u8(match self.state {
            RoundState::Enter => 0,
            RoundState::Ack => 1,
        });
        h.write_u16(self.failures);
        match &self.sent_ack {
            None => h.write_u8(0x80),
            Some(a) => {
                h.write_u16(a.held.bits());
                h.write(&a.digest.0);
            }
        }
        h.write_u32(self.start_slot);
    }

    /// Clears last slot's `MSGACK`s; call before feeding a slot's frames.
    pub fn begin_slot(&mut self) {
        for p in self.peers.iter_mut() {
            p.acked = false;
        }
    }

    /// Feeds one received `MSGENTER` from incoming lane `lane` (its `CLANE`, resolved by the
    /// receiver's junction). `may_extend` says whether its lane, if not yet in the round, shows
    /// a competitor on the sensors.
    pub fn on_enter(&mut self, e: &MsgEnter, lane: InLane, may_extend: bool) -> RxOutcome {
        if lane == self.own_lane {
            return RxOutcome::OwnLane;
        }
        if let Some(p) = self.peers.iter_mut().find(|p| p.lane == lane) {
            let outcome = match &p.enter {
                None => {
                    p.enter = Some(*e);
                    RxOutcome::Stored
                }
                Some(held) if held == e => RxOutcome::Duplicate,
                Some(_) => RxOutcome::Conflicting,
            };
            if outcome == RxOutcome::Stored {
                self.fresh = false;
            }
            return outcome;
        }
        if !may_extend {
            return RxOutcome::NotCompeting;
        }
        match self.peers.push(Peer {
            lane,
            enter: Some(*e),
            acked: false,
        }) {
            Ok(()) => {
                self.fresh = false;
                RxOutcome::Extended
            }
            Err(_) => RxOutcome::Full,
        }
    }

    /// Feeds one received `MSGACK`: it counts for this slot if it certifies what this car's own
    /// last `MSGACK` certified ([`MsgAck::certifies_same`]; `contents` is
    /// [`crate::rules::Rules::content_acks`]).
    pub fn on_ack(&mut self, a: &MsgAck, contents: bool) -> RxOutcome {
        let same = self.certifies_own(a, contents);
        match self
            .peers
            .iter_mut()
            .find(|p| p.enter.map(|e| e.uid) == Some(a.uid))
        {
            Some(p) if same => {
                p.acked = true;
                RxOutcome::Acked
            }
            Some(_) => RxOutcome::OtherSet,
            None => RxOutcome::UnknownAck,
        }
    }

    /// True if `e` is exactly the `MSGENTER` held for its lane (a held one is kept under its
    /// own lane): feeding it again changes nothing ([`RxOutcome::Duplicate`]), so it needs no
    /// signature check ([`crate::wire::auth`]).
    pub fn holds(&self, e: &MsgEnter) -> bool {
        self.peers.iter().any(|p| p.enter.as_ref() == Some(e))
    }

    /// True if `a` would count for this slot ([`RxOutcome::Acked`] by a peer not yet counted):
    /// the only `MSGACK`s whose signature matters ([`crate::wire::auth`]).
    pub fn ack_matters(&self, a: &MsgAck, contents: bool) -> bool {
        self.certifies_own(a, contents)
            && self
                .peers
                .iter()
                .any(|p| !p.acked && p.enter.map(|e| e.uid) == Some(a.uid))
    }

    /// True if `a` certifies what this car's own last `MSGACK` certified
    /// ([`MsgAck::certifies_same`]).
    fn certifies_own(&self, a: &MsgAck, contents: bool) -> bool {
        self.sent_ack
            .as_ref()
            .is_some_and(|s| s.certifies_same(a, contents))
    }

    /// Feeds a whole frame (`MSGENTER` first, so an `MSGACK` in the same frame can count);
    /// `lane` is its `MSGENTER`'s incoming lane.
    pub fn on_frame(
        &mut self,
        f: &Frame,
        lane: Option<InLane>,
        may_extend: bool,
        contents: bool,
    ) -> (Option<RxOutcome>, Option<RxOutcome>) {
        let e = (f.enter.as_ref().zip(lane)).map(|(e, l)| self.on_enter(e, l, may_extend));
        let a = f.ack.as_ref().map(|a| self.on_ack(a, contents));
        (e, a)
    }

    /// Counts `slots` slots in which nothing could be received (the driver skipped them).
    pub fn miss_slots(&mut self, slots: u32) {
        let add = u16::try_from(slots).unwrap_or(u16::MAX);
        self.failures = self.failures.saturating_add(add);
        if slots > 0 {
            self.state = RoundState::Enter;
            self.sent_ack = None;
        }
    }

    /// Ends slot `slot` (whose frames were fed) and applies Alg. 2a's transition, with `F = max_failures`.
    pub fn end_slot(&mut self, slot: u32, max_failures: u16) -> Progress {
        let complete = self.sent_ack.is_some() && self.peers.iter().all(|p| p.acked);
        if complete {
            return Progress::Complete {
                t_en: slot.saturating_sub(self.start_slot).saturating_add(1),
            };
        }
        let failure = match self.state {
            RoundState::Ack => {
                self.state = RoundState::Enter;
                true
            }
            RoundState::Enter => {
                if self.holds_all() {
                    self.state = RoundState::Ack;
                    false
                } else {
                    true
                }
            }
        };
        if failure {
            self.failures = self.failures.saturating_add(1);
        }
        if self.failures > max_failures {
            Progress::Fallback
        } else {
            Progress::Pending { failure }
        }
    }

    /// The messages to send this slot; records whether the frame carries an `MSGACK`.
    pub fn transmit(&mut self) -> (Option<MsgEnter>, Option<MsgAck>) {
        let ack = if self.state == RoundState::Ack || self.holds_all() {
            if !self.fresh {
                self.digest = self.held_digest();
                self.fresh = true;
            }
            Some(self.own_ack())
        } else {
            None
        };
        self.sent_ack = ack;
        let enter = if self.state == RoundState::Enter {
            Some(self.own)
        } else {
            None
        };
        (enter, ack)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::junction::cross::{self, lanes_of};
    use crate::junction::geometry::Arm;
    use crate::junction::geometry::{Route, Turn};

    /// The incoming lane of a cross `MSGENTER`.
    fn lane(e: &MsgEnter) -> InLane {
        cross::incoming_arm(e.from).unwrap().in_lane()
    }

    fn enter(uid: u32, arm: Arm) -> MsgEnter {
        MsgEnter::new(
            uid,
            crate::junction::cross::ids(Route::with_turn(arm, Turn::Straight)),
            crate::junction::cross::default_digest(),
            uid as f32,
        )
        .unwrap()
    }

    #[test]
    fn two_cars_no_failures_complete_in_three_slots() {
        let e1 = enter(1, Arm::A1);
        let e2 = enter(2, Arm::A2);
        let mut r1: EnterRound<3> =
            EnterRound::new(e1, lane(&e1), lanes_of(&[Arm::A2]), 1).unwrap();
        // slot 1: r1 sends E only
        assert_eq!(r1.transmit(), (Some(e1), None));
        r1.begin_slot();
        assert_eq!(r1.on_enter(&e2, lane(&e2), false), RxOutcome::Stored);
        // slot 2: to ACK state, sends A only
        assert_eq!(r1.end_slot(2, 10), Progress::Pending { failure: false });
        let (e, a) = r1.transmit();
        assert!(e.is_none());
        assert_eq!(a.unwrap().held, lanes_of(&[Arm::A1, Arm::A2]));
        r1.begin_slot();
        let lanes = lanes_of(&[Arm::A1, Arm::A2]);
        // the same lanes with other contents do not count when contents are certified
        let other = MsgAck::new(2, lanes, HeldDigest([1; 16]));
        assert_eq!(r1.on_ack(&other, true), RxOutcome::OtherSet);
        assert_eq!(r1.on_ack(&other, false), RxOutcome::Acked);
        r1.begin_slot();
        let same = MsgAck::new(2, lanes, HeldDigest::of([e1, e2].iter()));
        assert_eq!(r1.on_ack(&same, true), RxOutcome::Acked);
        assert_eq!(r1.end_slot(3, 10), Progress::Complete { t_en: 3 });
    }

    #[test]
    fn ack_with_another_held_set_does_not_count() {
        let e1 = enter(1, Arm::A1);
        let mut r: EnterRound<3> = EnterRound::new(e1, lane(&e1), lanes_of(&[Arm::A2]), 1).unwrap();
        r.transmit();
        r.begin_slot();
        r.on_enter(&enter(2, Arm::A2), lane(&enter(2, Arm::A2)), false);
        r.end_slot(2, 10);
        r.transmit();
        r.begin_slot();
        // peer 2 claims to hold lanes 1,2,3
        let lanes = lanes_of(&[Arm::A1, Arm::A2, Arm::A3]);
        let digest = r.held_digest();
        assert_eq!(
            r.on_ack(&MsgAck::new(2, lanes, digest), false),
            RxOutcome::OtherSet
        );
        assert_eq!(r.end_slot(3, 10), Progress::Pending { failure: true });
        assert_eq!(r.state(), RoundState::Enter);
    }

    #[test]
    fn rejects_own_lane_conflicts_and_strangers() {
        let mut r: EnterRound<1> = EnterRound::new(
            enter(1, Arm::A1),
            lane(&enter(1, Arm::A1)),
            lanes_of(&[Arm::A2]),
            1,
        )
        .unwrap();
        assert_eq!(
            r.on_enter(&enter(9, Arm::A1), lane(&enter(9, Arm::A1)), true),
            RxOutcome::OwnLane
        );
        let before = r.held_digest();
        assert_eq!(
            r.on_enter(&enter(2, Arm::A2), lane(&enter(2, Arm::A2)), false),
            RxOutcome::Stored
        );
        let stored = r.held_digest();
        assert_ne!(before, stored);
        assert_eq!(
            r.on_enter(&enter(2, Arm::A2), lane(&enter(2, Arm::A2)), false),
            RxOutcome::Duplicate
        );
        assert_eq!(
            r.on_enter(&enter(3, Arm::A2), lane(&enter(3, Arm::A2)), false),
            RxOutcome::Conflicting
        );
        // the first MSGENTER stays: the digest does not follow the conflicting one
        assert_eq!(r.held_digest(), stored);
        assert_eq!(
            r.on_enter(&enter(4, Arm::A3), lane(&enter(4, Arm::A3)), false),
            RxOutcome::NotCompeting
        );
        assert_eq!(
            r.on_enter(&enter(4, Arm::A3), lane(&enter(4, Arm::A3)), true),
            RxOutcome::Full
        );
        assert_eq!(
            r.on_ack(
                &MsgAck::new(77, LaneSet::EMPTY, HeldDigest::default()),
                true
            ),
            RxOutcome::UnknownAck
        );
        let too_many = lanes_of(&[Arm::A2, Arm::A3]);
        assert_eq!(
            EnterRound::<1>::new(enter(1, Arm::A1), lane(&enter(1, Arm::A1)), too_many, 1),
            Err(RoundError::TooManyPeers)
        );
    }

    /// The cached digest is never certified stale: an `MSGENTER` stored after the last
    /// `MSGACK` was sent changes what the next `MSGACK` (and `own_ack`) certifies.
    #[test]
    fn own_ack_follows_the_held_set_between_transmits() {
        let e1 = enter(1, Arm::A1);
        let lanes = lanes_of(&[Arm::A2, Arm::A3]);
        let mut r: EnterRound<3> = EnterRound::new(e1, lane(&e1), lanes, 1).unwrap();
        r.on_enter(&enter(2, Arm::A2), lane(&enter(2, Arm::A2)), false);
        let (_, sent) = r.transmit();
        assert_eq!(sent, None, "not all MSGENTERs held yet");
        r.on_enter(&enter(3, Arm::A3), lane(&enter(3, Arm::A3)), false);
        let (_, sent) = r.transmit();
        let sent = sent.unwrap();
        r.on_enter(&enter(4, Arm::A4), lane(&enter(4, Arm::A4)), true);
        let now = r.own_ack();
        assert_ne!(now.digest, sent.digest);
        let all = [e1, enter(2, Arm::A2), enter(3, Arm::A3), enter(4, Arm::A4)];
        assert_eq!(now.digest, HeldDigest::of(all.iter()));
        assert_eq!(now.held, r.held());
    }

    #[test]
    fn silence_falls_back_after_f_plus_one_failures() {
        let mut r: EnterRound<2> = EnterRound::new(
            enter(1, Arm::A1),
            lane(&enter(1, Arm::A1)),
            lanes_of(&[Arm::A3]),
            1,
        )
        .unwrap();
        r.transmit();
        for s in 2..=4 {
            r.begin_slot();
            assert_eq!(r.end_slot(s, 3), Progress::Pending { failure: true });
            r.transmit();
        }
        r.begin_slot();
        assert_eq!(r.end_slot(5, 3), Progress::Fallback);
        assert_eq!(r.failures(), 4);
    }
}
