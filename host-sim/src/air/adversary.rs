//! A radio adversary without keys (`docs/SECURITY.md`): it hears every frame and may put any
//! bytes on the air, ahead of the genuine frames. What it can forge, per receiver and slot:
//!
//! * **replay** — a genuine frame sent earlier (the last slot's, or the sender's first frame of
//!   its round), unchanged: it carries its old slot and is dropped as stale;
//! * **conflicting** — a fresh `MSGENTER` with a real car's UID and lane and another `τ_MTI`
//!   (5 s earlier or later), which is what the "forged first" attack of issue 11 sends;
//! * **Sybil** — a fresh `MSGENTER` of an identity that does not exist, on a real car's lane or
//!   on an empty lane.
//!
//! * **forged `MSGACK`** — a fresh `MSGACK` with a real car's UID certifying exactly what the
//!   receiver certified in its own last frame (which the adversary heard);
//! * **restamped** — a genuine frame sent earlier with the current slot written over its own,
//!   signatures and all: fresh-looking, so only a signature over the slot can tell.
//!
//! With signed frames every forgery carries the best seal the adversary has: the genuine
//! signature of the frame it altered (valid for the original bytes only). It has no key.
//!
//! The exhaustive checker ([`crate::check`]) explores every choice of this menu on top of every
//! loss pattern; the simulator ([`crate::world`]) draws from it at random (`--attacks`). Without
//! authenticated frames nothing distinguishes a forged `MSGACK` from a genuine one, so that class
//! is not in [`AttackClass::ALL`] (the classes the unsigned protocol withstands): it is what
//! signed frames are for (`docs/SECURITY.md`).

use ftic_core::junction::geometry::Turn;
use ftic_core::junction::model::{Junction, LaneId};
use ftic_core::wire::message::{Sealed, Signature};
use ftic_core::{Arm, Frame, MsgAck, MsgEnter, Route};
use rand::{Rng, RngCore};
use serde::{Deserialize, Serialize};

/// Offset of a conflicting `MSGENTER`'s `τ_MTI` from the genuine one, seconds: larger than
/// `τ_TH`, so that it moves the forged car across the receiver in the crossing order.
pub const TAU_SHIFT_S: f32 = 5.0;

/// UID of a Sybil identity on car `j`'s lane (`SYBIL_UID + j`), or on an empty lane
/// (`SYBIL_UID + 100`).
pub const SYBIL_UID: u32 = 9000;

/// A class of injected frames.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum AttackClass {
    /// A genuine frame of an earlier slot, unchanged.
    Replay,
    /// A fresh `MSGENTER` with a real UID and lane and another `τ_MTI`.
    Conflicting,
    /// A fresh `MSGENTER` of an identity that does not exist.
    Sybil,
    /// A fresh `MSGACK` of a real car certifying what the receiver certified.
    ForgedAck,
    /// A genuine earlier frame with the current slot written over its own.
    Restamp,
}

impl AttackClass {
    /// The classes unsigned frames withstand (all but [`AttackClass::ForgedAck`] and
    /// [`AttackClass::Restamp`], which only signatures can stop).
    pub const ALL: [AttackClass; 3] = [
        AttackClass::Replay,
        AttackClass::Conflicting,
        AttackClass::Sybil,
    ];

    /// Every class: what signed frames withstand.
    pub const SIGNED: [AttackClass; 5] = [
        AttackClass::Replay,
        AttackClass::Conflicting,
        AttackClass::Sybil,
        AttackClass::ForgedAck,
        AttackClass::Restamp,
    ];

    /// Its name in reports, on the command line and in files (`replay`, `conflicting`, `sybil`,
    /// `forged-ack`, `restamp`).
    pub fn name(self) -> &'static str {
        match self {
            AttackClass::Replay => "replay",
            AttackClass::Conflicting => "conflicting",
            AttackClass::Sybil => "sybil",
            AttackClass::ForgedAck => "forged-ack",
            AttackClass::Restamp => "restamp",
        }
    }

    /// The classes a protocol with (`signed`) or without signatures must withstand.
    pub fn withstood(signed: bool) -> &'static [AttackClass] {
        if signed {
            &AttackClass::SIGNED
        } else {
            &AttackClass::ALL
        }
    }
}

