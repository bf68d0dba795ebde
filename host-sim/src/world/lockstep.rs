//! One lockstep driver for protocol-level runs (no physics): N real `ftic-core` controllers on an
//! ideal approach, stepped slot by slot, with a delivery rule that decides per sender→receiver
//! pair which frames arrive. The exhaustive checker, the Monte Carlo of Sec. V, the workspace
//! tests and the benchmarks all drive cars through it; the physical simulator ([`crate::world`])
//! adds kinematics, noisy sensors and channels around the same slot semantics
//! (`docs/DESIGN.md` §2).
//!
//! The ideal approach: car `i` (UID `i + 1`) is `140 + 10 i` m from its stop line in slot 0 and
//! drives 12 m/s whatever it commands, so the protocol runs undisturbed by the physics; every
//! car senses every other car exactly, with the light it showed at the start of the slot. With
//! signed frames ([`ftic_core::Rules::signed_frames`]) the cars sign symbolically ([`SymbolicAuth`]).

use crate::security::pki::SymbolicAuth;
use ftic_core::junction::model::{Junction, MovementId};
use ftic_core::{
    Controller, ControllerError, DetectedCar, OwnMeasurement, Params, Route, SensorFrame,
    SlotOutput, Zone,
};

/// Speed of the ideal approach, m/s.
pub const APPROACH_SPEED: f32 = 12.0;

/// Distance of car `i` to its stop line in slot 0 of the ideal approach, metres.
pub fn start_distance(i: usize) -> f32 {
    140.0 + 10.0 * i as f32
}

/// Front position (negative before the line) of car `i` in `slot` of the ideal approach.
pub fn position(i: usize, slot: u32) -> f32 {
    -start_distance(i) + APPROACH_SPEED * 0.1 * slot as f32
}

/// Exact sensors for car `i` of `cars` in `slot` of the ideal approach: every other car
/// detected where it is, with its current light.
pub fn exact_sensors<const N: usize>(
    i: usize,
    slot: u32,
    cars: &[Controller<N>],
) -> (OwnMeasurement, Vec<DetectedCar>) {
    let own = OwnMeasurement {
        position: position(i, slot),
        velocity: Some(APPROACH_SPEED),
        acceleration: Some(0.0),
    };
    let others = cars
        .iter()
        .enumerate()
        .filter(|(j, _)| *j != i)
        .map(|(j, c)| DetectedCar {
            track: j as u16,
            lane: c.view().own_lane(),
            distance_m: -position(j, slot),
            speed: APPROACH_SPEED,
            zone: Zone::Approaching,
            light: c.phase().light_for(c.params()),
            indicator: c.view().turn(c.movement()),
        })
        .collect();
    (own, others)
}

/// N controllers in lockstep on the ideal approach.
#[derive(Clone, Debug, PartialEq)]
pub struct Lockstep<const N: usize> {
    /// The controllers; car `i` has UID `i + 1`.
    pub cars: Vec<Controller<N>>,
    /// Per car, the frames delivered to it during the last slot (read in the next step).
    pub inbox: Vec<Vec<Vec<u8>>>,
    /// The last slot stepped (0 before the first).
    pub slot: u32,
}

impl<const N: usize> Lockstep<N> {
    /// Cars on `routes` with UIDs `1..=n`, all with `params`.
    pub fn new(routes: &[Route], params: Params) -> Result<Self, ControllerError> {
        let cars = routes
            .iter()
            .enumerate()
            .map(|(i, r)| Controller::new(i as u32 + 1, *r, params))
            .collect::<Result<Vec<_>, _>>()?;
        Ok(Lockstep::of(cars))
    }

    /// Cars on `movements` of `junction` with UIDs `1..=n`, all with `params`
    /// ([`Controller::on_junction`]).
    pub fn on_junction(
        junction: &Junction,
        movements: &[MovementId],
        params: Params,
    ) -> Result<Self, ControllerError> {
        let cars = (movements.iter().enumerate())
            .map(|(i, &m)| Controller::on_junction(i as u32 + 1, junction, m, params))
            .collect::<Result<Vec<_>, _>>()?;
        Ok(Lockstep::of(cars))
    }

    /// `cars` before their first slot, with empty inboxes.
    fn of(cars: Vec<Controller<N>>) -> Self {
        Lockstep {
            inbox: vec![Vec::new(); cars.len()],
            cars,
            slot: 0,
        }
    }

