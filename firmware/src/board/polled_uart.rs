//! A UART served by polling its status register (feature `hil`): the part the CMSDK APB UART
//! and the STM32 USART share. Each board's file names the registers and bits and enables it.
//!
//! Between messages the core sleeps (`WFI`) until the UART's receive interrupt or the next
//! SysTick (1 ms) instead of spinning on the status register: an ECU idles, and under QEMU the
//! emulator's thread is left free for the host's other work (docs/FIRMWARE.md, real time).

use cortex_m::interrupt::InterruptNumber;
use cortex_m::peripheral::NVIC;

/// An external interrupt line of the NVIC, by number.
#[derive(Clone, Copy)]
pub struct Irq(pub u16);

// SAFETY: the numbers used are the boards' UART receive interrupts, valid lines of their NVIC.
unsafe impl InterruptNumber for Irq {
    fn number(self) -> u16 {
        self.0
    }
}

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
    /// The receive interrupt's NVIC line.
    pub(super) rx_irq: Irq,
    /// Register and bit that clear a latched receive interrupt (CMSDK's INTCLEAR), if any.
    pub(super) rx_irq_clear: Option<(usize, u32)>,
}

impl Uart {
    /// Sleeps until a received byte waits (its interrupt) or the next SysTick. The receive
    /// interrupt's handler ([`on_interrupt`]) only masks the line again, so the wait costs one
    /// wake-up per byte at most; a byte that arrives between the check and `WFI` pends the
    /// line, and `WFI` returns at once (a pending interrupt wakes it even with PRIMASK set).
    pub fn wait_for_input(&mut self) {
        cortex_m::interrupt::free(|_| {
            if let Some((addr, bit)) = self.rx_irq_clear {
                reg_write(addr, bit);
            }
            NVIC::unpend(self.rx_irq);
            if reg_read(self.status) & self.rx_bit == 0 {
                // SAFETY: the handler of this line only masks it (`on_interrupt`); no shared
                // state is touched, so unmasking cannot break a critical section.
                unsafe { NVIC::unmask(self.rx_irq) };
                cortex_m::asm::wfi();
            }
        });
    }
}

/// What an external interrupt does: masks its line. Only the UART's receive interrupt is
/// enabled, and only to end a [`Uart::wait_for_input`]; the loop reads the bytes.
pub fn on_interrupt(irqn: i16) {
    if let Ok(n) = u16::try_from(irqn) {
        NVIC::mask(Irq(n));
    }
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
