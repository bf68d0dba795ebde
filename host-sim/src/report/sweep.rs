//! Sweeps: many seeded runs over all cores (rayon) with a progress bar (indicatif), one CSV row
//! per run, a summary, deterministic sharding (`K/N`) for array jobs on a cluster, and merging
//! shard files back into exactly the file a single run writes.

use crate::car::clock::ClockFault;
use crate::error::SimError;
use crate::judge::monitor::{Decided, RunReport};
use crate::report::progress::Progress;
use crate::scenario::seeded::{scenario_with, Faults, Kind};
use crate::scenario::Scenario;
use crate::senses::sensor_faults::SensorFault;
use crate::world;
use rayon::prelude::*;
use serde::{Deserialize, Serialize};
use std::fmt;
use std::path::Path;

/// One run, one CSV row.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Row {
    /// Seed of the run.
    pub seed: u64,
    /// Cars.
    pub cars: usize,
    /// Channel model.
    pub channel: String,
    /// `F`.
    pub max_failures: u16,
    /// Collisions.
    pub collisions: usize,
    /// Rear-end contacts.
    pub rear_end: usize,
    /// Liveness violations.
    pub liveness_violations: usize,
    /// Pairs of cars that concluded one round on different agreements.
    #[serde(default)]
    pub disagreements: usize,
    /// Longest V2V/SD inconsistency, slots.
    pub max_inconsistency_slots: u32,
    /// Cars whose crossing V2V decided.
    pub v2v_cars: usize,
    /// Cars whose crossing SD decided.
    pub sd_cars: usize,
    /// Cars without V2V (human drivers).
    pub unconnected_cars: usize,
    /// Connected cars with a clock fault.
    #[serde(default)]
    pub clock_fault_cars: usize,
    /// Connected cars with a sensor fault.
    #[serde(default)]
    pub sensor_fault_cars: usize,
    /// Largest `t_EN`, slots (0 if none).
    pub max_t_en: u32,
    /// Mean crossing delay against free flow, seconds.
    pub mean_delay_s: f64,
    /// Longest crossing delay of a car against free flow, seconds (the longest wait).
    #[serde(default)]
    pub max_delay_s: f64,
    /// Slots simulated.
    pub slots: u32,
}

impl Row {
    /// True if the run had no collision, rear-end contact, liveness violation or disagreement.
    pub fn is_safe(&self) -> bool {
        self.collisions == 0
            && self.rear_end == 0
            && self.liveness_violations == 0
            && self.disagreements == 0
    }
}

/// Runs one seed.
pub fn run_one(kind: Kind, faults: &Faults, seed: u64) -> Row {
    let s = scenario_with(kind, faults, seed);
    let report = world::run(&s, false)
        .map(|(r, _)| r)
        .unwrap_or_else(|_| RunReport {
            liveness_violations: s.cars.len(),
            ..Default::default()
        });
    row(&s, &report)
}

fn row(s: &Scenario, r: &RunReport) -> Row {
    let delays: Vec<f64> = r.cars.iter().filter_map(|c| c.delay_s).collect();
    Row {
        seed: s.seed,
        cars: s.cars.len(),
        channel: s.channel.model_name().to_string(),
        max_failures: s.params().paper.max_failures,
        collisions: r.collisions,
        rear_end: r.rear_end,
        liveness_violations: r.liveness_violations,
        disagreements: r.disagreements,
        max_inconsistency_slots: r.max_inconsistency_slots,
        v2v_cars: r
            .cars
            .iter()
            .filter(|c| c.mode == Some(Decided::V2v))
            .count(),
        sd_cars: r
            .cars
            .iter()
            .filter(|c| c.mode == Some(Decided::Sd))
            .count(),
        unconnected_cars: s.cars.iter().filter(|c| !c.driver.is_connected()).count(),
        clock_fault_cars: s
            .cars
            .iter()
            .filter(|c| !ClockFault::is_none(&c.clock))
            .count(),
        sensor_fault_cars: s
            .cars
            .iter()
            .filter(|c| !SensorFault::is_none(&c.sensor_fault))
            .count(),
        max_t_en: r
            .cars
            .iter()
            .flat_map(|c| c.t_en_all.iter().copied())
            .max()
            .unwrap_or(0),
        mean_delay_s: if delays.is_empty() {
            0.0
        } else {
            (delays.iter().sum::<f64>() / delays.len() as f64 * 1000.0).round() / 1000.0
        },
        max_delay_s: (delays.iter().copied().fold(0.0, f64::max) * 1000.0).round() / 1000.0,
        slots: r.slots,
    }
}

