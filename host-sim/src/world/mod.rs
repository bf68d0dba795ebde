//! The simulated world: the slot clock, the cars' true kinematics under their controllers'
//! commands, the sensors, and the radio. The very same `ftic-core` controllers that run on the
//! ECU run here, one per car; frames cross the air as postcard bytes.
//!
//! Slot `t` (`docs/DESIGN.md` §2): every car on the road senses, steps its controller with the
//! frames delivered to it during slot `t−1`, and broadcasts; the channel decides per receiver
//! which of the slot-`t` frames arrive; then every car moves for `T` under its command. Each
//! step yields one [`CarSlot`] per car on the road, which the monitor, the trace and the vector
//! recorder read.

pub mod driver;
pub mod ecu_car;
pub mod lockstep;
pub mod trace;

use crate::air::adversary::Adversary;
use crate::air::radio::Channel;
use crate::car::clock::CarClock;
use crate::car::human::{Human, HumanState, HumanView};
use crate::car::motion::SlotMotion;
use crate::car::vehicle::{self, Vehicle};
use crate::car::way::Way;
use crate::error::HilError;
use crate::error::{ScenarioError, SimError};
use crate::judge::monitor::{free_flow_slots, CarReport, Decided, Monitor, RunReport, SlotView};
use crate::junction::plane::Plane;
use crate::junction::Map;
use crate::scenario::lanes;
use crate::scenario::{CarConfig, Scenario};
use crate::security::keys::Pki;
use crate::senses::sensor_faults::CarSensors;
use crate::senses::sensors::{self, Reading};
use crate::world::driver::Driver;
use crate::world::ecu_car::{EcuCar, EcuPort, EcuRun};
use crate::world::trace::TraceRecord;
use ftic_core::alg::mainctrl::Agreement;
use ftic_core::controller::{Event, Mode, Phase, SlotOutput, StepDecision};
use ftic_core::ecu::link::{CarSetup, ECU_LINK_VERSION};
use ftic_core::junction::model::JunctionDigest;
use ftic_core::{
    ecu::conformance, Controller, DetectedCar, FrontObstacle, Light, OwnMeasurement, Params, Zone,
};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;
use std::sync::Arc;

/// Mixed into the scenario seed for the adversary's own random stream, so that adding an
/// adversary leaves every other draw of the run as it was.
const ADVERSARY_SEED: u64 = 0xad5e_55a1_7ac4_0b0b;

/// Distance down the outgoing arm after which a finished car leaves the simulation, metres.
pub const RETIRE_AFTER_M: f64 = 200.0;

/// Gap a car appearing on a lane keeps to the cars there, on top of the stopping distance.
pub const ENTRY_GAP_M: f64 = 2.0;

/// Competitor capacity of the simulated controllers (3 other arms + headroom).
pub const SIM_PEERS: usize = 4;

/// One simulated car.
#[derive(Clone, Debug)]
pub struct SimCar {
    /// True state.
    pub vehicle: Vehicle,
    /// Who drives it: the host's controller, a human, or an ECU ([`driver`]).
    pub driver: Driver,
    /// Slot in which it appears.
    pub arrival_slot: u32,
    /// True while on the road.
    pub active: bool,
    /// Left the simulated area (done, and 200 m down its outgoing arm, where SUMO's routes end).
    pub retired: bool,
    /// Frames delivered to it during the last slot.
    pub inbox: Vec<FrameBytes>,
    /// Its slot clock ([`crate::car::clock`]).
    pub clock: CarClock,
    /// Its sensors' fault for other cars ([`crate::senses::sensor_faults`]).
    pub sensors: CarSensors,
    /// What the actuator holds when a tick comes late.
    pub hold: Hold,
}

/// The number of incoming lanes of `map`.
fn lane_count(map: &Map) -> u8 {
    u8::try_from(map.junction.incoming().len()).unwrap_or(u8::MAX)
}

/// The bytes of one broadcast frame, shared by every receiver that got it (one allocation per
/// sender and slot, not one per receiver).
pub type FrameBytes = std::sync::Arc<[u8]>;

/// From this many detections in all the cars' sensor frames of a slot (the controllers' work
/// grows with them) the slot steps the controllers in parallel; below it, waking a second
/// thread costs more than it saves (measured with `bench/sumo/run.sh` on a 2-core machine).
const PARALLEL_DETECTIONS: usize = 4000;

/// The actuator's side of a late tick ([`ftic_core::controller::clock::late_accel`]): the last
/// step's hold command and phase, and the late slots since.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Hold {
    /// `StepDecision::hold_accel` of the last step.
    pub accel: f32,
    /// The phase after the last step (the controller's phase until its next step).
    pub phase: Phase,
    /// The mode after the last step (likewise).
    pub mode: Mode,
    /// Late slots since the last step.
    pub late: u32,
}

impl Hold {
    /// After a step that returned `out`.
    pub fn after(out: &SlotOutput) -> Hold {
        Hold {
            accel: out.decision.hold_accel,
            phase: out.decision.phase,
            mode: out.decision.mode,
            late: 0,
        }
    }
}

