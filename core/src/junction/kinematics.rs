//! Kinematics of the paper's Sec. III-C: the mean time to intersection (eq. (3)), the capture
//! area, the slow-down acceleration `a_NOPR` (eq. (5)) and the worst-case time to the collision
//! area `τ_COL` (eq. (6)).
//!
//! All functions are total: they never panic and never return NaN for finite inputs; the cases
//! the paper's closed forms leave undefined (`a = 0`, a car that stops first) are explicit.

/// Result of eq. (3)/(6): the time to cover a distance under constant acceleration.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum Arrival {
    /// The point is reached after this many seconds (≥ 0).
    After(f32),
    /// The car stops (or is stopped) before it reaches the point.
    Never,
}

impl Arrival {
    /// The time, or `None` for [`Arrival::Never`].
    pub fn time(self) -> Option<f32> {
        match self {
            Arrival::After(t) => Some(t),
            Arrival::Never => None,
        }
    }
}

/// Speeds below this are treated as standing still, m/s.
pub const V_STILL: f32 = 1e-3;

/// Time to travel `distance` metres from speed `v` under constant acceleration `a`:
/// `τ = (−v + √(v² + 2a·d)) / a` (eq. (3) with `d = x_S − x̂`, and eq. (6)).
///
/// Computed in the cancellation-free form `τ = 2d / (v + √(v² + 2a·d))`, which also covers
/// `a = 0` (`τ = d/v`). A point already reached (`d ≤ 0`) gives `After(0)`; a car that stops first
/// (`v² + 2a·d < 0`, or `v = 0` with `a ≤ 0`) gives `Never`. Non-finite input gives `Never`.
pub fn time_to_cover(distance: f32, v: f32, a: f32) -> Arrival {
    if !(distance.is_finite() && v.is_finite() && a.is_finite()) {
        return Arrival::Never;
    }
    if distance <= 0.0 {
        return Arrival::After(0.0);
    }
    let v = if v < 0.0 { 0.0 } else { v };
    let disc = v * v + 2.0 * a * distance;
    if disc < 0.0 {
        return Arrival::Never;
    }
    let den = v + libm::sqrtf(disc);
    if den <= V_STILL * 1e-3 {
        return Arrival::Never;
    }
    let t = 2.0 * distance / den;
    if t.is_finite() {
        Arrival::After(t)
    } else {
        Arrival::Never
    }
}

/// Eq. (3): the mean time to intersection of a car at `x_hat` (metres along its route, stop line
/// at 0) with speed `v` and acceleration `a`, towards the central point `x_s` of `S`.
pub fn mti(x_s: f32, x_hat: f32, v: f32, a: f32) -> Arrival {
    time_to_cover(x_s - x_hat, v, a)
}

/// Stopping distance `v² / (2·b)`: the depth of the capture area (Sec. III-A) for a car at
/// speed `v` with braking limit `b > 0`. Inside it, no control action stops the car before the line.
pub fn stopping_distance(v: f32, brake_max: f32) -> f32 {
    let v = if v > 0.0 { v } else { 0.0 };
    if brake_max > 0.0 {
        v * v / (2.0 * brake_max)
    } else {
        f32::INFINITY
    }
}

/// The capture area as a position interval before the stop line: `[−v²/(2b), 0]` along the route.
/// Returns the entry point `x_CA = −v²/(2b)`.
pub fn capture_area_entry(v: f32, brake_max: f32) -> f32 {
    -stopping_distance(v, brake_max)
}

/// True if a car at position `x` (stop line at 0) with speed `v` is inside its capture area.
pub fn in_capture_area(x: f32, v: f32, brake_max: f32) -> bool {
    x >= capture_area_entry(v, brake_max)
}

/// Eq. (5): `a_NOPR = a_PR − 2D / τ_COL²`, the acceleration that moves the car `D` metres back
/// by the time it would reach the collision area. A `τ_COL` that is not positive and finite (the
/// car is at the area, or never reaches it) gives `−brake_max`/`a_PR` respectively. The result is
/// clamped to `[−brake_max, accel_max]`.
pub fn a_nopr(
    a_pr: f32,
    slow_down_m: f32,
    tau_col: Arrival,
    accel_max: f32,
    brake_max: f32,
) -> f32 {
    let a = match tau_col {
        Arrival::Never => a_pr,
        Arrival::After(t) if t > 1e-3 => a_pr - 2.0 * slow_down_m / (t * t),
        Arrival::After(_) => -brake_max,
    };
    clamp(a, -brake_max, accel_max)
}

/// Eq. (6): `τ_COL = (−v + √(v² + 2a_PR(x_COL − x̂_MAX))) / a_PR`, the worst-case time to the
/// entry `x_col` of the collision area from the worst-case (most advanced) position `x_max`.
pub fn tau_col(x_col: f32, x_max: f32, v: f32, a_pr: f32) -> Arrival {
    time_to_cover(x_col - x_max, v, a_pr)
}

