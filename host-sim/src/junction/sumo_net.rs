//! One junction of a SUMO network (`.net.xml`) as a [`Map`] (`docs/JUNCTIONS.md`).
//!
//! The junction's `incLanes` are its incoming lanes; each lane's `<connection>`s are its
//! movements, their path the internal lanes they pass (`via`, followed through internal
//! junctions — a left turn waits at one); the outgoing lanes are where the connections end. Arms
//! are the neighbouring nodes, numbered counter-clockwise from the south; incoming lanes take
//! precedence by arm, then by lane index. Zones are derived from the internal lanes' shapes
//! ([`super::zones`]), and every pair SUMO marks as foes (`<request foes>`) shares one whatever
//! the shapes say. U-turns (`dir="t"`) are left out, with a note.

use super::polyline::{Point, Polyline};
use super::zones::ZoneOptions;
use super::{LaneId, Map, MapLane, MapMovement, MapPath, Turn};
use crate::error::JunctionFileError;
use roxmltree::{Document, Node};
use std::collections::BTreeMap;

type Result<T> = std::result::Result<T, JunctionFileError>;

fn attr<'a>(n: &Node<'a, '_>, name: &str, what: &str) -> Result<&'a str> {
    n.attribute(name)
        .ok_or_else(|| JunctionFileError::new(what, format!("no attribute `{name}`")))
}

fn shape(n: &Node<'_, '_>, what: &str) -> Result<Polyline> {
    let text = attr(n, "shape", what)?;
    let points: Option<Vec<Point>> = text
        .split_whitespace()
        .map(|p| {
            let (x, y) = p.split_once(',')?;
            Some([x.parse().ok()?, y.parse().ok()?])
        })
        .collect();
    let points = points.ok_or_else(|| JunctionFileError::new(what, "a shape is `x,y x,y …`"))?;
    Polyline::new(&points).map_err(|e| JunctionFileError::new(what, e))
}

/// What the network says, indexed.
struct Net<'a, 'i> {
    doc: &'a Document<'i>,
    /// Lane id → its shape, for every lane (internal ones included).
    lanes: BTreeMap<&'a str, Node<'a, 'i>>,
    /// Normal edge id → (from node, to node).
    edges: BTreeMap<&'a str, (&'a str, &'a str)>,
    /// Node id → position.
    nodes: BTreeMap<&'a str, Point>,
}

impl<'a, 'i> Net<'a, 'i> {
    fn new(doc: &'a Document<'i>) -> Net<'a, 'i> {
        let mut net = Net {
            doc,
            lanes: BTreeMap::new(),
            edges: BTreeMap::new(),
            nodes: BTreeMap::new(),
        };
        for n in doc.root_element().children().filter(|n| n.is_element()) {
            match n.tag_name().name() {
                "edge" => {
                    for l in n.children().filter(|l| l.has_tag_name("lane")) {
                        if let Some(id) = l.attribute("id") {
                            net.lanes.insert(id, l);
                        }
                    }
                    let normal = n.attribute("function").is_none_or(|f| f == "normal");
                    if let (true, Some(id), Some(f), Some(t)) = (
                        normal,
                        n.attribute("id"),
                        n.attribute("from"),
                        n.attribute("to"),
                    ) {
                        net.edges.insert(id, (f, t));
                    }
                }
                "junction" => {
                    let pos = (n.attribute("x"), n.attribute("y"));
                    if let (Some(id), (Some(x), Some(y))) = (n.attribute("id"), pos) {
                        if let (Ok(x), Ok(y)) = (x.parse(), y.parse()) {
                            net.nodes.insert(id, [x, y]);
                        }
                    }
                }
                _ => {}
            }
        }
        net
    }

