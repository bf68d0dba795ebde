//! Holding (ours, with mixed traffic; `docs/PROTOCOL.md` §10): when a connected car standing
//! before its line *holds* a car without V2V queued behind it, and the rule that makes that true.
//!
//! The arrival-gap rule ([`crate::alg::mixed::unconnected_clear`]) need not wait for an unconnected
//! car `U` that cannot reach its line before a connected car `H` ahead of it on its lane does,
//! provided `H` does not enter while the own car `C` is committed or inside. Two rules make that
//! hold under the efficiency rules too, which let a car enter next to a committed one whose route
//! cannot conflict (route-aware SD, timed clearance, `docs/PROTOCOL.md` §15) — the human behind
//! it goes wherever it goes:
//!
//! * **release** — a connected car with an unconnected car behind it on its own arm takes no
//!   such exemption: it decides by the SD rule and the V2V guards as if every other arm
//!   conflicted ([`release_params`]), so it stays before its line while another arm's car is
//!   committed or inside, and yields by the SD rule's precedence to one within its claim distance;
//! * **precedence** — `C` counts `U` as held by `H` only if `H` would yield to `C` in that same
//!   slot: `H` is unlit (it can commit only by the SD rule, not by a V2V grant that ignores
//!   approaching cars) and `C` has the SD rule's precedence over `H` (its light was on when `H`
//!   sensed it, or its arm is lower). `C` commits at its decision point, within its claim
//!   distance in `H`'s sensors (the premise of the SD rule's argument, `docs/PROTOCOL.md` §7;
//!   a car that leaves V2V for the SD rule commits only where it surely is, §15.4). So
//!   of two connected cars with a human behind each, the one with precedence goes and the other
//!   waits for the human behind it; neither waits for the other ([`holds`]).

use crate::alg::mixed::{self, cannot_stop};
use crate::alg::sd;
use crate::junction::model::{InLane, LaneSet};
use crate::params::Params;
use crate::perceive::sensor::{DetectedCar, Light, Zone};

/// What the own car knows of itself when it judges whom a connected car holds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct OwnClaim {
    /// The own incoming lane.
    pub lane: InLane,
    /// The lanes of round members that MAINCTRL lets cross at the same time as the own car.
    pub trusted: LaneSet,
    /// The own light was on (negotiating, decided, crossing) when the others sensed it, at the
    /// start of this slot.
    pub shown_lit: bool,
}

/// True if the connected car `h` holds the cars behind it on its lane until the own car has
/// cleared: it approaches uncommitted, unlit and able to stop, on a lane the own car does not
/// trust, and by the SD rule it yields to the own car (module docs: precedence).
pub fn holds(h: &DetectedCar, own: &OwnClaim, p: &Params) -> bool {
    h.zone == Zone::Approaching
        && h.is_finite()
        && matches!(h.light, Light::Sd | Light::SdOnly)
        && !cannot_stop(h, p)
        && !own.trusted.contains(h.lane)
        && sd::precedes(own.shown_lit, own.lane, h.lane)
}

/// True if the unconnected car `c` is held: a connected car ahead of it on its lane holds it
/// ([`holds`]), so it cannot reach its line before that car does, which stays before its line
/// until the own car has left (module docs).
pub fn held(c: &DetectedCar, own: &OwnClaim, others: &[DetectedCar], p: &Params) -> bool {
    others
        .iter()
        .any(|h| h.lane == c.lane && h.distance_m < c.distance_m && holds(h, own, p))
}

/// True if an unconnected car approaches on the own arm: another car may count it as held by
/// the own car, which must then decide without the efficiency exemptions (release).
pub fn has_unconnected_follower(own: InLane, others: &[DetectedCar], p: &Params) -> bool {
    mixed::approaching_unconnected(others, p).any(|c| c.lane == own)
}