impl SimCar {
    /// Car `i` of a scenario of seed `seed`, `c`, on `map` (`cross`: the paper's cross,
    /// [`Map::is_cross`]), as it waits to appear, and its report's start.
    fn new(
        (i, c): (usize, &CarConfig),
        (map, cross): (&Map, bool),
        seed: u64,
        params: &Params,
    ) -> Result<(SimCar, CarReport), ScenarioError> {
        let movement = lanes::movement(map, c).map_err(|(field, message)| ScenarioError {
            field: format!("cars[{i}].{field}"),
            message,
        })?;
        let way = Way::new(&map.junction, movement, cross).ok_or(ScenarioError {
            field: format!("cars[{i}]"),
            message: "no such movement".into(),
        })?;
        let mut ctrl =
            Controller::on_junction(c.uid, &map.junction, movement, *params).map_err(|e| {
                ScenarioError {
                    field: "params".into(),
                    message: e.to_string(),
                }
            })?;
        if c.other_map {
            let d = ctrl.junction_digest();
            ctrl = ctrl.with_junction_digest(JunctionDigest(d.0.map(|b| !b)));
        }
        let human = (!c.driver.is_connected()).then(|| Human::new(c.driver, c.speed));
        let report = CarReport {
            mode: human.as_ref().map(|_| Decided::Human(c.driver)),
            ..CarReport::new(c.uid, map.movement_name(movement))
        };
        let hold = Hold {
            accel: 0.0,
            phase: ctrl.phase(),
            mode: ctrl.mode(),
            late: 0,
        };
        let light = if human.is_some() {
            Light::Off
        } else {
            Phase::Approach.light_for(params)
        };
        let car = SimCar {
            vehicle: Vehicle {
                uid: c.uid,
                way,
                x: -c.distance_m,
                v: c.speed,
                a: 0.0,
                light,
            },
            driver: human.map_or(Driver::Host(Box::new(ctrl)), Driver::Human),
            arrival_slot: c.arrival_slot,
            active: false,
            retired: false,
            inbox: Vec::new(),
            clock: CarClock::new(c.clock, seed, c.uid),
            sensors: CarSensors::new(c.sensor_fault, seed, c.uid, lane_count(map)),
            hold,
        };
        Ok((car, report))
    }

    /// The controller's mode after its last step (on this host or on an ECU).
    pub fn mode(&self) -> Mode {
        self.hold.mode
    }

    /// The last MAINCTRL agreement of its controller.
    pub fn agreement(&self) -> Option<&Agreement> {
        self.driver.agreement()
    }

    /// The controller's phase; for a human driver the phase its position implies (approach,
    /// crossing once past the line, done once out).
    pub fn phase(&self, p: &Params) -> Phase {
        if !self.driver.is_human() {
            // the phase its last step returned, whether it ran here or on an ECU
            return self.hold.phase;
        }
        match self.vehicle.zone(p) {
            Zone::Approaching => Phase::Approach,
            Zone::Inside => Phase::Crossing,
            Zone::Exited => Phase::Done,
        }
    }
}

/// One car in one slot, as [`World::step`] ran it: what it sensed and received, what its
/// controller returned, what the air did with its frame, and where it ended up.
#[derive(Clone, Debug)]
pub struct CarSlot {
    /// The car's index in the scenario.
    pub index: usize,
    /// The slot.
    pub slot: u32,
    /// Own measurements.
    pub own: OwnMeasurement,
    /// Obstacle ahead.
    pub front: Option<FrontObstacle>,
    /// Detected cars.
    pub others: Vec<DetectedCar>,
    /// Frames received during the previous slot, as read by the controller.
    pub rx: Vec<FrameBytes>,
    /// What the controller returned.
    pub out: SlotOutput,
    /// The bytes broadcast (the encoding of `out.tx`).
    pub tx: Option<Vec<u8>>,
    /// UIDs whose frames of this slot reached this car.
    pub rx_from: Vec<u32>,
    /// UIDs whose frames of this slot were lost at this car.
    pub lost_from: Vec<u32>,
    /// True state after the slot's motion.
    pub vehicle: Vehicle,
}

impl CarSlot {
    /// The record of a car that sent and read nothing this slot (a human driver, a late tick).
    fn silent(
        index: usize,
        slot: u32,
        Reading { own, front, others }: Reading,
        out: SlotOutput,
        vehicle: Vehicle,
    ) -> CarSlot {
        CarSlot {
            index,
            slot,
            own,
            front,
            others,
            rx: Vec::new(),
            out,
            tx: None,
            rx_from: Vec::new(),
            lost_from: Vec::new(),
            vehicle,
        }
    }
}

/// A running simulation.
pub struct World {
    /// The scenario.
    pub scenario: Scenario,
    /// Core parameters.
    pub params: Params,
    /// The cars.
    pub cars: Vec<SimCar>,
    /// The last slot run.
    pub slot: u32,
    channel: Channel,
    rng: ChaCha8Rng,
    /// The cars as the sensors read them this slot (a buffer reused from slot to slot).
    road: sensors::Road,
    monitor: Monitor,
    trace: Option<Vec<TraceRecord>>,
    vector: Option<VectorRecorder>,
    records: Vec<CarSlot>,
    motions: Vec<SlotMotion>,
    /// The cars on the road, ascending (kept from slot to slot).
    on_road: Vec<usize>,
    /// The cars that have not entered yet, by arrival slot then index.
    pending: Vec<usize>,
    /// What the monitor reads of every car (entries of cars off the road are stale and unread).
    view_cars: Vec<Vehicle>,
    view_phases: Vec<Phase>,
    adversary: Option<(Adversary, ChaCha8Rng)>,
    /// Every connected car's keys, with signed frames ([`ftic_core::Rules::signed_frames`]).
    pki: Option<Pki>,
    /// The car driven by an ECU in the loop ([`World::attach_ecu`]).
    ecu: Option<EcuCar>,
    /// The junction.
    map: Arc<Map>,
    /// Its movements in the plane.
    plane: Arc<Plane>,
}

