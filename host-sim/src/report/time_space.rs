//! What traffic engineers read first: a time–space diagram of a run (position of every car along
//! its path against time, one panel per incoming lane of its junction, coloured by who decides —
//! V2V or SD —
//! with each commit and each stop-line crossing marked) as SVG, and the per-car table as CSV
//! (`ftic-sim run … --time-space FILE.svg --cars-csv FILE.csv`).

use crate::error::SimError;
use crate::judge::monitor::RunReport;
use crate::scenario::Scenario;
use crate::world::trace::TraceRecord;
use ftic_core::controller::{Event, Mode};
use plotters::prelude::*;
use serde::Serialize;
use std::collections::BTreeMap;
use std::path::Path;

/// Nearest position shown, metres along the route (the entry of the simulated arm).
pub const FROM_M: f64 = -200.0;
/// Farthest position shown: past the intersection, on the outgoing lane.
pub const TO_M: f64 = 30.0;
/// Every how many trace points (slots) a line is drawn through.
const SAMPLE_EVERY: usize = 5;

/// One car of a run, as a CSV row.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct CarRow {
    /// UID.
    pub uid: u32,
    /// Route as `H1R->H3L`.
    pub route: String,
    /// `v2v` or `sd`: who made the crossing decision (empty if it never crossed).
    pub mode: String,
    /// `t_EN` of the first completed round, slots (empty without one).
    pub t_en: Option<u32>,
    /// Rounds started.
    pub rounds: u16,
    /// Falls back to SD.
    pub fallbacks: u32,
    /// Slot in which it had left the intersection.
    pub crossed_slot: Option<u32>,
    /// Slot in which it left the simulated area.
    pub retired_slot: Option<u32>,
    /// Crossing delay against free flow, seconds.
    pub delay_s: Option<f64>,
}

/// The rows of `report`, in its car order.
pub fn car_rows(report: &RunReport) -> Vec<CarRow> {
    report
        .cars
        .iter()
        .map(|c| CarRow {
            uid: c.uid,
            route: c.route.to_string(),
            mode: c.mode.map(|m| m.name().to_string()).unwrap_or_default(),
            t_en: c.t_en,
            rounds: c.rounds,
            fallbacks: c.fallbacks,
            crossed_slot: c.crossed_slot,
            retired_slot: c.retired_slot,
            delay_s: c.delay_s.map(|d| (d * 1000.0).round() / 1000.0),
        })
        .collect()
}

/// Writes the per-car table of `report` as CSV.
pub fn write_cars_csv(path: &Path, report: &RunReport) -> Result<(), SimError> {
    let mut w = csv::Writer::from_path(path).map_err(|e| SimError::csv(path, e))?;
    for r in car_rows(report) {
        w.serialize(r).map_err(|e| SimError::csv(path, e))?;
    }
    w.flush().map_err(|e| SimError::io(path, e))
}

/// A run of one car's trace under one mode: `(t, x)` points.
#[derive(Clone, Debug, PartialEq)]
pub struct Stroke {
    /// Who decided while the car drove it.
    pub mode: Mode,
    /// `(time s, position m)`.
    pub points: Vec<(f64, f64)>,
}

/// One car's part of the diagram.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Track {
    /// Its strokes, in time order; consecutive strokes share their end point.
    pub strokes: Vec<Stroke>,
    /// `(t, x)` where it committed.
    pub commits: Vec<(f64, f64)>,
    /// Time at which its front crossed the stop line.
    pub crossed_line_s: Option<f64>,
}

/// One panel of the diagram: an incoming lane's name and the tracks of its cars by UID.
pub type Panel = (String, BTreeMap<u32, Track>);

/// Per incoming lane of the scenario's junction (in its order), its panel, from a run's trace.
pub fn tracks(s: &Scenario, records: &[TraceRecord]) -> Result<Vec<Panel>, SimError> {
    let slot_s = f64::from(s.params().paper.slot_s);
    let map = s.map().map_err(SimError::Scenario)?;
    let arm: BTreeMap<u32, usize> = s
        .cars
        .iter()
        .filter_map(|c| {
            let m = crate::scenario::lanes::movement(&map, c).ok()?;
            Some((c.uid, usize::from(map.junction.movement(m)?.from().index())))
        })
        .collect();
    let name = |l: &ftic_core::junction::model::Lane| {
        map.lane(l.id).map_or_else(String::new, |l| l.name.clone())
    };
    let mut out: Vec<Panel> = map
        .junction
        .incoming()
        .iter()
        .map(|l| (name(l), BTreeMap::new()))
        .collect();
    let mut last_x: BTreeMap<u32, f64> = BTreeMap::new();
    for r in records {
        let Some(&a) = arm.get(&r.uid) else { continue };
        let t = f64::from(r.slot) * slot_s;
        let Some((_, lane)) = out.get_mut(a) else {
            continue;
        };
        let track = lane.entry(r.uid).or_default();
        let p = (t, r.x.clamp(FROM_M, TO_M));
        let beyond = |st: &Stroke| st.points.last().is_some_and(|q| q.1 >= TO_M);
        if r.x > TO_M && track.strokes.last().is_some_and(beyond) {
            continue; // out of the picture: draw its exit once, not the rest of the way
        }
        match track.strokes.last_mut() {
            Some(st) if st.mode == r.mode => st.points.push(p),
            Some(st) => {
                let joint = st.points.last().copied().unwrap_or(p);
                track.strokes.push(Stroke {
                    mode: r.mode,
                    points: vec![joint, p],
                });
            }
            None => track.strokes.push(Stroke {
                mode: r.mode,
                points: vec![p],
            }),
        }
        if r.events.iter().any(|e| matches!(e, Event::Commit(_))) {
            track.commits.push(p);
        }
        let before = last_x.insert(r.uid, r.x).unwrap_or(f64::NEG_INFINITY);
        if before < 0.0 && r.x >= 0.0 && track.crossed_line_s.is_none() {
            track.crossed_line_s = Some(t);
        }
    }
    Ok(out)
}

