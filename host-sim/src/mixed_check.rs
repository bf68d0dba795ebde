//! The mixed-traffic part of `ftic-sim check` (`ftic_core::mixed`, `docs/PROTOCOL.md` §10): one
//! connected car and one car without V2V at every relative timing. For every route of the
//! connected car, every other arm and turn of the unconnected one, every human model
//! ([`crate::human`]), two speeds and arrival offsets from −40 m to +40 m in 4 m steps, one run of
//! the full simulator (noisy sensors, perfect channel). Every run must end with no collision, no
//! rear-end contact and both cars across.

use crate::human::Driver;
use crate::monitor::RunReport;
use crate::scenario::{CarConfig, ParamsOverride, Scenario};
use ftic_core::geometry::{Arm, Turn};
use ftic_core::{Params, Route};
use rayon::prelude::*;
use std::fmt;

/// Totals of the mixed check.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct MixedReport {
    /// Runs.
    pub runs: u64,
    /// Collisions.
    pub collisions: u64,
    /// Rear-end contacts.
    pub rear_end: u64,
    /// Cars that did not get across.
    pub liveness_violations: u64,
}

impl MixedReport {
    /// Collisions, rear-end contacts and liveness violations.
    pub fn violations(&self) -> u64 {
        self.collisions + self.rear_end + self.liveness_violations
    }
}

impl fmt::Display for MixedReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "mixed: 1 connected car and 1 without V2V (constant, stop-go, gap), every route pair, 2 speeds, offsets -40..=40 m: {} runs, collisions {}, rear-end {}, liveness violations {}",
            self.runs, self.collisions, self.rear_end, self.liveness_violations
        )
    }
}

/// The scenarios of the grid, with `params` as overrides.
pub fn grid(params: &Params) -> Vec<Scenario> {
    let mut out = Vec::new();
    let turns = [Turn::Right, Turn::Straight, Turn::Left];
    for own_arm in Arm::ALL {
        for own_turn in turns {
            for other_arm in Arm::ALL.into_iter().filter(|a| *a != own_arm) {
                for other_turn in turns {
                    for driver in Driver::HUMANS {
                        for speed in [12.0, 8.0] {
                            for k in 0..=20 {
                                let offset = -40.0 + 4.0 * f64::from(k);
                                let own = Route::with_turn(own_arm, own_turn);
                                let other = Route::with_turn(other_arm, other_turn);
                                out.push(scenario(
                                    params,
                                    own,
                                    other,
                                    driver,
                                    speed,
                                    offset,
                                    out.len() as u64,
                                ));
                            }
                        }
                    }
                }
            }
        }
    }
    out
}

fn scenario(
    params: &Params,
    own: Route,
    other: Route,
    driver: Driver,
    speed: f64,
    offset: f64,
    seed: u64,
) -> Scenario {
    let lanes = |r: Route| (r.clane().index() + 1, r.nlane().index() + 1);
    let car = |uid, r: Route, distance_m, driver| {
        let (clane, nlane) = lanes(r);
        CarConfig {
            uid,
            clane,
            nlane,
            distance_m,
            speed,
            arrival_slot: 1,
            driver,
        }
    };
    Scenario {
        name: format!("mixed-{seed}"),
        description: format!(
            "{own} connected, {other} {} at {speed} m/s, offset {offset} m",
            driver.name()
        ),
        seed,
        max_slots: 1500,
        params: ParamsOverride {
            ack_linger: Some(params.ack_linger),
            mixed_traffic: Some(params.mixed_traffic),
            max_failures: Some(params.max_failures),
            ..Default::default()
        },
        sensors: Default::default(),
        channel: Default::default(),
        cars: vec![
            car(1, own, 140.0, Driver::V2v),
            car(2, other, 140.0 + offset, driver),
        ],
    }
}

/// Runs the grid (in parallel) and sums the reports.
pub fn mixed(params: &Params) -> MixedReport {
    let reports: Vec<Option<RunReport>> = grid(params)
        .par_iter()
        .map(|s| crate::world::run(s, false).ok().map(|(r, _)| r))
        .collect();
    reports.iter().fold(MixedReport::default(), |mut t, r| {
        t.runs += 1;
        match r {
            Some(r) => {
                t.collisions += r.collisions as u64;
                t.rear_end += r.rear_end as u64;
                t.liveness_violations += r.liveness_violations as u64;
            }
            None => t.liveness_violations += 2,
        }
        t
    })
}
