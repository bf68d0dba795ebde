//! Random queue scenarios, and shrinking a failing one (`ftic-sim sweep --queues`,
//! docs/ROBUSTNESS.md): two to four arms with one to four cars each, every car on a route of its
//! own (followers turn differently from their leaders), queued close or far, at rest or at speed,
//! arriving together or later, a share of them human drivers of every model, over a perfect, a
//! lossy or no radio. Each draw comes from the seed; the same seed gives the same scenario.
//!
//! Inside the assumptions of use (docs/ROBUSTNESS.md) and nothing more: at most one
//! constant-speed human per scenario (two of them on conflicting arms collide whatever the
//! connected cars do), every car starts where it can still stop before its line at a human's
//! comfortable braking, a car that arrives later comes from 60 m or more, and every car starts
//! where it can still stop behind the car ahead (the world's entry rule holds back a car whose
//! start is not free).

use crate::air::radio::Radio;
use crate::car::human::{Driver, HUMAN_BRAKE};
use crate::scenario::traffic::random_channel;
use crate::scenario::{CarConfig, Scenario};
use rand::seq::SliceRandom;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Slots a queue scenario runs (300 s): every car must have crossed by then.
pub const QUEUE_SLOTS: u32 = 3000;

/// One random queue scenario for `seed`, with each car a human driver with probability
/// `humans` (at most one of them at constant speed).
pub fn queue_scenario(seed: u64, humans: f64) -> Scenario {
    queue_scenario_on(&crate::scenario::seeded::choices(None), seed, humans)
}

/// [`queue_scenario`] on a junction whose incoming lanes have `choices`
/// ([`crate::junction::Map::choices`]): queues on two to four of its incoming lanes (on the cross
/// its arms), each car's movement drawn from its lane's.
pub fn queue_scenario_on(choices: &[Vec<u8>], seed: u64, humans: f64) -> Scenario {
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0x9e3e_5c0e);
    let mut arms: Vec<u8> = (1..=u8::MAX)
        .zip(choices)
        .filter(|(_, to)| !to.is_empty())
        .map(|(k, _)| k)
        .collect();
    arms.shuffle(&mut rng);
    let n_arms = rng
        .random_range(2..=4usize.min(arms.len()).max(2))
        .min(arms.len());
    let max_failures = [3u16, 10, 30][rng.random_range(0..3)];
    let mut cars = Vec::new();
    let mut constant_left = true;
    for &arm in &arms[..n_arms] {
        let arrival = if rng.random_bool(0.6) {
            1
        } else {
            rng.random_range(1..=80)
        };
        // a car that arrives later comes from beyond the sensors' view of a queue
        let mut distance = if arrival == 1 {
            rng.random_range(3.0..120.0)
        } else {
            rng.random_range(60.0..120.0)
        };
        for _ in 0..rng.random_range(1..=4usize) {
            let to = &choices[usize::from(arm - 1)];
            let nlane = to[rng.random_range(0..to.len())];
            let speed = if rng.random_bool(0.2) {
                0.0
            } else {
                // no car appears where it could not stop before its line any more
                let stoppable = (2.0 * HUMAN_BRAKE * (distance - 3.0f64).max(0.0)).sqrt();
                rng.random_range(1.0..14.0f64).min(stoppable)
            };
            let uid = cars.len() as u32 + 1;
            let mut car = CarConfig::new(uid, arm, nlane, distance, speed);
            car.arrival_slot = arrival;
            if rng.random_bool(humans.clamp(0.0, 1.0)) {
                car.driver = crate::scenario::traffic::human_model(&mut rng, &mut constant_left);
                // a human's speed of choice is at least 1 m/s
                car.speed = car.speed.max(1.0);
            }
            cars.push(car);
            distance += rng.random_range(6.0..40.0);
        }
    }
    let uids: Vec<u32> = cars.iter().map(|c| c.uid).collect();
    let channel = match rng.random_range(0..4) {
        0 => Radio::Silent.channel(),
        1 => random_channel(&uids, max_failures, &mut rng),
        _ => Radio::Perfect.channel(),
    };
    Scenario::new(format!("queues-{seed}"), cars)
        .with_description(format!(
            "random queues on {n_arms} arms, {:.0} % human drivers",
            100.0 * humans
        ))
        .with_seed(seed)
        .with_max_slots(QUEUE_SLOTS)
        .with_max_failures(max_failures)
        .with_channel(channel)
}

