//! The Kalman estimator of the car's own longitudinal state and the send-ENTER condition
//! eq. (2) of the paper (Sec. III-B).
//!
//! State `[x, v, a]` (position along the route with the stop line at 0, velocity,
//! acceleration) under the continuous white-noise-jerk model. Each slot: predict by `T`, then
//! one scalar update per available measurement (position, and velocity / acceleration if the
//! sensors give them), so no matrix inverse is needed. nalgebra fixed-size matrices, `f32`
//! (single-precision FPU on a Cortex-M4F), no allocation.
//!
//! The send-ENTER condition `Prob{x^(t+t_j) ∈ CA} ≥ ε` uses the predictive distribution of the
//! position `t_j` slots ahead under the paper's zero-acceleration assumption, with
//! `t_j = ⌈R/(vT)⌉`, and evaluates the Gaussian tail with `erfc`, accurate down to `ε = 1e-30`.

use crate::junction::kinematics;
use core::fmt;
use nalgebra::{Matrix3, RowVector3, Vector3};

/// Why an estimator input was rejected. The state is left unchanged.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum EstimatorError {
    /// A measurement or time step is NaN or infinite.
    NonFinite,
    /// The filter state became non-finite and was reset.
    Diverged,
}

impl fmt::Display for EstimatorError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            EstimatorError::NonFinite => write!(f, "non-finite estimator input"),
            EstimatorError::Diverged => write!(f, "estimator diverged and was reset"),
        }
    }
}

impl core::error::Error for EstimatorError {}

/// A Gaussian: mean and variance.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Gaussian {
    /// Mean.
    pub mean: f32,
    /// Variance (≥ 0).
    pub var: f32,
}

impl Gaussian {
    /// Standard deviation.
    pub fn std(&self) -> f32 {
        libm::sqrtf(if self.var > 0.0 { self.var } else { 0.0 })
    }

    /// `Prob{X ≥ threshold}`.
    pub fn prob_at_least(&self, threshold: f32) -> f64 {
        let s = self.std();
        if s <= 0.0 {
            return if self.mean >= threshold { 1.0 } else { 0.0 };
        }
        upper_tail(f64::from((threshold - self.mean) / s))
    }
}

/// `Q(z) = Prob{Z ≥ z}` for a standard normal `Z`, as `erfc(z/√2)/2` (accurate in the far tail:
/// `Q(6) ≈ 9.866e-10`, `Q(8) ≈ 6.221e-16`).
pub fn upper_tail(z: f64) -> f64 {
    if z.is_nan() {
        return 1.0; // unknown: treat as certain, the safe side for eq. (2)
    }
    0.5 * libm::erfc(z / core::f64::consts::SQRT_2)
}

/// Kalman filter over `[x, v, a]`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Kalman {
    x: Vector3<f32>,
    p: Matrix3<f32>,
    initialized: bool,
}

impl Default for Kalman {
    fn default() -> Self {
        Kalman::new()
    }
}

impl Kalman {
    /// Feeds the whole filter state (mean, covariance, initialized flag) into `h`
    /// ([`crate::wire::digest`]).
    pub fn write_digest<H: core::hash::Hasher>(&self, h: &mut H) {
        h.write_u8(u8::from(self.initialized));
        for x in self.x.iter().chain(self.p.iter()) {
            crate::wire::digest::write_f32(h, *x);
        }
    }
}

fn transition(dt: f32) -> Matrix3<f32> {
    Matrix3::new(1.0, dt, 0.5 * dt * dt, 0.0, 1.0, dt, 0.0, 0.0, 1.0)
}

fn process_noise(dt: f32, q: f32) -> Matrix3<f32> {
    let d2 = dt * dt;
    let d3 = d2 * dt;
    let d4 = d3 * dt;
    let d5 = d4 * dt;
    Matrix3::new(
        d5 / 20.0,
        d4 / 8.0,
        d3 / 6.0,
        d4 / 8.0,
        d3 / 3.0,
        d2 / 2.0,
        d3 / 6.0,
        d2 / 2.0,
        dt,
    ) * q
}

