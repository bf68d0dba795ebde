//! `sweep` and `merge`: many seeded runs over all cores, and shard CSVs joined.

use crate::args::MixArgs;
use crate::progress::Bar;
use crate::{exit, say};
use clap::Args;
use ftic_host_sim::scenario::seeded;
use ftic_host_sim::{report::sweep, Scenario, SimError};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

#[derive(Args)]
pub struct SweepArgs {
    /// Number of seeds.
    #[arg(long, default_value_t = 1000)]
    runs: u64,
    /// First seed.
    #[arg(long, default_value_t = 1)]
    first_seed: u64,
    /// Generate Poisson traffic with this rate (cars/s per lane) instead of single rounds.
    #[arg(long, conflicts_with = "demand")]
    traffic: Option<f64>,
    /// The efficiency benchmark's demand (300 s of Poisson arrivals) with this rate (cars/s
    /// per lane) instead of single rounds, over `--radio`.
    #[arg(long)]
    demand: Option<f64>,
    /// Random queues instead of single rounds: one to four cars on two to four arms, every car
    /// on a route of its own, a share `--unconnected` of human drivers, perfect, lossy or no
    /// radio (docs/ROBUSTNESS.md). A failing run is shrunk to the smallest failing scenario,
    /// written next to the CSV (`OUT.failing.toml`).
    #[arg(long, conflicts_with_all = ["demand", "traffic"])]
    queues: bool,
    /// With --demand: the channel (perfect, harsh: the paper's correlated xi = 0.9, silent: no
    /// radio).
    #[arg(long, default_value = "perfect", requires = "demand")]
    radio: ftic_host_sim::air::radio::Radio,
    #[command(flatten)]
    mix: MixArgs,
    /// Run only shard K of N (1-based), e.g. for a Slurm array job: --shard $SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT.
    #[arg(long)]
    shard: Option<ftic_host_sim::report::sweep::Shard>,
    /// CSV output.
    #[arg(long, default_value = "sweep.csv")]
    out: PathBuf,
    /// No progress bar.
    #[arg(long)]
    quiet: bool,
    /// Cars stopped for good (liveness violations) do not fail the sweep, only collisions,
    /// rear-end contacts and disagreements do: for attacks whose safe outcome is a stop
    /// before the line (a forged frame that marks a lane blind, docs/SECURITY.md).
    #[arg(long)]
    stops_allowed: bool,
}

impl SweepArgs {
    /// Runs the subcommand.
    pub fn exec(self) -> Result<ExitCode, SimError> {
        let SweepArgs {
            runs,
            first_seed,
            traffic,
            demand,
            radio,
            queues,
            mix,
            shard,
            out,
            quiet,
            stops_allowed,
        } = self;
        let (unconnected, faults) = mix.parse()?;
        if queues {
            let bar = Bar::new(quiet, "{bar:40} {pos}/{len} runs  {per_sec}  eta {eta}");
            let kind = seeded::Kind::Queues(unconnected);
            let rows = sweep::sweep(kind, &faults, first_seed, runs, shard, &bar);
            shrink_first_failure(kind, &faults, &rows, &out)?;
            let header = shard.map(|k| sweep::ShardHeader::new(kind, &faults, first_seed, runs, k));
            return write_sweep(&out, &rows, header.as_ref(), stops_allowed);
        }
        let kind = match (demand, traffic, unconnected > 0.0) {
            (Some(_), _, true) => {
                return Err(SimError::Usage(
                    "--demand runs connected cars only (no --unconnected)".into(),
                ))
            }
            (Some(rate), _, false) if !(rate.is_finite() && rate > 0.0) => {
                return Err(SimError::Usage("--demand must be a positive rate".into()))
            }
            (Some(rate), _, false) => seeded::Kind::Demand {
                rate,
                radio,
                duration_s: ftic_host_sim::scenario::demand::DURATION_S,
            },
            (None, None, false) => seeded::Kind::Rounds,
            (None, None, true) => seeded::Kind::MixedRounds(unconnected),
            (None, Some(rate), false) => seeded::Kind::Traffic(rate),
            (None, Some(rate), true) => seeded::Kind::MixedTraffic { rate, unconnected },
        };
        let bar = Bar::new(quiet, "{bar:40} {pos}/{len} runs  {per_sec}  eta {eta}");
        let rows = sweep::sweep(kind, &faults, first_seed, runs, shard, &bar);
        let header = shard.map(|k| sweep::ShardHeader::new(kind, &faults, first_seed, runs, k));
        write_sweep(&out, &rows, header.as_ref(), stops_allowed)
    }
}

#[derive(Args)]
pub struct MergeArgs {
    /// Shard CSV files.
    #[arg(required = true)]
    inputs: Vec<PathBuf>,
    /// Merged CSV output.
    #[arg(long, default_value = "sweep.csv")]
    out: PathBuf,
}

impl MergeArgs {
    /// Runs the subcommand.
    pub fn exec(self) -> Result<ExitCode, SimError> {
        let MergeArgs { inputs, out } = self;
        let paths: Vec<&Path> = inputs.iter().map(|p| p.as_path()).collect();
        write_sweep(&out, &sweep::merge(&paths)?, None, false)
    }
}

/// Shrinks the first unsafe run of `rows` ([`ftic_host_sim::scenario::queues::shrink`]) and writes it as
/// `OUT.failing.toml`.
fn shrink_first_failure(
    kind: seeded::Kind,
    faults: &seeded::Faults,
    rows: &[sweep::Row],
    out: &Path,
) -> Result<(), SimError> {
    let Some(row) = rows.iter().find(|r| !r.is_safe()) else {
        return Ok(());
    };
    let s = seeded::scenario_with(kind, faults, row.seed);
    let fails = |t: &Scenario| ftic_host_sim::run(t, false).is_ok_and(|(r, _)| !r.is_safe());
    let small = ftic_host_sim::scenario::queues::shrink(&s, &fails, 400);
    let path = PathBuf::from(format!("{}.failing.toml", out.display()));
    let text = small
        .to_toml()
        .map_err(|e| SimError::Usage(e.to_string()))?;
    std::fs::write(&path, text).map_err(|e| SimError::io(&path, e))?;
    say!(
        "seed {} failed; shrunk to {} cars: {}",
        row.seed,
        small.cars.len(),
        path.display()
    );
    Ok(())
}

/// Writes a sweep's CSV and prints its summary; exit 2 on any collision, rear-end contact,
/// disagreement or (unless `stops_allowed`) liveness violation.
fn write_sweep(
    out: &Path,
    rows: &[sweep::Row],
    header: Option<&sweep::ShardHeader>,
    stops_allowed: bool,
) -> Result<ExitCode, SimError> {
    sweep::write_csv(out, rows, header)?;
    let s = sweep::summarize(rows);
    say!("{s}\nwrote {}", out.display());
    Ok(exit(if stops_allowed {
        s.is_collision_free()
    } else {
        s.is_safe()
    }))
}
