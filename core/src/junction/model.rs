//! The junction model: any junction as incoming and outgoing lanes, the movements between them,
//! and the conflict zones each movement passes (`docs/JUNCTIONS.md`).
//!
//! This generalizes the paper's intersection (Sec. III-A): its four subsections `S1..S4` are four
//! zones, its routes `(CLANE, NLANE)` twelve movements, and its collision area `COL` of two routes
//! (Sec. III-C) the zones two movements share ([`Junction::col`]). Two movements can collide iff
//! they share a zone — crossing paths, paths merging onto one outgoing lane and paths leaving one
//! incoming lane all share one; [`crate::junction::build`] refuses a description in which a merge
//! or a shared incoming lane has no zone. A junction is built and validated once
//! ([`crate::junction::build::JunctionBuilder`]) and then only read.
//!
//! Fixed capacity, no allocation: at most [`MAX_INCOMING`] incoming and [`MAX_OUTGOING`] outgoing
//! lanes, [`MAX_MOVEMENTS`] movements, [`MAX_ZONES`] zones and [`MAX_VISITS`] zones along one
//! movement.

use crate::junction::geometry::Turn;
use core::fmt;
use serde::{Deserialize, Serialize};

/// Largest number of incoming lanes (a lane set is a 16-bit mask).
pub const MAX_INCOMING: usize = 16;
/// Largest number of outgoing lanes.
pub const MAX_OUTGOING: usize = 16;
/// Largest number of movements (incoming lane → outgoing lane).
pub const MAX_MOVEMENTS: usize = 40;
/// Largest number of conflict zones (a zone set is a 64-bit mask).
pub const MAX_ZONES: usize = 64;
/// Largest number of zones one movement passes.
pub const MAX_VISITS: usize = 12;

/// A lane's identifier as the junction's description gives it (and as the wire names it, like
/// J2735 MAP's `laneID`): unique among the junction's lanes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct LaneId(pub u8);

impl fmt::Display for LaneId {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "lane {}", self.0)
    }
}

/// An incoming lane by its dense index `0..incoming().len()`, in the junction's precedence order.
///
/// On the wire of the ECU link (postcard) it is one byte, the index; decoding refuses an index
/// of [`MAX_INCOMING`] or more ([`LaneIndexError`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(try_from = "u8", into = "u8")]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct InLane(pub(crate) u8);

impl InLane {
    /// The dense index.
    pub const fn index(self) -> u8 {
        self.0
    }

    /// Incoming lane `index`; `None` at [`MAX_INCOMING`] or more (no junction has it).
    pub const fn new(index: u8) -> Option<InLane> {
        if (index as usize) < MAX_INCOMING {
            Some(InLane(index))
        } else {
            None
        }
    }
}

/// An incoming lane's index of [`MAX_INCOMING`] or more, refused on decode.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct LaneIndexError(pub u8);

impl fmt::Display for LaneIndexError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "incoming lane index {} is past the largest junction's {MAX_INCOMING} lanes",
            self.0
        )
    }
}

impl core::error::Error for LaneIndexError {}

impl TryFrom<u8> for InLane {
    type Error = LaneIndexError;
    fn try_from(index: u8) -> Result<InLane, LaneIndexError> {
        InLane::new(index).ok_or(LaneIndexError(index))
    }
}

impl From<InLane> for u8 {
    fn from(lane: InLane) -> u8 {
        lane.0
    }
}

/// An outgoing lane by its dense index `0..outgoing().len()`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct OutLane(pub(crate) u8);

impl OutLane {
    /// The dense index.
    pub const fn index(self) -> u8 {
        self.0
    }

    /// Outgoing lane `index`; `None` at [`MAX_OUTGOING`] or more (no junction has it).
    pub const fn new(index: u8) -> Option<OutLane> {
        if (index as usize) < MAX_OUTGOING {
            Some(OutLane(index))
        } else {
            None
        }
    }
}

/// A movement by its dense index `0..movements().len()`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct MovementId(pub(crate) u8);

