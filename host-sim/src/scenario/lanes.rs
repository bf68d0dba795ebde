//! A scenario car's movement on its junction: from its lane numbers (`clane`, `nlane` — on the
//! paper's cross the arms' numbers) or its lanes' names (`from`, `to`), with an error that names
//! the field.

use crate::junction::{Map, MovementId};
use crate::scenario::CarConfig;
use ftic_core::junction::model::{InLane, OutLane};

/// The field at fault and what is wrong with it.
pub type LaneError = (&'static str, String);

/// The movement car `c` drives on `map`.
pub fn movement(map: &Map, c: &CarConfig) -> Result<MovementId, LaneError> {
    let j = &map.junction;
    let from = match &c.from {
        Some(name) if c.clane != 0 => return Err(("clane", both("clane", "from", name))),
        Some(name) => by_name(map, name, true).ok_or_else(|| ("from", unknown(map, name, true)))?,
        None => by_number(c.clane, j.incoming().len()).map_err(|m| ("clane", m))?,
    };
    let to = match &c.to {
        Some(name) if c.nlane != 0 => return Err(("nlane", both("nlane", "to", name))),
        Some(name) => by_name(map, name, false).ok_or_else(|| ("to", unknown(map, name, false)))?,
        None => by_number(c.nlane, j.outgoing().len()).map_err(|m| ("nlane", m))?,
    };
    between(map, from, to).ok_or_else(|| {
        let field = if c.to.is_some() { "to" } else { "nlane" };
        let name = |incoming: bool, k: usize| lane_name(map, incoming, k);
        (
            field,
            format!(
                "no movement from {} to {} on {} (`ftic-sim junction` lists its movements)",
                name(true, from),
                name(false, to),
                map.name
            ),
        )
    })
}

/// The movement of `map` from incoming lane index `from` to outgoing lane index `to`.
fn between(map: &Map, from: usize, to: usize) -> Option<MovementId> {
    let from = InLane::new(u8::try_from(from).ok()?)?;
    let to = OutLane::new(u8::try_from(to).ok()?)?;
    map.junction.movement_between(from, to)
}

/// The movement of `map` from incoming lane number `clane` to outgoing lane number `nlane`
/// (from 1, as [`CarConfig::clane`] and [`CarConfig::nlane`] number them).
pub fn by_numbers(map: &Map, clane: u8, nlane: u8) -> Option<MovementId> {
    let index = |n: u8| n.checked_sub(1).map(usize::from);
    between(map, index(clane)?, index(nlane)?)
}

/// The dense index of lane number `n` (1-based) among `count` lanes.
fn by_number(n: u8, count: usize) -> Result<usize, String> {
    match usize::from(n) {
        0 => Err(format!(
            "missing: a lane number 1..={count}, or the lane's name"
        )),
        k if k > count => Err(format!("unknown lane {n} (lanes are 1..={count})")),
        k => Ok(k - 1),
    }
}

/// The dense index of the incoming (or outgoing) lane named `name`.
fn by_name(map: &Map, name: &str, incoming: bool) -> Option<usize> {
    let lane = map
        .lanes
        .iter()
        .find(|l| l.incoming == incoming && l.name == name)?;
    let index = if incoming {
        map.junction.incoming_lane(lane.id).map(InLane::index)
    } else {
        map.junction.outgoing_lane(lane.id).map(OutLane::index)
    };
    index.map(usize::from)
}

/// The name of the `k`-th incoming (or outgoing) lane.
fn lane_name(map: &Map, incoming: bool, k: usize) -> String {
    let lanes = if incoming {
        map.junction.incoming()
    } else {
        map.junction.outgoing()
    };
    lanes
        .get(k)
        .and_then(|l| map.lane(l.id))
        .map_or_else(|| format!("lane {}", k + 1), |l| l.name.clone())
}

fn both(number: &str, name: &str, given: &str) -> String {
    format!("give the lane as `{number}` or as `{name}` (\"{given}\"), not both")
}

fn unknown(map: &Map, name: &str, incoming: bool) -> String {
    let kind = if incoming { "incoming" } else { "outgoing" };
    let names: Vec<&str> = map
        .lanes
        .iter()
        .filter(|l| l.incoming == incoming)
        .map(|l| l.name.as_str())
        .collect();
    format!(
        "no {kind} lane \"{name}\" on {} (its {kind} lanes: {})",
        map.name,
        names.join(", ")
    )
}
