//! The efficiency plot: mean time loss against demand, one line per control.

use super::{find, rates, Cell, Control};
use crate::air::radio::Radio;
use crate::error::SimError;
use crate::sumo::JunctionControl;
use plotters::prelude::*;
use std::path::Path;

fn color(c: Control) -> RGBColor {
    match c {
        Control::Ftic(Radio::Perfect) => RGBColor(31, 119, 180),
        Control::Ftic(Radio::Harsh) => RGBColor(255, 127, 14),
        Control::Ftic(Radio::Silent) => RGBColor(214, 39, 40),
        Control::Sumo(JunctionControl::AllwayStop) => RGBColor(44, 160, 44),
        Control::Sumo(JunctionControl::TrafficLight) => RGBColor(148, 103, 189),
        Control::Sumo(JunctionControl::Priority) => RGBColor(127, 127, 127),
    }
}

fn plot_err<T: std::fmt::Display>(x: T) -> SimError {
    SimError::Plot(x.to_string())
}

/// Mean time loss per car against demand over `duration_s` of demand, one line per control
/// (ftic with circles, SUMO with triangles).
pub fn plot(path: &Path, cells: &[Cell], duration_s: f64) -> Result<(), SimError> {
    let root = SVGBackend::new(path, (900, 560)).into_drawing_area();
    root.fill(&WHITE).map_err(plot_err)?;
    let xs = rates(cells);
    let xmax = xs.last().copied().unwrap_or(0.2) * 1.05;
    let ymax = cells
        .iter()
        .map(|c| c.mean_loss_s)
        .filter(|v| v.is_finite())
        .fold(10.0f64, f64::max)
        * 1.05;
    let mut chart = ChartBuilder::on(&root)
        .caption(
            format!(
                "Mean time loss per car against demand, {duration_s} s of demand (same arrivals in ftic and SUMO)"
            ),
            ("sans-serif", 18),
        )
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(55)
        .build_cartesian_2d(0f64..xmax, 0f64..ymax)
        .map_err(plot_err)?;
    chart
        .configure_mesh()
        .x_desc("demand [cars/s per lane]")
        .y_desc("mean time loss [s]")
        .draw()
        .map_err(plot_err)?;
    for c in Control::ALL {
        let col = color(c);
        let pts: Vec<(f64, f64)> = xs
            .iter()
            .filter_map(|&r| find(cells, r, c).map(|x| (r, x.mean_loss_s)))
            .collect();
        let style = col.stroke_width(2);
        let series = chart
            .draw_series(LineSeries::new(pts.clone(), style))
            .map_err(plot_err)?;
        series
            .label(c.name())
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], style));
        let marker = |(x, y)| -> DynElement<'static, SVGBackend<'_>, (f64, f64)> {
            if matches!(c, Control::Ftic(_)) {
                Circle::new((x, y), 4, col.filled()).into_dyn()
            } else {
                TriangleMarker::new((x, y), 5, col.filled()).into_dyn()
            }
        };
        chart
            .draw_series(pts.into_iter().map(marker))
            .map_err(plot_err)?;
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperLeft)
        .background_style(WHITE.mix(0.85))
        .border_style(BLACK)
        .draw()
        .map_err(plot_err)?;
    root.present().map_err(plot_err)
}
