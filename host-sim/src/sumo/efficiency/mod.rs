//! `ftic-sim efficiency`: how well the intersection flows, side by side with SUMO's own junction
//! controls on **the same arrivals, routes and speeds** ([`Demand`]), with **the same metric**:
//!
//! - **time loss** of a car = the time from when it was due at its entry point (200 m before
//!   the line) to when it reached the end of its route (200 m down its outgoing arm), minus the
//!   time that path takes at its desired speed, each simulator over its own path geometry (a
//!   lone car loses 0 in both, except at SUMO's all-way stop, where it must stop);
//! - **throughput** = cars per hour whose trip ended by `duration + free-flow trip time` (cars
//!   that were due during the demand and lost no more than what was left of it, i.e. were
//!   served during it): it equals the demand while queues stay bounded and the junction's
//!   capacity once they do not.
//!
//! Rows: ftic over a perfect channel, over the paper's harsh correlated channel (ξ = 0.9) and
//! with no radio (every frame lost: SD only), and SUMO `allway_stop`, `traffic_light` and
//! `priority`. Every cell also holds the mean loss per incoming lane, and a plan may run several
//! durations of demand, so that a queue that keeps growing shows (the longest wait grows with
//! the duration; [`stable_queue`]). `docs/EFFICIENCY.md` holds the figures with their command.

mod plot;
mod table;
mod verdict;

pub use plot::plot;
pub use table::{detail_table, lane_table, loss_table};
pub use verdict::{
    ftic_is_safe, stable_queue, verdict_list, verdicts, Verdict, STABLE_GROWTH, STABLE_SLACK_S,
};

use crate::air::radio::Radio;
use crate::error::SimError;
use crate::judge::monitor::{Decided, RunReport};
use crate::junction::Map;
use crate::scenario::demand::{Demand, ARM_M, DESIRED_SPEED, STEP_S};
use crate::scenario::lanes::by_numbers;
use crate::scenario::seeded;
use crate::scenario::ParamsOverride;
use crate::sumo::site::Site;
use crate::sumo::{JunctionControl, Sumo, SumoRun};
use crate::world::RETIRE_AFTER_M;
use ftic_core::Params;
use rayon::prelude::*;
use serde::Serialize;
use std::path::Path;

/// Who runs the intersection.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Control {
    /// ftic's cars over this radio.
    Ftic(Radio),
    /// SUMO's cars under this junction control.
    Sumo(JunctionControl),
}

impl Control {
    /// The six rows, in table order.
    pub const ALL: [Control; 6] = [
        Control::Ftic(Radio::Perfect),
        Control::Ftic(Radio::Harsh),
        Control::Ftic(Radio::Silent),
        Control::Sumo(JunctionControl::AllwayStop),
        Control::Sumo(JunctionControl::TrafficLight),
        Control::Sumo(JunctionControl::Priority),
    ];

    /// Its name in tables, CSV and plots.
    pub fn name(self) -> &'static str {
        match self {
            Control::Ftic(Radio::Perfect) => "ftic perfect",
            Control::Ftic(Radio::Harsh) => "ftic harsh xi=0.9",
            Control::Ftic(Radio::Silent) => "ftic no radio",
            Control::Sumo(JunctionControl::AllwayStop) => "sumo allway_stop",
            Control::Sumo(JunctionControl::TrafficLight) => "sumo traffic_light",
            Control::Sumo(JunctionControl::Priority) => "sumo priority",
        }
    }
}

/// What one car's trip gave, in either simulator.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct CarTrip {
    /// When it was due at its entry point, seconds.
    pub due_s: f64,
    /// Time loss against free flow, seconds.
    pub loss_s: f64,
    /// Its incoming lane (the demand's number, 1 up).
    pub lane: u8,
}

/// One run of one demand under one control.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Outcome {
    /// Cars in the demand.
    pub cars: usize,
    /// Every car that finished its trip.
    pub trips: Vec<CarTrip>,
    /// Collisions (ftic's monitor, or SUMO's own check).
    pub collisions: usize,
    /// Rear-end contacts (ftic's monitor; SUMO counts them among its collisions).
    pub rear_end: usize,
    /// Cars whose crossing was decided in V2V (ftic only).
    pub v2v: Option<usize>,
}