/// Records one car's conformance vector while the world runs.
struct VectorRecorder {
    car: usize,
    records: Vec<u8>,
    count: u32,
    overflow: bool,
    /// The first and last slot recorded (of the run's clock).
    span: Option<(u32, u32)>,
}

impl World {
    /// Builds the world of a validated scenario; `trace` keeps per-slot records.
    pub fn new(scenario: &Scenario, trace: bool) -> Result<World, ScenarioError> {
        let map = scenario.map()?;
        scenario.validate_on(&map)?;
        // the cross's digest once per world, not once per car
        let cross = map.is_cross();
        let plane = Arc::new(Plane::of(&map).ok_or(ScenarioError {
            field: "junction".into(),
            message: format!(
                "{} gives zones but no paths: it can be checked (`ftic-sim check --junction`), \
                 not simulated (the cars need paths in the plane)",
                map.name
            ),
        })?);
        let params = scenario.params();
        let mut cars = Vec::new();
        let mut reports = Vec::new();
        let mut free = Vec::new();
        let mut arrival = Vec::new();
        for (i, c) in scenario.cars.iter().enumerate() {
            let (car, report) = SimCar::new((i, c), (&map, cross), scenario.seed, &params)?;
            let clear = car.vehicle.way.path_m + params.vehicle.car_length_m;
            free.push(free_flow_slots(
                c.distance_m,
                c.speed,
                f64::from(clear),
                &params,
            ));
            arrival.push(c.arrival_slot);
            reports.push(report);
            cars.push(car);
        }
        let pki = Self::keys(scenario, &params)?;
        let mut pending: Vec<usize> = (0..cars.len()).collect();
        pending.sort_by_key(|&i| (cars[i].arrival_slot, i));
        Ok(World {
            pki,
            ecu: None,
            channel: Channel::new(&scenario.channel)?,
            rng: ChaCha8Rng::seed_from_u64(scenario.seed),
            road: sensors::Road::default(),
            monitor: Monitor::new(&scenario.name, scenario.seed, reports, free, arrival),
            trace: trace.then(Vec::new),
            vector: None,
            records: Vec::new(),
            motions: Vec::new(),
            on_road: Vec::new(),
            pending,
            view_cars: Vec::new(),
            view_phases: Vec::new(),
            adversary: scenario.adversary.clone().map(|a| {
                let rng = ChaCha8Rng::seed_from_u64(scenario.seed ^ ADVERSARY_SEED);
                let junction = (!cross).then(|| Arc::clone(&map));
                (
                    Adversary::new(a, scenario.cars.len()).on_junction(junction),
                    rng,
                )
            }),
            scenario: scenario.clone(),
            params,
            cars,
            slot: 0,
            map,
            plane,
        })
    }

    /// The keys of a run with signed frames ([`Rules::signed_frames`](ftic_core::Rules)), or none.
    fn keys(scenario: &Scenario, params: &Params) -> Result<Option<Pki>, ScenarioError> {
        if !params.rules.signed_frames {
            return Ok(None);
        }
        let certs = scenario
            .cars
            .iter()
            .filter(|c| c.driver.is_connected())
            .map(|c| (c.uid, c.certificate));
        Pki::with_certificates(scenario.seed, certs)
            .map(Some)
            .map_err(|e| ScenarioError {
                field: "params.signed_frames".into(),
                message: e.to_string(),
            })
    }

    /// True once every car has appeared, left the intersection and finished.
    pub fn all_done(&self) -> bool {
        self.cars.iter().all(|c| {
            c.retired
                || (c.active
                    && c.phase(&self.params) == Phase::Done
                    && c.vehicle.zone(&self.params) == ftic_core::Zone::Exited)
        })
    }

    /// Runs one slot and returns one record per car on the road, which the monitor, the trace
    /// and the vector recorder have consumed.
    pub fn step(&mut self) -> &[CarSlot] {
        let (t, mut records) = self.begin_slot();
        self.motion(&mut records);
        self.end_slot(t, records)
    }

    /// The part of a slot before the motion: the cars due enter, every car senses and decides,
    /// the radio delivers.
    fn begin_slot(&mut self) -> (u32, Vec<CarSlot>) {
        let t = self.slot + 1;
        self.slot = t;
        self.enter_due_cars(t);
        let mut records = self.sense_and_decide(t);
        self.broadcast(t, &mut records);
        (t, records)
    }

    /// The part after it: the monitor, the trace and the vector recorder read the records.
    fn end_slot(&mut self, t: u32, records: Vec<CarSlot>) -> &[CarSlot] {
        self.observe(t, &records);
        self.records = records;
        &self.records
    }

    /// Runs one slot whose motion is done outside the world (a co-simulation: [`crate::sumo::cosim`]):
    /// sensing, the controllers and the radio as in [`World::step`], then `mover` moves the
    /// cars — it gets every car and the slot's records (their commands in `out.accel`), sets
    /// each moved car's `vehicle` (x, v, a) and retires the ones that left, and returns every
    /// car's motion over the slot for the monitor — then the monitor, the trace and the vector
    /// recorder read the slot as usual.
    pub fn step_moved_by<E>(
        &mut self,
        mover: impl FnOnce(&mut [SimCar], &[CarSlot]) -> Result<Vec<SlotMotion>, E>,
    ) -> Result<&[CarSlot], E> {
        let (t, mut records) = self.begin_slot();
        self.motions = mover(&mut self.cars, &records)?;
        for rec in records.iter_mut() {
            rec.vehicle = self.cars[rec.index].vehicle.clone();
        }
        Ok(self.end_slot(t, records))
    }

