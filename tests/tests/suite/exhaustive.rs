//! The exhaustive protocol check (also `ftic-sim check`): every receive-omission pattern up to a
//! horizon, for 2 and 3 cars, conflicting and not, per receiver and per link, at F = 3.

use ftic_host_sim::check;

#[test]
fn every_loss_pattern_up_to_the_horizon_is_safe_and_live() {
    let mut explored = 0;
    for case in check::standard_cases(params(3, true), 9, 3) {
        let r = check::check(&case);
        println!("{r}");
        assert_eq!(r.violation_count, 0, "{r}");
        assert!(r.max_inconsistency <= 2 * 3 + 2);
        assert!(r.states > 100, "{r}");
        explored += r.transitions;
    }
    assert!(explored > 100_000, "{explored}");
}

#[test]
fn single_bursts_from_the_first_slot_follow_the_paper_and_later_ones_are_no_worse() {
    let f_max = 3u16;
    for len in 0..=2u32 {
        let paper = ftic_tests::paper_t_en(&[0, len], f_max);
        assert_eq!(
            check::single_burst_t_en(1, len, params(f_max, true)),
            Some(paper),
            "f = {len}"
        );
        for start in 2..=10 {
            let t = check::single_burst_t_en(start, len, params(f_max, true));
            assert!(
                t.is_some_and(|t| t <= paper),
                "burst of {len} from slot {start}: {t:?}"
            );
        }
    }
    // past the limit (t_EN − 3 > F) both cars fall back, wherever the burst starts inside the round
    assert_eq!(check::single_burst_t_en(1, 3, params(f_max, true)), None);
    assert_eq!(check::single_burst_t_en(1, 4, params(f_max, true)), None);
}

#[test]
fn every_loss_pattern_of_the_first_slots_crosses_safely_in_the_simulator() {
    // 4^4 = 256 full-simulator runs: every per-receiver loss pattern of slots 1..=4
    let r = check::physical(4, params(3, true));
    assert_eq!(r.runs, 256);
    assert_eq!(
        (r.collisions, r.liveness_violations, r.disagreements),
        (0, 0, 0)
    );
}

/// Without the ACK linger (Alg. 2a as the paper writes it), one lost slot at the end of the
/// round leaves one car in MAINCTRL and the other falling back: the reason for the linger.
#[test]
fn without_the_linger_a_single_lost_final_ack_forces_sd() {
    let f_max = 3u16;
    // the burst from slot 1 behaves as in the paper either way
    assert_eq!(
        check::single_burst_t_en(1, 1, params(f_max, false)),
        Some(5)
    );
    // a burst of one slot hitting the ACK exchange: some start slot makes the round fall back
    assert!((2..=4).any(|start| check::single_burst_t_en(start, 1, params(f_max, false)).is_none()));
    assert!((2..=4).all(|start| check::single_burst_t_en(start, 1, params(f_max, true)).is_some()));
}

fn params(max_failures: u16, ack_linger: bool) -> ftic_core::Params {
    ftic_core::Params {
        rules: ftic_core::Rules {
            ack_linger,
            ..ftic_core::Rules::DEFAULT
        },
        ..ftic_core::Params::default()
    }
    .with_max_failures(max_failures)
}