    fn junctions(&self) -> impl Iterator<Item = Node<'a, 'i>> + '_ {
        self.doc.root_element().children().filter(|n| {
            n.has_tag_name("junction")
                && !matches!(n.attribute("type"), Some("internal" | "dead_end"))
        })
    }

    /// The neighbouring nodes of junction `j`: its arms.
    fn arms(&self, j: &str) -> Vec<&'a str> {
        let mut arms: Vec<&str> = self
            .edges
            .values()
            .filter_map(|&(f, t)| match (f == j, t == j) {
                (true, false) => Some(t),
                (false, true) => Some(f),
                _ => None,
            })
            .collect();
        arms.sort_unstable();
        arms.dedup();
        arms
    }

    /// The connections leaving lane `edge_index`, in the file's order.
    fn connections(&self, lane: &str) -> Vec<Node<'a, 'i>> {
        let Some((edge, index)) = lane.rsplit_once('_') else {
            return Vec::new();
        };
        self.doc
            .root_element()
            .children()
            .filter(|c| {
                c.has_tag_name("connection")
                    && c.attribute("from") == Some(edge)
                    && c.attribute("fromLane") == Some(index)
            })
            .collect()
    }

    /// The internal lanes of connection `c`, in driving order, through internal junctions.
    fn vias(&self, c: &Node<'a, 'i>, what: &str) -> Result<Vec<&'a str>> {
        let mut via = attr(c, "via", what).map_err(|_| {
            JunctionFileError::new(
                what,
                "no internal lane (`via`): the paths through the junction are unknown \
                 (was the network built with --no-internal-links?)",
            )
        })?;
        let mut lanes = Vec::new();
        for _ in 0..8 {
            lanes.push(via);
            let next = self
                .connections(via)
                .into_iter()
                .find_map(|n| n.attribute("via"));
            match next {
                Some(v) => via = v,
                None => break,
            }
        }
        Ok(lanes)
    }

    /// The path of connection `c`: its internal lanes' shapes joined.
    fn path(&self, c: &Node<'a, 'i>, what: &str) -> Result<Polyline> {
        let mut path: Option<Polyline> = None;
        for via in self.vias(c, what)? {
            let lane = self.lanes.get(via).ok_or_else(|| {
                JunctionFileError::new(what, format!("internal lane {via} is not in the network"))
            })?;
            let piece = shape(lane, &format!("lane {via}"))?;
            path = Some(match path {
                Some(p) => p.then(&piece),
                None => piece,
            });
        }
        path.ok_or_else(|| JunctionFileError::new(what, "no path"))
    }

    /// Lane `id`'s length.
    fn length(&self, id: &str) -> Result<f64> {
        self.lanes
            .get(id)
            .and_then(|l| l.attribute("length"))
            .and_then(|l| l.parse().ok())
            .ok_or_else(|| JunctionFileError::new(format!("lane {id}"), "no length"))
    }
}

/// What the co-simulation reads of a junction of a network besides its [`Map`]: SUMO's names
/// and lengths of the lanes it drives.
#[derive(Clone, Debug, PartialEq)]
pub struct Lanes {
    /// The junction's id.
    pub junction: String,
    /// Its type (`priority`, `allway_stop`, `traffic_light`, `unregulated` …).
    pub kind: String,
    /// Every lane's length, internal lanes included, by id.
    pub length: BTreeMap<String, f64>,
    /// The internal lanes of each connection `(from lane, to lane)` leaving one of the
    /// junction's incoming lanes, in driving order (a left turn that waits inside the junction
    /// passes two); connections without internal lanes are left out.
    pub via: BTreeMap<(String, String), Vec<String>>,
}

impl Lanes {
    /// Reads junction `id` (or the only junction with more than two arms) of `xml`.
    pub fn read(xml: &str, id: Option<&str>) -> Result<Lanes> {
        let doc = Document::parse(xml).map_err(|e| JunctionFileError::new("net.xml", e))?;
        let net = Net::new(&doc);
        let j = pick(&net, id)?;
        let mut length = BTreeMap::new();
        for &l in net.lanes.keys() {
            length.insert(l.to_string(), net.length(l)?);
        }
        let mut via = BTreeMap::new();
        for from in j.attribute("incLanes").unwrap_or("").split_whitespace() {
            for c in net.connections(from) {
                let (Some(edge), Some(lane)) = (c.attribute("to"), c.attribute("toLane")) else {
                    continue;
                };
                let to = format!("{edge}_{lane}");
                if let Ok(lanes) = net.vias(&c, "") {
                    let lanes = lanes.into_iter().map(str::to_string).collect();
                    via.insert((from.to_string(), to), lanes);
                }
            }
        }
        Ok(Lanes {
            junction: attr(&j, "id", "junction")?.to_string(),
            kind: j.attribute("type").unwrap_or("?").to_string(),
            length,
            via,
        })
    }
}

