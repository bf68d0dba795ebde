//! `ftic-sim`: run, draw and sweep ftic scenarios on the host.

use clap::{Args, Parser, Subcommand};
use ftic_host_sim::{diagram, run, RunReport, Scenario};
use std::io::Write;
use std::path::PathBuf;
use std::process::ExitCode;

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

#[derive(Args)]
struct Source {
    /// Scenario file (TOML).
    file: Option<PathBuf>,
    /// A built-in scenario: fig6a, fig6b, fig6c, fig6d, fig6-fallback, crossroads.
    #[arg(long, conflicts_with = "file")]
    builtin: Option<String>,
    /// The sweep's random round for this seed (see `ftic-sim sweep`).
    #[arg(long, conflicts_with_all = ["file", "builtin"])]
    random: Option<u64>,
    /// Poisson traffic `RATE:SEED` as in `ftic-sim sweep --traffic RATE`.
    #[arg(long, conflicts_with_all = ["file", "builtin", "random"])]
    traffic: Option<String>,
    /// Override the scenario's seed.
    #[arg(long)]
    seed: Option<u64>,
}

#[derive(Subcommand)]
enum Cmd {
    /// Run one scenario and print a summary (or JSON).
    Run {
        #[command(flatten)]
        src: Source,
        /// Write the per-slot trace as JSON lines.
        #[arg(long)]
        trace: Option<PathBuf>,
        /// Print one JSON object instead of the summary.
        #[arg(long)]
        json: bool,
    },
    /// Print the slot-by-slot time diagram of the ENTER exchange (paper Fig. 6).
    Diagram {
        #[command(flatten)]
        src: Source,
        /// Also write it as SVG.
        #[arg(long)]
        svg: Option<PathBuf>,
        /// Last slot to draw (default: a few slots past the last MAINCTRL).
        #[arg(long)]
        slots: Option<u32>,
    },
    /// Run every built-in scenario (the paper's Fig. 6 cases and more): diagrams and summaries.
    Demo,
    /// Many seeded random runs over all cores, one CSV row per run, and a summary.
    Sweep {
        /// Number of seeds.
        #[arg(long, default_value_t = 1000)]
        runs: u64,
        /// First seed.
        #[arg(long, default_value_t = 1)]
        first_seed: u64,
        /// Generate Poisson traffic with this rate (cars/s per lane) instead of single rounds.
        #[arg(long)]
        traffic: Option<f64>,
        /// Run only shard K of N (1-based), e.g. for a Slurm array job: --shard $SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT.
        #[arg(long)]
        shard: Option<ftic_host_sim::sweep::Shard>,
        /// CSV output.
        #[arg(long, default_value = "sweep.csv")]
        out: PathBuf,
        /// No progress bar.
        #[arg(long)]
        quiet: bool,
    },
    /// Join shard CSVs into the file a single sweep writes, and print the summary.
    Merge {
        /// Shard CSV files.
        #[arg(required = true)]
        inputs: Vec<PathBuf>,
        /// Merged CSV output.
        #[arg(long, default_value = "sweep.csv")]
        out: PathBuf,
    },
    /// Exhaustive protocol check over every receive-omission pattern up to a horizon; exits 2
    /// on any violation.
    Check {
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
        /// Alg. 2a exactly as the paper writes it: no ACK linger after MAINCTRL.
        #[arg(long)]
        no_linger: bool,
    },
    /// Reproduce the paper's Sec. V: CSVs and SVG figures (Fig. 7, 8, 9a, 9b) in DIR.
    Paper {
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
    },
    /// Export one car's conformance vector (every slot's inputs and expected outputs) for the
    /// firmware replay.
    Vector {
        #[command(flatten)]
        src: Source,
        /// UID of the car.
        #[arg(long)]
        uid: u32,
        /// Record at most this many slots.
        #[arg(long, default_value_t = 10_000)]
        max_slots: u32,
        /// Output file.
        #[arg(long)]
        out: PathBuf,
    },
    /// Print a scenario as TOML (e.g. a sweep's random round, to edit and rerun).
    Export {
        #[command(flatten)]
        src: Source,
    },
    /// List the built-in scenarios.
    List,
}

