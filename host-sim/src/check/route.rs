//! The efficiency rules' part of `ftic-sim check` (route-aware SD and the SD-only light,
//! `docs/PROTOCOL.md` §15): connected cars on every pair of routes at every relative timing,
//! with no radio (every car decides by the route-aware SD rule) and with a perfect channel
//! (V2V rounds next to cars that fell back), and a follower queued behind the first car — the car
//! that joins while others cross. For every ordered pair of routes from two arms, every turn of
//! the follower, both channels, two speeds and arrival offsets from −30 m to +30 m in 3 m steps,
//! one run of the full simulator (noisy sensors, continuous-motion monitor). Every run must end
//! with no collision, no rear-end contact and every car across.

use crate::check::grid::grid;
use crate::check::parts::{channel_run, Site};
use crate::scenario::Scenario;
use ftic_core::Params;

/// What the grid covers, as `ftic-sim check` prints it.
pub const DESCRIPTION: &str = "routes: 2 connected cars on every route pair + a follower of each turn behind the first, no radio and perfect, 2 speeds, offsets -30..=30 m";

/// The scenarios of the grid on the paper's cross, with `params` as overrides.
pub fn grid(params: &Params) -> Vec<Scenario> {
    grid_on(&Site::cross(), params)
}

/// The scenarios of the grid on `site`'s junction: every ordered pair of movements from two
/// lanes, and a follower on each movement of the first car's lane.
pub fn grid_on(site: &Site, params: &Params) -> Vec<Scenario> {
    let mut out = Vec::new();
    for [a, b] in site.pairs() {
        let lane = site.moves.get(usize::from(a.clane.saturating_sub(1)));
        let followers = std::iter::once(None).chain(lane.into_iter().flatten().map(Some));
        for follower in followers {
            for silent in [true, false] {
                for speed in [12.0, 8.0] {
                    for k in 0..=20 {
                        let offset = -30.0 + 3.0 * f64::from(k);
                        let n = out.len();
                        let mut cars =
                            vec![a.car(1, 100.0, speed), b.car(2, 100.0 + offset, speed)];
                        if let Some(f) = follower {
                            cars.push(f.car(3, 112.0, speed));
                        }
                        let turn = follower.map(|f| f.turn);
                        let what = format!(
                            "{} and {} (offset {offset} m), follower {turn:?}, {speed} m/s",
                            a.name, b.name
                        );
                        let s = channel_run("routes", n, what, silent, params, cars);
                        out.push(s.with_junction(site.junction.clone()));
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
