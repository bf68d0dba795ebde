//! Property tests over random routes, arrival times, sensor noise and loss: no collision,
//! liveness, determinism (the same seed gives the same trace).

use ftic_host_sim::air::radio::{Burst, ChannelConfig, Env};
use ftic_host_sim::run;
use ftic_host_sim::scenario::{CarConfig, Scenario};
use ftic_host_sim::senses::sensors::SensorConfig;
use proptest::prelude::*;

fn channel() -> impl Strategy<Value = ChannelConfig> {
    prop_oneof![
        Just(ChannelConfig::Perfect),
        proptest::collection::vec((1u32..=4, 1u32..=30, 0u32..=25), 1..4).prop_map(|bs| {
            ChannelConfig::Bursts {
                bursts: bs
                    .into_iter()
                    .map(|(car, first_slot, len)| Burst {
                        car,
                        first_slot,
                        len,
                        from: None,
                    })
                    .collect(),
            }
        }),
        prop_oneof![Just(Env::Open), Just(Env::Harsh)].prop_map(|e| ChannelConfig::Independent {
            env: Some(e),
            lambda: None,
            bursts: vec![]
        }),
        (
            0.0005f64..0.01,
            prop_oneof![Just(0.5), Just(0.7), Just(0.9)]
        )
            .prop_map(|(l, xi)| ChannelConfig::Correlated {
                env: None,
                lambda: Some(l),
                xi
            }),
    ]
}

fn scenario() -> impl Strategy<Value = Scenario> {
    let car = (1u8..=3, 60.0f64..190.0, 5.0f64..14.0, 1u32..40);
    (
        Just([1u8, 2, 3, 4]).prop_shuffle(),
        proptest::collection::vec(car, 2..=4),
        channel(),
        prop_oneof![Just(3u16), Just(10), Just(30)],
        (0.05f64..1.5, 0.02f64..0.3),
        any::<u64>(),
    )
        .prop_map(|(arms, cars, mut channel, f, (sp, sv), seed)| {
            // bursts name cars that exist
            if let ChannelConfig::Bursts { bursts } = &mut channel {
                for b in bursts.iter_mut() {
                    b.car = (b.car - 1) % cars.len() as u32 + 1;
                }
            }
            Scenario::new(
                "prop",
                cars.iter()
                    .zip(arms.iter())
                    .enumerate()
                    .map(|(i, (&(turn, d, v, arr), &clane))| CarConfig {
                        uid: i as u32 + 1,
                        clane,
                        nlane: (clane - 1 + turn) % 4 + 1,
                        from: None,
                        to: None,
                        distance_m: d,
                        speed: v,
                        arrival_slot: arr,
                        driver: Default::default(),
                        clock: Default::default(),
                        sensor_fault: Default::default(),
                        certificate: Default::default(),
                        other_map: false,
                    })
                    .collect(),
            )
            .with_seed(seed)
            .with_max_slots(3000)
            .with_max_failures(f)
            .with_sensors(SensorConfig {
                sigma_pos_m: sp,
                sigma_vel: sv,
                ..Default::default()
            })
            .with_channel(channel)
        })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    #[test]
    fn no_collision_and_every_car_crosses(s in scenario()) {
        let (r, _) = run(&s, false).unwrap();
        prop_assert_eq!(r.collisions, 0, "{:?}\n{}", r.collision_list, s.to_toml().unwrap_or_default());
        prop_assert_eq!(r.liveness_violations, 0, "{}", s.to_toml().unwrap_or_default());
        prop_assert!(r.max_inconsistency_slots <= 2 * u32::from(s.params().paper.max_failures) + 2);
    }

    #[test]
    fn the_same_seed_gives_the_same_trace(s in scenario()) {
        let (r1, t1) = run(&s, true).unwrap();
        let (r2, t2) = run(&s, true).unwrap();
        prop_assert_eq!(r1, r2);
        prop_assert_eq!(t1, t2);
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 16, ..ProptestConfig::default() })]

    /// Without an adversary, signing changes no decision, whatever the channel, bursts, sensor
    /// noise and arrivals (real P-256 keys).
    #[test]
    fn signed_runs_decide_as_unsigned_ones(s in scenario()) {
        let (mut unsigned, mut signed) = (s.clone(), s.clone());
        unsigned.params.signed_frames = Some(false);
        signed.params.signed_frames = Some(true);
        let (a, _) = run(&unsigned, false).unwrap();
        let (b, _) = run(&signed, false).unwrap();
        prop_assert_eq!(a.cars, b.cars, "{}", s.to_toml().unwrap_or_default());
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    /// A signed controller fed arbitrary bytes (and arbitrary bytes after valid frames, where a
    /// seal goes) never panics, never acts on an unverified frame and sends only sealed frames.
    #[test]
    fn a_signed_controller_survives_any_bytes(
        rx in proptest::collection::vec(proptest::collection::vec(any::<u8>(), 0..140), 0..6),
        seals in proptest::collection::vec(proptest::collection::vec(any::<u8>(), 64), 0..4),
    ) {
        use ftic_core::{Controller, Params, Route, SensorFrame};
        use ftic_host_sim::security::pki::SymbolicAuth;
        let p = Params { rules: ftic_core::Rules { signed_frames: true, ..ftic_core::Rules::DEFAULT }, ..Params::default() };
        let mut car = Controller::<4>::new(1, Route::from_lane_numbers(1, 3).unwrap(), p).unwrap();
        let mut auth = SymbolicAuth { signer: 1, cars: 2 };
        let peer = Controller::<4>::new(2, Route::from_lane_numbers(2, 4).unwrap(), p).unwrap();
        // genuine-looking frames of car 2 with arbitrary 64-byte seals
        let e = ftic_core::MsgEnter::new(2, ftic_core::junction::cross::ids(Route::from_lane_numbers(2, 4).unwrap()), ftic_core::junction::cross::default_digest(), 9.0).unwrap();
        let forged: Vec<Vec<u8>> = seals
            .iter()
            .map(|s| {
                let mut b = ftic_core::Frame::new(2, 1, Some(e), None).encode_vec().unwrap().to_vec();
                b.extend_from_slice(s);
                b
            })
            .collect();
        for slot in 1..=4u32 {
            let (own, others) =
                ftic_host_sim::world::lockstep::exact_sensors(0, slot, &[car.clone(), peer.clone()]);
            let f = SensorFrame { own, front: None, others: &others };
            let refs: Vec<&[u8]> = rx.iter().chain(&forged).map(|b| b.as_slice()).collect();
            let out = car.step_with(slot, &f, &refs, &mut auth);
            prop_assert!(out.tx.is_none() || out.seal.is_some());
            prop_assert!(!out.decision.events.iter().any(|e| matches!(
                e,
                ftic_core::Event::RoundExtended { .. } | ftic_core::Event::Fallback(_)
            )), "{:?}", out.decision.events);
        }
        prop_assert!(car.round().is_none_or(|r| r.peers().iter().all(|p| p.enter.is_none())));
    }
}
