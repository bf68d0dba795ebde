//! The ECU in the loop, vehicle side: one car of the simulation is driven by an ECU behind a
//! byte link ([`ftic_core::ecu::link`]) instead of an in-process controller. Each slot the world
//! sends that car's inputs and waits for its outputs (lockstep), or paces the slots at the
//! protocol's `T` of wall clock and counts every late answer as a lost slot (real time).
//!
//! The ECU is either the firmware image under QEMU ([`crate::ecu::qemu::QemuEcu`], its UART on a
//! loopback socket) or [`LoopbackEcu`]: `ftic_core::ecu::Ecu`, the firmware's very code, in
//! process — for tests of the link and of the world without an emulator. A message the ECU does
//! not answer in time (lost or corrupted on the line: [`LinkFaults`] injects both, seeded) is a
//! lost slot for the car: its actuator holds the last command as on a late tick
//! ([`ftic_core::controller::clock::late_accel`]).

use crate::error::HilError;
use crate::world::ecu_car::EcuPort;
use ftic_core::ecu::link::{
    encode, CarSetup, EcuSummary, FromEcu, MessageRx, SlotInputs, SlotReport, ToEcu,
    MAX_FROM_ECU_WIRE, MAX_TO_ECU_WIRE,
};
use ftic_core::ecu::Ecu;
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
            rng: ChaCha8Rng::seed_from_u64(seed ^ 0x0EC0_114E),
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
}

/// How long a set-up or stop may take (QEMU boots within it).
const CONTROL_TIMEOUT: Duration = Duration::from_secs(20);
/// How often an unanswered set-up is sent again.
pub const SETUP_RETRY: Duration = Duration::from_millis(500);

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
    /// are dropped), or `None` at `deadline`. Bytes after it stay for the next call. Line
    /// faults hit only `faulty` (slot) answers.
    fn answer(
        &mut self,
        deadline: Instant,
        faulty: bool,
        wanted: impl Fn(&FromEcu) -> bool,
    ) -> Result<Option<FromEcu>, HilError> {
        loop {
            while let Some(end) = self.pending.iter().position(|&b| b == 0) {
                let mut msg: Vec<u8> = self.pending.drain(..=end).collect();
                self.stats.max_wire.1 = self.stats.max_wire.1.max(msg.len());
                if let Some(f) = self.faults.as_mut().filter(|_| faulty) {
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
/// bytes, without an emulator, with room for `N` competitors. Its cycle counter is the host's
/// clock in nanoseconds.
pub struct LoopbackEcu<const N: usize> {
    ecu: Ecu<N>,
    outbox: Vec<u8>,
    epoch: Instant,
}

impl<const N: usize> Default for LoopbackEcu<N> {
    fn default() -> Self {
        LoopbackEcu {
            ecu: Ecu::new(1_000_000_000),
            outbox: Vec::new(),
            epoch: Instant::now(),
        }
    }
}

impl<const N: usize> EcuTransport for LoopbackEcu<N> {
    fn send(&mut self, bytes: &[u8]) -> Result<(), HilError> {
        let epoch = self.epoch;
        let mut cycles = || epoch.elapsed().as_nanos() as u64;
        for &b in bytes {
            if let Some(reply) = self.ecu.push(b, &mut cycles) {
                let mut buf = [0u8; MAX_FROM_ECU_WIRE];
                let n = self
                    .ecu
                    .encode(&reply, &mut buf, &mut cycles)
                    .map_err(|e| HilError::Protocol(e.to_string()))?;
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

impl EcuPort for EcuLink {
    /// Sets the car up; fails if the ECU refuses it or does not answer. The set-up is sent
    /// again every [`SETUP_RETRY`] until the ECU answers: a UART that is not enabled yet (the
    /// ECU still booting) drops what it receives.
    fn start(&mut self, setup: CarSetup) -> Result<(), HilError> {
        let give_up = Instant::now() + CONTROL_TIMEOUT;
        while Instant::now() < give_up {
            self.send(&ToEcu::Start(setup), false)?;
            match self.answer(Instant::now() + SETUP_RETRY, false, |_| true)? {
                Some(FromEcu::Ready { uid, counter_hz }) if uid == setup.uid => {
                    self.counter_hz = counter_hz;
                    return Ok(());
                }
                Some(FromEcu::Refused(r)) => return Err(HilError::Refused(r)),
                Some(other) => return Err(HilError::Protocol(format!("{other:?} to a set-up"))),
                None => {}
            }
        }
        Err(HilError::NoAnswer("set-up"))
    }

    /// Runs slot `inputs.slot` on the ECU; `None` if the slot is lost (no timely answer).
    fn step(&mut self, inputs: SlotInputs) -> Result<Option<SlotReport>, HilError> {
        let slot = inputs.slot;
        let deadline = self.slot_deadline();
        let sent = Instant::now();
        self.stats.slots += 1;
        self.send(&ToEcu::Slot(inputs), true)?;
        let answer = self.answer(
            deadline,
            true,
            |m| matches!(m, FromEcu::Slot(r) if r.slot == slot),
        )?;
        match answer {
            Some(FromEcu::Slot(report)) => {
                self.stats.latencies.push(sent.elapsed());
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
    fn stop(&mut self) -> Result<EcuSummary, HilError> {
        let deadline = Instant::now() + CONTROL_TIMEOUT;
        self.send(&ToEcu::Stop, false)?;
        self.stats.faults_injected = self.faults.as_ref().map_or(0, |f| f.injected);
        match self.answer(deadline, false, |m| matches!(m, FromEcu::Summary(_)))? {
            Some(FromEcu::Summary(s)) => Ok(s),
            Some(other) => Err(HilError::Protocol(format!("{other:?} to a stop"))),
            None => Err(HilError::NoAnswer("stop")),
        }
    }
}
