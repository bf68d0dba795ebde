//! Random scenarios: the sweep's round generator (2–4 cars, random routes, random loss) and a
//! load generator with Poisson arrivals per lane. Both are pure functions of their seed.

use crate::air::radio::{Burst, ChannelConfig, Env};
use crate::car::human::Driver;
use crate::scenario::demand::LaneArrivals;
use crate::scenario::{CarConfig, Scenario};
use rand::seq::SliceRandom;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

fn random_nlane<R: Rng>(choices: &[Vec<u8>], clane: u8, rng: &mut R) -> u8 {
    let to = usize::from(clane)
        .checked_sub(1)
        .and_then(|k| choices.get(k))
        .map_or(&[][..], Vec::as_slice);
    let n = u8::try_from(to.len()).unwrap_or(u8::MAX);
    if n == 0 {
        return 0;
    }
    let k = rng.random_range(1..=n);
    to[usize::from(k - 1)]
}

/// The first lane's middle choice (on the paper's cross `1 → 3`, straight on).
fn first_straight(choices: &[Vec<u8>]) -> (u8, u8) {
    let lane = lanes_with_movements(choices).first().copied().unwrap_or(1);
    let to = &choices
        .get(usize::from(lane) - 1)
        .map_or(&[][..], Vec::as_slice);
    (lane, to.get(to.len() / 2).copied().unwrap_or(0))
}

/// The incoming lanes (numbers from 1) that have a movement.
fn lanes_with_movements(choices: &[Vec<u8>]) -> Vec<u8> {
    (1..=u8::try_from(choices.len()).unwrap_or(u8::MAX))
        .filter(|&k| !choices[usize::from(k - 1)].is_empty())
        .collect()
}

/// A random channel: perfect, bursts shorter and longer than `F`, independent or correlated
/// loss at a random distance scale, or Gilbert–Elliott.
pub fn random_channel<R: Rng>(uids: &[u32], max_failures: u16, rng: &mut R) -> ChannelConfig {
    let f = u32::from(max_failures);
    match rng.random_range(0..6u8) {
        0 => ChannelConfig::Perfect,
        1 | 2 => {
            let n = rng.random_range(1..=uids.len());
            let bursts = (0..n)
                .map(|_| Burst {
                    car: uids[rng.random_range(0..uids.len())],
                    first_slot: rng.random_range(1..=30),
                    len: rng.random_range(0..=2 * f + 3),
                    from: if rng.random_bool(0.3) {
                        Some(uids[rng.random_range(0..uids.len())])
                    } else {
                        None
                    },
                })
                .filter(|b| b.from != Some(b.car))
                .collect();
            ChannelConfig::Bursts { bursts }
        }
        3 => ChannelConfig::Independent {
            env: Some(if rng.random_bool(0.5) {
                Env::Open
            } else {
                Env::Harsh
            }),
            lambda: None,
            bursts: vec![],
        },
        4 => ChannelConfig::Correlated {
            env: Some(if rng.random_bool(0.5) {
                Env::Open
            } else {
                Env::Harsh
            }),
            lambda: Some(rng.random_range(0.0005..0.02)),
            xi: [0.5, 0.7, 0.9][rng.random_range(0..3)],
        },
        _ => ChannelConfig::GilbertElliott {
            p_good_to_bad: rng.random_range(0.01..0.3),
            p_bad_to_good: rng.random_range(0.05..0.5),
            loss_good: rng.random_range(0.0..0.1),
            loss_bad: rng.random_range(0.5..1.0),
        },
    }
}

/// One random round on the paper's cross ([`random_round_on`]).
pub fn random_round(seed: u64) -> Scenario {
    random_round_on(&crate::scenario::seeded::choices(None), seed)
}

/// One random round on a junction whose lanes have `choices` ([`crate::junction::Map::choices`]):
/// 2–4 cars on distinct incoming lanes (on the cross: arms) with random movements, distances,
/// speeds and arrival slots, `F` from {3, 10, 30}, and a [`random_channel`].
pub fn random_round_on(choices: &[Vec<u8>], seed: u64) -> Scenario {
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0x5eed_f71c);
    let mut arms = lanes_with_movements(choices);
    let n = rng.random_range(2..=4usize.min(arms.len()).max(2));
    arms.shuffle(&mut rng);
    let max_failures = [3u16, 10, 30][rng.random_range(0..3)];
    let cars: Vec<CarConfig> = arms
        .iter()
        .take(n)
        .enumerate()
        .map(|(i, &clane)| CarConfig {
            uid: (i as u32 + 1) * 7 + rng.random_range(0..5),
            clane,
            nlane: random_nlane(choices, clane, &mut rng),
            from: None,
            to: None,
            distance_m: rng.random_range(60.0..190.0),
            speed: rng.random_range(6.0..14.0),
            arrival_slot: if rng.random_bool(0.5) {
                1
            } else {
                rng.random_range(1..=40)
            },
            driver: Default::default(),
            clock: Default::default(),
            sensor_fault: Default::default(),
            certificate: Default::default(),
            other_map: false,
        })
        .collect();
    let uids: Vec<u32> = cars.iter().map(|c| c.uid).collect();
    let channel = random_channel(&uids, max_failures, &mut rng);
    Scenario::new(format!("random-{seed}"), cars)
        .with_description("random round")
        .with_seed(seed)
        .with_max_slots(3000)
        .with_max_failures(max_failures)
        .with_channel(channel)
}

/// A human driver's model drawn uniformly from the three, or from the two that yield once
/// `constant_left` is false (at most one constant-speed driver per scenario: two of them on
/// conflicting arms collide whatever the connected cars do); drawing the constant one clears it.
pub fn human_model(rng: &mut impl Rng, constant_left: &mut bool) -> Driver {
    let models: &[Driver] = if *constant_left {
        &Driver::HUMANS
    } else {
        &Driver::HUMANS[1..]
    };
    let d = models[rng.random_range(0..models.len())];
    *constant_left &= d != Driver::Constant;
    d
}

