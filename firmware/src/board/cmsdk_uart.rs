//! The ECU link's UART on mps2-an386 (feature `hil`): the CMSDK APB UART0 at `0x4000_4000`
//! (QEMU's first `-serial`; ARM DDI0479C). It has a one-byte buffer each way and no FIFO; QEMU
//! holds back input while the receive buffer is full, so polling loses nothing.

use super::polled_uart::{reg_write, Irq, Uart};

const UART0: usize = 0x4000_4000;
/// STATE: transmit buffer full, receive buffer full.
const TX_FULL: u32 = 1 << 0;
const RX_FULL: u32 = 1 << 1;
/// CTRL: transmitter, receiver and receive interrupt enable.
const TX_RX_RXINT: u32 = 0b1011;
/// INTCLEAR (write 1 to clear): the receive interrupt.
const RX_INT: u32 = 1 << 1;
/// UART0's receive interrupt on AN385/AN386 (its transmit interrupt is line 1).
const UART0_RX_IRQ: u16 = 0;

impl Uart {
    /// Enables UART0's transmitter, receiver and receive interrupt (divider 16, the smallest
    /// allowed: 1.56 Mbit/s at the 25 MHz APB clock; QEMU does not model the line rate).
    pub fn take() -> Uart {
        reg_write(UART0 + 0x10, 16); // BAUDDIV
        reg_write(UART0 + 0x08, TX_RX_RXINT); // CTRL
        Uart {
            data: UART0,
            status: UART0 + 0x04,
            tx_bit: TX_FULL,
            tx_ready_when_set: false,
            rx_bit: RX_FULL,
            rx_irq: Irq(UART0_RX_IRQ),
            rx_irq_clear: Some((UART0 + 0x0C, RX_INT)),
        }
    }
}
