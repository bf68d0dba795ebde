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

/// Every cell in full (loss mean/p95/max, throughput, safety), as Markdown.
pub fn detail_table(cells: &[Cell]) -> String {
    let mut s = String::from(
        "| rate | control | cars | mean loss [s] | p95 [s] | max [s] | throughput [cars/h] | unfinished | collisions | rear-end | V2V [%] |\n|---|---|---|---|---|---|---|---|---|---|---|\n",
    );
    for c in cells {
        s.push_str(&format!(
            "| {} | {} | {} | {:.1} | {:.1} | {:.1} | {:.0} | {} | {} | {} | {} |\n",
            c.rate,
            c.control.name(),
            c.cars,
            c.mean_loss_s,
            c.p95_loss_s,
            c.max_loss_s,
            c.throughput_per_h,
            c.unfinished,
            c.collisions,
            c.rear_end,
            c.v2v_pct.map_or("–".into(), |v| format!("{v:.0}"))
        ));
    }
    s
}

/// The mean time loss per incoming lane of every cell, and the largest over the smallest
/// ([`Cell::lane_spread`]), as Markdown.
pub fn lane_table(cells: &[Cell]) -> String {
    let mut s = String::from(
        "| rate | control | mean loss per incoming lane [s] | largest / smallest |\n|---|---|---|---|\n",
    );
    for c in cells {
        s.push_str(&format!(
            "| {} | {} | {} | {:.1} |\n",
            c.rate,
            c.control.name(),
            c.lane_loss_s,
            c.lane_spread
        ));
    }
    s
}
