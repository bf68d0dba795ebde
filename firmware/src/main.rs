//! ftic on an ECU-class MCU. Two images of one application:
//! - the conformance run (default, `conformance.rs`): one embassy task runs the slot loop —
//!   a timer at each slot's start → read the sensors → `Controller::step` → hand the frame to the radio if
//!   the slot has not ended — with sensors and radio fed from golden vectors exported by the host
//!   simulator; every slot's outputs are compared bit for bit, and the exit code says whether all
//!   matched;
//! - the ECU in the loop (feature `hil`, `hil.rs`): the controller of one car of a live
//!   simulation, driven over the board's UART by `ftic_core::ecu::link` messages.
//!
//! defmt logs go out over semihosting.
#![no_std]
#![no_main]

mod board;
#[cfg(not(feature = "hil"))]
mod conformance;
#[cfg(feature = "signed")]
mod crypto;
#[cfg(feature = "cost")]
mod five;
#[cfg(feature = "hil")]
mod hil;
#[allow(dead_code)]
// ModemRadio is for boards with a UART modem; the QEMU images do not use it
mod io;
#[cfg(not(feature = "hil"))]
mod replay;
mod stack;
#[cfg(feature = "cost")]
mod synthetic;
mod time_driver;

use defmt_semihosting as _;
use embassy_executor::Spawner;

/// Competitor capacity of the controller on the ECU.
pub const PEERS: usize = 4;

#[embassy_executor::main]
async fn main(_spawner: Spawner) {
    stack::paint(board::RAM_START);
    let Some(cp) = cortex_m::Peripherals::take() else {
        semihosting::process::exit(3)
    };
    time_driver::init(cp.SYST, board::CORE_HZ);
    #[cfg(feature = "hil")]
    hil::run();
    #[cfg(not(feature = "hil"))]
    conformance::run().await
}

/// A panic (none is expected: the core has none on any input) logs where it happened and exits
/// with 101. Only the location, not the message: formatting the message would link
/// `core::fmt` (about 1.6 KB of flash, which the unsigned image does not have to spare).
#[panic_handler]
fn panic(info: &core::panic::PanicInfo) -> ! {
    if let Some(l) = info.location() {
        defmt::error!("panic at {}:{}", l.file(), l.line());
    }
    semihosting::process::exit(101)
}

/// External interrupts: only the ECU link's receive interrupt is enabled, to wake the core
/// from its wait for input (`board::on_interrupt` masks the line again).
#[cfg(feature = "hil")]
#[cortex_m_rt::exception]
unsafe fn DefaultHandler(irqn: i16) {
    board::on_interrupt(irqn)
}

#[cortex_m_rt::exception]
unsafe fn HardFault(_frame: &cortex_m_rt::ExceptionFrame) -> ! {
    semihosting::process::exit(102)
}
