//! Car footprints in the plane, for the monitor ([`crate::judge::pair_checks`]): where a car's body is
//! when its front is `x` metres along its route, and whether two bodies touch at some instant
//! of a slot.
//!
//! The plane is the paper's cross (Sec. III-A) drawn to scale: the intersection is the square
//! `[−w, w]²` (`w` the lane width) split into the four quadrants `S1..S4`; arm 1 comes from the
//! south on its incoming lane `x = w/2` (heading north, stop line `y = −w`) and leaves south on
//! `x = −w/2`; the other arms are arm 1 turned by 90° counter-clockwise per arm. Through the
//! intersection every route has one piece per subsection it crosses, lying in that quadrant, so
//! that the plane agrees with the paper's subsections: a straight route is the lane's line, a
//! right turn the quarter circle of radius `w/2` about the outer corner of its quadrant, a left
//! turn the lane's line through its first quadrant, the quarter circle of radius `w/2` about the
//! intersection's centre through the second, and the outgoing lane's line through the third; each
//! piece takes `w` of the route's path coordinate (its length `n·w`, as the core counts it),
//! spread evenly over it. The lanes lie `w/2` from the quadrants' edges and a car is narrower than
//! a lane, so two cars of routes that share no subsection never touch (tested). The plane is finer
//! than the subsections: two cars of conflicting routes can touch while they are in neighbouring
//! subsections (at a boundary the paper's model counts as a separation). A body is the car's path from its rear to its
//! front, [`PIECES`] rectangles of the car's width along it, so a body bends with its path; two
//! bodies touch if any two of their rectangles overlap (the separating-axis test).

use crate::car::motion::SlotMotion;
use crate::car::way::Way;
use crate::junction::plane::Plane;
use crate::junction::polyline::Polyline;
use ftic_core::junction::geometry::Turn;
use ftic_core::{Params, Route};

/// The cars' width, metres (a mid-size passenger car).
pub const CAR_WIDTH_M: f64 = 1.8;
/// Rectangles per body.
pub const PIECES: usize = 6;
/// Largest distance a car's front moves between two sampled instants of a slot, metres.
pub const SAMPLE_STEP_M: f64 = 0.2;
/// Most sampled instants per slot.
const MAX_SAMPLES: usize = 400;

/// A point of the plane, metres.
pub type Point = (f64, f64);

/// A rectangle as its four corners, in order around it.
pub type Quad = [Point; 4];

/// The point at path coordinate `s` of `route` (metres past its stop line) in arm 1's frame,
/// before turning it to the route's arm.
fn local_point(turn: Turn, s: f64, w: f64) -> Point {
    let path = f64::from(turn.subsections()) * w;
    if s <= 0.0 {
        return (w / 2.0, -w + s);
    }
    let f = (s / path).min(1.0);
    let p = s.min(path);
    let inside = match turn {
        Turn::Straight => (w / 2.0, -w + 2.0 * w * f),
        Turn::Right => {
            let th = std::f64::consts::PI * (1.0 - f / 2.0);
            (w + w / 2.0 * th.cos(), -w + w / 2.0 * th.sin())
        }
        // one piece per subsection: on through S(k), a quarter circle of radius w/2 about the
        // centre through S(k+1), then straight on through S(k+2)
        Turn::Left if p <= w => (w / 2.0, -w + p),
        Turn::Left if p <= 2.0 * w => {
            let th = std::f64::consts::FRAC_PI_2 * (p - w) / w;
            (w / 2.0 * th.cos(), w / 2.0 * th.sin())
        }
        Turn::Left => (-(p - 2.0 * w), w / 2.0),
    };
    if s <= path {
        return inside;
    }
    let out = s - path;
    match turn {
        Turn::Straight => (w / 2.0, w + out),
        Turn::Right => (w + out, -w / 2.0),
        Turn::Left => (-w - out, w / 2.0),
    }
}

/// The point at path coordinate `s` of `route` in the plane.
pub fn point(route: Route, s: f64, p: &Params) -> Point {
    turned(
        route.clane(),
        local_point(route.turn(), s, f64::from(p.vehicle.lane_width_m)),
    )
}

/// A point of arm 1's frame in the frame of `arm`: arm k is arm 1 turned by (k − 1) · 90°
/// counter-clockwise.
fn turned(arm: ftic_core::Arm, (x, y): Point) -> Point {
    match arm.index() {
        0 => (x, y),
        1 => (-y, x),
        2 => (-x, -y),
        _ => (y, -x),
    }
}

