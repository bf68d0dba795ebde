//! Clock faults (issue 12, part 2; `docs/PROTOCOL.md` §11): a slot index that repeats, steps
//! back or jumps, and ticks that come too late, through the full simulator.

use ftic_host_sim::air::radio::{Burst, ChannelConfig};
use ftic_host_sim::car::clock::ClockFault;
use ftic_host_sim::report::progress::Silent;
use ftic_host_sim::report::sweep;
use ftic_host_sim::scenario::seeded::{self, Faults, Kind};
use ftic_host_sim::scenario::CarConfig;
use ftic_host_sim::{run, RunReport, Scenario};

/// The Fig. 6 crossing (car 1 on arm 1 at 140 m, car 2 on arm 2 at `d2`) with every frame lost,
/// so both cars decide by SD and car 2 must stop for car 1; car 2 has `fault`.
fn sd_crossing(d2: f64, fault: ClockFault, seed: u64) -> Scenario {
    let burst = |car| Burst {
        car,
        first_slot: 1,
        len: 10_000,
        from: None,
    };
    let mut s = Scenario::two_cars("clock", vec![burst(1), burst(2)], 10);
    s.cars[1].distance_m = d2;
    s.cars[1].clock = fault;
    s.seed = seed;
    s
}

fn report(s: &Scenario) -> RunReport {
    run(s, false).expect("valid scenario").0
}

fn assert_safe(s: &Scenario) {
    let r = report(s);
    assert!(
        r.collisions == 0 && r.rear_end == 0 && r.liveness_violations == 0,
        "{}: {r}",
        s.description
    );
}

/// The case: a 1 s step back at any slot before car 2's decision point. Before the
/// clock rule the controller ignored every step until its index caught up and repeated its last
/// command: it coasted into the intersection in 18 of these 32 runs.
#[test]
fn a_step_back_before_the_decision_point_is_safe() {
    for d2 in [150.0, 143.0] {
        for at in (96..=126).step_by(2) {
            assert_safe(&sd_crossing(d2, ClockFault::StepBack { at, by: 10 }, 1));
        }
    }
}

#[test]
fn repeats_jumps_and_spikes_around_the_decision_point_are_safe() {
    for at in (90..=130).step_by(4) {
        for fault in [
            ClockFault::StepBack { at, by: 1 },
            ClockFault::Jump { at, by: 5 },
            ClockFault::Jump { at, by: 30 },
            ClockFault::Spike { at, by: 1000 },
            ClockFault::Offset { slots: -1 },
        ] {
            assert_safe(&sd_crossing(145.0, fault, 1));
        }
    }
}

/// A late tick holds the command; near the line the hold is full braking. Both cars late.
#[test]
fn late_ticks_are_safe() {
    for seed in 1..=8 {
        let mut s = sd_crossing(145.0, ClockFault::Late { p: 0.3 }, seed);
        s.cars[0].clock = ClockFault::Late { p: 0.3 };
        assert_safe(&s);
        s.channel = ChannelConfig::Perfect;
        assert_safe(&s);
    }
}

/// A car standing just before its line whose clock jumps must not take a noisy measurement
/// for "past the line": with the widened estimate one fix places it, and before the overshoot
/// rule asked for the rear-most bound, 12 of 60 such runs drove in without a permission.
#[test]
fn a_clock_jump_at_the_line_is_no_overshoot() {
    for seed in 1..=40 {
        let mut s = sd_crossing(0.6, ClockFault::Jump { at: 3, by: 30 }, seed);
        s.cars[0].distance_m = 12.0;
        s.cars[1].speed = 0.0;
        let r = report(&s);
        assert_eq!(r.cars[1].overshoots, 0, "seed {seed}");
        assert_eq!(r.collisions, 0, "seed {seed}");
    }
}

/// Seeds of `sweep --clock-faults 0.5` that collided before the gap widening (18595: a jump
/// within the gap bound taken as 1 s of driving) and the overshoot rule (56758, 71924).
#[test]
fn sweep_regressions_with_clock_faults() {
    let faults = Faults {
        clock: 0.5,
        ..Faults::NONE
    };
    for seed in [18595, 56758, 71924] {
        assert_safe(&seeded::scenario_with(Kind::Rounds, &faults, seed));
    }
}

#[test]
fn a_sweep_with_clock_faults_is_safe_and_faults_were_injected() {
    let rows = sweep::sweep(
        Kind::Rounds,
        &Faults {
            clock: 0.5,
            ..Faults::NONE
        },
        1,
        300,
        None,
        &Silent,
    );
    let s = sweep::summarize(&rows);
    assert!(s.is_safe(), "{s}");
    assert!(s.clock_faults >= 300, "{s}");
}

#[test]
fn a_clock_fault_is_a_scenario_field() {
    let mut s = Scenario::builtin("fig6b").unwrap();
    s.cars[1].clock = ClockFault::StepBack { at: 60, by: 10 };
    let text = s.to_toml().unwrap();
    assert!(text.contains("kind = \"step-back\""), "{text}");
    assert_eq!(Scenario::from_toml(&text).unwrap(), s);
    s.cars[1].clock = ClockFault::Late { p: 2.0 };
    assert!(s.validate().is_err());
    let mut human = s.clone();
    human.cars[1] = CarConfig {
        driver: ftic_host_sim::car::human::Driver::Constant,
        clock: ClockFault::Jump { at: 1, by: 1 },
        ..CarConfig::new(2, 2, 4, 150.0, 12.0)
    };
    assert!(human.validate().is_err());
}
