//! Intersection geometry (paper Sec. III-A, `docs/DESIGN.md` §3.6).
//!
//! Four arms, right-hand traffic, one incoming lane `H_kR` and one outgoing lane `H_kL` per arm,
//! and an intersection `S` divided into four subsections `S1..S4`. Arms are numbered
//! counter-clockwise (`A1` = south, `A2` = east, `A3` = north, `A4` = west, seen from above with
//! north up); subsection `S(k)` is the quadrant a car entering from arm `k` drives into first
//! (`S1` = south-east, `S2` = north-east, `S3` = north-west, `S4` = south-west).
//!
//! A route `(CLANE, NLANE)` from arm `k` turns right to arm `k+1` through `S(k)`, goes straight
//! to arm `k+2` through `S(k), S(k+1)`, and turns left to arm `k+3` through
//! `S(k), S(k+1), S(k+2)` (indices mod 4). U-turns are not routes. Two routes may collide iff
//! they share a subsection: that shared set is the paper's collision area `COL` (Sec. III-C).

use core::fmt;
use serde::{Deserialize, Serialize};

/// One of the four arms of the intersection; `CLANE = H_kR` and `NLANE = H_kL` name lanes of
/// an arm (paper Sec. III-A). Numbered counter-clockwise starting from the south arm.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum Arm {
    /// Arm 1 (south).
    A1,
    /// Arm 2 (east).
    A2,
    /// Arm 3 (north).
    A3,
    /// Arm 4 (west).
    A4,
}

impl Arm {
    /// Its incoming lane on the paper's cross ([`crate::junction::cross::in_lane`]: arm `k`'s is
    /// lane `k - 1`).
    pub const fn in_lane(self) -> crate::junction::model::InLane {
        crate::junction::cross::in_lane(self)
    }

    /// All arms in counter-clockwise order.
    pub const ALL: [Arm; 4] = [Arm::A1, Arm::A2, Arm::A3, Arm::A4];

    /// Zero-based index (0..4).
    pub const fn index(self) -> u8 {
        self as u8
    }

    /// The arm with zero-based index `i`, if `i < 4`.
    pub const fn from_index(i: u8) -> Option<Arm> {
        match i {
            0 => Some(Arm::A1),
            1 => Some(Arm::A2),
            2 => Some(Arm::A3),
            3 => Some(Arm::A4),
            _ => None,
        }
    }

    /// The arm `steps` positions counter-clockwise from this one.
    pub const fn rotate(self, steps: u8) -> Arm {
        match Arm::from_index((self.index() + steps) % 4) {
            Some(a) => a,
            None => Arm::A1, // unreachable: the index is reduced mod 4
        }
    }
}

impl fmt::Display for Arm {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "H{}", self.index() + 1)
    }
}

/// One of the four subsections `S1..S4` of the intersection (paper Sec. III-A).
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum Subsection {
    /// `S1`, the south-east quadrant.
    S1,
    /// `S2`, the north-east quadrant.
    S2,
    /// `S3`, the north-west quadrant.
    S3,
    /// `S4`, the south-west quadrant.
    S4,
}

impl Subsection {
    /// The subsection a car entering from `arm` occupies first.
    pub const fn entry_of(arm: Arm) -> Subsection {
        match arm {
            Arm::A1 => Subsection::S1,
            Arm::A2 => Subsection::S2,
            Arm::A3 => Subsection::S3,
            Arm::A4 => Subsection::S4,
        }
    }

    /// Zero-based index (0..4).
    pub const fn index(self) -> u8 {
        self as u8
    }
}

/// A set of subsections as a 4-bit mask (bit `i` = `S(i+1)`); used for routes and `COL`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct SubsectionSet(u8);

impl SubsectionSet {
    /// The empty set (`COL = ∅`).
    pub const EMPTY: SubsectionSet = SubsectionSet(0);

    /// The set holding exactly `s`.
    pub const fn single(s: Subsection) -> Self {
        SubsectionSet(1 << s.index())
    }

