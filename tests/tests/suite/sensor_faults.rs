//! Sensor faults (issue 12, part 3; `docs/PROTOCOL.md` §12): missed, phantom, stuck and blind
//! detections of other cars, through the full simulator: with one sensor channel, with and
//! without the core's sensor checks; with a second, healthy channel fused in (the default).

use ftic_host_sim::air::radio::ChannelConfig;
use ftic_host_sim::car::human::Driver;
use ftic_host_sim::report::progress::Silent;
use ftic_host_sim::report::sweep;
use ftic_host_sim::scenario::seeded::{self, Faults, Kind};
use ftic_host_sim::senses::sensor_faults::{SensorFault, SensorFaultKind};
use ftic_host_sim::{run, RunReport, Scenario};

/// The Fig. 6 crossing (car 1 on arm 1 at 140 m, car 2 on arm 2 at 145 m, perfect channel);
/// car 2 has `fault` on its one sensor channel.
fn crossing(fault: SensorFault, checks: bool, seed: u64) -> Scenario {
    let mut s = Scenario::two_cars("sensors", Vec::new(), 10);
    s.channel = ChannelConfig::Perfect;
    s.cars[1].distance_m = 145.0;
    s.cars[1].sensor_fault = fault;
    s.params.sensor_checks = Some(checks);
    s.sensors.channels = 1;
    s.seed = seed;
    s
}

/// The same crossing with car 1 a human at constant speed who sends nothing and never yields,
/// and `channels` sensor channels on car 2.
fn silent_crossing(fault: SensorFault, channels: u8, seed: u64) -> Scenario {
    let mut s = crossing(fault, true, seed);
    s.cars[0].driver = Driver::Constant;
    s.sensors.channels = channels;
    s
}

/// Collisions and liveness violations of [`silent_crossing`] over seeds 1..=20.
fn silent_totals(fault: SensorFault, channels: u8) -> (usize, usize) {
    (1..=20).fold((0, 0), |(c, l), seed| {
        let r = report(&silent_crossing(fault, channels, seed));
        (c + r.collisions, l + r.liveness_violations)
    })
}

fn report(s: &Scenario) -> RunReport {
    run(s, false).expect("valid scenario").0
}

/// Collisions and liveness violations over seeds 1..=20.
fn totals(fault: SensorFault, checks: bool) -> (usize, usize) {
    (1..=20).fold((0, 0), |(c, l), seed| {
        let r = report(&crossing(fault, checks, seed));
        (c + r.collisions, l + r.liveness_violations)
    })
}

/// The case: a car that does not see the car on the arm before it. Without the checks
/// it collides; with them the V2V frame of the hidden car gives it away and the blind car stops
/// before its line and stays there (a safe stop: no collision, but no progress).
#[test]
fn a_blind_sensor_heard_by_v2v_ends_in_a_safe_stop() {
    let blind = SensorFault::Blind { arm: 1 };
    let (collisions, _) = totals(blind, false);
    assert!(collisions >= 10, "{collisions} of 20 without the checks");
    let (collisions, stopped) = totals(blind, true);
    assert_eq!(collisions, 0);
    assert_eq!(stopped, 20, "the blind car waits at its line");
    let s = crossing(blind, true, 1);
    let (_, trace) = run(&s, true).unwrap();
    assert!(trace
        .iter()
        .any(|r| r.uid == 2 && format!("{:?}", r.events).contains("Unseen")));
}

/// Half the detections lost: without the track memory the SD rule commits into a car it
/// missed in that slot (20 of 20 seeds collide); with it, none.
#[test]
fn missed_detections_are_filled_in() {
    let miss = SensorFault::Miss { p: 0.5 };
    let (without, _) = totals(miss, false);
    assert!(without >= 10, "{without} of 20 collide without the checks");
    let (collisions, liveness) = totals(miss, true);
    assert_eq!((collisions, liveness), (0, 0));
    let faults = Faults {
        sensors: 0.5,
        sensor_kind: Some(SensorFaultKind::Miss),
        sensor_channels: Some(1),
        ..Faults::NONE
    };
    let rows = sweep::sweep(Kind::Rounds, &faults, 1, 300, None, &Silent);
    let s = sweep::summarize(&rows);
    assert!(s.is_safe(), "{s}");
    assert!(s.sensor_faults >= 300);
}

/// Phantoms never cause a collision. With confirmed tracks (`Rules::confirmed_tracks`,
/// PROTOCOL §12) a phantom seen in one slot blocks in that slot only, and even a sensor that
/// sees one in every third slot lets every car across; without, the track memory holds each
/// for 2 s, and some of the 20 cars with such a sensor are not across within the Fig. 6
/// scenario's 60 s.
#[test]
fn phantom_detections_only_delay() {
    for p in [0.1, 0.3] {
        let (collisions, liveness) = totals(SensorFault::False { p }, true);
        assert_eq!((collisions, liveness), (0, 0), "p {p}");
    }
    let unconfirmed = (1..=20).fold((0, 0), |(c, l), seed| {
        let mut s = crossing(SensorFault::False { p: 0.3 }, true, seed);
        s.params.confirmed_tracks = Some(false);
        let r = report(&s);
        (c + r.collisions, l + r.liveness_violations)
    });
    // ROBUSTNESS.md's figure (`-- --nocapture` shows it)
    eprintln!(
        "without confirmed tracks: {} of 20 not across",
        unconfirmed.1
    );
    assert_eq!(unconfirmed.0, 0);
    assert!(unconfirmed.1 > 0, "{unconfirmed:?}");
}

