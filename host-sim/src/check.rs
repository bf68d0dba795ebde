//! Exhaustive protocol check (`ftic-sim check`): every receive-omission pattern up to a horizon,
//! explored breadth-first over the real `ftic-core` controllers with state deduplication.
//!
//! Cars start far from the intersection (the physics cannot interfere) and all switch to V2V in
//! slot 1. In every slot up to the horizon, every combination of losses is explored: per
//! receiver (a receiver loses all frames of the slot) or per link (each sender→receiver frame
//! separately). After the horizon the channel is perfect and the run continues until every car
//! has initiated MAINCTRL or fallen back. Two branches that reach the same protocol state in the
//! same slot are merged (the key covers every car's phase, ENTER state, failure counter, held
//! set, last `MSGACK`, outcome, the frames in flight and the running inconsistency lengths).
//!
//! Checked on every path:
//! * agreement: every car that initiates MAINCTRL holds the same set in the same order;
//! * no two conflicting cars both proceed within `τ_TH` of each other;
//! * every car decides or falls back within `2F + 4` slots of its first `MSGENTER`;
//! * a car that fell back and a car still negotiating coexist for at most `2F + 2` slots.

#![allow(clippy::needless_range_loop)] // parallel per-car arrays read clearer by index

use ftic_core::controller::{Event, Phase};
use ftic_core::enter::RoundState;
use ftic_core::mainctrl::Agreement;
use ftic_core::{Controller, DetectedCar, OwnMeasurement, Params, Route, SensorFrame, Zone};
use std::collections::HashMap;
use std::fmt;

/// How losses are enumerated per slot.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LossModel {
    /// One bit per receiver: it loses every frame of the slot or none.
    PerReceiver,
    /// One bit per ordered pair of cars.
    PerLink,
}

/// One configuration to explore.
#[derive(Clone, Debug)]
pub struct CheckCase {
    /// Name for the report.
    pub name: String,
    /// Routes of the cars (UIDs are 1..=n); car `i` starts `140 + 10 i` m out at 12 m/s.
    pub routes: Vec<Route>,
    /// `F`.
    pub max_failures: u16,
    /// [`Params::ack_linger`].
    pub ack_linger: bool,
    /// Last slot in which losses are explored.
    pub horizon: u32,
    /// Loss enumeration.
    pub loss: LossModel,
}

/// What one case gave.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct CheckReport {
    /// Case name.
    pub name: String,
    /// Distinct states explored (summed over slots).
    pub states: u64,
    /// Transitions explored (state × loss pattern).
    pub transitions: u64,
    /// Loss patterns the explored transitions stand for (`2^(bits·horizon)`), as a float.
    pub patterns: f64,
    /// Largest `t_EN` found.
    pub max_t_en: u32,
    /// Largest V2V/SD inconsistency found, slots.
    pub max_inconsistency: u32,
    /// Violations (first few described).
    pub violations: Vec<String>,
    /// Number of violations.
    pub violation_count: u64,
}

impl fmt::Display for CheckReport {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{:<34} states {:>9}  transitions {:>10}  patterns {:>9.3e}  max t_EN {:>3}  max inconsistency {:>3}  violations {}",
            self.name, self.states, self.transitions, self.patterns, self.max_t_en, self.max_inconsistency, self.violation_count
        )?;
        for v in &self.violations {
            write!(f, "\n    {v}")?;
        }
        Ok(())
    }
}

#[derive(Clone)]
struct Node {
    cars: Vec<Controller<4>>,
    inbox: Vec<Vec<Vec<u8>>>,
    outcome: Vec<Option<u32>>, // Some(t_en) or Some(0) for fallback
    start: Vec<u32>,
    incons: Vec<u32>,
}

#[derive(Clone, PartialEq, Eq, Hash)]
struct Key {
    per_car: Vec<(u8, u8, u16, u8, u8, u32)>,
    inbox: Vec<u32>,
    incons: Vec<u32>,
}

fn phase_code(p: Phase) -> u8 {
    p as u8
}

