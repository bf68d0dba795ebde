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

/// The fusion's memory: the channels' last lists and the channel found frozen, if any.
#[derive(Clone, Debug, Default)]
pub struct Fusion {
    last: [Vec<DetectedCar>; 2],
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

    /// Fuses this slot's `primary` and `secondary` lists into `primary`.
    pub fn fuse(&mut self, primary: &mut Vec<DetectedCar>, secondary: &[DetectedCar]) {
        if self.frozen.is_none() {
            self.frozen = self.find_frozen(primary, secondary);
        }
        self.last[0].clone_from(primary);
        self.last[1].clear();
        self.last[1].extend_from_slice(secondary);
        match self.frozen {
            Some(Channel::Primary) => {
                primary.clear();
                primary.extend_from_slice(secondary);
            }
            Some(Channel::Secondary) => {}
            None => {
                for p in primary.iter_mut() {
                    // an indicator counts only where both channels read it alike
                    let other = secondary.iter().find(|s| s.track == p.track);
                    if other.is_some_and(|s| s.indicator != p.indicator) {
                        p.indicator = None;
                    }
                }
                let extra: Vec<DetectedCar> = secondary
                    .iter()
                    .filter(|s| primary.iter().all(|p| p.track != s.track))
                    .copied()
                    .collect();
                primary.extend(extra);
            }
        }
    }

    /// The channel that repeats while some car of the two moves, unless both do.
    fn find_frozen(&self, primary: &[DetectedCar], secondary: &[DetectedCar]) -> Option<Channel> {
        let repeats = [
            primary == self.last[0].as_slice(),
            secondary == self.last[1].as_slice(),
        ];
        let moves = [moving(primary), moving(secondary)];
        // a moving car in a list that changed is live evidence against a list that did not
        let live = [!repeats[0] && moves[0], !repeats[1] && moves[1]];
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
            f.fuse(&mut a, &b);
            assert_eq!(a, want);
        }
        assert_eq!(f.frozen(), None);
    }

    #[test]
    fn a_car_one_channel_misses_is_reported_by_the_other() {
        let mut f = Fusion::default();
        let mut a = vec![det(2, 30.0, 0.0)];
        f.fuse(&mut a, &[det(1, 40.0, 9.0), det(2, 30.1, 0.0)]);
        assert_eq!(a.len(), 2);
        assert_eq!(a[1].track, 1);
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
                f.fuse(&mut a, &b);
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
        f.fuse(&mut a, &first);
        // the primary freezes; the car is now 1 m nearer
        let mut a = first.clone();
        let live = vec![det(1, 79.0, 10.0)];
        f.fuse(&mut a, &live);
        assert_eq!(a, live);
        assert_eq!(f.frozen(), Some(Channel::Primary));
    }

    #[test]
    fn standing_cars_do_not_freeze_a_channel() {
        let mut f = Fusion::default();
        for _ in 0..4 {
            let mut a = vec![det(1, 20.0, 0.0)];
            f.fuse(&mut a, &[det(1, 20.0, 0.0)]);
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
            f.fuse(&mut a, &b0);
            assert_eq!(a.len(), 2);
        }
        assert_eq!(f.frozen(), None);
    }
}
