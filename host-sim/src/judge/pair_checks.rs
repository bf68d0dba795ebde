//! The monitor's checks between pairs of cars, slot by slot ([`crate::judge::monitor`]): collisions in
//! the junction (two cars in one zone at one instant — on the paper's cross a subsection — or
//! their bodies touching in the plane), rear-end contacts along a lane, and the
//! V2V/SD inconsistency (one car fell back to SD while another still negotiates). Each is found
//! over the slot's continuous motion ([`crate::car::motion`]), not only at slot ends.
//!
//! Only the pairs that can meet are looked at: collisions among the cars that were in `S`
//! during the slot, rear-end contacts among the cars that share a lane, inconsistencies between
//! the cars in SD only and the ones negotiating; the state carried from slot to slot (overlaps
//! and contacts still open, inconsistency runs) is kept for those pairs only. Every other pair
//! would find nothing, so the results are those of checking every pair, at a cost that grows
//! with the cars on each lane and in `S` instead of with the square of all cars.

use crate::car::footprint;
use crate::car::motion::{intervals_overlap, min_separation, SlotMotion};
use crate::car::vehicle::Vehicle;
use crate::judge::slot_view::SlotView;
use crate::junction::plane::Plane;
use ftic_core::controller::Phase;
use ftic_core::junction::model::{Junction, ZoneSet, MAX_VISITS};
use ftic_core::Params;
use serde::{Deserialize, Serialize};
use std::collections::{HashMap, HashSet};

/// Two cars found in one zone, or touching in the junction.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Collision {
    /// First slot of the overlap.
    pub slot: u32,
    /// The two UIDs.
    pub uids: (u32, u32),
    /// Shared zones as a bit mask (bit i = zone i; on the paper's cross S(i+1)); 0 for bodies
    /// that touched outside any shared zone.
    pub subsections: u64,
}

/// What the pair checks found over the slots so far.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PairFindings {
    /// Every collision, in the order found (slot, then the pair's indices).
    pub collisions: Vec<Collision>,
    /// Rear-end contacts between cars on the same lane.
    pub rear_end: usize,
    /// Longest run of slots in which one car had fallen back to SD while another still
    /// negotiated.
    pub max_inconsistency_slots: u32,
}

/// A pair of car indices, the lower first.
type Pair = (usize, usize);

/// A car on a lane: the lowest and highest coordinate its front had along the lane during the
/// slot (the slot's motion and the car's end position), and its index.
type Lane = (f64, f64, usize);

/// Two cars whose spans on a lane are farther apart than a car length and this much are not in
/// contact at any instant of the slot (`lane_contact_during` tells apart by 1e-6 m).
const SPAN_MARGIN_M: f64 = 1e-3;

/// The pair checks' state and per-slot buffers (reused from slot to slot).
#[derive(Clone, Debug, Default)]
pub struct PairChecks {
    /// Pairs that shared a subsection at the last slot's end (an overlap counts once).
    open_overlaps: HashSet<Pair>,
    /// Pairs in rear-end contact at the last slot's end.
    open_rear: HashSet<Pair>,
    /// What was found so far.
    found: PairFindings,
    /// Pairs inconsistent for this many slots in a row, up to the last slot.
    inconsistency: HashMap<Pair, u32>,
    /// The extents of the cars on the road, in the order of their indices.
    extents: Vec<Extent>,
    /// Per car index, its position in `extents` (valid for the cars on the road only).
    at: Vec<usize>,
    in_s: Vec<usize>,
    /// Per incoming lane, then per outgoing lane: the cars on it with the span their fronts
    /// covered along it during the slot (`Lane`), by the span's start.
    by_clane: Vec<Vec<Lane>>,
    by_nlane: Vec<Vec<Lane>>,
    sd_only: Vec<usize>,
    negotiating: Vec<usize>,
    next_overlaps: HashSet<Pair>,
    next_rear: HashSet<Pair>,
    /// The pairs in rear-end contact during this slot.
    rear_now: HashSet<Pair>,
    next_inconsistency: HashMap<Pair, u32>,
}

impl PairChecks {
    /// Checks slot `slot` (collisions, rear-end contacts, the longest inconsistency).
    pub fn on_slot(&mut self, slot: u32, w: &SlotView<'_>, p: &Params) {
        self.group(w, p);
        self.collisions(slot, w, p);
        self.rear_ends(w, p);
        self.inconsistencies();
    }

    /// What was found so far.
    pub fn findings(&self) -> &PairFindings {
        &self.found
    }

