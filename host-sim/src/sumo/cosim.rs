//! ftic in SUMO: a co-simulation over TraCI (`ftic-sim sumo`, `docs/SUMO.md`). SUMO moves the
//! cars and is the independent safety oracle; ftic decides. Each 100 ms slot the world
//! ([`World::step_moved_by`]) senses every car from SUMO's positions and speeds through the
//! project's sensor noise, steps the `ftic-core` controllers, passes their frames through the
//! project's radio channel, and this module hands each command to SUMO (speed mode 0 — every
//! one of SUMO's own checks off, right of way at the junction included, so that SUMO's junction
//! logic never decides for an ftic car and a wrong ftic decision becomes a real conflict in
//! SUMO — and `setSpeed(v + a·T)` with ballistic integration, the world's own kinematics),
//! steps SUMO, and reads the positions back.
//!
//! The junction is built as `priority`, not `unregulated`: on an `unregulated` junction SUMO
//! 1.15 computes no foe lanes, and then neither its collision check nor its SSM device sees two
//! cars that cross each other inside the junction (tried: two cars driven into each other at
//! 10 m/s, 0 collisions reported). With speed mode 0 the priority rules bind nobody, and the foe
//! lanes are there for the oracle; [`oracle_self_test`] drives that very crash before every
//! co-simulation and fails the run if SUMO does not see it. A car gets its controller when it
//! enters the 200 m arm and loses it when SUMO lets it leave at the end of its route.
//!
//! SUMO checks every pair for collisions, junctions included (`--collision.check-junctions`,
//! `--collision.mingap-factor 0`: only touching counts, as in ftic's monitor), and its SSM
//! device measures time-to-collision and post-encroachment time for every vehicle; ftic's own
//! monitor watches the same run. Client: the `traci-rs` crate (0.2, pure Rust; checked against
//! SUMO 1.15, TraCI API 20).

use crate::air::radio::Radio;
use crate::car::motion::SlotMotion;
use crate::error::{SimError, SumoError, XmlError};
use crate::judge::monitor::RunReport;
use crate::scenario::demand::{Demand, STEP_S};
use crate::scenario::ParamsOverride;
use crate::sumo::{JunctionControl, Sumo};
use crate::world::{CarSlot, SimCar, World};
use std::collections::{HashMap, HashSet};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};
use traci_rs::constants::{
    CMD_SUBSCRIBE_VEHICLE_VARIABLE, INVALID_DOUBLE_VALUE, VAR_LANEPOSITION, VAR_LANE_ID, VAR_SPEED,
};
use traci_rs::{LaneScope, TraciClient, TraciValue, VehicleScope};

/// What to co-simulate.
#[derive(Clone, Debug)]
pub struct CosimOptions {
    /// The demand (Poisson arrivals per arm, as `ftic-sim efficiency` draws them).
    pub demand: Demand,
    /// The radio channel of the ftic cars.
    pub radio: Radio,
    /// Start `sumo-gui` instead of `sumo`.
    pub gui: bool,
    /// The user's network (the four-arm junction, docs/SUMO.md) instead of the one built here.
    pub net: Option<PathBuf>,
    /// Where SUMO's network, routes and outputs (tripinfo, FCD, SSM, statistics) go.
    pub dir: PathBuf,
    /// The share of the demand's vehicles that SUMO drives itself (its car-following model and
    /// the junction's right of way, [`HUMAN_TYPE`]): cars without V2V next to the ftic cars,
    /// drawn with the demand's seed ([`human_drivers`]).
    pub humans: f64,
}

/// SUMO's vehicle type of the cars it drives itself: SUMO's default passenger car (Krauss
/// car-following with driver imperfection `sigma` 0.5, 2.6 m/s² up, 4.5 m/s² braking) with
/// ftic's car length and desired speed; it keeps SUMO's own checks (right of way at the priority
/// junction included). Within the mixed-traffic model of PROTOCOL §10: it follows the car ahead,
/// accelerates at most 3 m/s² and drives at most 1.25 × the cruise speed.
pub const HUMAN_TYPE: &str = "human";

/// What a co-simulation gave: SUMO's oracle next to ftic's monitor.
#[derive(Clone, Debug, serde::Serialize)]
pub struct CosimReport {
    /// `sumo --version`'s first line.
    pub sumo: String,
    /// Vehicles the demand has.
    pub vehicles: usize,
    /// Of them, the vehicles SUMO drove itself ([`CosimOptions::humans`]).
    pub humans: usize,
    /// Vehicles that reached the end of their route in SUMO.
    pub arrived: usize,
    /// Collisions SUMO detected (lanes and junction).
    pub sumo_collisions: u32,
    /// The smallest time-to-collision SUMO's SSM device measured, s (`None`: no conflict).
    pub min_ttc_s: Option<f64>,
    /// The smallest post-encroachment time between conflicting vehicles, s.
    pub min_pet_s: Option<f64>,
    /// Conflicts the SSM device logged.
    pub ssm_conflicts: usize,
    /// Slots run.
    pub slots: u32,
    /// Wall-clock seconds of the whole co-simulation.
    pub wall_s: f64,
    /// ftic's own monitor on the same run (without the pairs of [`CosimReport::sumo_pairs`]).
    pub ftic: RunReport,
    /// Overlaps ftic's monitor saw between two cars that SUMO drives itself, left out of
    /// `ftic`: nothing ftic decided, and ftic sees them on its own subsection grid, onto which
    /// their positions in SUMO's larger junction are mapped; SUMO's oracle judges them.
    pub sumo_pairs: usize,
    /// The oracle's self-test before the run ([`oracle_self_test`]).
    pub oracle: OracleCheck,
    /// The output files.
    pub files: CosimFiles,
}

