//! Traffic demand for the efficiency benchmark ([`crate::sumo::efficiency`]): Poisson arrivals per
//! lane, random routes, one desired speed, as one list of trips that becomes both an ftic
//! [`Scenario`] and a SUMO route file, so that both simulators drive **the same arrivals,
//! routes and speeds**. A pure function of its seed.

use crate::air::radio::ChannelConfig;
use crate::error::XmlError;
use crate::scenario::seeded;
use crate::scenario::{CarConfig, ParamsOverride, Scenario};
use ftic_core::Params;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

/// Seconds of demand of the benchmark's default plan (`ftic-sim efficiency --duration`).
pub const DURATION_S: f64 = 300.0;

/// Slot length of both simulators, seconds (`T` of the paper, SUMO's `--step-length`).
pub const STEP_S: f64 = 0.1;

/// Smallest gap between two arrivals on one lane, seconds: a later Poisson arrival is pushed
/// back to keep it (the stopping distance at 12 m/s plus a gap is about 2 s of driving).
pub const MIN_HEADWAY_S: f64 = 3.0;

/// Distance of the entry point from the stop line, metres (both simulators' arms are 200 m).
pub const ARM_M: f64 = 200.0;

/// Every car's entry speed, m/s: its desired speed, the default `cruise_speed` (a test holds
/// them equal).
pub const DESIRED_SPEED: f64 = 12.0;

/// Poisson arrivals on one lane, slot by slot: exponential gaps at `rate` cars per second until
/// `duration_s`, each arrival at least [`MIN_HEADWAY_S`] after the previous one and not before
/// `first_slot` (a later one is pushed back). Draws from the caller's generator, so the caller
/// may draw a car's other properties between two arrivals (the sweep's load generator,
/// [`crate::scenario::traffic::poisson_traffic`], and [`Demand::poisson`] both do).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LaneArrivals {
    rate: f64,
    duration_s: f64,
    t: f64,
    earliest: u32,
}

impl LaneArrivals {
    /// A lane with no arrival yet.
    pub fn new(rate: f64, duration_s: f64, first_slot: u32) -> LaneArrivals {
        LaneArrivals {
            rate: rate.max(1e-9),
            duration_s,
            t: 0.0,
            earliest: first_slot,
        }
    }

    /// The slot of the next arrival, or `None` once past the duration.
    pub fn next_slot<R: Rng>(&mut self, rng: &mut R) -> Option<u32> {
        let u: f64 = rng.random_range(f64::MIN_POSITIVE..1.0);
        self.t += -u.ln() / self.rate;
        if self.t > self.duration_s {
            return None;
        }
        let slot = ((self.t / STEP_S) as u32 + 1).max(self.earliest);
        self.earliest = slot + (MIN_HEADWAY_S / STEP_S).round() as u32;
        Some(slot)
    }
}

/// The lanes, by number ([`Trip::clane`], [`Trip::nlane`]), of the movement a SUMO route drives
/// from its first edge to its second, on the given lane of the first if the vehicle names one
/// (`departLane`); `None` if it drives none of the junction's movements.
pub type RouteLanes<'a> = dyn Fn(&str, &str, Option<&str>) -> Option<(u8, u8)> + 'a;

/// One car: when it is due at its entry point, and where it goes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Trip {
    /// Its UID in ftic and its id (`v{id}`) in SUMO.
    pub id: u32,
    /// Slot in which it appears (slot 1 starts at time 0).
    pub slot: u32,
    /// Incoming arm, 1..=4 counter-clockwise from the south.
    pub clane: u8,
    /// Outgoing arm, 1..=4, not `clane`.
    pub nlane: u8,
}

impl Trip {
    /// The time it is due at its entry point, seconds.
    pub fn depart_s(&self) -> f64 {
        f64::from(self.slot - 1) * STEP_S
    }
}

