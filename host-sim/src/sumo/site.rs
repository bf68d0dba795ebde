//! A junction as SUMO runs it (the co-simulation and the efficiency benchmark): the simulator's
//! [`Map`] of the junction next to SUMO's network of it, each of the map's lanes under its SUMO
//! name and each movement with the internal lanes SUMO drives it on.
//!
//! The paper's cross runs on the network [`Sumo::network`] builds (edges `in<k>`, `out<k>`, one
//! lane each, arm `k` as ftic numbers it); any other junction on its own SUMO network: a built-in
//! one's (`host-sim/junctions/sumo/`) or the user's `.net.xml` (its junction `#ID` or the only
//! one with more than two arms), whose lanes are the map's lanes by name. A junction file
//! (TOML) has no SUMO network and is refused.

use crate::error::{SimError, SumoError};
use crate::junction::{self, sumo_net, Map, MovementId};
use crate::scenario::demand::{Demand, Trip};
use crate::sumo::{JunctionControl, Sumo};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::sync::Arc;

/// One of the map's lanes in SUMO.
#[derive(Clone, Debug, PartialEq)]
pub struct SumoLane {
    /// SUMO's lane id (`<edge>_<index>`).
    pub id: String,
    /// Its length in the network, metres.
    pub length_m: f64,
}

impl SumoLane {
    /// The lane's edge.
    pub fn edge(&self) -> &str {
        self.id.rsplit_once('_').map_or(&self.id, |(e, _)| e)
    }

    /// The lane's index on its edge.
    pub fn index(&self) -> &str {
        self.id.rsplit_once('_').map_or("0", |(_, i)| i)
    }
}

/// A movement in SUMO: the internal lanes it crosses the junction on, in driving order, each
/// with its length.
#[derive(Clone, Debug, PartialEq)]
pub struct SumoPath {
    /// Its incoming and outgoing lane, as indices into [`Site::lanes`].
    pub ends: (usize, usize),
    /// The internal lanes and their lengths, metres.
    pub lanes: Vec<(String, f64)>,
}

impl SumoPath {
    /// The length of the whole internal path, metres.
    pub fn length_m(&self) -> f64 {
        self.lanes.iter().map(|(_, l)| l).sum()
    }
}

/// A junction as SUMO runs it.
#[derive(Clone, Debug)]
pub struct Site {
    /// The scenarios' name of the junction ([`crate::scenario::Scenario::junction`]; `None`:
    /// the paper's cross).
    pub spec: Option<String>,
    /// The simulator's map of it.
    pub map: Arc<Map>,
    /// SUMO's network file.
    pub net: PathBuf,
    /// The junction's id in the network.
    pub node: String,
    /// Its type in the network (`priority`, `allway_stop` …).
    pub kind: String,
    /// Each of the map's lanes, in the map's order.
    pub lanes: Vec<SumoLane>,
    /// Each movement, in the map's order.
    pub paths: Vec<SumoPath>,
}

fn site_error(junction: &str, message: impl Into<String>) -> SimError {
    SimError::Sumo(SumoError::Site {
        junction: junction.to_string(),
        message: message.into(),
    })
}

impl Site {
    /// The site of junction `spec` (a built-in name, `NET.net.xml[#ID]`; `None` or `cross`: the
    /// paper's cross) with its network in `dir`: the cross's built under `control` (priority if
    /// `None`), any other junction's as its network has it, or rewritten to `control` by
    /// [`Sumo::with_control`].
    pub fn open(
        sumo: &Sumo,
        spec: Option<&str>,
        dir: &Path,
        control: Option<JunctionControl>,
    ) -> Result<Site, SimError> {
        std::fs::create_dir_all(dir).map_err(|e| SimError::io(dir, e))?;
        let spec = spec.filter(|s| *s != "cross");
        let Some(spec) = spec else {
            let control = control.unwrap_or(JunctionControl::Priority);
            let net = sumo.network(dir, control)?;
            let map = crate::scenario::map_cache::load(
                "cross",
                ftic_core::Params::default().vehicle.lane_width_m,
            )?;
            let names = |l: &junction::MapLane| {
                let dir = if l.incoming { "in" } else { "out" };
                format!("{dir}{}_0", l.arm + 1)
            };
            return Site::read(None, map, net, &names);
        };
        let (path, id) = junction::split_spec(spec);
        let mut net = match junction::builtin_net(path) {
            Some(xml) => {
                let net = dir.join(format!("{path}.net.xml"));
                std::fs::write(&net, xml).map_err(|e| SimError::io(&net, e))?;
                net
            }
            None if path.ends_with(".net.xml") => PathBuf::from(path),
            None => {
                return Err(site_error(
                    spec,
                    "has no SUMO network (a junction file): SUMO needs a built-in junction or a .net.xml",
                ))
            }
        };
        if let Some(control) = control {
            let node = Site::node_of(&net, id)?;
            net = sumo.with_control(&net, &node, control, dir)?;
        }
        let map = crate::scenario::map_cache::load(spec, 0.0)?;
        let names = |l: &junction::MapLane| l.name.clone();
        Site::read(Some(spec.to_string()), map, net, &names)
    }