/// Picks the junction: the one named, or the only one with more than two arms.
fn pick<'a, 'i>(net: &Net<'a, 'i>, id: Option<&str>) -> Result<Node<'a, 'i>> {
    if let Some(id) = id {
        let any = net
            .doc
            .root_element()
            .children()
            .find(|j| j.has_tag_name("junction") && j.attribute("id") == Some(id));
        let field = format!("junction {id}");
        return match any.map(|j| (j, j.attribute("type"))) {
            None => Err(JunctionFileError::new(field, "not in the network")),
            Some((_, Some(t @ ("internal" | "dead_end")))) => Err(JunctionFileError::new(
                field,
                format!("is of type {t}: not a junction that cars cross"),
            )),
            Some((j, _)) => Ok(j),
        };
    }
    let big: Vec<Node> = net
        .junctions()
        .filter(|j| j.attribute("id").is_some_and(|id| net.arms(id).len() > 2))
        .collect();
    match big.as_slice() {
        [one] => Ok(*one),
        [] => Err(JunctionFileError::new(
            "junction",
            "no junction with more than two arms: name one with --junction",
        )),
        many => {
            let ids: Vec<&str> = many.iter().filter_map(|j| j.attribute("id")).collect();
            Err(JunctionFileError::new(
                "junction",
                format!(
                    "{} junctions with more than two arms ({}): name one with --junction",
                    ids.len(),
                    ids.join(", ")
                ),
            ))
        }
    }
}

/// The arm index of every neighbouring node: counter-clockwise from the south, as the paper
/// numbers its arms.
fn arm_order(net: &Net<'_, '_>, j: &str) -> Result<BTreeMap<String, u8>> {
    let at = |n: &str| {
        net.nodes
            .get(n)
            .copied()
            .ok_or_else(|| JunctionFileError::new(format!("junction {n}"), "has no position"))
    };
    let centre = at(j)?;
    let mut arms = Vec::new();
    for n in net.arms(j) {
        let p = at(n)?;
        let angle = (p[1] - centre[1]).atan2(p[0] - centre[0]);
        arms.push((
            (angle + std::f64::consts::FRAC_PI_2).rem_euclid(std::f64::consts::TAU),
            n,
        ));
    }
    arms.sort_by(|a, b| a.0.total_cmp(&b.0));
    Ok(arms
        .into_iter()
        .enumerate()
        .map(|(k, (_, n))| (n.to_string(), k as u8))
        .collect())
}

fn turn(dir: &str) -> Option<Turn> {
    match dir {
        "s" => Some(Turn::Straight),
        "r" | "R" => Some(Turn::Right),
        "l" | "L" => Some(Turn::Left),
        _ => None,
    }
}

/// A lane `edge_index` split into its edge and index.
fn split(lane: &str) -> (&str, u32) {
    match lane.rsplit_once('_') {
        Some((e, i)) => (e, i.parse().unwrap_or(0)),
        None => (lane, 0),
    }
}

/// One SUMO connection read as a movement, or why it is left out.
struct Link {
    from: String,
    to: String,
    movement: Option<(Turn, Polyline)>,
}

fn links(net: &Net<'_, '_>, incoming: &[&str]) -> Result<Vec<Link>> {
    let mut out = Vec::new();
    for &lane in incoming {
        for c in net.connections(lane) {
            let to = format!("{}_{}", attr(&c, "to", lane)?, attr(&c, "toLane", lane)?);
            let what = format!("connection {lane} -> {to}");
            let movement = match c.attribute("dir").and_then(turn) {
                Some(t) => Some((t, net.path(&c, &what)?)),
                None => None,
            };
            out.push(Link {
                from: lane.to_string(),
                to,
                movement,
            });
        }
    }
    Ok(out)
}