impl Kalman {
    /// An uninitialized filter; the first position measurement initializes it.
    pub const fn new() -> Kalman {
        Kalman {
            x: Vector3::new(0.0, 0.0, 0.0),
            p: Matrix3::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
            initialized: false,
        }
    }

    /// True once a position measurement has been absorbed.
    pub fn is_initialized(&self) -> bool {
        self.initialized
    }

    /// Initializes at a known state with the given standard deviations.
    pub fn init(
        &mut self,
        x: f32,
        v: f32,
        a: f32,
        sx: f32,
        sv: f32,
        sa: f32,
    ) -> Result<(), EstimatorError> {
        if !(x.is_finite()
            && v.is_finite()
            && a.is_finite()
            && sx.is_finite()
            && sv.is_finite()
            && sa.is_finite())
        {
            return Err(EstimatorError::NonFinite);
        }
        self.x = Vector3::new(x, v, a);
        self.p = Matrix3::from_diagonal(&Vector3::new(sx * sx, sv * sv, sa * sa));
        self.initialized = true;
        Ok(())
    }

    /// Time update by `dt` seconds with jerk PSD `q`.
    pub fn predict(&mut self, dt: f32, q: f32) -> Result<(), EstimatorError> {
        if !(dt.is_finite() && q.is_finite()) || dt < 0.0 {
            return Err(EstimatorError::NonFinite);
        }
        if !self.initialized {
            return Ok(());
        }
        let f = transition(dt);
        self.x = f * self.x;
        self.p = f * self.p * f.transpose() + process_noise(dt, q);
        self.check()
    }

    /// Widens the position and velocity variances by `sx²` and `sv²`: the time update was made
    /// for an elapsed time that is only known to lie in a range (a slot gap that may be a late
    /// tick or a jump of the clock), and `sx`, `sv` bound what the range can change.
    pub fn widen(&mut self, sx: f32, sv: f32) -> Result<(), EstimatorError> {
        if !(sx.is_finite() && sv.is_finite()) {
            return Err(EstimatorError::NonFinite);
        }
        if !self.initialized {
            return Ok(());
        }
        self.p += Matrix3::from_diagonal(&Vector3::new(sx * sx, sv * sv, 0.0));
        self.check()
    }

    fn scalar_update(&mut self, h: RowVector3<f32>, z: f32, r: f32) -> Result<(), EstimatorError> {
        if !(z.is_finite() && r.is_finite()) || r <= 0.0 {
            return Err(EstimatorError::NonFinite);
        }
        let ph = self.p * h.transpose();
        let s = (h * ph).x + r;
        if s.is_nan() || s <= 0.0 {
            return Err(EstimatorError::NonFinite);
        }
        let k = ph / s;
        let innov = z - (h * self.x).x;
        self.x += k * innov;
        // Joseph form keeps P symmetric positive semi-definite in f32.
        let i_kh = Matrix3::identity() - k * h;
        self.p = i_kh * self.p * i_kh.transpose() + k * k.transpose() * r;
        self.check()
    }

    /// Measurement update with a position `z` (metres) of standard deviation `sigma`.
    /// Initializes the filter on the first call.
    pub fn update_position(&mut self, z: f32, sigma: f32) -> Result<(), EstimatorError> {
        if !self.initialized {
            return self.init(z, 0.0, 0.0, sigma, 30.0, 5.0);
        }
        self.scalar_update(RowVector3::new(1.0, 0.0, 0.0), z, sigma * sigma)
    }

    /// Measurement update with a velocity `z` (m/s) of standard deviation `sigma`.
    pub fn update_velocity(&mut self, z: f32, sigma: f32) -> Result<(), EstimatorError> {
        if !self.initialized {
            return Ok(());
        }
        self.scalar_update(RowVector3::new(0.0, 1.0, 0.0), z, sigma * sigma)
    }

    /// Measurement update with an acceleration `z` (m/s²) of standard deviation `sigma`.
    pub fn update_acceleration(&mut self, z: f32, sigma: f32) -> Result<(), EstimatorError> {
        if !self.initialized {
            return Ok(());
        }
        self.scalar_update(RowVector3::new(0.0, 0.0, 1.0), z, sigma * sigma)
    }

