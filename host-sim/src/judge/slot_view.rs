//! What the monitor reads of one slot ([`crate::judge::monitor`], [`crate::judge::pair_checks`]).

use crate::car::motion::SlotMotion;
use crate::car::vehicle::Vehicle;
use crate::junction::plane::Plane;
use ftic_core::controller::Phase;
use ftic_core::junction::model::Junction;

/// What the monitor reads of one slot: the cars on the road and, per car, its state at the
/// slot's end, how it moved during the slot and its controller's phase (indexed alike; entries of
/// cars off the road are not read).
#[derive(Clone, Copy, Debug)]
pub struct SlotView<'a> {
    /// True state after the slot's motion.
    pub cars: &'a [Vehicle],
    /// The motion during the slot.
    pub motion: &'a [SlotMotion],
    /// The indices of the cars on the road, ascending.
    pub on_road: &'a [usize],
    /// Controller phase (a car without V2V reports [`Phase::SdOnly`]).
    pub phases: &'a [Phase],
    /// The junction the cars drive through (their zones).
    pub junction: &'a Junction,
    /// Its movements in the plane (the cars' bodies).
    pub plane: &'a Plane,
}
