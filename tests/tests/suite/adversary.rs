//! Forged, replayed, stale and conflicting frames (`docs/SECURITY.md`): the exhaustive checker
//! with an adversary on top of every loss pattern, and the attacks of issue 11 one by one.

use ftic_core::controller::{Event, FallbackReason, Phase};
use ftic_core::junction::model::LaneId;
use ftic_core::{Frame, MsgEnter, Params, Route};
use ftic_host_sim::air::adversary::{forgeries, AttackClass, Heard, Overheard};
use ftic_host_sim::check::{self, CheckCase};
use ftic_tests::{crossing_case, Harness, CROSSING};

/// Unsigned frames: what an attacker achieves without signatures (signed:
/// `tests/tests/suite/signed_frames.rs`).
fn params(content_acks: bool) -> Params {
    Params {
        rules: ftic_core::Rules {
            content_acks,
            ..Params::unsigned().rules
        },
        ..Params::unsigned()
    }
    .with_max_failures(3)
}

#[test]
fn the_checker_finds_no_violation_with_an_adversary() {
    for case in check::adversary_cases(params(true), 6) {
        let r = check::check(&case);
        println!("{r}");
        assert_eq!(r.violation_count, 0, "{r}");
        assert!(r.transitions > 1000, "{r}");
    }
}

/// The checker's adversary is strong enough to break the paper's model: with ACKs that certify
/// only lanes, one conflicting MSGENTER makes two cars complete on different contents.
#[test]
fn without_content_acks_the_checker_finds_broken_agreement() {
    let case = crossing_case(params(false), 3, vec![AttackClass::Conflicting], 1);
    let r = check::check(&case);
    assert!(r.violation_count > 0, "{r}");
    assert!(
        r.violations.iter().any(|v| v.contains("agreement broken")),
        "{r}"
    );
    let r = check::check(&CheckCase {
        params: params(true),
        ..case
    });
    assert_eq!(r.violation_count, 0, "{r}");
}

/// What the adversary of the checker would forge in slot `slot` of `h` against car `r`.
fn forged(h: &Harness, first: &[Option<Vec<u8>>], r: usize, class: AttackClass) -> Vec<Vec<u8>> {
    let heard = Heard {
        slot: h.slot(),
        now: &h.sent,
        before: &[None, None],
        first,
        junction: None,
    };
    forgeries(&heard, r, class)
}

/// Issue 11's first attack: a forged MSGENTER of car 2 (real UID and lane, another τ_MTI)
/// reaches car 1 before the genuine one. Car 1 holds the forgery; the ACKs certify different
/// contents, so nobody completes on it; the genuine one then conflicts and car 1 leaves V2V.
#[test]
fn forged_first_msgenter_never_completes_a_round() {
    let mut h = Harness::with_params(&CROSSING, params(true));
    h.step_clean();
    let first = h.sent.clone();
    for f in forged(&h, &first, 0, AttackClass::Conflicting) {
        let mut h = h.clone();
        let mut outs = h.step_adding(0, std::slice::from_ref(&f));
        let mut events = Vec::new();
        for _ in 0..12 {
            events.extend(outs.iter().map(|o| o.decision.events.clone()));
            outs = h.step_clean();
        }
        let all: Vec<Event> = events.iter().flatten().copied().collect();
        // the genuine MSGENTER arrived in the same slot, after the forged one
        assert!(
            all.contains(&Event::Fallback(FallbackReason::Conflict)),
            "{all:?}"
        );
        let c1 = h.car(0);
        assert_eq!(c1.phase(), Phase::SdOnly);
        // car 2 completes only with what car 1 certified, which it never did: no MAINCTRL at all
        assert!(c1.agreement().is_none());
        assert!(h.car(1).agreement().is_none());
    }
}

/// A forged MSGENTER that arrives *instead of* the genuine one (the genuine is lost): car 1
/// certifies the forgery, car 2 its own; the ACKs never match and both fall back in bounded time.
#[test]
fn forged_msgenter_instead_of_the_genuine_one_falls_back() {
    let mut h = Harness::with_params(&CROSSING, params(true));
    h.step_clean();
    let first = h.sent.clone();
    let forgery = forged(&h, &first, 0, AttackClass::Conflicting)[0].clone();
    h.step_replacing(0, std::slice::from_ref(&forgery));
    for _ in 0..20 {
        h.step_clean();
    }
    assert!(h.car(0).agreement().is_none() && h.car(1).agreement().is_none());
    assert_eq!(h.car(0).phase(), Phase::SdOnly);
    assert_eq!(h.car(1).phase(), Phase::SdOnly);
}

