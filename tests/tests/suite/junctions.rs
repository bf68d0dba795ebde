//! Junctions of the model (docs/JUNCTIONS.md): the zones derived from the paths of the built-in
//! junctions are safe — wherever two cars' bodies can touch inside the junction, both bodies are
//! in a zone both movements share — and the margin that makes them so is an assumption that a
//! tight turn breaks (docs/ROBUSTNESS.md, assumption 5).

use ftic_host_sim::car::footprint::{bodies_touch, body_along, path_point};
use ftic_host_sim::junction::polyline::Polyline;
use ftic_host_sim::junction::zones::{derive, ZoneOptions};
use ftic_host_sim::junction::{self, Map, MapPath};

const CAR_LENGTH_M: f64 = 4.5;

fn shapes(map: &Map) -> Vec<&Polyline> {
    map.movements
        .iter()
        .map(|m| match &m.path {
            MapPath::Shape(p) => p,
            MapPath::Given { .. } => panic!("{}: no shapes", map.name),
        })
        .collect()
}

/// Every pair of cars from different incoming lanes whose bodies touch while both are inside
/// the junction (each body overlapping its path): the pair conflicts, and both bodies are in one
/// of the zones they share.
fn touching_cars_share_a_zone(map: &Map, step: f64) -> usize {
    let j = &map.junction;
    let paths = shapes(map);
    let mut touching = 0;
    for a in j.movement_ids() {
        for b in j.movement_ids().filter(|&b| b > a) {
            let (ma, mb) = (j.movement(a).unwrap(), j.movement(b).unwrap());
            if ma.from() == mb.from() {
                continue; // one lane: the cars follow each other (PROTOCOL §17)
            }
            let (pa, pb) = (paths[a.index() as usize], paths[b.index() as usize]);
            let fronts = |p: &Polyline| {
                let n = ((p.length() + CAR_LENGTH_M) / step) as usize;
                (1..n).map(move |k| k as f64 * step)
            };
            for xa in fronts(pa) {
                let body_a = body_along(|s| path_point(pa, s), xa, CAR_LENGTH_M);
                for xb in fronts(pb) {
                    let body_b = body_along(|s| path_point(pb, s), xb, CAR_LENGTH_M);
                    if !bodies_touch(&body_a, &body_b) {
                        continue;
                    }
                    touching += 1;
                    let col = j.col(a, b);
                    let shared = ma
                        .occupied(xa as f32, CAR_LENGTH_M as f32)
                        .intersection(mb.occupied(xb as f32, CAR_LENGTH_M as f32))
                        .intersection(col);
                    assert!(
                        !shared.is_empty(),
                        "{}: #{} at {xa:.1} m and #{} at {xb:.1} m touch outside a shared zone",
                        map.name,
                        a.index(),
                        b.index()
                    );
                }
            }
        }
    }
    touching
}

#[test]
fn the_zones_of_the_test_set_hold_every_touch() {
    let root = concat!(env!("CARGO_MANIFEST_DIR"), "/../host-sim/junctions");
    let (file, cross) = (
        format!("{root}/t.toml"),
        format!("{root}/sumo/cross.net.xml"),
    );
    for source in [file.as_str(), cross.as_str(), "t", "cross2", "five"] {
        let map = junction::load(source, None).unwrap();
        let touching = touching_cars_share_a_zone(&map, 0.4);
        assert!(
            touching > 100,
            "{}: only {touching} touching placements",
            map.name
        );
    }
}

/// A rigid car: one rectangle of its length centred on the middle of its body along the path,
/// turned to the path's heading there — on a curve its ends swing out of the path.
fn rigid(path: &Polyline, x: f64) -> [ftic_host_sim::car::footprint::Quad; 6] {
    let mid = x - CAR_LENGTH_M / 2.0;
    let (c, ahead) = (path_point(path, mid), path_point(path, mid + 0.01));
    let h = (ahead.1 - c.1).atan2(ahead.0 - c.0);
    let half = CAR_LENGTH_M / 2.0;
    let (ex, ey) = (half * h.cos(), half * h.sin());
    let line = move |s: f64| {
        let t = (s - (x - CAR_LENGTH_M)) / CAR_LENGTH_M * 2.0 - 1.0;
        (c.0 + t * ex, c.1 + t * ey)
    };
    body_along(line, x, CAR_LENGTH_M)
}

/// A rigid car turning on a 1.5 m radius swings its ends out of the reach the zones assume (the
/// width plus a 0.5 m margin, enough from a 5 m radius): it touches a car on a path that the
/// derivation finds too far away, so the two share no zone. A margin that covers the swing gives
/// them one.
#[test]
fn a_turn_tighter_than_the_margin_allows_breaks_the_zones() {
    let arc = (0..=12).map(|k| {
        let t = std::f64::consts::FRAC_PI_2 * f64::from(k) / 12.0;
        [1.5 * t.sin(), 1.5 - 1.5 * t.cos()]
    });
    let mut points = vec![[-8.0, 0.0]];
    points.extend(arc);
    points.push([1.5, 8.0]);
    let tight = Polyline::new(&points).unwrap();
    // a straight path on the outside of the turn, just beyond the reach of its centreline
    let straight = Polyline::new(&[[-8.0, -2.5], [8.0, -2.5]]).unwrap();
    let paths = [tight.clone(), straight.clone()];
    let zones = derive(&paths, &ZoneOptions::default(), &[]);
    assert!(zones[0].is_empty() && zones[1].is_empty());
    let fronts = || (0..160).map(|i| f64::from(i) * 0.1);
    let touch = |body: &dyn Fn(f64) -> [ftic_host_sim::car::footprint::Quad; 6]| {
        fronts().any(|xa| fronts().any(|xb| bodies_touch(&body(xa), &rigid(&straight, xb))))
    };
    assert!(
        touch(&|x| rigid(&tight, x)),
        "the rigid car's swing reaches the other path"
    );
    assert!(
        !touch(&|x| body_along(|s| path_point(&tight, s), x, CAR_LENGTH_M)),
        "a body that bends with its path stays within the reach"
    );
    let wide = ZoneOptions {
        margin_m: 2.0,
        ..ZoneOptions::default()
    };
    let zones = derive(&paths, &wide, &[]);
    assert!(!zones[0].is_empty() && !zones[1].is_empty());
}

