//! `ftic-sim`: run, draw and sweep ftic scenarios on the host. One file per family of
//! subcommands, each subcommand one `Args` struct with its `exec`; this file parses and
//! dispatches.

mod args;
mod check;
mod junction;
mod paper;
mod progress;
mod run;
mod sumo;
mod sweep;

use clap::{Parser, Subcommand};
use ftic_host_sim::{report::diagram, Scenario, SimError};
use std::process::ExitCode;

/// Writes to stdout like `print!`, but a closed pipe (`ftic-sim … | head`) is not an error: the
/// rest of the output is dropped quietly instead of panicking. Other write errors are reported on
/// stderr.
pub fn emit(args: std::fmt::Arguments<'_>) {
    use std::io::Write;
    if let Err(e) = std::io::stdout().lock().write_fmt(args) {
        if e.kind() != std::io::ErrorKind::BrokenPipe {
            eprintln!("ftic-sim: stdout: {e}");
        }
    }
}

/// `println!` through [`emit`].
#[macro_export]
macro_rules! say {
    ($($t:tt)*) => { $crate::emit(format_args!("{}\n", format_args!($($t)*))) };
}

/// `print!` through [`emit`].
#[macro_export]
macro_rules! say_raw {
    ($($t:tt)*) => { $crate::emit(format_args!($($t)*)) };
}

#[derive(Parser)]
#[command(
    name = "ftic-sim",
    version,
    about = "Simulate the fault-tolerant V2V intersection-crossing protocol (Savic, Schiller, Papatriantafilou)"
)]
struct Cli {
    #[command(subcommand)]
    cmd: Cmd,
}

#[derive(Subcommand)]
enum Cmd {
    /// Run one scenario and print a summary (or JSON).
    Run(run::RunArgs),
    /// Print the slot-by-slot time diagram of the ENTER exchange (paper Fig. 6).
    Diagram(run::DiagramArgs),
    /// Run every built-in scenario (the paper's Fig. 6 cases and more): diagrams and summaries.
    Demo,
    /// Many seeded random runs over all cores, one CSV row per run, and a summary.
    Sweep(sweep::SweepArgs),
    /// Join shard CSVs into the file a single sweep writes, and print the summary.
    Merge(sweep::MergeArgs),
    /// Exhaustive protocol check over every receive-omission pattern up to a horizon; exits 2
    /// on any violation.
    Check(check::CheckArgs),
    /// Reproduce the paper's Sec. V: CSVs and SVG figures (Fig. 7, 8, 9a, 9b) in DIR.
    Paper(paper::PaperArgs),
    /// Export one car's conformance vector (every slot's inputs and expected outputs) for the
    /// firmware replay.
    Vector(paper::VectorArgs),
    /// Compare two conformance vectors of one run in every field but the frame bytes (sensor
    /// inputs, frames received and sent, acceleration bits, mode, phase): shows that a new wire
    /// format changed no decision. Exits 2 at the first field that differs.
    VectorDiff(paper::VectorDiffArgs),
    /// Co-simulate with SUMO over TraCI (docs/SUMO.md): ftic's controllers decide, SUMO moves the
    /// cars on an unregulated junction and is the independent safety oracle (collisions, SSM
    /// time-to-collision and post-encroachment time), next to ftic's own monitor. Needs SUMO;
    /// exits 2 on a collision in either monitor or a vehicle that did not arrive.
    Sumo(sumo::SumoArgs),
    /// Efficiency side by side with SUMO's junction controls on the same Poisson demand: time
    /// loss per car, throughput (docs/EFFICIENCY.md). Needs SUMO (bench/efficiency/run.sh
    /// installs it); exits 2 if an ftic car collided.
    Efficiency(sumo::EfficiencyArgs),
    /// Read a junction (built-in, junction file or SUMO network) and print its lanes, movements,
    /// conflict zones and conflict matrix (docs/JUNCTIONS.md); `--svg` draws it.
    Junction(junction::JunctionArgs),
    /// Print a scenario as TOML (e.g. a sweep's random round, to edit and rerun).
    Export(args::SourceArgs),
    /// List the built-in scenarios and junctions.
    List,
}

/// Exit 0 if `safe`, else 2.
fn exit(safe: bool) -> ExitCode {
    if safe {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(2)
    }
}

/// Runs every built-in scenario: diagrams and summaries.
fn demo() -> Result<ExitCode, SimError> {
    let runs = diagram::demo()?;
    for (d, report) in &runs {
        say!("{}", d.to_text());
        say!("{report}");
    }
    Ok(exit(runs.iter().all(|(_, r)| r.is_safe())))
}

/// Lists the built-in scenarios and junctions.
fn list() -> Result<ExitCode, SimError> {
    say!("scenarios (run --builtin NAME):");
    for name in Scenario::BUILTINS {
        if let Some(s) = Scenario::builtin(name) {
            say!("  {name:<14} {}", s.description);
        }
    }
    say!("junctions (junction NAME; docs/JUNCTIONS.md):");
    for (name, what) in ftic_host_sim::junction::BUILTINS {
        say!("  {name:<14} {what}");
    }
    Ok(ExitCode::SUCCESS)
}

fn real_main() -> Result<ExitCode, SimError> {
    match Cli::parse().cmd {
        Cmd::Run(a) => a.exec(),
        Cmd::Diagram(a) => a.exec(),
        Cmd::Demo => demo(),
        Cmd::Sweep(a) => a.exec(),
        Cmd::Merge(a) => a.exec(),
        Cmd::Check(a) => a.exec(),
        Cmd::Paper(a) => a.exec(),
        Cmd::Vector(a) => a.exec(),
        Cmd::VectorDiff(a) => a.exec(),
        Cmd::Sumo(a) => a.exec(),
        Cmd::Efficiency(a) => a.exec(),
        Cmd::Junction(a) => a.exec(),
        Cmd::Export(src) => {
            say_raw!("{}", src.load()?.to_toml()?);
            Ok(ExitCode::SUCCESS)
        }
        Cmd::List => list(),
    }
}

fn main() -> ExitCode {
    match real_main() {
        Ok(c) => c,
        Err(e) => {
            eprintln!("ftic-sim: {e}");
            ExitCode::from(1)
        }
    }
}