impl Outcome {
    /// Cars that did not finish.
    pub fn unfinished(&self) -> usize {
        self.cars.saturating_sub(self.trips.len())
    }

    /// Cars served during the demand of `duration_s` (see the module doc).
    pub fn served(&self, duration_s: f64) -> usize {
        self.trips
            .iter()
            .filter(|t| t.due_s + t.loss_s <= duration_s)
            .count()
    }
}

/// ftic's free-flow time from the entry point to where a car retires, seconds: 200 m, its
/// path `path_m` through the junction, its length and 200 m out, at its desired (cruise) speed.
fn ftic_free_flow_s(path_m: f32, p: &Params) -> f64 {
    let path = f64::from(path_m + p.vehicle.car_length_m);
    (ARM_M + path + RETIRE_AFTER_M) / f64::from(p.vehicle.cruise_speed)
}

/// The ftic outcome of a run's report on junction `map` (its cars in demand order).
pub fn ftic_outcome(demand: &Demand, report: &RunReport, p: &Params, map: &Map) -> Outcome {
    let mut trips = Vec::new();
    for (t, c) in demand.trips.iter().zip(&report.cars) {
        let path = by_numbers(map, t.clane, t.nlane)
            .and_then(|m| map.junction.movement(m))
            .map(|m| m.length_m());
        let (Some(r), Some(path)) = (c.retired_slot, path) else {
            continue;
        };
        let ff = ftic_free_flow_s(path, p);
        let took = f64::from(r.saturating_sub(t.slot) + 1) * STEP_S;
        trips.push(CarTrip {
            due_s: t.depart_s(),
            loss_s: took - ff,
            lane: t.clane,
        });
    }
    Outcome {
        cars: demand.trips.len(),
        trips,
        collisions: report.collisions,
        rear_end: report.rear_end,
        v2v: Some(
            report
                .cars
                .iter()
                .filter(|c| c.mode == Some(Decided::V2v))
                .count(),
        ),
    }
}

/// Runs `demand` on `junction` (a scenario's name of it; `None`: the paper's cross) with ftic's
/// cars over `radio`, in paper mode if `paper`.
pub fn run_ftic(
    demand: &Demand,
    junction: Option<&str>,
    radio: Radio,
    paper: bool,
) -> Result<Outcome, SimError> {
    let params = ParamsOverride {
        paper_mode: Some(paper),
        ..Default::default()
    };
    let scenario = demand
        .scenario(radio.channel(), params)
        .with_junction(junction.map(str::to_string));
    let p = scenario.params();
    let map = scenario.map()?;
    let report = crate::world::World::new(&scenario, false)?.run_to_retirement();
    Ok(ftic_outcome(demand, &report, &p, &map))
}

/// The SUMO outcome of a run.
pub fn sumo_outcome(demand: &Demand, run: &SumoRun) -> Outcome {
    let lanes: std::collections::HashMap<u32, u8> =
        demand.trips.iter().map(|t| (t.id, t.clane)).collect();
    let trips = run
        .trips
        .iter()
        .map(|t| {
            let ff = t.route_length_m / DESIRED_SPEED;
            CarTrip {
                due_s: t.due_s,
                loss_s: t.arrival_s - t.due_s - ff,
                lane: lanes.get(&t.id).copied().unwrap_or(0),
            }
        })
        .collect();
    Outcome {
        cars: demand.trips.len(),
        trips,
        collisions: run.collisions as usize,
        rear_end: 0,
        v2v: None,
    }
}

/// Runs `demand` in SUMO on `site` (the junction under one control), in a fresh directory
/// under `work`.
pub fn run_sumo(
    sumo: &Sumo,
    demand: &Demand,
    site: &Site,
    work: &Path,
) -> Result<Outcome, SimError> {
    let dir = work.join(format!(
        "{}-{}-{}",
        site.kind, demand.rate_per_lane, demand.seed
    ));
    std::fs::create_dir_all(&dir).map_err(|e| SimError::io(&dir, e))?;
    let routes = site.demand_routes(demand, &Demand::sumo_vtype())?;
    let run = sumo.run(&site.net, &routes, demand.duration_s, &dir)?;
    Ok(sumo_outcome(demand, &run))
}

