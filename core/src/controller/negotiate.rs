//! The V2V stages of a slot: receive (feed last slot's frames to the round), the end of the
//! round's slot (Alg. 2a's transition, MAINCTRL of Sec. III-C), the EXIT wait (Alg. 2b) and the
//! switch from SD to V2V (Alg. 1).

use super::authenticate::{self, matters};
use super::output::{Event, FallbackReason, SlotOutput};
use super::state::{Priority, State, Transition, Waiting};
use super::transmit::Linger;
use super::Controller;
use crate::alg::enter::{EnterRound, Progress, RxOutcome};
use crate::alg::estimator;
use crate::alg::exit::{ExitStatus, ExitWait};
use crate::alg::mainctrl::{Agreement, Decision, MAX_ROUND};
use crate::alg::plausibility;

use crate::junction::kinematics;
use crate::junction::model::{InLane, LaneSet, MovementId, ZoneSet};
use crate::perceive::crosscheck::CrossCheck;
use crate::perceive::sensor::{DetectedCar, Light, SensorFrame};
use crate::perceive::tracks::TrackMap;
use crate::wire::auth::Authenticator;
use crate::wire::message::{Frame, MsgEnter};

/// What the radio delivered last slot, and the capability that checks who sent it.
pub(super) struct Inbox<'a, 'b, A: ?Sized> {
    /// The received frames' bytes.
    pub frames: &'a [&'b [u8]],
    /// Verifies signatures ([`crate::wire::auth`]).
    pub auth: &'a mut A,
}

/// True if the front-most approaching car of one of `lanes` shows [`Light::SdOnly`]: that
/// lane's competitor left V2V for good and will send no `MSGENTER` (or ACK) any more, so the
/// round cannot complete ([`crate::rules::Rules::sd_only_light`], `docs/PROTOCOL.md` §15).
fn left_for_good(lanes: LaneSet, others: &[DetectedCar]) -> bool {
    lanes.iter().any(|lane| {
        crate::perceive::sensor::front_approaching(lane, others)
            .is_some_and(|c| c.light == Light::SdOnly)
    })
}

impl<const N: usize> Controller<N> {
    /// Receive: last slot's frames, decoded and fed to the running round (`gap` skipped slots
    /// count as lost). A frame not sent in slot `slot − 1` is stale and dropped unread; with
    /// signed frames, so is one whose signature fails ([`super::authenticate`]). An
    /// `MSGENTER` from the own lane means lanes no longer identify the competitors, and two
    /// different `MSGENTER`s for one lane mean one of them is not genuine: in both cases
    /// agreement cannot be guaranteed, so leave V2V (`docs/PROTOCOL.md`, "one car per lane",
    /// §13).
    pub(super) fn receive<A: Authenticator + ?Sized>(
        &mut self,
        slot: u32,
        gap: u32,
        competitors: LaneSet,
        inbox: Inbox<'_, '_, A>,
        seen: &[DetectedCar],
        out: &mut SlotOutput,
    ) -> Option<Transition<N>> {
        let Inbox { frames: rx, auth } = inbox;
        let uid = self.uid;
        let mut round = match &mut self.state {
            State::Negotiating(r) => {
                r.begin_slot();
                if gap > 0 {
                    r.miss_slots(gap);
                }
                Some(r)
            }
            _ => None,
        };
        let contents = self.params.rules.content_acks;
        let mut fault = None;
        for bytes in rx {
            match Frame::decode_with_seal(bytes) {
                Err(e) => out.push(Event::Decode(e)),
                Ok((f, _)) if f.slot != slot.wrapping_sub(1) => {
                    out.push(Event::Stale { sent: f.slot })
                }
                Ok((f, _)) if f.sender == uid => out.push(Event::OwnEcho),
                Ok((f, _)) if f.enter.is_some_and(|e| e.junction != self.junction) => {
                    out.push(Event::OtherJunction { sender: f.sender })
                }
                Ok((f, seal)) => {
                    let movement = match f.fits(&self.view) {
                        Ok(m) => m,
                        Err(e) => {
                            out.push(Event::Decode(e));
                            continue;
                        }
                    };
                    let own = self.view.own_lane();
                    let p = &self.params;
                    // the MSGENTER's incoming lane
                    let lane = movement.and_then(|m| self.view.from(m));
                    let unseen = lane
                        .filter(|_| p.rules.sensor_checks)
                        .filter(|&l| CrossCheck::would_mark(l, own, seen));
                    if p.rules.signed_frames
                        && matters(&f, round.as_deref(), unseen.is_some(), contents)
                        && authenticate::verify(&f, seal, auth, out).is_err()
                    {
                        continue;
                    }
                    if let (Some(l), Some(e)) = (unseen, f.enter) {
                        self.cross.mark(l);
                        out.push(Event::Unseen(e.from));
                    }
                    if let Some(r) = round.as_deref_mut() {
                        let view = &self.view;
                        let implausible =
                            |e: &MsgEnter| plausibility::is_implausible(view, e, seen, p);
                        let heard = Heard { frame: &f, lane };
                        fault = fault.or(feed(r, heard, competitors, contents, implausible, out));
                    }
                }
            }
        }
        fault.filter(|_| round.is_some()).map(Transition::FallBack)
    }