/// A sensor frozen while the other car moves: the frozen view is caught in the next slot and
/// blocks every commit; the car stops before its line.
#[test]
fn a_stuck_sensor_of_moving_cars_blocks_commits() {
    for at in [40, 80, 110] {
        let s = crossing(SensorFault::Stuck { at }, true, 1);
        let (r, trace) = run(&s, true).unwrap();
        assert_eq!(r.collisions, 0, "stuck at {at}");
        let stuck = trace
            .iter()
            .filter(|t| t.uid == 2 && format!("{:?}", t.events).contains("SensorStuck"));
        assert!(stuck.count() > 0, "stuck at {at}");
    }
}

#[test]
fn sensor_faults_are_scenario_fields() {
    let s = crossing(SensorFault::Miss { p: 0.2 }, false, 1);
    let text = s.to_toml().unwrap();
    assert!(text.contains("kind = \"miss\"") && text.contains("sensor_checks = false"));
    assert_eq!(Scenario::from_toml(&text).unwrap(), s);
    let mut bad = s.clone();
    bad.cars[1].sensor_fault = SensorFault::Blind { arm: 7 };
    assert!(bad.validate().is_err());
}

/// Seeds of `sweep --unconnected 0.25 --clock-faults 0.25 --sensor-faults 0.25` that collided
/// while the rules were being written: 1133 (a human at its line missed for 11 slots, when the
/// memory held 10), 35611 (a member that fell back to SD on a clock fault and committed while
/// missed; its ghost showed the stale `Sd` light), 17599 (phantom ghosts lit `Crossing` hid a
/// real competitor).
#[test]
fn sweep_regressions_with_every_fault_class() {
    let faults = |kind| Faults {
        clock: 0.25,
        sensors: 0.25,
        sensor_kind: Some(kind),
        sensor_channels: Some(1),
        ..Faults::NONE
    };
    let mixed = Kind::MixedRounds(0.25);
    let miss_only = Faults {
        clock: 0.0,
        ..faults(SensorFaultKind::Miss)
    };
    for (faults, seed) in [
        (miss_only, 1133),
        (faults(SensorFaultKind::Miss), 35611),
        (faults(SensorFaultKind::False), 17599),
    ] {
        let s = seeded::scenario_with(mixed, &faults, seed);
        let r = report(&s);
        assert!(
            r.is_safe() && r.liveness_violations == 0,
            "seed {seed}: {r}"
        );
    }
}

/// The faults nothing inside a car with one sensor can tell from a true road, next to a car
/// that sends nothing: a sensor blind to its arm, a sensor frozen on the empty road of the first
/// slot. With one channel the car commits into the human (the 16–20 of 20); with a
/// second, healthy channel fused in, none collides and both cross.
#[test]
fn a_second_channel_covers_what_one_sensor_cannot_tell() {
    for fault in [SensorFault::Blind { arm: 1 }, SensorFault::Stuck { at: 1 }] {
        let (collisions, _) = silent_totals(fault, 1);
        assert!(
            collisions >= 10,
            "{fault:?}: {collisions} of 20 with one channel"
        );
        assert_eq!(
            silent_totals(fault, 2),
            (0, 0),
            "{fault:?} with two channels"
        );
    }
}

/// Every sensor fault kind on one channel, with humans and clock faults: with two channels no
/// collision, rear-end contact or car left standing; with one, the stuck and blind sensors
/// collide.
#[test]
fn every_sensor_fault_kind_with_two_channels_is_safe_and_live() {
    let faults = |channels| Faults {
        clock: 0.25,
        sensors: 0.5,
        sensor_channels: Some(channels),
        ..Faults::NONE
    };
    let mixed = Kind::MixedRounds(0.25);
    let two = sweep::summarize(&sweep::sweep(mixed, &faults(2), 1, 200, None, &Silent));
    assert!(two.is_safe() && two.liveness_violations == 0, "{two}");
    assert!(two.sensor_faults >= 200);
    let one = sweep::summarize(&sweep::sweep(mixed, &faults(1), 1, 200, None, &Silent));
    assert!(one.collisions > 0, "{one}");
}

