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

/// A movement a grid drives: its lane numbers on the grid's junction and its name (`FROM->TO`,
/// on the paper's cross the route's, `H1R->H3L`).
#[derive(Clone, Debug, PartialEq)]
pub struct Move {
    /// Incoming lane number ([`CarConfig::clane`]).
    pub clane: u8,
    /// Outgoing lane number ([`CarConfig::nlane`]).
    pub nlane: u8,
    /// Its name.
    pub name: String,
    /// Its turn.
    pub turn: Turn,
}

impl Move {
    /// A connected car `uid` on it, `distance_m` out at `speed`.
    pub fn car(&self, uid: u32, distance_m: f64, speed: f64) -> CarConfig {
        CarConfig::new(uid, self.clane, self.nlane, distance_m, speed)
    }
}

/// Where a grid runs: its junction (`None`: the paper's cross) and its movements per incoming
/// lane, in the junction's order and each lane's counter-clockwise from its arm
/// ([`crate::junction::Map::choices`]; on the cross right, straight, left).
#[derive(Clone, Debug, PartialEq)]
pub struct Site {
    /// What the grid's scenarios name as their junction ([`Scenario::junction`]).
    pub junction: Option<String>,
    /// Per incoming lane, its movements.
    pub moves: Vec<Vec<Move>>,
}

impl Site {
    /// The paper's cross (at the default lane width).
    pub fn cross() -> Site {
        let w = Params::default().vehicle.lane_width_m;
        let map = crate::junction::Map::four_arm_cross(w).ok();
        map.map_or(
            Site {
                junction: None,
                moves: Vec::new(),
            },
            |m| Site::of(None, &m),
        )
    }

    /// The junction `spec` (a built-in name, a junction file or a SUMO network).
    pub fn on(spec: &str) -> Result<Site, crate::error::SimError> {
        let map = crate::junction::load(spec, None)?;
        Ok(Site::of(Some(spec.to_string()), &map))
    }

    fn of(junction: Option<String>, map: &crate::junction::Map) -> Site {
        let movement = |clane: u8, nlane: u8| {
            crate::scenario::lanes::by_numbers(map, clane, nlane)
                .and_then(|m| Some((map.movement_name(m), map.junction.movement(m)?.turn())))
        };
        let moves = (1..=u8::MAX)
            .zip(map.choices())
            .map(|(clane, to)| {
                to.into_iter()
                    .filter_map(|nlane| {
                        let (name, turn) = movement(clane, nlane)?;
                        Some(Move {
                            clane,
                            nlane,
                            name,
                            turn,
                        })
                    })
                    .collect()
            })
            .collect();
        Site { junction, moves }
    }

    /// Every ordered pair of movements from two different incoming lanes (108 on the cross, in
    /// the order of [`route_pairs`]).
    pub fn pairs(&self) -> Vec<[Move; 2]> {
        let mut pairs = Vec::new();
        for (a, la) in self.moves.iter().enumerate() {
            for ma in la {
                for (_, lb) in self.moves.iter().enumerate().filter(|(b, _)| *b != a) {
                    for mb in lb {
                        pairs.push([ma.clone(), mb.clone()]);
                    }
                }
            }
        }
        pairs
    }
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
#[derive(Clone, Debug)]
pub struct TwoCars {
    /// The cars' movements.
    pub routes: [Move; 2],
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
    /// The scenario, named `{prefix}-{n}`, with `params` as overrides (on the cross; the caller
    /// names another junction).
    pub fn scenario(&self, prefix: &str, n: usize, params: &Params) -> Scenario {
        let cars: Vec<CarConfig> = self
            .routes
            .iter()
            .enumerate()
            .map(|(i, r)| {
                let d = 100.0 + if i == 1 { self.offset } else { 0.0 };
                let mut c = r.car(i as u32 + 1, d, 10.0);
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
                self.routes[0].name,
                self.routes[1].name,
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

/// Every [`TwoCars`] run over the pairs of movements of `site` ([`Site::pairs`]) × `faults`
/// (each with its seed) × which car × offsets 0 and 6 m × both channels.
pub fn two_car_grid_on(
    site: &Site,
    prefix: &str,
    faults: &[(Fault, u64)],
    params: &Params,
) -> Vec<Scenario> {
    let mut out = Vec::new();
    for routes in site.pairs() {
        for &(fault, seed) in faults {
            for faulted in [0, 1] {
                for offset in [0.0, 6.0] {
                    for lost in [false, true] {
                        let case = TwoCars {
                            routes: routes.clone(),
                            fault,
                            faulted,
                            offset,
                            lost,
                            seed,
                        };
                        let s = case.scenario(prefix, out.len(), params);
                        out.push(s.with_junction(site.junction.clone()));
                    }
                }
            }
        }
    }
    out
}
