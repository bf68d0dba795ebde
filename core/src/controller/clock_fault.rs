//! What a slot index the clock cannot be trusted on is ([`super::clock`], `docs/PROTOCOL.md` §11).

use serde::{Deserialize, Serialize};

/// A slot index the clock cannot be trusted on.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[cfg_attr(feature = "defmt", derive(defmt::Format))]
pub enum ClockFault {
    /// The same index as the last step.
    Repeat,
    /// An index this many slots before the last one.
    Back(u32),
    /// An index this many slots after the next one (more than [`super::clock::MAX_SLOT_GAP`]).
    Jump(u32),
}
