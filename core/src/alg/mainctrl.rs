//! MAINCTRL (paper Sec. III-C): from the agreed set of `MSGENTER`s, every car derives the same
//! crossing order and decides whether it proceeds with `a_PR` (eq. (4)) or slows down with
//! `a_NOPR` (eq. (5)) and waits.
//!
//! Order: FCFS by `τ_MTI`; equal MTIs are broken by UID, the higher UID first, as the paper
//! writes it (`τ_j = min τ_i & UID_j > min UID_i`), and then by lane so the order is total.
//!
//! Who proceeds: the paper lets `C_j` proceed if `COL = ∅` or `|τ_j − min_{i≠j} τ_i| > τ_TH`, or if
//! it is first. With three or more cars that rule is unsafe (a car far behind the first may
//! proceed while a car between them was slowed down into its path), so we apply it pairwise in
//! crossing order: `C_j` proceeds iff for every earlier car `C_i` whose route conflicts,
//! `C_i` proceeds and `|τ_j − τ_i| > τ_TH`. For two cars this is exactly the paper's rule
//! (`docs/PROTOCOL.md`).

use crate::junction::model::{LaneId, LaneSet, MovementId};
use crate::junction::view::JunctionView;
use crate::wire::message::MsgEnter;
use core::cmp::Ordering;

/// Largest round: one car per arm of the cross. On a junction with more incoming lanes a car
/// past the fourth in the crossing order gets no decision and falls back to SD
/// (docs/JUNCTIONS.md, "Limits").
pub const MAX_ROUND: usize = 4;

/// The agreed outcome of one MAINCTRL, identical at every car that initiates it.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Agreement {
    /// The `MSGENTER`s in crossing order.
    pub order: heapless::Vec<MsgEnter, MAX_ROUND>,
    /// Bit `k` set: the `k`-th car of `order` proceeds.
    pub proceed: u8,
}

/// One car's view of an [`Agreement`].
#[derive(Clone, Copy, Debug, PartialEq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Decision {
    /// Position of the car in the crossing order (0 = first).
    pub rank: u8,
    /// True: proceed with `a_PR`; false: slow down and wait for the proceeding cars to exit.
    pub proceed: bool,
    /// Lanes of the cars that proceed (what a waiting car waits for).
    pub proceeding: LaneSet,
    /// Lanes of the whole round.
    pub members: LaneSet,
    /// Largest `τ_MTI` among the proceeding cars, seconds.
    pub max_proceeding_tau: f32,
}

/// The total crossing order: `τ` ascending, then UID descending, then incoming lane id.
pub fn precedes(a: &MsgEnter, b: &MsgEnter) -> Ordering {
    a.tau_mti
        .total_cmp(&b.tau_mti)
        .then_with(|| b.uid.cmp(&a.uid))
        .then_with(|| a.from.cmp(&b.from))
}

/// True if the two cars' movements of junction `j` conflict (`COL ≠ ∅`); a movement `j` does
/// not have (`None`) conflicts with all.
fn conflict(j: &JunctionView, a: Option<MovementId>, b: Option<MovementId>) -> bool {
    match (a, b) {
        (Some(ma), Some(mb)) => j.conflicts(ma, mb),
        _ => true,
    }
}

/// The movement of junction `j` of each member of `order` (`None`: one `j` does not have).
fn movements(j: &JunctionView, order: &[MsgEnter]) -> [Option<MovementId>; MAX_ROUND] {
    let mut moves = [None; MAX_ROUND];
    for (m, e) in moves.iter_mut().zip(order) {
        *m = j.movement_by_ids(e.from, e.to);
    }
    moves
}

impl Agreement {
    /// Orders the members and decides who proceeds with threshold `τ_TH = tau_th` (the paper's
    /// proceed rule, pairwise in crossing order: `docs/PROTOCOL.md` §5), their conflicts read
    /// from junction `j` (any member's view: every view holds every pair). At most
    /// [`MAX_ROUND`] members are used (one per lane); extra ones are ignored.
    pub fn new(
        j: &JunctionView,
        members: impl Iterator<Item = MsgEnter>,
        tau_th: f32,
    ) -> Agreement {
        Agreement::with_movements(j, members, tau_th, false).0
    }

