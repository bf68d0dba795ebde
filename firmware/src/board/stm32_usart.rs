//! The ECU link's UART on netduinoplus2 (feature `hil`): USART1 of the STM32F405 at
//! `0x4001_1000` (QEMU's first `-serial`; RM0090 §30.6: SR, DR, BRR, CR1). QEMU's model drops
//! what arrives while the USART is disabled, so the vehicle side repeats its set-up until the
//! ECU answers.

use super::polled_uart::{reg_write, Irq, Uart};

const USART1: usize = 0x4001_1000;
/// SR: receive data register not empty, transmit data register empty.
const RXNE: u32 = 1 << 5;
const TXE: u32 = 1 << 7;
/// CR1: USART enable, receive interrupt enable (RXNEIE), transmitter and receiver enable.
const UE_RXNEIE_TE_RE: u32 = (1 << 13) | (1 << 5) | (1 << 3) | (1 << 2);
/// USART1's interrupt line (RM0090 table 61); RXNE is cleared by reading DR.
const USART1_IRQ: u16 = 37;

impl Uart {
    /// Enables USART1 (8N1; the divider for 115 200 bit/s at an 84 MHz APB2 clock — QEMU does
    /// not model the line rate; a real ECU link wants ≥ 1 Mbit/s, docs/FIRMWARE.md).
    pub fn take() -> Uart {
        reg_write(USART1 + 0x08, 0x2D9); // BRR
        reg_write(USART1 + 0x0C, UE_RXNEIE_TE_RE); // CR1
        Uart {
            data: USART1 + 0x04,
            status: USART1,
            tx_bit: TXE,
            tx_ready_when_set: true,
            rx_bit: RXNE,
            rx_irq: Irq(USART1_IRQ),
            rx_irq_clear: None,
        }
    }
}
