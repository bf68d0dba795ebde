//! Signed frames (`Rules::signed_frames`, `docs/PROTOCOL.md` §14, `docs/SECURITY.md`): every
//! attack class of the checker and the simulator, including the forged `MSGACK`s that unsigned
//! frames cannot withstand, becomes a receive omission.

use ftic_core::controller::{Event, Phase};
use ftic_core::wire::auth::AuthError;
use ftic_core::wire::message::{SIGNATURE_LEN, UNSIGNED_FRAME_MAX_ENCODED};
use ftic_core::{Frame, MsgEnter, Params, Route};
use ftic_host_sim::air::adversary::{forgeries, AdversaryConfig, AttackClass, Overheard};
use ftic_host_sim::check::{self, CheckCase};
use ftic_host_sim::judge::monitor::Decided;
use ftic_host_sim::Scenario;
use ftic_tests::{crossing_case, Harness, CROSSING};

fn params(signed_frames: bool) -> Params {
    Params {
        rules: ftic_core::Rules {
            signed_frames,
            ..ftic_core::Rules::DEFAULT
        },
        ..Params::default()
    }
    .with_max_failures(3)
}

/// The case in which unsigned frames break agreement
/// (`forged_acks_break_unsigned_agreement_in_the_checker` in `adversary.rs`): a conflicting
/// `MSGENTER` and forged `MSGACK`s on every path, up to 3 frames. With signed frames the checker
/// finds no violation, and no more V2V/SD inconsistency than without an adversary.
#[test]
fn forged_acks_cannot_break_signed_agreement_in_the_checker() {
    let case = |signed| {
        crossing_case(
            params(signed),
            4,
            vec![AttackClass::Conflicting, AttackClass::ForgedAck],
            3,
        )
    };
    let unsigned = check::check(&case(false));
    assert!(unsigned.violation_count > 0, "{unsigned}");
    let signed = check::check(&case(true));
    println!("{signed}");
    assert_eq!(signed.violation_count, 0, "{signed}");
    assert!(signed.transitions > 1000, "{signed}");
    let quiet = check::check(&CheckCase {
        adversary: None,
        ..case(true)
    });
    assert_eq!(signed.max_inconsistency, quiet.max_inconsistency);
}

/// Every forgery the checker's adversary can make against car 1 in slot 2 of a round (every
/// class, signatures copied from genuine frames): each is dropped as unauthentic or stale, or
/// is inert (a forged `MSGACK` read after the genuine one counted needs no check and changes
/// nothing); no car leaves V2V, and the round ends exactly as the round without it.
#[test]
fn every_forgery_is_dropped_and_the_round_is_unchanged() {
    let mut clean = Harness::with_params(&CROSSING, params(true));
    let mut ear = Overheard::new(2);
    clean.step_clean();
    ear.remember(&clean.sent);
    clean.step_clean();
    let heard = ear.heard(clean.slot(), &clean.sent);
    for class in AttackClass::SIGNED {
        let menu = forgeries(&heard, 0, class);
        assert!(!menu.is_empty(), "{class:?}");
        for f in menu {
            let mut h = clean.clone();
            let outs = h.step_adding(0, std::slice::from_ref(&f));
            let mut reference = clean.clone();
            let expected = reference.step_clean();
            let ev = &outs[0].decision.events;
            let dropped = ev
                .iter()
                .any(|e| matches!(e, Event::Unauthentic { .. } | Event::Stale { .. }));
            assert!(dropped || outs == expected, "{class:?}: {ev:?}");
            assert!(
                !ev.iter().any(|e| matches!(e, Event::Fallback(_))),
                "{ev:?}"
            );
            for _ in 0..3 {
                h.step_clean();
                reference.step_clean();
            }
            assert!(h.car(0).agreement().is_some(), "{class:?}");
            assert_eq!(h.car(0).agreement(), reference.car(0).agreement());
            assert_eq!(h.car(1).agreement(), reference.car(1).agreement());
        }
    }
}

