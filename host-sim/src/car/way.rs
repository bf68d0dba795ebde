//! A car's way through its junction: the movement it drives (an incoming lane to an outgoing
//! lane, docs/JUNCTIONS.md) and what the simulator reads of it slot after slot — its lanes, its
//! turn and its path length — copied out of the junction once, so that a car's state stays a
//! small `Copy` value.

use ftic_core::junction::cross;
use ftic_core::junction::geometry::Turn;
use ftic_core::junction::model::{InLane, Junction, MovementId, OutLane};
use ftic_core::Route;

/// The movement a car drives and what the simulator reads of it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Way {
    /// The movement.
    pub movement: MovementId,
    /// Its incoming lane (the core's `CLANE`).
    pub from: InLane,
    /// Its outgoing lane (`NLANE`).
    pub to: OutLane,
    /// Its turn (what the car's indicator shows).
    pub turn: Turn,
    /// Path length from the stop line to the outgoing lane, metres.
    pub path_m: f32,
    /// The paper's route, on the paper's cross ([`Junction::four_arm_cross`]); `None` elsewhere.
    pub route: Option<Route>,
}

impl Way {
    /// Movement `movement` of `junction`; `None` if the junction has no such movement. `cross`
    /// says that the junction is the paper's cross (its movement `i` is route `i`).
    pub fn new(junction: &Junction, movement: MovementId, cross: bool) -> Option<Way> {
        let m = junction.movement(movement)?;
        Some(Way {
            movement,
            from: m.from(),
            to: m.to(),
            turn: m.turn(),
            path_m: m.length_m(),
            route: if cross { cross::route(movement) } else { None },
        })
    }

    /// Route `route` of the paper's cross with lanes `lane_width_m` wide, as the cross's
    /// junction holds it.
    pub fn on_cross(route: Route, lane_width_m: f32) -> Way {
        Way {
            movement: cross::movement(route),
            from: cross::in_lane(route.clane()),
            to: cross::out_lane(route.nlane()),
            turn: route.turn(),
            path_m: route.path_length(lane_width_m),
            route: Some(route),
        }
    }
}
