//! The junction as one car's rules read it: its own movement's path and, for every movement of
//! the junction, what the rules ask of it — the zones it passes (so the collision area `COL`
//! of Sec. III-C with the own movement, and whether any two movements conflict), its path
//! length, where along it `COL` with the own movement ends, its incoming lane and its turn —
//! and the distance `x_S` from each incoming lane's stop line to the junction's centre, which
//! eq. (3)'s `τ_MTI` is the time to.
//!
//! A [`Controller`](crate::Controller) builds its view once, for its own movement, and every rule
//! reads the junction through it instead of the four-arm constants: the rules never see a lane
//! width. The view is a fixed-size table ([`MAX_MOVEMENTS`] rows, no allocation): 1 248 bytes
//! instead of the 6 480 of the whole [`Junction`], since a car needs the zones along its own
//! path only, and every lookup by movement is O(1); a movement named by lane ids (a heard
//! `MSGENTER`) is found from its lanes' ids and the lane's first row. [`JunctionView::new`] reads any junction;
//! [`JunctionView::cross`] builds the view of the paper's cross directly from its routes (without
//! building the 6 KB [`Junction`] on an MCU's stack), and its tests hold it equal to
//! `JunctionView::new(&Junction::four_arm_cross(w), …)` bit for bit.

use crate::junction::build::NO_MOVEMENT;
use crate::junction::cross;
use crate::junction::geometry::{Route, Turn, ROUTES};
use crate::junction::model::{
    InLane, Junction, LaneId, Movement, MovementId, OutLane, ZoneSet, MAX_INCOMING, MAX_MOVEMENTS,
    MAX_OUTGOING,
};

/// What the rules ask of one movement of the junction, seen from the own movement.
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
struct Row {
    /// Every zone the movement passes.
    zones: ZoneSet,
    /// Its path length from the stop line to the outgoing lane, metres.
    length_m: f32,
    /// Along its path, the end of its collision area with the own movement (`None`: none).
    col_exit_m: Option<f32>,
    /// Its incoming lane.
    from: InLane,
    /// Its outgoing lane.
    to: OutLane,
    /// Its turn.
    turn: Turn,
}

const NO_ROW: Row = Row {
    zones: ZoneSet::EMPTY,
    length_m: 0.0,
    col_exit_m: None,
    from: InLane(0),
    to: OutLane(0),
    turn: Turn::Straight,
};

/// The index of `id` in `ids`: first where ids counted up from the first one would put it (the
/// cross's and most descriptions' ids are consecutive), else by a scan.
fn index_of(ids: &[LaneId], id: LaneId) -> Option<u8> {
    let guess = id.0.wrapping_sub(ids.first()?.0);
    if ids.get(usize::from(guess)) == Some(&id) {
        return Some(guess);
    }
    let i = ids.iter().position(|&l| l == id)?;
    u8::try_from(i).ok()
}

/// One car's view of the junction (see the module doc).
#[derive(Clone, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct JunctionView {
    own: MovementId,
    path: Movement,
    rows: [Row; MAX_MOVEMENTS],
    n_movements: u8,
    centres: [f32; MAX_INCOMING],
    n_incoming: u8,
    /// The incoming lanes' ids in the description (what the wire names them by), by index.
    in_ids: [LaneId; MAX_INCOMING],
    /// The outgoing lanes' ids, by index.
    out_ids: [LaneId; MAX_OUTGOING],
    n_outgoing: u8,
    /// Per incoming lane, its first movement's row: where [`JunctionView::movement_of`] starts.
    first_row: [u8; MAX_INCOMING],
    longest_m: f32,
    shortest_m: f32,
}

