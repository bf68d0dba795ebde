//! The simulator's errors: [`ScenarioError`] for a scenario that does not parse or validate
//! (it names the field), and [`SimError`] for everything a library function of this crate can
//! fail with. Configuration modules (`scenario`, `radio`, `sensors`) import from here, never from
//! each other's errors.

use std::fmt;
use std::path::{Path, PathBuf};

/// A scenario that failed to parse or validate; names the field.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ScenarioError {
    /// Dotted path of the field (`cars[1].speed`), or `toml` for syntax errors.
    pub field: String,
    /// What is wrong.
    pub message: String,
}

impl fmt::Display for ScenarioError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "invalid scenario: field `{}`: {}",
            self.field, self.message
        )
    }
}

impl std::error::Error for ScenarioError {}

/// The field a TOML error is about, and its message: the path of the value that did not parse
/// (`cars[0].certificate.at_s`), or for a missing or unknown field its table's path and its name.
pub fn toml_field(e: &serde_path_to_error::Error<toml::de::Error>) -> (String, String) {
    let msg = e.inner().message().to_string();
    let path = e.path().to_string();
    let named = ["missing field `", "unknown field `", "field `"]
        .iter()
        .find_map(|p| msg.strip_prefix(p).and_then(|r| r.split('`').next()));
    let field = match (path.as_str(), named) {
        (".", Some(name)) => name.to_string(),
        (".", None) => "toml".to_string(),
        (table, Some(name)) if !table.ends_with(name) => format!("{table}.{name}"),
        (table, _) => table.to_string(),
    };
    (field, msg)
}

/// A junction description (a junction file or a SUMO network) that the model cannot hold;
/// names where and why (`docs/JUNCTIONS.md`).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct JunctionFileError {
    /// Where: a field of a junction file (`movements[2].path`), or an element of a SUMO
    /// network (`junction c`, `connection ein_1 -> sout_0`).
    pub field: String,
    /// What is wrong.
    pub message: String,
}

impl JunctionFileError {
    /// An error at `field`.
    pub fn new(field: impl Into<String>, message: impl fmt::Display) -> Self {
        JunctionFileError {
            field: field.into(),
            message: message.to_string(),
        }
    }
}

impl fmt::Display for JunctionFileError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "junction: `{}`: {}", self.field, self.message)
    }
}

impl std::error::Error for JunctionFileError {}

/// Everything a simulator operation can fail with.
#[derive(Debug)]
pub enum SimError {
    /// The scenario is invalid.
    Scenario(ScenarioError),
    /// A scenario file does not parse or validate.
    ScenarioFile {
        /// The file.
        path: PathBuf,
        /// What is wrong, and where.
        source: ScenarioError,
    },
    /// A junction file or network that the junction model cannot hold.
    JunctionFile {
        /// The file.
        path: PathBuf,
        /// What is wrong, and where.
        source: JunctionFileError,
    },
    /// A file could not be read or written.
    Io {
        /// The file.
        path: PathBuf,
        /// What the OS said.
        source: std::io::Error,
    },
    /// A CSV file could not be read or written.
    Csv {
        /// The file.
        path: PathBuf,
        /// What the CSV reader or writer said.
        source: csv::Error,
    },
    /// JSON could not be written.
    Json(serde_json::Error),
    /// A figure could not be drawn.
    Plot(String),
    /// A conformance vector could not be recorded.
    Vector(String),
    /// The same seed is in more than one shard.
    DuplicateSeed(u64),
    /// Shard files that are not one whole sweep: of different sweeps, a shard missing or twice,
    /// or a file that is no shard ([`crate::report::sweep::merge`]).
    ShardSet(String),
    /// The command line asked for something that does not exist or does not parse.
    Usage(String),
    /// SUMO is missing or failed ([`crate::sumo`]).
    Sumo(SumoError),
    /// The ECU in the loop could not be started or failed ([`crate::ecu::link`]).
    Hil(HilError),
}

impl SimError {
    /// An I/O error on `path`.
    pub fn io(path: &Path, source: std::io::Error) -> SimError {
        SimError::Io {
            path: path.to_path_buf(),
            source,
        }
    }

    /// A CSV error on `path`.
    pub fn csv(path: &Path, source: csv::Error) -> SimError {
        SimError::Csv {
            path: path.to_path_buf(),
            source,
        }
    }
}

