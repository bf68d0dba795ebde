//! A grid check: many scenarios through the full simulator in parallel, each of which must end
//! with no collision, no rear-end contact, every car across and no disagreement. Every grid of
//! `ftic-sim check` is a [`Grid`]; the checker runs the list [`crate::check::GRIDS`] in one loop.

use crate::judge::monitor::RunReport;
use crate::scenario::Scenario;
use ftic_core::Params;
use rayon::prelude::*;
use std::fmt;

/// One grid of `ftic-sim check`: its line in the output and its scenarios under the checked
/// parameters (built by [`crate::check::parts`]).
pub trait Grid: Sync {
    /// What it covers: the start of its line in `ftic-sim check`'s output.
    fn description(&self) -> &'static str;

    /// Its scenarios, with the checked `params`' switches.
    fn scenarios(&self, params: &Params) -> Vec<Scenario>;

    /// Runs every scenario (in parallel) and sums the reports.
    fn run(&self, params: &Params) -> GridReport {
        GridReport::run(&self.scenarios(params))
    }
}

/// Declares `$name`, the [`Grid`] of `$description` whose scenarios `$scenarios(params)` builds.
macro_rules! grid {
    ($(#[$doc:meta])* $name:ident, $description:expr, $scenarios:expr) => {
        $(#[$doc])*
        pub struct $name;

        impl $crate::check::grid::Grid for $name {
            fn description(&self) -> &'static str {
                $description
            }

            fn scenarios(&self, params: &ftic_core::Params) -> Vec<$crate::scenario::Scenario> {
                ($scenarios)(params)
            }
        }
    };
}
pub(crate) use grid;

/// Totals of a grid.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct GridReport {
    /// Runs.
    pub runs: u64,
    /// Collisions.
    pub collisions: u64,
    /// Rear-end contacts.
    pub rear_end: u64,
    /// Cars that did not get across (every car of a run that could not start).
    pub liveness_violations: u64,
    /// Pairs of cars that concluded one round on different agreements.
    pub disagreements: u64,
}

impl GridReport {
    /// Collisions, rear-end contacts, liveness violations and disagreements.
    pub fn violations(&self) -> u64 {
        self.collisions + self.rear_end + self.liveness_violations + self.disagreements
    }

    /// Runs every scenario of `grid`.
    pub fn run(grid: &[Scenario]) -> GridReport {
        let reports: Vec<Result<RunReport, usize>> = grid
            .par_iter()
            .map(|s| {
                crate::world::run(s, false)
                    .map(|(r, _)| r)
                    .map_err(|_| s.cars.len())
            })
            .collect();
        reports.iter().fold(GridReport::default(), |mut t, r| {
            t.runs += 1;
            match r {
                Ok(r) => {
                    t.collisions += r.collisions as u64;
                    t.rear_end += r.rear_end as u64;
                    t.liveness_violations += r.liveness_violations as u64;
                    t.disagreements += r.disagreements as u64;
                }
                Err(cars) => t.liveness_violations += *cars as u64,
            }
            t
        })
    }
}

impl fmt::Display for GridReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{} runs, collisions {}, rear-end {}, liveness violations {}, disagreements {}",
            self.runs, self.collisions, self.rear_end, self.liveness_violations, self.disagreements
        )
    }
}