/// SUMO's output files of a co-simulation.
#[derive(Clone, Debug, serde::Serialize)]
pub struct CosimFiles {
    /// Trip records (`--tripinfo-output`).
    pub tripinfo: PathBuf,
    /// Floating-car data: every vehicle's position each step (`--fcd-output`).
    pub fcd: PathBuf,
    /// The SSM device's conflicts (`--device.ssm.file`).
    pub ssm: PathBuf,
}

impl CosimReport {
    /// True if neither monitor saw a collision and every vehicle arrived.
    pub fn is_safe(&self) -> bool {
        self.sumo_collisions == 0 && self.ftic.is_safe() && self.arrived == self.vehicles
    }
}

impl std::fmt::Display for CosimReport {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let s = |v: Option<f64>| v.map_or("-".to_string(), |v| format!("{v:.2} s"));
        writeln!(
            f,
            "ftic in {} over TraCI: {} slots, {} vehicle-slots in {:.1} s ({:.0} vehicle-slots/s, SUMO's start and the oracle's self-test included)",
            self.sumo,
            self.slots,
            self.ftic.car_slots,
            self.wall_s,
            self.ftic.car_slots as f64 / self.wall_s.max(1e-9)
        )?;
        writeln!(
            f,
            "SUMO (oracle): {} of {} vehicles arrived ({} driven by SUMO itself), {} collisions, {} SSM conflicts, min TTC {}, min PET {}",
            self.arrived,
            self.vehicles,
            self.humans,
            self.sumo_collisions,
            self.ssm_conflicts,
            s(self.min_ttc_s),
            s(self.min_pet_s)
        )?;
        writeln!(
            f,
            "oracle self-test: a forced crash in the junction gave {} collision(s), PET {}",
            self.oracle.collisions,
            s(self.oracle.pet_s)
        )?;
        writeln!(
            f,
            "ftic's monitor: {} collisions, {} rear-end contacts, {} liveness violations, {} disagreements ({} overlaps of two SUMO-driven cars left to SUMO)",
            self.ftic.collisions,
            self.ftic.rear_end,
            self.ftic.liveness_violations,
            self.ftic.disagreements,
            self.sumo_pairs
        )?;
        write!(
            f,
            "files: {}, {}, {}",
            self.files.tripinfo.display(),
            self.files.fcd.display(),
            self.files.ssm.display()
        )
    }
}

/// A TraCI failure, as a [`SumoError`].
fn traci(e: traci_rs::TraciError) -> SumoError {
    SumoError::Failed {
        tool: "sumo (TraCI)",
        message: e.to_string(),
    }
}

/// The running SUMO and the client.
struct Session {
    child: Child,
    client: TraciClient,
}