/// What a SUMO junction is read into before it is validated.
struct Parts {
    name: String,
    lanes: Vec<MapLane>,
    movements: Vec<MapMovement>,
    /// SUMO's foes, as movement indices.
    foes: Vec<(usize, usize)>,
    notes: Vec<String>,
}

/// Reads junction `id` (or the only junction with more than two arms) of the network `xml`.
pub fn read(xml: &str, id: Option<&str>, options: &ZoneOptions) -> Result<Map> {
    let doc = Document::parse(xml).map_err(|e| JunctionFileError::new("net.xml", e))?;
    let p = parts(&Net::new(&doc), id)?;
    let mut map = Map::new(&p.name, p.lanes, p.movements, options, &p.foes)
        .map_err(|e| JunctionFileError::new(format!("{}: {}", p.name, e.field), e.message))?;
    map.notes = p.notes;
    Ok(map)
}

/// The arm of a lane: its edge's other node.
fn arm_of(
    net: &Net<'_, '_>,
    arms: &BTreeMap<String, u8>,
    lane: &str,
    incoming: bool,
) -> Result<u8> {
    let (edge, _) = split(lane);
    let (f, t) = net.edges.get(edge).ok_or_else(|| {
        JunctionFileError::new(format!("lane {lane}"), "its edge is not in the network")
    })?;
    let n = if incoming { f } else { t };
    arms.get(*n)
        .copied()
        .ok_or_else(|| JunctionFileError::new(format!("lane {lane}"), "not on an arm"))
}

/// Refuses a junction over the model's capacity, saying by how much.
fn fits(field: &str, incoming: usize, outgoing: usize, movements: usize) -> Result<()> {
    use ftic_core::junction::model::{MAX_INCOMING, MAX_MOVEMENTS, MAX_OUTGOING};
    for (what, n, max) in [
        ("incoming lanes", incoming, MAX_INCOMING),
        ("outgoing lanes", outgoing, MAX_OUTGOING),
        ("movements", movements, MAX_MOVEMENTS),
    ] {
        if n > max {
            return Err(JunctionFileError::new(
                field,
                format!("{n} {what}; the junction model holds at most {max}"),
            ));
        }
    }
    Ok(())
}

/// The lanes, incoming ones by arm and lane index (their precedence), then the outgoing ones
/// where the movements end; identifiers from 1 in that order.
fn lanes(
    net: &Net<'_, '_>,
    arms: &BTreeMap<String, u8>,
    incoming: &[&str],
    links: &[Link],
) -> Result<Vec<MapLane>> {
    let mut ins: Vec<(u8, u32, String)> = Vec::new();
    for &l in incoming {
        ins.push((arm_of(net, arms, l, true)?, split(l).1, l.to_string()));
    }
    ins.sort();
    let mut outs: Vec<(u8, u32, String)> = Vec::new();
    for l in links.iter().filter(|l| l.movement.is_some()) {
        let o = (
            arm_of(net, arms, &l.to, false)?,
            split(&l.to).1,
            l.to.clone(),
        );
        if !outs.contains(&o) {
            outs.push(o);
        }
    }
    outs.sort();
    Ok(ins
        .into_iter()
        .map(|l| (l, true))
        .chain(outs.into_iter().map(|l| (l, false)))
        .enumerate()
        .map(|(k, ((arm, _, name), incoming))| MapLane {
            // past 255 lanes `fits` refuses the junction
            id: LaneId(u8::try_from(k + 1).unwrap_or(u8::MAX)),
            shape: net
                .lanes
                .get(name.as_str())
                .and_then(|n| shape(n, &name).ok()),
            name,
            arm,
            incoming,
        })
        .collect())
}

