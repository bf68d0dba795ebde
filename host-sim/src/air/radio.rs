//! Radio channel models: which frame reaches which receiver in which slot.
//!
//! Frames cross the simulated air as postcard bytes; a frame sent in slot `t` is delivered in
//! slot `t` or lost (receive omission, paper Sec. III-B). Models, per receiver and slot:
//! perfect; scripted bursts as in the paper's time diagrams; independent loss with
//! `PDR(d) = e^(−λd)` (presets `open` λ = 0.00063 /m, `harsh` λ = 0.0013 /m, paper Sec. V);
//! correlated loss (after a loss the next slot is lost with probability ξ, paper Sec. V);
//! Gilbert–Elliott; and a PDR-by-distance table read from CSV.

use crate::error::{ScenarioError, SimError};
use rand::Rng;
use serde::{Deserialize, Serialize};
use std::collections::{BTreeMap, BTreeSet};

/// The paper's measured environments (Sec. V, fitted to Bai & Krishnan's DSRC data).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Env {
    /// Open field, λ = 0.00063 /m.
    Open,
    /// Harsh environment, λ = 0.0013 /m.
    Harsh,
}

impl Env {
    /// The decay rate λ in 1/m.
    pub fn lambda(self) -> f64 {
        match self {
            Env::Open => 0.00063,
            Env::Harsh => 0.0013,
        }
    }
}

/// `PDR(d) = e^(−λd)`.
pub fn pdr(lambda: f64, distance_m: f64) -> f64 {
    (-lambda * distance_m.max(0.0)).exp()
}

/// A scripted receive-omission burst: receiver `car` loses every frame (or only those from
/// `from`) delivered in slots `first_slot .. first_slot + len`.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Burst {
    /// UID of the receiving car.
    pub car: u32,
    /// First lost slot.
    pub first_slot: u32,
    /// Number of lost slots.
    pub len: u32,
    /// Only frames from this sender UID are lost (per link); all if absent.
    #[serde(default)]
    pub from: Option<u32>,
}

impl Burst {
    /// True if this burst drops a frame from `sender` at `receiver` in `slot`.
    pub fn drops(&self, slot: u32, sender: u32, receiver: u32) -> bool {
        receiver == self.car
            && slot >= self.first_slot
            && slot < self.first_slot.saturating_add(self.len)
            && self.from.is_none_or(|f| f == sender)
    }
}

/// How the radio channel behaves (the `[channel]` table of a scenario).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(tag = "model", rename_all = "kebab-case", deny_unknown_fields)]
pub enum ChannelConfig {
    /// Every frame is delivered.
    #[default]
    Perfect,
    /// No radio at all: every frame is lost (every connected car decides in SD).
    Silent,
    /// Scripted bursts.
    Bursts {
        /// The bursts.
        bursts: Vec<Burst>,
    },
    /// Independent loss per link and slot with `PDR(d) = e^(−λd)`.
    Independent {
        /// Preset environment (λ); ignored if `lambda` is given.
        #[serde(default)]
        env: Option<Env>,
        /// Decay rate λ in 1/m.
        #[serde(default)]
        lambda: Option<f64>,
        /// Scripted bursts on top.
        #[serde(default)]
        bursts: Vec<Burst>,
    },
    /// Correlated loss: after a loss the next slot is lost with probability `xi`, otherwise with
    /// probability `1 − PDR(d)`.
    Correlated {
        /// Preset environment (λ).
        #[serde(default)]
        env: Option<Env>,
        /// Decay rate λ in 1/m.
        #[serde(default)]
        lambda: Option<f64>,
        /// ξ = p(loss | loss in the previous slot).
        xi: f64,
    },
    /// Two-state Gilbert–Elliott channel per link.
    GilbertElliott {
        /// P(good → bad) per slot.
        p_good_to_bad: f64,
        /// P(bad → good) per slot.
        p_bad_to_good: f64,
        /// Loss probability in the good state.
        #[serde(default)]
        loss_good: f64,
        /// Loss probability in the bad state.
        #[serde(default = "one_f")]
        loss_bad: f64,
    },
    /// Independent loss with the PDR interpolated from a table of `distance_m,pdr` rows.
    Table {
        /// Path of a CSV file with header `distance_m,pdr`.
        csv: String,
    },
}

fn one_f() -> f64 {
    1.0
}

fn prob(field: &str, v: f64) -> Result<(), ScenarioError> {
    if !v.is_finite() || !(0.0..=1.0).contains(&v) {
        return Err(ScenarioError {
            field: field.into(),
            message: "must be a probability in [0, 1]".into(),
        });
    }
    Ok(())
}

fn lambda_of(env: Option<Env>, lambda: Option<f64>) -> f64 {
    lambda.unwrap_or_else(|| env.unwrap_or(Env::Open).lambda())
}