/// What to run.
#[derive(Clone, Debug, PartialEq)]
pub struct Plan {
    /// Cars per second per lane.
    pub rates: Vec<f64>,
    /// Seeds per rate (0..seeds).
    pub seeds: u64,
    /// Seconds of demand: every rate runs once per duration (the same seeds), so that the
    /// longest wait of a short and a long demand can be compared ([`verdicts`]).
    pub durations_s: Vec<f64>,
    /// ftic in the paper's model ([`Params::paper`]) instead of the defaults.
    pub paper: bool,
    /// The junction ([`Site::open`]'s spec: a built-in name or `NET.net.xml[#ID]`; `None`:
    /// the paper's cross).
    pub junction: Option<String>,
}

impl Plan {
    /// Rejects a plan with a rate or a duration that is not positive and finite, or no seeds.
    pub fn validate(&self) -> Result<(), SimError> {
        let positive = |r: &f64| r.is_finite() && *r > 0.0;
        if self.rates.is_empty() || !self.rates.iter().all(positive) {
            return Err(SimError::Usage("--rates must be positive".into()));
        }
        if self.durations_s.is_empty() || !self.durations_s.iter().all(positive) {
            return Err(SimError::Usage("--duration must be above 0".into()));
        }
        if self.seeds == 0 {
            return Err(SimError::Usage("--seeds must be above 0".into()));
        }
        Ok(())
    }
}

/// One control at one rate, over every seed (cars pooled).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Cell {
    /// Seconds of demand.
    pub duration_s: f64,
    /// Cars per second per lane.
    pub rate: f64,
    /// Who ran it (written as [`Control::name`]).
    #[serde(serialize_with = "control_name")]
    pub control: Control,
    /// Seeds run.
    pub seeds: u64,
    /// Cars in the demands.
    pub cars: usize,
    /// Demand, cars per hour over the intersection (mean over seeds).
    pub demand_per_h: f64,
    /// Mean time loss per finished car, seconds.
    pub mean_loss_s: f64,
    /// 95th percentile of the time loss, seconds.
    pub p95_loss_s: f64,
    /// Largest time loss, seconds.
    pub max_loss_s: f64,
    /// Throughput, cars per hour (mean over seeds).
    pub throughput_per_h: f64,
    /// Cars that did not finish.
    pub unfinished: usize,
    /// Collisions.
    pub collisions: usize,
    /// Rear-end contacts (ftic).
    pub rear_end: usize,
    /// Share of cars decided in V2V, percent (ftic).
    pub v2v_pct: Option<f64>,
    /// Mean time loss per incoming lane, seconds, in lane order, space-separated.
    pub lane_loss_s: String,
    /// The largest per-lane mean loss over the smallest, both at least 1 s (so that lanes that
    /// barely wait do not make a ratio of noise): 1 when every lane waits alike.
    pub lane_spread: f64,
}

fn percentile(sorted: &[f64], q: f64) -> f64 {
    if sorted.is_empty() {
        return f64::NAN;
    }
    let rank = ((q * sorted.len() as f64).ceil() as usize).clamp(1, sorted.len());
    sorted[rank - 1]
}

fn round3(x: f64) -> f64 {
    (x * 1000.0).round() / 1000.0
}

/// The mean loss per incoming lane (in lane order) of `outcomes`' trips.
fn lane_means(outcomes: &[Outcome]) -> Vec<f64> {
    let mut by: std::collections::BTreeMap<u8, (f64, usize)> = Default::default();
    for t in outcomes.iter().flat_map(|o| &o.trips) {
        let e = by.entry(t.lane).or_default();
        e.0 += t.loss_s;
        e.1 += 1;
    }
    by.values().map(|(sum, n)| sum / *n as f64).collect()
}