fn parts(net: &Net<'_, '_>, id: Option<&str>) -> Result<Parts> {
    let j = pick(net, id)?;
    let jid = attr(&j, "id", "junction")?;
    let field = format!("junction {jid}");
    let arms = arm_order(net, jid)?;
    let incoming: Vec<&str> = attr(&j, "incLanes", &field)?
        .split_whitespace()
        .filter(|l| !l.starts_with(':'))
        .collect();
    let links = links(net, &incoming)?;
    let lanes = lanes(net, &arms, &incoming, &links)?;
    let kept = links.iter().filter(|l| l.movement.is_some()).count();
    let n_in = lanes.iter().filter(|l| l.incoming).count();
    fits(&field, n_in, lanes.len() - n_in, kept)?;
    let id_of: BTreeMap<&str, LaneId> = lanes.iter().map(|l| (l.name.as_str(), l.id)).collect();
    // movements in the order of the incoming lanes' precedence, then SUMO's order
    let mut order: Vec<usize> = (0..links.len())
        .filter(|&k| links[k].movement.is_some())
        .collect();
    order.sort_by_key(|&k| id_of.get(links[k].from.as_str()).copied());
    let index_of: BTreeMap<usize, usize> = order.iter().enumerate().map(|(m, &k)| (k, m)).collect();
    let movements = order
        .iter()
        .filter_map(|&k| {
            let l = &links[k];
            let (turn, path) = l.movement.clone()?;
            Some(MapMovement {
                from: *id_of.get(l.from.as_str())?,
                to: *id_of.get(l.to.as_str())?,
                turn,
                path: MapPath::Shape(path),
            })
        })
        .collect();
    let notes = links
        .iter()
        .filter(|l| l.movement.is_none())
        .map(|l| {
            format!(
                "left out {} -> {}: a U-turn or an invalid connection",
                l.from, l.to
            )
        })
        .collect();
    Ok(Parts {
        name: format!("{jid} ({})", j.attribute("type").unwrap_or("?")),
        lanes,
        movements,
        foes: foes(&j, &index_of),
        notes,
    })
}

/// The pairs of movements SUMO marks as foes: bit `k` of request `i`'s `foes`, read from the
/// right, is link `k` (links numbered by incoming lane in `incLanes` order, then as listed).
fn foes(j: &Node<'_, '_>, index_of: &BTreeMap<usize, usize>) -> Vec<(usize, usize)> {
    let mut pairs = Vec::new();
    for r in j.children().filter(|r| r.has_tag_name("request")) {
        let (Some(i), Some(bits)) = (r.attribute("index"), r.attribute("foes")) else {
            continue;
        };
        let Some(&a) = i.parse().ok().and_then(|i: usize| index_of.get(&i)) else {
            continue;
        };
        for (k, bit) in bits.chars().rev().enumerate() {
            if let (Some(&b), '1') = (index_of.get(&k), bit) {
                pairs.push((a, b));
            }
        }
    }
    pairs
}

#[cfg(test)]
mod tests {
    use super::*;
    use ftic_core::junction::model::Relation;

    const CROSS: &str = include_str!("../../junctions/sumo/cross.net.xml");
    const T: &str = include_str!("../../junctions/sumo/t.net.xml");
    const CROSS2: &str = include_str!("../../junctions/sumo/cross2.net.xml");
    const FIVE: &str = include_str!("../../junctions/sumo/five.net.xml");

    fn map(xml: &str) -> Map {
        read(xml, None, &ZoneOptions::default()).unwrap()
    }

    #[test]
    fn the_t_junction_of_sumo() {
        let m = map(T);
        let names: Vec<&str> = m.lanes.iter().map(|l| l.name.as_str()).collect();
        // arms counter-clockwise from the south: the stem, east, west
        assert_eq!(
            names,
            ["sin_0", "ein_0", "win_0", "sout_0", "eout_0", "wout_0"]
        );
        let j = &m.junction;
        let turns: Vec<Turn> = j.movements().iter().map(|m| m.turn()).collect();
        use Turn::*;
        assert_eq!(turns, [Right, Left, Straight, Left, Right, Straight]);
        let id = |i| j.movement_id(i).unwrap();
        assert_eq!(j.relation(id(0), id(1)), Relation::SameIncoming);
        // the stem's right turn and the west straight merge onto eout_0
        assert_eq!(j.relation(id(0), id(5)), Relation::Merging);
        // the stem's left turn crosses the east-bound straight from the west
        assert_eq!(j.relation(id(1), id(5)), Relation::Crossing);
        assert!(m.notes.is_empty());
    }

