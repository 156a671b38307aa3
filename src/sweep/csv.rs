//! grid.csv: a map's header and one line per cell, and the same cell read back
//! from its line, to the bit.

use std::fmt::Write;

use super::{Cell, Metric, NotAllowed, Sweep};

impl Sweep {
    /// The header of grid.csv: the axis paths, `ran`, `t_end` and the metric's
    /// column (none for status and stop_time).
    pub fn header(&self) -> String {
        let mut out: Vec<String> = self.axes.iter().map(|a| a.path.clone()).collect();
        out.extend(["ran".into(), "t_end".into()]);
        if self.metric.has_column() {
            out.push(self.metric.name());
        }
        out.join(",") + "\n"
    }

    /// The line of `cell` in grid.csv. A cell that is not allowed has its values
    /// and empty `ran`, `t_end` and metric fields.
    pub fn line(&self, cell: &Cell) -> String {
        let mut out = String::new();
        for v in &cell.values {
            let _ = write!(out, "{v},");
        }
        if cell.is_allowed() {
            let _ = write!(out, "{},{}", cell.ran, cell.t_end);
            if self.metric.has_column() {
                let _ = write!(out, ",{}", cell.metric);
            }
        } else {
            out.push(',');
            if self.metric.has_column() {
                out.push(',');
            }
        }
        out.push('\n');
        out
    }

    /// Reads back a line [`Sweep::line`] wrote: the same cell, to the bit. For a
    /// cell that is not allowed the line holds no reason: it is the scenario's own
    /// rules when the scenario at those values fails validation, else (the scheme
    /// being constrained) the initial error.
    pub fn parse_line(&self, line: &str) -> Option<Cell> {
        let fields: Vec<&str> = line.split(',').collect();
        let n = self.axes.len();
        let want = n + 2 + usize::from(self.metric.has_column());
        if fields.len() != want {
            return None;
        }
        let number = |f: &str| f.parse::<f64>().ok();
        let values: Vec<f64> = fields[..n].iter().map(|f| number(f)).collect::<Option<_>>()?;
        if fields[n..].iter().all(|f| f.is_empty()) {
            let why = match self.scenario_at(&values) {
                Ok(_) => NotAllowed::InitialError,
                Err(_) => NotAllowed::Scenario,
            };
            return Some(Cell {
                values,
                ran: f64::NAN,
                t_end: f64::NAN,
                metric: f64::NAN,
                not_allowed: Some(why),
            });
        }
        let rest: Vec<f64> = fields[n..].iter().map(|f| number(f)).collect::<Option<_>>()?;
        Some(Cell {
            values,
            ran: rest[0],
            t_end: rest[1],
            metric: match self.metric {
                Metric::Status => rest[0],
                Metric::StopTime => rest[1],
                Metric::PerDof(..) => rest[2],
            },
            not_allowed: None,
        })
    }
}
