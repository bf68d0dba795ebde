//! One test per row of `docs/ROBUSTNESS.md`: every bad input gets a typed error or a safe
//! fallback, never a panic, and nothing already agreed is lost.

use ftic_core::alg::enter::RxOutcome;
use ftic_core::controller::{Event, FallbackReason, Phase};
use ftic_core::wire::message::{HeldDigest, LaneId, MessageError, PROTOCOL_VERSION};
use ftic_core::{
    Controller, DetectedCar, Frame, Light, MsgAck, MsgEnter, OwnMeasurement, Params, Route,
    SensorFrame, Zone,
};
use ftic_tests::{Harness, CROSSING};

fn has(out: &ftic_core::SlotOutput, pred: impl Fn(&Event) -> bool) -> bool {
    out.decision.events.iter().any(pred)
}

/// Feeds `bytes` to car 1 in slot 2 of a normal round and returns its output.
fn inject(bytes: Vec<u8>) -> ftic_core::SlotOutput {
    let mut h = Harness::new(&CROSSING, 10);
    h.step_clean();
    let outs = h.step_adding(0, std::slice::from_ref(&bytes));
    // the genuine exchange is unaffected: car 1 still moved to ACK state with car 2's MSGENTER
    assert_eq!(outs[0].decision.phase, Phase::Ack);
    outs[0].clone()
}

/// A valid `MSGENTER` frame of `uid` on lane 2 sent in slot 1 (read in slot 2, where [`inject`]
/// feeds it).
fn valid_frame(uid: u32) -> Vec<u8> {
    valid_frame_at(uid, 1)
}

fn valid_frame_at(uid: u32, slot: u32) -> Vec<u8> {
    let e = MsgEnter::new(
        uid,
        ftic_core::junction::cross::ids(Route::from_lane_numbers(2, 4).unwrap()),
        ftic_core::junction::cross::default_digest(),
        12.0,
    )
    .unwrap();
    Frame::new(uid, slot, Some(e), None)
        .encode_vec()
        .unwrap()
        .to_vec()
}

#[test]
fn truncated_frame() {
    let mut b = valid_frame(2);
    b.truncate(5);
    assert!(has(&inject(b), |e| *e == Event::Decode(MessageError::Truncated)));
}

#[test]
fn oversize_frame() {
    assert!(has(&inject(vec![PROTOCOL_VERSION; 200]), |e| *e
        == Event::Decode(MessageError::Oversize)));
}

#[test]
fn garbage_frames() {
    let mut seed = 7u32;
    for len in 0..40 {
        let b: Vec<u8> = (0..len)
            .map(|_| {
                seed = seed.wrapping_mul(1_103_515_245).wrapping_add(12345);
                (seed >> 16) as u8
            })
            .collect();
        let out = inject(b);
        assert!(
            out.decision
                .events
                .iter()
                .all(|e| matches!(e, Event::Decode(_) | Event::Ignored(_) | Event::OwnEcho)),
            "{:?}",
            out.decision.events
        );
    }
}

#[test]
fn wrong_version() {
    let mut b = valid_frame(2);
    b[0] = 7;
    assert!(has(&inject(b), |e| *e
        == Event::Decode(MessageError::BadVersion(7))));
}

#[test]
fn nan_inf_negative_tau() {
    for (tau, err) in [
        (f32::NAN, MessageError::NonFiniteTau),
        (f32::INFINITY, MessageError::NonFiniteTau),
        (-3.0, MessageError::NegativeTau),
    ] {
        let mut e = MsgEnter::new(
            2,
            ftic_core::junction::cross::ids(Route::from_lane_numbers(2, 4).unwrap()),
            ftic_core::junction::cross::default_digest(),
            1.0,
        )
        .unwrap();
        e.tau_mti = tau;
        let raw: heapless::Vec<u8, 64> =
            postcard::heapless_v0_9::to_vec(&Frame::new(2, 1, Some(e), None)).unwrap();
        assert!(has(&inject(raw.to_vec()), |ev| *ev == Event::Decode(err)));
    }
}

