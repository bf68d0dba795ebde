//! The paper's time diagrams (Sec. IV-C, Fig. 6) and its `t_EN` formula, reproduced by real
//! `ftic-core` controllers driven slot by slot through the host simulator with scripted
//! receive-omission bursts (car `i` loses every frame delivered in slots `1..=f_i`).

use ftic_host_sim::judge::monitor::Decided;
use ftic_host_sim::scenario::ParamsOverride;
use ftic_host_sim::{run, Scenario};
use ftic_tests::{agreed, first_round, paper_t_en, two_cars, Outcome};

fn outcomes(f: (u32, u32), max_failures: u16) -> (Outcome, Outcome) {
    let r = first_round(&two_cars(f, max_failures));
    assert!(agreed(&r), "agreement broken for {f:?}");
    (
        r.outcomes[0].expect("car 1 ended its round"),
        r.outcomes[1].expect("car 2 ended its round"),
    )
}

fn t_en(f: (u32, u32), max_failures: u16) -> u32 {
    match outcomes(f, max_failures) {
        (Outcome::TEn(a), Outcome::TEn(b)) => {
            assert_eq!(
                a, b,
                "both cars initiate MAINCTRL in the same slot for {f:?}"
            );
            a
        }
        other => panic!("{f:?} ended in {other:?}"),
    }
}

#[test]
fn worked_cases_of_the_paper() {
    assert_eq!(t_en((0, 0), 10), 3, "Fig. 6a: no failures");
    assert_eq!(t_en((0, 1), 10), 5, "Fig. 6b");
    assert_eq!(t_en((0, 2), 10), 5, "footnote: (0,2) as (0,1)");
    assert_eq!(t_en((0, 3), 10), 7, "Fig. 6c");
    assert_eq!(t_en((2, 2), 10), 5, "Fig. 6d");
}

#[test]
fn paper_formula_for_one_burst_at_one_car() {
    let big_f = 10;
    for f in 0..=u32::from(big_f) {
        let want = paper_t_en(&[0, f], big_f);
        assert_eq!(t_en((0, f), big_f), want, "(0, {f})");
        assert_eq!(t_en((f, 0), big_f), want, "({f}, 0)");
    }
}

#[test]
fn past_f_both_cars_fall_back_to_sd_and_still_cross_safely() {
    for big_f in [3u16, 10] {
        let f = u32::from(big_f) + 1;
        assert_eq!(
            outcomes((0, f), big_f),
            (Outcome::Fallback, Outcome::Fallback),
            "F = {big_f}"
        );
        let (report, _) = run(&two_cars((0, f + 5), big_f), false).unwrap();
        assert_eq!(report.collisions, 0);
        assert_eq!(report.liveness_violations, 0);
        assert!(report.cars.iter().all(|c| c.mode == Some(Decided::Sd)));
        assert!(report.max_inconsistency_slots <= 2 * u32::from(big_f) + 2);
    }
}

/// What the state machine gives for every `(f1, f2) ∈ [0, F+2]²` at `F = 10`: `t_EN` (the
/// same at both cars) or `SD` (both fall back). Rows `f1`, columns `f2`. `docs/PROTOCOL.md`
/// explains where and why it differs from the paper's `min(F, 2⌈max f/2⌉) + 3`.
const TABLE_F10: [&str; 13] = [
    " 3  5  5  7  7  9  9 11 11 13 13 SD SD",
    " 5  4  6  6  8  8 10 10 12 12 SD SD SD",
    " 5  6  5  7  7  9  9 11 11 13 13 SD SD",
    " 7  6  7  6  8  8 10 10 12 12 SD SD SD",
    " 7  8  7  8  7  9  9 11 11 13 13 SD SD",
    " 9  8  9  8  9  8 10 10 12 12 SD SD SD",
    " 9 10  9 10  9 10  9 11 11 13 13 SD SD",
    "11 10 11 10 11 10 11 10 12 12 SD SD SD",
    "11 12 11 12 11 12 11 12 11 13 13 SD SD",
    "13 12 13 12 13 12 13 12 13 12 SD SD SD",
    "13 SD 13 SD 13 SD 13 SD 13 SD 13 SD SD",
    "SD SD SD SD SD SD SD SD SD SD SD SD SD",
    "SD SD SD SD SD SD SD SD SD SD SD SD SD",
];

