//! The simulated world: the slot clock, the cars' true kinematics under their controllers'
//! commands, the sensors, and the radio. The very same `ftic-core` controllers that run on the
//! ECU run here, one per car; frames cross the air as postcard bytes.
//!
//! Slot `t` (DESIGN.md §2): every car on the road senses, steps its controller with the frames
//! delivered to it during slot `t−1`, and broadcasts; the channel decides per receiver which
//! of the slot-`t` frames arrive; then every car moves for `T` under its command.

use crate::monitor::{free_flow_slots, CarReport, Monitor, RunReport};
use crate::radio::Channel;
use crate::scenario::{Scenario, ScenarioError};
use crate::sensors;
use crate::trace::TraceRecord;
use crate::vehicle::{self, Vehicle};
use ftic_core::controller::{Phase, SlotOutput};
use ftic_core::{conformance, Controller, Frame, Light, Mode, Params, Route};
use rand::SeedableRng;
use rand_chacha::ChaCha8Rng;

/// Distance down the outgoing arm after which a finished car leaves the simulation, metres.
pub const RETIRE_AFTER_M: f64 = 200.0;

/// Competitor capacity of the simulated controllers (3 other arms + headroom).
pub const SIM_PEERS: usize = 4;

/// One simulated car.
#[derive(Clone, Debug)]
pub struct SimCar {
    /// True state.
    pub vehicle: Vehicle,
    /// Its protocol controller.
    pub ctrl: Controller<SIM_PEERS>,
    /// Slot in which it appears.
    pub arrival_slot: u32,
    /// True while on the road.
    pub active: bool,
    /// Left the simulated area (done, and 200 m down its outgoing arm, where SUMO's routes end).
    pub retired: bool,
    /// Frames delivered to it during the last slot.
    pub inbox: Vec<Vec<u8>>,
    /// Its output of the last slot.
    pub last: Option<SlotOutput>,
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
    monitor: Monitor,
    trace: Option<Vec<TraceRecord>>,
    vector: Option<VectorRecorder>,
}

/// Records one car's conformance vector while the world runs.
struct VectorRecorder {
    car: usize,
    records: Vec<u8>,
    count: u32,
    overflow: bool,
}

fn mode_str(m: Mode) -> &'static str {
    match m {
        Mode::V2v => "v2v",
        Mode::Sd => "sd",
    }
}

impl World {
    /// Builds the world of a validated scenario; `trace` keeps per-slot records.
    pub fn new(scenario: &Scenario, trace: bool) -> Result<World, ScenarioError> {
        scenario.validate()?;
        let params = scenario.params();
        let mut cars = Vec::new();
        let mut reports = Vec::new();
        let mut free = Vec::new();
        let mut arrival = Vec::new();
        for (i, c) in scenario.cars.iter().enumerate() {
            let route = Route::from_lane_numbers(c.clane, c.nlane).map_err(|e| ScenarioError {
                field: format!("cars[{i}].nlane"),
                message: e.to_string(),
            })?;
            let ctrl = Controller::new(c.uid, route, params).map_err(|e| ScenarioError {
                field: "params".into(),
                message: e.to_string(),
            })?;
            let clear = f64::from(route.path_length(params.lane_width_m) + params.car_length_m);
            free.push(free_flow_slots(c.distance_m, c.speed, clear, &params));
            arrival.push(c.arrival_slot);
            reports.push(CarReport {
                uid: c.uid,
                route: route.to_string(),
                ..Default::default()
            });
            cars.push(SimCar {
                vehicle: Vehicle {
                    uid: c.uid,
                    route,
                    x: -c.distance_m,
                    v: c.speed,
                    a: 0.0,
                    light: Light::Off,
                },
                ctrl,
                arrival_slot: c.arrival_slot,
                active: false,
                retired: false,
                inbox: Vec::new(),
                last: None,
            });
        }
        Ok(World {
            channel: Channel::new(&scenario.channel)?,
            rng: ChaCha8Rng::seed_from_u64(scenario.seed),
            monitor: Monitor::new(&scenario.name, scenario.seed, reports, free, arrival),
            trace: trace.then(Vec::new),
            vector: None,
            scenario: scenario.clone(),
            params,
            cars,
            slot: 0,
        })
    }

