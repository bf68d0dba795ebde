//! Faults beyond the paper's model, drawn into a generated scenario (the sweeps' `--clock-faults`
//! and `--sensor-faults`): which connected cars get one, from the run's seed. The fault models
//! themselves are [`crate::car::clock`] and [`crate::senses::sensor_faults`]; this module is what ties them to
//! a [`Scenario`], so that those modules need not know scenarios.

use crate::car::clock;
use crate::scenario::traffic::draw_for_connected;
use crate::scenario::Scenario;
use crate::senses::sensor_faults::{self, SensorFaultKind};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// `s` with a random clock fault ([`clock::random_fault`]) on each connected car with probability
/// `share`, drawn from `seed`; at least one car has one if `share > 0`.
pub fn clock_faults(mut s: Scenario, share: f64, seed: u64) -> Scenario {
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0xC10C_FA17);
    let mark = ("clock", "a clock fault");
    draw_for_connected(&mut s, share, &mut rng, mark, |c, rng| {
        c.clock = clock::random_fault(rng)
    });
    s
}

/// `s` with a random sensor fault ([`sensor_faults::random_fault`], of `kind` only if given) on each connected
/// car with probability `share`, drawn from `seed`; at least one car has one if `share > 0`.
pub fn sensor_faults(
    mut s: Scenario,
    share: f64,
    kind: Option<SensorFaultKind>,
    seed: u64,
) -> Scenario {
    let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0x5E45_FA17);
    let mark = ("sensors", "a sensor fault");
    let map = s.map().ok();
    let lanes = map.as_ref().map_or(4, |m| {
        u8::try_from(m.junction.incoming().len()).unwrap_or(u8::MAX)
    });
    draw_for_connected(&mut s, share, &mut rng, mark, |c, rng| {
        let own = map
            .as_ref()
            .and_then(|m| {
                let mv = crate::scenario::lanes::movement(m, c).ok()?;
                Some(m.junction.movement(mv)?.from().index() + 1)
            })
            .unwrap_or(c.clane);
        c.sensor_fault = sensor_faults::random_fault(rng, (own, lanes), kind)
    });
    s
}