    /// Sorts this slot's cars on the road into the groups whose pairs can meet.
    fn group(&mut self, w: &SlotView<'_>, p: &Params) {
        self.extents.clear();
        self.in_s.clear();
        self.sd_only.clear();
        self.negotiating.clear();
        for g in self.by_clane.iter_mut().chain(self.by_nlane.iter_mut()) {
            g.clear();
        }
        self.by_clane
            .resize_with(w.junction.incoming().len(), Vec::new);
        self.by_nlane
            .resize_with(w.junction.outgoing().len(), Vec::new);
        self.at.resize(w.cars.len(), usize::MAX);
        for &i in w.on_road {
            let (v, m) = (&w.cars[i], &w.motion[i]);
            let e = Extent::new(v, m, w.junction, p);
            if e.in_s() {
                self.in_s.push(i);
            }
            let (lo, hi) = (
                e.range.0.min(e.range.1).min(v.x),
                e.range.0.max(e.range.1).max(v.x),
            );
            if let Some(g) = self.by_clane.get_mut(usize::from(v.way.from.index())) {
                g.push((lo, hi, i));
            }
            if let Some(g) = self.by_nlane.get_mut(usize::from(v.way.to.index())) {
                g.push((lo - e.path, hi - e.path, i));
            }
            match w.phases.get(i) {
                Some(Phase::SdOnly) => self.sd_only.push(i),
                Some(Phase::Enter | Phase::Ack) => self.negotiating.push(i),
                _ => {}
            }
            self.at[i] = self.extents.len();
            self.extents.push(e);
        }
        for g in self.by_clane.iter_mut().chain(self.by_nlane.iter_mut()) {
            g.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.2.cmp(&b.2)));
        }
    }

    /// Collisions among the cars in `S` of different incoming lanes, in the order of their
    /// indices: the paper's zone check (two cars of conflicting movements in one subsection at
    /// one instant, a protocol violation even without contact), and their bodies touching in
    /// the plane ([`footprint`]). Cars of one incoming lane share their path: theirs are the
    /// rear-end contacts ([`PairChecks::rear_ends`]).
    fn collisions(&mut self, slot: u32, w: &SlotView<'_>, p: &Params) {
        for (x, &i) in self.in_s.iter().enumerate() {
            for &j in &self.in_s[x + 1..] {
                let (ci, cj) = (&w.cars[i], &w.cars[j]);
                if ci.way.from == cj.way.from {
                    continue;
                }
                let (a, b) = (&self.extents[self.at[i]], &self.extents[self.at[j]]);
                let (shared, open_at_end) = conflict((ci, a), (cj, b), w.plane, p);
                if shared.is_some() && !self.open_overlaps.contains(&(i, j)) {
                    self.found.collisions.push(Collision {
                        slot,
                        uids: (ci.uid, cj.uid),
                        subsections: shared.unwrap_or(0),
                    });
                }
                if open_at_end {
                    self.next_overlaps.insert((i, j));
                }
            }
        }
        std::mem::swap(&mut self.open_overlaps, &mut self.next_overlaps);
        self.next_overlaps.clear();
    }

    /// Rear-end contacts among the cars of one incoming lane, and among the cars of one
    /// outgoing lane that came from different ones (the others were checked with their lane).
    /// Along a lane only cars whose spans come within a car length can touch: each car is
    /// paired with the ones after it in span order until a span starts too far ahead.
    fn rear_ends(&mut self, w: &SlotView<'_>, p: &Params) {
        self.rear_now.clear();
        // cars of one path in `S`: their bodies in the plane, wherever they touch
        for (x, &i) in self.in_s.iter().enumerate() {
            for &j in &self.in_s[x + 1..] {
                let (ci, cj) = (&w.cars[i], &w.cars[j]);
                let (a, b) = (&self.extents[self.at[i]], &self.extents[self.at[j]]);
                if !one_path(ci, a, cj, b) {
                    continue;
                }
                let c = footprint::contact(w.plane, (&ci.way, &a.motion), (&cj.way, &b.motion), p);
                if c.during {
                    self.rear_now.insert((i, j));
                }
                if c.at_end {
                    self.next_rear.insert((i, j));
                }
            }
        }
        let reach = f64::from(p.vehicle.car_length_m) + SPAN_MARGIN_M;
        for (lanes, same_clane_done) in [(&self.by_clane, false), (&self.by_nlane, true)] {
            for g in lanes {
                for (x, &(_, hi, a)) in g.iter().enumerate() {
                    for &(lo, _, b) in &g[x + 1..] {
                        if lo > hi + reach {
                            break;
                        }
                        let (i, j) = (a.min(b), a.max(b));
                        let (ci, cj) = (&w.cars[i], &w.cars[j]);
                        if same_clane_done && ci.way.from == cj.way.from {
                            continue;
                        }
                        let (ei, ej) = (&self.extents[self.at[i]], &self.extents[self.at[j]]);
                        let contact_end = lane_contact_at_end(ci, cj, p);
                        let during = || lane_contact_during((ci, ei), (cj, ej), ei.motion.dt, p);
                        if contact_end || during() {
                            self.rear_now.insert((i, j));
                        }
                        if contact_end {
                            self.next_rear.insert((i, j));
                        }
                    }
                }
            }
        }
        let open = &self.open_rear;
        self.found.rear_end += self.rear_now.iter().filter(|k| !open.contains(k)).count();
        std::mem::swap(&mut self.open_rear, &mut self.next_rear);
        self.next_rear.clear();
    }

    /// One car in SD only while another negotiates (paper Sec. IV-B: at most 2F+2 slots).
    fn inconsistencies(&mut self) {
        for &s in &self.sd_only {
            for &g in &self.negotiating {
                let pair = (s.min(g), s.max(g));
                let run = self.inconsistency.get(&pair).copied().unwrap_or(0) + 1;
                let longest = &mut self.found.max_inconsistency_slots;
                *longest = (*longest).max(run);
                self.next_inconsistency.insert(pair, run);
            }
        }
        std::mem::swap(&mut self.inconsistency, &mut self.next_inconsistency);
        self.next_inconsistency.clear();
    }
}

