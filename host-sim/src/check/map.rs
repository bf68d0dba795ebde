//! The map part of `ftic-sim check` (`docs/PROTOCOL.md` §3, "Two maps never agree"): two
//! connected cars on crossing or merging routes, one of them holding another map of the
//! junction (another description digest, the same geometry: [`crate::scenario::CarConfig::other_map`]).
//! Each ignores the other's frames (`Event::OtherJunction`), so they never agree and decide by
//! SD. For every route pair, which car has the other map, two arrival offsets and both
//! channels (perfect, every frame lost), one run of the full simulator with noisy sensors.
//! Every run must end with no collision, no rear-end contact, no disagreement and both cars
//! across.

use crate::check::grid::grid;
use crate::check::parts::{two_car_grid_on, Fault, Site};
use crate::scenario::Scenario;
use ftic_core::Params;

/// What the grid covers, as `ftic-sim check` prints it.
pub const DESCRIPTION: &str =
    "maps: 2 connected cars, one holding another map of the junction, every route pair, perfect and lost channel";

/// The scenarios of the grid, with `params` as overrides.
pub fn grid(params: &Params) -> Vec<Scenario> {
    grid_on(&Site::cross(), params)
}

/// The scenarios of the grid on `site`'s junction (every pair of its movements from two
/// different lanes), with `params` as overrides.
pub fn grid_on(site: &Site, params: &Params) -> Vec<Scenario> {
    two_car_grid_on(site, "map", &[(Fault::OtherMap, 1)], params)
}

grid!(
    /// The grid of [`DESCRIPTION`].
    Maps,
    DESCRIPTION,
    grid
);

#[cfg(test)]
mod tests {
    use super::*;
    use crate::world::World;

    #[test]
    fn one_car_per_run_holds_the_other_map() {
        let g = grid(&Params::unsigned());
        assert_eq!(g.len(), 108 * 2 * 2 * 2);
        for s in &g {
            s.validate().unwrap();
            assert_eq!(s.cars.iter().filter(|c| c.other_map).count(), 1);
        }
    }

    /// On a perfect channel the two cars of a run do not agree (each ignores the other), and
    /// both cross.
    #[test]
    fn the_two_maps_decide_by_sd_and_cross() {
        let g = grid(&Params::unsigned());
        let perfect = g.iter().step_by(2).take(24);
        for s in perfect {
            let (r, _) = World::new(s, false).unwrap().run();
            assert!(r.is_safe(), "{}", s.description);
            assert!(
                r.cars.iter().all(|c| c.crossed_slot.is_some()),
                "{}",
                s.description
            );
            assert!(
                r.cars
                    .iter()
                    .all(|c| c.mode != Some(crate::judge::monitor::Decided::V2v)),
                "{}",
                s.description
            );
        }
    }
}
