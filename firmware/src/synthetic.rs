//! Synthetic per-step costs for 2 and 8 competitor capacity, on the fixtures of
//! `ftic_core::fixture` that the host's criterion benchmarks measure too: an SD step, the step
//! in which all `MSGENTER`s arrive (ENTER), the step in which all `MSGACK`s arrive (ACK →
//! MAINCTRL), and a step of the EXIT wait.

use crate::time_driver;
use ftic_core::fixture::{self, Stage};

/// Time counts of the measured step of `stage` at capacity `N` (0 if the fixture cannot be built).
fn measure<const N: usize>(stage: Stage) -> u64 {
    let Some(p) = fixture::prepare::<N>(stage) else {
        return 0;
    };
    let mut c = p.controller.clone();
    let t0 = time_driver::counts();
    let _ = p.step(&mut c);
    time_driver::counts() - t0
}

/// Logs the costs in instructions (valid under `-icount shift=0`).
pub fn report(ns_per_count: u64) {
    for stage in [Stage::Sd, Stage::Enter, Stage::Ack, Stage::Exit] {
        defmt::info!(
            "step {} cost: 2 peers {} instructions, 8 peers {} instructions (±{} at -icount shift=0)",
            stage.name(),
            measure::<2>(stage) * ns_per_count,
            measure::<8>(stage) * ns_per_count,
            ns_per_count
        );
    }
}
