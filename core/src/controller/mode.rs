//! Who decides a car's crossing, and why a car left V2V: the vocabulary the phases
//! ([`super::state`]) and the slot's output ([`super::output`]) share.

use serde::{Deserialize, Serialize};

/// Which system makes the crossing decision.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
#[serde(rename_all = "lowercase")]
pub enum Mode {
    /// The sensor detector (Alg. 1, SD crossing rule).
    Sd,
    /// V2V (Alg. 2a, MAINCTRL).
    V2v,
}

/// Why a car fell back to SD.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum FallbackReason {
    /// `f > F` in Alg. 2a.
    Failures,
    /// The EXIT wait passed its deadline (`docs/DESIGN.md` §3.4).
    ExitTimeout,
    /// A car with priority could not commit by its deadline (an earlier car never cleared).
    ProceedTimeout,
    /// Another car on the own lane sent an `MSGENTER`: competitors are no longer identified.
    SameLane,
    /// The slot clock repeated, stepped back or jumped ([`super::clock`]).
    Clock,
    /// Two different `MSGENTER`s arrived for one lane of the round: one of them is forged,
    /// stale or from a faulty car, and the round cannot be trusted to agree
    /// (`docs/PROTOCOL.md` §13; with [`crate::rules::Rules::content_acks`]).
    Conflict,
    /// A competitor of the round shows that it left V2V for good ([`crate::perceive::sensor::Light::SdOnly`]):
    /// the round can never complete, so leave now rather than after `F + 1` failures
    /// (`docs/PROTOCOL.md` §15; with [`crate::rules::Rules::sd_only_light`]).
    PeerLeft,
    /// A peer's `MSGENTER` claims a `τ_MTI` that the car the sensors see on its lane cannot
    /// achieve: an insider's lie or a sensor fault; the round cannot be trusted
    /// (`docs/PROTOCOL.md` §16; with [`crate::rules::Rules::plausible_mti`]).
    Implausible,
}