/// Two controllers built for movements of a junction of the test set (`Controller::on_junction`)
/// agree on every pair of movements from different incoming lanes: their `MSGENTER`s name the
/// movement by the junction's lane ids and carry its digest, both complete the round on the same
/// agreement, and MAINCTRL lets both proceed exactly when the junction says the movements do
/// not conflict or their `τ_MTI`s are more than `τ_TH` apart.
#[test]
fn two_cars_agree_on_every_pair_of_movements_of_every_junction() {
    use ftic_core::controller::Event;
    use ftic_core::{Frame, Params};
    use ftic_host_sim::world::lockstep::Lockstep;
    let p = Params::unsigned();
    for name in ["cross", "t", "cross2", "five"] {
        let map = junction::builtin(name).unwrap().unwrap();
        let j = &map.junction;
        let mut pairs = 0;
        for a in j.movement_ids() {
            for b in j.movement_ids() {
                let (ma, mb) = (j.movement(a).unwrap(), j.movement(b).unwrap());
                if ma.from() >= mb.from() {
                    continue; // one car per lane; each pair once
                }
                pairs += 1;
                let mut cars: Lockstep<4> = Lockstep::on_junction(j, &[a, b], p).unwrap();
                let mut done = [false; 2];
                for _ in 0..60 {
                    let outs = cars.step(|_| Vec::new());
                    for (i, out) in outs.iter().enumerate() {
                        if let Some(bytes) = out.tx_bytes() {
                            let e = Frame::decode(&bytes).unwrap().enter;
                            if let Some(e) = e {
                                let m = j.movement([a, b][i]).unwrap();
                                assert_eq!(e.from, j.incoming()[m.from().index() as usize].id);
                                assert_eq!(e.to, j.outgoing()[m.to().index() as usize].id);
                                assert_eq!(e.junction, j.digest());
                            }
                        }
                        let ev = &out.decision.events;
                        assert!(
                            !ev.iter().any(|e| matches!(e, Event::Fallback(_))),
                            "{name} {a:?} {b:?}: {ev:?}"
                        );
                        done[i] |= ev.iter().any(|e| matches!(e, Event::MainCtrl { .. }));
                    }
                    cars.deliver(&outs, |_, _| false);
                    if done == [true; 2] {
                        break;
                    }
                }
                assert_eq!(done, [true; 2], "{name}: {a:?} and {b:?} did not agree");
                let agreed = cars.cars[0].agreement().unwrap();
                assert_eq!(Some(agreed), cars.cars[1].agreement());
                let taus: Vec<f32> = agreed.order.iter().map(|m| m.tau_mti).collect();
                let apart = (taus[1] - taus[0]).abs() > p.paper.tau_th_s;
                let both = cars.cars.iter().all(|c| c.decision().unwrap().proceed);
                let in_order = p.rules.follow_in_order;
                assert_eq!(
                    both,
                    in_order || !j.conflicts(a, b) || apart,
                    "{name}: {a:?} {b:?}"
                );
            }
        }
        assert!(pairs >= 12, "{name}: {pairs} pairs");
    }
}

/// The exhaustive protocol check on the junctions of the set (`ftic-sim check --junction`,
/// short horizons here; the figures of docs/JUNCTIONS.md use the defaults): every pair of
/// movements from different lanes and every conflicting triple agree, never let two conflicting
/// cars proceed within `τ_TH` and decide or fall back in time, under every loss pattern.
#[test]
fn the_exhaustive_check_holds_on_every_junction_of_the_set() {
    use ftic_host_sim::check;
    let p = ftic_core::Params::unsigned().with_max_failures(3);
    for name in ["t", "cross2", "five"] {
        let map = junction::builtin(name).unwrap().unwrap();
        let cases = check::junction::cases(&map, p, 6, 2);
        let pairs = cases.iter().filter(|c| c.cars.len() == 2).count();
        let n = map.junction.movements().len();
        assert!(pairs >= n, "{name}: {pairs} pairs of {n} movements");
        assert!(cases.iter().any(|c| c.cars.len() == 3), "{name}: no triple");
        for r in check::junction::run(&cases) {
            assert_eq!(r.violation_count, 0, "{r}");
            assert!(r.max_t_en > 0, "{r}: no round completed");
        }
    }
}

/// The firmware's copy of the largest junction of the set (`firmware/src/five.rs`, generated by
/// `ftic-sim junction five --rust`), compiled here for the host.
#[path = "../../../firmware/src/five.rs"]
mod five_for_the_mcu;

/// The generated source is what the generator writes today, and the junction it builds on a
/// `no_std` target is the host's: the same movements, zone visits and digest.
#[test]
fn the_generated_junction_is_the_hosts() {
    let Some(Ok(five)) = junction::builtin("five") else {
        panic!("five does not load");
    };
    let text = junction::rust_source::rust_source(&five, "ftic-sim junction five --rust");
    let committed = include_str!("../../../firmware/src/five.rs");
    assert_eq!(text, committed, "regenerate firmware/src/five.rs");
    let built = five_for_the_mcu::build().expect("the generated junction builds");
    assert_eq!(built.digest(), five.junction.digest());
    assert_eq!(built, five.junction);
}
