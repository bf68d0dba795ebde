//! Two independent sensor channels for the other cars, fused into the one detection list the core
//! reads (outside the paper, which assumes one sensor that sees every car within the horizon).
//!
//! A single sensor has no diagnostic coverage for some of its faults: blind to an arm on which a
//! car without V2V drives, or frozen on an empty or standing road, it shows a road that could be
//! true, and no rule inside the car can tell (docs/ROBUSTNESS.md). The usual answer of functional
//! safety (ISO 26262-9 ASIL decomposition, SOTIF's redundant perception) is a second, independent
//! channel. This module is that channel's fusion, as the simulator's perception layer:
//!
//! * **Union.** A track that either channel reports is kept ("any channel sees an obstacle ⇒
//!   obstacle"): a channel's missed, hidden or blind-sector car is reported by the other; a
//!   phantom only adds a car, which can only hold a car back. Where both report a track, the
//!   primary channel's reading is taken, so two healthy channels give exactly the primary's list —
//!   but for its turn indicator, which is kept only if both channels read the same turn: a
//!   misread indicator (`SensorFault::Turn`) would otherwise make a route look as if it could not
//!   conflict (docs/PROTOCOL.md §15.1), and a car whose indicator the channels disagree on counts
//!   as one of unknown route, the safe side.
//! * **Frozen channel out.** A channel whose list repeats bit for bit while some car it or the other
//!   channel shows moves (a moving car's distance changes every slot, so a live channel cannot
//!   repeat) is frozen: it is left out from that slot on, so its stale readings never override the
//!   live ones. Never both: with both frozen, the union stays (stale cars only hold a car back).
//! * **Confirmed tracks** ([`SensorConfig::confirm_tracks`](crate::senses::sensors::SensorConfig::confirm_tracks),
//!   on by default). A track that only one channel reports is fused in only if that channel
//!   reported it in the previous slot too (in the fusion's first slot every track counts). A
//!   healthy channel reports a car in every slot from the one it comes into sight, so a car
//!   only it sees counts from its second slot in sight; a phantom of a faulty channel (a track
//!   that is there for one slot) never counts. Without it, and without the core's confirmed
//!   tracks, a phantom was held by the core's track memory for 2 s (docs/PROTOCOL.md §12) and
//!   stopped a car for minutes.
//!
//! Guarantee (docs/PROTOCOL.md §12): with at most one faulty channel per car (the single-point
//! fault of ISO 26262), the fused list holds every car the healthy channel sees, and no reading
//! staler than the slot in which the fault began, so the core's guarantees for complete sensors
//! hold. Both channels faulty on the same sector is a dual-point fault and is not covered.
//! Association is by track id, as the core's track memory already assumes of one sensor's tracker.

use ftic_core::DetectedCar;

/// Above this speed a detected car moves enough per slot that a live channel's reading changes.
pub const MOVING_MPS: f32 = 0.05;

/// The two channels of the fusion.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Channel {
    /// The channel whose readings the fusion prefers.
    Primary,
    /// The redundant channel.
    Secondary,
}

/// The fusion's memory: the channels' last lists, whether it has fused a slot, and the channel
/// found frozen, if any.
#[derive(Clone, Debug, Default)]
pub struct Fusion {
    last: [Vec<DetectedCar>; 2],
    started: bool,
    frozen: Option<Channel>,
}

fn moving(list: &[DetectedCar]) -> bool {
    list.iter().any(|d| d.speed > MOVING_MPS)
}

impl Fusion {
    /// The channel found frozen, if any.
    pub fn frozen(&self) -> Option<Channel> {
        self.frozen
    }

    /// Fuses this slot's `primary` and `secondary` lists into `primary`; with `confirm`, a
    /// track only one channel reports counts from that channel's second report in a row.
    pub fn fuse(
        &mut self,
        primary: &mut Vec<DetectedCar>,
        secondary: &[DetectedCar],
        confirm: bool,
    ) {
        if self.frozen.is_none() {
            self.frozen = self.find_frozen(primary, secondary, confirm);
        }
        let fused = match self.frozen {
            Some(Channel::Primary) => secondary.to_vec(),
            Some(Channel::Secondary) => primary.clone(),
            None => self.union(primary, secondary, confirm && self.started),
        };
        self.remember(primary, secondary);
        *primary = fused;
    }