/// A demand: the trips of all four lanes, sorted by departure.
#[derive(Clone, Debug, PartialEq)]
pub struct Demand {
    /// Cars per second per lane asked for.
    pub rate_per_lane: f64,
    /// Seconds over which cars arrive.
    pub duration_s: f64,
    /// The seed it was drawn from.
    pub seed: u64,
    /// The trips.
    pub trips: Vec<Trip>,
}

impl Demand {
    /// [`Demand::poisson_on`] the paper's cross.
    pub fn poisson(rate_per_lane: f64, duration_s: f64, seed: u64) -> Demand {
        Demand::poisson_on(&seeded::choices(None), rate_per_lane, duration_s, seed)
    }

    /// Poisson arrivals with `rate_per_lane` cars per second on each incoming lane of a junction
    /// whose lanes have `choices` ([`crate::junction::Map::choices`]) over `duration_s`, at least
    /// [`MIN_HEADWAY_S`] apart per lane, each car's movement drawn uniformly from its lane's.
    pub fn poisson_on(
        choices: &[Vec<u8>],
        rate_per_lane: f64,
        duration_s: f64,
        seed: u64,
    ) -> Demand {
        let mut rng = ChaCha8Rng::seed_from_u64(seed ^ 0xd3ad_0f10_75a1_0000);
        let mut trips = Vec::new();
        for (clane, to) in (1..=u8::MAX).zip(choices) {
            let Ok(n) = u8::try_from(to.len()) else {
                continue;
            };
            if n == 0 {
                continue;
            }
            let mut lane = LaneArrivals::new(rate_per_lane, duration_s, 1);
            while let Some(slot) = lane.next_slot(&mut rng) {
                let turn = rng.random_range(1..=n);
                trips.push(Trip {
                    id: 0,
                    slot,
                    clane,
                    nlane: to[usize::from(turn - 1)],
                });
            }
        }
        trips.sort_by_key(|t| (t.slot, t.clane));
        for (i, t) in trips.iter_mut().enumerate() {
            t.id = i as u32 + 1;
        }
        Demand {
            rate_per_lane,
            duration_s,
            seed,
            trips,
        }
    }

    /// The demand of a SUMO route file on a junction with `lanes` incoming lanes: every
    /// `<vehicle>` (its route inline or named) and every `<trip from= to=>` that drives one of
    /// the junction's movements (two edges, which `movement` turns into the lanes' numbers —
    /// [`crate::sumo::site::Site::trip_lanes`], given the vehicle's numeric `departLane` if it
    /// has one), due at its `depart` time; UIDs 1.. in departure order. Anything else —
    /// another edge, a route through more edges, a U-turn, a `depart` that is not a time — is an
    /// error naming the vehicle. `seed` seeds the ftic side (sensor noise, radio).
    pub fn from_sumo_routes(
        xml: &str,
        seed: u64,
        lanes: usize,
        movement: &RouteLanes<'_>,
    ) -> Result<Demand, XmlError> {
        let doc = roxmltree::Document::parse(xml).map_err(XmlError::Syntax)?;
        let named: std::collections::HashMap<&str, &str> = doc
            .descendants()
            .filter(|n| n.has_tag_name("route"))
            .filter_map(|n| Some((n.attribute("id")?, n.attribute("edges")?)))
            .collect();
        let mut trips = Vec::new();
        for v in doc
            .descendants()
            .filter(|n| n.has_tag_name("vehicle") || n.has_tag_name("trip"))
        {
            trips.push(vehicle_trip(v, &named, movement)?);
        }
        if trips.is_empty() {
            return Err(XmlError::NoVehicles);
        }
        trips.sort_by_key(|t| (t.slot, t.clane));
        for (i, t) in trips.iter_mut().enumerate() {
            t.id = i as u32 + 1;
        }
        let duration_s = trips
            .iter()
            .map(|t| t.depart_s())
            .fold(0.0, f64::max)
            .max(STEP_S);
        Ok(Demand {
            rate_per_lane: trips.len() as f64 / lanes.max(1) as f64 / duration_s,
            duration_s,
            seed,
            trips,
        })
    }