impl Drop for Session {
    fn drop(&mut self) {
        let _ = self.client.close();
        // SUMO exits when its client closes; give it a moment to write its outputs
        for _ in 0..100 {
            if let Ok(Some(_)) = self.child.try_wait() {
                return;
            }
            std::thread::sleep(Duration::from_millis(50));
        }
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// Where one ftic car is in SUMO's network.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Lanes {
    /// `in{k}_0`'s length per arm `k` (1..=4; index 0 unused).
    pub in_len: [f64; 5],
    /// Per internal lane: the length of the internal path it belongs to and its offset along it
    /// (a left turn may cross the junction on two internal lanes, split where it waits for the
    /// oncoming traffic).
    pub internal: HashMap<String, (f64, f64)>,
}

impl Lanes {
    /// Reads the lanes of the four-arm network `net` (netconvert's output): the in-lanes'
    /// lengths and every internal path `in{k} → out{m}` followed through its `via` lanes.
    pub fn from_net(net: &str) -> Result<Lanes, XmlError> {
        let doc = roxmltree::Document::parse(net).map_err(XmlError::Syntax)?;
        let mut length = HashMap::new();
        for lane in doc.descendants().filter(|n| n.has_tag_name("lane")) {
            let id = lane.attribute("id").unwrap_or_default();
            let len: f64 = lane
                .attribute("length")
                .and_then(|l| l.parse().ok())
                .ok_or_else(|| XmlError::LaneWithoutLength(id.to_string()))?;
            length.insert(id.to_string(), len);
        }
        let mut via = HashMap::new();
        for c in doc.descendants().filter(|n| n.has_tag_name("connection")) {
            if let (Some(from), Some(v)) = (c.attribute("from"), c.attribute("via")) {
                via.insert(
                    (
                        from.to_string(),
                        c.attribute("to").unwrap_or_default().to_string(),
                    ),
                    v.to_string(),
                );
            }
        }
        check_shape(&doc, &length, &via)?;
        let mut lanes = Lanes::default();
        for k in 1..=4usize {
            let id = format!("in{k}_0");
            lanes.in_len[k] = *length
                .get(&id)
                .ok_or_else(|| XmlError::MissingLane(id.clone()))?;
            for m in (1..=4).filter(|&m| m != k) {
                let to = format!("out{m}");
                let mut chain = Vec::new();
                let mut from = format!("in{k}");
                while let Some(v) = via.get(&(from.clone(), to.clone())) {
                    chain.push(v.clone());
                    from = v.rsplit_once('_').map_or(v.clone(), |(e, _)| e.to_string());
                    if chain.len() > 4 {
                        return Err(XmlError::EndlessPath { from: k, to: m });
                    }
                }
                let total: f64 = chain
                    .iter()
                    .map(|l| length.get(l).copied().unwrap_or(0.0))
                    .sum();
                let mut offset = 0.0;
                for l in chain {
                    let len = length.get(&l).copied().unwrap_or(0.0);
                    lanes.internal.insert(l, (total, offset));
                    offset += len;
                }
            }
        }
        Ok(lanes)
    }
}

/// What the co-simulation needs of a network besides its lanes' lengths: the arms' edges
/// `in1..in4` and `out1..out4` with one lane each, a connection from every `in{k}` to every
/// `out{m}` (`m ≠ k`), and no `unregulated` junction (SUMO detects junction collisions only on
/// regulated ones, so it could not be the oracle there).
fn check_shape(
    doc: &roxmltree::Document<'_>,
    length: &HashMap<String, f64>,
    via: &HashMap<(String, String), String>,
) -> Result<(), XmlError> {
    for k in 1..=4usize {
        for edge in [format!("in{k}"), format!("out{k}")] {
            let lane0 = format!("{edge}_0");
            if !length.contains_key(&lane0) {
                return Err(XmlError::MissingLane(lane0));
            }
            let lanes = length
                .keys()
                .filter(|id| {
                    id.rsplit_once('_')
                        .is_some_and(|(e, n)| e == edge && n.parse::<u32>().is_ok())
                })
                .count();
            if lanes != 1 {
                return Err(XmlError::LaneCount { edge, lanes });
            }
        }
    }
    let connected: std::collections::HashSet<(&str, &str)> = doc
        .descendants()
        .filter(|n| n.has_tag_name("connection"))
        .filter_map(|c| Some((c.attribute("from")?, c.attribute("to")?)))
        .collect();
    for k in 1..=4usize {
        for m in (1..=4).filter(|&m| m != k) {
            let (from, to) = (format!("in{k}"), format!("out{m}"));
            if !connected.contains(&(from.as_str(), to.as_str())) && !via.contains_key(&(from, to))
            {
                return Err(XmlError::NoConnection { from: k, to: m });
            }
        }
    }
    if let Some(j) = doc
        .descendants()
        .filter(|n| n.has_tag_name("junction"))
        .find(|j| j.attribute("type") == Some("unregulated"))
    {
        return Err(XmlError::Unregulated(
            j.attribute("id").unwrap_or("?").to_string(),
        ));
    }
    Ok(())
}

/// The co-simulation's side of each slot: SUMO's vehicles and the mapping of positions.
struct Mover {
    session: Session,
    lanes: Lanes,
    /// Cars added to SUMO (by index), and those that appeared there.
    added: HashSet<usize>,
    seen: HashSet<usize>,
    /// Per car: metres of its ftic route per metre of the SUMO lane it is on (≠ 1 only on the
    /// junction's internal lanes, whose lengths differ from ftic's paths).
    scale: HashMap<usize, f64>,
}

fn vid(uid: u32) -> String {
    format!("v{uid}")
}

impl Mover {
    /// One slot: insert the cars that entered, apply the commands, step SUMO, read it back.
    fn step(
        &mut self,
        cars: &mut [SimCar],
        records: &[CarSlot],
    ) -> Result<Vec<SlotMotion>, SumoError> {
        let dt = STEP_S;
        let c = &mut self.session.client;
        for rec in records {
            let car = &cars[rec.index];
            let id = vid(car.vehicle.uid);
            let human = car.driver.is_human();
            if self.added.insert(rec.index) {
                let (k, m) = (
                    car.vehicle.way.from.index() + 1,
                    car.vehicle.way.to.index() + 1,
                );
                let pos = (self.lanes.in_len[usize::from(k)] + car.vehicle.x).max(0.0);
                add_vehicle(c, &id, &format!("r{k}{m}"), pos, car.vehicle.v, human)?;
            }
            if human {
                continue; // SUMO drives it
            }
            let scale = self.scale.get(&rec.index).copied().unwrap_or(1.0);
            let target = (car.vehicle.v + f64::from(rec.out.decision.accel) * dt).max(0.0) / scale;
            if self.seen.contains(&rec.index) {
                VehicleScope::default()
                    .set_speed(c, &id, target)
                    .map_err(traci)?;
            }
        }
        c.simulation_step(0.0).map_err(traci)?;
        let present: HashSet<String> = VehicleScope::default()
            .get_id_list(c)
            .map_err(traci)?
            .into_iter()
            .collect();
        let mut motions: Vec<SlotMotion> = cars
            .iter()
            .map(|car| SlotMotion::still(car.vehicle.x, dt))
            .collect();
        for rec in records {
            let i = rec.index;
            let id = vid(cars[i].vehicle.uid);
            if !present.contains(&id) {
                if self.seen.contains(&i) {
                    // SUMO let it leave at the end of its route
                    cars[i].active = false;
                    cars[i].retired = true;
                }
                continue;
            }
            self.seen.insert(i);
            let (x, v, scale) = self.read(&cars[i], &id)?;
            self.scale.insert(i, scale);
            let car = &mut cars[i].vehicle;
            let (x0, v0) = (car.x, car.v);
            let a = (v - v0) / dt;
            motions[i] = SlotMotion { x0, v0, a, dt };
            car.x = x;
            car.v = v;
            car.a = a;
        }
        Ok(motions)
    }

