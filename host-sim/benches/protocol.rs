//! criterion benchmarks: `Controller::step` per phase and capacity, frame encode/decode, one
#![allow(missing_docs)] // criterion_group! generates an undocumented function
//! estimator update, simulator throughput (car-slots per second) on one core and all cores,
//! and Monte Carlo ENTER rounds per second. Figures and method: docs/PERFORMANCE.md.

use criterion::{criterion_group, criterion_main, BatchSize, BenchmarkId, Criterion, Throughput};
use ftic_core::estimator::Kalman;
use ftic_core::message::LaneSet;
use ftic_core::{
    Arm, Controller, DetectedCar, Frame, Light, MsgAck, MsgEnter, OwnMeasurement, Params, Route,
    SensorFrame, Zone,
};
use ftic_host_sim::analysis::Model;
use ftic_host_sim::{montecarlo, sweep, Scenario, World};
use std::hint::black_box;

const ARMS: [Arm; 3] = [Arm::A2, Arm::A3, Arm::A4];

fn others(n: usize, light: Light) -> Vec<DetectedCar> {
    (0..n)
        .map(|k| DetectedCar {
            track: k as u16,
            arm: ARMS[k % 3],
            distance_m: 150.0 + k as f32,
            speed: 12.0,
            zone: Zone::Approaching,
            light,
        })
        .collect()
}

fn own(slot: u32) -> OwnMeasurement {
    OwnMeasurement {
        position: -140.0 + 1.2 * slot as f32,
        velocity: Some(12.0),
        acceleration: Some(0.0),
    }
}

fn enter_frame(k: usize, tau: f32) -> Vec<u8> {
    let uid = 10 + k as u32;
    let e = MsgEnter::new(
        uid,
        Route::with_turn(ARMS[k % 3], ftic_core::geometry::Turn::Straight),
        tau,
    )
    .unwrap();
    Frame::new(uid, Some(e), None)
        .encode_vec()
        .unwrap()
        .to_vec()
}

fn ack_frame(k: usize, held: LaneSet) -> Vec<u8> {
    let uid = 10 + k as u32;
    Frame::new(uid, None, Some(MsgAck::new(uid, held)))
        .encode_vec()
        .unwrap()
        .to_vec()
}

/// A controller with `MAX` capacity, `peers` competitors (at most 3 in this geometry), brought to
/// `phase`, and the inputs of its next step.
fn setup<const MAX: usize>(
    phase: &str,
    peers: usize,
    noise_frames: usize,
) -> (Controller<MAX>, u32, Vec<DetectedCar>, Vec<Vec<u8>>) {
    let route = Route::with_turn(Arm::A1, ftic_core::geometry::Turn::Straight);
    let mut c: Controller<MAX> = Controller::new(1, route, Params::default()).unwrap();
    let competitors = peers.min(3);
    let held = (0..competitors).fold(LaneSet::single(Arm::A1), |s, k| s.with(ARMS[k]));
    // extra frames from cars that do not compete (stress the receive path)
    let noise: Vec<Vec<u8>> = (0..noise_frames)
        .map(|k| {
            Frame::new(
                100 + k as u32,
                Some(
                    MsgEnter::new(
                        100 + k as u32,
                        Route::with_turn(Arm::A1, ftic_core::geometry::Turn::Right),
                        1.0,
                    )
                    .unwrap(),
                ),
                None,
            )
            .encode_vec()
            .unwrap()
            .to_vec()
        })
        .collect();
    let with_noise = |mut v: Vec<Vec<u8>>| {
        v.extend(noise.iter().cloned());
        v
    };
    match phase {
        "SD" => {
            // far from the intersection, others unlit beyond range: Alg. 1 every slot
            let far: Vec<DetectedCar> = others(peers.max(1), Light::Off)
                .into_iter()
                .map(|d| DetectedCar {
                    distance_m: 400.0,
                    ..d
                })
                .collect();
            let o = OwnMeasurement {
                position: -600.0,
                ..own(1)
            };
            c.step(
                1,
                &SensorFrame {
                    own: o,
                    front: None,
                    others: &far,
                },
                &[],
            );
            (c, 2, far, with_noise(Vec::new()))
        }
        "ENTER" | "ACK" => {
            let d = others(competitors, Light::Negotiating);
            c.step(
                1,
                &SensorFrame {
                    own: own(1),
                    front: None,
                    others: &d,
                },
                &[],
            );
            let enters: Vec<Vec<u8>> = (0..competitors)
                .map(|k| enter_frame(k, 20.0 + k as f32))
                .collect();
            if phase == "ENTER" {
                return (c, 2, d, with_noise(enters));
            }
            let rx: Vec<&[u8]> = enters.iter().map(|b| b.as_slice()).collect();
            c.step(
                2,
                &SensorFrame {
                    own: own(2),
                    front: None,
                    others: &d,
                },
                &rx,
            );
            let acks = (0..competitors).map(|k| ack_frame(k, held)).collect();
            (c, 3, d, with_noise(acks))
        }
        _ => {
            // EXIT: this car yields (the others have smaller MTIs) and waits for them
            let d = others(competitors, Light::Negotiating);
            c.step(
                1,
                &SensorFrame {
                    own: own(1),
                    front: None,
                    others: &d,
                },
                &[],
            );
            let enters: Vec<Vec<u8>> = (0..competitors)
                .map(|k| enter_frame(k, 11.0 + 0.1 * k as f32))
                .collect();
            let rx: Vec<&[u8]> = enters.iter().map(|b| b.as_slice()).collect();
            c.step(
                2,
                &SensorFrame {
                    own: own(2),
                    front: None,
                    others: &d,
                },
                &rx,
            );
            let acks: Vec<Vec<u8>> = (0..competitors).map(|k| ack_frame(k, held)).collect();
            let rx: Vec<&[u8]> = acks.iter().map(|b| b.as_slice()).collect();
            c.step(
                3,
                &SensorFrame {
                    own: own(3),
                    front: None,
                    others: &d,
                },
                &rx,
            );
            assert_eq!(c.phase(), ftic_core::Phase::Yield);
            let decided = others(competitors, Light::Decided);
            (c, 4, decided, with_noise(Vec::new()))
        }
    }
}