fn cell(f: (u32, u32), big_f: u16) -> String {
    match outcomes(f, big_f) {
        (Outcome::TEn(a), Outcome::TEn(b)) if a == b => format!("{a:>2}"),
        (Outcome::Fallback, Outcome::Fallback) => "SD".to_string(),
        other => format!("{other:?}"),
    }
}

#[test]
fn every_failure_pair_up_to_f_plus_two() {
    let big_f = 10u16;
    let mut differs = Vec::new();
    for f1 in 0..=u32::from(big_f) + 2 {
        let row: Vec<String> = (0..=u32::from(big_f) + 2)
            .map(|f2| cell((f1, f2), big_f))
            .collect();
        assert_eq!(row.join(" "), TABLE_F10[f1 as usize], "row f1 = {f1}");
        for (f2, c) in row.iter().enumerate() {
            let paper = paper_t_en(&[f1, f2 as u32], big_f);
            if c.trim() != paper.to_string() {
                differs.push((f1, f2 as u32));
            }
        }
    }
    // The paper's formula holds exactly where one car has no failures, or the smaller burst is
    // even and the larger one within the limit; it is off elsewhere (docs/PROTOCOL.md).
    for &(f1, f2) in &differs {
        let (lo, hi) = (f1.min(f2), f1.max(f2));
        assert!(
            lo % 2 == 1 || hi + (hi - lo) % 2 > u32::from(big_f),
            "unexpected difference at ({f1}, {f2})"
        );
    }
    assert_eq!(differs.len(), 103);
}

/// Our closed form, checked at several `F`: with `m = max f_i`, `n = min f_i`,
/// `t_EN = m + 3 + ((m − n) mod 2)` if that is at most `F + 3`; otherwise both fall back.
#[test]
fn closed_form_of_the_state_machine() {
    for big_f in [1u16, 3, 4, 7] {
        for f1 in 0..=u32::from(big_f) + 2 {
            for f2 in 0..=u32::from(big_f) + 2 {
                let (m, n) = (f1.max(f2), f1.min(f2));
                let t = m + 3 + (m - n) % 2;
                let want = if t - 3 > u32::from(big_f) {
                    (Outcome::Fallback, Outcome::Fallback)
                } else {
                    (Outcome::TEn(t), Outcome::TEn(t))
                };
                assert_eq!(
                    outcomes((f1, f2), big_f),
                    want,
                    "F = {big_f}, f = ({f1}, {f2})"
                );
            }
        }
    }
}

#[test]
fn fig6a_three_cars_with_a_late_third() {
    let s = Scenario::builtin("fig6a").unwrap();
    // the paper's proceed rule (follow in order off, PROTOCOL §18): C2 is within τ_TH of C1
    let paper_proceed = ParamsOverride {
        follow_in_order: Some(false),
        ..s.params.clone()
    };
    let (report, _) = run(&s.clone().with_params(paper_proceed), false).unwrap();
    assert_eq!(report.collisions, 0);
    assert_eq!(report.liveness_violations, 0);
    let c = |uid: u32| report.cars.iter().find(|c| c.uid == uid).unwrap();
    // C1 and C2 compete first: t_EN = 3; C3 waits (COND3) until C1 exits, then C2 and C3
    // compete in a round of their own, again with t_EN = 3.
    assert_eq!(c(1).t_en_all, vec![3]);
    assert_eq!(c(2).t_en_all, vec![3, 3]);
    assert_eq!(c(3).t_en_all, vec![3]);
    assert_eq!(c(1).mode, Some(Decided::V2v));
    // C1 first; in the second round C3, arriving at speed, precedes C2, which stopped at its line.
    assert!(c(1).crossed_slot < c(3).crossed_slot && c(3).crossed_slot < c(2).crossed_slot);
    // with the defaults C2 follows C1 from the first round on; C3 waits for an exit (COND3) and
    // then, with nobody left to compete with, crosses by the SD rule (COND1) after both
    let (report, _) = run(&s, false).unwrap();
    assert_eq!((report.collisions, report.liveness_violations), (0, 0));
    let c = |uid: u32| report.cars.iter().find(|c| c.uid == uid).unwrap();
    assert_eq!(c(2).t_en_all, vec![3]);
    assert_eq!(c(2).mode, Some(Decided::V2v));
    assert!(c(1).crossed_slot < c(2).crossed_slot && c(2).crossed_slot < c(3).crossed_slot);
}