fn load(src: &Source) -> Result<Scenario, String> {
    let mut s = match (&src.file, &src.builtin) {
        _ if src.random.is_some() => ftic_host_sim::sweep::scenario(
            ftic_host_sim::sweep::Kind::Rounds,
            src.random.unwrap_or(0),
        ),
        _ if src.traffic.is_some() => {
            let t = src.traffic.as_deref().unwrap_or_default();
            let (rate, seed) = t.split_once(':').ok_or("--traffic takes RATE:SEED")?;
            let rate: f64 = rate.parse().map_err(|_| "bad RATE")?;
            let seed: u64 = seed.parse().map_err(|_| "bad SEED")?;
            ftic_host_sim::sweep::scenario(ftic_host_sim::sweep::Kind::Traffic(rate), seed)
        }
        (_, Some(name)) => Scenario::builtin(name)
            .ok_or_else(|| format!("unknown built-in scenario `{name}` (try `ftic-sim list`)"))?,
        (Some(path), None) => {
            let text =
                std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
            Scenario::from_toml(&text).map_err(|e| format!("{}: {e}", path.display()))?
        }
        (None, None) => return Err("give a scenario file or --builtin NAME".into()),
    };
    if let Some(seed) = src.seed {
        s.seed = seed;
    }
    Ok(s)
}

fn summary(r: &RunReport) -> String {
    let mut out = format!(
        "scenario {}  seed {}  slots {}\ncollisions {}  rear-end {}  liveness violations {}  longest V2V/SD inconsistency {} slots\n",
        r.scenario, r.seed, r.slots, r.collisions, r.rear_end, r.liveness_violations, r.max_inconsistency_slots
    );
    out.push_str("  uid  route        t_EN  rounds  mode  crossed  delay[s]  max f  fallbacks\n");
    for c in &r.cars {
        let opt = |v: Option<u32>| v.map_or("-".to_string(), |x| x.to_string());
        out.push_str(&format!(
            "  {:>3}  {:<11}  {:>4}  {:>6}  {:<4}  {:>7}  {:>8}  {:>5}  {:>9}\n",
            c.uid,
            c.route,
            opt(c.t_en),
            c.rounds,
            c.mode.as_deref().unwrap_or("-"),
            opt(c.crossed_slot),
            c.delay_s.map_or("-".to_string(), |d| format!("{d:.1}")),
            c.max_f,
            c.fallbacks
        ));
    }
    out
}

/// Writes a sweep's CSV, prints its summary; exit 2 on any collision or liveness violation.
fn write_sweep(
    out: &std::path::Path,
    rows: &[ftic_host_sim::sweep::Row],
) -> Result<ExitCode, String> {
    use ftic_host_sim::sweep;
    sweep::write_csv(out, rows)?;
    let s = sweep::summarize(rows);
    println!("{s}\nwrote {}", out.display());
    Ok(if s.collisions == 0 && s.liveness_violations == 0 {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(2)
    })
}

