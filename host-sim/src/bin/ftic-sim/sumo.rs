//! `sumo` and `efficiency`: ftic in SUMO over TraCI, and side by side with SUMO's junction
//! controls.

use crate::{exit, say, say_raw};
use clap::Args;
use ftic_host_sim::scenario::demand;
use ftic_host_sim::scenario::source::Source;
use ftic_host_sim::sumo::cosim::CosimDemand;
use ftic_host_sim::{sumo::efficiency, SimError};
use std::path::PathBuf;
use std::process::ExitCode;

#[derive(Args)]
pub struct SumoArgs {
    /// Poisson demand `RATE:SEED[:perfect|harsh|silent]`, cars per second per lane, as
    /// `ftic-sim efficiency` draws it.
    #[arg(long, default_value = "0.1:1")]
    demand: String,
    /// Seconds of demand.
    #[arg(long, default_value_t = 120.0)]
    duration: f64,
    /// Your SUMO route file instead of --demand: every vehicle or trip must drive one movement
    /// of the junction (two edges, docs/SUMO.md); --demand's SEED and RADIO still apply.
    #[arg(long)]
    routes: Option<PathBuf>,
    /// A built-in junction (`ftic-sim list`; the paper's cross by default), or with --net the id
    /// of the network's junction to run (default: its only one with more than two arms).
    #[arg(long)]
    junction: Option<String>,
    /// Your SUMO network: ftic runs on its junction (`ftic-sim junction FILE` shows what it
    /// reads), SUMO on the network itself.
    #[arg(long)]
    net: Option<PathBuf>,
    /// Start sumo-gui instead of sumo.
    #[arg(long)]
    gui: bool,
    /// The share of vehicles that SUMO drives itself (cars without V2V: SUMO's
    /// car-following and right of way), drawn with the demand's seed.
    #[arg(long, default_value_t = 0.0)]
    humans: f64,
    /// Directory for SUMO's network, routes and outputs (tripinfo, FCD, SSM).
    #[arg(long, default_value = "target/cosim")]
    out: PathBuf,
    /// Print one JSON object instead of the summary.
    #[arg(long)]
    json: bool,
}

impl SumoArgs {
    /// Runs the subcommand.
    pub fn exec(self) -> Result<ExitCode, SimError> {
        let SumoArgs {
            demand,
            duration,
            routes,
            junction,
            net,
            gui,
            humans,
            out,
            json,
        } = self;
        if !(0.0..=1.0).contains(&humans) {
            return Err(SimError::Usage("--humans must be in 0..=1".into()));
        }
        let Source::Demand {
            rate,
            seed,
            radio,
            duration_s: None,
        } = Source::demand(&demand)?
        else {
            return Err(SimError::Usage(
                "--demand takes RATE:SEED[:RADIO] (and --duration the seconds)".into(),
            ));
        };
        if !(duration.is_finite() && duration > 0.0) {
            return Err(SimError::Usage("--duration must be positive".into()));
        }
        let demand = match routes {
            Some(path) => CosimDemand::Routes { path, seed },
            None => CosimDemand::Poisson {
                rate,
                duration_s: duration,
                seed,
            },
        };
        let opts = ftic_host_sim::sumo::cosim::CosimOptions {
            demand,
            radio,
            gui,
            net,
            junction,
            dir: out,
            humans,
        };
        let report = ftic_host_sim::sumo::cosim::run(&opts)?;
        if json {
            say!("{}", serde_json::to_string(&report)?);
        } else {
            say!("{report}");
        }
        Ok(exit(report.is_safe()))
    }
}

#[derive(Args)]
pub struct EfficiencyArgs {
    /// Demands, cars per second per lane, comma-separated.
    #[arg(long, value_delimiter = ',', default_value = "0.02,0.05,0.1,0.15,0.2")]
    rates: Vec<f64>,
    /// Seeds per rate.
    #[arg(long, default_value_t = 3)]
    seeds: u64,
    /// Seconds of demand, comma-separated: every rate runs once per duration, and with more than
    /// one the report says whether ftic's longest wait grows with the duration (e.g. `300,1800`).
    #[arg(long, value_delimiter = ',', default_values_t = [demand::DURATION_S])]
    duration: Vec<f64>,
    /// ftic in the paper's model (every departure of ours off).
    #[arg(long)]
    paper_rules: bool,
    /// Output folder (efficiency.csv, efficiency.svg).
    #[arg(long, default_value = "docs/efficiency")]
    out: PathBuf,
    /// Keep SUMO's network, route, tripinfo and statistics files under OUT/sumo.
    #[arg(long)]
    keep_sumo: bool,
    /// The junction: a built-in one (`ftic-sim list`) or a SUMO network (`NET.net.xml`, or
    /// `NET.net.xml#ID` for its junction ID); the paper's cross by default. ftic and SUMO's three
    /// controls run it with the same demand per incoming lane.
    #[arg(long)]
    junction: Option<String>,
}

impl EfficiencyArgs {
    /// Runs the subcommand.
    pub fn exec(self) -> Result<ExitCode, SimError> {
        let EfficiencyArgs {
            rates,
            seeds,
            duration,
            paper_rules,
            out,
            keep_sumo,
            junction,
        } = self;
        let plan = efficiency::Plan {
            rates,
            seeds,
            durations_s: duration,
            paper: paper_rules,
            junction,
        };
        plan.validate()?;
        let sumo = ftic_host_sim::sumo::Sumo::find()?;
        let cells = efficiency::write_all(&plan, &sumo, &out, keep_sumo)?;
        say_raw!("{}", efficiency::report(&plan, &sumo, &cells));
        say!(
            "wrote efficiency.csv and efficiency.svg to {}",
            out.display()
        );
        Ok(exit(efficiency::ftic_is_safe(&cells)))
    }
}
