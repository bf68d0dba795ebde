//! Protocol parameters: `T, F, ε, τ_TH, D, R` of the paper, the car's dynamics and sensing they
//! depend on, our tuning, and the rules ([`Rules`]).
//!
//! The list lives in one place, [`with_params!`](crate::with_params): each field with its
//! group, type, default and allowed range, and where a scenario sets it. [`Params`], its groups,
//! [`Params::validate`] and the simulator's scenario overrides are generated from it; adding a
//! constant is one entry there. [`Params::validate`] runs in [`crate::Controller::new`], so a
//! controller never runs with a NaN, a negative limit or an out-of-range tolerance.
//!
//! The groups are plain structs in the order of the list, so the postcard encoding of
//! [`Params`] (conformance vectors, the ECU link's `Start`) is that of the fields in a row.

use crate::rules::{Rules, RulesError};
use core::fmt;
use serde::{Deserialize, Serialize};

/// Calls `$callback!` with the list of parameters, by group: for each group its doc comment,
/// its field in [`Params`] and its type; for each parameter its doc comment, name, type,
/// default, allowed range (`in [lo, hi]`, both inclusive) and where a scenario takes it from
/// (`scenario`: its `[params]` table; `sensors`: its `[sensors]` table). The one place to add a
/// parameter. Tokens after the callback's name are passed on before the list.
#[macro_export]
macro_rules! with_params {
    ($callback:ident $($pass:tt)*) => {
        $callback! {
            $($pass)*
            /// What the paper fixes (Sec. III, and the values of Sec. V where it gives them).
            paper: Paper {
                /// `T`: slot length in seconds (Sec. III-A).
                slot_s: f32 = 0.1, in [1e-3, 10.0], scenario;
                /// `F`: failures tolerated before falling back to SD (Sec. III-B); `f > F`
                /// falls back.
                max_failures: u16 = 30, in [0, 10_000], scenario;
                /// `ε`: tolerance of the send-ENTER condition, eq. (2).
                epsilon: f32 = 1e-9, in [1e-30, 0.5], scenario;
                /// `τ_TH`: MTI separation below which two conflicting cars may collide
                /// (Sec. III-C), seconds.
                tau_th_s: f32 = 2.5, in [0.0, 600.0], scenario;
                /// `D`: displacement a car without priority gives up, eq. (5), metres.
                slow_down_m: f32 = 10.5, in [0.0, 1000.0], scenario;
                /// `R`: V2V communication range, metres; sets `t_j = ⌈R/(vT)⌉` and who competes.
                range_m: f32 = 150.0, in [1.0, 10_000.0], scenario;
            }
            /// The car and the lane it drives in: dynamics and size (all cars have equal size,
            /// Sec. III-A).
            vehicle: Vehicle {
                /// Largest acceleration, m/s² (> 0).
                accel_max: f32 = 2.0, in [0.05, 20.0], scenario;
                /// Largest braking deceleration (a positive number), m/s²; it sets the capture
                /// area.
                brake_max: f32 = 6.0, in [1.0, 20.0], scenario;
                /// Desired cruise speed, m/s; the desired acceleration `a_PR` steers towards it.
                cruise_speed: f32 = 12.0, in [0.5, 100.0], scenario;
                /// Width of a lane and side of a subsection of the paper's cross, metres.
                lane_width_m: f32 = 3.5, in [0.5, 20.0], scenario;
                /// Car length, metres.
                car_length_m: f32 = 4.5, in [0.1, 50.0], scenario;
            }
            /// What the car's own sensors and its estimator assume.
            sensing: Sensing {
                /// Standard deviation of the own-position measurement, metres.
                sigma_pos_m: f32 = 0.5, in [1e-4, 100.0], sensors;
                /// Standard deviation of the own-velocity measurement, m/s.
                sigma_vel: f32 = 0.1, in [1e-4, 100.0], sensors;
                /// Standard deviation of the own-acceleration measurement, m/s².
                sigma_acc: f32 = 0.2, in [1e-4, 100.0], sensors;
                /// Power spectral density of the jerk driving the Kalman process model, m²/s⁵.
                jerk_psd: f32 = 0.5, in [1e-6, 1e4], scenario;
                /// Margin added to sensed positions of other cars (their sensing error), metres.
                sense_margin_m: f32 = 2.0, in [0.0, 100.0], scenario;
            }
            /// Our tuning of what the paper leaves open.
            tuning: Tuning {
                /// Slots added to the expected exit time before a waiting car gives up
                /// (`docs/DESIGN.md` §3.4).
                exit_margin_slots: u16 = 30, in [0, u16::MAX], scenario;
                /// Gap kept to the stop line when stopping, metres.
                stop_gap_m: f32 = 0.5, in [0.0, 20.0], scenario;
                /// Largest look-ahead `t_j` in slots (caps `⌈R/(vT)⌉` for a slow car).
                tj_max_slots: u32 = 3000, in [1, u32::MAX], scenario;
            }
        }
    };
}

