//! Sensor tracks remembered across slots (ours, outside the paper's model, which assumes the
//! sensors see every car in range every slot; `docs/PROTOCOL.md` §12). A detection that drops
//! out for up to [`MEMORY_SLOTS`] slots is filled in by a *ghost*: an approaching car's last
//! detection moved forward as if it had accelerated at `accel_max` since, and held at its line,
//! inside, once it could have reached it; a car inside kept where it was last seen; a car last
//! seen deciding by SD shows the `Crossing` light (see the reasons at `ghost`). Every rule that blocks on a detected car (the SD rule, the V2V guards,
//! the mixed-traffic rules) blocks on the ghost at least as much as on the real car.
//! Cars that have left the intersection are not remembered. With
//! [`crate::rules::Rules::confirmed_tracks`] only a *confirmed* track is filled in: one reported
//! in two slots within the memory (or in the memory's first slot); a track reported in one slot
//! only — a phantom — blocks in that slot and is not held. In the paper's model no track drops
//! out before it has left, so nothing changes there.

use crate::params::Params;
use crate::perceive::sensor::{DetectedCar, Light, Zone};

/// Tracks remembered at most (the nearest win).
pub const TRACK_MEMORY: usize = 16;
// `TrackMemory::seen_in` marks the remembered tracks in a `u32`
const _: () = assert!(TRACK_MEMORY <= 32);
/// Slots a track is filled in after it was last seen (2 s at `T` = 100 ms).
pub const MEMORY_SLOTS: u32 = 20;
/// Capacity of a merged detection list: the sensor frame's detections plus ghosts.
pub const MERGED_MAX: usize = 48;

/// A detection list with ghosts filled in.
pub type Merged = heapless::Vec<DetectedCar, MERGED_MAX>;

#[derive(Clone, Copy, Debug, PartialEq)]
struct Remembered {
    det: DetectedCar,
    /// Slots since it was seen, at least (it is forgotten after [`MEMORY_SLOTS`]; `u16`,
    /// saturating, so that the flag below fits the entry's padding).
    age: u16,
    /// Slots since it was seen, at most (its ghost is moved this far).
    reach: u16,
    /// Reported in two slots within [`MEMORY_SLOTS`] (or in the memory's first slot): only a
    /// confirmed track is filled in ([`crate::rules::Rules::confirmed_tracks`]).
    confirmed: bool,
}

/// The remembered tracks of one car.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TrackMemory {
    entries: heapless::Vec<Remembered, TRACK_MEMORY, u8>,
    /// A slot has been merged: the tracks of the first one count as confirmed.
    started: bool,
}

