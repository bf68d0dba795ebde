//! `ftic-sim junction`: a junction's lanes, movements, zones and conflict matrix as text, and its
//! lanes, paths and zones as an SVG drawing.

use super::polyline::Polyline;
use super::{Map, MapPath};
use ftic_core::junction::model::{Junction, MovementId};
use std::fmt::Write;

fn lane_name(map: &Map, j: &Junction, incoming: bool, index: u8) -> String {
    let lanes = if incoming { j.incoming() } else { j.outgoing() };
    lanes
        .get(usize::from(index))
        .and_then(|l| map.lane(l.id))
        .map_or_else(|| "?".to_string(), |l| format!("{} {}", l.id.0, l.name))
}

/// The junction as text: lanes, movements with their zones, the conflict matrix.
pub fn describe(map: &Map) -> String {
    let j = &map.junction;
    let mut s = String::new();
    let hex = j.digest().to_string();
    let _ = writeln!(
        s,
        "junction {} (digest {hex}): {} incoming lanes, {} outgoing, {} movements, {} zones",
        map.name,
        j.incoming().len(),
        j.outgoing().len(),
        j.movements().len(),
        j.zone_count()
    );
    let _ = writeln!(
        s,
        "lanes (id name, arm; incoming lanes in precedence order):"
    );
    for l in &map.lanes {
        let dir = if l.incoming { "in " } else { "out" };
        let _ = writeln!(s, "  {dir} {:>3} {:<16} arm {}", l.id.0, l.name, l.arm);
    }
    let _ = writeln!(
        s,
        "movements (zone [entry, exit] in metres past the stop line):"
    );
    for (k, m) in j.movements().iter().enumerate() {
        let zones: Vec<String> = m
            .visits()
            .iter()
            .map(|v| format!("{} [{:.2}, {:.2}]", v.zone.index(), v.entry_m, v.exit_m))
            .collect();
        let _ = writeln!(
            s,
            "  #{k:<2} {} -> {}  {:?}, {:.2} m; zones {}",
            lane_name(map, j, true, m.from().index()),
            lane_name(map, j, false, m.to().index()),
            m.turn(),
            m.length_m(),
            zones.join(", ")
        );
    }
    let _ = writeln!(
        s,
        "conflicts (. none, = same incoming lane, M merging onto one lane, X crossing):"
    );
    let ids: Vec<MovementId> = j.movement_ids().collect();
    let head: String = (0..ids.len()).map(|k| format!("{:>3}", k)).collect();
    let _ = writeln!(s, "     {head}");
    for &a in &ids {
        let row: String = ids
            .iter()
            .map(|&b| format!("{:>3}", j.relation(a, b).letter()))
            .collect();
        let _ = writeln!(s, "  #{:<2}{row}", a.index());
    }
    for n in &map.notes {
        let _ = writeln!(s, "note: {n}");
    }
    s
}

const COLOURS: [&str; 8] = [
    "#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2", "#17becf",
];

fn points(p: &Polyline, lo: f64, hi: f64, scale: impl Fn([f64; 2]) -> (f64, f64)) -> String {
    let mut s: Vec<f64> = vec![lo];
    let mut acc = 0.0;
    for w in p.points().windows(2) {
        acc += (w[1][0] - w[0][0]).hypot(w[1][1] - w[0][1]);
        if acc > lo && acc < hi {
            s.push(acc);
        }
    }
    s.push(hi);
    s.iter()
        .map(|&at| {
            let (x, y) = scale(p.point_at(at));
            format!("{x:.2},{y:.2}")
        })
        .collect::<Vec<_>>()
        .join(" ")
}

/// The junction as an SVG drawing: every movement's path coloured by its arm, every zone drawn
/// over the stretch of each path it covers; `None` for a junction given without paths.
pub fn svg(map: &Map) -> Option<String> {
    let shapes: Vec<&Polyline> = map
        .movements
        .iter()
        .map(|m| match &m.path {
            MapPath::Shape(p) => Some(p),
            MapPath::Given { .. } => None,
        })
        .collect::<Option<_>>()?;
    let all = shapes.iter().flat_map(|p| p.points());
    let (mut x0, mut y0, mut x1, mut y1) = (f64::MAX, f64::MAX, f64::MIN, f64::MIN);
    for p in all {
        (x0, y0, x1, y1) = (x0.min(p[0]), y0.min(p[1]), x1.max(p[0]), y1.max(p[1]));
    }
    let (margin, px) = (3.0, 20.0);
    let (w, h) = ((x1 - x0 + 2.0 * margin) * px, (y1 - y0 + 2.0 * margin) * px);
    let scale = |p: [f64; 2]| ((p[0] - x0 + margin) * px, (y1 - p[1] + margin) * px);
    let mut s = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{w:.0}\" height=\"{h:.0}\" font-family=\"sans-serif\" font-size=\"12\">\n<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
    );
    let j = &map.junction;
    for (m, p) in j.movements().iter().zip(&shapes) {
        for v in m.visits() {
            let c = COLOURS[usize::from(v.zone.index()) % COLOURS.len()];
            let pts = points(p, f64::from(v.entry_m), f64::from(v.exit_m), scale);
            let _ = writeln!(s, "<polyline points=\"{pts}\" fill=\"none\" stroke=\"{c}\" stroke-opacity=\"0.25\" stroke-width=\"{:.0}\"/>", 1.8 * px);
        }
    }
    for (k, (m, p)) in j.movements().iter().zip(&shapes).enumerate() {
        let arm = j
            .incoming()
            .get(usize::from(m.from().index()))
            .map_or(0, |l| l.arm);
        let c = COLOURS[usize::from(arm) % COLOURS.len()];
        let pts = points(p, 0.0, p.length(), scale);
        let _ = writeln!(s, "<polyline points=\"{pts}\" fill=\"none\" stroke=\"{c}\" stroke-width=\"2\"><title>#{k}</title></polyline>");
    }
    for l in &map.lanes {
        let at = map.movements.iter().zip(&shapes).find_map(|(m, p)| {
            if l.incoming && m.from == l.id {
                Some(p.point_at(0.0))
            } else if !l.incoming && m.to == l.id {
                Some(p.point_at(p.length()))
            } else {
                None
            }
        });
        if let Some(at) = at {
            let (x, y) = scale(at);
            let _ = writeln!(
                s,
                "<text x=\"{x:.1}\" y=\"{y:.1}\">{} {}</text>",
                l.id.0, l.name
            );
        }
    }
    s.push_str("</svg>\n");
    Some(s)
}
