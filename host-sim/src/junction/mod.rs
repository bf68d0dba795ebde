//! The junction a run is on, as the simulator holds it (`docs/JUNCTIONS.md`): the lanes with
//! their names, the movements with their paths in the plane, and the core's [`Junction`] built
//! from them — from a junction file ([`mod@file`]), a SUMO network ([`sumo_net`]) or the paper's
//! intersection ([`Map::four_arm_cross`]). Zones come from the paths ([`zones`]) or are given.

pub mod file;
pub mod plane;
pub mod polyline;
pub mod report;
pub mod rust_source;
pub mod sumo_net;

pub mod zones;

use crate::error::JunctionFileError;
use ftic_core::junction::build::JunctionBuilder;
use ftic_core::junction::cross::{incoming_id, outgoing_id};
pub use ftic_core::junction::geometry::Turn;
pub use ftic_core::junction::model::{Junction, LaneId, MovementId};
use ftic_core::{Arm, Route};
use polyline::Polyline;
use zones::ZoneOptions;

/// A lane of the map.
#[derive(Clone, Debug, PartialEq)]
pub struct MapLane {
    /// Its identifier in the junction (and on the wire).
    pub id: LaneId,
    /// Its name in the description (SUMO's lane id, or the file's name).
    pub name: String,
    /// The arm it belongs to, counter-clockwise from 0.
    pub arm: u8,
    /// True for an incoming lane, false for an outgoing one.
    pub incoming: bool,
    /// Its centre line in the plane, in driving direction (SUMO's lane `shape`), if the
    /// description gives one: where a car is before its stop line or after its movement's path
    /// ([`plane`]).
    pub shape: Option<Polyline>,
}

/// How a movement's zones are known.
#[derive(Clone, Debug, PartialEq)]
pub enum MapPath {
    /// Its path in the plane, from the stop line to the outgoing lane; zones are derived.
    Shape(Polyline),
    /// Its path length and zones `(zone, entry, exit)` as the description gives them.
    Given {
        /// Path length, metres.
        length_m: f64,
        /// The zones along it.
        zones: zones::Visits,
    },
}

impl MapPath {
    /// The path length, metres.
    pub fn length(&self) -> f64 {
        match self {
            MapPath::Shape(p) => p.length(),
            MapPath::Given { length_m, .. } => *length_m,
        }
    }
}

/// A movement of the map.
#[derive(Clone, Debug, PartialEq)]
pub struct MapMovement {
    /// The incoming lane.
    pub from: LaneId,
    /// The outgoing lane.
    pub to: LaneId,
    /// The turn.
    pub turn: Turn,
    /// Its path or its given zones.
    pub path: MapPath,
}

/// A junction as the simulator holds it: the core's [`Junction`] and where it came from.
#[derive(Clone, Debug, PartialEq)]
pub struct Map {
    /// The junction's name.
    pub name: String,
    /// Every lane, incoming first (in precedence order), then outgoing.
    pub lanes: Vec<MapLane>,
    /// The movements, in the core's order ([`MovementId`] = index).
    pub movements: Vec<MapMovement>,
    /// What the description said that the model leaves out (U-turns, say).
    pub notes: Vec<String>,
    /// The validated junction.
    pub junction: Junction,
}

impl Map {
    /// Builds and validates the junction of `lanes` and `movements`; zones are derived from
    /// the movements' shapes with `options`, or taken as given (`pairs` lists movement pairs that
    /// must conflict whatever the shapes say — SUMO's foes).
    pub fn new(
        name: &str,
        lanes: Vec<MapLane>,
        movements: Vec<MapMovement>,
        options: &ZoneOptions,
        pairs: &[(usize, usize)],
    ) -> Result<Map, JunctionFileError> {
        let mut b = JunctionBuilder::new();
        for (k, l) in lanes.iter().enumerate().filter(|(_, l)| l.incoming) {
            b.incoming(l.id, l.arm)
                .map_err(|e| JunctionFileError::new(format!("lanes[{k}]"), e))?;
        }
        for (k, l) in lanes.iter().enumerate().filter(|(_, l)| !l.incoming) {
            b.outgoing(l.id, l.arm)
                .map_err(|e| JunctionFileError::new(format!("lanes[{k}]"), e))?;
        }
        let zones = movement_zones(&movements, options, pairs)?;
        for (k, (m, zs)) in movements.iter().zip(&zones).enumerate() {
            let field = || format!("movements[{k}]");
            let length = m.path.length() as f32;
            let id = b
                .movement(m.from, m.to, m.turn, length)
                .map_err(|e| JunctionFileError::new(field(), e))?;
            for &(z, e, x) in zs {
                let (e, x) = ((e as f32).min(length), (x as f32).min(length));
                b.zone(id, z, e, x)
                    .map_err(|e| JunctionFileError::new(field(), e))?;
            }
        }
        let junction = b
            .build()
            .map_err(|e| JunctionFileError::new("junction", e))?;
        Ok(Map {
            name: name.to_string(),
            lanes,
            movements,
            notes: Vec::new(),
            junction,
        })
    }