impl MovementId {
    /// The dense index.
    pub const fn index(self) -> u8 {
        self.0
    }
}

/// One conflict zone by its index `0..MAX_ZONES`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct ZoneId(pub(crate) u8);

impl ZoneId {
    /// The index.
    pub const fn index(self) -> u8 {
        self.0
    }
}

/// A set of zones as a 64-bit mask; the zones two movements share are their `COL`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct ZoneSet(pub(crate) u64);

impl ZoneSet {
    /// The empty set (`COL = ∅`).
    pub const EMPTY: ZoneSet = ZoneSet(0);

    /// The set holding exactly `z`.
    pub const fn single(z: ZoneId) -> ZoneSet {
        ZoneSet(1 << z.0)
    }

    /// The union of two sets.
    pub const fn union(self, other: ZoneSet) -> ZoneSet {
        ZoneSet(self.0 | other.0)
    }

    /// The intersection of two sets.
    pub const fn intersection(self, other: ZoneSet) -> ZoneSet {
        ZoneSet(self.0 & other.0)
    }

    /// True if `z` is in the set.
    pub const fn contains(self, z: ZoneId) -> bool {
        self.0 & (1 << z.0) != 0
    }

    /// True if the set is empty.
    pub const fn is_empty(self) -> bool {
        self.0 == 0
    }

    /// The raw mask.
    pub const fn bits(self) -> u64 {
        self.0
    }

    /// Number of zones in the set.
    pub const fn len(self) -> u32 {
        self.0.count_ones()
    }
}

/// A set of incoming lanes as a 16-bit mask, bit `i` = [`InLane`] `i` (the junction's
/// precedence order): competitor sets, a round's lanes, the lanes a car trusts or waits for,
/// and what an `MSGACK` says its sender holds (`crate::wire::message::MsgAck`). On the paper's
/// cross incoming lane `i` is arm `i + 1`'s, so its bits are the arms' bits.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct LaneSet(pub u16);

impl LaneSet {
    /// The empty set.
    pub const EMPTY: LaneSet = LaneSet(0);

    /// The bit of `lane`; none for an index past the mask (no junction has one: at most
    /// [`MAX_INCOMING`] incoming lanes).
    const fn bit(lane: InLane) -> u16 {
        match 1u16.checked_shl(lane.0 as u32) {
            Some(b) => b,
            None => 0,
        }
    }

    /// The set holding exactly `lane`.
    pub const fn single(lane: InLane) -> LaneSet {
        LaneSet(Self::bit(lane))
    }

    /// This set with `lane` added.
    pub const fn with(self, lane: InLane) -> LaneSet {
        LaneSet(self.0 | Self::bit(lane))
    }

    /// This set without `lane`.
    pub const fn without(self, lane: InLane) -> LaneSet {
        LaneSet(self.0 & !Self::bit(lane))
    }

    /// True if `lane` is in the set.
    pub const fn contains(self, lane: InLane) -> bool {
        self.0 & Self::bit(lane) != 0
    }

    /// The lanes of this set that are not in `other`.
    pub const fn minus(self, other: LaneSet) -> LaneSet {
        LaneSet(self.0 & !other.0)
    }

    /// Its lanes in index order (the junction's precedence order).
    pub fn iter(self) -> impl Iterator<Item = InLane> {
        let mut rest = self.0;
        core::iter::from_fn(move || {
            // the lowest lane left (16 once none is), then cleared
            let i = rest.trailing_zeros();
            rest &= rest.wrapping_sub(1);
            u8::try_from(i).ok().filter(|&i| i < 16).map(InLane)
        })
    }

    /// Number of lanes in the set.
    pub const fn len(self) -> u32 {
        self.0.count_ones()
    }

    /// True if the set is empty.
    pub const fn is_empty(self) -> bool {
        self.0 == 0
    }

    /// The raw mask.
    pub const fn bits(self) -> u16 {
        self.0
    }

