//! Clock faults of a connected car (outside the paper's model, which assumes a perfect slot
//! clock): the slot index its controller is stepped with is not the world's. The core's answer
//! is in `ftic_core::controller` (`docs/PROTOCOL.md` §11); this module only makes the faults.
//!
//! * [`ClockFault::Offset`] — the counter is off by a constant number of slots all along.
//! * [`ClockFault::StepBack`] — from world slot `at` on, the counter reads `by` slots less (a
//!   clock correction backwards: the index repeats or steps back once).
//! * [`ClockFault::Jump`] — from world slot `at` on, the counter reads `by` slots more.
//! * [`ClockFault::Spike`] — in world slot `at` only, the counter reads `by` slots more (a
//!   glitch: afterwards the index is back on time, so it steps back).
//! * [`ClockFault::Late`] — each slot, with probability `p`, the car's tick comes too late for
//!   the slot: its controller is not stepped, it sends nothing, the frames it would have read are
//!   lost, and its actuator applies the hold command of the last step
//!   (`StepDecision::hold_accel`). The draws come from the car's own seeded stream, so faults
//!   do not shift the world's random stream.

use crate::error::RangeError;
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

/// The clock fault of one car.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case", tag = "kind", deny_unknown_fields)]
pub enum ClockFault {
    /// A perfect slot clock (the paper's model).
    #[default]
    None,
    /// The counter reads `slots` more than the world's slot (negative: less; never below 1).
    Offset {
        /// Constant offset, slots.
        slots: i64,
    },
    /// From world slot `at` on, the counter reads `by` slots less.
    StepBack {
        /// First world slot of the corrected clock.
        at: u32,
        /// Slots the clock steps back.
        by: u32,
    },
    /// From world slot `at` on, the counter reads `by` slots more.
    Jump {
        /// First world slot of the corrected clock.
        at: u32,
        /// Slots the clock jumps forward.
        by: u32,
    },
    /// In world slot `at` only, the counter reads `by` slots more.
    Spike {
        /// The world slot of the glitch.
        at: u32,
        /// Slots added in that slot.
        by: u32,
    },
    /// Each slot's tick is late with probability `p` (the step is skipped).
    Late {
        /// Probability per slot, in `[0, 1]`.
        p: f64,
    },
}

impl ClockFault {
    /// True for a perfect clock (serde's `skip_serializing_if` form).
    pub fn is_none(f: &ClockFault) -> bool {
        *f == ClockFault::None
    }

    /// `Err` with the reason if a field is out of range.
    pub fn validate(&self) -> Result<(), RangeError> {
        match *self {
            ClockFault::Late { p } if !(0.0..=1.0).contains(&p) => Err(RangeError::Probability(p)),
            ClockFault::Offset { slots } if slots.unsigned_abs() > u64::from(u32::MAX / 2) => {
                Err(RangeError::Offset(slots))
            }
            ClockFault::StepBack { by, .. }
            | ClockFault::Jump { by, .. }
            | ClockFault::Spike { by, .. }
                if by > u32::MAX / 2 =>
            {
                Err(RangeError::Step(by))
            }
            _ => Ok(()),
        }
    }
}

/// A car's clock: its fault and the seeded stream of its late ticks.
#[derive(Clone, Debug)]
pub struct CarClock {
    fault: ClockFault,
    rng: ChaCha8Rng,
}

impl CarClock {
    /// The clock of the car `uid` in a scenario seeded with `seed`.
    pub fn new(fault: ClockFault, seed: u64, uid: u32) -> CarClock {
        let stream = seed ^ (u64::from(uid) << 32) ^ 0xC10C_C10C;
        CarClock {
            fault,
            rng: ChaCha8Rng::seed_from_u64(stream),
        }
    }

