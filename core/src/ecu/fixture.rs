//! Benchmark fixtures (feature `fixtures`): one controller brought to a given stage of a round,
//! with the inputs of its next step, so that the host's criterion benchmarks and the firmware's
//! cycle counts measure the very same step.
//!
//! On the paper's cross ([`prepare`]) the car is on `A1` going straight, with up to three
//! competitors on `A2..A4` (as many as the geometry allows), and, for a capacity above three,
//! frames of non-members (ignored `MSGACK`s) to fill the receive path up to the capacity. On any
//! junction ([`prepare_on_junction`]) the car drives a given movement and the competitors come
//! from the first three other incoming lanes ([`Site::on`]).

use crate::junction::cross::in_lane;
use crate::junction::geometry::{Arm, Route, Turn};
use crate::junction::model::{InLane, Junction, JunctionDigest, LaneId, LaneSet, MovementId};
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

/// Where a fixture's cars drive: the own car's incoming lane and up to three competitors'
/// lanes and movements (the lane ids their `MSGENTER`s name), on one junction.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Site {
    /// The own car's incoming lane.
    pub own_lane: InLane,
    /// Per competitor, its incoming lane and its movement's lane ids.
    pub competitors: [(InLane, (LaneId, LaneId)); 3],
    /// How many of `competitors` there are (1..=3).
    pub n: usize,
    /// The junction's description digest (what the frames carry).
    pub digest: JunctionDigest,
    /// How far out the competitors are sensed, metres (competitor `k` `k` m farther): on the
    /// cross 150; on another junction 120, so that the `τ_MTI`s the stages claim stay plausible
    /// (§16 of docs/PROTOCOL.md: a junction's `x_S` lies farther past the line than the cross's).
    pub distance_m: f32,
}

impl Site {
    /// The paper's cross at the default lane width: the own car on `A1`, competitor `k` on
    /// [`arm`]`(k)` going straight.
    pub fn cross() -> Site {
        let comp = |k: usize| {
            let route = Route::with_turn(arm(k), Turn::Straight);
            (in_lane(arm(k)), crate::junction::cross::ids(route))
        };
        Site {
            own_lane: in_lane(Arm::A1),
            competitors: [comp(0), comp(1), comp(2)],
            n: 3,
            digest: crate::junction::cross::default_digest(),
            distance_m: 150.0,
        }
    }

    /// Junction `j` with the own car on movement `own`: a competitor on each of the first three
    /// other incoming lanes that have a movement (its first); `None` if `own` is not one of
    /// `j`'s movements or no other lane has a movement.
    pub fn on(j: &Junction, own: MovementId) -> Option<Site> {
        let own_lane = j.movement(own)?.from();
        let mut competitors = [(own_lane, (LaneId(0), LaneId(0))); 3];
        let mut n = 0;
        for (k, lane) in j.incoming().iter().enumerate() {
            if n == 3 || k == usize::from(own_lane.index()) {
                continue;
            }
            let first = j
                .movements()
                .iter()
                .find(|m| usize::from(m.from().index()) == k);
            if let (Some(m), Some(slot)) = (first, competitors.get_mut(n)) {
                let to = j.outgoing().get(usize::from(m.to().index()))?.id;
                *slot = (m.from(), (lane.id, to));
                n += 1;
            }
        }
        (n > 0).then_some(Site {
            own_lane,
            competitors,
            n,
            digest: j.digest(),
            distance_m: 120.0,
        })
    }

