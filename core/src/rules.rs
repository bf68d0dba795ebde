//! The rules of ours: every departure from the paper is one switch of [`Rules`], on by default
//! ([`Rules::DEFAULT`]) and off in the paper's model ([`Rules::PAPER`]).
//!
//! The list lives in one place, [`with_rules!`](crate::with_rules): adding a rule is one entry
//! there (its field, its [`Rule`] name and the rule it needs, if any); [`Rules`], [`Rule`] and
//! the simulator's scenario overrides are generated from it. A rule that works only on top of
//! another ([`Rule::requires`]) makes a [`Rules`] with it on and the other off invalid
//! ([`Rules::validate`]): such a switch would silently do nothing.

use core::fmt;
use serde::{Deserialize, Serialize};

/// Calls `$callback!` with the list of rules: for each, its doc comment, its field in
/// [`Rules`], its [`Rule`] variant and, after `requires`, the variant of the rule it needs.
/// The one place to add a rule. Tokens after the callback's name are passed on before the list
/// (so that a callback can take this list and another).
#[macro_export]
macro_rules! with_rules {
    ($callback:ident $($pass:tt)*) => {
        $callback! {
            $($pass)*
            /// Keep sending the `MSGACK` for `F + 1` slots after MAINCTRL (ours,
            /// docs/PROTOCOL.md §2.2); off is Alg. 2a exactly as the paper writes it.
            ack_linger: AckLinger,
            /// Mixed traffic (ours, `crate::mixed`): connected cars show `Light::Sd` when not
            /// competing, treat a car with its light off as one without V2V (no competitor; the
            /// arrival-gap rule) and any car that cannot stop any more as committed; with it the
            /// holding rules (`crate::holding`). Off is the paper's model, in which every car is
            /// connected.
            mixed_traffic: MixedTraffic,
            /// Sensor cross-checks (ours, `crate::track_memory`, `crate::crosscheck`): a track
            /// missed for up to `track_memory::MEMORY_SLOTS` slots (2 s) is filled in by a
            /// conservative ghost; a lane that V2V says holds a car the sensors do not show
            /// blocks commits; a frozen view blocks commits. Off is the paper's model, in which
            /// the sensors see every car.
            sensor_checks: SensorChecks,
            /// Agreement on contents (ours, `crate::held_digest`, docs/PROTOCOL.md §13): an
            /// `MSGACK` counts only if it certifies the same `MSGENTER` contents as the
            /// receiver's own (not only the same lanes), and a second, different `MSGENTER` for
            /// a lane of the round falls back to SD. Off is the paper's model, in which every
            /// frame is genuine.
            content_acks: ContentAcks,
            /// Signed frames (ours, `crate::auth`, docs/PROTOCOL.md §14): every frame carries its
            /// sender's ECDSA P-256 signature over sender, slot and contents, and a frame is
            /// acted on only if that signature verifies. Needs an `auth::Authenticator` with this
            /// car's key (`Controller::step_with`); without one (`Controller::step`) the car
            /// stays in SD, the safe side. On by default (docs/SECURITY.md: unsigned, a forged
            /// `MSGACK` can break agreement); off is the paper's model, in which every frame is
            /// genuine, and what a driver without keys must set.
            signed_frames: SignedFrames,
            /// Route-aware SD (ours, docs/PROTOCOL.md §15): a connected car's indicator shows
            /// its turn (`DetectedCar::indicator`); the SD rule ignores a car whose signalled
            /// route does not conflict with the own route, and lets a car past one inside once
            /// its rear has left their collision area. Off is the paper's model, in which SD
            /// treats the whole intersection as one critical section.
            route_aware_sd: RouteAwareSd,
            /// A light for "out of V2V for good" (ours, docs/PROTOCOL.md §15): a car that fell
            /// back to SD shows `Light::SdOnly`, and a round that counts it as a competitor
            /// falls back at once instead of waiting `F + 1` slots for an `MSGENTER` it will
            /// never send. Needs mixed traffic (the light is one of its lights). Off is the
            /// paper's model.
            sd_only_light: SdOnlyLight requires MixedTraffic,
            /// The plausibility check of a peer's `τ_MTI` (ours, docs/PROTOCOL.md §16,
            /// `crate::plausibility`): an `MSGENTER` whose `τ_MTI` the car the sensors see on
            /// its lane cannot achieve makes the car leave the round
            /// (`FallbackReason::Implausible`). Off is the paper's model, in which every car is
            /// honest.
            plausible_mti: PlausibleMti,
            /// Timed clearance (ours, docs/PROTOCOL.md §15.3, `crate::timed_clearance`): a car
            /// may commit while a committed connected car is still in their collision area if
            /// that car surely leaves it before the own car can reach it. Needs route-aware SD
            /// (the collision area of two routes is its notion). Off is the paper's model, in
            /// which a car waits until the other's rear has left.
            timed_clearance: TimedClearance requires RouteAwareSd,
            /// Yield to SD (ours, docs/PROTOCOL.md §15.4): a car that a round gives no priority
            /// falls back to SD at once (`FallbackReason::Yielded`) and crosses by the SD rule,
            /// instead of waiting for an exit (Alg. 2b) and competing in a new round. Off is the
            /// paper's model.
            yield_to_sd: YieldToSd,
            /// Car following along the whole path (ours, docs/PROTOCOL.md §17,
            /// `crate::own_path`): a car follows the cars ahead on its own path inside the
            /// intersection and out of it too, brakes fully below the safe gap, and commits only
            /// when every car that may be ahead on its path is at least the safe gap ahead (and
            /// a car of its own arm ahead before the line has committed). Off is the paper's
            /// model, in which COND2 follows the car ahead on the own lane only and the own
            /// arm's cars inside are left to it.
            path_following: PathFollowing,
            /// Follow in order (ours, docs/PROTOCOL.md §18, `crate::mainctrl`): MAINCTRL lets a
            /// member proceed behind every earlier conflicting member of the round, however close
            /// their `τ_MTI`, instead of making it wait for an exit and a new round; the order
            /// guard (`crate::guard::member_cleared`) keeps it before its line until each of them
            /// has committed and left, or surely leaves, their collision area. Off is the paper's
            /// model: a conflicting member within `τ_TH` of an earlier proceeding one waits.
            follow_in_order: FollowInOrder,
            /// Confirmed tracks (ours, docs/PROTOCOL.md §12, `crate::track_memory`): the track
            /// memory fills in only a track the sensors have reported in two slots within its
            /// 2 s (or in the memory's first slot), so a one-slot phantom blocks in its own slot
            /// and is not held for 2 s. Needs the sensor checks (the memory is one of them).
            /// Off: every track reported once is filled in.
            confirmed_tracks: ConfirmedTracks requires SensorChecks,
        }
    };
}

