//! Protocol parameters: `T, F, ε, τ_TH, D, R` of the paper and the car dynamics they depend on.
//!
//! [`Params::validate`] runs in [`crate::Controller::new`], so a controller never runs with a
//! NaN, a negative limit or an out-of-range tolerance.

use crate::rules::{Rules, RulesError};
use core::fmt;
use serde::{Deserialize, Serialize};

/// Every constant the protocol needs. Defaults follow the paper where it gives a value
/// (`T = 100 ms`, `ε = 1e-9`, `F = 30` in Sec. V) and ordinary passenger-car dynamics otherwise.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Params {
    /// `T`: slot length in seconds (Sec. III-A).
    pub slot_s: f32,
    /// `F`: failures tolerated before falling back to SD (Sec. III-B); `f > F` falls back.
    pub max_failures: u16,
    /// `ε`: tolerance of the send-ENTER condition, eq. (2).
    pub epsilon: f32,
    /// `τ_TH`: MTI separation below which two conflicting cars may collide (Sec. III-C), seconds.
    pub tau_th_s: f32,
    /// `D`: displacement a car without priority gives up, eq. (5), metres.
    pub slow_down_m: f32,
    /// `R`: V2V communication range, metres; sets `t_j = ⌈R/(vT)⌉` and who competes.
    pub range_m: f32,
    /// Largest acceleration, m/s² (> 0).
    pub accel_max: f32,
    /// Largest braking deceleration (a positive number), m/s²; it sets the capture area.
    pub brake_max: f32,
    /// Desired cruise speed, m/s; the desired acceleration `a_PR` steers towards it.
    pub cruise_speed: f32,
    /// Width of a lane and side of a subsection, metres.
    pub lane_width_m: f32,
    /// Car length, metres (all cars have equal size, Sec. III-A).
    pub car_length_m: f32,
    /// Standard deviation of the own-position measurement, metres.
    pub sigma_pos_m: f32,
    /// Standard deviation of the own-velocity measurement, m/s.
    pub sigma_vel: f32,
    /// Standard deviation of the own-acceleration measurement, m/s².
    pub sigma_acc: f32,
    /// Power spectral density of the jerk driving the Kalman process model, m²/s⁵.
    pub jerk_psd: f32,
    /// Margin added to sensed positions of other cars (their sensing error), metres.
    pub sense_margin_m: f32,
    /// Slots added to the expected exit time before a waiting car gives up (`docs/DESIGN.md` §3.4).
    pub exit_margin_slots: u16,
    /// Gap kept to the stop line when stopping, metres.
    pub stop_gap_m: f32,
    /// Largest look-ahead `t_j` in slots (caps `⌈R/(vT)⌉` for a slow car).
    pub tj_max_slots: u32,
    /// The rules of ours, each a departure from the paper ([`Rules`]; all on by default, all
    /// off in [`Params::paper`]).
    pub rules: Rules,
}

impl Default for Params {
    fn default() -> Self {
        Params {
            slot_s: 0.1,
            max_failures: 30,
            epsilon: 1e-9,
            tau_th_s: 2.5,
            slow_down_m: 10.5,
            range_m: 150.0,
            accel_max: 2.0,
            brake_max: 6.0,
            cruise_speed: 12.0,
            lane_width_m: 3.5,
            car_length_m: 4.5,
            sigma_pos_m: 0.5,
            sigma_vel: 0.1,
            sigma_acc: 0.2,
            jerk_psd: 0.5,
            sense_margin_m: 2.0,
            exit_margin_slots: 30,
            stop_gap_m: 0.5,
            tj_max_slots: 3000,
            rules: Rules::DEFAULT,
        }
    }
}

impl Params {
    /// The defaults with unsigned frames ([`Rules::signed_frames`] off): what a driver without
    /// keys must run (the ECU link carries none; [`crate::Controller::step`] signs nothing), and
    /// what a host tool uses where signatures are not what it is about — without an adversary a
    /// signature changes no decision on a genuine frame (`docs/PROTOCOL.md` §14).
    pub fn unsigned() -> Params {
        Params {
            rules: Rules {
                signed_frames: false,
                ..Rules::DEFAULT
            },
            ..Params::default()
        }
    }

    /// The paper's model exactly: the defaults with every departure of ours switched off (the
    /// ACK linger, mixed traffic, the sensor cross-checks, content-bound ACKs, signed frames, route-aware SD, the SD-only light, the `τ_MTI` plausibility check, timed clearance, yield to SD and car following along the path). The worked cases of Fig. 6, the `t_EN` table and
    /// `ftic-sim paper` are reproduced in this mode.
    pub fn paper() -> Params {
        Params {
            rules: Rules::PAPER,
            ..Params::default()
        }
    }
}