/// Pools the outcomes of one control at one rate (the demands all of one duration).
pub fn cell(rate: f64, control: Control, demands: &[Demand], outcomes: &[Outcome]) -> Cell {
    let mut losses: Vec<f64> = outcomes
        .iter()
        .flat_map(|o| o.trips.iter().map(|t| t.loss_s))
        .collect();
    losses.sort_by(f64::total_cmp);
    let n = outcomes.len().max(1) as f64;
    let mean = losses.iter().sum::<f64>() / losses.len().max(1) as f64;
    let throughput = demands
        .iter()
        .zip(outcomes)
        .map(|(d, o)| o.served(d.duration_s) as f64 * 3600.0 / d.duration_s)
        .sum::<f64>()
        / n;
    let cars: usize = outcomes.iter().map(|o| o.cars).sum();
    let v2v = outcomes
        .iter()
        .map(|o| o.v2v)
        .sum::<Option<usize>>()
        .map(|v| round3(100.0 * v as f64 / cars.max(1) as f64));
    let lanes = lane_means(outcomes);
    let floor1 = |x: f64| x.max(1.0);
    let spread = lanes.iter().copied().map(floor1).fold(f64::NAN, f64::max)
        / lanes.iter().copied().map(floor1).fold(f64::NAN, f64::min);
    Cell {
        duration_s: demands.first().map_or(0.0, |d| d.duration_s),
        rate,
        control,
        seeds: outcomes.len() as u64,
        cars,
        demand_per_h: round3(demands.iter().map(Demand::cars_per_hour).sum::<f64>() / n),
        mean_loss_s: round3(mean),
        p95_loss_s: round3(percentile(&losses, 0.95)),
        max_loss_s: round3(losses.last().copied().unwrap_or(f64::NAN)),
        throughput_per_h: round3(throughput),
        unfinished: outcomes.iter().map(Outcome::unfinished).sum(),
        collisions: outcomes.iter().map(|o| o.collisions).sum(),
        rear_end: outcomes.iter().map(|o| o.rear_end).sum(),
        v2v_pct: v2v,
        lane_loss_s: lanes
            .iter()
            .map(|x| format!("{x:.1}"))
            .collect::<Vec<_>>()
            .join(" "),
        lane_spread: round3(spread),
    }
}

/// Runs the whole plan: every rate, seed and control; SUMO's files go under `work`.
pub fn run(plan: &Plan, sumo: &Sumo, work: &Path) -> Result<Vec<Cell>, SimError> {
    let junction = plan.junction.as_deref();
    let sites: Vec<(JunctionControl, Site)> = JunctionControl::ALL
        .iter()
        .map(|&c| {
            Ok((
                c,
                Site::open(sumo, junction, &work.join(c.node_type()), Some(c))?,
            ))
        })
        .collect::<Result<_, SimError>>()?;
    let site = |c: JunctionControl| sites.iter().find(|(k, _)| *k == c).map(|(_, s)| s);
    let choices = seeded::choices(junction);
    let mut cells = Vec::new();
    let runs = plan
        .durations_s
        .iter()
        .flat_map(|&d| plan.rates.iter().map(move |&r| (d, r)));
    for (duration_s, rate) in runs {
        let demands: Vec<Demand> = (0..plan.seeds)
            .map(|s| Demand::poisson_on(&choices, rate, duration_s, s))
            .collect();
        let jobs: Vec<(Control, usize)> = Control::ALL
            .iter()
            .flat_map(|&c| (0..demands.len()).map(move |i| (c, i)))
            .collect();
        let outcomes: Vec<Outcome> = jobs
            .par_iter()
            .map(|&(c, i)| match c {
                Control::Ftic(radio) => run_ftic(&demands[i], junction, radio, plan.paper),
                Control::Sumo(j) => match site(j) {
                    Some(s) => run_sumo(sumo, &demands[i], s, work),
                    None => Err(SimError::Usage(format!("no site for {}", j.node_type()))),
                },
            })
            .collect::<Result<_, _>>()?;
        for &c in &Control::ALL {
            let of: Vec<Outcome> = jobs
                .iter()
                .zip(&outcomes)
                .filter(|((jc, _), _)| *jc == c)
                .map(|(_, o)| o.clone())
                .collect();
            cells.push(cell(rate, c, &demands, &of));
        }
    }
    Ok(cells)
}

