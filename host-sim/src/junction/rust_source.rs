//! A junction as Rust source for a `no_std` target (`ftic-sim junction NAME --rust FILE`): its
//! lanes, movements and zone visits as constant tables, and a `build()` that hands them to the
//! core's [`ftic_core::junction::build::JunctionBuilder`] in the order the built junction holds
//! them — so that the target's junction is the host's, digest included (checked by
//! `the_generated_junction_is_the_hosts` in `tests/tests/suite/junctions.rs`). The firmware's cost
//! image measures the controller on the largest junction of the set this way
//! (`firmware/src/five.rs`).

use super::{Map, Turn};
use std::fmt::Write as _;

/// The turn as the core's path names it.
fn turn(t: Turn) -> &'static str {
    match t {
        Turn::Right => "Turn::Right",
        Turn::Straight => "Turn::Straight",
        Turn::Left => "Turn::Left",
    }
}

/// The source of a module that builds `map`'s junction; `command` is what wrote it (named in
/// its header). Lengths and distances are written as the `f32` they are (`{:?}` round-trips).
pub fn rust_source(map: &Map, command: &str) -> String {
    let j = &map.junction;
    let mut s = String::new();
    let _ = writeln!(
        s,
        "//! The junction `{}` (digest {}), written by `{command}`:\n//! do not edit; CI checks it is what that command writes. `build()` gives the core's builder the lanes, movements and zone visits\n//! below and returns the junction, or `None` if the core refuses it.\n",
        map.name,
        j.digest()
    );
    s.push_str("use ftic_core::junction::build::JunctionBuilder;\n");
    s.push_str("use ftic_core::junction::geometry::Turn;\nuse ftic_core::junction::model::{Junction, LaneId};\n\n");
    let lanes = |s: &mut String, name: &str, ls: &[ftic_core::junction::model::Lane]| {
        let _ = writeln!(
            s,
            "/// {name} lanes: (id, arm).\n#[rustfmt::skip]\nconst {}: [(u8, u8); {}] = [",
            name.to_uppercase(),
            ls.len()
        );
        for l in ls {
            let _ = writeln!(s, "    ({}, {}),", l.id.0, l.arm);
        }
        s.push_str("];\n\n");
    };
    lanes(&mut s, "Incoming", j.incoming());
    lanes(&mut s, "Outgoing", j.outgoing());
    let id = |ls: &[ftic_core::junction::model::Lane], i: u8| {
        ls.get(usize::from(i)).map_or(0, |l| l.id.0)
    };
    let _ = writeln!(
        s,
        "/// Movements: (from lane id, to lane id, turn, path length m).\n#[rustfmt::skip]\nconst MOVEMENTS: [(u8, u8, Turn, f32); {}] = [",
        j.movements().len()
    );
    for m in j.movements() {
        let _ = writeln!(
            s,
            "    ({}, {}, {}, {:?}),",
            id(j.incoming(), m.from().index()),
            id(j.outgoing(), m.to().index()),
            turn(m.turn()),
            m.length_m()
        );
    }
    s.push_str("];\n\n");
    let visits: usize = j.movements().iter().map(|m| m.visits().len()).sum();
    let _ = writeln!(
        s,
        "/// Zone visits: (movement, zone, entry m, exit m), in each movement's driving order.\n#[rustfmt::skip]\nconst VISITS: [(u8, u8, f32, f32); {visits}] = ["
    );
    for (k, m) in j.movements().iter().enumerate() {
        for v in m.visits() {
            let _ = writeln!(
                s,
                "    ({k}, {}, {:?}, {:?}),",
                v.zone.index(),
                v.entry_m,
                v.exit_m
            );
        }
    }
    s.push_str("];\n\n");
    s.push_str(BUILD);
    s
}

/// The `build()` every generated module ends with.
const BUILD: &str = "/// The junction, built by the core's builder from the tables above.
pub fn build() -> Option<Junction> {
    let mut b = JunctionBuilder::new();
    for (id, arm) in INCOMING {
        b.incoming(LaneId(id), arm).ok()?;
    }
    for (id, arm) in OUTGOING {
        b.outgoing(LaneId(id), arm).ok()?;
    }
    let mut ids = [None; MOVEMENTS.len()];
    for (slot, (from, to, turn, length)) in ids.iter_mut().zip(MOVEMENTS) {
        *slot = Some(b.movement(LaneId(from), LaneId(to), turn, length).ok()?);
    }
    for (m, zone, entry, exit) in VISITS {
        let id = (*ids.get(usize::from(m))?)?;
        b.zone(id, zone, entry, exit).ok()?;
    }
    b.build().ok()
}
";
