//! Where a junction's movements lie in the plane: what the monitor's footprints
//! ([`crate::car::footprint`]) and the radio's distances read of a car's position along its way.
//!
//! A junction read from a SUMO network or a junction file with paths is drawn by its movements'
//! polylines (SUMO's internal lanes followed through internal junctions, or the file's `path`);
//! before its stop line a car is on its incoming lane's shape and past its path on its outgoing
//! lane's (SUMO's lane shapes), and beyond a lane's shape — or, without lane shapes (a junction
//! file), beyond the path — the line goes on straight. (A straight extension of an internal
//! lane's last segment is not the outgoing lane: on `five` it drifted 1.6 m across in 5 m, into
//! the incoming lane beside it, and the monitor saw a collision there that no road holds.) The paper's cross ([`Map::four_arm_cross`]) is drawn to scale by
//! [`crate::car::footprint::point`] (one piece per subsection, so that the plane agrees with
//! `S1..S4`). A junction whose description gives zones but no paths has no plane: it can be
//! checked, not simulated.

use crate::car::footprint::{self, Point};
use crate::car::way::Way;
use crate::junction::polyline::Polyline;
use crate::junction::{Map, MapPath};
use ftic_core::junction::cross;
use ftic_core::Params;

/// The movements of a junction in the plane.
#[derive(Clone, Debug, PartialEq)]
pub enum Plane {
    /// The paper's cross, drawn to scale with the parameters' lane width.
    Cross,
    /// One path per movement, in the junction's order.
    Paths(Vec<LanePath>),
}

/// A movement's line in the plane: its path through the junction and, where known, the shapes
/// of its incoming and outgoing lanes.
#[derive(Clone, Debug, PartialEq)]
pub struct LanePath {
    /// From the stop line to the outgoing lane.
    pub path: Polyline,
    /// The incoming lane, ending at the stop line.
    pub before: Option<Polyline>,
    /// The outgoing lane, starting where the path ends.
    pub after: Option<Polyline>,
}

impl LanePath {
    /// The point `s` metres along the path past the stop line (negative: before it).
    pub fn point(&self, s: f64) -> Point {
        let len = self.path.length();
        match (&self.before, &self.after) {
            (Some(b), _) if s < 0.0 => footprint::path_point(b, b.length() + s),
            (_, Some(a)) if s > len => footprint::path_point(a, s - len),
            _ => footprint::path_point(&self.path, s),
        }
    }
}

impl Plane {
    /// The plane of `map`; `None` for a map whose movements have no paths.
    pub fn of(map: &Map) -> Option<Plane> {
        if map.is_cross() {
            return Some(Plane::Cross);
        }
        let shape = |id| map.lane(id).and_then(|l| l.shape.clone());
        map.movements
            .iter()
            .map(|m| match &m.path {
                MapPath::Shape(p) => Some(LanePath {
                    path: p.clone(),
                    before: shape(m.from),
                    after: shape(m.to),
                }),
                MapPath::Given { .. } => None,
            })
            .collect::<Option<Vec<_>>>()
            .map(Plane::Paths)
    }

    /// The point `s` metres along `way` past its stop line (negative: before it), on the path the
    /// car's body follows.
    pub fn point(&self, way: &Way, s: f64, p: &Params) -> Point {
        match self {
            Plane::Cross => footprint::point(cross_route(way), s, p),
            Plane::Paths(paths) => match paths.get(usize::from(way.movement.index())) {
                Some(path) => path.point(s),
                None => (f64::NAN, f64::NAN),
            },
        }
    }

    /// Where a car whose front is `x` metres along `way` is, for the radio's distances: on the
    /// cross the lane's centre line before and after the intersection and the straight chord
    /// from entry to exit inside it; elsewhere the car's path.
    pub fn position(&self, way: &Way, x: f64, p: &Params) -> Point {
        match self {
            Plane::Cross => cross_position(way, x, p),
            Plane::Paths(_) => self.point(way, x, p),
        }
    }
}

/// The paper's route of a way on the cross (movement `i` is route `i`).
fn cross_route(way: &Way) -> ftic_core::Route {
    way.route
        .or_else(|| cross::route(way.movement))
        .unwrap_or(ftic_core::Route::with_turn(
            ftic_core::Arm::A1,
            ftic_core::junction::geometry::Turn::Straight,
        ))
}

/// A car's position on the cross for the radio: before the line on its incoming lane, inside on
/// the chord from its entry to its exit point, after the intersection on its outgoing lane.
fn cross_position(way: &Way, x: f64, p: &Params) -> Point {
    let route = cross_route(way);
    let w = f64::from(p.vehicle.lane_width_m);
    let path = f64::from(route.path_length(p.vehicle.lane_width_m));
    let entry = arm_point(route.clane().index(), w, true, 0.0);
    let exit = arm_point(route.nlane().index(), w, false, 0.0);
    if x <= 0.0 {
        arm_point(route.clane().index(), w, true, -x)
    } else if x < path {
        let f = x / path;
        (
            entry.0 + f * (exit.0 - entry.0),
            entry.1 + f * (exit.1 - entry.1),
        )
    } else {
        arm_point(route.nlane().index(), w, false, x - path)
    }
}

/// A point on arm `k` of the cross at `dist` metres from the intersection edge, on the incoming
/// (right-hand, towards the centre) or outgoing lane.
fn arm_point(k: u8, w: f64, incoming: bool, dist: f64) -> Point {
    // arm 1 (k = 0) is south: incoming northbound lane at x = +w/2, outgoing at x = −w/2
    let lateral = if incoming { w / 2.0 } else { -w / 2.0 };
    let (lx, ly) = (lateral, -w - dist);
    let ang = f64::from(k) * std::f64::consts::FRAC_PI_2;
    let (s, c) = ang.sin_cos();
    (lx * c - ly * s, lx * s + ly * c)
}
