//! The exhaustive protocol check on any junction of the model (`ftic-sim check --junction`,
//! docs/JUNCTIONS.md): the cases of [`super::standard_cases`] for the movements of one junction
//! instead of the cross's routes. Every pair of movements from different incoming lanes, with
//! every per-receiver loss pattern of the first `horizon2` slots (with two cars the same as per
//! link); and three cars from three lanes whose movements conflict pairwise (the first such
//! triple of each set of three lanes), with every per-receiver pattern of `horizon3 + 2` slots
//! and every per-link pattern of `horizon3`, as the cross's three-car cases. Each case checks what [`super::check`] checks on the cross:
//! agreement, no two conflicting cars proceeding within `τ_TH`, and liveness.

use super::{check, CaseCars, CheckCase, CheckReport, LossModel};
use crate::junction::Map;
use ftic_core::junction::model::{InLane, Junction, MovementId};
use ftic_core::Params;
use rayon::prelude::*;
use std::sync::Arc;

/// The junction's cases with `params`.
pub fn cases(map: &Map, params: Params, horizon2: u32, horizon3: u32) -> Vec<CheckCase> {
    let j = Arc::new(map.junction.clone());
    let name = |ms: &[MovementId], loss: &str| {
        let cars: Vec<String> = ms.iter().map(|&m| describe(map, m)).collect();
        format!("{}: {}, {loss}", map.name, cars.join(" x "))
    };
    let case = |ms: &[MovementId], horizon, loss| CheckCase {
        name: name(
            ms,
            match loss {
                LossModel::PerReceiver => "per receiver",
                LossModel::PerLink => "per link",
            },
        ),
        cars: CaseCars::On(Arc::clone(&j), ms.to_vec()),
        params,
        horizon,
        loss,
        adversary: None,
    };
    let mut out = Vec::new();
    for [a, b] in pairs(&j) {
        out.push(case(&[a, b], horizon2, LossModel::PerReceiver));
    }
    for t in triples(&j) {
        out.push(case(&t, horizon3 + 2, LossModel::PerReceiver));
        out.push(case(&t, horizon3, LossModel::PerLink));
    }
    out
}

/// `m` as `lane 3→12 (left)`.
fn describe(map: &Map, m: MovementId) -> String {
    map.movements.get(usize::from(m.index())).map_or_else(
        || format!("movement {}", m.index()),
        |mv| format!("{}→{} ({:?})", mv.from.0, mv.to.0, mv.turn).to_lowercase(),
    )
}

fn from(j: &Junction, m: MovementId) -> Option<InLane> {
    j.movement(m).map(|mv| mv.from())
}

/// Every pair of movements from different incoming lanes, the lower lane first.
fn pairs(j: &Junction) -> Vec<[MovementId; 2]> {
    let ids: Vec<MovementId> = j.movement_ids().collect();
    let mut out = Vec::new();
    for &a in &ids {
        for &b in &ids {
            if from(j, a) < from(j, b) {
                out.push([a, b]);
            }
        }
    }
    out
}

/// Per set of three incoming lanes, the first three movements (one per lane, in order) that
/// conflict pairwise.
fn triples(j: &Junction) -> Vec<[MovementId; 3]> {
    let ids: Vec<MovementId> = j.movement_ids().collect();
    let mut out: Vec<[MovementId; 3]> = Vec::new();
    let lanes = |t: &[MovementId; 3]| t.map(|m| from(j, m));
    for &a in &ids {
        for &b in &ids {
            for &c in &ids {
                let t = [a, b, c];
                let [la, lb, lc] = lanes(&t);
                let ordered = la < lb && lb < lc;
                let all = j.conflicts(a, b) && j.conflicts(a, c) && j.conflicts(b, c);
                if ordered && all && !out.iter().any(|o| lanes(o) == lanes(&t)) {
                    out.push(t);
                }
            }
        }
    }
    out
}

/// Runs every case of the junction (side by side on rayon's threads), in order.
pub fn run(cases: &[CheckCase]) -> Vec<CheckReport> {
    cases.par_iter().map(check).collect()
}

/// The simulator grids that run on any junction with paths, as `ftic-sim check --junction`
/// runs them on `site`: the mixed-traffic, clock, sensor, map, sensor-channel, route and
/// standing-humans grids over every pair of its movements from two different lanes, and path
/// following on every incoming lane (the cross's pipeline, sight and holding grids still name
/// the cross's routes).
pub fn grids(
    site: &super::parts::Site,
    params: &Params,
) -> Vec<(&'static str, super::grid::GridReport)> {
    use super::grid::GridReport;
    let every_lane: Vec<u8> = (1..=u8::MAX).take(site.moves.len()).collect();
    vec![
        (
            super::mixed::DESCRIPTION,
            GridReport::run(&super::mixed::grid_on(site, params)),
        ),
        (
            super::clock::DESCRIPTION,
            GridReport::run(&super::clock::grid_on(site, params)),
        ),
        (
            super::sensor::DESCRIPTION,
            GridReport::run(&super::sensor::grid_on(site, params)),
        ),
        (
            super::map::DESCRIPTION,
            GridReport::run(&super::map::grid_on(site, params)),
        ),
        (
            super::channel::DESCRIPTION,
            GridReport::run(&super::channel::grid_on(
                site,
                params,
                crate::senses::sensors::SENSOR_CHANNELS,
            )),
        ),
        (
            super::route::DESCRIPTION,
            GridReport::run(&super::route::grid_on(site, params)),
        ),
        (
            super::follow::DESCRIPTION,
            GridReport::run(&super::follow::grid_on(site, &every_lane, params)),
        ),
        (
            super::mixed::STANDING_DESCRIPTION,
            GridReport::run(&super::mixed::standing_grid_on(site, params)),
        ),
    ]
}
