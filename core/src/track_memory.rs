//! Sensor tracks remembered across slots (ours, outside the paper's model, which assumes the
//! sensors see every car in range every slot; `docs/PROTOCOL.md` §12). A detection that drops
//! out for up to [`MEMORY_SLOTS`] slots is filled in by a *ghost*: an approaching car's last
//! detection moved forward as if it had accelerated at `accel_max` since, and held at its line,
//! inside, once it could have reached it; a car inside kept where it was last seen; a car last
//! seen deciding by SD shows the `Crossing` light (see the reasons at `ghost`). Every rule that blocks on a detected car (the SD rule, the V2V guards,
//! the mixed-traffic rules) blocks on the ghost at least as much as on the real car.
//! Cars that have left the intersection are not remembered. In the paper's model no track
//! drops out before it has left, so nothing changes there.

use crate::params::Params;
use crate::sensor::{DetectedCar, Light, Zone};

/// Tracks remembered at most (the nearest win).
pub const TRACK_MEMORY: usize = 16;
/// Slots a track is filled in after it was last seen (2 s at `T` = 100 ms).
pub const MEMORY_SLOTS: u32 = 20;
/// Capacity of a merged detection list: the sensor frame's detections plus ghosts.
pub const MERGED_MAX: usize = 48;

/// A detection list with ghosts filled in.
pub type Merged = heapless::Vec<DetectedCar, MERGED_MAX>;

#[derive(Clone, Copy, Debug, PartialEq)]
struct Remembered {
    det: DetectedCar,
    /// Slots since it was seen, at least (it is forgotten after [`MEMORY_SLOTS`]).
    age: u32,
    /// Slots since it was seen, at most (its ghost is moved this far).
    reach: u32,
}

/// The remembered tracks of one car.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TrackMemory {
    entries: heapless::Vec<Remembered, TRACK_MEMORY>,
}

impl TrackMemory {
    /// No track remembered.
    pub const fn new() -> TrackMemory {
        TrackMemory {
            entries: heapless::Vec::new(),
        }
    }

    /// This slot's detections `now` with ghosts of the tracks missing from them, at least
    /// `elapsed` and at most `elapsed + uncertain` slots after the last call (a slot gap or a
    /// clock fault leaves the time open, `controller::clock`): a track is forgotten by the least
    /// time, its ghost moved by the most. Remembers `now`. If `now` and the ghosts do not fit
    /// [`MERGED_MAX`], the ghosts are kept and `now` is taken nearest first on every arm
    /// (`fill_by_arm`); the second value is the number of detections left out.
    pub fn merge(
        &mut self,
        now: &[DetectedCar],
        elapsed: u32,
        uncertain: u32,
        p: &Params,
    ) -> (Merged, usize) {
        for e in self.entries.iter_mut() {
            e.age = e.age.saturating_add(elapsed);
            e.reach = e.reach.saturating_add(elapsed).saturating_add(uncertain);
        }
        self.entries
            .retain(|e| e.age <= MEMORY_SLOTS && !now.iter().any(|d| d.track == e.det.track));
        let ghosts = self.entries.iter().map(|e| ghost(&e.det, e.reach, p));
        let mut out = Merged::new();
        let left_out = if now.len() + self.entries.len() <= MERGED_MAX {
            // the usual case, in the order the sensors gave
            out.extend(now.iter().copied().chain(ghosts));
            0
        } else {
            out.extend(ghosts);
            fill_by_arm(now, &mut out)
        };
        for d in now {
            self.remember(*d);
        }
        (out, left_out)
    }

    /// Feeds the remembered tracks into `h` ([`crate::digest`]).
    pub fn write_digest<H: core::hash::Hasher>(&self, h: &mut H) {
        h.write_u8(self.entries.len() as u8);
        for e in &self.entries {
            h.write_u16(e.det.track);
            h.write_u8(e.det.arm.index());
            crate::digest::write_f32(h, e.det.distance_m);
            crate::digest::write_f32(h, e.det.speed);
            h.write_u8(e.det.zone as u8);
            h.write_u8(e.det.light as u8);
            h.write_u32(e.age);
            h.write_u32(e.reach);
        }
    }

    fn remember(&mut self, d: DetectedCar) {
        if d.zone == Zone::Exited || !d.is_finite() {
            return;
        }
        let new = Remembered {
            det: d,
            age: 0,
            reach: 0,
        };
        if self.entries.push(new).is_ok() {
            return;
        }
        // full: the farthest remembered track makes room for a nearer one
        let far = self
            .entries
            .iter_mut()
            .max_by(|a, b| a.det.distance_m.total_cmp(&b.det.distance_m));
        if let Some(far) = far.filter(|f| f.det.distance_m > d.distance_m) {
            *far = new;
        }
    }
}

/// Detections whose ranks [`fill_by_arm`] computes once and keeps (one byte each, on the
/// stack); a longer list takes the same order computed without the table.
const RANKED: usize = 256;