    /// The ftic scenario of this demand over `channel`, with `params` (every car 200 m out at
    /// [`DESIRED_SPEED`]); it runs until every car has left, or an hour after the last arrival.
    pub fn scenario(&self, channel: ChannelConfig, params: ParamsOverride) -> Scenario {
        let cars = self
            .trips
            .iter()
            .map(|t| CarConfig {
                uid: t.id,
                clane: t.clane,
                nlane: t.nlane,
                from: None,
                to: None,
                distance_m: ARM_M,
                speed: DESIRED_SPEED,
                arrival_slot: t.slot,
                driver: Default::default(),
                clock: Default::default(),
                sensor_fault: Default::default(),
                certificate: Default::default(),
                other_map: false,
            })
            .collect();
        let last = self.trips.iter().map(|t| t.slot).max().unwrap_or(1);
        Scenario::new(format!("demand-{}-{}", self.rate_per_lane, self.seed), cars)
            .with_description(format!(
                "Poisson demand, {} cars/s per lane for {} s",
                self.rate_per_lane, self.duration_s
            ))
            .with_seed(self.seed)
            .with_max_slots(last + (3600.0 / STEP_S) as u32)
            .with_params(params)
            .with_channel(channel)
    }

    /// SUMO's vehicle type of the demand's cars (`car`): ftic's car (length, limits and desired
    /// speed of [`Params::default`]), a 1 s headway and 2 m gap as ftic's follow law, no driver
    /// imperfection. The route file itself is the junction's ([`crate::sumo::site::Site::demand_routes`]).
    pub fn sumo_vtype() -> String {
        let p = Params::default();
        format!(
            r#"<vType id="car" length="{}" minGap="2.0" accel="{}" decel="{}" emergencyDecel="9.0" maxSpeed="{}" speedFactor="1" speedDev="0" sigma="0" tau="1.0"/>"#,
            p.vehicle.car_length_m,
            p.vehicle.accel_max,
            p.vehicle.brake_max,
            p.vehicle.cruise_speed
        )
    }

    /// Cars that arrive, per hour, over the whole intersection.
    pub fn cars_per_hour(&self) -> f64 {
        self.trips.len() as f64 * 3600.0 / self.duration_s.max(1e-9)
    }
}