    /// The slot index the car's controller is stepped with in world slot `t`, or `None` if its
    /// tick is late for this slot.
    pub fn read(&mut self, t: u32) -> Option<u32> {
        let shift = |t: u32, by: i64| {
            let s = i64::from(t)
                .saturating_add(by)
                .clamp(1, i64::from(u32::MAX));
            u32::try_from(s).unwrap_or(u32::MAX)
        };
        match self.fault {
            ClockFault::None => Some(t),
            ClockFault::Offset { slots } => Some(shift(t, slots)),
            ClockFault::StepBack { at, by } if t >= at => Some(shift(t, -i64::from(by))),
            ClockFault::Jump { at, by } if t >= at => Some(shift(t, i64::from(by))),
            ClockFault::Spike { at, by } if t == at => Some(shift(t, i64::from(by))),
            ClockFault::Late { p } => (!self.rng.random_bool(p.clamp(0.0, 1.0))).then_some(t),
            _ => Some(t),
        }
    }
}

/// A random clock fault, as the sweeps draw one: an offset of ±1–3 slots, a step back of 1–20
/// slots, a jump of 1–50, a spike of 1–50 (each at a slot in `1..=200`), or late ticks with
/// probability 0.02–0.2.
pub fn random_fault(rng: &mut impl Rng) -> ClockFault {
    let at = rng.random_range(1..=200);
    match rng.random_range(0..5) {
        0 => {
            let k = rng.random_range(1..=3);
            ClockFault::Offset {
                slots: if rng.random_bool(0.5) { k } else { -k },
            }
        }
        1 => ClockFault::StepBack {
            at,
            by: rng.random_range(1..=20),
        },
        2 => ClockFault::Jump {
            at,
            by: rng.random_range(1..=50),
        },
        3 => ClockFault::Spike {
            at,
            by: rng.random_range(1..=50),
        },
        _ => ClockFault::Late {
            p: rng.random_range(0.02..=0.2),
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_fault_reads_the_counter_it_describes() {
        let read = |f: ClockFault, ts: &[u32]| {
            let mut c = CarClock::new(f, 1, 1);
            ts.iter().map(|&t| c.read(t)).collect::<Vec<_>>()
        };
        let ts = [4, 5, 6, 7];
        let some = |v: [u32; 4]| v.map(Some).to_vec();
        assert_eq!(read(ClockFault::None, &ts), some([4, 5, 6, 7]));
        assert_eq!(
            read(ClockFault::Offset { slots: -1 }, &ts),
            some([3, 4, 5, 6])
        );
        let back = ClockFault::StepBack { at: 6, by: 10 };
        assert_eq!(read(back, &ts), some([4, 5, 1, 1]));
        let jump = ClockFault::Jump { at: 5, by: 100 };
        assert_eq!(read(jump, &ts), some([4, 105, 106, 107]));
        let spike = ClockFault::Spike { at: 5, by: 2 };
        assert_eq!(read(spike, &ts), some([4, 7, 6, 7]));
        assert_eq!(read(ClockFault::Late { p: 1.0 }, &ts), vec![None; 4]);
        assert_eq!(read(ClockFault::Late { p: 0.0 }, &ts), some([4, 5, 6, 7]));
    }

    #[test]
    fn late_ticks_follow_the_seed() {
        let draw = |seed| {
            let mut c = CarClock::new(ClockFault::Late { p: 0.3 }, seed, 7);
            (1..200).map(|t| c.read(t).is_none()).collect::<Vec<_>>()
        };
        assert_eq!(draw(5), draw(5));
        assert_ne!(draw(5), draw(6));
        let late = draw(5).iter().filter(|l| **l).count();
        assert!(
            (30..90).contains(&late),
            "{late} late ticks of 199 at p = 0.3"
        );
    }

    #[test]
    fn out_of_range_faults_are_rejected() {
        assert!(ClockFault::Late { p: 1.5 }.validate().is_err());
        assert!(ClockFault::Jump {
            at: 1,
            by: u32::MAX
        }
        .validate()
        .is_err());
        assert!(ClockFault::Offset { slots: i64::MIN }.validate().is_err());
        assert!(ClockFault::StepBack { at: 3, by: 10 }.validate().is_ok());
    }
}
