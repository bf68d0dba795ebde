//! `paper` and `vector`: the paper's Sec. V reproduction, and a car's conformance vector for
//! the firmware replay.

use crate::args::SourceArgs;
use crate::progress::Bar;
use crate::say;
use clap::Args;
use ftic_host_sim::{report::paper, SimError};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Args)]
pub struct PaperArgs {
    /// Output folder.
    #[arg(long, default_value = "docs/reproduction")]
    out: PathBuf,
    /// Monte Carlo rounds per expected-delay point.
    #[arg(long, default_value_t = 20_000)]
    delay_runs: u64,
    /// Monte Carlo rounds per V2V-probability point.
    #[arg(long, default_value_t = 20_000)]
    p_v2v_runs: u64,
    /// Seed.
    #[arg(long, default_value_t = 1)]
    seed: u64,
    /// No progress bar.
    #[arg(long)]
    quiet: bool,
}

impl PaperArgs {
    /// Runs the subcommand.
    pub fn exec(self) -> Result<ExitCode, SimError> {
        let PaperArgs {
            out,
            delay_runs,
            p_v2v_runs,
            seed,
            quiet,
        } = self;
        let b = paper::Budget {
            delay_runs,
            p_v2v_runs,
            seed,
        };
        let bar = Bar::new(quiet, "{bar:40} {pos}/{len} Monte Carlo points  eta {eta}");
        let (d, p) = paper::write_all(&out, b, &bar)?;
        say!(
            "wrote {} delay points and {} V2V-probability points, with figures, to {}",
            d.len(),
            p.len(),
            out.display()
        );
        Ok(ExitCode::SUCCESS)
    }
}

#[derive(Args)]
pub struct VectorArgs {
    #[command(flatten)]
    src: SourceArgs,
    /// UID of the car.
    #[arg(long)]
    uid: u32,
    /// Record at most this many slots.
    #[arg(long, default_value_t = 10_000)]
    max_slots: u32,
    /// Output file.
    #[arg(long)]
    out: PathBuf,
}

impl VectorArgs {
    /// Runs the subcommand.
    pub fn exec(self) -> Result<ExitCode, SimError> {
        let VectorArgs {
            src,
            uid,
            max_slots,
            out,
        } = self;
        let s = src.load()?;
        let index = s
            .cars
            .iter()
            .position(|c| c.uid == uid)
            .ok_or(SimError::Usage(format!("no car with uid {uid}")))?;
        let bytes = ftic_host_sim::world::vector(&s, index, max_slots)?;
        std::fs::write(&out, &bytes).map_err(|e| SimError::io(&out, e))?;
        say!("wrote {} bytes to {}", bytes.len(), out.display());
        Ok(ExitCode::SUCCESS)
    }
}

#[derive(Args)]
pub struct VectorDiffArgs {
    /// The vector before (e.g. `git show REV:firmware/vectors/fig6b_car2.bin > old.bin`).
    old: PathBuf,
    /// The vector after.
    new: PathBuf,
}

impl VectorDiffArgs {
    /// Runs the subcommand.
    pub fn exec(self) -> Result<ExitCode, SimError> {
        let read = |p: &PathBuf| std::fs::read(p).map_err(|e| SimError::io(p, e));
        let (old, new) = (read(&self.old)?, read(&self.new)?);
        match ftic_host_sim::report::vector_diff::compare(&old, &new) {
            Ok(a) => {
                say!("{}: {a}", self.new.display());
                Ok(ExitCode::SUCCESS)
            }
            Err(e) => {
                say!("{}: {e}", self.new.display());
                Ok(ExitCode::from(2))
            }
        }
    }
}