    /// The end of the round's slot: Alg. 2a's transition with what the slot delivered; on
    /// completion, MAINCTRL.
    pub(super) fn end_round_slot(
        &mut self,
        slot: u32,
        others: &[DetectedCar],
        out: &mut SlotOutput,
    ) -> Option<Transition<N>> {
        let max_failures = self.params.paper.max_failures;
        let State::Negotiating(r) = &mut self.state else {
            return None;
        };
        if r.start_slot() == slot {
            return None;
        }
        let peers = r.lanes().without(self.view.own_lane());
        if self.params.rules.sd_only_light && left_for_good(peers, others) {
            return Some(Transition::FallBack(FallbackReason::PeerLeft));
        }
        match r.end_slot(slot, max_failures) {
            Progress::Pending { failure } => {
                if failure {
                    out.push(Event::Failure { f: r.failures() });
                }
                None
            }
            Progress::Complete { t_en } => {
                // the round ends here: take it out (the transition replaces the state)
                let State::Negotiating(round) = core::mem::replace(&mut self.state, State::SdOnly)
                else {
                    return None;
                };
                Some(self.main_ctrl(slot, t_en, &round, others, out))
            }
            Progress::Fallback => {
                out.push(Event::Failure { f: r.failures() });
                Some(Transition::FallBack(FallbackReason::Failures))
            }
        }
    }

    /// MAINCTRL (Sec. III-C) on the completed `round`: the agreed order, this car's decision,
    /// and the phase it leads to.
    fn main_ctrl(
        &mut self,
        slot: u32,
        t_en: u32,
        round: &EnterRound<N>,
        others: &[DetectedCar],
        out: &mut SlotOutput,
    ) -> Transition<N> {
        let p = self.params;
        let (agreement, moves) = Agreement::with_movements(
            &self.view,
            round.members(),
            p.paper.tau_th_s,
            p.rules.follow_in_order,
        );
        // keep confirming the agreed set for F + 1 slots (docs/PROTOCOL.md, "ACK linger")
        self.linger = if p.rules.ack_linger {
            Linger::Confirming {
                ack: round.own_ack(),
                until: slot.saturating_add(u32::from(p.paper.max_failures) + 1),
            }
        } else {
            Linger::Idle
        };
        let Some(d) = agreement.decision(&self.view, self.uid) else {
            return Transition::FallBack(FallbackReason::Failures);
        };
        out.push(Event::MainCtrl {
            t_en,
            rank: d.rank,
            proceed: d.proceed,
            members: d.members,
        });
        let tracks = TrackMap::from_sensors(d.members, others);
        // the time from rest through the junction's longest path, car length included
        let clear = libm::sqrtf(
            2.0 * (self.view.longest_m() + p.vehicle.car_length_m) / p.vehicle.accel_max,
        );
        let next = if d.proceed {
            let latest = agreement
                .order
                .iter()
                .map(|m| m.tau_mti)
                .fold(0.0f32, f32::max);
            let ahead = self.ahead(&agreement, &moves, &d);
            // following in order, each conflicting car ahead may take its clearing time first
            let clearing = if p.rules.follow_in_order {
                clear * (2 + ahead.len()) as f32
            } else {
                2.0 * clear
            };
            Transition::Proceed(Priority {
                tracks,
                trusted: self.trusted_lanes(&agreement, &moves, &d),
                ahead,
                deadline: ExitWait::deadline(
                    slot,
                    latest,
                    clearing,
                    p.paper.slot_s,
                    p.tuning.exit_margin_slots,
                ),
            })
        } else {
            let deadline = ExitWait::deadline(
                slot,
                d.max_proceeding_tau,
                clear,
                p.paper.slot_s,
                p.tuning.exit_margin_slots,
            );
            Transition::Yield(Waiting {
                wait: ExitWait::new(d.proceeding, deadline, tracks),
                a_nopr: self.a_nopr(&agreement, &moves),
            })
        };
        self.history.last_round = Some(super::Concluded {
            t_en,
            agreement,
            decision: d,
        });
        next
    }