    /// [`Agreement::new`], and the members' movements of `j` in its order (`None` past the
    /// order, or for a movement `j` does not have), looked up once for the rules that read them.
    /// With `in_order` ([`crate::rules::Rules::follow_in_order`]) a member also proceeds behind
    /// an earlier conflicting proceeding member within `τ_TH` of it: it follows that member
    /// (the order guard, [`crate::alg::guard::member_cleared`]), and so every member proceeds.
    pub fn with_movements(
        j: &JunctionView,
        members: impl Iterator<Item = MsgEnter>,
        tau_th: f32,
        in_order: bool,
    ) -> (Agreement, [Option<MovementId>; MAX_ROUND]) {
        // Sorted insertion: no sort routine in the image (the generic `sort_unstable_by` costs
        // ~1 KiB of MCU flash). One member per lane makes `precedes` a total order, so the
        // result is the order `sort` would give. Of more than MAX_ROUND members the first
        // MAX_ROUND in that order are kept, whatever order the members come in: every member
        // keeps the same ones (a later one displaces the last; the rest fall back to SD).
        let mut order: heapless::Vec<MsgEnter, MAX_ROUND> = heapless::Vec::new();
        for m in members {
            let at = order
                .iter()
                .position(|o| precedes(&m, o) == Ordering::Less)
                .unwrap_or(order.len());
            if order.is_full() {
                if at >= order.len() {
                    continue;
                }
                order.pop();
            }
            // Cannot fail: the vector is not full.
            let _ = order.insert(at, m);
        }
        let moves = movements(j, &order);
        let mut proceed = 0u8;
        for (k, ck) in order.iter().enumerate() {
            let mk = moves.get(k).copied().flatten();
            let ok = order.iter().take(k).enumerate().all(|(i, ci)| {
                !conflict(j, moves.get(i).copied().flatten(), mk)
                    || (proceed & (1 << i) != 0
                        && (in_order || (ck.tau_mti - ci.tau_mti).abs() > tau_th))
            });
            if ok {
                proceed |= 1 << k;
            }
        }
        (Agreement { order, proceed }, moves)
    }

    /// The decision of the car with UID `uid`, if it is a member; lanes as junction `j` names
    /// them (a member whose lane `j` lacks is in no set: none is, after [`crate::Frame::fits`]).
    pub fn decision(&self, j: &JunctionView, uid: u32) -> Option<Decision> {
        let rank = self.order.iter().position(|m| m.uid == uid)?;
        let mut proceeding = LaneSet::EMPTY;
        let mut members = LaneSet::EMPTY;
        let mut max_tau = 0.0f32;
        for (k, m) in self.order.iter().enumerate() {
            let Some(lane) = j.lane_of(m.from) else {
                continue;
            };
            members = members.with(lane);
            if self.proceed & (1 << k) != 0 {
                proceeding = proceeding.with(lane);
                if m.tau_mti > max_tau {
                    max_tau = m.tau_mti;
                }
            }
        }
        Some(Decision {
            rank: rank as u8,
            proceed: self.proceed & (1 << rank) != 0,
            proceeding,
            members,
            max_proceeding_tau: max_tau,
        })
    }

