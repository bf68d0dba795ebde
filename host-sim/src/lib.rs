//! # ftic-host-sim
//!
//! A deterministic host simulator for the ftic protocol core: a virtual slot clock, true vehicle
//! kinematics, noisy sensors, radio channel models, a safety/liveness monitor, scenario files
//! and the `ftic-sim` CLI. Every random draw comes from the scenario's seed, so the same seed
//! gives the same trace, byte for byte.
//!
//! ## Layers
//!
//! The pipeline is scenario → world → judge → reports; each folder imports only the ones above
//! it in this table (a layer lower in the table may use every layer higher in it):
//!
//! | layer | what it holds |
//! |---|---|
//! | [`error`] | the typed errors of every layer |
//! | [`junction`] | the junction a run is on: polylines ([`junction::polyline`]), zones derived from paths ([`junction::zones`]), junction files ([`mod@junction::file`]), one junction of a SUMO network ([`junction::sumo_net`]), its report and drawing ([`junction::report`]) |
//! | [`car`] | one car's body: kinematics ([`car::vehicle`]), motion in a slot ([`car::motion`]), footprint ([`car::footprint`]), slot clock and its faults ([`car::clock`]), the human driver ([`car::human`]) |
//! | [`senses`] | what a car senses: [`senses::sensors`], two fused channels ([`senses::sensor_fusion`]), faulty sensors around the true reading ([`senses::sensor_faults`]) |
//! | [`air`] | the radio channel ([`air::radio`]) and the adversary around it ([`air::adversary`]) |
//! | [`security`] | certificates ([`security::pki`]), revocation ([`security::revocation`]), a run's keys ([`security::keys`]) |
//! | [`scenario`] | what a run is: scenario files ([`scenario::Scenario`]), generated rounds and traffic ([`scenario::traffic`]), demand ([`scenario::demand`]), random queues ([`scenario::queues`]), faults drawn into a scenario ([`scenario::fault_injection`]), seeded kinds ([`scenario::seeded`]), where a run's scenario comes from ([`scenario::source`]) |
//! | [`judge`] | the monitor ([`judge::monitor`]), pair checks ([`judge::pair_checks`]), a slot as the judge reads it ([`judge::slot_view`]), the agreement oracle ([`judge::agreement_monitor`]) |
//! | [`world`] | the world that runs a scenario slot by slot ([`world::World`]), its trace ([`world::trace`]), who drives a car ([`world::driver`]), the physics-free lockstep driver ([`world::lockstep`]) |
//! | [`ecu`] | the ECU in the loop: the link ([`ecu::link`]), QEMU as the ECU ([`ecu::qemu`]), `run --hil` ([`ecu::hil`]) |
//! | [`sumo`] | SUMO as a peer ([`sumo`]), the co-simulation ([`sumo::cosim`]), the efficiency benchmark ([`sumo::efficiency`]) |
//! | [`check`] | `ftic-sim check`: the exhaustive loss check ([`check`]), the grid toolkit ([`check::grid`]) and its grids |
//! | [`report`] | sweeps ([`report::sweep`]), Sec. V ([`report::analysis`], [`report::montecarlo`], [`report::paper`]), diagrams ([`report::diagram`], [`report::time_space`]), progress ([`report::progress`]), conformance vectors compared but for their frame bytes ([`report::vector_diff`]) |

pub mod error;
pub mod junction;

pub mod car;
pub mod senses;

pub mod air;
pub mod security;

pub mod scenario;

pub mod judge;

pub mod world;

pub mod ecu;
pub mod sumo;

pub mod check;
pub mod report;

pub use error::{ScenarioError, SimError};
pub use judge::monitor::{CarReport, RunReport};
pub use scenario::Scenario;
pub use world::{run, World};