    /// The run's report so far (what [`World::run`] returns at its end).
    pub fn into_report(self) -> RunReport {
        self.monitor.finish()
    }

    /// Lets the cars due by slot `t` enter (the list of the cars on the road is kept by
    /// [`World::observe`] after each motion), in the order of their indices, each whose entry
    /// is free ([`World::entry_free`], counting the ones that entered before it); the others wait
    /// off the map. Only the cars on the road and the ones due are looked at.
    fn enter_due_cars(&mut self, t: u32) {
        let mut on_road = std::mem::take(&mut self.on_road);
        let due = self
            .pending
            .partition_point(|&i| self.cars[i].arrival_slot <= t);
        let mut candidates: Vec<usize> = self.pending.drain(..due).collect();
        candidates.sort_unstable();
        let mut waiting = Vec::new();
        // a pending car has never been on the road
        for i in candidates {
            if self.entry_free(i, &on_road) {
                self.cars[i].active = true;
                let at = on_road.partition_point(|&j| j < i);
                on_road.insert(at, i);
            } else {
                waiting.push(i);
            }
        }
        // the waiting cars stay first in line, by arrival slot then index
        waiting.sort_by_key(|&i| (self.cars[i].arrival_slot, i));
        self.pending.splice(0..0, waiting);
        self.on_road = on_road;
    }

    /// True if car `i` can appear at its start point without overlapping or crowding a car on
    /// its lane: every car ahead is at least the new car's stopping distance plus the follow gap
    /// away, and the new car is that far ahead of every car behind. A car whose entry is not free
    /// waits off the map (its delay counts from its scheduled arrival).
    fn entry_free(&self, i: usize, on_road: &[usize]) -> bool {
        let p = &self.params;
        let me = &self.cars[i].vehicle;
        let l = f64::from(p.vehicle.car_length_m);
        let need = |v: f64| {
            f64::from(ftic_core::junction::kinematics::stopping_distance(
                v as f32,
                p.vehicle.brake_max,
            )) + ENTRY_GAP_M
                + v * f64::from(p.paper.slot_s)
        };
        on_road.iter().all(|&j| {
            let o = &self.cars[j];
            if j == i || !o.active || o.vehicle.way.from != me.way.from {
                return true;
            }
            let (x, y) = (me.x, o.vehicle.x);
            if y >= x {
                y - l - x >= need(me.v)
            } else {
                x - l - y >= need(o.vehicle.v)
            }
        })
    }

    /// What every car on the road senses in slot `t`, through its sensors' faults (its primary
    /// channel, fused with the healthy secondary when it has two).
    fn sense(&mut self, t: u32) -> Vec<(usize, Reading)> {
        let p = self.params;
        let mut road = std::mem::take(&mut self.road);
        let lanes = (
            self.map.junction.incoming().len(),
            self.map.junction.outgoing().len(),
        );
        road.read(
            self.on_road.iter().map(|&i| (i, &self.cars[i].vehicle)),
            lanes,
            &p,
        );
        let mut sensed = Vec::with_capacity(self.on_road.len());
        let lane_bound = self
            .scenario
            .sensors
            .lane_bound(self.scenario.params.is_paper_mode());
        // `lane_bound` cars on each of the eight lanes (and the few salient ones behind them)
        let most = lane_bound.map_or(road.len(), |k| road.len().min(k.saturating_mul(8)));
        let mut secondary = Vec::new();
        for &i in &self.on_road {
            let me = &self.cars[i].vehicle;
            let cfg = &self.scenario.sensors;
            let own = sensors::own(me, cfg, &mut self.rng);
            let mut others = Vec::with_capacity(most);
            sensors::detect(i, &mut road, cfg, lane_bound, &mut self.rng, &mut others);
            let whole_path = me.light == Light::Crossing || self.cars[i].driver.is_human();
            let front = sensors::front(me, i, &road, &p, cfg, whole_path);
            let c = &mut self.cars[i];
            let lane = c.vehicle.way.from;
            if cfg.channels >= 2 && c.sensors.is_faulty() {
                let noise = c.sensors.secondary_noise();
                sensors::detect(i, &mut road, cfg, lane_bound, noise, &mut secondary);
                c.sensors
                    .apply_fused(t, lane, &mut others, &secondary, cfg.confirm_tracks);
            } else {
                c.sensors.apply(t, lane, &mut others);
            }
            sensed.push((i, Reading { own, front, others }));
        }
        self.road = road;
        sensed
    }

