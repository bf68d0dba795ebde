//! Seeded scenarios by kind: what a sweep, `ftic-sim run --random/--traffic/--queues/--demand`
//! and the shrinker generate for one seed ([`Kind`]), and the faults beyond the paper's model
//! drawn into them ([`Faults`]). The same kind, faults and seed give the same scenario.

use crate::air::adversary::{AdversaryConfig, AttackClass};
use crate::error::SimError;
use crate::junction::Map;
use crate::scenario::demand::Demand;
use crate::scenario::{traffic, Scenario};
use crate::senses::sensor_faults::SensorFaultKind;
use std::sync::{Arc, OnceLock};

/// What to generate per seed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Kind {
    /// [`traffic::random_round`].
    Rounds,
    /// [`traffic::poisson_traffic`] with this rate per lane (cars/s) over 60 s, `F = 10`.
    Traffic(f64),
    /// [`traffic::random_round`] with this share of cars without V2V
    /// ([`traffic::with_unconnected`]: at least one per round, any model).
    MixedRounds(f64),
    /// [`Kind::Traffic`] at `rate` with the share `unconnected` of cars without V2V
    /// (stop-and-go and gap-accepting drivers).
    MixedTraffic {
        /// Cars/s per lane.
        rate: f64,
        /// Share without V2V.
        unconnected: f64,
    },
    /// [`crate::scenario::queues::queue_scenario`] with this share of human drivers: queues of one to
    /// four cars on two to four arms.
    Queues(f64),
    /// The efficiency benchmark's demand ([`crate::scenario::demand::Demand::poisson`]) at `rate`
    /// over `radio` for `duration_s` seconds, as `ftic-sim efficiency` runs it for ftic.
    Demand {
        /// Cars/s per lane.
        rate: f64,
        /// The channel.
        radio: crate::air::radio::Radio,
        /// Seconds of demand ([`crate::scenario::demand::DURATION_S`] in the benchmark's default).
        duration_s: f64,
    },
}

/// Faults beyond the paper's model injected into every generated scenario, and the junction the
/// scenarios are drawn on.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Faults {
    /// The junction every scenario is drawn on ([`Scenario::junction`]: a built-in name, a SUMO
    /// network or a junction file); the paper's cross if `None`. Not a fault: where the cars
    /// drive, carried with the faults because every generated scenario gets both.
    pub junction: Option<String>,
    /// Share of connected cars with a random clock fault ([`crate::scenario::fault_injection::clock_faults`]; at least
    /// one per run when positive).
    pub clock: f64,
    /// Share of connected cars with a random sensor fault ([`crate::scenario::fault_injection::sensor_faults`]).
    pub sensors: f64,
    /// Only sensor faults of this kind.
    pub sensor_kind: Option<SensorFaultKind>,
    /// Switch the sensor checks off (`Rules::sensor_checks`) to measure what they buy.
    pub no_sensor_checks: bool,
    /// Probability per receiver and slot that a radio adversary injects a forged frame
    /// ([`crate::air::adversary`]; at most [`ATTACK_BUDGET`] per run).
    pub attacks: f64,
    /// Only forgeries of this class.
    pub attack_class: Option<AttackClass>,
    /// Switch content-bound ACKs off (`Rules::content_acks`) to measure what they buy.
    pub no_content_acks: bool,
    /// Switch the `τ_MTI` plausibility check off (`Rules::plausible_mti`).
    pub no_plausibility: bool,
    /// Switch car following along the path off (`Rules::path_following`), to see what it
    /// prevents (docs/PROTOCOL.md §17).
    pub no_path_following: bool,
    /// Signed (`Some(true)`: every car with P-256 keys) or unsigned (`Some(false)`) frames in
    /// every run (`Rules::signed_frames`); `None`: as the scenario says. With signed frames the
    /// adversary draws from every class ([`AttackClass::SIGNED`]).
    pub signed: Option<bool>,
    /// Sensors that see the nearest this many cars per lane, `0` every car
    /// ([`crate::senses::sensors::SensorConfig::nearest_per_lane`]; by default the scenario's).
    pub occlude: Option<u32>,
    /// Sensor channels per car, 1 or 2 ([`crate::senses::sensors::SensorConfig::channels`]; by default
    /// the scenario's).
    pub sensor_channels: Option<u8>,
}

/// Most forged frames the adversary of a sweep run injects.
pub const ATTACK_BUDGET: u32 = 20;

impl Faults {
    /// No faults beyond the model.
    pub const NONE: Faults = Faults {
        junction: None,
        clock: 0.0,
        sensors: 0.0,
        sensor_kind: None,
        no_sensor_checks: false,
        attacks: 0.0,
        attack_class: None,
        no_content_acks: false,
        no_plausibility: false,
        no_path_following: false,
        signed: None,
        occlude: None,
        sensor_channels: None,
    };