fn plot_err<T: std::fmt::Display>(x: T) -> SimError {
    SimError::Plot(x.to_string())
}

fn mode_color(m: Mode) -> RGBColor {
    match m {
        Mode::V2v => RGBColor(31, 119, 180),
        Mode::Sd => RGBColor(214, 39, 40),
    }
}

/// The time–space diagram of a run as an SVG document.
pub fn svg(s: &Scenario, records: &[TraceRecord]) -> Result<String, SimError> {
    let panels = tracks(s, records)?;
    let cols = (panels.len() as f64).sqrt().ceil().max(1.0) as usize;
    let rows = panels.len().div_ceil(cols).max(1);
    let t_max = records
        .iter()
        .map(|r| f64::from(r.slot) * f64::from(s.params().paper.slot_s))
        .fold(1.0, f64::max);
    let mut out = String::new();
    {
        let root = SVGBackend::with_string(&mut out, (1200, 900)).into_drawing_area();
        root.fill(&WHITE).map_err(plot_err)?;
        let root = root
            .titled(
                &format!(
                    "{}: position along the route against time (blue V2V, red SD; o commit, | stop line)",
                    s.name
                ),
                ("sans-serif", 18),
            )
            .map_err(plot_err)?;
        for (area, (lane, cars)) in root.split_evenly((rows, cols)).iter().zip(&panels) {
            let mut chart = ChartBuilder::on(area)
                .caption(format!("incoming lane {lane}"), ("sans-serif", 15))
                .margin(8)
                .x_label_area_size(32)
                .y_label_area_size(48)
                .build_cartesian_2d(0f64..t_max, FROM_M..TO_M)
                .map_err(plot_err)?;
            chart
                .configure_mesh()
                .x_desc("time [s]")
                .y_desc("position [m]")
                .draw()
                .map_err(plot_err)?;
            chart
                .draw_series(LineSeries::new(
                    [(0.0, 0.0), (t_max, 0.0)],
                    BLACK.mix(0.4).stroke_width(1),
                ))
                .map_err(plot_err)?;
            for track in cars.values() {
                for st in &track.strokes {
                    // every 0.5 s and the stroke's end: the same picture at a fifth of the size
                    let ends = st.points.last().copied();
                    let pts = st.points.iter().copied().step_by(SAMPLE_EVERY).chain(ends);
                    chart
                        .draw_series(LineSeries::new(pts, mode_color(st.mode).stroke_width(1)))
                        .map_err(plot_err)?;
                }
                chart
                    .draw_series(
                        track
                            .commits
                            .iter()
                            .map(|&p| Circle::new(p, 3, BLACK.stroke_width(1))),
                    )
                    .map_err(plot_err)?;
                if let Some(t) = track.crossed_line_s {
                    chart
                        .draw_series(LineSeries::new(
                            [(t, -3.0), (t, 3.0)],
                            BLACK.stroke_width(2),
                        ))
                        .map_err(plot_err)?;
                }
            }
        }
        root.present().map_err(plot_err)?;
    }
    Ok(out)
}

/// Writes [`svg`] to `path`.
pub fn write_svg(path: &Path, s: &Scenario, records: &[TraceRecord]) -> Result<(), SimError> {
    std::fs::write(path, svg(s, records)?).map_err(|e| SimError::io(path, e))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fig6b_draws_both_cars_with_their_commits_and_crossings() {
        let s = Scenario::builtin("fig6b").unwrap();
        let (report, records) = crate::world::run(&s, true).unwrap();
        let panels = tracks(&s, &records).unwrap();
        for c in &s.cars {
            let track = &panels[usize::from(c.clane - 1)].1[&c.uid];
            assert_eq!(track.commits.len(), 1, "car {}", c.uid);
            assert!(track.crossed_line_s.is_some(), "car {}", c.uid);
            // positions only grow along the route
            let xs: Vec<f64> = track
                .strokes
                .iter()
                .flat_map(|st| st.points.iter().map(|p| p.1))
                .collect();
            assert!(xs.windows(2).all(|w| w[1] >= w[0] - 1e-9));
        }
        // the V2V car's track has a V2V stroke
        let v2v = report
            .cars
            .iter()
            .find(|c| c.mode == Some(crate::judge::monitor::Decided::V2v))
            .unwrap();
        let arm = s.cars.iter().find(|c| c.uid == v2v.uid).unwrap().clane;
        assert!(panels[usize::from(arm - 1)].1[&v2v.uid]
            .strokes
            .iter()
            .any(|st| st.mode == Mode::V2v));
        let doc = svg(&s, &records).unwrap();
        assert!(doc.starts_with("<svg") && doc.contains("incoming lane H4R"));
        let rows = car_rows(&report);
        assert_eq!(rows.len(), s.cars.len());
        assert_eq!(rows[0].uid, report.cars[0].uid);
    }
}
