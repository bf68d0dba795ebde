//! The ECU in the loop, vehicle side: one car of the simulation is driven by an ECU behind a
//! byte link ([`ftic_core::ecu_link`]) instead of an in-process controller. Each slot the world
//! sends that car's inputs and waits for its outputs (lockstep), or paces the slots at the
//! protocol's `T` of wall clock and counts every late answer as a lost slot (real time).
//!
//! The ECU is either the firmware image under QEMU ([`crate::qemu_ecu::QemuEcu`], its UART on a
//! loopback socket) or [`LoopbackEcu`]: `ftic_core::ecu::Ecu`, the firmware's very code, in
//! process — for tests of the link and of the world without an emulator. A message the ECU does
//! not answer in time (lost or corrupted on the line: [`LinkFaults`] injects both, seeded) is a
//! lost slot for the car: its actuator holds the last command as on a late tick
//! ([`ftic_core::controller::clock::late_accel`]).

use crate::error::HilError;
use ftic_core::controller::SlotOutput;
use ftic_core::ecu::Ecu;
use ftic_core::ecu_link::{
    encode, CarSetup, EcuSummary, FromEcu, MessageRx, SlotInputs, SlotReport, ToEcu,
    MAX_FROM_ECU_WIRE, MAX_TO_ECU_WIRE,
};
use ftic_core::mainctrl::Agreement;
use ftic_core::{DetectedCar, FrontObstacle, OwnMeasurement};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use std::time::{Duration, Instant};

/// A byte link to an ECU.
pub trait EcuTransport {
    /// Sends `bytes` to the ECU.
    fn send(&mut self, bytes: &[u8]) -> Result<(), HilError>;
    /// Reads what the ECU sent into `buf`, waiting at most until `deadline`; 0 on timeout.
    fn recv(&mut self, buf: &mut [u8], deadline: Instant) -> Result<usize, HilError>;
}

/// Seeded faults of the serial line: each slot's message to the ECU and each answer is hit with
/// probability `rate`, by one flipped byte, one lost byte, or a lost terminator (the message runs
/// into the next one).
#[derive(Clone, Debug)]
pub struct LinkFaults {
    rate: f64,
    rng: ChaCha8Rng,
    /// Messages hit so far.
    pub injected: u32,
}

impl LinkFaults {
    /// Faults with probability `rate` per message, drawn from `seed`.
    pub fn new(rate: f64, seed: u64) -> LinkFaults {
        LinkFaults {
            rate,
            rng: ChaCha8Rng::seed_from_u64(seed ^ 0xEC0_11_4E),
            injected: 0,
        }
    }

    /// Applies a fault to `wire` (one encoded message) with probability `rate`.
    fn apply(&mut self, wire: &mut Vec<u8>) {
        if wire.len() < 2 || !self.rng.random_bool(self.rate.clamp(0.0, 1.0)) {
            return;
        }
        self.injected += 1;
        let i = self.rng.random_range(0..wire.len() - 1);
        match self.rng.random_range(0..3) {
            0 => wire[i] ^= 1 << self.rng.random_range(0..8),
            1 => {
                wire.remove(i);
            }
            _ => {
                wire.pop();
            }
        }
    }
}

/// How the vehicle side paces the slots.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Pacing {
    /// Wait for every answer (up to the timeout): the run is the host-only run, byte for byte.
    Lockstep {
        /// How long to wait for an answer before the slot counts as lost.
        timeout: Duration,
    },
    /// One slot per `slot` of wall clock; an answer after the slot's end is a deadline miss and
    /// the slot is lost.
    RealTime {
        /// The slot length, `T`.
        slot: Duration,
    },
}

/// What the link saw over a run.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct HilStats {
    /// Slot messages sent.
    pub slots: u32,
    /// Slots without a (timely) answer.
    pub lost: u32,
    /// Answers after their slot's end (real time).
    pub deadline_misses: u32,
    /// Answers that did not decode on the vehicle side.
    pub rx_errors: u32,
    /// Reply latencies (send of the inputs to the decoded answer), one per answered slot.
    pub latencies: Vec<Duration>,
    /// Bytes sent to the ECU and received from it.
    pub bytes_to_ecu: u64,
    /// Bytes received from the ECU.
    pub bytes_from_ecu: u64,
    /// Largest message each way, bytes on the wire.
    pub max_wire: (usize, usize),
    /// Messages hit by [`LinkFaults`].
    pub faults_injected: u32,
}

