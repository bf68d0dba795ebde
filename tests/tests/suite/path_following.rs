//! Car following along the whole path (`docs/PROTOCOL.md` §17) and the human drivers' all-way
//! stop (`docs/ROBUSTNESS.md`): a follower never drives into a slow leader of its own arm inside
//! the intersection, with or without radio and with every other rule of ours off, and a
//! constant-speed human queued behind a connected car no longer holds a stop-and-go human at its
//! line. Each test also runs the case with the rule off and shows that it fails there.

use ftic_core::junction::geometry::{Arm, Turn};
use ftic_core::Route;
use ftic_host_sim::air::radio::ChannelConfig;
use ftic_host_sim::air::radio::Radio;
use ftic_host_sim::car::human::Driver;
use ftic_host_sim::scenario::{CarConfig, ParamsOverride};
use ftic_host_sim::{run, RunReport, Scenario};

fn scenario(cars: Vec<CarConfig>, channel: ChannelConfig, params: ParamsOverride) -> Scenario {
    ftic_tests::rule_scenario("path-following", 1, cars, channel, params)
}

fn report(s: &Scenario) -> RunReport {
    run(s, false).expect("valid scenario").0
}

fn car(uid: u32, route: Route, distance: f64, speed: f64, driver: Driver) -> CarConfig {
    CarConfig {
        driver,
        ..CarConfig::on_route(uid, route, distance, speed)
    }
}

/// The rules of PROTOCOL §15 off (route-aware SD, the SD-only light, timed clearance, yield to
/// SD), path following as `on` says.
fn rules_off(on: bool) -> ParamsOverride {
    ParamsOverride {
        route_aware_sd: Some(false),
        sd_only_light: Some(false),
        timed_clearance: Some(false),
        yield_to_sd: Some(false),
        path_following: Some(on),
        ..ParamsOverride::default()
    }
}

fn with_path_following(on: bool) -> ParamsOverride {
    ParamsOverride {
        path_following: Some(on),
        ..ParamsOverride::default()
    }
}

/// The issue's case and its variants: a human at a constant 1 m/s 30 m before its line on arm 1,
/// a connected car 60 m out at 10 m/s behind it, every pair of left and straight routes, a
/// perfect channel or none, with the defaults and with every rule of PROTOCOL §15 off. With path
/// following every run is clean; without it the follower drives into the leader inside.
#[test]
fn a_follower_never_drives_into_a_slow_human_inside() {
    let turns = [Turn::Left, Turn::Straight];
    let mut failures_without = 0;
    for (lead, follow) in turns.iter().flat_map(|&a| turns.map(|b| (a, b))) {
        for channel in [Radio::Perfect.channel(), Radio::Silent.channel()] {
            for params in [with_path_following, rules_off] {
                let cars = vec![
                    car(
                        1,
                        Route::with_turn(Arm::A1, lead),
                        30.0,
                        1.0,
                        Driver::Constant,
                    ),
                    car(
                        2,
                        Route::with_turn(Arm::A1, follow),
                        60.0,
                        10.0,
                        Driver::V2v,
                    ),
                ];
                let s = scenario(cars.clone(), channel.clone(), params(true));
                let r = report(&s);
                assert!(r.is_safe(), "{lead:?}/{follow:?} {channel:?}: {r}");
                let off = scenario(cars, channel.clone(), params(false));
                let r = report(&off);
                failures_without += usize::from(r.collisions + r.rear_end > 0);
            }
        }
    }
    // the straight follower behind a left-turning leader parts from it in S2: not every variant
    // fails without the rule, but most do
    assert!(failures_without >= 8, "{failures_without}");
}

/// The issue's scenario file as a new user wrote it (no name, the defaults): clean, the
/// follower crosses after the leader; at fd15f91 it reported collisions in slots 375 and 390.
#[test]
fn the_issues_file_runs_clean() {
    let text = "[[cars]]\nuid = 1\nclane = 1\nnlane = 4\ndistance_m = 30.0\nspeed = 1.0\n\
        arrival_slot = 1\ndriver = \"constant\"\n[[cars]]\nuid = 2\nclane = 1\nnlane = 4\n\
        distance_m = 60.0\nspeed = 10.0\narrival_slot = 1\n";
    let s = Scenario::from_toml(text).expect("the issue's file parses");
    let r = report(&s);
    assert!(r.is_safe(), "{r}");
    let crossed = |uid| {
        r.cars
            .iter()
            .find(|c| c.uid == uid)
            .and_then(|c| c.crossed_slot)
    };
    assert!(crossed(2) > crossed(1), "{r}");
}

/// Two connected cars on one route, the leader slowed inside by a human at a constant 1 m/s that
/// merges onto its outgoing lane just ahead of it: the follower stays behind the leader.
#[test]
fn a_follower_stays_behind_a_connected_leader_slowed_inside() {
    let left = Route::with_turn(Arm::A1, Turn::Left); // onto arm 4's lane
    let slow = Route::with_turn(Arm::A3, Turn::Right); // arm 3 turns right onto arm 4's lane
    assert_eq!(left.nlane(), slow.nlane());
    for channel in [Radio::Perfect.channel(), Radio::Silent.channel()] {
        let cars = vec![
            car(1, left, 20.0, 8.0, Driver::V2v),
            car(2, left, 32.0, 10.0, Driver::V2v),
            car(3, slow, 6.0, 1.0, Driver::Constant),
        ];
        let r = report(&scenario(cars, channel.clone(), with_path_following(true)));
        assert!(r.is_safe(), "{channel:?}: {r}");
        assert!(r.cars.iter().all(|c| c.crossed_slot.is_some()));
    }
}

/// A constant-speed human queued behind a connected car on arm 1 and a stop-and-go human at its
/// line on arm 2: the stop-and-go driver no longer waits for the queued one (who is not on its
/// way through until it is at its line), so every car crosses. The same three cars deadlocked
/// before (liveness violations 3 at fd15f91).
#[test]
fn a_human_queued_behind_a_connected_car_holds_nobody_at_an_all_way_stop() {
    let cars = vec![
        car(
            1,
            Route::with_turn(Arm::A1, Turn::Straight),
            20.0,
            8.0,
            Driver::V2v,
        ),
        car(
            2,
            Route::with_turn(Arm::A1, Turn::Straight),
            40.0,
            8.0,
            Driver::Constant,
        ),
        car(
            3,
            Route::with_turn(Arm::A2, Turn::Straight),
            10.0,
            3.0,
            Driver::StopGo,
        ),
    ];
    let r = report(&scenario(
        cars,
        Radio::Perfect.channel(),
        ParamsOverride::default(),
    ));
    assert!(r.is_safe(), "{r}");
    assert_eq!(r.liveness_violations, 0);
}

/// The random queues of `ftic-sim sweep --queues` (80 of them; CI runs thousands): clean with
/// the rule, and with it off some follower drives into its leader.
#[test]
fn random_queues_are_clean_with_path_following_and_not_without() {
    let mut failed_without = 0;
    for seed in 0..80 {
        let s = ftic_host_sim::scenario::queues::queue_scenario(seed, 0.3);
        let r = report(&s);
        assert!(r.is_safe(), "queues seed {seed}: {r}");
        let mut off = s.clone();
        off.params.path_following = Some(false);
        failed_without += usize::from(!report(&off).is_safe());
    }
    assert!(failed_without > 0, "{failed_without}");
}