/// Issue 11's second attack: car 2's genuine frame of an earlier slot, replayed. It is stale and
/// dropped unread; the round completes on the genuine contents as if nothing had happened.
#[test]
fn stale_replay_is_dropped_and_the_round_completes() {
    let mut clean = Harness::with_params(&CROSSING, params(true));
    let mut h = clean.clone();
    let mut ear = Overheard::new(2);
    let mut injected = 0;
    let mut stale = 0;
    let mut replays: Vec<Vec<u8>> = Vec::new();
    for _ in 0..5 {
        let outs = h.step_adding(0, &replays);
        clean.step_clean();
        injected += replays.len();
        stale += outs[0]
            .decision
            .events
            .iter()
            .filter(|e| matches!(e, Event::Stale { .. }))
            .count();
        // car 2's frames of earlier slots, for car 1 to read in the next slot
        replays = forgeries(&ear.heard(h.slot(), &h.sent), 0, AttackClass::Replay);
        ear.remember(&h.sent);
    }
    assert!(injected >= 3, "{injected}");
    assert_eq!(stale, injected);
    assert!(h.car(0).agreement().is_some());
    assert_eq!(h.car(0).agreement(), h.car(1).agreement());
    assert_eq!(h.car(0).agreement(), clean.car(0).agreement());
}

/// A Sybil identity: an MSGENTER of a UID that does not exist, on car 2's lane (a second
/// MSGENTER for a held lane: the round falls back) or on an empty lane (no competitor there on
/// the sensors: ignored, and the lane blocks commits).
#[test]
fn sybil_identities_cannot_join_or_split_a_round() {
    let mut h = Harness::with_params(&CROSSING, params(true));
    h.step_clean();
    let first = h.sent.clone();
    h.step_clean();
    let sybils = forged(&h, &first, 0, AttackClass::Sybil);
    assert_eq!(sybils.len(), 2);
    let on_lane_2 =
        |b: &Vec<u8>| Frame::decode(b).unwrap().enter.map(|e| e.from) == Some(LaneId(2));
    for s in &sybils {
        let mut h = h.clone();
        let outs = h.step_adding(0, std::slice::from_ref(s));
        let ev = &outs[0].decision.events;
        if on_lane_2(s) {
            assert!(
                ev.contains(&Event::Fallback(FallbackReason::Conflict)),
                "{ev:?}"
            );
        } else {
            assert!(ev.iter().any(|e| matches!(e, Event::Unseen(_))), "{ev:?}");
            for _ in 0..3 {
                h.step_clean();
            }
            // the genuine round still completes, on the two real cars only
            let a = h.car(0).agreement().expect("completes");
            assert_eq!(a.order.len(), 2);
            assert_eq!(h.car(0).agreement(), h.car(1).agreement());
        }
    }
}

/// Two conflicting MSGENTERs for one lane in one slot (an equivocating car): the receiver falls
/// back, whatever the order.
#[test]
fn conflicting_msgenters_in_one_slot_fall_back() {
    let mut h = Harness::with_params(&CROSSING, params(true));
    h.step_clean();
    let e = |tau| {
        let m = MsgEnter::new(
            2,
            ftic_core::junction::cross::ids(Route::from_lane_numbers(2, 4).unwrap()),
            ftic_core::junction::cross::default_digest(),
            tau,
        )
        .unwrap();
        Frame::new(2, 1, Some(m), None)
            .encode_vec()
            .unwrap()
            .to_vec()
    };
    // both plausible for a car 150 m out at 12 m/s (PROTOCOL §16), so what the receiver catches
    // is the equivocation itself
    let outs = h.step_replacing(0, &[e(14.0), e(20.0)]);
    assert!(outs[0]
        .decision
        .events
        .contains(&Event::Fallback(FallbackReason::Conflict)));
    assert_eq!(outs[0].decision.phase, Phase::SdOnly);
}

