//! Shared helpers for the workspace tests: drive real `ftic-core` controllers through the
//! host simulator with scripted receive-omission bursts and collect what each car decided.

use ftic_core::alg::mainctrl::Agreement;
use ftic_core::controller::{Event, FallbackReason};
use ftic_host_sim::air::radio::Burst;
use ftic_host_sim::scenario::Scenario;
use ftic_host_sim::world::lockstep::Lockstep;
use ftic_host_sim::World;

/// Two cars on crossing straight routes, lanes `1→3` and `2→4` (lane numbers).
pub const CROSSING: [(u8, u8); 2] = [(1, 3), (2, 4)];

/// Two crossing cars ([`CROSSING`]), every per-receiver loss pattern up to `horizon` and up to
/// `budget` forged frames of `classes` on every path, with parameters `p`.
pub fn crossing_case(
    p: ftic_core::Params,
    horizon: u32,
    classes: Vec<ftic_host_sim::air::adversary::AttackClass>,
    budget: u8,
) -> ftic_host_sim::check::CheckCase {
    ftic_host_sim::check::CheckCase {
        name: format!("2 crossing cars, {classes:?} x {budget}"),
        cars: ftic_host_sim::check::CaseCars::Cross(
            CROSSING
                .iter()
                .map(|&(c, n)| ftic_core::Route::from_lane_numbers(c, n).expect("route"))
                .collect(),
        ),
        params: p,
        horizon,
        loss: ftic_host_sim::check::LossModel::PerReceiver,
        adversary: Some(ftic_host_sim::check::AdversarySpec { classes, budget }),
    }
}

/// How one car's first ENTER round ended.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Outcome {
    /// MAINCTRL initiated after `t_EN` slots.
    TEn(u32),
    /// Fell back to SD after `f > F` failures.
    Fallback,
}

/// What a round gave at every car: the outcome and, for those that initiated MAINCTRL, the
/// agreed set in crossing order.
#[derive(Clone, Debug, Default)]
pub struct RoundResult {
    /// Per car, in scenario order.
    pub outcomes: Vec<Option<Outcome>>,
    /// Per car, the agreement it acted on.
    pub agreements: Vec<Option<Agreement>>,
}

/// Two cars on crossing straight routes, 140 m and 150 m out at 12 m/s, both starting V2V in
/// slot 1, with one burst of `f.0` lost slots at car 1 and `f.1` at car 2 from slot 1.
pub fn two_cars(f: (u32, u32), max_failures: u16) -> Scenario {
    let bursts = [(1, f.0), (2, f.1)]
        .into_iter()
        .filter(|&(_, len)| len > 0)
        .map(|(car, len)| Burst {
            car,
            first_slot: 1,
            len,
            from: None,
        })
        .collect();
    Scenario::two_cars(&format!("two-cars-{}-{}", f.0, f.1), bursts, max_failures)
}

/// Runs `s` slot by slot until every car's first round has ended (or `max_slots`).
pub fn first_round(s: &Scenario) -> RoundResult {
    let mut w = World::new(s, false).expect("valid scenario");
    let n = w.cars.len();
    let mut r = RoundResult {
        outcomes: vec![None; n],
        agreements: vec![None; n],
    };
    while w.slot < s.max_slots && r.outcomes.iter().any(|o| o.is_none()) {
        let records = w.step().to_vec();
        for rec in &records {
            let i = rec.index;
            if r.outcomes[i].is_some() {
                continue;
            }
            for e in &rec.out.decision.events {
                match e {
                    Event::MainCtrl { t_en, .. } => {
                        r.outcomes[i] = Some(Outcome::TEn(*t_en));
                        r.agreements[i] = w.cars[i].agreement().cloned();
                    }
                    // past F the other car may leave first and show it (PeerLeft,
                    // docs/PROTOCOL.md §15): the round ended in a fallback either way
                    Event::Fallback(FallbackReason::Failures | FallbackReason::PeerLeft) => {
                        r.outcomes[i] = Some(Outcome::Fallback)
                    }
                    _ => {}
                }
            }
        }
    }
    r
}

/// The paper's formula `t_EN = min(F, 2⌈max_i f_i / 2⌉) + 3` (Sec. IV-C).
pub fn paper_t_en(f: &[u32], max_failures: u16) -> u32 {
    let m = f.iter().copied().max().unwrap_or(0);
    (u32::from(max_failures)).min(2 * m.div_ceil(2)) + 3
}

/// Agreement: every car that initiated MAINCTRL holds the same set in the same order.
pub fn agreed(r: &RoundResult) -> bool {
    let mut held = r.agreements.iter().flatten();
    match held.next() {
        None => true,
        Some(first) => held.all(|a| a == first),
    }
}

/// A direct harness over real controllers, with no simulator in between: the ideal approach of
/// [`ftic_host_sim::world::lockstep`] (12 m/s from 140 m + 10 m·i, exact sensors), and the test decides
/// every slot what each car receives (so it can inject any bytes).
#[derive(Clone)]
pub struct Harness {
    /// The cars in lockstep; car `i` has UID `i + 1`.
    pub cars: Lockstep<4>,
    /// What each car sent in the last slot (its encoded frame).
    pub sent: Vec<Option<Vec<u8>>>,
    last: Vec<ftic_core::SlotOutput>,
}