    /// The incoming lane id of the `k`-th car in the order.
    pub fn lane(&self, k: usize) -> Option<LaneId> {
        self.order.get(k).map(|m| m.from)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::junction::cross;
    use crate::junction::geometry::Arm;
    use crate::junction::geometry::{Route, Turn};

    /// A view of the paper's cross (every view holds every pair's conflict).
    fn cross_view() -> JunctionView {
        JunctionView::cross(Route::with_turn(Arm::A1, Turn::Straight), 3.5)
    }

    fn e(uid: u32, arm: Arm, turn: Turn, tau: f32) -> MsgEnter {
        MsgEnter::new(
            uid,
            crate::junction::cross::ids(Route::with_turn(arm, turn)),
            crate::junction::cross::default_digest(),
            tau,
        )
        .unwrap()
    }

    #[test]
    fn order_is_independent_of_arrival_order() {
        // Ties on τ_MTI (1 and 2, 3 and 4) exercise the UID tie-break.
        let m = [
            e(1, Arm::A1, Turn::Straight, 5.0),
            e(2, Arm::A2, Turn::Left, 5.0),
            e(3, Arm::A3, Turn::Right, 2.0),
            e(4, Arm::A4, Turn::Straight, 2.0),
        ];
        let reference = [4u32, 3, 2, 1];
        let mut idx = [0usize, 1, 2, 3];
        // All 24 permutations (Heap's algorithm, iterative).
        let mut c = [0usize; 4];
        let mut i = 0;
        let check = |idx: &[usize; 4]| {
            let a = Agreement::new(&cross_view(), idx.iter().map(|&k| m[k]), 2.0);
            let uids: heapless::Vec<u32, 4> = a.order.iter().map(|o| o.uid).collect();
            assert_eq!(uids.as_slice(), &reference, "arrival order {idx:?}");
        };
        check(&idx);
        let mut seen = 1;
        while i < 4 {
            if c[i] < i {
                if i % 2 == 0 {
                    idx.swap(0, i);
                } else {
                    idx.swap(c[i], i);
                }
                check(&idx);
                seen += 1;
                c[i] += 1;
                i = 0;
            } else {
                c[i] = 0;
                i += 1;
            }
        }
        assert_eq!(seen, 24);
    }

    #[test]
    fn fcfs_by_mti_with_uid_tie_break() {
        let a = Agreement::new(
            &cross_view(),
            [
                e(1, Arm::A1, Turn::Straight, 5.0),
                e(2, Arm::A2, Turn::Straight, 4.0),
            ]
            .into_iter(),
            2.0,
        );
        assert_eq!(a.order[0].uid, 2);
        assert!(a.decision(&cross_view(), 2).unwrap().proceed);
        assert!(!a.decision(&cross_view(), 1).unwrap().proceed);
        // equal MTI: the higher UID goes first (paper: UID_j > min UID_i)
        let a = Agreement::new(
            &cross_view(),
            [
                e(1, Arm::A1, Turn::Straight, 5.0),
                e(2, Arm::A2, Turn::Straight, 5.0),
            ]
            .into_iter(),
            2.0,
        );
        assert_eq!(a.order[0].uid, 2);
        assert!(
            a.decision(&cross_view(), 2).unwrap().proceed
                && !a.decision(&cross_view(), 1).unwrap().proceed
        );
    }

    #[test]
    fn no_conflict_or_far_apart_both_proceed() {
        // two right turns: COL = ∅
        let a = Agreement::new(
            &cross_view(),
            [
                e(1, Arm::A1, Turn::Right, 5.0),
                e(2, Arm::A2, Turn::Right, 5.1),
            ]
            .into_iter(),
            2.0,
        );
        assert_eq!(a.proceed, 0b11);
        let a = Agreement::new(
            &cross_view(),
            [
                e(1, Arm::A1, Turn::Straight, 1.0),
                e(2, Arm::A2, Turn::Straight, 5.0),
            ]
            .into_iter(),
            2.0,
        );
        assert_eq!(a.proceed, 0b11);
    }

    /// Following in order, a conflicting member within `τ_TH` of an earlier one proceeds behind
    /// it (the order guard makes it wait for that car), and so does one behind it: every member
    /// proceeds, in the same order; without the rule the later ones wait.
    #[test]
    fn in_order_every_member_proceeds_behind_the_earlier_ones() {
        let ms = [
            e(1, Arm::A1, Turn::Straight, 1.0),
            e(2, Arm::A2, Turn::Straight, 1.5),
            e(3, Arm::A3, Turn::Left, 2.0),
        ];
        let (paper, _) = Agreement::with_movements(&cross_view(), ms.into_iter(), 2.0, false);
        let (ours, _) = Agreement::with_movements(&cross_view(), ms.into_iter(), 2.0, true);
        assert_eq!(paper.order, ours.order);
        assert_eq!(paper.proceed, 0b001);
        assert_eq!(ours.proceed, 0b111);
        assert_eq!(Agreement::new(&cross_view(), ms.into_iter(), 2.0), paper);
    }

    /// The three-car case where the paper's `min_{i≠j}` rule would let the last car go although
    /// the middle one, which it conflicts with, was slowed down.
    #[test]
    fn third_car_does_not_pass_a_waiting_conflicting_car() {
        let first = e(1, Arm::A1, Turn::Straight, 1.0);
        let middle = e(2, Arm::A2, Turn::Straight, 1.5);
        let last = e(3, Arm::A3, Turn::Left, 4.0);
        assert!(last
            .cross_route()
            .unwrap()
            .conflicts(middle.cross_route().unwrap()));
        let a = Agreement::new(&cross_view(), [last, middle, first].into_iter(), 2.0);
        assert!(a.decision(&cross_view(), 1).unwrap().proceed);
        assert!(!a.decision(&cross_view(), 2).unwrap().proceed);
        assert!(
            !a.decision(&cross_view(), 3).unwrap().proceed,
            "paper's rule: |4 - 1| > 2 would proceed"
        );
        let d = a.decision(&cross_view(), 3).unwrap();
        assert_eq!(d.proceeding, cross::lanes_of(&[Arm::A1]));
        assert_eq!(d.members.len(), 3);
    }

    #[test]
    fn order_is_independent_of_input_order() {
        let ms = [
            e(7, Arm::A1, Turn::Left, 2.0),
            e(3, Arm::A2, Turn::Right, 2.0),
            e(5, Arm::A3, Turn::Straight, 1.0),
            e(9, Arm::A4, Turn::Straight, 3.0),
        ];
        let base = Agreement::new(&cross_view(), ms.iter().copied(), 1.0);
        let mut perm = ms;
        for k in 0..24 {
            perm.swap(k % 4, (k * 7 + 1) % 4);
            assert_eq!(
                Agreement::new(&cross_view(), perm.iter().copied(), 1.0),
                base
            );
        }
    }

    /// Of more members than a round holds (a junction with more than four incoming lanes),
    /// every car keeps the same first four in crossing order, whatever order it holds them in:
    /// two cars that each kept another four would each proceed first (a crossing of
    /// conflicting cars, seen on the two-lane cross before this rule).
    #[test]
    fn of_five_members_every_order_keeps_the_same_first_four() {
        let fifth = MsgEnter::new(
            11,
            (
                crate::junction::model::LaneId(9),
                crate::junction::model::LaneId(10),
            ),
            crate::junction::cross::default_digest(),
            0.5,
        )
        .unwrap();
        let ms = [
            e(7, Arm::A1, Turn::Left, 2.0),
            e(3, Arm::A2, Turn::Right, 2.5),
            e(5, Arm::A3, Turn::Straight, 1.0),
            e(9, Arm::A4, Turn::Straight, 3.0),
            fifth,
        ];
        let kept: [u32; 4] = [11, 5, 7, 3];
        for r in 0..5 {
            let mut m = ms;
            m.rotate_left(r);
            let a = Agreement::new(&cross_view(), m.iter().copied(), 1.0);
            let uids: heapless::Vec<u32, MAX_ROUND> = a.order.iter().map(|o| o.uid).collect();
            assert_eq!(uids.as_slice(), &kept, "rotation {r}");
            m.reverse();
            assert_eq!(Agreement::new(&cross_view(), m.iter().copied(), 1.0), a);
        }
    }
}
