//! The sensor-detector (SD) inputs of one slot (paper Sec. III-A and Alg. 1).
//!
//! The core does not model sensors; the driver (simulator or ECU) fills a [`SensorFrame`] every
//! slot. The detected cars are a borrowed slice, so the frame costs no fixed capacity.

#[cfg(doc)]
use crate::junction::cross;
use crate::junction::geometry::Turn;
use crate::junction::model::InLane;
use serde::{Deserialize, Serialize};

/// Taken off a sensed speed of another car where a rule needs its slowest possible speed (the
/// sensors' speed error), m/s.
pub const SPEED_MARGIN: f32 = 1.0;

/// Noisy measurements of the car's own state. Position is metres along its route with the stop
/// line at 0 (negative before the intersection).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct OwnMeasurement {
    /// Measured position, metres.
    pub position: f32,
    /// Measured velocity, m/s, if the sensors give one.
    pub velocity: Option<f32>,
    /// Measured acceleration, m/s², if the sensors give one.
    pub acceleration: Option<f32>,
}

/// Where a detected car is relative to the intersection.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum Zone {
    /// On its incoming lane before the stop line.
    Approaching,
    /// In the intersection (any part of the car in `S`).
    Inside,
    /// Has left the intersection.
    Exited,
}

/// The "specific light" of Alg. 1 by which a car signals what it is doing (COND3). We use four
/// states (the paper has one); see `docs/PROTOCOL.md`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum Light {
    /// Not competing (SD mode, or done).
    Off,
    /// In the V2V ENTER algorithm (ENTER or ACK state).
    Negotiating,
    /// Has initiated MAINCTRL and holds an agreed order (with or without priority).
    Decided,
    /// Has committed to entering the intersection (or is in it).
    Crossing,
    /// A connected car that does not compete and decides by the SD rule (ours, for mixed
    /// traffic: [`crate::alg::mixed`]). Not a competing light; a car showing [`Light::Off`] is then
    /// one without V2V.
    Sd,
    /// A connected car that has left V2V for this crossing (it fell back to SD) and will send no
    /// `MSGENTER` any more (ours, [`crate::rules::Rules::sd_only_light`], `docs/PROTOCOL.md` §15): it
    /// decides by the SD rule like [`Light::Sd`], and a round that counts it as a competitor
    /// ends at once instead of waiting `F + 1` slots for it.
    SdOnly,
}

impl Light {
    /// True for the paper's "competing" light: negotiating, decided or crossing.
    pub fn is_on(self) -> bool {
        !matches!(self, Light::Off | Light::Sd | Light::SdOnly)
    }
}

/// Another car detected by the SD (camera, radar, lidar).
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct DetectedCar {
    /// Sensor track id: stable while the car is tracked; not the V2V UID.
    pub track: u16,
    /// The junction's incoming lane the car is (or was) on (on the paper's cross arm `k`'s is
    /// lane `k - 1`, [`cross::in_lane`]). A lane the junction does not have is an unknown
    /// state, treated as the worst ([`crate::junction::view::JunctionView::has_lane`]).
    pub lane: InLane,
    /// Distance of its front to its stop line, metres (negative once past the line).
    pub distance_m: f32,
    /// Its speed, m/s.
    pub speed: f32,
    /// Where it is.
    pub zone: Zone,
    /// Its light.
    pub light: Light,
    /// The turn its indicator shows, if the sensors see one. A connected car signals its
    /// route's turn (with [`crate::rules::Rules::route_aware_sd`], `docs/PROTOCOL.md` §15, the SD rule and
    /// the guards trust it); a car without V2V is never trusted, whatever it shows. `None`:
    /// not seen, or no indicator.
    ///
    /// [`crate::rules::Rules::route_aware_sd`]: crate::rules::Rules::route_aware_sd
    pub indicator: Option<Turn>,
}

impl DetectedCar {
    /// True if every numeric field is finite.
    pub fn is_finite(&self) -> bool {
        self.distance_m.is_finite() && self.speed.is_finite()
    }
}

/// The front-most approaching car among `seen` on `lane` (finite detections only): the car
/// whose `MSGENTER` a round expects from that lane.
pub fn front_approaching(lane: InLane, seen: &[DetectedCar]) -> Option<&DetectedCar> {
    seen.iter()
        .filter(|c| c.lane == lane && c.zone == Zone::Approaching && c.is_finite())
        .min_by(|a, b| a.distance_m.total_cmp(&b.distance_m))
}

/// An obstacle (usually a car) ahead on the car's own lane: COND2 of Alg. 1.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct FrontObstacle {
    /// Bumper-to-bumper gap, metres.
    pub gap_m: f32,
    /// Its speed, m/s.
    pub speed: f32,
}

/// Everything the sensors report in one slot.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SensorFrame<'a> {
    /// Own state measurements.
    pub own: OwnMeasurement,
    /// The nearest obstacle ahead on the own lane before the intersection (COND2), if any.
    pub front: Option<FrontObstacle>,
    /// Other cars detected within the sensing horizon, on the other arms.
    pub others: &'a [DetectedCar],
}

/// True if `c` is a car without V2V: mixed traffic is on ([`crate::rules::Rules::mixed_traffic`]) and
/// its light is off.
pub fn is_unconnected(c: &DetectedCar, p: &crate::params::Params) -> bool {
    p.rules.mixed_traffic && c.light == Light::Off
}

/// Below this sensed speed a car counts as standing (it can always stop), m/s; above the
/// sensors' speed noise.
pub const STANDING_SPEED: f32 = 0.5;
