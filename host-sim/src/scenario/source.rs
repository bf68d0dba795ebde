//! Where a scenario comes from: a TOML file, a built-in scenario, a sweep's random round, or a
//! Poisson-traffic run, random queues, or the efficiency benchmark's demand (the `ftic-sim` CLI's
//! `FILE`, `--builtin`, `--random`, `--traffic`, `--queues` and `--demand`).

use crate::air::radio::Radio;
use crate::error::SimError;

use crate::scenario::demand::DURATION_S;
use crate::scenario::seeded::{self, Faults, Kind};
use crate::scenario::Scenario;
use std::path::PathBuf;

/// A scenario source.
#[derive(Clone, Debug, PartialEq)]
pub enum Source {
    /// A scenario file (TOML).
    File(PathBuf),
    /// A built-in scenario by name ([`Scenario::BUILTINS`]).
    Builtin(String),
    /// The sweep's random round of this seed.
    Random(u64),
    /// Poisson traffic at `rate` cars/s per lane, as `ftic-sim sweep --traffic` draws it.
    Traffic {
        /// Cars per second per lane.
        rate: f64,
        /// The seed.
        seed: u64,
    },
    /// The random queues of `ftic-sim sweep --queues` for this seed
    /// ([`crate::scenario::queues::queue_scenario`]).
    Queues(u64),
    /// The efficiency benchmark's demand ([`crate::scenario::demand::Demand::poisson`] over
    /// `duration_s`, by default [`DURATION_S`]) at `rate` cars/s per lane over `radio`, as
    /// `ftic-sim efficiency` runs it.
    Demand {
        /// Cars per second per lane.
        rate: f64,
        /// The seed.
        seed: u64,
        /// The radio.
        radio: Radio,
        /// Seconds of demand, if the spec gives them ([`DURATION_S`] otherwise).
        duration_s: Option<f64>,
    },
}

impl Source {
    /// Parses `RATE:SEED` (`--traffic`).
    pub fn traffic(spec: &str) -> Result<Source, SimError> {
        let usage = |m: &str| SimError::Usage(format!("--traffic takes RATE:SEED ({m})"));
        let (rate, seed) = spec.split_once(':').ok_or_else(|| usage("no `:`"))?;
        Ok(Source::Traffic {
            rate: rate.parse().map_err(|_| usage("bad RATE"))?,
            seed: seed.parse().map_err(|_| usage("bad SEED"))?,
        })
    }

    /// Parses `RATE:SEED[:perfect|harsh|silent]` (`--demand`; perfect by default).
    pub fn demand(spec: &str) -> Result<Source, SimError> {
        let usage = |m: &str| {
            SimError::Usage(format!(
                "--demand takes RATE:SEED[:perfect|harsh|silent[:SECONDS]] ({m})"
            ))
        };
        let mut parts = spec.split(':');
        let rate: f64 = parts
            .next()
            .and_then(|r| r.parse().ok())
            .filter(|r: &f64| r.is_finite() && *r > 0.0)
            .ok_or_else(|| usage("bad RATE"))?;
        let seed = parts
            .next()
            .and_then(|s| s.parse().ok())
            .ok_or_else(|| usage("bad SEED"))?;
        let radio = match parts.next() {
            None => Radio::Perfect,
            Some(r) => r.parse().map_err(|_| usage("bad RADIO"))?,
        };
        let duration_s = match parts.next() {
            None => None,
            Some(d) => Some(
                d.parse()
                    .ok()
                    .filter(|d: &f64| d.is_finite() && *d > 0.0)
                    .ok_or_else(|| usage("bad SECONDS"))?,
            ),
        };
        if parts.next().is_some() {
            return Err(usage("too many fields"));
        }
        Ok(Source::Demand {
            rate,
            seed,
            radio,
            duration_s,
        })
    }

    /// Loads the scenario; `seed` overrides its seed. A random round or traffic run gets the
    /// share `unconnected` of cars without V2V exactly as `ftic-sim sweep --unconnected` draws
    /// it (files and built-ins say per car who drives it).
    /// `faults` are applied to random rounds and traffic as `sweep --clock-faults` does;
    /// `faults.signed` to every source.
    pub fn load(
        &self,
        seed: Option<u64>,
        unconnected: f64,
        faults: Faults,
    ) -> Result<Scenario, SimError> {
        let mixed = unconnected > 0.0;
        let mut s = match self {
            Source::Random(seed) if mixed => {
                seeded::scenario_with(Kind::MixedRounds(unconnected), &faults, *seed)
            }
            Source::Random(seed) => seeded::scenario_with(Kind::Rounds, &faults, *seed),
            Source::Traffic { rate, seed } if mixed => seeded::scenario_with(
                Kind::MixedTraffic {
                    rate: *rate,
                    unconnected,
                },
                &faults,
                *seed,
            ),
            Source::Traffic { rate, seed } => {
                seeded::scenario_with(Kind::Traffic(*rate), &faults, *seed)
            }
            Source::Queues(seed) => {
                seeded::scenario_with(Kind::Queues(unconnected), &faults, *seed)
            }
            Source::Demand {
                rate,
                seed,
                radio,
                duration_s,
            } => seeded::scenario_on(
                faults.junction.as_deref(),
                Kind::Demand {
                    rate: *rate,
                    radio: *radio,
                    duration_s: duration_s.unwrap_or(DURATION_S),
                },
                *seed,
            ),
            Source::Builtin(name) => Scenario::builtin(name).ok_or_else(|| {
                SimError::Usage(format!(
                    "unknown built-in scenario `{name}` (try `ftic-sim list`)"
                ))
            })?,
            Source::File(path) => {
                let text = std::fs::read_to_string(path).map_err(|e| SimError::io(path, e))?;
                Scenario::from_toml(&text).map_err(|source| SimError::ScenarioFile {
                    path: path.clone(),
                    source,
                })?
            }
        };
        if let Some(seed) = seed {
            s.seed = seed;
        }
        if let Some(signed) = faults.signed {
            s.params.signed_frames = Some(signed);
        }
        Ok(s)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `--demand` names its seconds only when given, so that a command with a `--duration` of
    /// its own (`ftic-sim sumo`) can refuse a fourth field instead of ignoring it.
    #[test]
    fn a_demand_spec_gives_seconds_only_when_it_names_them() {
        let secs = |spec: &str| match Source::demand(spec) {
            Ok(Source::Demand { duration_s, .. }) => Ok(duration_s),
            Ok(_) => unreachable!("demand parses to Source::Demand"),
            Err(e) => Err(e.to_string()),
        };
        assert_eq!(secs("0.1:1"), Ok(None));
        assert_eq!(secs("0.1:1:harsh:900"), Ok(Some(900.0)));
        assert!(secs("0.1:1:harsh:-3").unwrap_err().contains("SECONDS"));
        assert!(secs("0.1:1:harsh:900:1").unwrap_err().contains("too many"));
    }
}
