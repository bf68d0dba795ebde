//! Property tests over random routes, arrival times, sensor noise and loss: no collision,
//! liveness, determinism (the same seed gives the same trace).

use ftic_host_sim::radio::{Burst, ChannelConfig, Env};
use ftic_host_sim::run;
use ftic_host_sim::scenario::{CarConfig, ParamsOverride, Scenario};
use ftic_host_sim::sensors::SensorConfig;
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
            Scenario {
                name: "prop".into(),
                description: String::new(),
                seed,
                max_slots: 3000,
                params: ParamsOverride {
                    max_failures: Some(f),
                    ..Default::default()
                },
                sensors: SensorConfig {
                    sigma_pos_m: sp,
                    sigma_vel: sv,
                    ..Default::default()
                },
                channel,
                adversary: None,
                cars: cars
                    .iter()
                    .zip(arms.iter())
                    .enumerate()
                    .map(|(i, (&(turn, d, v, arr), &clane))| CarConfig {
                        uid: i as u32 + 1,
                        clane,
                        nlane: (clane - 1 + turn) % 4 + 1,
                        distance_m: d,
                        speed: v,
                        arrival_slot: arr,
                        driver: Default::default(),
                        clock: Default::default(),
                        sensor_fault: Default::default(),
                    })
                    .collect(),
            }
        })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    #[test]
    fn no_collision_and_every_car_crosses(s in scenario()) {
        let (r, _) = run(&s, false).unwrap();
        prop_assert_eq!(r.collisions, 0, "{:?}\n{}", r.collision_list, s.to_toml().unwrap_or_default());
        prop_assert_eq!(r.liveness_violations, 0, "{}", s.to_toml().unwrap_or_default());
        prop_assert!(r.max_inconsistency_slots <= 2 * u32::from(s.params().max_failures) + 2);
    }

    #[test]
    fn the_same_seed_gives_the_same_trace(s in scenario()) {
        let (r1, t1) = run(&s, true).unwrap();
        let (r2, t2) = run(&s, true).unwrap();
        prop_assert_eq!(r1, r2);
        prop_assert_eq!(t1, t2);
    }
}
