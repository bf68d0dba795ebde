//! The CMSDK APB UART of the ECU link (feature `hil`).

/// The ECU link's UART: the CMSDK APB UART0 at `0x4000_4000` (QEMU's first `-serial`), polled.
/// It has a one-byte buffer each way and no FIFO; QEMU holds back input while the receive buffer
/// is full, so a polling loop loses nothing.
pub struct Uart(());

/// UART0's registers (ARM DDI0479C, APB UART): data, state, control, baud divider.
const UART0: usize = 0x4000_4000;
const DATA: usize = UART0;
const STATE: usize = UART0 + 0x04;
const CTRL: usize = UART0 + 0x08;
const BAUDDIV: usize = UART0 + 0x10;
/// STATE: transmit buffer full, receive buffer full.
const TX_FULL: u32 = 1 << 0;
const RX_FULL: u32 = 1 << 1;

fn reg_read(addr: usize) -> u32 {
    // SAFETY: `addr` is one of UART0's registers, a valid MMIO address on this board.
    unsafe { core::ptr::read_volatile(addr as *const u32) }
}

fn reg_write(addr: usize, v: u32) {
    // SAFETY: as in `reg_read`.
    unsafe { core::ptr::write_volatile(addr as *mut u32, v) }
}

impl Uart {
    /// Enables UART0's transmitter and receiver (divider 16, the smallest allowed: 1.56 Mbit/s
    /// at the 25 MHz APB clock; QEMU does not model the line rate).
    pub fn take() -> Uart {
        reg_write(BAUDDIV, 16);
        reg_write(CTRL, 0b11);
        Uart(())
    }
}

impl crate::io::SerialPort for Uart {
    fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            while reg_read(STATE) & TX_FULL != 0 {}
            reg_write(DATA, u32::from(b));
        }
    }

    fn read(&mut self, buf: &mut [u8]) -> usize {
        let mut n = 0;
        for slot in buf.iter_mut() {
            if reg_read(STATE) & RX_FULL == 0 {
                break;
            }
            *slot = reg_read(DATA) as u8;
            n += 1;
        }
        n
    }
}
