//! Time diagrams of the ENTER exchange like the paper's Fig. 6: per car and slot, what it sent
//! (`E` MSGENTER, `A` MSGACK, `EA` both), whether what others sent in that slot was lost at it
//! (`x`), and the slot in which it initiated MAINCTRL (`M`) or fell back to SD (`SD`). Runs of
//! more than two idle slots are drawn as one `…` column.

use crate::scenario::Scenario;
use crate::world::trace::TraceRecord;
use ftic_core::controller::{Event, Phase};
use std::collections::BTreeMap;
use std::fmt::Write;

/// One cell of the diagram.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Cell {
    /// Sent `MSGENTER`.
    pub enter: bool,
    /// Sent `MSGACK`.
    pub ack: bool,
    /// Frames sent by others in this slot were lost here.
    pub lost: bool,
    /// MAINCTRL was initiated in this slot.
    pub mainctrl: bool,
    /// Fell back to SD in this slot.
    pub fallback: bool,
    /// The `MSGACK` was the confirmation sent after MAINCTRL (the ACK linger, drawn `a`).
    pub linger: bool,
}

impl Cell {
    fn label(&self) -> String {
        let mut s = String::new();
        if self.mainctrl {
            s.push('M');
        }
        if self.fallback {
            s.push_str("SD");
        }
        if self.enter {
            s.push('E');
        }
        if self.ack {
            s.push(if self.linger { 'a' } else { 'A' });
        }
        if s.is_empty() {
            s.push('.');
        }
        if self.lost {
            s.push('x');
        }
        s
    }
}

/// The diagram: one row per car, one column per slot (or per idle run).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Diagram {
    /// Title.
    pub title: String,
    /// The slot of each column; `None` is a run of idle slots drawn as `…`.
    pub columns: Vec<Option<u32>>,
    /// UID → one cell per column.
    pub rows: BTreeMap<u32, Vec<Cell>>,
}

impl Diagram {
    /// Builds the diagram from a run's trace, from the first slot anyone sent until `last`
    /// (default: one slot past the last MAINCTRL or fallback).
    pub fn from_trace(s: &Scenario, trace: &[TraceRecord], last: Option<u32>) -> Diagram {
        let first = trace
            .iter()
            .filter(|r| r.tx_bytes > 0)
            .map(|r| r.slot)
            .min()
            .unwrap_or(1);
        let end_evt = trace
            .iter()
            .filter(|r| {
                r.events
                    .iter()
                    .any(|e| matches!(e, Event::MainCtrl { .. } | Event::Fallback(_)))
            })
            .map(|r| r.slot)
            .max()
            .unwrap_or(first);
        let last = last.unwrap_or(end_evt + 1).max(first);
        let n = (last - first + 1) as usize;
        let mut full: BTreeMap<u32, Vec<Cell>> = s
            .cars
            .iter()
            .map(|c| (c.uid, vec![Cell::default(); n]))
            .collect();
        for r in trace.iter().filter(|r| r.slot >= first && r.slot <= last) {
            let Some(cell) = full
                .get_mut(&r.uid)
                .and_then(|row| row.get_mut((r.slot - first) as usize))
            else {
                continue;
            };
            cell.enter = r.sent_enter;
            cell.ack = r.sent_ack;
            cell.lost = !r.lost_from.is_empty();
            cell.mainctrl = r.events.iter().any(|e| matches!(e, Event::MainCtrl { .. }));
            cell.fallback = r.events.iter().any(|e| matches!(e, Event::Fallback(_)));
            cell.linger = r.sent_ack && !matches!(r.phase, Phase::Enter | Phase::Ack);
        }
        let idle: Vec<bool> = (0..n)
            .map(|k| {
                full.values()
                    .all(|r| r.get(k).is_none_or(|c| *c == Cell::default()))
            })
            .collect();
        let mut keep: Vec<Option<usize>> = Vec::new();
        let mut k = 0;
        while k < n {
            let run = idle.iter().skip(k).take_while(|&&b| b).count();
            if run > 2 && k + run < n {
                keep.push(None);
                k += run;
            } else {
                keep.push(Some(k));
                k += 1;
            }
        }
        let columns = keep.iter().map(|c| c.map(|k| first + k as u32)).collect();
        let rows = full
            .into_iter()
            .map(|(uid, r)| {
                (
                    uid,
                    keep.iter()
                        .map(|c| c.and_then(|k| r.get(k).cloned()).unwrap_or_default())
                        .collect(),
                )
            })
            .collect();
        Diagram {
            title: format!("{}: {}", s.name, s.description),
            columns,
            rows,
        }
    }

