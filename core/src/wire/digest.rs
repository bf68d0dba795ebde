//! Protocol-state digests: every piece of a controller's state that can influence its future
//! behaviour, fed into a [`core::hash::Hasher`]. Two controllers that feed the same bytes behave
//! identically on identical inputs from then on (tested in `controller`), so a model checker can
//! merge them; history that only reports (rounds counted, the last agreement) is left out.
//!
//! [`Fnv64`] is a small allocation-free hasher for a compact digest on an MCU; the host checker
//! collects the bytes themselves for exact deduplication.

use core::hash::Hasher;

/// FNV-1a, 64 bit: deterministic on every target (unlike `std`'s randomly keyed hasher).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Fnv64(u64);

impl Default for Fnv64 {
    fn default() -> Self {
        Fnv64(0xcbf2_9ce4_8422_2325)
    }
}

impl Hasher for Fnv64 {
    fn finish(&self) -> u64 {
        self.0
    }

    fn write(&mut self, bytes: &[u8]) {
        for &b in bytes {
            self.0 ^= u64::from(b);
            self.0 = self.0.wrapping_mul(0x0000_0100_0000_01b3);
        }
    }
}

/// Feeds an `f32` by its bits (so `-0.0 ≠ 0.0` and NaNs compare by payload: exact).
pub fn write_f32<H: Hasher>(h: &mut H, x: f32) {
    h.write_u32(x.to_bits());
}

/// Feeds an optional `u32` with its tag.
pub fn write_opt_u32<H: Hasher>(h: &mut H, x: Option<u32>) {
    match x {
        None => h.write_u8(0),
        Some(v) => {
            h.write_u8(1);
            h.write_u32(v);
        }
    }
}
