//! What the simulator's sensors see (`docs/PROTOCOL.md` §12, "What the sensors see"): behind
//! a lane's nearest cars, every car a rule of the core may act on — cars inside, lit cars, cars
//! near their line.

use ftic_core::junction::geometry::{Arm, Turn};
use ftic_core::{Params, Route};
use ftic_host_sim::check::sight::SightRun;
use ftic_host_sim::senses::sensors::SensorConfig;
use ftic_host_sim::{run, RunReport, Scenario};

/// Six cars standing at arm 1's line — the front one going straight, the others turning left —
/// and a car on arm 2 turning right into the same outgoing lane, 48 m out at 6 m/s, no radio,
/// sensors that see one car per lane. With only the lane's nearest car seen (the straight car
/// inside), the car turning right committed into the first left-turner behind it: this run
/// collided before the sensors showed every car a rule may act on (`sight-1420` of the
/// `check` grid; 109 collisions over that grid).
fn hidden_left_turner(sensors: Option<u32>) -> Scenario {
    let p = Params::default();
    let run = SightRun {
        lead: Route::with_turn(Arm::A1, Turn::Straight),
        follow: Turn::Left,
        cross: Route::with_turn(Arm::A2, Turn::Right),
        distance_m: 48.0,
        sight: 1,
        silent: true,
    };
    let mut s = run.scenario(1420, &p);
    s.sensors = SensorConfig {
        nearest_per_lane: sensors,
        ..SensorConfig::default()
    };
    s
}

fn report(s: &Scenario) -> RunReport {
    run(s, false).expect("valid scenario").0
}

#[test]
fn a_car_near_its_line_is_seen_behind_the_car_in_front() {
    for sight in [Some(1), Some(2), None, Some(0)] {
        let r = report(&hidden_left_turner(sight));
        assert_eq!(
            (r.collisions, r.rear_end, r.liveness_violations),
            (0, 0, 0),
            "sight {sight:?}"
        );
    }
}
