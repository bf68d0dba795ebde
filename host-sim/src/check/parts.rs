//! The building blocks of `ftic-sim check`'s grids ([`crate::check::grid::Grid`]): the
//! overrides a grid's scenarios take from the checked parameters, every pair of routes, two
//! cars with a fault on one, the channel a grid's scenario runs over.

use crate::air::radio::{Burst, ChannelConfig};
use crate::car::clock::ClockFault;
use crate::scenario::{CarConfig, ParamsOverride, Scenario};
use crate::senses::sensor_faults::SensorFault;
use ftic_core::junction::geometry::{Arm, Turn};
use ftic_core::{Params, Route};

/// The overrides a grid's scenarios take from the checked `params`: the switches and `F`.
pub fn overrides(params: &Params) -> ParamsOverride {
    let mut o = ParamsOverride {
        max_failures: Some(params.paper.max_failures),
        ..Default::default()
    };
    for rule in ftic_core::Rule::ALL {
        o.set_rule(rule, Some(params.rules.get(rule)));
    }
    o
}

/// Run `n` of a grid named `prefix`: `cars` over no radio (`silent`, every car decides by SD) or a
/// perfect channel, with `params` as overrides, 2 000 slots at most, seeded by `n`; the
/// description ends with the channel.
pub fn channel_run(
    prefix: &str,
    n: usize,
    what: String,
    silent: bool,
    params: &Params,
    cars: Vec<CarConfig>,
) -> Scenario {
    Scenario::new(format!("{prefix}-{n}"), cars)
        .with_description(format!(
            "{what}, {}",
            if silent {
                "no radio"
            } else {
                "perfect channel"
            }
        ))
        .with_seed(n as u64)
        .with_max_slots(2000)
        .with_params(overrides(params))
        .with_channel(if silent {
            ChannelConfig::Silent
        } else {
            ChannelConfig::Perfect
        })
}

/// Every ordered pair of routes from two different arms (108).
pub fn route_pairs() -> Vec<[Route; 2]> {
    let turns = [Turn::Right, Turn::Straight, Turn::Left];
    let mut pairs = Vec::new();
    for a in Arm::ALL {
        for ta in turns {
            for b in Arm::ALL.into_iter().filter(|b| *b != a) {
                for tb in turns {
                    pairs.push([Route::with_turn(a, ta), Route::with_turn(b, tb)]);
                }
            }
        }
    }
    pairs
}

/// The fault of the one faulted car of a [`TwoCars`] run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Fault {
    /// A clock fault.
    Clock(ClockFault),
    /// A sensor fault.
    Sensor(SensorFault),
    /// Another map of the junction (another description digest, the same geometry).
    OtherMap,
}

/// One run of a two-car grid: two connected cars 100 m out at 10 m/s (the second `offset` m
/// farther), car `faulted` (0 or 1) with `fault`, a perfect channel or every frame lost.
#[derive(Clone, Copy, Debug)]
pub struct TwoCars {
    /// The cars' routes.
    pub routes: [Route; 2],
    /// The fault.
    pub fault: Fault,
    /// Which car has it.
    pub faulted: usize,
    /// Extra distance of the second car, metres.
    pub offset: f64,
    /// Every frame lost (both cars decide by SD).
    pub lost: bool,
    /// The run's seed.
    pub seed: u64,
}

impl TwoCars {
    /// The scenario, named `{prefix}-{n}`, with `params` as overrides.
    pub fn scenario(&self, prefix: &str, n: usize, params: &Params) -> Scenario {
        let cars: Vec<CarConfig> = self
            .routes
            .iter()
            .enumerate()
            .map(|(i, r)| {
                let d = 100.0 + if i == 1 { self.offset } else { 0.0 };
                let mut c = CarConfig::on_route(i as u32 + 1, *r, d, 10.0);
                match self.fault {
                    _ if i != self.faulted => {}
                    Fault::Clock(f) => c.clock = f,
                    Fault::Sensor(f) => c.sensor_fault = f,
                    Fault::OtherMap => c.other_map = true,
                }
                c
            })
            .collect();
        let channel = if self.lost {
            every_frame_lost(&[1, 2])
        } else {
            ChannelConfig::Perfect
        };
        Scenario::new(format!("{prefix}-{n}"), cars)
            .with_description(format!(
                "{} and {}, car {} with {:?}, offset {} m",
                self.routes[0],
                self.routes[1],
                self.faulted + 1,
                self.fault,
                self.offset
            ))
            .with_seed(self.seed)
            .with_max_slots(1500)
            .with_params(overrides(params))
            .with_channel(channel)
    }
}

/// A channel on which every frame to the cars `uids` is lost, from slot 1 on (they decide by SD).
pub fn every_frame_lost(uids: &[u32]) -> ChannelConfig {
    let burst = |car| Burst {
        car,
        first_slot: 1,
        len: 10_000,
        from: None,
    };
    ChannelConfig::Bursts {
        bursts: uids.iter().map(|&u| burst(u)).collect(),
    }
}

/// Every [`TwoCars`] run over `pairs` × `faults` (each with its seed) × which car × offsets
/// 0 and 6 m × both channels.
pub fn two_car_grid(prefix: &str, faults: &[(Fault, u64)], params: &Params) -> Vec<Scenario> {
    let mut out = Vec::new();
    for routes in route_pairs() {
        for &(fault, seed) in faults {
            for faulted in [0, 1] {
                for offset in [0.0, 6.0] {
                    for lost in [false, true] {
                        let case = TwoCars {
                            routes,
                            fault,
                            faulted,
                            offset,
                            lost,
                            seed,
                        };
                        out.push(case.scenario(prefix, out.len(), params));
                    }
                }
            }
        }
    }
    out
}