    /// 1. Every car on the road senses the world as it was at the start of the slot (lights
    ///    included) and steps its controller with what it received during slot `t − 1`.
    fn sense_and_decide(&mut self, t: u32) -> Vec<CarSlot> {
        let p = self.params;
        let sensed = self.sense(t);
        let first = self.first_in_line();
        let many = sensed.iter().map(|s| s.1.others.len()).sum::<usize>() >= PARALLEL_DETECTIONS;
        // the connected cars without an ECU step their controllers, each touching only its own
        // car: in parallel when the slot holds much work (the same results in any order); the
        // others come back for the pass after it
        let pki = self.pki.as_ref();
        let now_s = run_second(t, &p);
        let mut jobs: Vec<(usize, &mut SimCar, Reading)> = Vec::with_capacity(sensed.len());
        // each car of the list (ascending indices) borrowed on its own
        let (mut rest, mut base): (&mut [SimCar], usize) = (&mut self.cars, 0);
        for (i, reading) in sensed {
            let Some((car, tail)) = std::mem::take(&mut rest)
                .split_at_mut(i - base)
                .1
                .split_first_mut()
            else {
                break;
            };
            jobs.push((i, car, reading));
            (rest, base) = (tail, i + 1);
        }
        let connected = |(i, car, input): (usize, &mut SimCar, Reading)| {
            if !matches!(car.driver, Driver::Host(_)) {
                return Err((i, input));
            }
            Ok(Self::connected_slot(
                car,
                i,
                t,
                input,
                pki.map(|k| (k, now_s)),
                p.vehicle.brake_max,
            ))
        };
        let done: Vec<Result<CarSlot, (usize, Reading)>> = if many {
            use rayon::prelude::*;
            jobs.into_par_iter().map(connected).collect()
        } else {
            jobs.into_iter().map(connected).collect()
        };
        // the human drivers and the car on the ECU, one by one
        done.into_iter()
            .map(|d| match d {
                Ok(slot) => slot,
                Err((i, reading)) if self.cars[i].driver.is_human() => {
                    self.human_slot(i, t, reading, first[i])
                }
                Err((i, input)) => self.ecu_slot(i, t, input),
            })
            .collect()
    }

    /// The slot of connected car `i` whose controller runs here: its controller steps with the
    /// slot's sensor frame and the frames of the last slot, unless its tick is late.
    fn connected_slot(
        car: &mut SimCar,
        i: usize,
        t: u32,
        reading: Reading,
        pki: Option<(&Pki, u32)>,
        brake_max: f32,
    ) -> CarSlot {
        let rx = std::mem::take(&mut car.inbox);
        let Some(t_car) = car.clock.read(t) else {
            return Self::late_slot(car, i, t, reading, brake_max);
        };
        let frame = reading.frame();
        let rx_refs: Vec<&[u8]> = rx.iter().map(|b| &b[..]).collect();
        let Driver::Host(ctrl) = &mut car.driver else {
            return Self::late_slot(car, i, t, reading, brake_max);
        };
        let out = match pki.and_then(|(k, now_s)| k.auth(car.vehicle.uid, now_s)) {
            Some(mut auth) => ctrl.step_with(t_car, &frame, &rx_refs, &mut auth),
            None => ctrl.step(t_car, &frame, &rx_refs),
        };
        Self::record(car, i, t, reading, rx, out)
    }

    /// The slot of the car driven by the ECU ([`World::attach_ecu`]).
    fn ecu_slot(&mut self, i: usize, t: u32, reading: Reading) -> CarSlot {
        let brake_max = self.params.vehicle.brake_max;
        let car = &mut self.cars[i];
        let rx = std::mem::take(&mut car.inbox);
        let Some(t_car) = car.clock.read(t) else {
            return Self::late_slot(car, i, t, reading, brake_max);
        };
        let Some(ecu) = self.ecu.as_mut() else {
            return Self::late_slot(car, i, t, reading, brake_max);
        };
        match ecu.step(t_car, &reading, &rx) {
            Some((out, agreement)) => {
                car.driver = Driver::Ecu(agreement);
                Self::record(car, i, t, reading, rx, out)
            }
            None => Self::late_slot(car, i, t, reading, brake_max),
        }
    }

    /// The record of a stepped car's slot; the car shows the step's light and holds its command.
    fn record(
        car: &mut SimCar,
        i: usize,
        t: u32,
        Reading { own, front, others }: Reading,
        rx: Vec<FrameBytes>,
        out: SlotOutput,
    ) -> CarSlot {
        car.vehicle.light = out.decision.light;
        car.hold = Hold::after(&out);
        let tx = out.tx_bytes().map(|b| b.to_vec());
        CarSlot {
            index: i,
            slot: t,
            own,
            front,
            others,
            rx,
            out,
            tx,
            rx_from: Vec::new(),
            lost_from: Vec::new(),
            vehicle: car.vehicle.clone(),
        }
    }

    /// A slot whose tick came too late for car `i` ([`crate::car::clock::ClockFault::Late`]): its
    /// controller is not stepped, it sends nothing, the frames of the last slot are lost and its
    /// actuator applies the late command of the last step's output.
    fn late_slot(car: &mut SimCar, i: usize, t: u32, reading: Reading, brake_max: f32) -> CarSlot {
        let Hold {
            accel, phase, late, ..
        } = car.hold;
        car.hold.late = late.saturating_add(1);
        let accel = ftic_core::controller::clock::late_accel(accel, phase, late + 1, brake_max);
        let mut out = SlotOutput::held(accel, car.mode(), phase);
        out.decision.light = car.vehicle.light;
        CarSlot::silent(i, t, reading, out, car.vehicle.clone())
    }

    /// A human driver's slot: it reads the detections and drives; it sends nothing.
    fn human_slot(&mut self, i: usize, t: u32, reading: Reading, first_in_line: bool) -> CarSlot {
        let p = self.params;
        let car = &mut self.cars[i];
        let view = HumanView {
            slot: t,
            me: &car.vehicle,
            front: reading.front,
            others: &reading.others,
            first_in_line,
        };
        let accel = match &mut car.driver {
            Driver::Human(h) => h.accel(&view, &p),
            _ => 0.0,
        };
        let phase = car.phase(&p);
        let out = SlotOutput::silent(StepDecision::new(
            accel as f32,
            ftic_core::Mode::Sd,
            phase,
            Light::Off,
        ));
        car.inbox.clear();
        CarSlot::silent(i, t, reading, out, car.vehicle.clone())
    }