    /// The union of two sets.
    pub const fn union(self, other: Self) -> Self {
        SubsectionSet(self.0 | other.0)
    }

    /// The intersection of two sets.
    pub const fn intersection(self, other: Self) -> Self {
        SubsectionSet(self.0 & other.0)
    }

    /// True if `s` is in the set.
    pub const fn contains(self, s: Subsection) -> bool {
        self.0 & (1 << s.index()) != 0
    }

    /// True if the set is empty.
    pub const fn is_empty(self) -> bool {
        self.0 == 0
    }

    /// The raw 4-bit mask.
    pub const fn bits(self) -> u8 {
        self.0
    }

    /// Number of subsections in the set.
    pub const fn len(self) -> u32 {
        self.0.count_ones()
    }
}

/// The turn a route makes, derived from `(CLANE, NLANE)`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum Turn {
    /// To the next arm counter-clockwise; one subsection.
    Right,
    /// To the opposite arm; two subsections.
    Straight,
    /// To the previous arm; three subsections.
    Left,
}

impl Turn {
    /// Number of subsections a route with this turn crosses (`docs/DESIGN.md` §3.6).
    pub const fn subsections(self) -> u8 {
        match self {
            Turn::Right => 1,
            Turn::Straight => 2,
            Turn::Left => 3,
        }
    }
}

/// Why a `(CLANE, NLANE)` pair is not a route.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum RouteError {
    /// `NLANE = H_kL` for `CLANE = H_kR`: U-turns are excluded by the paper (`NLANE ∈ {..} \ H_jL`).
    UTurn,
    /// A lane index outside `1..=4`.
    UnknownLane(u8),
    /// Not of the form `H1R->H3L` ([`Route`]'s `Display`).
    Malformed,
}

impl fmt::Display for RouteError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            RouteError::UTurn => write!(
                f,
                "U-turns are not routes (NLANE must differ from CLANE's arm)"
            ),
            RouteError::UnknownLane(i) => write!(f, "unknown lane index {i} (lanes are 1..=4)"),
            RouteError::Malformed => write!(f, "a route is written `H1R->H3L`"),
        }
    }
}

impl core::error::Error for RouteError {}

/// A route through the intersection: current lane `CLANE = H_kR` and next lane `NLANE = H_lL`
/// with `l ≠ k` (paper Sec. III-A).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct Route {
    clane: Arm,
    nlane: Arm,
}

/// Number of distinct routes (4 arms × 3 turns).
pub const ROUTES: usize = 12;

impl Route {
    /// A route from the incoming lane of `clane` to the outgoing lane of `nlane`.
    pub const fn new(clane: Arm, nlane: Arm) -> Result<Route, RouteError> {
        if clane.index() == nlane.index() {
            Err(RouteError::UTurn)
        } else {
            Ok(Route { clane, nlane })
        }
    }

    /// A route from one-based lane numbers as the paper writes them (`H_1R .. H_4R`).
    pub const fn from_lane_numbers(clane: u8, nlane: u8) -> Result<Route, RouteError> {
        let c = match clane.checked_sub(1) {
            Some(i) => match Arm::from_index(i) {
                Some(a) => a,
                None => return Err(RouteError::UnknownLane(clane)),
            },
            None => return Err(RouteError::UnknownLane(clane)),
        };
        let n = match nlane.checked_sub(1) {
            Some(i) => match Arm::from_index(i) {
                Some(a) => a,
                None => return Err(RouteError::UnknownLane(nlane)),
            },
            None => return Err(RouteError::UnknownLane(nlane)),
        };
        Route::new(c, n)
    }

    /// The route leaving `clane` with the given turn.
    pub const fn with_turn(clane: Arm, turn: Turn) -> Route {
        let steps = match turn {
            Turn::Right => 1,
            Turn::Straight => 2,
            Turn::Left => 3,
        };
        Route {
            clane,
            nlane: clane.rotate(steps),
        }
    }

