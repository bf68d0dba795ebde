//! The safety and liveness monitor that runs on every simulation: collisions (two cars in one
//! subsection in the same slot), rear-end contacts on a lane, liveness (every car leaves the
//! intersection by the run's deadline), the longest V2V/SD mode inconsistency (paper Sec. IV-B:
//! at most 2F+2 slots), and per car `t_EN`, crossing delay against free flow and the deciding mode.

use crate::vehicle::Vehicle;
use ftic_core::controller::{Event, Phase};
use ftic_core::kinematics;
use ftic_core::{Mode, Params, Zone};
use serde::{Deserialize, Serialize};

/// Two cars found in one subsection.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Collision {
    /// First slot of the overlap.
    pub slot: u32,
    /// The two UIDs.
    pub uids: (u32, u32),
    /// Shared subsections as a bit mask (bit i = S(i+1)).
    pub subsections: u8,
}

/// Per-car results.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct CarReport {
    /// UID.
    pub uid: u32,
    /// Route as `H1R->H3L`.
    pub route: String,
    /// `t_EN` of the car's first completed round.
    pub t_en: Option<u32>,
    /// `t_EN` of every completed round.
    pub t_en_all: Vec<u32>,
    /// Mode that made the crossing decision: `"v2v"` or `"sd"`.
    pub mode: Option<String>,
    /// Slot in which the car had fully left the intersection.
    pub crossed_slot: Option<u32>,
    /// Crossing delay against free flow, seconds.
    pub delay_s: Option<f64>,
    /// ENTER rounds started.
    pub rounds: u16,
    /// Falls back to SD.
    pub fallbacks: u32,
    /// Largest failure counter `f` seen.
    pub max_f: u16,
    /// Slots in which the car was past the line without a permission.
    pub overshoots: u32,
}

/// The result of one run.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct RunReport {
    /// Scenario name.
    pub scenario: String,
    /// Seed.
    pub seed: u64,
    /// Slots simulated.
    pub slots: u32,
    /// Car-slots simulated (cars on the road, summed over slots): SUMO's vehicle-steps.
    pub car_slots: u64,
    /// Number of collisions.
    pub collisions: usize,
    /// Every collision.
    pub collision_list: Vec<Collision>,
    /// Rear-end contacts between cars on the same lane.
    pub rear_end: usize,
    /// Cars that had not left the intersection at the end of the run.
    pub liveness_violations: usize,
    /// Longest run of slots in which one car had fallen back to SD while another in its round
    /// still ran the ENTER algorithm.
    pub max_inconsistency_slots: u32,
    /// Per car.
    pub cars: Vec<CarReport>,
}

impl RunReport {
    /// True if the run had no collision and no liveness violation (the exit rule of `run`,
    /// `demo` and the sweeps).
    pub fn is_safe(&self) -> bool {
        self.collisions == 0 && self.liveness_violations == 0
    }
}

/// The summary `ftic-sim run` prints: the run's safety figures, then one row per car.
impl std::fmt::Display for RunReport {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        writeln!(
            f,
            "scenario {}  seed {}  slots {}\ncollisions {}  rear-end {}  liveness violations {}  longest V2V/SD inconsistency {} slots",
            self.scenario, self.seed, self.slots, self.collisions, self.rear_end, self.liveness_violations, self.max_inconsistency_slots
        )?;
        writeln!(
            f,
            "  uid  route        t_EN  rounds  mode  crossed  delay[s]  max f  fallbacks"
        )?;
        for c in &self.cars {
            let opt = |v: Option<u32>| v.map_or("-".to_string(), |x| x.to_string());
            writeln!(
                f,
                "  {:>3}  {:<11}  {:>4}  {:>6}  {:<4}  {:>7}  {:>8}  {:>5}  {:>9}",
                c.uid,
                c.route,
                opt(c.t_en),
                c.rounds,
                c.mode.as_deref().unwrap_or("-"),
                opt(c.crossed_slot),
                c.delay_s.map_or("-".to_string(), |d| format!("{d:.1}")),
                c.max_f,
                c.fallbacks
            )?;
        }
        Ok(())
    }
}

/// Slots a car needs in free flow (the cruise law, no stops) to leave the intersection.
pub fn free_flow_slots(distance_m: f64, speed: f64, clear_m: f64, p: &Params) -> u32 {
    let (mut x, mut v) = (-distance_m as f32, speed as f32);
    let dt = p.slot_s;
    for s in 1..1_000_000u32 {
        let a = kinematics::cruise_accel(v, p.cruise_speed, p.accel_max);
        let (nx, nv) = kinematics::advance(x, v, a, dt);
        x = nx;
        v = nv;
        if f64::from(x) >= clear_m {
            return s;
        }
    }
    u32::MAX
}

