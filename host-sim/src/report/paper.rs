//! `ftic-sim paper --out DIR`: the paper's Sec. V reproduced — PDR (Fig. 7), expected ENTER delay
//! (eq. (8), Fig. 8) and V2V probability (Fig. 9a/9b) — analytic as the paper writes it, exact
//! for our state machine, and by Monte Carlo over the real controllers. CSV files and SVG
//! figures (plotters).

use crate::air::radio::{pdr, Env};
use crate::error::SimError;
use crate::report::analysis::{self, Model};
use crate::report::montecarlo;
use crate::report::progress::Progress;
use plotters::prelude::*;
use std::fmt::Write as _;
use std::path::Path;

/// Runs per Monte Carlo point.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Budget {
    /// Rounds per expected-delay point.
    pub delay_runs: u64,
    /// Rounds per V2V-probability point.
    pub p_v2v_runs: u64,
    /// Seed.
    pub seed: u64,
}

/// `F` of the paper's Sec. V.
pub const PAPER_F: u16 = 30;

const ENVS: [(Env, &str); 2] = [(Env::Open, "open"), (Env::Harsh, "harsh")];

/// The core's default parameters with `F = max_failures` (the Monte Carlo's cars), unsigned:
/// the Monte Carlo steps its controllers without keys, and a signature changes no decision on
/// a genuine frame (`docs/PROTOCOL.md` §14).
fn with_f(max_failures: u16) -> ftic_core::Params {
    ftic_core::Params::unsigned().with_max_failures(max_failures)
}

fn models() -> [Model; 4] {
    [
        Model::Independent,
        Model::Correlated(0.5),
        Model::Correlated(0.7),
        Model::Correlated(0.9),
    ]
}

fn xi_str(m: Model) -> String {
    m.xi().map_or(String::new(), |x| format!("{x}"))
}

/// One row of `expected_delay.csv`.
#[derive(Clone, Debug, PartialEq)]
pub struct DelayRow {
    /// Environment.
    pub env: &'static str,
    /// V2V distance, m.
    pub distance_m: f64,
    /// Loss model.
    pub model: Model,
    /// Eq. (8) as the paper writes it.
    pub paper: f64,
    /// Exact for our state machine.
    pub exact: f64,
    /// Monte Carlo mean `t_EN` over V2V rounds.
    pub mc: f64,
    /// Monte Carlo rounds.
    pub runs: u64,
}

/// One row of `p_v2v.csv`.
#[derive(Clone, Debug, PartialEq)]
pub struct PRow {
    /// Environment.
    pub env: &'static str,
    /// V2V distance, m.
    pub distance_m: f64,
    /// `F`.
    pub f: u16,
    /// Loss model.
    pub model: Model,
    /// `1 − p(f = F+1)` as the paper defines it.
    pub paper: f64,
    /// Exact for our state machine.
    pub exact: f64,
    /// Monte Carlo fraction of V2V rounds.
    pub mc: f64,
    /// Monte Carlo rounds.
    pub runs: u64,
}

/// The expected-delay table: distances 0–500 m in 50 m steps, both environments, all models.
pub fn delay_rows(b: Budget, progress: &dyn Progress) -> Vec<DelayRow> {
    let mut rows = Vec::new();
    for (k, (env, name)) in ENVS.iter().enumerate() {
        for (j, model) in models().into_iter().enumerate() {
            for (i, d) in (0..=500).step_by(50).enumerate() {
                let d = f64::from(d);
                let p = pdr(env.lambda(), d);
                let seed =
                    b.seed ^ ((k * 1000 + j * 100 + i) as u64).wrapping_mul(0x2545_F491_4F6C_DD1D);
                let mc = montecarlo::run(p, model, with_f(PAPER_F), b.delay_runs, seed);
                progress.advance(1);
                rows.push(DelayRow {
                    env: name,
                    distance_m: d,
                    model,
                    paper: analysis::expected_delay_paper(p, u32::from(PAPER_F), model),
                    exact: analysis::expected_delay_exact(p, u32::from(PAPER_F), model),
                    mc: mc.mean_t_en(),
                    runs: mc.runs,
                });
            }
        }
    }
    rows
}

/// The V2V-probability table: 200 m and 400 m, F = 1..30, both environments, all models.
pub fn p_v2v_rows(b: Budget, progress: &dyn Progress) -> Vec<PRow> {
    let mut rows = Vec::new();
    for (k, (env, name)) in ENVS.iter().enumerate() {
        for d in [200.0, 400.0] {
            let p = pdr(env.lambda(), d);
            for (j, model) in models().into_iter().enumerate() {
                for f in 1..=PAPER_F {
                    let seed = b.seed
                        ^ ((k * 100_000 + (d as usize) * 100 + j * 50 + usize::from(f)) as u64)
                            .wrapping_mul(0x9E37_79B9_7F4A_7C15);
                    let mc = montecarlo::run(p, model, with_f(f), b.p_v2v_runs, seed);
                    progress.advance(1);
                    rows.push(PRow {
                        env: name,
                        distance_m: d,
                        f,
                        model,
                        paper: analysis::p_v2v_paper(p, u32::from(f), model),
                        exact: analysis::p_v2v_exact(p, u32::from(f), model),
                        mc: mc.p_v2v(),
                        runs: mc.runs,
                    });
                }
            }
        }
    }
    rows
}

