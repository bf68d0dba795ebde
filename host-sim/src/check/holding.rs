//! The holding part of `ftic-sim check` (`docs/PROTOCOL.md` §10, `ftic_core::alg::holding`): a
//! human queued behind a connected car that another car counts as held. On every holder arm,
//! for every turn of the holder and of its lane's leader: the leader 1 at rest at its line, held
//! there by a connected car 2 crossing its path from another arm; the holder 4 behind the leader
//! at 8 m/s, 20 or 30 m out, and a human 5 at a constant 8 m/s behind the holder on every turn of its arm; a
//! connected car 3 on another arm at 8 m/s, 14 to 46 m out, whose route cannot conflict with the holder's (so
//! that route-aware SD would let the holder enter beside it) but conflicts with the human's. No
//! radio and a perfect channel; and the random queue that found the release ([`FOUND`]). Every
//! run must end with no collision, no rear-end contact and
//! every car across.

use crate::car::human::Driver;
use crate::check::grid::grid;
use crate::check::parts::channel_run;
use crate::scenario::{CarConfig, Scenario};
use ftic_core::junction::geometry::{Arm, Turn};
use ftic_core::{Params, Route};

/// What the grid covers, as `ftic-sim check` prints it.
pub const DESCRIPTION: &str = "holding: a constant human behind a connected holder behind a leader held at its line by a crossing car, every holder, leader and human turn (holder 20 or 30 m out), a car on every route that cannot conflict with the holder's but does with the human's 14..=46 m out, no radio and perfect; the random queue that found it";

/// The turns in the grid's order.
const TURNS: [Turn; 3] = [Turn::Right, Turn::Straight, Turn::Left];

/// Every route, arm by arm.
fn routes() -> impl Iterator<Item = Route> {
    Arm::ALL
        .into_iter()
        .flat_map(|a| TURNS.map(|t| Route::with_turn(a, t)))
}

/// The routes of one run: leader, crossing car, third car, holder, human.
type Routes = (Route, Route, Route, Route, Route);

/// The cars of one run (module docs): the third car `other_m` and the holder `holder_m` before
/// their lines, the human 12 m behind the holder.
fn cars(r: Routes, other_m: f64, holder_m: f64) -> Vec<CarConfig> {
    let (lead, cross, other, holder, human) = r;
    let mut h = CarConfig::on_route(5, human, holder_m + 12.0, 8.0);
    h.driver = Driver::Constant;
    vec![
        CarConfig::on_route(1, lead, 1.0, 0.0),
        CarConfig::on_route(2, cross, 30.0, 8.0),
        CarConfig::on_route(3, other, other_m, 8.0),
        CarConfig::on_route(4, holder, holder_m, 8.0),
        h,
    ]
}

/// The (third car, human) route pairs beside `holder` when the crossing car is on `cross`: the
/// third car on neither arm, on a route that cannot conflict with the holder's; the human on
/// the holder's arm, on a route that conflicts with the third car's.
fn beside(holder: Route, cross: Route) -> Vec<(Route, Route)> {
    let arm = holder.clane();
    routes()
        .filter(|r| r.clane() != arm && r.clane() != cross.clane() && !r.conflicts(holder))
        .flat_map(|other| {
            TURNS
                .map(|t| Route::with_turn(arm, t))
                .into_iter()
                .filter(move |h| h.conflicts(other))
                .map(move |h| (other, h))
        })
        .collect()
}

/// The third car 14..=46 m out in 8 m steps, the holder 20 or 30 m out, no radio and perfect.
fn offsets() -> impl Iterator<Item = (f64, f64, bool)> {
    (0..5u8).flat_map(|k| {
        [20.0, 30.0]
            .into_iter()
            .flat_map(move |h| [true, false].map(|silent| (14.0 + 8.0 * f64::from(k), h, silent)))
    })
}

/// The scenarios of the grid, with `params` as overrides: for the crossing car the first route
/// (in arm and turn order) of another arm that conflicts with the leader's and leaves a pair
/// (`beside`).
pub fn grid(params: &Params) -> Vec<Scenario> {
    let mut out = Vec::new();
    for holder in routes() {
        let arm = holder.clane();
        for lead in TURNS.map(|t| Route::with_turn(arm, t)) {
            let found = routes()
                .filter(|r| r.clane() != arm && r.conflicts(lead))
                .map(|cross| (cross, beside(holder, cross)))
                .find(|(_, pairs)| !pairs.is_empty());
            let Some((cross, pairs)) = found else {
                continue;
            };
            for (other, human) in pairs {
                for (other_m, holder_m, silent) in offsets() {
                    let n = out.len();
                    let what = format!(
                        "leader {lead} held by {cross}, holder {holder} {holder_m} m out, human {human}, {other} {other_m} m out"
                    );
                    let cars = cars((lead, cross, other, holder, human), other_m, holder_m);
                    out.push(channel_run("holding", n, what, silent, params, cars));
                }
            }
        }
    }
    out
}

/// The random queue in which the release was found (`tests/scenarios/holder-releases-human.toml`,
/// six cars over a lossy channel; 1 collision without `ftic_core::alg::holding`'s rules).
pub const FOUND: &str = include_str!("../../../tests/scenarios/holder-releases-human.toml");

/// [`grid`]'s scenarios and the found queue, with the checked switches.
fn with_found(params: &Params) -> Vec<Scenario> {
    let mut runs = grid(params);
    if let Ok(mut found) = Scenario::from_toml(FOUND) {
        // the checked switches; the queue's own F and unsigned frames
        found.params = crate::scenario::ParamsOverride {
            max_failures: found.params.max_failures,
            signed_frames: found.params.signed_frames,
            ..crate::check::parts::overrides(params)
        };
        runs.push(found);
    }
    runs
}

grid!(
    /// The grid of [`DESCRIPTION`].
    Holding,
    DESCRIPTION,
    with_found
);

#[cfg(test)]
mod tests {
    use super::*;
    use crate::check::grid::GridReport;

    /// The found queue is part of the grid: it must parse (else the grid would run without it).
    #[test]
    fn the_found_queue_is_in_the_grid() {
        let p = Params::default();
        assert!(Scenario::from_toml(FOUND).is_ok());
        assert_eq!(with_found(&p).len(), grid(&p).len() + 1);
    }

    /// The grid covers every holder that turns right or goes straight (a left turn leaves only
    /// the next arm's right turn beside it, which no route of its own arm crosses); a slice of
    /// it is safe and live (`ftic-sim check` runs all of it).
    #[test]
    fn held_humans_are_not_released_into_committed_cars() {
        let g = grid(&Params::unsigned());
        for holder in routes().filter(|r| r.turn() != Turn::Left) {
            let lanes = (holder.clane().index() + 1, holder.nlane().index() + 1);
            assert!(
                g.iter()
                    .any(|s| s.cars.get(3).map(|c| (c.clane, c.nlane)) == Some(lanes)),
                "{holder}"
            );
        }
        let slice: Vec<Scenario> = g.into_iter().step_by(5).collect();
        let report = GridReport::run(&slice);
        assert_eq!(report.violations(), 0, "{report}");
        assert!(Scenario::from_toml(FOUND).is_ok());
    }
}