/// What the adversary heard, for the frames it forges in slot `slot` (read in `slot + 1`).
#[derive(Clone, Copy, Debug)]
pub struct Heard<'a> {
    /// The slot the forged frames claim.
    pub slot: u32,
    /// Per car, the frame it sent in `slot`.
    pub now: &'a [Option<Vec<u8>>],
    /// Per car, the frame it sent in the slot before.
    pub before: &'a [Option<Vec<u8>>],
    /// Per car, the first `MSGENTER` it sent (its round's), as bytes.
    pub first: &'a [Option<Vec<u8>>],
    /// The junction the cars cross, if not the paper's cross (the map is public: a Sybil on a
    /// free lane names one of its movements).
    pub junction: Option<&'a Junction>,
}

/// What an adversary remembers from earlier slots: per car, the frame it sent in the last slot
/// and the first frame with an `MSGENTER` it ever sent (what it can replay).
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Overheard {
    before: Vec<Option<Vec<u8>>>,
    first: Vec<Option<Vec<u8>>>,
}

impl Overheard {
    /// Nothing heard yet from `cars` cars.
    pub fn new(cars: usize) -> Overheard {
        Overheard {
            before: vec![None; cars],
            first: vec![None; cars],
        }
    }

    /// What the adversary knows when it forges for slot `slot`, having heard `now` in it.
    pub fn heard<'a>(&'a self, slot: u32, now: &'a [Option<Vec<u8>>]) -> Heard<'a> {
        Heard {
            slot,
            now,
            before: &self.before,
            first: &self.first,
            junction: None,
        }
    }

    /// Remembers slot's frames `now` (call after forging for that slot).
    pub fn remember(&mut self, now: &[Option<Vec<u8>>]) {
        for (f, b) in self.first.iter_mut().zip(now) {
            if f.is_none() && enter_of(b).is_some() {
                f.clone_from(b);
            }
        }
        self.before = now.to_vec();
    }

    /// Feeds what is remembered into `h` (the checker's state key).
    pub fn write_digest<H: std::hash::Hasher>(&self, h: &mut H) {
        for b in self.before.iter().chain(&self.first) {
            let b = b.as_deref().unwrap_or(&[]);
            h.write_usize(b.len());
            h.write(b);
        }
    }
}

fn sealed_of(bytes: &Option<Vec<u8>>) -> Option<Sealed> {
    Sealed::decode(bytes.as_deref()?).ok()
}

fn frame_of(bytes: &Option<Vec<u8>>) -> Option<Frame> {
    sealed_of(bytes).map(|s| s.frame)
}

fn enter_of(bytes: &Option<Vec<u8>>) -> Option<MsgEnter> {
    frame_of(bytes)?.enter
}

fn encode_frame(f: Sealed) -> Option<Vec<u8>> {
    f.encode_vec().ok().map(|b| b.to_vec())
}

/// An `MSGENTER` frame of `uid`, with `seal` (copied from a genuine frame).
fn encode(uid: u32, slot: u32, e: MsgEnter, seal: Option<Signature>) -> Option<Vec<u8>> {
    encode_frame(Frame::new(uid, slot, Some(e), None).with_seal(seal))
}

/// Every frame of `class` the adversary can inject into receiver `r`'s inbox, distinct.
pub fn forgeries(heard: &Heard<'_>, r: usize, class: AttackClass) -> Vec<Vec<u8>> {
    let candidates = match class {
        AttackClass::Replay => replays(heard, r),
        AttackClass::Conflicting => conflicting(heard, r),
        AttackClass::Sybil => sybils(heard, r),
        AttackClass::ForgedAck => forged_acks(heard, r),
        AttackClass::Restamp => restamps(heard, r),
    };
    let mut out: Vec<Vec<u8>> = Vec::new();
    for b in candidates.into_iter().flatten() {
        if !out.contains(&b) {
            out.push(b);
        }
    }
    out
}