impl JunctionView {
    /// The view of junction `j` from movement `own`; `None` if `own` is not one of its
    /// movements.
    ///
    /// `x_S` of an incoming lane is half the path of its straight movement (on the paper's cross
    /// the centre of the intersection, one lane width past the line), or, for a lane without a
    /// straight movement, half its longest path.
    pub fn new(j: &Junction, own: MovementId) -> Option<JunctionView> {
        let path = *j.movement(own)?;
        let mut view = JunctionView::empty(own, path);
        for (row, m) in view.rows.iter_mut().zip(j.movements()) {
            *row = row_of(m, &path);
        }
        view.n_movements = u8::try_from(j.movements().len()).ok()?;
        view.n_incoming = u8::try_from(j.incoming().len()).ok()?;
        view.n_outgoing = u8::try_from(j.outgoing().len()).ok()?;
        for (id, lane) in view.in_ids.iter_mut().zip(j.incoming()) {
            *id = lane.id;
        }
        for (id, lane) in view.out_ids.iter_mut().zip(j.outgoing()) {
            *id = lane.id;
        }
        view.measure();
        for (i, centre) in (0..view.n_incoming).zip(view.centres.iter_mut()) {
            let of_lane = || j.movements().iter().filter(move |m| m.from() == InLane(i));
            let straight = of_lane().find(|m| m.turn() == Turn::Straight);
            let length = straight.map_or_else(
                || of_lane().map(Movement::length_m).fold(0.0, f32::max),
                Movement::length_m,
            );
            *centre = 0.5 * length;
        }
        Some(view)
    }

    /// The view of the paper's cross with lanes `lane_width_m` wide ([`Junction::four_arm_cross`])
    /// from route `own`: movement `i` is route `i`, zone `k` subsection `S(k+1)`, and `x_S` one
    /// lane width past every stop line, computed from the routes as the cross's junction holds
    /// them.
    pub fn cross(own: Route, lane_width_m: f32) -> JunctionView {
        let mut view = JunctionView::empty(cross::movement(own), NO_MOVEMENT);
        view.become_cross(own, lane_width_m);
        view
    }

    /// This view made [`JunctionView::cross`]`(own, lane_width_m)` in place (no 1.2 KB
    /// temporary on an MCU's stack, [`crate::Controller::restart`]).
    #[inline(never)] // one copy in an MCU image, not one per place a controller is built
    pub fn become_cross(&mut self, own: Route, lane_width_m: f32) {
        let w = lane_width_m;
        let path = cross::movement_of(own, w);
        self.own = cross::movement(own);
        self.path = path;
        for (i, row) in self.rows.iter_mut().enumerate() {
            *row =
                Route::from_index(i).map_or(NO_ROW, |r| row_of(&cross::movement_of(r, w), &path));
        }
        self.n_movements = ROUTES as u8;
        self.n_incoming = 4;
        self.n_outgoing = 4;
        // the arms' lane ids, and none past them (a view restarted from another junction)
        let arms = crate::junction::geometry::Arm::ALL;
        for (k, (i, o)) in self.in_ids.iter_mut().zip(&mut self.out_ids).enumerate() {
            let arm = arms.get(k);
            *i = arm.map_or(LaneId(0), |&a| cross::incoming_id(a));
            *o = arm.map_or(LaneId(0), |&a| cross::outgoing_id(a));
        }
        self.measure();
        // every arm's straight path is two lane widths: x_S is one past the line
        let centre = 0.5 * Route::with_turn(own.clane(), Turn::Straight).path_length(w);
        for (i, c) in self.centres.iter_mut().enumerate() {
            *c = if i < 4 { centre } else { 0.0 };
        }
    }

    /// Sets the longest and the shortest path and each lane's first row from the rows.
    #[inline(never)]
    fn measure(&mut self) {
        let rows = self
            .rows
            .get(..usize::from(self.n_movements))
            .unwrap_or(&[]);
        // one pass from the last row back: each lane's first row is the one written last
        self.first_row = [self.n_movements; MAX_INCOMING];
        for (k, r) in (0..self.n_movements).zip(rows).rev() {
            if let Some(first) = self.first_row.get_mut(usize::from(r.from.index())) {
                *first = k;
            }
        }
        self.longest_m = rows.iter().map(|r| r.length_m).fold(0.0, f32::max);
        self.shortest_m = rows
            .iter()
            .map(|r| r.length_m)
            .fold(f32::INFINITY, f32::min);
    }

    fn empty(own: MovementId, path: Movement) -> JunctionView {
        JunctionView {
            own,
            path,
            rows: [NO_ROW; MAX_MOVEMENTS],
            n_movements: 0,
            centres: [0.0; MAX_INCOMING],
            n_incoming: 0,
            in_ids: [LaneId(0); MAX_INCOMING],
            out_ids: [LaneId(0); MAX_OUTGOING],
            n_outgoing: 0,
            first_row: [0; MAX_INCOMING],
            longest_m: 0.0,
            shortest_m: 0.0,
        }
    }

