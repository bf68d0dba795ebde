//! The efficiency report's Markdown tables.

use super::{find, rates, Cell, Control};

/// The table of mean time loss per car (rows: rates; columns: controls), as Markdown.
pub fn loss_table(cells: &[Cell]) -> String {
    let mut s = String::from("| cars/s per lane | cars/h |");
    for c in Control::ALL {
        s.push_str(&format!(" {} |", c.name()));
    }
    s.push_str("\n|---|---|");
    s.push_str(&"---|".repeat(Control::ALL.len()));
    s.push('\n');
    for rate in rates(cells) {
        let demand = find(cells, rate, Control::ALL[0]).map_or(0.0, |c| c.demand_per_h);
        s.push_str(&format!("| {rate} | {demand:.0} |"));
        for c in Control::ALL {
            match find(cells, rate, c) {
                Some(x) => s.push_str(&format!(" {:.1} |", x.mean_loss_s)),
                None => s.push_str(" – |"),
            }
        }
        s.push('\n');
    }
    s
}

/// A Markdown table with `header`'s columns and one row per cell, its fields from `row`.
fn per_cell(header: &[&str], cells: &[Cell], row: impl Fn(&Cell) -> Vec<String>) -> String {
    let mut s = format!(
        "| {} |\n|{}\n",
        header.join(" | "),
        "---|".repeat(header.len())
    );
    for c in cells {
        s.push_str(&format!("| {} |\n", row(c).join(" | ")));
    }
    s
}

/// Every cell in full (loss mean/p95/max, throughput, safety), as Markdown.
pub fn detail_table(cells: &[Cell]) -> String {
    let header = [
        "rate",
        "control",
        "cars",
        "mean loss [s]",
        "p95 [s]",
        "max [s]",
        "throughput [cars/h]",
        "unfinished",
        "collisions",
        "rear-end",
        "V2V [%]",
    ];
    per_cell(&header, cells, |c| {
        vec![
            c.rate.to_string(),
            c.control.name().to_string(),
            c.cars.to_string(),
            format!("{:.1}", c.mean_loss_s),
            format!("{:.1}", c.p95_loss_s),
            format!("{:.1}", c.max_loss_s),
            format!("{:.0}", c.throughput_per_h),
            c.unfinished.to_string(),
            c.collisions.to_string(),
            c.rear_end.to_string(),
            c.v2v_pct.map_or("–".into(), |v| format!("{v:.0}")),
        ]
    })
}

/// The mean time loss per incoming lane of every cell, and the largest over the smallest
/// ([`Cell::lane_spread`]), as Markdown.
pub fn lane_table(cells: &[Cell]) -> String {
    let header = [
        "rate",
        "control",
        "mean loss per incoming lane [s]",
        "largest / smallest",
    ];
    per_cell(&header, cells, |c| {
        vec![
            c.rate.to_string(),
            c.control.name().to_string(),
            c.lane_loss_s.clone(),
            format!("{:.1}", c.lane_spread),
        ]
    })
}