    /// The id of junction `id` (or of the only one with more than two arms) of network `net`.
    fn node_of(net: &Path, id: Option<&str>) -> Result<String, SimError> {
        let xml = std::fs::read_to_string(net).map_err(|e| SimError::io(net, e))?;
        let lanes = sumo_net::Lanes::read(&xml, id).map_err(|source| SimError::JunctionFile {
            path: net.to_path_buf(),
            source,
        })?;
        Ok(lanes.junction)
    }

    /// The site of `map` on network `net`, its lanes named in SUMO by `names`.
    pub fn read(
        spec: Option<String>,
        map: Arc<Map>,
        net: PathBuf,
        names: &dyn Fn(&junction::MapLane) -> String,
    ) -> Result<Site, SimError> {
        let xml = std::fs::read_to_string(&net).map_err(|e| SimError::io(&net, e))?;
        let id = spec.as_deref().and_then(|s| junction::split_spec(s).1);
        let net_lanes =
            sumo_net::Lanes::read(&xml, id).map_err(|source| SimError::JunctionFile {
                path: net.clone(),
                source,
            })?;
        let at = |what: &str| site_error(&map.name, what);
        let mut lanes = Vec::new();
        for l in &map.lanes {
            let id = names(l);
            let length_m = *net_lanes
                .length
                .get(&id)
                .ok_or_else(|| at(&format!("lane {id} is not in {}", net.display())))?;
            lanes.push(SumoLane { id, length_m });
        }
        let index = |id| map.lanes.iter().position(|l| l.id == id);
        let mut paths = Vec::new();
        for (k, m) in map.movements.iter().enumerate() {
            let (Some(a), Some(b)) = (index(m.from), index(m.to)) else {
                return Err(at(&format!("movement {k} names a lane the map lacks")));
            };
            let (from, to) = (&lanes[a], &lanes[b]);
            let via = net_lanes
                .via
                .get(&(from.id.clone(), to.id.clone()))
                .ok_or_else(|| {
                    at(&format!(
                        "no connection {} -> {} with internal lanes in {}",
                        from.id,
                        to.id,
                        net.display()
                    ))
                })?;
            let lanes = via
                .iter()
                .map(|v| (v.clone(), net_lanes.length.get(v).copied().unwrap_or(0.0)))
                .collect();
            paths.push(SumoPath {
                ends: (a, b),
                lanes,
            });
        }
        Ok(Site {
            spec,
            map,
            net,
            node: net_lanes.junction,
            kind: net_lanes.kind,
            lanes,
            paths,
        })
    }

    /// Movement `m`'s incoming and outgoing lanes in SUMO.
    pub fn ends(&self, m: MovementId) -> Option<(&SumoLane, &SumoLane)> {
        let (a, b) = self.paths.get(usize::from(m.index()))?.ends;
        Some((self.lanes.get(a)?, self.lanes.get(b)?))
    }

    /// The movement of a demand's trip (its lanes by number, [`crate::scenario::lanes::by_numbers`]).
    pub fn movement(&self, trip: &Trip) -> Option<MovementId> {
        crate::scenario::lanes::by_numbers(&self.map, trip.clane, trip.nlane)
    }