/// `K/N`: this process runs the seeds whose index `i` satisfies `i mod N = K − 1`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Shard {
    /// 1-based shard number.
    pub k: u32,
    /// Number of shards.
    pub n: u32,
}

impl std::str::FromStr for Shard {
    type Err = SimError;
    fn from_str(s: &str) -> Result<Shard, SimError> {
        let usage = |m: &str| SimError::Usage(m.to_string());
        let (k, n) = s
            .split_once('/')
            .ok_or_else(|| usage("shard must be K/N, e.g. 3/8"))?;
        let k: u32 = k.parse().map_err(|_| usage("K must be a number"))?;
        let n: u32 = n.parse().map_err(|_| usage("N must be a number"))?;
        if n == 0 || k == 0 || k > n {
            return Err(usage("need 1 <= K <= N"));
        }
        Ok(Shard { k, n })
    }
}

/// Runs seeds `first .. first + count` (this shard's part), in parallel, sorted by seed.
pub fn sweep(
    kind: Kind,
    faults: &Faults,
    first: u64,
    count: u64,
    shard: Option<Shard>,
    progress: &dyn Progress,
) -> Vec<Row> {
    let seeds: Vec<u64> = (0..count)
        .filter(|i| shard.is_none_or(|s| i % u64::from(s.n) == u64::from(s.k - 1)))
        .map(|i| first + i)
        .collect();
    progress.start(seeds.len() as u64);
    let mut rows: Vec<Row> = seeds
        .par_iter()
        .map(|&seed| {
            let r = run_one(kind, faults, seed);
            progress.advance(1);
            r
        })
        .collect();
    progress.finish();
    rows.sort_by_key(|r| r.seed);
    rows
}

/// What a shard file says of itself: its sweep (generator, faults and seeds) and which shard
/// of it it holds — the first line of the file, `# ftic-sim sweep: <sweep>; shard K/N`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ShardHeader {
    /// The sweep's generator, faults and seeds.
    pub sweep: String,
    /// Which shard.
    pub shard: Shard,
}

/// The first line's prefix of a shard file.
const SHARD_LINE: &str = "# ftic-sim sweep: ";

impl ShardHeader {
    /// The header of shard `shard` of the sweep of `kind` with `faults` over `count` seeds from
    /// `first`.
    pub fn new(kind: Kind, faults: &Faults, first: u64, count: u64, shard: Shard) -> ShardHeader {
        ShardHeader {
            sweep: format!("{kind:?}; {faults:?}; seeds {first}..{}", first + count),
            shard,
        }
    }

    fn line(&self) -> String {
        format!(
            "{SHARD_LINE}{}; shard {}/{}\n",
            self.sweep, self.shard.k, self.shard.n
        )
    }

    fn parse(line: &str) -> Option<ShardHeader> {
        let rest = line.strip_prefix(SHARD_LINE)?;
        let (sweep, shard) = rest.rsplit_once("; shard ")?;
        Some(ShardHeader {
            sweep: sweep.to_string(),
            shard: shard.trim().parse().ok()?,
        })
    }
}

/// Writes rows as CSV, after the shard's header line if it is one (a whole sweep's file holds
/// the rows only).
pub fn write_csv(path: &Path, rows: &[Row], header: Option<&ShardHeader>) -> Result<(), SimError> {
    let mut bytes = header
        .map(ShardHeader::line)
        .unwrap_or_default()
        .into_bytes();
    {
        let mut w = csv::Writer::from_writer(&mut bytes);
        for r in rows {
            w.serialize(r).map_err(|e| SimError::csv(path, e))?;
        }
        w.flush().map_err(|e| SimError::io(path, e))?;
    }
    std::fs::write(path, bytes).map_err(|e| SimError::io(path, e))
}

