//! True vehicle state: 1-D longitudinal kinematics along the car's way through its junction
//! ([`Way`]), its zone and occupied zones, and its position in the plane (for radio distances,
//! [`Plane`]).
//!
//! Path coordinate `x`: metres of the car's front past its stop line (negative before it). The
//! junction spans `0 .. path` along the movement's path (on the paper's cross `n·w`, n
//! subsections of side w); the car is fully out once `x − L ≥ path`.

use crate::car::motion::SlotMotion;
use crate::car::way::Way;
use crate::junction::plane::Plane;
use ftic_core::junction::kinematics;
use ftic_core::junction::model::{Junction, ZoneSet};
use ftic_core::{Light, Params, Zone};

/// One simulated car's true state.
#[derive(Clone, Debug, PartialEq)]
pub struct Vehicle {
    /// V2V UID.
    pub uid: u32,
    /// Its way through the junction.
    pub way: Way,
    /// Front position along the route, metres.
    pub x: f64,
    /// Speed, m/s.
    pub v: f64,
    /// Acceleration applied in the last slot, m/s².
    pub a: f64,
    /// Its light.
    pub light: Light,
}

impl Vehicle {
    /// Where the car is.
    pub fn zone(&self, p: &Params) -> Zone {
        if self.x <= 0.0 {
            Zone::Approaching
        } else if self.x - f64::from(p.vehicle.car_length_m) < f64::from(self.way.path_m) {
            Zone::Inside
        } else {
            Zone::Exited
        }
    }

    /// The zones of `junction` its body covers.
    pub fn occupied(&self, junction: &Junction, p: &Params) -> ZoneSet {
        junction
            .movement(self.way.movement)
            .map_or(ZoneSet::EMPTY, |m| {
                m.occupied(self.x as f32, p.vehicle.car_length_m)
            })
    }

    /// Applies acceleration `a` (clamped to the limits) for one slot `dt`; returns the motion
    /// (the monitor checks it between the slot ends).
    pub fn advance(&mut self, a: f64, p: &Params, dt: f64) -> SlotMotion {
        let a = a.clamp(
            -f64::from(p.vehicle.brake_max),
            f64::from(p.vehicle.accel_max),
        );
        let a = if a.is_finite() {
            a
        } else {
            -f64::from(p.vehicle.brake_max)
        };
        let motion = SlotMotion {
            x0: self.x,
            v0: self.v,
            a: f64::from(a as f32),
            dt,
        };
        let (x, v) = kinematics::advance(0.0, self.v as f32, a as f32, dt as f32);
        self.x += f64::from(x);
        // the acceleration the car really had (a car held by its brakes at rest has none)
        self.a = (f64::from(v) - self.v) / dt;
        self.v = f64::from(v);
        motion
    }

    /// Position in the plane, metres, for the radio ([`Plane::position`]).
    pub fn position_2d(&self, plane: &Plane, p: &Params) -> (f64, f64) {
        plane.position(&self.way, self.x, p)
    }
}

/// Euclidean distance between two cars.
pub fn distance(a: &Vehicle, b: &Vehicle, plane: &Plane, p: &Params) -> f64 {
    planar_distance(a.position_2d(plane, p), b.position_2d(plane, p))
}

/// Euclidean distance between two points of the plane ([`Vehicle::position_2d`]).
pub fn planar_distance((ax, ay): (f64, f64), (bx, by): (f64, f64)) -> f64 {
    ((ax - bx).powi(2) + (ay - by).powi(2)).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;
    use ftic_core::junction::geometry::{Arm, Turn};
    use ftic_core::Route;

    fn car(arm: Arm, turn: Turn, x: f64) -> Vehicle {
        Vehicle {
            uid: 1,
            way: Way::on_cross(Route::with_turn(arm, turn), 3.5),
            x,
            v: 10.0,
            a: 0.0,
            light: Light::Off,
        }
    }

    #[test]
    fn zones_follow_the_route() {
        let p = Params::default();
        assert_eq!(
            car(Arm::A1, Turn::Straight, -1.0).zone(&p),
            Zone::Approaching
        );
        assert_eq!(car(Arm::A1, Turn::Straight, 1.0).zone(&p), Zone::Inside);
        assert_eq!(car(Arm::A1, Turn::Straight, 11.4).zone(&p), Zone::Inside);
        assert_eq!(car(Arm::A1, Turn::Straight, 11.6).zone(&p), Zone::Exited);
    }

    #[test]
    fn plane_positions_are_consistent() {
        let p = Params::default();
        // opposite arms 100 m out: about 200 m + the intersection apart
        let a = car(Arm::A1, Turn::Straight, -100.0);
        let b = car(Arm::A3, Turn::Straight, -100.0);
        let d = distance(&a, &b, &Plane::Cross, &p);
        assert!((d - (2.0 * 103.5f64).hypot(0.0)).abs() < 0.1, "{d}");
        // a straight car's exit point is on the opposite arm's outgoing lane
        let out = car(Arm::A1, Turn::Straight, 7.0 + 10.0).position_2d(&Plane::Cross, &p);
        assert!(
            (out.0 - 1.75).abs() < 1e-9 && (out.1 - 13.5).abs() < 1e-9,
            "{out:?}"
        );
    }

    #[test]
    fn advance_respects_limits() {
        let p = Params::default();
        let mut c = car(Arm::A1, Turn::Right, -50.0);
        c.advance(100.0, &p, 0.1);
        assert!((c.a - 2.0).abs() < 1e-5);
        c.advance(f64::NAN, &p, 0.1);
        assert!((c.a + 6.0).abs() < 1e-5);
        // at rest, a braking command holds the car: no acceleration, no motion
        c.v = 0.0;
        let x = c.x;
        c.advance(-6.0, &p, 0.1);
        assert_eq!((c.x, c.v, c.a), (x, 0.0, 0.0));
    }
}