    /// The safety property of the derivation (docs/PROTOCOL.md): every pair of paths that comes
    /// within the reach shares a zone whose stretch covers the close points on both paths; and
    /// every pair SUMO calls foes conflicts.
    #[test]
    fn every_close_pair_and_every_foe_shares_a_zone() {
        let o = ZoneOptions::default();
        for xml in [CROSS, T, CROSS2, FIVE] {
            let m = map(xml);
            let j = &m.junction;
            let paths: Vec<&Polyline> = m
                .movements
                .iter()
                .map(|mv| match &mv.path {
                    MapPath::Shape(p) => p,
                    MapPath::Given { .. } => panic!("a SUMO movement has a shape"),
                })
                .collect();
            for a in j.movement_ids() {
                for b in j.movement_ids().filter(|&b| b != a) {
                    let (pa, pb) = (paths[usize::from(a.index())], paths[usize::from(b.index())]);
                    let col = j.col(a, b);
                    let ma = j.movement(a).unwrap();
                    for (s, p) in pa.samples(0.1) {
                        if pb.distance_to(p) <= o.width_m + o.margin_m {
                            let covered = ma.visits().iter().any(|v| {
                                col.contains(v.zone)
                                    && f64::from(v.entry_m) <= s + 1e-3
                                    && s <= f64::from(v.exit_m) + 1e-3
                            });
                            assert!(
                                covered,
                                "{}: #{} at {s:.1} m near #{}",
                                m.name,
                                a.index(),
                                b.index()
                            );
                        }
                    }
                }
            }
            let doc = Document::parse(xml).unwrap();
            let parts = parts(&Net::new(&doc), None).unwrap();
            assert!(!parts.foes.is_empty());
            for (a, b) in parts.foes {
                let (a, b) = (j.movement_id(a).unwrap(), j.movement_id(b).unwrap());
                assert!(
                    j.conflicts(a, b),
                    "{}: foes #{} #{}",
                    m.name,
                    a.index(),
                    b.index()
                );
            }
        }
    }

    #[test]
    fn the_test_set_fits_the_model() {
        for (xml, lanes, movements) in [(T, 6, 6), (CROSS2, 16, 12), (FIVE, 10, 20)] {
            let m = map(xml);
            assert_eq!(
                (m.lanes.len(), m.junction.movements().len()),
                (lanes, movements)
            );
        }
    }

    #[test]
    fn what_the_model_cannot_hold_is_refused_with_why() {
        let no_internal: String = T
            .lines()
            .map(|l| match l.find(" via=\"") {
                Some(i) => {
                    let end = l[i + 6..].find('"').map_or(l.len(), |e| i + 7 + e);
                    format!("{}{}", &l[..i], &l[end..])
                }
                None => l.to_string(),
            })
            .collect::<Vec<_>>()
            .join("\n");
        let e = read(&no_internal, None, &ZoneOptions::default()).unwrap_err();
        assert!(e.message.contains("--no-internal-links"), "{e}");
        assert!(e.field.starts_with("connection ein_0 -> "), "{e}");
        let e = read(T, Some("e"), &ZoneOptions::default()).unwrap_err();
        assert!(e.message.contains("dead_end"), "{e}");
        let e = read(T, Some("nowhere"), &ZoneOptions::default()).unwrap_err();
        assert_eq!(
            (e.field.as_str(), e.message.as_str()),
            ("junction nowhere", "not in the network")
        );
        let e = read("<net", None, &ZoneOptions::default()).unwrap_err();
        assert_eq!(e.field, "net.xml");
    }
}
