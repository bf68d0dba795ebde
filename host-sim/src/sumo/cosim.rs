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
//! The junction runs on its [`Site`] (the paper's cross on the network built here, any other on
//! its own). It must not be `unregulated` (the cross's is built as `priority`; another is
//! refused): on an `unregulated` junction SUMO 1.15 computes no foe lanes, and then neither its
//! collision check nor its SSM device sees two cars that cross each other inside the junction
//! (tried: two cars driven into each other at 10 m/s, 0 collisions reported). With speed mode 0
//! the priority rules bind nobody, and the foe lanes are there for the oracle;
//! [`oracle_self_test`] drives such a crash before every co-simulation and fails the run if SUMO
//! does not see it. A car gets its controller when it appears at the start of its incoming lane
//! (200 m before the line at most) and loses it when SUMO lets it leave at the end of its route.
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
use crate::junction::{MovementId, Turn};
use crate::scenario::demand::{Demand, STEP_S};
use crate::scenario::ParamsOverride;
use crate::sumo::site::{Site, SumoLane};
use crate::sumo::Sumo;
use crate::world::{CarSlot, SimCar, World};
use ftic_core::junction::model::Relation;
use std::collections::{HashMap, HashSet};
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};
use traci_rs::constants::{
    CMD_SUBSCRIBE_VEHICLE_VARIABLE, INVALID_DOUBLE_VALUE, VAR_LANEPOSITION, VAR_LANE_ID, VAR_SPEED,
};
use traci_rs::{TraciClient, TraciValue, VehicleScope};

/// What to co-simulate.
#[derive(Clone, Debug)]
pub struct CosimOptions {
    /// The demand.
    pub demand: CosimDemand,
    /// The radio channel of the ftic cars.
    pub radio: Radio,
    /// Start `sumo-gui` instead of `sumo`.
    pub gui: bool,
    /// The user's SUMO network (docs/SUMO.md) instead of a built-in junction's.
    pub net: Option<PathBuf>,
    /// With `net`: the id of its junction to run (else its only one with more than two arms);
    /// without: a built-in junction (`ftic-sim list`; the paper's cross if `None`).
    pub junction: Option<String>,
    /// Where SUMO's network, routes and outputs (tripinfo, FCD, SSM, statistics) go.
    pub dir: PathBuf,
    /// The share of the demand's vehicles that SUMO drives itself (its car-following model and
    /// the junction's right of way, [`HUMAN_TYPE`]): cars without V2V next to the ftic cars,
    /// drawn with the demand's seed ([`human_drivers`]).
    pub humans: f64,
}

/// The demand of a co-simulation.
#[derive(Clone, Debug)]
pub enum CosimDemand {
    /// Poisson arrivals on every incoming lane of the junction, as `ftic-sim efficiency` draws
    /// them ([`Demand::poisson_on`]).
    Poisson {
        /// Cars per second per incoming lane.
        rate: f64,
        /// Seconds of demand.
        duration_s: f64,
        /// The seed of the arrivals (and of ftic's sensor noise and radio).
        seed: u64,
    },
    /// The vehicles of a SUMO route file ([`Demand::from_sumo_routes`]).
    Routes {
        /// The route file.
        path: PathBuf,
        /// The seed of ftic's sensor noise and radio.
        seed: u64,
    },
}

