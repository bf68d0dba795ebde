//! The safety and liveness monitor that runs on every simulation: collisions (two cars in one
//! subsection in the same slot), rear-end contacts on a lane, liveness (every car leaves the
//! intersection by the run's deadline), the longest V2V/SD mode inconsistency (paper Sec. IV-B:
//! at most 2F+2 slots), and per car `t_EN`, crossing delay against free flow and the deciding mode.

use crate::car::human::Driver as HumanDriver;
use crate::car::vehicle::Vehicle;
use crate::judge::agreement_monitor::AgreementMonitor;
pub use crate::judge::pair_checks::Collision;
use crate::judge::pair_checks::PairChecks;
pub use crate::judge::slot_view::SlotView;
use ftic_core::alg::mainctrl::Agreement;
use ftic_core::controller::Event;
use ftic_core::junction::kinematics;
use ftic_core::{Mode, Params, Zone};
use serde::{Deserialize, Serialize};
use std::fmt;

/// What decided a car's crossing, as reports name it (`"v2v"`, `"sd"`, or the model of a
/// human driver: `"constant"`, `"stop-go"`, `"gap"`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(into = "String", try_from = "String")]
pub enum Decided {
    /// Its controller's V2V round (MAINCTRL).
    V2v,
    /// Its controller's SD rule.
    Sd,
    /// Its human driver (a car without V2V), of this model.
    Human(HumanDriver),
}

impl Decided {
    /// Its name in reports and files.
    pub fn name(self) -> &'static str {
        match self {
            Decided::V2v => "v2v",
            Decided::Sd => "sd",
            Decided::Human(d) => d.name(),
        }
    }
}

impl From<Mode> for Decided {
    fn from(m: Mode) -> Decided {
        match m {
            Mode::V2v => Decided::V2v,
            Mode::Sd => Decided::Sd,
        }
    }
}

impl From<Decided> for String {
    fn from(d: Decided) -> String {
        d.name().to_string()
    }
}

impl TryFrom<String> for Decided {
    type Error = String;
    /// One of [`Decided::name`]'s names.
    fn try_from(s: String) -> Result<Decided, String> {
        match s.as_str() {
            "v2v" => Ok(Decided::V2v),
            "sd" => Ok(Decided::Sd),
            _ => HumanDriver::HUMANS
                .into_iter()
                .find(|d| d.name() == s)
                .map(Decided::Human)
                .ok_or_else(|| format!("unknown crossing mode `{s}`")),
        }
    }
}

impl fmt::Display for Decided {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// Per-car results.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CarReport {
    /// UID.
    pub uid: u32,
    /// Its movement by its lanes' names, `FROM->TO` (on the paper's cross the route, as
    /// `H1R->H3L`).
    pub route: String,
    /// `t_EN` of the car's first completed round.
    pub t_en: Option<u32>,
    /// `t_EN` of every completed round.
    pub t_en_all: Vec<u32>,
    /// What made the crossing decision (`"v2v"`, `"sd"`, or a human driver's model in files).
    pub mode: Option<Decided>,
    /// Slot in which the car had fully left the intersection.
    pub crossed_slot: Option<u32>,
    /// Crossing delay against free flow, seconds.
    pub delay_s: Option<f64>,
    /// Slot in which the car left the simulated area, 200 m down its outgoing arm
    /// ([`crate::world::RETIRE_AFTER_M`], where SUMO's routes end too).
    #[serde(default)]
    pub retired_slot: Option<u32>,
    /// ENTER rounds started.
    pub rounds: u16,
    /// Falls back to SD.
    pub fallbacks: u32,
    /// Largest failure counter `f` seen.
    pub max_f: u16,
    /// Slots in which the car was past the line without a permission.
    pub overshoots: u32,
}

impl CarReport {
    /// The report of car `uid` on movement `route` (`FROM->TO`) before its run: nothing
    /// decided, counted or crossed.
    pub fn new(uid: u32, route: String) -> CarReport {
        CarReport {
            uid,
            route,
            t_en: None,
            t_en_all: Vec::new(),
            mode: None,
            crossed_slot: None,
            delay_s: None,
            retired_slot: None,
            rounds: 0,
            fallbacks: 0,
            max_f: 0,
            overshoots: 0,
        }
    }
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
    /// Pairs of cars that concluded one round on different agreements
    /// ([`crate::judge::agreement_monitor`]).
    #[serde(default)]
    pub disagreements: usize,
    /// Longest run of slots in which one car had fallen back to SD while another in its round
    /// still ran the ENTER algorithm.
    pub max_inconsistency_slots: u32,
    /// Per car.
    pub cars: Vec<CarReport>,
}

