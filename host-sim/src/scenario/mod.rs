//! Scenario files (TOML): parameters, seed, channel model, sensors and cars, validated with
//! errors that name the offending field; and the built-in scenarios of the paper's Fig. 6.

pub mod demand;
pub mod fault_injection;
pub mod lanes;
pub(crate) mod map_cache;
pub mod queues;
pub mod seeded;
pub mod source;
pub mod traffic;

use crate::air::radio::{Burst, ChannelConfig};
use crate::car::clock::ClockFault;
use crate::car::human::Driver;
pub use crate::error::ScenarioError;
use crate::junction::Map;
use crate::security::keys::CertStatus;
use crate::senses::sensor_faults::SensorFault;
use crate::senses::sensors::SensorConfig;
use ftic_core::{Params, Route, Rule};
use serde::{Deserialize, Serialize};

/// Largest start distance of a car, metres: far beyond any sensing or radio range, and exact in
/// the core's `f32` to well under a millimetre.
pub const MAX_DISTANCE_M: f64 = 10_000.0;
/// Largest start speed of a car, m/s (360 km/h; the core's cruise speed is at most 100 m/s).
pub const MAX_SPEED: f64 = 100.0;

/// One car of a scenario.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct CarConfig {
    /// V2V UID.
    pub uid: u32,
    /// Incoming lane number: on the paper's cross `k` of `H_kR` (1..=4); on another junction
    /// the lane's place in its precedence order, from 1 (`ftic-sim junction` lists them). 0 (or
    /// left out) when `from` names the lane.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub clane: u8,
    /// Outgoing lane number: on the paper's cross `l` of `H_lL` (1..=4, `l ≠ k`); elsewhere the
    /// lane's place among the outgoing lanes, from 1. 0 (or left out) when `to` names the lane.
    #[serde(default, skip_serializing_if = "is_zero")]
    pub nlane: u8,
    /// The incoming lane by its name in the junction's description (SUMO's lane id, the
    /// junction file's name; `H1R` on the paper's cross), instead of `clane`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub from: Option<String>,
    /// The outgoing lane by its name, instead of `nlane`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub to: Option<String>,
    /// Distance of the car's front to its stop line when it appears, metres (> 0).
    pub distance_m: f64,
    /// Speed when it appears, m/s (≥ 0).
    pub speed: f64,
    /// Slot in which it appears (≥ 1).
    #[serde(default = "one")]
    pub arrival_slot: u32,
    /// Who drives it: `"v2v"` (an `ftic-core` controller, the default) or a human model
    /// without V2V, `"constant"`, `"stop-go"` or `"gap"` ([`crate::car::human`]).
    #[serde(default, skip_serializing_if = "Driver::is_v2v")]
    pub driver: Driver,
    /// A fault of its slot clock ([`crate::car::clock`]); none by default. A table such as
    /// `clock = { kind = "step-back", at = 60, by = 10 }`.
    #[serde(default, skip_serializing_if = "ClockFault::is_none")]
    pub clock: ClockFault,
    /// A fault of its sensors for other cars ([`crate::senses::sensor_faults`]); none by default. A
    /// table such as `sensor_fault = { kind = "miss", p = 0.2 }`.
    #[serde(default, skip_serializing_if = "SensorFault::is_none")]
    pub sensor_fault: SensorFault,
    /// Its certificate, with signed frames ([`crate::security::keys::CertStatus`]); valid by default. A
    /// table such as `certificate = { status = "expires", at_s = 20 }` or `{ status = "revoked" }`.
    #[serde(default, skip_serializing_if = "CertStatus::is_valid")]
    pub certificate: CertStatus,
    /// It holds another map of the junction than the others: the same geometry, another
    /// description digest (a map not updated). Its frames and the others' are ignored by each
    /// other (`Event::OtherJunction`), so it never agrees with them and they all decide by SD;
    /// `false` by default.
    #[serde(default, skip_serializing_if = "is_false")]
    pub other_map: bool,
}

