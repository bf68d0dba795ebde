//! Board support: the core clock, memory and (for the ECU in the loop) UART of each board. Everything board-specific is here;
//! the slot loop, the radio/sensor traits and the replay are the same for every board.

#[cfg(all(feature = "board-mps2-an386", feature = "board-netduinoplus2"))]
compile_error!("choose one board feature");

#[cfg(feature = "board-mps2-an386")]
mod mps2_an386;
#[cfg(feature = "board-mps2-an386")]
pub use mps2_an386::*;
#[cfg(all(feature = "hil", feature = "board-mps2-an386"))]
mod cmsdk_uart;
#[cfg(feature = "hil")]
mod polled_uart;
#[cfg(feature = "hil")]
pub use polled_uart::{on_interrupt, Uart};

#[cfg(all(feature = "board-netduinoplus2", not(feature = "board-mps2-an386")))]
mod netduinoplus2;
#[cfg(all(feature = "board-netduinoplus2", not(feature = "board-mps2-an386")))]
pub use netduinoplus2::*;
#[cfg(all(feature = "hil", feature = "board-netduinoplus2"))]
mod stm32_usart;
