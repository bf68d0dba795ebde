//! The continuous motion of one car within one slot, for the monitor: constant acceleration `a`
//! from `(x0, v0)` for `dt` seconds, held at rest once the speed reaches 0 (the same law as
//! [`ftic_core::junction::kinematics::advance`], which moves the simulated cars). Positions are along the
//! car's route; the motion never goes backwards, so "when does the front pass `c`" has one answer.

/// One car's motion over one slot.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SlotMotion {
    /// Front position at the start of the slot, metres along the route.
    pub x0: f64,
    /// Speed at the start of the slot, m/s (≥ 0).
    pub v0: f64,
    /// The acceleration applied during the slot, m/s².
    pub a: f64,
    /// Slot length, seconds.
    pub dt: f64,
}

impl SlotMotion {
    /// A car at rest at `x` for the whole slot.
    pub fn still(x: f64, dt: f64) -> SlotMotion {
        SlotMotion {
            x0: x,
            v0: 0.0,
            a: 0.0,
            dt,
        }
    }

    /// When the car comes to rest within the slot (`dt` if it does not).
    pub fn stop_time(&self) -> f64 {
        if self.a < 0.0 && self.v0 + self.a * self.dt < 0.0 {
            (self.v0 / -self.a).clamp(0.0, self.dt)
        } else if self.v0 <= 0.0 && self.a <= 0.0 {
            0.0
        } else {
            self.dt
        }
    }

    /// Front position at `t ∈ [0, dt]`.
    pub fn position_at(&self, t: f64) -> f64 {
        let t = t.clamp(0.0, self.stop_time());
        self.x0 + self.v0 * t + 0.5 * self.a * t * t
    }

    /// Front position at the end of the slot.
    pub fn end(&self) -> f64 {
        self.position_at(self.dt)
    }

    /// The first time in `[0, dt]` at which the front is at or past `c`, if it gets there.
    pub fn time_to_reach(&self, c: f64) -> Option<f64> {
        if self.x0 >= c {
            return Some(0.0);
        }
        let ts = self.stop_time();
        if self.position_at(ts) < c {
            return None;
        }
        // x0 + v0 t + a t²/2 = c on [0, ts]; monotone there, so bisect (exact to ~1e-12 s)
        let (mut lo, mut hi) = (0.0, ts);
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            if self.position_at(mid) >= c {
                hi = mid;
            } else {
                lo = mid;
            }
        }
        Some(hi)
    }

    /// The open time interval within `[0, dt]` during which the front is strictly inside
    /// `(lo, hi)`, or `None`. A car body `[x − L, x]` overlaps the segment `[s, e]` of its route
    /// exactly while its front is in `(s, e + L)`.
    pub fn time_in(&self, lo: f64, hi: f64) -> Option<(f64, f64)> {
        let enter = if self.x0 > lo {
            0.0
        } else {
            // strictly past `lo`: the first time at or past it, unless the car stops exactly there
            let t = self.time_to_reach(lo)?;
            if self.end() <= lo {
                return None;
            }
            t
        };
        if self.x0 >= hi {
            return None;
        }
        let leave = self.time_to_reach(hi).unwrap_or(self.dt);
        (leave > enter || (leave == enter && self.end() < hi)).then_some((enter, leave))
    }
}

/// True if two open intervals share a point (touching ends do not).
pub fn intervals_overlap(a: (f64, f64), b: (f64, f64)) -> bool {
    a.0 < b.1 && b.0 < a.1 || (a.0 == a.1 && b.0 <= a.0 && a.0 <= b.1)
}