    /// Where a car of movement `m` (its ftic path `path_m` long) is in ftic's coordinates — its
    /// front's distance past the stop line — when SUMO has it `pos` metres down `lane`, and the
    /// scale from SUMO's metres to ftic's there: on the incoming lane `pos − length`, on the
    /// outgoing lane `path_m + pos`, inside the junction SUMO's internal path (through every one
    /// of its internal lanes) mapped onto ftic's path in proportion. `None` if `lane` is not on
    /// the movement.
    pub fn position(&self, m: MovementId, path_m: f64, lane: &str, pos: f64) -> Option<(f64, f64)> {
        let (from, to) = self.ends(m)?;
        if lane == from.id {
            return Some((pos - from.length_m, 1.0));
        }
        if lane == to.id {
            return Some((path_m + pos, 1.0));
        }
        let internal = self.paths.get(usize::from(m.index()))?;
        let scale = path_m / internal.length_m().max(1e-6);
        let mut offset = 0.0;
        for (l, len) in &internal.lanes {
            if l == lane {
                return Some(((offset + pos) * scale, scale));
            }
            offset += len;
        }
        None
    }

    /// SUMO's route id of movement `m`.
    pub fn route_id(m: MovementId) -> String {
        format!("m{}", m.index())
    }

    /// A `<route>` per movement, `m<index>`, over its two edges.
    pub fn routes(&self) -> String {
        let mut s = String::new();
        for m in self.map.junction.movement_ids() {
            if let Some((from, to)) = self.ends(m) {
                let _ = writeln!(
                    s,
                    "  <route id=\"{}\" edges=\"{} {}\"/>",
                    Site::route_id(m),
                    from.edge(),
                    to.edge()
                );
            }
        }
        s
    }

    /// SUMO's route file of `demand` on this junction, each trip on its movement's lanes
    /// (`departLane`, `arrivalLane`) with `vtype` (one line of `<vType …/>`); a trip that is no
    /// movement of the junction is an error naming it.
    pub fn demand_routes(&self, demand: &Demand, vtype: &str) -> Result<String, SimError> {
        let mut s = String::from("<routes>\n");
        let _ = writeln!(s, "  {vtype}");
        for t in &demand.trips {
            let Some((from, to)) = self.movement(t).and_then(|m| self.ends(m)) else {
                return Err(site_error(
                    &self.map.name,
                    format!(
                        "trip v{}: no movement from lane {} to lane {}",
                        t.id, t.clane, t.nlane
                    ),
                ));
            };
            let _ = writeln!(
                s,
                r#"  <vehicle id="v{}" type="car" depart="{:.1}" departSpeed="max" departLane="{}" arrivalLane="{}"><route edges="{} {}"/></vehicle>"#,
                t.id,
                t.depart_s(),
                from.index(),
                to.index(),
                from.edge(),
                to.edge()
            );
        }
        s.push_str("</routes>\n");
        Ok(s)
    }

    /// The lanes (by number, [`Trip::clane`], [`Trip::nlane`]) of the movement a SUMO route
    /// drives from edge `from` to edge `to`, on `lane` of `from` if given (else the first lane of
    /// `from` that has one).
    pub fn trip_lanes(&self, from: &str, to: &str, lane: Option<&str>) -> Option<(u8, u8)> {
        self.map.junction.movement_ids().find_map(|m| {
            let (a, b) = self.ends(m)?;
            let fits = a.edge() == from && b.edge() == to && lane.is_none_or(|l| l == a.index());
            let mv = self.map.junction.movement(m)?;
            fits.then_some((mv.from().index() + 1, mv.to().index() + 1))
        })
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::junction::MapLane;

    /// The paper's cross on the committed network that lays it out with the co-simulation's
    /// names (`host-sim/junctions/sumo/cross.net.xml`).
    pub(crate) fn cross_site() -> Site {
        let net = PathBuf::from(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/junctions/sumo/cross.net.xml"
        ));
        let map = crate::scenario::map_cache::load(
            "cross",
            ftic_core::Params::default().vehicle.lane_width_m,
        )
        .unwrap();
        let names =
            |l: &MapLane| format!("{}{}_0", if l.incoming { "in" } else { "out" }, l.arm + 1);
        Site::read(None, map, net, &names).unwrap()
    }