    /// True if channel `ch` (0 primary, 1 secondary) reported `track` in the last slot.
    fn reported_last(&self, ch: usize, track: u16) -> bool {
        self.last[ch].iter().any(|l| l.track == track)
    }

    /// The union of the two lists, the primary's reading where both report a track; with
    /// `confirm`, a track of one list only is taken if that channel's last list has it.
    fn union(
        &self,
        primary: &[DetectedCar],
        secondary: &[DetectedCar],
        confirm: bool,
    ) -> Vec<DetectedCar> {
        let mut out = Vec::with_capacity(primary.len() + secondary.len());
        for p in primary {
            let other = secondary.iter().find(|s| s.track == p.track);
            if other.is_none() && confirm && !self.reported_last(0, p.track) {
                continue;
            }
            let mut d = *p;
            // an indicator counts only where both channels read it alike
            if other.is_some_and(|s| s.indicator != p.indicator) {
                d.indicator = None;
            }
            out.push(d);
        }
        out.extend(
            secondary
                .iter()
                .filter(|s| primary.iter().all(|p| p.track != s.track))
                .filter(|s| !confirm || self.reported_last(1, s.track))
                .copied(),
        );
        out
    }

    /// Keeps this slot's lists for the next.
    fn remember(&mut self, primary: &[DetectedCar], secondary: &[DetectedCar]) {
        self.started = true;
        self.last[0].clear();
        self.last[0].extend_from_slice(primary);
        self.last[1].clear();
        self.last[1].extend_from_slice(secondary);
    }

