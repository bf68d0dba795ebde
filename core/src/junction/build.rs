//! Building and validating a [`Junction`] (`docs/JUNCTIONS.md`): lanes, then movements, then
//! the zones along each movement; [`JunctionBuilder::build`] checks the whole description once
//! and computes its digest. Every error names what is wrong and where.

use crate::junction::geometry::Turn;
use crate::junction::model::{
    InLane, Junction, JunctionDigest, Lane, LaneId, Movement, MovementId, OutLane, ZoneId, ZoneSet,
    ZoneVisit, MAX_INCOMING, MAX_MOVEMENTS, MAX_OUTGOING, MAX_VISITS, MAX_ZONES,
};
use core::fmt;
use sha2::{Digest, Sha256};

/// Why a junction description is refused.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum JunctionError {
    /// More incoming lanes than [`MAX_INCOMING`].
    TooManyIncoming,
    /// More outgoing lanes than [`MAX_OUTGOING`].
    TooManyOutgoing,
    /// More movements than [`MAX_MOVEMENTS`].
    TooManyMovements,
    /// A zone index of [`MAX_ZONES`] or more.
    TooManyZones(u8),
    /// More zones along one movement than [`MAX_VISITS`].
    TooManyVisits(LaneId, LaneId),
    /// Two lanes with one identifier.
    DuplicateLane(LaneId),
    /// A movement from a lane that is not an incoming lane.
    NotIncoming(LaneId),
    /// A movement to a lane that is not an outgoing lane.
    NotOutgoing(LaneId),
    /// Two movements between the same pair of lanes.
    DuplicateMovement(LaneId, LaneId),
    /// A movement id the builder did not hand out.
    UnknownMovement(u8),
    /// A path length that is not finite and positive.
    BadLength(LaneId, LaneId),
    /// A zone that starts before the stop line, ends after the path, or ends before it starts.
    ZoneOutsidePath(LaneId, LaneId, u8),
    /// A zone passed twice by one movement.
    ZoneTwice(LaneId, LaneId, u8),
    /// A movement that passes no zone (it could never be told apart from a free road).
    NoZone(LaneId, LaneId),
    /// Two movements from one incoming lane that share no zone: the cars on it follow each
    /// other into the junction, so their paths must share one.
    UnsharedIncoming(MovementId, MovementId),
    /// Two movements onto one outgoing lane that share no zone: a merge needs one.
    UnsharedMerge(MovementId, MovementId),
    /// A junction without movements.
    NoMovements,
}

impl fmt::Display for JunctionError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        use JunctionError::*;
        match self {
            TooManyIncoming => write!(f, "more than {MAX_INCOMING} incoming lanes"),
            TooManyOutgoing => write!(f, "more than {MAX_OUTGOING} outgoing lanes"),
            TooManyMovements => write!(f, "more than {MAX_MOVEMENTS} movements"),
            TooManyZones(z) => write!(f, "zone {z}: at most {MAX_ZONES} zones (0..{MAX_ZONES})"),
            TooManyVisits(a, b) => {
                write!(f, "movement {a} -> {b}: more than {MAX_VISITS} zones")
            }
            DuplicateLane(l) => write!(f, "{l} is declared twice"),
            NotIncoming(l) => write!(f, "{l} is not an incoming lane"),
            NotOutgoing(l) => write!(f, "{l} is not an outgoing lane"),
            DuplicateMovement(a, b) => write!(f, "movement {a} -> {b} is declared twice"),
            UnknownMovement(m) => write!(f, "movement #{m} was not declared"),
            BadLength(a, b) => write!(f, "movement {a} -> {b}: path length must be > 0"),
            ZoneOutsidePath(a, b, z) => write!(
                f,
                "movement {a} -> {b}: zone {z} must lie on the path (0 <= entry < exit <= length)"
            ),
            ZoneTwice(a, b, z) => write!(f, "movement {a} -> {b}: zone {z} is passed twice"),
            NoZone(a, b) => write!(f, "movement {a} -> {b} passes no zone"),
            UnsharedIncoming(a, b) => write!(
                f,
                "movements #{} and #{} leave one incoming lane but share no zone",
                a.index(),
                b.index()
            ),
            UnsharedMerge(a, b) => write!(
                f,
                "movements #{} and #{} end on one outgoing lane but share no zone",
                a.index(),
                b.index()
            ),
            NoMovements => write!(f, "a junction needs at least one movement"),
        }
    }
}