/// Adds `now` to `out` while it has room: first every arm's nearest detection, then every
/// arm's second nearest, and so on, so that the cars that reach the intersection first on each
/// arm are never the ones left out (a car farther back on its lane cannot pass the ones ahead).
/// Within one rank the sensors' order is kept. Returns the number left out.
fn fill_by_arm(now: &[DetectedCar], out: &mut Merged) -> usize {
    // the rank of `d`: detections on its arm strictly nearer than it
    let rank = |d: &DetectedCar| {
        now.iter()
            .filter(|o| o.arm == d.arm && o.distance_m < d.distance_m)
            .count()
    };
    let mut table = [u8::MAX; RANKED];
    let ranked = now.len() <= RANKED;
    if ranked {
        for (t, d) in table.iter_mut().zip(now) {
            // a rank of 255 or more cannot be reached: `out` fills up first
            *t = u8::try_from(rank(d)).unwrap_or(u8::MAX);
        }
    }
    let rank_of = |i: usize, d: &DetectedCar| {
        if ranked {
            table.get(i).map_or(usize::MAX, |&r| usize::from(r))
        } else {
            rank(d)
        }
    };
    let mut left = now.len();
    for r in 0..now.len() {
        for (_, d) in now.iter().enumerate().filter(|(i, d)| rank_of(*i, d) == r) {
            if out.push(*d).is_err() {
                return left;
            }
            left -= 1;
        }
        if left == 0 {
            break;
        }
    }
    left
}