impl RunReport {
    /// True if the run had no collision, no rear-end contact, no liveness violation and no
    /// disagreement (the exit rule of `run`, `demo` and the sweeps).
    pub fn is_safe(&self) -> bool {
        self.collisions == 0
            && self.rear_end == 0
            && self.liveness_violations == 0
            && self.disagreements == 0
    }
}

/// The summary `ftic-sim run` prints: the run's safety figures, then one row per car.
impl fmt::Display for RunReport {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        writeln!(
            f,
            "scenario {}  seed {}  slots {}\ncollisions {}  rear-end {}  liveness violations {}  disagreements {}  longest V2V/SD inconsistency {} slots",
            self.scenario, self.seed, self.slots, self.collisions, self.rear_end, self.liveness_violations, self.disagreements, self.max_inconsistency_slots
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
                c.route.to_string(),
                opt(c.t_en),
                c.rounds,
                c.mode.map_or("-", Decided::name),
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
    let dt = p.paper.slot_s;
    for s in 1..1_000_000u32 {
        let a = kinematics::cruise_accel(v, p.vehicle.cruise_speed, p.vehicle.accel_max);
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
    pairs: PairChecks,
    free_flow: Vec<u32>,
    arrival: Vec<u32>,
    agreements: AgreementMonitor,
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
            agreements: AgreementMonitor::new(n),
            pairs: PairChecks::default(),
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
                    c.mode.get_or_insert(Decided::from(*m));
                }
                Event::RoundStarted { .. } => c.rounds += 1,
                Event::Fallback(_) => c.fallbacks += 1,
                Event::Failure { f } => c.max_f = c.max_f.max(*f),
                Event::Overshoot => c.overshoots += 1,
                _ => {}
            }
        }
    }

    /// Car `i` left the simulated area in `slot` (the first call counts).
    pub fn on_retired(&mut self, i: usize, slot: u32) {
        if let Some(c) = self.report.cars.get_mut(i) {
            c.retired_slot.get_or_insert(slot);
        }
    }

    /// Car `i` (UID `uid`) concluded a round with agreement `a` ([`AgreementMonitor`]).
    pub fn on_agreement(&mut self, i: usize, uid: u32, a: &Agreement) {
        self.agreements.on_agreement(i, uid, a);
        self.report.disagreements = self.agreements.disagreements;
    }

    /// Checks the slot's motion. `active[i]` says whether car `i` is on the road, `motion[i]` is
    /// how it moved during the slot (ending where `cars[i]` is now) and `phases[i]` is its
    /// controller's phase. Collisions and rear-end contacts are found over the continuous motion
    /// ([`crate::car::motion`]), not only at slot ends, so no speed or slot length hides an overlap.
    pub fn on_slot(&mut self, slot: u32, world: SlotView<'_>, p: &Params) {
        self.report.slots = slot;
        self.report.car_slots += world.on_road.len() as u64;
        for &i in world.on_road {
            self.record_crossing(i, slot, &world.cars[i], p);
        }
        self.pairs.on_slot(slot, &world, p);
    }

    fn record_crossing(&mut self, i: usize, slot: u32, c: &Vehicle, p: &Params) {
        if c.zone(p) != Zone::Exited {
            return;
        }
        let Some(r) = self.report.cars.get_mut(i) else {
            return;
        };
        if r.crossed_slot.is_none() {
            r.crossed_slot = Some(slot);
            let took = slot.saturating_sub(self.arrival.get(i).copied().unwrap_or(1)) + 1;
            let ff = self.free_flow.get(i).copied().unwrap_or(took);
            r.delay_s = Some(f64::from(took.saturating_sub(ff)) * f64::from(p.paper.slot_s));
        }
    }

    /// Closes the run: cars that never left violate liveness.
    pub fn finish(mut self) -> RunReport {
        let found = self.pairs.findings();
        self.report.collision_list.clone_from(&found.collisions);
        self.report.collisions = found.collisions.len();
        self.report.rear_end = found.rear_end;
        self.report.max_inconsistency_slots = found.max_inconsistency_slots;
        self.report.liveness_violations = self
            .report
            .cars
            .iter()
            .filter(|c| c.crossed_slot.is_none())
            .count();
        self.report
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::car::motion::SlotMotion;
    use crate::car::way::Way;
    use ftic_core::controller::Phase;
    use ftic_core::junction::geometry::Turn;
    use ftic_core::junction::model::Junction;
    use ftic_core::Arm;
    use ftic_core::{Light, Route};

    fn car(uid: u32, arm: Arm, turn: Turn, x0: f64, v0: f64) -> (Vehicle, SlotMotion) {
        let m = SlotMotion {
            x0,
            v0,
            a: 0.0,
            dt: 0.1,
        };
        let v = Vehicle {
            uid,
            way: Way::on_cross(Route::with_turn(arm, turn), 3.5),
            x: m.end(),
            v: v0,
            a: 0.0,
            light: Light::Off,
        };
        (v, m)
    }

    fn run_one(cars: &[(Vehicle, SlotMotion)]) -> RunReport {
        let p = Params::default();
        let n = cars.len();
        let reports = (0..n)
            .map(|i| CarReport::new(i as u32, "H1R->H3L".into()))
            .collect();
        let junction = ftic_core::junction::model::Junction::four_arm_cross(3.5).unwrap();
        let mut m = Monitor::new("t", 1, reports, vec![1; n], vec![1; n]);
        let vehicles: Vec<Vehicle> = cars.iter().map(|c| c.0.clone()).collect();
        let motion: Vec<SlotMotion> = cars.iter().map(|c| c.1).collect();
        let view = SlotView {
            cars: &vehicles,
            motion: &motion,
            on_road: &(0..n).collect::<Vec<_>>(),
            phases: &vec![Phase::SdOnly; n],
            junction: &junction,
            plane: &crate::junction::plane::Plane::Cross,
        };
        m.on_slot(1, view, &p);
        m.finish()
    }

    /// Two cars at 300 m/s on crossing routes pass through their shared subsection within one
    /// slot and are both out of the intersection at its end: a slot-end monitor sees nothing.
    #[test]
    fn a_collision_between_slot_ends_is_caught() {
        let a = car(1, Arm::A1, Turn::Straight, -10.0, 300.0);
        let b = car(2, Arm::A2, Turn::Straight, -10.0, 300.0);
        let p = Params::default();
        let j = Junction::four_arm_cross(3.5).unwrap();
        assert!(a
            .0
            .occupied(&j, &p)
            .intersection(b.0.occupied(&j, &p))
            .is_empty());
        let r = run_one(&[a.clone(), b]);
        assert_eq!(r.collisions, 1, "{r:?}");
        assert!(!r.is_safe());
        // the same cars a tenth of a second apart do not meet
        let b_late = car(2, Arm::A2, Turn::Straight, -40.0, 300.0);
        assert_eq!(run_one(&[a, b_late]).collisions, 0);
    }

    /// Two cars of one route inside the intersection 2.7 m apart (both in S1) at 2 m/s:
    /// neither a collision nor a contact (the zone check is for conflicting movements); a follower
    /// that drives into its leader inside is a rear-end contact, not a subsection collision; two
    /// cars of crossing routes in their shared subsection are a collision without touching.
    #[test]
    fn cars_of_one_path_inside_are_checked_by_contact_and_crossing_ones_by_zone() {
        // fronts at 7.5 m and 0.3 m at the slot's end: both bodies in S1, 2.7 m apart
        let lead = car(1, Arm::A1, Turn::Left, 7.3, 2.0);
        let close = car(2, Arm::A1, Turn::Left, 0.1, 2.0);
        let p = Params::default();
        let j = Junction::four_arm_cross(3.5).unwrap();
        assert!(!lead
            .0
            .occupied(&j, &p)
            .intersection(close.0.occupied(&j, &p))
            .is_empty());
        let r = run_one(&[lead.clone(), close]);
        assert_eq!((r.collisions, r.rear_end), (0, 0), "{r:?}");
        let into = car(2, Arm::A1, Turn::Left, 2.0, 40.0);
        let r = run_one(&[lead.clone(), into]);
        assert_eq!((r.collisions, r.rear_end), (0, 1), "{r:?}");
        // arm 2 straight shares S2 with arm 1's left turn: one car each side of S2's diagonal
        let crossing = car(2, Arm::A2, Turn::Straight, 4.0, 2.0);
        let r = run_one(&[lead, crossing]);
        assert_eq!(r.collisions, 1, "{r:?}");
    }

    /// A fast follower that drives through its leader within one slot (ending ahead of it) is a
    /// rear-end contact, and so is a contact on the outgoing lane.
    #[test]
    fn rear_end_contacts_between_slot_ends_and_after_the_exit_are_caught() {
        let lead = car(1, Arm::A1, Turn::Straight, -50.0, 0.0);
        let fast = car(2, Arm::A1, Turn::Straight, -70.0, 300.0);
        assert!(fast.0.x > lead.0.x + 4.5);
        assert_eq!(run_one(&[lead.clone(), fast]).rear_end, 1);
        let slow = car(2, Arm::A1, Turn::Straight, -70.0, 10.0);
        assert_eq!(run_one(&[lead, slow]).rear_end, 0);
        // two cars from different arms onto the same outgoing lane (A3), 2 m apart
        let out1 = car(1, Arm::A1, Turn::Straight, 30.0, 10.0);
        let out2 = car(2, Arm::A2, Turn::Right, 21.0 + 3.5, 10.0);
        let r = run_one(&[out1, out2]);
        assert_eq!(r.rear_end, 1, "{r:?}");
        assert!(!r.is_safe());
    }
}
