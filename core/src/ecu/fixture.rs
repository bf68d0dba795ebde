//! Benchmark fixtures (feature `fixtures`): one controller brought to a given stage of a round,
//! with the inputs of its next step, so that the host's criterion benchmarks and the firmware's
//! cycle counts measure the very same step.
//!
//! The car is on `A1` going straight; up to three competitors on `A2..A4` (as many as the
//! geometry allows), and, for a capacity above three, frames of non-members (ignored `MSGACK`s)
//! to fill the receive path up to the capacity.

use crate::junction::cross::{in_lane, lanes_of};
use crate::junction::geometry::{Arm, Route, Turn};
use crate::junction::model::LaneSet;
use crate::perceive::sensor::{DetectedCar, Light, OwnMeasurement, SensorFrame, Zone};
use crate::wire::message::{Frame, HeldDigest, MsgAck, MsgEnter, MAX_FRAME};
use crate::{Controller, Params, SlotOutput};

/// Most received frames or detected cars a fixture holds.
pub const MAX_INPUTS: usize = 16;
/// One encoded frame.
pub type Bytes = heapless::Vec<u8, MAX_FRAME>;
/// The arm of competitor `k` (`A2`, `A3`, `A4`, cycling).
pub fn arm(k: usize) -> Arm {
    match k % 3 {
        0 => Arm::A2,
        1 => Arm::A3,
        _ => Arm::A4,
    }
}

/// The stage whose step is measured.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Stage {
    /// Far from the intersection, others beyond range: Alg. 1 in every slot.
    Sd,
    /// The slot in which every competitor's `MSGENTER` arrives.
    Enter,
    /// The slot in which every `MSGACK` arrives: the round completes and MAINCTRL runs.
    Ack,
    /// A car without priority waiting for the proceeding cars to exit (Alg. 2b).
    Exit,
}

impl Stage {
    /// Every stage, in round order.
    pub const ALL: [Stage; 4] = [Stage::Sd, Stage::Enter, Stage::Ack, Stage::Exit];

    /// Its name in reports.
    pub fn name(self) -> &'static str {
        match self {
            Stage::Sd => "SD",
            Stage::Enter => "ENTER",
            Stage::Ack => "ACK",
            Stage::Exit => "EXIT",
        }
    }
}

/// Own measurements of the fixture car in `slot` (140 m out, 12 m/s).
pub fn own(slot: u32) -> OwnMeasurement {
    OwnMeasurement {
        position: -140.0 + 1.2 * slot as f32,
        velocity: Some(12.0),
        acceleration: Some(0.0),
    }
}

/// `n` detected competitors with `light`.
pub fn others(n: usize, light: Light) -> heapless::Vec<DetectedCar, MAX_INPUTS> {
    (0..n.min(MAX_INPUTS))
        .map(|k| DetectedCar {
            track: k as u16,
            lane: in_lane(arm(k)),
            distance_m: 150.0 + k as f32,
            speed: 12.0,
            zone: Zone::Approaching,
            light,
            indicator: None,
        })
        .collect()
}

fn encode(f: Frame) -> Bytes {
    f.encode_vec().unwrap_or_default()
}

/// Competitor `k`'s `MSGENTER` with `τ_MTI = tau`, sent in `slot`.
pub fn enter_frame(k: usize, tau: f32, slot: u32) -> Bytes {
    let uid = 10 + k as u32;
    let route = Route::with_turn(arm(k), Turn::Straight);
    encode(Frame::new(
        uid,
        slot,
        MsgEnter::new(
            uid,
            crate::junction::cross::ids(route),
            crate::junction::cross::default_digest(),
            tau,
        )
        .ok(),
        None,
    ))
}

/// Competitor `k`'s `MSGACK` certifying the lanes `held` with contents `digest`, sent in `slot`.
pub fn ack_frame(k: usize, held: LaneSet, digest: HeldDigest, slot: u32) -> Bytes {
    let uid = 10 + k as u32;
    encode(Frame::new(
        uid,
        slot,
        None,
        Some(MsgAck::new(uid, held, digest)),
    ))
}

/// A frame the round ignores (an `MSGACK` from a car that is not a member): stresses the
/// receive path without changing the outcome. (An `MSGENTER` of a non-competing car would come
/// from an arm that already has a competitor, or from the own lane, which ends V2V.)
pub fn noise_frame(k: usize, slot: u32) -> Bytes {
    let uid = 100 + k as u32;
    let ack = MsgAck::new(uid, lanes_of(&[Arm::A1]), HeldDigest::default());
    encode(Frame::new(uid, slot, None, Some(ack)))
}

/// A controller at a [`Stage`] and the inputs of its next step.
#[derive(Clone, Debug)]
pub struct Prepared<const N: usize> {
    /// The controller, ready for the measured step.
    pub controller: Controller<N>,
    /// The slot of the measured step.
    pub slot: u32,
    /// Its own measurements.
    pub own: OwnMeasurement,
    /// Its detected cars.
    pub others: heapless::Vec<DetectedCar, MAX_INPUTS>,
    /// The frames it receives.
    pub rx: heapless::Vec<Bytes, MAX_INPUTS>,
}

impl<const N: usize> Prepared<N> {
    /// Runs the measured step on `controller` (clone [`Prepared::controller`] to repeat it).
    pub fn step(&self, controller: &mut Controller<N>) -> SlotOutput {
        let rx: heapless::Vec<&[u8], MAX_INPUTS> = self.rx.iter().map(|b| b.as_slice()).collect();
        let frame = SensorFrame {
            own: self.own,
            front: None,
            others: &self.others,
        };
        controller.step(self.slot, &frame, &rx)
    }
}

