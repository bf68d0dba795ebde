//! criterion benchmarks: `Controller::step` per stage and capacity (the fixtures of
//! `ftic_core::ecu::fixture`, which the firmware measures too), on the paper's cross and on the
//! largest junction of the set, frame encode/decode, P-256 sign and
//! verify of a frame, one estimator update, simulator throughput (car-slots per second) on one core and all cores,
//! and Monte Carlo ENTER rounds per second. Figures and method: docs/PERFORMANCE.md.
#![allow(missing_docs)] // criterion_group! generates an undocumented function

use criterion::{criterion_group, criterion_main, BatchSize, BenchmarkId, Criterion, Throughput};
use ftic_core::alg::estimator::Kalman;
use ftic_core::ecu::fixture::{self, Stage};
use ftic_core::wire::message::HeldDigest;
use ftic_core::{Arm, Frame, MsgAck, Params};
use ftic_host_sim::report::analysis::Model;
use ftic_host_sim::report::progress::Silent;
use ftic_host_sim::scenario::seeded;
use ftic_host_sim::{report::montecarlo, report::sweep, Scenario, World};
use std::hint::black_box;

fn bench_stage<const MAX: usize>(
    g: &mut criterion::BenchmarkGroup<'_, criterion::measurement::WallTime>,
    stage: Stage,
) {
    let p = fixture::prepare::<MAX>(stage).unwrap();
    g.bench_function(BenchmarkId::new(stage.name(), MAX), |b| {
        b.iter_batched_ref(
            || p.controller.clone(),
            |c| black_box(p.step(c)),
            BatchSize::SmallInput,
        )
    });
}

fn step(c: &mut Criterion) {
    let mut g = c.benchmark_group("step");
    for stage in Stage::ALL {
        bench_stage::<2>(&mut g, stage);
        bench_stage::<4>(&mut g, stage);
        bench_stage::<8>(&mut g, stage);
    }
    g.finish();
}

/// `Controller::step` per stage and capacity on the largest junction of the set (`five`: five
/// arms, 20 movements, 64 zones; the own car on the first movement that conflicts with its
/// competitors', competitors on three other lanes), beside the cross's `step` group in the
/// same run.
fn step_on_five(c: &mut Criterion) {
    let Some(Ok(five)) = ftic_host_sim::junction::builtin("five") else {
        panic!("the built-in junction five does not load");
    };
    let j = &five.junction;
    // the first movement whose EXIT stage waits: its competitors' movements conflict with it
    let waits = |m| {
        fixture::prepare_on_junction::<4>(j, m, Stage::Exit)
            .is_some_and(|p| p.controller.phase() == ftic_core::Phase::Yield)
    };
    let Some(own) = j.movement_ids().find(|&m| waits(m)) else {
        panic!("no movement of five waits in the EXIT fixture");
    };
    let mut g = c.benchmark_group("step on five");
    for stage in Stage::ALL {
        bench_on::<2>(&mut g, j, own, stage);
        bench_on::<4>(&mut g, j, own, stage);
        bench_on::<8>(&mut g, j, own, stage);
    }
    g.finish();
}

fn bench_on<const MAX: usize>(
    g: &mut criterion::BenchmarkGroup<'_, criterion::measurement::WallTime>,
    j: &ftic_core::junction::model::Junction,
    own: ftic_core::junction::model::MovementId,
    stage: Stage,
) {
    let Some(p) = fixture::prepare_on_junction::<MAX>(j, own, stage) else {
        panic!("the fixture of {} does not prepare on five", stage.name());
    };
    if stage == Stage::Exit {
        // the measured step is the yielding car's wait for the exits
        assert_eq!(
            p.controller.phase(),
            ftic_core::Phase::Yield,
            "EXIT on five"
        );
    }
    g.bench_function(BenchmarkId::new(stage.name(), MAX), |b| {
        b.iter_batched_ref(
            || p.controller.clone(),
            |c| black_box(p.step(c)),
            BatchSize::SmallInput,
        )
    });
}

