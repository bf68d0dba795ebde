//! A UART served by polling its status register (feature `hil`): the part the CMSDK APB UART
//! and the STM32 USART share. Each board's file names the registers and bits and enables it.

/// A polled UART at fixed MMIO addresses.
pub struct Uart {
    /// Data register (write: transmit, read: the received byte).
    pub(super) data: usize,
    /// Status register.
    pub(super) status: usize,
    /// Status bit that says whether the transmitter can take a byte…
    pub(super) tx_bit: u32,
    /// …when it is set (`true`) or when it is clear (`false`).
    pub(super) tx_ready_when_set: bool,
    /// Status bit set while a received byte waits.
    pub(super) rx_bit: u32,
}

pub(super) fn reg_read(addr: usize) -> u32 {
    // SAFETY: every address passed here is a register of the board's UART, valid MMIO.
    unsafe { core::ptr::read_volatile(addr as *const u32) }
}

pub(super) fn reg_write(addr: usize, v: u32) {
    // SAFETY: as in `reg_read`.
    unsafe { core::ptr::write_volatile(addr as *mut u32, v) }
}

impl crate::io::SerialPort for Uart {
    fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            while (reg_read(self.status) & self.tx_bit != 0) != self.tx_ready_when_set {}
            reg_write(self.data, u32::from(b));
        }
    }

    fn read(&mut self, buf: &mut [u8]) -> usize {
        let mut n = 0;
        for slot in buf.iter_mut() {
            if reg_read(self.status) & self.rx_bit == 0 {
                break;
            }
            *slot = reg_read(self.data) as u8;
            n += 1;
        }
        n
    }
}