/// The rules a car that holds an unconnected follower decides by: `p` without route-aware SD
/// and timed clearance, which needs it (every other arm's car conflicts, and a committed one
/// blocks until it has left).
pub fn release_params(p: &Params) -> Params {
    Params {
        rules: p.rules.without(crate::rules::Rule::RouteAwareSd),
        ..*p
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::alg::sd::tests::car;
    use crate::junction::cross;
    use crate::junction::geometry::Arm;

    fn claim(arm: Arm, shown_lit: bool) -> OwnClaim {
        OwnClaim {
            lane: arm.in_lane(),
            trusted: LaneSet::EMPTY,
            shown_lit,
        }
    }

    #[test]
    fn only_an_unlit_car_that_yields_to_the_own_car_holds() {
        let p = Params::default();
        let h = car(Arm::A2, 1.0, 0.0, Zone::Approaching, Light::Sd);
        // A1 has precedence over A2; A3 has it only while its light is on
        assert!(holds(&h, &claim(Arm::A1, false), &p));
        assert!(!holds(&h, &claim(Arm::A3, false), &p));
        assert!(holds(&h, &claim(Arm::A3, true), &p));
        // a lit car may hold a V2V grant that ignores approaching cars; a committed one goes
        for light in [
            Light::Negotiating,
            Light::Decided,
            Light::Crossing,
            Light::Off,
        ] {
            let lit = DetectedCar { light, ..h };
            assert!(!holds(&lit, &claim(Arm::A1, true), &p), "{light:?}");
        }
        let trusted = OwnClaim {
            trusted: cross::lanes_of(&[Arm::A2]),
            ..claim(Arm::A1, true)
        };
        assert!(!holds(&h, &trusted, &p));
    }

    /// Queued behind a standing connected car that yields to us, a human cannot arrive first;
    /// not so behind a committed car, a car of a trusted lane (it may cross with us), or one
    /// with the SD rule's precedence over us.
    #[test]
    fn a_human_is_held_only_behind_a_car_that_yields_to_us() {
        let p = Params::default();
        let queued = car(Arm::A2, 8.0, 0.0, Zone::Approaching, Light::Off);
        let leader = car(Arm::A2, 1.0, 0.0, Zone::Approaching, Light::Sd);
        let own = claim(Arm::A1, false);
        assert!(!held(&queued, &own, &[queued], &p));
        assert!(held(&queued, &own, &[leader, queued], &p));
        let gone = DetectedCar {
            light: Light::Crossing,
            ..leader
        };
        assert!(!held(&queued, &own, &[gone, queued], &p));
        let trusted = OwnClaim {
            trusted: cross::lanes_of(&[Arm::A2]),
            ..own
        };
        assert!(!held(&queued, &trusted, &[leader, queued], &p));
        assert!(!held(
            &queued,
            &claim(Arm::A3, false),
            &[leader, queued],
            &p
        ));
        // a connected car behind the human holds nothing
        let behind = DetectedCar {
            distance_m: 20.0,
            ..leader
        };
        assert!(!held(&queued, &own, &[behind, queued], &p));
    }

    #[test]
    fn a_car_with_a_human_behind_decides_without_the_exemptions() {
        let p = Params::default();
        let human = car(Arm::A2, 20.0, 5.0, Zone::Approaching, Light::Off);
        assert!(has_unconnected_follower(Arm::A2.in_lane(), &[human], &p));
        assert!(!has_unconnected_follower(Arm::A1.in_lane(), &[human], &p));
        let connected = DetectedCar {
            light: Light::Sd,
            ..human
        };
        assert!(!has_unconnected_follower(
            Arm::A2.in_lane(),
            &[connected],
            &p
        ));
        let r = release_params(&p);
        assert!(!r.rules.route_aware_sd && !r.rules.timed_clearance);
        assert_eq!(
            Params {
                rules: crate::rules::Rules {
                    route_aware_sd: true,
                    timed_clearance: true,
                    ..r.rules
                },
                ..r
            },
            p
        );
    }
}