/// The cars other than receiver `r`.
fn others(heard: &Heard<'_>, r: usize) -> impl Iterator<Item = usize> {
    (0..heard.now.len()).filter(move |&j| j != r)
}

/// Car `j`'s `MSGENTER` as heard, and the frame it came in (whose seal the adversary can copy).
fn known_frame(heard: &Heard<'_>, j: usize) -> Option<Sealed> {
    [&heard.now[j], &heard.first[j], &heard.before[j]]
        .into_iter()
        .filter_map(sealed_of)
        .find(|f| f.frame.enter.is_some())
}

/// [`AttackClass::Replay`]: the other cars' frames of the last slot and of their first slot.
fn replays(heard: &Heard<'_>, r: usize) -> Vec<Option<Vec<u8>>> {
    let mut out = Vec::new();
    for j in others(heard, r) {
        out.push(heard.before[j].clone());
        out.push(heard.first[j].clone().filter(|_| heard.slot > 1));
    }
    out
}

/// [`AttackClass::Conflicting`]: each other car's `MSGENTER` with its `τ_MTI` shifted both ways.
fn conflicting(heard: &Heard<'_>, r: usize) -> Vec<Option<Vec<u8>>> {
    let mut out = Vec::new();
    for j in others(heard, r) {
        let Some(f) = known_frame(heard, j) else {
            continue;
        };
        let Some(e) = f.frame.enter else { continue };
        for tau in [e.tau_mti + TAU_SHIFT_S, (e.tau_mti - TAU_SHIFT_S).max(0.0)] {
            let forged = MsgEnter { tau_mti: tau, ..e };
            out.push(encode(e.uid, heard.slot, forged, f.seal));
        }
    }
    out
}

/// [`AttackClass::Sybil`]: identities that do not exist, on the other cars' lanes and on a free
/// arm.
fn sybils(heard: &Heard<'_>, r: usize) -> Vec<Option<Vec<u8>>> {
    let known = |j: usize| known_frame(heard, j).and_then(|f| f.frame.enter);
    let used: Vec<Arm> = (0..heard.now.len())
        .filter_map(|j| known(j).and_then(|e| e.cross_route()).map(|r| r.clane()))
        .collect();
    let mut out = Vec::new();
    for j in others(heard, r) {
        let Some(f) = known_frame(heard, j) else {
            continue;
        };
        let Some(e) = f.frame.enter else { continue };
        let uid = SYBIL_UID + j as u32;
        let sybil = MsgEnter {
            uid,
            tau_mti: 0.0,
            ..e
        };
        out.push(encode(uid, heard.slot, sybil, f.seal));
    }
    let free = match heard.junction {
        Some(j) => free_movement(j, heard),
        None => Arm::ALL
            .iter()
            .find(|a| !used.contains(a))
            .map(|&arm| ftic_core::junction::cross::ids(Route::with_turn(arm, Turn::Straight))),
    };
    if let Some(ids) = free {
        let uid = SYBIL_UID + 100;
        // the map is public: the Sybil names the junction the cars it heard name
        let junction = (0..heard.now.len())
            .find_map(known)
            .map_or_else(ftic_core::junction::cross::default_digest, |e| e.junction);
        let e = MsgEnter::new(uid, ids, junction, 0.0).ok();
        out.push(e.and_then(|e| encode(uid, heard.slot, e, None)));
    }
    out
}

/// A movement of junction `j` from an incoming lane no heard `MSGENTER` names (its lane ids),
/// straight if that lane has one.
fn free_movement(j: &Junction, heard: &Heard<'_>) -> Option<(LaneId, LaneId)> {
    let used: Vec<LaneId> = (0..heard.now.len())
        .filter_map(|k| known_frame(heard, k).and_then(|f| f.frame.enter))
        .map(|e| e.from)
        .collect();
    let lane = j.incoming().iter().position(|l| !used.contains(&l.id))?;
    let from = j.incoming().get(lane)?.id;
    let of_lane: Vec<&ftic_core::junction::model::Movement> = j
        .movements()
        .iter()
        .filter(|m| usize::from(m.from().index()) == lane)
        .collect();
    let m = of_lane
        .iter()
        .find(|m| m.turn() == Turn::Straight)
        .or(of_lane.first())?;
    let to = j.outgoing().get(usize::from(m.to().index()))?.id;
    Some((from, to))
}

