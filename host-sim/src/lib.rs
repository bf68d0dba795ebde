//! # ftic-host-sim
//!
//! A deterministic host simulator for the ftic protocol core: a virtual slot clock, true vehicle
//! kinematics, noisy sensors, radio channel models, a safety/liveness monitor, scenario files
//! and the `ftic-sim` CLI. Every random draw comes from the scenario's seed, so the same seed
//! gives the same trace, byte for byte.

pub mod adversary;
pub mod agreement_monitor;
pub mod analysis;
pub mod channel_check;
pub mod check;
pub mod clock;
pub mod clock_check;
pub mod cosim;
pub mod demand;
pub mod diagram;
pub mod ecu_in_loop;
pub mod efficiency;
pub mod error;
pub mod fault_injection;
pub mod follow_check;
pub mod footprint;
pub mod grid;
pub mod hil;
pub mod holding_check;
pub mod human;
pub mod keys;
pub mod lockstep;
pub mod mixed_check;
pub mod monitor;
pub mod montecarlo;
pub mod motion;
pub mod pair_checks;
pub mod paper;
pub mod pipeline_check;
pub mod pki;
pub mod progress;
pub mod qemu_ecu;
pub mod queues;
pub mod radio;
pub mod revocation;
pub mod route_check;
pub mod scenario;
pub mod sensor_check;
pub mod sensor_faults;
pub mod sensor_fusion;
pub mod sensors;
pub mod sight_check;
pub mod slot_view;
pub mod source;
pub mod sumo;
pub mod sweep;
pub mod time_space;
pub mod trace;
pub mod traffic;
pub mod vehicle;
pub mod world;

pub use error::{ScenarioError, SimError};
pub use monitor::{CarReport, RunReport};
pub use scenario::Scenario;
pub use world::{run, World};
