//! Outside the paper's model: cars without V2V next to connected ones (`ftic_core::alg::mixed`,
//! `docs/PROTOCOL.md` §10, `docs/ROBUSTNESS.md` "Outside the model"), a monitor that checks the
//! continuous motion, and a load generator that does not spawn cars on top of a queue.

use ftic_host_sim::car::human::Driver;
use ftic_host_sim::scenario::seeded::{self, Kind};
use ftic_host_sim::scenario::{CarConfig, ParamsOverride};
use ftic_host_sim::{run, Scenario};

fn car(uid: u32, clane: u8, nlane: u8, distance_m: f64, driver: Driver) -> CarConfig {
    CarConfig {
        driver,
        ..CarConfig::new(uid, clane, nlane, distance_m, 12.0)
    }
}

/// The case: a connected car on arm 1 and a constant-speed human on arm 2 arriving
/// within ±10 m of it, over 20 seeds each.
fn human_on_the_higher_arm(mixed_traffic: bool) -> (usize, usize, usize) {
    let (mut collisions, mut liveness, mut runs) = (0, 0, 0);
    for seed in 1..=20u64 {
        for offset in [-10.0, -6.0, -2.0, 0.0, 2.0, 6.0, 10.0] {
            let s = Scenario::new(
                "mixed",
                vec![
                    car(1, 1, 3, 140.0, Driver::V2v),
                    car(2, 2, 4, 140.0 + offset, Driver::Constant),
                ],
            )
            .with_seed(seed)
            .with_max_slots(1500)
            .with_params(ParamsOverride {
                mixed_traffic: Some(mixed_traffic),
                ..Default::default()
            });
            let (r, _) = run(&s, false).unwrap();
            collisions += r.collisions;
            liveness += r.liveness_violations;
            runs += 1;
        }
    }
    (runs, collisions, liveness)
}

#[test]
fn a_car_without_v2v_on_a_higher_arm_is_waited_for() {
    let (runs, collisions, liveness) = human_on_the_higher_arm(true);
    assert_eq!((collisions, liveness), (0, 0), "of {runs} runs");
    // without the rule (the paper's model) the connected car commits in front of it
    let (_, collisions, _) = human_on_the_higher_arm(false);
    assert!(collisions > 0);
}

fn assert_safe(s: &Scenario) {
    let (r, _) = run(s, false).unwrap();
    assert!(r.is_safe(), "{}: {r}", s.name);
}

/// Random rounds with at least one car without V2V (any model, any arm, any relative timing);
/// CI runs 10 000 of them through `ftic-sim sweep --unconnected 0.25`.
#[test]
fn mixed_rounds_are_safe_and_live() {
    for seed in 1..=200 {
        assert_safe(&seeded::scenario(Kind::MixedRounds(0.25), seed));
    }
}

/// A human queued behind a standing connected car cannot arrive first: before the "held" rule
/// four connected cars at the four lines waited for the humans behind each other for good.
#[test]
fn humans_queued_behind_connected_cars_do_not_deadlock() {
    assert_safe(&seeded::scenario(
        Kind::MixedTraffic {
            rate: 0.1,
            unconnected: 0.25,
        },
        1,
    ));
}

/// A human queued behind a connected car that another car counted as held: route-aware SD let
/// that connected car enter beside a committed car whose route it cannot conflict with, and the
/// human following it turned across that car (1 collision before `ftic_core::alg::holding`'s release
/// and precedence rules, checked by reverting them; shrunk from a random queue with faults).
#[test]
fn a_held_human_is_not_released_into_a_committed_car() {
    let s =
        Scenario::from_toml(include_str!("../../scenarios/holder-releases-human.toml")).unwrap();
    let (r, _) = run(&s, false).unwrap();
    assert!(r.is_safe(), "{r}");
    assert!(r.cars.iter().all(|c| c.crossed_slot.is_some()), "{r}");
}

/// Two humans of an all-way stop started one slot apart (the second saw the first still
/// standing): the one who left its wait keeps its turn until it is through.
#[test]
fn humans_keep_their_turn_at_an_all_way_stop() {
    assert_safe(&seeded::scenario(Kind::MixedRounds(0.25), 19));
}

/// Eight cars scheduled at the same place and slot: they enter one by one as the lane's entry
/// frees, without contact (before: accepted, 28 rear-end contacts, exit 0).
#[test]
fn cars_scheduled_on_top_of_each_other_enter_one_by_one() {
    let mut s = Scenario::builtin("fig6a").unwrap();
    s.cars = (1..=8)
        .map(|uid| car(uid, 1, 3, 150.0, Driver::V2v))
        .collect();
    s.max_slots = 3000;
    let (r, _) = run(&s, false).unwrap();
    assert!(r.is_safe(), "{r}");
    let crossed: Vec<u32> = r.cars.iter().filter_map(|c| c.crossed_slot).collect();
    assert_eq!(crossed.len(), 8);
    assert!(crossed.windows(2).all(|w| w[0] < w[1]), "{crossed:?}");
}