/// Why a [`Params`] is rejected; names the field.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum ParamsError {
    /// The field is NaN or infinite.
    NonFinite(&'static str),
    /// The field is outside its allowed range.
    OutOfRange(&'static str),
    /// A rule is on without the rule it needs ([`Rules::validate`]).
    Rules(RulesError),
}

impl fmt::Display for ParamsError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ParamsError::NonFinite(n) => write!(f, "parameter `{n}` is not finite"),
            ParamsError::OutOfRange(n) => write!(f, "parameter `{n}` is out of range"),
            ParamsError::Rules(e) => write!(f, "parameter `rules`: {e}"),
        }
    }
}

impl core::error::Error for ParamsError {}

fn check(name: &'static str, v: f32, lo: f32, hi: f32) -> Result<(), ParamsError> {
    if !v.is_finite() {
        return Err(ParamsError::NonFinite(name));
    }
    if v < lo || v > hi {
        return Err(ParamsError::OutOfRange(name));
    }
    Ok(())
}

impl Params {
    /// Checks every field; the ranges are wide but exclude values that break the arithmetic.
    pub fn validate(&self) -> Result<(), ParamsError> {
        self.rules.validate().map_err(ParamsError::Rules)?;
        check("slot_s", self.slot_s, 1e-3, 10.0)?;
        if self.max_failures > 10_000 {
            return Err(ParamsError::OutOfRange("max_failures"));
        }
        check("epsilon", self.epsilon, 1e-30, 0.5)?;
        if self.epsilon <= 0.0 {
            return Err(ParamsError::OutOfRange("epsilon"));
        }
        check("tau_th_s", self.tau_th_s, 0.0, 600.0)?;
        check("slow_down_m", self.slow_down_m, 0.0, 1000.0)?;
        check("range_m", self.range_m, 1.0, 10_000.0)?;
        check("accel_max", self.accel_max, 0.05, 20.0)?;
        check("brake_max", self.brake_max, 1.0, 20.0)?;
        check("cruise_speed", self.cruise_speed, 0.5, 100.0)?;
        check("lane_width_m", self.lane_width_m, 0.5, 20.0)?;
        check("car_length_m", self.car_length_m, 0.1, 50.0)?;
        check("sigma_pos_m", self.sigma_pos_m, 1e-4, 100.0)?;
        check("sigma_vel", self.sigma_vel, 1e-4, 100.0)?;
        check("sigma_acc", self.sigma_acc, 1e-4, 100.0)?;
        check("jerk_psd", self.jerk_psd, 1e-6, 1e4)?;
        check("sense_margin_m", self.sense_margin_m, 0.0, 100.0)?;
        check("stop_gap_m", self.stop_gap_m, 0.0, 20.0)?;
        if self.tj_max_slots == 0 {
            return Err(ParamsError::OutOfRange("tj_max_slots"));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_is_valid() {
        Params::default().validate().unwrap();
        Params::paper().validate().unwrap();
    }

    #[test]
    fn a_rule_without_the_rule_it_needs_is_rejected() {
        let p = Params {
            rules: Rules {
                mixed_traffic: false,
                ..Rules::DEFAULT
            },
            ..Params::default()
        };
        assert_eq!(
            p.validate(),
            Err(ParamsError::Rules(RulesError {
                rule: crate::rules::Rule::SdOnlyLight,
                needs: crate::rules::Rule::MixedTraffic
            }))
        );
    }

    #[test]
    fn each_bad_field_is_named() {
        type Case = (fn(&mut Params), ParamsError);
        let cases: [Case; 8] = [
            (|p| p.slot_s = f32::NAN, ParamsError::NonFinite("slot_s")),
            (|p| p.slot_s = 0.0, ParamsError::OutOfRange("slot_s")),
            (|p| p.epsilon = 0.0, ParamsError::OutOfRange("epsilon")),
            (|p| p.epsilon = 0.9, ParamsError::OutOfRange("epsilon")),
            (|p| p.brake_max = -1.0, ParamsError::OutOfRange("brake_max")),
            (
                |p| p.tau_th_s = f32::INFINITY,
                ParamsError::NonFinite("tau_th_s"),
            ),
            (
                |p| p.max_failures = 20_000,
                ParamsError::OutOfRange("max_failures"),
            ),
            (
                |p| p.tj_max_slots = 0,
                ParamsError::OutOfRange("tj_max_slots"),
            ),
        ];
        for (set, err) in cases {
            let mut p = Params::default();
            set(&mut p);
            assert_eq!(p.validate(), Err(err));
        }
    }
}