    /// Per car: true unless it is a human waiting at its line and another human on another arm
    /// has waited longer (ties: the lower arm) or has left its wait and not yet the
    /// intersection — the all-way-stop order human drivers keep among themselves by eye
    /// contact; the connected cars never read it.
    fn first_in_line(&self) -> Vec<bool> {
        if self.cars.iter().all(|c| !c.driver.is_human()) {
            return vec![true; self.cars.len()];
        }
        let p = &self.params;
        // (waiting since, arm); a human on its way through has the smallest key
        let keys: Vec<Option<(u32, u8)>> = self
            .cars
            .iter()
            .map(|c| {
                let arm = c.vehicle.way.from.index();
                match c.driver.human().map(|h| h.state) {
                    _ if !c.active => None,
                    Some(HumanState::Waiting { since }) => Some((since, arm)),
                    // on its way through: past its line, or unable to stop before it (a
                    // constant-speed driver queued behind a car is not yet)
                    Some(HumanState::Go) if on_its_way(&c.vehicle, p) => Some((0, arm)),
                    _ => None,
                }
            })
            .collect();
        self.cars
            .iter()
            .zip(&keys)
            .map(|(c, me)| match (c.driver.human().map(|h| h.state), me) {
                (Some(HumanState::Waiting { .. }), Some(k)) => {
                    keys.iter().flatten().all(|o| o.1 == k.1 || o >= k)
                }
                _ => true,
            })
            .collect()
    }

    /// 2. The air: the channel decides per receiver which slot-`t` frames arrive (read in
    ///    step `t + 1`).
    fn broadcast(&mut self, t: u32, records: &mut [CarSlot]) {
        let p = self.params;
        // every car's place in the plane, once per slot
        let places: Vec<(f64, f64)> = records
            .iter()
            .map(|r| self.cars[r.index].vehicle.position_2d(&self.plane, &p))
            .collect();
        let senders: Vec<(usize, FrameBytes)> = records
            .iter()
            .enumerate()
            .filter_map(|(s, r)| Some((s, FrameBytes::from(r.tx.as_deref()?))))
            .collect();
        for r in 0..records.len() {
            let ri = records[r].index;
            let mut inbox = Vec::new();
            for (s, bytes) in &senders {
                let s = *s;
                if s == r {
                    continue;
                }
                let si = records[s].index;
                let (vs, vr) = (&self.cars[si].vehicle, &self.cars[ri].vehicle);
                let d = vehicle::planar_distance(places[s], places[r]);
                if self.channel.delivered(t, vs.uid, vr.uid, d, &mut self.rng) {
                    inbox.push(bytes.clone());
                    records[r].rx_from.push(vs.uid);
                } else {
                    records[r].lost_from.push(vs.uid);
                }
            }
            self.cars[ri].inbox = inbox;
        }
        self.attack(t, records);
    }

    /// The adversary, if any, hears slot `t`'s frames and puts its forgeries ahead of the
    /// genuine frames of the cars on the road.
    fn attack(&mut self, t: u32, records: &mut [CarSlot]) {
        let Some((adv, rng)) = self.adversary.as_mut() else {
            return;
        };
        let mut now = vec![None; self.cars.len()];
        for r in records.iter() {
            now[r.index].clone_from(&r.tx);
        }
        let forged = adv.act(t, &now, rng);
        for (i, frames) in forged.into_iter().enumerate() {
            if !self.cars[i].active || frames.is_empty() {
                continue;
            }
            let inbox = &mut self.cars[i].inbox;
            inbox.splice(0..0, frames.into_iter().map(FrameBytes::from));
        }
    }

    /// 3. Every car moves for `T` under its command; cars done and 200 m down their outgoing
    ///    arm leave the simulation.
    fn motion(&mut self, records: &mut [CarSlot]) {
        let p = self.params;
        let dt = f64::from(p.paper.slot_s);
        // only the cars on the road move (and only their entries are read)
        if self.motions.len() != self.cars.len() {
            self.motions = self
                .cars
                .iter()
                .map(|c| SlotMotion::still(c.vehicle.x, dt))
                .collect();
        }
        for rec in records.iter_mut() {
            let c = &mut self.cars[rec.index];
            self.motions[rec.index] = c.vehicle.advance(f64::from(rec.out.decision.accel), &p, dt);
            let out = f64::from(c.vehicle.way.path_m + p.vehicle.car_length_m) + RETIRE_AFTER_M;
            if c.phase(&p) == Phase::Done && c.vehicle.x > out {
                c.active = false;
                c.retired = true;
            }
            rec.vehicle = c.vehicle.clone();
        }
    }