/// The attacks in the full simulator (kinematics, noisy sensors): two cars on crossing routes
/// arriving within 1 m of each other (the Fig. 6 geometry), a random adversary of one class on a
/// perfect channel, 100 seeds. With content-bound ACKs: no collision and no disagreement; with
/// lanes-only ACKs (the paper's model) the conflicting frames break agreement.
#[test]
fn attacks_in_the_simulator_never_collide_or_disagree() {
    use ftic_host_sim::air::adversary::AdversaryConfig;
    use ftic_host_sim::Scenario;
    let run = |class: AttackClass, seed: u64, content_acks: bool| {
        let mut s = Scenario::two_cars("attack", Vec::new(), 30);
        s.seed = seed;
        s.max_slots = 1500;
        s.cars[1].distance_m = 140.0 + (seed % 21) as f64 / 10.0 - 1.0;
        s.params.content_acks = Some(content_acks);
        s.params.signed_frames = Some(false);
        s.adversary = Some(AdversaryConfig {
            classes: vec![class],
            rate: 0.3,
            budget: 4,
        });
        ftic_host_sim::run(&s, false).unwrap().0
    };
    for class in AttackClass::ALL {
        let (mut collisions, mut disagreements, mut stops) = (0, 0, 0);
        for seed in 0..100 {
            let r = run(class, seed, true);
            collisions += r.collisions + r.rear_end;
            disagreements += r.disagreements;
            stops += r.liveness_violations;
        }
        println!(
            "{}: collisions {collisions} disagreements {disagreements} stopped {stops}",
            class.name()
        );
        assert_eq!((collisions, disagreements), (0, 0), "{class:?}");
    }
    let lanes_only: Vec<_> = (0..100)
        .map(|seed| run(AttackClass::Conflicting, seed, false))
        .collect();
    let broken: usize = lanes_only.iter().map(|r| r.disagreements).sum();
    let crashed: usize = lanes_only.iter().filter(|r| r.collisions > 0).count();
    println!(
        "lanes-only ACKs, conflicting: disagreements {broken}, runs with a collision {crashed}"
    );
    assert!(broken > 0);
}

/// Issue 11's stale replay: a genuine `MSGENTER` of car 2 from an earlier round (another
/// `τ_MTI`, sent long ago). Without the slot stamp it would conflict with the one car 1 holds and
/// cost the round; it is stale, so it is dropped and the round completes.
#[test]
fn a_stale_msgenter_of_an_earlier_round_is_dropped_not_a_conflict() {
    let mut h = Harness::with_params(&CROSSING, params(true));
    h.step_clean();
    let old_round = {
        let m = MsgEnter::new(
            2,
            ftic_core::junction::cross::ids(Route::from_lane_numbers(2, 4).unwrap()),
            ftic_core::junction::cross::default_digest(),
            30.0,
        )
        .unwrap();
        Frame::new(2, 0, Some(m), None)
            .encode_vec()
            .unwrap()
            .to_vec()
    };
    let outs = h.step_adding(0, std::slice::from_ref(&old_round));
    assert!(outs[0].decision.events.contains(&Event::Stale { sent: 0 }));
    assert!(!outs[0]
        .decision
        .events
        .iter()
        .any(|e| matches!(e, Event::Fallback(_))));
    for _ in 0..2 {
        h.step_clean();
    }
    assert!(h.car(0).agreement().is_some());
    assert_eq!(h.car(0).agreement(), h.car(1).agreement());
    // the same bytes stamped with the right slot are a conflict
    let mut h = Harness::with_params(&CROSSING, params(true));
    h.step_clean();
    let fresh = {
        let m = MsgEnter::new(
            2,
            ftic_core::junction::cross::ids(Route::from_lane_numbers(2, 4).unwrap()),
            ftic_core::junction::cross::default_digest(),
            30.0,
        )
        .unwrap();
        Frame::new(2, 2, Some(m), None)
            .encode_vec()
            .unwrap()
            .to_vec()
    };
    h.step_clean();
    let outs = h.step_adding(0, std::slice::from_ref(&fresh));
    assert!(outs[0]
        .decision
        .events
        .contains(&Event::Fallback(FallbackReason::Conflict)));
}

/// Forged `MSGACK`s are what unsigned frames cannot withstand (`docs/SECURITY.md`): with a
/// conflicting `MSGENTER` and forged `MSGACK`s on top, the checker finds two cars concluding one
/// round on different sets. Signed frames must bring this case to 0.
#[test]
fn forged_acks_break_unsigned_agreement_in_the_checker() {
    let classes = vec![AttackClass::Conflicting, AttackClass::ForgedAck];
    let case = crossing_case(params(true), 4, classes, 3);
    let r = check::check(&case);
    println!("{r}");
    assert!(
        r.violations.iter().any(|v| v.contains("agreement broken")),
        "{r}"
    );
}
