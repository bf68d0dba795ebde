//! The slot clock of a driver: which slot a point in time is in, and whether a step is still in
//! time for its slot. The paper's slots are a shared TDMA-like time base (`T` each); a driver
//! derives the slot index from its synchronised time instead of counting ticks, so a tick that
//! comes late becomes a gap of skipped slots (`docs/PROTOCOL.md` §11), never a shifted
//! numbering. Pure arithmetic on microseconds that the driver passes in; the core still reads
//! no clock.
//!
//! The firmware's loop (`firmware/src/main.rs`): wake on the ticker, `slot = clock.slot_at(now)`;
//! if slots were skipped, the actuator applied [`crate::SlotOutput::late_accel`] for them; run
//! the step; transmit its frame only if [`SlotClock::in_time`] still holds (a frame sent after
//! its slot would be read as the next slot's), and count a deadline miss otherwise.

use core::fmt;

/// A slot clock: slot 1 starts at `epoch_us`, each slot lasts `period_us`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct SlotClock {
    epoch_us: u64,
    period_us: u64,
}

/// Why a slot clock could not be built.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum SlotClockError {
    /// The period is zero.
    ZeroPeriod,
}

impl fmt::Display for SlotClockError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SlotClockError::ZeroPeriod => write!(f, "the slot period must be positive"),
        }
    }
}

impl core::error::Error for SlotClockError {}

impl SlotClock {
    /// Slot 1 starts at `epoch_us`; slots last `period_us` (`T`, e.g. 100 000 µs).
    pub fn new(epoch_us: u64, period_us: u64) -> Result<SlotClock, SlotClockError> {
        if period_us == 0 {
            return Err(SlotClockError::ZeroPeriod);
        }
        Ok(SlotClock {
            epoch_us,
            period_us,
        })
    }

    /// The slot `now_us` is in: 1 for the first period, saturating at `u32::MAX`; 0 before the
    /// epoch (no slot yet).
    pub fn slot_at(&self, now_us: u64) -> u32 {
        match now_us.checked_sub(self.epoch_us) {
            None => 0,
            Some(d) => u32::try_from(d / self.period_us + 1).unwrap_or(u32::MAX),
        }
    }

    /// When `slot` ends, µs (saturating).
    pub fn end_of(&self, slot: u32) -> u64 {
        self.epoch_us
            .saturating_add(u64::from(slot).saturating_mul(self.period_us))
    }

    /// True while `now_us` is still inside `slot`: the step's frame may go out.
    pub fn in_time(&self, slot: u32, now_us: u64) -> bool {
        slot >= 1 && self.slot_at(now_us) == slot
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn time_maps_to_slots_and_late_steps_are_detected() {
        let c = SlotClock::new(1_000, 100_000).unwrap();
        assert_eq!(c.slot_at(0), 0);
        assert_eq!(c.slot_at(1_000), 1);
        assert_eq!(c.slot_at(100_999), 1);
        assert_eq!(c.slot_at(101_000), 2);
        // a tick 250 ms late: slots 2 and 3 were skipped
        assert_eq!(c.slot_at(351_000), 4);
        assert_eq!(c.end_of(1), 101_000);
        assert!(c.in_time(2, 150_000));
        assert!(!c.in_time(1, 150_000));
        assert!(!c.in_time(0, 0));
        assert_eq!(c.slot_at(u64::MAX), u32::MAX);
        assert_eq!(c.end_of(u32::MAX), 1_000 + u64::from(u32::MAX) * 100_000);
        assert_eq!(SlotClock::new(0, 0), Err(SlotClockError::ZeroPeriod));
    }
}