/// Reads rows from CSV, and the shard header if the file has one.
pub fn read_csv(path: &Path) -> Result<(Option<ShardHeader>, Vec<Row>), SimError> {
    let text = std::fs::read_to_string(path).map_err(|e| SimError::io(path, e))?;
    let (header, body) = match text.split_once('\n') {
        Some((first, rest)) if first.starts_with(SHARD_LINE) => (ShardHeader::parse(first), rest),
        _ => (None, text.as_str()),
    };
    let mut r = csv::Reader::from_reader(body.as_bytes());
    let rows = r
        .deserialize()
        .map(|row| row.map_err(|e| SimError::csv(path, e)))
        .collect::<Result<Vec<Row>, SimError>>()?;
    Ok((header, rows))
}

/// Joins shard files into the file a single sweep writes: every file must be a shard of one
/// same sweep, every shard `1..=N` there once; the union of their rows sorted by seed (a seed
/// twice is an error).
pub fn merge(paths: &[&Path]) -> Result<Vec<Row>, SimError> {
    let mut rows = Vec::new();
    let mut first: Option<ShardHeader> = None;
    let mut seen = Vec::new();
    for p in paths {
        let (header, r) = read_csv(p)?;
        let h = header.ok_or_else(|| {
            SimError::ShardSet(format!(
                "{} is no shard file (written without --shard)",
                p.display()
            ))
        })?;
        let f = first.get_or_insert_with(|| h.clone());
        if h.sweep != f.sweep || h.shard.n != f.shard.n {
            return Err(SimError::ShardSet(format!(
                "{} is shard {}/{} of `{}`, not of `{}` ({} shards)",
                p.display(),
                h.shard.k,
                h.shard.n,
                h.sweep,
                f.sweep,
                f.shard.n
            )));
        }
        if seen.contains(&h.shard.k) {
            return Err(SimError::ShardSet(format!(
                "shard {}/{} twice",
                h.shard.k, h.shard.n
            )));
        }
        seen.push(h.shard.k);
        rows.extend(r);
    }
    if let Some(f) = &first {
        let missing: Vec<String> = (1..=f.shard.n)
            .filter(|k| !seen.contains(k))
            .map(|k| format!("{k}/{}", f.shard.n))
            .collect();
        if !missing.is_empty() {
            return Err(SimError::ShardSet(format!(
                "shards {} missing",
                missing.join(", ")
            )));
        }
    }
    rows.sort_by_key(|r| r.seed);
    if let Some(w) = rows.windows(2).find(|w| w[0].seed == w[1].seed) {
        return Err(SimError::DuplicateSeed(w[0].seed));
    }
    Ok(rows)
}

/// Totals over a sweep.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Summary {
    /// Runs.
    pub runs: usize,
    /// Cars.
    pub cars: usize,
    /// Collisions.
    pub collisions: usize,
    /// Rear-end contacts.
    pub rear_end: usize,
    /// Liveness violations.
    pub liveness_violations: usize,
    /// Disagreements.
    pub disagreements: usize,
    /// V2V-decided crossings.
    pub v2v: usize,
    /// SD-decided crossings.
    pub sd: usize,
    /// Cars without V2V.
    pub unconnected: usize,
    /// Connected cars with a clock fault.
    pub clock_faults: usize,
    /// Connected cars with a sensor fault.
    pub sensor_faults: usize,
    /// Sum over runs of the run's mean delay times its cars, seconds (the mean per car is this
    /// over `cars`).
    pub delay_car_s: f64,
    /// Longest delay of a car over all runs, seconds.
    pub max_delay_s: f64,
    /// Longest inconsistency over all runs.
    pub max_inconsistency_slots: u32,
    /// Largest t_EN over all runs.
    pub max_t_en: u32,
}

impl Summary {
    /// True if no run had a collision, a rear-end contact, a liveness violation or a
    /// disagreement (the sweep's exit rule).
    pub fn is_safe(&self) -> bool {
        self.collisions == 0
            && self.rear_end == 0
            && self.liveness_violations == 0
            && self.disagreements == 0
    }

    /// True if no run had a collision, a rear-end contact or a disagreement (cars stopped for
    /// good are allowed: `sweep --stops-allowed`).
    pub fn is_collision_free(&self) -> bool {
        self.collisions == 0 && self.rear_end == 0 && self.disagreements == 0
    }
}