/// The body of a car on `route` with its front at `x`: [`PIECES`] rectangles of
/// [`CAR_WIDTH_M`] along its path from `x − car_length` to `x`.
pub fn body(route: Route, x: f64, p: &Params) -> [Quad; PIECES] {
    body_along(|s| point(route, s, p), x, f64::from(p.vehicle.car_length_m))
}

/// The point at arc length `s` of a junction path (a movement's polyline), extended straight
/// before its start along the incoming lane and after its end along the outgoing lane.
pub fn path_point(path: &Polyline, s: f64) -> Point {
    let end = path.length();
    let (at, past) = if s < 0.0 {
        (0.0, s)
    } else if s > end {
        (end, s - end)
    } else {
        (s, 0.0)
    };
    let [x, y] = path.point_at(at);
    let h = path.heading_at(at);
    (x + past * h.cos(), y + past * h.sin())
}

/// The body of a car of `length` whose front is at path coordinate `x` of the path `point`:
/// [`PIECES`] rectangles of [`CAR_WIDTH_M`] along the path from `x − length` to `x`.
pub fn body_along(point: impl Fn(f64) -> Point, x: f64, length: f64) -> [Quad; PIECES] {
    let h = CAR_WIDTH_M / 2.0;
    std::array::from_fn(|k| {
        let s0 = x - length + length * k as f64 / PIECES as f64;
        let s1 = x - length + length * (k + 1) as f64 / PIECES as f64;
        let (a, b) = (point(s0), point(s1));
        let (dx, dy) = (b.0 - a.0, b.1 - a.1);
        let n = dx.hypot(dy).max(1e-9);
        let (nx, ny) = (-dy / n * h, dx / n * h);
        [
            (a.0 + nx, a.1 + ny),
            (b.0 + nx, b.1 + ny),
            (b.0 - nx, b.1 - ny),
            (a.0 - nx, a.1 - ny),
        ]
    })
}

/// True if the projections of `a` and `b` on every edge normal of both overlap (by more than a
/// micrometre): the two convex quadrilaterals intersect.
fn quads_overlap(a: &Quad, b: &Quad) -> bool {
    for q in [a, b] {
        for k in 0..4 {
            let (p0, p1) = (q[k], q[(k + 1) % 4]);
            let axis = (p0.1 - p1.1, p1.0 - p0.0);
            let proj = |r: &Quad| {
                r.iter()
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), c| {
                        let d = c.0 * axis.0 + c.1 * axis.1;
                        (lo.min(d), hi.max(d))
                    })
            };
            let ((alo, ahi), (blo, bhi)) = (proj(a), proj(b));
            let len = axis.0.hypot(axis.1).max(1e-12);
            if ahi.min(bhi) - alo.max(blo) <= 1e-6 * len {
                return false;
            }
        }
    }
    true
}

/// True if the two bodies touch.
pub fn bodies_touch(a: &[Quad; PIECES], b: &[Quad; PIECES]) -> bool {
    a.iter().any(|qa| b.iter().any(|qb| quads_overlap(qa, qb)))
}

/// True if two cars, on ways `wa` and `wb` drawn in `plane` and moving as `ma` and `mb` over one
/// slot, touch at one of the slot's instants sampled every [`SAMPLE_STEP_M`] of the faster car's
/// travel (and at its end). `at_end` says whether they touch at the slot's end.
pub fn contact(
    plane: &Plane,
    (wa, ma): (&Way, &SlotMotion),
    (wb, mb): (&Way, &SlotMotion),
    p: &Params,
) -> Contact {
    let travel = (ma.end() - ma.x0).max(mb.end() - mb.x0).max(0.0);
    let n = ((travel / SAMPLE_STEP_M).ceil() as usize).clamp(1, MAX_SAMPLES);
    let length = f64::from(p.vehicle.car_length_m);
    let reach = length + CAR_WIDTH_M;
    let touch = |t: f64| {
        let (xa, xb) = (ma.position_at(t), mb.position_at(t));
        let (pa, pb) = (plane.point(wa, xa, p), plane.point(wb, xb, p));
        // fronts farther apart than a length and a width: the bodies cannot touch
        (pa.0 - pb.0).hypot(pa.1 - pb.1) < 2.0 * reach
            && bodies_touch(
                &body_along(|s| plane.point(wa, s, p), xa, length),
                &body_along(|s| plane.point(wb, s, p), xb, length),
            )
    };
    let at_end = touch(ma.dt);
    let during = at_end || (0..n).any(|k| touch(ma.dt * k as f64 / n as f64));
    Contact { during, at_end }
}

/// What [`contact`] found.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Contact {
    /// The bodies touched at some sampled instant of the slot.
    pub during: bool,
    /// They touch at the slot's end.
    pub at_end: bool,
}