/// Makes a share of `s`'s cars human drivers without V2V ([`crate::car::human`]), drawn from
/// `seed`: each car independently with probability `share`, and at least one when `share > 0`.
/// Models are drawn uniformly from the three; at most one constant-speed driver per scenario
/// (two of them on conflicting arms collide whatever the connected cars do), and none when
/// `constant` is false.
pub fn with_unconnected(mut s: Scenario, share: f64, constant: bool, seed: u64) -> Scenario {
    if share <= 0.0 || s.cars.is_empty() {
        return s;
    }
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0x6d1e_d7a1);
    let n = s.cars.len();
    let forced = rng.random_range(0..n);
    let mut constant_left = constant;
    for (i, c) in s.cars.iter_mut().enumerate() {
        if i != forced && !rng.random_bool(share.min(1.0)) {
            continue;
        }
        c.driver = human_model(&mut rng, &mut constant_left);
    }
    s.name = format!("{}-mixed", s.name);
    s.description = format!("{}, {:.0} % without V2V", s.description, 100.0 * share);
    s
}

/// Calls `draw` on every connected car of `s` with probability `share`, and on one of them
/// chosen at random in any case, drawing from `rng` car by car; then marks the scenario's name
/// (`-{tag}`) and description (`{share} % of connected cars with {what}`). Does nothing if
/// `share <= 0` or no car is connected. The fault injectors of the sweeps use it
/// ([`crate::scenario::fault_injection`]).
pub fn draw_for_connected(
    s: &mut Scenario,
    share: f64,
    rng: &mut ChaCha8Rng,
    (tag, what): (&str, &str),
    mut draw: impl FnMut(&mut CarConfig, &mut ChaCha8Rng),
) {
    let connected: Vec<usize> = (0..s.cars.len())
        .filter(|&i| s.cars[i].driver.is_connected())
        .collect();
    if share <= 0.0 || connected.is_empty() {
        return;
    }
    let forced = connected[rng.random_range(0..connected.len())];
    for &i in &connected {
        if i == forced || rng.random_bool(share.min(1.0)) {
            draw(&mut s.cars[i], rng);
        }
    }
    s.name = format!("{}-{tag}", s.name);
    s.description = format!(
        "{}, {:.0} % of connected cars with {what}",
        s.description,
        100.0 * share
    );
}

/// [`poisson_traffic_on`] the paper's cross.
pub fn poisson_traffic(
    seed: u64,
    rate_per_lane: f64,
    duration_s: f64,
    max_failures: u16,
) -> Scenario {
    let c = crate::scenario::seeded::choices(None);
    poisson_traffic_on(&c, seed, rate_per_lane, duration_s, max_failures)
}

/// Load: Poisson arrivals with `rate_per_lane` cars per second on each incoming lane (that has
/// a movement, of a junction whose lanes have `choices`) over `duration_s`, random movements,
/// 200 m out at 8–14 m/s (a new car waits until its lane's entry is free), and a
/// [`random_channel`].
pub fn poisson_traffic_on(
    choices: &[Vec<u8>],
    seed: u64,
    rate_per_lane: f64,
    duration_s: f64,
    max_failures: u16,
) -> Scenario {
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0x7aff_1c00);
    let mut cars = Vec::new();
    let mut uid = 1u32;
    for clane in lanes_with_movements(choices) {
        // the first car of a lane no earlier than slot 30, as the generator always drew it
        let mut lane = LaneArrivals::new(rate_per_lane, duration_s, 30);
        while let Some(slot) = lane.next_slot(&mut rng) {
            cars.push(CarConfig {
                uid,
                clane,
                nlane: random_nlane(choices, clane, &mut rng),
                from: None,
                to: None,
                distance_m: 200.0,
                speed: rng.random_range(8.0..14.0),
                arrival_slot: slot,
                driver: Default::default(),
                clock: Default::default(),
                sensor_fault: Default::default(),
                certificate: Default::default(),
                other_map: false,
            });
            uid += 1;
        }
    }
    if cars.is_empty() {
        let (clane, nlane) = first_straight(choices);
        cars.push(CarConfig {
            uid: 1,
            clane,
            nlane,
            from: None,
            to: None,
            distance_m: 200.0,
            speed: 12.0,
            arrival_slot: 1,
            driver: Default::default(),
            clock: Default::default(),
            sensor_fault: Default::default(),
            certificate: Default::default(),
            other_map: false,
        });
    }
    let uids: Vec<u32> = cars.iter().map(|c| c.uid).collect();
    let channel = random_channel(&uids, max_failures, &mut rng);
    let last = cars.iter().map(|c| c.arrival_slot).max().unwrap_or(1);
    Scenario::new(format!("traffic-{seed}"), cars)
        .with_description(format!(
            "Poisson arrivals, {rate_per_lane} cars/s per lane for {duration_s} s"
        ))
        .with_seed(seed)
        .with_max_slots(last + 6000)
        .with_max_failures(max_failures)
        .with_channel(channel)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn generators_are_valid_and_deterministic() {
        for seed in 0..200 {
            let a = random_round(seed);
            a.validate().unwrap();
            assert_eq!(a, random_round(seed));
            assert!((2..=4).contains(&a.cars.len()));
        }
        let t = poisson_traffic(3, 0.05, 60.0, 10);
        t.validate().unwrap();
        assert_eq!(t, poisson_traffic(3, 0.05, 60.0, 10));
        assert!(t.cars.len() > 4);
    }
}