    /// Feeds the set to a state digest as a LEB128 varint (prefix-free, so the digest stays
    /// unambiguous): one byte, the mask itself, while no lane past the seventh is in it — always
    /// on the cross.
    pub fn write_digest<H: core::hash::Hasher>(self, h: &mut H) {
        let mut v = self.0;
        while v >= 0x80 {
            h.write_u8((v as u8 & 0x7f) | 0x80);
            v >>= 7;
        }
        h.write_u8(v as u8);
    }

    /// True if every lane of the set is one of the first `incoming` incoming lanes (a junction
    /// with that many).
    pub const fn within(self, incoming: u8) -> bool {
        incoming >= 16 || self.0 >> incoming == 0
    }
}

/// A short digest of a junction's description ([`Junction::digest`]): SHA-256 of its canonical
/// form, truncated to 8 bytes. Every `MSGENTER` carries its sender's; two cars whose digests
/// differ hold different maps of the junction and never agree.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct JunctionDigest(pub [u8; 8]);

impl fmt::Display for JunctionDigest {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        for b in self.0 {
            write!(f, "{b:02x}")?;
        }
        Ok(())
    }
}

/// A lane of the junction: its identifier and the arm (approach) it belongs to, arms numbered
/// counter-clockwise from 0.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Lane {
    /// The lane's identifier.
    pub id: LaneId,
    /// The arm (approach) the lane belongs to.
    pub arm: u8,
}

/// One zone along a movement's path: where the car's front enters it and where its rear leaves
/// it, as distances from the stop line along the path (metres, `0 ≤ entry < exit ≤ length`).
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct ZoneVisit {
    /// The zone.
    pub zone: ZoneId,
    /// Distance from the stop line to the zone's entry along the path.
    pub entry_m: f32,
    /// Distance from the stop line to the zone's end along the path.
    pub exit_m: f32,
}

/// A movement through the junction: from an incoming lane to an outgoing lane, with its path
/// length from the stop line to the outgoing lane and the zones it passes in driving order.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Movement {
    pub(crate) from: InLane,
    pub(crate) to: OutLane,
    pub(crate) turn: Turn,
    pub(crate) length_m: f32,
    pub(crate) visits: [ZoneVisit; MAX_VISITS],
    pub(crate) n_visits: u8,
    pub(crate) zones: ZoneSet,
}

impl Movement {
    /// The incoming lane (`CLANE`).
    pub const fn from(&self) -> InLane {
        self.from
    }

    /// The outgoing lane (`NLANE`).
    pub const fn to(&self) -> OutLane {
        self.to
    }

    /// The turn the movement makes.
    pub const fn turn(&self) -> Turn {
        self.turn
    }

    /// Path length from the stop line to the start of the outgoing lane, metres.
    pub const fn length_m(&self) -> f32 {
        self.length_m
    }

    /// The zones passed, in driving order (by entry).
    pub fn visits(&self) -> &[ZoneVisit] {
        self.visits.get(..usize::from(self.n_visits)).unwrap_or(&[])
    }

    /// Every zone the movement passes.
    pub const fn zones(&self) -> ZoneSet {
        self.zones
    }

    /// Distance from the stop line to the entry `x_COL` of the first zone of `col` along the
    /// path (eq. (6)); `None` if the movement passes none of them.
    pub fn col_entry(&self, col: ZoneSet) -> Option<f32> {
        self.visits()
            .iter()
            .filter(|v| col.contains(v.zone))
            .map(|v| v.entry_m)
            .reduce(f32::min)
    }

    /// Distance from the stop line to the end of the last zone of `col` along the path: once the
    /// car's rear is past it, the car has cleared `col`. `None` if it passes none of them.
    pub fn col_exit(&self, col: ZoneSet) -> Option<f32> {
        self.visits()
            .iter()
            .filter(|v| col.contains(v.zone))
            .map(|v| v.exit_m)
            .reduce(f32::max)
    }