#[cfg(test)]
mod tests {
    use super::*;
    use ftic_core::junction::geometry::Arm;

    fn still(x: f64) -> SlotMotion {
        SlotMotion::still(x, 0.1)
    }

    /// The paths join their lanes: a route's point is continuous at the stop line and at the end
    /// of its path, and it leaves on the outgoing lane of the arm its turn leads to.
    #[test]
    fn paths_are_continuous_and_end_on_their_outgoing_lane() {
        let p = Params::default();
        let w = f64::from(p.vehicle.lane_width_m);
        for r in (0..12).filter_map(Route::from_index) {
            let path = f64::from(r.path_length(p.vehicle.lane_width_m));
            for s in [0.0, path] {
                let (a, b) = (point(r, s - 1e-6, &p), point(r, s + 1e-6, &p));
                assert!((a.0 - b.0).hypot(a.1 - b.1) < 1e-4, "{r:?} at {s}");
            }
            // 10 m down the outgoing lane is 10 m down arm `nlane`'s outgoing lane, which is
            // arm 1's (x = −w/2, heading south) turned like the arm
            let out = point(r, path + 10.0, &p);
            let expect = turned(r.nlane(), (-w / 2.0, -w - 10.0));
            assert!((out.0 - expect.0).hypot(out.1 - expect.1) < 1e-9, "{r:?}");
        }
    }

    /// Cars one behind the other on one lane touch exactly when they overlap along it; cars on
    /// opposite straight routes never do; crossing cars in their shared subsection do.
    #[test]
    fn bodies_touch_as_the_cars_overlap() {
        let p = Params::default();
        let a1 = Route::with_turn(Arm::A1, Turn::Straight);
        let lead = body(a1, -10.0, &p);
        assert!(!bodies_touch(&lead, &body(a1, -14.6, &p)));
        assert!(bodies_touch(&lead, &body(a1, -14.4, &p)));
        let a3 = Route::with_turn(Arm::A3, Turn::Straight);
        for x in [-5.0, 0.0, 2.0, 4.0, 7.0, 10.0] {
            assert!(!bodies_touch(&body(a1, x, &p), &body(a3, x, &p)), "{x}");
        }
        // arm 2 straight crosses arm 1 straight in S2 (3.5..7 m along both)
        let a2 = Route::with_turn(Arm::A2, Turn::Straight);
        assert!(bodies_touch(&body(a1, 6.0, &p), &body(a2, 6.5, &p)));
        // a follower inside behind its leader turning left, 1 m apart along the path: no contact;
        // 0.5 m into it: contact
        let left = Route::with_turn(Arm::A1, Turn::Left);
        assert!(!bodies_touch(&body(left, 8.0, &p), &body(left, 2.5, &p)));
        assert!(bodies_touch(&body(left, 8.0, &p), &body(left, 4.0, &p)));
    }

    /// The plane agrees with the paper's conflict table: two cars of routes that share no
    /// subsection (`COL = ∅`, Sec. III-C) never touch, at every pair of positions through the
    /// intersection 0.25 m apart; cars of conflicting routes do touch at some.
    #[test]
    fn routes_that_share_no_subsection_never_touch() {
        let p = Params::default();
        let routes: Vec<Route> = (0..12).filter_map(Route::from_index).collect();
        let positions: Vec<f64> = (-8..=64).map(|k| f64::from(k) * 0.25).collect();
        let touch_somewhere = |a: Route, b: Route| {
            positions.iter().any(|&xa| {
                positions
                    .iter()
                    .any(|&xb| bodies_touch(&body(a, xa, &p), &body(b, xb, &p)))
            })
        };
        for &a in &routes {
            for &b in routes.iter().filter(|b| b.clane() != a.clane()) {
                assert_eq!(touch_somewhere(a, b), a.conflicts(b), "{a:?} {b:?}");
            }
        }
    }

    /// A drive-through within one slot is a contact even though the cars are apart at both ends.
    #[test]
    fn a_drive_through_within_a_slot_is_a_contact() {
        let p = Params::default();
        let left = Route::with_turn(Arm::A1, Turn::Left);
        let fast = SlotMotion {
            x0: -2.0,
            v0: 250.0,
            a: 0.0,
            dt: 0.1,
        };
        assert!(fast.end() - 4.5 > 6.0);
        let left = Way::on_cross(left, p.vehicle.lane_width_m);
        let c = contact(&Plane::Cross, (&left, &fast), (&left, &still(6.0)), &p);
        assert!(c.during && !c.at_end, "{c:?}");
        let slow = SlotMotion { v0: 1.0, ..fast };
        assert!(!contact(&Plane::Cross, (&left, &slow), (&left, &still(6.0)), &p).during);
    }
}
