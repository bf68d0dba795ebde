//! The sensor-channel part of `ftic-sim check` (`docs/PROTOCOL.md` §12, [`crate::senses::sensor_fusion`]):
//! the sensor faults that no rule inside a car with one sensor can tell from a true road — a
//! sensor frozen on an empty road (stuck from slot 1), frozen on whatever it saw in slot 40, or
//! blind to the arm of the other car — and the faults one sensor can tell but only at a cost:
//! phantoms in a third of the slots (which one channel keeps for 2 s, docs/PROTOCOL.md §12) and
//! half the detections missed — on one connected car, with a second, healthy channel fused in. The other car is connected (perfect channel, or every frame lost) or a human at
//! constant speed who never yields; every ordered route pair, four arrival offsets. Every run
//! must end with no collision, no rear-end contact and both cars across.

use crate::air::radio::ChannelConfig;
use crate::car::human::Driver;
use crate::check::grid::grid;
use crate::check::parts::{every_frame_lost, Move, Site};
use crate::scenario::Scenario;
use crate::senses::sensor_faults::SensorFault;
use crate::senses::sensors::{SensorConfig, SENSOR_CHANNELS};
use ftic_core::Params;

/// What the grid covers, as `ftic-sim check` prints it.
pub const DESCRIPTION: &str = "channels: 1 connected car with a sensor channel stuck (slot 1, 40), blind to the other's arm, with phantoms (p 0.3) or misses (p 0.5), a healthy second channel, the other car connected (perfect, lost) or without V2V, every route pair, 4 offsets";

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

/// The scenarios of the grid on the paper's cross with `channels` sensor channels per car,
/// `params` as overrides.
pub fn grid(params: &Params, channels: u8) -> Vec<Scenario> {
    grid_on(&Site::cross(), params, channels)
}

/// [`grid`] with the fusion's track confirmation on or off ([`SensorConfig::confirm_tracks`]),
/// to show what it buys.
pub fn grid_confirming(params: &Params, confirm: bool) -> Vec<Scenario> {
    let mut out = grid(params, SENSOR_CHANNELS);
    for s in &mut out {
        s.sensors.confirm_tracks = confirm;
    }
    out
}

/// The scenarios of the grid on `site`'s junction (every ordered pair of movements from two
/// lanes; the blind fault blinds the own car to the other's incoming lane).
pub fn grid_on(site: &Site, params: &Params, channels: u8) -> Vec<Scenario> {
    let mut out = Vec::new();
    for [own, other] in site.pairs() {
        let faults = [
            SensorFault::Stuck { at: 1 },
            SensorFault::Stuck { at: 40 },
            SensorFault::Blind { arm: other.clane },
            SensorFault::False { p: 0.3 },
            SensorFault::Miss { p: 0.5 },
        ];
        for fault in faults {
            for kind in [Other::Connected, Other::Lost, Other::Human] {
                for offset in OFFSETS {
                    let n = out.len();
                    let run = Run {
                        channels,
                        moves: [&own, &other],
                        fault,
                        other: kind,
                        offset,
                    };
                    out.push(run.scenario(params, n).with_junction(site.junction.clone()));
                }
            }
        }
    }
    out
}

/// One run of the grid.
struct Run<'a> {
    channels: u8,
    moves: [&'a Move; 2],
    fault: SensorFault,
    other: Other,
    offset: f64,
}

impl Run<'_> {
    fn scenario(&self, params: &Params, n: usize) -> Scenario {
        let (fault, other, offset, channels) = (self.fault, self.other, self.offset, self.channels);
        let mut own = self.moves[0].car(1, 100.0, 10.0);
        own.sensor_fault = fault;
        let mut second = self.moves[1].car(2, 100.0 + offset, 10.0);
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
                self.moves[0].name, self.moves[1].name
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

    /// Without the fusion's track confirmation a phantom of the faulty channel is fused in, and
    /// with the core's confirmed tracks off too (`Rules::confirmed_tracks`) it is held for 2 s:
    /// the phantom runs of the grid leave cars standing. The grid can fail on liveness, and
    /// the fusion's confirmation alone passes it.
    #[test]
    fn without_track_confirmation_phantoms_stop_cars() {
        let mut p = Params::unsigned();
        p.rules.confirmed_tracks = false;
        let phantoms = |confirm| -> Vec<Scenario> {
            grid_confirming(&p, confirm)
                .into_iter()
                .filter(|s| s.cars[0].sensor_fault == SensorFault::False { p: 0.3 })
                .collect()
        };
        let without = GridReport::run(&phantoms(false));
        assert!(without.liveness_violations > 0, "{without}");
        let with = GridReport::run(&phantoms(true));
        assert_eq!(with.violations(), 0, "{with}");
    }
}