    /// `s` with these faults, drawn from `seed`.
    pub fn apply(&self, s: Scenario, seed: u64) -> Scenario {
        let s = crate::scenario::fault_injection::clock_faults(s, self.clock, seed);
        let mut s = crate::scenario::fault_injection::sensor_faults(
            s,
            self.sensors,
            self.sensor_kind,
            seed,
        );
        if self.no_sensor_checks {
            s.params.sensor_checks = Some(false);
        }
        if self.no_content_acks {
            s.params.content_acks = Some(false);
        }
        if self.no_plausibility {
            s.params.plausible_mti = Some(false);
        }
        if self.no_path_following {
            s.params.path_following = Some(false);
        }
        if let Some(signed) = self.signed {
            s.params.signed_frames = Some(signed);
        }
        if self.occlude.is_some() {
            s.sensors.nearest_per_lane = self.occlude;
        }
        if let Some(c) = self.sensor_channels {
            s.sensors.channels = c;
        }
        if self.attacks > 0.0 {
            let all = AttackClass::withstood(s.params().rules.signed_frames).to_vec();
            s.adversary = Some(AdversaryConfig {
                classes: self.attack_class.map_or(all, |c| vec![c]),
                rate: self.attacks,
                budget: ATTACK_BUDGET,
            });
        }
        s
    }

    /// `Err` if a share is outside `0..=1`, or the junction cannot be loaded.
    pub fn validate(&self) -> Result<(), SimError> {
        if let Some(spec) = &self.junction {
            crate::scenario::map_cache::load(
                spec,
                ftic_core::Params::default().vehicle.lane_width_m,
            )?;
        }
        if !(0.0..=1.0).contains(&self.clock) {
            return Err(SimError::Usage("--clock-faults must be in 0..=1".into()));
        }
        if !(0.0..=1.0).contains(&self.sensors) {
            return Err(SimError::Usage("--sensor-faults must be in 0..=1".into()));
        }
        if !(0.0..=1.0).contains(&self.attacks) {
            return Err(SimError::Usage("--attacks must be in 0..=1".into()));
        }
        Ok(())
    }
}

/// The scenario a sweep runs for `seed` on the paper's cross.
pub fn scenario(kind: Kind, seed: u64) -> Scenario {
    scenario_on(None, kind, seed)
}

/// The scenario a sweep runs for `seed` on `junction` (the paper's cross if `None`): the kind's
/// generator draws each car's movement from the choices of its lane ([`Map::choices`]).
pub fn scenario_on(junction: Option<&str>, kind: Kind, seed: u64) -> Scenario {
    let c = &*choices(junction);
    let s = match kind {
        Kind::Rounds => traffic::random_round_on(c, seed),
        Kind::Traffic(rate) => traffic::poisson_traffic_on(c, seed, rate, 60.0, 10),
        Kind::MixedRounds(share) => {
            traffic::with_unconnected(traffic::random_round_on(c, seed), share, true, seed)
        }
        Kind::MixedTraffic { rate, unconnected } => traffic::with_unconnected(
            traffic::poisson_traffic_on(c, seed, rate, 60.0, 10),
            unconnected,
            false,
            seed,
        ),
        Kind::Queues(humans) => crate::scenario::queues::queue_scenario_on(c, seed, humans),
        Kind::Demand {
            rate,
            radio,
            duration_s,
        } => Demand::poisson_on(c, rate, duration_s, seed)
            .scenario(radio.channel(), Default::default()),
    };
    s.with_junction(junction.map(str::to_string))
}

/// What each incoming lane of `junction` can drive ([`Map::choices`]); the paper's cross's if
/// the junction cannot be loaded (the scenario still names it, and building its world reports
/// why it cannot be loaded).
pub fn choices(junction: Option<&str>) -> Arc<Vec<Vec<u8>>> {
    static CROSS: OnceLock<Arc<Vec<Vec<u8>>>> = OnceLock::new();
    let w = ftic_core::Params::default().vehicle.lane_width_m;
    let cross = || {
        Arc::clone(CROSS.get_or_init(|| {
            Arc::new(
                Map::four_arm_cross(w)
                    .map(|m| m.choices())
                    .unwrap_or_default(),
            )
        }))
    };
    match junction {
        None => cross(),
        Some(spec) => crate::scenario::map_cache::load(spec, w)
            .map(|m| Arc::new(m.choices()))
            .unwrap_or_else(|_| cross()),
    }
}

/// The scenario a sweep runs for `seed`, with `faults` (on their junction).
pub fn scenario_with(kind: Kind, faults: &Faults, seed: u64) -> Scenario {
    faults.apply(scenario_on(faults.junction.as_deref(), kind, seed), seed)
}