    fn row(&self, m: MovementId) -> Option<&Row> {
        self.rows
            .get(..usize::from(self.n_movements))?
            .get(usize::from(m.index()))
    }

    /// The own movement.
    pub const fn own(&self) -> MovementId {
        self.own
    }

    /// The own movement's path: its zones with their entries and exits, its length.
    pub const fn path(&self) -> &Movement {
        &self.path
    }

    /// The collision area `COL` of the own movement and `m` (Sec. III-C): the zones both pass;
    /// for a movement the junction does not have, every zone of the own path (the safe answer).
    pub fn col(&self, m: MovementId) -> ZoneSet {
        self.row(m).map_or(self.path.zones(), |r| {
            r.zones.intersection(self.path.zones())
        })
    }

    /// True if movements `a` and `b` can collide (`COL ≠ ∅`); an unknown movement conflicts with
    /// every movement.
    pub fn conflicts(&self, a: MovementId, b: MovementId) -> bool {
        match (self.row(a), self.row(b)) {
            (Some(a), Some(b)) => !a.zones.intersection(b.zones).is_empty(),
            _ => true,
        }
    }

    /// The path length of movement `m` from its stop line to its outgoing lane, metres.
    pub fn length_m(&self, m: MovementId) -> Option<f32> {
        self.row(m).map(|r| r.length_m)
    }

    /// Along the path of movement `m`, the end of its collision area with the own movement:
    /// once the rear of a car on `m` is past it, it has left `COL`. `None` if they share no zone
    /// or `m` is unknown.
    pub fn col_exit_of(&self, m: MovementId) -> Option<f32> {
        self.row(m).and_then(|r| r.col_exit_m)
    }

    /// The longest path of the junction, metres: how far past its line a car whose movement is
    /// not known may still be inside.
    pub const fn longest_m(&self) -> f32 {
        self.longest_m
    }

    /// The shortest path of the junction, metres: the least a car whose movement is not known
    /// may have left behind it once it is out.
    pub const fn shortest_m(&self) -> f32 {
        self.shortest_m
    }

    /// The part of the paths of `a` and `b`, two movements of one incoming lane, that both
    /// drive from the stop line, metres: the shorter path (on the paper's cross the subsections
    /// both cross; elsewhere at least what they share); infinite for one movement twice or an
    /// unknown one (all of it, and the outgoing lane).
    pub fn shared_m(&self, a: MovementId, b: Option<MovementId>) -> f32 {
        match (
            self.length_m(a),
            b.filter(|&b| b != a).and_then(|b| self.length_m(b)),
        ) {
            (Some(la), Some(lb)) => la.min(lb),
            _ => f32::INFINITY,
        }
    }

    /// The incoming lane of movement `m`.
    pub fn from(&self, m: MovementId) -> Option<InLane> {
        self.row(m).map(|r| r.from)
    }

    /// The outgoing lane of movement `m`.
    pub fn to(&self, m: MovementId) -> Option<OutLane> {
        self.row(m).map(|r| r.to)
    }

    /// The turn of movement `m` (what a car on it signals).
    pub fn turn(&self, m: MovementId) -> Option<Turn> {
        self.row(m).map(|r| r.turn)
    }

    /// The own incoming lane.
    pub const fn own_lane(&self) -> InLane {
        self.path.from()
    }

    /// True if `lane` is one of the junction's incoming lanes. A sensed car on any other is an
    /// unknown state: the SD rule and the V2V guards treat it as committed
    /// ([`crate::alg::sd::sd_clear`], [`crate::alg::guard::v2v_clear`]).
    pub const fn has_lane(&self, lane: InLane) -> bool {
        lane.index() < self.n_incoming
    }

    /// The number of incoming lanes.
    pub const fn lane_count(&self) -> u8 {
        self.n_incoming
    }

    /// The incoming lane whose id in the description is `id` (as an `MSGENTER` names it).
    pub fn lane_of(&self, id: LaneId) -> Option<InLane> {
        let ids = self.in_ids.get(..usize::from(self.n_incoming))?;
        index_of(ids, id).map(InLane)
    }

    /// The outgoing lane whose id in the description is `id`.
    pub fn out_lane_of(&self, id: LaneId) -> Option<OutLane> {
        let ids = self.out_ids.get(..usize::from(self.n_outgoing))?;
        index_of(ids, id).map(OutLane)
    }