impl HilStats {
    /// The `q`-quantile of the reply latencies (nearest rank), zero without any.
    pub fn latency_quantile(&self, q: f64) -> Duration {
        let mut l = self.latencies.clone();
        l.sort();
        let rank = ((q * l.len() as f64).ceil() as usize).clamp(1, l.len().max(1));
        l.get(rank - 1).copied().unwrap_or_default()
    }
}

/// One car's ECU behind a link.
pub struct EcuLink {
    port: Box<dyn EcuTransport>,
    rx: MessageRx<FromEcu, MAX_FROM_ECU_WIRE>,
    pending: Vec<u8>,
    faults: Option<LinkFaults>,
    pacing: Pacing,
    epoch: Option<Instant>,
    /// Frequency of the ECU's cycle counter, from its `Ready`.
    pub counter_hz: u32,
    /// What the link saw.
    pub stats: HilStats,
    /// Cycles of the steps, one per answered slot.
    pub step_cycles: Vec<u32>,
}

/// How long a set-up or stop may take (QEMU boots within it).
const CONTROL_TIMEOUT: Duration = Duration::from_secs(20);

impl EcuLink {
    /// A link over `port`, paced by `pacing`, with optional line faults.
    pub fn new(port: Box<dyn EcuTransport>, pacing: Pacing, faults: Option<LinkFaults>) -> Self {
        EcuLink {
            port,
            rx: MessageRx::new(),
            pending: Vec::new(),
            faults,
            pacing,
            epoch: None,
            counter_hz: 0,
            stats: HilStats::default(),
            step_cycles: Vec::new(),
        }
    }

    /// Sets the car up; fails if the ECU refuses it or does not answer.
    pub fn start(&mut self, setup: CarSetup) -> Result<(), HilError> {
        let deadline = Instant::now() + CONTROL_TIMEOUT;
        self.send(&ToEcu::Start(setup), false)?;
        match self.answer(deadline, |_| true)? {
            Some(FromEcu::Ready { uid, counter_hz }) if uid == setup.uid => {
                self.counter_hz = counter_hz;
                Ok(())
            }
            Some(FromEcu::Refused(r)) => Err(HilError::Refused(r)),
            Some(other) => Err(HilError::Protocol(format!("{other:?} to a set-up"))),
            None => Err(HilError::NoAnswer("set-up")),
        }
    }

    /// Runs slot `inputs.slot` on the ECU; `None` if the slot is lost (no timely answer).
    pub fn step(&mut self, inputs: SlotInputs) -> Result<Option<SlotReport>, HilError> {
        let slot = inputs.slot;
        let deadline = self.slot_deadline();
        let sent = Instant::now();
        self.stats.slots += 1;
        self.send(&ToEcu::Slot(inputs), true)?;
        let answer = self.answer(
            deadline,
            |m| matches!(m, FromEcu::Slot(r) if r.slot == slot),
        )?;
        match answer {
            Some(FromEcu::Slot(report)) => {
                self.stats.latencies.push(sent.elapsed());
                self.step_cycles.push(report.step_cycles);
                Ok(Some(report))
            }
            Some(FromEcu::Refused(r)) => Err(HilError::Refused(r)),
            Some(other) => Err(HilError::Protocol(format!("{other:?} to slot {slot}"))),
            None => {
                self.stats.lost += 1;
                if matches!(self.pacing, Pacing::RealTime { .. }) {
                    self.stats.deadline_misses += 1;
                }
                Ok(None)
            }
        }
    }