#[test]
fn unknown_lane_and_u_turn() {
    // [version, sender, slot, tag, uid, msg_type, clane, nlane, junction x8, tau x4]; lanes by
    // id: incoming 1..=4, outgoing 5..=8 on the cross
    // (the frame decodes: the receiver's junction refuses it, `Frame::fits`)
    let mut b = valid_frame(2);
    b[6] = 9; // CLANE names no incoming lane
    assert!(has(&inject(b), |e| *e
        == Event::Decode(MessageError::UnknownLane(LaneId(9)))));
    let mut b = valid_frame(2);
    b[7] = b[6]; // NLANE names an incoming lane
    let id = LaneId(b[6]);
    assert!(has(&inject(b), |e| *e
        == Event::Decode(MessageError::UnknownLane(id))));
    let mut b = valid_frame(2);
    b[7] = b[6] + 4; // NLANE = CLANE's arm: a U-turn
    let (from, to) = (LaneId(b[6]), LaneId(b[7]));
    assert!(has(&inject(b), |e| *e
        == Event::Decode(MessageError::NoMovement { from, to })));
    assert!(Route::from_lane_numbers(0, 2).is_err() && Route::from_lane_numbers(3, 3).is_err());
}

#[test]
fn empty_frame() {
    let raw: heapless::Vec<u8, 64> =
        postcard::heapless_v0_9::to_vec(&Frame::new(2, 1, None, None)).unwrap();
    assert!(has(&inject(raw.to_vec()), |e| *e
        == Event::Decode(MessageError::Empty)));
}

#[test]
fn own_uid_echoed() {
    assert!(has(&inject(valid_frame(1)), |e| *e == Event::OwnEcho));
}

#[test]
fn duplicated_and_replayed_frames() {
    // car 2's real frame delivered three times in the same slot: counted once
    let mut h = Harness::new(&CROSSING, 10);
    h.step_clean();
    let dup = h.sent[1].clone().unwrap();
    let outs = h.step_adding(0, &[dup.clone(), dup.clone()]);
    assert_eq!(outs[0].decision.phase, Phase::Ack);
    let outs = h.step_clean();
    assert!(has(&outs[0], |e| matches!(
        e,
        Event::MainCtrl { t_en: 3, .. }
    )));
    // car 2's frame of slot 1 again in slot 3: stale, dropped unread, the round goes on
    let mut h = Harness::new(&CROSSING, 10);
    h.step_clean();
    let old = h.sent[1].clone().unwrap();
    h.step_clean();
    let outs = h.step_adding(0, std::slice::from_ref(&old));
    assert!(has(&outs[0], |e| *e == Event::Stale { sent: 1 }));
    assert!(has(&outs[0], |e| matches!(
        e,
        Event::MainCtrl { t_en: 3, .. }
    )));
    assert_eq!(h.cars.cars[0].agreement(), h.cars.cars[1].agreement());
}

#[test]
fn conflicting_msgenter_falls_back_and_the_paper_mode_keeps_the_first() {
    // an MSGENTER of car 2 with other content than the one car 1 holds, in the right slot
    let run = |p: Params| {
        let mut h = Harness::with_params(&CROSSING, p);
        h.step_clean();
        h.step_clean();
        let outs = h.step_adding(0, &[valid_frame_at(2, 2)]);
        assert!(has(&outs[0], |e| *e == Event::Ignored(RxOutcome::Conflicting)));
        (h, outs)
    };
    let (_, outs) = run(Params::unsigned().with_max_failures(10));
    assert!(has(&outs[0], |e| *e
        == Event::Fallback(FallbackReason::Conflict)));
    assert_eq!(outs[0].decision.phase, Phase::SdOnly);
    // the paper's model trusts every frame: the first MSGENTER is kept and the round completes
    let (mut h, outs) = run(Params::paper().with_max_failures(10));
    assert!(!has(&outs[0], |e| matches!(e, Event::Fallback(_))));
    let agreed = h.step_clean();
    assert!(agreed.iter().all(|o| o.decision.phase != Phase::SdOnly));
    assert_eq!(h.cars.cars[0].agreement(), h.cars.cars[1].agreement());
}