    /// The zones occupied by a car of length `car_length_m` whose front is `front_m` metres past
    /// the stop line along this path (negative: before the line).
    pub fn occupied(&self, front_m: f32, car_length_m: f32) -> ZoneSet {
        let rear = front_m - car_length_m;
        self.visits()
            .iter()
            .filter(|v| front_m > v.entry_m && rear < v.exit_m)
            .fold(ZoneSet::EMPTY, |set, v| set.union(ZoneSet::single(v.zone)))
    }
}

/// A junction: its lanes, movements and zones, validated by
/// [`crate::junction::build::JunctionBuilder::build`].
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Junction {
    pub(crate) incoming: [Lane; MAX_INCOMING],
    pub(crate) n_incoming: u8,
    pub(crate) outgoing: [Lane; MAX_OUTGOING],
    pub(crate) n_outgoing: u8,
    pub(crate) movements: [Movement; MAX_MOVEMENTS],
    pub(crate) n_movements: u8,
    pub(crate) n_zones: u8,
    pub(crate) digest: JunctionDigest,
}

impl Junction {
    /// The incoming lanes, in precedence order (dense index = [`InLane::index`]).
    pub fn incoming(&self) -> &[Lane] {
        self.incoming
            .get(..usize::from(self.n_incoming))
            .unwrap_or(&[])
    }

    /// The outgoing lanes (dense index = [`OutLane::index`]).
    pub fn outgoing(&self) -> &[Lane] {
        self.outgoing
            .get(..usize::from(self.n_outgoing))
            .unwrap_or(&[])
    }

    /// The movements (dense index = [`MovementId::index`]).
    pub fn movements(&self) -> &[Movement] {
        self.movements
            .get(..usize::from(self.n_movements))
            .unwrap_or(&[])
    }

    /// Number of zones (their indices are `0..zone_count()`).
    pub const fn zone_count(&self) -> u8 {
        self.n_zones
    }

    /// The movement with this id, if it is one of the junction's.
    pub fn movement(&self, id: MovementId) -> Option<&Movement> {
        self.movements().get(usize::from(id.0))
    }

    /// The id of the movement with dense index `i`, if the junction has that many.
    pub fn movement_id(&self, i: usize) -> Option<MovementId> {
        u8::try_from(i)
            .ok()
            .filter(|&i| i < self.n_movements)
            .map(MovementId)
    }

    /// The ids of all movements, in order.
    pub fn movement_ids(&self) -> impl Iterator<Item = MovementId> {
        (0..self.n_movements).map(MovementId)
    }

    /// The movement from `from` to `to`, if the junction has one.
    pub fn movement_between(&self, from: InLane, to: OutLane) -> Option<MovementId> {
        self.movement_ids().find(|&m| {
            self.movement(m)
                .is_some_and(|mv| mv.from == from && mv.to == to)
        })
    }

    /// The incoming lane with this identifier.
    pub fn incoming_lane(&self, id: LaneId) -> Option<InLane> {
        let i = self.incoming().iter().position(|l| l.id == id)?;
        u8::try_from(i).ok().map(InLane)
    }

    /// The outgoing lane with this identifier.
    pub fn outgoing_lane(&self, id: LaneId) -> Option<OutLane> {
        let i = self.outgoing().iter().position(|l| l.id == id)?;
        u8::try_from(i).ok().map(OutLane)
    }

    /// The collision area `COL` of two movements: the zones both pass (Sec. III-C); empty if
    /// either is not a movement of the junction.
    pub fn col(&self, a: MovementId, b: MovementId) -> ZoneSet {
        match (self.movement(a), self.movement(b)) {
            (Some(a), Some(b)) => a.zones.intersection(b.zones),
            _ => ZoneSet::EMPTY,
        }
    }

    /// True if the two movements can collide (`COL ≠ ∅`); an unknown movement conflicts with
    /// everything (the safe answer).
    pub fn conflicts(&self, a: MovementId, b: MovementId) -> bool {
        match (self.movement(a), self.movement(b)) {
            (Some(a), Some(b)) => !a.zones.intersection(b.zones).is_empty(),
            _ => true,
        }
    }

