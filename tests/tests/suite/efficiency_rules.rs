//! The efficiency rules (`docs/PROTOCOL.md` §15, `docs/EFFICIENCY.md`): route-aware SD lets
//! cars whose routes cannot conflict cross together, and the SD-only light ends a round that
//! waits for a car which left V2V for good. Each test shows the rule's effect against the same
//! run with the rule switched off, and that the run stays safe.

use ftic_core::controller::{Event, FallbackReason};
use ftic_host_sim::air::radio::Radio;
use ftic_host_sim::air::radio::{Burst, ChannelConfig};
use ftic_host_sim::report::sweep;
use ftic_host_sim::scenario::demand::Demand;
use ftic_host_sim::scenario::{CarConfig, ParamsOverride};
use ftic_host_sim::{run, RunReport, Scenario};

fn scenario(cars: Vec<CarConfig>, channel: ChannelConfig, params: ParamsOverride) -> Scenario {
    ftic_tests::rule_scenario("efficiency-rule", 3, cars, channel, params)
}

/// Slots in which both cars were inside the intersection at once.
fn together(r: &RunReport, trace: &[ftic_host_sim::world::trace::TraceRecord]) -> usize {
    let inside = |uid: u32| -> std::collections::BTreeSet<u32> {
        trace
            .iter()
            .filter(|t| {
                t.uid == uid && t.x > 0.0 && t.phase == ftic_core::controller::Phase::Crossing
            })
            .map(|t| t.slot)
            .collect()
    };
    let (a, b) = (inside(r.cars[0].uid), inside(r.cars[1].uid));
    a.intersection(&b).count()
}

/// Two cars on opposite arms going straight (COL = ∅) arrive together with no radio: with
/// route-aware SD they cross at the same time; without it the higher arm waits for the lower.
#[test]
fn route_aware_sd_lets_non_conflicting_cars_cross_together() {
    let cars = || {
        vec![
            CarConfig::new(1, 1, 3, 60.0, 12.0),
            CarConfig::new(2, 3, 1, 60.0, 12.0),
        ]
    };
    let with = |on: bool| {
        let s = scenario(
            cars(),
            ChannelConfig::Silent,
            ParamsOverride {
                route_aware_sd: Some(on),
                ..Default::default()
            },
        );
        let (r, trace) = run(&s, true).unwrap();
        assert!(r.is_safe(), "{r}");
        (together(&r, &trace), r)
    };
    let (on, r_on) = with(true);
    let (off, r_off) = with(false);
    assert!(on > 5, "crossed together in {on} slots");
    assert_eq!(off, 0);
    let delay = |r: &RunReport| r.cars.iter().filter_map(|c| c.delay_s).sum::<f64>();
    assert!(delay(&r_on) + 1.0 < delay(&r_off), "{r_on}\n{r_off}");
    // conflicting routes (arm 2 straight crosses arm 1 straight) are still crossed one by one
    let s = scenario(
        vec![
            CarConfig::new(1, 1, 3, 60.0, 12.0),
            CarConfig::new(2, 2, 4, 60.0, 12.0),
        ],
        ChannelConfig::Silent,
        Default::default(),
    );
    let (r, trace) = run(&s, true).unwrap();
    assert!(r.is_safe(), "{r}");
    assert_eq!(together(&r, &trace), 0);
}

/// Three cars; the car on arm 2 loses every frame for long enough to fall back while the other
/// two still negotiate with it. With the SD-only light they leave the doomed round at once
/// (`PeerLeft`) instead of after `F + 1` failures of their own, so the V2V/SD inconsistency
/// window shrinks from `F + 1` slots to one.
#[test]
fn the_sd_only_light_ends_a_round_that_waits_for_a_car_gone_to_sd() {
    let cars = || {
        vec![
            CarConfig::new(1, 1, 3, 120.0, 12.0),
            CarConfig::new(2, 2, 4, 100.0, 12.0),
            CarConfig::new(3, 3, 1, 150.0, 12.0),
        ]
    };
    // car 2 hears nothing for 40 slots from the start: it falls back after F + 1 = 11 slots
    let channel = || ChannelConfig::Bursts {
        bursts: vec![Burst {
            car: 2,
            first_slot: 1,
            len: 40,
            from: None,
        }],
    };
    let with = |on: bool| {
        let s = scenario(
            cars(),
            channel(),
            ParamsOverride {
                max_failures: Some(10),
                sd_only_light: Some(on),
                ..Default::default()
            },
        );
        let (r, trace) = run(&s, true).unwrap();
        assert!(r.is_safe(), "{r}");
        let peer_left = trace
            .iter()
            .filter(|t| {
                t.events
                    .contains(&Event::Fallback(FallbackReason::PeerLeft))
            })
            .count();
        (peer_left, r)
    };
    let (left_on, r_on) = with(true);
    let (left_off, r_off) = with(false);
    assert!(left_on > 0, "{r_on}");
    assert_eq!(left_off, 0);
    // the others leave the round as soon as car 2 shows it left, not F + 1 slots later
    assert!(
        r_on.max_inconsistency_slots < r_off.max_inconsistency_slots,
        "{r_on}\n{r_off}"
    );
    let max_f = |r: &RunReport| {
        r.cars
            .iter()
            .filter(|c| c.uid != 2)
            .map(|c| c.max_f)
            .max()
            .unwrap()
    };
    assert!(max_f(&r_on) < max_f(&r_off));
}

/// Queues: on the benchmark's demand the rules together cut the mean time loss by more than half
/// against the same demand with both switched off, with no collision either way.
#[test]
fn in_queues_the_rules_cut_the_time_loss() {
    let demand = Demand::poisson(0.1, 120.0, 2);
    let on = ftic_tests::queue_loss(&demand, ChannelConfig::Perfect, Default::default());
    let off = ParamsOverride {
        route_aware_sd: Some(false),
        sd_only_light: Some(false),
        ..Default::default()
    };
    let off = ftic_tests::queue_loss(&demand, ChannelConfig::Perfect, off);
    assert!(
        2.0 * on < off,
        "mean loss {on:.1} s with the rules, {off:.1} s without"
    );
}

/// `sweep --demand RATE --radio R` runs exactly the benchmark's ftic cell (the same scenario as
/// `run --demand RATE:SEED:R`), and reports the longest wait next to the mean.
#[test]
fn the_demand_sweep_runs_the_benchmark_demand_and_reports_the_longest_wait() {
    use ftic_host_sim::scenario::seeded::{self, Faults, Kind};
    for radio in [Radio::Perfect, Radio::Harsh, Radio::Silent] {
        let kind = Kind::Demand {
            rate: 0.05,
            radio,
            duration_s: ftic_host_sim::scenario::demand::DURATION_S,
        };
        let s = seeded::scenario(kind, 4);
        let expected = Demand::poisson(0.05, ftic_host_sim::scenario::demand::DURATION_S, 4)
            .scenario(radio.channel(), Default::default());
        assert_eq!(s, expected);
        let row = sweep::run_one(kind, &Faults::NONE, 4);
        assert_eq!(
            (row.collisions, row.rear_end, row.liveness_violations),
            (0, 0, 0)
        );
        assert!(row.cars > 10, "{row:?}");
        assert!(row.max_delay_s >= row.mean_delay_s, "{row:?}");
        let summary = sweep::summarize(std::slice::from_ref(&row));
        assert_eq!(summary.max_delay_s, row.max_delay_s);
    }
    assert!("radio".parse::<Radio>().is_err());
    assert_eq!("harsh".parse::<Radio>().ok(), Some(Radio::Harsh));
}