fn bench_phase<const MAX: usize>(
    g: &mut criterion::BenchmarkGroup<'_, criterion::measurement::WallTime>,
    phase: &str,
) {
    let noise = MAX.saturating_sub(3);
    let (c, slot, others, rx) = setup::<MAX>(phase, MAX, noise);
    g.bench_function(BenchmarkId::new(phase, MAX), |b| {
        b.iter_batched_ref(
            || c.clone(),
            |c| {
                let rx: Vec<&[u8]> = rx.iter().map(|v| v.as_slice()).collect();
                black_box(c.step(
                    slot,
                    &SensorFrame {
                        own: own(slot),
                        front: None,
                        others: &others,
                    },
                    &rx,
                ))
            },
            BatchSize::SmallInput,
        )
    });
}

fn step(c: &mut Criterion) {
    let mut g = c.benchmark_group("step");
    for phase in ["SD", "ENTER", "ACK", "EXIT"] {
        bench_phase::<2>(&mut g, phase);
        bench_phase::<4>(&mut g, phase);
        bench_phase::<8>(&mut g, phase);
    }
    g.finish();
}

fn frames(c: &mut Criterion) {
    let f = Frame::decode(&enter_frame(0, 3.0)).unwrap();
    let both = Frame::new(
        f.sender,
        f.enter,
        Some(MsgAck::new(f.sender, LaneSet::single(Arm::A2))),
    );
    let bytes = both.encode_vec().unwrap();
    c.bench_function("frame/encode", |b| {
        b.iter(|| black_box(black_box(&both).encode_vec()))
    });
    c.bench_function("frame/decode", |b| {
        b.iter(|| black_box(Frame::decode(black_box(&bytes))))
    });
}

fn estimator(c: &mut Criterion) {
    let mut kf = Kalman::new();
    kf.init(-100.0, 12.0, 0.0, 0.5, 0.1, 0.2).unwrap();
    c.bench_function("estimator/update", |b| {
        b.iter(|| {
            kf.predict(0.1, 0.5).unwrap();
            kf.update_position(black_box(-98.8), 0.5).unwrap();
            kf.update_velocity(black_box(12.0), 0.1).unwrap();
            kf.update_acceleration(black_box(0.0), 0.2).unwrap();
        })
    });
}

fn simulator(c: &mut Criterion) {
    // one run of the 4-car crossroads: car-slots = slots × cars on the road
    let s = Scenario::builtin("crossroads").unwrap();
    let mut w = World::new(&s, false).unwrap();
    let mut car_slots = 0u64;
    while w.slot < s.max_slots && !w.all_done() {
        w.step();
        car_slots += w.cars.iter().filter(|c| c.active).count() as u64;
    }
    let mut g = c.benchmark_group("simulator");
    g.throughput(Throughput::Elements(car_slots));
    g.bench_function("crossroads/1 core", |b| {
        b.iter(|| black_box(ftic_host_sim::run(&s, false).unwrap()))
    });
    // 64 random rounds over all cores vs one
    let rounds: u64 = (1..=64)
        .map(|seed| {
            sweep::run_one(sweep::Kind::Rounds, seed).slots as u64
                * sweep::run_one(sweep::Kind::Rounds, seed).cars as u64
        })
        .sum();
    g.throughput(Throughput::Elements(rounds));
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    g.sample_size(10);
    g.bench_function("sweep 64/1 core", |b| {
        b.iter(|| one.install(|| black_box(sweep::sweep(sweep::Kind::Rounds, 1, 64, None, false))))
    });
    g.bench_function("sweep 64/all cores", |b| {
        b.iter(|| black_box(sweep::sweep(sweep::Kind::Rounds, 1, 64, None, false)))
    });
    g.finish();
}

fn monte_carlo(c: &mut Criterion) {
    let mut g = c.benchmark_group("monte carlo");
    let n = 100_000u64;
    g.throughput(Throughput::Elements(n));
    g.sample_size(10);
    g.bench_function("ENTER rounds, harsh 400 m, xi 0.9, F 30", |b| {
        b.iter(|| {
            black_box(montecarlo::run(
                ftic_host_sim::radio::pdr(0.0013, 400.0),
                Model::Correlated(0.9),
                30,
                n,
                1,
            ))
        })
    });
    g.finish();
}

criterion_group!(benches, step, frames, estimator, simulator, monte_carlo);
criterion_main!(benches);
