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
    /// Check the protocol on this junction instead (a built-in name, a junction file or a SUMO
    /// network, docs/JUNCTIONS.md): every pair of movements from different lanes and the
    /// conflicting triples, with every loss pattern of the horizons, then the simulator's
    /// mixed, clock, sensor, map, sensor-channel, route, path-following and standing-humans
    /// grids on its movements (the cross's pipeline, sight and holding grids and the physical
    /// check are not run).
    #[arg(long, value_name = "SOURCE")]
    junction: Option<String>,
    /// The junction of a SUMO network given to `--junction`.
    #[arg(long, value_name = "ID")]
    junction_id: Option<String>,
    /// With --junction: only the protocol cases, not the simulator grids on the junction.
    #[arg(long, requires = "junction")]
    no_grids: bool,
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
            junction,
            junction_id,
            no_grids,
        } = self;
        let params = Params {
            rules: ftic_core::Rules {
                ack_linger: !no_linger,
                ..Params::unsigned().rules
            },
            ..Params::unsigned()
        }
        .with_max_failures(max_failures);
        if let Some(source) = junction {
            let map = ftic_host_sim::junction::load(&source, junction_id.as_deref())?;
            let cases = check::junction::cases(&map, params, horizon2, horizon3);
            let reports = check::junction::run(&cases);
            for r in &reports {
                say!("{r}");
            }
            let mut violations: u64 = reports.iter().map(|r| r.violation_count).sum();
            say!(
                "{}: {} cases, violations {violations}",
                map.name,
                reports.len()
            );
            if no_grids {
                return Ok(exit(violations == 0));
            }
            // a scenario names one junction of a network as NET.net.xml#ID
            let spec = match &junction_id {
                Some(id) => format!("{source}#{id}"),
                None => source.clone(),
            };
            let site = check::parts::Site::on(&spec)?;
            for (what, r) in check::junction::grids(&site, &params) {
                say!("{what}: {r}");
                violations += r.violations();
            }
            say!("violations {violations}");
            return Ok(exit(violations == 0));
        }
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
