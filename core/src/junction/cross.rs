//! The paper's intersection as a [`Junction`] (Sec. III-A): four arms counter-clockwise from the
//! south, one incoming lane `H_kR` and one outgoing lane `H_kL` per arm, the four subsections
//! `S1..S4` as zones 0..3 of one lane width each, and the twelve routes as movements in the
//! order of [`Route::index`]: movement `i` is route `i`, zone `k` is subsection `S(k+1)`.
//!
//! A route from arm `k` passes `S(k), S(k+1), …` (one per subsection of its turn), the `i`-th
//! from `i · w` to `(i + 1) · w` past the stop line, and its path is `n · w` long (the paper's
//! approximation of the turning arcs, `docs/PROTOCOL.md`).

use crate::junction::build::{DescriptionHasher, JunctionBuilder, JunctionError, NO_MOVEMENT};
use crate::junction::geometry::{Arm, Route, ROUTES};
use crate::junction::model::{
    InLane, Junction, JunctionDigest, Lane, LaneId, LaneSet, Movement, MovementId, OutLane, ZoneId,
    ZoneSet, ZoneVisit,
};

/// Lane identifier of the incoming lane `H_kR` of arm `k` (1-based): `k`.
pub const fn incoming_id(arm: Arm) -> LaneId {
    LaneId(arm.index() + 1)
}

/// Lane identifier of the outgoing lane `H_kL` of arm `k` (1-based): `4 + k`.
pub const fn outgoing_id(arm: Arm) -> LaneId {
    LaneId(arm.index() + 5)
}

/// The arm whose incoming lane is `id`, if `id` names one (`1..=4`).
pub const fn incoming_arm(id: LaneId) -> Option<Arm> {
    match id.0.checked_sub(1) {
        Some(i) => Arm::from_index(i),
        None => None,
    }
}

/// The arm whose outgoing lane is `id`, if `id` names one (`5..=8`).
pub const fn outgoing_arm(id: LaneId) -> Option<Arm> {
    match id.0.checked_sub(5) {
        Some(i) => Arm::from_index(i),
        None => None,
    }
}

/// The incoming lane of `arm` as a dense index of the cross (arm `k`'s lane is incoming lane
/// `k - 1`, the junction's precedence order being the arms').
pub const fn in_lane(arm: Arm) -> InLane {
    InLane(arm.index())
}

/// The outgoing lane of `arm` as a dense index of the cross (arm `k`'s lane is outgoing lane
/// `k - 1`).
pub const fn out_lane(arm: Arm) -> OutLane {
    OutLane(arm.index())
}

/// The lane ids of route `r` (what its `MSGENTER` names): incoming `H_kR`, outgoing `H_lL`.
pub const fn ids(r: Route) -> (LaneId, LaneId) {
    (incoming_id(r.clane()), outgoing_id(r.nlane()))
}

/// The movement of the cross that is route `r`: movement `i` is route `i` ([`Route::index`]).
pub const fn movement(r: Route) -> MovementId {
    MovementId(r.index() as u8)
}

/// The route that movement `m` of the cross is, if it is one of its twelve.
pub const fn route(m: MovementId) -> Option<Route> {
    Route::from_index(m.0 as usize)
}

/// The set of the incoming lanes of `arms` (lane `k - 1` is arm `k`'s).
pub const fn lanes_of(arms: &[Arm]) -> LaneSet {
    let mut set = LaneSet::EMPTY;
    let mut rest = arms;
    while let [arm, tail @ ..] = rest {
        set = set.with(in_lane(*arm));
        rest = tail;
    }
    set
}

/// The cross's zone visits of route `r` with lanes `w` wide: subsection `S(k)` of its `i`-th
/// step from `i·w` to `(i+1)·w` past the stop line; the first `r.subsection_count()` are set.
/// What both [`Junction::four_arm_cross`] and [`digest`] describe.
pub(crate) fn visits(r: Route, w: f32) -> [ZoneVisit; 3] {
    let mut out = [ZoneVisit {
        zone: ZoneId(0),
        entry_m: 0.0,
        exit_m: 0.0,
    }; 3];
    for (i, v) in (0..r.subsection_count()).zip(out.iter_mut()) {
        if let Some(s) = r.subsection(i) {
            *v = ZoneVisit {
                zone: ZoneId(s.index()),
                entry_m: f32::from(i) * w,
                exit_m: f32::from(i + 1) * w,
            };
        }
    }
    out
}

