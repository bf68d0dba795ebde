//! Exhaustive protocol check (`ftic-sim check`): every receive-omission pattern up to a horizon,
//! explored breadth-first over the real `ftic-core` controllers with state deduplication.
//!
//! Cars start far from the intersection (the physics cannot interfere) and all switch to V2V in
//! slot 1. In every slot up to the horizon, every combination of losses is explored: per
//! receiver (a receiver loses all frames of the slot) or per link (each sender→receiver frame
//! separately). After the horizon the channel is perfect and the run continues until every car
//! has initiated MAINCTRL or fallen back. Two branches that reach the same protocol state in the
//! same slot are merged: the key is every car's protocol digest
//! ([`ftic_core::Controller::write_digest`]: everything that can influence its future, the ACK
//! linger, COND3 latch and EXIT wait included), the frames in flight, and the checker's own
//! outcome and inconsistency counters; so merging is sound whatever slot a car starts in.
//!
//! With an adversary ([`CheckCase::adversary`], [`crate::air::adversary`]), every slot up to the
//! horizon also explores, on top of every loss pattern, no injection or one forged frame of each
//! class put ahead of one receiver's genuine frames, up to a budget of frames per path.
//!
//! Checked on every path:
//! * agreement: every car that initiates MAINCTRL holds the same set in the same order;
//! * no two conflicting cars both proceed within `τ_TH` of each other;
//! * every car decides or falls back within `2F + 4` slots of its first `MSGENTER`;
//! * a car that fell back and a car still negotiating coexist for at most `2F + 2` slots.

#![allow(clippy::needless_range_loop)] // parallel per-car arrays read clearer by index

pub mod channel;
pub mod clock;
pub mod follow;
pub mod grid;
pub mod holding;
pub mod junction;
pub mod map;
pub mod mixed;
pub mod parts;
pub mod pipeline;
pub mod route;
pub mod sensor;
pub mod sight;

use crate::air::adversary::{forgeries, AttackClass, Overheard};
use crate::check::grid::{Grid, GridReport};
use crate::world::lockstep::{two_car_round, Lockstep, StateBytes};
use ftic_core::alg::mainctrl::Agreement;
use ftic_core::controller::{Event, Phase};
use ftic_core::junction::model::{Junction, MovementId};
use ftic_core::{Params, Route, SlotOutput};
use rayon::prelude::*;
use std::collections::HashMap;
use std::fmt;
use std::sync::Arc;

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
    /// The cars (UIDs are 1..=n); car `i` starts `140 + 10 i` m out at 12 m/s.
    pub cars: CaseCars,
    /// The cars' parameters (`F` small, so that the horizon covers bursts longer than it).
    pub params: Params,
    /// Last slot in which losses are explored.
    pub horizon: u32,
    /// Loss enumeration.
    pub loss: LossModel,
    /// An adversary injecting frames on top of the losses, if any.
    pub adversary: Option<AdversarySpec>,
}

/// The cars of a [`CheckCase`]: their movements of one junction of the model.
#[derive(Clone, Debug)]
pub enum CaseCars {
    /// Routes of the paper's cross: movements of [`Junction::four_arm_cross`] with the cars' lane
    /// width (route `i` is movement `i`).
    Cross(Vec<Route>),
    /// Movements of a junction of the model.
    On(Arc<Junction>, Vec<MovementId>),
}

impl CaseCars {
    /// Number of cars.
    pub fn len(&self) -> usize {
        match self {
            CaseCars::Cross(r) => r.len(),
            CaseCars::On(_, m) => m.len(),
        }
    }

    /// True without cars.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The junction and the cars' movements, for cars with `params`.
    fn resolve(&self, params: &Params) -> Result<(Arc<Junction>, Vec<MovementId>), String> {
        match self {
            CaseCars::Cross(routes) => {
                let j = Junction::four_arm_cross(params.vehicle.lane_width_m)
                    .map_err(|e| e.to_string())?;
                let m = routes
                    .iter()
                    .map(|&r| ftic_core::junction::cross::movement(r));
                Ok((Arc::new(j), m.collect()))
            }
            CaseCars::On(j, m) => Ok((Arc::clone(j), m.clone())),
        }
    }
}