/// Deceleration (negative) that stops a car at speed `v` within `distance` metres, clamped to
/// `[−brake_max, 0]`. A car at (or estimated at) rest, or crawling within a metre of the point,
/// holds the brake (`−brake_max`): commanding 0 would let an estimation error creep it forward.
pub fn stop_within(distance: f32, v: f32, brake_max: f32) -> f32 {
    if distance.is_nan() || distance <= 1e-3 || v <= 0.0 || (v < 0.5 && distance < 1.0) {
        return -brake_max;
    }
    clamp(-(v * v) / (2.0 * distance), -brake_max, 0.0)
}

/// Advances `(x, v)` by `dt` seconds under acceleration `a`, never reversing: a braking car
/// stops where `v` reaches 0. The constant-acceleration model shared by the estimator and the
/// simulator.
pub fn advance(x: f32, v: f32, a: f32, dt: f32) -> (f32, f32) {
    let v1 = v + a * dt;
    if v1 >= 0.0 {
        (x + v * dt + 0.5 * a * dt * dt, v1)
    } else if a < 0.0 {
        // stops within the step after v / |a| seconds
        (x + v * v / (2.0 * -a), 0.0)
    } else {
        (x, 0.0)
    }
}

/// Gain of the cruise law, 1/s.
pub const CRUISE_GAIN: f32 = 0.5;
/// Deceleration limit of the cruise law (comfort), m/s².
pub const CRUISE_DECEL: f32 = 1.0;

/// The desired acceleration `a_PR` (eq. (4)). The paper keeps the current acceleration
/// constant; a real car steers to a cruise speed, so ours is the proportional law
/// `a_PR(v) = clamp(k·(v_des − v), −1 m/s², a_max)`.
pub fn cruise_accel(v: f32, cruise_speed: f32, accel_max: f32) -> f32 {
    clamp(CRUISE_GAIN * (cruise_speed - v), -CRUISE_DECEL, accel_max)
}

/// Eq. (3) generalised to the cruise law: the time for a car at speed `v` that follows
/// [`cruise_accel`] (integrated with [`advance`] in steps of `dt`) to cover `distance`. Equals
/// eq. (3) when the law's output is constant. `Never` if not covered within `max_steps`.
pub fn time_to_cover_cruise(
    distance: f32,
    v: f32,
    cruise_speed: f32,
    accel_max: f32,
    dt: f32,
    max_steps: u32,
) -> Arrival {
    if !(distance.is_finite() && v.is_finite() && dt.is_finite()) || dt <= 0.0 {
        return Arrival::Never;
    }
    if distance <= 0.0 {
        return Arrival::After(0.0);
    }
    let (mut x, mut v) = (0.0f32, v.max(0.0));
    for k in 0..max_steps {
        let a = cruise_accel(v, cruise_speed, accel_max);
        let (nx, nv) = advance(x, v, a, dt);
        if nx >= distance {
            // interpolate inside the last step
            let frac = if nx > x {
                (distance - x) / (nx - x)
            } else {
                1.0
            };
            return Arrival::After((k as f32 + frac) * dt);
        }
        x = nx;
        v = nv;
    }
    Arrival::Never
}

/// The least time in which a car at speed `v` can cover `distance` if it accelerates at `a_max`
/// up to `v_cap` and then holds it (a lower bound on [`time_to_cover_cruise`] for any
/// `cruise_speed ≤ v_cap` and `v ≤ v_cap`). 0 for a point already reached; non-finite input or
/// `v_cap ≤ 0` gives 0 (no bound).
pub fn fastest_time(distance: f32, v: f32, v_cap: f32, a_max: f32) -> f32 {
    if !(distance.is_finite() && v.is_finite() && v_cap.is_finite() && a_max.is_finite())
        || distance <= 0.0
        || v_cap <= 0.0
        || a_max <= 0.0
    {
        return 0.0;
    }
    let v = clamp(v, 0.0, v_cap);
    let t_acc = (v_cap - v) / a_max;
    let d_acc = v * t_acc + 0.5 * a_max * t_acc * t_acc;
    if distance <= d_acc {
        return time_to_cover(distance, v, a_max).time().unwrap_or(0.0);
    }
    t_acc + (distance - d_acc) / v_cap
}

/// `min(max(x, lo), hi)`, returning `lo` for NaN.
pub fn clamp(x: f32, lo: f32, hi: f32) -> f32 {
    if x.is_nan() {
        return lo;
    }
    if x < lo {
        lo
    } else if x > hi {
        hi
    } else {
        x
    }
}

/// Where the own car can be, at most: the input of
/// [`crate::alg::timed_clearance::clears_in_time`] and [`crate::alg::own_path::path_clear`].
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Reach {
    /// The most advanced front position the estimate allows, metres past the stop line
    /// (negative before it).
    pub front_m: f32,
    /// The fastest speed the estimate allows, m/s.
    pub speed: f32,
}

impl Reach {
    /// Unknown: no car clears in time (the rule is off for this check).
    pub const UNKNOWN: Reach = Reach {
        front_m: f32::INFINITY,
        speed: f32::INFINITY,
    };