/// Route `r` of the cross with lanes `w` wide as the movement [`Junction::four_arm_cross`]
/// holds ([`visits`] in driving order, their zones, the path length), built without the
/// junction: what [`digest`] hashes and [`crate::junction::view::JunctionView::cross`] reads.
/// Out of line: one copy in an MCU image, not one per route unrolled.
#[inline(never)]
pub(crate) fn movement_of(r: Route, w: f32) -> Movement {
    let mut m = Movement {
        from: in_lane(r.clane()),
        to: OutLane(r.nlane().index()),
        turn: r.turn(),
        length_m: r.path_length(w),
        ..NO_MOVEMENT
    };
    for (slot, v) in m
        .visits
        .iter_mut()
        .zip(visits(r, w))
        .take(usize::from(r.subsection_count()))
    {
        *slot = v;
        m.n_visits += 1;
        m.zones = m.zones.union(ZoneSet::single(v.zone));
    }
    m
}

/// The digest of [`Junction::four_arm_cross`]`(lane_width_m)` computed without building it (a
/// controller holds the digest, not the 6 KB junction): the same bytes in the same order.
pub fn digest(lane_width_m: f32) -> JunctionDigest {
    let mut h = DescriptionHasher::new();
    let lanes = |id: fn(Arm) -> LaneId| {
        Arm::ALL.map(|a| Lane {
            id: id(a),
            arm: a.index(),
        })
    };
    h.lanes(b'I', &lanes(incoming_id));
    h.lanes(b'O', &lanes(outgoing_id));
    h.movement_count(ROUTES);
    for r in (0..ROUTES).filter_map(Route::from_index) {
        let m = movement_of(r, lane_width_m);
        h.movement(m.from.0, m.to.0, m.turn, m.length_m, m.visits());
    }
    h.finish()
}

/// [`digest`] at the default lane width ([`crate::Params::default`]): the junction of a car
/// with the default parameters.
pub fn default_digest() -> JunctionDigest {
    digest(crate::params::Params::default().vehicle.lane_width_m)
}

