//! The sensor part of `ftic-sim check` (`docs/PROTOCOL.md` §12): two connected cars on every
//! route pair, each car with one sensor channel, one of them with missed detections (p = 0.3 and 0.5 per detection and slot) or
//! phantom detections (p = 0.3 per slot), three seeds each, two arrival offsets, with a perfect
//! channel and with every frame lost — the sensor faults for which the track memory and the
//! blocking rules leave a guarantee. Every run must end with no collision, no rear-end contact
//! and both cars across. Stuck and blind sensors have no such guarantee with one channel (they
//! end in a safe stop when detected and are measured by `sweep --sensor-faults
//! --sensor-channels 1`); a second channel covers them ([`crate::check::channel`]).

use crate::check::grid::grid;
use crate::check::parts::{two_car_grid_on, Fault, Site};
use crate::scenario::Scenario;
use crate::senses::sensor_faults::SensorFault;
use ftic_core::Params;

/// What the grid covers, as `ftic-sim check` prints it.
pub const DESCRIPTION: &str = "sensors: 2 connected cars with one sensor channel each, one with missed (p 0.3, 0.5) or phantom (p 0.3) detections, 3 seeds, every route pair, perfect and lost channel";

/// The scenarios of the grid, with `params` as overrides.
pub fn grid(params: &Params) -> Vec<Scenario> {
    grid_on(&Site::cross(), params)
}

/// The scenarios of the grid on `site`'s junction (every pair of its movements from two
/// different lanes), with `params` as overrides.
pub fn grid_on(site: &Site, params: &Params) -> Vec<Scenario> {
    let faults = [
        SensorFault::Miss { p: 0.3 },
        SensorFault::Miss { p: 0.5 },
        SensorFault::False { p: 0.3 },
    ];
    let cases: Vec<(Fault, u64)> = faults
        .iter()
        .flat_map(|f| (1..=3).map(move |seed| (Fault::Sensor(*f), seed)))
        .collect();
    // one sensor channel: what the core's track memory guarantees on its own (a second,
    // healthy channel would fill every miss in: crate::check::channel)
    let mut grid = two_car_grid_on(site, "sensors", &cases, params);
    for s in &mut grid {
        s.sensors.channels = 1;
    }
    grid
}

grid!(
    /// The grid of [`DESCRIPTION`].
    Sensors,
    DESCRIPTION,
    grid
);

#[cfg(test)]
mod tests {
    use super::*;
    use crate::check::grid::GridReport;

    /// A slice of the grid fails without the sensor checks (the paper's model): the check can
    /// fail.
    #[test]
    fn without_the_sensor_checks_the_grid_has_collisions() {
        let p = Params {
            rules: ftic_core::Rules {
                sensor_checks: false,
                confirmed_tracks: false,
                ..Params::unsigned().rules
            },
            ..Params::unsigned()
        };
        let slice: Vec<Scenario> = grid(&p).into_iter().step_by(6).collect();
        let r = GridReport::run(&slice);
        assert!(r.collisions > 0, "{r}");
        let p = Params::unsigned();
        let slice: Vec<Scenario> = grid(&p).into_iter().step_by(6).collect();
        assert_eq!(GridReport::run(&slice).violations(), 0);
    }
}
