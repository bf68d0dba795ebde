//! The pipelining rules (`docs/PROTOCOL.md` §15.3–§15.5, `docs/EFFICIENCY.md`): timed clearance
//! starts a waiting car while a conflicting car is still leaving their collision area, yield to
//! SD lets a car that V2V makes wait cross by the SD rule, and the member of a lane is never a car
//! that crossed before its round. Each test shows the rule's effect against the same run with it
//! switched off, and that the run stays safe.

use ftic_core::controller::{Event, Mode, Phase};
use ftic_core::junction::geometry::{Arm, Turn};
use ftic_core::junction::view::JunctionView;
use ftic_core::Route;
use ftic_host_sim::air::radio::ChannelConfig;
use ftic_host_sim::scenario::demand::Demand;
use ftic_host_sim::scenario::{CarConfig, ParamsOverride};
use ftic_host_sim::world::trace::TraceRecord;
use ftic_host_sim::{run, Scenario};

fn scenario(cars: Vec<CarConfig>, channel: ChannelConfig, params: ParamsOverride) -> Scenario {
    ftic_tests::rule_scenario("pipelining", 5, cars, channel, params)
}

/// The first slot in which car `uid` is in `phase`.
fn first_in(trace: &[TraceRecord], uid: u32, phase: Phase) -> Option<&TraceRecord> {
    trace.iter().find(|t| t.uid == uid && t.phase == phase)
}

/// Car 2 stands at its line on arm 2 (straight); car 1 (arm 1, straight, crossing its path)
/// is inside at 8 m/s, its rear 1 m into their collision area. With timed clearance every
/// commit rule of the core lets car 2 go (car 1 surely leaves before car 2 can get there);
/// without it, or with a car standing just past the intersection in front of car 1 (car
/// following may stop car 1 inside), none does.
#[test]
fn timed_clearance_starts_a_waiting_car_while_the_other_still_leaves() {
    use ftic_core::alg::timed_clearance::Reach;
    use ftic_core::perceive::sensor::{DetectedCar, Light, Zone};
    use ftic_core::perceive::tracks::TrackMap;
    use ftic_core::{alg::guard, alg::sd, LaneSet, Params};
    let (own, other) = (
        Route::with_turn(Arm::A2, Turn::Straight),
        Route::with_turn(Arm::A1, Turn::Straight),
    );
    let p = Params::default();
    let col = own.col(other);
    let entry = other.col_entry(col, p.vehicle.lane_width_m).unwrap();
    // car 1's front 1 m + one car length past its entry into COL: its rear 1 m in
    let inside = DetectedCar {
        track: 1,
        lane: Arm::A1.in_lane(),
        distance_m: -(entry + 1.0 + p.vehicle.car_length_m),
        speed: 8.0,
        zone: Zone::Inside,
        light: Light::Crossing,
        indicator: Some(Turn::Straight),
    };
    // a car that went the same way before, standing 3 m past the intersection
    let stalled = DetectedCar {
        track: 2,
        distance_m: -(other.path_length(p.vehicle.lane_width_m) + 3.0 + p.vehicle.car_length_m),
        speed: 0.0,
        zone: Zone::Exited,
        ..inside
    };
    let at_line = Reach {
        front_m: -1.5,
        speed: 0.1,
    };
    let tracks = TrackMap::default();
    let view = &JunctionView::cross(own, p.vehicle.lane_width_m);
    let member = ftic_core::junction::cross::movement(other);
    let clear = |others: &[DetectedCar], p: &Params| {
        [
            sd::sd_clear(view, &at_line, others, p),
            guard::v2v_clear(view, &at_line, LaneSet::EMPTY, &tracks, others, p),
            guard::member_cleared(view, &at_line, member, &tracks, others, p),
        ]
    };
    assert_eq!(clear(&[inside], &p), [true; 3]);
    let off = Params {
        rules: ftic_core::Rules {
            timed_clearance: false,
            ..p.rules
        },
        ..p
    };
    assert_eq!(clear(&[inside], &off), [false; 3]);
    assert_eq!(clear(&[inside, stalled], &p), [false; 3]);
    // the car ahead far down the road changes nothing
    let far = DetectedCar {
        distance_m: stalled.distance_m - 150.0,
        ..stalled
    };
    assert_eq!(clear(&[inside, far], &p), [true; 3]);
}

