//! The ECU in the loop: one car of a world driven by the firmware over a serial link — the
//! link itself, the firmware under QEMU as the ECU, and `ftic-sim run --hil`.

pub mod hil;
pub mod link;
pub mod qemu;