fn key(n: &Node) -> Key {
    let per_car = n
        .cars
        .iter()
        .zip(&n.outcome)
        .map(|(c, o)| {
            let (st, f, held, sent) = c.round().map_or((9, 0, 0, 0), |r| {
                (
                    match r.state() {
                        RoundState::Enter => 0,
                        RoundState::Ack => 1,
                    },
                    r.failures(),
                    r.held().bits(),
                    r.sent_ack().map_or(0x80, |m| m.bits()),
                )
            });
            (
                phase_code(c.phase()),
                st,
                f,
                held,
                sent,
                o.unwrap_or(u32::MAX),
            )
        })
        .collect();
    // which senders' frames are in each inbox (contents follow from the senders' states)
    let inbox = n
        .inbox
        .iter()
        .map(|frames| {
            frames
                .iter()
                .filter_map(|b| ftic_core::Frame::decode(b).ok())
                .fold(0u32, |m, f| m | (1 << (f.sender & 31)))
        })
        .collect();
    Key {
        per_car,
        inbox,
        incons: n.incons.clone(),
    }
}

fn position(i: usize, slot: u32) -> f32 {
    -(140.0 + 10.0 * i as f32) + 12.0 * 0.1 * slot as f32
}

/// Exact sensors for car `i` of `cars` in `slot`: car `j` is `140 + 10 j` m out at 12 m/s, every
/// other car detected with its current light. The harness of the exhaustive check, the Monte
/// Carlo and the workspace tests.
pub fn frame_for<const N: usize>(
    i: usize,
    slot: u32,
    cars: &[Controller<N>],
) -> (OwnMeasurement, Vec<DetectedCar>) {
    let own = OwnMeasurement {
        position: position(i, slot),
        velocity: Some(12.0),
        acceleration: Some(0.0),
    };
    let others = cars
        .iter()
        .enumerate()
        .filter(|(j, _)| *j != i)
        .map(|(j, c)| DetectedCar {
            track: j as u16,
            arm: c.route().clane(),
            distance_m: -position(j, slot),
            speed: 12.0,
            zone: Zone::Approaching,
            light: c.phase().light(),
        })
        .collect();
    (own, others)
}

