//! The mixed-traffic part of `ftic-sim check` (`ftic_core::alg::mixed`, `docs/PROTOCOL.md` §10): one
//! connected car and one car without V2V at every relative timing. For every route of the
//! connected car, every other arm and turn of the unconnected one, every human model
//! ([`crate::car::human`]), two speeds and arrival offsets from −40 m to +40 m in 4 m steps, one run of
//! the full simulator (noisy sensors, perfect channel). Every run must end with no collision, no
//! rear-end contact and both cars across.

use crate::car::human::Driver;
use crate::check::grid::grid;
use crate::check::parts::{Move, Site};
use crate::scenario::{CarConfig, Scenario};
use ftic_core::Params;

/// What the grid covers, as `ftic-sim check` prints it.
pub const DESCRIPTION: &str = "mixed: 1 connected car and 1 without V2V (constant, stop-go, gap), every route pair, 2 speeds, offsets -40..=40 m";

/// The scenarios of the grid on the paper's cross, with `params` as overrides.
pub fn grid(params: &Params) -> Vec<Scenario> {
    grid_on(&Site::cross(), params)
}

/// The scenarios of the grid on `site`'s junction: every pair of movements from two different
/// lanes ([`Site::pairs`]), every human model, two speeds, offsets −40..=40 m.
pub fn grid_on(site: &Site, params: &Params) -> Vec<Scenario> {
    let mut out = Vec::new();
    for [own, other] in site.pairs() {
        for driver in Driver::HUMANS {
            for speed in [12.0, 8.0] {
                for k in 0..=20 {
                    let offset = -40.0 + 4.0 * f64::from(k);
                    let seed = out.len() as u64;
                    let s = scenario(params, (&own, &other), driver, speed, offset, seed);
                    out.push(s.with_junction(site.junction.clone()));
                }
            }
        }
    }
    out
}

fn scenario(
    params: &Params,
    (own, other): (&Move, &Move),
    driver: Driver,
    speed: f64,
    offset: f64,
    seed: u64,
) -> Scenario {
    let car = |uid, m: &Move, distance_m, driver| CarConfig {
        driver,
        ..m.car(uid, distance_m, speed)
    };
    Scenario::new(
        format!("mixed-{seed}"),
        vec![
            car(1, own, 140.0, Driver::V2v),
            car(2, other, 140.0 + offset, driver),
        ],
    )
    .with_description(format!(
        "{} connected, {} {} at {speed} m/s, offset {offset} m",
        own.name,
        other.name,
        driver.name()
    ))
    .with_seed(seed)
    .with_max_slots(1500)
    .with_params(crate::check::parts::overrides(params))
}

grid!(
    /// The grid of [`DESCRIPTION`].
    Mixed,
    DESCRIPTION,
    grid
);

/// What the standing-humans grid covers, as `ftic-sim check` prints it.
pub const STANDING_DESCRIPTION: &str = "mixed, standing: a stop-go human at rest at its line, 1 connected car on every other route 10..=90 m out at 10 m/s, alone or with a constant-speed human queued behind it";

/// The standing-humans grid (`docs/ROBUSTNESS.md`) on the paper's cross.
pub fn standing_grid(params: &Params) -> Vec<Scenario> {
    standing_grid_on(&Site::cross(), params)
}

/// The standing-humans grid on `site`'s junction: a stop-and-go human at rest 1 m before its
/// line on every movement; a connected car on every movement of another lane
/// ([`Site::pairs`]), 10 to 90 m out in 4 m steps at 10 m/s; alone, or with a human at a
/// constant 10 m/s 20 m behind it on its movement (the deadlock: the connected car
/// waits for the standing human, who must not wait for the queued one). Every car must cross.
pub fn standing_grid_on(site: &Site, params: &Params) -> Vec<Scenario> {
    let mut out = Vec::new();
    for [human, own] in site.pairs() {
        for queued in [false, true] {
            for k in 0..=20 {
                let d = 10.0 + 4.0 * f64::from(k);
                let n = out.len();
                let mut cars = vec![
                    own.car(1, d, 10.0),
                    CarConfig {
                        driver: Driver::StopGo,
                        ..human.car(2, 1.0, 0.0)
                    },
                ];
                if queued {
                    cars.push(CarConfig {
                        driver: Driver::Constant,
                        ..own.car(3, d + 20.0, 10.0)
                    });
                }
                let behind = if queued {
                    ", a constant human behind it"
                } else {
                    ""
                };
                let what = format!(
                    "{} stop-go at rest at its line, {} connected {d} m out{behind}",
                    human.name, own.name
                );
                let s = crate::check::parts::channel_run("standing", n, what, false, params, cars);
                out.push(s.with_junction(site.junction.clone()));
            }
        }
    }
    out
}

grid!(
    /// The grid of [`STANDING_DESCRIPTION`].
    Standing,
    STANDING_DESCRIPTION,
    standing_grid
);

#[cfg(test)]
mod tests {
    use super::*;
    use crate::check::grid::GridReport;

    /// Every car crosses next to a standing human (a slice of the grid; `ftic-sim check` runs
    /// all of it), and the deadlock case is in the grid.
    #[test]
    fn cars_cross_next_to_a_standing_human() {
        let g = standing_grid(&Params::unsigned());
        assert!(g.iter().any(|s| s.cars.len() == 3));
        let slice: Vec<Scenario> = g.into_iter().step_by(17).collect();
        let report = GridReport::run(&slice);
        assert_eq!(report.violations(), 0, "{report}");
    }
}