    /// Steps every car in the next slot with exact sensors (of the world at the start of the
    /// slot) and its inbox followed by `extra(i)` (injected bytes). Returns every output.
    pub fn step(&mut self, extra: impl Fn(usize) -> Vec<Vec<u8>>) -> Vec<SlotOutput> {
        self.slot += 1;
        let slot = self.slot;
        let sensed: Vec<_> = (0..self.cars.len())
            .map(|i| exact_sensors(i, slot, &self.cars))
            .collect();
        let mut outs = Vec::with_capacity(self.cars.len());
        for (i, (own, others)) in sensed.into_iter().enumerate() {
            let mut rx: Vec<&[u8]> = self.inbox[i].iter().map(|b| b.as_slice()).collect();
            let injected = extra(i);
            rx.extend(injected.iter().map(|b| b.as_slice()));
            let frame = SensorFrame {
                own,
                front: None,
                others: &others,
            };
            // signed frames: symbolic signatures, which the checker's adversary cannot make
            let mut auth = SymbolicAuth {
                signer: self.cars[i].uid(),
                cars: self.cars.len() as u32,
            };
            outs.push(self.cars[i].step_with(slot, &frame, &rx, &mut auth));
        }
        outs
    }

    /// Delivers what `outs` sent: receiver `r` gets sender `s`'s frame (in sender order) unless
    /// `lost(s, r)`. Replaces every inbox.
    pub fn deliver(&mut self, outs: &[SlotOutput], mut lost: impl FnMut(usize, usize) -> bool) {
        let sent: Vec<Option<Vec<u8>>> = outs
            .iter()
            .map(|o| o.tx_bytes().map(|b| b.to_vec()))
            .collect();
        for (r, inbox) in self.inbox.iter_mut().enumerate() {
            inbox.clear();
            for (s, bytes) in sent.iter().enumerate() {
                if let (true, Some(b)) = (s != r, bytes) {
                    if !lost(s, r) {
                        inbox.push(b.clone());
                    }
                }
            }
        }
    }

    /// Feeds every car's [`Controller::write_digest`] and every inbox into `h`: the whole state
    /// that decides the run from here on.
    pub fn write_digest<H: std::hash::Hasher>(&self, h: &mut H) {
        h.write_u32(self.slot);
        for (c, inbox) in self.cars.iter().zip(&self.inbox) {
            c.write_digest(h);
            h.write_usize(inbox.len());
            for b in inbox {
                h.write_usize(b.len());
                h.write(b);
            }
        }
    }
}

/// One ENTER round of two cars on crossing routes (`1→3`, `2→4`) on the ideal approach, for at
/// most `limit` slots; receiver `r` loses everything in slot `t` if `lost(t, r)`. Returns the
/// larger `t_EN` once both cars initiated MAINCTRL, `None` if a car falls back (or time runs out).
pub fn two_car_round<const N: usize>(
    params: Params,
    limit: u32,
    lost: impl Fn(u32, usize) -> bool,
) -> Option<u32> {
    let routes = [
        Route::from_lane_numbers(1, 3).ok()?,
        Route::from_lane_numbers(2, 4).ok()?,
    ];
    let mut cars: Lockstep<N> = Lockstep::new(&routes, params).ok()?;
    let mut t_en = [None, None];
    for slot in 1..=limit {
        let outs = cars.step(|_| Vec::new());
        for (i, out) in outs.iter().enumerate() {
            for e in &out.decision.events {
                match e {
                    ftic_core::Event::MainCtrl { t_en: t, .. } => t_en[i] = Some(*t),
                    ftic_core::Event::Fallback(_) => return None,
                    _ => {}
                }
            }
        }
        if let [Some(a), Some(b)] = t_en {
            return Some(a.max(b));
        }
        cars.deliver(&outs, |_, r| lost(slot, r));
    }
    None
}

/// A [`std::hash::Hasher`] that keeps the bytes it is fed: an exact state key for
/// deduplication (no hash collisions can merge two different states).
#[derive(Clone, Debug, Default, PartialEq, Eq, Hash)]
pub struct StateBytes(pub Vec<u8>);

impl std::hash::Hasher for StateBytes {
    fn finish(&self) -> u64 {
        0
    }

    fn write(&mut self, bytes: &[u8]) {
        self.0.extend_from_slice(bytes);
    }
}
