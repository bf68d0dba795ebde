//! The options several subcommands share: where a scenario comes from, the mix of faults and
//! human drivers drawn into it, and the ECU in the loop.

use clap::Args;
use ftic_host_sim::air::adversary::AttackClass;
use ftic_host_sim::scenario::seeded;
use ftic_host_sim::scenario::source::Source;
use ftic_host_sim::senses::sensor_faults::SensorFaultKind;
use ftic_host_sim::{Scenario, SimError};
use std::path::PathBuf;

#[derive(Args)]
pub struct SourceArgs {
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
    /// The efficiency benchmark's demand `RATE:SEED[:perfect|harsh|silent[:SECONDS]]` (300 s
    /// unless SECONDS says otherwise), as `ftic-sim efficiency` runs it.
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
pub struct HilArgs {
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
    pub fn options(
        &self,
        s: &Scenario,
    ) -> Result<Option<ftic_host_sim::ecu::hil::HilOptions>, SimError> {
        use ftic_host_sim::ecu::hil::{EcuHost, HilOptions};
        use ftic_host_sim::ecu::link::{LinkFaults, Pacing};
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
                    .unwrap_or_else(ftic_host_sim::ecu::qemu::default_image),
                machine: self.hil_machine.clone(),
                icount: self.hil_icount,
            }
        };
        let pacing = if self.hil_realtime {
            Pacing::RealTime {
                slot: std::time::Duration::from_secs_f32(s.params().paper.slot_s),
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
pub struct MixArgs {
    /// The junction the generated scenarios are drawn on: a built-in name (`ftic-sim list`), a
    /// SUMO network (`*.net.xml`) or a junction file; the paper's cross by default.
    #[arg(long)]
    junction: Option<String>,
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
    #[arg(long, value_parser = named::<SensorFaultKind>(SensorFaultKind::ALL.map(SensorFaultKind::name)))]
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
    #[arg(long, value_parser = named::<AttackClass>(AttackClass::SIGNED.map(AttackClass::name)))]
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
    pub fn parse(&self) -> Result<(f64, seeded::Faults), SimError> {
        if !(0.0..=1.0).contains(&self.unconnected) {
            return Err(SimError::Usage("--unconnected must be in 0..=1".into()));
        }
        let faults = seeded::Faults {
            junction: self.junction.clone(),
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

impl SourceArgs {
    pub fn load(&self) -> Result<Scenario, SimError> {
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
        if faults.junction.is_some() && matches!(src, Source::Builtin(_) | Source::File(_)) {
            return Err(SimError::Usage(
                "--junction draws a generated scenario (--random, --traffic, --demand, --queues) \
                 on a junction; a scenario file names its own (`junction = \"t\"`)"
                    .into(),
            ));
        }
        src.load(self.seed, unconnected, faults)
    }
}

/// A parser of one of `names` into `T` (the library's types know their names; clap knows none of
/// them).
fn named<T>(
    names: impl IntoIterator<Item = &'static str>,
) -> impl clap::builder::TypedValueParser<Value = T>
where
    T: std::str::FromStr<Err = SimError> + Clone + Send + Sync + 'static,
{
    use clap::builder::TypedValueParser as _;
    clap::builder::PossibleValuesParser::new(names).try_map(|s| s.parse::<T>())
}