    /// Competitor `k`'s lane and movement (cycling through the competitors).
    fn competitor(&self, k: usize) -> (InLane, (LaneId, LaneId)) {
        let c = self.competitors;
        c.get(k % self.n.clamp(1, 3)).copied().unwrap_or(c[0])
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

/// `n` detected competitors with `light`, on the cross.
pub fn others(n: usize, light: Light) -> heapless::Vec<DetectedCar, MAX_INPUTS> {
    others_on(&Site::cross(), n, light)
}

/// `n` detected competitors with `light`, on `site`'s lanes.
pub fn others_on(site: &Site, n: usize, light: Light) -> heapless::Vec<DetectedCar, MAX_INPUTS> {
    (0..n.min(MAX_INPUTS))
        .map(|k| DetectedCar {
            track: k as u16,
            lane: site.competitor(k).0,
            distance_m: site.distance_m + k as f32,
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

/// Competitor `k`'s `MSGENTER` with `τ_MTI = tau`, sent in `slot`, on the cross.
pub fn enter_frame(k: usize, tau: f32, slot: u32) -> Bytes {
    enter_frame_on(&Site::cross(), k, tau, slot)
}

/// Competitor `k`'s `MSGENTER` with `τ_MTI = tau`, sent in `slot`, on `site`.
pub fn enter_frame_on(site: &Site, k: usize, tau: f32, slot: u32) -> Bytes {
    let uid = 10 + k as u32;
    let ids = site.competitor(k).1;
    let enter = MsgEnter::new(uid, ids, site.digest, tau).ok();
    encode(Frame::new(uid, slot, enter, None))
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
    noise_frame_on(&Site::cross(), k, slot)
}

/// [`noise_frame`] on `site` (certifying the own lane).
pub fn noise_frame_on(site: &Site, k: usize, slot: u32) -> Bytes {
    let uid = 100 + k as u32;
    let ack = MsgAck::new(uid, LaneSet::single(site.own_lane), HeldDigest::default());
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

/// The fixtures' parameters: the defaults with yield to SD and follow in order off
/// ([`crate::rules::Rules::yield_to_sd`], [`crate::rules::Rules::follow_in_order`]), so that a
/// car without priority exists and waits for an exit as Alg. 2b has it — the step [`Stage::Exit`]
/// measures (with the defaults every member proceeds, or one without priority falls back to SD,
/// a cheaper step) — and unsigned
/// frames: the fixtures measure the protocol's step; the signed step's cost is the firmware's
/// `synthetic` measurement (which switches signing on).
pub fn fixture_params() -> Params {
    Params {
        rules: crate::Rules {
            yield_to_sd: false,
            follow_in_order: false,
            ..Params::unsigned().rules
        },
        ..Params::unsigned()
    }
}

/// The controller with capacity `N` brought to `stage` on the paper's cross; `None` only if
/// `N` is not a valid capacity.
pub fn prepare<const N: usize>(stage: Stage) -> Option<Prepared<N>> {
    let route = Route::with_turn(Arm::A1, Turn::Straight);
    let c: Controller<N> = Controller::new(1, route, fixture_params()).ok()?;
    prepare_from(c, &Site::cross(), stage)
}

/// The controller with capacity `N` on movement `own` of junction `j` brought to `stage`, its
/// competitors from [`Site::on`]; `None` if `N` is not a valid capacity or `j` has no such
/// movement or no other lane.
pub fn prepare_on_junction<const N: usize>(
    j: &Junction,
    own: MovementId,
    stage: Stage,
) -> Option<Prepared<N>> {
    let site = Site::on(j, own)?;
    let c: Controller<N> = Controller::on_junction(1, j, own, fixture_params()).ok()?;
    prepare_from(c, &site, stage)
}

/// Controller `c` brought to `stage` on `site`.
fn prepare_from<const N: usize>(
    mut c: Controller<N>,
    site: &Site,
    stage: Stage,
) -> Option<Prepared<N>> {
    let comp = N.min(site.n);
    let held = (0..comp).fold(LaneSet::single(site.own_lane), |s, k| {
        s.with(site.competitor(k).0)
    });
    let mut rx: heapless::Vec<Bytes, MAX_INPUTS> = heapless::Vec::new();
    let noise = |rx: &mut heapless::Vec<Bytes, MAX_INPUTS>, slot: u32| {
        for k in 0..N.saturating_sub(comp) {
            let _ = rx.push(noise_frame_on(site, k, slot));
        }
    };
    let others = |n: usize, light: Light| others_on(site, n, light);
    let enter_frame = |k: usize, tau: f32, slot: u32| enter_frame_on(site, k, tau, slot);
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

    /// The ACK stage's step runs MAINCTRL and decides.
    fn completes<const N: usize>(p: Prepared<N>) {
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

    #[test]
    fn stages_reach_their_phase() {
        completes(prepare::<2>(Stage::Ack).unwrap());
        completes(prepare::<4>(Stage::Ack).unwrap());
        completes(prepare::<8>(Stage::Ack).unwrap());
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

    /// On another junction (the builder's T) the stages are reached as on the cross, with the
    /// competitors its other two lanes hold and the rest of the capacity filled with noise.
    #[test]
    fn stages_reach_their_phase_on_a_junction() {
        let j = crate::junction::build::tests::t_junction().build().unwrap();
        // the stem's left turn: it conflicts with both competitors' movements (lanes 2 and 3)
        let own = MovementId(1);
        let p = prepare_on_junction::<4>(&j, own, Stage::Ack).unwrap();
        assert_eq!(p.rx.len(), 2 + 2, "two ACKs and two noise frames");
        completes(p);
        let exit = prepare_on_junction::<4>(&j, own, Stage::Exit).unwrap();
        assert_eq!(exit.controller.phase(), Phase::Yield);
        let enter = prepare_on_junction::<2>(&j, own, Stage::Enter).unwrap();
        assert_eq!(enter.controller.phase(), Phase::Enter);
        assert!(prepare_on_junction::<4>(&j, MovementId(40), Stage::Ack).is_none());
    }
}