/// The smallest scenario found that still `fails`, starting from `s` (which must): greedily
/// drops cars, makes humans connected, removes clock and sensor faults, makes the radio
/// perfect and rounds distances and speeds, keeping each change that still fails, until none
/// does (at most `max_tries` runs of `fails`).
pub fn shrink(s: &Scenario, fails: &dyn Fn(&Scenario) -> bool, max_tries: usize) -> Scenario {
    let mut best = s.clone();
    let mut tries = 0;
    let mut improved = true;
    while improved && tries < max_tries {
        improved = false;
        for candidate in simpler(&best) {
            if tries >= max_tries {
                break;
            }
            tries += 1;
            if candidate.validate().is_ok() && fails(&candidate) {
                best = candidate;
                improved = true;
                break;
            }
        }
    }
    best.name = format!("{}-shrunk", s.name);
    best
}

/// Every one-step simplification of `s`, the biggest first.
fn simpler(s: &Scenario) -> Vec<Scenario> {
    let mut out = Vec::new();
    if s.cars.len() > 1 {
        for i in 0..s.cars.len() {
            let mut t = s.clone();
            t.cars.remove(i);
            out.push(t);
        }
    }
    if s.channel != Radio::Perfect.channel() {
        let mut t = s.clone();
        t.channel = Radio::Perfect.channel();
        out.push(t);
    }
    for i in 0..s.cars.len() {
        let c = &s.cars[i];
        let mut edits: Vec<CarConfig> = Vec::new();
        if !c.driver.is_connected() {
            edits.push(CarConfig {
                driver: Driver::V2v,
                ..c.clone()
            });
        }
        if !crate::car::clock::ClockFault::is_none(&c.clock) {
            edits.push(CarConfig {
                clock: Default::default(),
                ..c.clone()
            });
        }
        if !crate::senses::sensor_faults::SensorFault::is_none(&c.sensor_fault) {
            edits.push(CarConfig {
                sensor_fault: Default::default(),
                ..c.clone()
            });
        }
        if c.arrival_slot != 1 {
            edits.push(CarConfig {
                arrival_slot: 1,
                ..c.clone()
            });
        }
        if c.distance_m.fract() != 0.0 || c.speed.fract() != 0.0 {
            edits.push(CarConfig {
                distance_m: c.distance_m.round().max(1.0),
                speed: c.speed.round(),
                ..c.clone()
            });
        }
        for e in edits {
            let mut t = s.clone();
            t.cars[i] = e;
            out.push(t);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_same_seed_gives_the_same_queues_and_every_draw_is_valid() {
        for seed in 0..300 {
            let s = queue_scenario(seed, 0.3);
            assert_eq!(s, queue_scenario(seed, 0.3));
            s.validate().unwrap();
            let constant = s.cars.iter().filter(|c| c.driver == Driver::Constant);
            assert!(constant.count() <= 1);
        }
        let lanes = |s: &Scenario| s.cars.iter().map(|c| c.clane).collect::<Vec<_>>();
        assert_ne!(
            lanes(&queue_scenario(1, 0.3)),
            lanes(&queue_scenario(2, 0.3))
        );
    }

    /// Shrinking keeps what makes the predicate fail and drops the rest.
    #[test]
    fn shrinking_finds_the_car_that_fails() {
        let s = (0..)
            .map(|seed| queue_scenario(seed, 0.5))
            .find(|s| s.cars.len() >= 5 && s.cars.iter().any(|c| c.driver == Driver::StopGo))
            .unwrap();
        let fails = |t: &Scenario| t.cars.iter().any(|c| c.driver == Driver::StopGo);
        let small = shrink(&s, &fails, 1000);
        assert_eq!(small.cars.len(), 1);
        assert_eq!(small.cars[0].driver, Driver::StopGo);
        assert_eq!(small.channel, Radio::Perfect.channel());
        assert_eq!(small.cars[0].distance_m.fract(), 0.0);
    }
}