    /// True once every car has appeared, left the intersection and finished.
    pub fn all_done(&self) -> bool {
        self.cars.iter().all(|c| {
            c.retired
                || (c.active
                    && c.ctrl.phase() == Phase::Done
                    && c.vehicle.zone(&self.params) == ftic_core::Zone::Exited)
        })
    }

    /// Runs one slot.
    pub fn step(&mut self) {
        let t = self.slot + 1;
        self.slot = t;
        let p = self.params;
        let dt = f64::from(p.slot_s);
        for c in self.cars.iter_mut() {
            if !c.active && !c.retired && c.arrival_slot <= t {
                c.active = true;
            }
        }
        // 1. sense (all cars see the world as it was at the start of the slot, lights included)
        //    and step every car with what it received during slot t-1
        let n = self.cars.len();
        let snapshot: Vec<&Vehicle> = self.cars.iter().map(|c| &c.vehicle).collect();
        let active: Vec<bool> = self.cars.iter().map(|c| c.active).collect();
        let mut frames = Vec::with_capacity(n);
        for (i, me) in snapshot.iter().enumerate() {
            if !active[i] {
                frames.push(None);
                continue;
            }
            let own = sensors::own(me, &self.scenario.sensors, &mut self.rng);
            let mut others = Vec::new();
            sensors::detect(
                i,
                &snapshot,
                &active,
                &p,
                &self.scenario.sensors,
                &mut self.rng,
                &mut others,
            );
            let front = sensors::front(i, &snapshot, &active, &p, &self.scenario.sensors);
            frames.push(Some((own, front, others)));
        }
        let mut sent: Vec<Option<Vec<u8>>> = vec![None; n];
        for (i, f) in frames.into_iter().enumerate() {
            let Some((own, front, others)) = f else {
                continue;
            };
            let frame = ftic_core::SensorFrame {
                own,
                front,
                others: &others,
            };
            let car = &mut self.cars[i];
            let rx: Vec<&[u8]> = car.inbox.iter().map(|b| b.as_slice()).collect();
            let out = car.ctrl.step(t, &frame, &rx);
            if let Some(v) = self.vector.as_mut().filter(|v| v.car == i) {
                v.push(t, &frame, &rx, &out);
            }
            sent[i] = out.tx.as_ref().map(|b| b.to_vec());
            self.monitor.on_events(i, &out.events);
            car.last = Some(out);
        }
        for c in self.cars.iter_mut() {
            if let Some(out) = c.last.as_ref().filter(|_| c.active) {
                c.vehicle.light = out.light;
            }
        }
        // 2. the air: deliver slot-t frames per receiver (processed in step t+1)
        let mut rx_from = vec![Vec::new(); n];
        let mut lost_from = vec![Vec::new(); n];
        for r in 0..n {
            let mut inbox = Vec::new();
            if self.cars[r].active {
                for (s, bytes) in sent.iter().enumerate() {
                    let Some(bytes) = bytes else { continue };
                    if s == r {
                        continue;
                    }
                    let d = vehicle::distance(&self.cars[s].vehicle, &self.cars[r].vehicle, &p);
                    let (su, ru) = (self.cars[s].vehicle.uid, self.cars[r].vehicle.uid);
                    if self.channel.delivered(t, su, ru, d, &mut self.rng) {
                        inbox.push(bytes.clone());
                        rx_from[r].push(su);
                    } else {
                        lost_from[r].push(su);
                    }
                }
            }
            self.cars[r].inbox = inbox;
        }
        // 3. motion
        for c in self.cars.iter_mut() {
            if c.active {
                let a = c.last.as_ref().map_or(0.0, |o| f64::from(o.accel));
                c.vehicle.advance(a, &p, dt);
            }
        }
        // cars that are done and 200 m down their outgoing arm leave the simulation
        for c in self.cars.iter_mut() {
            let out = f64::from(c.vehicle.route.path_length(p.lane_width_m) + p.car_length_m)
                + RETIRE_AFTER_M;
            if c.active && c.ctrl.phase() == Phase::Done && c.vehicle.x > out {
                c.active = false;
                c.retired = true;
            }
        }
        // 4. monitor and trace
        let vehicles: Vec<Vehicle> = self.cars.iter().map(|c| c.vehicle.clone()).collect();
        let active: Vec<bool> = self.cars.iter().map(|c| c.active).collect();
        let phases: Vec<Phase> = self.cars.iter().map(|c| c.ctrl.phase()).collect();
        self.monitor.on_slot(t, &vehicles, &active, &phases, &p);
        if let Some(trace) = self.trace.as_mut() {
            for (i, c) in self.cars.iter().enumerate() {
                let Some(out) = c.last.as_ref().filter(|_| c.active) else {
                    continue;
                };
                let (se, sa) = out
                    .tx
                    .as_ref()
                    .and_then(|b| Frame::decode(b).ok())
                    .map_or((false, false), |f| (f.enter.is_some(), f.ack.is_some()));
                trace.push(TraceRecord {
                    slot: t,
                    uid: c.vehicle.uid,
                    x: (c.vehicle.x * 1000.0).round() / 1000.0,
                    v: (c.vehicle.v * 1000.0).round() / 1000.0,
                    accel: out.accel,
                    phase: format!("{:?}", out.phase),
                    mode: mode_str(out.mode).into(),
                    light: format!("{:?}", out.light),
                    sent_enter: se,
                    sent_ack: sa,
                    tx_bytes: out.tx.as_ref().map_or(0, |b| b.len()),
                    rx_from: rx_from[i].clone(),
                    lost_from: lost_from[i].clone(),
                    events: out.events.iter().map(|e| format!("{e:?}")).collect(),
                });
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
        });
    }