/// Accumulates a run's checks slot by slot.
#[derive(Clone, Debug, Default)]
pub struct Monitor {
    /// The report being built.
    pub report: RunReport,
    // per pair (i, j), i < j, at index i * n + j
    open_overlaps: Vec<bool>,
    open_rear: Vec<bool>,
    inconsistency: Vec<u32>,
    free_flow: Vec<u32>,
    arrival: Vec<u32>,
}

impl Monitor {
    /// A monitor for cars with the given reports, free-flow times and arrival slots.
    pub fn new(
        scenario: &str,
        seed: u64,
        cars: Vec<CarReport>,
        free_flow: Vec<u32>,
        arrival: Vec<u32>,
    ) -> Monitor {
        let n = cars.len();
        Monitor {
            report: RunReport {
                scenario: scenario.into(),
                seed,
                cars,
                ..Default::default()
            },
            free_flow,
            arrival,
            open_overlaps: vec![false; n * n],
            open_rear: vec![false; n * n],
            inconsistency: vec![0; n * n],
        }
    }

    /// Records one car's controller events of `slot`.
    pub fn on_events(&mut self, i: usize, events: &[Event]) {
        let Some(c) = self.report.cars.get_mut(i) else {
            return;
        };
        for e in events {
            match e {
                Event::MainCtrl { t_en, .. } => {
                    c.t_en.get_or_insert(*t_en);
                    c.t_en_all.push(*t_en);
                }
                Event::Commit(m) => {
                    c.mode.get_or_insert_with(|| match m {
                        Mode::V2v => "v2v".to_string(),
                        Mode::Sd => "sd".to_string(),
                    });
                }
                Event::RoundStarted { .. } => c.rounds += 1,
                Event::Fallback(_) => c.fallbacks += 1,
                Event::Failure { f } => c.max_f = c.max_f.max(*f),
                Event::Overshoot => c.overshoots += 1,
                _ => {}
            }
        }
    }

    /// Checks the physical state after the slot's motion. `active[i]` says whether car `i` is on
    /// the road; `phases[i]` is its controller's phase.
    pub fn on_slot(
        &mut self,
        slot: u32,
        cars: &[Vehicle],
        active: &[bool],
        phases: &[Phase],
        p: &Params,
    ) {
        self.report.slots = slot;
        self.report.car_slots += active.iter().filter(|&&a| a).count() as u64;
        let n = cars.len();
        for i in 0..n {
            let (Some(ci), Some(&ai)) = (cars.get(i), active.get(i)) else {
                continue;
            };
            if !ai {
                continue;
            }
            if ci.zone(p) == Zone::Exited {
                if let Some(r) = self.report.cars.get_mut(i) {
                    if r.crossed_slot.is_none() {
                        r.crossed_slot = Some(slot);
                        let took =
                            slot.saturating_sub(self.arrival.get(i).copied().unwrap_or(1)) + 1;
                        let ff = self.free_flow.get(i).copied().unwrap_or(took);
                        r.delay_s = Some(f64::from(took.saturating_sub(ff)) * f64::from(p.slot_s));
                    }
                }
            }
            for j in (i + 1)..n {
                let (Some(cj), Some(&aj)) = (cars.get(j), active.get(j)) else {
                    continue;
                };
                if !aj {
                    continue;
                }
                // collisions in S
                let shared = ci.occupied(p).intersection(cj.occupied(p));
                let k = i * n + j;
                let was = self.open_overlaps[k];
                if !shared.is_empty() && !was {
                    self.report.collision_list.push(Collision {
                        slot,
                        uids: (ci.uid, cj.uid),
                        subsections: shared.bits(),
                    });
                    self.report.collisions += 1;
                }
                self.open_overlaps[k] = !shared.is_empty();
                // rear-end on the same incoming lane, before the intersection
                let same_lane = ci.route.clane() == cj.route.clane() && ci.x <= 0.0 && cj.x <= 0.0;
                let overlap = same_lane && (ci.x - cj.x).abs() < f64::from(p.car_length_m);
                let was = self.open_rear[k];
                if overlap && !was {
                    self.report.rear_end += 1;
                }
                self.open_rear[k] = overlap;
                // V2V/SD inconsistency between two cars of the same round
                let (Some(&pi), Some(&pj)) = (phases.get(i), phases.get(j)) else {
                    continue;
                };
                let negotiating = |ph: Phase| matches!(ph, Phase::Enter | Phase::Ack);
                let incons = (pi == Phase::SdOnly && negotiating(pj))
                    || (pj == Phase::SdOnly && negotiating(pi));
                let run = &mut self.inconsistency[k];
                *run = if incons { *run + 1 } else { 0 };
                self.report.max_inconsistency_slots = self.report.max_inconsistency_slots.max(*run);
            }
        }
    }

    /// Closes the run: cars that never left violate liveness.
    pub fn finish(mut self) -> RunReport {
        self.report.liveness_violations = self
            .report
            .cars
            .iter()
            .filter(|c| c.crossed_slot.is_none())
            .count();
        self.report
    }
}
