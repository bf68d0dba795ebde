//! The efficiency targets (the issues' floors and goals), each judged met or not on the cells.

use super::{find, rates, Cell, Control};
use crate::air::radio::Radio;
use crate::sumo::JunctionControl;

/// One of the targets, judged on the cells.
#[derive(Clone, Debug, PartialEq)]
pub struct Verdict {
    /// What is asked.
    pub target: String,
    /// Goal or floor.
    pub level: &'static str,
    /// Met at every rate it applies to.
    pub met: bool,
    /// The figures it was judged on.
    pub detail: String,
}

fn ratio_target(
    cells: &[Cell],
    (level, who, peer, factor, max_rate): (&'static str, Control, Control, f64, f64),
) -> Verdict {
    let mut met = true;
    let mut detail = Vec::new();
    for rate in rates(cells).into_iter().filter(|&r| r <= max_rate + 1e-9) {
        if let (Some(a), Some(b)) = (find(cells, rate, who), find(cells, rate, peer)) {
            let ok = a.mean_loss_s <= factor * b.mean_loss_s;
            met &= ok;
            detail.push(format!(
                "{rate}: {:.1} vs {:.1} ({})",
                a.mean_loss_s,
                factor * b.mean_loss_s,
                if ok { "met" } else { "not met" }
            ));
        }
    }
    Verdict {
        target: format!(
            "{} mean loss ≤ {factor} × {} up to {max_rate} cars/s per lane",
            who.name(),
            peer.name()
        ),
        level,
        met,
        detail: detail.join("; "),
    }
}

/// The longest loss of `who` against twice `peer`'s at every rate up to `max_rate`.
fn longest_wait_target(cells: &[Cell], who: Control, peer: Control, max_rate: f64) -> Verdict {
    let mut met = true;
    let mut detail = Vec::new();
    for rate in rates(cells).into_iter().filter(|&r| r <= max_rate + 1e-9) {
        if let (Some(a), Some(b)) = (find(cells, rate, who), find(cells, rate, peer)) {
            let ok = a.max_loss_s <= 2.0 * b.max_loss_s;
            met &= ok;
            detail.push(format!(
                "{rate}: {:.1} vs {:.1} ({})",
                a.max_loss_s,
                2.0 * b.max_loss_s,
                if ok { "met" } else { "not met" }
            ));
        }
    }
    Verdict {
        target: format!(
            "{} longest loss ≤ 2 × {}'s up to {max_rate} cars/s per lane",
            who.name(),
            peer.name()
        ),
        level: "floor",
        met,
        detail: detail.join("; "),
    }
}

/// The goals and floors, each met or not; the throughput goal at 0.2 cars/s per lane is
/// 600 cars/h per incoming lane of a junction with `lanes` (2 400 on the paper's cross).
pub fn verdicts(cells: &[Cell], lanes: usize) -> Vec<Verdict> {
    use Control::{Ftic, Sumo};
    use JunctionControl::{AllwayStop, TrafficLight};
    let mut v: Vec<Verdict> = [
        ("goal", Ftic(Radio::Perfect), Sumo(AllwayStop), 0.5, 0.15),
        ("goal", Ftic(Radio::Perfect), Sumo(TrafficLight), 0.5, 0.15),
        ("goal", Ftic(Radio::Harsh), Sumo(AllwayStop), 1.0, 0.15),
        ("goal", Ftic(Radio::Silent), Sumo(AllwayStop), 1.25, 0.15),
        ("floor", Ftic(Radio::Perfect), Sumo(AllwayStop), 1.0, 0.15),
        ("floor", Ftic(Radio::Silent), Sumo(AllwayStop), 2.0, 0.15),
    ]
    .into_iter()
    .map(|t| ratio_target(cells, t))
    .collect();
    v.push(longest_wait_target(
        cells,
        Ftic(Radio::Perfect),
        Sumo(AllwayStop),
        0.15,
    ));
    if let Some(c) = find(cells, 0.15, Ftic(Radio::Perfect)) {
        v.push(Verdict {
            target:
                "ftic perfect per-lane mean losses within 2× of each other at 0.15 cars/s per lane"
                    .into(),
            level: "floor",
            met: c.lane_spread <= 2.0,
            detail: format!(
                "{} s (largest / smallest {:.1})",
                c.lane_loss_s, c.lane_spread
            ),
        });
    }
    if let Some(c) = find(cells, 0.2, Ftic(Radio::Perfect)) {
        let goal = 600 * lanes;
        let ok = c.throughput_per_h >= goal as f64 && c.unfinished == 0;
        let goal = match goal {
            g if g >= 1000 => format!("{} {:03}", g / 1000, g % 1000),
            g => g.to_string(),
        };
        v.push(Verdict {
            target: format!(
                "ftic perfect throughput ≥ {goal} cars/h at 0.2 cars/s per lane, queue bounded"
            ),
            level: "goal",
            met: ok,
            detail: format!(
                "{:.0} cars/h of {:.0} demanded, {} unfinished",
                c.throughput_per_h, c.demand_per_h, c.unfinished
            ),
        });
    }
    let unsafe_cells = unsafe_ftic_cells(cells);
    v.push(Verdict {
        target: "ftic: 0 collisions, 0 rear-end contacts".into(),
        level: "floor",
        met: unsafe_cells.is_empty(),
        detail: if unsafe_cells.is_empty() {
            "every cell".into()
        } else {
            unsafe_cells.join(", ")
        },
    });
    v
}

/// The verdicts as a Markdown list.
pub fn verdict_list(v: &[Verdict]) -> String {
    v.iter()
        .map(|x| {
            format!(
                "- **{}** ({}): {} — {}\n",
                if x.met { "met" } else { "not met" },
                x.level,
                x.target,
                x.detail
            )
        })
        .collect()
}

/// The ftic cells with a collision or a rear-end contact, as `control at rate`.
fn unsafe_ftic_cells(cells: &[Cell]) -> Vec<String> {
    cells
        .iter()
        .filter(|c| matches!(c.control, Control::Ftic(_)) && (c.collisions > 0 || c.rear_end > 0))
        .map(|c| format!("{} at {}", c.control.name(), c.rate))
        .collect()
}

/// True if no ftic cell had a collision or a rear-end contact.
pub fn ftic_is_safe(cells: &[Cell]) -> bool {
    unsafe_ftic_cells(cells).is_empty()
}

/// How much more the longest wait may be over the longest duration of a plan than over its
/// shortest for the queue to count as stable: the largest of more cars grows a little even when
/// the queue does not (about with the logarithm of their number), while a growing queue's
/// grows with the duration itself.
pub const STABLE_GROWTH: f64 = 1.5;

/// Seconds the longest wait may grow by in any case: at light demand it is a few seconds, and
/// one unlucky arrival among six times as many cars doubles it without any queue.
pub const STABLE_SLACK_S: f64 = 10.0;

/// Whether ftic's longest wait (perfect channel) stays put from the shortest duration of
/// demand to the longest at every rate up to 0.15 cars/s per lane: at most [`STABLE_GROWTH`]
/// times, or [`STABLE_SLACK_S`] more; SUMO `allway_stop`'s growth on the same demands beside it.
pub fn stable_queue(cells: &[Cell], durations: &[f64]) -> Verdict {
    let (short, long) = (
        durations.iter().copied().fold(f64::NAN, f64::min),
        durations.iter().copied().fold(f64::NAN, f64::max),
    );
    let at = |d: f64, rate: f64, c: Control| {
        cells
            .iter()
            .find(|x| x.duration_s == d && x.rate == rate && x.control == c)
            .map(|x| x.max_loss_s)
    };
    let (ftic, stop) = (
        Control::Ftic(Radio::Perfect),
        Control::Sumo(JunctionControl::AllwayStop),
    );
    let mut met = true;
    let mut detail = Vec::new();
    for rate in rates(cells).into_iter().filter(|&r| r <= 0.15 + 1e-9) {
        let (Some(a), Some(b)) = (at(short, rate, ftic), at(long, rate, ftic)) else {
            continue;
        };
        let ok = b <= (STABLE_GROWTH * a).max(a + STABLE_SLACK_S);
        met &= ok;
        let peer = match (at(short, rate, stop), at(long, rate, stop)) {
            (Some(x), Some(y)) => format!(", sumo allway_stop {x:.1} → {y:.1}"),
            _ => String::new(),
        };
        detail.push(format!(
            "{rate}: {a:.1} → {b:.1} s ({}){peer}",
            if ok { "met" } else { "not met" }
        ));
    }
    Verdict {
        target: format!(
            "ftic perfect longest wait over {long} s of demand ≤ {STABLE_GROWTH} × over {short} s (or {STABLE_SLACK_S} s more), up to 0.15 cars/s per lane (a stable queue)"
        ),
        level: "floor",
        met,
        detail: detail.join("; "),
    }
}