    /// Car `car`'s position along its ftic route (0 at the stop line) and speed in ftic's
    /// coordinates, from SUMO, and the scale of the lane it is on. Inside the junction SUMO's
    /// internal lane is mapped onto ftic's path in proportion, and its speed with it: the car
    /// then takes as long to cross in SUMO's geometry as in ftic's, which is what the protocol
    /// planned.
    fn read(&mut self, car: &SimCar, id: &str) -> Result<(f64, f64, f64), SumoError> {
        let c = &mut self.session.client;
        let (lane, pos, speed) = match subscribed(c, id) {
            Some(read) => read,
            None => first_read(c, id)?,
        };
        let path = f64::from(car.vehicle.way.path_m);
        let k = usize::from(car.vehicle.way.from.index() + 1);
        if lane.starts_with("in") {
            return Ok((pos - self.lanes.in_len[k], speed, 1.0));
        }
        if !lane.starts_with(':') {
            return Ok((path + pos, speed, 1.0));
        }
        let Some(&(len, offset)) = self.lanes.internal.get(&lane) else {
            return Err(SumoError::Output {
                path: PathBuf::from(lane),
                message: "an internal lane that is on no path of the network".into(),
            });
        };
        let scale = path / len.max(1e-6);
        Ok(((offset + pos) * scale, speed * scale, scale))
    }
}

/// What a vehicle's subscription ([`first_read`]) returned with the last step: its lane, its
/// position on it and its speed.
fn subscribed(c: &TraciClient, id: &str) -> Option<(String, f64, f64)> {
    let r = c.vehicle.subscription_results.get(id)?;
    match (
        r.get(&VAR_LANE_ID)?,
        r.get(&VAR_LANEPOSITION)?,
        r.get(&VAR_SPEED)?,
    ) {
        (TraciValue::String(lane), TraciValue::Double(pos), TraciValue::Double(speed)) => {
            Some((lane.clone(), *pos, *speed))
        }
        _ => None,
    }
}

/// A vehicle's lane, position on it and speed read one by one the first time it is seen, and
/// its subscription to the three from then on: SUMO sends them with every step's answer, so a
/// car costs one round trip per slot (its speed command) instead of four.
fn first_read(c: &mut TraciClient, id: &str) -> Result<(String, f64, f64), SumoError> {
    let v = VehicleScope::default();
    let lane = v.get_lane_id(c, id).map_err(traci)?;
    let pos = v.get_lane_position(c, id).map_err(traci)?;
    let speed = v.get_speed(c, id).map_err(traci)?;
    let vars = [VAR_LANE_ID, VAR_LANEPOSITION, VAR_SPEED];
    c.subscribe_object_variable(
        CMD_SUBSCRIBE_VEHICLE_VARIABLE,
        id,
        INVALID_DOUBLE_VALUE,
        INVALID_DOUBLE_VALUE,
        &vars,
    )
    .map_err(traci)?;
    Ok((lane, pos, speed))
}

/// SUMO's route file for the co-simulation: ftic's car as a vehicle type, and the 12 routes
/// `r{k}{m}` (in-arm `k`, out-arm `m`); the vehicles are added over TraCI when the world lets
/// them enter.
fn routes() -> String {
    let p = ftic_core::Params::default();
    let mut s = String::from("<routes>\n");
    s.push_str(&format!(
        "  <vType id=\"ftic\" length=\"{}\" minGap=\"0\" accel=\"{}\" decel=\"{}\" emergencyDecel=\"{}\" maxSpeed=\"{}\" sigma=\"0\" speedFactor=\"1\" speedDev=\"0\"/>\n",
        p.vehicle.car_length_m, p.vehicle.accel_max, p.vehicle.brake_max, p.vehicle.brake_max, 50.0
    ));
    s.push_str(&format!(
        "  <vType id=\"{HUMAN_TYPE}\" length=\"{}\" accel=\"2.6\" decel=\"4.5\" sigma=\"0.5\" maxSpeed=\"{}\"/>\n",
        p.vehicle.car_length_m, p.vehicle.cruise_speed
    ));
    for k in 1..=4 {
        for m in 1..=4 {
            if k != m {
                s.push_str(&format!(
                    "  <route id=\"r{k}{m}\" edges=\"in{k} out{m}\"/>\n"
                ));
            }
        }
    }
    s.push_str("</routes>\n");
    s
}

/// SUMO's options of a co-simulation: the network and routes, a TraCI server on `port`, 100 ms
/// ballistic steps, no teleporting, and the oracle — collisions on lanes and in the junction,
/// counted when the shapes touch (`mingap-factor 0`), and the SSM device on every vehicle (TTC
/// below 3 s and PET below 10 s logged to `ssm`).
fn oracle_args(cmd: &mut Command, net: &Path, routes: &Path, port: u16, ssm: &Path) {
    cmd.arg("-n").arg(net).arg("-r").arg(routes);
    cmd.args([
        "--remote-port",
        &port.to_string(),
        "--step-length",
        &STEP_S.to_string(),
    ]);
    cmd.args([
        "--step-method.ballistic",
        "true",
        "--time-to-teleport",
        "-1",
    ]);
    cmd.args([
        "--collision.check-junctions",
        "true",
        "--collision.action",
        "warn",
    ]);
    cmd.args(["--collision.mingap-factor", "0"]);
    cmd.args([
        "--device.ssm.probability",
        "1",
        "--device.ssm.measures",
        "TTC PET",
    ]);
    cmd.args([
        "--device.ssm.thresholds",
        "3.0 10.0",
        "--device.ssm.range",
        "100",
    ]);
    cmd.arg("--device.ssm.file").arg(ssm);
    cmd.args([
        "--no-step-log",
        "true",
        "--no-warnings",
        "true",
        "--seed",
        "1",
    ]);
}

/// Writes the co-simulation's route file into `dir`.
fn write_routes(dir: &Path) -> Result<PathBuf, SumoError> {
    let path = dir.join("cosim.rou.xml");
    std::fs::write(&path, routes()).map_err(|e| SumoError::Output {
        path: path.clone(),
        message: e.to_string(),
    })?;
    Ok(path)
}

/// Starts `tool` (`sumo` or `sumo-gui`) as a TraCI server on a free loopback port, its other
/// options set by `configure`, and connects.
fn launch(
    tool: &'static str,
    configure: impl FnOnce(&mut Command, u16),
) -> Result<Session, SumoError> {
    let failed = |message: String| SumoError::Failed { tool, message };
    let port = std::net::TcpListener::bind("127.0.0.1:0")
        .and_then(|l| l.local_addr())
        .map(|a| a.port())
        .map_err(|e| failed(e.to_string()))?;
    let mut cmd = Command::new(tool);
    configure(&mut cmd, port);
    cmd.stdout(Stdio::null()).stderr(Stdio::piped());
    let mut child = cmd.spawn().map_err(|e| match e.kind() {
        std::io::ErrorKind::NotFound => SumoError::NotInstalled { tool },
        _ => failed(e.to_string()),
    })?;
    let until = Instant::now() + Duration::from_secs(30);
    loop {
        match TraciClient::connect("127.0.0.1", port) {
            Ok(mut client) => {
                client.set_order(1).map_err(traci)?;
                return Ok(Session { child, client });
            }
            Err(e) => {
                if let Ok(Some(status)) = child.try_wait() {
                    let mut err = String::new();
                    if let Some(mut s) = child.stderr.take() {
                        let _ = std::io::Read::read_to_string(&mut s, &mut err);
                    }
                    return Err(failed(format!(
                        "exited ({status}) before TraCI connected: {}",
                        err.trim()
                    )));
                }
                if Instant::now() > until {
                    let _ = child.kill();
                    return Err(traci(e));
                }
                std::thread::sleep(Duration::from_millis(100));
            }
        }
    }
}

/// Adds vehicle `id` on `route` now, its front `pos` metres down its first lane at `speed`: of
/// ftic's type with every one of SUMO's own checks off (speed mode 0), or a `human` that SUMO
/// drives ([`HUMAN_TYPE`]).
fn add_vehicle(
    c: &mut TraciClient,
    id: &str,
    route: &str,
    pos: f64,
    speed: f64,
    human: bool,
) -> Result<(), SumoError> {
    let v = VehicleScope::default();
    let (pos, speed) = (format!("{pos:.3}"), format!("{speed:.3}"));
    v.add(
        c,
        id,
        route,
        if human { HUMAN_TYPE } else { "ftic" },
        "now".into(),
        "first",
        &pos,
        &speed,
        "current",
        "max",
        "current",
        "",
        "",
        "",
        0,
        0,
    )
    .map_err(traci)?;
    if human {
        return Ok(());
    }
    v.set_speed_mode(c, id, 0).map_err(traci)
}

/// The oracle's own check: with the co-simulation's options on `net`, two cars on crossing
/// routes (arm 1 straight, arm 2 straight) are driven into each other at 10 m/s with speed mode
/// 0. Returns SUMO's collision count and the PET it measured; fails unless SUMO saw the crash.
pub fn oracle_self_test(net: &Path, dir: &Path) -> Result<OracleCheck, SumoError> {
    let routes = write_routes(dir)?;
    let ssm = dir.join("oracle-ssm.xml");
    let stats = dir.join("oracle-stats.xml");
    let mut session = launch("sumo", |cmd, port| {
        oracle_args(cmd, net, &routes, port, &ssm);
        cmd.arg("--statistic-output").arg(&stats);
    })?;
    let c = &mut session.client;
    let v = VehicleScope::default();
    let len = LaneScope::default().get_length(c, "in1_0").map_err(traci)?;
    for (id, route) in [("crash-a", "r13"), ("crash-b", "r24")] {
        add_vehicle(c, id, route, len - 20.0, 10.0, false)?;
    }
    for _ in 0..100 {
        c.simulation_step(0.0).map_err(traci)?;
        for id in v.get_id_list(c).map_err(traci)? {
            v.set_speed(c, &id, 10.0).map_err(traci)?;
        }
    }
    drop(session);
    let collisions = crate::sumo::read_statistics(&stats)?.0;
    let (_, pet, _) = parse_ssm(&ssm)?;
    if collisions == 0 {
        return Err(SumoError::Failed {
            tool: "sumo",
            message: "the oracle's self-test: two cars driven into each other inside the junction, and SUMO reported no collision".into(),
        });
    }
    Ok(OracleCheck {
        collisions,
        pet_s: pet,
    })
}

/// What [`oracle_self_test`] saw.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct OracleCheck {
    /// Collisions SUMO reported for the forced crash (≥ 1).
    pub collisions: u32,
    /// The PET it measured for the two cars (0 for a crash).
    pub pet_s: Option<f64>,
}

