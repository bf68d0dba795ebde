//! Which detections a full list keeps (ours, outside the paper's model; `docs/PROTOCOL.md` §12):
//! when the sensors report more cars than a list holds ([`crate::perceive::track_memory::MERGED_MAX`]), every arm's
//! nearest cars are kept — first every arm's nearest, then every arm's second nearest, and so on
//! — so that the cars that reach the intersection first on each arm are never the ones left out
//! (a car farther back on its lane cannot pass the ones ahead). Cars that have left
//! ([`Zone::Exited`]) come after all others: no rule reads them, and their distances are
//! negative, so counted as nearest a few cars gone down the road would crowd their arm's
//! approaching and inside cars out of a full list.

use crate::perceive::sensor::{DetectedCar, Zone};

/// Adds `now` to `out` while it has room, in the order of the module doc; within one rank the
/// sensors' order is kept. Returns the number left out.
///
/// A detection's rank is the number of detections on its arm that have not left and are
/// strictly nearer than it (a NaN distance is nearer than nothing, and nothing is nearer than
/// it). The ranks come from one sort of packed integer keys by arm and distance, the output
/// order from a counting sort by rank, stable in the index: O(n log n) per car and slot, where counting every rank
/// ([`fill_by_arm_plain`], kept for lists longer than 256) is O(n²) and more.
pub fn fill_by_arm<const M: usize>(
    now: &[DetectedCar],
    out: &mut heapless::Vec<DetectedCar, M>,
) -> usize {
    match now.len() {
        0..=RANKED => fill_sorted(now, out),
        _ => fill_by_arm_plain(now, out),
    }
}

/// The longest list ordered by sorting; a longer one takes [`fill_by_arm_plain`].
const RANKED: usize = 256;

/// The rank of a car that has left: after every rank of a list of [`RANKED`].
const LAST_RANK: u16 = RANKED as u16;

/// [`fill_by_arm`] for lists of at most [`RANKED`] detections, with that many keys and ranks on
/// the stack (10 bytes each, and the rank counts).
#[inline(never)]
fn fill_sorted<const M: usize>(
    now: &[DetectedCar],
    out: &mut heapless::Vec<DetectedCar, M>,
) -> usize {
    let n = now.len().min(RANKED);
    // one key per detection, sorted as integers: the cars that left last, then lane (< 16), then NaN
    // before every number, then the distance in `total_cmp` order, then the index (< 256)
    let mut keys = [0u64; RANKED];
    let keys = keys.get_mut(..n).unwrap_or_default();
    for ((key, d), k) in keys.iter_mut().zip(now).zip(0u64..) {
        *key = u64::from(d.zone == Zone::Exited) << 45
            | u64::from(d.lane.index() & 0xf) << 41
            | u64::from(!d.distance_m.is_nan()) << 40
            | u64::from(total_order_bits(d.distance_m)) << 8
            | k;
    }
    sort_keys(keys);
    // every detection's rank, by index
    let mut ranks = [0u16; RANKED];
    // on the current arm: the numbers before this one, the last one and its rank
    let mut run: Option<(crate::junction::model::InLane, u16, f32, u16)> = None;
    for key in keys.iter() {
        let k = usize::try_from(*key & 0xff).unwrap_or(usize::MAX);
        let (Some(d), Some(slot)) = (now.get(k), ranks.get_mut(k)) else {
            continue;
        };
        let (before, last, last_rank) = match run {
            Some((lane, before, last, r)) if lane == d.lane => (before, last, r),
            _ => (0, f32::NAN, 0),
        };
        let rank = if d.zone == Zone::Exited {
            LAST_RANK
        } else if d.distance_m.is_nan() {
            0
        } else if d.distance_m == last {
            // equal distances (-0 and +0 too) share a rank
            last_rank
        } else {
            before
        };
        if !d.distance_m.is_nan() {
            run = Some((d.lane, before + 1, d.distance_m, rank));
        }
        *slot = rank;
    }
    // a counting sort by rank, stable in the index: where each rank's detections start
    let ranks = ranks.get(..n).unwrap_or_default();
    let mut start = [0u16; LAST_RANK as usize + 2];
    for &r in ranks {
        if let Some(c) = start.get_mut(usize::from(r) + 1) {
            *c += 1;
        }
    }
    for r in 1..start.len() {
        let before = start.get(r - 1).copied().unwrap_or(0);
        if let Some(c) = start.get_mut(r) {
            *c += before;
        }
    }
    let order = keys;
    for (k, &r) in (0u64..).zip(ranks) {
        if let Some(at) = start.get_mut(usize::from(r)) {
            if let Some(o) = order.get_mut(usize::from(*at)) {
                *o = k;
            }
            *at += 1;
        }
    }
    let mut left = now.len();
    for &k in order.iter() {
        let Some(d) = usize::try_from(k).ok().and_then(|k| now.get(k)) else {
            continue;
        };
        if out.push(*d).is_err() {
            break;
        }
        left -= 1;
    }
    left
}

