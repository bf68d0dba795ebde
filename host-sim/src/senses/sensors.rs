//! Noisy sensors: the car's own position/velocity/acceleration, the other cars within the
//! sensing horizon (with their zones and lights, the "competing" light of Alg. 1), and the
//! obstacle ahead on the own lane (COND2). All noise comes from the run's seeded RNG.

use crate::car::vehicle::Vehicle;
use crate::car::way::Way;
use crate::error::ScenarioError;
use ftic_core::{DetectedCar, FrontObstacle, Light, OwnMeasurement, Params, Zone};
use rand::Rng;
use rand_distr::{Distribution, Normal};
use serde::{Deserialize, Serialize};
use std::cmp::Ordering;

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
    /// Occlusion: this many cars are seen on each lane — the nearest to the intersection on each
    /// incoming lane (cars inside it count with their incoming lane) and the nearest to it on
    /// each outgoing lane; of the cars behind them only those that some rule of the core may
    /// act on (inside, with a competing light, or near their line: docs/PROTOCOL.md §12). `0`:
    /// every car within the horizon, as the paper assumes. Not given (`None`):
    /// [`NEAREST_PER_LANE`], or every car in the paper mode ([`SensorConfig::lane_bound`]).
    /// With no lane holding more, the detections (and their noise draws) are the same.
    pub nearest_per_lane: Option<u32>,
    /// Independent sensor channels for the other cars, 1 or 2 (default [`SENSOR_CHANNELS`]). A
    /// sensor fault hits the primary channel; a second, healthy channel is fused in
    /// ([`crate::senses::sensor_fusion`], docs/PROTOCOL.md §12). Without faults two channels give
    /// exactly the detections of one.
    pub channels: u8,
    /// With two channels: a track that only one channel reports counts from that channel's
    /// second report in a row (the first slot of the fusion takes every track), so a faulty
    /// channel's one-slot phantoms are not fused in ([`crate::senses::sensor_fusion`],
    /// docs/PROTOCOL.md §12). On by default; `false` keeps the plain union.
    #[serde(skip_serializing_if = "is_true")]
    pub confirm_tracks: bool,
}

fn is_true(b: &bool) -> bool {
    *b
}

/// The sensor channels of a car when a scenario does not say ([`SensorConfig::channels`]).
pub const SENSOR_CHANNELS: u8 = 2;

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
            nearest_per_lane: None,
            channels: SENSOR_CHANNELS,
            confirm_tracks: true,
        }
    }
}

/// The cars seen per lane when a scenario does not say ([`SensorConfig::nearest_per_lane`]): a
/// queue's front four, as a camera or radar sees it; behind them the sensors still show every car
/// a rule may act on (docs/PROTOCOL.md §12).
pub const NEAREST_PER_LANE: u32 = 4;

impl SensorConfig {
    /// The default noise with the paper's sight: every car within the horizon.
    pub fn paper() -> SensorConfig {
        SensorConfig {
            nearest_per_lane: Some(0),
            ..SensorConfig::default()
        }
    }

