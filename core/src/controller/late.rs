//! A late tick (`docs/PROTOCOL.md` §11): what the actuator applies in a slot in which the
//! controller was not stepped — the last step's [`super::StepDecision::hold_accel`] for a few slots,
//! then full braking unless the car has committed.

use super::state::Phase;

/// Late slots in a row for which an actuator applies [`super::StepDecision::hold_accel`]; after
/// them it brakes fully unless the car has committed ([`super::SlotOutput::late_accel`]).
pub const LATE_HOLD_SLOTS: u32 = 3;

/// The actuator's command in the `late`-th slot in a row (from 1) without a step, after a step
/// that returned `hold` ([`super::StepDecision::hold_accel`]) in `phase`: `hold` for up to
/// [`LATE_HOLD_SLOTS`] slots or once committed, then `-brake_max`.
pub fn late_accel(hold: f32, phase: Phase, late: u32, brake_max: f32) -> f32 {
    if matches!(phase, Phase::Crossing | Phase::Done) || late <= LATE_HOLD_SLOTS {
        hold
    } else {
        -brake_max
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_late_actuator_holds_then_brakes_unless_committed() {
        let late = |phase, n| late_accel(1.5, phase, n, 6.0);
        assert_eq!(late(Phase::SdOnly, 1), 1.5);
        assert_eq!(late(Phase::SdOnly, LATE_HOLD_SLOTS), 1.5);
        assert_eq!(late(Phase::SdOnly, LATE_HOLD_SLOTS + 1), -6.0);
        assert_eq!(late(Phase::Proceed, u32::MAX), -6.0);
        assert_eq!(late(Phase::Crossing, LATE_HOLD_SLOTS + 1), 1.5);
        assert_eq!(late(Phase::Done, u32::MAX), 1.5);
    }
}
