//! A grid check: many scenarios through the full simulator in parallel, each of which must end
//! with no collision, no rear-end contact and every car across. The mixed-traffic and the clock
//! parts of `ftic-sim check` are grids ([`crate::mixed_check`], [`crate::clock_check`]).

use crate::monitor::RunReport;
use crate::scenario::{ParamsOverride, Scenario};
use ftic_core::Params;
use rayon::prelude::*;
use std::fmt;

/// The overrides a grid's scenarios take from the checked `params`: the switches and `F`.
pub fn overrides(params: &Params) -> ParamsOverride {
    ParamsOverride {
        ack_linger: Some(params.ack_linger),
        mixed_traffic: Some(params.mixed_traffic),
        max_failures: Some(params.max_failures),
        ..Default::default()
    }
}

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
}

impl GridReport {
    /// Collisions, rear-end contacts and liveness violations.
    pub fn violations(&self) -> u64 {
        self.collisions + self.rear_end + self.liveness_violations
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
            "{} runs, collisions {}, rear-end {}, liveness violations {}",
            self.runs, self.collisions, self.rear_end, self.liveness_violations
        )
    }
}
