//! The car of a world that an ECU drives ([`crate::world::World::attach_ecu`]), and the port the
//! world reaches the ECU through ([`EcuPort`]): the world knows only this trait; the link over a
//! byte transport and the firmware under QEMU ([`crate::ecu`]) implement it.

use crate::error::HilError;
use crate::senses::sensors::Reading;
use ftic_core::alg::mainctrl::Agreement;
use ftic_core::controller::SlotOutput;
use ftic_core::ecu::link::{CarSetup, EcuSummary, SlotInputs, SlotReport};
use std::any::Any;

/// How the world reaches the ECU that drives one of its cars: set the car up, run a slot,
/// end the run (`ftic_core::ecu::link`'s messages).
pub trait EcuPort: Any {
    /// Sets the car up on the ECU; fails if the ECU refuses it or does not answer.
    fn start(&mut self, setup: CarSetup) -> Result<(), HilError>;
    /// Runs slot `inputs.slot` on the ECU; `None` if the slot is lost (no timely answer).
    fn step(&mut self, inputs: SlotInputs) -> Result<Option<SlotReport>, HilError>;
    /// Ends the run: the ECU's own summary.
    fn stop(&mut self) -> Result<EcuSummary, HilError>;
}

/// The link to the ECU that drives a car of the world (`World::attach_ecu`; the car is the one
/// whose driver is [`crate::world::driver::Driver::Ecu`]).
pub struct EcuCar {
    /// The link to its ECU.
    pub link: Box<dyn EcuPort>,
    /// The first link failure (the run goes on with the car's slots lost).
    pub error: Option<HilError>,
    /// Detections or frames left out because a message holds at most
    /// [`ftic_core::ecu::link::MAX_OTHERS`] and [`ftic_core::ecu::link::MAX_RX`] (0 keeps the run
    /// identical to the host-only run).
    pub inputs_cut: u32,
}

impl EcuCar {
    /// Runs one slot of the car on the ECU: its output and, in the slot of a MAINCTRL, the
    /// agreement; `None` if the slot is lost.
    pub fn step(
        &mut self,
        slot: u32,
        reading: &Reading,
        rx: &[impl AsRef<[u8]>],
    ) -> Option<(SlotOutput, Option<Agreement>)> {
        if self.error.is_some() {
            return None;
        }
        let mut inputs = SlotInputs {
            slot,
            own: reading.own,
            front: reading.front,
            others: heapless::Vec::new(),
            rx: heapless::Vec::new(),
        };
        for d in &reading.others {
            self.inputs_cut += u32::from(inputs.others.push(*d).is_err());
        }
        for f in rx {
            let fits = heapless::Vec::from_slice(f.as_ref())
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

/// What a run with an ECU in the loop leaves besides the run's report ([`crate::world::World::run_with_ecu`]).
#[derive(Debug)]
pub struct EcuRun<L> {
    /// The link, with its statistics.
    pub link: L,
    /// Detections or frames left out to fit a message ([`EcuCar::inputs_cut`]).
    pub inputs_cut: u32,
    /// The ECU's own summary.
    pub summary: EcuSummary,
}