/// The cells as CSV.
pub fn write_csv(path: &Path, cells: &[Cell]) -> Result<(), SimError> {
    let mut w = csv::Writer::from_path(path).map_err(|e| SimError::csv(path, e))?;
    for c in cells {
        w.serialize(c).map_err(|e| SimError::csv(path, e))?;
    }
    w.flush().map_err(|e| SimError::io(path, e))
}

fn find(cells: &[Cell], rate: f64, c: Control) -> Option<&Cell> {
    cells.iter().find(|x| x.rate == rate && x.control == c)
}

fn rates(cells: &[Cell]) -> Vec<f64> {
    let mut r: Vec<f64> = cells.iter().map(|c| c.rate).collect();
    r.sort_by(f64::total_cmp);
    r.dedup();
    r
}

/// The cells of one duration of demand.
pub fn of_duration(cells: &[Cell], duration_s: f64) -> Vec<Cell> {
    cells
        .iter()
        .filter(|c| c.duration_s == duration_s)
        .cloned()
        .collect()
}

/// The report `ftic-sim efficiency` prints: per duration the mean-loss table, every cell, the
/// per-lane losses and the verdicts; with more than one duration, whether the longest wait
/// grows with it ([`stable_queue`]).
pub fn report(plan: &Plan, sumo: &Sumo, cells: &[Cell]) -> String {
    let lanes = seeded::choices(plan.junction.as_deref()).len();
    let mut out = String::new();
    for &d in &plan.durations_s {
        let of = of_duration(cells, d);
        out.push_str(&format!(
            "Mean time loss per car [s] on {} ({} seeds × {} s of demand per rate, ftic {}, {}):\n\n{}\n{}\nMean time loss per incoming lane [s]:\n\n{}\nTargets:\n{}\n",
            plan.junction.as_deref().unwrap_or("cross"),
            plan.seeds,
            d,
            if plan.paper { "in paper mode" } else { "with its defaults" },
            sumo.version,
            loss_table(&of),
            detail_table(&of),
            lane_table(&of),
            verdict_list(&verdicts(&of, lanes))
        ));
    }
    if plan.durations_s.len() > 1 {
        out.push_str(&format!(
            "Over the durations:\n{}",
            verdict_list(&[stable_queue(cells, &plan.durations_s)])
        ));
    }
    out
}

/// The plot file of duration `d` in a plan of `durations`: `efficiency.svg` for the first,
/// `efficiency-{d}s.svg` for the others.
pub fn plot_name(durations: &[f64], d: f64) -> String {
    if durations.first() == Some(&d) {
        "efficiency.svg".into()
    } else {
        format!("efficiency-{d}s.svg")
    }
}

/// Runs `plan` and writes `efficiency.csv` and a plot per duration ([`plot_name`]) to `out`
/// (SUMO's own files under `out/sumo`, removed unless `keep_sumo`); returns the cells.
pub fn write_all(
    plan: &Plan,
    sumo: &Sumo,
    out: &Path,
    keep_sumo: bool,
) -> Result<Vec<Cell>, SimError> {
    std::fs::create_dir_all(out).map_err(|e| SimError::io(out, e))?;
    let work = out.join("sumo");
    let cells = run(plan, sumo, &work);
    if !keep_sumo {
        let _ = std::fs::remove_dir_all(&work);
    }
    let cells = cells?;
    write_csv(&out.join("efficiency.csv"), &cells)?;
    for &d in &plan.durations_s {
        let name = plot_name(&plan.durations_s, d);
        plot(&out.join(name), &of_duration(&cells, d), d)?;
    }
    Ok(cells)
}