    /// `CLANE`: the arm whose incoming lane the car is on.
    pub const fn clane(self) -> Arm {
        self.clane
    }

    /// `NLANE`: the arm whose outgoing lane the car takes.
    pub const fn nlane(self) -> Arm {
        self.nlane
    }

    /// The turn this route makes.
    pub const fn turn(self) -> Turn {
        match (self.nlane.index() + 4 - self.clane.index()) % 4 {
            1 => Turn::Right,
            2 => Turn::Straight,
            _ => Turn::Left,
        }
    }

    /// Number of subsections crossed (1, 2 or 3).
    pub const fn subsection_count(self) -> u8 {
        self.turn().subsections()
    }

    /// The `i`-th subsection crossed (0-based), in driving order.
    pub const fn subsection(self, i: u8) -> Option<Subsection> {
        if i >= self.subsection_count() {
            return None;
        }
        Some(Subsection::entry_of(self.clane.rotate(i)))
    }

    /// All subsections the route crosses.
    pub const fn subsections(self) -> SubsectionSet {
        let mut set = SubsectionSet::EMPTY;
        let mut i = 0;
        while i < self.subsection_count() {
            set = set.union(SubsectionSet::single(Subsection::entry_of(
                self.clane.rotate(i),
            )));
            i += 1;
        }
        set
    }

    /// Dense index `0..ROUTES` (`clane * 3 + turn`), used by [`CONFLICTS`].
    pub const fn index(self) -> usize {
        let t = match self.turn() {
            Turn::Right => 0,
            Turn::Straight => 1,
            Turn::Left => 2,
        };
        self.clane.index() as usize * 3 + t
    }

    /// The route with dense index `i`.
    pub const fn from_index(i: usize) -> Option<Route> {
        if i >= ROUTES {
            return None;
        }
        let arm = match Arm::from_index((i / 3) as u8) {
            Some(a) => a,
            None => return None,
        };
        let turn = match i % 3 {
            0 => Turn::Right,
            1 => Turn::Straight,
            _ => Turn::Left,
        };
        Some(Route::with_turn(arm, turn))
    }

    /// The collision area `COL` of two routes: the subsections both cross (Sec. III-C).
    pub const fn col(self, other: Route) -> SubsectionSet {
        self.subsections().intersection(other.subsections())
    }

    /// True if the two routes can collide (`COL ≠ ∅`), looked up in [`CONFLICTS`].
    pub fn conflicts(self, other: Route) -> bool {
        CONFLICTS
            .get(self.index())
            .and_then(|row| row.get(other.index()))
            .copied()
            .unwrap_or(true)
    }

    /// Path length through the intersection in metres: `len()` subsections of one lane width
    /// each (an approximation of the turning arcs; see `docs/PROTOCOL.md`).
    pub fn path_length(self, lane_width_m: f32) -> f32 {
        f32::from(self.subsection_count()) * lane_width_m
    }

    /// Distance from the stop line to the entry of the `i`-th subsection along the route.
    pub fn subsection_entry(self, i: u8, lane_width_m: f32) -> f32 {
        f32::from(i) * lane_width_m
    }

    /// Distance from the stop line to the entry point `x_COL` of the first subsection shared
    /// with `col` (eq. (6)); `None` if the route does not cross `col`.
    pub fn col_entry(self, col: SubsectionSet, lane_width_m: f32) -> Option<f32> {
        let mut i = 0;
        while i < self.subsection_count() {
            if let Some(s) = self.subsection(i) {
                if col.contains(s) {
                    return Some(self.subsection_entry(i, lane_width_m));
                }
            }
            i += 1;
        }
        None
    }