    /// How two movements meet (for reports; the rules only ask [`Junction::conflicts`]).
    pub fn relation(&self, a: MovementId, b: MovementId) -> Relation {
        let (Some(ma), Some(mb)) = (self.movement(a), self.movement(b)) else {
            return Relation::Crossing;
        };
        if ma.zones.intersection(mb.zones).is_empty() {
            Relation::None
        } else if ma.from == mb.from {
            Relation::SameIncoming
        } else if ma.to == mb.to {
            Relation::Merging
        } else {
            Relation::Crossing
        }
    }

    /// A short digest of the junction's description (SHA-256 of its canonical form, truncated
    /// to 8 bytes): two cars whose digests differ hold different maps of the junction.
    pub const fn digest(&self) -> JunctionDigest {
        self.digest
    }
}

/// How two movements meet.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum Relation {
    /// They share no zone: they cannot collide.
    None,
    /// They leave one incoming lane (the same movement, or diverging ones).
    SameIncoming,
    /// They end on one outgoing lane.
    Merging,
    /// Their paths cross.
    Crossing,
}

impl Relation {
    /// One letter for the conflict matrix: `.` none, `=` same incoming lane, `M` merging, `X`
    /// crossing.
    pub const fn letter(self) -> char {
        match self {
            Relation::None => '.',
            Relation::SameIncoming => '=',
            Relation::Merging => 'M',
            Relation::Crossing => 'X',
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Bytes a digest is fed.
    #[derive(Default)]
    struct Bytes(std::vec::Vec<u8>);

    impl core::hash::Hasher for Bytes {
        fn finish(&self) -> u64 {
            0
        }
        fn write(&mut self, bytes: &[u8]) {
            self.0.extend_from_slice(bytes);
        }
    }

    fn digest_of(s: LaneSet) -> std::vec::Vec<u8> {
        let mut h = Bytes::default();
        s.write_digest(&mut h);
        h.0
    }

    /// A lane set holds lanes by their index; a lane past the mask is never in it; its digest
    /// is the mask itself while it is below 128 (the bytes the cross's four-bit sets gave) and
    /// prefix-free above.
    #[test]
    fn a_lane_set_holds_lanes_and_digests_without_ambiguity() {
        let (l0, l3, l15) = (InLane(0), InLane(3), InLane(15));
        let s = LaneSet::single(l0).with(l3).with(l15);
        assert!(s.contains(l0) && s.contains(l3) && s.contains(l15));
        assert!(!s.contains(InLane(1)));
        assert_eq!(s.len(), 3);
        assert_eq!(s.without(l3).without(l3), LaneSet::single(l0).with(l15));
        assert_eq!(s.minus(LaneSet::single(l15)), LaneSet::single(l0).with(l3));
        assert!(LaneSet::EMPTY.is_empty() && !s.is_empty());
        let past = LaneSet::single(InLane(16)).with(InLane(200));
        assert!(past.is_empty() && !past.contains(InLane(16)));
        // every set iterates its lanes once each, in index order
        for bits in 0..=u16::MAX {
            let lanes: std::vec::Vec<u8> = LaneSet(bits).iter().map(InLane::index).collect();
            let want: std::vec::Vec<u8> = (0..16).filter(|i| bits & (1 << i) != 0).collect();
            assert_eq!(lanes, want, "{bits:#x}");
        }
        for bits in 0..128u16 {
            assert_eq!(digest_of(LaneSet(bits)), [bits as u8]);
        }
        let mut seen = std::collections::HashSet::new();
        for bits in 0..=u16::MAX {
            let d = digest_of(LaneSet(bits));
            assert!(d.len() <= 3);
            assert!(seen.insert(d), "{bits}");
        }
    }

    /// The junction's fixed size (docs/MEMORY.md): its capacities, not the junction it holds.
    #[test]
    fn a_junction_has_a_fixed_size() {
        assert_eq!(core::mem::size_of::<ZoneVisit>(), 12);
        assert_eq!(core::mem::size_of::<Movement>(), 160);
        assert_eq!(core::mem::size_of::<Junction>(), 6_480);
    }
}
