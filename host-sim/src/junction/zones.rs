//! Conflict zones derived from the movements' paths (`docs/JUNCTIONS.md`).
//!
//! Two cars can touch only where their paths come within a car's width of each other. For every
//! pair of movements the derivation finds, on each path, the stretch of arc length whose points lie
//! within the reach `width + margin` of the other path (sampled every `step`, the threshold widened
//! by half a step so that nothing between samples is missed, and the stretch by a step at either
//! end); the pair then shares a zone that spans those stretches. Pairs from one incoming lane meet
//! at the stop line and pairs onto one outgoing lane at its start, so they share a zone too.
//!
//! A zone per conflicting pair can exceed the core's capacity ([`MAX_ZONES`], [`MAX_VISITS`]
//! along one path); then the two nearest zones are merged — the union of their movements, each
//! stretch the hull of both — until it fits. Merging only adds conflicts and lengthens stretches:
//! every pair whose footprints can overlap still shares a zone covering where they can.

use crate::junction::polyline::{Point, Polyline};
use ftic_core::junction::model::{MAX_VISITS, MAX_ZONES};

/// How zones are derived from paths.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ZoneOptions {
    /// Vehicle width, metres: two centrelines closer than this can carry touching cars.
    pub width_m: f64,
    /// Added to the width: the corners of a car on a curve swing out of its lane, and sensing
    /// and steering are not exact.
    pub margin_m: f64,
    /// Sampling step along the paths, metres.
    pub step_m: f64,
}

impl Default for ZoneOptions {
    /// A 1.8 m wide car, a 0.5 m margin (the corner of a 4.5 m car on a 5 m radius swings out
    /// 0.5 m), 0.2 m steps.
    fn default() -> Self {
        ZoneOptions {
            width_m: 1.8,
            margin_m: 0.5,
            step_m: 0.2,
        }
    }
}

/// The zones along one movement: `(zone, entry, exit)`, metres past the stop line, in driving
/// order.
pub type Visits = Vec<(u8, f64, f64)>;

/// One zone: the movements passing it, each with its stretch `(movement, entry, exit)`.
#[derive(Clone, Debug, PartialEq)]
struct Zone {
    members: Vec<(usize, f64, f64)>,
    center: Point,
    weight: f64,
}

/// The stretch of `a` within `reach` of `b`, widened by a step at either end.
fn stretch(a: &Polyline, b: &Polyline, reach: f64, step: f64) -> Option<(f64, f64)> {
    let close: Vec<f64> = a
        .samples(step)
        .into_iter()
        .filter(|&(_, p)| b.distance_to(p) <= reach)
        .map(|(s, _)| s)
        .collect();
    let (lo, hi) = (close.first()?, close.last()?);
    Some(((lo - step).max(0.0), (hi + step).min(a.length())))
}

/// The zone of the pair `(i, j)` if their paths come within `extra` plus the reach of each
/// other.
fn pair_zone(paths: &[Polyline], i: usize, j: usize, o: &ZoneOptions, extra: f64) -> Option<Zone> {
    let (a, b) = (&paths[i], &paths[j]);
    let reach = extra + o.width_m + o.margin_m + o.step_m / 2.0;
    let (sa, sb) = (
        stretch(a, b, reach, o.step_m),
        stretch(b, a, reach, o.step_m),
    );
    let (sa, sb) = match (sa, sb) {
        (None, None) => return None,
        (Some(x), Some(y)) => (x, y),
        // sampled on one side only: look again a step wider, else take the whole path
        (x, y) => {
            let wider = reach + o.step_m;
            let x = x.or_else(|| stretch(a, b, wider, o.step_m));
            let y = y.or_else(|| stretch(b, a, wider, o.step_m));
            (
                x.unwrap_or((0.0, a.length())),
                y.unwrap_or((0.0, b.length())),
            )
        }
    };
    let mid = |p: &Polyline, (lo, hi): (f64, f64)| p.point_at((lo + hi) / 2.0);
    let (ca, cb) = (mid(a, sa), mid(b, sb));
    Some(Zone {
        members: vec![(i, sa.0, sa.1), (j, sb.0, sb.1)],
        center: [(ca[0] + cb[0]) / 2.0, (ca[1] + cb[1]) / 2.0],
        weight: 1.0,
    })
}

fn merge(zones: &mut Vec<Zone>, i: usize, j: usize) {
    let (lo, hi) = (i.min(j), i.max(j));
    let b = zones.swap_remove(hi);
    let a = &mut zones[lo];
    for (m, e, x) in b.members {
        match a.members.iter_mut().find(|(n, _, _)| *n == m) {
            Some(k) => *k = (m, k.1.min(e), k.2.max(x)),
            None => a.members.push((m, e, x)),
        }
    }
    let w = a.weight + b.weight;
    for k in 0..2 {
        a.center[k] = (a.center[k] * a.weight + b.center[k] * b.weight) / w;
    }
    a.weight = w;
}

/// The nearest two zones among `candidates` (indices into `zones`).
fn nearest(zones: &[Zone], candidates: &[usize]) -> Option<(usize, usize)> {
    let d = |i: usize, j: usize| {
        let (a, b) = (zones[i].center, zones[j].center);
        (a[0] - b[0]).hypot(a[1] - b[1])
    };
    let mut best: Option<(f64, usize, usize)> = None;
    for (k, &i) in candidates.iter().enumerate() {
        for &j in &candidates[k + 1..] {
            if best.is_none_or(|(bd, _, _)| d(i, j) < bd) {
                best = Some((d(i, j), i, j));
            }
        }
    }
    best.map(|(_, i, j)| (i, j))
}