/// A misread turn indicator (PROTOCOL §15.1, `SensorFault::Turn`): car 1 goes straight from
/// arm 1 and reads car 2's left turn from arm 3 (through S3, S4, S1: a conflict in S1) as a
/// right turn (S3 only: no conflict), without radio, both at 10 m/s from 11 to 56 m. On one
/// channel route-aware SD trusts the misread and the cars collide; with the second channel the
/// fusion keeps the indicator only where both channels read it alike, and no run collides.
#[test]
fn a_misread_indicator_collides_on_one_channel_and_not_on_two() {
    let run_with = |channels: u8, d1: f64, d2: f64| {
        let mut s = Scenario::two_cars("turn", Vec::new(), 10);
        s.channel = ChannelConfig::Silent;
        s.sensors.channels = channels;
        for (c, (clane, nlane, d)) in s.cars.iter_mut().zip([(1, 3, d1), (3, 2, d2)]) {
            (c.clane, c.nlane, c.distance_m, c.speed) = (clane, nlane, d, 10.0);
        }
        s.cars[0].sensor_fault = SensorFault::Turn { p: 1.0 };
        report(&s)
    };
    let starts: Vec<(f64, f64)> = (0..16)
        .flat_map(|a| (0..16).map(move |b| (11.0 + 3.0 * f64::from(a), 11.0 + 3.0 * f64::from(b))))
        .collect();
    let unsafe_on = |channels| {
        starts
            .iter()
            .filter(|&&(d1, d2)| !run_with(channels, d1, d2).is_safe())
            .count()
    };
    assert!(unsafe_on(1) > 20, "{}", unsafe_on(1));
    assert_eq!(unsafe_on(2), 0);
}

/// A channel that sees a phantom in every third slot (PROTOCOL §12), with the core's confirmed
/// tracks off (`Rules::confirmed_tracks`, which hides one-slot phantoms too): one channel keeps
/// each phantom for 2 s and the car waits for a gap; with the second channel fused in, a track
/// only the faulty channel reports counts from its second report in a row (`confirm_tracks`),
/// so its one-slot phantoms never count and the car crosses as with healthy sensors. Without
/// the fusion's confirmation the phantoms are fused in and the car waits as with one channel.
#[test]
fn a_phantom_channel_does_not_hold_a_car_with_two_channels() {
    let delays = |channels: u8, confirm: bool| -> (f64, usize) {
        (1..=20).fold((0.0, 0), |(d, l), seed| {
            let mut s = crossing(SensorFault::False { p: 0.3 }, true, seed);
            s.sensors.channels = channels;
            s.sensors.confirm_tracks = confirm;
            // the fusion's rule alone: the core's confirmed tracks would hide the phantoms too
            s.params.confirmed_tracks = Some(false);
            let r = report(&s);
            assert_eq!(r.collisions + r.rear_end, 0, "seed {seed}: {r}");
            let car2 = r.cars.iter().find(|c| c.uid == 2).and_then(|c| c.delay_s);
            (d + car2.unwrap_or(60.0), l + r.liveness_violations)
        })
    };
    let healthy = (1..=20)
        .map(|seed| {
            let mut s = crossing(SensorFault::None, true, seed);
            s.params.confirmed_tracks = Some(false);
            report(&s)
        })
        .filter_map(|r| r.cars.iter().find(|c| c.uid == 2).and_then(|c| c.delay_s))
        .sum::<f64>();
    let (two, stopped) = delays(2, true);
    assert_eq!((two, stopped), (healthy, 0), "two channels, confirmed");
    let (one, one_stopped) = delays(1, true);
    let (unconfirmed, unconfirmed_stopped) = delays(2, false);
    // the figures of PROTOCOL §12 (`-- --nocapture` shows them)
    eprintln!(
        "car 2's delay over 20 seeds: healthy {healthy:.1} s; two channels {two:.1} s; one \
         channel {one:.1} s, {one_stopped} stopped; two unconfirmed {unconfirmed:.1} s, \
         {unconfirmed_stopped} stopped"
    );
    // a car left standing counts 60 s, the scenario's length
    assert!(
        one > healthy + 100.0 && one_stopped > 0,
        "one channel: {one} s"
    );
    assert!(
        unconfirmed > healthy + 100.0 && unconfirmed_stopped > 0,
        "two channels unconfirmed: {unconfirmed} s"
    );
}

/// Where the confirmation's assumption breaks (ROBUSTNESS.md): a human that never yields,
/// placed 10–70 m before its line after the first slot (slots 80–130, around the other car's
/// decision point), which only the healthy channel sees (the primary is blind to its arm), counts
/// one slot late. Such a placement is outside every sensing assumption: with healthy sensors
/// some of these runs collide too. The confirmation adds none: the runs that collide with the
/// blind channel and confirmed tracks are exactly those that collide with healthy sensors.
#[test]
fn a_car_placed_near_its_line_collides_with_confirmation_only_where_healthy_sensors_do() {
    let collided = |fault: SensorFault| -> Vec<(u32, u32)> {
        let mut out = Vec::new();
        for k in (80..=130).step_by(2) {
            for d in (10..=70).step_by(4) {
                let mut s = silent_crossing(fault, 2, u64::from(k));
                s.cars[0].arrival_slot = k;
                s.cars[0].distance_m = f64::from(d);
                if report(&s).collisions > 0 {
                    out.push((k, d));
                }
            }
        }
        out
    };
    let healthy = collided(SensorFault::None);
    assert!(
        !healthy.is_empty(),
        "the placement is outside the sensing assumptions"
    );
    assert_eq!(collided(SensorFault::Blind { arm: 1 }), healthy);
}
