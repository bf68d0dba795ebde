//! The protocol digest (`Controller::write_digest`) covers every piece of state that can
//! influence a controller's future: branches of different loss histories that reach equal
//! digests behave identically from then on, which is what makes the checker's merging sound.

use ftic_core::{Params, Route};
use ftic_host_sim::world::lockstep::{Lockstep, StateBytes};
use std::collections::HashMap;

fn key(l: &Lockstep<4>) -> StateBytes {
    let mut k = StateBytes::default();
    l.write_digest(&mut k);
    k
}

/// Every per-receiver loss pattern of the first `h` slots (two crossing cars, F = 3).
fn branches(h: u32) -> Vec<(u64, Lockstep<4>)> {
    let routes = [
        Route::from_lane_numbers(1, 3).unwrap(),
        Route::from_lane_numbers(2, 4).unwrap(),
    ];
    let params = Params::default().with_max_failures(3);
    let mut out = Vec::new();
    for pat in 0..(1u64 << (2 * h)) {
        let mut l: Lockstep<4> = Lockstep::new(&routes, params).unwrap();
        for slot in 0..h {
            let outs = l.step(|_| Vec::new());
            l.deliver(&outs, |_, r| pat & (1 << (2 * slot + r as u32)) != 0);
        }
        out.push((pat, l));
    }
    out
}

#[test]
fn equal_digests_behave_identically() {
    let mut groups: HashMap<StateBytes, Vec<(u64, Lockstep<4>)>> = HashMap::new();
    for (pat, l) in branches(5) {
        groups.entry(key(&l)).or_default().push((pat, l));
    }
    let merged = groups.values().filter(|g| g.len() > 1).count();
    assert!(
        merged > 10,
        "only {merged} groups merge different histories"
    );
    for group in groups.values().filter(|g| g.len() > 1) {
        let runs: Vec<Vec<_>> = group
            .iter()
            .map(|(_, l)| {
                let mut l = l.clone();
                (0..60)
                    .map(|_| {
                        let outs = l.step(|_| Vec::new());
                        l.deliver(&outs, |_, _| false);
                        outs
                    })
                    .collect()
            })
            .collect();
        for (k, r) in runs.iter().enumerate().skip(1) {
            assert_eq!(
                r, &runs[0],
                "patterns {:#x} and {:#x} had equal digests but diverged",
                group[k].0, group[0].0
            );
        }
    }
}
