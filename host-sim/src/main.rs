//! `ftic-sim`: run, draw and sweep ftic scenarios on the host.

use clap::{Args, Parser, Subcommand};
use ftic_core::Params;
use ftic_host_sim::adversary::AttackClass;
use ftic_host_sim::progress::Progress;
use ftic_host_sim::sensor_faults::SensorFaultKind;
use ftic_host_sim::source::Source;
use ftic_host_sim::{check, diagram, efficiency, paper, run, sweep, Scenario, SimError};
use indicatif::{ProgressBar, ProgressStyle};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

/// Writes to stdout like `print!`, but a closed pipe (`ftic-sim … | head`) is not an error: the
/// rest of the output is dropped quietly instead of panicking. Other write errors are reported on
/// stderr.
fn emit(args: std::fmt::Arguments<'_>) {
    use std::io::Write;
    if let Err(e) = std::io::stdout().lock().write_fmt(args) {
        if e.kind() != std::io::ErrorKind::BrokenPipe {
            eprintln!("ftic-sim: stdout: {e}");
        }
    }
}

/// `println!` through [`emit`].
macro_rules! say {
    ($($t:tt)*) => { emit(format_args!("{}\n", format_args!($($t)*))) };
}

/// `print!` through [`emit`].
macro_rules! say_raw {
    ($($t:tt)*) => { emit(format_args!($($t)*)) };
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

#[derive(Args)]
struct SourceArgs {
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
    /// The efficiency benchmark's demand `RATE:SEED[:perfect|harsh|silent]` (300 s), as
    /// `ftic-sim efficiency` runs it.
    #[arg(long, conflicts_with_all = ["file", "builtin", "random", "traffic"])]
    demand: Option<String>,
    /// The random queues of `ftic-sim sweep --queues` for this seed (with --unconnected: the
    /// share of human drivers).
    #[arg(long, conflicts_with_all = ["file", "builtin", "random", "traffic", "demand"])]
    queues: Option<u64>,
    /// Override the scenario's seed.
    #[arg(long)]
    seed: Option<u64>,
    /// With --random or --traffic: the mix of `ftic-sim sweep`.
    #[command(flatten)]
    mix: MixArgs,
}

/// The ECU in the loop for `run` (docs/FIRMWARE.md): one car driven by the firmware.
#[derive(Args)]
struct HilArgs {
    /// Drive the car with this UID by the firmware image under QEMU, over its UART (the other
    /// cars run here); the ECU's figures go to stderr.
    #[arg(long, value_name = "UID")]
    hil: Option<u32>,
    /// The `hil` firmware image (default: firmware/target/thumbv7em-none-eabihf/release-hil/ftic-firmware).
    #[arg(long, requires = "hil")]
    hil_image: Option<PathBuf>,
    /// QEMU machine of the image: mps2-an386 or netduinoplus2.
    #[arg(long, default_value = "mps2-an386", requires = "hil")]
    hil_machine: String,
    /// Run QEMU with -icount shift=0, so that the ECU's step costs are instruction counts.
    #[arg(long, requires = "hil")]
    hil_icount: bool,
    /// The ECU's code in process instead of QEMU (no emulator needed).
    #[arg(long, requires = "hil")]
    hil_loopback: bool,
    /// Pace the slots at T of wall clock; an answer after its slot's end is a deadline miss (the
    /// slot is lost) and makes the run fail.
    #[arg(long, requires = "hil")]
    hil_realtime: bool,
    /// Lockstep: how long to wait for the ECU's answer before the slot counts as lost.
    #[arg(long, default_value_t = 2000, requires = "hil")]
    hil_timeout_ms: u64,
    /// Corrupt the serial line: each message each way is hit (a flipped or lost byte, a lost
    /// terminator) with this probability, seeded by the scenario's seed.
    #[arg(long, requires = "hil")]
    hil_link_faults: Option<f64>,
}

impl HilArgs {
    /// The options of the ECU in the loop, if asked for.
    fn options(&self, s: &Scenario) -> Result<Option<ftic_host_sim::hil::HilOptions>, SimError> {
        use ftic_host_sim::ecu_in_loop::{LinkFaults, Pacing};
        use ftic_host_sim::hil::{EcuHost, HilOptions};
        let Some(uid) = self.hil else {
            return Ok(None);
        };
        if let Some(p) = self.hil_link_faults.filter(|p| !(0.0..=1.0).contains(p)) {
            return Err(SimError::Usage(format!(
                "--hil-link-faults takes a probability in 0..=1, not {p}"
            )));
        }
        let host = if self.hil_loopback {
            EcuHost::Loopback
        } else {
            EcuHost::Qemu {
                image: self
                    .hil_image
                    .clone()
                    .unwrap_or_else(ftic_host_sim::qemu_ecu::default_image),
                machine: self.hil_machine.clone(),
                icount: self.hil_icount,
            }
        };
        let pacing = if self.hil_realtime {
            Pacing::RealTime {
                slot: std::time::Duration::from_secs_f32(s.params().slot_s),
            }
        } else {
            Pacing::Lockstep {
                timeout: std::time::Duration::from_millis(self.hil_timeout_ms),
            }
        };
        Ok(Some(HilOptions {
            uid,
            host,
            pacing,
            faults: self.hil_link_faults.map(|r| LinkFaults::new(r, s.seed)),
        }))
    }
}

/// What `sweep` draws beyond the paper's model (and `run`/`export` with --random or --traffic).
#[derive(Args)]
struct MixArgs {
    /// Share of cars without V2V (human drivers), 0..=1; a round then has at least one.
    #[arg(long, default_value_t = 0.0)]
    unconnected: f64,
    /// Share of connected cars with a random clock fault (offset, step back, jump, spike,
    /// late ticks), 0..=1; a run then has at least one.
    #[arg(long, default_value_t = 0.0)]
    clock_faults: f64,
    /// Share of connected cars with a random sensor fault (missed or phantom detections, a
    /// stuck sensor, blind to one arm), 0..=1; a run then has at least one.
    #[arg(long, default_value_t = 0.0)]
    sensor_faults: f64,
    /// With --sensor-faults: only this kind.
    #[arg(long, value_enum)]
    sensor_fault_kind: Option<SensorFaultKind>,
    /// Switch the sensor checks off (`[params] sensor_checks = false`) in every scenario, to
    /// measure what they buy.
    #[arg(long)]
    no_sensor_checks: bool,
    /// A radio adversary: probability per receiver and slot of a forged frame (replayed,
    /// conflicting or Sybil; with signed frames, the default, also forged MSGACKs and restamped
    /// frames), 0..=1, at most 20 per run.
    #[arg(long, default_value_t = 0.0)]
    attacks: f64,
    /// With --attacks: only this class.
    #[arg(long, value_enum)]
    attack_class: Option<AttackClass>,
    /// Switch content-bound ACKs off (`[params] content_acks = false`), to measure what they
    /// buy.
    #[arg(long)]
    no_content_acks: bool,
    /// Switch the `τ_MTI` plausibility check off (`[params] plausible_mti = false`), to see what
    /// it changes (PROTOCOL §16).
    #[arg(long)]
    no_plausibility: bool,
    /// Switch car following along the path off (`[params] path_following = false`), to see
    /// what it prevents (PROTOCOL §17).
    #[arg(long)]
    no_path_following: bool,
    /// Signed frames (`[params] signed_frames = true`, the default; this overrides a file that
    /// says otherwise): every connected car signs with its own P-256 key; with --attacks the
    /// adversary then also forges MSGACKs and restamps frames. Applies to every source.
    #[arg(long)]
    signed: bool,
    /// Unsigned frames (`[params] signed_frames = false`) in every run: what the paper's model
    /// and the ECU link (which carries no keys) use; without an adversary a run's outcome is
    /// the same as signed (a signature changes no decision on a genuine frame), at a fraction of
    /// the host's time.
    #[arg(long, conflicts_with = "signed")]
    unsigned: bool,
    /// Occluding sensors: every car sees the nearest K cars on each lane and behind them only the
    /// cars a rule may act on; 0: every car within the horizon, as the paper assumes
    /// (`[sensors] nearest_per_lane = K`; by default 4).
    #[arg(long, value_name = "K")]
    occlude: Option<u32>,
    /// Sensor channels per car for the other cars, 1 or 2 (`[sensors] channels`; by default 2: a
    /// sensor fault hits one, the other is fused in).
    #[arg(long, value_name = "N", value_parser = clap::value_parser!(u8).range(1..=2))]
    sensor_channels: Option<u8>,
}

impl MixArgs {
    /// The share without V2V and the faults, validated.
    fn parse(&self) -> Result<(f64, sweep::Faults), SimError> {
        if !(0.0..=1.0).contains(&self.unconnected) {
            return Err(SimError::Usage("--unconnected must be in 0..=1".into()));
        }
        let faults = sweep::Faults {
            clock: self.clock_faults,
            sensors: self.sensor_faults,
            sensor_kind: self.sensor_fault_kind,
            no_sensor_checks: self.no_sensor_checks,
            attacks: self.attacks,
            attack_class: self.attack_class,
            no_content_acks: self.no_content_acks,
            no_plausibility: self.no_plausibility,
            no_path_following: self.no_path_following,
            signed: match (self.signed, self.unsigned) {
                (true, _) => Some(true),
                (_, true) => Some(false),
                _ => None,
            },
            occlude: self.occlude,
            sensor_channels: self.sensor_channels,
        };
        faults.validate()?;
        Ok((self.unconnected, faults))
    }
}

#[derive(Subcommand)]
enum Cmd {
    /// Run one scenario and print a summary (or JSON).
    Run {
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
    },
    /// Print the slot-by-slot time diagram of the ENTER exchange (paper Fig. 6).
    Diagram {
        #[command(flatten)]
        src: SourceArgs,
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
        radio: ftic_host_sim::efficiency::Radio,
        #[command(flatten)]
        mix: MixArgs,
        /// Run only shard K of N (1-based), e.g. for a Slurm array job: --shard $SLURM_ARRAY_TASK_ID/$SLURM_ARRAY_TASK_COUNT.
        #[arg(long)]
        shard: Option<ftic_host_sim::sweep::Shard>,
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
        /// Lossy and attacked slots of the adversary cases with 2 cars (3 cars: two fewer).
        #[arg(long, default_value_t = 8)]
        horizon_adversary: u32,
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
    },
    /// Efficiency side by side with SUMO's junction controls on the same Poisson demand: time
    /// loss per car, throughput (docs/EFFICIENCY.md). Needs SUMO (bench/efficiency/run.sh
    /// installs it); exits 2 if an ftic car collided.
    /// Co-simulate with SUMO over TraCI (docs/SUMO.md): ftic's controllers decide, SUMO moves the
    /// cars on an unregulated junction and is the independent safety oracle (collisions, SSM
    /// time-to-collision and post-encroachment time), next to ftic's own monitor. Needs SUMO;
    /// exits 2 on a collision in either monitor or a vehicle that did not arrive.
    Sumo {
        /// Poisson demand `RATE:SEED[:perfect|harsh|silent]`, cars per second per lane, as
        /// `ftic-sim efficiency` draws it.
        #[arg(long, default_value = "0.1:1")]
        demand: String,
        /// Seconds of demand.
        #[arg(long, default_value_t = 120.0)]
        duration: f64,
        /// Your SUMO route file instead of --demand: every vehicle or trip must drive
        /// `in<k> out<m>` (docs/SUMO.md); --demand's SEED and RADIO still apply.
        #[arg(long)]
        routes: Option<PathBuf>,
        /// Your SUMO network instead of the one built here: the four-arm junction with edges
        /// in1..in4, out1..out4 of one lane each (docs/SUMO.md).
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
    },
    Efficiency {
        /// Demands, cars per second per lane, comma-separated.
        #[arg(long, value_delimiter = ',', default_value = "0.02,0.05,0.1,0.15,0.2")]
        rates: Vec<f64>,
        /// Seeds per rate.
        #[arg(long, default_value_t = 3)]
        seeds: u64,
        /// Seconds of demand.
        #[arg(long, default_value_t = efficiency::DURATION_S)]
        duration: f64,
        /// ftic in the paper's model (every departure of ours off).
        #[arg(long)]
        paper_rules: bool,
        /// Output folder (efficiency.csv, efficiency.svg).
        #[arg(long, default_value = "docs/efficiency")]
        out: PathBuf,
        /// Keep SUMO's network, route, tripinfo and statistics files under OUT/sumo.
        #[arg(long)]
        keep_sumo: bool,
    },
    /// Print a scenario as TOML (e.g. a sweep's random round, to edit and rerun).
    Export {
        #[command(flatten)]
        src: SourceArgs,
    },
    /// List the built-in scenarios.
    List,
}

impl SourceArgs {
    fn load(&self) -> Result<Scenario, SimError> {
        if let Some(spec) = &self.demand {
            let (unconnected, faults) = self.mix.parse()?;
            return Source::demand(spec)?.load(self.seed, unconnected, faults);
        }
        if let Some(seed) = self.queues {
            let (unconnected, faults) = self.mix.parse()?;
            return Source::Queues(seed).load(self.seed, unconnected, faults);
        }
        let src = match (&self.file, &self.builtin, self.random, &self.traffic) {
            (_, _, Some(seed), _) => Source::Random(seed),
            (_, _, None, Some(spec)) => Source::traffic(spec)?,
            (_, Some(name), None, None) => Source::Builtin(name.clone()),
            (Some(path), None, None, None) => Source::File(path.clone()),
            (None, None, None, None) => {
                return Err(SimError::Usage(
                    "give a scenario file or --builtin NAME".into(),
                ))
            }
        };
        let (unconnected, faults) = self.mix.parse()?;
        src.load(self.seed, unconnected, faults)
    }
}

/// A progress bar on the terminal (hidden with `--quiet`).
struct Bar(ProgressBar);

impl Bar {
    fn new(quiet: bool, template: &str) -> Bar {
        let bar = if quiet {
            ProgressBar::hidden()
        } else {
            ProgressBar::new(0)
        };
        bar.set_style(
            ProgressStyle::with_template(template).unwrap_or_else(|_| ProgressStyle::default_bar()),
        );
        Bar(bar)
    }
}

impl Progress for Bar {
    fn start(&self, total: u64) {
        self.0.set_length(total);
    }
    fn advance(&self, n: u64) {
        self.0.inc(n);
    }
    fn finish(&self) {
        self.0.finish_and_clear();
    }
}

fn exit(safe: bool) -> ExitCode {
    if safe {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(2)
    }
}

/// Writes a sweep's CSV and prints its summary; exit 2 on any collision, rear-end contact,
/// disagreement or (unless `stops_allowed`) liveness violation.
/// Shrinks the first unsafe run of `rows` ([`ftic_host_sim::queues::shrink`]) and writes it as
/// `OUT.failing.toml`.
fn shrink_first_failure(
    kind: sweep::Kind,
    faults: sweep::Faults,
    rows: &[sweep::Row],
    out: &Path,
) -> Result<(), SimError> {
    let Some(row) = rows.iter().find(|r| !r.is_safe()) else {
        return Ok(());
    };
    let s = sweep::scenario_with(kind, faults, row.seed);
    let fails = |t: &Scenario| ftic_host_sim::run(t, false).is_ok_and(|(r, _)| !r.is_safe());
    let small = ftic_host_sim::queues::shrink(&s, &fails, 400);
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

fn real_main() -> Result<ExitCode, SimError> {
    match Cli::parse().cmd {
        Cmd::Run {
            src,
            trace,
            time_space,
            cars_csv,
            json,
            hil,
        } => {
            let s = src.load()?;
            let keep = trace.is_some() || time_space.is_some();
            let mut in_time = true;
            let (report, records) = match hil.options(&s)? {
                Some(opts) => {
                    let (report, records, ecu) = ftic_host_sim::hil::run(&s, opts, keep)?;
                    eprint!("{ecu}");
                    in_time = ecu.stats.deadline_misses == 0;
                    (report, records)
                }
                None => run(&s, keep)?,
            };
            if let Some(path) = trace {
                ftic_host_sim::trace::write_jsonl(&path, &records)?;
            }
            if let Some(path) = time_space {
                ftic_host_sim::time_space::write_svg(&path, &s, &records)?;
            }
            if let Some(path) = cars_csv {
                ftic_host_sim::time_space::write_cars_csv(&path, &report)?;
            }
            if json {
                say!("{}", serde_json::to_string(&report)?);
            } else {
                say_raw!("{report}");
            }
            Ok(exit(report.is_safe() && in_time))
        }
        Cmd::Diagram { src, svg, slots } => {
            let s = src.load()?;
            let (_, records) = run(&s, true)?;
            let d = diagram::Diagram::from_trace(&s, &records, slots);
            say_raw!("{}", d.to_text());
            if let Some(path) = svg {
                std::fs::write(&path, d.to_svg()).map_err(|e| SimError::io(&path, e))?;
            }
            Ok(ExitCode::SUCCESS)
        }
        Cmd::Demo => {
            let runs = diagram::demo()?;
            for (d, report) in &runs {
                say!("{}", d.to_text());
                say!("{report}");
            }
            Ok(exit(runs.iter().all(|(_, r)| r.is_safe())))
        }
        Cmd::Sweep {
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
        } => {
            let (unconnected, faults) = mix.parse()?;
            if queues {
                let bar = Bar::new(quiet, "{bar:40} {pos}/{len} runs  {per_sec}  eta {eta}");
                let kind = sweep::Kind::Queues(unconnected);
                let rows = sweep::sweep(kind, faults, first_seed, runs, shard, &bar);
                shrink_first_failure(kind, faults, &rows, &out)?;
                let header =
                    shard.map(|k| sweep::ShardHeader::new(kind, faults, first_seed, runs, k));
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
                (Some(rate), _, false) => sweep::Kind::Demand { rate, radio },
                (None, None, false) => sweep::Kind::Rounds,
                (None, None, true) => sweep::Kind::MixedRounds(unconnected),
                (None, Some(rate), false) => sweep::Kind::Traffic(rate),
                (None, Some(rate), true) => sweep::Kind::MixedTraffic { rate, unconnected },
            };
            let bar = Bar::new(quiet, "{bar:40} {pos}/{len} runs  {per_sec}  eta {eta}");
            let rows = sweep::sweep(kind, faults, first_seed, runs, shard, &bar);
            let header = shard.map(|k| sweep::ShardHeader::new(kind, faults, first_seed, runs, k));
            write_sweep(&out, &rows, header.as_ref(), stops_allowed)
        }
        Cmd::Merge { inputs, out } => {
            let paths: Vec<&Path> = inputs.iter().map(|p| p.as_path()).collect();
            write_sweep(&out, &sweep::merge(&paths)?, None, false)
        }
        Cmd::Check {
            max_failures,
            horizon2,
            horizon3,
            horizon_physical,
            horizon_adversary,
            no_linger,
        } => {
            let params = Params {
                max_failures,
                ack_linger: !no_linger,
                ..Params::unsigned()
            };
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
        Cmd::Paper {
            out,
            delay_runs,
            p_v2v_runs,
            seed,
            quiet,
        } => {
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
        Cmd::Vector {
            src,
            uid,
            max_slots,
            out,
        } => {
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
        Cmd::Sumo {
            demand,
            duration,
            routes,
            net,
            gui,
            humans,
            out,
            json,
        } => {
            if !(0.0..=1.0).contains(&humans) {
                return Err(SimError::Usage("--humans must be in 0..=1".into()));
            }
            let Source::Demand { rate, seed, radio } = Source::demand(&demand)? else {
                return Err(SimError::Usage("--demand takes RATE:SEED[:RADIO]".into()));
            };
            if !(duration.is_finite() && duration > 0.0) {
                return Err(SimError::Usage("--duration must be positive".into()));
            }
            let demand = match routes {
                Some(path) => {
                    let xml = std::fs::read_to_string(&path).map_err(|e| SimError::io(&path, e))?;
                    ftic_host_sim::demand::Demand::from_sumo_routes(&xml, seed).map_err(
                        |source| {
                            SimError::Sumo(ftic_host_sim::error::SumoError::Xml {
                                path: path.clone(),
                                source,
                            })
                        },
                    )?
                }
                None => ftic_host_sim::demand::Demand::poisson(rate, duration, seed),
            };
            let opts = ftic_host_sim::cosim::CosimOptions {
                demand,
                radio,
                gui,
                net,
                dir: out,
                humans,
            };
            let report = ftic_host_sim::cosim::run(&opts)?;
            if json {
                say!("{}", serde_json::to_string(&report)?);
            } else {
                say!("{report}");
            }
            Ok(exit(report.is_safe()))
        }
        Cmd::Efficiency {
            rates,
            seeds,
            duration,
            paper_rules,
            out,
            keep_sumo,
        } => {
            let plan = efficiency::Plan {
                rates,
                seeds,
                duration_s: duration,
                paper: paper_rules,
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
        Cmd::Export { src } => {
            say_raw!("{}", src.load()?.to_toml()?);
            Ok(ExitCode::SUCCESS)
        }
        Cmd::List => {
            for name in Scenario::BUILTINS {
                if let Some(s) = Scenario::builtin(name) {
                    say!("{name:<14} {}", s.description);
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