/// The adversary of a [`CheckCase`]: which classes it may inject and how many frames per path.
#[derive(Clone, Debug, PartialEq)]
pub struct AdversarySpec {
    /// The classes explored.
    pub classes: Vec<AttackClass>,
    /// Most frames injected on one path.
    pub budget: u8,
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
    cars: Lockstep<4>,
    outcome: Vec<Option<u32>>, // Some(t_en) or Some(0) for fallback
    start: Vec<u32>,
    incons: Vec<u32>,
    /// Frames the adversary may still inject on this path.
    budget: u8,
    /// What the adversary can replay.
    overheard: Overheard,
}

/// The deduplication key: every car's protocol digest and inbox ([`Lockstep::write_digest`]),
/// plus what the checker itself carries forward (outcomes, running inconsistency lengths).
fn key(n: &Node) -> StateBytes {
    use std::hash::Hasher;
    let mut k = StateBytes::default();
    n.cars.write_digest(&mut k);
    for o in &n.outcome {
        k.write_u32(o.unwrap_or(u32::MAX));
    }
    for i in &n.incons {
        k.write_u32(*i);
    }
    k.write_u8(n.budget);
    n.overheard.write_digest(&mut k);
    k
}

/// The children of `node` after its step: every loss pattern, and on top of each (with budget
/// left) every single forged frame the adversary can put ahead of one receiver's inbox.
fn children(case: &CheckCase, node: &Node, outs: &[SlotOutput], slot: u32) -> Vec<Node> {
    let n = case.cars.len();
    let bits = match case.loss {
        LossModel::PerReceiver => n,
        LossModel::PerLink => n * (n - 1),
    };
    let lossy = slot <= case.horizon;
    let patterns: u64 = if lossy { 1 << bits } else { 1 };
    let now: Vec<Option<Vec<u8>>> = outs
        .iter()
        .map(|o| o.tx_bytes().map(|b| b.to_vec()))
        .collect();
    let heard = node.overheard.heard(slot, &now);
    let mut menu: Vec<(usize, Vec<u8>)> = Vec::new();
    if let Some(adv) = case.adversary.as_ref().filter(|_| lossy && node.budget > 0) {
        for r in 0..n {
            for class in &adv.classes {
                menu.extend(forgeries(&heard, r, *class).into_iter().map(|b| (r, b)));
            }
        }
    }
    let mut out = Vec::new();
    for pat in 0..patterns {
        let mut child = node.clone();
        child
            .cars
            .deliver(outs, |s, r| lossy && lost(case.loss, pat, n, s, r));
        child.overheard.remember(&now);
        for (r, bytes) in &menu {
            let mut forged = child.clone();
            forged.cars.inbox[*r].insert(0, bytes.clone());
            forged.budget -= 1;
            out.push(forged);
        }
        out.push(child);
    }
    out
}

/// Receiver `r` loses sender `s`'s frame under loss pattern `pat` of `loss` with `n` cars.
fn lost(loss: LossModel, pat: u64, n: usize, s: usize, r: usize) -> bool {
    match loss {
        LossModel::PerReceiver => pat & (1 << r) != 0,
        LossModel::PerLink => {
            let bit = r * (n - 1) + if s < r { s } else { s - 1 };
            pat & (1 << bit) != 0
        }
    }
}

/// The properties checked on one state after its step; violations go to `report`.
struct Checks<'a> {
    case: &'a CheckCase,
    /// The junction and the cars' movements.
    on: &'a (Arc<Junction>, Vec<MovementId>),
    report: &'a mut CheckReport,
}