    /// The movement from the incoming lane with id `from` to the outgoing lane with id `to`
    /// (how an `MSGENTER` names it), if the junction has it.
    pub fn movement_by_ids(&self, from: LaneId, to: LaneId) -> Option<MovementId> {
        let (from, to) = (self.lane_of(from)?, self.out_lane_of(to)?);
        self.movement_of(from, to)
    }

    /// The movement from incoming lane `from` to outgoing lane `to`, if the junction has it.
    pub fn movement_of(&self, from: InLane, to: OutLane) -> Option<MovementId> {
        // from the lane's first row on (a junction lists a lane's movements together, as the
        // cross and SUMO's connections do, so this is a few rows; any order stays correct)
        let first = *self.first_row.get(usize::from(from.index()))?;
        let rows = self
            .rows
            .get(usize::from(first)..usize::from(self.n_movements))?;
        let i = rows.iter().position(|r| r.from == from && r.to == to)?;
        u8::try_from(i + usize::from(first)).ok().map(MovementId)
    }

    /// The ids of the own movement's incoming and outgoing lane (what its `MSGENTER` carries).
    pub fn own_ids(&self) -> (LaneId, LaneId) {
        let from = self.in_ids.get(usize::from(self.path.from().index()));
        let to = self.out_ids.get(usize::from(self.path.to().index()));
        (
            from.copied().unwrap_or(LaneId(0)),
            to.copied().unwrap_or(LaneId(0)),
        )
    }

    /// `x_S` of incoming lane `lane`: the distance from its stop line to the junction's centre,
    /// which `τ_MTI` (eq. (3)) is the time to; `None` for a lane the junction does not have.
    pub fn centre_m(&self, lane: InLane) -> Option<f32> {
        self.centres
            .get(..usize::from(self.n_incoming))?
            .get(usize::from(lane.index()))
            .copied()
    }

    /// `x_S` of the own incoming lane.
    pub fn own_centre_m(&self) -> f32 {
        self.centre_m(self.path.from()).unwrap_or(0.0)
    }

    /// The movement leaving incoming lane `lane` with turn `turn` (what a car's indicator
    /// signals), if the junction has exactly one. A lane with two movements of one turn (two
    /// right turns onto different arms of a five-arm junction, say) leaves the indicator
    /// ambiguous: `None`, the movement is unknown and every rule treats the car as one that may
    /// conflict (docs/PROTOCOL.md §15).
    pub fn with_turn(&self, lane: InLane, turn: Turn) -> Option<MovementId> {
        let rows = self.rows.get(..usize::from(self.n_movements))?;
        let same = |r: &Row| r.from == lane && r.turn == turn;
        let i = rows.iter().position(same)?;
        if rows.get(i + 1..)?.iter().any(same) {
            return None;
        }
        u8::try_from(i).ok().map(MovementId)
    }
}