fn run<const N: usize>(c: &mut Controller<N>, slot: u32, others: &[DetectedCar], rx: &[Bytes]) {
    let rx: heapless::Vec<&[u8], MAX_INPUTS> = rx.iter().map(|b| b.as_slice()).collect();
    let frame = SensorFrame {
        own: own(slot),
        front: None,
        others,
    };
    c.step(slot, &frame, &rx);
}

/// The fixtures' parameters: the defaults with yield to SD off ([`crate::rules::Rules::yield_to_sd`]), so
/// that the car without priority waits for an exit as Alg. 2b has it — the step [`Stage::Exit`]
/// measures (with the default it falls back to SD instead, a cheaper step) — and unsigned
/// frames: the fixtures measure the protocol's step; the signed step's cost is the firmware's
/// `synthetic` measurement (which switches signing on).
pub fn fixture_params() -> Params {
    Params {
        rules: crate::Rules {
            yield_to_sd: false,
            ..Params::unsigned().rules
        },
        ..Params::unsigned()
    }
}

/// The controller with capacity `N` brought to `stage`; `None` only if `N` is not a valid
/// capacity.
pub fn prepare<const N: usize>(stage: Stage) -> Option<Prepared<N>> {
    let route = Route::with_turn(Arm::A1, Turn::Straight);
    let mut c: Controller<N> = Controller::new(1, route, fixture_params()).ok()?;
    let comp = N.min(3);
    let held = (0..comp).fold(lanes_of(&[Arm::A1]), |s, k| s.with(in_lane(arm(k))));
    let mut rx: heapless::Vec<Bytes, MAX_INPUTS> = heapless::Vec::new();
    let noise = |rx: &mut heapless::Vec<Bytes, MAX_INPUTS>, slot: u32| {
        for k in 0..N.saturating_sub(3) {
            let _ = rx.push(noise_frame(k, slot));
        }
    };
    // the digest this car certifies once it holds every competitor's MSGENTER
    let digest = |c: &Controller<N>| c.round().map(|r| r.held_digest()).unwrap_or_default();
    let d = others(comp, Light::Negotiating);
    let (slot, others_now) = match stage {
        Stage::Sd => {
            let mut far = others(N.max(1), Light::Sd);
            for c in far.iter_mut() {
                c.distance_m = 400.0;
            }
            let far_own = OwnMeasurement {
                position: -600.0,
                ..own(1)
            };
            c.step(
                1,
                &SensorFrame {
                    own: far_own,
                    front: None,
                    others: &far,
                },
                &[],
            );
            noise(&mut rx, 1);
            return Some(Prepared {
                controller: c,
                slot: 2,
                own: far_own,
                others: far,
                rx,
            });
        }
        Stage::Enter => {
            run(&mut c, 1, &d, &[]);
            rx.extend((0..comp).map(|k| enter_frame(k, 20.0 + k as f32, 1)));
            (2, d)
        }
        Stage::Ack => {
            run(&mut c, 1, &d, &[]);
            let enters: heapless::Vec<Bytes, 3> = (0..comp)
                .map(|k| enter_frame(k, 20.0 + k as f32, 1))
                .collect();
            run(&mut c, 2, &d, &enters);
            let h = digest(&c);
            rx.extend((0..comp).map(|k| ack_frame(k, held, h, 2)));
            (3, d)
        }
        Stage::Exit => {
            // this car yields (the others have smaller MTIs) and waits for them
            run(&mut c, 1, &d, &[]);
            let enters: heapless::Vec<Bytes, 3> = (0..comp)
                .map(|k| enter_frame(k, 11.0 + 0.1 * k as f32, 1))
                .collect();
            run(&mut c, 2, &d, &enters);
            let h = digest(&c);
            let acks: heapless::Vec<Bytes, 3> =
                (0..comp).map(|k| ack_frame(k, held, h, 2)).collect();
            run(&mut c, 3, &d, &acks);
            (4, others(comp, Light::Decided))
        }
    };
    noise(&mut rx, slot - 1);
    Some(Prepared {
        controller: c,
        slot,
        own: own(slot),
        others: others_now,
        rx,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::Phase;

    #[test]
    fn stages_reach_their_phase() {
        fn completes<const N: usize>() {
            let p = prepare::<N>(Stage::Ack).unwrap();
            let mut c = p.controller.clone();
            assert_eq!(c.phase(), Phase::Ack);
            let out = p.step(&mut c);
            assert!(out
                .decision
                .events
                .iter()
                .any(|e| matches!(e, crate::Event::MainCtrl { .. })));
            assert!(matches!(c.phase(), Phase::Proceed | Phase::Yield));
        }
        completes::<2>();
        completes::<4>();
        completes::<8>();
        assert_eq!(
            prepare::<4>(Stage::Exit).unwrap().controller.phase(),
            Phase::Yield
        );
        assert_eq!(
            prepare::<2>(Stage::Enter).unwrap().controller.phase(),
            Phase::Enter
        );
        assert_eq!(
            prepare::<8>(Stage::Sd).unwrap().controller.phase(),
            Phase::Approach
        );
        assert_eq!(prepare::<8>(Stage::Sd).unwrap().rx.len(), 5);
    }
}