/// [`fill_by_arm`] the plain way, each rank counted anew.
pub fn fill_by_arm_plain<const M: usize>(
    now: &[DetectedCar],
    out: &mut heapless::Vec<DetectedCar, M>,
) -> usize {
    let here = |d: &&DetectedCar| d.zone != Zone::Exited;
    let rank = |d: &DetectedCar| {
        now.iter()
            .filter(here)
            .filter(|o| o.lane == d.lane && o.distance_m < d.distance_m)
            .count()
    };
    let mut left = now.len();
    let mut here_left = now.iter().filter(here).count();
    for r in 0..now.len() {
        if here_left == 0 {
            break;
        }
        for d in now.iter().filter(here).filter(|d| rank(d) == r) {
            if out.push(*d).is_err() {
                return left;
            }
            left -= 1;
            here_left -= 1;
        }
    }
    for d in now.iter().filter(|d| d.zone == Zone::Exited) {
        if out.push(*d).is_err() {
            return left;
        }
        left -= 1;
    }
    left
}

/// Sorts `keys` ascending: a shell sort with Ciura's gaps — a few dozen bytes of code, where the
/// core's `sort_unstable` adds several KiB to an MCU image (7.9 KiB measured in this one), and
/// about as fast on the host for the few hundred keys of a detection list.
fn sort_keys(keys: &mut [u64]) {
    const GAPS: [usize; 7] = [301, 132, 57, 23, 10, 4, 1];
    let n = keys.len();
    for gap in GAPS.into_iter().filter(|&g| g < n) {
        for i in gap..n {
            let Some(&v) = keys.get(i) else { continue };
            let mut j = i;
            while let Some(&u) = j.checked_sub(gap).and_then(|k| keys.get(k)) {
                if u <= v {
                    break;
                }
                if let Some(slot) = keys.get_mut(j) {
                    *slot = u;
                }
                j -= gap;
            }
            if let Some(slot) = keys.get_mut(j) {
                *slot = v;
            }
        }
    }
}

