//! Noisy sensors: the car's own position/velocity/acceleration, the other cars within the
//! sensing horizon (with their zones and lights, the "competing" light of Alg. 1), and the
//! obstacle ahead on the own lane (COND2). All noise comes from the run's seeded RNG.

use crate::error::ScenarioError;
use crate::vehicle::Vehicle;
use ftic_core::{DetectedCar, FrontObstacle, OwnMeasurement, Params};
use rand::Rng;
use rand_distr::{Distribution, Normal};
use serde::{Deserialize, Serialize};

/// Sensor noise and ranges (the `[sensors]` table of a scenario).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SensorConfig {
    /// σ of the own-position measurement, metres (GNSS + map matching).
    pub sigma_pos_m: f64,
    /// σ of the own-velocity measurement, m/s.
    pub sigma_vel: f64,
    /// σ of the own-acceleration measurement, m/s².
    pub sigma_acc: f64,
    /// σ of other cars' sensed distance, metres.
    pub sigma_other_m: f64,
    /// σ of other cars' sensed speed, m/s.
    pub sigma_other_speed: f64,
    /// Sensing horizon around the intersection, metres (the paper: 100–200 m).
    pub horizon_m: f64,
    /// Range within which an obstacle ahead on the own lane counts for COND2, metres (by default
    /// the sensing horizon: a follower never competes while its leader is on the lane).
    pub front_range_m: f64,
}

impl Default for SensorConfig {
    fn default() -> Self {
        SensorConfig {
            sigma_pos_m: 0.5,
            sigma_vel: 0.1,
            sigma_acc: 0.2,
            sigma_other_m: 0.3,
            sigma_other_speed: 0.1,
            horizon_m: 200.0,
            front_range_m: 200.0,
        }
    }
}

impl SensorConfig {
    /// Validates every field.
    pub fn validate(&self) -> Result<(), ScenarioError> {
        for (name, v) in [
            ("sigma_pos_m", self.sigma_pos_m),
            ("sigma_vel", self.sigma_vel),
            ("sigma_acc", self.sigma_acc),
            ("sigma_other_m", self.sigma_other_m),
            ("sigma_other_speed", self.sigma_other_speed),
            ("horizon_m", self.horizon_m),
            ("front_range_m", self.front_range_m),
        ] {
            if !v.is_finite() || v < 0.0 {
                return Err(ScenarioError {
                    field: format!("sensors.{name}"),
                    message: "must be finite and ≥ 0".into(),
                });
            }
        }
        Ok(())
    }
}

fn noisy<R: Rng>(x: f64, sigma: f64, rng: &mut R) -> f64 {
    if sigma > 0.0 {
        Normal::new(x, sigma).map_or(x, |n| n.sample(rng))
    } else {
        x
    }
}

/// Own-state measurement.
pub fn own<R: Rng>(car: &Vehicle, cfg: &SensorConfig, rng: &mut R) -> OwnMeasurement {
    OwnMeasurement {
        position: noisy(car.x, cfg.sigma_pos_m, rng) as f32,
        velocity: Some(noisy(car.v, cfg.sigma_vel, rng).max(0.0) as f32),
        acceleration: Some(noisy(car.a, cfg.sigma_acc, rng) as f32),
    }
}

/// What car `me` detects of the other cars on the road (`all[me]` and cars with
/// `active[j] == false` are skipped); the track id is the car's index.
pub fn detect<R: Rng>(
    me: usize,
    all: &[&Vehicle],
    active: &[bool],
    p: &Params,
    cfg: &SensorConfig,
    rng: &mut R,
    out: &mut Vec<DetectedCar>,
) {
    out.clear();
    for (j, c) in all.iter().enumerate() {
        if j == me || !active.get(j).copied().unwrap_or(false) {
            continue;
        }
        let zone = c.zone(p);
        let path = f64::from(c.route.path_length(p.lane_width_m));
        // distance from the intersection: before it, or after leaving it
        let away = if c.x <= 0.0 {
            -c.x
        } else {
            (c.x - path).max(0.0)
        };
        if away > cfg.horizon_m {
            continue;
        }
        out.push(DetectedCar {
            track: j as u16,
            arm: c.route.clane(),
            distance_m: noisy(-c.x, cfg.sigma_other_m, rng) as f32,
            speed: noisy(c.v, cfg.sigma_other_speed, rng).max(0.0) as f32,
            zone,
            light: c.light,
            // every car shows its turn; the core trusts only a connected car's
            indicator: Some(c.route.turn()),
        });
    }
}

/// The nearest obstacle ahead of `me` on its lane within `front_range_m`: before the line, on
/// its own incoming lane (a car whose rear has not cleared the lane's first subsection); past
/// the line, on its outgoing lane (a car whose front is out of the intersection, measured along
/// the outgoing lane), so that a faster car follows a slower one after the exit too.
pub fn front(
    me: usize,
    all: &[&Vehicle],
    active: &[bool],
    p: &Params,
    cfg: &SensorConfig,
) -> Option<FrontObstacle> {
    let c = all.get(me)?;
    let w = f64::from(p.lane_width_m);
    let l = f64::from(p.car_length_m);
    let out = |v: &Vehicle| v.x - f64::from(v.route.path_length(p.lane_width_m));
    let ahead = |j: usize, o: &Vehicle| -> Option<f64> {
        if j == me || !active.get(j).copied().unwrap_or(false) {
            return None;
        }
        if c.x <= 0.0 {
            let on_lane = o.route.clane() == c.route.clane() && o.x > c.x && o.x - l < w;
            on_lane.then_some(o.x - l - c.x)
        } else {
            let on_lane = o.route.nlane() == c.route.nlane() && out(o) > 0.0 && out(o) > out(c);
            on_lane.then(|| out(o) - l - out(c))
        }
    };
    all.iter()
        .enumerate()
        .filter_map(|(j, o)| ahead(j, o).map(|gap| (gap, o.v)))
        .filter(|(gap, _)| *gap <= cfg.front_range_m)
        .min_by(|a, b| a.0.total_cmp(&b.0))
        .map(|(gap, v)| FrontObstacle {
            gap_m: gap as f32,
            speed: v as f32,
        })
}