fn is_false(b: &bool) -> bool {
    !*b
}

fn is_zero(n: &u8) -> bool {
    *n == 0
}

impl CarConfig {
    /// [`CarConfig::new`] for the car driving `route`.
    pub fn on_route(uid: u32, route: Route, distance_m: f64, speed: f64) -> CarConfig {
        let (clane, nlane) = (route.clane().index() + 1, route.nlane().index() + 1);
        CarConfig::new(uid, clane, nlane, distance_m, speed)
    }

    /// A connected car with a perfect clock, appearing in slot 1.
    pub fn new(uid: u32, clane: u8, nlane: u8, distance_m: f64, speed: f64) -> CarConfig {
        CarConfig {
            uid,
            clane,
            nlane,
            from: None,
            to: None,
            distance_m,
            speed,
            arrival_slot: 1,
            driver: Driver::V2v,
            clock: ClockFault::None,
            sensor_fault: SensorFault::None,
            other_map: false,
            certificate: CertStatus::Valid,
        }
    }
}

fn one() -> u32 {
    1
}

fn default_name() -> String {
    "scenario".into()
}

fn default_seed() -> u64 {
    1
}

fn default_max_slots() -> u32 {
    1200
}

/// Defines [`ParamsOverride`] from the core's lists of parameters ([`ftic_core::with_params!`])
/// and rules ([`ftic_core::with_rules!`]): one optional value per parameter, one optional
/// switch per rule. Nothing is mirrored by hand.
macro_rules! params_override {
    (
        { $(
            $(#[$gdoc:meta])*
            $group:ident : $Group:ident {
                $(
                    $(#[$doc:meta])*
                    $field:ident : $ty:ty = $default:expr, in [$lo:expr, $hi:expr], $source:ident;
                )*
            }
        )* }
        $( $(#[$rdoc:meta])* $rule:ident : $variant:ident $(requires $needs:ident)? ),* $(,)?
    ) => {
        /// Overrides of the core [`Params`] (the `[params]` table); every field optional. The
        /// own sensors' σ come from `[sensors]` and are refused here. A rule switched off also
        /// switches off the rules that need it ([`ftic_core::Rules::without`]) unless the
        /// override names them; a rule switched on without one it needs is an error
        /// ([`Scenario::validate`]).
        #[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
        #[serde(deny_unknown_fields)]
        pub struct ParamsOverride {
            $( $(
                #[doc = concat!("[`ftic_core::params::", stringify!($Group), "::",
                    stringify!($field), "`]")]
                pub $field: Option<$ty>,
            )* )*
            $(
                #[doc = concat!("The rule [`ftic_core::Rules::", stringify!($rule), "`] on or off.")]
                pub $rule: Option<bool>,
            )*
            /// The paper's model exactly: every departure of ours off ([`Params::paper`]) before
            /// the other overrides apply.
            pub paper_mode: Option<bool>,
        }

        impl ParamsOverride {
            /// The override of `rule`, if any.
            pub fn rule(&self, rule: Rule) -> Option<bool> {
                match rule { $( Rule::$variant => self.$rule, )* }
            }

            /// Sets the override of `rule`.
            pub fn set_rule(&mut self, rule: Rule, on: Option<bool>) {
                match rule { $( Rule::$variant => self.$rule = on, )* }
            }

            /// Sets the overridden values on `p`, and the own sensors' σ from `sensors`.
            fn set_values(&self, p: &mut Params, sensors: &SensorConfig) {
                $( $(
                    if let Some(v) = override_source!($source, self, sensors, $field) {
                        p.$group.$field = v;
                    }
                )* )*
            }

            /// The first parameter set here that a scenario takes from another table.
            fn misplaced(&self) -> Option<(&'static str, &'static str)> {
                $( $(
                    if !override_settable!($source) && self.$field.is_some() {
                        return Some((stringify!($field), stringify!($source)));
                    }
                )* )*
                None
            }
        }
    };
}

/// Where a parameter's value comes from: the `[params]` override, or `[sensors]` (σ at least
/// 1 mm, the core's lower bound with a margin).
macro_rules! override_source {
    (scenario, $o:expr, $sensors:expr, $field:ident) => {
        $o.$field
    };
    (sensors, $o:expr, $sensors:expr, $field:ident) => {
        Some($sensors.$field.max(1e-3) as f32)
    };
}

/// Whether `[params]` may set a parameter of this source.
macro_rules! override_settable {
    (scenario) => {
        true
    };
    (sensors) => {
        false
    };
}

macro_rules! params_override_with_rules {
    ($($params:tt)*) => {
        ftic_core::with_rules!(params_override { $($params)* });
    };
}

ftic_core::with_params!(params_override_with_rules);

impl ParamsOverride {
    /// True in the paper mode ([`ParamsOverride::paper_mode`]).
    pub fn is_paper_mode(&self) -> bool {
        self.paper_mode == Some(true)
    }

    /// The core parameters with these overrides (sensor noise comes from `sensors`).
    pub fn apply(&self, sensors: &SensorConfig) -> Params {
        let mut p = if self.is_paper_mode() {
            Params::paper()
        } else {
            Params::default()
        };
        self.set_values(&mut p, sensors);
        for rule in Rule::ALL {
            if self.rule(rule) == Some(false) {
                p.rules = p.rules.without(rule);
            }
        }
        for rule in Rule::ALL {
            if self.rule(rule) == Some(true) {
                p.rules.set(rule, true);
            }
        }
        p
    }

    /// A parameter that `[params]` must not set, with the table that sets it.
    pub fn check_tables(&self) -> Result<(), ScenarioError> {
        match self.misplaced() {
            Some((field, table)) => Err(err(
                format!("params.{field}"),
                format!("set in [{table}] ({table}.{field}), not in [params]"),
            )),
            None => Ok(()),
        }
    }
}

/// A whole scenario.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Scenario {
    /// Name used in reports (`scenario` if the file gives none).
    #[serde(default = "default_name")]
    pub name: String,
    /// Free text.
    #[serde(default)]
    pub description: String,
    /// Seed of every random draw of the run.
    #[serde(default = "default_seed")]
    pub seed: u64,
    /// Slots to simulate; a car that has not left the intersection by then violates liveness.
    #[serde(default = "default_max_slots")]
    pub max_slots: u32,
    /// Core parameter overrides.
    #[serde(default)]
    pub params: ParamsOverride,
    /// Sensor noise and range.
    #[serde(default)]
    pub sensors: SensorConfig,
    /// Radio channel model.
    #[serde(default)]
    pub channel: ChannelConfig,
    /// The junction the cars drive through: a built-in name (`ftic-sim list`), a SUMO network
    /// (`*.net.xml`, its only junction of more than two arms, or `NET.net.xml#ID` for junction
    /// `ID`) or a junction file (TOML), a path read from the working directory; the paper's cross
    /// if left out.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub junction: Option<String>,
    /// The cars.
    pub cars: Vec<CarConfig>,
    /// A radio adversary injecting forged frames ([`crate::air::adversary`]), if any.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub adversary: Option<crate::air::adversary::AdversaryConfig>,
}

fn err(field: impl Into<String>, message: impl Into<String>) -> ScenarioError {
    ScenarioError {
        field: field.into(),
        message: message.into(),
    }
}

fn finite_nonneg(field: String, v: f64) -> Result<(), ScenarioError> {
    if !v.is_finite() {
        return Err(err(field, "must be a finite number"));
    }
    if v < 0.0 {
        return Err(err(field, "must not be negative"));
    }
    Ok(())
}

impl Scenario {
    /// Parses and validates TOML text. A field that does not parse is named by its path
    /// (`cars[0].certificate.at_s`; a missing or unknown field by its table's path and its
    /// name), a value that parses but cannot work by [`Scenario::validate`].
    pub fn from_toml(text: &str) -> Result<Scenario, ScenarioError> {
        let de = toml::Deserializer::new(text);
        let s: Scenario = serde_path_to_error::deserialize(de).map_err(|e| {
            let (field, msg) = crate::error::toml_field(&e);
            err(field, msg)
        })?;
        s.validate()?;
        Ok(s)
    }

    /// Serializes to TOML; fails for what TOML cannot hold (a seed above `i64::MAX`).
    pub fn to_toml(&self) -> Result<String, ScenarioError> {
        toml::to_string(self).map_err(|e| err("toml", e.to_string()))
    }

    /// Checks every field against the scenario's junction; the first problem is returned.
    pub fn validate(&self) -> Result<(), ScenarioError> {
        self.validate_on(&*self.map()?)
    }

    /// Checks every field, the cars' lanes against `map`; the first problem is returned.
    pub fn validate_on(&self, map: &Map) -> Result<(), ScenarioError> {
        self.params.check_tables()?;
        if self.cars.is_empty() {
            return Err(err("cars", "at least one car is needed"));
        }
        if self.max_slots == 0 || self.max_slots > 10_000_000 {
            return Err(err("max_slots", "must be in 1..=10000000"));
        }
        let mut uids = std::collections::BTreeSet::new();
        for (i, c) in self.cars.iter().enumerate() {
            let f = |name: &str| format!("cars[{i}].{name}");
            if !uids.insert(c.uid) {
                return Err(err(f("uid"), format!("duplicate uid {}", c.uid)));
            }
            lanes::movement(map, c).map_err(|(field, message)| err(f(field), message))?;
            finite_nonneg(f("distance_m"), c.distance_m)?;
            if c.distance_m <= 0.0 {
                return Err(err(
                    f("distance_m"),
                    "must be positive (cars start before the stop line)",
                ));
            }
            if c.distance_m > MAX_DISTANCE_M {
                return Err(err(
                    f("distance_m"),
                    format!("must be at most {MAX_DISTANCE_M} m (the core computes in f32)"),
                ));
            }
            finite_nonneg(f("speed"), c.speed)?;
            if c.speed > MAX_SPEED {
                return Err(err(f("speed"), format!("must be at most {MAX_SPEED} m/s")));
            }
            if c.arrival_slot == 0 {
                return Err(err(f("arrival_slot"), "slots start at 1"));
            }
            if c.arrival_slot > self.max_slots {
                return Err(err(
                    f("arrival_slot"),
                    format!(
                        "slot {} is after the run's last slot (max_slots = {})",
                        c.arrival_slot, self.max_slots
                    ),
                ));
            }
            c.clock
                .validate()
                .map_err(|e| err(f("clock"), e.to_string()))?;
            c.sensor_fault
                .validate()
                .map_err(|e| err(f("sensor_fault"), e.to_string()))?;
            let lanes = map.junction.incoming().len();
            if let SensorFault::Blind { arm } = c.sensor_fault {
                if usize::from(arm) > lanes {
                    return Err(err(
                        f("sensor_fault.arm"),
                        format!("unknown lane {arm} (lanes are 1..={lanes} on {})", map.name),
                    ));
                }
            }
            if !c.driver.is_connected() && c.clock != ClockFault::None {
                return Err(err(f("clock"), "a car without V2V has no slot clock"));
            }
        }
        self.sensors.validate()?;
        self.channel.validate(&uids)?;
        self.params().validate().map_err(|e| {
            let name = match e {
                ftic_core::ParamsError::NonFinite(n) | ftic_core::ParamsError::OutOfRange(n) => n,
                // the rule switched on without the one it needs
                ftic_core::ParamsError::Rules(r) => r.rule.name(),
            };
            err(format!("params.{name}"), e.to_string())
        })?;
        self.validate_sight()
    }

    /// The sensors against the dynamics: the horizon must reach every car a rule must act on —
    /// a car at the fastest speed of the run (the cars' start speeds and
    /// [`ftic_core::alg::mixed::UNCONNECTED_SPEED_FACTOR`] × the cruise speed) within its claim
    /// distance ([`ftic_core::alg::sd::claim_distance`], set by `brake_max`), and as far out as it
    /// gets while a car crosses on the longest path from rest plus the arrival gap (the
    /// mixed-traffic rule's reach, [`ftic_core::alg::mixed`]); the front range must cover the safe gap
    /// behind a standing car at that speed ([`ftic_core::alg::own_path::safe_gap_m`]).
    fn validate_sight(&self) -> Result<(), ScenarioError> {
        use ftic_core::alg::mixed;
        use ftic_core::junction::geometry::{Arm, Turn};
        let p = self.params();
        let cruise = mixed::UNCONNECTED_SPEED_FACTOR * p.vehicle.cruise_speed;
        let fastest = self
            .cars
            .iter()
            .map(|c| c.speed as f32)
            .fold(cruise, f32::max);
        let longest = Route::with_turn(Arm::A1, Turn::Left);
        let length = longest.path_length(p.vehicle.lane_width_m);
        let crossing = mixed::clear_time(length, -p.vehicle.car_length_m, 0.0, &p);
        let claim = ftic_core::alg::sd::claim_distance(fastest, &p);
        let need = f64::from(claim.max(fastest * (crossing + mixed::UNCONNECTED_GAP_S)));
        if self.sensors.horizon_m < need {
            return Err(err(
                "sensors.horizon_m",
                format!(
                    "{} m is too short: cars at up to {fastest:.1} m/s (params.cruise_speed {} × {}, or a car's speed) must be seen {need:.0} m out (their claim distance at params.brake_max {}, and how far they get while a car crosses): raise the horizon, lower the cruise speed or raise brake_max",
                    self.sensors.horizon_m, p.vehicle.cruise_speed, mixed::UNCONNECTED_SPEED_FACTOR, p.vehicle.brake_max
                ),
            ));
        }
        let gap = f64::from(ftic_core::alg::own_path::safe_gap_m(fastest, 0.0, &p));
        if self.sensors.front_range_m < gap {
            return Err(err(
                "sensors.front_range_m",
                format!(
                    "{} m is too short: a car at {fastest:.1} m/s must see a standing car {gap:.0} m ahead to stop behind it",
                    self.sensors.front_range_m
                ),
            ));
        }
        Ok(())
    }

    /// A scenario named `name` of `cars` with a file's defaults (seed 1, 1 200 slots, the default
    /// parameters, sensors and channel, no adversary): the start of every generated scenario, the
    /// rest set by the `with_*` methods.
    pub fn new(name: impl Into<String>, cars: Vec<CarConfig>) -> Scenario {
        Scenario {
            name: name.into(),
            description: String::new(),
            seed: default_seed(),
            max_slots: default_max_slots(),
            params: ParamsOverride::default(),
            sensors: SensorConfig::default(),
            channel: ChannelConfig::default(),
            junction: None,
            cars,
            adversary: None,
        }
    }

    /// On this junction ([`Scenario::junction`]).
    pub fn with_junction(self, junction: Option<String>) -> Scenario {
        Scenario { junction, ..self }
    }

    /// The junction of the scenario, built with its parameters' lane width for the paper's
    /// cross (loaded once per process and kept: sweeps build many worlds on one junction).
    pub fn map(&self) -> Result<std::sync::Arc<Map>, ScenarioError> {
        let spec = self.junction.as_deref().unwrap_or("cross");
        let width = self.params().vehicle.lane_width_m;
        map_cache::load(spec, width).map_err(|e| err("junction", e.to_string()))
    }

    /// With this description.
    pub fn with_description(self, description: impl Into<String>) -> Scenario {
        Scenario {
            description: description.into(),
            ..self
        }
    }

    /// With this seed.
    pub fn with_seed(self, seed: u64) -> Scenario {
        Scenario { seed, ..self }
    }

    /// With at most this many slots.
    pub fn with_max_slots(self, max_slots: u32) -> Scenario {
        Scenario { max_slots, ..self }
    }

    /// With these parameter overrides.
    pub fn with_params(self, params: ParamsOverride) -> Scenario {
        Scenario { params, ..self }
    }

    /// With `F` = `max_failures` and no other override (the generated rounds, traffic and queues).
    pub fn with_max_failures(self, max_failures: u16) -> Scenario {
        self.with_params(ParamsOverride {
            max_failures: Some(max_failures),
            ..Default::default()
        })
    }

    /// With these sensors.
    pub fn with_sensors(self, sensors: SensorConfig) -> Scenario {
        Scenario { sensors, ..self }
    }

    /// Over this channel.
    pub fn with_channel(self, channel: ChannelConfig) -> Scenario {
        Scenario { channel, ..self }
    }

    /// The core parameters of this scenario.
    pub fn params(&self) -> Params {
        self.params.apply(&self.sensors)
    }

    /// The two-car case of the paper's Fig. 6b–6d: crossing straight routes (`H1R→H3L`,
    /// `H2R→H4L`), 140 m and 150 m out at 12 m/s, both switching to V2V in slot 1, the given
    /// receive-omission bursts, `F = max_failures`.
    pub fn two_cars(name: &str, bursts: Vec<Burst>, max_failures: u16) -> Scenario {
        let car =
            |uid, clane, nlane, distance_m| CarConfig::new(uid, clane, nlane, distance_m, 12.0);
        Scenario::new(name, vec![car(1, 1, 3, 140.0), car(2, 2, 4, 150.0)])
            .with_max_slots(600)
            .with_max_failures(max_failures)
            .with_channel(ChannelConfig::Bursts { bursts })
    }

    /// Names of the built-in scenarios.
    pub const BUILTINS: [&'static str; 6] = [
        "fig6a",
        "fig6b",
        "fig6c",
        "fig6d",
        "fig6-fallback",
        "crossroads",
    ];

    /// A built-in scenario by name.
    pub fn builtin(name: &str) -> Option<Scenario> {
        let car = |uid, clane, nlane, distance_m, arrival_slot| CarConfig {
            arrival_slot,
            ..CarConfig::new(uid, clane, nlane, distance_m, 12.0)
        };
        let two = |name: &str, desc: &str, bursts: Vec<Burst>| {
            Scenario::two_cars(name, bursts, 10).with_description(desc)
        };
        let burst = |car, first_slot, len| Burst {
            car,
            first_slot,
            len,
            from: None,
        };
        Some(match name {
            "fig6a" => Scenario::new("fig6a", vec![car(1, 1, 3, 140.0, 1), car(2, 2, 4, 150.0, 1), car(3, 3, 1, 150.0, 10)])
                .with_description("Paper Fig. 6a: 3 cars, no failures; C3 arrives while C1 and C2 compete, waits (COND3) and competes with C2 after C1 exits")
                .with_max_slots(600)
                .with_params(ParamsOverride { max_failures: Some(10), ..Default::default() })
                .with_channel(ChannelConfig::Perfect),
            "fig6b" => two("fig6b", "Paper Fig. 6b: 2 cars, (f1, f2) = (0, 1)", vec![burst(2, 1, 1)]),
            "fig6c" => two("fig6c", "Paper Fig. 6c: 2 cars, (f1, f2) = (0, 3)", vec![burst(2, 1, 3)]),
            "fig6d" => two("fig6d", "Paper Fig. 6d: 2 cars, (f1, f2) = (2, 2)", vec![burst(1, 1, 2), burst(2, 1, 2)]),
            "fig6-fallback" => two("fig6-fallback", "2 cars, (f1, f2) = (0, F + 2) with F = 10: both fall back to SD and cross safely", vec![burst(2, 1, 12)]),
            "crossroads" => Scenario::new("crossroads", vec![car(1, 1, 4, 140.0, 1), car(2, 2, 4, 150.0, 1), car(3, 3, 4, 145.0, 1), car(4, 4, 2, 155.0, 1)])
                .with_description("4 cars, one per arm, left, straight, right and straight, perfect channel")
                .with_channel(ChannelConfig::Perfect),
            _ => return None,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const GOOD: &str = r#"
name = "t"
seed = 7
[params]
max_failures = 5
[channel]
model = "bursts"
bursts = [{ car = 2, first_slot = 1, len = 3 }]
[[cars]]
uid = 1
clane = 1
nlane = 3
distance_m = 140.0
speed = 12.0
[[cars]]
uid = 2
clane = 2
nlane = 4
distance_m = 150.0
speed = 12.0
"#;

    #[test]
    fn parses_a_good_file_and_round_trips() {
        let s = Scenario::from_toml(GOOD).unwrap();
        assert_eq!(s.cars.len(), 2);
        assert_eq!(s.params().paper.max_failures, 5);
        let again = Scenario::from_toml(&s.to_toml().unwrap()).unwrap();
        assert_eq!(again, s);
        for b in Scenario::BUILTINS {
            Scenario::builtin(b).unwrap().validate().unwrap();
        }
    }

    fn field_of(text: &str) -> String {
        Scenario::from_toml(text).unwrap_err().field
    }

    /// Every rule that needs another: switched off, the prerequisite takes it along; named on
    /// with its prerequisite off, the scenario is rejected naming the rule.
    #[test]
    fn a_rule_needs_the_rule_it_works_on() {
        let mut dependencies = 0;
        for rule in Rule::ALL {
            let Some(needs) = rule.requires() else {
                continue;
            };
            dependencies += 1;
            let off = format!("[params]\n{} = false\n", needs.name());
            let s = Scenario::from_toml(&GOOD.replace("[params]\n", &off)).unwrap();
            assert!(
                !s.params().rules.get(rule),
                "{} with {} off",
                rule.name(),
                needs.name()
            );
            assert!(
                s.params().rules.get(Rule::AckLinger),
                "only the dependants go"
            );
            let both = format!(
                "[params]\n{} = false\n{} = true\n",
                needs.name(),
                rule.name()
            );
            let field = field_of(&GOOD.replace("[params]\n", &both));
            assert_eq!(field, format!("params.{}", rule.name()));
        }
        assert_eq!(
            dependencies, 3,
            "sd_only_light, timed_clearance and confirmed_tracks"
        );
    }

    /// Every parameter of the core's list that `[params]` takes is set by it (the override is
    /// generated from the list; none is left out or mirrored by hand).
    #[test]
    fn every_parameter_of_the_list_is_overridden() {
        let text = concat!(
            "[params]\nslot_s = 0.125\nmax_failures = 7\nepsilon = 1e-6\ntau_th_s = 3.0\n",
            "slow_down_m = 9.0\nrange_m = 120.0\naccel_max = 2.5\nbrake_max = 5.0\n",
            "cruise_speed = 10.0\nlane_width_m = 3.25\ncar_length_m = 4.25\njerk_psd = 0.75\n",
            "sense_margin_m = 2.5\nexit_margin_slots = 40\nstop_gap_m = 0.75\n",
            "tj_max_slots = 2000\n[sensors]\nsigma_pos_m = 0.25\n",
        );
        let s = Scenario::from_toml(&GOOD.replace("[params]\nmax_failures = 5\n", text)).unwrap();
        let p = s.params();
        assert_eq!(p.paper.slot_s, 0.125);
        assert_eq!(p.paper.max_failures, 7);
        assert_eq!(p.paper.epsilon, 1e-6);
        assert_eq!(p.paper.tau_th_s, 3.0);
        assert_eq!(p.paper.slow_down_m, 9.0);
        assert_eq!(p.paper.range_m, 120.0);
        assert_eq!(p.vehicle.accel_max, 2.5);
        assert_eq!(p.vehicle.brake_max, 5.0);
        assert_eq!(p.vehicle.cruise_speed, 10.0);
        assert_eq!(p.vehicle.lane_width_m, 3.25);
        assert_eq!(p.vehicle.car_length_m, 4.25);
        assert_eq!(p.sensing.jerk_psd, 0.75);
        assert_eq!(p.sensing.sense_margin_m, 2.5);
        assert_eq!(p.tuning.exit_margin_slots, 40);
        assert_eq!(p.tuning.stop_gap_m, 0.75);
        assert_eq!(p.tuning.tj_max_slots, 2000);
        assert_eq!(p.sensing.sigma_pos_m, 0.25);
        assert_eq!(
            p.sensing.sigma_vel,
            SensorConfig::default().sigma_vel as f32
        );
    }

    #[test]
    fn each_bad_field_is_named() {
        let cert =
            |at: &str| format!("uid = 2\ncertificate = {{ status = \"expires\", at_s = {at} }}\n");
        let speed = |v: &str| format!("speed = {v}\n[[cars]]");
        let param = |p: &str| format!("max_failures = 5\n{p}");
        // (text replaced, its replacement, the field named)
        let cases: [(&str, String, &str); 20] = [
            ("seed = 7", "seed = 7\ncolour = 3".into(), "colour"),
            (
                "uid = 2\n",
                "uid = 2\nwheels = 4\n".into(),
                "cars[1].wheels",
            ),
            ("clane = 2", "clane = 9".into(), "cars[1].clane"),
            ("nlane = 4", "nlane = 2".into(), "cars[1].nlane"),
            ("speed = 12.0\n[[cars]]", speed("nan"), "cars[0].speed"),
            ("speed = 12.0\n[[cars]]", speed("-3.0"), "cars[0].speed"),
            (
                "distance_m = 140.0",
                "distance_m = inf".into(),
                "cars[0].distance_m",
            ),
            ("uid = 2", "uid = 1".into(), "cars[1].uid"),
            // finite in f64 but not representable for the core, or absurd
            (
                "distance_m = 140.0",
                "distance_m = 1e39".into(),
                "cars[0].distance_m",
            ),
            ("speed = 12.0\n[[cars]]", speed("1e39"), "cars[0].speed"),
            ("max_failures = 5", param("epsilon = 0.0"), "params.epsilon"),
            ("car = 2,", "car = 9,".into(), "channel.bursts[0].car"),
            (
                "[channel]",
                "[sensors]\nchannels = 3\n[channel]".into(),
                "sensors.channels",
            ),
            (
                "model = \"bursts\"",
                "model = \"telepathy\"".into(),
                "channel.model",
            ),
            // fields that do not parse are named by their path
            ("uid = 2\n", cert("-3"), "cars[1].certificate.at_s"),
            ("uid = 2\n", cert("nan"), "cars[1].certificate.at_s"),
            // values that parse but cannot work
            (
                "uid = 2\n",
                "uid = 2\narrival_slot = 99999\n".into(),
                "cars[1].arrival_slot",
            ),
            (
                "max_failures = 5",
                param("cruise_speed = 50.0"),
                "sensors.horizon_m",
            ),
            (
                "max_failures = 5",
                param("brake_max = 0.05"),
                "params.brake_max",
            ),
            // the own sensors' σ belong to [sensors]; [params] does not silently lose them
            (
                "max_failures = 5",
                param("sigma_pos_m = 2.0"),
                "params.sigma_pos_m",
            ),
        ];
        for (from, to, field) in cases {
            assert!(GOOD.contains(from), "{from}");
            assert_eq!(field_of(&GOOD.replace(from, &to)), field, "{to}");
        }
        let adversary = format!("{GOOD}[adversary]\nclasses = [\"replay\"]\nrate = 0.1\n");
        assert_eq!(field_of(&adversary), "adversary.budget");
        // a seed TOML cannot hold is an error, not an empty export
        let mut big = Scenario::from_toml(GOOD).unwrap();
        big.seed = u64::MAX;
        assert_eq!(big.to_toml().unwrap_err().field, "toml");
    }
}