/// Explores one case exhaustively.
pub fn check(case: &CheckCase) -> CheckReport {
    let n = case.routes.len();
    let params = Params {
        max_failures: case.max_failures,
        ack_linger: case.ack_linger,
        ..Params::default()
    };
    let f = u32::from(case.max_failures);
    let cars: Vec<Controller<4>> = case
        .routes
        .iter()
        .enumerate()
        .filter_map(|(i, r)| Controller::new(i as u32 + 1, *r, params).ok())
        .collect();
    let mut report = CheckReport {
        name: case.name.clone(),
        ..Default::default()
    };
    let bits = match case.loss {
        LossModel::PerReceiver => n,
        LossModel::PerLink => n * (n - 1),
    };
    report.patterns = 2f64.powf((bits as u32 * case.horizon) as f64);
    let mut frontier: HashMap<Key, Node> = HashMap::new();
    let root = Node {
        cars,
        inbox: vec![Vec::new(); n],
        outcome: vec![None; n],
        start: vec![0; n],
        incons: vec![0; n * n],
    };
    frontier.insert(key(&root), root);
    let end = case.horizon + 2 * f + 8;
    let violate = |report: &mut CheckReport, msg: String| {
        report.violation_count += 1;
        if report.violations.len() < 5 {
            report.violations.push(msg);
        }
    };
    for slot in 1..=end {
        let mut next: HashMap<Key, Node> = HashMap::new();
        report.states += frontier.len() as u64;
        for node in frontier.into_values() {
            // every car steps (deterministic)
            let mut node = node;
            let mut sent: Vec<Option<Vec<u8>>> = vec![None; n];
            let snapshot = node.cars.clone();
            for i in 0..n {
                let (own, others) = frame_for(i, slot, &snapshot);
                let frame = SensorFrame {
                    own,
                    front: None,
                    others: &others,
                };
                let rx: Vec<&[u8]> = node.inbox[i].iter().map(|b| b.as_slice()).collect();
                let out = node.cars[i].step(slot, &frame, &rx);
                sent[i] = out.tx.as_ref().map(|b| b.to_vec());
                for e in &out.events {
                    match e {
                        Event::RoundStarted { .. } if node.start[i] == 0 => node.start[i] = slot,
                        Event::MainCtrl { t_en, .. } => {
                            node.outcome[i] = Some(*t_en);
                            report.max_t_en = report.max_t_en.max(*t_en);
                        }
                        Event::Fallback(_) => node.outcome[i] = Some(0),
                        _ => {}
                    }
                }
            }
            // checks on this state
            let agreements: Vec<(usize, &Agreement)> = (0..n)
                .filter(|&i| matches!(node.outcome[i], Some(t) if t > 0))
                .filter_map(|i| node.cars[i].agreement().map(|a| (i, a)))
                .collect();
            if let Some((i0, a0)) = agreements.first() {
                for (i, a) in &agreements {
                    if a != a0 {
                        violate(
                            &mut report,
                            format!(
                                "slot {slot}: agreement broken between car {} and car {}",
                                i0 + 1,
                                i + 1
                            ),
                        );
                    }
                }
            }
            for x in 0..n {
                for y in (x + 1)..n {
                    let (dx, dy) = (node.cars[x].decision(), node.cars[y].decision());
                    if let (Some(dx), Some(dy), Some((_, a))) = (dx, dy, agreements.first()) {
                        let tx = a
                            .order
                            .get(usize::from(dx.rank))
                            .map(|m| m.tau_mti)
                            .unwrap_or(0.0);
                        let ty = a
                            .order
                            .get(usize::from(dy.rank))
                            .map(|m| m.tau_mti)
                            .unwrap_or(0.0);
                        if dx.proceed
                            && dy.proceed
                            && case.routes[x].conflicts(case.routes[y])
                            && (tx - ty).abs() <= params.tau_th_s
                        {
                            violate(
                                &mut report,
                                format!(
                                    "slot {slot}: conflicting cars {} and {} both proceed",
                                    x + 1,
                                    y + 1
                                ),
                            );
                        }
                    }
                    let neg = |p: Phase| matches!(p, Phase::Enter | Phase::Ack);
                    let (px, py) = (node.cars[x].phase(), node.cars[y].phase());
                    let inc = (px == Phase::SdOnly && neg(py)) || (py == Phase::SdOnly && neg(px));
                    let run = &mut node.incons[x * n + y];
                    *run = if inc { *run + 1 } else { 0 };
                    report.max_inconsistency = report.max_inconsistency.max(*run);
                    if *run > 2 * f + 2 {
                        violate(
                            &mut report,
                            format!(
                                "slot {slot}: cars {} and {} disagree on V2V/SD for {} slots",
                                x + 1,
                                y + 1,
                                *run
                            ),
                        );
                    }
                }
            }
            for i in 0..n {
                if node.outcome[i].is_none()
                    && node.start[i] > 0
                    && slot >= node.start[i] + 2 * f + 4
                {
                    violate(
                        &mut report,
                        format!("slot {slot}: car {} neither decided nor fell back", i + 1),
                    );
                }
            }
            // the air: every loss pattern up to the horizon, none after
            let patterns: u64 = if slot <= case.horizon { 1 << bits } else { 1 };
            for pat in 0..patterns {
                let mut child = node.clone();
                let mut bit = 0;
                for r in 0..n {
                    child.inbox[r].clear();
                    let lose_all = case.loss == LossModel::PerReceiver && pat & (1 << r) != 0;
                    for s in 0..n {
                        if s == r {
                            continue;
                        }
                        let lost = match case.loss {
                            LossModel::PerReceiver => lose_all,
                            LossModel::PerLink => {
                                let l = pat & (1 << bit) != 0;
                                bit += 1;
                                l
                            }
                        };
                        if let (false, Some(b)) = (lost, &sent[s]) {
                            child.inbox[r].push(b.clone());
                        }
                    }
                }
                report.transitions += 1;
                next.entry(key(&child)).or_insert(child);
            }
        }
        frontier = next;
    }
    // liveness: after the lossy horizon everybody has decided or fallen back
    for node in frontier.values() {
        for i in 0..n {
            if node.outcome[i].is_none() {
                violate(&mut report, format!("car {} never decided", i + 1));
            }
        }
    }
    report
}