#[test]
fn frame_from_a_non_competing_car() {
    let e = MsgEnter::new(
        9,
        ftic_core::junction::cross::ids(Route::from_lane_numbers(3, 1).unwrap()),
        ftic_core::junction::cross::default_digest(),
        2.0,
    )
    .unwrap();
    let b = Frame::new(9, 1, Some(e), None)
        .encode_vec()
        .unwrap()
        .to_vec();
    assert!(has(&inject(b), |e| *e
        == Event::Ignored(RxOutcome::NotCompeting)));
}

#[test]
fn ack_for_another_set_does_not_count() {
    let mut h = Harness::new(&CROSSING, 10);
    h.step_clean();
    h.step_clean();
    // car 2's genuine ACK is lost; a forged ACK from car 2 arrives instead, claiming lanes
    // {1, 2, 3}, or the right lanes {1, 2} with other contents
    let genuine = h.cars.cars[0].round().unwrap().own_ack();
    use ftic_core::junction::cross::{in_lane, lanes_of};
    let lanes = lanes_of(&[ftic_core::Arm::A1, ftic_core::Arm::A2]);
    assert_eq!(genuine.held, lanes);
    for (held, digest) in [
        (lanes.with(in_lane(ftic_core::Arm::A3)), genuine.digest),
        (lanes, HeldDigest([0x5a; 16])),
    ] {
        let mut h = h.clone();
        let forged = Frame::new(2, 2, None, Some(MsgAck::new(2, held, digest)))
            .encode_vec()
            .unwrap()
            .to_vec();
        let outs = h.step_replacing(0, std::slice::from_ref(&forged));
        assert!(!has(&outs[0], |e| matches!(e, Event::MainCtrl { .. })));
        assert!(has(&outs[0], |e| matches!(e, Event::Failure { .. })));
    }
}

#[test]
fn msgenter_from_the_own_lane_leaves_v2v() {
    let e = MsgEnter::new(
        9,
        ftic_core::junction::cross::ids(Route::from_lane_numbers(1, 2).unwrap()),
        ftic_core::junction::cross::default_digest(),
        2.0,
    )
    .unwrap();
    let b = Frame::new(9, 1, Some(e), None)
        .encode_vec()
        .unwrap()
        .to_vec();
    let mut h = Harness::new(&CROSSING, 10);
    h.step_clean();
    let outs = h.step_adding(0, std::slice::from_ref(&b));
    assert!(has(&outs[0], |e| *e
        == Event::Fallback(FallbackReason::SameLane)));
    assert_eq!(outs[0].decision.phase, Phase::SdOnly);
}

#[test]
fn more_cars_than_capacity_stay_in_sd() {
    let p = Params::default();
    let mut c: Controller<1> =
        Controller::new(1, Route::from_lane_numbers(1, 3).unwrap(), p).unwrap();
    let others: Vec<DetectedCar> = [ftic_core::Arm::A2, ftic_core::Arm::A3]
        .iter()
        .enumerate()
        .map(|(k, &arm)| DetectedCar {
            track: k as u16,
            lane: arm.in_lane(),
            distance_m: 150.0,
            speed: 12.0,
            zone: Zone::Approaching,
            light: Light::Sd,
            indicator: None,
        })
        .collect();
    let own = OwnMeasurement {
        position: -140.0,
        velocity: Some(12.0),
        acceleration: Some(0.0),
    };
    let out = c.step(
        1,
        &SensorFrame {
            own,
            front: None,
            others: &others,
        },
        &[],
    );
    assert!(has(&out, |e| *e == Event::TooManyPeers));
    assert_eq!(out.decision.phase, Phase::Approach);
    assert!(out.tx.is_none());
}

