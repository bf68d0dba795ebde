//! The judge of every run: what the monitor reads of a slot, the checks between pairs of cars
//! (collisions, rear-end, separation), the agreement oracle, and the monitor that sums them up
//! into a run's report.

pub mod agreement_monitor;
pub mod monitor;
pub mod pair_checks;
pub mod slot_view;