    /// Distance from the stop line to the end of the last subsection of `col` along the route:
    /// once the car's rear is past it, the car has cleared `col`. `None` if the route does not
    /// cross `col`.
    pub fn col_exit(self, col: SubsectionSet, lane_width_m: f32) -> Option<f32> {
        let mut exit = None;
        let mut i = 0;
        while i < self.subsection_count() {
            if let Some(s) = self.subsection(i) {
                if col.contains(s) {
                    exit = Some(self.subsection_entry(i + 1, lane_width_m));
                }
            }
            i += 1;
        }
        exit
    }

    /// The subsections occupied by a car of length `car_length_m` whose front is `front_m`
    /// metres past the stop line along this route (negative: before the line).
    pub fn occupied(self, front_m: f32, car_length_m: f32, lane_width_m: f32) -> SubsectionSet {
        let rear = front_m - car_length_m;
        let mut set = SubsectionSet::EMPTY;
        let mut i = 0;
        while i < self.subsection_count() {
            let start = self.subsection_entry(i, lane_width_m);
            let end = start + lane_width_m;
            if front_m > start && rear < end {
                if let Some(s) = self.subsection(i) {
                    set = set.union(SubsectionSet::single(s));
                }
            }
            i += 1;
        }
        set
    }
}

impl fmt::Display for Route {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}R->{}L", self.clane, self.nlane)
    }
}

impl core::str::FromStr for Route {
    type Err = RouteError;
    /// The form `Display` writes: `H1R->H3L` (`CLANE = H1R`, `NLANE = H3L`).
    fn from_str(s: &str) -> Result<Route, RouteError> {
        let (c, n) = s.split_once("R->").ok_or(RouteError::Malformed)?;
        let index = |x: Option<&str>| {
            x.and_then(|x| x.parse::<u8>().ok())
                .ok_or(RouteError::Malformed)
        };
        let clane = index(c.strip_prefix('H'))?;
        let nlane = index(n.strip_prefix('H').and_then(|n| n.strip_suffix('L')))?;
        Route::from_lane_numbers(clane, nlane)
    }
}

// Evaluated at compile time only: an out-of-range index would be a build error, not a panic.
#[allow(clippy::indexing_slicing)]
const fn conflict_table() -> [[bool; ROUTES]; ROUTES] {
    let mut t = [[false; ROUTES]; ROUTES];
    let mut i = 0;
    while i < ROUTES {
        let mut j = 0;
        while j < ROUTES {
            if let (Some(a), Some(b)) = (Route::from_index(i), Route::from_index(j)) {
                t[i][j] = !a.col(b).is_empty();
            }
            j += 1;
        }
        i += 1;
    }
    t
}