    /// 4. The monitor, the trace and the vector recorder read the slot's records.
    fn observe(&mut self, t: u32, records: &[CarSlot]) {
        let p = self.params;
        for rec in records {
            self.monitor.on_events(rec.index, &rec.out.decision.events);
            if self.cars[rec.index].retired {
                self.monitor.on_retired(rec.index, t);
            }
            let concluded = rec
                .out
                .decision
                .events
                .iter()
                .any(|e| matches!(e, Event::MainCtrl { .. }));
            let car = &self.cars[rec.index];
            if let Some(a) = car.agreement().filter(|_| concluded) {
                self.monitor.on_agreement(rec.index, car.vehicle.uid, a);
            }
        }
        let n = self.cars.len();
        if self.view_cars.len() != n {
            self.view_cars = self.cars.iter().map(|c| c.vehicle.clone()).collect();
            self.view_phases = self.cars.iter().map(|c| c.phase(&p)).collect();
        }
        // the cars on the road after the motion (a car that left in it is not read)
        self.on_road.retain(|&i| self.cars[i].active);
        for &i in &self.on_road {
            self.view_cars[i].clone_from(&self.cars[i].vehicle);
            self.view_phases[i] = self.cars[i].phase(&p);
        }
        let view = SlotView {
            cars: &self.view_cars,
            motion: &self.motions,
            on_road: &self.on_road,
            phases: &self.view_phases,
            junction: &self.map.junction,
            plane: &self.plane,
        };
        self.monitor.on_slot(t, view, &p);
        if let Some(trace) = self.trace.as_mut() {
            let on_road = records.iter().filter(|r| self.cars[r.index].active);
            trace.extend(on_road.map(TraceRecord::from));
        }
        if let Some(v) = self.vector.as_mut() {
            if let Some(rec) = records.iter().find(|r| r.index == v.car) {
                v.push(rec, t);
            }
        }
    }

    /// Starts recording the conformance vector of car `index` (scenario order).
    pub fn record_vector(&mut self, index: usize) {
        self.vector = Some(VectorRecorder {
            car: index,
            records: Vec::new(),
            count: 0,
            overflow: false,
            span: None,
        });
    }

    /// The recorded vector: header and records, or an error if a slot did not fit the format.
    pub fn take_vector(&mut self) -> Result<Vec<u8>, SimError> {
        let v = self
            .vector
            .take()
            .ok_or(SimError::Vector("no vector was recorded".into()))?;
        if v.overflow {
            return Err(SimError::Vector(format!(
                "a slot had more than {} detected cars or {} received frames",
                conformance::MAX_OTHERS,
                conformance::MAX_RX
            )));
        }
        let c = self
            .cars
            .get(v.car)
            .ok_or(SimError::Vector("no such car".into()))?;
        let keys = match (&self.pki, v.span) {
            (Some(pki), Some((first, last))) => {
                let second = |t: u32| run_second(t, &self.params);
                Some(
                    pki.vector_keys(c.vehicle.uid, second(first), second(last))
                        .map_err(SimError::Vector)?,
                )
            }
            _ => None,
        };
        let route = c.vehicle.way.route.ok_or(SimError::Vector(
            "conformance vectors are recorded on the paper's cross (their header names its route)"
                .into(),
        ))?;
        let header = conformance::VectorHeader {
            version: conformance::VECTOR_VERSION,
            uid: c.vehicle.uid,
            clane: route.clane(),
            nlane: route.nlane(),
            params: self.params,
            slots: v.count,
            key_bytes: keys.as_deref(),
        };
        let mut buf = vec![0u8; 1024];
        let n = conformance::encode_into(&header, &mut buf)
            .map_err(|e| SimError::Vector(e.to_string()))?;
        buf.truncate(n);
        buf.extend_from_slice(&v.records);
        Ok(buf)
    }

    /// Runs until every car is done or `max_slots`, then returns the report.
    pub fn run(self) -> (RunReport, Vec<TraceRecord>) {
        self.run_while(|w| !w.all_done())
    }

    /// Runs until every car has left the simulated area 200 m down its outgoing arm (or the
    /// scenario's `max_slots`), so that every finished car has its `retired_slot`: what the
    /// efficiency benchmark measures ([`crate::sumo::efficiency`]).
    pub fn run_to_retirement(self) -> RunReport {
        self.run_while(|w| !w.cars.iter().all(|c| c.retired)).0
    }

    fn run_while(mut self, more: impl Fn(&World) -> bool) -> (RunReport, Vec<TraceRecord>) {
        self.run_slots(more);
        let trace = self.trace.take().unwrap_or_default();
        (self.monitor.finish(), trace)
    }

    fn run_slots(&mut self, more: impl Fn(&World) -> bool) {
        while self.slot < self.scenario.max_slots {
            self.step();
            if !more(self) {
                break;
            }
        }
    }

    /// Hands car `uid` to the ECU behind `link` ([`crate::ecu::link`]): sets it up there;
    /// from the next slot on, its controller runs on the ECU.
    pub fn attach_ecu(&mut self, uid: u32, mut link: impl EcuPort) -> Result<(), HilError> {
        if self.pki.is_some() {
            return Err(HilError::Unsupported(
                "signed frames (the keys; run it with --unsigned or `[params] signed_frames = false`)",
            ));
        }
        let index = self
            .cars
            .iter()
            .position(|c| c.vehicle.uid == uid && !c.driver.is_human())
            .ok_or(HilError::NoSuchCar(uid))?;
        if let Driver::Host(ctrl) = &self.cars[index].driver {
            let own = ftic_core::junction::cross::digest(self.params.vehicle.lane_width_m);
            if ctrl.junction_digest() != own {
                return Err(HilError::Unsupported(
                    "a car with another map (`other_map`): the ECU holds the map its parameters describe",
                ));
            }
        }
        let route = self.cars[index]
            .vehicle
            .way
            .route
            .ok_or(HilError::Unsupported(
            "a junction other than the paper's cross (the ECU link's set-up names a cross route)",
        ))?;
        link.start(CarSetup {
            version: ECU_LINK_VERSION,
            uid,
            clane: route.clane(),
            nlane: route.nlane(),
            params: self.params,
        })?;
        self.cars[index].driver = Driver::Ecu(None);
        self.ecu = Some(EcuCar {
            link: Box::new(link),
            error: None,
            inputs_cut: 0,
        });
        Ok(())
    }