/// Two cars of different incoming lanes in one slot: the zones (bit mask) they shared at one
/// instant, or `Some(0)` if they shared none but their bodies touched in the plane, or `None`;
/// and whether they still share a zone or touch at the slot's end.
fn conflict(
    (ci, a): (&Vehicle, &Extent),
    (cj, b): (&Vehicle, &Extent),
    plane: &Plane,
    p: &Params,
) -> (Option<u64>, bool) {
    let at_end = a.occupied.intersection(b.occupied);
    let shared = at_end.bits() | shared_during(a, b);
    if shared != 0 {
        return (Some(shared), !at_end.is_empty());
    }
    if ci.way.to == cj.way.to {
        // merged onto one lane: a contact is a rear-end one ([`one_path`])
        return (None, false);
    }
    let c = footprint::contact(plane, (&ci.way, &a.motion), (&cj.way, &b.motion), p);
    (c.during.then_some(0), c.at_end)
}

/// True if two cars in `S` are on one path during the slot, so that a contact of theirs is a
/// rear-end contact: they came from one incoming lane, or they go onto one outgoing lane and
/// share no subsection in the slot (the one behind is still inside while the other has just
/// merged out ahead of it).
fn one_path(ci: &Vehicle, a: &Extent, cj: &Vehicle, b: &Extent) -> bool {
    ci.way.from == cj.way.from
        || (ci.way.to == cj.way.to
            && a.occupied.intersection(b.occupied).is_empty()
            && shared_during(a, b) == 0)
}

/// Zones (bit mask) that the two cars occupied at one same instant of the slot.
fn shared_during(a: &Extent, b: &Extent) -> u64 {
    let mut bits = 0;
    for &(za, wa) in a.windows() {
        for &(zb, wb) in b.windows() {
            if za == zb && intervals_overlap(wa, wb) {
                bits |= 1u64 << za;
            }
        }
    }
    bits
}

/// The two cars' lane coordinates offset and the lanes they share: the same incoming lane (both
/// fronts at or before the line) or the same outgoing lane (both fronts past their path).
fn lane_contact_at_end(ci: &Vehicle, cj: &Vehicle, p: &Params) -> bool {
    let l = f64::from(p.vehicle.car_length_m);
    let incoming = ci.way.from == cj.way.from && ci.x <= 0.0 && cj.x <= 0.0;
    let (ui, uj) = (out_coordinate(ci), out_coordinate(cj));
    let outgoing = ci.way.to == cj.way.to && ui > 0.0 && uj > 0.0;
    (incoming && (ci.x - cj.x).abs() < l) || (outgoing && (ui - uj).abs() < l)
}

/// Metres of the front past the end of the car's path through the junction.
fn out_coordinate(c: &Vehicle) -> f64 {
    c.x - f64::from(c.way.path_m)
}

