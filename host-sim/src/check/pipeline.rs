//! The pipelining rules' part of `ftic-sim check` (timed clearance and yield to SD,
//! `docs/PROTOCOL.md` §15.3–15.4): a car that reaches its line while a conflicting car is still
//! in their collision area. For every ordered pair of conflicting routes from two arms, the
//! crossing car moving or standing at its line, a third car ([`Third`]: none, a connected car
//! that starts from rest at its line and crawls away in front of the crossing one on its outgoing
//! lane, a human at a constant 1 m/s onto that lane whose route no car knows, or a follower of
//! each turn behind the crossing car), no radio and a perfect channel, and arrival offsets of the
//! waiting car from −6 m to +30 m in 2 m steps: one run of the full simulator (noisy sensors,
//! continuous-motion monitor). Every run must end with no collision, no rear-end contact and
//! every car across.

use crate::car::human::Driver;
use crate::check::grid::grid;
use crate::check::parts::{channel_run, route_pairs};
use crate::scenario::{CarConfig, Scenario};
use ftic_core::junction::geometry::{Arm, Turn};
use ftic_core::{Params, Route};

/// What the grid covers, as `ftic-sim check` prints it.
pub const DESCRIPTION: &str = "pipeline: a car at its line while a conflicting car crosses (moving or from rest), every conflicting route pair, a third car (none, a slow connected or human car ahead of the crossing one, a follower of each turn behind it), no radio and perfect, offsets -6..=30 m";

/// The third car of a run: ahead of the crossing one on its outgoing lane, or behind it on its
/// incoming lane.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Third {
    /// None.
    None,
    /// A connected car at rest 3 m before its line, onto the crossing car's outgoing lane.
    FromRest,
    /// A human at a constant 1 m/s, 8 m before its line, onto the crossing car's outgoing lane.
    SlowHuman,
    /// A connected car 12 m behind the crossing one, on its lane, turning this way: the member
    /// of its lane in a round the waiting car holds while the crossing car is inside.
    Follower(Turn),
}

impl Third {
    /// Every variant.
    pub const ALL: [Third; 6] = [
        Third::None,
        Third::FromRest,
        Third::SlowHuman,
        Third::Follower(Turn::Right),
        Third::Follower(Turn::Straight),
        Third::Follower(Turn::Left),
    ];
}

/// A route from another arm than `not` onto the outgoing lane of `to`, if there is one
/// (the lowest arm first).
fn onto_same_lane(to: Route, not: [Arm; 2]) -> Option<Route> {
    Arm::ALL
        .into_iter()
        .filter(|a| !not.contains(a))
        .flat_map(|a| [Turn::Right, Turn::Straight, Turn::Left].map(|t| Route::with_turn(a, t)))
        .find(|r| r.nlane() == to.nlane())
}

/// The cars of one run: the crossing car 1 on `a`, 30 m out at 10 m/s or (`standing`) at rest
/// 1.5 m before its line; the waiting car 2 on `b` at 10 m/s, `offset` m farther than 30 m or
/// (`standing`) 20 m; the third car, if any (`None` if the geometry has no route for it; a
/// follower of a standing car stands 8 m behind it).
fn cars(a: Route, b: Route, third: Third, standing: bool, offset: f64) -> Option<Vec<CarConfig>> {
    let (d1, v1, d2) = if standing {
        (1.5, 0.0, 20.0)
    } else {
        (30.0, 10.0, 30.0)
    };
    let mut cars = vec![
        CarConfig::on_route(1, a, d1, v1),
        CarConfig::on_route(2, b, d2 + offset, 10.0),
    ];
    let lead = |r| onto_same_lane(a, [a.clane(), r]);
    match third {
        Third::None => {}
        Third::FromRest => cars.push(CarConfig::on_route(3, lead(b.clane())?, 3.0, 0.0)),
        Third::SlowHuman => {
            let mut h = CarConfig::on_route(3, lead(b.clane())?, 8.0, 1.0);
            h.driver = Driver::Constant;
            cars.push(h);
        }
        Third::Follower(t) => {
            let r = Route::with_turn(a.clane(), t);
            cars.push(CarConfig::on_route(3, r, d1 + 8.0 + 4.0 * v1, v1))
        }
    }
    Some(cars)
}

/// Every third car, the crossing car moving or standing, no radio or a perfect channel.
fn variants() -> impl Iterator<Item = (Third, bool, bool)> {
    Third::ALL.into_iter().flat_map(|t| {
        [(false, true), (false, false), (true, true), (true, false)]
            .map(|(standing, silent)| (t, standing, silent))
    })
}

/// The scenarios of the grid, with `params` as overrides.
pub fn grid(params: &Params) -> Vec<Scenario> {
    let mut out = Vec::new();
    for [a, b] in route_pairs().into_iter().filter(|[a, b]| a.conflicts(*b)) {
        for (third, standing, silent) in variants() {
            {
                for k in 0..=18 {
                    let offset = -6.0 + 2.0 * f64::from(k);
                    let Some(cars) = cars(a, b, third, standing, offset) else {
                        continue;
                    };
                    let n = out.len();
                    let what = format!(
                        "{a} crossing{}, {b} (offset {offset} m) waiting, third car {third:?}",
                        if standing { " from rest" } else { "" },
                    );
                    out.push(channel_run("pipeline", n, what, silent, params, cars));
                }
            }
        }
    }
    out
}

grid!(
    /// The grid of [`DESCRIPTION`].
    Pipeline,
    DESCRIPTION,
    grid
);

#[cfg(test)]
mod tests {
    use super::*;
    use crate::check::grid::GridReport;

    #[test]
    fn every_pair_has_a_car_ahead_and_the_grid_is_safe_on_a_slice() {
        for [a, b] in route_pairs() {
            let r = onto_same_lane(a, [a.clane(), b.clane()]);
            // two arms are excluded, the third other arm always has a route onto the lane
            assert!(r.is_some_and(|r| r.nlane() == a.nlane() && r.clane() != a.clane()));
        }
        let g = grid(&Params::unsigned());
        let slice: Vec<Scenario> = g.into_iter().step_by(41).collect();
        let report = GridReport::run(&slice);
        assert_eq!(report.violations(), 0, "{report}");
    }
}