impl core::error::Error for JunctionError {}

const NO_LANE: Lane = Lane {
    id: LaneId(0),
    arm: 0,
};
pub(crate) const NO_VISIT: ZoneVisit = ZoneVisit {
    zone: ZoneId(0),
    entry_m: 0.0,
    exit_m: 0.0,
};
pub(crate) const NO_MOVEMENT: Movement = Movement {
    from: InLane(0),
    to: OutLane(0),
    turn: Turn::Straight,
    length_m: 0.0,
    visits: [NO_VISIT; MAX_VISITS],
    n_visits: 0,
    zones: ZoneSet::EMPTY,
};

/// Puts `lane` at index `*n` of `lanes` and counts it; `None` when full.
fn append(lanes: &mut [Lane], n: &mut u8, lane: Lane) -> Option<u8> {
    let at = *n;
    *lanes.get_mut(usize::from(at))? = lane;
    *n = at + 1;
    Some(at)
}

/// Builds a [`Junction`]: declare the lanes, then the movements, then the zones along each
/// movement; [`JunctionBuilder::build`] validates the whole.
#[derive(Clone, Debug)]
pub struct JunctionBuilder {
    j: Junction,
}

impl Default for JunctionBuilder {
    fn default() -> Self {
        Self::new()
    }
}

impl JunctionBuilder {
    /// An empty description.
    pub const fn new() -> Self {
        JunctionBuilder {
            j: Junction {
                incoming: [NO_LANE; MAX_INCOMING],
                n_incoming: 0,
                outgoing: [NO_LANE; MAX_OUTGOING],
                n_outgoing: 0,
                movements: [NO_MOVEMENT; MAX_MOVEMENTS],
                n_movements: 0,
                n_zones: 0,
                digest: JunctionDigest([0; 8]),
            },
        }
    }

    fn declared(&self, id: LaneId) -> bool {
        self.j
            .incoming()
            .iter()
            .chain(self.j.outgoing())
            .any(|l| l.id == id)
    }

    /// Declares an incoming lane on arm `arm`; incoming lanes take precedence in the order they
    /// are declared.
    pub fn incoming(&mut self, id: LaneId, arm: u8) -> Result<InLane, JunctionError> {
        self.fresh(id)?;
        let j = &mut self.j;
        append(&mut j.incoming, &mut j.n_incoming, Lane { id, arm })
            .map(InLane)
            .ok_or(JunctionError::TooManyIncoming)
    }

    /// Declares an outgoing lane on arm `arm`.
    pub fn outgoing(&mut self, id: LaneId, arm: u8) -> Result<OutLane, JunctionError> {
        self.fresh(id)?;
        let j = &mut self.j;
        append(&mut j.outgoing, &mut j.n_outgoing, Lane { id, arm })
            .map(OutLane)
            .ok_or(JunctionError::TooManyOutgoing)
    }

    fn fresh(&self, id: LaneId) -> Result<(), JunctionError> {
        if self.declared(id) {
            Err(JunctionError::DuplicateLane(id))
        } else {
            Ok(())
        }
    }

    /// Declares the movement from incoming lane `from` to outgoing lane `to`, with its turn and
    /// its path length from the stop line to the outgoing lane.
    pub fn movement(
        &mut self,
        from: LaneId,
        to: LaneId,
        turn: Turn,
        length_m: f32,
    ) -> Result<MovementId, JunctionError> {
        let fin = self
            .j
            .incoming_lane(from)
            .ok_or(JunctionError::NotIncoming(from))?;
        let tout = self
            .j
            .outgoing_lane(to)
            .ok_or(JunctionError::NotOutgoing(to))?;
        if self.j.movement_between(fin, tout).is_some() {
            return Err(JunctionError::DuplicateMovement(from, to));
        }
        if !(length_m.is_finite() && length_m > 0.0) {
            return Err(JunctionError::BadLength(from, to));
        }
        let n = self.j.n_movements;
        let slot = self
            .j
            .movements
            .get_mut(usize::from(n))
            .ok_or(JunctionError::TooManyMovements)?;
        *slot = Movement {
            from: fin,
            to: tout,
            turn,
            length_m,
            ..NO_MOVEMENT
        };
        self.j.n_movements = n + 1;
        Ok(MovementId(n))
    }