fn control_name<S: serde::Serializer>(c: &Control, s: S) -> Result<S::Ok, S::Error> {
    s.serialize_str(c.name())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_lone_ftic_car_loses_nothing_and_a_queue_loses_time() {
        let lone = Demand {
            rate_per_lane: 0.0,
            duration_s: 60.0,
            seed: 0,
            trips: vec![crate::scenario::demand::Trip {
                id: 1,
                slot: 1,
                clane: 1,
                nlane: 4,
            }],
        };
        let o = run_ftic(&lone, None, Radio::Perfect, false).unwrap();
        assert_eq!(o.trips.len(), 1);
        let loss = o.trips[0].loss_s;
        assert!((0.0..STEP_S + 1e-9).contains(&loss), "{loss}");
        assert_eq!(o.served(60.0), 1);
        // a busy demand: someone waits, nobody collides
        let busy = Demand::poisson(0.1, 120.0, 3);
        let o = run_ftic(&busy, None, Radio::Perfect, false).unwrap();
        assert_eq!(o.unfinished(), 0);
        assert_eq!((o.collisions, o.rear_end), (0, 0));
        assert!(o.trips.iter().any(|t| t.loss_s > 1.0));
    }

    #[test]
    fn cells_pool_cars_and_judge_targets() {
        let d = Demand::poisson(0.05, 60.0, 1);
        let trip = |loss_s| CarTrip {
            due_s: 0.0,
            loss_s,
            lane: 1,
        };
        let o = |losses: &[f64]| Outcome {
            cars: losses.len(),
            trips: losses.iter().map(|&l| trip(l)).collect(),
            ..Default::default()
        };
        let a = cell(
            0.05,
            Control::Ftic(Radio::Perfect),
            std::slice::from_ref(&d),
            &[o(&[1.0, 3.0])],
        );
        assert_eq!(a.mean_loss_s, 2.0);
        assert_eq!(a.max_loss_s, 3.0);
        let b = cell(
            0.05,
            Control::Sumo(JunctionControl::AllwayStop),
            &[d],
            &[o(&[5.0, 5.0])],
        );
        let v = verdicts(&[a, b], 4);
        let floor = v
            .iter()
            .find(|x| x.level == "floor" && x.target.contains("perfect"))
            .unwrap();
        assert!(floor.met, "{floor:?}");
        let half = v
            .iter()
            .find(|x| x.target.contains("0.5 × sumo allway_stop"))
            .unwrap();
        assert!(half.met);
        assert!(percentile(&[], 0.5).is_nan());
        assert_eq!(percentile(&[1.0, 2.0, 3.0, 4.0], 0.95), 4.0);
    }

    /// A queue whose longest wait grows with the duration is not stable; per-lane means are
    /// pooled per lane and their spread floors both ends at 1 s.
    #[test]
    fn long_demand_and_lanes_are_judged() {
        let trip = |lane, loss_s| CarTrip {
            due_s: 0.0,
            loss_s,
            lane,
        };
        let o = |trips: Vec<CarTrip>| Outcome {
            cars: trips.len(),
            trips,
            ..Default::default()
        };
        let at = |duration_s: f64, losses: &[(u8, f64)]| {
            let d = Demand::poisson(0.15, duration_s, 1);
            let trips = losses.iter().map(|&(l, x)| trip(l, x)).collect();
            cell(0.15, Control::Ftic(Radio::Perfect), &[d], &[o(trips)])
        };
        let short = at(300.0, &[(1, 0.2), (2, 4.0), (2, 8.0)]);
        assert_eq!(short.duration_s, 300.0);
        assert_eq!(short.lane_loss_s, "0.2 6.0");
        assert_eq!(short.lane_spread, 6.0);
        let steady = at(1800.0, &[(1, 2.0), (2, 18.0)]);
        let growing = at(1800.0, &[(1, 2.0), (2, 30.0)]);
        let v = stable_queue(&[short.clone(), steady], &[300.0, 1800.0]);
        assert!(v.met, "{v:?}");
        let v = stable_queue(&[short.clone(), growing], &[300.0, 1800.0]);
        assert!(!v.met, "{v:?}");
        let lanes = verdicts(std::slice::from_ref(&short), 4)
            .into_iter()
            .find(|x| x.target.contains("per-lane"))
            .unwrap();
        assert!(!lanes.met, "{lanes:?}");
        assert_eq!(of_duration(&[short], 1800.0), vec![]);
        assert_eq!(plot_name(&[300.0, 1800.0], 1800.0), "efficiency-1800s.svg");
    }
}