macro_rules! define_rules {
    ($( $(#[$doc:meta])* $field:ident : $variant:ident $(requires $needs:ident)? ),* $(,)?) => {
        /// The switches of the rules of ours (every departure from the paper); see
        /// [`with_rules!`](crate::with_rules) for what each does.
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
        #[cfg_attr(feature = "defmt", derive(defmt::Format))]
        pub struct Rules {
            $( $(#[$doc])* pub $field: bool, )*
        }

        /// One rule of [`Rules`], by name.
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
        #[cfg_attr(feature = "defmt", derive(defmt::Format))]
        pub enum Rule {
            $( $(#[$doc])* $variant, )*
        }

        impl Rules {
            /// Every rule on: the defaults.
            pub const DEFAULT: Rules = Rules { $( $field: true, )* };
            /// Every rule off: the paper's model.
            pub const PAPER: Rules = Rules { $( $field: false, )* };

            /// Whether `rule` is on.
            pub fn get(&self, rule: Rule) -> bool {
                match rule { $( Rule::$variant => self.$field, )* }
            }

            /// Switches `rule` on or off (and nothing else: see [`Rules::without`]).
            pub fn set(&mut self, rule: Rule, on: bool) {
                match rule { $( Rule::$variant => self.$field = on, )* }
            }
        }

        impl Rule {
            /// Every rule, in the order of [`Rules`]' fields.
            pub const ALL: [Rule; [$(stringify!($field)),*].len()] = [$( Rule::$variant, )*];

            /// Its field's name (the key in a scenario's `[params]`).
            pub fn name(self) -> &'static str {
                match self { $( Rule::$variant => stringify!($field), )* }
            }

            /// The rule it works on top of, if any: on without it, it would do nothing.
            pub fn requires(self) -> Option<Rule> {
                match self { $( Rule::$variant => None $( .or(Some(Rule::$needs)) )?, )* }
            }
        }
    };
}

with_rules!(define_rules);

/// Why a [`Rules`] is rejected: a rule is on, the rule it needs is off.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub struct RulesError {
    /// The rule that is on.
    pub rule: Rule,
    /// The rule it needs, which is off.
    pub needs: Rule,
}

impl fmt::Display for RulesError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "rule `{}` needs rule `{}`, which is off",
            self.rule.name(),
            self.needs.name()
        )
    }
}

impl core::error::Error for RulesError {}

impl Default for Rules {
    fn default() -> Self {
        Rules::DEFAULT
    }
}

impl Rules {
    /// These rules with `rule` off, and every rule that needs it (directly or not) off too.
    pub fn without(mut self, rule: Rule) -> Rules {
        self.set(rule, false);
        for r in Rule::ALL {
            if self.needs_off(r) {
                self.set(r, false);
            }
        }
        self
    }

    /// True if `rule` needs (directly or not) a rule that is off.
    fn needs_off(&self, rule: Rule) -> bool {
        let mut needs = rule.requires();
        // a chain of requirements is at most as long as the list
        for _ in Rule::ALL {
            match needs {
                Some(n) if !self.get(n) => return true,
                Some(n) => needs = n.requires(),
                None => return false,
            }
        }
        false
    }

    /// `Err` if a rule is on and a rule it needs is off.
    pub fn validate(&self) -> Result<(), RulesError> {
        for rule in Rule::ALL {
            if let Some(needs) = rule.requires() {
                if self.get(rule) && !self.get(needs) {
                    return Err(RulesError { rule, needs });
                }
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_defaults_and_the_paper_are_valid() {
        assert_eq!(Rules::DEFAULT.validate(), Ok(()));
        assert_eq!(Rules::PAPER.validate(), Ok(()));
    }

    #[test]
    fn the_sd_only_light_needs_mixed_traffic() {
        let r = Rules {
            mixed_traffic: false,
            ..Rules::DEFAULT
        };
        assert_eq!(
            r.validate(),
            Err(RulesError {
                rule: Rule::SdOnlyLight,
                needs: Rule::MixedTraffic
            })
        );
        let off = Rules::DEFAULT.without(Rule::MixedTraffic);
        assert!(!off.sd_only_light && off.validate().is_ok());
    }

    #[test]
    fn timed_clearance_needs_route_aware_sd() {
        let r = Rules {
            route_aware_sd: false,
            ..Rules::DEFAULT
        };
        assert_eq!(
            r.validate(),
            Err(RulesError {
                rule: Rule::TimedClearance,
                needs: Rule::RouteAwareSd
            })
        );
        let off = Rules::DEFAULT.without(Rule::RouteAwareSd);
        assert!(!off.timed_clearance && off.validate().is_ok());
    }

    #[test]
    fn every_rule_is_named_and_set_alone() {
        for rule in Rule::ALL {
            let mut r = Rules::PAPER;
            r.set(rule, true);
            assert!(r.get(rule));
            assert_eq!(Rule::ALL.iter().filter(|&&x| r.get(x)).count(), 1);
            assert!(!rule.name().is_empty());
            // a rule alone is valid unless it needs another
            assert_eq!(r.validate().is_ok(), rule.requires().is_none());
        }
    }
}