/// Defines the groups, [`Params`], its `Default` and [`Params::validate`] from the list.
macro_rules! define_params {
    ($(
        $(#[$gdoc:meta])*
        $group:ident : $Group:ident {
            $(
                $(#[$doc:meta])*
                $field:ident : $ty:ty = $default:expr, in [$lo:expr, $hi:expr], $source:ident;
            )*
        }
    )*) => {
        $(
            $(#[$gdoc])*
            #[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
            #[cfg_attr(feature = "defmt", derive(defmt::Format))]
            pub struct $Group {
                $( $(#[$doc])* pub $field: $ty, )*
            }

            impl Default for $Group {
                fn default() -> Self {
                    $Group { $( $field: $default, )* }
                }
            }
        )*

        /// Every constant the protocol needs, by group. Defaults follow the paper where it
        /// gives a value (`T = 100 ms`, `ε = 1e-9`, `F = 30` in Sec. V) and ordinary
        /// passenger-car dynamics otherwise.
        #[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
        #[cfg_attr(feature = "defmt", derive(defmt::Format))]
        pub struct Params {
            $( $(#[$gdoc])* pub $group: $Group, )*
            /// The rules of ours, each a departure from the paper ([`Rules`]; all on by
            /// default, all off in [`Params::paper`]).
            pub rules: Rules,
        }

        impl Default for Params {
            fn default() -> Self {
                Params {
                    $( $group: $Group::default(), )*
                    rules: Rules::DEFAULT,
                }
            }
        }

        impl Params {
            /// Bound on the postcard encoding of a [`Params`]: each field's widest encoding
            /// (an `f32` 4 B, a `u16` varint 3 B, a `u32` varint 5 B) and one `bool` per rule.
            pub const ENCODED_MAX: usize =
                0 $( $( + <$ty as Value>::ENCODED_MAX )* )* + crate::rules::Rule::ALL.len();

            /// Checks every field against its range in [`with_params!`](crate::with_params)
            /// (wide, but excluding values that break the arithmetic), and the rules'
            /// dependencies; the error names the first bad field.
            pub fn validate(&self) -> Result<(), ParamsError> {
                self.rules.validate().map_err(ParamsError::Rules)?;
                $( $( check(stringify!($field), self.$group.$field, $lo, $hi)?; )* )*
                Ok(())
            }
        }
    };
}

with_params!(define_params);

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

    /// These parameters with `F = max_failures`, the constant the checks and sweeps vary.
    pub fn with_max_failures(mut self, max_failures: u16) -> Params {
        self.paper.max_failures = max_failures;
        self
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

/// A parameter's value type: ordered, and finite or not.
trait Value: PartialOrd + Copy {
    /// The widest postcard encoding of a value.
    const ENCODED_MAX: usize;
    fn is_finite(self) -> bool;
}

impl Value for f32 {
    const ENCODED_MAX: usize = 4;
    fn is_finite(self) -> bool {
        f32::is_finite(self)
    }
}

impl Value for u16 {
    const ENCODED_MAX: usize = 3;
    fn is_finite(self) -> bool {
        true
    }
}

impl Value for u32 {
    const ENCODED_MAX: usize = 5;
    fn is_finite(self) -> bool {
        true
    }
}

fn check<T: Value>(name: &'static str, v: T, lo: T, hi: T) -> Result<(), ParamsError> {
    if !v.is_finite() {
        return Err(ParamsError::NonFinite(name));
    }
    if v < lo || v > hi {
        return Err(ParamsError::OutOfRange(name));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// docs/MEMORY.md: four groups padded each, and the rules.
    #[test]
    fn params_have_a_fixed_size() {
        assert_eq!(core::mem::size_of::<Params>(), 92);
    }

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
            (
                |p| p.paper.slot_s = f32::NAN,
                ParamsError::NonFinite("slot_s"),
            ),
            (|p| p.paper.slot_s = 0.0, ParamsError::OutOfRange("slot_s")),
            (
                |p| p.paper.epsilon = 0.0,
                ParamsError::OutOfRange("epsilon"),
            ),
            (
                |p| p.paper.epsilon = 0.9,
                ParamsError::OutOfRange("epsilon"),
            ),
            (
                |p| p.vehicle.brake_max = -1.0,
                ParamsError::OutOfRange("brake_max"),
            ),
            (
                |p| p.paper.tau_th_s = f32::INFINITY,
                ParamsError::NonFinite("tau_th_s"),
            ),
            (
                |p| p.paper.max_failures = 20_000,
                ParamsError::OutOfRange("max_failures"),
            ),
            (
                |p| p.tuning.tj_max_slots = 0,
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