/// Starts SUMO for the co-simulation and connects.
fn start(net: &Path, opts: &CosimOptions, files: &CosimFiles) -> Result<Session, SumoError> {
    let routes = write_routes(&opts.dir)?;
    let tool = if opts.gui { "sumo-gui" } else { "sumo" };
    launch(tool, |cmd, port| {
        oracle_args(cmd, net, &routes, port, &files.ssm);
        cmd.arg("--tripinfo-output").arg(&files.tripinfo);
        cmd.arg("--fcd-output").arg(&files.fcd);
        cmd.arg("--statistic-output")
            .arg(opts.dir.join("cosim-stats.xml"));
        if opts.gui {
            cmd.args(["--start", "true", "--quit-on-end", "true"]);
        }
    })
}

/// Runs the co-simulation.
pub fn run(opts: &CosimOptions) -> Result<CosimReport, SimError> {
    let t0 = Instant::now();
    std::fs::create_dir_all(&opts.dir).map_err(|e| SimError::io(&opts.dir, e))?;
    let sumo = Sumo::find()?;
    let net = match &opts.net {
        Some(net) => net.clone(),
        None => sumo.network(&opts.dir, JunctionControl::Priority)?,
    };
    let net_xml = std::fs::read_to_string(&net).map_err(|e| SimError::io(&net, e))?;
    let lanes = Lanes::from_net(&net_xml).map_err(|source| SumoError::Xml {
        path: net.clone(),
        source,
    })?;
    let oracle = oracle_self_test(&net, &opts.dir)?;
    let files = CosimFiles {
        tripinfo: opts.dir.join("cosim-tripinfo.xml"),
        fcd: opts.dir.join("cosim-fcd.xml"),
        ssm: opts.dir.join("cosim-ssm.xml"),
    };
    let mut scenario = opts
        .demand
        .scenario(opts.radio.channel(), ParamsOverride::default());
    let humans = human_drivers(&mut scenario, opts.humans, opts.demand.seed);
    let mut world = World::new(&scenario, false)?;
    let session = start(&net, opts, &files)?;
    let mut mover = Mover {
        session,
        lanes,
        added: HashSet::new(),
        seen: HashSet::new(),
        scale: HashMap::new(),
    };
    while world.slot < scenario.max_slots && !world.cars.iter().all(|c| c.retired) {
        world.step_moved_by(|cars, records| mover.step(cars, records))?;
    }
    let slots = world.slot;
    drop(mover);
    let sumo_driven: HashSet<u32> = world
        .cars
        .iter()
        .filter(|c| c.driver.is_human())
        .map(|c| c.vehicle.uid)
        .collect();
    let mut ftic = world.into_report();
    let sumo_pairs = leave_to_sumo(&mut ftic, &sumo_driven);
    let sumo_run = crate::sumo::read_outputs(&files.tripinfo, &opts.dir.join("cosim-stats.xml"))?;
    let (min_ttc_s, min_pet_s, ssm_conflicts) = parse_ssm(&files.ssm)?;
    Ok(CosimReport {
        sumo: sumo.version,
        vehicles: opts.demand.trips.len(),
        humans,
        arrived: sumo_run.trips.len(),
        sumo_collisions: sumo_run.collisions,
        min_ttc_s,
        min_pet_s,
        ssm_conflicts,
        slots,
        wall_s: t0.elapsed().as_secs_f64(),
        ftic,
        sumo_pairs,
        oracle,
        files,
    })
}