/// `d` after `age` slots: an approaching car moved forward at its speed, accelerating at
/// `accel_max`, and held at its line, inside, once it could have reached it; a car inside kept
/// where it was seen. A car last seen deciding by SD ([`Light::Sd`], [`Light::SdOnly`]) is taken as committed
/// ([`Light::Crossing`]): it may have committed since, and the V2V guard that waits for a
/// member ahead to clear its collision area ([`crate::guard::member_cleared`]) ignores a
/// member showing `Sd` (it fell back) but not one showing `Crossing`. Every other light is kept:
/// an unlit car stays unconnected (the arrival-gap rule applies to it; a committed light would
/// hide the real competitor behind it from [`crate::sd::competitors`]), a lit V2V car is waited
/// for by `member_cleared` whatever it did. Nearer, faster, inside or committed blocks more
/// under every approach rule; not moving a car that is inside keeps `member_cleared` from
/// taking a guess for "cleared".
fn ghost(d: &DetectedCar, age: u32, p: &Params) -> DetectedCar {
    let t = p.slot_s * age as f32;
    let ahead = d.distance_m - (d.speed * t + 0.5 * p.accel_max * t * t);
    let (distance_m, zone) = match d.zone {
        Zone::Approaching if ahead > 0.0 => (ahead, Zone::Approaching),
        Zone::Approaching => (0.0, Zone::Inside),
        _ => (d.distance_m, Zone::Inside),
    };
    DetectedCar {
        distance_m,
        speed: d.speed + p.accel_max * t,
        zone,
        light: match d.light {
            Light::Sd | Light::SdOnly => Light::Crossing,
            l => l,
        },
        ..*d
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::geometry::Arm;

    fn det(track: u16, distance_m: f32) -> DetectedCar {
        DetectedCar {
            track,
            arm: Arm::A2,
            distance_m,
            speed: 10.0,
            zone: Zone::Approaching,
            light: Light::Sd,
            indicator: None,
        }
    }

    #[test]
    fn a_missed_track_is_filled_in_closer_and_faster_then_forgotten() {
        let p = Params::default();
        let mut m = TrackMemory::new();
        assert_eq!(m.merge(&[det(1, 3.0)], 1, 0, &p).0.len(), 1);
        let g = m.merge(&[], 1, 0, &p).0;
        assert_eq!(g.len(), 1);
        // 10 m/s for a slot and more: at least 1 m nearer, faster
        assert!(g[0].distance_m < 2.0 && g[0].speed > 10.0);
        assert_eq!(
            (g[0].zone, g[0].light),
            (Zone::Approaching, Light::Crossing)
        );
        let mut humans = TrackMemory::new();
        let mut human = det(2, 30.0);
        human.light = Light::Off;
        humans.merge(&[human], 1, 0, &p);
        assert_eq!(humans.merge(&[], 1, 0, &p).0[0].light, Light::Off);
        // three more missed slots: it could have reached its line, so inside, at the line
        let g = m.merge(&[], 3, 0, &p).0;
        assert_eq!((g[0].zone, g[0].distance_m), (Zone::Inside, 0.0));
        assert_eq!(m.merge(&[], MEMORY_SLOTS - 4, 0, &p).0.len(), 1);
        assert!(
            m.merge(&[], 1, 0, &p).0.is_empty(),
            "forgotten after MEMORY_SLOTS"
        );
    }

    #[test]
    fn an_uncertain_time_moves_a_ghost_by_the_most_and_forgets_by_the_least() {
        let p = Params::default();
        let mut m = TrackMemory::new();
        m.merge(&[det(1, 50.0)], 1, 0, &p);
        // a clock jump: one slot passed for sure, up to 21
        let g = m.merge(&[], 1, 20, &p).0;
        assert_eq!(g.len(), 1, "not forgotten: only one slot passed for sure");
        assert!(g[0].distance_m < 50.0 - 21.0, "{}", g[0].distance_m);
    }

    #[test]
    fn a_car_inside_is_kept_where_it_was_seen() {
        let p = Params::default();
        let mut m = TrackMemory::new();
        let mut inside = det(1, -3.0);
        inside.zone = Zone::Inside;
        m.merge(&[inside], 1, 0, &p);
        let g = m.merge(&[], 4, 0, &p).0;
        assert_eq!((g[0].zone, g[0].distance_m), (Zone::Inside, -3.0));
    }

    #[test]
    fn seen_tracks_are_not_doubled_and_exited_cars_not_remembered() {
        let p = Params::default();
        let mut m = TrackMemory::new();
        let mut out = det(2, -30.0);
        out.zone = Zone::Exited;
        m.merge(&[det(1, 20.0), out], 1, 0, &p);
        assert_eq!(
            m.merge(&[det(1, 19.0)], 1, 0, &p).0.as_slice(),
            &[det(1, 19.0)]
        );
        assert!(m.merge(&[], 1, 0, &p).0.iter().all(|d| d.track == 1));
    }

    #[test]
    fn the_nearest_tracks_are_kept_and_a_flood_keeps_every_arms_nearest_cars() {
        let p = Params::default();
        let mut m = TrackMemory::new();
        let many: heapless::Vec<DetectedCar, 20> =
            (0..20).map(|i| det(i, 10.0 + f32::from(i))).collect();
        m.merge(&many, 1, 0, &p);
        let g = m.merge(&[], 1, 0, &p).0;
        assert_eq!(g.len(), TRACK_MEMORY);
        assert!(g.iter().all(|d| d.track < TRACK_MEMORY as u16));
        // more detections than fit: every arm's nearest ones stay, ghosts stay
        let mut flood: heapless::Vec<DetectedCar, 60> =
            (0..58).map(|i| det(100 + i, 50.0 + f32::from(i))).collect();
        let mut lone = det(300, 120.0);
        lone.arm = Arm::A3;
        flood.push(lone).unwrap();
        let (merged, left) = m.merge(&flood, 1, 0, &p);
        assert_eq!(merged.len(), MERGED_MAX);
        assert_eq!(left, flood.len() + TRACK_MEMORY - MERGED_MAX);
        assert!(
            merged.iter().any(|d| d.track == 300),
            "the only car on A3 is kept"
        );
        assert!(
            merged.iter().any(|d| d.track == 100),
            "the nearest on A2 is kept"
        );
        assert!(
            merged.iter().filter(|d| d.track < 100).count() == TRACK_MEMORY,
            "ghosts kept"
        );
    }

    /// The order `fill_by_arm` must give, written the plain way (each rank counted anew).
    fn fill_by_arm_reference(now: &[DetectedCar], out: &mut Merged) -> usize {
        let rank = |d: &DetectedCar| {
            now.iter()
                .filter(|o| o.arm == d.arm && o.distance_m < d.distance_m)
                .count()
        };
        let mut left = now.len();
        for r in 0..now.len() {
            for d in now.iter().filter(|d| rank(d) == r) {
                if out.push(*d).is_err() {
                    return left;
                }
                left -= 1;
            }
            if left == 0 {
                break;
            }
        }
        left
    }

    #[test]
    fn the_rank_table_keeps_the_order_of_the_plain_count() {
        for n in [0usize, 5, 47, 60, 256, 257, 300] {
            let now: std::vec::Vec<DetectedCar> = (0..n)
                .map(|k| DetectedCar {
                    arm: Arm::ALL[k * 7 % 4],
                    // ties, a NaN and an infinity among them
                    distance_m: match k % 37 {
                        3 => f32::NAN,
                        5 => f32::INFINITY,
                        _ => ((k * 31) % 23) as f32,
                    },
                    ..det(k as u16, 0.0)
                })
                .collect();
            for ghosts in [0usize, 10] {
                let (mut a, mut b) = (Merged::new(), Merged::new());
                for _ in 0..ghosts {
                    a.push(det(999, 1.0)).unwrap();
                    b.push(det(999, 1.0)).unwrap();
                }
                let la = fill_by_arm(&now, &mut a);
                let lb = fill_by_arm_reference(&now, &mut b);
                assert_eq!(la, lb, "n {n}");
                let key = |m: &Merged| m.iter().map(|d| d.track).collect::<std::vec::Vec<_>>();
                assert_eq!(key(&a), key(&b), "n {n} ghosts {ghosts}");
            }
        }
    }
}
