//! The workspace-level tests, one binary (one link of the simulator instead of one per file):
//! each module is one concern, its own doc says what it covers. Run one with
//! `cargo test -p ftic-tests --test suite MODULE::` (e.g. `time_diagrams::`).

mod adversary;
mod clock_faults;
mod conformance;
mod digest;
mod ecu_in_loop;
mod efficiency_rules;
mod exhaustive;
mod insiders;
mod junction_runs;
mod junctions;
mod mixed_traffic;
mod path_following;
mod pipelining;
mod properties;
mod regressions;
mod robustness;
mod sensor_faults;
mod sight;
mod signed_frames;
mod time_diagrams;