    /// The most cars seen per lane, `None` for every car: the scenario's
    /// [`SensorConfig::nearest_per_lane`] (`0`: every car), or if it does not say,
    /// [`NEAREST_PER_LANE`] — every car in the `paper` mode.
    pub fn lane_bound(&self, paper: bool) -> Option<usize> {
        let k = match self.nearest_per_lane {
            Some(k) => k,
            None if paper => 0,
            None => NEAREST_PER_LANE,
        };
        (k > 0).then(|| usize::try_from(k).unwrap_or(usize::MAX))
    }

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
        if !(1..=2).contains(&self.channels) {
            return Err(ScenarioError {
                field: "sensors.channels".into(),
                message: format!("{} channels (1 or 2)", self.channels),
            });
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

/// What one car sensed in one slot: its own state, the obstacle ahead, the other cars — the
/// owned reading a driver hands to the controller as a [`ftic_core::SensorFrame`].
#[derive(Clone, Debug, PartialEq)]
pub struct Reading {
    /// Its own position, velocity and acceleration.
    pub own: OwnMeasurement,
    /// The obstacle ahead, if any.
    pub front: Option<FrontObstacle>,
    /// The other cars it detects.
    pub others: Vec<DetectedCar>,
}

impl Reading {
    /// The reading as the core's sensor frame.
    pub fn frame(&self) -> ftic_core::SensorFrame<'_> {
        ftic_core::SensorFrame {
            own: self.own,
            front: self.front,
            others: &self.others,
        }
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

/// What the sensors read of one car on the road, computed once per slot ([`Road`]) instead of
/// once per observer.
#[derive(Clone, Copy, Debug)]
struct Seen {
    index: usize,
    x: f64,
    v: f64,
    /// Metres from the intersection: before it, or after leaving it.
    away: f64,
    /// Metres of the front past the end of its path through `S`.
    out: f64,
    zone: Zone,
    light: Light,
    way: Way,
    /// A car some rule of the core may act on: always seen ([`Road::visible`]).
    salient: bool,
}

/// Margins on the true speed and distance (against the sensing noise) within which an
/// approaching car counts as near its line ([`ftic_core::alg::sd::claim_distance`]).
const NEAR_SPEED_MARGIN: f64 = 1.0;
const NEAR_DISTANCE_MARGIN_M: f64 = 5.0;

/// True for a car that some rule of the core may act on (docs/PROTOCOL.md §12): inside, with a
/// competing light (negotiating, decided, crossing), or approaching within its claim distance
/// of the line (which covers every car that cannot stop before it any more) — the cars the SD
/// rule, the V2V guards and the exit wait can be held up by.
fn salient(zone: Zone, light: Light, away: f64, v: f64, p: &Params) -> bool {
    match zone {
        Zone::Inside => true,
        Zone::Exited => false,
        Zone::Approaching => {
            let claim = ftic_core::alg::sd::claim_distance((v + NEAR_SPEED_MARGIN) as f32, p);
            light.is_on() || away <= f64::from(claim) + NEAR_DISTANCE_MARGIN_M
        }
    }
}

/// The cars on the road at the start of a slot, as every car's sensors read them.
#[derive(Clone, Debug, Default)]
pub struct Road {
    seen: Vec<Seen>,
    /// Per lane, positions in `seen` nearest to the junction first: the incoming lanes (in the
    /// junction's order; cars not yet out of it), then the outgoing lanes (cars out of it).
    lanes: Vec<Vec<usize>>,
    /// How many of `lanes` are incoming.
    incoming: usize,
    /// The buffer of [`Road::visible`], kept from car to car.
    visible: Vec<usize>,
}

impl Road {
    /// The number of cars on the road.
    pub fn len(&self) -> usize {
        self.seen.len()
    }

    /// True if no car is on the road.
    pub fn is_empty(&self) -> bool {
        self.seen.is_empty()
    }

    /// The cars on the road, as (index, car) in the order of their indices, on a junction of
    /// `lanes` (incoming, outgoing) lanes (reusing the buffers).
    pub fn read<'a>(
        &mut self,
        on_road: impl IntoIterator<Item = (usize, &'a Vehicle)>,
        (incoming, outgoing): (usize, usize),
        p: &Params,
    ) {
        self.seen.clear();
        for (j, c) in on_road {
            let path = f64::from(c.way.path_m);
            let away = if c.x <= 0.0 {
                -c.x
            } else {
                (c.x - path).max(0.0)
            };
            let zone = c.zone(p);
            self.seen.push(Seen {
                index: j,
                x: c.x,
                v: c.v,
                away,
                out: c.x - path,
                zone,
                light: c.light,
                way: c.way,
                salient: salient(zone, c.light, away, c.v, p),
            });
        }
        for lane in self.lanes.iter_mut() {
            lane.clear();
        }
        self.lanes.resize_with(incoming + outgoing, Vec::new);
        self.incoming = incoming;
        for (k, c) in self.seen.iter().enumerate() {
            let lane = match c.zone {
                Zone::Exited => incoming + usize::from(c.way.to.index()),
                _ => usize::from(c.way.from.index()),
            };
            if let Some(l) = self.lanes.get_mut(lane) {
                l.push(k);
            }
        }
        let seen = &self.seen;
        let (incoming, outgoing) = self.lanes.split_at_mut(self.incoming);
        for lane in incoming {
            // the front-most first: the largest position along the route
            lane.sort_by(|&a, &b| seen[b].x.total_cmp(&seen[a].x).then(a.cmp(&b)));
        }
        for lane in outgoing {
            lane.sort_by(|&a, &b| seen[a].out.total_cmp(&seen[b].out).then(a.cmp(&b)));
        }
    }

    /// The positions in `seen` of the cars `me` sees, in the order of `seen`: the `k` nearest
    /// the intersection on each lane, and behind them every salient car ([`salient`]).
    fn visible(&self, me: usize, k: usize, into: &mut Vec<usize>) {
        into.clear();
        for lane in &self.lanes {
            let mut others = lane.iter().copied().filter(|&s| self.seen[s].index != me);
            into.extend(others.by_ref().take(k));
            into.extend(others.filter(|&s| self.seen[s].salient));
        }
        into.sort_unstable();
    }
}

/// What car `me` detects of the other cars on the `road` (within the sensing horizon), at most
/// `lane_bound` per lane ([`SensorConfig::lane_bound`]); the track id is the car's index.
pub fn detect<R: Rng>(
    me: usize,
    road: &mut Road,
    cfg: &SensorConfig,
    lane_bound: Option<usize>,
    rng: &mut R,
    out: &mut Vec<DetectedCar>,
) {
    out.clear();
    if let Some(k) = lane_bound {
        if road.lanes.iter().any(|l| l.len() > k) {
            let mut visible = std::mem::take(&mut road.visible);
            road.visible(me, k, &mut visible);
            let seen = visible.iter().map(|&s| &road.seen[s]);
            push_detections(seen, me, cfg, rng, out);
            road.visible = visible;
            return;
        }
    }
    push_detections(road.seen.iter(), me, cfg, rng, out);
}

/// The noisy detections of `cars` within the horizon (not `me`), in their order.
fn push_detections<'a, R: Rng>(
    cars: impl Iterator<Item = &'a Seen>,
    me: usize,
    cfg: &SensorConfig,
    rng: &mut R,
    out: &mut Vec<DetectedCar>,
) {
    // `away` not above the horizon: a NaN position is detected (and rejected by the core)
    for c in cars
        .filter(|c| c.index != me && c.away.partial_cmp(&cfg.horizon_m) != Some(Ordering::Greater))
    {
        out.push(DetectedCar {
            track: c.index as u16,
            lane: c.way.from,
            distance_m: noisy(-c.x, cfg.sigma_other_m, rng) as f32,
            speed: noisy(c.v, cfg.sigma_other_speed, rng).max(0.0) as f32,
            zone: c.zone,
            light: c.light,
            // every car shows its turn; the core trusts only a connected car's
            indicator: Some(c.way.turn),
        });
    }
}

/// The nearest obstacle ahead of `me` on its lane within `front_range_m`. With
/// [`ftic_core::Rules::path_following`] (docs/PROTOCOL.md §17): the nearest car ahead on its own path — a
/// car of its incoming lane whose rear is still on the part of the path both routes share
/// (before the line, inside, and on the outgoing lane for the same route), and past the line a
/// car ahead on its outgoing lane — before the line too if `whole_path` (a car that has committed
/// to entering, or a human driver: COND2 does not matter to them any more). Without (the paper's
/// sensors): before the line, on its own
/// incoming lane (a car whose rear has not cleared the lane's first subsection); past the line,
/// on its outgoing lane (a car whose front is out of the intersection, measured along the
/// outgoing lane), so that a faster car follows a slower one after the exit too.
pub fn front(
    me: &Vehicle,
    me_index: usize,
    road: &Road,
    p: &Params,
    cfg: &SensorConfig,
    whole_path: bool,
) -> Option<FrontObstacle> {
    let nearest = if p.rules.path_following {
        let on_path = front_on_path(me, me_index, road, p);
        let out = (me.x > 0.0 || whole_path)
            .then(|| front_on_outgoing(me, me_index, road, p))
            .flatten();
        match (on_path, out) {
            (Some(a), Some(b)) => Some(if b.0 < a.0 { b } else { a }),
            (a, b) => a.or(b),
        }
    } else if me.x <= 0.0 {
        front_on_incoming(me, me_index, road, p)
    } else {
        front_on_outgoing(me, me_index, road, p)
    };
    nearest
        .filter(|(gap, _)| *gap <= cfg.front_range_m)
        .map(|(gap, v)| FrontObstacle {
            gap_m: gap as f32,
            speed: v as f32,
        })
}

/// Before the line: the car ahead on the own incoming lane, from the lane's list (front-most
/// first), so a car looks at the few cars ahead of it instead of every car: the candidates are
/// the list's prefix ahead of `me`; the gap grows with the position, so the nearest are its last
/// entries, and among equal gaps the lowest index wins (as a scan of every car finds it, tested).
fn front_on_incoming(me: &Vehicle, me_index: usize, road: &Road, p: &Params) -> Option<(f64, f64)> {
    let (w, l) = (
        f64::from(p.vehicle.lane_width_m),
        f64::from(p.vehicle.car_length_m),
    );
    let lane = road.lanes.get(usize::from(me.way.from.index()))?;
    let ahead = lane.partition_point(|&s| road.seen[s].x > me.x);
    let mut best: Option<(f64, usize, f64)> = None;
    for o in lane[..ahead].iter().rev().map(|&s| &road.seen[s]) {
        if o.index == me_index {
            continue;
        }
        let gap = o.x - l - me.x;
        match best {
            Some((g, ..)) if gap > g => break,
            // farther cars have a larger rear position: none passes this test either
            None if o.x - l >= w => break,
            Some((_, k, _)) if o.index > k || o.x - l >= w => {}
            _ => best = Some((gap, o.index, o.v)),
        }
    }
    best.map(|(gap, _, v)| (gap, v))
}

/// The car ahead on the own path among the cars of the own incoming lane that are not out of
/// the intersection: the nearest whose rear is still on the part of the path both share
/// (the cross's [`ftic_core::junction::view::JunctionView::shared_m`]: the shorter path, all of
/// it on one route), the lowest index among equal gaps.
fn front_on_path(me: &Vehicle, me_index: usize, road: &Road, p: &Params) -> Option<(f64, f64)> {
    let l = f64::from(p.vehicle.car_length_m);
    let lane = road.lanes.get(usize::from(me.way.from.index()))?;
    let ahead = lane.partition_point(|&s| road.seen[s].x > me.x);
    let mut best: Option<(f64, usize, f64)> = None;
    for o in lane[..ahead].iter().rev().map(|&s| &road.seen[s]) {
        let gap = o.x - l - me.x;
        if best.is_some_and(|(g, ..)| gap > g) {
            break;
        }
        let better = best.is_none_or(|(g, k, _)| gap < g || o.index < k);
        let shared = if o.way.movement == me.way.movement {
            f64::INFINITY
        } else {
            f64::from(me.way.path_m.min(o.way.path_m))
        };
        if o.index != me_index && o.x - l < shared && better {
            best = Some((gap, o.index, o.v));
        }
    }
    best.map(|(gap, _, v)| (gap, v))
}

/// Past the line: the car ahead on the own outgoing lane (a car whose front is farther out,
/// measured along the outgoing lane), by looking at every car — the candidates are on that
/// lane's list and, still inside with their fronts out, on the incoming ones; the nearest, the
/// lowest index among equals.
fn front_on_outgoing(me: &Vehicle, me_index: usize, road: &Road, p: &Params) -> Option<(f64, f64)> {
    let l = f64::from(p.vehicle.car_length_m);
    let out_me = me.x - f64::from(me.way.path_m);
    road.seen
        .iter()
        .filter(|o| o.index != me_index)
        .filter(|o| o.way.to == me.way.to && o.out > 0.0 && o.out > out_me)
        .map(|o| (o.out - l - out_me, o.v))
        .min_by(|a, b| a.0.total_cmp(&b.0))
}

#[cfg(test)]
mod tests {
    use super::*;
    use ftic_core::junction::geometry::{Arm, Turn};
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    fn car(uid: u32, arm: Arm, turn: Turn, x: f64) -> Vehicle {
        Vehicle {
            uid,
            way: Way::on_cross(ftic_core::Route::with_turn(arm, turn), 3.5),
            x,
            v: 8.0,
            a: 0.0,
            light: Light::Off,
        }
    }

    fn detect_all(cars: &[Vehicle], me: usize, cfg: &SensorConfig) -> Vec<DetectedCar> {
        let p = Params::default();
        let mut road = Road::default();
        road.read(cars.iter().enumerate(), (4, 4), &p);
        let mut out = Vec::new();
        detect(
            me,
            &mut road,
            cfg,
            cfg.lane_bound(false),
            &mut ChaCha8Rng::seed_from_u64(7),
            &mut out,
        );
        out
    }

    /// A queue of ten on A2, six cars gone down A3's outgoing lane, the observer on A1: with
    /// occlusion it sees A2's four front cars (the one inside first) and A3's four nearest
    /// leaving cars; without, everyone.
    #[test]
    fn occluding_sensors_see_the_nearest_cars_of_each_lane() {
        let mut cars = vec![car(1, Arm::A1, Turn::Straight, -30.0)];
        cars.push(car(2, Arm::A2, Turn::Right, 2.0));
        for k in 0..9 {
            cars.push(car(
                3 + k,
                Arm::A2,
                Turn::Straight,
                -5.0 - 7.0 * f64::from(k),
            ));
        }
        for k in 0..6 {
            cars.push(car(
                20 + k,
                Arm::A1,
                Turn::Straight,
                40.0 + 9.0 * f64::from(k),
            ));
        }
        let all = detect_all(&cars, 0, &SensorConfig::paper());
        assert_eq!(all.len(), cars.len() - 1);
        let seen: Vec<u16> = detect_all(&cars, 0, &SensorConfig::default())
            .iter()
            .map(|d| d.track)
            .collect();
        // A2: the car inside (index 1) and the three queued nearest the line; outgoing A3
        // (A1 straight leaves on A3): the four just out
        assert_eq!(seen, vec![1, 2, 3, 4, 11, 12, 13, 14]);
    }

    /// Behind a lane's four nearest cars the sensors still see every car a rule may act on: one
    /// that could claim the intersection (near its line at speed) and one with a competing light;
    /// the others behind stay hidden. Cars 5 and 7 would be hidden by the four alone.
    #[test]
    fn cars_a_rule_may_act_on_are_seen_behind_a_queue() {
        let mut cars = vec![car(1, Arm::A1, Turn::Straight, -30.0)];
        // A2: three cars inside (left turns), one at its line, then one close behind at 8 m/s
        for (k, x) in [14.0, 8.0, 2.0, -0.5, -7.0, -40.0, -60.0]
            .into_iter()
            .enumerate()
        {
            cars.push(car(2 + k as u32, Arm::A2, Turn::Left, x));
        }
        cars[7].light = Light::Crossing; // committed, far back
        let cfg = SensorConfig::default();
        let seen: Vec<u16> = detect_all(&cars, 0, &cfg).iter().map(|d| d.track).collect();
        assert_eq!(seen, vec![1, 2, 3, 4, 5, 7]);
        let p = Params::default();
        assert!(salient(Zone::Approaching, Light::Off, 7.0, 8.0, &p));
        assert!(!salient(Zone::Approaching, Light::Off, 40.0, 8.0, &p));
        assert!(salient(Zone::Approaching, Light::Decided, 60.0, 0.0, &p));
        assert!(!salient(Zone::Approaching, Light::SdOnly, 60.0, 0.0, &p));
        assert!(salient(Zone::Inside, Light::Off, 0.0, 0.0, &p));
        assert!(!salient(Zone::Exited, Light::Crossing, 0.0, 12.0, &p));
    }

    /// With no lane holding more cars than the bound, occlusion changes nothing: the same
    /// detections with the same noise.
    #[test]
    fn occlusion_without_a_long_lane_is_the_paper_sensor() {
        let cars = vec![
            car(1, Arm::A1, Turn::Straight, -30.0),
            car(2, Arm::A2, Turn::Left, -12.0),
            car(3, Arm::A2, Turn::Straight, -25.0),
            car(4, Arm::A4, Turn::Right, 3.0),
        ];
        let cfg = SensorConfig {
            nearest_per_lane: Some(2),
            ..SensorConfig::default()
        };
        assert_eq!(
            detect_all(&cars, 0, &cfg),
            detect_all(&cars, 0, &SensorConfig::paper())
        );
    }

    /// The paper's sensors (every car) with `0` or in the paper mode; four per lane otherwise.
    #[test]
    fn the_lane_bound_is_four_unless_the_paper_or_the_scenario_says() {
        let default = SensorConfig::default();
        assert_eq!(default.lane_bound(false), Some(4));
        assert_eq!(default.lane_bound(true), None);
        assert_eq!(SensorConfig::paper().lane_bound(false), None);
        let two = SensorConfig {
            nearest_per_lane: Some(2),
            ..SensorConfig::default()
        };
        assert_eq!(two.lane_bound(true), Some(2));
        assert!(SensorConfig::paper().validate().is_ok());
    }

    /// The car ahead before the line by looking at every car (the rule `front_on_incoming`
    /// implements with the lane list).
    fn front_by_scan(me: &Vehicle, me_index: usize, road: &Road, p: &Params) -> Option<(f64, f64)> {
        let (w, l) = (
            f64::from(p.vehicle.lane_width_m),
            f64::from(p.vehicle.car_length_m),
        );
        road.seen
            .iter()
            .filter(|o| o.index != me_index)
            .filter(|o| o.way.from == me.way.from && o.x > me.x && o.x - l < w)
            .map(|o| (o.x - l - me.x, o.v))
            .min_by(|a, b| a.0.total_cmp(&b.0))
    }

    /// The lane lists find the car ahead that looking at every car finds, on crowded lanes with
    /// ties and cars inside and out.
    #[test]
    fn the_car_ahead_from_the_lane_list_is_the_one_a_scan_finds() {
        use rand::Rng;
        let p = Params::default();
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let mut found = 0;
        for _ in 0..300 {
            let n = rng.random_range(1..30);
            let cars: Vec<Vehicle> = (0..n)
                .map(|k| {
                    let arm = Arm::ALL[rng.random_range(0..2)];
                    let turn = [Turn::Left, Turn::Straight, Turn::Right][rng.random_range(0..3)];
                    // coarse positions: ties
                    let x = f64::from(rng.random_range(-40i32..20)) * 0.5;
                    car(k, arm, turn, x)
                })
                .collect();
            let mut road = Road::default();
            road.read(cars.iter().enumerate(), (4, 4), &p);
            for (i, me) in cars.iter().enumerate().filter(|(_, c)| c.x <= 0.0) {
                let lanes = front_on_incoming(me, i, &road, &p);
                assert_eq!(
                    lanes,
                    front_by_scan(me, i, &road, &p),
                    "car {i} of {cars:?}"
                );
                found += usize::from(lanes.is_some());
            }
        }
        assert!(found > 500, "{found}");
    }
}
