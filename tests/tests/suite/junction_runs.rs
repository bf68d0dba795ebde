//! The simulator on any junction (docs/JUNCTIONS.md, "Running a junction"): scenario files name
//! their junction and their cars' lanes; cars drive their movements' paths; the monitor finds a
//! collision in the junction's plane; generated traffic on every junction of the set is safe.

use ftic_host_sim::scenario::seeded::{self, Faults, Kind};
use ftic_host_sim::scenario::Scenario;

/// Two cars on the T-junction's lanes by name: `FROM->TO` in the report, both cross.
const ON_T: &str = r#"
junction = "t"
[params]
signed_frames = false
[[cars]]
uid = 1
from = "win_0"
to = "eout_0"
distance_m = 60.0
speed = 10.0
[[cars]]
uid = 2
from = "sin_0"
to = "wout_0"
distance_m = 62.0
speed = 10.0
"#;

#[test]
fn a_scenario_file_names_its_junction_and_its_lanes() {
    let s = Scenario::from_toml(ON_T).unwrap();
    let (r, _) = ftic_host_sim::run(&s, false).unwrap();
    let routes: Vec<&str> = r.cars.iter().map(|c| c.route.as_str()).collect();
    assert_eq!(routes, ["win_0->eout_0", "sin_0->wout_0"]);
    assert!(r.is_safe(), "{r:?}");
    assert!(r.cars.iter().all(|c| c.crossed_slot.is_some()), "{r:?}");
    // numbers name the lanes too, in the junction's order (`ftic-sim junction t`)
    let by_number = ON_T
        .replace("from = \"win_0\"\nto = \"eout_0\"", "clane = 3\nnlane = 2")
        .replace("from = \"sin_0\"\nto = \"wout_0\"", "clane = 1\nnlane = 3");
    let (n, _) = ftic_host_sim::run(&Scenario::from_toml(&by_number).unwrap(), false).unwrap();
    assert_eq!(n, r);
}

#[test]
fn a_lane_the_junction_lacks_is_named() {
    let bad = |from: &str, to: &str| {
        let text = ON_T.replacen(from, to, 1);
        let e = Scenario::from_toml(&text).unwrap_err();
        (e.field, e.message)
    };
    let (field, message) = bad("from = \"win_0\"", "from = \"nin_0\"");
    assert_eq!(field, "cars[0].from");
    assert!(message.contains("sin_0, ein_0, win_0"), "{message}");
    let (field, message) = bad("to = \"eout_0\"", "to = \"wout_0\"");
    assert_eq!(
        (field.as_str(), message.contains("no movement")),
        ("cars[0].to", true),
        "{message}"
    );
    let (field, message) = bad("from = \"win_0\"", "clane = 4\nfrom = \"win_0\"");
    assert_eq!(field, "cars[0].clane", "{message}");
    let (field, message) = bad("from = \"win_0\"\nto = \"eout_0\"", "clane = 4\nnlane = 1");
    assert_eq!(field, "cars[0].clane");
    assert!(message.contains("1..=3"), "{message}");
    let (field, message) = bad("junction = \"t\"", "junction = \"no-such.net.xml\"");
    assert_eq!(field, "junction", "{message}");
    // a blind sensor names a lane of the junction
    let blind = ON_T.replacen(
        "speed = 10.0",
        "speed = 10.0\nsensor_fault = { kind = \"blind\", arm = 4 }",
        1,
    );
    assert_eq!(
        Scenario::from_toml(&blind).unwrap_err().field,
        "cars[0].sensor_fault.arm"
    );
}

/// Two human drivers at constant speed on crossing movements of the T (the main road's
/// eastbound through movement and the stem's left turn) that meet in the junction: the monitor
/// sees the collision in the junction's plane; half a second later the stem car passes behind.
#[test]
fn the_monitor_finds_a_collision_on_the_junctions_paths() {
    let crash = |stem_distance: f64| {
        let text = ON_T
            .replace("speed = 10.0\n", "speed = 10.0\ndriver = \"constant\"\n")
            .replace("distance_m = 60.0", "distance_m = 30.0")
            .replace(
                "distance_m = 62.0",
                &format!("distance_m = {stem_distance}"),
            );
        let s = Scenario::from_toml(&text).unwrap().with_max_slots(400);
        ftic_host_sim::run(&s, false).unwrap().0.collisions
    };
    assert_eq!(crash(35.0), 1);
    assert_eq!(crash(50.0), 0);
}

/// Generated traffic on every junction of the set, in small: Poisson traffic at 0.1 cars/s per
/// lane (60 s, random channels) and random queues with human drivers; no collision, no rear-end
/// contact, no liveness violation, no disagreement. The figures of docs/JUNCTIONS.md come from
/// the sweeps the doc names.
#[test]
fn generated_traffic_on_every_junction_of_the_set_is_safe() {
    for name in ["t", "cross2", "five"] {
        let faults = Faults {
            junction: Some(name.into()),
            ..Faults::NONE
        };
        faults.validate().unwrap();
        for (kind, seed) in [
            (Kind::Traffic(0.1), 1),
            (Kind::Queues(0.3), 2),
            (Kind::Rounds, 3),
        ] {
            let s = seeded::scenario_with(kind, &faults, seed);
            assert_eq!(s.junction.as_deref(), Some(name));
            let (r, _) = ftic_host_sim::run(&s, false).unwrap();
            assert!(r.is_safe(), "{name} {kind:?} {seed}: {r:?}");
            assert_eq!(r.liveness_violations, 0, "{name} {kind:?}");
        }
    }
}