/// Competitor 0's `MSGENTER` frame, and that frame with its `MSGACK` (held: its own
/// `MSGENTER`) added: the two-message frame the frame and signature benchmarks use.
fn enter_and_ack() -> (Frame, Frame) {
    let f = Frame::decode(&fixture::enter_frame(0, 3.0, 1)).unwrap();
    let digest = HeldDigest::of(f.enter.iter());
    let held = ftic_core::junction::cross::lanes_of(&[Arm::A2]);
    let both = Frame::new(
        f.sender,
        1,
        f.enter,
        Some(MsgAck::new(f.sender, held, digest)),
    );
    (f, both)
}

fn frames(c: &mut Criterion) {
    let (f, both) = enter_and_ack();
    let bytes = both.encode_vec().unwrap();
    c.bench_function("frame/encode", |b| {
        b.iter(|| black_box(black_box(&both).encode_vec()))
    });
    c.bench_function("frame/decode", |b| {
        b.iter(|| black_box(Frame::decode(black_box(&bytes))))
    });
    c.bench_function("held_digest/4", |b| {
        let four: Vec<_> = (1..3)
            .filter_map(|k| Frame::decode(&fixture::enter_frame(k, 3.0, 1)).ok()?.enter)
            .chain(f.enter)
            .collect();
        b.iter(|| black_box(HeldDigest::of(black_box(&four).iter())))
    });
}

/// Signed frames: one ECDSA P-256 signature and one verification over a two-message frame
/// (RustCrypto `p256`, RFC 6979), the costs a signed slot adds to `step` (docs/PERFORMANCE.md).
fn crypto(c: &mut Criterion) {
    use ftic_core::wire::auth::{frame_tbs, Authenticator};
    let (f, both) = enter_and_ack();
    let pki = ftic_host_sim::security::keys::Pki::new(1, [f.sender, 99]).unwrap();
    let tbs = frame_tbs(&both);
    let sig = pki.auth(f.sender, 0).unwrap().sign(tbs.as_bytes()).unwrap();
    c.bench_function("p256/sign", |b| {
        let mut a = pki.auth(f.sender, 0).unwrap();
        b.iter(|| black_box(a.sign(black_box(tbs.as_bytes()))))
    });
    c.bench_function("p256/verify", |b| {
        let mut a = pki.auth(99, 0).unwrap();
        b.iter(|| black_box(a.verify(f.sender, black_box(tbs.as_bytes()), &sig)))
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
    // the simulator's own work, unsigned: signed frames give the same runs and add the P-256
    // costs measured above (docs/PERFORMANCE.md)
    let faults = seeded::Faults {
        signed: Some(false),
        ..seeded::Faults::NONE
    };
    // one run of the 4-car crossroads: car-slots = slots × cars on the road
    let mut s = Scenario::builtin("crossroads").unwrap();
    s.params.signed_frames = Some(false);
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
            sweep::run_one(seeded::Kind::Rounds, &faults, seed).slots as u64
                * sweep::run_one(seeded::Kind::Rounds, &faults, seed).cars as u64
        })
        .sum();
    g.throughput(Throughput::Elements(rounds));
    let one = rayon::ThreadPoolBuilder::new()
        .num_threads(1)
        .build()
        .unwrap();
    g.sample_size(10);
    let sweep64 = || sweep::sweep(seeded::Kind::Rounds, &faults, 1, 64, None, &Silent);
    g.bench_function("sweep 64/1 core", |b| {
        b.iter(|| one.install(|| black_box(sweep64())))
    });
    g.bench_function("sweep 64/all cores", |b| b.iter(|| black_box(sweep64())));
    g.finish();
}

fn monte_carlo(c: &mut Criterion) {
    let mut g = c.benchmark_group("monte carlo");
    let n = 100_000u64;
    g.throughput(Throughput::Elements(n));
    g.sample_size(10);
    g.bench_function("ENTER rounds, harsh 400 m, xi 0.9, F 30", |b| {
        b.iter(|| {
            black_box(montecarlo::run_every_round(
                ftic_host_sim::air::radio::pdr(0.0013, 400.0),
                Model::Correlated(0.9),
                // unsigned, as `ftic-sim paper` runs its Monte Carlo
                Params::unsigned(),
                n,
                1,
            ))
        })
    });
    g.finish();
}

criterion_group!(
    benches,
    step,
    step_on_five,
    frames,
    crypto,
    estimator,
    simulator,
    monte_carlo
);
criterion_main!(benches);
