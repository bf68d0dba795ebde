//! `run`, `diagram` and `demo`: one scenario, its time diagram, the built-in ones.

use crate::args::{HilArgs, SourceArgs};
use crate::{exit, say, say_raw};
use clap::Args;
use ftic_host_sim::{report::diagram, run, SimError};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Args)]
pub struct RunArgs {
    #[command(flatten)]
    src: SourceArgs,
    /// Write the per-slot trace as JSON lines.
    #[arg(long)]
    trace: Option<PathBuf>,
    /// Write the time–space diagram (position along the route against time, per arm) as SVG.
    #[arg(long)]
    time_space: Option<PathBuf>,
    /// Write the per-car table (route, mode, t_EN, rounds, fallbacks, crossing, delay) as CSV.
    #[arg(long)]
    cars_csv: Option<PathBuf>,
    /// Print one JSON object instead of the summary.
    #[arg(long)]
    json: bool,
    #[command(flatten)]
    hil: HilArgs,
}

impl RunArgs {
    /// Runs the subcommand.
    pub fn exec(self) -> Result<ExitCode, SimError> {
        let RunArgs {
            src,
            trace,
            time_space,
            cars_csv,
            json,
            hil,
        } = self;
        let s = src.load()?;
        let keep = trace.is_some() || time_space.is_some();
        let mut in_time = true;
        let (report, records) = match hil.options(&s)? {
            Some(opts) => {
                let (report, records, ecu) = ftic_host_sim::ecu::hil::run(&s, opts, keep)?;
                eprint!("{ecu}");
                in_time = ecu.stats.deadline_misses == 0;
                (report, records)
            }
            None => run(&s, keep)?,
        };
        if let Some(path) = trace {
            ftic_host_sim::world::trace::write_jsonl(&path, &records)?;
        }
        if let Some(path) = time_space {
            ftic_host_sim::report::time_space::write_svg(&path, &s, &records)?;
        }
        if let Some(path) = cars_csv {
            ftic_host_sim::report::time_space::write_cars_csv(&path, &report)?;
        }
        if json {
            say!("{}", serde_json::to_string(&report)?);
        } else {
            say_raw!("{report}");
        }
        Ok(exit(report.is_safe() && in_time))
    }
}

#[derive(Args)]
pub struct DiagramArgs {
    #[command(flatten)]
    src: SourceArgs,
    /// Also write it as SVG.
    #[arg(long)]
    svg: Option<PathBuf>,
    /// Last slot to draw (default: a few slots past the last MAINCTRL).
    #[arg(long)]
    slots: Option<u32>,
}

impl DiagramArgs {
    /// Runs the subcommand.
    pub fn exec(self) -> Result<ExitCode, SimError> {
        let DiagramArgs { src, svg, slots } = self;
        let s = src.load()?;
        let (_, records) = run(&s, true)?;
        let d = diagram::Diagram::from_trace(&s, &records, slots);
        say_raw!("{}", d.to_text());
        if let Some(path) = svg {
            std::fs::write(&path, d.to_svg()).map_err(|e| SimError::io(&path, e))?;
        }
        Ok(ExitCode::SUCCESS)
    }
}