    /// eq. (5)/(6): the slow-down that gives up `D` before the collision area with the
    /// proceeding cars of `agreement`, whose movements are `moves`.
    fn a_nopr(&self, agreement: &Agreement, moves: &Moves) -> f32 {
        let p = &self.params;
        let mut col = ZoneSet::EMPTY;
        for (k, mv) in moves.iter().enumerate().take(agreement.order.len()) {
            if agreement.proceed & (1 << k) != 0 {
                if let Some(mv) = *mv {
                    col = col.union(self.view.col(mv));
                }
            }
        }
        let x_col = self.view.path().col_entry(col).unwrap_or(0.0);
        let v = self.kf.velocity().max(0.0);
        let a_pr = self.a_pr(v);
        let x_max = self.worst_position() + v * p.paper.slot_s;
        let tau_col = kinematics::tau_col(x_col, x_max, v, a_pr);
        kinematics::a_nopr(
            a_pr,
            p.paper.slow_down_m,
            tau_col,
            p.vehicle.accel_max,
            p.vehicle.brake_max,
        )
    }

    /// Lanes the V2V guard trusts MAINCTRL for: proceeding members ahead of this car in the
    /// order, and proceeding members whose routes do not conflict with this car's.
    fn trusted_lanes(&self, a: &Agreement, moves: &Moves, d: &Decision) -> LaneSet {
        let mut trusted = LaneSet::EMPTY;
        for ((k, m), mv) in a.order.iter().enumerate().zip(moves) {
            let conflicts = mv.is_none_or(|mv| self.view.conflicts(self.view.own(), mv));
            let lane = mv.and_then(|mv| self.view.from(mv));
            if a.proceed & (1 << k) != 0
                && m.uid != self.uid
                && (k < usize::from(d.rank) || !conflicts)
            {
                if let Some(lane) = lane {
                    trusted = trusted.with(lane);
                }
            }
        }
        trusted
    }

    /// The members ahead in the order that must clear before this car commits: conflicting
    /// proceeding ones, and any whose route does not decode (`None`, never clear).
    fn ahead(
        &self,
        a: &Agreement,
        moves: &Moves,
        d: &Decision,
    ) -> heapless::Vec<Option<MovementId>, MAX_ROUND> {
        let mut ahead = heapless::Vec::new();
        let rank = usize::from(d.rank).min(a.order.len());
        for (k, mv) in moves.iter().enumerate().take(rank) {
            let entry = match *mv {
                None => None,
                Some(r) if a.proceed & (1 << k) != 0 && !self.view.col(r).is_empty() => Some(r),
                Some(_) => continue,
            };
            // at most MAX_ROUND members, so this always fits
            let _ = ahead.push(entry);
        }
        ahead
    }