impl Harness {
    /// Cars on the given routes (lane numbers) with `F = max_failures`, unsigned
    /// (`Params::unsigned`: a test may inject any bytes; signed, a hand-made frame is dropped
    /// unread, `tests/tests/suite/signed_frames.rs`).
    pub fn new(routes: &[(u8, u8)], max_failures: u16) -> Harness {
        let p = ftic_core::Params::unsigned().with_max_failures(max_failures);
        Harness::with_params(routes, p)
    }

    /// Cars on the given routes (lane numbers) with parameters `p`.
    pub fn with_params(routes: &[(u8, u8)], p: ftic_core::Params) -> Harness {
        let routes: Vec<ftic_core::Route> = routes
            .iter()
            .map(|&(c, n)| ftic_core::Route::from_lane_numbers(c, n).expect("route"))
            .collect();
        Harness {
            cars: Lockstep::new(&routes, p).expect("params"),
            sent: vec![None; routes.len()],
            last: Vec::new(),
        }
    }

    /// The slot last stepped.
    pub fn slot(&self) -> u32 {
        self.cars.slot
    }

    /// The controller of car `i`.
    pub fn car(&self, i: usize) -> &ftic_core::Controller<4> {
        &self.cars.cars[i]
    }

    /// The exact sensor frame parts of car `i` in `slot`.
    pub fn sensors(
        &self,
        i: usize,
        slot: u32,
    ) -> (ftic_core::OwnMeasurement, Vec<ftic_core::DetectedCar>) {
        ftic_host_sim::world::lockstep::exact_sensors(i, slot, &self.cars.cars)
    }

    /// Steps every car once. Car `i` receives what the others sent last slot unless
    /// `lose(i)`, plus `extra(i)`. Returns every car's output.
    pub fn step(
        &mut self,
        lose: impl Fn(usize) -> bool,
        extra: impl Fn(usize) -> Vec<Vec<u8>>,
    ) -> Vec<ftic_core::SlotOutput> {
        let last = std::mem::take(&mut self.last);
        self.cars.deliver(&last, |_, r| lose(r));
        let outs = self.cars.step(extra);
        self.sent = outs
            .iter()
            .map(|o| o.tx_bytes().map(|b| b.to_vec()))
            .collect();
        self.last = outs.clone();
        outs
    }

    /// Steps every car once over a perfect channel.
    pub fn step_clean(&mut self) -> Vec<ftic_core::SlotOutput> {
        self.step(|_| false, |_| Vec::new())
    }

    /// Steps every car once; car `car` receives what the others sent plus `frames`.
    pub fn step_adding(&mut self, car: usize, frames: &[Vec<u8>]) -> Vec<ftic_core::SlotOutput> {
        self.step(
            |_| false,
            |i| {
                if i == car {
                    frames.to_vec()
                } else {
                    Vec::new()
                }
            },
        )
    }

    /// Steps every car once; car `car` receives `frames` instead of what the others sent.
    pub fn step_replacing(&mut self, car: usize, frames: &[Vec<u8>]) -> Vec<ftic_core::SlotOutput> {
        self.step(
            |i| i == car,
            |i| {
                if i == car {
                    frames.to_vec()
                } else {
                    Vec::new()
                }
            },
        )
    }
}

/// A scenario of the rule tests (`tests/tests/suite/efficiency_rules.rs`, `tests/tests/suite/pipelining.rs`):
/// `cars` over `channel` with `params`, seeded by `seed`, 3 000 slots at most.
pub fn rule_scenario(
    name: &str,
    seed: u64,
    cars: Vec<ftic_host_sim::scenario::CarConfig>,
    channel: ftic_host_sim::air::radio::ChannelConfig,
    params: ftic_host_sim::scenario::ParamsOverride,
) -> Scenario {
    Scenario::new(name, cars)
        .with_seed(seed)
        .with_max_slots(3000)
        .with_params(params)
        .with_channel(channel)
}

/// The mean time loss per car of `demand` over `channel` with `params` (the efficiency
/// benchmark's metric, `ftic_host_sim::sumo::efficiency`), after asserting that no car collided, ran
/// into another or was left unfinished.
pub fn queue_loss(
    demand: &ftic_host_sim::scenario::demand::Demand,
    channel: ftic_host_sim::air::radio::ChannelConfig,
    params: ftic_host_sim::scenario::ParamsOverride,
) -> f64 {
    let s = demand.scenario(channel, params);
    let p = s.params();
    let report = World::new(&s, false)
        .expect("a demand scenario is valid")
        .run_to_retirement();
    let map = s.map().expect("the demand's junction loads");
    let o = ftic_host_sim::sumo::efficiency::ftic_outcome(demand, &report, &p, &map);
    assert_eq!((o.collisions, o.rear_end, o.unfinished()), (0, 0, 0));
    o.trips.iter().map(|t| t.loss_s).sum::<f64>() / o.trips.len().max(1) as f64
}
