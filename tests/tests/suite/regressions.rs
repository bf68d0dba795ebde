//! Cases the sweeps found unsafe or not live during development, kept so they stay fixed.
//! Each is described in `docs/PROTOCOL.md` ("Found by the sweeps").

use ftic_host_sim::scenario::seeded::{self, Kind};
use ftic_host_sim::{run, Scenario};

fn assert_safe_and_live(s: &Scenario) {
    let (r, _) = run(s, false).unwrap();
    assert_eq!(r.collisions, 0, "{}: {:?}", s.name, r.collision_list);
    assert_eq!(r.liveness_violations, 0, "{}", s.name);
}

/// A car completed MAINCTRL while two members fell back to SD; one of them crossed in SD and the
/// V2V car ignored it as a "member" (fixed: only MAINCTRL-ordered members are trusted).
#[test]
fn member_that_fell_back_is_not_trusted() {
    assert_safe_and_live(&seeded::scenario(Kind::Rounds, 15831));
}

/// Two cars of one lane negotiated at once and two rounds agreed on different sets by lane
/// (fixed: COND2 covers the whole lane; an MSGENTER from the own lane leaves V2V).
#[test]
fn two_negotiating_cars_on_one_lane() {
    assert_safe_and_live(&seeded::scenario(Kind::Traffic(0.05), 134));
}

/// A follower on a member's lane crossed in SD and was trusted as the member (fixed: members are
/// followed by sensor track).
#[test]
fn follower_of_a_member_is_not_trusted() {
    assert_safe_and_live(&seeded::scenario(Kind::Traffic(0.05), 20));
}

/// A car at rest with a zero command crept over the line on an estimation error (fixed: hold the
/// brake at rest; the simulated car has no acceleration while held).
#[test]
fn a_waiting_car_does_not_creep_into_the_intersection() {
    assert_safe_and_live(&seeded::scenario(Kind::Traffic(0.15), 168));
    assert_safe_and_live(&seeded::scenario(Kind::Traffic(0.05), 64));
}
