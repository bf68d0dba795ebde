//! Arm MPS2+ AN386 (Cortex-M4F) as emulated by QEMU `-machine mps2-an386`.

/// Board name for logs.
pub const NAME: &str = "mps2-an386 (Cortex-M4F)";
/// SysTick input clock.
pub const CORE_HZ: u32 = 25_000_000;
/// First RAM address (the stack's lowest address with flip-link).
pub const RAM_START: usize = 0x2000_0000;