impl Checks<'_> {
    fn violate(&mut self, msg: String) {
        self.report.violation_count += 1;
        if self.report.violations.len() < 5 {
            self.report.violations.push(msg);
        }
    }

    /// Agreement: every car that initiated MAINCTRL holds the same agreement.
    fn agreement<'n>(&mut self, slot: u32, node: &'n Node) -> Option<&'n Agreement> {
        let n = node.cars.cars.len();
        let agreements: Vec<(usize, &Agreement)> = (0..n)
            .filter(|&i| matches!(node.outcome[i], Some(t) if t > 0))
            .filter_map(|i| node.cars.cars[i].agreement().map(|a| (i, a)))
            .collect();
        let (i0, a0) = *agreements.first()?;
        for (i, a) in &agreements {
            if *a != a0 {
                self.violate(format!(
                    "slot {slot}: agreement broken between car {} and car {}",
                    i0 + 1,
                    i + 1
                ));
            }
        }
        Some(a0)
    }

    /// No two conflicting cars both proceed within `τ_TH` — with follow in order
    /// ([`ftic_core::Rules::follow_in_order`]) they may, but the later one in the order never
    /// commits while the earlier one still holds its priority uncommitted; V2V/SD inconsistency
    /// bounded.
    fn pairs(&mut self, slot: u32, node: &mut Node, agreed: Option<&Agreement>) {
        let n = node.cars.cars.len();
        let f = u32::from(self.case.params.paper.max_failures);
        for x in 0..n {
            for y in (x + 1)..n {
                let cars = &node.cars.cars;
                if let (Some(dx), Some(dy), Some(a)) =
                    (cars[x].decision(), cars[y].decision(), agreed)
                {
                    let tau = |rank: u8| a.order.get(usize::from(rank)).map_or(0.0, |m| m.tau_mti);
                    if dx.proceed
                        && dy.proceed
                        && self.on.0.conflicts(self.on.1[x], self.on.1[y])
                        && (tau(dx.rank) - tau(dy.rank)).abs() <= self.case.params.paper.tau_th_s
                    {
                        let (early, late) = if dx.rank < dy.rank { (x, y) } else { (y, x) };
                        if !self.case.params.rules.follow_in_order {
                            self.violate(format!(
                                "slot {slot}: conflicting cars {} and {} both proceed",
                                x + 1,
                                y + 1
                            ));
                        } else if cars[late].phase() == Phase::Crossing
                            && cars[early].phase() == Phase::Proceed
                        {
                            self.violate(format!(
                                "slot {slot}: car {} committed before car {}, ahead of it in the order",
                                late + 1,
                                early + 1
                            ));
                        }
                    }
                }
                let neg = |p: Phase| matches!(p, Phase::Enter | Phase::Ack);
                let (px, py) = (cars[x].phase(), cars[y].phase());
                let inc = (px == Phase::SdOnly && neg(py)) || (py == Phase::SdOnly && neg(px));
                let run = &mut node.incons[x * n + y];
                *run = if inc { *run + 1 } else { 0 };
                let run = *run;
                self.report.max_inconsistency = self.report.max_inconsistency.max(run);
                if run > 2 * f + 2 {
                    self.violate(format!(
                        "slot {slot}: cars {} and {} disagree on V2V/SD for {run} slots",
                        x + 1,
                        y + 1
                    ));
                }
            }
        }
    }

    /// Every car decides or falls back within `2F + 4` slots of its first `MSGENTER`.
    fn liveness(&mut self, slot: u32, node: &Node) {
        let f = u32::from(self.case.params.paper.max_failures);
        for i in 0..node.outcome.len() {
            if node.outcome[i].is_none() && node.start[i] > 0 && slot >= node.start[i] + 2 * f + 4 {
                self.violate(format!(
                    "slot {slot}: car {} neither decided nor fell back",
                    i + 1
                ));
            }
        }
    }
}