    /// The paper's intersection (Sec. III-A) with lanes `lane_width_m` wide: the core's
    /// [`Junction::four_arm_cross`], lanes named `H1R..H4R` and `H1L..H4L`.
    pub fn four_arm_cross(lane_width_m: f32) -> Result<Map, JunctionFileError> {
        let junction = Junction::four_arm_cross(lane_width_m)
            .map_err(|e| JunctionFileError::new("lane_width_m", e))?;
        let lane = |arm: Arm, incoming: bool| MapLane {
            id: if incoming {
                incoming_id(arm)
            } else {
                outgoing_id(arm)
            },
            name: format!("{arm}{}", if incoming { 'R' } else { 'L' }),
            arm: arm.index(),
            incoming,
            shape: None,
        };
        let lanes = [true, false]
            .into_iter()
            .flat_map(|inc| Arm::ALL.map(|a| lane(a, inc)))
            .collect();
        let movements = junction
            .movements()
            .iter()
            .zip((0..ftic_core::junction::geometry::ROUTES).filter_map(Route::from_index))
            .map(|(m, r)| MapMovement {
                from: incoming_id(r.clane()),
                to: outgoing_id(r.nlane()),
                turn: m.turn(),
                path: MapPath::Given {
                    length_m: f64::from(m.length_m()),
                    zones: m
                        .visits()
                        .iter()
                        .map(|v| (v.zone.index(), f64::from(v.entry_m), f64::from(v.exit_m)))
                        .collect(),
                },
            })
            .collect();
        Ok(Map {
            name: "the paper's four-arm cross".to_string(),
            lanes,
            movements,
            notes: Vec::new(),
            junction,
        })
    }

    /// True if the junction is the paper's cross ([`Junction::four_arm_cross`] at some lane
    /// width: the same description digest), whose movement `i` is route `i`.
    pub fn is_cross(&self) -> bool {
        let Some(m) = self.junction.movements().first() else {
            return false;
        };
        let n = m.visits().len();
        n > 0
            && self.junction.digest() == ftic_core::junction::cross::digest(m.length_m() / n as f32)
    }

    /// Movement `m` by its lanes' names, `FROM->TO` (`H1R->H3L` on the paper's cross).
    pub fn movement_name(&self, m: MovementId) -> String {
        let name = |id: Option<LaneId>| {
            id.and_then(|id| self.lane(id))
                .map_or_else(|| "?".to_string(), |l| l.name.clone())
        };
        let mv = self.junction.movement(m);
        let from = mv.and_then(|mv| self.junction.incoming().get(usize::from(mv.from().index())));
        let to = mv.and_then(|mv| self.junction.outgoing().get(usize::from(mv.to().index())));
        format!("{}->{}", name(from.map(|l| l.id)), name(to.map(|l| l.id)))
    }

    /// What a car on each incoming lane can drive, for the demand generators: per incoming lane
    /// (in the junction's order), the numbers (from 1) of the outgoing lanes its movements lead
    /// to, counter-clockwise from the lane's own arm (on the paper's cross lane `k`'s are
    /// `k + 1, k + 2, k + 3` modulo 4: right, straight, left), then by outgoing lane.
    pub fn choices(&self) -> Vec<Vec<u8>> {
        let j = &self.junction;
        let arms = j
            .incoming()
            .iter()
            .chain(j.outgoing())
            .map(|l| u16::from(l.arm) + 1)
            .max()
            .unwrap_or(1);
        j.incoming()
            .iter()
            .enumerate()
            .map(|(k, lane)| {
                let mut to: Vec<(u16, u8)> = j
                    .movements()
                    .iter()
                    .filter(|m| usize::from(m.from().index()) == k)
                    .filter_map(|m| {
                        let out = j.outgoing().get(usize::from(m.to().index()))?;
                        let turn = (u16::from(out.arm) + arms - u16::from(lane.arm)) % arms;
                        Some((turn, m.to().index() + 1))
                    })
                    .collect();
                to.sort_unstable();
                to.into_iter().map(|(_, n)| n).collect()
            })
            .collect()
    }

    /// The lane with this identifier.
    pub fn lane(&self, id: LaneId) -> Option<&MapLane> {
        self.lanes.iter().find(|l| l.id == id)
    }
}