/// The bits of `x` as an unsigned integer in [`f32::total_cmp`]'s order.
fn total_order_bits(x: f32) -> u32 {
    let b = x.to_bits();
    if b >> 31 == 1 {
        !b
    } else {
        b | 1 << 31
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::junction::geometry::Arm;
    use crate::perceive::sensor::Light;
    use crate::perceive::track_memory::Merged;

    fn det(track: u16, arm: Arm, distance_m: f32, zone: Zone) -> DetectedCar {
        DetectedCar {
            track,
            lane: arm.in_lane(),
            distance_m,
            speed: 10.0,
            zone,
            light: Light::Sd,
            indicator: None,
        }
    }

    fn tracks(m: &Merged) -> std::vec::Vec<u16> {
        m.iter().map(|d| d.track).collect()
    }

    proptest::proptest! {
        #[test]
        fn the_shell_sort_sorts(mut keys in proptest::collection::vec(proptest::num::u64::ANY, 0..400)) {
            let mut want = keys.clone();
            want.sort_unstable();
            sort_keys(&mut keys);
            proptest::prop_assert_eq!(keys, want);
        }
    }

    #[test]
    fn total_order_bits_sort_like_total_cmp() {
        let xs = [
            -f32::NAN,
            f32::NEG_INFINITY,
            -1.0,
            -0.0,
            0.0,
            1e-40,
            2.0,
            f32::INFINITY,
            f32::NAN,
        ];
        for w in xs.windows(2) {
            assert!(total_order_bits(w[0]) < total_order_bits(w[1]), "{w:?}");
        }
    }

    #[test]
    fn cars_that_left_do_not_crowd_out_their_arms_approaching_cars() {
        // 40 cars gone down the road from A2 (negative distances: the "nearest"), then the
        // approaching queues: the car inside and the first approaching car on A2 stay
        let mut now: std::vec::Vec<DetectedCar> = (0..40)
            .map(|k| det(k, Arm::A2, -5.0 - f32::from(k), Zone::Exited))
            .collect();
        now.push(det(100, Arm::A2, -1.0, Zone::Inside));
        now.push(det(101, Arm::A2, 30.0, Zone::Approaching));
        for (k, arm) in (200..230).zip([Arm::A1, Arm::A3, Arm::A4].into_iter().cycle()) {
            now.push(det(k, arm, f32::from(k - 195), Zone::Approaching));
        }
        for fill in [fill_by_arm, fill_by_arm_plain] {
            let mut out = Merged::new();
            for _ in 0..16 {
                out.push(det(999, Arm::A1, 1.0, Zone::Approaching)).unwrap();
            }
            let left = fill(&now, &mut out);
            let kept = tracks(&out);
            assert!(kept.contains(&100) && kept.contains(&101), "{kept:?}");
            assert_eq!(left, now.len() + 16 - out.len());
            assert!(
                kept.iter().all(|&t| t >= 100),
                "no car that left while others wait"
            );
        }
    }

    #[test]
    fn the_sorted_order_is_the_plain_order_at_every_length() {
        for n in [0usize, 5, 47, 60, 64, 65, 200, 256, 257, 300] {
            let now: std::vec::Vec<DetectedCar> = (0..n)
                .map(|k| {
                    // ties, a NaN, an infinity and cars that left among them
                    let distance_m = match k % 37 {
                        3 => f32::NAN,
                        5 => f32::INFINITY,
                        _ => ((k * 31) % 23) as f32,
                    };
                    let zone = if k % 11 == 4 {
                        Zone::Exited
                    } else {
                        Zone::Approaching
                    };
                    det(k as u16, Arm::ALL[k * 7 % 4], distance_m, zone)
                })
                .collect();
            for ghosts in [0usize, 10] {
                let (mut a, mut b) = (Merged::new(), Merged::new());
                for _ in 0..ghosts {
                    a.push(det(999, Arm::A1, 1.0, Zone::Inside)).unwrap();
                    b.push(det(999, Arm::A1, 1.0, Zone::Inside)).unwrap();
                }
                assert_eq!(fill_by_arm(&now, &mut a), fill_by_arm_plain(&now, &mut b));
                assert_eq!(tracks(&a), tracks(&b), "n {n} ghosts {ghosts}");
            }
        }
    }

    proptest::proptest! {
        #[test]
        fn the_sorted_order_is_the_plain_order(
            cars in proptest::collection::vec((0usize..4, 0usize..20, 0u8..30, 0u8..3), 0..120),
            ghosts in 0usize..20,
        ) {
            let special = [
                f32::NAN, -f32::NAN, 0.0, -0.0, f32::INFINITY, f32::NEG_INFINITY, -3.5, 7.0, 7.0, 1e30,
            ];
            let zones = [Zone::Approaching, Zone::Inside, Zone::Exited];
            let now: std::vec::Vec<DetectedCar> = cars
                .iter()
                .enumerate()
                .map(|(k, &(arm, s, d, z))| {
                    let distance_m = special.get(s).copied().unwrap_or(f32::from(d));
                    det(k as u16, Arm::ALL[arm], distance_m, zones[usize::from(z)])
                })
                .collect();
            let (mut a, mut b) = (Merged::new(), Merged::new());
            for _ in 0..ghosts {
                a.push(det(999, Arm::A1, 1.0, Zone::Inside)).unwrap();
                b.push(det(999, Arm::A1, 1.0, Zone::Inside)).unwrap();
            }
            proptest::prop_assert_eq!(fill_by_arm(&now, &mut a), fill_by_arm_plain(&now, &mut b));
            proptest::prop_assert_eq!(tracks(&a), tracks(&b));
        }
    }
}