impl fmt::Display for SimError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SimError::Scenario(e) => write!(f, "{e}"),
            SimError::ScenarioFile { path, source } => write!(f, "{}: {source}", path.display()),
            SimError::JunctionFile { path, source } => write!(f, "{}: {source}", path.display()),
            SimError::Io { path, source } => write!(f, "{}: {source}", path.display()),
            SimError::Csv { path, source } => write!(f, "{}: {source}", path.display()),
            SimError::Json(e) => write!(f, "json: {e}"),
            SimError::Plot(e) => write!(f, "plot: {e}"),
            SimError::Vector(e) => write!(f, "vector: {e}"),
            SimError::DuplicateSeed(s) => write!(f, "seed {s} appears in more than one shard"),
            SimError::ShardSet(m) => write!(f, "not one whole sweep: {m}"),
            SimError::Usage(e) => write!(f, "{e}"),
            SimError::Sumo(e) => write!(f, "sumo: {e}"),
            SimError::Hil(e) => write!(f, "ECU in the loop: {e}"),
        }
    }
}

impl std::error::Error for SimError {
    fn source(&self) -> Option<&(dyn std::error::Error + 'static)> {
        match self {
            SimError::Scenario(e) => Some(e),
            SimError::ScenarioFile { source, .. } => Some(source),
            SimError::JunctionFile { source, .. } => Some(source),
            SimError::Io { source, .. } => Some(source),
            SimError::Csv { source, .. } => Some(source),
            SimError::Json(e) => Some(e),
            SimError::Sumo(e) => Some(e),
            SimError::Hil(e) => Some(e),
            _ => None,
        }
    }
}

impl From<ScenarioError> for SimError {
    fn from(e: ScenarioError) -> Self {
        SimError::Scenario(e)
    }
}

impl From<HilError> for SimError {
    fn from(e: HilError) -> Self {
        SimError::Hil(e)
    }
}

impl From<SumoError> for SimError {
    fn from(e: SumoError) -> Self {
        SimError::Sumo(e)
    }
}

impl From<serde_json::Error> for SimError {
    fn from(e: serde_json::Error) -> Self {
        SimError::Json(e)
    }
}

/// Why SUMO could not be used.
#[derive(Debug)]
pub enum SumoError {
    /// A SUMO program is not on the `PATH`.
    NotInstalled {
        /// `sumo` or `netconvert`.
        tool: &'static str,
    },
    /// A SUMO program could not be started or exited with an error.
    Failed {
        /// The program.
        tool: &'static str,
        /// What it printed on stderr (its last lines), or why it did not start.
        message: String,
    },
    /// A SUMO file could not be read or written.
    Output {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
    /// A junction that SUMO cannot run as ftic needs it ([`crate::sumo::site`]).
    Site {
        /// The junction.
        junction: String,
        /// What is missing or wrong.
        message: String,
    },
    /// A SUMO file does not parse, or is not what ftic can use.
    Xml {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        source: XmlError,
    },
}

impl fmt::Display for SumoError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SumoError::NotInstalled { tool } => write!(
                f,
                "`{tool}` not found: install SUMO (bench/efficiency/run.sh does, or `apt-get install sumo`)"
            ),
            SumoError::Failed { tool, message } => write!(f, "{tool} failed: {message}"),
            SumoError::Output { path, message } => write!(f, "{}: {message}", path.display()),
            SumoError::Xml { path, source } => write!(f, "{}: {source}", path.display()),
            SumoError::Site { junction, message } => write!(f, "junction {junction}: {message}"),
        }
    }
}

impl std::error::Error for SumoError {}

/// Why the ECU in the loop could not be used ([`crate::ecu::link`]).
#[derive(Debug)]
pub enum HilError {
    /// `qemu-system-arm` is not on the `PATH`.
    QemuMissing,
    /// The firmware image is not there.
    ImageMissing(PathBuf),
    /// QEMU or the socket failed.
    Io(String),
    /// The ECU did not answer a set-up or stop within the time allowed.
    NoAnswer(&'static str),
    /// The ECU refused the car.
    Refused(ftic_core::ecu::link::EcuRefusal),
    /// The ECU answered something that does not fit the message sent.
    Protocol(String),
    /// No connected car of the scenario has this UID.
    NoSuchCar(u32),
    /// The run asks for something the link does not carry.
    Unsupported(&'static str),
}

impl fmt::Display for HilError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            HilError::QemuMissing => write!(
                f,
                "`qemu-system-arm` not found: install QEMU (firmware/hil.sh does, or `apt-get install qemu-system-arm`)"
            ),
            HilError::ImageMissing(p) => write!(
                f,
                "no firmware image at {}: build it with `cd firmware && cargo build --profile release-hil --no-default-features --features board-mps2-an386,hil` (firmware/hil.sh does)",
                p.display()
            ),
            HilError::Io(m) => write!(f, "{m}"),
            HilError::NoAnswer(what) => write!(f, "the ECU did not answer the {what}"),
            HilError::Refused(r) => write!(f, "the ECU refused the car: {r}"),
            HilError::Protocol(m) => write!(f, "unexpected answer: {m}"),
            HilError::NoSuchCar(uid) => write!(f, "no connected car with UID {uid} in the scenario"),
            HilError::Unsupported(what) => write!(f, "not carried on the ECU link: {what}"),
        }
    }
}