/// A rear-end contact at any instant of the slot: on the incoming lane while both fronts are
/// before the line (a prefix of the slot, the motion being monotone), on the outgoing lane while
/// both are past their paths (a suffix). Two cars whose fronts stay farther apart than a car
/// length over the whole slot (their position ranges, [`Extent::range`]) are not checked
/// further: `min_separation` could only find a larger distance.
fn lane_contact_during(
    (ci, a): (&Vehicle, &Extent),
    (cj, b): (&Vehicle, &Extent),
    dt: f64,
    p: &Params,
) -> bool {
    let l = f64::from(p.vehicle.car_length_m);
    let apart = |offset: f64| {
        let gap = (b.range.0 - (a.range.1 + offset)).max(a.range.0 + offset - b.range.1);
        gap > l + 1e-6
    };
    if ci.way.from == cj.way.from && !apart(0.0) {
        let until = a.in_until.min(b.in_until).min(dt);
        if until >= 0.0 && min_separation(&a.motion, &b.motion, 0.0, 0.0, until).0 < l {
            return true;
        }
    }
    if ci.way.to == cj.way.to && !apart(b.path - a.path) {
        let from = a.out_from.max(b.out_from).max(0.0);
        if from <= dt && min_separation(&a.motion, &b.motion, b.path - a.path, from, dt).0 < l {
            return true;
        }
    }
    false
}

/// What the pair checks need of one car in one slot, computed once per car and slot instead of
/// once per pair.
#[derive(Clone, Copy, Debug)]
struct Extent {
    motion: SlotMotion,
    /// Zones occupied at the slot's end.
    occupied: ZoneSet,
    /// Per zone its path passes (in driving order, the first `n_windows`): the zone and when
    /// during the slot the body was in it.
    windows: [(u8, (f64, f64)); MAX_VISITS],
    n_windows: u8,
    /// Until when the front is before the line (−1: past it at the start).
    in_until: f64,
    /// From when the front is past its path through `S` (∞: not within the slot).
    out_from: f64,
    /// Length of the path through `S`, metres.
    path: f64,
    /// The front's positions over the slot, `[x0, end]` (the motion is monotone).
    range: (f64, f64),
}

impl Extent {
    /// True if the body was in the junction during the slot or is at its end.
    fn in_s(&self) -> bool {
        !self.occupied.is_empty() || self.n_windows > 0
    }

    /// The zones the body was in during the slot, with when.
    fn windows(&self) -> &[(u8, (f64, f64))] {
        &self.windows[..usize::from(self.n_windows)]
    }

