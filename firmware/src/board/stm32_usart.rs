//! The STM32 USART of the ECU link (feature `hil`).

/// The ECU link's UART: USART1 of the STM32F405 at `0x4001_1000` (QEMU's first `-serial`),
/// polled (RM0090 §30.6: SR, DR, CR1).
pub struct Uart(());

const USART1: usize = 0x4001_1000;
const SR: usize = USART1;
const DR: usize = USART1 + 0x04;
const BRR: usize = USART1 + 0x08;
const CR1: usize = USART1 + 0x0C;
/// SR: receive data register not empty, transmit data register empty.
const RXNE: u32 = 1 << 5;
const TXE: u32 = 1 << 7;
/// CR1: USART enable, transmitter enable, receiver enable.
const UE_TE_RE: u32 = (1 << 13) | (1 << 3) | (1 << 2);

fn reg_read(addr: usize) -> u32 {
    // SAFETY: `addr` is one of USART1's registers, a valid MMIO address on this board.
    unsafe { core::ptr::read_volatile(addr as *const u32) }
}

fn reg_write(addr: usize, v: u32) {
    // SAFETY: as in `reg_read`.
    unsafe { core::ptr::write_volatile(addr as *mut u32, v) }
}

impl Uart {
    /// Enables USART1 (8N1; the divider for 115 200 bit/s at an 84 MHz APB2 clock — QEMU does
    /// not model the line rate).
    pub fn take() -> Uart {
        reg_write(BRR, 0x2D9);
        reg_write(CR1, UE_TE_RE);
        Uart(())
    }
}

impl crate::io::SerialPort for Uart {
    fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            while reg_read(SR) & TXE == 0 {}
            reg_write(DR, u32::from(b));
        }
    }

    fn read(&mut self, buf: &mut [u8]) -> usize {
        let mut n = 0;
        for slot in buf.iter_mut() {
            if reg_read(SR) & RXNE == 0 {
                break;
            }
            *slot = reg_read(DR) as u8;
            n += 1;
        }
        n
    }
}
