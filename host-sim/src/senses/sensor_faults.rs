//! Faults of a car's sensors for the other cars (outside the paper's model, which assumes the
//! sensors see every car within the horizon): channel-like models applied to the detections
//! after the noise. Own-state sensors and the obstacle-ahead sensor are not affected. The
//! core's side is `ftic_core::perceive::crosscheck` (`docs/PROTOCOL.md` §12).
//!
//! * [`SensorFault::Miss`] — each detection is lost with probability `p` per slot.
//! * [`SensorFault::False`] — with probability `p` per slot a phantom car appears on a random
//!   other arm, approaching, unlit.
//! * [`SensorFault::Stuck`] — from world slot `at` on, the sensor repeats the detections of the
//!   slot before.
//! * [`SensorFault::Blind`] — cars on arm `arm` (lane number 1..=4) are never seen.
//! * [`SensorFault::Turn`] — the turn indicator of each car is misread with probability `p`
//!   (drawn once per car and run: a misclassifying camera), as the next turn (right → straight →
//!   left → right).
//!
//! The draws come from the car's own seeded stream, so faults do not shift the world's.
//!
//! A fault hits the car's primary channel; with two channels ([`crate::senses::sensors::SensorConfig::channels`])
//! the healthy secondary channel is fused in ([`crate::senses::sensor_fusion`]).

use crate::error::RangeError;
use crate::senses::sensor_fusion::Fusion;
use ftic_core::junction::geometry::Turn;
use ftic_core::junction::model::{InLane, MAX_INCOMING};
use ftic_core::{DetectedCar, Light, Zone};
use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};

/// Track ids of phantom detections start here (real tracks are car indices).
pub const PHANTOM_TRACK: u16 = 60_000;

/// The sensor fault of one car.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case", tag = "kind", deny_unknown_fields)]
pub enum SensorFault {
    /// Sees every car within the horizon (the paper's model).
    #[default]
    None,
    /// Each detection lost with probability `p` per slot.
    Miss {
        /// Probability per detection and slot, in `[0, 1]`.
        p: f64,
    },
    /// A phantom car with probability `p` per slot.
    False {
        /// Probability per slot, in `[0, 1]`.
        p: f64,
    },
    /// Frozen from world slot `at` on.
    Stuck {
        /// First frozen slot.
        at: u32,
    },
    /// Never sees cars on this arm.
    Blind {
        /// Lane number of the arm, 1..=4.
        arm: u8,
    },
    /// Misreads each car's turn indicator with probability `p` (once per car and run).
    Turn {
        /// Probability per car, in `[0, 1]`.
        p: f64,
    },
}

impl SensorFault {
    /// True for perfect sensors (serde's `skip_serializing_if` form).
    pub fn is_none(f: &SensorFault) -> bool {
        *f == SensorFault::None
    }

    /// `Err` with the reason if a field is out of range.
    pub fn validate(&self) -> Result<(), RangeError> {
        match *self {
            SensorFault::Miss { p } | SensorFault::False { p } | SensorFault::Turn { p }
                if !(0.0..=1.0).contains(&p) =>
            {
                Err(RangeError::Probability(p))
            }
            SensorFault::Blind { arm } if !(1..=MAX_INCOMING as u8).contains(&arm) => {
                Err(RangeError::Arm(arm))
            }
            _ => Ok(()),
        }
    }
}

/// A car's sensor fault with its seeded stream and, once stuck, the frozen detections; the
/// fusion with the secondary channel and that channel's own noise stream.
#[derive(Clone, Debug)]
pub struct CarSensors {
    fault: SensorFault,
    rng: ChaCha8Rng,
    last: Vec<DetectedCar>,
    noise: ChaCha8Rng,
    fusion: Fusion,
    /// Per track, whether [`SensorFault::Turn`] misreads it.
    turns: std::collections::BTreeMap<u16, bool>,
    /// The junction's incoming lanes (where a phantom can appear).
    lanes: u8,
}

impl CarSensors {
    /// The sensors of car `uid` in a scenario seeded with `seed`, at a junction of `lanes`
    /// incoming lanes.
    pub fn new(fault: SensorFault, seed: u64, uid: u32, lanes: u8) -> CarSensors {
        let stream = seed ^ (u64::from(uid) << 32) ^ 0x5E45_0F17;
        CarSensors {
            fault,
            rng: ChaCha8Rng::seed_from_u64(stream),
            last: Vec::new(),
            noise: ChaCha8Rng::seed_from_u64(stream ^ 0x2C4A_77E1_0000_0000),
            fusion: Fusion::default(),
            turns: Default::default(),
            lanes,
        }
    }

