//! The estimate stage of a slot: the own-state Kalman filter (the predictive distribution of
//! eq. (2)) takes its time and measurement updates.

use super::clock::Tick;
use super::output::{Event, SlotOutput};
use super::Controller;
use crate::alg::tuning::{INIT_SIGMA_ACC, INIT_SIGMA_VEL};
use crate::perceive::sensor::OwnMeasurement;

impl<const N: usize> Controller<N> {
    /// Estimate: Kalman time and measurement updates for the `tick`'s elapsed slots; the first fix
    /// initializes from every measurement the sensors give. Rejected inputs become events.
    pub(super) fn estimate(&mut self, own: &OwnMeasurement, tick: Tick, out: &mut SlotOutput) {
        let p = self.params;
        if !self.kf.is_initialized() {
            let (v, sv) = match own.velocity {
                Some(v) if v.is_finite() => (v, p.sensing.sigma_vel),
                _ => (0.0, INIT_SIGMA_VEL),
            };
            let (a, sa) = match own.acceleration {
                Some(a) if a.is_finite() => (a, p.sensing.sigma_acc),
                _ => (0.0, INIT_SIGMA_ACC),
            };
            if let Err(e) = self
                .kf
                .init(own.position, v, a, p.sensing.sigma_pos_m, sv, sa)
            {
                out.push(Event::Estimator(e));
            }
            return;
        }
        let results = [
            self.kf
                .predict(p.paper.slot_s * tick.elapsed() as f32, p.sensing.jerk_psd),
            self.widen(tick.uncertain()),
            self.kf.update_position(own.position, p.sensing.sigma_pos_m),
            own.velocity
                .map_or(Ok(()), |v| self.kf.update_velocity(v, p.sensing.sigma_vel)),
            own.acceleration.map_or(Ok(()), |a| {
                self.kf.update_acceleration(a, p.sensing.sigma_acc)
            }),
        ];
        for r in results {
            if let Err(e) = r {
                out.push(Event::Estimator(e));
            }
        }
        self.kf.constrain_forward();
    }

    /// After a gap or a jump the time since the last step is only known to lie in a range
    /// `uncertain` slots wide (the ticks were late, or the clock jumped), and the car may have
    /// applied any acceleration the actuator allows meanwhile: widen the estimate by what that
    /// range can change, so this slot's measurements, not the guess, place the car.
    fn widen(&mut self, uncertain: u32) -> Result<(), crate::alg::estimator::EstimatorError> {
        if uncertain == 0 {
            return Ok(());
        }
        let p = &self.params;
        let span = p.paper.slot_s * uncertain as f32;
        let a = p.vehicle.accel_max.max(p.vehicle.brake_max);
        let v = self.kf.velocity().abs();
        self.kf.widen(v * span + 0.5 * a * span * span, a * span)
    }
}
