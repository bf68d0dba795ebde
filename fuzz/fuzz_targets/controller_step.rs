//! `Controller::step` with arbitrary sensor frames and received bytes: no panic, no hang, and
//! bounded output (acceleration within the limits, at most one frame of `MAX_FRAME` bytes, at
//! most `MAX_EVENTS` events) in every slot.
#![no_main]

use ftic_core::controller::MAX_EVENTS;
use ftic_core::junction::geometry::Turn;
use ftic_core::junction::model::InLane;
use ftic_core::{
    Arm, Controller, DetectedCar, FrontObstacle, Light, OwnMeasurement, Params, Route, SensorFrame,
    Zone, MAX_FRAME,
};
use libfuzzer_sys::arbitrary::{self, Arbitrary};
use libfuzzer_sys::fuzz_target;

#[derive(Arbitrary, Debug)]
struct Car {
    lane: u8,
    distance: f32,
    speed: f32,
    zone: u8,
    light: u8,
}

#[derive(Arbitrary, Debug)]
struct Slot {
    advance: u8,
    position: f32,
    velocity: Option<f32>,
    acceleration: Option<f32>,
    front: Option<(f32, f32)>,
    others: Vec<Car>,
    rx: Vec<Vec<u8>>,
}

#[derive(Arbitrary, Debug)]
struct Input {
    uid: u32,
    route: u8,
    slots: Vec<Slot>,
}

fuzz_target!(|input: Input| {
    // unsigned: the fuzzed bytes reach every rule (signed, a frame without a valid seal is
    // dropped unread; `properties.rs` feeds a signed controller arbitrary bytes)
    let p = Params::unsigned();
    let route = Route::from_index(usize::from(input.route) % 12).expect("12 routes");
    let Ok(mut car) = Controller::<4>::new(input.uid, route, p) else {
        return;
    };
    let mut slot = 0u32;
    for s in input.slots.iter().take(64) {
        slot = slot.wrapping_add(u32::from(s.advance % 4));
        let others: Vec<DetectedCar> = s
            .others
            .iter()
            .take(16)
            .enumerate()
            .map(|(k, c)| DetectedCar {
                track: k as u16,
                // every lane index a decoder accepts, the cross's four and twelve it lacks
                lane: InLane::new(c.lane % 16).unwrap_or(Arm::A1.in_lane()),
                distance_m: c.distance,
                speed: c.speed,
                zone: [Zone::Approaching, Zone::Inside, Zone::Exited][usize::from(c.zone % 3)],
                light: [
                    Light::Off,
                    Light::Negotiating,
                    Light::Decided,
                    Light::Crossing,
                    Light::Sd,
                    Light::SdOnly,
                ][usize::from(c.light % 6)],
                indicator: [
                    None,
                    Some(Turn::Left),
                    Some(Turn::Straight),
                    Some(Turn::Right),
                ][usize::from(c.light / 6 % 4)],
            })
            .collect();
        let frame = SensorFrame {
            own: OwnMeasurement {
                position: s.position,
                velocity: s.velocity,
                acceleration: s.acceleration,
            },
            front: s.front.map(|(gap_m, speed)| FrontObstacle { gap_m, speed }),
            others: &others,
        };
        let rx: Vec<&[u8]> = s.rx.iter().take(16).map(|b| b.as_slice()).collect();
        let out = car.step(slot, &frame, &rx);
        assert!(
            out.decision.accel.is_finite() && out.decision.accel >= -p.vehicle.brake_max && out.decision.accel <= p.vehicle.accel_max,
            "{}",
            out.decision.accel
        );
        assert!(out.tx_bytes().is_none_or(|b| b.len() <= MAX_FRAME));
        assert!(out.decision.events.len() <= MAX_EVENTS);
    }
});