    fn new(v: &Vehicle, m: &SlotMotion, junction: &Junction, p: &Params) -> Extent {
        let l = f64::from(p.vehicle.car_length_m);
        let path = f64::from(v.way.path_m);
        let mut windows = [(0, (0.0, 0.0)); MAX_VISITS];
        let mut n_windows = 0;
        let visits = junction
            .movement(v.way.movement)
            .map_or(&[][..], |mv| mv.visits());
        for z in visits {
            let (entry, exit) = (f64::from(z.entry_m), f64::from(z.exit_m));
            if let Some(t) = m.time_in(entry, exit + l) {
                windows[usize::from(n_windows)] = (z.zone.index(), t);
                n_windows += 1;
            }
        }
        Extent {
            motion: *m,
            occupied: v.occupied(junction, p),
            windows,
            n_windows,
            in_until: if m.x0 > 0.0 {
                -1.0
            } else {
                m.time_to_reach(f64::MIN_POSITIVE).unwrap_or(m.dt)
            },
            out_from: m.time_to_reach(path + 1e-9).unwrap_or(f64::INFINITY),
            path,
            range: (m.x0, m.end()),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::car::way::Way;
    use ftic_core::junction::geometry::Turn;
    use ftic_core::{Arm, Light, Route};
    use rand::{Rng, SeedableRng};

    /// Every pair checked, with per-pair state in n × n tables (the monitor before the groups).
    #[derive(Default)]
    struct AllPairs {
        open_overlaps: Vec<bool>,
        open_rear: Vec<bool>,
        inconsistency: Vec<u32>,
    }

    impl AllPairs {
        fn on_slot(&mut self, slot: u32, w: &SlotView<'_>, p: &Params, report: &mut PairFindings) {
            let n = w.cars.len();
            if self.open_overlaps.is_empty() {
                *self = AllPairs {
                    open_overlaps: vec![false; n * n],
                    open_rear: vec![false; n * n],
                    inconsistency: vec![0; n * n],
                };
            }
            let e: Vec<Extent> = (0..n)
                .map(|i| Extent::new(&w.cars[i], &w.motion[i], w.junction, p))
                .collect();
            for i in 0..n {
                for j in (i + 1)..n {
                    if !(w.on_road.contains(&i) && w.on_road.contains(&j)) {
                        continue;
                    }
                    let (ci, cj, k) = (&w.cars[i], &w.cars[j], i * n + j);
                    let both_in_s = e[i].in_s() && e[j].in_s();
                    let one_lane = one_path(ci, &e[i], cj, &e[j]);
                    if both_in_s && !one_lane {
                        let (shared, open) = conflict((ci, &e[i]), (cj, &e[j]), w.plane, p);
                        if let Some(bits) = shared.filter(|_| !self.open_overlaps[k]) {
                            report.collisions.push(Collision {
                                slot,
                                uids: (ci.uid, cj.uid),
                                subsections: bits,
                            });
                        }
                        self.open_overlaps[k] = open;
                    } else {
                        self.open_overlaps[k] = false;
                    }
                    let plane = (both_in_s && one_lane).then(|| {
                        footprint::contact(
                            w.plane,
                            (&ci.way, &e[i].motion),
                            (&cj.way, &e[j].motion),
                            p,
                        )
                    });
                    let end = lane_contact_at_end(ci, cj, p) || plane.is_some_and(|c| c.at_end);
                    let during = lane_contact_during((ci, &e[i]), (cj, &e[j]), 0.1, p)
                        || plane.is_some_and(|c| c.during);
                    if (end || during) && !self.open_rear[k] {
                        report.rear_end += 1;
                    }
                    self.open_rear[k] = end;
                    let neg = |ph: Phase| matches!(ph, Phase::Enter | Phase::Ack);
                    let (pi, pj) = (w.phases[i], w.phases[j]);
                    let incons =
                        (pi == Phase::SdOnly && neg(pj)) || (pj == Phase::SdOnly && neg(pi));
                    let run = &mut self.inconsistency[k];
                    *run = if incons { *run + 1 } else { 0 };
                    report.max_inconsistency_slots = report.max_inconsistency_slots.max(*run);
                }
            }
        }
    }

    /// Random crowded slots around the intersection (cars in `S`, queues, overtaking at any
    /// speed, random phases and cars leaving the road): the groups find exactly what checking
    /// every pair finds, in the same order.
    #[test]
    fn the_groups_find_what_every_pair_finds() {
        let p = Params::default();
        let junction = Junction::four_arm_cross(p.vehicle.lane_width_m).unwrap();
        let phases = [Phase::SdOnly, Phase::Enter, Phase::Ack, Phase::Approach];
        let mut seen = (0, 0, 0);
        for seed in 0..200u64 {
            let mut rng = rand::rngs::StdRng::seed_from_u64(seed);
            let n = rng.random_range(2..14);
            let mut cars: Vec<Vehicle> = (0..n)
                .map(|k| Vehicle {
                    uid: k as u32 + 1,
                    way: Way::on_cross(
                        Route::with_turn(
                            Arm::ALL[rng.random_range(0..4)],
                            [Turn::Left, Turn::Straight, Turn::Right][rng.random_range(0..3)],
                        ),
                        p.vehicle.lane_width_m,
                    ),
                    x: rng.random_range(-30.0..30.0),
                    v: rng.random_range(0.0..40.0),
                    a: 0.0,
                    light: Light::Off,
                })
                .collect();
            let (mut fast, mut plain) = (PairChecks::default(), AllPairs::default());
            let mut rp = PairFindings::default();
            let mut active = vec![true; n];
            for slot in 1..40 {
                let motion: Vec<SlotMotion> = cars
                    .iter_mut()
                    .map(|c| c.advance(rng.random_range(-6.0..2.0), &p, 0.1))
                    .collect();
                let ph: Vec<Phase> = (0..n).map(|_| phases[rng.random_range(0..4)]).collect();
                if rng.random_bool(0.05) {
                    let k = rng.random_range(0..n);
                    active[k] = false;
                }
                let on_road: Vec<usize> = (0..n).filter(|&k| active[k]).collect();
                let w = SlotView {
                    cars: &cars,
                    motion: &motion,
                    on_road: &on_road,
                    phases: &ph,
                    junction: &junction,
                    plane: &Plane::Cross,
                };
                fast.on_slot(slot, &w, &p);
                plain.on_slot(slot, &w, &p, &mut rp);
            }
            let rf = fast.findings();
            assert_eq!(rf, &rp, "seed {seed}");
            seen.0 += rf.collisions.len();
            seen.1 += rf.rear_end;
            seen.2 = seen.2.max(rf.max_inconsistency_slots);
        }
        // the random slots do hold every kind of finding
        assert!(seen.0 > 100 && seen.1 > 100 && seen.2 >= 2, "{seen:?}");
    }
}