/// Takes the collisions between two cars of `sumo_driven` out of `report` and returns how many
/// ([`CosimReport::sumo_pairs`]).
pub fn leave_to_sumo(report: &mut RunReport, sumo_driven: &HashSet<u32>) -> usize {
    let before = report.collision_list.len();
    report
        .collision_list
        .retain(|c| !(sumo_driven.contains(&c.uids.0) && sumo_driven.contains(&c.uids.1)));
    let left = before - report.collision_list.len();
    report.collisions = report.collisions.saturating_sub(left);
    left
}

/// Makes each car of `scenario` one that SUMO drives itself ([`HUMAN_TYPE`]) with probability
/// `share`, drawn from `seed`; returns how many. In the world they are cars without V2V
/// (`Driver::Constant`, whose own command SUMO never receives): the ftic cars sense them and
/// treat them by the mixed-traffic rules.
pub fn human_drivers(scenario: &mut crate::scenario::Scenario, share: f64, seed: u64) -> usize {
    use rand::{Rng, SeedableRng};
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed ^ 0x4855_4d41_4e53_0000);
    let mut n = 0;
    for car in &mut scenario.cars {
        if share > 0.0 && rng.random::<f64>() < share {
            car.driver = crate::car::human::Driver::Constant;
            n += 1;
        }
    }
    n
}