/// The `const` conflict table: `CONFLICTS[a.index()][b.index()]` is true iff routes `a` and
/// `b` share a subsection (`COL ≠ ∅`). Computed at compile time from the subsection lists.
pub const CONFLICTS: [[bool; ROUTES]; ROUTES] = conflict_table();

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_route_reads_what_it_writes() {
        for r in (0..ROUTES).filter_map(Route::from_index) {
            assert_eq!(r.to_string().parse::<Route>(), Ok(r));
        }
        for bad in ["", "H1R->H1L", "H5R->H1L", "H1->H2L", "H1R->H2", "1R->H2L"] {
            assert!(bad.parse::<Route>().is_err(), "{bad}");
        }
    }

    fn all_routes() -> std::vec::Vec<Route> {
        (0..ROUTES).map(|i| Route::from_index(i).unwrap()).collect()
    }

    #[test]
    fn twelve_distinct_routes_with_round_trip_index() {
        let rs = all_routes();
        for (i, r) in rs.iter().enumerate() {
            assert_eq!(r.index(), i);
            assert_ne!(r.clane(), r.nlane());
        }
        for a in &rs {
            assert_eq!(rs.iter().filter(|b| *b == a).count(), 1);
        }
    }

    #[test]
    fn invalid_routes_are_errors() {
        for a in Arm::ALL {
            assert_eq!(Route::new(a, a), Err(RouteError::UTurn));
        }
        assert_eq!(
            Route::from_lane_numbers(0, 2),
            Err(RouteError::UnknownLane(0))
        );
        assert_eq!(
            Route::from_lane_numbers(1, 5),
            Err(RouteError::UnknownLane(5))
        );
        assert_eq!(Route::from_lane_numbers(3, 3), Err(RouteError::UTurn));
        assert!(Route::from_lane_numbers(1, 3).is_ok());
    }

    #[test]
    fn turns_cross_one_two_three_subsections_in_order() {
        let south = Arm::A1;
        let r = Route::with_turn(south, Turn::Right);
        assert_eq!((r.nlane(), r.subsection_count()), (Arm::A2, 1));
        let s = Route::with_turn(south, Turn::Straight);
        assert_eq!((s.nlane(), s.subsection_count()), (Arm::A3, 2));
        assert_eq!(s.subsection(0), Some(Subsection::S1));
        assert_eq!(s.subsection(1), Some(Subsection::S2));
        assert_eq!(s.subsection(2), None);
        let l = Route::with_turn(south, Turn::Left);
        assert_eq!((l.nlane(), l.subsection_count()), (Arm::A4, 3));
        assert_eq!(l.subsections().bits(), 0b0111);
    }

    /// Every route pair: the const table agrees with an independent explicit computation from the
    /// ordered subsection lists, is symmetric, and every route conflicts with itself.
    #[test]
    fn conflict_table_for_every_route_pair() {
        let rs = all_routes();
        let list = |r: &Route| -> std::vec::Vec<Subsection> {
            (0..r.subsection_count())
                .map(|i| r.subsection(i).unwrap())
                .collect()
        };
        let mut conflicting = 0;
        for a in &rs {
            for b in &rs {
                let la = list(a);
                let lb = list(b);
                let shared = la.iter().any(|s| lb.contains(s));
                assert_eq!(a.conflicts(*b), shared, "{a} vs {b}");
                assert_eq!(a.conflicts(*b), b.conflicts(*a));
                if shared {
                    conflicting += 1;
                }
            }
            assert!(a.conflicts(*a));
        }
        // Hand facts: right turns never conflict with each other; opposite straights do not conflict;
        // a straight conflicts with the crossing straight from the right.
        for x in Arm::ALL {
            for y in Arm::ALL {
                if x != y {
                    assert!(!Route::with_turn(x, Turn::Right)
                        .conflicts(Route::with_turn(y, Turn::Right)));
                }
            }
        }
        assert!(!Route::with_turn(Arm::A1, Turn::Straight)
            .conflicts(Route::with_turn(Arm::A3, Turn::Straight)));
        assert!(Route::with_turn(Arm::A1, Turn::Straight)
            .conflicts(Route::with_turn(Arm::A2, Turn::Straight)));
        // A right turn into arm k+1 merges with the straight from arm k-1 into the same arm.
        assert!(Route::with_turn(Arm::A1, Turn::Right)
            .conflicts(Route::with_turn(Arm::A4, Turn::Straight)));
        // 144 ordered pairs; count pinned so that a change in the geometry is noticed.
        assert_eq!(conflicting, 104);
    }

    #[test]
    fn occupancy_follows_the_front_and_rear_of_the_car() {
        let s = Route::with_turn(Arm::A1, Turn::Straight);
        let w = 3.5;
        let l = 4.5;
        assert!(s.occupied(-0.1, l, w).is_empty());
        assert_eq!(s.occupied(0.1, l, w), SubsectionSet::single(Subsection::S1));
        assert_eq!(s.occupied(4.0, l, w).bits(), 0b0011);
        assert_eq!(
            s.occupied(7.0 + 4.4, l, w),
            SubsectionSet::single(Subsection::S2)
        );
        assert!(s.occupied(7.0 + 4.5, l, w).is_empty());
        assert_eq!(
            s.col_entry(Route::with_turn(Arm::A2, Turn::Straight).col(s), w),
            Some(3.5)
        );
    }
}
