//! Synthetic per-step costs for 2 and 8 competitor capacity: a round with as many competitors
//! as the geometry allows (3) plus frames from non-competing cars up to the capacity, the step
//! in which all `MSGENTER`s arrive (ENTER), the step in which all `MSGACK`s arrive (ACK →
//! MAINCTRL), and an SD step. The same setup as the host's criterion benchmarks.

use crate::time_driver;
use ftic_core::geometry::Turn;
use ftic_core::message::LaneSet;
use ftic_core::{
    Arm, Controller, DetectedCar, Frame, Light, MsgAck, MsgEnter, OwnMeasurement, Params, Route,
    SensorFrame, Zone, MAX_FRAME,
};

const ARMS: [Arm; 3] = [Arm::A2, Arm::A3, Arm::A4];
type Bytes = heapless::Vec<u8, MAX_FRAME>;

fn own(slot: u32) -> OwnMeasurement {
    OwnMeasurement {
        position: -140.0 + 1.2 * slot as f32,
        velocity: Some(12.0),
        acceleration: Some(0.0),
    }
}

fn others(n: usize, light: Light) -> heapless::Vec<DetectedCar, 3> {
    (0..n.min(3))
        .map(|k| DetectedCar {
            track: k as u16,
            arm: ARMS[k],
            distance_m: 150.0 + k as f32,
            speed: 12.0,
            zone: Zone::Approaching,
            light,
        })
        .collect()
}

fn enter(k: usize) -> Bytes {
    let uid = 10 + k as u32;
    let e = MsgEnter::new(
        uid,
        Route::with_turn(ARMS[k % 3], Turn::Straight),
        20.0 + k as f32,
    )
    .ok();
    Frame::new(uid, e, None).encode_vec().unwrap_or_default()
}

fn noise(k: usize) -> Bytes {
    let uid = 100 + k as u32;
    let e = MsgEnter::new(uid, Route::with_turn(Arm::A1, Turn::Right), 1.0).ok();
    Frame::new(uid, e, None).encode_vec().unwrap_or_default()
}

fn measure<const N: usize>(phase: u8) -> u64 {
    let Ok(route) = Route::new(Arm::A1, Arm::A3) else {
        return 0;
    };
    let Ok(mut c) = Controller::<N>::new(1, route, Params::default()) else {
        return 0;
    };
    let comp = N.min(3);
    let held = (0..comp).fold(LaneSet::single(Arm::A1), |s, k| s.with(ARMS[k]));
    let mut rx: heapless::Vec<Bytes, 8> = heapless::Vec::new();
    let d = others(comp, Light::Negotiating);
    if phase == 0 {
        let far = OwnMeasurement {
            position: -600.0,
            ..own(1)
        };
        c.step(
            1,
            &SensorFrame {
                own: far,
                front: None,
                others: &[],
            },
            &[],
        );
        let t0 = time_driver::counts();
        c.step(
            2,
            &SensorFrame {
                own: far,
                front: None,
                others: &[],
            },
            &[],
        );
        return time_driver::counts() - t0;
    }
    c.step(
        1,
        &SensorFrame {
            own: own(1),
            front: None,
            others: &d,
        },
        &[],
    );
    for k in 0..comp {
        let _ = rx.push(enter(k));
    }
    for k in 0..N.saturating_sub(3) {
        let _ = rx.push(noise(k));
    }
    let refs: heapless::Vec<&[u8], 8> = rx.iter().map(|b| b.as_slice()).collect();
    let t0 = time_driver::counts();
    c.step(
        2,
        &SensorFrame {
            own: own(2),
            front: None,
            others: &d,
        },
        &refs,
    );
    let enter_cost = time_driver::counts() - t0;
    if phase == 1 {
        return enter_cost;
    }
    let acks: heapless::Vec<Bytes, 8> = (0..comp)
        .map(|k| {
            Frame::new(10 + k as u32, None, Some(MsgAck::new(10 + k as u32, held)))
                .encode_vec()
                .unwrap_or_default()
        })
        .collect();
    let refs: heapless::Vec<&[u8], 8> = acks.iter().map(|b| b.as_slice()).collect();
    let t0 = time_driver::counts();
    c.step(
        3,
        &SensorFrame {
            own: own(3),
            front: None,
            others: &d,
        },
        &refs,
    );
    time_driver::counts() - t0
}

/// Logs the costs in instructions (valid under `-icount shift=0`).
pub fn report(ns_per_count: u64) {
    for (name, phase) in [("SD", 0u8), ("ENTER", 1), ("ACK", 2)] {
        defmt::info!(
            "step {} cost: 2 peers {} instructions, 8 peers {} instructions (±{} at -icount shift=0)",
            name,
            measure::<2>(phase) * ns_per_count,
            measure::<8>(phase) * ns_per_count,
            ns_per_count
        );
    }
}