/// Sums rows.
pub fn summarize(rows: &[Row]) -> Summary {
    rows.iter().fold(Summary::default(), |mut s, r| {
        s.runs += 1;
        s.cars += r.cars;
        s.collisions += r.collisions;
        s.rear_end += r.rear_end;
        s.liveness_violations += r.liveness_violations;
        s.disagreements += r.disagreements;
        s.v2v += r.v2v_cars;
        s.sd += r.sd_cars;
        s.unconnected += r.unconnected_cars;
        s.clock_faults += r.clock_fault_cars;
        s.sensor_faults += r.sensor_fault_cars;
        s.delay_car_s += r.mean_delay_s * r.cars as f64;
        s.max_delay_s = s.max_delay_s.max(r.max_delay_s);
        s.max_inconsistency_slots = s.max_inconsistency_slots.max(r.max_inconsistency_slots);
        s.max_t_en = s.max_t_en.max(r.max_t_en);
        s
    })
}

impl fmt::Display for Summary {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let connected = self.cars - self.unconnected.min(self.cars);
        let share = |x: usize| {
            if connected == 0 {
                0.0
            } else {
                100.0 * x as f64 / connected as f64
            }
        };
        write!(
            f,
            "runs {}  cars {}\ncollisions {}  rear-end {}  liveness violations {}  disagreements {}\nmode share: V2V {:.1} %  SD {:.1} %\nlongest V2V/SD inconsistency {} slots  largest t_EN {} slots",
            self.runs,
            self.cars,
            self.collisions,
            self.rear_end,
            self.liveness_violations,
            self.disagreements,
            share(self.v2v),
            share(self.sd),
            self.max_inconsistency_slots,
            self.max_t_en
        )?;
        write!(
            f,
            "\nmean delay {:.2} s (run means weighted by cars)  longest {:.1} s",
            self.delay_car_s / self.cars.max(1) as f64,
            self.max_delay_s
        )?;
        if self.unconnected > 0 {
            write!(
                f,
                "\ncars without V2V {} ({:.1} %); mode shares are of the connected cars",
                self.unconnected,
                100.0 * self.unconnected as f64 / self.cars.max(1) as f64
            )?;
        }
        if self.clock_faults > 0 {
            write!(f, "\ncars with a clock fault {}", self.clock_faults)?;
        }
        if self.sensor_faults > 0 {
            write!(f, "\ncars with a sensor fault {}", self.sensor_faults)?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::report::progress::Silent;

    /// Two shards of one sweep merge into exactly the single run's rows; a shard of another
    /// sweep, a missing shard, a shard twice and a file written without `--shard` are refused.
    #[test]
    fn merge_takes_one_whole_sweep_only() {
        let dir = std::env::temp_dir().join(format!("ftic-merge-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let shard = |kind, k| {
            let s = Shard { k, n: 2 };
            let rows = sweep(kind, &Faults::NONE, 1, 6, Some(s), &Silent);
            let path = dir.join(format!("{kind:?}-{k}.csv"));
            let header = ShardHeader::new(kind, &Faults::NONE, 1, 6, s);
            write_csv(&path, &rows, Some(&header)).unwrap();
            path
        };
        let (a1, a2) = (shard(Kind::Rounds, 1), shard(Kind::Rounds, 2));
        let whole = sweep(Kind::Rounds, &Faults::NONE, 1, 6, None, &Silent);
        assert_eq!(merge(&[&a2, &a1]).unwrap(), whole);
        let other = shard(Kind::Traffic(0.1), 2);
        let refused = |paths: &[&Path]| matches!(merge(paths), Err(SimError::ShardSet(_)));
        assert!(refused(&[&a1, &other]));
        assert!(refused(&[&a1]));
        assert!(refused(&[&a1, &a1]));
        let plain = dir.join("plain.csv");
        write_csv(&plain, &whole, None).unwrap();
        assert!(refused(&[&plain]));
        // a whole sweep's file holds the rows only, as before
        assert!(std::fs::read_to_string(&plain)
            .unwrap()
            .starts_with("seed,"));
        std::fs::remove_dir_all(&dir).ok();
    }
}