    /// Ends the run: the ECU's own summary.
    pub fn stop(&mut self) -> Result<EcuSummary, HilError> {
        let deadline = Instant::now() + CONTROL_TIMEOUT;
        self.send(&ToEcu::Stop, false)?;
        self.stats.faults_injected = self.faults.as_ref().map_or(0, |f| f.injected);
        match self.answer(deadline, |m| matches!(m, FromEcu::Summary(_)))? {
            Some(FromEcu::Summary(s)) => Ok(s),
            Some(other) => Err(HilError::Protocol(format!("{other:?} to a stop"))),
            None => Err(HilError::NoAnswer("stop")),
        }
    }

    /// When the answer to the next slot is due: the end of the slot in real time (the first
    /// slot starts now), the lockstep timeout otherwise.
    fn slot_deadline(&mut self) -> Instant {
        match self.pacing {
            Pacing::Lockstep { timeout } => Instant::now() + timeout,
            Pacing::RealTime { slot } => {
                let epoch = *self.epoch.get_or_insert_with(Instant::now);
                let start = epoch + slot * self.stats.slots;
                if let Some(wait) = start.checked_duration_since(Instant::now()) {
                    std::thread::sleep(wait);
                }
                start + slot
            }
        }
    }

    fn send(&mut self, msg: &ToEcu, faulty: bool) -> Result<(), HilError> {
        let mut buf = [0u8; MAX_TO_ECU_WIRE];
        let n = encode(msg, &mut buf).map_err(|e| HilError::Protocol(e.to_string()))?;
        let mut wire = buf[..n].to_vec();
        self.stats.max_wire.0 = self.stats.max_wire.0.max(n);
        self.stats.bytes_to_ecu += n as u64;
        if let Some(f) = self.faults.as_mut().filter(|_| faulty) {
            f.apply(&mut wire);
        }
        self.port.send(&wire)
    }

    /// Reads until a message that `wanted` accepts (others are stale answers of lost slots and
    /// are dropped), or `None` at `deadline`. Bytes after it stay for the next call.
    fn answer(
        &mut self,
        deadline: Instant,
        wanted: impl Fn(&FromEcu) -> bool,
    ) -> Result<Option<FromEcu>, HilError> {
        loop {
            while let Some(end) = self.pending.iter().position(|&b| b == 0) {
                let mut msg: Vec<u8> = self.pending.drain(..=end).collect();
                self.stats.max_wire.1 = self.stats.max_wire.1.max(msg.len());
                if let Some(f) = self.faults.as_mut() {
                    f.apply(&mut msg);
                }
                for b in msg {
                    match self.rx.push(b) {
                        Some(Ok(m)) if wanted(&m) || matches!(m, FromEcu::Refused(_)) => {
                            return Ok(Some(m));
                        }
                        Some(Err(_)) => self.stats.rx_errors += 1,
                        _ => {}
                    }
                }
            }
            let mut buf = [0u8; 512];
            let n = self.port.recv(&mut buf, deadline)?;
            if n == 0 {
                return Ok(None);
            }
            self.stats.bytes_from_ecu += n as u64;
            self.pending.extend_from_slice(&buf[..n]);
        }
    }
}

/// The firmware's ECU application in process: the same `ftic_core::ecu::Ecu` behind the same
/// bytes, without an emulator. Its cycle counter is the host's clock in nanoseconds.
pub struct LoopbackEcu {
    ecu: Ecu<{ crate::world::SIM_PEERS }>,
    outbox: Vec<u8>,
    epoch: Instant,
}

impl Default for LoopbackEcu {
    fn default() -> Self {
        LoopbackEcu {
            ecu: Ecu::new(1_000_000_000),
            outbox: Vec::new(),
            epoch: Instant::now(),
        }
    }
}

impl EcuTransport for LoopbackEcu {
    fn send(&mut self, bytes: &[u8]) -> Result<(), HilError> {
        let epoch = self.epoch;
        let mut cycles = || epoch.elapsed().as_nanos() as u64;
        for &b in bytes {
            if let Some(reply) = self.ecu.push(b, &mut cycles) {
                let mut buf = [0u8; MAX_FROM_ECU_WIRE];
                let n = encode(&reply, &mut buf).map_err(|e| HilError::Protocol(e.to_string()))?;
                self.outbox.extend_from_slice(&buf[..n]);
            }
        }
        Ok(())
    }

