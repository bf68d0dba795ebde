//! `ftic-sim run --hil UID`: a scenario with one car on an ECU ([`crate::ecu::link`]) — the
//! firmware under QEMU ([`crate::ecu::qemu`]) or its code in process — and what the ECU in the
//! loop measured (`docs/FIRMWARE.md`).

use crate::ecu::link::{EcuLink, EcuTransport, HilStats, LinkFaults, LoopbackEcu, Pacing};
use crate::error::SimError;
use crate::judge::monitor::RunReport;
use crate::scenario::Scenario;
use crate::world::trace::TraceRecord;
use crate::world::{World, SIM_PEERS};
use ftic_core::ecu::link::EcuSummary;
use std::time::Duration;

/// Where the ECU of `ftic-sim run --hil` runs.
#[derive(Clone, Debug, PartialEq)]
pub enum EcuHost {
    /// The firmware image under QEMU.
    Qemu {
        /// The `hil` image ([`crate::ecu::qemu::default_image`] unless given).
        image: std::path::PathBuf,
        /// QEMU's machine: `mps2-an386` or `netduinoplus2` (with the matching image).
        machine: String,
        /// `-icount shift=0`: the ECU's cycle counts are instruction counts.
        icount: bool,
    },
    /// [`LoopbackEcu`], in process.
    Loopback,
}

/// What `ftic-sim run --hil` asks for.
#[derive(Clone, Debug)]
pub struct HilOptions {
    /// The UID of the car the ECU drives.
    pub uid: u32,
    /// Where the ECU runs.
    pub host: EcuHost,
    /// Lockstep or real time.
    pub pacing: Pacing,
    /// Line faults, if any.
    pub faults: Option<LinkFaults>,
}

/// What the ECU in the loop measured over a run.
#[derive(Clone, Debug, PartialEq)]
pub struct HilReport {
    /// The car.
    pub uid: u32,
    /// Lockstep or real time.
    pub pacing: Pacing,
    /// The link's view.
    pub stats: HilStats,
    /// The ECU's own summary.
    pub ecu: EcuSummary,
    /// Frequency of the ECU's cycle counter.
    pub counter_hz: u32,
    /// See [`crate::world::ecu_car::EcuCar::inputs_cut`].
    pub inputs_cut: u32,
    /// The ECU's counter counts instructions (QEMU with `-icount shift=0`), not emulated time.
    pub icount: bool,
}

impl HilReport {
    /// Microseconds of `cycles` of the ECU's counter.
    fn us(&self, cycles: f64) -> f64 {
        cycles * 1e6 / f64::from(self.counter_hz.max(1))
    }
}

impl std::fmt::Display for HilReport {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let s = &self.stats;
        let ms = |d: Duration| d.as_secs_f64() * 1e3;
        let mode = match self.pacing {
            Pacing::Lockstep { .. } => "lockstep".to_string(),
            Pacing::RealTime { slot } => format!("real time, {} ms slots", slot.as_millis()),
        };
        writeln!(f, "ECU in the loop: car {} ({mode})", self.uid)?;
        writeln!(
            f,
            "  slots {} sent, {} answered by the ECU, {} lost, {} deadline misses",
            s.slots, self.ecu.slots, s.lost, s.deadline_misses
        )?;
        let mean =
            s.latencies.iter().map(|d| ms(*d)).sum::<f64>() / s.latencies.len().max(1) as f64;
        writeln!(
            f,
            "  reply latency: mean {mean:.3} ms, p99 {:.3} ms, max {:.3} ms",
            ms(s.latency_quantile(0.99)),
            ms(s.latency_quantile(1.0))
        )?;
        let slots = u64::from(s.slots.max(1));
        writeln!(
            f,
            "  link: {} B/slot to the ECU (largest message {} B), {} B/slot back (largest {} B)",
            s.bytes_to_ecu / slots,
            s.max_wire.0,
            s.bytes_from_ecu / slots,
            s.max_wire.1
        )?;
        writeln!(
            f,
            "  link errors: {} counted by the ECU, {} by this side, {} messages hit by injected faults",
            self.ecu.link_errors, s.rx_errors, s.faults_injected
        )?;
        let steps = u64::from(self.ecu.slots.max(1));
        let e = &self.ecu;
        let (step, step_max) = (e.total_step_cycles / steps, u64::from(e.max_step_cycles));
        let (msg, msg_max) = (
            e.total_message_cycles / steps,
            u64::from(e.max_message_cycles),
        );
        if self.icount {
            let k = 1_000_000_000 / u64::from(self.counter_hz.max(1));
            writeln!(
                f,
                "  ECU per slot (instructions, -icount shift=0): step mean {} max {}; whole message (CRC, decode, step, encode) mean {} max {}",
                step * k, step_max * k, msg * k, msg_max * k
            )?;
        } else {
            writeln!(
                f,
                "  ECU per slot (emulated time, not the MCU's speed: --hil-icount counts instructions): step mean {:.1} us max {:.1} us; whole message mean {:.1} us max {:.1} us",
                self.us(step as f64), self.us(step_max as f64), self.us(msg as f64), self.us(msg_max as f64)
            )?;
        }
        writeln!(f, "  ECU stack high-water {} B", e.stack_bytes)?;
        if self.inputs_cut > 0 {
            writeln!(
                f,
                "  {} detections or frames did not fit a message and were left out",
                self.inputs_cut
            )?;
        }
        Ok(())
    }
}

/// Runs `scenario` with car `opts.uid` on an ECU: the run's report and trace (as without the
/// ECU), and what the ECU in the loop measured.
pub fn run(
    scenario: &Scenario,
    opts: HilOptions,
    trace: bool,
) -> Result<(RunReport, Vec<TraceRecord>, HilReport), SimError> {
    let port: Box<dyn EcuTransport> = match &opts.host {
        EcuHost::Qemu {
            image,
            machine,
            icount,
        } => Box::new(crate::ecu::qemu::QemuEcu::launch(image, machine, *icount)?),
        EcuHost::Loopback => Box::new(LoopbackEcu::<SIM_PEERS>::default()),
    };
    let mut world = World::new(scenario, trace)?;
    world.attach_ecu(opts.uid, EcuLink::new(port, opts.pacing, opts.faults))?;
    let (report, records, run) = world.run_with_ecu::<EcuLink>()?;
    let hil = HilReport {
        uid: opts.uid,
        pacing: opts.pacing,
        counter_hz: run.link.counter_hz,
        stats: run.link.stats,
        ecu: run.summary,
        inputs_cut: run.inputs_cut,
        icount: matches!(opts.host, EcuHost::Qemu { icount: true, .. }),
    };
    Ok((report, records, hil))
}