/// The smallest `|d(t)|` over `[from, to]` for the difference `d(t) = p(t) − q(t)` of two slot
/// motions shifted by `offset` (`p.position_at(t) + offset − q.position_at(t)`), and the time
/// where it occurs. `d` is piecewise quadratic with pieces split at the two stop times, so its
/// smallest magnitude is at a piece end, a stationary point or a root.
pub fn min_separation(
    p: &SlotMotion,
    q: &SlotMotion,
    offset: f64,
    from: f64,
    to: f64,
) -> (f64, f64) {
    let d = |t: f64| p.position_at(t) + offset - q.position_at(t);
    let inside = |t: f64| t.clamp(from, to);
    let mut cuts = [from, inside(p.stop_time()), inside(q.stop_time()), to];
    cuts.sort_by(f64::total_cmp);
    let mut best = (d(from).abs(), from);
    let mut consider = |t: f64| {
        let v = d(t).abs();
        if v < best.0 {
            best = (v, t);
        }
    };
    for w in cuts.windows(2) {
        let (t0, t1) = (w[0], w[1]);
        consider(t1);
        if t1 <= t0 {
            continue;
        }
        // on (t0, t1) both laws are fixed: d(t) = c0 + c1 t + c2 t²
        let mid = 0.5 * (t0 + t1);
        let acc = |m: &SlotMotion| if mid < m.stop_time() { m.a } else { 0.0 };
        let spd = |m: &SlotMotion| if mid < m.stop_time() { m.v0 } else { 0.0 };
        let c2 = 0.5 * (acc(p) - acc(q));
        // d'(t) = (v_p(t) - v_q(t)); its root is the stationary point
        let c1 = spd(p) - spd(q);
        if c2 != 0.0 {
            let ts = -c1 / (2.0 * c2);
            if ts > t0 && ts < t1 {
                consider(ts);
            }
        }
        // a sign change of d on the piece is a root: |d| = 0 there
        if d(t0).signum() != d(t1).signum() {
            return (0.0, mid);
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;

    fn m(x0: f64, v0: f64, a: f64) -> SlotMotion {
        SlotMotion { x0, v0, a, dt: 0.1 }
    }

    #[test]
    fn matches_the_simulated_law_and_stops() {
        let s = m(-10.0, 12.0, 2.0);
        let (x, _) = ftic_core::junction::kinematics::advance(-10.0, 12.0, 2.0, 0.1);
        assert!((s.end() - f64::from(x)).abs() < 1e-5);
        let b = m(0.0, 0.3, -6.0);
        assert!((b.stop_time() - 0.05).abs() < 1e-12);
        assert!((b.end() - 0.0075).abs() < 1e-12);
        assert_eq!(b.position_at(0.08), b.end());
        assert_eq!(SlotMotion::still(3.0, 0.1).end(), 3.0);
    }

    #[test]
    fn time_in_a_segment_is_the_front_passing_through() {
        // 300 m/s through (0, 8): enters at once past 0, leaves at 8/300 s... from x0 = -1
        let fast = m(-1.0, 300.0, 0.0);
        let (a, b) = fast.time_in(0.0, 8.0).unwrap();
        assert!((a - 1.0 / 300.0).abs() < 1e-9 && (b - 9.0 / 300.0).abs() < 1e-9);
        assert_eq!(m(-20.0, 1.0, 0.0).time_in(0.0, 8.0), None);
        assert_eq!(m(9.0, 1.0, 0.0).time_in(0.0, 8.0), None);
        // stopping exactly at the line does not enter
        assert_eq!(m(-0.0075, 0.3, -6.0).time_in(0.0, 8.0), None);
        // already inside and staying
        assert_eq!(m(2.0, 0.0, 0.0).time_in(0.0, 8.0), Some((0.0, 0.1)));
    }

    #[test]
    fn separation_finds_roots_and_interior_minima() {
        // two cars passing through each other mid-slot
        let a = m(0.0, 100.0, 0.0);
        let b = m(5.0, 0.0, 0.0);
        assert_eq!(min_separation(&a, &b, 0.0, 0.0, 0.1).0, 0.0);
        // a follower closing in then falling back: interior minimum
        let lead = m(10.0, 10.0, 6.0);
        let foll = m(5.0, 10.4, -2.0);
        let (d, t) = min_separation(&lead, &foll, 0.0, 0.0, 0.1);
        assert!(t > 0.0 && t < 0.1, "{t}");
        assert!(d < 5.0 && d > 4.9, "{d}");
    }
}
