//! Car following along the path's part of `ftic-sim check` (`docs/PROTOCOL.md` §17): a
//! connected follower behind a leader of its own arm that is slow inside the intersection. For
//! every pair of routes of one arm (leader, follower), every leader ([`Leader`]: a human at a
//! constant 1 or 3 m/s, a stop-and-go human, a gap-accepting human, a connected car slowed
//! inside by a human at 1 m/s that merges onto its outgoing lane ahead of it), the follower 10 to
//! 60 m behind at 10 m/s, no radio and a perfect channel: one run of the full simulator (noisy
//! sensors, the monitor's footprints in the plane). On the cross arm 1's routes (the other arms
//! are turned copies); on another junction ([`grid_on`]) every incoming lane. Every run must end with no collision, no
//! rear-end contact and every car across.

use crate::car::human::Driver;
use crate::check::grid::grid;
use crate::check::parts::{channel_run, Move, Site};
use crate::scenario::{CarConfig, Scenario};
use ftic_core::Params;

/// What the grid covers, as `ftic-sim check` prints it.
pub const DESCRIPTION: &str = "path following: a connected follower behind a slow leader of its own arm, every pair of routes of one arm, the leader a human (constant 1 or 3 m/s, stop-and-go, gap-accepting) or a connected car slowed inside by a 1 m/s human ahead, follower 10..=60 m behind, no radio and perfect";

/// The leader of a run.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Leader {
    /// A human at this constant speed, m/s, that never yields.
    Constant(u8),
    /// A stop-and-go human (an all-way stop) at 3 m/s.
    StopGo,
    /// A gap-accepting human at 5 m/s.
    Gap,
    /// A connected car at 8 m/s behind a human at a constant 1 m/s from another arm that
    /// reaches the leader's outgoing lane first: the leader crawls out behind it.
    Slowed,
}

impl Leader {
    /// Every variant.
    pub const ALL: [Leader; 5] = [
        Leader::Constant(1),
        Leader::Constant(3),
        Leader::StopGo,
        Leader::Gap,
        Leader::Slowed,
    ];
}

/// The cars of one run: the leader 1 on `lead`, 20 m before its line; the connected follower 2
/// on `follow`, `behind` metres farther at 10 m/s; for [`Leader::Slowed`] the slow human 3 on
/// `onto` (a movement of another lane onto the leader's outgoing lane), 6 m before its line.
fn cars(
    lead: &Move,
    follow: &Move,
    leader: Leader,
    behind: f64,
    onto: Option<&Move>,
) -> Vec<CarConfig> {
    let human = |d: Driver, v: f64| {
        let mut c = lead.car(1, 20.0, v);
        c.driver = d;
        c
    };
    let mut cars = vec![match leader {
        Leader::Constant(v) => human(Driver::Constant, f64::from(v)),
        Leader::StopGo => human(Driver::StopGo, 3.0),
        Leader::Gap => human(Driver::Gap, 5.0),
        Leader::Slowed => lead.car(1, 20.0, 8.0),
    }];
    cars.push(follow.car(2, 20.0 + behind, 10.0));
    if let (Leader::Slowed, Some(r)) = (leader, onto) {
        let mut h = r.car(3, 6.0, 1.0);
        h.driver = Driver::Constant;
        cars.push(h);
    }
    cars
}

/// The first movement of another lane than `lead`'s that ends on `lead`'s outgoing lane.
fn onto<'a>(site: &'a Site, lead: &Move) -> Option<&'a Move> {
    site.moves
        .iter()
        .flatten()
        .find(|m| m.clane != lead.clane && m.nlane == lead.nlane)
}

/// The scenarios of the grid on the paper's cross (arm 1's routes: the others are turned
/// copies), with `params` as overrides.
pub fn grid(params: &Params) -> Vec<Scenario> {
    grid_on(&Site::cross(), &[1], params)
}

/// The scenarios of the grid on `site`'s junction, for the incoming lanes numbered `lanes`
/// (every pair of movements of one lane, leader and follower).
pub fn grid_on(site: &Site, lanes: &[u8], params: &Params) -> Vec<Scenario> {
    let mut out = Vec::new();
    for &lane in lanes {
        let Some(moves) = site.moves.get(usize::from(lane.saturating_sub(1))) else {
            continue;
        };
        for lead in moves {
            for follow in moves {
                for leader in Leader::ALL {
                    for silent in [true, false] {
                        for k in 0..=10 {
                            let behind = 10.0 + 5.0 * f64::from(k);
                            let n = out.len();
                            let what = format!(
                                "leader {leader:?} on {}, follower on {} {behind} m behind",
                                lead.name, follow.name
                            );
                            let cars = cars(lead, follow, leader, behind, onto(site, lead));
                            let s = channel_run("follow", n, what, silent, params, cars);
                            out.push(s.with_junction(site.junction.clone()));
                        }
                    }
                }
            }
        }
    }
    out
}

grid!(
    /// The grid of [`DESCRIPTION`].
    Follow,
    DESCRIPTION,
    grid
);

#[cfg(test)]
mod tests {
    use super::*;
    use crate::check::grid::GridReport;

    /// The grid on a slice is safe with the rule, and without it the followers drive into their
    /// leaders (the case is in it: a 1 m/s human turning left, the follower behind it).
    #[test]
    fn the_grid_is_safe_with_path_following_and_not_without() {
        let on = Params::unsigned();
        let slice: Vec<Scenario> = grid(&on).into_iter().step_by(7).collect();
        let report = GridReport::run(&slice);
        assert_eq!(report.violations(), 0, "{report}");
        let off = Params {
            rules: ftic_core::Rules {
                path_following: false,
                ..on.rules
            },
            ..on
        };
        let slice: Vec<Scenario> = grid(&off).into_iter().step_by(7).collect();
        assert!(GridReport::run(&slice).violations() > 0);
    }
}
