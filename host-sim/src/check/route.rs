//! The efficiency rules' part of `ftic-sim check` (route-aware SD and the SD-only light,
//! `docs/PROTOCOL.md` §15): connected cars on every pair of routes at every relative timing,
//! with no radio (every car decides by the route-aware SD rule) and with a perfect channel
//! (V2V rounds next to cars that fell back), and a follower queued behind the first car — the car
//! that joins while others cross. For every ordered pair of routes from two arms, every turn of
//! the follower, both channels, two speeds and arrival offsets from −30 m to +30 m in 3 m steps,
//! one run of the full simulator (noisy sensors, continuous-motion monitor). Every run must end
//! with no collision, no rear-end contact and every car across.

use crate::check::grid::grid;
use crate::check::parts::{channel_run, route_pairs};
use crate::scenario::{CarConfig, Scenario};
use ftic_core::junction::geometry::Turn;
use ftic_core::{Params, Route};

/// What the grid covers, as `ftic-sim check` prints it.
pub const DESCRIPTION: &str = "routes: 2 connected cars on every route pair + a follower of each turn behind the first, no radio and perfect, 2 speeds, offsets -30..=30 m";

/// The scenarios of the grid, with `params` as overrides.
pub fn grid(params: &Params) -> Vec<Scenario> {
    let mut out = Vec::new();
    for [a, b] in route_pairs() {
        for follower in [
            None,
            Some(Turn::Right),
            Some(Turn::Straight),
            Some(Turn::Left),
        ] {
            for silent in [true, false] {
                for speed in [12.0, 8.0] {
                    for k in 0..=20 {
                        let offset = -30.0 + 3.0 * f64::from(k);
                        let n = out.len();
                        let mut cars = vec![
                            CarConfig::on_route(1, a, 100.0, speed),
                            CarConfig::on_route(2, b, 100.0 + offset, speed),
                        ];
                        if let Some(t) = follower {
                            cars.push(CarConfig::on_route(
                                3,
                                Route::with_turn(a.clane(), t),
                                112.0,
                                speed,
                            ));
                        }
                        let what = format!(
                            "{a} and {b} (offset {offset} m), follower {follower:?}, {speed} m/s"
                        );
                        out.push(channel_run("routes", n, what, silent, params, cars));
                    }
                }
            }
        }
    }
    out
}

grid!(
    /// The grid of [`DESCRIPTION`].
    Routes,
    DESCRIPTION,
    grid
);