#[test]
fn a_car_that_falls_silent_mid_round() {
    let big_f = 4;
    let mut h = Harness::new(&CROSSING, big_f);
    h.step_clean();
    // from slot 2 on, car 2's frames never reach car 1
    let mut fell_back_at = None;
    for _ in 0..20 {
        let outs = h.step(|i| i == 0, |_| Vec::new());
        if has(&outs[0], |e| {
            *e == Event::Fallback(FallbackReason::Failures)
        }) {
            fell_back_at = Some(h.slot());
            break;
        }
    }
    let at = fell_back_at.expect("car 1 falls back");
    assert!(at <= 2 * u32::from(big_f) + 4, "{at}");
    assert_eq!(h.cars.cars[0].phase(), Phase::SdOnly);
}

#[test]
fn nan_own_position_and_bad_detections() {
    let p = Params::default();
    let r = Route::from_lane_numbers(1, 3).unwrap();
    let mut c: Controller<4> = Controller::new(1, r, p).unwrap();
    let bad = OwnMeasurement {
        position: f32::NAN,
        velocity: Some(f32::INFINITY),
        acceleration: None,
    };
    // no estimate yet: brake
    let out = c.step(
        1,
        &SensorFrame {
            own: bad,
            front: None,
            others: &[],
        },
        &[],
    );
    assert!(has(&out, |e| *e == Event::NoEstimate));
    assert_eq!(out.decision.accel, -p.vehicle.brake_max);
    // with an estimate, a NaN measurement is rejected and the estimate kept
    let good = OwnMeasurement {
        position: -100.0,
        velocity: Some(12.0),
        acceleration: Some(0.0),
    };
    c.step(
        2,
        &SensorFrame {
            own: good,
            front: None,
            others: &[],
        },
        &[],
    );
    let out = c.step(
        3,
        &SensorFrame {
            own: bad,
            front: None,
            others: &[],
        },
        &[],
    );
    assert!(has(&out, |e| matches!(e, Event::Estimator(_))));
    assert!(c.estimator().position().is_finite() && out.decision.accel.is_finite());
    // a detected car with NaN fields blocks the SD crossing rule
    let nan = DetectedCar {
        track: 5,
        lane: ftic_core::Arm::A2.in_lane(),
        distance_m: f32::NAN,
        speed: 1.0,
        zone: Zone::Approaching,
        light: Light::Off,
        indicator: None,
    };
    assert!(!ftic_core::alg::sd::sd_clear(
        &ftic_core::junction::view::JunctionView::cross(
            ftic_core::Route::with_turn(
                ftic_core::Arm::A1,
                ftic_core::junction::geometry::Turn::Straight
            ),
            p.vehicle.lane_width_m
        ),
        &ftic_core::alg::timed_clearance::Reach::UNKNOWN,
        &[nan],
        &p
    ));
    let out = c.step(
        4,
        &SensorFrame {
            own: good,
            front: None,
            others: &[nan],
        },
        &[],
    );
    assert!(has(&out, |e| *e == Event::BadDetection));
}

/// Steps car 0 of `h` with slot index `slot` and the sensors of world slot `world`.
fn step_at(h: &mut Harness, slot: u32, world: u32) -> ftic_core::SlotOutput {
    let (own, others) = h.sensors(0, world);
    h.cars.cars[0].step(
        slot,
        &SensorFrame {
            own,
            front: None,
            others: &others,
        },
        &[],
    )
}