    /// True if the primary channel has a fault. Two healthy channels report the same tracks
    /// and the fusion keeps the primary's readings, so only a faulty car needs its secondary.
    pub fn is_faulty(&self) -> bool {
        self.fault != SensorFault::None
    }

    /// The secondary channel's own noise stream.
    pub fn secondary_noise(&mut self) -> &mut ChaCha8Rng {
        &mut self.noise
    }

    /// Applies the fault to the primary channel's `dets` ([`CarSensors::apply`]) and fuses the
    /// healthy `secondary` channel's detections in, with `confirm` a track of one channel only
    /// from its second report in a row ([`Fusion::fuse`]).
    pub fn apply_fused(
        &mut self,
        t: u32,
        own: InLane,
        dets: &mut Vec<DetectedCar>,
        secondary: &[DetectedCar],
        confirm: bool,
    ) {
        self.apply(t, own, dets);
        self.fusion.fuse(dets, secondary, confirm);
    }

    /// Applies the fault to world slot `t`'s detections of a car on incoming lane `own` (one
    /// channel).
    pub fn apply(&mut self, t: u32, own: InLane, dets: &mut Vec<DetectedCar>) {
        match self.fault {
            SensorFault::None => {}
            SensorFault::Miss { p } => dets.retain(|_| !self.rng.random_bool(p.clamp(0.0, 1.0))),
            SensorFault::False { p } => {
                if self.rng.random_bool(p.clamp(0.0, 1.0)) {
                    dets.push(self.phantom(own));
                }
            }
            SensorFault::Stuck { at } => {
                if t >= at {
                    dets.clone_from(&self.last);
                    return;
                }
            }
            SensorFault::Blind { arm } => dets.retain(|d| d.lane.index() + 1 != arm),
            SensorFault::Turn { p } => {
                for d in dets.iter_mut() {
                    if self.misreads(d.track, p) {
                        d.indicator = d.indicator.map(next_turn);
                    }
                }
            }
        }
        // only a sensor that will freeze needs the last view
        if matches!(self.fault, SensorFault::Stuck { .. }) {
            self.last.clone_from(dets);
        }
    }

    /// True if this car's indicator is misread ([`SensorFault::Turn`]): drawn once per track.
    fn misreads(&mut self, track: u16, p: f64) -> bool {
        let rng = &mut self.rng;
        *self
            .turns
            .entry(track)
            .or_insert_with(|| rng.random_bool(p.clamp(0.0, 1.0)))
    }

    /// A phantom car on another incoming lane than `own`.
    fn phantom(&mut self, own: InLane) -> DetectedCar {
        let others: Vec<InLane> = (0..self.lanes)
            .filter_map(InLane::new)
            .filter(|l| *l != own)
            .collect();
        let lane = match others.len() {
            0 => own,
            n => others[self.rng.random_range(0..n)],
        };
        DetectedCar {
            track: PHANTOM_TRACK + self.rng.random_range(0..1000),
            lane,
            distance_m: self.rng.random_range(5.0..150.0),
            speed: self.rng.random_range(5.0..14.0),
            zone: Zone::Approaching,
            light: Light::Off,
            indicator: None,
        }
    }
}

/// The turn after `t` in the order right, straight, left, right: what a misread shows.
fn next_turn(t: Turn) -> Turn {
    match t {
        Turn::Right => Turn::Straight,
        Turn::Straight => Turn::Left,
        Turn::Left => Turn::Right,
    }
}

/// The kinds of sensor fault, for drawing only one of them.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SensorFaultKind {
    /// [`SensorFault::Miss`].
    Miss,
    /// [`SensorFault::False`].
    False,
    /// [`SensorFault::Stuck`].
    Stuck,
    /// [`SensorFault::Blind`].
    Blind,
    /// [`SensorFault::Turn`].
    Turn,
}

impl SensorFaultKind {
    /// Every kind.
    pub const ALL: [SensorFaultKind; 5] = [
        SensorFaultKind::Miss,
        SensorFaultKind::False,
        SensorFaultKind::Stuck,
        SensorFaultKind::Blind,
        SensorFaultKind::Turn,
    ];

    /// Its name on the command line (`miss`, `false`, `stuck`, `blind`, `turn`).
    pub fn name(self) -> &'static str {
        match self {
            SensorFaultKind::Miss => "miss",
            SensorFaultKind::False => "false",
            SensorFaultKind::Stuck => "stuck",
            SensorFaultKind::Blind => "blind",
            SensorFaultKind::Turn => "turn",
        }
    }
}

