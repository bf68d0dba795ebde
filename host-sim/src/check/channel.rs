//! The sensor-channel part of `ftic-sim check` (`docs/PROTOCOL.md` §12, [`crate::senses::sensor_fusion`]):
//! the sensor faults that no rule inside a car with one sensor can tell from a true road — a
//! sensor frozen on an empty road (stuck from slot 1), frozen on whatever it saw in slot 40, or
//! blind to the arm of the other car — on one connected car, with a second, healthy channel
//! fused in. The other car is connected (perfect channel, or every frame lost) or a human at
//! constant speed who never yields; every ordered route pair, four arrival offsets. Every run
//! must end with no collision, no rear-end contact and both cars across.

use crate::air::radio::ChannelConfig;
use crate::car::human::Driver;
use crate::check::grid::grid;
use crate::check::parts::{every_frame_lost, route_pairs};
use crate::scenario::{CarConfig, Scenario};
use crate::senses::sensor_faults::SensorFault;
use crate::senses::sensors::{SensorConfig, SENSOR_CHANNELS};
use ftic_core::{Params, Route};

/// What the grid covers, as `ftic-sim check` prints it.
pub const DESCRIPTION: &str = "channels: 1 connected car with a sensor channel stuck (slot 1, 40) or blind to the other's arm, a healthy second channel, the other car connected (perfect, lost) or without V2V, every route pair, 4 offsets";

/// The other car of a run.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Other {
    /// Connected, perfect channel.
    Connected,
    /// Connected, every frame of both cars lost.
    Lost,
    /// A human at constant speed.
    Human,
}

/// Arrival offsets of the other car, metres farther out.
const OFFSETS: [f64; 4] = [-10.0, 0.0, 6.0, 15.0];

/// The scenarios of the grid with `channels` sensor channels per car, `params` as overrides.
pub fn grid(params: &Params, channels: u8) -> Vec<Scenario> {
    let mut out = Vec::new();
    for [own, other] in route_pairs() {
        let faults = [
            SensorFault::Stuck { at: 1 },
            SensorFault::Stuck { at: 40 },
            SensorFault::Blind {
                arm: other.clane().index() + 1,
            },
        ];
        for fault in faults {
            for kind in [Other::Connected, Other::Lost, Other::Human] {
                for offset in OFFSETS {
                    let n = out.len();
                    out.push(scenario(
                        params,
                        channels,
                        [own, other],
                        fault,
                        kind,
                        offset,
                        n,
                    ));
                }
            }
        }
    }
    out
}

fn scenario(
    params: &Params,
    channels: u8,
    routes: [Route; 2],
    fault: SensorFault,
    other: Other,
    offset: f64,
    n: usize,
) -> Scenario {
    let mut own = CarConfig::on_route(1, routes[0], 100.0, 10.0);
    own.sensor_fault = fault;
    let mut second = CarConfig::on_route(2, routes[1], 100.0 + offset, 10.0);
    if other == Other::Human {
        second.driver = Driver::Constant;
    }
    let channel = if other == Other::Lost {
        every_frame_lost(&[1, 2])
    } else {
        ChannelConfig::Perfect
    };
    Scenario::new(format!("channels-{n}"), vec![own, second])
        .with_description(format!(
            "{} with {fault:?}, {} {other:?} offset {offset} m, {channels} channels",
            routes[0], routes[1]
        ))
        .with_seed(n as u64)
        .with_max_slots(1500)
        .with_params(crate::check::parts::overrides(params))
        .with_sensors(SensorConfig {
            channels,
            ..SensorConfig::default()
        })
        .with_channel(channel)
}

grid!(
    /// The grid of [`DESCRIPTION`].
    Channels,
    DESCRIPTION,
    |p| grid(p, SENSOR_CHANNELS)
);

#[cfg(test)]
mod tests {
    use super::*;
    use crate::check::grid::GridReport;

    /// With one channel (no second sensor to fuse in) a slice of the grid collides: the check
    /// can fail, and it is the second channel that passes it.
    #[test]
    fn with_one_channel_the_grid_has_collisions() {
        let p = Params::unsigned();
        let slice =
            |channels| -> Vec<Scenario> { grid(&p, channels).into_iter().step_by(23).collect() };
        let one = GridReport::run(&slice(1));
        assert!(one.collisions > 0, "{one}");
        let two = GridReport::run(&slice(2));
        assert_eq!(two.violations(), 0, "{two}");
    }
}