/// What the view keeps of movement `m`, seen from the own movement's path `own`. Out of line:
/// one copy in an MCU image, not one per route unrolled.
#[inline(never)]
fn row_of(m: &Movement, own: &Movement) -> Row {
    Row {
        zones: m.zones(),
        length_m: m.length_m(),
        col_exit_m: m.col_exit(m.zones().intersection(own.zones())),
        from: m.from(),
        to: m.to(),
        turn: m.turn(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::junction::geometry::Arm;

    /// The view built from the routes is the view of the built cross, bit for bit, for every
    /// route and width; and it answers what the routes answer.
    #[test]
    fn the_cross_view_is_the_view_of_the_cross() {
        for w in [3.5f32, 3.2, 2.9] {
            let j = Junction::four_arm_cross(w).unwrap();
            for own in (0..ROUTES).filter_map(Route::from_index) {
                let v = JunctionView::cross(own, w);
                assert_eq!(
                    Some(&v),
                    JunctionView::new(&j, cross::movement(own)).as_ref()
                );
                assert_eq!(v.own_centre_m().to_bits(), w.to_bits());
                assert_eq!(v.longest_m().to_bits(), (3.0 * w).to_bits());
                assert_eq!(v.shortest_m().to_bits(), w.to_bits());
                for r in (0..ROUTES).filter_map(Route::from_index) {
                    let m = cross::movement(r);
                    assert_eq!(v.col(m).bits(), u64::from(own.col(r).bits()));
                    assert_eq!(v.conflicts(cross::movement(own), m), own.conflicts(r));
                    assert_eq!(
                        v.length_m(m).map(f32::to_bits),
                        Some(r.path_length(w).to_bits())
                    );
                    let exit = r.col_exit(own.col(r), w).map(f32::to_bits);
                    assert_eq!(v.col_exit_of(m).map(f32::to_bits), exit);
                    assert_eq!(v.with_turn(cross::in_lane(r.clane()), r.turn()), Some(m));
                    if r.clane() == own.clane() {
                        let shared =
                            f32::from(own.subsection_count().min(r.subsection_count())) * w;
                        let want = if r == own { f32::INFINITY } else { shared };
                        assert_eq!(
                            v.shared_m(cross::movement(own), Some(m)).to_bits(),
                            want.to_bits()
                        );
                    }
                }
            }
        }
    }

    /// An unknown movement or lane gets the safe answer: it conflicts, shares every zone.
    #[test]
    fn unknown_movements_get_the_safe_answer() {
        let own = Route::with_turn(Arm::A1, Turn::Left);
        let v = JunctionView::cross(own, 3.5);
        let unknown = MovementId(ROUTES as u8);
        assert!(v.conflicts(v.own(), unknown));
        assert_eq!(v.col(unknown), v.path().zones());
        assert_eq!((v.length_m(unknown), v.col_exit_of(unknown)), (None, None));
        assert_eq!(v.centre_m(InLane(4)), None);
    }

    /// On another junction the view reads that junction: the T of the builder's tests seen from
    /// the stem's right turn (movement 0, zones 0 and 1).
    #[test]
    fn the_view_of_a_t_junction() {
        let j = crate::junction::build::tests::t_junction().build().unwrap();
        let v = JunctionView::new(&j, MovementId(0)).unwrap();
        assert_eq!(JunctionView::new(&j, MovementId(6)), None);
        // west → east straight (movement 4): zones 2 (0..6 m) and 1 (6..12 m); COL = {1}
        assert_eq!(v.col(MovementId(4)).bits(), 0b10);
        assert_eq!(v.col_exit_of(MovementId(4)), Some(12.0));
        // east → west straight (movement 2): zone 1 first, 0..6 m
        assert_eq!(v.col_exit_of(MovementId(2)), Some(6.0));
        assert_eq!(v.path().col_entry(v.col(MovementId(4))), Some(2.0));
        assert!(v.conflicts(MovementId(2), MovementId(5)));
        // x_S: the stem has no straight movement (half its longest, 10 m), the main road has
        assert_eq!(v.centre_m(InLane(0)), Some(5.0));
        assert_eq!(v.centre_m(InLane(1)), Some(6.0));
        assert_eq!(v.own_centre_m(), 5.0);
        assert_eq!((v.longest_m(), v.shortest_m()), (12.0, 6.0));
        assert_eq!(v.with_turn(InLane(1), Turn::Left), Some(MovementId(3)));
        assert_eq!(v.with_turn(InLane(0), Turn::Straight), None);
        // the stem's two movements share the first 6 m (the shorter path)
        assert_eq!(v.shared_m(MovementId(0), Some(MovementId(1))), 6.0);
        assert_eq!(v.from(MovementId(5)), Some(InLane(2)));
    }

    /// A lane with two movements of one turn leaves a car's indicator ambiguous: no movement
    /// (the rules then treat the car as one that may conflict), where one of a kind names it.
    #[test]
    fn an_indicator_names_a_movement_only_when_its_lane_has_one_of_that_turn() {
        let mut b = crate::junction::build::tests::t_junction();
        // the stem gets a second right turn, onto the third outgoing lane (as a five-arm
        // junction's lane has two right turns onto different arms)
        let m = b.movement(LaneId(3), LaneId(13), Turn::Right, 8.0).unwrap();
        b.zone(m, 2, 0.0, 4.0).unwrap();
        let j = b.build().unwrap();
        let v = JunctionView::new(&j, MovementId(0)).unwrap();
        assert_eq!(v.with_turn(InLane(2), Turn::Right), None);
        assert_eq!(v.with_turn(InLane(2), Turn::Straight), Some(MovementId(4)));
        assert_eq!(v.with_turn(InLane(0), Turn::Right), Some(MovementId(0)));
    }

    /// The view is a fixed-size table (docs/MEMORY.md).
    #[test]
    fn a_view_has_a_fixed_size() {
        assert_eq!(core::mem::size_of::<JunctionView>(), 1_248);
    }
}
