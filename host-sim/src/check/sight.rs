//! The sensor-sight part of `ftic-sim check` (`docs/PROTOCOL.md` §12, "What the sensors see"):
//! a queue longer than the sensors see per lane, against a car on another arm at every relative
//! timing. For every ordered pair of routes from two arms, a queue of [`QUEUE`] connected cars
//! standing 2 m apart at the first route's line (that route first, the others all turning one
//! way: each turn), sensors that see [`SIGHTS`] cars per lane (and behind them every car a rule
//! may act on), no radio and a perfect channel, the crossing car at 6 m/s from 20 m to 97 m out
//! in 7 m steps: one run of the full simulator. Every run must end with no collision, no
//! rear-end contact and every car across. Without the cars a rule may act on, one of these runs
//! collides (`tests/tests/suite/sight.rs`).

use crate::air::radio::ChannelConfig;
use crate::check::grid::grid;
use crate::check::parts::route_pairs;
use crate::scenario::{CarConfig, Scenario};
use crate::senses::sensors::SensorConfig;
use ftic_core::junction::geometry::Turn;
use ftic_core::{Params, Route};

/// What the grid covers, as `ftic-sim check` prints it.
pub const DESCRIPTION: &str = "sight: a queue of 6 on every route pair and follower turn, sensors seeing 1 or 4 per lane, no radio and perfect, 20..=97 m";

/// Cars in the standing queue.
pub const QUEUE: u32 = 6;

/// Cars seen per lane ([`SensorConfig::nearest_per_lane`]): the default and the least.
pub const SIGHTS: [u32; 2] = [4, 1];

/// The standing queue on `lead`'s arm: `lead` 1 m before the line, the others 2 m apart behind
/// it, all turning `follow`.
pub fn queue(lead: Route, follow: Turn, p: &Params) -> Vec<CarConfig> {
    let spacing = f64::from(p.vehicle.car_length_m) + 2.0;
    (0..QUEUE)
        .map(|k| {
            let r = if k == 0 {
                lead
            } else {
                Route::with_turn(lead.clane(), follow)
            };
            CarConfig::on_route(2 + k, r, 1.0 + spacing * f64::from(k), 0.0)
        })
        .collect()
}

/// One run of the grid.
#[derive(Clone, Copy, Debug)]
pub struct SightRun {
    /// The route of the queue's front car.
    pub lead: Route,
    /// Where the other cars of the queue turn.
    pub follow: Turn,
    /// The route of the crossing car.
    pub cross: Route,
    /// How far out the crossing car starts (at 6 m/s), metres.
    pub distance_m: f64,
    /// Cars seen per lane ([`SensorConfig::nearest_per_lane`]).
    pub sight: u32,
    /// Every frame lost (every car decides by SD).
    pub silent: bool,
}

impl SightRun {
    /// The scenario, named `sight-{n}`, with `params` as overrides.
    pub fn scenario(&self, n: usize, params: &Params) -> Scenario {
        let mut cars = vec![CarConfig::on_route(1, self.cross, self.distance_m, 6.0)];
        cars.extend(queue(self.lead, self.follow, params));
        Scenario::new(format!("sight-{n}"), cars)
            .with_description(format!(
                "a queue of {QUEUE} led by {} (then {:?}), {} at {} m, {} seen per lane, {}",
                self.lead,
                self.follow,
                self.cross,
                self.distance_m,
                self.sight,
                if self.silent {
                    "no radio"
                } else {
                    "perfect channel"
                }
            ))
            .with_seed(n as u64)
            .with_max_slots(3000)
            .with_params(crate::check::parts::overrides(params))
            .with_sensors(SensorConfig {
                nearest_per_lane: Some(self.sight),
                ..SensorConfig::default()
            })
            .with_channel(if self.silent {
                ChannelConfig::Silent
            } else {
                ChannelConfig::Perfect
            })
    }
}

/// The scenarios of the grid, with `params` as overrides.
pub fn grid(params: &Params) -> Vec<Scenario> {
    let mut out = Vec::new();
    for [a, b] in route_pairs() {
        for follow in [Turn::Right, Turn::Straight, Turn::Left] {
            for sight in SIGHTS {
                for silent in [true, false] {
                    for k in 0..12 {
                        let run = SightRun {
                            lead: a,
                            follow,
                            cross: b,
                            distance_m: 20.0 + 7.0 * f64::from(k),
                            sight,
                            silent,
                        };
                        out.push(run.scenario(out.len(), params));
                    }
                }
            }
        }
    }
    out
}

grid!(
    /// The grid of [`DESCRIPTION`].
    Sight,
    DESCRIPTION,
    grid
);

#[cfg(test)]
mod tests {
    use super::*;

    /// Every scenario is valid, and the queue is longer than the widest sight.
    #[test]
    fn the_grid_is_valid_and_its_queues_are_longer_than_the_sight() {
        let g = grid(&Params::unsigned());
        assert_eq!(g.len(), 108 * 3 * SIGHTS.len() * 2 * 12);
        for s in g.iter().step_by(97) {
            s.validate().unwrap();
        }
        assert!(SIGHTS.iter().all(|&k| k < QUEUE));
    }
}