/// With signed frames an unsigned frame changes nothing, even one that would be genuine.
#[test]
fn an_unsigned_frame_is_refused() {
    let mut h = Harness::with_params(&CROSSING, params(true));
    h.step_clean();
    let m = MsgEnter::new(
        2,
        ftic_core::junction::cross::ids(Route::from_lane_numbers(2, 4).unwrap()),
        ftic_core::junction::cross::default_digest(),
        30.0,
    )
    .unwrap();
    let bare = Frame::new(2, 1, Some(m), None)
        .encode_vec()
        .unwrap()
        .to_vec();
    let outs = h.step_replacing(0, std::slice::from_ref(&bare));
    assert!(outs[0].decision.events.contains(&Event::Unauthentic {
        sender: 2,
        error: AuthError::Unsigned
    }));
    // the genuine one then arrives and the round completes
    for _ in 0..3 {
        h.step_clean();
    }
    assert!(h.car(0).agreement().is_some());
    assert_eq!(h.car(0).agreement(), h.car(1).agreement());
}

/// A car whose driver passes no keys (`Controller::step`) cannot sign: it sends nothing and its
/// peer cannot complete with it, so both end in SD.
#[test]
fn a_car_without_keys_sends_nothing_and_its_round_falls_back() {
    use ftic_core::controller::Controller;
    use ftic_core::SensorFrame;
    let routes: Vec<Route> = CROSSING
        .iter()
        .map(|&(c, n)| Route::from_lane_numbers(c, n).unwrap())
        .collect();
    let mut car = Controller::<4>::new(1, routes[0], params(true)).unwrap();
    let peers = [Controller::<4>::new(2, routes[1], params(true)).unwrap()];
    let mut signfails = 0;
    for slot in 1..=12 {
        let (own, mut others) = ftic_host_sim::world::lockstep::exact_sensors(
            0,
            slot,
            &[car.clone(), peers[0].clone()],
        );
        others.truncate(1);
        let f = SensorFrame {
            own,
            front: None,
            others: &others,
        };
        let out = car.step(slot, &f, &[]);
        assert!(out.tx.is_none());
        signfails += out
            .decision
            .events
            .iter()
            .filter(|e| **e == Event::SignFailed(AuthError::NoKey))
            .count();
    }
    assert!(signfails > 0);
    assert_eq!(car.phase(), Phase::SdOnly);
}

/// The attacks in the full simulator with real ECDSA P-256 keys: two cars on crossing routes
/// arriving within 1 m of each other (the Fig. 6 geometry), a random adversary of each class at
/// rate 0.3, 20 seeds. Every run is the run without the adversary, car for car: the forgeries
/// are dropped, nothing else changes (no collision, no disagreement, no car stopped).
#[test]
fn attacks_in_the_simulator_with_p256_change_nothing() {
    let scenario = |seed: u64, class: Option<AttackClass>| {
        let mut s = Scenario::two_cars("signed attack", Vec::new(), 30);
        s.seed = seed;
        s.max_slots = 1500;
        s.cars[1].distance_m = 140.0 + (seed % 21) as f64 / 10.0 - 1.0;
        s.params.signed_frames = Some(true);
        s.adversary = class.map(|c| AdversaryConfig {
            classes: vec![c],
            rate: 0.3,
            budget: 4,
        });
        s
    };
    // the adversary does strike: unsigned, its conflicting frames change some runs
    let unsigned = |seed, class| {
        let mut s = scenario(seed, class);
        s.params.signed_frames = Some(false);
        ftic_host_sim::run(&s, false).unwrap().0
    };
    let struck = (0..20)
        .filter(|&seed| {
            unsigned(seed, Some(AttackClass::Conflicting)).cars != unsigned(seed, None).cars
        })
        .count();
    assert!(struck > 0);
    for seed in 0..20 {
        let (clean, _) = ftic_host_sim::run(&scenario(seed, None), false).unwrap();
        assert!(clean.is_safe(), "{clean}");
        for class in AttackClass::SIGNED {
            let (r, _) = ftic_host_sim::run(&scenario(seed, Some(class)), false).unwrap();
            assert!(r.is_safe(), "{class:?} seed {seed}: {r}");
            assert_eq!(r.cars, clean.cars, "{class:?} seed {seed}");
        }
    }
}