impl TrackMemory {
    /// No track remembered.
    pub const fn new() -> TrackMemory {
        TrackMemory {
            entries: heapless::Vec::new(),
            started: false,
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
        let sat = |v: u32| u16::try_from(v).unwrap_or(u16::MAX);
        let (elapsed, uncertain) = (sat(elapsed), sat(uncertain));
        for e in self.entries.iter_mut() {
            e.age = e.age.saturating_add(elapsed);
            e.reach = e.reach.saturating_add(elapsed).saturating_add(uncertain);
        }
        let seen = self.seen_in(now);
        // a track seen again within the memory is confirmed; in the first slot every track is
        // (the memory runs only with the sensor checks, which the rule needs)
        let confirm = p.rules.confirmed_tracks;
        let first = !core::mem::replace(&mut self.started, true);
        let mut again = heapless::Vec::<u16, TRACK_MEMORY, u8>::new();
        for (k, e) in self.entries.iter().enumerate() {
            if seen & 1 << k != 0 {
                // at most TRACK_MEMORY entries: never full
                let _ = again.push(e.det.track);
            }
        }
        let mut k = 0;
        self.entries.retain(|e| {
            k += 1;
            u32::from(e.age) <= MEMORY_SLOTS && seen & 1 << (k - 1) == 0
        });
        let filled = |e: &&Remembered| e.confirmed || !confirm;
        let ghosts = self
            .entries
            .iter()
            .filter(filled)
            .map(|e| ghost(&e.det, e.reach, p));
        let n_ghosts = self.entries.iter().filter(filled).count();
        let mut out = Merged::new();
        let left_out = if now.len() + n_ghosts <= MERGED_MAX {
            // the usual case, in the order the sensors gave
            out.extend(now.iter().copied().chain(ghosts));
            0
        } else {
            out.extend(ghosts);
            crate::perceive::arm_order::fill_by_arm(now, &mut out)
        };
        let mut far = None;
        for d in now {
            let confirmed = first || !confirm || again.contains(&d.track);
            self.remember(*d, confirmed, &mut far);
        }
        (out, left_out)
    }

    /// Bit `k` set: the `k`-th remembered track is among `now` (one pass over `now`, comparing
    /// each detection with every remembered track at once).
    fn seen_in(&self, now: &[DetectedCar]) -> u32 {
        let mut tracks = [0u16; TRACK_MEMORY];
        for (t, e) in tracks.iter_mut().zip(&self.entries) {
            *t = e.det.track;
        }
        let mut seen = 0u32;
        for d in now {
            for (k, t) in tracks.iter().enumerate() {
                seen |= u32::from(*t == d.track) << k;
            }
        }
        let held = (1u64 << self.entries.len()) - 1;
        seen & held as u32
    }

    /// Feeds the remembered tracks into `h` ([`crate::wire::digest`]).
    pub fn write_digest<H: core::hash::Hasher>(&self, h: &mut H) {
        h.write_u8(self.entries.len() as u8);
        for e in &self.entries {
            h.write_u16(e.det.track);
            h.write_u8(e.det.lane.index());
            crate::wire::digest::write_f32(h, e.det.distance_m);
            crate::wire::digest::write_f32(h, e.det.speed);
            h.write_u8(e.det.zone as u8);
            h.write_u8(e.det.light as u8);
            h.write_u32(u32::from(e.age));
            h.write_u32(u32::from(e.reach));
            h.write_u8(u8::from(e.confirmed));
        }
        h.write_u8(u8::from(self.started));
    }

    /// Remembers `d`; when the memory is full, in place of the farthest track if that is
    /// farther than `d`. `far` caches the farthest track's index and distance between the calls
    /// of one slot (`None`: not known yet).
    fn remember(&mut self, d: DetectedCar, confirmed: bool, far: &mut Option<(usize, f32)>) {
        if d.zone == Zone::Exited || !d.is_finite() {
            return;
        }
        let new = Remembered {
            det: d,
            age: 0,
            reach: 0,
            confirmed,
        };
        if !self.entries.is_full() {
            let _ = self.entries.push(new);
            return;
        }
        // full: the farthest remembered track (the last of equals) makes room for a nearer one
        let (k, distance) = *far.get_or_insert_with(|| {
            self.entries
                .iter()
                .enumerate()
                .max_by(|a, b| a.1.det.distance_m.total_cmp(&b.1.det.distance_m))
                .map_or((0, f32::NAN), |(k, e)| (k, e.det.distance_m))
        });
        if distance > d.distance_m {
            if let Some(f) = self.entries.get_mut(k) {
                *f = new;
                *far = None;
            }
        }
    }
}

/// `d` after `age` slots: an approaching car moved forward at its speed, accelerating at
/// `accel_max`, and held at its line, inside, once it could have reached it; a car inside kept
/// where it was seen, standing. A car last seen deciding by SD ([`Light::Sd`], [`Light::SdOnly`]) is taken as committed
/// ([`Light::Crossing`]): it may have committed since, and the V2V guard that waits for a
/// member ahead to clear its collision area ([`crate::alg::guard::member_cleared`]) ignores a
/// member showing `Sd` (it fell back) but not one showing `Crossing`. Every other light is kept:
/// an unlit car stays unconnected (the arrival-gap rule applies to it; a committed light would
/// hide the real competitor behind it from [`crate::alg::sd::competitors`]), a lit V2V car is waited
/// for by `member_cleared` whatever it did. Nearer, faster, inside or committed blocks more
/// under every approach rule; not moving a car that is inside keeps `member_cleared` from
/// taking a guess for "cleared".
fn ghost(d: &DetectedCar, age: u16, p: &Params) -> DetectedCar {
    let t = p.paper.slot_s * f32::from(age);
    let ahead = d.distance_m - (d.speed * t + 0.5 * p.vehicle.accel_max * t * t);
    let (distance_m, zone) = match d.zone {
        Zone::Approaching if ahead > 0.0 => (ahead, Zone::Approaching),
        Zone::Approaching => (0.0, Zone::Inside),
        _ => (d.distance_m, Zone::Inside),
    };
    // a ghost inside is taken as standing: no rule reads the speed of a car inside but timed
    // clearance (crate::alg::timed_clearance), which must never count a lost track as leaving
    let speed = match zone {
        Zone::Inside => 0.0,
        _ => d.speed + p.vehicle.accel_max * t,
    };
    DetectedCar {
        distance_m,
        speed,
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
    use crate::junction::geometry::Arm;

    fn det(track: u16, distance_m: f32) -> DetectedCar {
        DetectedCar {
            track,
            lane: Arm::A2.in_lane(),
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

    /// A track first reported after the memory's first slot is filled in only once it has
    /// been reported again within the memory ([`crate::rules::Rules::confirmed_tracks`]): a
    /// one-slot phantom blocks in its own slot only; with the rule off it is held for 2 s.
    #[test]
    fn a_track_reported_once_is_filled_in_only_when_confirmed() {
        for confirm in [true, false] {
            let mut p = Params::default();
            p.rules.confirmed_tracks = confirm;
            let mut m = TrackMemory::new();
            m.merge(&[det(1, 80.0)], 1, 0, &p);
            // a phantom in one slot beside the real car, then gone
            assert_eq!(m.merge(&[det(1, 79.0), det(7, 20.0)], 1, 0, &p).0.len(), 2);
            let after = m.merge(&[det(1, 78.0)], 1, 0, &p).0;
            assert_eq!(
                after.len(),
                if confirm { 1 } else { 2 },
                "confirm {confirm}"
            );
            // a track reported in two slots (not in a row) within the memory is filled in
            m.merge(&[det(1, 77.0), det(9, 60.0)], 1, 0, &p);
            m.merge(&[det(1, 76.0)], 1, 0, &p);
            m.merge(&[det(1, 75.0), det(9, 58.0)], 1, 0, &p);
            let g = m.merge(&[det(1, 74.0)], 1, 0, &p).0;
            assert!(g.iter().any(|d| d.track == 9), "confirm {confirm}");
            // the first slot's tracks count at once
            let mut fresh = TrackMemory::new();
            fresh.merge(&[det(3, 30.0)], 1, 0, &p);
            assert_eq!(fresh.merge(&[], 1, 0, &p).0.len(), 1);
        }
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
        lone.lane = Arm::A3.in_lane();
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
}