    /// The lane identifiers of a declared movement, for error messages.
    fn ends(&self, m: &Movement) -> (LaneId, LaneId) {
        let id = |l: Option<&Lane>| l.map_or(LaneId(0), |l| l.id);
        (
            id(self.j.incoming().get(usize::from(m.from.0))),
            id(self.j.outgoing().get(usize::from(m.to.0))),
        )
    }

    /// Adds zone `zone` to movement `m`'s path, from `entry_m` to `exit_m` metres past the stop
    /// line. Zones may be added in any order; the movement keeps them by entry.
    pub fn zone(
        &mut self,
        m: MovementId,
        zone: u8,
        entry_m: f32,
        exit_m: f32,
    ) -> Result<(), JunctionError> {
        let mv = *self
            .j
            .movement(m)
            .ok_or(JunctionError::UnknownMovement(m.0))?;
        let (a, b) = self.ends(&mv);
        if usize::from(zone) >= MAX_ZONES {
            return Err(JunctionError::TooManyZones(zone));
        }
        let z = ZoneId(zone);
        if mv.zones.contains(z) {
            return Err(JunctionError::ZoneTwice(a, b, zone));
        }
        let on_path = entry_m.is_finite()
            && exit_m.is_finite()
            && entry_m >= 0.0
            && entry_m < exit_m
            && exit_m <= mv.length_m;
        if !on_path {
            return Err(JunctionError::ZoneOutsidePath(a, b, zone));
        }
        let slot = self
            .j
            .movements
            .get_mut(usize::from(m.0))
            .ok_or(JunctionError::UnknownMovement(m.0))?;
        let n = usize::from(slot.n_visits);
        let visits = slot
            .visits
            .get_mut(..=n)
            .ok_or(JunctionError::TooManyVisits(a, b))?;
        if let Some(last) = visits.last_mut() {
            *last = ZoneVisit {
                zone: z,
                entry_m,
                exit_m,
            };
        }
        visits.sort_unstable_by(|x, y| x.entry_m.total_cmp(&y.entry_m).then(x.zone.cmp(&y.zone)));
        slot.n_visits += 1;
        slot.zones = slot.zones.union(ZoneSet::single(z));
        self.j.n_zones = self.j.n_zones.max(zone + 1);
        Ok(())
    }

    /// Validates the description and returns the junction with its digest.
    pub fn build(mut self) -> Result<Junction, JunctionError> {
        let movements = self.j.movements();
        if movements.is_empty() {
            return Err(JunctionError::NoMovements);
        }
        for m in movements {
            if m.zones.is_empty() {
                let (a, b) = self.ends(m);
                return Err(JunctionError::NoZone(a, b));
            }
        }
        for (i, a) in self.j.movement_ids().zip(movements) {
            for (k, b) in self
                .j
                .movement_ids()
                .zip(movements)
                .skip(usize::from(i.0) + 1)
            {
                let shared = !a.zones.intersection(b.zones).is_empty();
                if a.from == b.from && !shared {
                    return Err(JunctionError::UnsharedIncoming(i, k));
                }
                if a.to == b.to && !shared {
                    return Err(JunctionError::UnsharedMerge(i, k));
                }
            }
        }
        self.j.digest = digest(&self.j);
        Ok(self.j)
    }
}

/// SHA-256 of the junction's canonical bytes (lanes, then movements with their zones; lengths
/// as IEEE-754 bits), truncated to 8 bytes.
fn digest(j: &Junction) -> JunctionDigest {
    let mut h = DescriptionHasher::new();
    h.lanes(b'I', j.incoming());
    h.lanes(b'O', j.outgoing());
    h.movement_count(j.movements().len());
    for m in j.movements() {
        h.movement(m.from.0, m.to.0, m.turn, m.length_m, m.visits());
    }
    h.finish()
}

/// The canonical bytes of a junction description fed one part at a time, in the order
/// [`digest`] feeds them: so that a junction's digest can be computed without building it
/// ([`crate::junction::cross::digest`], for a controller that holds no junction).
pub(crate) struct DescriptionHasher(Sha256);

impl DescriptionHasher {
    pub(crate) fn new() -> Self {
        DescriptionHasher(Sha256::new())
    }

    /// Every byte goes through this one call: run once per junction, it need not be inlined
    /// (on the MCU each inlined SHA-256 update costs flash).
    #[inline(never)]
    fn put(&mut self, bytes: &[u8]) {
        self.0.update(bytes);
    }

    /// The incoming (`tag = b'I'`) or outgoing (`b'O'`) lanes, in their dense order.
    pub(crate) fn lanes(&mut self, tag: u8, lanes: &[Lane]) {
        self.put(&[tag, lanes.len() as u8]);
        for l in lanes {
            self.put(&[l.id.0, l.arm]);
        }
    }

