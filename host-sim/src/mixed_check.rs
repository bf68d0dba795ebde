//! The mixed-traffic part of `ftic-sim check` (`ftic_core::mixed`, `docs/PROTOCOL.md` §10): one
//! connected car and one car without V2V at every relative timing. For every route of the
//! connected car, every other arm and turn of the unconnected one, every human model
//! ([`crate::human`]), two speeds and arrival offsets from −40 m to +40 m in 4 m steps, one run of
//! the full simulator (noisy sensors, perfect channel). Every run must end with no collision, no
//! rear-end contact and both cars across.

use crate::grid::GridReport;
use crate::human::Driver;
use crate::scenario::{CarConfig, Scenario};
use ftic_core::geometry::{Arm, Turn};
use ftic_core::{Params, Route};

/// What the grid covers, as `ftic-sim check` prints it.
pub const DESCRIPTION: &str = "mixed: 1 connected car and 1 without V2V (constant, stop-go, gap), every route pair, 2 speeds, offsets -40..=40 m";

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
    let car = |uid, r: Route, distance_m, driver| CarConfig {
        driver,
        ..CarConfig::on_route(uid, r, distance_m, speed)
    };
    Scenario {
        name: format!("mixed-{seed}"),
        description: format!(
            "{own} connected, {other} {} at {speed} m/s, offset {offset} m",
            driver.name()
        ),
        seed,
        max_slots: 1500,
        params: crate::grid::overrides(params),
        sensors: Default::default(),
        channel: Default::default(),
        adversary: None,
        cars: vec![
            car(1, own, 140.0, Driver::V2v),
            car(2, other, 140.0 + offset, driver),
        ],
    }
}

/// Runs the grid (in parallel) and sums the reports.
pub fn mixed(params: &Params) -> GridReport {
    GridReport::run(&grid(params))
}