impl std::error::Error for HilError {}

/// A fault model's parameter out of its range ([`crate::car::clock::ClockFault::validate`],
/// [`crate::senses::sensor_faults::SensorFault::validate`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum RangeError {
    /// A probability outside `[0, 1]`.
    Probability(f64),
    /// A lane number outside `1..=16` (the most incoming lanes a junction has).
    Arm(u8),
    /// A clock offset beyond the slot counter's range.
    Offset(i64),
    /// A clock step beyond the slot counter's range.
    Step(u32),
}

impl fmt::Display for RangeError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            RangeError::Probability(p) => write!(f, "probability {p} is not in [0, 1]"),
            RangeError::Arm(a) => write!(f, "unknown lane {a} (lanes are 1..=16)"),
            RangeError::Offset(s) => write!(f, "offset {s} is beyond the slot counter's range"),
            RangeError::Step(by) => write!(f, "a step of {by} slots is beyond the counter's range"),
        }
    }
}

impl std::error::Error for RangeError {}

/// What is wrong with a SUMO XML file: a network, a route file, an output
/// ([`crate::sumo`], [`crate::scenario::demand::Demand::from_sumo_routes`], [`crate::sumo::site`]).
#[derive(Clone, Debug, PartialEq)]
pub enum XmlError {
    /// Not well-formed XML.
    Syntax(roxmltree::Error),
    /// An element without an attribute it needs.
    MissingAttribute {
        /// The element's tag.
        element: String,
        /// The attribute.
        attribute: String,
    },
    /// An attribute whose value does not parse.
    BadAttribute {
        /// The attribute.
        attribute: String,
        /// Its value.
        value: String,
    },
    /// An element the file must hold is not there.
    MissingElement(String),
    /// A vehicle id that is not `v<number>`.
    BadVehicleId(String),
    /// A vehicle without a route, or naming a route the file does not define.
    NoRoute {
        /// The vehicle.
        vehicle: String,
        /// The route it names, if any.
        route: Option<String>,
    },
    /// A route that drives no movement of the junction.
    NotAMovement {
        /// The vehicle.
        vehicle: String,
        /// Its edges.
        edges: String,
    },
    /// A `depart` that is not a time in seconds.
    BadDepart {
        /// The vehicle.
        vehicle: String,
    },
    /// A route file without vehicles or trips.
    NoVehicles,
}

impl fmt::Display for XmlError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            XmlError::Syntax(e) => write!(f, "{e}"),
            XmlError::MissingAttribute { element, attribute } => {
                write!(f, "<{element}> without `{attribute}`")
            }
            XmlError::BadAttribute { attribute, value } => {
                write!(f, "`{attribute}=\"{value}\"` does not parse")
            }
            XmlError::MissingElement(tag) => write!(f, "no <{tag}>"),
            XmlError::BadVehicleId(id) => write!(f, "vehicle id `{id}` is not v<number>"),
            XmlError::NoRoute { vehicle, route: Some(r) } => {
                write!(f, "vehicle {vehicle}: no route `{r}`")
            }
            XmlError::NoRoute { vehicle, route: None } => write!(f, "vehicle {vehicle}: no route"),
            XmlError::NotAMovement { vehicle, edges } => write!(
                f,
                "vehicle {vehicle}: route `{edges}` drives no movement of the junction (an incoming lane's edge, then an outgoing one's: `ftic-sim junction` lists them; U-turns are none)"
            ),
            XmlError::BadDepart { vehicle } => {
                write!(f, "vehicle {vehicle}: `depart` is not a time in seconds")
            }
            XmlError::NoVehicles => write!(f, "no vehicles or trips"),
        }
    }
}

impl std::error::Error for XmlError {}