    /// True if both bounds are finite.
    pub fn is_known(&self) -> bool {
        self.front_m.is_finite() && self.speed.is_finite()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f32, b: f32, tol: f32) -> bool {
        (a - b).abs() <= tol
    }

    #[test]
    fn mti_matches_eq3_in_closed_form() {
        // d = 100, v = 10, a = 1: (-10 + sqrt(100 + 200)) / 1 = 7.3205
        let t = mti(3.5, -96.5, 10.0, 1.0).time().unwrap();
        assert!(close(t, -10.0 + 300f32.sqrt(), 1e-4), "{t}");
        // a = 0: d / v
        assert_eq!(mti(0.0, -50.0, 10.0, 0.0), Arrival::After(5.0));
        // braking but reaching: d = 10, v = 10, a = -2: disc = 60
        let t = mti(0.0, -10.0, 10.0, -2.0).time().unwrap();
        assert!(close(t, (-10.0 + 60f32.sqrt()) / -2.0, 1e-4), "{t}");
        // from rest with a > 0: sqrt(2d/a)
        let t = mti(0.0, -8.0, 0.0, 4.0).time().unwrap();
        assert!(close(t, 2.0, 1e-5));
    }

    #[test]
    fn a_car_that_stops_before_never_arrives() {
        // v = 10, a = -6: stops after 8.33 m < 20 m
        assert_eq!(mti(0.0, -20.0, 10.0, -6.0), Arrival::Never);
        assert_eq!(mti(0.0, -20.0, 0.0, 0.0), Arrival::Never);
        assert_eq!(mti(0.0, -20.0, 0.0, -1.0), Arrival::Never);
        assert_eq!(mti(0.0, -20.0, f32::NAN, 1.0), Arrival::Never);
        assert_eq!(mti(0.0, 5.0, 3.0, 1.0), Arrival::After(0.0));
    }

    #[test]
    fn capture_area_is_the_braking_distance() {
        assert!(close(stopping_distance(12.0, 6.0), 12.0, 1e-6));
        assert!(in_capture_area(-11.9, 12.0, 6.0));
        assert!(!in_capture_area(-12.1, 12.0, 6.0));
        assert!(!in_capture_area(-0.1, 0.0, 6.0));
    }

    #[test]
    fn a_nopr_is_eq5_and_moves_the_car_back_by_d() {
        let a_pr = 0.0;
        let v = 10.0;
        let d_col = 50.0;
        let tcol = tau_col(0.0, -d_col, v, a_pr);
        assert_eq!(tcol, Arrival::After(5.0));
        let a = a_nopr(a_pr, 5.0, tcol, 2.0, 6.0);
        assert!(close(a, -2.0 * 5.0 / 25.0, 1e-6));
        // displacement lost after tau_col: -1/2 * a * t^2 = D
        assert!(close(-0.5 * a * 25.0, 5.0, 1e-5));
        assert_eq!(a_nopr(1.0, 5.0, Arrival::After(0.0), 2.0, 6.0), -6.0);
        assert_eq!(a_nopr(1.0, 5.0, Arrival::Never, 2.0, 6.0), 1.0);
        assert_eq!(a_nopr(1.0, 1e6, Arrival::After(1.0), 2.0, 6.0), -6.0);
    }

    #[test]
    fn cruise_time_equals_eq3_at_constant_speed_and_from_rest() {
        // at cruise speed the law is a = 0: eq. (3) with a = 0
        let t = time_to_cover_cruise(120.0, 12.0, 12.0, 2.0, 0.1, 10_000)
            .time()
            .unwrap();
        assert!(close(t, 10.0, 1e-3), "{t}");
        // from rest the law saturates at a_max for a while: eq. (3) with a = a_max
        let t = time_to_cover_cruise(4.0, 0.0, 12.0, 2.0, 0.1, 10_000)
            .time()
            .unwrap();
        assert!(
            close(t, time_to_cover(4.0, 0.0, 2.0).time().unwrap(), 0.05),
            "{t}"
        );
        assert_eq!(
            time_to_cover_cruise(1e9, 12.0, 12.0, 2.0, 0.1, 10),
            Arrival::Never
        );
        assert_eq!(
            time_to_cover_cruise(-1.0, 12.0, 12.0, 2.0, 0.1, 10),
            Arrival::After(0.0)
        );
    }

    #[test]
    fn advance_and_stop_within() {
        let (x, v) = advance(0.0, 10.0, -6.0, 0.1);
        assert!(close(x, 0.97, 1e-5) && close(v, 9.4, 1e-5));
        let (x, v) = advance(0.0, 0.3, -6.0, 0.1);
        assert!(close(x, 0.0075, 1e-6) && v == 0.0);
        let a = stop_within(10.0, 10.0, 6.0);
        assert!(close(a, -5.0, 1e-6));
        assert_eq!(stop_within(0.0, 10.0, 6.0), -6.0);
        assert_eq!(stop_within(5.0, 0.0, 6.0), -6.0);
        assert_eq!(stop_within(0.5, 0.05, 6.0), -6.0);
        assert_eq!(clamp(f32::NAN, -1.0, 1.0), -1.0);
    }
}
