//! The clock part of `ftic-sim check` (`docs/PROTOCOL.md` §11): two connected cars on crossing
//! or merging routes, one of them with a clock fault ([`crate::car::clock`]) around its decision
//! point. For every route of the first car, every other arm and turn of the second, which car
//! is faulted, every fault kind — a repeat (a step back by 1), a step back by 10, a gap of 5
//! skipped slots, a jump of 30, a one-slot spike of 30, and late ticks (p = 0.3, three seeds) —
//! at world slots 70..=136 in steps of 6 (the cars reach their lines at about slot 100; one
//! that yields waits there), two
//! arrival offsets, and two channels (perfect: the cars decide by V2V and the fault throws one
//! out; every frame lost: both decide by SD), one run of the full simulator with noisy sensors.
//! Every run must end with no collision, no rear-end contact and both cars across.

use crate::car::clock::ClockFault;
use crate::check::grid::grid;
use crate::check::parts::{two_car_grid_on, Fault, Site};
use crate::scenario::Scenario;
use ftic_core::Params;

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
    grid_on(&Site::cross(), params)
}

/// The scenarios of the grid on `site`'s junction (every pair of its movements from two
/// different lanes), with `params` as overrides.
pub fn grid_on(site: &Site, params: &Params) -> Vec<Scenario> {
    let mut cases: Vec<(Fault, u64)> = (0..12)
        .flat_map(|k| faults(70 + 6 * k))
        .map(|f| (Fault::Clock(f), 1))
        .collect();
    cases.extend((1..=3).map(|seed| (Fault::Clock(ClockFault::Late { p: 0.3 }), seed)));
    two_car_grid_on(site, "clock", &cases, params)
}

grid!(
    /// The grid of [`DESCRIPTION`].
    Clocks,
    DESCRIPTION,
    grid
);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_grid_faults_one_car_per_run() {
        let g = grid(&Params::unsigned());
        assert_eq!(g.len(), 108 * (12 * 5 + 3) * 2 * 2 * 2);
        for s in g.iter().step_by(97) {
            s.validate().unwrap();
            let faulted = s.cars.iter().filter(|c| c.clock != ClockFault::None);
            assert_eq!(faulted.count(), 1, "{}", s.description);
        }
    }
}