fn real_main() -> Result<ExitCode, String> {
    let cli = Cli::parse();
    match cli.cmd {
        Cmd::Run { src, trace, json } => {
            let s = load(&src)?;
            let (report, records) = run(&s, trace.is_some()).map_err(|e| e.to_string())?;
            if let Some(path) = trace {
                let mut f = std::io::BufWriter::new(
                    std::fs::File::create(&path).map_err(|e| format!("{}: {e}", path.display()))?,
                );
                for r in &records {
                    let line = serde_json::to_string(r).map_err(|e| e.to_string())?;
                    writeln!(f, "{line}").map_err(|e| e.to_string())?;
                }
            }
            if json {
                println!(
                    "{}",
                    serde_json::to_string(&report).map_err(|e| e.to_string())?
                );
            } else {
                print!("{}", summary(&report));
            }
            Ok(
                if report.collisions == 0 && report.liveness_violations == 0 {
                    ExitCode::SUCCESS
                } else {
                    ExitCode::from(2)
                },
            )
        }
        Cmd::Diagram { src, svg, slots } => {
            let s = load(&src)?;
            let (_, records) = run(&s, true).map_err(|e| e.to_string())?;
            let d = diagram::Diagram::from_trace(&s, &records, slots);
            print!("{}", d.to_text());
            if let Some(path) = svg {
                std::fs::write(&path, d.to_svg())
                    .map_err(|e| format!("{}: {e}", path.display()))?;
            }
            Ok(ExitCode::SUCCESS)
        }
        Cmd::Demo => {
            let mut ok = true;
            for name in Scenario::BUILTINS {
                let Some(s) = Scenario::builtin(name) else {
                    continue;
                };
                let (report, records) = run(&s, true).map_err(|e| e.to_string())?;
                println!(
                    "{}",
                    diagram::Diagram::from_trace(&s, &records, None).to_text()
                );
                println!("{}", summary(&report));
                ok &= report.collisions == 0 && report.liveness_violations == 0;
            }
            Ok(if ok {
                ExitCode::SUCCESS
            } else {
                ExitCode::from(2)
            })
        }
        Cmd::Sweep {
            runs,
            first_seed,
            traffic,
            shard,
            out,
            quiet,
        } => {
            use ftic_host_sim::sweep;
            let kind = traffic.map_or(sweep::Kind::Rounds, sweep::Kind::Traffic);
            let rows = sweep::sweep(kind, first_seed, runs, shard, !quiet);
            write_sweep(&out, &rows)
        }
        Cmd::Merge { inputs, out } => {
            use ftic_host_sim::sweep;
            let paths: Vec<&std::path::Path> = inputs.iter().map(|p| p.as_path()).collect();
            let rows = sweep::merge(&paths)?;
            write_sweep(&out, &rows)
        }
        Cmd::Check {
            max_failures,
            horizon2,
            horizon3,
            horizon_physical,
            no_linger,
        } => {
            let linger = !no_linger;
            use ftic_host_sim::check;
            let mut bad = 0;
            for case in check::standard_cases(max_failures, linger, horizon2, horizon3) {
                let r = check::check(&case);
                println!("{r}");
                bad += r.violation_count;
            }
            println!(
                "single burst at one car (F = {max_failures}), worst t_EN over start slots 1..=8:"
            );
            for len in 0..=u32::from(max_failures) + 2 {
                let from1 = check::single_burst_t_en(1, len, max_failures, linger);
                let worst = (1..=8)
                    .map(|s| check::single_burst_t_en(s, len, max_failures, linger))
                    .max_by_key(|t| t.unwrap_or(u32::MAX));
                let show = |t: Option<u32>| t.map_or("SD".to_string(), |t| t.to_string());
                println!(
                    "  f = {len:>2}: from slot 1 {:>3}   worst start {:>3}",
                    show(from1),
                    show(worst.flatten())
                );
            }
            let (runs, collisions, live, v2v) =
                check::physical(horizon_physical, max_failures, linger);
            println!(
                "physical: 2 cars, every per-receiver loss pattern of slots 1..={horizon_physical} through the simulator: {runs} runs, collisions {collisions}, liveness violations {live}, both cars through MAINCTRL in {v2v}"
            );
            bad += (collisions + live) as u64;
            println!("violations {bad}");
            Ok(if bad == 0 {
                ExitCode::SUCCESS
            } else {
                ExitCode::from(2)
            })
        }
        Cmd::Paper {
            out,
            delay_runs,
            p_v2v_runs,
            seed,
            quiet,
        } => {
            let b = ftic_host_sim::paper::Budget {
                delay_runs,
                p_v2v_runs,
                seed,
            };
            let (d, p) = ftic_host_sim::paper::write_all(&out, b, quiet)?;
            println!(
                "wrote {} delay points and {} V2V-probability points, with figures, to {}",
                d.len(),
                p.len(),
                out.display()
            );
            Ok(ExitCode::SUCCESS)
        }
        Cmd::Vector {
            src,
            uid,
            max_slots,
            out,
        } => {
            let s = load(&src)?;
            let index = s
                .cars
                .iter()
                .position(|c| c.uid == uid)
                .ok_or(format!("no car with uid {uid}"))?;
            let bytes = ftic_host_sim::world::vector(&s, index, max_slots)?;
            std::fs::write(&out, &bytes).map_err(|e| format!("{}: {e}", out.display()))?;
            println!("wrote {} bytes to {}", bytes.len(), out.display());
            Ok(ExitCode::SUCCESS)
        }
        Cmd::Export { src } => {
            print!("{}", load(&src)?.to_toml());
            Ok(ExitCode::SUCCESS)
        }
        Cmd::List => {
            for name in Scenario::BUILTINS {
                if let Some(s) = Scenario::builtin(name) {
                    println!("{name:<14} {}", s.description);
                }
            }
            Ok(ExitCode::SUCCESS)
        }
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
