//! The ECU in the loop (feature `hil`): the image runs one car's controller of a live
//! simulation. The vehicle side (`ftic-sim run --hil UID`, or a gateway on a bench) sends each
//! slot's inputs over the board's UART and waits for the outputs, one `ftic_core::ecu::link`
//! message each way (COBS-framed postcard with a CRC-32C); `ftic_core::ecu::Ecu` does the rest,
//! the same code the host runs in-process. A chunk that fails the link's checks is counted and
//! dropped — the car loses that slot — never a panic. `Stop` is answered by the summary (slots,
//! link errors, step cost, stack high-water), logged over defmt too, and ends the run.

use crate::io::SerialPort;
use crate::{board, stack, time_driver, PEERS};
use ftic_core::ecu::link::{FromEcu, MAX_FROM_ECU_WIRE};
use ftic_core::ecu::Ecu;

/// Serves the link until `Stop`, then exits with 0.
pub fn run() -> ! {
    let mut uart = board::Uart::take();
    let mut ecu: Ecu<PEERS> = Ecu::new(board::CORE_HZ);
    defmt::info!(
        "ftic-firmware on {}: ECU in the loop on the UART, Ecu<{}> {} bytes",
        board::NAME,
        PEERS,
        core::mem::size_of::<Ecu<PEERS>>()
    );
    let mut cycles = time_driver::counts;
    let mut chunk = [0u8; 32];
    let mut wire = [0u8; MAX_FROM_ECU_WIRE];
    loop {
        let n = uart.read(&mut chunk);
        if n == 0 {
            uart.wait_for_input();
            continue;
        }
        for &b in chunk.get(..n).unwrap_or(&[]) {
            let Some(mut reply) = ecu.push(b, &mut cycles) else {
                continue;
            };
            let stop = if let FromEcu::Summary(s) = &mut reply {
                s.stack_bytes = stack::high_water(board::RAM_START).0 as u32;
                Some(*s)
            } else {
                None
            };
            match ecu.encode(&reply, &mut wire, &mut cycles) {
                Ok(k) => uart.write(wire.get(..k).unwrap_or(&[])),
                Err(e) => defmt::error!("reply not encoded: {}", e),
            }
            if let Some(s) = stop {
                defmt::info!(
                    "summary: slots {}, link errors {}, step max {} mean {} counts, message max {} mean {} counts, stack high-water {} bytes",
                    s.slots,
                    s.link_errors,
                    s.max_step_cycles,
                    s.total_step_cycles / u64::from(s.slots.max(1)),
                    s.max_message_cycles,
                    s.total_message_cycles / u64::from(s.slots.max(1)),
                    s.stack_bytes
                );
                semihosting::process::exit(0)
            }
        }
    }
}