    fn header(col: Option<u32>) -> String {
        col.map_or("…".to_string(), |t| t.to_string())
    }

    fn label(&self, k: usize, c: &Cell) -> String {
        match self.columns.get(k) {
            Some(Some(_)) => c.label(),
            _ => "…".to_string(),
        }
    }

    /// The diagram as text.
    pub fn to_text(&self) -> String {
        let mut out = format!(
            "{}\nE = MSGENTER sent, A = MSGACK sent, x = others' frames of this slot lost here, M = MAINCTRL initiated, a = MSGACK confirmed after MAINCTRL, SD = fell back, … = idle slots\n",
            self.title
        );
        let _ = write!(out, "slot ");
        for c in &self.columns {
            let _ = write!(out, "{:>5}", Self::header(*c));
        }
        out.push('\n');
        for (uid, row) in &self.rows {
            let _ = write!(out, "C{uid:<3} ");
            for (k, c) in row.iter().enumerate() {
                let _ = write!(out, "{:>5}", self.label(k, c));
            }
            out.push('\n');
        }
        out
    }

    /// The diagram as a standalone SVG document.
    pub fn to_svg(&self) -> String {
        let cols = self.columns.len();
        let (cw, rh, left, top) = (44usize, 36usize, 60usize, 50usize);
        let width = left + cols * cw + 20;
        let height = top + self.rows.len() * rh + 40;
        let mut s = format!("<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{width}\" height=\"{height}\" font-family=\"monospace\" font-size=\"12\">\n");
        let _ = writeln!(s, "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>");
        let _ = writeln!(
            s,
            "<text x=\"10\" y=\"20\" font-size=\"13\">{}</text>",
            xml(&self.title)
        );
        for (k, c) in self.columns.iter().enumerate() {
            let x = left + k * cw + cw / 2;
            let _ = writeln!(
                s,
                "<text x=\"{x}\" y=\"{}\" text-anchor=\"middle\">{}</text>",
                top - 8,
                Self::header(*c)
            );
        }
        for (r, (uid, row)) in self.rows.iter().enumerate() {
            let y = top + r * rh;
            let _ = writeln!(s, "<text x=\"10\" y=\"{}\">C{uid}</text>", y + rh / 2 + 4);
            for (k, c) in row.iter().enumerate() {
                let x = left + k * cw;
                let fill = if c.mainctrl {
                    "#9be39b"
                } else if c.fallback {
                    "#f4b183"
                } else if c.lost {
                    "#f8d0d0"
                } else if c.enter || c.ack {
                    "#dde8f8"
                } else {
                    "#f4f4f4"
                };
                let _ = writeln!(s, "<rect x=\"{x}\" y=\"{y}\" width=\"{}\" height=\"{}\" fill=\"{fill}\" stroke=\"#888\"/>", cw - 2, rh - 4);
                let _ = writeln!(
                    s,
                    "<text x=\"{}\" y=\"{}\" text-anchor=\"middle\">{}</text>",
                    x + cw / 2,
                    y + rh / 2 + 2,
                    xml(&self.label(k, c))
                );
            }
        }
        let _ = writeln!(s, "<text x=\"10\" y=\"{}\">E MSGENTER, A MSGACK, x lost here, M MAINCTRL, SD fallback, … idle</text>", height - 12);
        s.push_str("</svg>\n");
        s
    }
}

fn xml(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// Every built-in scenario run with its trace: the time diagram and the report (`ftic-sim demo`).
pub fn demo() -> Result<Vec<(Diagram, crate::RunReport)>, crate::SimError> {
    let mut out = Vec::new();
    for s in Scenario::BUILTINS
        .iter()
        .filter_map(|n| Scenario::builtin(n))
    {
        let (report, records) = crate::world::run(&s, true)?;
        out.push((Diagram::from_trace(&s, &records, None), report));
    }
    Ok(out)
}