    /// The channel that repeats while some car of the two moves, unless both do. With
    /// `confirm`, a moving car is live evidence against the other channel only if its channel
    /// reported it in the last slot too: a one-slot phantom does not make a healthy channel that
    /// shows an empty road look frozen.
    fn find_frozen(
        &self,
        primary: &[DetectedCar],
        secondary: &[DetectedCar],
        confirm: bool,
    ) -> Option<Channel> {
        let lists = [primary, secondary];
        let repeats = [0, 1].map(|i| lists[i] == self.last[i].as_slice());
        let moves = [0, 1].map(|i| moving(lists[i]));
        let confirmed = |i: usize| {
            lists[i]
                .iter()
                .any(|d| d.speed > MOVING_MPS && self.reported_last(i, d.track))
        };
        // a moving car in a list that changed is live evidence against a list that did not
        let live = [0, 1].map(|i| !repeats[i] && moves[i] && (!confirm || confirmed(i)));
        let stuck = |i: usize| repeats[i] && (moves[i] || live[1 - i]);
        match (stuck(0), stuck(1)) {
            (true, false) => Some(Channel::Primary),
            (false, true) => Some(Channel::Secondary),
            _ => None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use ftic_core::{Arm, Light, Zone};

    fn det(track: u16, distance_m: f32, speed: f32) -> DetectedCar {
        DetectedCar {
            track,
            lane: Arm::A2.in_lane(),
            distance_m,
            speed,
            zone: Zone::Approaching,
            light: Light::Off,
            indicator: None,
        }
    }

    #[test]
    fn two_healthy_channels_give_the_primary_list() {
        let mut f = Fusion::default();
        for t in 0..5 {
            let d = 50.0 - t as f32;
            let mut a = vec![det(1, d, 10.0), det(2, 30.0, 0.0)];
            let b = vec![det(1, d + 0.2, 10.1), det(2, 30.1, 0.0)];
            let want = a.clone();
            f.fuse(&mut a, &b, true);
            assert_eq!(a, want);
        }
        assert_eq!(f.frozen(), None);
    }

    #[test]
    fn a_car_one_channel_misses_is_reported_by_the_other() {
        let mut f = Fusion::default();
        let mut a = vec![det(2, 30.0, 0.0)];
        f.fuse(&mut a, &[det(1, 40.0, 9.0), det(2, 30.1, 0.0)], true);
        assert_eq!(a.len(), 2);
        assert_eq!(a[1].track, 1);
    }

    #[test]
    fn a_one_slot_phantom_of_one_channel_is_not_fused_in() {
        for confirm in [true, false] {
            let mut f = Fusion::default();
            let mut fused = 0;
            for t in 0..6u16 {
                let d = 60.0 - f32::from(t);
                // a new phantom track on the primary in every slot, beside the real car
                let mut a = vec![det(1, d, 10.0), det(100 + t, 20.0, 10.0)];
                f.fuse(&mut a, &[det(1, d + 0.1, 10.0)], confirm);
                fused += a.iter().filter(|x| x.track >= 100).count();
                assert_eq!(a[0].track, 1);
            }
            // the first slot takes every track; after it, a phantom only without confirmation
            assert_eq!(fused, if confirm { 1 } else { 6 }, "confirm {confirm}");
        }
    }

    #[test]
    fn a_car_only_one_channel_sees_counts_from_its_second_slot() {
        for only in [Channel::Primary, Channel::Secondary] {
            let mut f = Fusion::default();
            let mut a = vec![det(2, 30.0, 0.0)];
            f.fuse(&mut a, &[det(2, 30.1, 0.0)], true);
            let mut counted = Vec::new();
            for t in 0..4 {
                let car = det(1, 190.0 - 10.0 * t as f32, 10.0);
                let (mut a, b) = match only {
                    Channel::Primary => (vec![det(2, 30.0, 0.0), car], vec![det(2, 30.1, 0.0)]),
                    Channel::Secondary => (vec![det(2, 30.0, 0.0)], vec![det(2, 30.1, 0.0), car]),
                };
                f.fuse(&mut a, &b, true);
                counted.push(a.iter().any(|x| x.track == 1));
            }
            assert_eq!(counted, [false, true, true, true], "{only:?}");
        }
    }

    #[test]
    fn a_channel_frozen_on_an_empty_road_is_left_out_at_once() {
        for frozen in [Channel::Primary, Channel::Secondary] {
            let mut f = Fusion::default();
            for t in 0..6 {
                let live = vec![det(1, 80.0 - 10.0 * t as f32, 10.0)];
                let (mut a, b) = match frozen {
                    Channel::Primary => (vec![], live.clone()),
                    Channel::Secondary => (live.clone(), vec![]),
                };
                f.fuse(&mut a, &b, true);
                assert_eq!(a, live, "slot {t}, {frozen:?} frozen");
            }
            assert_eq!(f.frozen(), Some(frozen));
        }
    }

    #[test]
    fn a_channel_frozen_on_a_moving_car_is_left_out_before_its_reading_is_used() {
        let mut f = Fusion::default();
        let first = vec![det(1, 80.0, 10.0)];
        let mut a = first.clone();
        f.fuse(&mut a, &first, true);
        // the primary freezes; the car is now 1 m nearer
        let mut a = first.clone();
        let live = vec![det(1, 79.0, 10.0)];
        f.fuse(&mut a, &live, true);
        assert_eq!(a, live);
        assert_eq!(f.frozen(), Some(Channel::Primary));
    }

    #[test]
    fn standing_cars_do_not_freeze_a_channel() {
        let mut f = Fusion::default();
        for _ in 0..4 {
            let mut a = vec![det(1, 20.0, 0.0)];
            f.fuse(&mut a, &[det(1, 20.0, 0.0)], true);
            assert_eq!(a.len(), 1);
        }
        assert_eq!(f.frozen(), None);
    }

    #[test]
    fn both_frozen_keep_the_union() {
        let mut f = Fusion::default();
        let a0 = vec![det(1, 50.0, 10.0)];
        let b0 = vec![det(2, 60.0, 10.0)];
        for _ in 0..3 {
            let mut a = a0.clone();
            f.fuse(&mut a, &b0, true);
            assert_eq!(a.len(), 2);
        }
        assert_eq!(f.frozen(), None);
    }
}