    fn recv(&mut self, buf: &mut [u8], _deadline: Instant) -> Result<usize, HilError> {
        let n = buf.len().min(self.outbox.len());
        buf[..n].copy_from_slice(&self.outbox[..n]);
        self.outbox.drain(..n);
        Ok(n)
    }
}

/// The car of a world that an ECU drives ([`crate::World::attach_ecu`]).
pub struct EcuCar {
    /// Its index in the scenario.
    pub index: usize,
    /// The link to its ECU.
    pub link: EcuLink,
    /// The first link failure (the run goes on with the car's slots lost).
    pub error: Option<HilError>,
    /// Detections or frames left out because a message holds at most
    /// [`ftic_core::ecu_link::MAX_OTHERS`] and [`ftic_core::ecu_link::MAX_RX`] (0 keeps the run
    /// identical to the host-only run).
    pub inputs_cut: u32,
}

impl EcuCar {
    /// Runs one slot of the car on the ECU: its output and, in the slot of a MAINCTRL, the
    /// agreement; `None` if the slot is lost.
    pub fn step(
        &mut self,
        slot: u32,
        (own, front, others): (OwnMeasurement, Option<FrontObstacle>, &[DetectedCar]),
        rx: &[Vec<u8>],
    ) -> Option<(SlotOutput, Option<Agreement>)> {
        if self.error.is_some() {
            return None;
        }
        let mut inputs = SlotInputs {
            slot,
            own,
            front,
            others: heapless::Vec::new(),
            rx: heapless::Vec::new(),
        };
        for d in others {
            self.inputs_cut += u32::from(inputs.others.push(*d).is_err());
        }
        for f in rx {
            let fits = heapless::Vec::from_slice(f)
                .ok()
                .and_then(|f| inputs.rx.push(f).ok());
            self.inputs_cut += u32::from(fits.is_none());
        }
        let report = match self.link.step(inputs) {
            Ok(r) => r?,
            Err(e) => {
                self.error = Some(e);
                return None;
            }
        };
        match report.output() {
            Ok(out) => Some((out, report.agreement)),
            Err(e) => {
                self.error = Some(HilError::Protocol(format!("slot {slot}: frame sent: {e}")));
                None
            }
        }
    }
}

/// Where the ECU of `ftic-sim run --hil` runs.
#[derive(Clone, Debug, PartialEq)]
pub enum EcuHost {
    /// The firmware image under QEMU.
    Qemu {
        /// The `hil` image ([`crate::qemu_ecu::default_image`] unless given).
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
    /// See [`EcuCar::inputs_cut`].
    pub inputs_cut: u32,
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
        writeln!(
            f,
            "  ECU step: mean {:.1} us, max {:.1} us ({} / {} counts at {} Hz); stack high-water {} B",
            self.us((self.ecu.total_step_cycles / steps) as f64),
            self.us(f64::from(self.ecu.max_step_cycles)),
            self.ecu.total_step_cycles / steps,
            self.ecu.max_step_cycles,
            self.counter_hz,
            self.ecu.stack_bytes
        )?;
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
    scenario: &crate::scenario::Scenario,
    opts: HilOptions,
    trace: bool,
) -> Result<
    (
        crate::monitor::RunReport,
        Vec<crate::trace::TraceRecord>,
        HilReport,
    ),
    crate::error::SimError,
> {
    let port: Box<dyn EcuTransport> = match &opts.host {
        EcuHost::Qemu {
            image,
            machine,
            icount,
        } => Box::new(crate::qemu_ecu::QemuEcu::launch(image, machine, *icount)?),
        EcuHost::Loopback => Box::new(LoopbackEcu::default()),
    };
    let mut world = crate::World::new(scenario, trace)?;
    world.attach_ecu(opts.uid, EcuLink::new(port, opts.pacing, opts.faults))?;
    let (report, records, car, ecu) = world.run_with_ecu()?;
    let hil = HilReport {
        uid: opts.uid,
        pacing: opts.pacing,
        counter_hz: car.link.counter_hz,
        stats: car.link.stats,
        ecu,
        inputs_cut: car.inputs_cut,
    };
    Ok((report, records, hil))
}
