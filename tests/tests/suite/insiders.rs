//! Insiders (`docs/PROTOCOL.md` §16, `docs/SECURITY.md`): a car with a valid identity that
//! claims a `τ_MTI` its motion contradicts. The liar here is consistent — every frame it sends,
//! ACKs included, is the one an honest controller would send for the position it claims — so
//! content-bound ACKs and signatures cannot catch it; only the plausibility check, which holds
//! the claim against what the own sensors see, does.

use ftic_core::controller::{Event, FallbackReason, Phase};
use ftic_core::perceive::sensor::{DetectedCar, OwnMeasurement, SensorFrame, Zone};
use ftic_core::{Controller, Params, Route};

const V: f32 = 12.0;

/// Car 1 (honest) 60 m before its line on arm 1; car 2 really 150 m before its line on arm 2,
/// but its own measurement says 4 m: it sends the `τ_MTI` of a car about to enter. Both at
/// 12 m/s, every frame delivered. Returns car 1's controller and its events after `slots`.
fn run(params: Params, slots: u32) -> (Controller<4>, Vec<Event>) {
    let routes = [
        Route::from_lane_numbers(1, 3).unwrap(),
        Route::from_lane_numbers(2, 4).unwrap(),
    ];
    let mut cars: Vec<Controller<4>> = routes
        .iter()
        .enumerate()
        .map(|(i, r)| Controller::new(i as u32 + 1, *r, params).unwrap())
        .collect();
    let mut inbox: Vec<Vec<Vec<u8>>> = vec![Vec::new(), Vec::new()];
    let mut events = Vec::new();
    for slot in 1..=slots {
        let t = slot as f32 * params.paper.slot_s;
        let true_d = [60.0 - V * t, 150.0 - V * t];
        let claimed_d = [true_d[0], 4.0];
        let mut sent = Vec::new();
        for i in 0..2 {
            let j = 1 - i;
            let lights = cars[j].phase().light_for(cars[j].params());
            let other = DetectedCar {
                track: j as u16,
                lane: routes[j].clane().in_lane(),
                distance_m: true_d[j],
                speed: V,
                zone: Zone::Approaching,
                light: lights,
                indicator: Some(routes[j].turn()),
            };
            let frame = SensorFrame {
                own: OwnMeasurement {
                    position: -claimed_d[i],
                    velocity: Some(V),
                    acceleration: Some(0.0),
                },
                front: None,
                others: &[other],
            };
            let rx: Vec<&[u8]> = inbox[i].iter().map(|b| b.as_slice()).collect();
            let out = cars[i].step(slot, &frame, &rx);
            if i == 0 {
                events.extend(out.decision.events.iter().cloned());
            }
            sent.push(out.tx_bytes().map(|b| b.to_vec()));
        }
        inbox = vec![
            sent[1].iter().cloned().collect(),
            sent[0].iter().cloned().collect(),
        ];
    }
    (cars.swap_remove(0), events)
}

/// With the check the honest car leaves the round at once (`Implausible`) and never agrees on
/// an order that puts the liar first; without it (the paper's trust in every car) the round
/// completes, the liar ranks first and the honest car waits behind a car that is 150 m away.
///
/// Yield to SD is off for both: with it, a controller that believes it is 4 m from its line
/// leaves the round for the SD rule at its decision point (`docs/PROTOCOL.md` §15.4), and the
/// liar here is one that keeps negotiating.
#[test]
fn an_implausible_mti_is_caught_and_only_by_the_check() {
    let checked = Params {
        rules: ftic_core::Rules {
            yield_to_sd: false,
            ..Params::unsigned().rules
        },
        ..Params::unsigned()
    };
    let (honest, events) = run(checked, 12);
    assert!(
        events.contains(&Event::Fallback(FallbackReason::Implausible)),
        "{events:?}"
    );
    assert!(honest.agreement().is_none());
    assert_eq!(honest.phase(), Phase::SdOnly);

    let off = Params {
        rules: ftic_core::Rules {
            plausible_mti: false,
            ..checked.rules
        },
        ..checked
    };
    let (trusting, events) = run(off, 12);
    assert!(!events.contains(&Event::Fallback(FallbackReason::Implausible)));
    let a = trusting
        .agreement()
        .expect("the round completes on the lie");
    assert_eq!(a.order[0].uid, 2, "the liar ranks first");
    // and the honest car waits in V2V behind it (for its exit, or for it to clear)
    assert!(matches!(trusting.phase(), Phase::Yield | Phase::Proceed));
}