impl ChannelConfig {
    /// The `model` name as written in scenario files.
    pub fn model_name(&self) -> &'static str {
        match self {
            ChannelConfig::Perfect => "perfect",
            ChannelConfig::Silent => "silent",
            ChannelConfig::Bursts { .. } => "bursts",
            ChannelConfig::Independent { .. } => "independent",
            ChannelConfig::Correlated { .. } => "correlated",
            ChannelConfig::GilbertElliott { .. } => "gilbert-elliott",
            ChannelConfig::Table { .. } => "table",
        }
    }

    /// Validates against the scenario's UIDs.
    pub fn validate(&self, uids: &BTreeSet<u32>) -> Result<(), ScenarioError> {
        let check_bursts = |bursts: &[Burst]| -> Result<(), ScenarioError> {
            for (i, b) in bursts.iter().enumerate() {
                if !uids.contains(&b.car) {
                    return Err(ScenarioError {
                        field: format!("channel.bursts[{i}].car"),
                        message: format!("no car with uid {}", b.car),
                    });
                }
                if let Some(f) = b.from {
                    if !uids.contains(&f) {
                        return Err(ScenarioError {
                            field: format!("channel.bursts[{i}].from"),
                            message: format!("no car with uid {f}"),
                        });
                    }
                }
                if b.first_slot == 0 {
                    return Err(ScenarioError {
                        field: format!("channel.bursts[{i}].first_slot"),
                        message: "slots start at 1".into(),
                    });
                }
            }
            Ok(())
        };
        let check_lambda = |l: Option<f64>| -> Result<(), ScenarioError> {
            match l {
                Some(l) if !l.is_finite() || l < 0.0 => Err(ScenarioError {
                    field: "channel.lambda".into(),
                    message: "must be finite and ≥ 0".into(),
                }),
                _ => Ok(()),
            }
        };
        match self {
            ChannelConfig::Perfect | ChannelConfig::Silent => Ok(()),
            ChannelConfig::Bursts { bursts } => check_bursts(bursts),
            ChannelConfig::Independent { lambda, bursts, .. } => {
                check_lambda(*lambda)?;
                check_bursts(bursts)
            }
            ChannelConfig::Correlated { lambda, xi, .. } => {
                check_lambda(*lambda)?;
                prob("channel.xi", *xi)
            }
            ChannelConfig::GilbertElliott {
                p_good_to_bad,
                p_bad_to_good,
                loss_good,
                loss_bad,
            } => {
                prob("channel.p_good_to_bad", *p_good_to_bad)?;
                prob("channel.p_bad_to_good", *p_bad_to_good)?;
                prob("channel.loss_good", *loss_good)?;
                prob("channel.loss_bad", *loss_bad)
            }
            ChannelConfig::Table { csv } => PdrTable::from_csv_file(csv).map(|_| ()),
        }
    }
}

/// A PDR-by-distance table, linearly interpolated and clamped at both ends.
#[derive(Clone, Debug, PartialEq)]
pub struct PdrTable {
    rows: Vec<(f64, f64)>,
}

/// The largest PDR table file read, bytes (a table of distances and PDRs needs far less).
pub const PDR_TABLE_MAX_BYTES: u64 = 1 << 20;

impl PdrTable {
    /// Parses CSV text with header `distance_m,pdr`.
    pub fn from_csv(text: &str) -> Result<PdrTable, ScenarioError> {
        let bad = |line: usize, m: &str| ScenarioError {
            field: format!("channel.csv:{line}"),
            message: m.to_string(),
        };
        let mut rows = Vec::new();
        for (i, line) in text.lines().enumerate() {
            let line = line.trim();
            if line.is_empty() || (i == 0 && line.starts_with("distance")) {
                continue;
            }
            let mut it = line.split(',');
            let d: f64 = it
                .next()
                .and_then(|s| s.trim().parse().ok())
                .ok_or_else(|| bad(i + 1, "bad distance"))?;
            let p: f64 = it
                .next()
                .and_then(|s| s.trim().parse().ok())
                .ok_or_else(|| bad(i + 1, "bad pdr"))?;
            if !d.is_finite() || d < 0.0 {
                return Err(bad(i + 1, "distance must be finite and ≥ 0"));
            }
            if !p.is_finite() || !(0.0..=1.0).contains(&p) {
                return Err(bad(i + 1, "pdr must be in [0, 1]"));
            }
            if rows.last().is_some_and(|&(ld, _)| d <= ld) {
                return Err(bad(i + 1, "distances must increase"));
            }
            rows.push((d, p));
        }
        if rows.is_empty() {
            return Err(bad(0, "no rows"));
        }
        Ok(PdrTable { rows })
    }