    /// How many movements follow.
    pub(crate) fn movement_count(&mut self, n: usize) {
        self.put(&[b'M', n as u8]);
    }

    /// One movement by the dense indices of its lanes, with its zones in driving order.
    pub(crate) fn movement(
        &mut self,
        from: u8,
        to: u8,
        turn: Turn,
        length_m: f32,
        visits: &[ZoneVisit],
    ) {
        let turn = match turn {
            Turn::Right => 0u8,
            Turn::Straight => 1,
            Turn::Left => 2,
        };
        self.put(&[from, to, turn, visits.len() as u8]);
        self.put(&length_m.to_bits().to_le_bytes());
        for v in visits {
            self.put(&[v.zone.0]);
            self.put(&v.entry_m.to_bits().to_le_bytes());
            self.put(&v.exit_m.to_bits().to_le_bytes());
        }
    }

    pub(crate) fn finish(self) -> JunctionDigest {
        let full = self.0.finalize();
        let mut out = [0; 8];
        for (o, b) in out.iter_mut().zip(full.iter()) {
            *o = *b;
        }
        JunctionDigest(out)
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::junction::model::Relation;

    /// A T-junction, one lane each way: arm 0 (south, the stem), arm 1 (east), arm 2 (west);
    /// zones: 0 where the stem's lanes meet the main road, 1 east half, 2 west half.
    pub(crate) fn t_junction() -> JunctionBuilder {
        let mut b = JunctionBuilder::new();
        for (id, arm) in [(1, 0), (2, 1), (3, 2)] {
            b.incoming(LaneId(id), arm).unwrap();
        }
        for (id, arm) in [(11, 0), (12, 1), (13, 2)] {
            b.outgoing(LaneId(id), arm).unwrap();
        }
        let mut mv = |from, to, turn, len, zones: &[(u8, f32, f32)]| {
            let m = b.movement(LaneId(from), LaneId(to), turn, len).unwrap();
            for &(z, a, e) in zones {
                b.zone(m, z, a, e).unwrap();
            }
        };
        mv(1, 12, Turn::Right, 6.0, &[(0, 0.0, 3.0), (1, 2.0, 6.0)]);
        mv(
            1,
            13,
            Turn::Left,
            10.0,
            &[(0, 0.0, 3.0), (1, 2.0, 5.0), (2, 5.0, 10.0)],
        );
        mv(
            2,
            13,
            Turn::Straight,
            12.0,
            &[(1, 0.0, 6.0), (2, 6.0, 12.0)],
        );
        mv(2, 11, Turn::Left, 9.0, &[(1, 0.0, 5.0), (0, 5.0, 9.0)]);
        mv(
            3,
            12,
            Turn::Straight,
            12.0,
            &[(2, 0.0, 6.0), (1, 6.0, 12.0)],
        );
        mv(3, 11, Turn::Right, 6.0, &[(2, 0.0, 4.0), (0, 3.0, 6.0)]);
        b
    }

    #[test]
    fn a_t_junction_builds_with_its_conflicts() {
        let j = t_junction().build().unwrap();
        assert_eq!((j.movements().len(), j.zone_count()), (6, 3));
        let m = |i| MovementId(i);
        // the west straight (4) and the stem's right turn (0) merge onto lane 12
        assert_eq!(j.relation(m(0), m(4)), Relation::Merging);
        assert_eq!(j.relation(m(0), m(1)), Relation::SameIncoming);
        assert_eq!(j.relation(m(1), m(2)), Relation::Merging);
        // zones come back in driving order whatever order they were given in
        let left = j.movement(m(1)).unwrap();
        assert_eq!(left.col_entry(j.col(m(1), m(4))), Some(2.0));
        assert_eq!(left.col_exit(j.col(m(1), m(4))), Some(10.0));
        let entries: std::vec::Vec<f32> = left.visits().iter().map(|v| v.entry_m).collect();
        assert_eq!(entries, [0.0, 2.0, 5.0]);
        assert_eq!(left.occupied(4.0, 4.5).bits(), 0b011);
    }

    #[test]
    fn each_bad_description_is_named() {
        let mut b = t_junction();
        assert_eq!(
            b.incoming(LaneId(12), 1),
            Err(JunctionError::DuplicateLane(LaneId(12)))
        );
        assert_eq!(
            b.movement(LaneId(12), LaneId(13), Turn::Left, 5.0),
            Err(JunctionError::NotIncoming(LaneId(12)))
        );
        assert_eq!(
            b.movement(LaneId(1), LaneId(2), Turn::Left, 5.0),
            Err(JunctionError::NotOutgoing(LaneId(2)))
        );
        assert_eq!(
            b.movement(LaneId(1), LaneId(12), Turn::Right, 5.0),
            Err(JunctionError::DuplicateMovement(LaneId(1), LaneId(12)))
        );
        assert_eq!(
            b.movement(LaneId(2), LaneId(12), Turn::Right, f32::NAN),
            Err(JunctionError::BadLength(LaneId(2), LaneId(12)))
        );
        let m = MovementId(0);
        let outside = JunctionError::ZoneOutsidePath(LaneId(1), LaneId(12), 5);
        assert_eq!(b.zone(m, 5, 4.0, 6.5), Err(outside));
        assert_eq!(b.zone(m, 5, -0.1, 1.0), Err(outside));
        assert_eq!(b.zone(m, 5, 2.0, 2.0), Err(outside));
        assert_eq!(
            b.zone(m, 0, 0.0, 1.0),
            Err(JunctionError::ZoneTwice(LaneId(1), LaneId(12), 0))
        );
        assert_eq!(
            b.zone(m, 64, 0.0, 1.0),
            Err(JunctionError::TooManyZones(64))
        );
        assert_eq!(
            b.zone(MovementId(9), 1, 0.0, 1.0),
            Err(JunctionError::UnknownMovement(9))
        );
        assert!(JunctionError::ZoneTwice(LaneId(1), LaneId(12), 0)
            .to_string()
            .contains("lane 1 -> lane 12"));
        assert_eq!(
            JunctionBuilder::new().build(),
            Err(JunctionError::NoMovements)
        );
    }

    #[test]
    fn a_merge_or_a_shared_lane_without_a_zone_is_refused() {
        let mut b = t_junction();
        b.incoming(LaneId(4), 0).unwrap();
        let m = b.movement(LaneId(4), LaneId(12), Turn::Right, 5.0).unwrap();
        assert_eq!(
            b.clone().build(),
            Err(JunctionError::NoZone(LaneId(4), LaneId(12)))
        );
        b.zone(m, 7, 0.0, 5.0).unwrap();
        assert_eq!(
            b.clone().build(),
            Err(JunctionError::UnsharedMerge(MovementId(0), m))
        );
        let mut b = t_junction();
        b.outgoing(LaneId(14), 0).unwrap();
        let m = b
            .movement(LaneId(1), LaneId(14), Turn::Straight, 5.0)
            .unwrap();
        b.zone(m, 7, 1.0, 5.0).unwrap();
        assert_eq!(
            b.build(),
            Err(JunctionError::UnsharedIncoming(MovementId(0), m))
        );
    }

    #[test]
    fn capacities_are_errors_not_panics() {
        let mut b = JunctionBuilder::new();
        for id in 0..MAX_INCOMING as u8 {
            b.incoming(LaneId(id), 0).unwrap();
        }
        assert_eq!(
            b.incoming(LaneId(200), 0),
            Err(JunctionError::TooManyIncoming)
        );
        for id in 0..MAX_OUTGOING as u8 {
            b.outgoing(LaneId(100 + id), 0).unwrap();
        }
        assert_eq!(
            b.outgoing(LaneId(201), 0),
            Err(JunctionError::TooManyOutgoing)
        );
        let mut made = 0;
        'all: for from in 0..MAX_INCOMING as u8 {
            for to in 0..MAX_OUTGOING as u8 {
                match b.movement(LaneId(from), LaneId(100 + to), Turn::Left, 100.0) {
                    Ok(m) if made == 0 => {
                        for z in 0..MAX_VISITS as u8 {
                            b.zone(m, z, f32::from(z), f32::from(z) + 1.0).unwrap();
                        }
                        assert_eq!(
                            b.zone(m, 60, 90.0, 91.0),
                            Err(JunctionError::TooManyVisits(LaneId(0), LaneId(100)))
                        );
                        made += 1;
                    }
                    Ok(_) => made += 1,
                    Err(e) => {
                        assert_eq!(e, JunctionError::TooManyMovements);
                        break 'all;
                    }
                }
            }
        }
        assert_eq!(made, MAX_MOVEMENTS);
    }
}