/// [`AttackClass::ForgedAck`]: `MSGACK`s of the other cars certifying what receiver `r`
/// certified, under `r`'s own signature (the only one over this set and slot).
fn forged_acks(heard: &Heard<'_>, r: usize) -> Vec<Option<Vec<u8>>> {
    let Some(own) = sealed_of(&heard.now[r]) else {
        return Vec::new();
    };
    let Some(mine) = own.frame.ack else {
        return Vec::new();
    };
    let seal = own.seal;
    others(heard, r)
        .filter_map(|j| known_frame(heard, j).and_then(|f| f.frame.enter))
        .map(|e| {
            let ack = MsgAck::new(e.uid, mine.held, mine.digest);
            encode_frame(Frame::new(e.uid, heard.slot, None, Some(ack)).with_seal(seal))
        })
        .collect()
}

/// [`AttackClass::Restamp`]: the other cars' earlier frames with the current slot written over
/// their own.
fn restamps(heard: &Heard<'_>, r: usize) -> Vec<Option<Vec<u8>>> {
    let mut out = Vec::new();
    for j in others(heard, r) {
        for old in [&heard.before[j], &heard.first[j]] {
            let Some(f) = sealed_of(old).filter(|f| f.frame.slot != heard.slot) else {
                continue;
            };
            let restamped = Frame {
                slot: heard.slot,
                ..f.frame
            };
            out.push(encode_frame(restamped.with_seal(f.seal)));
        }
    }
    out
}

/// A random adversary in the simulator: in every slot, each receiver gets one forged frame with
/// probability `rate` (ahead of the genuine ones), until `budget` frames are spent.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct AdversaryConfig {
    /// The classes it draws from (uniformly).
    pub classes: Vec<AttackClass>,
    /// Probability per receiver and slot of an injection.
    pub rate: f64,
    /// Most frames injected in the run.
    pub budget: u32,
}

/// The running adversary of one simulation.
#[derive(Clone, Debug)]
pub struct Adversary {
    config: AdversaryConfig,
    overheard: Overheard,
    /// The junction, if not the paper's cross ([`Heard::junction`]).
    junction: Option<std::sync::Arc<crate::junction::Map>>,
    /// Frames injected so far.
    pub injected: u32,
}

impl Adversary {
    /// An adversary for `cars` cars.
    pub fn new(config: AdversaryConfig, cars: usize) -> Adversary {
        Adversary {
            config,
            overheard: Overheard::new(cars),
            junction: None,
            injected: 0,
        }
    }

    /// The same adversary on junction `map` (`None`: the paper's cross).
    pub fn on_junction(self, map: Option<std::sync::Arc<crate::junction::Map>>) -> Adversary {
        Adversary {
            junction: map,
            ..self
        }
    }

    /// Hears slot `slot`'s frames (`now`, per car of the world) and returns, per car, the frames
    /// to put ahead of its genuine inbox for the next slot.
    pub fn act(
        &mut self,
        slot: u32,
        now: &[Option<Vec<u8>>],
        rng: &mut impl RngCore,
    ) -> Vec<Vec<Vec<u8>>> {
        let mut heard = self.overheard.heard(slot, now);
        heard.junction = self.junction.as_deref().map(|m| &m.junction);
        let mut inject = vec![Vec::new(); now.len()];
        for (r, inbox) in inject.iter_mut().enumerate() {
            if self.config.classes.is_empty() || self.injected >= self.config.budget {
                break;
            }
            if !rng.random_bool(self.config.rate.clamp(0.0, 1.0)) {
                continue;
            }
            let class = self.config.classes[rng.random_range(0..self.config.classes.len())];
            let menu = forgeries(&heard, r, class);
            if menu.is_empty() {
                continue;
            }
            inbox.push(menu[rng.random_range(0..menu.len())].clone());
            self.injected += 1;
        }
        self.overheard.remember(now);
        inject
    }
}