impl std::str::FromStr for SensorFaultKind {
    type Err = crate::error::SimError;
    /// One of [`SensorFaultKind::name`]'s names.
    fn from_str(s: &str) -> Result<SensorFaultKind, Self::Err> {
        SensorFaultKind::ALL
            .into_iter()
            .find(|k| k.name() == s)
            .ok_or_else(|| {
                crate::error::SimError::Usage(format!("unknown sensor fault kind `{s}`"))
            })
    }
}

/// A random sensor fault, as the sweeps draw one: missed detections (p 0.05–0.5), phantoms
/// (p 0.05–0.3), stuck from a slot in `1..=200`, or blind to a random other arm; of `kind` only
/// if given.
pub fn random_fault(
    rng: &mut impl Rng,
    (own_lane, lanes): (u8, u8),
    kind: Option<SensorFaultKind>,
) -> SensorFault {
    let k = rng.random_range(0..5);
    let k = match kind {
        None => k,
        Some(SensorFaultKind::Miss) => 0,
        Some(SensorFaultKind::False) => 1,
        Some(SensorFaultKind::Stuck) => 2,
        Some(SensorFaultKind::Blind) => 3,
        Some(SensorFaultKind::Turn) => 4,
    };
    match k {
        0 => SensorFault::Miss {
            p: rng.random_range(0.05..=0.5),
        },
        1 => SensorFault::False {
            p: rng.random_range(0.05..=0.3),
        },
        2 => SensorFault::Stuck {
            at: rng.random_range(1..=200),
        },
        4 => SensorFault::Turn {
            p: rng.random_range(0.3..=1.0),
        },
        _ => {
            let lanes = lanes.max(2);
            let arm = (own_lane + rng.random_range(1..=lanes - 1) - 1) % lanes + 1;
            SensorFault::Blind { arm }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use ftic_core::Arm;

    fn det(track: u16, arm: Arm) -> DetectedCar {
        DetectedCar {
            track,
            lane: arm.in_lane(),
            distance_m: 50.0,
            speed: 10.0,
            zone: Zone::Approaching,
            light: Light::Sd,
            indicator: None,
        }
    }

    #[test]
    fn each_fault_changes_the_detections_as_described() {
        let all = vec![det(1, Arm::A2), det(2, Arm::A3)];
        let run = |f: SensorFault, slots: u32| {
            let mut s = CarSensors::new(f, 1, 1, 4);
            (1..=slots)
                .map(|t| {
                    let mut d = all.clone();
                    if t >= 3 {
                        d[0].distance_m -= t as f32;
                    }
                    s.apply(t, Arm::A1.in_lane(), &mut d);
                    d
                })
                .collect::<Vec<_>>()
        };
        assert!(run(SensorFault::None, 4).iter().all(|d| d.len() == 2));
        assert!(run(SensorFault::Miss { p: 1.0 }, 4)
            .iter()
            .all(|d| d.is_empty()));
        let phantoms = run(SensorFault::False { p: 1.0 }, 4);
        assert!(phantoms
            .iter()
            .all(|d| d.len() == 3 && d[2].track >= PHANTOM_TRACK));
        assert!(phantoms.iter().all(|d| d[2].lane != Arm::A1.in_lane()));
        let stuck = run(SensorFault::Stuck { at: 3 }, 5);
        assert_eq!(stuck[2], stuck[1]);
        assert_eq!(stuck[4], stuck[1]);
        let blind = run(SensorFault::Blind { arm: 2 }, 2);
        assert!(blind
            .iter()
            .all(|d| d.len() == 1 && d[0].lane == Arm::A3.in_lane()));
    }

    #[test]
    fn out_of_range_faults_are_rejected() {
        assert!(SensorFault::Miss { p: -0.1 }.validate().is_err());
        assert!(SensorFault::Blind { arm: 17 }.validate().is_err());
        assert!(SensorFault::Blind { arm: 0 }.validate().is_err());
        assert!(SensorFault::Stuck { at: 9 }.validate().is_ok());
    }

    #[test]
    fn random_blind_arms_are_other_arms() {
        let mut rng = ChaCha8Rng::seed_from_u64(3);
        for _ in 0..200 {
            if let SensorFault::Blind { arm } = random_fault(&mut rng, (2, 4), None) {
                assert!(arm != 2 && (1..=4).contains(&arm));
            }
        }
    }
}