/// The zones of every movement: derived from the shapes, or as given (all one or all the other).
fn movement_zones(
    movements: &[MapMovement],
    options: &ZoneOptions,
    pairs: &[(usize, usize)],
) -> Result<Vec<zones::Visits>, JunctionFileError> {
    let shapes: Vec<&Polyline> = movements
        .iter()
        .filter_map(|m| match &m.path {
            MapPath::Shape(p) => Some(p),
            MapPath::Given { .. } => None,
        })
        .collect();
    if shapes.is_empty() {
        return Ok(movements
            .iter()
            .map(|m| match &m.path {
                MapPath::Given { zones, .. } => zones.clone(),
                MapPath::Shape(_) => Vec::new(),
            })
            .collect());
    }
    if shapes.len() != movements.len() {
        return Err(JunctionFileError::new(
            "movements",
            "either every movement has a path (zones derived) or every one has zones",
        ));
    }
    let owned: Vec<Polyline> = shapes.into_iter().cloned().collect();
    Ok(zones::derive(&owned, options, pairs))
}

/// The turn of a path from its headings at both ends: more than 30° counter-clockwise is a left
/// turn, more than 30° clockwise a right turn; `None` for a U-turn (more than 150°), which is
/// not a movement of the paper's model (Sec. III-A).
pub fn turn_of(path: &Polyline) -> Option<Turn> {
    let start = path.heading_at(0.0);
    let end = path.heading_at(path.length());
    use std::f64::consts::{PI, TAU};
    let deg = ((end - start + PI).rem_euclid(TAU) - PI).to_degrees();
    match deg {
        _ if deg.abs() > 150.0 => None,
        _ if deg > 30.0 => Some(Turn::Left),
        _ if deg < -30.0 => Some(Turn::Right),
        _ => Some(Turn::Straight),
    }
}

/// The built-in junctions (`ftic-sim junction NAME`, `ftic-sim list`): the test set of
/// docs/JUNCTIONS.md. Each but `cross` is read from its SUMO network in
/// `host-sim/junctions/sumo/`, written by `make.sh` there; `cross` is the paper's model itself
/// (`cross.net.xml` lays it out with the co-simulation's nodes, edges and 3.5 m lanes; the
/// co-simulation builds its own network, with other turning options, in `sumo::Sumo::network`).
pub const BUILTINS: [(&str, &str); 4] = [
    (
        "cross",
        "the paper's four-arm cross, one lane each way (Sec. III-A)",
    ),
    ("t", "a T-junction, one lane each way"),
    (
        "cross2",
        "a four-arm cross, two lanes each way: a left-turn lane and a through-and-right lane",
    ),
    ("five", "an irregular five-arm junction, one lane each way"),
];

/// A built-in junction by name.
pub fn builtin(name: &str) -> Option<Result<Map, JunctionFileError>> {
    if name == "cross" {
        return Some(Map::four_arm_cross(
            ftic_core::Params::default().vehicle.lane_width_m,
        ));
    }
    builtin_net(name).map(|xml| sumo_net::read(xml, None, &ZoneOptions::default()))
}

/// The SUMO network a built-in junction other than `cross` is read from (what `make.sh`
/// writes); `None` for `cross`, whose network the co-simulation builds ([`crate::sumo::Sumo::network`]),
/// and for names that are not built in.
pub fn builtin_net(name: &str) -> Option<&'static str> {
    match name {
        "t" => Some(include_str!("../../junctions/sumo/t.net.xml")),
        "cross2" => Some(include_str!("../../junctions/sumo/cross2.net.xml")),
        "five" => Some(include_str!("../../junctions/sumo/five.net.xml")),
        _ => None,
    }
}

/// Splits `NET.net.xml#ID` (one junction of a SUMO network, as scenario files and the
/// co-simulation name it) into the network's path and the junction's id; any other spec is
/// returned whole.
pub fn split_spec(spec: &str) -> (&str, Option<&str>) {
    match spec.rsplit_once('#') {
        Some((net, id)) if net.ends_with(".net.xml") && !id.is_empty() => (net, Some(id)),
        _ => (spec, None),
    }
}

/// A junction from a built-in name, a SUMO network (`*.net.xml`, junction `id` — or the one
/// `NET.net.xml#ID` names, [`split_spec`] — or the only one with more than two arms) or a
/// junction file (TOML).
pub fn load(spec: &str, id: Option<&str>) -> Result<Map, crate::error::SimError> {
    let (spec, named_id) = split_spec(spec);
    let id = id.or(named_id);
    let path = std::path::Path::new(spec);
    let named = |source| crate::error::SimError::JunctionFile {
        path: path.to_path_buf(),
        source,
    };
    if let Some(map) = builtin(spec) {
        return map.map_err(named);
    }
    let text = std::fs::read_to_string(path).map_err(|e| crate::error::SimError::io(path, e))?;
    if spec.ends_with(".net.xml") {
        sumo_net::read(&text, id, &ZoneOptions::default()).map_err(named)
    } else {
        file::parse(&text).map_err(named)
    }
}