/// Records round starts, MAINCTRL outcomes and fallbacks of one step.
fn record(node: &mut Node, slot: u32, outs: &[SlotOutput], report: &mut CheckReport) {
    for (i, out) in outs.iter().enumerate() {
        for e in &out.decision.events {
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
}

/// Explores one case exhaustively.
pub fn check(case: &CheckCase) -> CheckReport {
    let n = case.cars.len();
    let f = u32::from(case.params.paper.max_failures);
    let mut report = CheckReport {
        name: case.name.clone(),
        ..Default::default()
    };
    let on = case.cars.resolve(&case.params);
    let Some((on, cars)) = on.ok().and_then(|on| {
        let cars = Lockstep::on_junction(&on.0, &on.1, case.params).ok()?;
        Some((on, cars))
    }) else {
        report.violation_count = 1;
        report.violations.push("invalid parameters".into());
        return report;
    };
    let bits = match case.loss {
        LossModel::PerReceiver => n,
        LossModel::PerLink => n * (n - 1),
    };
    report.patterns = 2f64.powf((bits as u32 * case.horizon) as f64);
    let mut frontier: HashMap<StateBytes, Node> = HashMap::new();
    let root = Node {
        cars,
        outcome: vec![None; n],
        start: vec![0; n],
        incons: vec![0; n * n],
        budget: case.adversary.as_ref().map_or(0, |a| a.budget),
        overheard: Overheard::new(n),
    };
    frontier.insert(key(&root), root);
    let end = case.horizon + 2 * f + 8;
    for slot in 1..=end {
        let mut next: HashMap<StateBytes, Node> = HashMap::new();
        report.states += frontier.len() as u64;
        for mut node in frontier.into_values() {
            let outs = node.cars.step(|_| Vec::new());
            record(&mut node, slot, &outs, &mut report);
            let mut checks = Checks {
                case,
                on: &on,
                report: &mut report,
            };
            let agreed = checks.agreement(slot, &node).cloned();
            checks.pairs(slot, &mut node, agreed.as_ref());
            checks.liveness(slot, &node);
            // the air: every loss pattern (and forgery) up to the horizon, none after
            for child in children(case, &node, &outs, slot) {
                report.transitions += 1;
                next.entry(key(&child)).or_insert(child);
            }
        }
        frontier = next;
    }
    // liveness: after the lossy horizon everybody has decided or fallen back
    let never: Vec<usize> = frontier
        .values()
        .flat_map(|node| (0..n).filter(|&i| node.outcome[i].is_none()))
        .collect();
    let mut checks = Checks {
        case,
        on: &on,
        report: &mut report,
    };
    for i in never {
        checks.violate(format!("car {} never decided", i + 1));
    }
    report
}

/// The worst `t_EN` of a single burst of `len` lost slots at one car (the other loses nothing)
/// starting in slot `start`, two cars on crossing routes; `None` if the cars fall back.
pub fn single_burst_t_en(start: u32, len: u32, params: Params) -> Option<u32> {
    let limit = start + len + 4 * u32::from(params.paper.max_failures) + 10;
    two_car_round::<4>(params, limit, |slot, r| {
        r == 1 && slot >= start && slot < start + len
    })
}

/// The burst table of `ftic-sim check`: per burst length `0..=F+2`, the `t_EN` of a burst from
/// slot 1 and the worst over start slots `1..=8` (`None`: SD).
pub fn burst_table(params: Params) -> Vec<(u32, Option<u32>, Option<u32>)> {
    (0..=u32::from(params.paper.max_failures) + 2)
        .map(|len| {
            let from1 = single_burst_t_en(1, len, params);
            let worst = (1..=8)
                .map(|s| single_burst_t_en(s, len, params))
                .max_by_key(|t| t.unwrap_or(u32::MAX))
                .flatten();
            (len, from1, worst)
        })
        .collect()
}

/// The route from lane `c` to lane `n` of the cases below (all valid; a typo would give
/// `A1` right rather than a panic).
fn lanes(c: u8, n: u8) -> Route {
    Route::from_lane_numbers(c, n).unwrap_or(Route::with_turn(
        ftic_core::Arm::A1,
        ftic_core::junction::geometry::Turn::Right,
    ))
}

/// The standard set of cases: 2 and 3 cars, conflicting and not, per receiver and per link.
pub fn standard_cases(params: Params, horizon2: u32, horizon3: u32) -> Vec<CheckCase> {
    let r = lanes;
    let case = |name: &str, routes: Vec<Route>, horizon, loss| CheckCase {
        name: name.into(),
        cars: CaseCars::Cross(routes),
        params,
        horizon,
        loss,
        adversary: None,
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

/// The adversary cases: two cars on crossing routes with every per-receiver loss pattern of
/// slots `1..=horizon` and up to two forged frames on every path, and three cars with up to
/// one; first with unsigned frames against the classes they withstand, then with signed frames
/// ([`ftic_core::Rules::signed_frames`], symbolic signatures) against every class.
pub fn adversary_cases(params: Params, horizon: u32) -> Vec<CheckCase> {
    let r = lanes;
    let mut cases = Vec::new();
    for signed in [false, true] {
        let params = Params {
            rules: ftic_core::Rules {
                signed_frames: signed,
                ..params.rules
            },
            ..params
        };
        let case = |name: [&str; 2], routes: Vec<Route>, horizon, budget| CheckCase {
            name: name[usize::from(signed)].into(),
            cars: CaseCars::Cross(routes),
            params,
            horizon,
            loss: LossModel::PerReceiver,
            adversary: Some(AdversarySpec {
                classes: AttackClass::withstood(signed).to_vec(),
                budget,
            }),
        };
        cases.push(case(
            [
                "2 cars, adversary (2 frames)",
                "2 cars, signed, 2 forged frames",
            ],
            vec![r(1, 3), r(2, 4)],
            horizon,
            2,
        ));
        cases.push(case(
            [
                "3 cars, adversary (1 frame)",
                "3 cars, signed, 1 forged frame",
            ],
            vec![r(1, 3), r(2, 4), r(3, 1)],
            horizon.saturating_sub(2).max(1),
            1,
        ));
    }
    cases
}

/// The physical side of the exhaustive check: two cars on crossing routes, 140 m and 150 m out,
/// every per-receiver loss pattern of slots `1..=horizon` (`4^horizon` runs of the full
/// simulator with noisy sensors), then a perfect channel. Every run must end with no two cars in
/// one subsection and both cars across (liveness once the loss stops), whatever mix of V2V and
/// SD decided. Frames as `params` says (unsigned in `ftic-sim check`: without an adversary a
/// signature changes no decision, and P-256 would take a third of the check's time).
pub fn physical(horizon: u32, params: Params) -> PhysicalReport {
    use crate::air::radio::Burst;
    use crate::scenario::Scenario;
    let bits = 2 * horizon;
    let mut totals = PhysicalReport {
        horizon,
        ..PhysicalReport::default()
    };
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
        let mut s = Scenario::two_cars(
            &format!("physical-{pat}"),
            bursts,
            params.paper.max_failures,
        )
        .with_seed(pat)
        .with_max_slots(1200);
        s.params.ack_linger = Some(params.rules.ack_linger);
        s.params.signed_frames = Some(params.rules.signed_frames);
        let Ok((r, _)) = crate::world::run(&s, false) else {
            totals.liveness_violations += 2;
            continue;
        };
        totals.runs += 1;
        totals.collisions += r.collisions + r.rear_end;
        totals.liveness_violations += r.liveness_violations;
        totals.disagreements += r.disagreements;
        totals.both_v2v += u64::from(r.cars.iter().all(|c| !c.t_en_all.is_empty()));
    }
    totals
}

/// What `ftic-sim check` explores. `ftic-sim check` takes [`Params::unsigned`] with its `F`: a
/// signature turns every forgery into a receive omission (`docs/PROTOCOL.md` §14), so the
/// protocol's rules are checked unsigned, where they do the work; the adversary cases
/// ([`adversary_cases`]) run signed frames too, with symbolic signatures.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CheckConfig {
    /// The cars' parameters (`F` small, so that the horizons cover bursts longer than it).
    pub params: Params,
    /// Lossy slots explored with 2 cars.
    pub horizon2: u32,
    /// Lossy slots explored with 3 cars.
    pub horizon3: u32,
    /// Lossy slots of the physical check (`4^h` simulator runs).
    pub horizon_physical: u32,
    /// Lossy and attacked slots of the adversary cases (2 cars; 3 cars get two fewer).
    pub horizon_adversary: u32,
}

/// The physical check's totals ([`physical`]).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct PhysicalReport {
    /// Lossy slots explored.
    pub horizon: u32,
    /// Simulator runs.
    pub runs: u64,
    /// Collisions over all runs.
    pub collisions: usize,
    /// Liveness violations over all runs.
    pub liveness_violations: usize,
    /// Disagreements over all runs.
    pub disagreements: usize,
    /// Runs in which both cars went through MAINCTRL.
    pub both_v2v: u64,
}

/// Everything `ftic-sim check` found; its `Display` is the command's output.
#[derive(Clone, Debug, PartialEq)]
pub struct CheckSummary {
    /// `F` of the run.
    pub max_failures: u16,
    /// One report per standard case.
    pub cases: Vec<CheckReport>,
    /// One report per adversary case ([`adversary_cases`]).
    pub adversary: Vec<CheckReport>,
    /// [`burst_table`].
    pub bursts: Vec<(u32, Option<u32>, Option<u32>)>,
    /// The physical check.
    pub physical: PhysicalReport,
    /// Every grid of [`GRIDS`], in its order: its description and its totals.
    pub grids: Vec<(&'static str, GridReport)>,
}

impl CheckSummary {
    /// Violations over the protocol cases and the physical check.
    pub fn violations(&self) -> u64 {
        let protocol: u64 = self
            .cases
            .iter()
            .chain(&self.adversary)
            .map(|c| c.violation_count)
            .sum();
        protocol
            + (self.physical.collisions
                + self.physical.liveness_violations
                + self.physical.disagreements) as u64
            + self.grids.iter().map(|(_, g)| g.violations()).sum::<u64>()
    }
}

impl fmt::Display for CheckSummary {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for r in &self.cases {
            writeln!(f, "{r}")?;
        }
        for r in &self.adversary {
            writeln!(f, "{r}")?;
        }
        writeln!(
            f,
            "single burst at one car (F = {}), worst t_EN over start slots 1..=8:",
            self.max_failures
        )?;
        let show = |t: Option<u32>| t.map_or("SD".to_string(), |t| t.to_string());
        for (len, from1, worst) in &self.bursts {
            writeln!(
                f,
                "  f = {len:>2}: from slot 1 {:>3}   worst start {:>3}",
                show(*from1),
                show(*worst)
            )?;
        }
        let p = &self.physical;
        writeln!(
            f,
            "physical: 2 cars, every per-receiver loss pattern of slots 1..={} through the simulator: {} runs, collisions {}, liveness violations {}, disagreements {}, both cars through MAINCTRL in {}",
            p.horizon, p.runs, p.collisions, p.liveness_violations, p.disagreements, p.both_v2v
        )?;
        for (description, report) in &self.grids {
            writeln!(f, "{description}: {report}")?;
        }
        write!(f, "violations {}", self.violations())
    }
}

/// The grids of `ftic-sim check`, in the order of its output. A new grid is one module of
/// this folder implementing [`Grid`] and one entry here.
pub const GRIDS: [&dyn Grid; 11] = [
    &mixed::Mixed,
    &clock::Clocks,
    &sensor::Sensors,
    &channel::Channels,
    &route::Routes,
    &pipeline::Pipeline,
    &sight::Sight,
    &follow::Follow,
    &mixed::Standing,
    &holding::Holding,
    &map::Maps,
];

/// The whole check: the standard cases, the burst table and the physical check. The cases
/// and the grids run side by side on rayon's threads (each case is one breadth-first search of
/// its own); the summary keeps the order of the output.
pub fn run_all(cfg: &CheckConfig) -> CheckSummary {
    let explore = |cases: Vec<CheckCase>| cases.par_iter().map(check).collect::<Vec<_>>();
    let ((cases, adversary), (bursts, (physical, grids))) = rayon::join(
        || {
            rayon::join(
                || explore(standard_cases(cfg.params, cfg.horizon2, cfg.horizon3)),
                || explore(adversary_cases(cfg.params, cfg.horizon_adversary)),
            )
        },
        || {
            rayon::join(
                || burst_table(cfg.params),
                || {
                    rayon::join(
                        || physical(cfg.horizon_physical, cfg.params),
                        || {
                            GRIDS
                                .par_iter()
                                .map(|g| (g.description(), g.run(&cfg.params)))
                                .collect()
                        },
                    )
                },
            )
        },
    );
    CheckSummary {
        max_failures: cfg.params.paper.max_failures,
        cases,
        adversary,
        bursts,
        physical,
        grids,
    }
}