/// The smallest TTC and PET in an SSM log, and its number of conflicts.
pub fn parse_ssm(path: &Path) -> Result<(Option<f64>, Option<f64>, usize), SumoError> {
    let out = |message: String| SumoError::Output {
        path: path.to_path_buf(),
        message,
    };
    let xml = std::fs::read_to_string(path).map_err(|e| out(e.to_string()))?;
    let doc = roxmltree::Document::parse(&xml).map_err(|e| SumoError::Xml {
        path: path.to_path_buf(),
        source: XmlError::Syntax(e),
    })?;
    let (mut ttc, mut pet, mut n) = (None::<f64>, None::<f64>, 0);
    let min = |m: &mut Option<f64>, v: f64| *m = Some(m.map_or(v, |m| m.min(v)));
    for c in doc.descendants().filter(|n| n.has_tag_name("conflict")) {
        n += 1;
        for m in c.children().filter(|n| n.is_element()) {
            let Some(v) = m.attribute("value").and_then(|v| v.parse::<f64>().ok()) else {
                continue;
            };
            match m.tag_name().name() {
                "minTTC" => min(&mut ttc, v),
                "PET" => min(&mut pet, v),
                _ => {}
            }
        }
    }
    Ok((ttc, pet, n))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A netconvert-shaped network: the four arms, a split left turn (in1 → out4 through two
    /// internal lanes) and the straight paths.
    fn net() -> String {
        let mut s = String::from("<net>\n");
        for k in 1..=4 {
            s += &format!("<edge id=\"in{k}\"><lane id=\"in{k}_0\" length=\"192.5\"/></edge>\n");
            s += &format!("<edge id=\"out{k}\"><lane id=\"out{k}_0\" length=\"192.5\"/></edge>\n");
        }
        s +=
            "<edge id=\":C_8\" function=\"internal\"><lane id=\":C_8_0\" length=\"4.5\"/></edge>\n";
        s += "<edge id=\":C_13\" function=\"internal\"><lane id=\":C_13_0\" length=\"9.63\"/></edge>\n";
        s += "<edge id=\":C_7\" function=\"internal\"><lane id=\":C_7_0\" length=\"15\"/></edge>\n";
        s += "<connection from=\"in1\" to=\"out4\" via=\":C_8_0\"/>\n";
        s += "<connection from=\":C_8\" to=\"out4\" via=\":C_13_0\"/>\n";
        s += "<connection from=\":C_13\" to=\"out4\"/>\n";
        s += "<connection from=\"in1\" to=\"out3\" via=\":C_7_0\"/>\n";
        for (k, m) in (1..=4).flat_map(|k| (1..=4).map(move |m| (k, m))) {
            if k != m && !(k == 1 && (m == 3 || m == 4)) {
                s += &format!("<connection from=\"in{k}\" to=\"out{m}\"/>\n");
            }
        }
        s += "</net>\n";
        s
    }

    /// Only overlaps of two SUMO-driven cars are left to SUMO; one with an ftic car stays.
    #[test]
    fn only_pairs_of_two_sumo_driven_cars_are_left_to_sumo() {
        use crate::judge::pair_checks::Collision;
        let mut r = RunReport {
            collisions: 3,
            collision_list: [(1, 2), (2, 3), (3, 4)]
                .into_iter()
                .map(|uids| Collision {
                    slot: 10,
                    uids,
                    subsections: 1,
                })
                .collect(),
            ..RunReport::default()
        };
        let sumo_driven: HashSet<u32> = [2, 3].into_iter().collect();
        assert_eq!(leave_to_sumo(&mut r, &sumo_driven), 1);
        assert_eq!(r.collisions, 2);
        let left: Vec<_> = r.collision_list.iter().map(|c| c.uids).collect();
        assert_eq!(left, vec![(1, 2), (3, 4)]);
    }

    /// The share of SUMO-driven cars is drawn from the seed: none at 0, all at 1, the same
    /// cars for the same seed.
    #[test]
    fn sumo_driven_cars_are_drawn_from_the_seed() {
        let d = Demand::poisson(0.1, 120.0, 1);
        let draw = |share: f64| {
            let mut s = d.scenario(
                crate::air::radio::ChannelConfig::Perfect,
                ParamsOverride::default(),
            );
            let n = human_drivers(&mut s, share, d.seed);
            let which: Vec<bool> = s.cars.iter().map(|c| !c.driver.is_connected()).collect();
            (n, which)
        };
        assert_eq!(draw(0.0).0, 0);
        assert_eq!(draw(1.0).0, d.trips.len());
        let (n, which) = draw(0.25);
        assert!(n > 0 && n < d.trips.len(), "{n}");
        assert_eq!(draw(0.25), (n, which));
    }

    #[test]
    fn internal_paths_are_followed_through_their_via_lanes() {
        let lanes = Lanes::from_net(&net()).unwrap();
        assert_eq!(lanes.in_len[1], 192.5);
        let total = 4.5 + 9.63;
        assert_eq!(lanes.internal[":C_8_0"], (total, 0.0));
        assert_eq!(lanes.internal[":C_13_0"], (total, 4.5));
        assert_eq!(lanes.internal[":C_7_0"], (15.0, 0.0));
    }

    /// A network the co-simulation cannot drive is refused with what it lacks: a second lane on
    /// an arm, a missing route, an unregulated junction.
    #[test]
    fn a_network_that_is_not_the_four_arm_cross_says_what_it_lacks() {
        let two_lanes = net().replace(
            "<lane id=\"in2_0\" length=\"192.5\"/>",
            "<lane id=\"in2_0\" length=\"192.5\"/><lane id=\"in2_1\" length=\"192.5\"/>",
        );
        let e = Lanes::from_net(&two_lanes).unwrap_err();
        assert_eq!(
            e,
            XmlError::LaneCount {
                edge: "in2".into(),
                lanes: 2
            }
        );
        assert!(e.to_string().contains("one lane per arm"), "{e}");
        let no_route = net().replace("<connection from=\"in2\" to=\"out4\"/>\n", "");
        assert_eq!(
            Lanes::from_net(&no_route).unwrap_err(),
            XmlError::NoConnection { from: 2, to: 4 }
        );
        let unregulated =
            net().replace("</net>", "<junction id=\"C\" type=\"unregulated\"/></net>");
        assert_eq!(
            Lanes::from_net(&unregulated).unwrap_err(),
            XmlError::Unregulated("C".into())
        );
    }

    #[test]
    fn another_network_is_refused_by_name() {
        let err =
            Lanes::from_net("<net><edge id=\"a\"><lane id=\"a_0\" length=\"5\"/></edge></net>")
                .unwrap_err();
        assert_eq!(err, XmlError::MissingLane("in1_0".into()));
        assert!(err.to_string().contains("four-arm"), "{err}");
        assert!(matches!(
            Lanes::from_net("not xml"),
            Err(XmlError::Syntax(_))
        ));
    }

    #[test]
    fn the_smallest_ttc_and_pet_are_read_and_na_is_skipped() {
        let dir = std::env::temp_dir().join(format!("ftic-ssm-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let path = dir.join("ssm.xml");
        std::fs::write(
            &path,
            r#"<SSMLog>
  <conflict ego="v1" foe="v2"><minTTC value="2.5"/><PET value="NA"/></conflict>
  <conflict ego="v3" foe="v4"><minTTC value="NA"/><PET value="1.25"/></conflict>
  <conflict ego="v4" foe="v3"><minTTC value="1.5"/><PET value="3.0"/></conflict>
</SSMLog>"#,
        )
        .unwrap();
        assert_eq!(parse_ssm(&path).unwrap(), (Some(1.5), Some(1.25), 3));
        std::fs::write(&path, "<SSMLog/>").unwrap();
        assert_eq!(parse_ssm(&path).unwrap(), (None, None, 0));
        assert!(parse_ssm(&dir.join("missing.xml")).is_err());
    }
}