/// Merges zones until every movement passes at most [`MAX_VISITS`] and there are at most
/// [`MAX_ZONES`].
fn fit(zones: &mut Vec<Zone>, movements: usize) {
    loop {
        let crowded = (0..movements).find_map(|m| {
            let of: Vec<usize> = (0..zones.len())
                .filter(|&z| zones[z].members.iter().any(|(n, _, _)| *n == m))
                .collect();
            (of.len() > MAX_VISITS).then_some(of)
        });
        let pair = match crowded {
            Some(of) => nearest(zones, &of),
            None if zones.len() > MAX_ZONES => {
                let all: Vec<usize> = (0..zones.len()).collect();
                nearest(zones, &all)
            }
            None => None,
        };
        match pair {
            Some((i, j)) => merge(zones, i, j),
            None => return,
        }
    }
}

/// The closest the two paths come, metres.
fn closest(a: &Polyline, b: &Polyline, step: f64) -> f64 {
    a.samples(step)
        .iter()
        .map(|&(_, p)| b.distance_to(p))
        .fold(f64::INFINITY, f64::min)
}

/// The zones along every path: for movement `m`, its `(zone, entry, exit)` in driving order.
/// The pairs in `must` conflict whatever their shapes say (SUMO's foes): if their paths never
/// come within reach, their zone spans where they come closest, widened by the reach.
pub fn derive(paths: &[Polyline], options: &ZoneOptions, must: &[(usize, usize)]) -> Vec<Visits> {
    let mut zones = Vec::new();
    for i in 0..paths.len() {
        for j in i + 1..paths.len() {
            let forced = must.contains(&(i, j)) || must.contains(&(j, i));
            let zone = pair_zone(paths, i, j, options, 0.0).or_else(|| {
                let extra = closest(&paths[i], &paths[j], options.step_m);
                forced
                    .then(|| pair_zone(paths, i, j, options, extra))
                    .flatten()
            });
            zones.extend(zone);
        }
    }
    fit(&mut zones, paths.len());
    let mut out = vec![Vec::new(); paths.len()];
    for (z, zone) in zones.iter().enumerate() {
        for &(m, e, x) in &zone.members {
            out[m].push((z as u8, e, x));
        }
    }
    for visits in &mut out {
        visits.sort_by(|a, b| a.1.total_cmp(&b.1).then(a.0.cmp(&b.0)));
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn line(a: Point, b: Point) -> Polyline {
        Polyline::new(&[a, b]).unwrap()
    }

    #[test]
    fn crossing_paths_share_a_zone_where_they_cross() {
        // two straight paths crossing at right angles at (5, 5)
        let paths = [line([0.0, 5.0], [10.0, 5.0]), line([5.0, 0.0], [5.0, 10.0])];
        let z = derive(&paths, &ZoneOptions::default(), &[]);
        let (zone, entry, exit) = z[0][0];
        assert_eq!((z[0].len(), z[1].len(), zone, z[1][0].0), (1, 1, 0, 0));
        // within 2.3 m (+ half a step) of x = 5, widened by a step
        assert!((entry - (5.0 - 2.4 - 0.2)).abs() < 0.21, "{entry}");
        assert!((exit - (5.0 + 2.4 + 0.2)).abs() < 0.21, "{exit}");
    }

    #[test]
    fn parallel_paths_a_lane_apart_share_none_unless_told() {
        let paths = [line([0.0, 0.0], [10.0, 0.0]), line([0.0, 3.2], [10.0, 3.2])];
        let z = derive(&paths, &ZoneOptions::default(), &[]);
        assert!(z.iter().all(Vec::is_empty));
        let z = derive(&paths, &ZoneOptions::default(), &[(1, 0)]);
        assert_eq!((z[0].len(), z[1].len()), (1, 1));
        assert_eq!((z[0][0].1, z[0][0].2), (0.0, 10.0));
    }

    #[test]
    fn too_many_zones_are_merged_and_still_cover_every_conflict() {
        // a fan of 20 paths from one point, crossing a fan of 20 others: 400+ pairs
        let mut paths = Vec::new();
        for k in 0..20 {
            let y = k as f64 * 4.0;
            paths.push(line([0.0, 0.0], [100.0, y]));
            paths.push(line([100.0, 0.0], [0.0, y]));
        }
        let z = derive(&paths, &ZoneOptions::default(), &[]);
        let zones: std::collections::BTreeSet<u8> = z.iter().flatten().map(|v| v.0).collect();
        assert!(zones.len() <= MAX_ZONES);
        assert!(z.iter().all(|v| v.len() <= MAX_VISITS));
        let reach = 1.8 + 0.5;
        for i in 0..paths.len() {
            for j in i + 1..paths.len() {
                let touch = paths[i]
                    .samples(0.1)
                    .iter()
                    .any(|&(_, p)| paths[j].distance_to(p) <= reach);
                let shared = z[i].iter().any(|a| z[j].iter().any(|b| a.0 == b.0));
                assert!(!touch || shared, "{i} {j}");
            }
        }
    }
}