fn f6(x: f64) -> String {
    format!("{x:.6}")
}

/// `pdr.csv`.
pub fn pdr_csv() -> String {
    let mut s = String::from("env,distance_m,pdr\n");
    for (env, name) in ENVS {
        for d in (0..=500).step_by(10) {
            let _ = writeln!(s, "{name},{d},{}", f6(pdr(env.lambda(), f64::from(d))));
        }
    }
    s
}

/// `expected_delay.csv`.
pub fn delay_csv(rows: &[DelayRow]) -> String {
    let mut s = String::from("env,distance_m,model,xi,analytic_paper_slots,analytic_exact_slots,monte_carlo_slots,mc_runs\n");
    for r in rows {
        let _ = writeln!(
            s,
            "{},{},{},{},{},{},{},{}",
            r.env,
            r.distance_m,
            r.model.name(),
            xi_str(r.model),
            f6(r.paper),
            f6(r.exact),
            f6(r.mc),
            r.runs
        );
    }
    s
}

/// `p_v2v.csv`.
pub fn p_v2v_csv(rows: &[PRow]) -> String {
    let mut s = String::from("env,distance_m,F,model,xi,paper,exact,monte_carlo,mc_runs\n");
    for r in rows {
        let _ = writeln!(
            s,
            "{},{},{},{},{},{},{},{},{}",
            r.env,
            r.distance_m,
            r.f,
            r.model.name(),
            xi_str(r.model),
            f6(r.paper),
            f6(r.exact),
            f6(r.mc),
            r.runs
        );
    }
    s
}

fn color(model: Model) -> RGBColor {
    match model.xi() {
        None => RGBColor(31, 119, 180),
        Some(x) if x < 0.6 => RGBColor(44, 160, 44),
        Some(x) if x < 0.8 => RGBColor(255, 127, 14),
        Some(_) => RGBColor(214, 39, 40),
    }
}

fn label(model: Model) -> String {
    model
        .xi()
        .map_or("independent".to_string(), |x| format!("correlated ξ = {x}"))
}

type PlotResult = Result<(), SimError>;

fn e<T: std::fmt::Display>(x: T) -> SimError {
    SimError::Plot(x.to_string())
}

/// Fig. 7: PDR vs distance.
pub fn fig7(path: &Path) -> PlotResult {
    let root = SVGBackend::new(path, (720, 440)).into_drawing_area();
    root.fill(&WHITE).map_err(e)?;
    let mut c = ChartBuilder::on(&root)
        .caption(
            "Fig. 7 — packet delivery ratio PDR(d) = exp(-λd)",
            ("sans-serif", 18),
        )
        .margin(12)
        .x_label_area_size(40)
        .y_label_area_size(50)
        .build_cartesian_2d(0f64..500f64, 0.4f64..1.0f64)
        .map_err(e)?;
    c.configure_mesh()
        .x_desc("V2V distance [m]")
        .y_desc("PDR")
        .draw()
        .map_err(e)?;
    for (env, name, col) in [
        (Env::Open, "open field, λ = 0.00063 /m", BLUE),
        (Env::Harsh, "harsh, λ = 0.0013 /m", RED),
    ] {
        c.draw_series(LineSeries::new(
            (0..=500).map(|d| (f64::from(d), pdr(env.lambda(), f64::from(d)))),
            col.stroke_width(2),
        ))
        .map_err(e)?
        .label(name)
        .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], col.stroke_width(2)));
    }
    c.configure_series_labels()
        .background_style(WHITE.mix(0.8))
        .border_style(BLACK)
        .draw()
        .map_err(e)?;
    root.present().map_err(e)
}