#[test]
fn slot_gaps_count_as_lost_slots_and_clock_faults_resynchronise_in_sd() {
    use ftic_core::controller::clock::{ClockFault, LATE_HOLD_SLOTS, MAX_SLOT_GAP};
    use ftic_core::controller::{FallbackReason, Phase};
    let mut h = Harness::new(&CROSSING, 10);
    h.step_clean();
    let out = step_at(&mut h, 5, 5);
    assert!(has(&out, |e| *e == Event::SlotGap(3)));
    assert!(h.cars.cars[0].round().is_some_and(|r| r.failures() >= 3));
    // the same index again: a clock fault; the round is left for SD
    let out = step_at(&mut h, 5, 6);
    assert!(has(&out, |e| *e == Event::Clock(ClockFault::Repeat)));
    assert!(has(&out, |e| *e == Event::Fallback(FallbackReason::Clock)));
    assert_eq!(out.decision.phase, Phase::SdOnly);
    // far from the line the actuator may hold the command through late ticks
    assert_eq!(out.decision.hold_accel, out.decision.accel);
    assert_eq!(out.late_accel(LATE_HOLD_SLOTS + 1, 6.0), -6.0);
    let out = step_at(&mut h, 2, 7);
    assert!(has(&out, |e| *e == Event::Clock(ClockFault::Back(3))));
    assert!(!has(&out, |e| matches!(e, Event::Fallback(_))));
    let out = step_at(&mut h, 3 + MAX_SLOT_GAP + 1, 8);
    assert!(has(&out, |e| *e
        == Event::Clock(ClockFault::Jump(MAX_SLOT_GAP + 1))));
    let out = step_at(&mut h, 3 + MAX_SLOT_GAP + 2, 9);
    assert!(out.decision.events.is_empty(), "{:?}", out.decision.events);
}

#[test]
fn invalid_parameters() {
    let r = Route::from_lane_numbers(1, 3).unwrap();
    let bad: [fn(&mut Params); 4] = [
        |p| p.paper.slot_s = f32::NAN,
        |p| p.paper.max_failures = 60_000,
        |p| p.vehicle.brake_max = 0.0,
        |p| p.paper.epsilon = 1.5,
    ];
    for set in bad {
        let mut p = Params::default();
        set(&mut p);
        assert!(Controller::<4>::new(1, r, p).is_err());
    }
}

#[test]
fn event_overflow_is_counted_not_lost_silently() {
    let mut h = Harness::new(&CROSSING, 10);
    h.step_clean();
    let outs = h.step_adding(0, &vec![vec![0xEE; 3]; 20]);
    assert_eq!(
        outs[0].decision.events.len(),
        ftic_core::controller::MAX_EVENTS
    );
    assert!(
        outs[0].decision.events_dropped >= 12,
        "{}",
        outs[0].decision.events_dropped
    );
    assert_eq!(
        outs[0].decision.phase,
        Phase::Ack,
        "the genuine frame still counted"
    );
}

/// Two cars holding different maps of one junction (here: one believes the lanes are 3.2 m
/// wide, so its junction digest differs) never agree: each ignores the other's frames with
/// [`Event::OtherJunction`], as if they were lost, and the round falls back to SD. With the same
/// map the same two cars agree. In the paper's mode (`MSGACK`s compare the held lanes, not the
/// contents) nothing else would keep them apart.
#[test]
fn cars_with_different_maps_never_agree() {
    let run = |base: Params, width: f32| {
        let mut h = Harness::with_params(&CROSSING, base);
        let mut p = base;
        p.vehicle.lane_width_m = width;
        let route = h.car(1).route().unwrap();
        h.cars.cars[1] = Controller::new(2, route, p).unwrap();
        let mut other = [false; 2];
        let mut fell_back = [false; 2];
        for _ in 0..12 {
            for (i, o) in h.step_clean().iter().enumerate() {
                other[i] |= has(o, |e| matches!(e, Event::OtherJunction { .. }));
                fell_back[i] |= has(o, |e| matches!(e, Event::Fallback(_)));
            }
        }
        let agreed = (0..2)
            .map(|i| h.car(i).agreement().is_some())
            .collect::<Vec<_>>();
        (other, fell_back, agreed)
    };
    let same = Params::default().vehicle.lane_width_m;
    for base in [
        Params::unsigned().with_max_failures(2),
        Params::paper().with_max_failures(2),
    ] {
        assert_eq!(
            run(base, 3.2),
            ([true, true], [true, true], vec![false, false])
        );
        assert_eq!(
            run(base, same),
            ([false, false], [false, false], vec![true, true])
        );
    }
}