    /// [`World::run`] with an ECU attached through a link of type `L`: also that link (its
    /// statistics), the inputs cut to fit a message ([`EcuCar::inputs_cut`]) and the ECU's own
    /// summary, or the first link failure.
    pub fn run_with_ecu<L: EcuPort>(
        mut self,
    ) -> Result<(RunReport, Vec<TraceRecord>, EcuRun<L>), HilError> {
        self.run_slots(|w| !w.all_done());
        let mut ecu = self.ecu.take().ok_or(HilError::Unsupported(
            "a run with an ECU before one is attached",
        ))?;
        if let Some(e) = ecu.error.take() {
            return Err(e);
        }
        let summary = ecu.link.stop()?;
        let link: Box<dyn std::any::Any> = ecu.link;
        let link = link
            .downcast::<L>()
            .map_err(|_| HilError::Unsupported("a run with an ECU behind another kind of link"))?;
        let trace = self.trace.take().unwrap_or_default();
        let run = EcuRun {
            link: *link,
            inputs_cut: ecu.inputs_cut,
            summary,
        };
        Ok((self.monitor.finish(), trace, run))
    }
}

/// The certificates' clock: the second of the run slot `t` lies in (`pki::Validity`).
/// True for a car inside the intersection, at its line (where a driver who has left its wait
/// starts from), or moving towards it and unable to stop before its line at the human drivers'
/// comfortable braking ([`crate::car::human::HUMAN_BRAKE`]): the car a human waiting at an all-way
/// stop lets through first.
fn on_its_way(v: &Vehicle, p: &Params) -> bool {
    let at_line = f64::from(p.tuning.stop_gap_m) + crate::car::human::AT_LINE_M;
    match v.zone(p) {
        Zone::Inside => true,
        Zone::Exited => false,
        Zone::Approaching => {
            -v.x <= at_line
                || (v.v >= f64::from(ftic_core::perceive::sensor::STANDING_SPEED)
                    && -v.x <= v.v * v.v / (2.0 * crate::car::human::HUMAN_BRAKE) + at_line)
        }
    }
}

fn run_second(t: u32, p: &Params) -> u32 {
    (f64::from(t) * f64::from(p.paper.slot_s)) as u32
}

impl VectorRecorder {
    fn push(&mut self, rec: &CarSlot, t: u32) {
        self.span = Some((self.span.map_or(t, |s| s.0), t));
        let others = heapless::Vec::from_slice(&rec.others);
        let mut rxv: heapless::Vec<
            heapless::Vec<u8, { ftic_core::MAX_FRAME }>,
            { conformance::MAX_RX },
        > = heapless::Vec::new();
        let mut fits = others.is_ok();
        for b in &rec.rx {
            match heapless::Vec::from_slice(b) {
                Ok(v) => fits &= rxv.push(v).is_ok(),
                Err(_) => fits = false,
            }
        }
        let (Ok(others), true) = (others, fits) else {
            self.overflow = true;
            return;
        };
        let record = conformance::SlotRecord {
            slot: rec.slot,
            own: rec.own,
            front: rec.front,
            others,
            rx: rxv,
            tx: rec
                .tx
                .as_deref()
                .and_then(|b| heapless::Vec::from_slice(b).ok()),
            accel_bits: rec.out.decision.accel.to_bits(),
            mode: rec.out.decision.mode,
            phase: rec.out.decision.phase,
        };
        let mut buf = [0u8; 1024];
        match conformance::encode_into(&record, &mut buf) {
            Ok(n) => {
                self.records.extend_from_slice(&buf[..n]);
                self.count += 1;
            }
            Err(_) => self.overflow = true,
        }
    }
}

/// Runs a scenario, recording the conformance vector of car `index`, for at most `max_slots`.
pub fn vector(scenario: &Scenario, index: usize, max_slots: u32) -> Result<Vec<u8>, SimError> {
    let mut w = World::new(scenario, false)?;
    w.record_vector(index);
    while w.slot < scenario.max_slots.min(max_slots) {
        w.step();
        if w.all_done() {
            break;
        }
    }
    w.take_vector()
}

/// Runs a scenario to its end.
pub fn run(
    scenario: &Scenario,
    trace: bool,
) -> Result<(RunReport, Vec<TraceRecord>), ScenarioError> {
    Ok(World::new(scenario, trace)?.run())
}

/// A car's slot as a trace record ([`crate::world::trace`]).
impl From<&CarSlot> for TraceRecord {
    fn from(r: &CarSlot) -> TraceRecord {
        let frame = r.out.tx.as_ref();
        TraceRecord {
            slot: r.slot,
            uid: r.vehicle.uid,
            x: (r.vehicle.x * 1000.0).round() / 1000.0,
            v: (r.vehicle.v * 1000.0).round() / 1000.0,
            accel: r.out.decision.accel,
            phase: r.out.decision.phase,
            mode: r.out.decision.mode,
            light: r.out.decision.light,
            sent_enter: frame.is_some_and(|f| f.enter.is_some()),
            sent_ack: frame.is_some_and(|f| f.ack.is_some()),
            tx_bytes: r.tx.as_ref().map_or(0, |b| b.len()),
            rx_from: r.rx_from.clone(),
            lost_from: r.lost_from.clone(),
            events: r.out.decision.events.to_vec(),
        }
    }
}