/// The trip of one `<vehicle>` or `<trip>` of a SUMO route file ([`Demand::from_sumo_routes`]),
/// `id` 0 until the trips are numbered; `named` holds the file's `<route id edges>`.
fn vehicle_trip(
    v: roxmltree::Node<'_, '_>,
    named: &std::collections::HashMap<&str, &str>,
    movement: &RouteLanes<'_>,
) -> Result<Trip, XmlError> {
    let id = v.attribute("id").unwrap_or("?");
    let edges = if v.has_tag_name("trip") {
        format!(
            "{} {}",
            v.attribute("from").unwrap_or(""),
            v.attribute("to").unwrap_or("")
        )
    } else if let Some(r) = v.attribute("route") {
        named
            .get(r)
            .ok_or_else(|| XmlError::NoRoute {
                vehicle: id.to_string(),
                route: Some(r.to_string()),
            })?
            .to_string()
    } else {
        v.children()
            .find(|c| c.has_tag_name("route"))
            .and_then(|c| c.attribute("edges"))
            .ok_or_else(|| XmlError::NoRoute {
                vehicle: id.to_string(),
                route: None,
            })?
            .to_string()
    };
    let e: Vec<&str> = edges.split_whitespace().collect();
    let lane = v
        .attribute("departLane")
        .filter(|l| l.parse::<u32>().is_ok());
    let lanes = match e.as_slice() {
        [a, b] => movement(a, b, lane),
        _ => None,
    };
    let Some((clane, nlane)) = lanes else {
        return Err(XmlError::NotAMovement {
            vehicle: id.to_string(),
            edges,
        });
    };
    let depart: f64 = v
        .attribute("depart")
        .and_then(|d| d.parse().ok())
        .filter(|d: &f64| d.is_finite() && *d >= 0.0)
        .ok_or_else(|| XmlError::BadDepart {
            vehicle: id.to_string(),
        })?;
    Ok(Trip {
        id: 0,
        slot: (depart / STEP_S).round() as u32 + 1,
        clane,
        nlane,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn demand_is_deterministic_and_keeps_the_headway() {
        let d = Demand::poisson(0.15, 300.0, 7);
        assert_eq!(d, Demand::poisson(0.15, 300.0, 7));
        assert_ne!(d, Demand::poisson(0.15, 300.0, 8));
        // about 0.15 × 300 × 4 = 180 cars
        assert!((120..=240).contains(&d.trips.len()), "{}", d.trips.len());
        for lane in 1..=4u8 {
            let slots: Vec<u32> = d
                .trips
                .iter()
                .filter(|t| t.clane == lane)
                .map(|t| t.slot)
                .collect();
            assert!(slots.windows(2).all(|w| w[1] >= w[0] + 30), "lane {lane}");
        }
        assert!(d.trips.iter().all(|t| t.clane != t.nlane));
        let s = d.scenario(ChannelConfig::Perfect, Default::default());
        s.validate().unwrap();
        assert_eq!(s.cars.len(), d.trips.len());
    }

    #[test]
    fn the_constants_are_the_simulators_own() {
        let p = Params::default();
        assert_eq!(DESIRED_SPEED, f64::from(p.vehicle.cruise_speed));
        assert_eq!(STEP_S as f32, p.paper.slot_s);
        assert!(Demand::sumo_vtype().contains(r#"length="4.5" minGap="2.0" accel="2" decel="6""#));
    }
}

#[cfg(test)]
mod route_file_tests {
    use super::*;

    /// The paper's cross as the co-simulation names it: `in<k>` to `out<m>`, `m ≠ k`.
    fn cross(from: &str, to: &str, _lane: Option<&str>) -> Option<(u8, u8)> {
        let k: u8 = from.strip_prefix("in")?.parse().ok()?;
        let m: u8 = to.strip_prefix("out")?.parse().ok()?;
        ((1..=4).contains(&k) && (1..=4).contains(&m) && k != m).then_some((k, m))
    }

    #[test]
    fn a_route_file_gives_its_trips_at_their_times() {
        let named = r#"<routes><route id="a" edges="in3 out1"/>
            <vehicle id="x" depart="2.5" route="a"/><trip id="y" depart="0" from="in2" to="out4"/></routes>"#;
        let d = Demand::from_sumo_routes(named, 1, 4, &cross).unwrap();
        assert!((d.rate_per_lane - 2.0 / 4.0 / 2.5).abs() < 1e-9);
        let t = d.trips;
        assert_eq!((t[0].clane, t[0].nlane, t[0].slot), (2, 4, 1));
        assert_eq!((t[1].clane, t[1].nlane, t[1].slot), (3, 1, 26));
    }

    #[test]
    fn routes_off_the_four_arm_network_are_refused_by_vehicle() {
        for (xml, what) in [
            (
                r#"<routes><vehicle id="v9" depart="1"><route edges="in1 mid out3"/></vehicle></routes>"#,
                "v9",
            ),
            (
                r#"<routes><trip id="t" depart="1" from="in1" to="out1"/></routes>"#,
                "no movement",
            ),
            (
                r#"<routes><trip id="t" depart="soon" from="in1" to="out2"/></routes>"#,
                "depart",
            ),
            (
                r#"<routes><trip id="t" depart="1" from="in5" to="out2"/></routes>"#,
                "in5 out2",
            ),
            ("<routes/>", "no vehicles"),
        ] {
            let err = Demand::from_sumo_routes(xml, 1, 4, &cross)
                .unwrap_err()
                .to_string();
            assert!(err.contains(what), "{err}");
        }
    }
}