    /// Reads a CSV file: a regular file of at most [`PDR_TABLE_MAX_BYTES`] (a device such as
    /// `/dev/zero`, which never ends, or a huge file is refused instead of read).
    pub fn from_csv_file(path: &str) -> Result<PdrTable, ScenarioError> {
        use std::io::Read;
        let bad = |message: String| ScenarioError {
            field: "channel.csv".into(),
            message,
        };
        let file = std::fs::File::open(path).map_err(|e| bad(format!("{path}: {e}")))?;
        let meta = file.metadata().map_err(|e| bad(format!("{path}: {e}")))?;
        if !meta.is_file() {
            return Err(bad(format!("{path}: not a regular file")));
        }
        let mut text = String::new();
        file.take(PDR_TABLE_MAX_BYTES + 1)
            .read_to_string(&mut text)
            .map_err(|e| bad(format!("{path}: {e}")))?;
        if text.len() as u64 > PDR_TABLE_MAX_BYTES {
            return Err(bad(format!(
                "{path}: larger than {PDR_TABLE_MAX_BYTES} bytes"
            )));
        }
        PdrTable::from_csv(&text)
    }

    /// The PDR at `d` metres.
    pub fn pdr(&self, d: f64) -> f64 {
        let Some(&(d0, p0)) = self.rows.first() else {
            return 1.0;
        };
        if d <= d0 {
            return p0;
        }
        for w in self.rows.windows(2) {
            if let [(da, pa), (db, pb)] = w {
                if d <= *db {
                    return pa + (pb - pa) * (d - da) / (db - da);
                }
            }
        }
        self.rows.last().map_or(1.0, |r| r.1)
    }
}

/// A running channel with per-link memory, drawing from the caller's seeded RNG.
#[derive(Clone, Debug)]
pub struct Channel {
    config: ChannelConfig,
    table: Option<PdrTable>,
    lost_last: BTreeMap<(u32, u32), bool>,
    bad_state: BTreeMap<(u32, u32), bool>,
}

impl Channel {
    /// A channel for `config` (a `table` model reads its CSV now).
    pub fn new(config: &ChannelConfig) -> Result<Channel, ScenarioError> {
        let table = match config {
            ChannelConfig::Table { csv } => Some(PdrTable::from_csv_file(csv)?),
            _ => None,
        };
        Ok(Channel {
            config: config.clone(),
            table,
            lost_last: BTreeMap::new(),
            bad_state: BTreeMap::new(),
        })
    }

    /// True if the frame `sender → receiver` of `slot` over `distance_m` is delivered.
    pub fn delivered<R: Rng>(
        &mut self,
        slot: u32,
        sender: u32,
        receiver: u32,
        distance_m: f64,
        rng: &mut R,
    ) -> bool {
        let link = (sender, receiver);
        match &self.config {
            ChannelConfig::Perfect => true,
            ChannelConfig::Silent => false,
            ChannelConfig::Bursts { bursts } => {
                !bursts.iter().any(|b| b.drops(slot, sender, receiver))
            }
            ChannelConfig::Independent {
                env,
                lambda,
                bursts,
            } => {
                let ok = rng.random::<f64>() < pdr(lambda_of(*env, *lambda), distance_m);
                ok && !bursts.iter().any(|b| b.drops(slot, sender, receiver))
            }
            ChannelConfig::Correlated { env, lambda, xi } => {
                let was_lost = self.lost_last.get(&link).copied().unwrap_or(false);
                let p_loss = if was_lost {
                    *xi
                } else {
                    1.0 - pdr(lambda_of(*env, *lambda), distance_m)
                };
                let lost = rng.random::<f64>() < p_loss;
                self.lost_last.insert(link, lost);
                !lost
            }
            ChannelConfig::GilbertElliott {
                p_good_to_bad,
                p_bad_to_good,
                loss_good,
                loss_bad,
            } => {
                let bad = self.bad_state.get(&link).copied().unwrap_or(false);
                let flip = rng.random::<f64>();
                let bad = if bad {
                    flip >= *p_bad_to_good
                } else {
                    flip < *p_good_to_bad
                };
                self.bad_state.insert(link, bad);
                let loss = if bad { *loss_bad } else { *loss_good };
                rng.random::<f64>() >= loss
            }
            ChannelConfig::Table { .. } => {
                let p = self.table.as_ref().map_or(1.0, |t| t.pdr(distance_m));
                rng.random::<f64>() < p
            }
        }
    }
}

/// The channel presets of the efficiency benchmark and the sweeps' `--demand` (`--radio`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Radio {
    /// Every frame delivered.
    Perfect,
    /// The paper's harsh environment with correlated loss, ξ = 0.9 (Sec. V).
    Harsh,
    /// No radio: every frame lost.
    Silent,
}