impl std::str::FromStr for AttackClass {
    type Err = crate::error::SimError;
    /// One of [`AttackClass::name`]'s names.
    fn from_str(s: &str) -> Result<AttackClass, Self::Err> {
        AttackClass::SIGNED
            .into_iter()
            .find(|c| c.name() == s)
            .ok_or_else(|| crate::error::SimError::Usage(format!("unknown attack class `{s}`")))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn frame(uid: u32, arm: Arm, slot: u32) -> Option<Vec<u8>> {
        let e = MsgEnter::new(
            uid,
            ftic_core::junction::cross::ids(Route::with_turn(arm, Turn::Left)),
            ftic_core::junction::cross::default_digest(),
            4.0,
        )
        .unwrap();
        encode(uid, slot, e, None)
    }

    #[test]
    fn the_menu_forges_what_it_says() {
        let now = [frame(1, Arm::A1, 3), frame(2, Arm::A2, 3)];
        let before = [frame(1, Arm::A1, 2), frame(2, Arm::A2, 2)];
        let first = [frame(1, Arm::A1, 1), frame(2, Arm::A2, 1)];
        let heard = Heard {
            slot: 3,
            now: &now,
            before: &before,
            first: &first,
            junction: None,
        };
        let decode = |b: &Vec<u8>| Frame::decode(b).unwrap();
        let replays = forgeries(&heard, 0, AttackClass::Replay);
        assert_eq!(replays.len(), 2);
        assert!(replays
            .iter()
            .all(|b| decode(b).sender == 2 && decode(b).slot < 3));
        let conflicting = forgeries(&heard, 0, AttackClass::Conflicting);
        assert_eq!(conflicting.len(), 2);
        for b in &conflicting {
            let f = decode(b);
            let e = f.enter.unwrap();
            assert_eq!(
                (f.sender, f.slot, e.cross_route().unwrap().clane()),
                (2, 3, Arm::A2)
            );
            assert!((e.tau_mti - 4.0).abs() >= 4.0);
        }
        let sybils = forgeries(&heard, 0, AttackClass::Sybil);
        let lanes: Vec<Arm> = sybils
            .iter()
            .map(|b| decode(b).enter.unwrap().cross_route().unwrap().clane())
            .collect();
        assert_eq!(lanes, vec![Arm::A2, Arm::A3]);
        assert!(sybils.iter().all(|b| decode(b).sender >= SYBIL_UID));
    }

    /// On another junction the Sybil on a free lane names a movement of that junction, from an
    /// incoming lane no heard car names (not a cross lane, which the cars would drop unread).
    #[test]
    fn a_sybil_on_a_free_lane_names_a_movement_of_the_junction() {
        let Some(Ok(t)) = crate::junction::builtin("t") else {
            panic!("t does not load");
        };
        let j = &t.junction;
        let m = j.movements()[0];
        let ids = (
            j.incoming()[usize::from(m.from().index())].id,
            j.outgoing()[usize::from(m.to().index())].id,
        );
        let e = MsgEnter::new(1, ids, j.digest(), 4.0).unwrap();
        let now = [encode(1, 3, e, None)];
        let heard = Heard {
            slot: 3,
            now: &now,
            before: &now,
            first: &now,
            junction: Some(j),
        };
        let sybils = forgeries(&heard, 1, AttackClass::Sybil);
        let free: Vec<MsgEnter> = sybils
            .iter()
            .filter_map(|b| Frame::decode(b).ok()?.enter)
            .filter(|e| e.uid == SYBIL_UID + 100)
            .collect();
        assert_eq!(free.len(), 1, "{sybils:?}");
        let (from, to) = (free[0].from, free[0].to);
        assert_ne!(from, ids.0);
        let (fin, tout) = (j.incoming_lane(from).unwrap(), j.outgoing_lane(to).unwrap());
        assert!(j.movement_between(fin, tout).is_some());
        assert_eq!(free[0].junction, j.digest());
    }
}
