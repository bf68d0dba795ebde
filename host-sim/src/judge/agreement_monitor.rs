//! The agreement oracle of the simulator: two cars that concluded the same round must hold the
//! same agreement (the agreement property, `docs/PROTOCOL.md` §2.1).
//!
//! Rounds have no identifier, so "the same round" is read off the contents: car `x`'s agreement
//! and car `y`'s agreement name each other (by UID), and at least one of them holds the other
//! car's own `MSGENTER` exactly as that car holds it. An own `MSGENTER` belongs to one round of
//! its car (its `τ_MTI` is that round's estimate), so a later round of the same pair is not
//! compared with an earlier one; a forged `MSGENTER` at one car is caught, because the other car
//! holds the genuine own one.

use ftic_core::alg::mainctrl::Agreement;
use ftic_core::MsgEnter;

/// The latest agreement of every car, and the disagreements found so far.
#[derive(Clone, Debug, Default)]
pub struct AgreementMonitor {
    latest: Vec<Option<(u32, Agreement)>>,
    /// Pairs of cars found to have concluded one round on different agreements.
    pub disagreements: usize,
}

fn entry(a: &Agreement, uid: u32) -> Option<&MsgEnter> {
    a.order.iter().find(|m| m.uid == uid)
}

impl AgreementMonitor {
    /// A monitor for `cars` cars.
    pub fn new(cars: usize) -> AgreementMonitor {
        AgreementMonitor {
            latest: vec![None; cars],
            disagreements: 0,
        }
    }

    /// Car `i` (UID `uid`) concluded a round with agreement `a`: compare it with every other
    /// car's latest agreement of the same round.
    pub fn on_agreement(&mut self, i: usize, uid: u32, a: &Agreement) {
        for (j, other) in self.latest.iter().enumerate() {
            let Some((vid, b)) = other.as_ref().filter(|_| j != i) else {
                continue;
            };
            let (Some(x_in_b), Some(y_in_a)) = (entry(b, uid), entry(a, *vid)) else {
                continue;
            };
            let same_round = entry(a, uid) == Some(x_in_b) || entry(b, *vid) == Some(y_in_a);
            if same_round && a != b {
                self.disagreements += 1;
            }
        }
        if let Some(slot) = self.latest.get_mut(i) {
            *slot = Some((uid, a.clone()));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use ftic_core::junction::geometry::Turn;
    use ftic_core::junction::view::JunctionView;
    use ftic_core::{Arm, Route};

    fn m(uid: u32, arm: Arm, tau: f32) -> MsgEnter {
        MsgEnter::new(
            uid,
            ftic_core::junction::cross::ids(Route::with_turn(arm, Turn::Straight)),
            ftic_core::junction::cross::default_digest(),
            tau,
        )
        .unwrap()
    }

    #[test]
    fn one_round_on_two_contents_is_a_disagreement_and_later_rounds_are_not() {
        let view = &JunctionView::cross(Route::with_turn(Arm::A1, Turn::Straight), 3.5);
        let (x, y) = (m(1, Arm::A1, 3.0), m(2, Arm::A2, 4.0));
        let genuine = Agreement::new(view, [x, y].into_iter(), 2.5);
        let forged = Agreement::new(view, [x, m(2, Arm::A2, 9.0)].into_iter(), 2.5);
        let mut mon = AgreementMonitor::new(2);
        mon.on_agreement(1, 2, &genuine);
        mon.on_agreement(0, 1, &genuine);
        assert_eq!(mon.disagreements, 0);
        // car 1 concludes on a forged MSGENTER of car 2: car 2 holds car 1's own one
        mon.on_agreement(0, 1, &forged);
        assert_eq!(mon.disagreements, 1);
        // a later round of both, with new estimates, is not compared with the old one
        let mut mon = AgreementMonitor::new(2);
        mon.on_agreement(1, 2, &genuine);
        let later = Agreement::new(
            view,
            [m(1, Arm::A1, 1.0), m(2, Arm::A2, 1.5)].into_iter(),
            2.5,
        );
        mon.on_agreement(0, 1, &later);
        assert_eq!(mon.disagreements, 0);
    }
}