/// The worst `t_EN` of a single burst of `len` lost slots at one car (the other loses nothing)
/// starting in slot `start`, two cars on crossing routes; `None` if the cars fall back.
pub fn single_burst_t_en(start: u32, len: u32, max_failures: u16, ack_linger: bool) -> Option<u32> {
    let routes = [
        Route::from_lane_numbers(1, 3).ok()?,
        Route::from_lane_numbers(2, 4).ok()?,
    ];
    let params = Params {
        max_failures,
        ack_linger,
        ..Params::default()
    };
    let mut cars: Vec<Controller<4>> = routes
        .iter()
        .enumerate()
        .filter_map(|(i, r)| Controller::new(i as u32 + 1, *r, params).ok())
        .collect();
    let mut inbox: Vec<Vec<Vec<u8>>> = vec![Vec::new(); 2];
    let mut t_en = [None, None];
    for slot in 1..=(start + len + 4 * u32::from(max_failures) + 10) {
        let snapshot = cars.clone();
        let mut sent: [Option<Vec<u8>>; 2] = [None, None];
        for i in 0..2 {
            let (own, others) = frame_for(i, slot, &snapshot);
            let rx: Vec<&[u8]> = inbox[i].iter().map(|b| b.as_slice()).collect();
            let out = cars[i].step(
                slot,
                &SensorFrame {
                    own,
                    front: None,
                    others: &others,
                },
                &rx,
            );
            sent[i] = out.tx.map(|b| b.to_vec());
            for e in &out.events {
                match e {
                    Event::MainCtrl { t_en: t, .. } => t_en[i] = Some(*t),
                    Event::Fallback(_) => return None,
                    _ => {}
                }
            }
        }
        if let [Some(a), Some(b)] = t_en {
            return Some(a.max(b));
        }
        for r in 0..2 {
            inbox[r].clear();
            let lost = r == 1 && slot >= start && slot < start + len;
            if let (false, Some(b)) = (lost, &sent[1 - r]) {
                inbox[r].push(b.clone());
            }
        }
    }
    None
}

/// The standard set of cases: 2 and 3 cars, conflicting and not, per receiver and per link.
pub fn standard_cases(
    max_failures: u16,
    ack_linger: bool,
    horizon2: u32,
    horizon3: u32,
) -> Vec<CheckCase> {
    let r = |c, n| {
        Route::from_lane_numbers(c, n).unwrap_or(Route::with_turn(
            ftic_core::Arm::A1,
            ftic_core::geometry::Turn::Right,
        ))
    };
    let case = |name: &str, routes: Vec<Route>, horizon, loss| CheckCase {
        name: name.into(),
        routes,
        max_failures,
        ack_linger,
        horizon,
        loss,
    };
    vec![
        case(
            "2 cars, conflicting, per receiver",
            vec![r(1, 3), r(2, 4)],
            horizon2,
            LossModel::PerReceiver,
        ),
        case(
            "2 cars, no conflict, per receiver",
            vec![r(1, 2), r(2, 3)],
            horizon2,
            LossModel::PerReceiver,
        ),
        case(
            "2 cars, conflicting, per link",
            vec![r(1, 3), r(2, 4)],
            horizon2,
            LossModel::PerLink,
        ),
        case(
            "3 cars, conflicting, per receiver",
            vec![r(1, 3), r(2, 4), r(3, 1)],
            horizon3 + 2,
            LossModel::PerReceiver,
        ),
        case(
            "3 cars, mixed, per link",
            vec![r(1, 3), r(2, 3), r(4, 1)],
            horizon3,
            LossModel::PerLink,
        ),
    ]
}

/// The physical side of the exhaustive check: two cars on crossing routes, 140 m and 150 m out,
/// every per-receiver loss pattern of slots `1..=horizon` (`4^horizon` runs of the full
/// simulator with noisy sensors), then a perfect channel. Every run must end with no two cars in
/// one subsection and both cars across (liveness once the loss stops), whatever mix of V2V and
/// SD decided. Returns (runs, collisions, liveness violations, runs that ended in V2V for both).
pub fn physical(horizon: u32, max_failures: u16, ack_linger: bool) -> (u64, usize, usize, u64) {
    use crate::radio::Burst;
    use crate::scenario::Scenario;
    let bits = 2 * horizon;
    let mut totals = (0u64, 0usize, 0usize, 0u64);
    for pat in 0..(1u64 << bits) {
        let mut bursts = Vec::new();
        for slot in 0..horizon {
            for car in 0..2u32 {
                if pat & (1 << (2 * slot + car)) != 0 {
                    bursts.push(Burst {
                        car: car + 1,
                        first_slot: slot + 1,
                        len: 1,
                        from: None,
                    });
                }
            }
        }
        let mut s = Scenario {
            seed: pat,
            max_slots: 1200,
            ..Scenario::two_cars(&format!("physical-{pat}"), bursts, max_failures)
        };
        s.params.ack_linger = Some(ack_linger);
        let Ok((r, _)) = crate::world::run(&s, false) else {
            totals.2 += 2;
            continue;
        };
        totals.0 += 1;
        totals.1 += r.collisions;
        totals.2 += r.liveness_violations;
        totals.3 += u64::from(r.cars.iter().all(|c| !c.t_en_all.is_empty()));
    }
    totals
}