/// The simulator grids of `ftic-sim check --junction` on the T (a slice of each; the CLI runs
/// them whole, docs/JUNCTIONS.md): the mixed-traffic, clock, map and standing-humans grids end with every car
/// across and no collision, contact or disagreement, and so does the one-channel sensor grid —
/// with confirmed tracks (`Rules::confirmed_tracks`, docs/PROTOCOL.md §12); without, its
/// phantom cases leave cars standing on a junction's longer paths.
#[test]
fn the_simulator_grids_hold_on_a_junction() {
    use ftic_host_sim::check::{
        channel, clock, follow, grid::GridReport, map, mixed, parts::Site, route, sensor,
    };
    let site = Site::on("t").unwrap();
    let p = ftic_core::Params::unsigned().with_max_failures(3);
    let slice = |g: Vec<Scenario>, every: usize| -> Vec<Scenario> {
        assert!(g.iter().all(|s| s.junction.as_deref() == Some("t")));
        g.into_iter().step_by(every).collect()
    };
    for (name, g) in [
        ("mixed", slice(mixed::grid_on(&site, &p), 29)),
        ("clock", slice(clock::grid_on(&site, &p), 113)),
        ("maps", slice(map::grid_on(&site, &p), 3)),
        ("channels", slice(channel::grid_on(&site, &p, 2), 13)),
        ("routes", slice(route::grid_on(&site, &p), 97)),
        ("follow", slice(follow::grid_on(&site, &[1, 2, 3], &p), 5)),
        ("sensors", slice(sensor::grid_on(&site, &p), 11)),
        ("standing", slice(mixed::standing_grid_on(&site, &p), 7)),
    ] {
        let r = GridReport::run(&g);
        assert!(r.runs >= 60, "{name}: {r}");
        assert_eq!(r.violations(), 0, "{name}: {r}");
    }
    let mut unconfirmed = p;
    unconfirmed.rules.confirmed_tracks = false;
    let r = GridReport::run(&slice(sensor::grid_on(&site, &unconfirmed), 11));
    assert_eq!(
        (r.collisions, r.rear_end, r.disagreements),
        (0, 0, 0),
        "sensors, unconfirmed: {r}"
    );
    assert!(r.liveness_violations > 0, "sensors, unconfirmed: {r}");
    // the channel grid can fail on a junction: with one sensor channel a stuck or blind sensor
    // is the car's whole view, and it collides; the second channel is what passes it
    let one = GridReport::run(&slice(channel::grid_on(&site, &p, 1), 13));
    assert!(one.collisions > 0, "channels, one: {one}");
}

/// Past its path a car is on its outgoing lane, before its line on its incoming lane — SUMO's
/// lane shapes, not the path's last segment drawn on: on `five` the straight extension of
/// `din_0 -> gout_0` drifted 1.6 m in 5 m towards `gin_0`, and the monitor saw a car leaving
/// touch one entering beside it (seed 76690 of the sweep below; 1 collision in 100 000 runs).
#[test]
fn cars_off_the_junction_are_on_their_lanes() {
    use ftic_host_sim::car::way::Way;
    use ftic_host_sim::junction::plane::Plane;
    let map = ftic_host_sim::junction::builtin("five").unwrap().unwrap();
    let plane = Plane::of(&map).unwrap();
    let p = ftic_core::Params::default();
    for (k, m) in map.movements.iter().enumerate() {
        let id = map.junction.movement_id(k).unwrap();
        let way = Way::new(&map.junction, id, false).unwrap();
        let (from, to) = (map.lane(m.from).unwrap(), map.lane(m.to).unwrap());
        let on = |lane: &ftic_host_sim::junction::MapLane, s: f64| {
            let (x, y) = plane.point(&way, s, &p);
            lane.shape.as_ref().unwrap().distance_to([x, y])
        };
        for d in [1.0, 5.0, 10.0] {
            assert!(
                on(to, f64::from(way.path_m) + d) < 0.05,
                "{} {d} m out",
                from.name
            );
            assert!(on(from, -d) < 0.05, "{} {d} m before", from.name);
        }
    }
    let faults = Faults {
        junction: Some("five".into()),
        clock: 0.25,
        sensors: 0.25,
        signed: Some(false),
        ..Faults::NONE
    };
    let s = seeded::scenario_with(Kind::MixedRounds(0.25), &faults, 76690);
    let (r, _) = ftic_host_sim::run(&s, false).unwrap();
    assert!(r.is_safe(), "{r:?}");
}

/// On a junction too it is the path-following rule (PROTOCOL §17) that keeps a follower off a
/// slow leader of its own lane inside the junction: without it a slice of the grid on `t`
/// collides or runs into its leader.
#[test]
fn path_following_keeps_a_follower_off_its_leader_on_a_junction() {
    use ftic_host_sim::check::{follow, grid::GridReport, parts::Site};
    let site = Site::on("t").unwrap();
    let on = ftic_core::Params::unsigned();
    let off = ftic_core::Params {
        rules: ftic_core::Rules {
            path_following: false,
            ..on.rules
        },
        ..on
    };
    let slice = |p: &ftic_core::Params| -> Vec<Scenario> {
        follow::grid_on(&site, &[1, 2, 3], p)
            .into_iter()
            .step_by(7)
            .collect()
    };
    let with = GridReport::run(&slice(&on));
    assert_eq!(with.violations(), 0, "{with}");
    let without = GridReport::run(&slice(&off));
    assert!(without.collisions + without.rear_end > 0, "{without}");
}