    fn check(&mut self) -> Result<(), EstimatorError> {
        if self.x.iter().all(|v| v.is_finite()) && self.p.iter().all(|v| v.is_finite()) {
            Ok(())
        } else {
            *self = Kalman::new();
            Err(EstimatorError::Diverged)
        }
    }

    /// Projects the estimate onto forward motion: a car does not reverse, so a negative velocity
    /// estimate (and a negative acceleration at rest) is set to zero.
    pub fn constrain_forward(&mut self) {
        if self.x.y < 0.0 {
            self.x.y = 0.0;
            if self.x.z < 0.0 {
                self.x.z = 0.0;
            }
        }
    }

    /// Estimated position `x̂`.
    pub fn position(&self) -> f32 {
        self.x.x
    }

    /// Estimated velocity `v̂`.
    pub fn velocity(&self) -> f32 {
        self.x.y
    }

    /// Estimated acceleration `â`.
    pub fn acceleration(&self) -> f32 {
        self.x.z
    }

    /// Standard deviation of the position estimate.
    pub fn position_std(&self) -> f32 {
        let v = self.p.m11;
        libm::sqrtf(if v > 0.0 { v } else { 0.0 })
    }

    /// Standard deviation of the velocity estimate.
    pub fn velocity_std(&self) -> f32 {
        let v = self.p.m22;
        libm::sqrtf(if v > 0.0 { v } else { 0.0 })
    }

    /// The covariance matrix `P`.
    pub fn covariance(&self) -> Matrix3<f32> {
        self.p
    }

    /// Predictive distribution of the position `horizon_s` seconds ahead under the paper's
    /// zero-acceleration assumption (Sec. III-B): mean `x̂ + v̂·Δ`, variance
    /// `P_xx + 2Δ·P_xv + Δ²·P_vv`.
    pub fn predict_position(&self, horizon_s: f32) -> Gaussian {
        let d = horizon_s;
        Gaussian {
            mean: self.x.x + self.x.y * d,
            var: self.p.m11 + 2.0 * d * self.p.m12 + d * d * self.p.m22,
        }
    }
}

/// `t_j = ⌈R / (v·T)⌉` slots (Sec. III-B), capped at `tj_max` (a car at rest never gets there).
pub fn look_ahead_slots(range_m: f32, v: f32, slot_s: f32, tj_max: u32) -> u32 {
    if v.is_nan() || v <= 0.0 || slot_s.is_nan() || slot_s <= 0.0 {
        return tj_max;
    }
    let t = libm::ceilf(range_m / (v * slot_s));
    if t.is_nan() || t >= tj_max as f32 {
        tj_max
    } else if t < 0.0 {
        0
    } else {
        t as u32
    }
}

/// The outcome of evaluating eq. (2) once.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct SendEnter {
    /// `Prob{x^(t+t_j) ∈ CA}`.
    pub prob: f64,
    /// The look-ahead `t_j` in slots.
    pub t_j: u32,
    /// True iff `prob ≥ ε`.
    pub send: bool,
}

/// Eq. (2): `Prob{x^(t+t_j) ∈ CA} ≥ ε`, the capture area being `[−v̂²/(2b), ∞)` along the route.
/// An uninitialized filter sends (the safe side: start V2V rather than miss the window).
pub fn send_enter_condition(
    kf: &Kalman,
    range_m: f32,
    slot_s: f32,
    brake_max: f32,
    epsilon: f32,
    tj_max: u32,
) -> SendEnter {
    if !kf.is_initialized() {
        return SendEnter {
            prob: 1.0,
            t_j: 0,
            send: true,
        };
    }
    let v = kf.velocity();
    let t_j = look_ahead_slots(range_m, v, slot_s, tj_max);
    let pred = kf.predict_position(t_j as f32 * slot_s);
    let prob = pred.prob_at_least(kinematics::capture_area_entry(v, brake_max));
    SendEnter {
        prob,
        t_j,
        send: prob >= f64::from(epsilon),
    }
}