/// Fig. 8: expected delay vs distance, one panel per environment.
pub fn fig8(path: &Path, rows: &[DelayRow]) -> PlotResult {
    let root = SVGBackend::new(path, (1200, 480)).into_drawing_area();
    root.fill(&WHITE).map_err(e)?;
    let panels = root.split_evenly((1, 2));
    let ymax = rows
        .iter()
        .flat_map(|r| [r.paper, r.exact, r.mc])
        .filter(|v| v.is_finite())
        .fold(3.0f64, f64::max)
        * 1.05;
    for ((_, name), area) in ENVS.iter().zip(panels.iter()) {
        let mut c = ChartBuilder::on(area)
            .caption(format!("Fig. 8 — expected t_EN, {name}, F = {PAPER_F} (solid paper, dashed exact, ○ Monte Carlo)"), ("sans-serif", 15))
            .margin(10)
            .x_label_area_size(40)
            .y_label_area_size(50)
            .build_cartesian_2d(0f64..500f64, 2.5f64..ymax)
            .map_err(e)?;
        c.configure_mesh()
            .x_desc("V2V distance [m]")
            .y_desc("expected t_EN [slots]")
            .draw()
            .map_err(e)?;
        for model in models() {
            let col = color(model);
            let pts: Vec<&DelayRow> = rows
                .iter()
                .filter(|r| r.env == *name && r.model == model)
                .collect();
            c.draw_series(LineSeries::new(
                pts.iter().map(|r| (r.distance_m, r.paper)),
                col.stroke_width(2),
            ))
            .map_err(e)?
            .label(format!("{} (paper)", label(model)))
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], col.stroke_width(2)));
            c.draw_series(DashedLineSeries::new(
                pts.iter().map(|r| (r.distance_m, r.exact)),
                6,
                4,
                col.stroke_width(1),
            ))
            .map_err(e)?;
            c.draw_series(
                pts.iter()
                    .filter(|r| r.mc.is_finite())
                    .map(|r| Circle::new((r.distance_m, r.mc), 4, col.stroke_width(1))),
            )
            .map_err(e)?;
        }
        c.configure_series_labels()
            .position(SeriesLabelPosition::UpperLeft)
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()
            .map_err(e)?;
    }
    root.present().map_err(e)
}

/// Fig. 9a (200 m) or 9b (400 m): V2V probability vs F.
pub fn fig9(path: &Path, rows: &[PRow], distance_m: f64, tag: &str) -> PlotResult {
    let root = SVGBackend::new(path, (1200, 480)).into_drawing_area();
    root.fill(&WHITE).map_err(e)?;
    let panels = root.split_evenly((1, 2));
    for ((_, name), area) in ENVS.iter().zip(panels.iter()) {
        let sel: Vec<&PRow> = rows
            .iter()
            .filter(|r| r.env == *name && r.distance_m == distance_m)
            .collect();
        let ymin = sel
            .iter()
            .flat_map(|r| [r.paper, r.exact, r.mc])
            .filter(|v| v.is_finite())
            .fold(1.0f64, f64::min)
            .max(0.0)
            * 0.98;
        let mut c = ChartBuilder::on(area)
            .caption(format!("Fig. {tag} — P_V2V, {name}, d = {distance_m} m (solid paper, dashed exact, ○ MC)"), ("sans-serif", 15))
            .margin(10)
            .x_label_area_size(40)
            .y_label_area_size(55)
            .build_cartesian_2d(0f64..31f64, ymin..1.0f64)
            .map_err(e)?;
        c.configure_mesh()
            .x_desc("max. number of failures F")
            .y_desc("P_V2V")
            .draw()
            .map_err(e)?;
        for model in models() {
            let col = color(model);
            let pts: Vec<&&PRow> = sel.iter().filter(|r| r.model == model).collect();
            c.draw_series(LineSeries::new(
                pts.iter().map(|r| (f64::from(r.f), r.paper)),
                col.stroke_width(2),
            ))
            .map_err(e)?
            .label(format!("{} (paper)", label(model)))
            .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], col.stroke_width(2)));
            c.draw_series(DashedLineSeries::new(
                pts.iter().map(|r| (f64::from(r.f), r.exact)),
                6,
                4,
                col.stroke_width(1),
            ))
            .map_err(e)?;
            c.draw_series(
                pts.iter()
                    .map(|r| Circle::new((f64::from(r.f), r.mc), 3, col.stroke_width(1))),
            )
            .map_err(e)?;
        }
        c.configure_series_labels()
            .position(SeriesLabelPosition::LowerRight)
            .background_style(WHITE.mix(0.8))
            .border_style(BLACK)
            .draw()
            .map_err(e)?;
    }
    root.present().map_err(e)
}

/// Monte Carlo points of [`write_all`] (for progress reports).
pub const POINTS: u64 = 88 + 480;

/// Writes every CSV and figure into `dir`, reporting each Monte Carlo point to `progress`.
pub fn write_all(
    dir: &Path,
    b: Budget,
    progress: &dyn Progress,
) -> Result<(Vec<DelayRow>, Vec<PRow>), SimError> {
    progress.start(POINTS);
    std::fs::create_dir_all(dir).map_err(|x| SimError::io(dir, x))?;
    let w = |name: &str, text: String| {
        let path = dir.join(name);
        std::fs::write(&path, text).map_err(|x| SimError::io(&path, x))
    };
    w("pdr.csv", pdr_csv())?;
    let delays = delay_rows(b, progress);
    w("expected_delay.csv", delay_csv(&delays))?;
    let probs = p_v2v_rows(b, progress);
    progress.finish();
    w("p_v2v.csv", p_v2v_csv(&probs))?;
    fig7(&dir.join("fig7_pdr.svg"))?;
    fig8(&dir.join("fig8_expected_delay.svg"), &delays)?;
    fig9(&dir.join("fig9a_p_v2v_200m.svg"), &probs, 200.0, "9a")?;
    fig9(&dir.join("fig9b_p_v2v_400m.svg"), &probs, 400.0, "9b")?;
    Ok((delays, probs))
}
