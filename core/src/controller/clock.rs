//! The clock stage of a slot. The paper assumes a perfect slot clock shared by all cars; a real
//! one is corrected (GNSS, a time server) and an ECU's tick can be late, so the index a driver
//! passes may repeat, step back or jump. What the core does (`docs/PROTOCOL.md` §11):
//!
//! * the next index, or a gap of at most [`MAX_SLOT_GAP`] skipped slots (a late tick): the
//!   paper's model — skipped slots are slots in which nothing was received;
//! * a repeat, a step back, or a jump of more than [`MAX_SLOT_GAP`]: a [`ClockFault`]. The car
//!   re-synchronises to the new index, leaves V2V for SD unless it has already committed (every
//!   V2V deadline counts slots), and then runs the slot as any other — the command is always computed from this slot's sensors, never a stale one.
//!
//! The estimate is not restarted: by the API's contract a step is one tick of the driver, so one
//! slot has passed whatever the index says; after a gap or a jump the time may have been longer,
//! and the estimate is widened by what the extra time could change (`Controller::estimate`), so
//! this slot's measurements place the car.
//!
//! A tick that comes too late for its slot is the driver's to handle: the controller is not
//! stepped for that slot, nothing is sent, and the actuator applies
//! [`SlotOutput::late_accel`] — the last step's [`StepDecision::hold_accel`](super::StepDecision::hold_accel) for up to
//! [`LATE_HOLD_SLOTS`] slots in a row, which keeps the decision point's promise (the car can still
//! stop before the line), then full braking until a step runs again.

pub use super::clock_fault::ClockFault;
pub use super::late::{late_accel, LATE_HOLD_SLOTS};
use super::output::{Event, FallbackReason, SlotOutput};
use super::state::{State, Transition};
use super::Controller;

/// Largest number of skipped slots taken as lost slots rather than as a clock fault (1 s at
/// `T` = 100 ms).
pub const MAX_SLOT_GAP: u32 = 10;

/// Slots of clock uncertainty taken into account at most when an estimate is widened (10 s):
/// beyond that this slot's measurements place the car alone anyway.
const MAX_UNCERTAIN_SLOTS: u32 = 100;

/// What the slot clock made of a new slot index.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) enum Tick {
    /// The first step: the estimate starts here.
    Start,
    /// `gap` slots skipped since the last step (`0`: the next slot).
    Next {
        /// Slots skipped.
        gap: u32,
    },
    /// A clock fault: one tick of the driver has passed (the API's contract: one step per
    /// slot), but up to `uncertain` more slots may have (a jump that was really a stall).
    Fault {
        /// Slots the elapsed time is unsure by.
        uncertain: u32,
    },
}

impl Tick {
    /// Slots skipped since the last step, counted as lost by a running round.
    pub fn gap(self) -> u32 {
        match self {
            Tick::Next { gap } => gap,
            Tick::Start | Tick::Fault { .. } => 0,
        }
    }

    /// Slots elapsed since the last step, for the estimator's time update (0: none).
    pub fn elapsed(self) -> u32 {
        match self {
            Tick::Start => 0,
            Tick::Next { gap } => gap.saturating_add(1),
            Tick::Fault { .. } => 1,
        }
    }

    /// Slots elapsed since the last step for sure (0 on the first): by the API's contract one
    /// slot per step, whatever the index says; at most [`Tick::uncertain`] more.
    pub fn least_elapsed(self) -> u32 {
        match self {
            Tick::Start => 0,
            Tick::Next { .. } | Tick::Fault { .. } => 1,
        }
    }

    /// Slots the elapsed time may be off by: a gap may be late ticks or a jump of the clock
    /// ([`Controller::estimate`] widens the estimate by what they can change).
    pub fn uncertain(self) -> u32 {
        match self {
            Tick::Start => 0,
            Tick::Next { gap } | Tick::Fault { uncertain: gap } => gap.min(MAX_UNCERTAIN_SLOTS),
        }
    }
}

/// Classifies `slot` after `last`.
fn classify(last: Option<u32>, slot: u32) -> Result<Tick, ClockFault> {
    let Some(last) = last else {
        return Ok(Tick::Start);
    };
    match slot.checked_sub(last) {
        None => Err(ClockFault::Back(last - slot)),
        Some(0) => Err(ClockFault::Repeat),
        Some(d) if d - 1 > MAX_SLOT_GAP => Err(ClockFault::Jump(d - 1)),
        Some(d) => Ok(Tick::Next { gap: d - 1 }),
    }
}

impl<const N: usize> Controller<N> {
    /// Clock: classifies the index and, on a fault, re-synchronises (see the module docs).
    pub(super) fn clock(&mut self, slot: u32, out: &mut SlotOutput) -> Tick {
        let tick = match classify(self.last_slot, slot) {
            Ok(t) => t,
            Err(fault) => {
                out.push(Event::Clock(fault));
                self.resync(out);
                let uncertain = match fault {
                    ClockFault::Jump(n) => n,
                    ClockFault::Repeat | ClockFault::Back(_) => 0,
                };
                Tick::Fault { uncertain }
            }
        };
        if tick.gap() > 0 {
            out.push(Event::SlotGap(tick.gap()));
        }
        self.last_slot = Some(slot);
        tick
    }

    /// After a clock fault: SD unless committed.
    fn resync(&mut self, out: &mut SlotOutput) {
        if !(self.state.is_committed() || matches!(self.state, State::SdOnly)) {
            self.apply(Transition::FallBack(FallbackReason::Clock), out);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn indices_are_classified() {
        assert_eq!(classify(None, 7), Ok(Tick::Start));
        assert_eq!(classify(Some(7), 8), Ok(Tick::Next { gap: 0 }));
        assert_eq!(
            classify(Some(7), 7 + 1 + MAX_SLOT_GAP),
            Ok(Tick::Next { gap: MAX_SLOT_GAP })
        );
        let over = 7 + 2 + MAX_SLOT_GAP;
        assert_eq!(
            classify(Some(7), over),
            Err(ClockFault::Jump(MAX_SLOT_GAP + 1))
        );
        assert_eq!(classify(Some(7), 7), Err(ClockFault::Repeat));
        assert_eq!(classify(Some(7), 2), Err(ClockFault::Back(5)));
        assert_eq!(classify(Some(u32::MAX), 0), Err(ClockFault::Back(u32::MAX)));
        assert_eq!(
            classify(Some(0), u32::MAX),
            Err(ClockFault::Jump(u32::MAX - 1))
        );
    }

    #[test]
    fn ticks_give_gap_elapsed_and_uncertainty() {
        let all = |t: Tick| (t.gap(), t.elapsed(), t.uncertain());
        assert_eq!(all(Tick::Start), (0, 0, 0));
        assert_eq!(all(Tick::Next { gap: 3 }), (3, 4, 3));
        assert_eq!(all(Tick::Fault { uncertain: 0 }), (0, 1, 0));
        let huge = Tick::Fault {
            uncertain: u32::MAX,
        };
        assert_eq!(all(huge), (0, 1, MAX_UNCERTAIN_SLOTS));
        assert_eq!(Tick::Next { gap: u32::MAX }.elapsed(), u32::MAX);
    }
}