/// `z_ε` with `Q(z_ε) = ε`: eq. (2) holds iff `(x_CA − μ)/σ ≤ z_ε`, since `Q` is decreasing.
/// Computed once per controller — Abramowitz & Stegun 26.2.23 as the start, then Newton steps on
/// [`upper_tail`] (f64) — so that the per-slot test needs no `erfc`: on a Cortex-M4F, f64 is
/// software-emulated. `ε` is clamped to `(0, 0.5]` (the range `Params` allows).
pub fn tail_quantile(epsilon: f32) -> f32 {
    let eps = f64::from(epsilon).clamp(1e-300, 0.5);
    let t = libm::sqrt(-2.0 * libm::log(eps));
    let mut z = t
        - (2.515_517 + 0.802_853 * t + 0.010_328 * t * t)
            / (1.0 + 1.432_788 * t + 0.189_269 * t * t + 0.001_308 * t * t * t);
    for _ in 0..4 {
        let density = libm::exp(-0.5 * z * z) / libm::sqrt(2.0 * core::f64::consts::PI);
        if density <= 0.0 {
            break;
        }
        z += (upper_tail(z) - eps) / density;
    }
    z as f32
}

/// Eq. (2) as [`send_enter_condition`] decides it, in `z`-space with `z_eps = tail_quantile(ε)`:
/// `f32` arithmetic only.
pub fn send_enter_fast(
    kf: &Kalman,
    range_m: f32,
    slot_s: f32,
    brake_max: f32,
    z_eps: f32,
    tj_max: u32,
) -> bool {
    if !kf.is_initialized() {
        return true;
    }
    let v = kf.velocity();
    let t_j = look_ahead_slots(range_m, v, slot_s, tj_max);
    let pred = kf.predict_position(t_j as f32 * slot_s);
    let threshold = kinematics::capture_area_entry(v, brake_max);
    let s = pred.std();
    if s <= 0.0 {
        return pred.mean >= threshold;
    }
    let z = (threshold - pred.mean) / s;
    z.is_nan() || z <= z_eps
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_widened_estimate_follows_the_next_measurement() {
        let mut k = Kalman::new();
        k.init(-10.0, 5.0, 0.0, 0.1, 0.1, 0.1).unwrap();
        k.predict(1.0, 0.1).unwrap();
        let mut narrow = k;
        k.widen(20.0, 6.0).unwrap();
        assert!(k.position_std() > 19.0);
        // the car really stood still: only a widened estimate believes the fix
        narrow.update_position(-10.0, 0.5).unwrap();
        k.update_position(-10.0, 0.5).unwrap();
        assert!((k.position() + 10.0).abs() < 0.01, "{}", k.position());
        assert!(narrow.position() > -6.0, "{}", narrow.position());
        assert!(k.position_std() <= 0.5);
        assert!(k.widen(f32::NAN, 0.0).is_err());
    }

    #[test]
    fn gaussian_tail_is_accurate_in_the_far_tail() {
        // reference values of Q(z)
        let refs = [
            (0.0, 0.5),
            (1.0, 0.158_655_253_931_457),
            (3.0, 1.349_898_031_630_09e-3),
            (6.0, 9.865_876_450_377e-10),
            (8.0, 6.220_960_574_271_78e-16),
        ];
        for (z, q) in refs {
            let got = upper_tail(z);
            assert!(((got - q) / q).abs() < 1e-9, "Q({z}) = {got}, want {q}");
        }
        assert_eq!(upper_tail(f64::NAN), 1.0);
    }

    /// Drives the filter with a deterministic pseudo-random sequence and checks convergence.
    #[test]
    fn filter_tracks_constant_acceleration() {
        for with_velocity in [false, true] {
            track(with_velocity);
        }
    }

    fn track(with_velocity: bool) {
        let mut kf = Kalman::new();
        let (mut x, mut v, a) = (-200.0f32, 12.0f32, 0.5f32);
        let mut seed = 12345u32;
        let mut noise = || {
            // sum of 4 uniforms ~ roughly normal, std 1
            let mut s = 0.0;
            for _ in 0..4 {
                seed = seed.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
                s += (seed >> 8) as f32 / (1u32 << 24) as f32 - 0.5;
            }
            s * 1.732
        };
        for _ in 0..200 {
            kf.predict(0.1, 0.5).unwrap();
            kf.update_position(x + 0.5 * noise(), 0.5).unwrap();
            if with_velocity {
                kf.update_velocity(v + 0.1 * noise(), 0.1).unwrap();
            }
            x += v * 0.1 + 0.5 * a * 0.01;
            v += a * 0.1;
        }
        // the estimate refers to the position before the last advance
        let x_prev = x - (v - a * 0.1) * 0.1 - 0.5 * a * 0.01;
        assert!(
            (kf.position() - x_prev).abs() < 1.0,
            "{} vs {}",
            kf.position(),
            x_prev
        );
        let tol = if with_velocity { 0.15 } else { 1.0 };
        assert!(
            (kf.velocity() - (v - a * 0.1)).abs() < tol,
            "{} vs {}",
            kf.velocity(),
            v - a * 0.1
        );
        assert!(kf.position_std() < 0.5);
        let p = kf.covariance();
        assert!((p - p.transpose()).abs().max() < 1e-4);
    }

    #[test]
    fn bad_measurements_leave_the_state_unchanged() {
        let mut kf = Kalman::new();
        kf.update_position(-100.0, 0.5).unwrap();
        let before = kf;
        assert_eq!(
            kf.update_position(f32::NAN, 0.5),
            Err(EstimatorError::NonFinite)
        );
        assert_eq!(
            kf.update_velocity(f32::INFINITY, 0.1),
            Err(EstimatorError::NonFinite)
        );
        assert_eq!(kf.predict(f32::NAN, 0.5), Err(EstimatorError::NonFinite));
        assert_eq!(kf, before);
    }

    #[test]
    fn look_ahead_is_ceil_r_over_vt() {
        assert_eq!(look_ahead_slots(150.0, 12.0, 0.1, 3000), 125);
        assert_eq!(look_ahead_slots(150.0, 11.0, 0.1, 3000), 137);
        assert_eq!(look_ahead_slots(150.0, 0.0, 0.1, 3000), 3000);
        assert_eq!(look_ahead_slots(150.0, f32::NAN, 0.1, 3000), 3000);
    }

    #[test]
    fn fast_condition_agrees_with_the_probability() {
        for eps in [1e-9f32, 1e-4, 0.01, 0.3] {
            let z = tail_quantile(eps);
            assert!(
                (upper_tail(f64::from(z)) / f64::from(eps) - 1.0).abs() < 1e-4,
                "eps {eps}: z {z}"
            );
            for step in 0..2000 {
                let x = -400.0 + step as f32 * 0.2;
                let mut kf = Kalman::new();
                kf.init(x, 12.0, 0.0, 0.5, 0.1, 0.1).unwrap();
                let slow = send_enter_condition(&kf, 150.0, 0.1, 6.0, eps, 3000);
                let fast = send_enter_fast(&kf, 150.0, 0.1, 6.0, z, 3000);
                // identical except within float rounding of the boundary
                if slow.send != fast {
                    assert!(
                        (slow.prob / f64::from(eps) - 1.0).abs() < 1e-3,
                        "x {x}: {slow:?}"
                    );
                }
            }
        }
    }

    #[test]
    fn send_enter_fires_once_the_prediction_reaches_the_capture_area() {
        // v = 12, b = 6: CA starts 12 m before the line; R = 150: look 150 m ahead.
        let mut first = None;
        for step in 0..400 {
            let x = -400.0 + step as f32 * 1.2;
            let mut kf = Kalman::new();
            kf.init(x, 12.0, 0.0, 0.5, 0.1, 0.1).unwrap();
            let c = send_enter_condition(&kf, 150.0, 0.1, 6.0, 1e-9, 3000);
            if c.send && first.is_none() {
                first = Some(x);
            }
            // monotone: once sent, closer positions also send
            if first.is_some() {
                assert!(c.send);
            }
        }
        let x = first.unwrap();
        // mean reaches -12 at x = -162; the 6-sigma tail (sigma ~ sqrt(0.25 + 12.5^2*0.01) = 1.35) fires ~8 m earlier
        assert!(x < -162.0 && x > -175.0, "{x}");
    }
}