impl Radio {
    /// Its channel model.
    pub fn channel(self) -> ChannelConfig {
        match self {
            Radio::Perfect => ChannelConfig::Perfect,
            Radio::Harsh => ChannelConfig::Correlated {
                env: Some(Env::Harsh),
                lambda: None,
                xi: 0.9,
            },
            Radio::Silent => ChannelConfig::Silent,
        }
    }
}

impl std::str::FromStr for Radio {
    type Err = SimError;
    /// `perfect`, `harsh` or `silent`.
    fn from_str(s: &str) -> Result<Radio, SimError> {
        match s {
            "perfect" => Ok(Radio::Perfect),
            "harsh" => Ok(Radio::Harsh),
            "silent" => Ok(Radio::Silent),
            _ => Err(SimError::Usage(format!(
                "unknown radio `{s}` (perfect, harsh or silent)"
            ))),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::SeedableRng;
    use rand_chacha::ChaCha8Rng;

    #[test]
    fn pdr_presets_match_the_paper() {
        assert!((pdr(Env::Open.lambda(), 500.0) - (-0.315f64).exp()).abs() < 1e-12);
        assert!((pdr(Env::Harsh.lambda(), 200.0) - (-0.26f64).exp()).abs() < 1e-12);
        assert_eq!(pdr(0.001, 0.0), 1.0);
    }

    #[test]
    fn bursts_drop_exactly_their_slots() {
        let b = Burst {
            car: 2,
            first_slot: 3,
            len: 2,
            from: None,
        };
        assert!(
            !b.drops(2, 1, 2)
                && b.drops(3, 1, 2)
                && b.drops(4, 9, 2)
                && !b.drops(5, 1, 2)
                && !b.drops(3, 2, 1)
        );
        let link = Burst { from: Some(1), ..b };
        assert!(link.drops(3, 1, 2) && !link.drops(3, 3, 2));
    }

    #[test]
    fn a_silent_channel_delivers_nothing() {
        let cfg: ChannelConfig = toml::from_str("model = \"silent\"").unwrap();
        assert_eq!(cfg, ChannelConfig::Silent);
        let mut ch = Channel::new(&cfg).unwrap();
        let mut rng = ChaCha8Rng::seed_from_u64(1);
        assert!((1..200).all(|s| !ch.delivered(s, 1, 2, 1.0, &mut rng)));
    }

    #[test]
    fn independent_loss_rate_matches_pdr() {
        let mut ch = Channel::new(&ChannelConfig::Independent {
            env: Some(Env::Harsh),
            lambda: None,
            bursts: vec![],
        })
        .unwrap();
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        let n = 200_000;
        let ok = (0..n)
            .filter(|&s| ch.delivered(s, 1, 2, 400.0, &mut rng))
            .count();
        let p = pdr(0.0013, 400.0);
        let se = (p * (1.0 - p) / n as f64).sqrt();
        assert!((ok as f64 / n as f64 - p).abs() < 5.0 * se);
    }

    #[test]
    fn correlated_loss_repeats_with_probability_xi() {
        let mut ch = Channel::new(&ChannelConfig::Correlated {
            env: None,
            lambda: Some(0.0013),
            xi: 0.9,
        })
        .unwrap();
        let mut rng = ChaCha8Rng::seed_from_u64(4);
        let seq: Vec<bool> = (0..200_000)
            .map(|s| ch.delivered(s, 1, 2, 400.0, &mut rng))
            .collect();
        let (mut ll, mut l) = (0, 0);
        for w in seq.windows(2) {
            if !w[0] {
                l += 1;
                if !w[1] {
                    ll += 1;
                }
            }
        }
        let r = ll as f64 / l as f64;
        assert!((r - 0.9).abs() < 0.01, "{r}");
    }

    #[test]
    fn table_interpolates_and_rejects_bad_rows() {
        let t = PdrTable::from_csv("distance_m,pdr\n0,1\n100,0.8\n300,0.4\n").unwrap();
        assert!((t.pdr(50.0) - 0.9).abs() < 1e-12);
        assert!((t.pdr(200.0) - 0.6).abs() < 1e-12);
        assert_eq!(t.pdr(1000.0), 0.4);
        assert!(PdrTable::from_csv("distance_m,pdr\n0,1\n0,0.5\n").is_err());
        assert!(PdrTable::from_csv("distance_m,pdr\n0,1.5\n").is_err());
        assert!(PdrTable::from_csv("distance_m,pdr\nx,1\n").is_err());
        // a file that never ends, or is no file, is refused instead of read
        for path in ["/dev/zero", "/tmp"] {
            let e = PdrTable::from_csv_file(path).unwrap_err();
            assert_eq!(e.field, "channel.csv", "{e}");
        }
    }
}