    #[test]
    fn the_cross_is_named_by_its_arms_and_every_movement_has_its_internal_lanes() {
        let s = cross_site();
        assert_eq!(s.lanes.len(), 8);
        assert!(s.lanes.iter().take(4).all(|l| l.edge().starts_with("in")));
        assert_eq!(s.paths.len(), 12);
        assert!(s
            .paths
            .iter()
            .all(|p| !p.lanes.is_empty() && p.length_m() > 3.0));
        let m = s.map.junction.movement_ids().next().unwrap();
        let (a, b) = s.ends(m).unwrap();
        assert_eq!(
            s.trip_lanes(a.edge(), b.edge(), None).map(|(c, _)| c),
            Some(1)
        );
    }

    /// A built-in junction's site from its committed network, without SUMO.
    fn builtin_site(name: &str) -> Site {
        let net = PathBuf::from(format!(
            "{}/junctions/sumo/{name}.net.xml",
            env!("CARGO_MANIFEST_DIR")
        ));
        let map = crate::scenario::map_cache::load(name, 0.0).unwrap();
        Site::read(Some(name.into()), map, net, &|l: &MapLane| l.name.clone()).unwrap()
    }

    /// cross2's left turns wait inside the junction: their path is two internal lanes, and a
    /// car on the second is as far along ftic's path as the first's length and its position on
    /// the second, scaled; the lanes before and after map by their ends.
    #[test]
    fn a_split_turn_is_followed_through_both_internal_lanes() {
        let s = builtin_site("cross2");
        let (k, p) = s
            .paths
            .iter()
            .enumerate()
            .find(|(_, p)| p.lanes.len() == 2)
            .unwrap();
        let m = s.map.junction.movement_id(k).unwrap();
        let path = f64::from(s.map.junction.movement(m).unwrap().length_m());
        let (first, second) = (&p.lanes[0], &p.lanes[1]);
        let (x, scale) = s.position(m, path, &second.0, 1.0).unwrap();
        assert!((scale - path / (first.1 + second.1)).abs() < 1e-9);
        assert!((x - (first.1 + 1.0) * scale).abs() < 1e-9);
        let (from, to) = s.ends(m).unwrap();
        assert_eq!(
            s.position(m, path, &from.id, from.length_m - 5.0),
            Some((-5.0, 1.0))
        );
        assert_eq!(s.position(m, path, &to.id, 2.0), Some((path + 2.0, 1.0)));
        assert_eq!(s.position(m, path, "elsewhere_0", 2.0), None);
        // the path the map holds is SUMO's: the scale is 1 up to rounding
        assert!((scale - 1.0).abs() < 0.01, "{scale}");
    }

    /// A junction without a SUMO network, or a network without a lane the map names, is refused
    /// with what is missing.
    #[test]
    fn what_sumo_cannot_run_is_refused_with_why() {
        let sumo = Sumo {
            version: "none".into(),
        };
        let dir = std::env::temp_dir().join(format!("ftic-site-{}", std::process::id()));
        let toml = concat!(env!("CARGO_MANIFEST_DIR"), "/junctions/t.toml");
        let e = Site::open(&sumo, Some(toml), &dir, None)
            .unwrap_err()
            .to_string();
        assert!(e.contains("has no SUMO network"), "{e}");
        let net = PathBuf::from(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/junctions/sumo/t.net.xml"
        ));
        let map = crate::scenario::map_cache::load("t", 0.0).unwrap();
        let e = Site::read(None, map, net, &|l: &MapLane| format!("x{}", l.name))
            .unwrap_err()
            .to_string();
        assert!(e.contains("lane xsin_0 is not in"), "{e}");
    }

    /// The route file of a demand puts every trip on its movement's lanes, and a SUMO route
    /// file reads back as the demand it was written from.
    #[test]
    fn a_demand_goes_to_sumo_on_its_lanes_and_comes_back() {
        let s = builtin_site("cross2");
        let d = Demand::poisson_on(&s.map.choices(), 0.05, 120.0, 3);
        let xml = s.demand_routes(&d, &Demand::sumo_vtype()).unwrap();
        assert_eq!(xml.matches("<vehicle ").count(), d.trips.len());
        assert!(
            xml.contains(r#"departLane="1" arrivalLane="1""#),
            "a left-turn lane"
        );
        let movement = |a: &str, b: &str, l: Option<&str>| s.trip_lanes(a, b, l);
        let back = Demand::from_sumo_routes(&xml, 3, 8, &movement).unwrap();
        assert_eq!(back.trips, d.trips);
    }
}