    /// The recorded vector: header and records, or an error if a slot did not fit the format.
    pub fn take_vector(&mut self) -> Result<Vec<u8>, String> {
        let v = self.vector.take().ok_or("no vector was recorded")?;
        if v.overflow {
            return Err(format!(
                "a slot had more than {} detected cars or {} received frames",
                conformance::MAX_OTHERS,
                conformance::MAX_RX
            ));
        }
        let c = self.cars.get(v.car).ok_or("no such car")?;
        let header = conformance::VectorHeader {
            version: conformance::VECTOR_VERSION,
            uid: c.vehicle.uid,
            clane: c.vehicle.route.clane(),
            nlane: c.vehicle.route.nlane(),
            params: self.params,
            slots: v.count,
        };
        let mut buf = vec![0u8; 512];
        let n = conformance::encode_into(&header, &mut buf).map_err(|e| e.to_string())?;
        buf.truncate(n);
        buf.extend_from_slice(&v.records);
        Ok(buf)
    }

    /// Runs until every car is done or `max_slots`, then returns the report.
    pub fn run(mut self) -> (RunReport, Vec<TraceRecord>) {
        while self.slot < self.scenario.max_slots {
            self.step();
            if self.all_done() {
                break;
            }
        }
        let trace = self.trace.take().unwrap_or_default();
        (self.monitor.finish(), trace)
    }
}

impl VectorRecorder {
    fn push(
        &mut self,
        slot: u32,
        frame: &ftic_core::SensorFrame<'_>,
        rx: &[&[u8]],
        out: &SlotOutput,
    ) {
        let others = heapless::Vec::from_slice(frame.others);
        let mut rxv: heapless::Vec<
            heapless::Vec<u8, { ftic_core::MAX_FRAME }>,
            { conformance::MAX_RX },
        > = heapless::Vec::new();
        let mut fits = others.is_ok();
        for b in rx {
            match heapless::Vec::from_slice(b) {
                Ok(v) => fits &= rxv.push(v).is_ok(),
                Err(_) => fits = false,
            }
        }
        let (Ok(others), true) = (others, fits) else {
            self.overflow = true;
            return;
        };
        let rec = conformance::SlotRecord {
            slot,
            own: frame.own,
            front: frame.front,
            others,
            rx: rxv,
            tx: out.tx.clone(),
            accel_bits: out.accel.to_bits(),
            mode: out.mode,
            phase: out.phase,
        };
        let mut buf = [0u8; 1024];
        match conformance::encode_into(&rec, &mut buf) {
            Ok(n) => {
                self.records.extend_from_slice(&buf[..n]);
                self.count += 1;
            }
            Err(_) => self.overflow = true,
        }
    }
}

/// Runs a scenario, recording the conformance vector of car `index`, for at most `max_slots`.
pub fn vector(scenario: &Scenario, index: usize, max_slots: u32) -> Result<Vec<u8>, String> {
    let mut w = World::new(scenario, false).map_err(|e| e.to_string())?;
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