impl CosimDemand {
    /// The demand on `site`.
    pub fn on(&self, site: &Site) -> Result<Demand, SimError> {
        match self {
            CosimDemand::Poisson {
                rate,
                duration_s,
                seed,
            } => Ok(Demand::poisson_on(
                &site.map.choices(),
                *rate,
                *duration_s,
                *seed,
            )),
            CosimDemand::Routes { path, seed } => {
                let xml = std::fs::read_to_string(path).map_err(|e| SimError::io(path, e))?;
                let lanes = site.map.junction.incoming().len();
                let movement = |a: &str, b: &str, l: Option<&str>| site.trip_lanes(a, b, l);
                Demand::from_sumo_routes(&xml, *seed, lanes, &movement).map_err(|source| {
                    SimError::Sumo(SumoError::Xml {
                        path: path.clone(),
                        source,
                    })
                })
            }
        }
    }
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
    /// `ftic`: nothing ftic decided, and on the paper's cross ftic sees them on the paper's
    /// paths, onto which their positions in SUMO's larger junction are mapped; SUMO's oracle
    /// judges them.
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

/// The co-simulation's side of each slot: SUMO's vehicles and the mapping of positions.
struct Mover {
    session: Session,
    site: Site,
    /// Cars added to SUMO (by index), and those that appeared there.
    added: HashSet<usize>,
    seen: HashSet<usize>,
    /// Per car: metres of its ftic path per metre of the SUMO lane it is on (≠ 1 only on the
    /// junction's internal lanes, whose lengths may differ from ftic's paths).
    scale: HashMap<usize, f64>,
}

fn vid(uid: u32) -> String {
    format!("v{uid}")
}

impl Mover {
    /// The SUMO lanes car `car` starts on and ends on.
    fn ends(&self, car: &SimCar) -> Result<(&SumoLane, &SumoLane), SumoError> {
        self.site
            .ends(car.vehicle.way.movement)
            .ok_or_else(|| SumoError::Site {
                junction: self.site.map.name.clone(),
                message: format!("car {}: its movement has no lanes", car.vehicle.uid),
            })
    }