/// Without an adversary, signing changes no decision: the built-in scenarios give the same
/// per-car results signed (the default: every frame sent carries a seal) and unsigned.
#[test]
fn signing_changes_no_decision() {
    let mut sent = [0, 0];
    for name in Scenario::BUILTINS {
        let signed = Scenario::builtin(name).unwrap();
        let mut unsigned = signed.clone();
        unsigned.params.signed_frames = Some(false);
        let (a, ta) = ftic_host_sim::run(&unsigned, true).unwrap();
        let (b, tb) = ftic_host_sim::run(&signed, true).unwrap();
        assert_eq!(a.cars, b.cars, "{name}");
        assert_eq!(a.collisions, b.collisions, "{name}");
        // the default signs: every frame sent carries its 64-byte seal; unsigned, none does
        let (ua, sb) = (sizes(&ta), sizes(&tb));
        assert!(
            ua.iter().all(|&n| n <= UNSIGNED_FRAME_MAX_ENCODED),
            "{name}"
        );
        assert!(sb.iter().all(|&n| n > SIGNATURE_LEN), "{name}");
        assert_eq!(ua.len(), sb.len(), "{name}: the same frames");
        sent[0] += ua.len();
        sent[1] += sb.len();
    }
    assert!(sent[1] > 100, "{sent:?}");
}

/// The sizes of the frames sent in a trace.
fn sizes(trace: &[ftic_host_sim::world::trace::TraceRecord]) -> Vec<usize> {
    trace
        .iter()
        .map(|r| r.tx_bytes)
        .filter(|&n| n > 0)
        .collect()
}

/// Certificates with a validity and a revocation list (`docs/SECURITY.md`): a car whose
/// certificate is revoked, expired, or not yet valid signs frames that the other car drops as
/// `Revoked` / `Expired` — for it a car that sends nothing, so its round falls back and both
/// cross by SD without a collision. With a valid certificate the same crossing is decided by V2V.
#[test]
fn revoked_and_expired_certificates_make_a_car_that_sends_nothing() {
    use ftic_host_sim::security::keys::CertStatus;
    let scenario = |status: CertStatus| {
        let mut s = Scenario::two_cars("certificates", Vec::new(), 3);
        s.params.signed_frames = Some(true);
        s.channel = ftic_host_sim::air::radio::ChannelConfig::Perfect;
        s.cars[1].certificate = status;
        s
    };
    let (valid, _) = ftic_host_sim::run(&scenario(CertStatus::Valid), false).unwrap();
    assert!(valid.is_safe(), "{valid}");
    assert!(valid.cars.iter().all(|c| c.t_en.is_some()), "{valid}");
    for (status, error) in [
        (CertStatus::Revoked, AuthError::Revoked),
        (CertStatus::Expires { at_s: 0 }, AuthError::Expired),
        (CertStatus::From { at_s: 3600 }, AuthError::Expired),
    ] {
        let (r, trace) = ftic_host_sim::run(&scenario(status), true).unwrap();
        assert!(r.is_safe() && r.liveness_violations == 0, "{status:?}: {r}");
        assert!(
            r.cars
                .iter()
                .all(|c| c.t_en.is_none() && c.mode == Some(Decided::Sd)),
            "{status:?}: {r}"
        );
        let dropped = trace
            .iter()
            .any(|t| t.uid == 1 && t.events.contains(&Event::Unauthentic { sender: 2, error }));
        assert!(
            dropped,
            "{status:?}: car 1 drops car 2's frames as {error:?}"
        );
    }
    // a certificate that expires only after the run (at 600 s; the run ends by 60 s) changes nothing
    let (r, _) = ftic_host_sim::run(&scenario(CertStatus::Expires { at_s: 600 }), false).unwrap();
    assert_eq!(r.cars, valid.cars);
}