    /// Alg. 2b: the wait of a car without priority, and the commit deadline of one with it.
    pub(super) fn poll_wait(&self, slot: u32, others: &[DetectedCar]) -> Option<Transition<N>> {
        match &self.state {
            State::Yield(w) => match w.wait.poll(slot, others) {
                ExitStatus::Waiting => None,
                ExitStatus::Released => Some(Transition::Release),
                ExitStatus::TimedOut => Some(Transition::FallBack(FallbackReason::ExitTimeout)),
            },
            State::Proceed(pr) if slot > pr.deadline => {
                Some(Transition::FallBack(FallbackReason::ProceedTimeout))
            }
            _ => None,
        }
    }

    /// Alg. 1, in `Approach`: COND1–COND3 (updating the COND3 latch) and, when none holds and
    /// the send-ENTER condition eq. (2) does, the start of an ENTER round.
    pub(super) fn switch_to_v2v(
        &mut self,
        slot: u32,
        sense: &SensorFrame<'_>,
        competitors: LaneSet,
        out: &mut SlotOutput,
    ) -> Option<Transition<N>> {
        let State::Approach(latch) = &mut self.state else {
            return None;
        };
        let conds = crate::alg::sd::conditions(self.view.own_lane(), sense, &self.params, latch);
        if !conds.switch_to_v2v() {
            return None;
        }
        let p = &self.params;
        let send = estimator::send_enter_fast(
            &self.kf,
            p.paper.range_m,
            p.paper.slot_s,
            p.vehicle.brake_max,
            self.z_eps,
            p.tuning.tj_max_slots,
        );
        if !send {
            return None;
        }
        let ids = self.view.own_ids();
        let own = match MsgEnter::new(self.uid, ids, self.junction, self.own_mti()) {
            Ok(m) => m,
            Err(e) => {
                out.push(Event::Encode(e));
                return None;
            }
        };
        Some(Transition::StartRound {
            own,
            peers: competitors,
            slot,
        })
    }
}

/// The members' movements of an agreement, in its order ([`Agreement::with_movements`]).
type Moves = [Option<MovementId>; MAX_ROUND];

/// A decoded frame that fits the junction, with its `MSGENTER`'s incoming lane.
#[derive(Clone, Copy)]
struct Heard<'a> {
    frame: &'a Frame,
    lane: Option<InLane>,
}

/// Feeds one decoded frame of a peer to the round; returns why the round must be left, if the
/// frame shows that it cannot agree: an `MSGENTER` from the own lane, (with content-bound ACKs)
/// one that conflicts with the `MSGENTER` held for its lane, or one newly held that
/// `implausible` judges so ([`plausibility::is_implausible`]). Only a newly held `MSGENTER` is
/// judged — once per peer and round, not on every repeat — and with signed frames it is one that
/// was verified ([`super::authenticate`]), so an unverified frame stays inert.
fn feed<const N: usize>(
    r: &mut EnterRound<N>,
    heard: Heard<'_>,
    competitors: LaneSet,
    contents: bool,
    implausible: impl Fn(&MsgEnter) -> bool,
    out: &mut SlotOutput,
) -> Option<FallbackReason> {
    let Heard { frame: f, lane } = heard;
    let may_extend = lane.is_some_and(|l| competitors.contains(l));
    let (e, a) = r.on_frame(f, lane, may_extend, contents);
    let mut fault = None;
    for o in [e, a].into_iter().flatten() {
        let newly_held = matches!(o, RxOutcome::Stored | RxOutcome::Extended);
        if newly_held && f.enter.as_ref().is_some_and(&implausible) {
            fault = fault.or(Some(FallbackReason::Implausible));
        }
        match o {
            RxOutcome::Stored | RxOutcome::Acked | RxOutcome::Duplicate | RxOutcome::OtherSet => {}
            RxOutcome::Extended => out.push(Event::RoundExtended { lanes: r.lanes() }),
            other => {
                fault = fault.or(match other {
                    RxOutcome::OwnLane => Some(FallbackReason::SameLane),
                    RxOutcome::Conflicting if contents => Some(FallbackReason::Conflict),
                    _ => None,
                });
                out.push(Event::Ignored(other))
            }
        }
    }
    fault
}
