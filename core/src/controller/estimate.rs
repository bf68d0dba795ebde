//! The clock and estimate stages of a slot: the slot index must increase (gaps count as lost
//! slots), and the own-state Kalman filter (the predictive distribution of eq. (2)) takes its
//! time and measurement updates.

use super::output::{Event, SlotOutput};
use super::tuning::{INIT_SIGMA_ACC, INIT_SIGMA_VEL};
use super::Controller;
use crate::sensor::OwnMeasurement;

/// What the slot clock made of a new slot index.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(super) struct Tick {
    /// Slots skipped since the last step.
    pub gap: u32,
    /// Slots elapsed since the last step (0 on the first).
    pub elapsed: u32,
}

impl<const N: usize> Controller<N> {
    /// Clock: the slot index must strictly increase; `None` ignores the step.
    pub(super) fn clock(&mut self, slot: u32, out: &mut SlotOutput) -> Option<Tick> {
        let gap = match self.last_slot {
            Some(l) if slot <= l => {
                out.push(Event::NonMonotonicSlot);
                return None;
            }
            Some(l) => slot - l - 1,
            None => 0,
        };
        if gap > 0 {
            out.push(Event::SlotGap(gap));
        }
        let elapsed = if self.last_slot.is_some() {
            gap.saturating_add(1)
        } else {
            0
        };
        self.last_slot = Some(slot);
        Some(Tick { gap, elapsed })
    }

    /// Estimate: Kalman time and measurement updates for `elapsed` slots; the first fix
    /// initializes from every measurement the sensors give. Rejected inputs become events.
    pub(super) fn estimate(&mut self, own: &OwnMeasurement, elapsed: u32, out: &mut SlotOutput) {
        let p = self.params;
        if !self.kf.is_initialized() {
            let (v, sv) = match own.velocity {
                Some(v) if v.is_finite() => (v, p.sigma_vel),
                _ => (0.0, INIT_SIGMA_VEL),
            };
            let (a, sa) = match own.acceleration {
                Some(a) if a.is_finite() => (a, p.sigma_acc),
                _ => (0.0, INIT_SIGMA_ACC),
            };
            if let Err(e) = self.kf.init(own.position, v, a, p.sigma_pos_m, sv, sa) {
                out.push(Event::Estimator(e));
            }
            return;
        }
        let results = [
            self.kf.predict(p.slot_s * elapsed as f32, p.jerk_psd),
            self.kf.update_position(own.position, p.sigma_pos_m),
            own.velocity
                .map_or(Ok(()), |v| self.kf.update_velocity(v, p.sigma_vel)),
            own.acceleration
                .map_or(Ok(()), |a| self.kf.update_acceleration(a, p.sigma_acc)),
        ];
        for r in results {
            if let Err(e) = r {
                out.push(Event::Estimator(e));
            }
        }
        self.kf.constrain_forward();
    }
}
