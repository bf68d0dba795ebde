//! The clock part of `ftic-sim check` (`docs/PROTOCOL.md` §11): two connected cars on crossing
//! or merging routes, one of them with a clock fault ([`crate::clock`]) around its decision
//! point. For every route of the first car, every other arm and turn of the second, which car
//! is faulted, every fault kind — a repeat (a step back by 1), a step back by 10, a gap of 5
//! skipped slots, a jump of 30, a one-slot spike of 30, and late ticks (p = 0.3, three seeds) —
//! at world slots 70..=136 in steps of 6 (the cars reach their lines at about slot 100; one
//! that yields waits there), two
//! arrival offsets, and two channels (perfect: the cars decide by V2V and the fault throws one
//! out; every frame lost: both decide by SD), one run of the full simulator with noisy sensors.
//! Every run must end with no collision, no rear-end contact and both cars across.

use crate::clock::ClockFault;
use crate::grid::GridReport;
use crate::radio::{Burst, ChannelConfig};
use crate::scenario::{CarConfig, Scenario};
use ftic_core::geometry::{Arm, Turn};
use ftic_core::{Params, Route};

/// What the grid covers, as `ftic-sim check` prints it.
pub const DESCRIPTION: &str = "clock: 2 connected cars, one with a repeat, step back, gap, jump, spike or late ticks at slots 70..=136, every route pair, perfect and lost channel";

/// The faults of the grid at world slot `at`.
fn faults(at: u32) -> Vec<ClockFault> {
    vec![
        ClockFault::StepBack { at, by: 1 },
        ClockFault::StepBack { at, by: 10 },
        ClockFault::Jump { at, by: 5 },
        ClockFault::Jump { at, by: 30 },
        ClockFault::Spike { at, by: 30 },
    ]
}

/// The scenarios of the grid, with `params` as overrides.
pub fn grid(params: &Params) -> Vec<Scenario> {
    let turns = [Turn::Right, Turn::Straight, Turn::Left];
    let mut pairs = Vec::new();
    for a in Arm::ALL {
        for ta in turns {
            for b in Arm::ALL.into_iter().filter(|b| *b != a) {
                for tb in turns {
                    pairs.push((Route::with_turn(a, ta), Route::with_turn(b, tb)));
                }
            }
        }
    }
    let mut cases: Vec<(ClockFault, u64)> = (0..12)
        .flat_map(|k| faults(70 + 6 * k))
        .map(|f| (f, 1))
        .collect();
    cases.extend((1..=3).map(|seed| (ClockFault::Late { p: 0.3 }, seed)));
    let mut out = Vec::new();
    for &(own, other) in &pairs {
        for &(fault, seed) in &cases {
            for faulted in [0, 1] {
                for offset in [0.0, 6.0] {
                    for lost in [false, true] {
                        let case = Case {
                            routes: [own, other],
                            fault,
                            faulted,
                            offset,
                            lost,
                            seed,
                        };
                        out.push(case.scenario(params, out.len()));
                    }
                }
            }
        }
    }
    out
}

/// One run of the grid.
struct Case {
    routes: [Route; 2],
    fault: ClockFault,
    faulted: usize,
    offset: f64,
    lost: bool,
    seed: u64,
}

impl Case {
    fn scenario(&self, params: &Params, n: usize) -> Scenario {
        let cars: Vec<CarConfig> = self
            .routes
            .iter()
            .enumerate()
            .map(|(i, r)| {
                let (clane, nlane) = (r.clane().index() + 1, r.nlane().index() + 1);
                let d = 100.0 + if i == 1 { self.offset } else { 0.0 };
                CarConfig {
                    clock: if i == self.faulted {
                        self.fault
                    } else {
                        ClockFault::None
                    },
                    ..CarConfig::new(i as u32 + 1, clane, nlane, d, 10.0)
                }
            })
            .collect();
        let channel = if self.lost {
            let burst = |car| Burst {
                car,
                first_slot: 1,
                len: 10_000,
                from: None,
            };
            ChannelConfig::Bursts {
                bursts: vec![burst(1), burst(2)],
            }
        } else {
            ChannelConfig::Perfect
        };
        Scenario {
            name: format!("clock-{n}"),
            description: format!(
                "{} and {}, car {} with {:?}, offset {} m",
                self.routes[0],
                self.routes[1],
                self.faulted + 1,
                self.fault,
                self.offset
            ),
            seed: self.seed,
            max_slots: 1500,
            params: crate::grid::overrides(params),
            sensors: Default::default(),
            channel,
            cars,
        }
    }
}

/// Runs the grid (in parallel) and sums the reports.
pub fn clock(params: &Params) -> GridReport {
    GridReport::run(&grid(params))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_grid_faults_one_car_per_run() {
        let g = grid(&Params::default());
        assert_eq!(g.len(), 108 * (12 * 5 + 3) * 2 * 2 * 2);
        for s in g.iter().step_by(97) {
            s.validate().unwrap();
            let faulted = s.cars.iter().filter(|c| c.clock != ClockFault::None);
            assert_eq!(faulted.count(), 1, "{}", s.description);
        }
    }
}
