//! Shared helpers for the workspace tests: drive real `ftic-core` controllers through the
//! host simulator with scripted receive-omission bursts and collect what each car decided.

use ftic_core::controller::{Event, FallbackReason};
use ftic_core::mainctrl::Agreement;
use ftic_host_sim::radio::Burst;
use ftic_host_sim::scenario::Scenario;
use ftic_host_sim::World;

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
        w.step();
        for (i, c) in w.cars.iter().enumerate() {
            if r.outcomes[i].is_some() {
                continue;
            }
            let Some(out) = c.last.as_ref() else { continue };
            for e in &out.events {
                match e {
                    Event::MainCtrl { t_en, .. } => {
                        r.outcomes[i] = Some(Outcome::TEn(*t_en));
                        r.agreements[i] = c.ctrl.agreement().cloned();
                    }
                    Event::Fallback(FallbackReason::Failures) => {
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

/// A direct harness over real controllers, with no simulator in between: cars approach at
/// 12 m/s from 140 m + 10 m·i, sensors exact, and the test decides every slot what each car
/// receives (so it can inject any bytes).
pub struct Harness {
    /// The controllers, car `i` has UID `i + 1`.
    pub cars: Vec<ftic_core::Controller<4>>,
    /// The slot last stepped.
    pub slot: u32,
    /// What each car sent in the last slot.
    pub sent: Vec<Option<Vec<u8>>>,
}

impl Harness {
    /// Cars on the given routes (lane numbers) with `F = max_failures`.
    pub fn new(routes: &[(u8, u8)], max_failures: u16) -> Harness {
        let p = ftic_core::Params {
            max_failures,
            ..Default::default()
        };
        let cars = routes
            .iter()
            .enumerate()
            .map(|(i, &(c, n))| {
                ftic_core::Controller::new(
                    i as u32 + 1,
                    ftic_core::Route::from_lane_numbers(c, n).expect("route"),
                    p,
                )
                .expect("params")
            })
            .collect();
        Harness {
            cars,
            slot: 0,
            sent: vec![None; routes.len()],
        }
    }

    /// The exact sensor frame parts of car `i` in `slot` ([`ftic_host_sim::check::frame_for`]).
    pub fn sensors(
        &self,
        i: usize,
        slot: u32,
    ) -> (ftic_core::OwnMeasurement, Vec<ftic_core::DetectedCar>) {
        ftic_host_sim::check::frame_for(i, slot, &self.cars)
    }

    /// Steps every car once. Car `i` receives what the others sent last slot unless
    /// `lose(i)`, plus `extra(i)`. Returns every car's output.
    pub fn step(
        &mut self,
        lose: impl Fn(usize) -> bool,
        extra: impl Fn(usize) -> Vec<Vec<u8>>,
    ) -> Vec<ftic_core::SlotOutput> {
        self.slot += 1;
        let slot = self.slot;
        let inputs: Vec<_> = (0..self.cars.len())
            .map(|i| self.sensors(i, slot))
            .collect();
        let mut outs = Vec::new();
        let mut sent = vec![None; self.cars.len()];
        for (i, (own, others)) in inputs.into_iter().enumerate() {
            let mut rx: Vec<Vec<u8>> = if lose(i) {
                Vec::new()
            } else {
                self.sent
                    .iter()
                    .enumerate()
                    .filter(|(j, _)| *j != i)
                    .filter_map(|(_, b)| b.clone())
                    .collect()
            };
            rx.extend(extra(i));
            let rx: Vec<&[u8]> = rx.iter().map(|b| b.as_slice()).collect();
            let out = self.cars[i].step(
                slot,
                &ftic_core::SensorFrame {
                    own,
                    front: None,
                    others: &others,
                },
                &rx,
            );
            sent[i] = out.tx.as_ref().map(|b| b.to_vec());
            outs.push(out);
        }
        self.sent = sent;
        outs
    }
}
