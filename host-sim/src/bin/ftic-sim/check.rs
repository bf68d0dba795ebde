//! `check`: the exhaustive protocol check and the simulator grids.

use crate::{exit, say};
use clap::Args;
use ftic_core::Params;
use ftic_host_sim::{check, SimError};
use std::process::ExitCode;

#[derive(Args)]
pub struct CheckArgs {
    /// `F` (small, so that the horizon covers bursts longer than it).
    #[arg(long, default_value_t = 3)]
    max_failures: u16,
    /// Lossy slots explored with 2 cars.
    #[arg(long, default_value_t = 12)]
    horizon2: u32,
    /// Lossy slots explored with 3 cars (per link: 64 patterns per slot).
    #[arg(long, default_value_t = 6)]
    horizon3: u32,
    /// Lossy slots of the physical check (4^h simulator runs).
    #[arg(long, default_value_t = 7)]
    horizon_physical: u32,
    /// Lossy and attacked slots of the adversary cases with 2 cars (3 cars: two fewer).
    #[arg(long, default_value_t = 8)]
    horizon_adversary: u32,
    /// Alg. 2a exactly as the paper writes it: no ACK linger after MAINCTRL.
    #[arg(long)]
    no_linger: bool,
}

impl CheckArgs {
    /// Runs the subcommand.
    pub fn exec(self) -> Result<ExitCode, SimError> {
        let CheckArgs {
            max_failures,
            horizon2,
            horizon3,
            horizon_physical,
            horizon_adversary,
            no_linger,
        } = self;
        let params = Params {
            rules: ftic_core::Rules {
                ack_linger: !no_linger,
                ..Params::unsigned().rules
            },
            ..Params::unsigned()
        }
        .with_max_failures(max_failures);
        let summary = check::run_all(&check::CheckConfig {
            params,
            horizon2,
            horizon3,
            horizon_physical,
            horizon_adversary,
        });
        say!("{summary}");
        Ok(exit(summary.violations() == 0))
    }
}