    /// One slot: insert the cars that entered, apply the commands, step SUMO, read it back.
    fn step(
        &mut self,
        cars: &mut [SimCar],
        records: &[CarSlot],
    ) -> Result<Vec<SlotMotion>, SumoError> {
        let dt = STEP_S;
        let mut motions: Vec<SlotMotion> = cars
            .iter()
            .map(|car| SlotMotion::still(car.vehicle.x, dt))
            .collect();
        for rec in records {
            let i = rec.index;
            let accel = f64::from(rec.out.decision.accel);
            if self.added.insert(i) {
                self.insert(&cars[i])?;
            }
            let car = &cars[i];
            if car.driver.is_human() || !self.seen.contains(&i) {
                continue; // SUMO drives it, or it is not on the road yet
            }
            let scale = self.scale.get(&i).copied().unwrap_or(1.0);
            let target = (car.vehicle.v + accel * dt).max(0.0) / scale;
            let c = &mut self.session.client;
            VehicleScope::default()
                .set_speed(c, &vid(car.vehicle.uid), target)
                .map_err(traci)?;
        }
        let c = &mut self.session.client;
        c.simulation_step(0.0).map_err(traci)?;
        let present: HashSet<String> = VehicleScope::default()
            .get_id_list(c)
            .map_err(traci)?
            .into_iter()
            .collect();
        let added: Vec<usize> = records
            .iter()
            .map(|r| r.index)
            .filter(|i| self.added.contains(i))
            .collect();
        for i in added {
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

    /// Adds car `car` to SUMO on its movement's route, its front where it is on its incoming
    /// lane.
    fn insert(&mut self, car: &SimCar) -> Result<(), SumoError> {
        let (from, to) = self.ends(car)?;
        let length = from.length_m;
        let lanes = (from.index().to_string(), to.index().to_string());
        let route = Site::route_id(car.vehicle.way.movement);
        let c = &mut self.session.client;
        let vehicle = Vehicle {
            id: &vid(car.vehicle.uid),
            route: &route,
            lanes: (&lanes.0, &lanes.1),
            pos: (length + car.vehicle.x).max(0.0),
            speed: car.vehicle.v,
            human: car.driver.is_human(),
        };
        add_vehicle(c, &vehicle)
    }

    /// Car `car`'s position along its ftic way (0 at the stop line) and speed in ftic's
    /// coordinates, from SUMO, and the scale of the lane it is on. Inside the junction SUMO's
    /// internal path is mapped onto ftic's path in proportion, and its speed with it: the car
    /// then takes as long to cross in SUMO's geometry as in ftic's, which is what the protocol
    /// planned. A car on a lane that is not its movement's is an error naming both.
    fn read(&mut self, car: &SimCar, id: &str) -> Result<(f64, f64, f64), SumoError> {
        let (lane, pos, speed) = match subscribed(&self.session.client, id) {
            Some(read) => read,
            None => first_read(&mut self.session.client, id)?,
        };
        let path = f64::from(car.vehicle.way.path_m);
        let m = car.vehicle.way.movement;
        if let Some((x, scale)) = self.site.position(m, path, &lane, pos) {
            return Ok((x, speed * scale, scale));
        }
        let (from, to) = self.ends(car)?;
        Err(SumoError::Site {
            junction: self.site.map.name.clone(),
            message: format!(
                "vehicle {id} is on lane {lane}, which is not on its movement {} -> {}",
                from.id, to.id
            ),
        })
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

/// SUMO's route file for the co-simulation on `site`: ftic's car as a vehicle type, SUMO's
/// own ([`HUMAN_TYPE`]), and a route per movement ([`Site::routes`]); the vehicles are added
/// over TraCI when they reach their lane.
fn routes(site: &Site) -> String {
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
    s.push_str(&site.routes());
    s.push_str("</routes>\n");
    s
}

/// SUMO's options of a co-simulation: the network and routes, a TraCI server on `port`, 100 ms
/// ballistic steps, no teleporting, and the oracle — collisions on lanes and in the junction,
/// counted when the shapes touch (`mingap-factor 0`), and, given `ssm`, the SSM device on every
/// vehicle (TTC below 3 s and PET below 10 s logged to it).
fn oracle_args(cmd: &mut Command, net: &Path, routes: &Path, port: u16, ssm: Option<&Path>) {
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
    if let Some(ssm) = ssm {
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
    }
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
fn write_routes(site: &Site, dir: &Path) -> Result<PathBuf, SumoError> {
    let path = dir.join("cosim.rou.xml");
    std::fs::write(&path, routes(site)).map_err(|e| SumoError::Output {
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

/// A vehicle to add to SUMO.
struct Vehicle<'a> {
    /// Its id.
    id: &'a str,
    /// Its route.
    route: &'a str,
    /// Its lane on the route's first edge and on its last.
    lanes: (&'a str, &'a str),
    /// Its front's position on its first lane, metres.
    pos: f64,
    /// Its speed, m/s.
    speed: f64,
    /// Driven by SUMO itself ([`HUMAN_TYPE`]), or by ftic.
    human: bool,
}

/// Adds `v` now: of ftic's type with every one of SUMO's own checks off (speed mode 0), or a
/// `human` that SUMO drives ([`HUMAN_TYPE`]); neither changes lanes (lane-change mode 0: the
/// movement fixes its lanes, as in ftic's world).
fn add_vehicle(c: &mut TraciClient, v: &Vehicle<'_>) -> Result<(), SumoError> {
    let scope = VehicleScope::default();
    let (pos, speed) = (format!("{:.3}", v.pos), format!("{:.3}", v.speed));
    scope
        .add(
            c,
            v.id,
            v.route,
            if v.human { HUMAN_TYPE } else { "ftic" },
            "now".into(),
            v.lanes.0,
            &pos,
            &speed,
            v.lanes.1,
            "max",
            "current",
            "",
            "",
            "",
            0,
            0,
        )
        .map_err(traci)?;
    scope.set_lane_change_mode(c, v.id, 0).map_err(traci)?;
    if v.human {
        return Ok(());
    }
    scope.set_speed_mode(c, v.id, 0).map_err(traci)
}

/// Pairs of movements of `site` whose paths cross (both straight first), each with the distance
/// its front drives from its stop line until it is in the middle of its visit of the first zone
/// the two share (front in, rear out: half-way).
fn crossing_pairs(site: &Site) -> Vec<[(MovementId, f64); 2]> {
    let j = &site.map.junction;
    let straight = |m: MovementId| j.movement(m).is_some_and(|m| m.turn() == Turn::Straight);
    let mut pairs: Vec<(MovementId, MovementId)> = j
        .movement_ids()
        .flat_map(|a| j.movement_ids().map(move |b| (a, b)))
        .filter(|&(a, b)| a.index() < b.index() && j.relation(a, b) == Relation::Crossing)
        .collect();
    pairs.sort_by_key(|&(a, b)| !(straight(a) && straight(b)));
    pairs
        .into_iter()
        .filter_map(|(a, b)| {
            let col = j.col(a, b);
            let middle = |m: MovementId| {
                let v = j
                    .movement(m)?
                    .visits()
                    .iter()
                    .find(|v| col.contains(v.zone))?;
                Some(f64::from(v.entry_m + v.exit_m) / 2.0)
            };
            Some([(a, middle(a)?), (b, middle(b)?)])
        })
        .collect()
}

/// The oracle's own check: with the co-simulation's options on `site`'s network, two cars on
/// crossing movements are driven into each other at 10 m/s with speed mode 0, each placed to be
/// in the middle of the zone they share at the same moment. Returns SUMO's collision count and
/// the PET it measured; fails unless SUMO saw the crash.
///
/// SUMO 1.15's SSM device aborts on some crash geometries (an assertion in
/// `MSDevice_SSM::updatePassedEncounter`; on `cross2` every one tried): a try that SUMO does not
/// survive is repeated without the SSM device (its collision check is SUMO's own, not the
/// device's; the check's PET is then `None`), and up to three crossing pairs are tried; the
/// first crash SUMO reports is the check's, and if none is reported the run fails with the last
/// try's outcome.
pub fn oracle_self_test(site: &Site, dir: &Path) -> Result<OracleCheck, SumoError> {
    let failed = |message: String| SumoError::Failed {
        tool: "sumo",
        message: format!("the oracle's self-test: {message}"),
    };
    let mut last = failed("the junction has no crossing paths".into());
    for pair in crossing_pairs(site).iter().take(3) {
        for ssm in [true, false] {
            match crash(site, dir, pair, ssm) {
                Ok(check) if check.collisions > 0 => return Ok(check),
                Ok(_) => {
                    last = failed(
                        "two cars driven into each other inside the junction, and SUMO reported no collision".into(),
                    );
                    break;
                }
                Err(e) => last = e,
            }
        }
    }
    Err(last)
}

/// One try of [`oracle_self_test`]: the two cars of `pair`, with SUMO's SSM device or without.
fn crash(
    site: &Site,
    dir: &Path,
    pair: &[(MovementId, f64); 2],
    with_ssm: bool,
) -> Result<OracleCheck, SumoError> {
    let routes = write_routes(site, dir)?;
    let ssm = dir.join("oracle-ssm.xml");
    let stats = dir.join("oracle-stats.xml");
    let _ = std::fs::remove_file(&ssm);
    let mut session = launch("sumo", |cmd, port| {
        oracle_args(
            cmd,
            &site.net,
            &routes,
            port,
            with_ssm.then_some(ssm.as_path()),
        );
        cmd.arg("--statistic-output").arg(&stats);
    })?;
    let c = &mut session.client;
    let v = VehicleScope::default();
    let last = pair[0].1.max(pair[1].1);
    for (k, &(m, entry)) in pair.iter().enumerate() {
        let Some((from, to)) = site.ends(m) else {
            continue;
        };
        let back = 20.0 + last - entry;
        let vehicle = Vehicle {
            id: if k == 0 { "crash-a" } else { "crash-b" },
            route: &Site::route_id(m),
            lanes: (from.index(), to.index()),
            pos: (from.length_m - back).max(0.0),
            speed: 10.0,
            human: false,
        };
        add_vehicle(c, &vehicle)?;
    }
    for _ in 0..100 {
        c.simulation_step(0.0).map_err(traci)?;
        for id in v.get_id_list(c).map_err(traci)? {
            v.set_speed(c, &id, 10.0).map_err(traci)?;
        }
    }
    drop(session);
    let collisions = crate::sumo::read_statistics(&stats)?.0;
    let pet = if with_ssm { parse_ssm(&ssm)?.1 } else { None };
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
fn start(site: &Site, opts: &CosimOptions, files: &CosimFiles) -> Result<Session, SumoError> {
    let routes = write_routes(site, &opts.dir)?;
    let tool = if opts.gui { "sumo-gui" } else { "sumo" };
    launch(tool, |cmd, port| {
        oracle_args(cmd, &site.net, &routes, port, Some(&files.ssm));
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
    let site = match &opts.net {
        Some(net) => {
            let spec = match &opts.junction {
                Some(id) => format!("{}#{id}", net.display()),
                None => net.display().to_string(),
            };
            Site::open(&sumo, Some(&spec), &opts.dir, None)?
        }
        None => Site::open(&sumo, opts.junction.as_deref(), &opts.dir, None)?,
    };
    if site.kind == "unregulated" {
        return Err(SumoError::Site {
            junction: site.node.clone(),
            message: "is `unregulated`: SUMO detects no collisions there, so it cannot be the oracle (use priority or allway_stop)".into(),
        }
        .into());
    }
    let oracle = oracle_self_test(&site, &opts.dir)?;
    let files = CosimFiles {
        tripinfo: opts.dir.join("cosim-tripinfo.xml"),
        fcd: opts.dir.join("cosim-fcd.xml"),
        ssm: opts.dir.join("cosim-ssm.xml"),
    };
    let demand = opts.demand.on(&site)?;
    let mut scenario = demand
        .scenario(opts.radio.channel(), ParamsOverride::default())
        .with_junction(site.spec.clone());
    start_on_lanes(&mut scenario, &demand, &site)?;
    let humans = human_drivers(&mut scenario, opts.humans, demand.seed);
    let mut world = World::new(&scenario, false)?;
    let session = start(&site, opts, &files)?;
    let mut mover = Mover {
        session,
        site,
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
        vehicles: demand.trips.len(),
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

/// The shortest incoming lane the co-simulation drives, metres: a car must be able to stop at
/// the line from its desired speed after it appears, with room to spare for the protocol.
pub const MIN_LANE_M: f64 = 30.0;

/// Starts each car of `scenario` (the cars of `demand`, in order) where SUMO can insert it: at
/// the start of its incoming lane if that lies closer than the demand's 200 m, so that SUMO moves
/// every car from the moment it appears. A lane shorter than [`MIN_LANE_M`] is refused by name.
fn start_on_lanes(
    scenario: &mut crate::scenario::Scenario,
    demand: &Demand,
    site: &Site,
) -> Result<(), SumoError> {
    for (car, trip) in scenario.cars.iter_mut().zip(&demand.trips) {
        let Some((from, _)) = site.movement(trip).and_then(|m| site.ends(m)) else {
            continue; // the world refuses it by its lanes' numbers
        };
        if from.length_m < MIN_LANE_M {
            return Err(SumoError::Site {
                junction: site.map.name.clone(),
                message: format!(
                    "lane {} is {:.1} m long: the co-simulation needs at least {MIN_LANE_M} m before the line, for a car to appear and still stop",
                    from.id, from.length_m
                ),
            });
        }
        car.distance_m = car.distance_m.min(from.length_m);
    }
    Ok(())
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

    /// A lane too short for a car to appear on and still stop is refused by name; on longer
    /// ones each car starts at its lane's start, or 200 m out.
    #[test]
    fn cars_start_on_their_lanes_and_a_short_lane_is_refused() {
        let site = crate::sumo::site::tests::cross_site();
        let demand = Demand::poisson(0.1, 60.0, 1);
        let mut s = demand.scenario(
            crate::air::radio::ChannelConfig::Perfect,
            ParamsOverride::default(),
        );
        start_on_lanes(&mut s, &demand, &site).unwrap();
        let first = site.lanes[0].length_m;
        assert!(first < 200.0, "{first}");
        for (car, t) in s.cars.iter().zip(&demand.trips) {
            let lane = site.lanes[usize::from(t.clane - 1)].length_m;
            assert_eq!(car.distance_m, lane.min(200.0));
        }
        let mut short = site.clone();
        short.lanes[0].length_m = 20.0;
        let e = start_on_lanes(&mut s, &demand, &short)
            .unwrap_err()
            .to_string();
        assert!(e.contains("lane in1_0 is 20.0 m long"), "{e}");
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
