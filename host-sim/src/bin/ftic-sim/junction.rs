//! `junction`: read a junction (built-in, junction file or SUMO network) and print its lanes,
//! movements, zones and conflict matrix; optionally draw it.

use crate::say_raw;
use clap::Args;
use ftic_host_sim::{junction, SimError};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Args)]
pub struct JunctionArgs {
    /// A built-in junction (`cross`, `t`, `cross2`, `five`: `ftic-sim list`), a junction file
    /// (TOML, docs/JUNCTIONS.md) or a SUMO network (`*.net.xml`).
    source: String,
    /// The junction of a SUMO network to read (default: the only one with more than two arms).
    #[arg(long)]
    junction: Option<String>,
    /// Write an SVG of the lanes, paths and zones here.
    #[arg(long)]
    svg: Option<PathBuf>,
    /// Write the junction as Rust source for a `no_std` target here (constant tables and a
    /// `build()` through the core's builder: what the firmware's cost image measures on).
    #[arg(long)]
    rust: Option<PathBuf>,
}

impl JunctionArgs {
    /// Runs the subcommand.
    pub fn exec(self) -> Result<ExitCode, SimError> {
        let map = junction::load(&self.source, self.junction.as_deref())?;
        say_raw!("{}", junction::report::describe(&map));
        if let Some(path) = &self.svg {
            let svg = junction::report::svg(&map).ok_or_else(|| {
                SimError::Usage(format!(
                    "{}: given without paths, nothing to draw",
                    map.name
                ))
            })?;
            std::fs::write(path, svg).map_err(|e| SimError::io(path, e))?;
        }
        if let Some(path) = &self.rust {
            let command = format!("ftic-sim junction {} --rust", self.source);
            let text = junction::rust_source::rust_source(&map, &command);
            std::fs::write(path, text).map_err(|e| SimError::io(path, e))?;
        }
        Ok(ExitCode::SUCCESS)
    }
}