/// A round of two cars on crossing routes (H1→H4 and H2→H3); car 2 gets no priority. With
/// yield to SD it commits by the SD rule straight from `Yield`, as soon as car 1's rear has left
/// their collision area (its light shows it decided, so every other car's SD rule gives it
/// precedence near its line); without it, it first waits for car 1 to leave the intersection and
/// is released (Alg. 2b), and commits later.
#[test]
fn yield_to_sd_lets_a_car_without_priority_cross_by_the_sd_rule() {
    let with = |on: bool| {
        let s = scenario(
            vec![
                CarConfig::new(1, 1, 4, 80.0, 12.0),
                CarConfig::new(2, 2, 3, 84.0, 12.0),
            ],
            ChannelConfig::Perfect,
            ParamsOverride {
                yield_to_sd: Some(on),
                // the paper's proceed rule, under which car 2 gets no priority (PROTOCOL §18)
                follow_in_order: Some(false),
                ..Default::default()
            },
        );
        let (r, trace) = run(&s, true).unwrap();
        assert!(r.is_safe(), "{r}");
        let mine: Vec<&TraceRecord> = trace.iter().filter(|t| t.uid == 2).collect();
        assert!(mine.iter().any(|t| t.phase == Phase::Yield), "car 2 yields");
        let commit = mine
            .iter()
            .position(|t| t.events.contains(&Event::Commit(Mode::Sd)))
            .unwrap();
        let released = mine[..=commit]
            .iter()
            .any(|t| t.events.contains(&Event::Released));
        (mine[commit].slot, mine[commit - 1].phase, released)
    };
    let (on, before_on, released_on) = with(true);
    let (off, _, released_off) = with(false);
    assert_eq!((before_on, released_on), (Phase::Yield, false));
    assert!(released_off);
    assert!(on < off, "commit in slot {on} with the rule, {off} without");
}

/// Queues: on the benchmark's demand at 0.2 cars/s per lane (120 s of it), each rule cuts the mean time
/// loss against the same demand with it switched off (timed clearance with no radio, yield to
/// SD over a perfect channel), with no collision and no rear-end contact either way.
#[test]
fn in_queues_each_pipelining_rule_cuts_the_time_loss() {
    let demand = Demand::poisson(0.2, 120.0, 0);
    let mean_loss = |channel, params| ftic_tests::queue_loss(&demand, channel, params);
    // yield to SD acts on cars a round gives no priority: the paper's proceed rule makes them
    // (with follow in order every member proceeds, PROTOCOL §18)
    let off = |timed, yielding| ParamsOverride {
        timed_clearance: Some(timed),
        yield_to_sd: Some(yielding),
        follow_in_order: Some(false),
        ..Default::default()
    };
    let timed = (
        mean_loss(ChannelConfig::Silent, off(true, true)),
        mean_loss(ChannelConfig::Silent, off(false, true)),
    );
    assert!(1.2 * timed.0 < timed.1, "no radio: {timed:?}");
    let yielding = (
        mean_loss(ChannelConfig::Perfect, off(true, true)),
        mean_loss(ChannelConfig::Perfect, off(true, false)),
    );
    assert!(
        1.2 * yielding.0 < yielding.1,
        "perfect channel: {yielding:?}"
    );
}

/// Follow in order (PROTOCOL §18): in a saturated queue, a car that MAINCTRL would make wait for
/// an exit follows the earlier conflicting members instead, and the perfect channel serves the
/// queue faster (docs/EFFICIENCY.md: 1 804 against 1 640 cars/h at 0.2 over 300 s).
#[test]
fn in_queues_following_in_order_cuts_the_time_loss() {
    let demand = Demand::poisson(0.2, 300.0, 0);
    let mean_loss = |channel, params| ftic_tests::queue_loss(&demand, channel, params);
    let rule = |on| ParamsOverride {
        follow_in_order: Some(on),
        ..Default::default()
    };
    let (on, off) = (
        mean_loss(ChannelConfig::Perfect, rule(true)),
        mean_loss(ChannelConfig::Perfect, rule(false)),
    );
    assert!(
        1.2 * on < off,
        "perfect channel: with {on} s, without {off} s"
    );
}

/// Found by the pipeline grid of `ftic-sim check`: two cars that appear standing near their
/// lines on arms 1 and 2, every frame lost. In slot 1 both start a round; the car on arm 1 is
/// 3 m out, outside the claim distance the other car's SD rule checks, but its first estimate
/// is still wide enough that it stands at its decision point. Had it left the round for the SD
/// rule there, both would have committed in slot 1 and collided; yield to SD lets a car commit by
/// SD only when every other car surely sees it claiming (`docs/PROTOCOL.md` §15.4).
#[test]
fn a_car_leaves_v2v_for_sd_only_where_others_see_it_claim() {
    let s = scenario(
        vec![
            CarConfig::new(1, 2, 4, 1.5, 0.0),
            CarConfig::new(2, 3, 4, 50.0, 10.0),
            CarConfig::new(3, 1, 4, 3.0, 0.0),
        ],
        ChannelConfig::Silent,
        Default::default(),
    );
    let (r, trace) = run(&s, true).unwrap();
    assert!(r.is_safe(), "{r}");
    assert_eq!(r.liveness_violations, 0, "{r}");
    let commits: Vec<u32> = [1, 3]
        .iter()
        .map(|&u| first_in(&trace, u, Phase::Crossing).unwrap().slot)
        .collect();
    assert_ne!(commits[0], commits[1], "{commits:?}");
}