impl Junction {
    /// The paper's four-arm, one-lane intersection with lanes `lane_width_m` wide; refused only
    /// for a width that is not finite and positive.
    pub fn four_arm_cross(lane_width_m: f32) -> Result<Junction, JunctionError> {
        let mut b = JunctionBuilder::new();
        for arm in Arm::ALL {
            b.incoming(incoming_id(arm), arm.index())?;
        }
        for arm in Arm::ALL {
            b.outgoing(outgoing_id(arm), arm.index())?;
        }
        for r in (0..ROUTES).filter_map(Route::from_index) {
            let length = r.path_length(lane_width_m);
            let m = b.movement(
                incoming_id(r.clane()),
                outgoing_id(r.nlane()),
                r.turn(),
                length,
            )?;
            let all = visits(r, lane_width_m);
            for v in all.iter().take(usize::from(r.subsection_count())) {
                b.zone(m, v.zone.index(), v.entry_m, v.exit_m)?;
            }
        }
        b.build()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::junction::geometry::{Subsection, SubsectionSet};
    use crate::junction::model::{MovementId, Relation, ZoneSet};

    /// The digest computed without building the junction is the built junction's, for any
    /// width; the lane ids map back to their arms.
    #[test]
    fn the_digest_needs_no_junction_and_the_lane_ids_name_the_arms() {
        for w in [3.5f32, 3.2, 2.9] {
            let j = Junction::four_arm_cross(w).unwrap();
            assert_eq!(digest(w), j.digest());
        }
        assert_ne!(digest(3.5), digest(3.2));
        for arm in Arm::ALL {
            assert_eq!(incoming_arm(incoming_id(arm)), Some(arm));
            assert_eq!(outgoing_arm(outgoing_id(arm)), Some(arm));
            assert_eq!(incoming_arm(outgoing_id(arm)), None);
            assert_eq!(outgoing_arm(incoming_id(arm)), None);
        }
        assert_eq!(
            (incoming_arm(LaneId(0)), outgoing_arm(LaneId(9))),
            (None, None)
        );
    }

    fn zones_of(s: SubsectionSet) -> u64 {
        u64::from(s.bits())
    }

    /// Movement `i` is route `i` in everything the rules ask: conflicts, `COL`, the entry and
    /// exit of every set of subsections, the path length and the occupancy along the path.
    #[test]
    fn the_cross_is_the_paper_intersection() {
        for w in [3.5f32, 3.2, 2.9] {
            let j = Junction::four_arm_cross(w).unwrap();
            assert_eq!((j.incoming().len(), j.outgoing().len()), (4, 4));
            assert_eq!((j.movements().len(), j.zone_count()), (12, 4));
            for (i, r) in (0..ROUTES).filter_map(Route::from_index).enumerate() {
                let id = MovementId(i as u8);
                let m = j.movement(id).unwrap();
                assert_eq!(m.length_m().to_bits(), r.path_length(w).to_bits());
                assert_eq!(m.turn(), r.turn());
                assert_eq!(
                    j.incoming()[usize::from(m.from().index())].id,
                    incoming_id(r.clane())
                );
                assert_eq!(
                    j.outgoing()[usize::from(m.to().index())].id,
                    outgoing_id(r.nlane())
                );
                for (k, o) in (0..ROUTES).filter_map(Route::from_index).enumerate() {
                    let other = MovementId(k as u8);
                    assert_eq!(j.conflicts(id, other), r.conflicts(o), "{r} {o}");
                    assert_eq!(j.col(id, other).bits(), zones_of(r.col(o)));
                }
                for bits in 0u8..16 {
                    let set = (0..4)
                        .filter(|b| bits & (1 << b) != 0)
                        .map(|b| {
                            SubsectionSet::single(
                                [
                                    Subsection::S1,
                                    Subsection::S2,
                                    Subsection::S3,
                                    Subsection::S4,
                                ][b],
                            )
                        })
                        .fold(SubsectionSet::EMPTY, SubsectionSet::union);
                    let zs = ZoneSet(u64::from(bits));
                    let bits_of = |x: Option<f32>| x.map(f32::to_bits);
                    assert_eq!(bits_of(m.col_entry(zs)), bits_of(r.col_entry(set, w)));
                    assert_eq!(bits_of(m.col_exit(zs)), bits_of(r.col_exit(set, w)));
                }
                for step in -20..=60 {
                    let front = step as f32 * 0.25;
                    assert_eq!(
                        m.occupied(front, 4.5).bits(),
                        zones_of(r.occupied(front, 4.5, w))
                    );
                }
            }
        }
    }

    #[test]
    fn relations_on_the_cross() {
        let j = Junction::four_arm_cross(3.5).unwrap();
        let id = |arm: Arm, turn| MovementId(Route::with_turn(arm, turn).index() as u8);
        use crate::junction::geometry::Turn::*;
        for (a, b, relation) in [
            (
                id(Arm::A1, Right),
                id(Arm::A1, Left),
                Relation::SameIncoming,
            ),
            (id(Arm::A1, Right), id(Arm::A4, Straight), Relation::Merging),
            (
                id(Arm::A1, Straight),
                id(Arm::A2, Straight),
                Relation::Crossing,
            ),
            (id(Arm::A1, Straight), id(Arm::A3, Straight), Relation::None),
        ] {
            assert_eq!(j.relation(a, b), relation);
        }
    }

    #[test]
    fn the_digest_names_the_width() {
        let a = Junction::four_arm_cross(3.5).unwrap();
        assert_eq!(a.digest(), Junction::four_arm_cross(3.5).unwrap().digest());
        assert_ne!(a.digest(), Junction::four_arm_cross(3.6).unwrap().digest());
    }

    #[test]
    fn a_bad_width_is_refused() {
        assert!(Junction::four_arm_cross(f32::NAN).is_err());
        assert!(Junction::four_arm_cross(0.0).is_err());
    }
}
