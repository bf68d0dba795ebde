//! Netduino Plus 2 (STM32F405RG, Cortex-M4F) as emulated by QEMU `-machine netduinoplus2`.

/// Board name for logs.
pub const NAME: &str = "netduinoplus2 (STM32F405)";
/// SysTick input clock.
pub const CORE_HZ: u32 = 168_000_000;
/// First RAM address (the stack's lowest address with flip-link).
pub const RAM_START: usize = 0x2000_0000;
