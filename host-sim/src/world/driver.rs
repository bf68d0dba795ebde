//! Who drives a car of the world: the host's `ftic-core` controller, a human (a car without
//! V2V, [`crate::car::human`]), or the controller on an ECU behind the world's link
//! ([`crate::world::ecu_car`]).

use crate::car::human::Human;
use crate::world::SIM_PEERS;
use ftic_core::alg::mainctrl::Agreement;
use ftic_core::Controller;

/// Who drives one car.
#[derive(Clone, Debug)]
pub enum Driver {
    /// The `ftic-core` controller, stepped on this host.
    Host(Box<Controller<SIM_PEERS>>),
    /// A human driver: no V2V, it reads its sensors and drives ([`Human::accel`]).
    Human(Human),
    /// The controller on the ECU of [`crate::world::World::attach_ecu`]; the agreement the ECU
    /// reported in its last slot.
    Ecu(Option<Agreement>),
}

impl Driver {
    /// True for a human driver.
    pub fn is_human(&self) -> bool {
        matches!(self, Driver::Human(_))
    }

    /// The human driver, if a human drives.
    pub fn human(&self) -> Option<&Human> {
        match self {
            Driver::Human(h) => Some(h),
            _ => None,
        }
    }

    /// The last MAINCTRL agreement of the car's controller (here or on the ECU); `None` for a
    /// human.
    pub fn agreement(&self) -> Option<&Agreement> {
        match self {
            Driver::Host(ctrl) => ctrl.agreement(),
            Driver::Human(_) => None,
            Driver::Ecu(agreement) => agreement.as_ref(),
        }
    }
}
